//! Shared test harness: builds programs from IR modules, runs the JIT kernels under the FTZ
//! guard, and runs the reference interpreter on the same inputs.
#![allow(dead_code)] // each test binary uses a different part of the harness

pub mod diff;

use std::sync::Arc;

use tessera_glsl::interp::{self, Env, LaneResult, Limits, Quad, Scalar};
use tessera_glsl::ir::*;
use tessera_glsl::Program;
use tessera_jit::sample::{
    BoundTexture, CompareFunc, Filter, Image, SamplerState, TexTarget, TexelData, Texture, Wrap,
};
use tessera_jit::{CompiledProgram, Jit, JitOptions, SamplerTable};
use tessera_raster::abi::{FragPrim, FragQuad, KernelEnv, Plane, ThreadCtx, VertexBatch};
use tessera_raster::fpenv::FtzGuard;

/// A JIT with the verifier on.
pub fn jit_with(opts: JitOptions) -> Jit {
    Jit::new(JitOptions {
        verify: true,
        ..opts
    })
    .expect("JIT for this CPU")
}

pub fn jit() -> Jit {
    jit_with(JitOptions::default())
}

/// An empty `main` for the other stage of a single-stage test.
pub fn empty_module(stage: Stage, uniforms: &[UniformEntry]) -> Module {
    Module {
        stage,
        functions: vec![Function {
            name: "main()".into(),
            params: vec![],
            outs: vec![],
            locals: vec![].into(),
            insts: vec![].into(),
            body: Block::default(),
        }]
        .into(),
        entry: FuncId(0),
        globals: vec![].into(),
        inputs: vec![],
        outputs: vec![],
        uniforms: uniforms.to_vec(),
        samplers: vec![],
    }
}

/// Uniform block words `module` reads.
pub fn block_words(m: &Module) -> u32 {
    m.uniforms
        .iter()
        .map(|u| u.offset + u.components * u.array_len)
        .max()
        .unwrap_or(0)
        .next_multiple_of(4)
}

/// A program whose `stage` is `m` and whose other stage is empty.
pub fn program_of(m: Module) -> Program {
    let other = empty_module(
        if m.stage == Stage::Vertex {
            Stage::Fragment
        } else {
            Stage::Vertex
        },
        &m.uniforms,
    );
    let words = block_words(&m);
    let n_out = m.outputs.len() as u32;
    let uniforms = m.uniforms.clone();
    let (vertex, fragment) = if m.stage == Stage::Vertex {
        (m, other)
    } else {
        (other, m)
    };
    let color_outputs = if fragment.outputs.is_empty() {
        0
    } else {
        n_out.div_ceil(4).max(1)
    };
    Program {
        vertex,
        fragment,
        uniforms,
        block_words: words,
        active_uniforms: vec![],
        attributes: vec![],
        varyings: vec![],
        position_slot: 0,
        point_size_slot: None,
        clip_vertex_slot: None,
        frag_depth_slot: None,
        discards: true,
        initial_block: vec![0; words as usize],
        color_outputs,
        broadcast_color: true,
        info_log: String::new(),
    }
}

