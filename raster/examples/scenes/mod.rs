//! The benchmark scenes of the rasterizer, shared by `benches/benches/raster.rs` (criterion,
//! wall time) and `examples/raster_profile.rs` (CPU time per frame and instruction counts
//! under callgrind, which are what can be measured on a loaded machine).
//!
//! - fill: 1920x1080 covered by two triangles, depth test on, with a flat-colour kernel
//!   (what the rasterizer itself costs: coverage, depth, colour conversion and store) or a
//!   spot-light kernel (perspective-correct normal and position, diffuse, cone, attenuation).
//! - torus: an indexed 200 000-triangle torus at 256x256 (most triangles cover less than a
//!   pixel), vertex kernel = 4x4 transform of the position, either fragment kernel.
//! - `+over`, `+int`: any of them blended with `(SRC_ALPHA, ONE_MINUS_SRC_ALPHA)`
//!   ([`Scene::over`]), and with the `integer_color` knob ([`Scene::integer_color`]).

use std::ptr;
use tessera_raster::abi::{
    FragPrim, FragQuad, FragmentKernelFn, KernelEnv, ThreadCtx, VertexBatch, LANES,
};
use tessera_raster::kernel::block_plane;
use tessera_raster::pipeline_state::{
    BlendFactor, BlendState, CompareFunc, DepthState, PrimitiveMode, RasterState, Rect,
};
use tessera_raster::{
    ColorFormat, DepthFormat, Draw, DrawStats, Elements, FragInput, FragmentKernel, Framebuffer,
    Program, Renderer, VertexKernel, VertexOutputs,
};

type V = [f32; LANES];

/// Vertex kernel: inputs (position xyz, normal xyz); uniforms: column-major MVP (16 floats);
/// outputs (clip xyzw, normal xyz, position xyz).
unsafe extern "C" fn vs_transform(
    env: *const KernelEnv,
    _tc: *mut ThreadCtx,
    batch: *const VertexBatch,
) {
    // SAFETY: the rasterizer passes a live batch with 6 input and 10 output slots per group,
    // and the scene's uniform block of 16 floats.
    let (b, m) = unsafe { (&*batch, std::slice::from_raw_parts((*env).uniforms, 16)) };
    for g in 0..b.count as usize {
        // SAFETY: as above; group g lies inside both arrays.
        let (inp, out) = unsafe {
            (
                std::slice::from_raw_parts(b.inputs.add(g * b.in_stride as usize), 6 * LANES),
                std::slice::from_raw_parts_mut(
                    b.outputs.add(g * b.out_stride as usize),
                    10 * LANES,
                ),
            )
        };
        for l in 0..LANES {
            let p = [inp[l], inp[LANES + l], inp[2 * LANES + l]];
            for r in 0..4 {
                out[r * LANES + l] = m[r] * p[0] + m[4 + r] * p[1] + m[8 + r] * p[2] + m[12 + r];
            }
            for k in 0..3 {
                out[(4 + k) * LANES + l] = inp[(3 + k) * LANES + l];
                out[(7 + k) * LANES + l] = p[k];
            }
        }
    }
}

/// Fragment kernel: a constant colour.
unsafe extern "C" fn fs_flat(
    _env: *const KernelEnv,
    _tc: *mut ThreadCtx,
    _prim: *const FragPrim,
    quad: *mut FragQuad,
) {
    // SAFETY: the rasterizer passes a live quad.
    let q = unsafe { &mut *quad };
    q.color[0] = [0.2; LANES];
    q.color[1] = [0.5; LANES];
    q.color[2] = [0.8; LANES];
    q.color[3] = [1.0; LANES];
}

