//! Whether a linked program's fragment stage may be shaded at a coarse rate (one invocation
//! per 2x2 pixels, the `draft` tier's `coarse_shading` knob), as variable-rate shading does
//! on GPUs, and when not, why.
//!
//! A coarse invocation runs the unchanged kernel on planes scaled by 2, so that its lanes land
//! on the centres of coarse pixels, and its colour is broadcast to the pixels it covers
//! (`docs/raster.md`). Coverage, depth and stencil stay per pixel. That changes only what an
//! interpolated value is sampled at, which is the approximation, except for what the
//! program reads of the lane layout itself; those make a program ineligible:
//!
//! - `discard`: it decides a pixel's fate, which must stay per pixel;
//! - writes of `gl_FragDepth`: depth must stay per pixel;
//! - `dFdx`, `dFdy` (and `fwidth`, which the front-end lowers to them): across coarse lanes
//!   they are twice the per-pixel derivative;
//! - reads of `gl_FragCoord.x`/`.y`: the kernel computes them from the lane's position, which
//!   is a coarse-grid position in a coarse call (`.z` and `.w` come from planes and are
//!   sampled at the coarse pixel's centre like any varying).
//!
//! Texture lookups with an implicit level of detail (plain or biased) take their LOD from the
//! coordinates' differences across the quad, which a coarse quad doubles. Whether that changes
//! the result is not the program's property but the bound texture's: without mipmaps and with
//! equal minification and magnification filters the LOD chooses nothing. So the analysis only
//! lists the samplers such lookups use ([`Eligible::lod_samplers`]) and the engine checks their
//! textures at each draw.
//!
//! Cost: one walk over the fragment stage's statements.

use std::fmt;

use crate::ir::*;
use crate::program::Program;

/// Why a program cannot be shaded coarsely.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Ineligible {
    /// The fragment stage can discard.
    Discards,
    /// The fragment stage writes `gl_FragDepth`.
    WritesDepth,
    /// The fragment stage takes derivatives (`dFdx`, `dFdy`, `fwidth`).
    Derivatives,
    /// The fragment stage reads `gl_FragCoord.x` or `.y`.
    FragCoordXy,
}

impl fmt::Display for Ineligible {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Ineligible::Discards => "the fragment stage can discard, which must stay per pixel",
            Ineligible::WritesDepth => "the fragment stage writes gl_FragDepth, which must stay per pixel",
            Ineligible::Derivatives => {
                "the fragment stage takes derivatives (dFdx/dFdy/fwidth), which a coarse quad doubles"
            }
            Ineligible::FragCoordXy => {
                "the fragment stage reads gl_FragCoord.xy, which a coarse call does not give per pixel"
            }
        })
    }
}

/// A program that may be shaded coarsely, subject to the textures bound at the draw.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Eligible {
    /// The fragment module's samplers ([`Module::samplers`] indices, ascending, each once)
    /// that some lookup with an implicit (or biased) level of detail reads: coarse shading
    /// is exact in the LOD only when their textures make the LOD irrelevant.
    pub lod_samplers: Vec<u32>,
}

/// Whether `p`'s fragment stage may be shaded at a coarse rate; the first reason found when not.
pub fn coarse_shading(p: &Program) -> Result<Eligible, Ineligible> {
    if p.discards {
        return Err(Ineligible::Discards);
    }
    if p.frag_depth_slot.is_some() {
        return Err(Ineligible::WritesDepth);
    }
    let m = &p.fragment;
    let mut lod = vec![false; m.samplers.len()];
    for f in m.functions.iter() {
        walk(f, &f.body, &mut lod)?;
    }
    Ok(Eligible {
        lod_samplers: (0..lod.len() as u32).filter(|&s| lod[s as usize]).collect(),
    })
}

