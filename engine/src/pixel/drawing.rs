//! `glDrawPixels` (GL 2.1 section 3.6.4), `glBitmap` (3.7) and `glCopyPixels` (4.3.3): the
//! image is unpacked ([`super::codec`]), transferred ([`super::transfer`]) and drawn as
//! fragments at the raster position ([`super::fragments`]).

use tessera_raster::pipeline_state::Rect;

use super::codec::{self, Format, Groups, Store, Type};
use super::fragments::{Ops, PerPixel, PixelRect};
use crate::context::Context;
use crate::error::GlError;
use crate::gl::{self, GLenum, GLfloat, GLint, GLsizei};
use crate::lists::compiled;

/// What a rectangle of pixels becomes before it is drawn.
pub(crate) enum Transferred {
    /// Colours, clamped.
    Color(Vec<[f32; 4]>),
    /// Depths, clamped.
    Depth(Vec<f32>),
    /// Stencil values, masked to the 8-bit buffer.
    Stencil(Vec<u8>),
    /// Depths and stencil values (`GL_DEPTH_STENCIL`).
    DepthStencil(Vec<f32>, Vec<u8>),
}

impl Context {
    /// `glDrawPixels`: a `width x height` image of `format`/`type` from `pixels` (under the
    /// unpack `glPixelStore` state), transferred and zoomed, drawn at the raster position as
    /// fragments: colour formats and `GL_COLOR_INDEX` (through the `I_TO_*` maps) with the
    /// raster position's depth, `GL_DEPTH_COMPONENT` with the raster colour, both through
    /// every per-fragment operation; `GL_STENCIL_INDEX` written to the stencil buffer under
    /// the scissor test and stencil write mask only; `GL_DEPTH_STENCIL` (of
    /// `GL_UNSIGNED_INT_24_8`) written to the depth buffer under the scissor test and depth
    /// write mask only, and to the stencil buffer as `GL_STENCIL_INDEX` is, with no colour
    /// (what Mesa's llvmpipe does: the depth and stencil tests do not apply). Nothing is
    /// drawn while the raster position is invalid.
    ///
    /// Errors: negative sizes `GL_INVALID_VALUE`; an unknown format or type, or `GL_BITMAP`
    /// with a non-index format, or `GL_DEPTH_STENCIL` with another type than
    /// `GL_UNSIGNED_INT_24_8`, `GL_INVALID_ENUM`; a packed type whose component count does
    /// not match the format, a depth or stencil format without that buffer (both for
    /// `GL_DEPTH_STENCIL`; or without a surface), or a call inside `glBegin`/`glEnd`
    /// `GL_INVALID_OPERATION`; a slice shorter than the image's span `GL_INVALID_VALUE`.
    pub fn draw_pixels(
        &mut self,
        width: GLsizei,
        height: GLsizei,
        format: GLenum,
        ty: GLenum,
        pixels: &[u8],
    ) {
        compiled!(self, {
            let (pixels, store) = (pixels.to_vec(), self.pixel_store);
            move |c| c.unpacked(store, |c| c.draw_pixels(width, height, format, ty, &pixels))
        });
        let r = self.try_draw_pixels(width, height, format, ty, pixels);
        super::record_result(self, r);
    }

    fn try_draw_pixels(
        &mut self,
        width: GLsizei,
        height: GLsizei,
        format: GLenum,
        ty: GLenum,
        pixels: &[u8],
    ) -> Result<(), GlError> {
        if self.in_begin_end() {
            return Err(GlError::InvalidOperation);
        }
        if width < 0 || height < 0 {
            return Err(GlError::InvalidValue);
        }
        let (f, t) = codec::parse(format, ty)?;
        self.check_buffer_for(f)?;
        if !self.pixel.raster.valid || self.pixel_primitive(gl::DRAW_PIXEL_TOKEN) {
            return Ok(());
        }
        let (w, h) = (width as usize, height as usize);
        let ps = &self.pixel_store;
        let store = Store {
            layout: &ps.unpack,
            swap_bytes: ps.unpack_swap_bytes,
            lsb_first: ps.unpack_lsb_first,
        };
        let groups = codec::unpack(&store, (w, h), f, t, pixels)?;
        let image = self.transfer_groups(f, groups);
        let origin = self.rectangle_origin();
        let zoom = self.pixel.zoom;
        self.draw_transferred(origin, zoom, (w, h), &image)
    }

