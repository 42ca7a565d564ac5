//! Kernels written in Rust and a small scene builder shared by the integration tests.
#![allow(dead_code)]

use std::ptr;
use tessera_raster::abi::{
    FragPrim, FragQuad, KernelEnv, ThreadCtx, VertexBatch, LANES, STATUS_LOOP_LIMIT,
};
use tessera_raster::kernel::{block_input, block_plane};
use tessera_raster::pipeline_state::{BlendEquation, BlendFactor, BlendState, PrimitiveMode, Rect};
use tessera_raster::{
    ColorFormat, DepthFormat, Draw, DrawError, DrawStats, Elements, FragInput, FragmentKernel,
    Framebuffer, Program, RasterState, Renderer, VertexKernel, VertexOutputs,
};

/// Vertex kernel: output slot s = input slot s (missing inputs give 0).
pub unsafe extern "C" fn vs_passthrough(
    _env: *const KernelEnv,
    _tc: *mut ThreadCtx,
    batch: *const VertexBatch,
) {
    let b = unsafe { &*batch };
    let (n_in, n_out) = (b.in_stride as usize / LANES, b.out_stride as usize / LANES);
    for g in 0..b.count as usize {
        for s in 0..n_out {
            for l in 0..LANES {
                let v = if s < n_in {
                    unsafe { *b.inputs.add(g * b.in_stride as usize + s * LANES + l) }
                } else {
                    0.0
                };
                unsafe { *b.outputs.add(g * b.out_stride as usize + s * LANES + l) = v };
            }
        }
    }
}

/// Vertex kernel that reports an exhausted loop budget.
pub unsafe extern "C" fn vs_loop_forever(
    _env: *const KernelEnv,
    tc: *mut ThreadCtx,
    batch: *const VertexBatch,
) {
    unsafe { vs_passthrough(_env, tc, batch) };
    unsafe { (*tc).status |= STATUS_LOOP_LIMIT };
}

/// Fragment kernel: colour 0 = (inputs 0..4 perspective-correct, zero-filled).
pub unsafe extern "C" fn fs_inputs(
    _env: *const KernelEnv,
    _tc: *mut ThreadCtx,
    prim: *const FragPrim,
    quad: *mut FragQuad,
) {
    let (p, q) = unsafe { (&*prim, &mut *quad) };
    for k in 0..4 {
        q.color[k] = unsafe { block_input(p, q, k) };
    }
    if p.n_inputs < 4 {
        q.color[3] = [1.0; LANES];
    }
}

/// Fragment kernel: colour 0 = uniforms[0..4] (a constant colour).
pub unsafe extern "C" fn fs_uniform(
    env: *const KernelEnv,
    _tc: *mut ThreadCtx,
    _prim: *const FragPrim,
    quad: *mut FragQuad,
) {
    let (e, q) = unsafe { (&*env, &mut *quad) };
    for k in 0..4 {
        q.color[k] = [unsafe { *e.uniforms.add(k) }; LANES];
    }
}

/// Fragment kernel: colour 0 = (gl_FragCoord.z, 1/w, front_facing, 1).
pub unsafe extern "C" fn fs_fragcoord(
    _env: *const KernelEnv,
    _tc: *mut ThreadCtx,
    prim: *const FragPrim,
    quad: *mut FragQuad,
) {
    let (p, q) = unsafe { (&*prim, &mut *quad) };
    q.color[0] = block_plane(&p.z_plane, p, q.x, q.y);
    q.color[1] = block_plane(&p.w_plane, p, q.x, q.y);
    q.color[2] = [p.front_facing as f32; LANES];
    q.color[3] = [1.0; LANES];
}

/// Fragment kernel: colour 0 = (gl_PointCoord.s, .t, 0, 1).
pub unsafe extern "C" fn fs_pointcoord(
    _env: *const KernelEnv,
    _tc: *mut ThreadCtx,
    prim: *const FragPrim,
    quad: *mut FragQuad,
) {
    let (p, q) = unsafe { (&*prim, &mut *quad) };
    q.color[0] = block_plane(&p.point_coord[0], p, q.x, q.y);
    q.color[1] = block_plane(&p.point_coord[1], p, q.x, q.y);
    q.color[2] = [0.0; LANES];
    q.color[3] = [1.0; LANES];
}

