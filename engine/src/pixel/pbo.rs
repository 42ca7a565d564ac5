//! Pixel buffer objects as the source and the destination of pixel commands (GL 2.1
//! sections 3.6.1, 3.6.4, 4.3.2 and 6.1, as `ARB_pixel_buffer_object` amends them).
//!
//! In C a command's pointer argument is an offset into the buffer bound to
//! `GL_PIXEL_UNPACK_BUFFER` (commands that unpack) or `GL_PIXEL_PACK_BUFFER` (commands that
//! pack) while one is bound. The Rust API says where the data is instead: the slice forms
//! ([`Context::draw_pixels`], [`Context::read_pixels_into`], ...) always use the caller's
//! memory, the `*_from_buffer` and `*_to_buffer` forms here the bound buffer at an offset,
//! and texture uploads take [`crate::Pixels::Buffer`]. A binding hands a C pointer to the
//! buffer form while [`Context::pixel_buffer_bound`] says a buffer is bound.
//!
//! **Design.** Each form checks its arguments as far as the span of the image depends on
//! them, takes the addressed bytes of the buffer (`Context::unpack_buffer`, which shares
//! the store), or a copy to write into (`Context::pack_into_buffer`), and runs the slice
//! form on them, so that every command has one implementation. Arguments GL rejects give an
//! empty slice to the slice form, which reports them as it does for client memory; the
//! buffer's own errors (no buffer, mapped, misaligned offset, out of range) are
//! `GL_INVALID_OPERATION`. Compiled into a display list, an unpacking command keeps the
//! bytes the buffer holds when it is compiled (section 5.4: a list holds the image), and
//! the buffer's errors are raised when the list executes (Mesa raises them at compilation).

use super::codec;
use super::transfer::{map_index, MAX_PIXEL_MAP_TABLE};
use crate::buffer::datum_size;
use crate::context::Context;
use crate::error::GlError;
use crate::gl::{self, GLenum, GLfloat, GLint, GLsizei};

impl Context {
    /// Records the error of an unpack buffer that cannot be read. Compiled into a display
    /// list, it is raised when the list executes (as a compiled draw's unreadable arrays
    /// are), and now too under `GL_COMPILE_AND_EXECUTE`.
    fn buffer_error(&mut self, e: GlError) {
        if !self.lists.compiling() || self.compile_error(e) {
            self.record(e);
        }
    }

    /// `glDrawPixels` from the pixel unpack buffer: the image starts at byte `offset` of
    /// the buffer, laid out by the unpack state; otherwise as [`Context::draw_pixels`].
    /// `GL_INVALID_OPERATION` also when no unpack buffer is bound, it is mapped, `offset`
    /// is not a multiple of the size of a `ty` datum, or the image passes the buffer's end.
    pub fn draw_pixels_from_buffer(
        &mut self,
        width: GLsizei,
        height: GLsizei,
        format: GLenum,
        ty: GLenum,
        offset: usize,
    ) {
        if width < 0 || height < 0 || codec::parse(format, ty).is_err() {
            return self.draw_pixels(width, height, format, ty, &[]);
        }
        let len = self.client_image_len(false, width, height, format, ty);
        match self.unpack_buffer(offset, len, datum_size(ty)) {
            Ok(src) => self.draw_pixels(width, height, format, ty, src.bytes()),
            Err(e) => self.buffer_error(e),
        }
    }

    /// `glBitmap` from the pixel unpack buffer (the bitmap at byte `offset`, any offset);
    /// otherwise as [`Context::bitmap`], with the buffer errors of
    /// [`Context::draw_pixels_from_buffer`].
    #[allow(clippy::too_many_arguments)] // glBitmap's own parameters and the offset
    pub fn bitmap_from_buffer(
        &mut self,
        width: GLsizei,
        height: GLsizei,
        xorig: GLfloat,
        yorig: GLfloat,
        xmove: GLfloat,
        ymove: GLfloat,
        offset: usize,
    ) {
        if width < 0 || height < 0 {
            return self.bitmap(width, height, xorig, yorig, xmove, ymove, &[]);
        }
        let len = self.client_image_len(false, width, height, gl::COLOR_INDEX, gl::BITMAP);
        match self.unpack_buffer(offset, len, 1) {
            Ok(src) => self.bitmap(width, height, xorig, yorig, xmove, ymove, src.bytes()),
            Err(e) => self.buffer_error(e),
        }
    }

