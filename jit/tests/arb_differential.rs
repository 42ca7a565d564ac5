//! Differential tests of ARB assembly programs (`!!ARBvp1.0`, `!!ARBfp1.0`): each program is
//! translated by `tessera_glsl::arb`, compiled and linked like an application's GLSL, and its
//! stage's kernel is compared with the reference interpreter running the same module, per lane
//! and bit for bit, on random uniforms (the program's parameters and the GL state it binds)
//! and inputs, as `differential.rs` compares generated modules. The transcendental
//! instructions are replaced by exact operations of the same type for the comparison (their
//! errors are measured in `transcendentals.rs`).
//!
//! The programs: the bundled ones below, which use every instruction of both languages, and,
//! when piglit is installed, every `[vertex program]` and `[fragment program]` section of its
//! `arb_vertex_program`, `arb_fragment_program` and `arb_fragment_program_shadow` tests.

mod common;

use std::path::Path;

use common::diff::{check_stage, exact_only, Checked};
use common::*;
use tessera_glsl::arb::{translate, Target};
use tessera_glsl::{LinkOptions, Program, Stage};
use tessera_jit::Jit;
use tessera_testkit::Rng;

/// Every vertex-program instruction, `ARL` with relative addressing, swizzles, negation,
/// write masks, parameters, state bindings and several outputs.
const VP_ALL: &str = "!!ARBvp1.0
ADDRESS a;
TEMP t, u, v;
PARAM c[4] = { program.local[0..3] };
PARAM mvp[4] = { state.matrix.mvp };
ATTRIB p = vertex.position;
ATTRIB n = vertex.normal;
ATTRIB g = vertex.attrib[6];
DP4 result.position.x, mvp[0], p;
DP4 result.position.y, mvp[1], p;
DP4 result.position.z, mvp[2], p;
DP4 result.position.w, mvp[3], p;
ARL a.x, g.x;
ADD t, c[a.x + 1], -n;
MUL u, t.xyzx, g.wzyx;
MAD v, t, u, c[0];
DP3 t.x, v, u;
DPH t.y, v, u;
DST t, v, u;
XPD u.xyz, v, t;
MIN v, t, u;
MAX u, v, -t;
SGE t.xz, u, v;
SLT t.yw, u, v;
ABS v, -u;
SUB u, v, t.wzyx;
FLR t, u;
FRC v, u;
RCP t.w, v.y;
RSQ t.z, v.x;
EX2 u.x, t.w;
LG2 u.y, t.z;
POW u.z, u.x, u.y;
EXP v, u.z;
LOG t, v.w;
LIT u, t;
SWZ v, u, -x, 1, 0, w;
MOV result.color, v;
MOV result.color.secondary, u;
MOV result.texcoord[0], t;
MOV result.texcoord[2], c[3];
MOV result.fogcoord.x, t.w;
MOV result.pointsize.x, u.y;
END
";

/// Every fragment-program instruction but the texture ones, `_SAT`, `KIL` and the fog and
/// depth outputs.
const FP_ALU: &str = "!!ARBfp1.0
OPTION ARB_precision_hint_nicest;
TEMP t, u, v;
PARAM c = program.local[1];
PARAM e = program.env[2];
ATTRIB col = fragment.color;
ATTRIB tc = fragment.texcoord[0];
ADD t, col, -tc;
MUL u, t, c;
MAD_SAT v, u, e, t;
CMP t, u, v, c;
LRP u, v, t, e;
DP3 t.x, u, v;
DP4 t.y, u, v;
DPH t.z, u, v;
DST v, t, u;
XPD u.xyz, t, v;
MIN t, u, v;
MAX v, t, -u;
SGE t.xy, u, v;
SLT t.zw, u, v;
ABS u, -v;
SUB v, u, t;
FLR t, v;
FRC u, v;
RCP t.x, u.z;
RSQ t.y, u.w;
EX2 v.x, t.x;
LG2 v.y, t.y;
POW v.z, v.x, v.y;
SIN u.x, v.z;
COS u.y, v.z;
SCS u.zw, v.x;
LIT t, u;
SWZ v, t, 1, -y, 0, z;
KIL v;
MOV_SAT result.color, t;
MOV result.depth.z, u.x;
END
";

/// The texture instructions on every target, with and without the projective divide and
/// the bias.
const FP_TEX: &str = "!!ARBfp1.0
TEMP t, u, v;
ATTRIB tc = fragment.texcoord[0];
ATTRIB tc1 = fragment.texcoord[1];
TEX t, tc, texture[0], 2D;
TXP u, tc1, texture[0], 2D;
TXB v, tc, texture[0], 2D;
ADD t, t, u;
TEX u, tc1, texture[1], 3D;
ADD t, t, u;
TEX u, tc, texture[2], CUBE;
ADD t, t, u;
TEX u, tc, texture[3], 1D;
ADD t, t, u;
TEX u, tc, texture[4], RECT;
MAD result.color, t, v, u;
END
";

/// `ARB_fragment_program_shadow`.
const FP_SHADOW: &str = "!!ARBfp1.0
OPTION ARB_fragment_program_shadow;
TEMP t;
TEX t, fragment.texcoord[0], texture[1], SHADOW2D;
TXP result.color, fragment.texcoord[1], texture[1], SHADOW2D;
END
";

