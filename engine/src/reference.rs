//! Reference shading ([`Context::set_reference_shading`]): the same draw path, rasterizer and
//! texture sampler, with the JIT's kernels replaced by kernels that run the program on the
//! reference interpreter (`tessera_glsl::interp`) in **f64**. Images drawn this way are the
//! yardstick of the precision tiers (`docs/accuracy.md`): they differ from a JIT image only
//! by the shader arithmetic, and by nothing the two paths share (rasterization, interpolation
//! of the varyings in f32, texture filtering, the framebuffer conversion).
//!
//! About 100x slower than the JIT (the interpreter evaluates instruction by instruction), so
//! it is for small images; it is never on the normal draw path.
//!
//! The kernels honour the kernel ABI of `docs/kernel-abi.md`: the vertex kernel reads the
//! batch's input slots and writes every output slot, the fragment kernel evaluates the two
//! 2x2 quads of a 4x2 block in lockstep (helpers included, for derivatives) and writes the
//! colour outputs, `gl_FragDepth` and the surviving mask. `KernelEnv::derived` carries a
//! `RefEnv` instead of the JIT's prologue values.

use tessera_glsl::interp::{self, Env, LaneResult, Limits, Quad, Scalar};
use tessera_glsl::Program;
use tessera_jit::sample::SamplerTable;
use tessera_raster::abi::{
    FragPrim, FragQuad, KernelEnv, ThreadCtx, VertexBatch, LANES, MAX_COLOR_OUTPUTS,
    STATUS_LOOP_LIMIT,
};

use crate::context::Context;

/// What the reference kernels read, reached through `KernelEnv::derived`.
pub(crate) struct RefEnv<'a> {
    /// The program being drawn.
    pub program: &'a Program,
    /// Its uniform block as raw words.
    pub words: Vec<u32>,
    /// The draw's sampler table (vertex stage's samplers first).
    pub samplers: &'a SamplerTable,
}

impl Context {
    /// Switches draws to reference shading (`true`): the program runs on the reference
    /// interpreter in f64 instead of the JIT's kernels, about 100x slower. Meant for accuracy
    /// measurement on small images (see [`crate::reference`]).
    pub fn set_reference_shading(&mut self, on: bool) {
        self.output.reference = on;
    }

    /// Whether draws use reference shading.
    pub fn reference_shading(&self) -> bool {
        self.output.reference
    }
}

fn float(s: &Scalar<f64>) -> f32 {
    match *s {
        Scalar::Float(x) => x as f32,
        Scalar::Int(i) => i as f32,
        Scalar::Bool(b) => f32::from(u8::from(b)),
    }
}

/// The reference vertex kernel.
///
/// # Safety
/// `env.derived` must point to a live [`RefEnv`] of the program whose slot counts the batch
/// was laid out for; `batch` as in the kernel ABI.
pub(crate) unsafe extern "C" fn vertex(
    env: *const KernelEnv,
    tc: *mut ThreadCtx,
    batch: *const VertexBatch,
) {
    // SAFETY: forwarded to the caller.
    let (r, tc, b) = unsafe { (&*((*env).derived as *const RefEnv), &mut *tc, &*batch) };
    let m = &r.program.vertex;
    let sampler = r.samplers.for_stage(0);
    let ienv = Env {
        uniforms: &r.words,
        sampler: &sampler,
        limits: Limits::default(),
    };
    let (n_in, n_out) = (m.inputs.len(), m.outputs.len());
    let mut inputs = vec![0.0f32; n_in];
    for g in 0..b.count as usize {
        for l in 0..LANES {
            for (s, v) in inputs.iter_mut().enumerate() {
                // SAFETY: the batch holds `count` groups of `in_stride` floats with at
                // least `n_in` slots of 8 lanes each (the ABI).
                *v = unsafe { *b.inputs.add(g * b.in_stride as usize + s * LANES + l) };
            }
            let outs = match interp::run_vertex::<f64>(m, &ienv, &inputs) {
                Ok(o) => o,
                Err(_) => {
                    tc.status |= STATUS_LOOP_LIMIT;
                    return;
                }
            };
            for (s, o) in outs.iter().take(n_out).enumerate() {
                // SAFETY: as above, for the outputs.
                unsafe { *b.outputs.add(g * b.out_stride as usize + s * LANES + l) = float(o) };
            }
        }
    }
}

