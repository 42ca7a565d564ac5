//! The context's surface: `glClear`, `glReadPixels` and the image/PNG output.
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
use crate::gl::{self, GLbitfield, GLenum, GLint, GLsizei};

impl Context {
    /// The surface size, or `None` for a context made with [`Context::new`], which has no
    /// surface: its draws are validated and prepared but rasterize nothing.
    pub fn framebuffer_size(&self) -> Option<(u32, u32)> {
        self.output.fb.as_ref().map(|f| (f.width(), f.height()))
    }

    /// `glClear`: the buffers of `mask` (`GL_COLOR_BUFFER_BIT`, `GL_DEPTH_BUFFER_BIT`,
    /// `GL_STENCIL_BUFFER_BIT`; `GL_ACCUM_BUFFER_BIT` is accepted, there is no accumulation
    /// buffer) take the clear values, inside the scissor box when the scissor test is on,
    /// through the colour, depth and front stencil write masks. Other bits are
    /// `GL_INVALID_VALUE`; inside `glBegin`/`glEnd` `GL_INVALID_OPERATION`.
    pub fn clear(&mut self, mask: GLbitfield) {
        if !self.check_outside_begin_end() {
            return;
        }
        const ACCUM_BUFFER_BIT: GLbitfield = 0x200;
        let known =
            gl::COLOR_BUFFER_BIT | gl::DEPTH_BUFFER_BIT | gl::STENCIL_BUFFER_BIT | ACCUM_BUFFER_BIT;
        if mask & !known != 0 {
            return self.record(GlError::InvalidValue);
        }
        // The draw framebuffer (`crate::fbo`): every draw buffer is cleared.
        let mut target = match self.take_draw_target() {
            Ok(Some(t)) => t,
            Ok(None) => return,
            Err(e) => return self.record(e),
        };
        let r = &self.raster;
        let fb = &mut target.fb;
        let scissor = r
            .scissor_test
            .then(|| Rect::new(r.scissor[0], r.scissor[1], r.scissor[2], r.scissor[3]));
        if mask & gl::COLOR_BUFFER_BIT != 0 {
            for buf in (0..fb.color_buffer_count()).filter(|b| target.mask & (1 << b) != 0) {
                let mut m = r.color_mask;
                m[3] &= target.alpha[buf];
                fb.clear_color(buf, r.clear_color, m, scissor);
            }
        }
        if mask & gl::DEPTH_BUFFER_BIT != 0 && r.depth_mask {
            fb.clear_depth(r.clear_depth, scissor);
        }
        if mask & gl::STENCIL_BUFFER_BIT != 0 {
            fb.clear_stencil(r.clear_stencil, r.stencil[0].write_mask, scissor);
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

    /// `glReadPixels` in C's shape for the formats and types piglit reads: `GL_RGBA` or
    /// `GL_RGB` as `GL_UNSIGNED_BYTE` or `GL_FLOAT`, `GL_DEPTH_COMPONENT` as `GL_FLOAT`,
    /// `GL_STENCIL_INDEX` as `GL_UNSIGNED_BYTE`. Returns the bytes (floats in native byte
    /// order), rows bottom first, each row padded to `GL_PACK_ALIGNMENT`; pixels outside the
    /// surface read as zero. Negative sizes are `GL_INVALID_VALUE`, other formats and types
    /// `GL_INVALID_ENUM`, a missing depth or stencil buffer (or no surface)
    /// `GL_INVALID_OPERATION`; on error the result is empty.
    pub fn read_pixels(
        &mut self,
        x: GLint,
        y: GLint,
        width: GLsizei,
        height: GLsizei,
        format: GLenum,
        ty: GLenum,
    ) -> Vec<u8> {
        let read = self
            .prepare_read()
            .and_then(|()| self.try_read_pixels(x, y, width, height, format, ty));
        match read {
            Ok(v) => v,
            Err(e) => {
                self.record(e);
                Vec::new()
            }
        }
    }

    fn try_read_pixels(
        &self,
        x: GLint,
        y: GLint,
        width: GLsizei,
        height: GLsizei,
        format: GLenum,
        ty: GLenum,
    ) -> Result<Vec<u8>, GlError> {
        if self.immediate.is_some() {
            return Err(GlError::InvalidOperation);
        }
        if width < 0 || height < 0 {
            return Err(GlError::InvalidValue);
        }
        let (channels, float) = match (format, ty) {
            (gl::RGBA, gl::UNSIGNED_BYTE) => (4, false),
            (gl::RGBA, gl::FLOAT) => (4, true),
            (gl::RGB, gl::UNSIGNED_BYTE) => (3, false),
            (gl::RGB, gl::FLOAT) => (3, true),
            (gl::DEPTH_COMPONENT, gl::FLOAT) => (1, true),
            (gl::STENCIL_INDEX, gl::UNSIGNED_BYTE) => (1, false),
            _ => return Err(GlError::InvalidEnum),
        };
        // The read framebuffer and its read buffer (`crate::fbo`).
        let (fb, buffer) = self.read_framebuffer()?;
        if format == gl::DEPTH_COMPONENT && fb.depth_format().is_none()
            || format == gl::STENCIL_INDEX && !fb.has_stencil()
        {
            return Err(GlError::InvalidOperation);
        }
        let color = match format {
            gl::RGBA | gl::RGB => buffer.ok_or(GlError::InvalidOperation)?,
            _ => 0,
        };
        let (w, h) = (width as usize, height as usize);
        let pixel = channels * if float { 4 } else { 1 };
        let align = self.pixel_store.pack.alignment.clamp(1, 8) as usize;
        let row = (w * pixel).div_ceil(align) * align;
        let total = row.checked_mul(h).ok_or(GlError::OutOfMemory)?;
        let mut out = Vec::new();
        out.try_reserve_exact(total)
            .map_err(|_| GlError::OutOfMemory)?;
        out.resize(total, 0);
        // The part of the rectangle inside the surface, read in one piece.
        let x0 = i64::from(x).max(0);
        let y0 = i64::from(y).max(0);
        let x1 = (i64::from(x) + w as i64).min(i64::from(fb.width()));
        let y1 = (i64::from(y) + h as i64).min(i64::from(fb.height()));
        if x0 >= x1 || y0 >= y1 {
            return Ok(out);
        }
        let rect = Rect::new(x0 as i32, y0 as i32, (x1 - x0) as i32, (y1 - y0) as i32);
        let iw = (x1 - x0) as usize;
        let bytes: Vec<u8> = match (format, float) {
            (gl::DEPTH_COMPONENT, _) => fb
                .read_depth(rect)
                .unwrap_or_default()
                .iter()
                .flat_map(|d| d.to_ne_bytes())
                .collect(),
            (gl::STENCIL_INDEX, _) => fb.read_stencil(rect).unwrap_or_default(),
            (_, true) => fb
                .read_rgba_f32(color, rect)
                .unwrap_or_default()
                .chunks_exact(4)
                .flat_map(|c| c[..channels].iter().flat_map(|v| v.to_ne_bytes()))
                .collect(),
            (_, false) => fb
                .read_rgba8(color, rect)
                .unwrap_or_default()
                .chunks_exact(4)
                .flat_map(|c| c[..channels].to_vec())
                .collect(),
        };
        let src_row = iw * pixel;
        let dx = (x0 - i64::from(x)) as usize * pixel;
        for (j, src) in bytes.chunks_exact(src_row).enumerate() {
            let at = (j + (y0 - i64::from(y)) as usize) * row + dx;
            out[at..at + src_row].copy_from_slice(src);
        }
        Ok(out)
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
