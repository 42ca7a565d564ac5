//! `glReadPixels` (GL 2.1 section 4.3.2) with every format and type and the whole pack state.

use super::codec::{self, Format, Groups, Store, Type};
use crate::context::Context;
use crate::error::GlError;
use crate::gl::{self, GLenum, GLint, GLsizei};
use tessera_raster::pipeline_state::Rect;

impl Context {
    /// `glReadPixels` into `out` as C does: the `width x height` rectangle at window (x, y)
    /// of the colour buffer (any colour format; `GL_LUMINANCE` is R + G + B clamped; colours
    /// clamped to [0, 1] as `GL_CLAMP_READ_COLOR` says, [`crate::color_clamp`]), the
    /// depth buffer (`GL_DEPTH_COMPONENT`), the stencil buffer (`GL_STENCIL_INDEX`) or both
    /// (`GL_DEPTH_STENCIL` of `GL_UNSIGNED_INT_24_8`, depth in the high 24 bits),
    /// through the pixel transfer operations (scale, bias and `GL_MAP_COLOR` for colours,
    /// clamped to [0, 1]; scale and bias for depth; shift, offset and `GL_MAP_STENCIL` for
    /// stencil), packed as `format`/`type` under the pack `glPixelStore` state. Only the
    /// bytes (for `GL_BITMAP`, bits) the image addresses are written. Pixels outside the
    /// surface read as zero (GL leaves them undefined).
    ///
    /// Errors: negative sizes, or `out` shorter than the image's span, `GL_INVALID_VALUE`;
    /// unknown formats or types, `GL_BITMAP` with a non-index format, or `GL_DEPTH_STENCIL`
    /// with another type than `GL_UNSIGNED_INT_24_8`, `GL_INVALID_ENUM`;
    /// `GL_COLOR_INDEX` (an RGBA context), a packed type whose component count does not
    /// match the format, `GL_UNSIGNED_INT_24_8` with another format than `GL_DEPTH_STENCIL`, a
    /// missing depth or stencil buffer (either, for `GL_DEPTH_STENCIL`), no surface, or a call inside
    /// `glBegin`/`glEnd` `GL_INVALID_OPERATION`.
    #[allow(clippy::too_many_arguments)] // glReadPixels' own parameters and the destination
    pub fn read_pixels_into(
        &mut self,
        x: GLint,
        y: GLint,
        width: GLsizei,
        height: GLsizei,
        format: GLenum,
        ty: GLenum,
        out: &mut [u8],
    ) {
        let r = self.try_read_pixels_into(x, y, width, height, format, ty, out);
        super::record_result(self, r);
    }

    /// [`Context::read_pixels_into`] returning its error.
    #[allow(clippy::too_many_arguments)] // glReadPixels' own parameters and the destination
    pub(crate) fn try_read_pixels_into(
        &mut self,
        x: GLint,
        y: GLint,
        width: GLsizei,
        height: GLsizei,
        format: GLenum,
        ty: GLenum,
        out: &mut [u8],
    ) -> Result<(), GlError> {
        self.prepare_read()
            .and_then(|()| self.read_pixels_shape(width, height, format, ty))
            .and_then(|(f, t)| self.pack_region(x, y, width as usize, height as usize, f, t, out))
    }

    /// `glReadPixels` returning the bytes: as [`Context::read_pixels_into`] into a buffer of
    /// the image's span rounded up to whole rows (rows bottom first, padded to
    /// `GL_PACK_ALIGNMENT`; floats in native byte order). Empty on error.
    pub fn read_pixels(
        &mut self,
        x: GLint,
        y: GLint,
        width: GLsizei,
        height: GLsizei,
        format: GLenum,
        ty: GLenum,
    ) -> Vec<u8> {
        let r = self
            .prepare_read()
            .and_then(|()| self.read_pixels_shape(width, height, format, ty))
            .and_then(|(f, t)| {
                let ps = &self.pixel_store;
                let store = Store {
                    layout: &ps.pack,
                    swap_bytes: ps.pack_swap_bytes,
                    lsb_first: ps.pack_lsb_first,
                };
                let (w, h) = (width as usize, height as usize);
                let len = codec::image_bytes_rows(&store, w, h, f, t)?;
                let mut out = Vec::new();
                out.try_reserve_exact(len)
                    .map_err(|_| GlError::OutOfMemory)?;
                out.resize(len, 0);
                self.pack_region(x, y, w, h, f, t, &mut out)?;
                Ok(out)
            });
        match r {
            Ok(v) => v,
            Err(e) => {
                self.record(e);
                Vec::new()
            }
        }
    }