    /// The window position of a pixel rectangle's corner: the raster position rounded to
    /// the nearest integers, as Mesa does (`IROUND` in `_mesa_DrawPixels` and
    /// `_mesa_CopyPixels`); section 3.6.5 places it at the raster position itself, which
    /// only a fractional raster position tells apart.
    fn rectangle_origin(&self) -> [f32; 2] {
        let w = self.pixel.raster.window;
        [(w[0] + 0.5).floor(), (w[1] + 0.5).floor()]
    }

    /// `GL_INVALID_OPERATION` for a depth or stencil format without that buffer (without
    /// either for `GL_DEPTH_STENCIL`).
    fn check_buffer_for(&self, f: Format) -> Result<(), GlError> {
        // The draw framebuffer's depth and stencil bits (`crate::fbo`).
        let bits = self.draw_framebuffer_bits();
        let missing = match f {
            Format::Depth => bits[4] == 0,
            Format::Stencil => bits[5] == 0,
            Format::DepthStencil => bits[4] == 0 || bits[5] == 0,
            _ => false,
        };
        if missing {
            Err(GlError::InvalidOperation)
        } else {
            Ok(())
        }
    }

    /// Applies the pixel transfer operations to unpacked groups of format `f`.
    fn transfer_groups(&self, f: Format, groups: Groups) -> Transferred {
        let t = &self.pixel.transfer;
        let maps = &self.pixel.maps;
        match (f, groups) {
            (Format::Stencil, Groups::Index(v)) => Transferred::Stencil(
                v.into_iter()
                    .map(|i| (t.stencil(maps, i) & 0xff) as u8)
                    .collect(),
            ),
            (_, Groups::Index(v)) => Transferred::Color(
                v.into_iter()
                    .map(|i| t.index_to_color(maps, i).map(|c| c as f32))
                    .collect(),
            ),
            (_, Groups::Depth(v)) => {
                Transferred::Depth(v.into_iter().map(|d| t.depth(d) as f32).collect())
            }
            (_, Groups::DepthStencil(v)) => Transferred::DepthStencil(
                v.iter().map(|&(d, _)| t.depth(d) as f32).collect(),
                v.iter()
                    .map(|&(_, s)| (t.stencil(maps, s) & 0xff) as u8)
                    .collect(),
            ),
            (_, Groups::Color(v)) => Transferred::Color(
                v.into_iter()
                    .map(|c| t.color(maps, c).map(|x| x as f32))
                    .collect(),
            ),
        }
    }

    /// Draws a transferred image at `origin` with `zoom`.
    fn draw_transferred(
        &mut self,
        origin: [f32; 2],
        zoom: [f32; 2],
        size: (usize, usize),
        image: &Transferred,
    ) -> Result<(), GlError> {
        let rp = self.pixel.raster.clone();
        let mut rect = PixelRect {
            origin,
            zoom,
            size,
            color: PerPixel::Constant(rp.color),
            depth: PerPixel::Constant(rp.window[2].clamp(0.0, 1.0)),
            keep: None,
        };
        match image {
            Transferred::Color(c) => {
                rect.color = PerPixel::Image(c);
                self.draw_pixel_rect(&rect, Ops::All)
            }
            Transferred::Depth(d) => {
                rect.depth = PerPixel::Image(d);
                self.draw_pixel_rect(&rect, Ops::All)
            }
            Transferred::Stencil(s) => self.draw_stencil_rect(&rect, s),
            Transferred::DepthStencil(d, s) => {
                let depth = PixelRect {
                    depth: PerPixel::Image(d),
                    ..rect
                };
                self.draw_pixel_rect(&depth, Ops::DepthWrite)?;
                self.draw_stencil_rect(&rect, s)
            }
        }
    }