fn walk(f: &Function, block: &Block, lod: &mut [bool]) -> Result<(), Ineligible> {
    for st in &block.0 {
        match st {
            Stmt::Inst(v) => match &f.inst(*v).op {
                Op::Unary(UnOp::DFdx | UnOp::DFdy, _) => return Err(Ineligible::Derivatives),
                Op::FragInput(FragInput::FragCoord(0 | 1)) => return Err(Ineligible::FragCoordXy),
                Op::Texture(t) if matches!(t.lod, TexLod::Implicit | TexLod::Bias(_)) => {
                    if let Some(s) = lod.get_mut(t.sampler as usize) {
                        *s = true;
                    }
                }
                _ => {}
            },
            // The linker's `discards` covers every function; a `Discard` here is one it missed.
            Stmt::Discard => return Err(Ineligible::Discards),
            Stmt::If { then_, else_, .. } => {
                walk(f, then_, lod)?;
                walk(f, else_, lod)?;
            }
            Stmt::Loop { body, continuing } => {
                walk(f, body, lod)?;
                walk(f, continuing, lod)?;
            }
            _ => {}
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{compile, link, LinkOptions, Stage};

    const VS: &str = "varying vec2 uv; void main() { uv = gl_MultiTexCoord0.xy; \
                      gl_Position = ftransform(); }";

    fn check(fs: &str) -> Result<Eligible, Ineligible> {
        let v = compile(Stage::Vertex, &[VS]);
        let f = compile(Stage::Fragment, &[fs]);
        assert!(v.ok && f.ok, "{}\n{}", v.info_log, f.info_log);
        let p = link(&[&v, &f], &LinkOptions::default()).unwrap_or_else(|e| panic!("{e}"));
        coarse_shading(&p)
    }

    #[test]
    fn plain_colour_programs_are_eligible() {
        let e = check("varying vec2 uv; void main() { gl_FragColor = vec4(uv, 0.5, 1.0); }");
        assert_eq!(e, Ok(Eligible::default()));
        // gl_FragCoord.z and .w come from planes.
        let e = check("void main() { gl_FragColor = vec4(gl_FragCoord.zw, 0.0, 1.0); }");
        assert_eq!(e, Ok(Eligible::default()));
    }

    #[test]
    fn each_blocker_is_named() {
        let cases = [
            (
                "varying vec2 uv; void main() { if (uv.x > 0.5) discard; gl_FragColor = vec4(1.0); }",
                Ineligible::Discards,
            ),
            (
                "void main() { gl_FragColor = vec4(1.0); gl_FragDepth = 0.5; }",
                Ineligible::WritesDepth,
            ),
            (
                "varying vec2 uv; void main() { gl_FragColor = vec4(dFdx(uv.x)); }",
                Ineligible::Derivatives,
            ),
            (
                "varying vec2 uv; void main() { gl_FragColor = vec4(fwidth(uv.y)); }",
                Ineligible::Derivatives,
            ),
            (
                "void main() { gl_FragColor = vec4(gl_FragCoord.x * 0.01); }",
                Ineligible::FragCoordXy,
            ),
            (
                "void main() { gl_FragColor = vec4(gl_FragCoord.y * 0.01); }",
                Ineligible::FragCoordXy,
            ),
        ];
        for (fs, want) in cases {
            assert_eq!(check(fs), Err(want), "{fs}");
        }
    }

    #[test]
    fn implicit_lod_lookups_name_their_samplers() {
        let fs = "uniform sampler2D a, b, c; varying vec2 uv; void main() { \
                  gl_FragColor = texture2D(c, uv) + texture2D(a, uv, 1.0); }";
        let v = compile(Stage::Vertex, &[VS]);
        let f = compile(Stage::Fragment, &[fs]);
        let p = link(&[&v, &f], &LinkOptions::default()).unwrap();
        let e = coarse_shading(&p).unwrap();
        let names: Vec<&str> = e
            .lod_samplers
            .iter()
            .map(|&s| p.fragment.samplers[s as usize].name.as_str())
            .collect();
        let mut names = names;
        names.sort();
        assert_eq!(names, ["a", "c"]);
    }
}