    /// `glPolygonStipple` from the pixel unpack buffer (the 32x32 bitmap at byte `offset`);
    /// otherwise as [`Context::polygon_stipple`], with the buffer errors of
    /// [`Context::draw_pixels_from_buffer`].
    pub fn polygon_stipple_from_buffer(&mut self, offset: usize) {
        let len = self.polygon_stipple_len(false);
        match self.unpack_buffer(offset, len, 1) {
            Ok(src) => self.polygon_stipple(src.bytes()),
            Err(e) => self.buffer_error(e),
        }
    }

    /// `glPixelMapfv`, `glPixelMapuiv` or `glPixelMapusv` (`ty` `GL_FLOAT`,
    /// `GL_UNSIGNED_INT` or `GL_UNSIGNED_SHORT`; another `ty` is `GL_INVALID_ENUM`) from the
    /// pixel unpack buffer: `mapsize` values in the host's byte order at byte `offset`,
    /// which must be a multiple of their size (the pixel store state does not apply);
    /// otherwise as [`Context::pixel_map_fv`], with the buffer errors of
    /// [`Context::draw_pixels_from_buffer`].
    pub fn pixel_map_from_buffer(
        &mut self,
        map: GLenum,
        mapsize: GLint,
        ty: GLenum,
        offset: usize,
    ) {
        let size = match ty {
            gl::FLOAT | gl::UNSIGNED_INT => 4,
            gl::UNSIGNED_SHORT => 2,
            _ => return self.record(GlError::InvalidEnum),
        };
        let n = usize::try_from(mapsize)
            .ok()
            .filter(|n| (1..=MAX_PIXEL_MAP_TABLE).contains(n));
        let bytes = match n {
            // The map and size errors come first, as the slice form reports them.
            Some(n) if map_index(map).is_ok() => match self.unpack_buffer(offset, n * size, size) {
                Ok(src) => src.bytes().to_vec(),
                Err(e) => return self.buffer_error(e),
            },
            _ => Vec::new(),
        };
        match ty {
            gl::FLOAT => {
                let v: Vec<f32> = bytes
                    .chunks_exact(4)
                    .map(|b| f32::from_ne_bytes([b[0], b[1], b[2], b[3]]))
                    .collect();
                self.pixel_map_fv(map, mapsize, &v)
            }
            gl::UNSIGNED_INT => {
                let v: Vec<u32> = bytes
                    .chunks_exact(4)
                    .map(|b| u32::from_ne_bytes([b[0], b[1], b[2], b[3]]))
                    .collect();
                self.pixel_map_uiv(map, mapsize, &v)
            }
            _ => {
                let v: Vec<u16> = bytes
                    .chunks_exact(2)
                    .map(|b| u16::from_ne_bytes([b[0], b[1]]))
                    .collect();
                self.pixel_map_usv(map, mapsize, &v)
            }
        }
    }

    /// The `image_size` bytes at `offset` of the pixel unpack buffer, for a
    /// `glCompressedTex*Image*` call to take as its data (those calls read a size of their
    /// own); `None` with `GL_INVALID_VALUE` for a negative size, or with the buffer errors
    /// of [`Context::draw_pixels_from_buffer`] (any offset is aligned).
    pub fn compressed_data_from_buffer(
        &mut self,
        offset: usize,
        image_size: GLsizei,
    ) -> Option<Vec<u8>> {
        let Ok(len) = usize::try_from(image_size) else {
            self.record(GlError::InvalidValue);
            return None;
        };
        match self.unpack_buffer(offset, len, 1) {
            Ok(src) => Some(src.bytes().to_vec()),
            Err(e) => {
                self.record(e);
                None
            }
        }
    }