    /// The argument checks of `glReadPixels`.
    fn read_pixels_shape(
        &self,
        width: GLsizei,
        height: GLsizei,
        format: GLenum,
        ty: GLenum,
    ) -> Result<(Format, Type), GlError> {
        if self.in_begin_end() {
            return Err(GlError::InvalidOperation);
        }
        if width < 0 || height < 0 {
            return Err(GlError::InvalidValue);
        }
        let (f, t) = codec::parse(format, ty)?;
        // The read framebuffer and its read buffer (`crate::fbo`).
        let (fb, buffer) = self.read_framebuffer()?;
        let ok = match f {
            Format::ColorIndex => false,
            Format::Depth => fb.depth_format().is_some(),
            Format::Stencil => fb.has_stencil(),
            Format::DepthStencil => fb.depth_format().is_some() && fb.has_stencil(),
            Format::Color(_) => buffer.is_some(),
        };
        if ok {
            Ok((f, t))
        } else {
            Err(GlError::InvalidOperation)
        }
    }

    #[allow(clippy::too_many_arguments)] // the region, its format and the destination
    fn pack_region(
        &self,
        x: GLint,
        y: GLint,
        w: usize,
        h: usize,
        f: Format,
        t: Type,
        out: &mut [u8],
    ) -> Result<(), GlError> {
        let ps = &self.pixel_store;
        let store = Store {
            layout: &ps.pack,
            swap_bytes: ps.pack_swap_bytes,
            lsb_first: ps.pack_lsb_first,
        };
        if codec::image_bytes(&store, w, h, f, t)? > out.len() {
            return Err(GlError::InvalidValue);
        }
        let tr = &self.pixel.transfer;
        if f == Format::Color(&[
            codec::Role::R,
            codec::Role::G,
            codec::Role::B,
            codec::Role::A,
        ]) && t == Type::parse(gl::UNSIGNED_BYTE)?
            && tr.color_is_identity()
        {
            return self.pack_rgba8(&store, x, y, w, h, out);
        }
        let maps = &self.pixel.maps;
        let clamp = self.read_clamps();
        let groups = self.read_region(x, y, w, h, f)?;
        let groups = match groups {
            Groups::Color(v) => Groups::Color(
                v.into_iter()
                    .map(|c| tr.color_clamped_if(maps, c, clamp))
                    .collect(),
            ),
            Groups::Depth(v) => Groups::Depth(v.into_iter().map(|d| tr.depth(d)).collect()),
            Groups::Index(v) => Groups::Index(v.into_iter().map(|s| tr.stencil(maps, s)).collect()),
            Groups::DepthStencil(v) => Groups::DepthStencil(
                v.into_iter()
                    .map(|(d, s)| (tr.depth(d), tr.stencil(maps, s)))
                    .collect(),
            ),
        };
        codec::pack(&store, (w, h), f, t, &groups, out)
    }

    /// `GL_RGBA`/`GL_UNSIGNED_BYTE` without transfer: the stored bytes, row by row (the
    /// general path's conversion gives the same bytes, `round(clamp(c) * 255)` of a stored
    /// `k / 255`).
    fn pack_rgba8(
        &self,
        store: &Store,
        x: GLint,
        y: GLint,
        w: usize,
        h: usize,
        out: &mut [u8],
    ) -> Result<(), GlError> {
        let (first, row) = codec::rgba8_rows(store, w)?;
        let (fb, buffer) = self.read_framebuffer()?;
        let buffer = buffer.ok_or(GlError::InvalidOperation)?;
        for j in 0..h {
            out[first + j * row..first + j * row + 4 * w].fill(0);
        }
        let x0 = i64::from(x).max(0);
        let y0 = i64::from(y).max(0);
        let x1 = (i64::from(x) + w as i64).min(i64::from(fb.width()));
        let y1 = (i64::from(y) + h as i64).min(i64::from(fb.height()));
        if x0 >= x1 || y0 >= y1 {
            return Ok(());
        }
        let rect = Rect::new(x0 as i32, y0 as i32, (x1 - x0) as i32, (y1 - y0) as i32);
        let bytes = fb.read_rgba8(buffer, rect).unwrap_or_default();
        let src_row = (x1 - x0) as usize * 4;
        let dx = (x0 - i64::from(x)) as usize * 4;
        for (j, src) in bytes.chunks_exact(src_row).enumerate() {
            let at = first + (j + (y0 - i64::from(y)) as usize) * row + dx;
            out[at..at + src_row].copy_from_slice(src);
        }
        Ok(())
    }
}