/// Fragment kernel: discards lanes whose input 0 is below 0.5; colour = inputs.
pub unsafe extern "C" fn fs_discard(
    env: *const KernelEnv,
    tc: *mut ThreadCtx,
    prim: *const FragPrim,
    quad: *mut FragQuad,
) {
    unsafe { fs_inputs(env, tc, prim, quad) };
    let q = unsafe { &mut *quad };
    for l in 0..LANES {
        if q.color[0][l] < 0.5 {
            q.mask &= !(1 << l);
        }
    }
}

/// Fragment kernel: gl_FragDepth = input 0; colour = inputs.
pub unsafe extern "C" fn fs_write_depth(
    env: *const KernelEnv,
    tc: *mut ThreadCtx,
    prim: *const FragPrim,
    quad: *mut FragQuad,
) {
    unsafe { fs_inputs(env, tc, prim, quad) };
    let q = unsafe { &mut *quad };
    q.depth = q.color[0];
}

/// Fragment kernel: two colour outputs, input 0..4 and (1 - input 0, ...).
pub unsafe extern "C" fn fs_two_outputs(
    env: *const KernelEnv,
    tc: *mut ThreadCtx,
    prim: *const FragPrim,
    quad: *mut FragQuad,
) {
    unsafe { fs_inputs(env, tc, prim, quad) };
    let q = unsafe { &mut *quad };
    for k in 0..4 {
        q.color[4 + k] = q.color[k].map(|v| 1.0 - v);
    }
}

/// Fragment kernel that reports an exhausted loop budget.
pub unsafe extern "C" fn fs_loop_forever(
    env: *const KernelEnv,
    tc: *mut ThreadCtx,
    prim: *const FragPrim,
    quad: *mut FragQuad,
) {
    unsafe { fs_inputs(env, tc, prim, quad) };
    unsafe { (*tc).status |= STATUS_LOOP_LIMIT };
}

pub type FsFn = tessera_raster::abi::FragmentKernelFn;

/// Additive blending: every fragment adds its colour, so 1/255 counts hits in RGBA8.
pub fn additive() -> BlendState {
    BlendState {
        src_rgb: BlendFactor::One,
        dst_rgb: BlendFactor::One,
        src_alpha: BlendFactor::One,
        dst_alpha: BlendFactor::One,
        eq_rgb: BlendEquation::Add,
        eq_alpha: BlendEquation::Add,
        color: [0.0; 4],
    }
}

/// A draw of vertices laid out as (clip x, y, z, w, attributes...).
pub struct Scene {
    pub vertices: Vec<f32>,
    pub floats_per_vertex: u32,
    pub mode: PrimitiveMode,
    pub indices: Option<Vec<u32>>,
    pub state: RasterState,
    pub inputs: Vec<FragInput>,
    pub fs: FsFn,
    pub vs: tessera_raster::abi::VertexKernelFn,
    pub uniforms: Vec<f32>,
    pub fs_flags: (bool, bool), // (writes_depth, discards)
    pub color_outputs: u32,
    pub broadcast: bool,
    /// `FragmentKernel::coarse`.
    pub coarse: bool,
    pub point_size_slot: Option<u32>,
    pub clip_vertex_slot: Option<u32>,
    /// Per element: the vertex begins a boundary edge (`Draw::edge_flags`).
    pub edge_flags: Option<Vec<bool>>,
}

impl Scene {
    /// `n_attrs` attributes after the position; viewport covering a `w`x`h` target.
    pub fn new(mode: PrimitiveMode, n_attrs: u32, w: u32, h: u32, fs: FsFn) -> Self {
        let state = RasterState {
            viewport: Rect::new(0, 0, w as i32, h as i32),
            ..RasterState::default()
        };
        Self {
            vertices: Vec::new(),
            floats_per_vertex: 4 + n_attrs,
            mode,
            indices: None,
            state,
            inputs: (0..n_attrs)
                .map(|i| FragInput {
                    front: 4 + i,
                    ..FragInput::default()
                })
                .collect(),
            fs,
            vs: vs_passthrough,
            uniforms: vec![0.0; 16],
            fs_flags: (false, false),
            color_outputs: 1,
            broadcast: true,
            coarse: false,
            point_size_slot: None,
            clip_vertex_slot: None,
            edge_flags: None,
        }
    }