    /// `glReadPixels` into the pixel pack buffer: the image is packed at byte `offset` of
    /// the buffer under the pack state, writing only the bytes it addresses; otherwise as
    /// [`Context::read_pixels_into`]. `GL_INVALID_OPERATION` also when no pack buffer is
    /// bound, it is mapped, `offset` is not a multiple of the size of a `ty` datum, or the
    /// image passes the buffer's end.
    #[allow(clippy::too_many_arguments)] // glReadPixels' own parameters
    pub fn read_pixels_to_buffer(
        &mut self,
        x: GLint,
        y: GLint,
        width: GLsizei,
        height: GLsizei,
        format: GLenum,
        ty: GLenum,
        offset: usize,
    ) {
        if width < 0 || height < 0 || codec::parse(format, ty).is_err() {
            return self.read_pixels_into(x, y, width, height, format, ty, &mut []);
        }
        let len = self.client_image_len(true, width, height, format, ty);
        let r = self.pack_into_buffer(offset, len, datum_size(ty), |c, out| {
            c.try_read_pixels_into(x, y, width, height, format, ty, out)
        });
        super::record_result(self, r);
    }

    /// `glGetTexImage` into the pixel pack buffer at byte `offset`; otherwise as
    /// [`Context::get_tex_image_into`], with the buffer errors of
    /// [`Context::read_pixels_to_buffer`].
    pub fn get_tex_image_to_buffer(
        &mut self,
        target: GLenum,
        level: GLint,
        format: GLenum,
        ty: GLenum,
        offset: usize,
    ) {
        let Some(len) = self.tex_image_pack_len(target, level, format, ty) else {
            // No image, or arguments GL rejects: the slice form says which.
            return self.get_tex_image_into(target, level, format, ty, &mut []);
        };
        let r = self.pack_into_buffer(offset, len, datum_size(ty), |c, out| {
            c.try_get_tex_image(target, level, format, ty, Some(out))
                .map(|_| ())
        });
        super::record_result(self, r);
    }

    /// `glGetPolygonStipple` into the pixel pack buffer at byte `offset`; otherwise as
    /// [`Context::get_polygon_stipple`], with the buffer errors of
    /// [`Context::read_pixels_to_buffer`].
    pub fn get_polygon_stipple_to_buffer(&mut self, offset: usize) {
        if self.in_begin_end() {
            return self.record(GlError::InvalidOperation);
        }
        let len = self.polygon_stipple_len(true);
        let r = self.pack_into_buffer(offset, len, 1, |c, out| {
            c.get_polygon_stipple(out);
            Ok(())
        });
        super::record_result(self, r);
    }

    /// `glGetPixelMapfv`, `glGetPixelMapuiv` or `glGetPixelMapusv` (`ty` as for
    /// [`Context::pixel_map_from_buffer`]) into the pixel pack buffer: the map's values in
    /// the host's byte order at byte `offset`, which must be a multiple of their size;
    /// otherwise as [`Context::get_pixel_mapfv`], with the buffer errors of
    /// [`Context::read_pixels_to_buffer`].
    pub fn get_pixel_map_to_buffer(&mut self, map: GLenum, ty: GLenum, offset: usize) {
        let (bytes, size): (Vec<u8>, usize) = match ty {
            gl::FLOAT => (
                self.get_pixel_mapfv(map)
                    .iter()
                    .flat_map(|v| v.to_ne_bytes())
                    .collect(),
                4,
            ),
            gl::UNSIGNED_INT => (
                self.get_pixel_mapuiv(map)
                    .iter()
                    .flat_map(|v| v.to_ne_bytes())
                    .collect(),
                4,
            ),
            gl::UNSIGNED_SHORT => (
                self.get_pixel_mapusv(map)
                    .iter()
                    .flat_map(|v| v.to_ne_bytes())
                    .collect(),
                2,
            ),
            _ => return self.record(GlError::InvalidEnum),
        };
        // Every map holds at least one value: none means the query failed and said why.
        if bytes.is_empty() {
            return;
        }
        let r = self.pack_into_buffer(offset, bytes.len(), size, |_, out| {
            out.copy_from_slice(&bytes);
            Ok(())
        });
        super::record_result(self, r);
    }
}