/// The reference fragment kernel.
///
/// # Safety
/// As for [`vertex`]; `prim` and `quad` as in the kernel ABI.
pub(crate) unsafe extern "C" fn fragment(
    env: *const KernelEnv,
    tc: *mut ThreadCtx,
    prim: *const FragPrim,
    quad: *mut FragQuad,
) {
    // SAFETY: forwarded to the caller.
    let (r, tc, prim, fq) = unsafe {
        (
            &*((*env).derived as *const RefEnv),
            &mut *tc,
            &*prim,
            &mut *quad,
        )
    };
    let p = r.program;
    let m = &p.fragment;
    let sampler = r.samplers.for_stage(p.vertex.samplers.len());
    let ienv = Env {
        uniforms: &r.words,
        sampler: &sampler,
        limits: Limits::default(),
    };
    // SAFETY: the primitive has at least as many planes as the module reads (the ABI).
    let planes = unsafe { std::slice::from_raw_parts(prim.inputs, m.inputs.len()) };
    let colors = 4 * p.color_outputs.min(MAX_COLOR_OUTPUTS as u32) as usize;
    let mut alive = 0u32;
    for half in 0..2usize {
        // Quad lane q is kernel lane {0, 1, 4, 5}[q] + 2 * half (docs/kernel-abi.md).
        let lanes = [0usize, 1, 4, 5].map(|l| l + 2 * half);
        let at = |l: usize| {
            let (px, py) = (fq.x + (l & 3) as i32, fq.y + (l >> 2) as i32);
            ((px - prim.ref_x) as f32, (py - prim.ref_y) as f32, px, py)
        };
        let mut inputs: [Vec<f32>; 4] = Default::default();
        let mut frag_coord = [[0.0f32; 4]; 4];
        let mut point_coord = [[0.0f32; 2]; 4];
        let mut coverage = 0u8;
        for (q, &l) in lanes.iter().enumerate() {
            let (fx, fy, px, py) = at(l);
            let w = prim.w_plane.at(fx, fy);
            let inv_w = 1.0 / w;
            inputs[q] = planes.iter().map(|pl| pl.at(fx, fy) * inv_w).collect();
            frag_coord[q] = [px as f32 + 0.5, py as f32 + 0.5, prim.z_plane.at(fx, fy), w];
            point_coord[q] = [
                prim.point_coord[0].at(fx, fy),
                prim.point_coord[1].at(fx, fy),
            ];
            if fq.mask & (1 << l) != 0 {
                coverage |= 1 << q;
            }
        }
        if coverage == 0 {
            continue;
        }
        let quad = Quad {
            inputs,
            frag_coord,
            point_coord,
            front_facing: prim.front_facing != 0,
            coverage,
        };
        let results = match interp::run_quad::<f64>(m, &ienv, &quad) {
            Ok(r) => r,
            Err(_) => {
                tc.status |= STATUS_LOOP_LIMIT;
                fq.mask = 0;
                return;
            }
        };
        for (res, &l) in results.iter().zip(&lanes) {
            let LaneResult::Shaded(outs) = res else {
                continue;
            };
            alive |= 1 << l;
            for (s, o) in outs.iter().enumerate() {
                if Some(s as u32) == p.frag_depth_slot {
                    fq.depth[l] = float(o);
                } else if s < colors {
                    fq.color[s][l] = float(o);
                }
            }
        }
    }
    fq.mask &= alive;
}