    /// Writes the stencil values `s` over `rect`: one pass per distinct value, since the
    /// rasterizer writes stencil values only through the stencil operations, whose
    /// reference is one per draw.
    fn draw_stencil_rect(&mut self, rect: &PixelRect, s: &[u8]) -> Result<(), GlError> {
        let mut seen = [false; 256];
        for &v in s.iter() {
            seen[v as usize] = true;
        }
        for value in (0..256).filter(|&v| seen[v]) {
            let keep: Vec<bool> = s.iter().map(|&v| v as usize == value).collect();
            let pass = PixelRect {
                keep: Some(&keep),
                ..*rect
            };
            self.draw_pixel_rect(&pass, Ops::Stencil(value as u8))?;
        }
        Ok(())
    }

    /// `glBitmap`: the ones of a `width x height` bitmap (unpacked as `GL_COLOR_INDEX`,
    /// `GL_BITMAP` under the unpack state) become fragments of the raster colour and depth
    /// with the lower left corner at `floor(raster - origin)`, unzoomed; then the raster
    /// position moves by (`xmove`, `ymove`). While the raster position is invalid nothing
    /// happens, the move included (section 3.7). `bitmap` may be empty when the size is 0
    /// (a pure move). Negative sizes are `GL_INVALID_VALUE`, a short slice too; inside
    /// `glBegin`/`glEnd` `GL_INVALID_OPERATION`.
    #[allow(clippy::too_many_arguments)] // glBitmap's own parameters
    pub fn bitmap(
        &mut self,
        width: GLsizei,
        height: GLsizei,
        xorig: GLfloat,
        yorig: GLfloat,
        xmove: GLfloat,
        ymove: GLfloat,
        bitmap: &[u8],
    ) {
        compiled!(self, {
            let (bitmap, store) = (bitmap.to_vec(), self.pixel_store);
            move |c| {
                c.unpacked(store, |c| {
                    c.bitmap(width, height, xorig, yorig, xmove, ymove, &bitmap)
                })
            }
        });
        let r = self.try_bitmap(width, height, [xorig, yorig], [xmove, ymove], bitmap);
        super::record_result(self, r);
    }

    fn try_bitmap(
        &mut self,
        width: GLsizei,
        height: GLsizei,
        orig: [f32; 2],
        step: [f32; 2],
        bitmap: &[u8],
    ) -> Result<(), GlError> {
        if self.in_begin_end() {
            return Err(GlError::InvalidOperation);
        }
        if width < 0 || height < 0 {
            return Err(GlError::InvalidValue);
        }
        if !self.pixel.raster.valid {
            return Ok(());
        }
        let (w, h) = (width as usize, height as usize);
        if !self.pixel_primitive(gl::BITMAP_TOKEN) && w > 0 && h > 0 {
            let ps = &self.pixel_store;
            let store = Store {
                layout: &ps.unpack,
                swap_bytes: ps.unpack_swap_bytes,
                lsb_first: ps.unpack_lsb_first,
            };
            let Groups::Index(bits) =
                codec::unpack(&store, (w, h), Format::ColorIndex, Type::Bitmap, bitmap)?
            else {
                return Err(GlError::InvalidOperation);
            };
            let keep: Vec<bool> = bits.iter().map(|&b| b != 0).collect();
            let rp = self.pixel.raster.clone();
            let rect = PixelRect {
                origin: [
                    (rp.window[0] - orig[0]).floor(),
                    (rp.window[1] - orig[1]).floor(),
                ],
                zoom: [1.0, 1.0],
                size: (w, h),
                color: PerPixel::Constant(rp.color),
                depth: PerPixel::Constant(rp.window[2].clamp(0.0, 1.0)),
                keep: Some(&keep),
            };
            self.draw_pixel_rect(&rect, Ops::All)?;
        }
        let rp = &mut self.pixel.raster;
        rp.window[0] += step[0];
        rp.window[1] += step[1];
        Ok(())
    }

