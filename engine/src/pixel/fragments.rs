//! Pixel rectangles as fragments: `glDrawPixels`, `glBitmap`, `glCopyPixels`, and the
//! colour writes of `glAccum(GL_RETURN)`.
//!
//! A rectangle is drawn by the rasterizer as one screen-aligned quad covering its zoomed
//! extent, with a vertex kernel that passes window-derived clip coordinates through and a
//! fragment kernel (both written here, in Rust, over the kernel ABI) that gives each
//! fragment the colour and depth of the image pixel whose zoomed rectangle holds the
//! fragment's centre (GL 2.1 section 3.6.5: pixel (i, j) covers the centres in
//! `[x_rp + Z_x i, x_rp + Z_x (i + 1)) x [y_rp + Z_y j, y_rp + Z_y (j + 1))`, with the
//! raster position rounded to integers as Mesa does). Which centres on the quad's own edges
//! are covered is the polygon rule of the rasterizer, as Mesa's drivers draw the same
//! textured quad; a centre exactly on an inner boundary takes the pixel above it here, while
//! llvmpipe's interpolated texture coordinate lands on either side. The per-fragment
//! operations are the rasterizer's.

use tessera_raster::abi::{FragPrim, FragQuad, KernelEnv, ThreadCtx, VertexBatch, LANES};
use tessera_raster::pipeline_state as rs;
use tessera_raster::{Draw, Elements, FragmentKernel, Framebuffer, VertexKernel, VertexOutputs};

use crate::context::Context;
use crate::error::GlError;

/// A per-fragment value: the same for every pixel, or one per image pixel.
#[derive(Clone, Copy, Debug)]
pub(crate) enum PerPixel<'a, T> {
    /// One value for all.
    Constant(T),
    /// Row-major, bottom row first, `w * h` values.
    Image(&'a [T]),
}

impl<T: Copy> PerPixel<'_, T> {
    fn at(&self, k: usize) -> T {
        match self {
            PerPixel::Constant(v) => *v,
            PerPixel::Image(s) => s[k],
        }
    }
}

/// What the fragments of a rectangle carry.
pub(crate) struct PixelRect<'a> {
    /// Window position of the lower left corner (the raster position, or a bitmap's
    /// corner).
    pub origin: [f32; 2],
    /// `glPixelZoom` (1, 1 for bitmaps).
    pub zoom: [f32; 2],
    /// Image size.
    pub size: (usize, usize),
    /// Colours (clamped).
    pub color: PerPixel<'a, [f32; 4]>,
    /// Window depths in [0, 1].
    pub depth: PerPixel<'a, f32>,
    /// Pixels that make no fragment (the zeros of a bitmap, or the other values of a
    /// stencil pass): `keep[k]` false.
    pub keep: Option<&'a [bool]>,
}

/// The per-fragment operations a rectangle goes through.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Ops {
    /// All of them, as for primitives (colour and depth rectangles, bitmaps).
    All,
    /// Stencil values: only the scissor test and the stencil write mask apply; the stencil
    /// buffer takes `value` (section 4.3.1's rule for `STENCIL_INDEX` rectangles).
    Stencil(u8),
    /// `glAccum(GL_RETURN)`: the scissor test and the colour write mask only.
    ColorWrite,
}

impl PixelRect<'_> {
    fn pixel_of(&self, px: i32, py: i32) -> usize {
        let (w, h) = self.size;
        let index = |p: i32, o: f32, z: f32, n: usize| -> usize {
            let t = ((p as f32 + 0.5 - o) / z).floor();
            if t >= 0.0 {
                (t as usize).min(n - 1)
            } else {
                0
            }
        };
        index(py, self.origin[1], self.zoom[1], h) * w + index(px, self.origin[0], self.zoom[0], w)
    }
}

/// Passes four input slots (the clip position) through.
///
/// # Safety
/// The kernel ABI's vertex contract for 4 inputs and 4 outputs.
unsafe extern "C" fn pass_vertex(
    _env: *const KernelEnv,
    _tc: *mut ThreadCtx,
    batch: *const VertexBatch,
) {
    // SAFETY: the ABI: `batch` is valid for the call.
    let b = unsafe { &*batch };
    for g in 0..b.count as usize {
        for s in 0..4 * LANES {
            // SAFETY: each group has at least 4 slots of 8 lanes in and out (the counts this
            // kernel is registered with).
            unsafe {
                *b.outputs.add(g * b.out_stride as usize + s) =
                    *b.inputs.add(g * b.in_stride as usize + s);
            }
        }
    }
}

/// Shades the fragments of a [`PixelRect`].
///
/// # Safety
/// `env.derived` points to a live `PixelRect`; `quad` as in the kernel ABI.
unsafe extern "C" fn rect_fragment(
    env: *const KernelEnv,
    _tc: *mut ThreadCtx,
    _prim: *const FragPrim,
    quad: *mut FragQuad,
) {
    // SAFETY: forwarded to the caller (`draw_rect` passes its `PixelRect`).
    let (r, q) = unsafe { (&*((*env).derived as *const PixelRect), &mut *quad) };
    let mut alive = 0u32;
    for l in 0..LANES {
        let k = r.pixel_of(q.x + (l & 3) as i32, q.y + (l >> 2) as i32);
        if r.keep.is_some_and(|keep| !keep[k]) {
            continue;
        }
        alive |= 1 << l;
        let c = r.color.at(k);
        for (ch, v) in c.iter().enumerate() {
            q.color[ch][l] = *v;
        }
        q.depth[l] = r.depth.at(k);
    }
    q.mask &= alive;
}