/// Fragment kernel: a spot light over the interpolated normal (inputs 0-2) and position
/// (inputs 3-5).
unsafe extern "C" fn fs_spot(
    _env: *const KernelEnv,
    _tc: *mut ThreadCtx,
    prim: *const FragPrim,
    quad: *mut FragQuad,
) {
    // SAFETY: the rasterizer passes a live primitive with 6 input planes and a live quad.
    let (p, q) = unsafe { (&*prim, &mut *quad) };
    // SAFETY: as above.
    let planes = unsafe { std::slice::from_raw_parts(p.inputs, 6) };
    let w = block_plane(&p.w_plane, p, q.x, q.y);
    let inv_w: V = std::array::from_fn(|l| 1.0 / w[l]);
    let var = |k: usize| -> V {
        let v = block_plane(&planes[k], p, q.x, q.y);
        std::array::from_fn(|l| v[l] * inv_w[l])
    };
    let (nx, ny, nz, px, py, pz) = (var(0), var(1), var(2), var(3), var(4), var(5));
    let (light, spot_dir, cutoff) = ([0.3f32, 0.4, 2.0], [-0.1f32, -0.2, -0.97], 0.8f32);
    for l in 0..LANES {
        let n_len = 1.0 / (nx[l] * nx[l] + ny[l] * ny[l] + nz[l] * nz[l]).sqrt();
        let (dx, dy, dz) = (light[0] - px[l], light[1] - py[l], light[2] - pz[l]);
        let d2 = dx * dx + dy * dy + dz * dz;
        let d_inv = 1.0 / d2.sqrt();
        let (lx, ly, lz) = (dx * d_inv, dy * d_inv, dz * d_inv);
        let diffuse = ((nx[l] * lx + ny[l] * ly + nz[l] * lz) * n_len).max(0.0);
        let cos = -(lx * spot_dir[0] + ly * spot_dir[1] + lz * spot_dir[2]);
        let c2 = cos * cos;
        let falloff = if cos > cutoff { c2 * c2 * c2 * c2 } else { 0.0 };
        let light = 0.1 + diffuse * falloff / (1.0 + 0.05 * d2);
        q.color[0][l] = light;
        q.color[1][l] = light * 0.9;
        q.color[2][l] = light * 0.7;
        q.color[3][l] = 1.0;
    }
}

/// Indexed triangles with 6 floats per vertex (position, normal).
pub struct Mesh {
    pub vertices: Vec<f32>,
    pub indices: Vec<u32>,
}

impl Mesh {
    /// Number of triangles.
    pub fn triangles(&self) -> usize {
        self.indices.len() / 3
    }
}

/// Two triangles covering the screen: position z = 0 plane tilted towards the viewer.
pub fn screen_quad() -> Mesh {
    let mut vertices = Vec::new();
    for (x, y) in [(-1.0f32, -1.0f32), (1.0, -1.0), (-1.0, 1.0), (1.0, 1.0)] {
        vertices.extend_from_slice(&[x, y, 0.1 * x, 0.2 * x, 0.3 * y, 1.0]);
    }
    Mesh {
        vertices,
        indices: vec![0, 1, 2, 2, 1, 3],
    }
}

/// A torus of `major * minor * 2` triangles.
pub fn torus(major: usize, minor: usize) -> Mesh {
    let (big, small) = (0.65f32, 0.3f32);
    let mut vertices = Vec::with_capacity(major * minor * 6);
    for i in 0..major {
        let u = i as f32 / major as f32 * std::f32::consts::TAU;
        for j in 0..minor {
            let v = j as f32 / minor as f32 * std::f32::consts::TAU;
            let (nx, ny, nz) = (v.cos() * u.cos(), v.cos() * u.sin(), v.sin());
            vertices.extend_from_slice(&[
                (big + small * v.cos()) * u.cos(),
                (big + small * v.cos()) * u.sin(),
                small * v.sin(),
                nx,
                ny,
                nz,
            ]);
        }
    }
    let mut indices = Vec::with_capacity(major * minor * 6);
    let id = |i: usize, j: usize| ((i % major) * minor + j % minor) as u32;
    for i in 0..major {
        for j in 0..minor {
            indices.extend_from_slice(&[
                id(i, j),
                id(i + 1, j),
                id(i + 1, j + 1),
                id(i, j),
                id(i + 1, j + 1),
                id(i, j + 1),
            ]);
        }
    }
    Mesh { vertices, indices }
}

/// The column-major identity matrix.
pub fn identity() -> Vec<f32> {
    (0..16)
        .map(|i| if i % 5 == 0 { 1.0 } else { 0.0 })
        .collect()
}

/// A rotation about x by 0.6 rad and a squeeze of z into the depth range, column-major.
pub fn rotation() -> Vec<f32> {
    let (c, s) = (0.6f32.cos(), 0.6f32.sin());
    #[rustfmt::skip]
    let m = vec![
        1.0, 0.0, 0.0, 0.0,
        0.0, c, s * 0.5, 0.0,
        0.0, -s, c * 0.5, 0.0,
        0.0, 0.0, 0.0, 1.0,
    ];
    m
}

/// Which fragment kernel a scene runs.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Shading {
    /// A constant colour, no inputs.
    Flat,
    /// The spot light over six inputs.
    Spot,
}

/// A scene ready to draw: mesh, program, fragment inputs and raster state.
pub struct Scene {
    pub name: &'static str,
    pub mesh: Mesh,
    pub uniforms: Vec<f32>,
    pub shading: Shading,
    pub inputs: Vec<FragInput>,
    pub state: RasterState,
    pub width: u32,
    pub height: u32,
}