/// Textures for irgen's four samplers: 2D RGBA8 with a full mip chain, a 2D depth texture
/// with LEQUAL comparison, a 3D RGBA32F texture and an RGBA8 cube map.
pub fn test_table(p: &CompiledProgram) -> SamplerTable {
    let rgba8 = |w: u32, h: u32, d: u32, seed: u32| Image {
        width: w,
        height: h,
        depth: d,
        data: TexelData::Rgba8(
            (0..w * h * d)
                .map(|i| {
                    let v = i.wrapping_mul(2654435761).wrapping_add(seed);
                    [
                        (v >> 3) as u8,
                        (v >> 11) as u8,
                        (v >> 19) as u8,
                        ((v >> 27) as u8).wrapping_mul(16),
                    ]
                })
                .collect(),
        ),
    };
    let mips: Vec<Image> = (0..4).map(|l| rgba8(8 >> l, 8 >> l, 1, l)).collect();
    let tex2d = Arc::new(Texture::new(TexTarget::D2, mips).expect("2D"));
    let depth = Arc::new(
        Texture::new(
            TexTarget::D2,
            vec![Image {
                width: 4,
                height: 4,
                depth: 1,
                data: TexelData::Depth((0..16).map(|i| i as f32 / 15.0).collect()),
            }],
        )
        .expect("depth"),
    );
    let tex3d = Arc::new(
        Texture::new(
            TexTarget::D3,
            vec![Image {
                width: 4,
                height: 4,
                depth: 4,
                data: TexelData::Rgba32F(
                    (0..64)
                        .map(|i| [i as f32 / 64.0, 1.0 - i as f32 / 64.0, 0.25, 1.0])
                        .collect(),
                ),
            }],
        )
        .expect("3D"),
    );
    let cube = Arc::new(
        Texture::new(
            TexTarget::Cube,
            vec![rgba8(4, 4, 6, 7), rgba8(2, 2, 6, 9), rgba8(1, 1, 6, 11)],
        )
        .expect("cube"),
    );
    SamplerTable::new(p.samplers(), |u| {
        let (t, st) = match (u.dim, u.shadow) {
            (TexDim::D2, false) => (
                &tex2d,
                SamplerState {
                    min_filter: Filter::LinearMipmapLinear,
                    ..SamplerState::default()
                },
            ),
            (TexDim::D2, true) => (
                &depth,
                SamplerState {
                    min_filter: Filter::Linear,
                    wrap: [Wrap::ClampToEdge; 3],
                    compare: Some(CompareFunc::LEqual),
                    ..SamplerState::default()
                },
            ),
            (TexDim::D3, _) => (
                &tex3d,
                SamplerState {
                    min_filter: Filter::Linear,
                    wrap: [Wrap::MirroredRepeat, Wrap::Clamp, Wrap::ClampToBorder],
                    border: [0.5, 0.25, 0.125, 1.0],
                    ..SamplerState::default()
                },
            ),
            (TexDim::Cube, _) => (
                &cube,
                SamplerState {
                    min_filter: Filter::NearestMipmapNearest,
                    mag_filter: Filter::Nearest,
                    ..SamplerState::default()
                },
            ),
            _ => return None,
        };
        Some(BoundTexture::new(Arc::clone(t), st))
    })
}

/// A result as the raw bits a kernel stores: floats and ints as themselves, a bool (only
/// generated programs put one in an output slot) as the kernels' all-ones mask.
fn bits_of(s: &Scalar<f32>) -> u32 {
    match s {
        Scalar::Float(f) => f.to_bits(),
        Scalar::Int(i) => *i as u32,
        Scalar::Bool(b) => {
            if *b {
                u32::MAX
            } else {
                0
            }
        }
    }
}

/// Same result: bit equality, every NaN equal to every NaN.
pub fn same_bits(a: u32, b: u32) -> bool {
    a == b || (f32::from_bits(a).is_nan() && f32::from_bits(b).is_nan())
}

/// One fragment-kernel call's inputs: planes per input slot (w = 1, so values are exact),
/// the block position, coverage and facing.
#[derive(Clone, Debug)]
pub struct FragCase {
    pub x: i32,
    pub y: i32,
    pub mask: u32,
    pub front: bool,
    pub planes: Vec<Plane>,
    pub point: [Plane; 2],
}

/// Runs the fragment kernel under FTZ/DAZ: (quad out, status).
pub fn run_fragment(
    p: &CompiledProgram,
    uniforms: &[u32],
    table: Option<&SamplerTable>,
    c: &FragCase,
) -> (FragQuad, u32) {
    run_fragment_mode(p, uniforms, table, c, true)
}