    /// `glCopyPixels`: the `width x height` rectangle at window (x, y) of the colour
    /// (`GL_COLOR`), depth (`GL_DEPTH`), stencil (`GL_STENCIL`) or depth and stencil
    /// (`GL_DEPTH_STENCIL`, `EXT_packed_depth_stencil`) buffers, transferred as
    /// `glReadPixels` then `glDrawPixels` would (without unpacking), drawn at the raster
    /// position with the zoom. Source pixels outside the surface make no fragments. An
    /// unknown type is `GL_INVALID_ENUM`, negative sizes `GL_INVALID_VALUE`, a missing depth
    /// or stencil buffer `GL_INVALID_OPERATION`, as is a call inside `glBegin`/`glEnd`.
    pub fn copy_pixels(&mut self, x: GLint, y: GLint, width: GLsizei, height: GLsizei, ty: GLenum) {
        compiled!(self, move |c| c.copy_pixels(x, y, width, height, ty));
        let r = self.try_copy_pixels(x, y, width, height, ty);
        super::record_result(self, r);
    }

    fn try_copy_pixels(
        &mut self,
        x: GLint,
        y: GLint,
        width: GLsizei,
        height: GLsizei,
        ty: GLenum,
    ) -> Result<(), GlError> {
        if self.in_begin_end() {
            return Err(GlError::InvalidOperation);
        }
        if width < 0 || height < 0 {
            return Err(GlError::InvalidValue);
        }
        let f = match ty {
            gl::COLOR => Format::Color(&[]),
            gl::DEPTH => Format::Depth,
            gl::STENCIL => Format::Stencil,
            gl::DEPTH_STENCIL => Format::DepthStencil,
            _ => return Err(GlError::InvalidEnum),
        };
        self.check_buffer_for(f)?;
        if !self.pixel.raster.valid || self.pixel_primitive(gl::COPY_PIXEL_TOKEN) {
            return Ok(());
        }
        if !self.has_draw_target() {
            return Ok(());
        }
        // Only the part of the source inside the read framebuffer (`crate::fbo`) is copied
        // (its other pixels are undefined), moved by as much, zoomed, at the destination:
        // Mesa's clipping.
        self.prepare_read()?;
        let Ok((fb, _)) = self.read_framebuffer() else {
            return Ok(());
        };
        let (fw, fh) = (fb.width(), fb.height());
        let x0 = i64::from(x).max(0);
        let y0 = i64::from(y).max(0);
        let x1 = (i64::from(x) + i64::from(width)).min(i64::from(fw));
        let y1 = (i64::from(y) + i64::from(height)).min(i64::from(fh));
        if x0 >= x1 || y0 >= y1 {
            return Ok(());
        }
        let (w, h) = ((x1 - x0) as usize, (y1 - y0) as usize);
        let groups = self.read_region(x0 as i32, y0 as i32, w, h, f)?;
        let image = self.transfer_groups(f, groups);
        let zoom = self.pixel.zoom;
        let o = self.rectangle_origin();
        let origin = [
            o[0] + zoom[0] * (x0 - i64::from(x)) as f32,
            o[1] + zoom[1] * (y0 - i64::from(y)) as f32,
        ];
        self.draw_transferred(origin, zoom, (w, h), &image)
    }