impl Context {
    /// Draws `rect` through the rasterizer with `ops`. Without a surface nothing happens;
    /// a rasterizer failure (which GL has no error for) is kept in
    /// [`Context::last_draw_failure`].
    pub(crate) fn draw_pixel_rect(&mut self, rect: &PixelRect, ops: Ops) -> Result<(), GlError> {
        let (w, h) = rect.size;
        if w == 0 || h == 0 || self.output.fb.is_none() {
            return Ok(());
        }
        // Any program serves `raster_for_draw`: it decides only the space of the clip
        // planes, which pixel rectangles do not use.
        self.prepare_fixed_raster_pos()?;
        let Some(mut fb) = self.output.fb.take() else {
            return Ok(());
        };
        let result = self.rasterize_rect(rect, ops, &mut fb);
        self.output.fb = Some(fb);
        if let Err(m) = result {
            self.output.last_failure = Some(m);
        }
        Ok(())
    }

    fn rasterize_rect(
        &self,
        rect: &PixelRect,
        ops: Ops,
        fb: &mut Framebuffer,
    ) -> Result<(), String> {
        let program = &self
            .fixed_raster_pos_executable()
            .ok_or_else(|| "no fixed-function program for pixel rectangles".to_string())?
            .program;
        let mut state = self.raster_for_draw(program, fb);
        let (fw, fh) = (fb.width(), fb.height());
        state.viewport = rs::Rect::new(0, 0, fw as i32, fh as i32);
        state.depth_range = rs::DepthRange {
            near: 0.0,
            far: 1.0,
        };
        state.cull = None;
        state.two_side = false;
        state.clip_planes = Vec::new();
        match ops {
            Ops::All => {}
            Ops::Stencil(value) => {
                let face = rs::StencilFace {
                    func: rs::CompareFunc::Always,
                    reference: i32::from(value),
                    value_mask: !0,
                    write_mask: self.raster.stencil[0].write_mask,
                    fail: rs::StencilOp::Replace,
                    depth_fail: rs::StencilOp::Replace,
                    depth_pass: rs::StencilOp::Replace,
                };
                state.alpha_test = None;
                state.depth = None;
                state.blend = None;
                state.color_mask = [false; 4];
                state.stencil = fb.has_stencil().then_some(rs::StencilState {
                    front: face,
                    back: face,
                });
            }
            Ops::ColorWrite => {
                state.alpha_test = None;
                state.depth = None;
                state.blend = None;
                state.stencil = None;
            }
        }
        let (w, h) = rect.size;
        let x0 = rect.origin[0];
        let y0 = rect.origin[1];
        let x1 = x0 + rect.zoom[0] * w as f32;
        let y1 = y0 + rect.zoom[1] * h as f32;
        let cx = |x: f32| 2.0 * x / fw as f32 - 1.0;
        let cy = |y: f32| 2.0 * y / fh as f32 - 1.0;
        let vertices = [
            cx(x0),
            cy(y0),
            0.0,
            1.0, //
            cx(x1),
            cy(y0),
            0.0,
            1.0, //
            cx(x1),
            cy(y1),
            0.0,
            1.0, //
            cx(x0),
            cy(y1),
            0.0,
            1.0,
        ];
        let env = KernelEnv {
            uniforms: std::ptr::null(),
            derived: (rect as *const PixelRect).cast(),
            samplers: std::ptr::null(),
        };
        let vertex = VertexKernel {
            func: pass_vertex,
            n_inputs: 4,
            n_outputs: 4,
        };
        let fragment = FragmentKernel {
            func: rect_fragment,
            n_inputs: 0,
            color_outputs: 1,
            writes_depth: true,
            discards: rect.keep.is_some(),
            broadcast: true,
        };
        // SAFETY: both kernels implement the ABI for these counts (4 slots in and out, no
        // planes read), touch only their arguments and the `PixelRect` that `env.derived`
        // points to, which outlives the draw.
        let kernels = unsafe { tessera_raster::Program::new(vertex, fragment, env) };
        let draw = Draw {
            program: &kernels,
            vertices: &vertices,
            elements: Elements::Range { first: 0, count: 4 },
            mode: rs::PrimitiveMode::TriangleFan,
            outputs: VertexOutputs {
                position: 0,
                point_size: None,
                clip_vertex: None,
            },
            inputs: &[],
            state: &state,
            loop_budget: self.output.loop_budget,
        };
        let result = match &self.output.renderer {
            Some(r) => r.draw(fb, &draw),
            None => tessera_raster::draw(fb, &draw, None),
        };
        result.map(|_| ()).map_err(|e| e.to_string())
    }
}