/// The other stage: a fragment shader reading what a vertex program writes, or a vertex
/// shader writing every varying a fragment program can read.
fn other_stage(target: Target) -> (Stage, String) {
    match target {
        Target::Vertex => (
            Stage::Fragment,
            "void main() { gl_FragColor = gl_Color + gl_SecondaryColor + gl_TexCoord[0] \
             + gl_TexCoord[2] + vec4(gl_FogFragCoord); }"
                .into(),
        ),
        Target::Fragment => {
            let mut s = String::from(
                "void main() { gl_Position = ftransform(); gl_FrontColor = gl_Color; \
                 gl_FrontSecondaryColor = gl_SecondaryColor; gl_FogFragCoord = gl_FogCoord;",
            );
            for i in 0..8 {
                s.push_str(&format!(" gl_TexCoord[{i}] = gl_MultiTexCoord{i};"));
            }
            s.push_str(" }");
            (Stage::Vertex, s)
        }
    }
}

/// The stage a program of `target` runs in.
fn stage_of(target: Target) -> Stage {
    match target {
        Target::Vertex => Stage::Vertex,
        Target::Fragment => Stage::Fragment,
    }
}

/// `source` translated, compiled with the other stage and linked, its module made exact.
fn link_arb(jit: &Jit, target: Target, source: &str) -> Result<Program, String> {
    let tr = translate(target, source).map_err(|e| format!("translation: {e:?}"))?;
    let stage = stage_of(target);
    let (other, other_src) = other_stage(target);
    let a = tessera_glsl::compile(stage, &[&tr.glsl]);
    let b = tessera_glsl::compile(other, &[&other_src]);
    for s in [&a, &b] {
        if !s.ok {
            return Err(format!("compile: {}\n{}", s.info_log, tr.glsl));
        }
    }
    let mut p = tessera_glsl::link(
        &[&a, &b],
        &LinkOptions {
            attrib_bindings: tr.attrib_bindings.clone(),
            ..LinkOptions::default()
        },
    )?;
    let fused = jit.fuses_multiply_add();
    match stage {
        Stage::Vertex => exact_only(&mut p.vertex, fused),
        Stage::Fragment => exact_only(&mut p.fragment, fused),
    }
    Ok(p)
}

/// Checks `source` on `seeds` random inputs.
fn check(jit: &Jit, target: Target, source: &str, name: &str, seeds: u64) -> Checked {
    let p = link_arb(jit, target, source).unwrap_or_else(|e| panic!("{name}: {e}"));
    let stage = stage_of(target);
    let mut total = Checked::default();
    for seed in 0..seeds {
        let label = format!("{name} seed {seed}");
        let c = check_stage(jit, &p, stage, &mut Rng::new(seed), 4, &label)
            .unwrap_or_else(|e| panic!("{e}"));
        total.lanes += c.lanes;
        total.flushed += c.flushed;
    }
    total
}

#[test]
fn bundled_programs_match_interpreter() {
    let jit = jit();
    for (name, target, src) in [
        ("vp_all", Target::Vertex, VP_ALL),
        ("fp_alu", Target::Fragment, FP_ALU),
        ("fp_tex", Target::Fragment, FP_TEX),
        ("fp_shadow", Target::Fragment, FP_SHADOW),
    ] {
        let c = check(&jit, target, src, name, 32);
        // Under 1 % of lanes may differ only by a flushed denormal.
        assert!(c.lanes >= 500, "{name}: {} lanes compared", c.lanes);
        assert!(c.flushed * 100 < c.lanes, "{name}: {c:?}");
    }
}

/// The sections of `text` headed `[vertex program]` or `[fragment program]`.
fn sections(text: &str) -> Vec<(Target, String)> {
    let mut out = Vec::new();
    let mut cur: Option<(Target, String)> = None;
    for line in text.lines() {
        if line.starts_with('[') {
            out.extend(cur.take());
            cur = match line.trim() {
                "[vertex program]" => Some((Target::Vertex, String::new())),
                "[fragment program]" => Some((Target::Fragment, String::new())),
                _ => None,
            };
        } else if let Some((_, s)) = &mut cur {
            s.push_str(line);
            s.push('\n');
        }
    }
    out.extend(cur);
    out
}

#[test]
fn piglit_programs_match_interpreter() {
    let Some(root) = tessera_testkit::piglit_dir() else {
        eprintln!("piglit is not installed: nothing to compare");
        return;
    };
    let jit = jit();
    let mut programs = 0;
    let mut lanes = 0;
    for set in [
        "arb_vertex_program",
        "arb_fragment_program",
        "arb_fragment_program_shadow",
    ] {
        let dir = root.join("tests/spec").join(set);
        let mut files: Vec<_> = std::fs::read_dir(&dir)
            .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
            .filter_map(|e| e.ok().map(|e| e.path()))
            .filter(|p| p.extension().is_some_and(|x| x == "shader_test"))
            .collect();
        files.sort();
        for f in &files {
            let text = std::fs::read_to_string(f).unwrap_or_else(|e| panic!("{e}"));
            for (i, (target, src)) in sections(&text).into_iter().enumerate() {
                let name = format!("{} #{i}", rel(f, &root));
                // A program the translator refuses is a load error piglit expects (or an
                // unsupported binding the runner reports); the JIT has nothing to run.
                if translate(target, &src).is_err() {
                    continue;
                }
                lanes += check(&jit, target, &src, &name, 4).lanes;
                programs += 1;
            }
        }
    }
    println!("{programs} piglit ARB programs, {lanes} lanes and vertices compared");
    // 72 programs of the 87 files translate (the others test load errors).
    assert!(programs >= 70, "only {programs} ARB programs found");
}

fn rel(f: &Path, root: &Path) -> String {
    f.strip_prefix(root).unwrap_or(f).display().to_string()
}