impl Scene {
    /// 1920x1080 filled by two triangles.
    pub fn fill(shading: Shading) -> Self {
        Self::new(
            match shading {
                Shading::Flat => "fill/flat",
                Shading::Spot => "fill/spot",
            },
            screen_quad(),
            identity(),
            shading,
            1920,
            1080,
        )
    }

    /// The 200 000-triangle torus at 256x256.
    pub fn torus(shading: Shading) -> Self {
        Self::new(
            match shading {
                Shading::Flat => "torus/flat",
                Shading::Spot => "torus/spot",
            },
            torus(500, 200),
            rotation(),
            shading,
            256,
            256,
        )
    }

    /// The scene blended over what is there with `(SRC_ALPHA, ONE_MINUS_SRC_ALPHA)`; the
    /// name gains `+over`.
    pub fn over(mut self) -> Self {
        self.name = Box::leak(format!("{}+over", self.name).into_boxed_str());
        self.state.blend = Some(BlendState {
            src_rgb: BlendFactor::SrcAlpha,
            dst_rgb: BlendFactor::OneMinusSrcAlpha,
            src_alpha: BlendFactor::SrcAlpha,
            dst_alpha: BlendFactor::OneMinusSrcAlpha,
            ..BlendState::default()
        });
        self
    }

    /// The scene with the `integer_color` knob (`RasterState::integer_color`); the name
    /// gains `+int`.
    pub fn integer_color(mut self) -> Self {
        self.name = Box::leak(format!("{}+int", self.name).into_boxed_str());
        self.state.integer_color = true;
        self
    }

    fn new(
        name: &'static str,
        mesh: Mesh,
        uniforms: Vec<f32>,
        shading: Shading,
        width: u32,
        height: u32,
    ) -> Self {
        let n_inputs = match shading {
            Shading::Flat => 0,
            Shading::Spot => 6,
        };
        Self {
            name,
            mesh,
            uniforms,
            shading,
            inputs: (4..4 + n_inputs)
                .map(|s| FragInput {
                    front: s,
                    ..FragInput::default()
                })
                .collect(),
            state: RasterState {
                viewport: Rect::new(0, 0, width as i32, height as i32),
                depth: Some(DepthState {
                    func: CompareFunc::Less,
                    write: true,
                }),
                ..RasterState::default()
            },
            width,
            height,
        }
    }

    /// A framebuffer of the scene's size: RGBA8 colour, 24-bit depth.
    pub fn framebuffer(&self) -> Framebuffer {
        Framebuffer::new(
            self.width,
            self.height,
            &[ColorFormat::Rgba8],
            Some(DepthFormat::D24),
            false,
        )
        .expect("scene sizes are valid")
    }

    /// The scene's program; it borrows the scene's uniforms.
    pub fn program(&self) -> Program {
        let (fs, n_inputs): (FragmentKernelFn, u32) = match self.shading {
            Shading::Flat => (fs_flat, 0),
            Shading::Spot => (fs_spot, 6),
        };
        let env = KernelEnv {
            uniforms: self.uniforms.as_ptr(),
            derived: ptr::null(),
            samplers: ptr::null(),
        };
        // SAFETY: the kernels above read 6 inputs / 16 uniforms and write 10 outputs,
        // matching these counts; the uniforms live as long as the scene, which outlives
        // every draw made with the program.
        unsafe {
            Program::new(
                VertexKernel {
                    func: vs_transform,
                    n_inputs: 6,
                    n_outputs: 10,
                },
                FragmentKernel {
                    func: fs,
                    n_inputs,
                    color_outputs: 1,
                    writes_depth: false,
                    discards: false,
                    broadcast: true,
                    coarse: false,
                },
                env,
            )
        }
    }

    /// Clears depth to 1 (colour is left: every frame covers the same pixels).
    pub fn clear(&self, fb: &mut Framebuffer) {
        fb.clear_depth(1.0, None);
    }

    /// Draws the scene's one draw call.
    pub fn draw(&self, r: &Renderer, fb: &mut Framebuffer, program: &Program) -> DrawStats {
        let draw = Draw {
            program,
            vertices: &self.mesh.vertices,
            elements: Elements::U32(&self.mesh.indices),
            mode: PrimitiveMode::Triangles,
            edge_flags: None,
            outputs: VertexOutputs {
                position: 0,
                point_size: None,
                clip_vertex: None,
            },
            inputs: &self.inputs,
            state: &self.state,
            loop_budget: 1 << 20,
        };
        r.draw(fb, &draw).expect("scene draws are valid")
    }
}