    /// Adds a vertex given in window coordinates (w = 1 unless `w` is given; x, y, z are
    /// pre-multiplied by w so the window position is unchanged).
    #[allow(clippy::too_many_arguments)]
    pub fn vertex_window(
        &mut self,
        fb_w: u32,
        fb_h: u32,
        x: f64,
        y: f64,
        z_ndc: f64,
        w: f64,
        attrs: &[f32],
    ) {
        let nx = x / f64::from(fb_w) * 2.0 - 1.0;
        let ny = y / f64::from(fb_h) * 2.0 - 1.0;
        self.vertex_clip(
            [
                (nx * w) as f32,
                (ny * w) as f32,
                (z_ndc * w) as f32,
                w as f32,
            ],
            attrs,
        );
    }

    pub fn vertex_clip(&mut self, pos: [f32; 4], attrs: &[f32]) {
        self.vertices.extend_from_slice(&pos);
        let n = self.floats_per_vertex as usize - 4;
        for i in 0..n {
            self.vertices.push(attrs.get(i).copied().unwrap_or(0.0));
        }
    }

    pub fn vertex_count(&self) -> u32 {
        self.vertices.len() as u32 / self.floats_per_vertex
    }

    pub fn draw_on(&self, r: &Renderer, fb: &mut Framebuffer) -> Result<DrawStats, DrawError> {
        let env = KernelEnv {
            uniforms: self.uniforms.as_ptr(),
            derived: ptr::null(),
            samplers: ptr::null(),
        };
        // SAFETY: the kernels above honour the ABI for any slot counts (they read the
        // strides they are given and at most the planes provided), and `uniforms` outlives
        // the draw.
        let program = unsafe {
            Program::new(
                VertexKernel {
                    func: self.vs,
                    n_inputs: self.floats_per_vertex,
                    n_outputs: self.floats_per_vertex,
                },
                FragmentKernel {
                    func: self.fs,
                    n_inputs: self.inputs.len() as u32,
                    color_outputs: self.color_outputs,
                    writes_depth: self.fs_flags.0,
                    discards: self.fs_flags.1,
                    broadcast: self.broadcast,
                    coarse: self.coarse,
                },
                env,
            )
        };
        let elements = match &self.indices {
            Some(ix) => Elements::U32(ix),
            None => Elements::Range {
                first: 0,
                count: self.vertex_count(),
            },
        };
        let draw = Draw {
            program: &program,
            vertices: &self.vertices,
            elements,
            mode: self.mode,
            edge_flags: self.edge_flags.as_deref(),
            outputs: VertexOutputs {
                position: 0,
                point_size: self.point_size_slot,
                clip_vertex: self.clip_vertex_slot,
            },
            inputs: &self.inputs,
            state: &self.state,
            loop_budget: 1 << 20,
        };
        r.draw(fb, &draw)
    }
}

pub fn rgba8_fb(w: u32, h: u32) -> Framebuffer {
    Framebuffer::new(w, h, &[ColorFormat::Rgba8], Some(DepthFormat::D24), true).expect("valid size")
}

pub fn f32_fb(w: u32, h: u32) -> Framebuffer {
    Framebuffer::new(w, h, &[ColorFormat::Rgba32f], Some(DepthFormat::F32), true)
        .expect("valid size")
}

/// Red channel of every pixel of colour buffer 0, bottom row first, as integers.
pub fn red_counts(fb: &Framebuffer) -> Vec<u8> {
    let px = fb
        .read_rgba8(0, Rect::new(0, 0, fb.width() as i32, fb.height() as i32))
        .expect("in bounds");
    px.chunks_exact(4).map(|p| p[0]).collect()
}

/// Snaps to the 1/256 sub-pixel grid.
pub fn grid(v: f64) -> f64 {
    (v * 256.0).round() / 256.0
}