/// Runs the fragment kernel, with FTZ/DAZ (as the rasterizer does) or with the default MXCSR
/// (to tell a flushed denormal from a miscompile).
pub fn run_fragment_mode(
    p: &CompiledProgram,
    uniforms: &[u32],
    table: Option<&SamplerTable>,
    c: &FragCase,
    ftz: bool,
) -> (FragQuad, u32) {
    let block: Vec<f32> = uniforms.iter().map(|&w| f32::from_bits(w)).collect();
    let mut derived = Vec::new();
    p.prepare(&block, &mut derived).expect("prepare");
    let env = KernelEnv {
        uniforms: block.as_ptr(),
        derived: derived.as_ptr(),
        samplers: table.map_or(std::ptr::null(), |t| t.as_ptr()),
    };
    let mut tc = ThreadCtx {
        loop_budget: 1 << 20,
        status: 0,
        reserved: 0,
    };
    let prim = FragPrim {
        ref_x: c.x,
        ref_y: c.y,
        w_plane: Plane::constant(1.0),
        z_plane: Plane::constant(0.5),
        point_coord: c.point,
        inputs: c.planes.as_ptr(),
        n_inputs: c.planes.len() as u32,
        front_facing: c.front as u32,
    };
    let mut quad = FragQuad {
        x: c.x,
        y: c.y,
        mask: c.mask,
        ..FragQuad::default()
    };
    let _ftz = ftz.then(FtzGuard::new);
    // SAFETY: the environment, context, primitive and quad are live and sized for the program
    // (`planes` has one plane per fragment input).
    unsafe { (p.fragment)(&env, &mut tc, &prim, &mut quad) };
    (quad, tc.status)
}

/// The interpreter's quads for kernel lanes {0,1,4,5} and {2,3,6,7}.
pub fn interp_quads(c: &FragCase) -> [Quad; 2] {
    [0, 1].map(|qi| {
        let lanes = [0usize, 1, 4, 5].map(|l| l + 2 * qi);
        let inputs = lanes.map(|l| {
            let (fx, fy) = ((l & 3) as f32, (l >> 2) as f32);
            c.planes.iter().map(|p| p.at(fx, fy)).collect::<Vec<f32>>()
        });
        let mut q = Quad::new((c.x + 2 * qi as i32) as f32, c.y as f32, inputs);
        q.front_facing = c.front;
        q.coverage = lanes
            .iter()
            .enumerate()
            .fold(0u8, |m, (i, &l)| m | (((c.mask >> l) & 1) as u8) << i);
        for (i, &l) in lanes.iter().enumerate() {
            let (fx, fy) = ((l & 3) as f32, (l >> 2) as f32);
            q.point_coord[i] = [c.point[0].at(fx, fy), c.point[1].at(fx, fy)];
        }
        q
    })
}

/// Runs the interpreter on both quads; `None` if it stopped (loop limit).
pub fn interp_fragment(
    m: &Module,
    uniforms: &[u32],
    sampler: &dyn interp::Sampler,
    c: &FragCase,
) -> Option<[LaneResult<f32>; 8]> {
    let env = Env {
        uniforms,
        sampler,
        limits: Limits::default(),
    };
    let qs = interp_quads(c);
    let a = interp::run_quad::<f32>(m, &env, &qs[0]).ok()?;
    let b = interp::run_quad::<f32>(m, &env, &qs[1]).ok()?;
    let [a0, a1, a2, a3] = a;
    let [b0, b1, b2, b3] = b;
    Some([a0, a1, b0, b1, a2, a3, b2, b3])
}

/// Compares a kernel call with the interpreter lane by lane; `Err` describes the first
/// mismatch.
pub fn compare_fragment(quad: &FragQuad, expect: &[LaneResult<f32>; 8]) -> Result<(), String> {
    compare_fragment_depth(quad, expect, None)
}