    /// The `w x h` rectangle at (x, y) of the buffer `f` names (`Format::Color` for the
    /// colour buffer, as RGBA), before transfer; pixels outside the surface read as zero.
    /// `GL_OUT_OF_MEMORY` when the rectangle does not fit in memory.
    pub(crate) fn read_region(
        &self,
        x: GLint,
        y: GLint,
        w: usize,
        h: usize,
        f: Format,
    ) -> Result<Groups, GlError> {
        let n = w.checked_mul(h).ok_or(GlError::OutOfMemory)?;
        let mut groups = match f {
            Format::Depth => Groups::Depth(alloc(n, 0.0)?),
            Format::DepthStencil => Groups::DepthStencil(alloc(n, (0.0, 0))?),
            Format::Stencil | Format::ColorIndex => Groups::Index(alloc(n, 0)?),
            Format::Color(_) => Groups::Color(alloc(n, [0.0; 4])?),
        };
        // The read framebuffer after `prepare_read` (`crate::fbo`).
        let Ok((fb, buffer)) = self.read_framebuffer() else {
            return Ok(groups);
        };
        let buffer = buffer.unwrap_or(0);
        let x0 = i64::from(x).max(0);
        let y0 = i64::from(y).max(0);
        let x1 = (i64::from(x) + w as i64).min(i64::from(fb.width()));
        let y1 = (i64::from(y) + h as i64).min(i64::from(fb.height()));
        if x0 >= x1 || y0 >= y1 {
            return Ok(groups);
        }
        let rect = Rect::new(x0 as i32, y0 as i32, (x1 - x0) as i32, (y1 - y0) as i32);
        let iw = (x1 - x0) as usize;
        let dx = (x0 - i64::from(x)) as usize;
        let dy = (y0 - i64::from(y)) as usize;
        let at = |k: usize| (k / iw + dy) * w + dx + k % iw;
        // 24-bit values exactly (k / (2^24 - 1) in f64), so 32-bit packing is exact.
        let depth = || -> Vec<f64> {
            match fb.depth_format() {
                Some(tessera_raster::DepthFormat::D24) => fb
                    .read_depth_d24(rect)
                    .unwrap_or_default()
                    .into_iter()
                    .map(|v| f64::from(v) / f64::from(tessera_raster::framebuffer::D24_MAX))
                    .collect(),
                _ => fb
                    .read_depth(rect)
                    .unwrap_or_default()
                    .into_iter()
                    .map(f64::from)
                    .collect(),
            }
        };
        let stencil = || fb.read_stencil(rect).unwrap_or_default();
        match &mut groups {
            Groups::Depth(out) => {
                for (k, v) in depth().into_iter().enumerate() {
                    out[at(k)] = v;
                }
            }
            Groups::DepthStencil(out) => {
                for (k, v) in depth().into_iter().enumerate() {
                    out[at(k)].0 = v;
                }
                for (k, s) in stencil().into_iter().enumerate() {
                    out[at(k)].1 = i64::from(s);
                }
            }
            Groups::Index(out) => {
                for (k, s) in stencil().into_iter().enumerate() {
                    out[at(k)] = i64::from(s);
                }
            }
            Groups::Color(out) => {
                // 8-bit channels exactly (k / 255 in f64), so 16- and 32-bit packing is exact.
                if fb.color_formats().get(buffer) == Some(&tessera_raster::ColorFormat::Rgba8) {
                    let px = fb.read_rgba8(buffer, rect).unwrap_or_default();
                    for (k, c) in px.chunks_exact(4).enumerate() {
                        out[at(k)] = [0, 1, 2, 3].map(|i| f64::from(c[i]) / 255.0);
                    }
                } else {
                    let px = fb.read_rgba_f32(buffer, rect).unwrap_or_default();
                    for (k, c) in px.chunks_exact(4).enumerate() {
                        out[at(k)] = [0, 1, 2, 3].map(|i| f64::from(c[i]));
                    }
                }
            }
        }
        Ok(groups)
    }
}

/// `n` copies of `v`, or `GL_OUT_OF_MEMORY`.
fn alloc<T: Clone>(n: usize, v: T) -> Result<Vec<T>, GlError> {
    let mut out = Vec::new();
    out.try_reserve_exact(n).map_err(|_| GlError::OutOfMemory)?;
    out.resize(n, v);
    Ok(out)
}
