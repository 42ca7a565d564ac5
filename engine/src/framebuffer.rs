//! The context's surface: `glClear`, the read-backs of tests and tools (`glReadPixels`
//! itself is [`crate::pixel::read`]) and the image/PNG output.
//!
//! The framebuffer is one RGBA8 colour buffer with an optional 24-bit depth and 8-bit stencil
//! buffer, stored bottom row first as GL's window coordinates are. Draws complete before
//! the call returns, so `glFinish` has nothing to wait for. `glClear` and `glReadPixels` use
//! the bound draw and read framebuffers ([`crate::fbo`]); the other read-backs here
//! ([`Context::read_pixels_rgba8`], [`Context::read_depth`], [`Context::read_stencil`],
//! [`Context::image`]) always read the surface.

use std::path::Path;

use tessera_raster::pipeline_state::Rect;

use crate::context::Context;
use crate::error::GlError;
use crate::gl::{self, GLbitfield};
use crate::lists::compiled;

impl Context {
    /// The surface size, or `None` for a context made with [`Context::new`], which has no
    /// surface: its draws are validated and prepared but rasterize nothing.
    pub fn framebuffer_size(&self) -> Option<(u32, u32)> {
        self.output.fb.as_ref().map(|f| (f.width(), f.height()))
    }

    /// `glClear`: the buffers of `mask` (`GL_COLOR_BUFFER_BIT`, `GL_DEPTH_BUFFER_BIT`,
    /// `GL_STENCIL_BUFFER_BIT`, `GL_ACCUM_BUFFER_BIT` when there is an accumulation buffer)
    /// take the clear values, inside the scissor box when the scissor test is on,
    /// through the colour, depth and front stencil write masks. Other bits are
    /// `GL_INVALID_VALUE`; inside `glBegin`/`glEnd` `GL_INVALID_OPERATION`.
    pub fn clear(&mut self, mask: GLbitfield) {
        compiled!(self, move |c| c.clear(mask));
        if !self.check_outside_begin_end() {
            return;
        }
        let known = gl::COLOR_BUFFER_BIT
            | gl::DEPTH_BUFFER_BIT
            | gl::STENCIL_BUFFER_BIT
            | gl::ACCUM_BUFFER_BIT;
        if mask & !known != 0 {
            return self.record(GlError::InvalidValue);
        }
        if mask & gl::ACCUM_BUFFER_BIT != 0 {
            self.clear_accum_buffer();
        }
        // The draw framebuffer (`crate::fbo`): every draw buffer is cleared.
        let mut target = match self.take_draw_target() {
            Ok(Some(t)) => t,
            Ok(None) => return,
            Err(e) => return self.record(e),
        };
        let r = &self.raster;
        let scissor = r
            .scissor_test
            .then(|| Rect::new(r.scissor[0], r.scissor[1], r.scissor[2], r.scissor[3]));
        let (buffers, alpha) = (target.mask, target.alpha);
        // Every sample of a multisample framebuffer (GL 2.1 section 4.2.3).
        for fb in target.planes_mut() {
            if mask & gl::COLOR_BUFFER_BIT != 0 {
                for buf in (0..fb.color_buffer_count()).filter(|b| buffers & (1 << b) != 0) {
                    let mut m = r.color_mask;
                    m[3] &= alpha[buf];
                    fb.clear_color(buf, r.clear_color, m, scissor);
                }
            }
            if mask & gl::DEPTH_BUFFER_BIT != 0 && r.depth_mask {
                fb.clear_depth(r.clear_depth, scissor);
            }
            if mask & gl::STENCIL_BUFFER_BIT != 0 {
                fb.clear_stencil(r.clear_stencil, r.stencil[0].write_mask, scissor);
            }
        }
        self.put_draw_target(target);
    }

    /// `glFinish`. Draws complete before they return, so there is nothing to wait for.
    pub fn finish(&mut self) {}

    /// `glFlush`; see [`Context::finish`].
    pub fn flush(&mut self) {}

    /// `glReadPixels(x, y, w, h, GL_RGBA, GL_UNSIGNED_BYTE)`: `w * h * 4` bytes, bottom row
    /// first. Pixels outside the surface (and every pixel of a context without one) read as
    /// zero, where GL leaves them undefined.
    pub fn read_pixels_rgba8(&self, x: u32, y: u32, w: u32, h: u32) -> Vec<u8> {
        let mut out = vec![0u8; w as usize * h as usize * 4];
        let Some(fb) = &self.output.fb else {
            return out;
        };
        let (fw, fh) = (fb.width(), fb.height());
        let (x1, y1) = (x.saturating_add(w).min(fw), y.saturating_add(h).min(fh));
        if x >= x1 || y >= y1 {
            return out;
        }
        let rect = Rect::new(x as i32, y as i32, (x1 - x) as i32, (y1 - y) as i32);
        let Some(inside) = fb.read_rgba8(0, rect) else {
            return out;
        };
        let row = (x1 - x) as usize * 4;
        for (r, src) in inside.chunks_exact(row).enumerate() {
            let at = r * w as usize * 4;
            out[at..at + row].copy_from_slice(src);
        }
        out
    }

    /// The depth in [0, 1] at window pixel (x, y) (`glReadPixels` of `GL_DEPTH_COMPONENT`,
    /// `GL_FLOAT`); NaN without a depth buffer or outside the surface.
    pub fn read_depth(&self, x: u32, y: u32) -> f32 {
        let rect = Rect::new(
            i32::try_from(x).unwrap_or(-1),
            i32::try_from(y).unwrap_or(-1),
            1,
            1,
        );
        self.output
            .fb
            .as_ref()
            .and_then(|fb| fb.read_depth(rect))
            .and_then(|v| v.first().copied())
            .unwrap_or(f32::NAN)
    }

    /// The stencil value at window pixel (x, y); `None` without a stencil buffer or outside
    /// the surface.
    pub fn read_stencil(&self, x: u32, y: u32) -> Option<u8> {
        let rect = Rect::new(i32::try_from(x).ok()?, i32::try_from(y).ok()?, 1, 1);
        self.output
            .fb
            .as_ref()?
            .read_stencil(rect)?
            .first()
            .copied()
    }

    /// The colour buffer as an image, top row first (a 1x1 black image for a context
    /// without a surface).
    pub fn image(&self) -> image::RgbaImage {
        self.output
            .fb
            .as_ref()
            .and_then(|fb| {
                let px = fb.image_top_down(0)?;
                image::RgbaImage::from_raw(fb.width(), fb.height(), px)
            })
            .unwrap_or_else(|| image::RgbaImage::new(1, 1))
    }

    /// Writes [`Context::image`] to `path` as PNG.
    pub fn save_png(&self, path: impl AsRef<Path>) -> Result<(), image::ImageError> {
        self.image().save_with_format(path, image::ImageFormat::Png)
    }
}