/// [`compare_fragment`] for a program whose output slot `depth_slot` is `gl_FragDepth`,
/// which the kernel writes to `quad.depth`.
pub fn compare_fragment_depth(
    quad: &FragQuad,
    expect: &[LaneResult<f32>; 8],
    depth_slot: Option<u32>,
) -> Result<(), String> {
    for (l, e) in expect.iter().enumerate() {
        let alive = quad.mask >> l & 1 == 1;
        match e {
            LaneResult::Helper | LaneResult::Discarded => {
                if alive {
                    return Err(format!(
                        "lane {l}: JIT kept a lane the interpreter has as {e:?}"
                    ));
                }
            }
            LaneResult::Shaded(outs) => {
                if !alive {
                    return Err(format!(
                        "lane {l}: JIT discarded a lane the interpreter shaded"
                    ));
                }
                for (k, o) in outs.iter().enumerate() {
                    let got = if depth_slot == Some(k as u32) {
                        quad.depth[l].to_bits()
                    } else {
                        quad.color[k][l].to_bits()
                    };
                    if !same_bits(got, bits_of(o)) {
                        return Err(format!(
                            "lane {l} output {k}: JIT {:e} ({got:#x}), interpreter {o:?}",
                            f32::from_bits(got)
                        ));
                    }
                }
            }
        }
    }
    Ok(())
}

/// Runs the vertex kernel on `verts` (one input vector per vertex) under FTZ/DAZ; returns the
/// output slots per vertex and the status.
pub fn run_vertex(
    p: &CompiledProgram,
    n_in: usize,
    n_out: usize,
    uniforms: &[u32],
    table: Option<&SamplerTable>,
    verts: &[Vec<f32>],
) -> (Vec<Vec<f32>>, u32) {
    run_vertex_mode(p, n_in, n_out, uniforms, table, verts, true)
}

/// `run_vertex` with or without FTZ/DAZ.
pub fn run_vertex_mode(
    p: &CompiledProgram,
    n_in: usize,
    n_out: usize,
    uniforms: &[u32],
    table: Option<&SamplerTable>,
    verts: &[Vec<f32>],
    ftz: bool,
) -> (Vec<Vec<f32>>, u32) {
    let block: Vec<f32> = uniforms.iter().map(|&w| f32::from_bits(w)).collect();
    let mut derived = Vec::new();
    p.prepare(&block, &mut derived).expect("prepare");
    let groups = verts.len().div_ceil(8);
    let mut input = vec![0.0f32; groups * n_in * 8];
    for (v, vals) in verts.iter().enumerate() {
        for (s, &x) in vals.iter().enumerate() {
            input[(v / 8) * n_in * 8 + s * 8 + v % 8] = x;
        }
    }
    let mut output = vec![0.0f32; groups * n_out * 8];
    let batch = VertexBatch {
        inputs: input.as_ptr(),
        outputs: output.as_mut_ptr(),
        count: groups as u32,
        in_stride: (n_in * 8) as u32,
        out_stride: (n_out * 8) as u32,
        reserved: 0,
    };
    let env = KernelEnv {
        uniforms: block.as_ptr(),
        derived: derived.as_ptr(),
        samplers: table.map_or(std::ptr::null(), |t| t.as_ptr()),
    };
    let mut tc = ThreadCtx {
        loop_budget: 1 << 40,
        status: 0,
        reserved: 0,
    };
    let _ftz = ftz.then(FtzGuard::new);
    // SAFETY: the batch's buffers hold `groups` groups of the declared strides.
    unsafe { (p.vertex)(&env, &mut tc, &batch) };
    let outs = (0..verts.len())
        .map(|v| {
            (0..n_out)
                .map(|s| output[(v / 8) * n_out * 8 + s * 8 + v % 8])
                .collect()
        })
        .collect();
    (outs, tc.status)
}

/// Interpreter outputs of one vertex as raw bits.
pub fn interp_vertex(
    m: &Module,
    uniforms: &[u32],
    sampler: &dyn interp::Sampler,
    inputs: &[f32],
) -> Option<Vec<u32>> {
    let env = Env {
        uniforms,
        sampler,
        limits: Limits::default(),
    };
    interp::run_vertex::<f32>(m, &env, inputs)
        .ok()
        .map(|o| o.iter().map(bits_of).collect())
}
