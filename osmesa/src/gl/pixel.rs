//! Pixel operations: the raster position, pixel rectangles and bitmaps, pixel transfer and
//! maps, copies between the framebuffer and textures, rectangles and the accumulation
//! buffer.
//!
//! A client image pointer carries no size: the bytes GL reads or writes are the span the
//! unpack or pack state gives for the image (`Context::client_image_len`). While a pixel
//! unpack (pack) buffer is bound, the pointer of a command that unpacks (packs) is an
//! offset into it and is never dereferenced: the engine's `*_from_buffer`
//! (`*_to_buffer`) form takes it.

use std::ffi::c_void;

use tessera_engine::{Context, GlError};

use super::{arr, out, slice};
use crate::types::*;

// GL_COLOR_INDEX, GL_BITMAP: how glBitmap's image is laid out.
const GL_COLOR_INDEX: GLenum = 0x1900;
const GL_BITMAP: GLenum = 0x1A00;
// The value types of the pixel map calls.
const GL_UNSIGNED_SHORT: GLenum = 0x1403;
const GL_UNSIGNED_INT: GLenum = 0x1405;
const GL_FLOAT: GLenum = 0x1406;

/// The client image at `p` for an unpacking call (empty for NULL, which GL reads as no
/// data only for a zero-sized image).
///
/// # Safety
/// `p` is NULL or addresses the image the unpack state lays out.
unsafe fn unpacked<'a>(
    c: &Context,
    w: GLsizei,
    h: GLsizei,
    format: GLenum,
    ty: GLenum,
    p: *const c_void,
) -> &'a [u8] {
    slice(p.cast::<u8>(), c.client_image_len(false, w, h, format, ty))
}

/// The caller's memory at `p` for a packing call.
///
/// # Safety
/// `p` is NULL or has room for the image the pack state lays out.
unsafe fn packed<'a>(
    c: &Context,
    w: GLsizei,
    h: GLsizei,
    format: GLenum,
    ty: GLenum,
    p: *mut c_void,
) -> &'a mut [u8] {
    let len = c.client_image_len(true, w, h, format, ty);
    if p.is_null() || len == 0 {
        return &mut [];
    }
    // SAFETY: per the contract.
    unsafe { std::slice::from_raw_parts_mut(p.cast::<u8>(), len) }
}

/// `glGetTexImage`: the level's size decides how much the caller receives.
///
/// # Safety
/// As `glGetTexImage`'s arguments.
unsafe fn get_tex_image(
    c: &mut Context,
    target: GLenum,
    level: GLint,
    format: GLenum,
    ty: GLenum,
    pixels: *mut c_void,
) {
    // GL_TEXTURE_WIDTH, GL_TEXTURE_HEIGHT, GL_TEXTURE_DEPTH; the engine reports a bad
    // target or level itself.
    let size = |c: &mut Context, pname| {
        c.get_tex_level_parameter_iv(target, level, pname)
            .unwrap_or(0)
    };
    if c.pixel_buffer_bound(true) {
        return c.get_tex_image_to_buffer(target, level, format, ty, pixels as usize);
    }
    let (w, h, d) = (size(c, 0x1000), size(c, 0x1001), size(c, 0x8071).max(1));
    let _ = c.get_error();
    let dst = packed(c, w, h.saturating_mul(d), format, ty, pixels);
    c.get_tex_image_into(target, level, format, ty, dst)
}

/// The compressed-image calls read `imageSize` bytes: of the caller's memory, or copied
/// from the pixel unpack buffer at the offset `data` while one is bound.
///
/// # Safety
/// `data` is NULL or addresses `size` bytes, or is an offset while an unpack buffer is bound.
unsafe fn compressed<'a>(
    c: &mut Context,
    size: GLsizei,
    data: *const c_void,
) -> Option<std::borrow::Cow<'a, [u8]>> {
    if c.pixel_buffer_bound(false) {
        return c
            .compressed_data_from_buffer(data as usize, size)
            .map(std::borrow::Cow::Owned);
    }
    if size < 0 {
        c.record_error(GlError::InvalidValue);
        return None;
    }
    Some(std::borrow::Cow::Borrowed(slice(data.cast::<u8>(), size)))
}

/// `glPixelMap*v`: `mapsize` values at `values`, or at that offset of the pixel unpack buffer
/// while one is bound (`ty` the values' GL type).
///
/// # Safety
/// `values` is NULL or addresses `mapsize` values, or is an offset while an unpack buffer is
/// bound.
unsafe fn pixel_map<T: Copy>(
    c: &mut Context,
    map: GLenum,
    mapsize: GLsizei,
    ty: GLenum,
    values: *const T,
    set: fn(&mut Context, GLenum, GLsizei, &[T]),
) {
    if c.pixel_buffer_bound(false) {
        c.pixel_map_from_buffer(map, mapsize, ty, values as usize)
    } else {
        set(c, map, mapsize, slice(values, mapsize))
    }
}

/// `glGetPixelMap*v`: the map's values to `values`, or to that offset of the pixel pack
/// buffer while one is bound (`ty` the values' GL type).
///
/// # Safety
/// `values` is NULL or has room for the map, or is an offset while a pack buffer is bound.
unsafe fn get_pixel_map<T: Copy>(
    c: &mut Context,
    map: GLenum,
    ty: GLenum,
    values: *mut T,
    get: fn(&mut Context, GLenum) -> Vec<T>,
) {
    if c.pixel_buffer_bound(true) {
        c.get_pixel_map_to_buffer(map, ty, values as usize)
    } else {
        out(values, &get(c, map))
    }
}

entries! {
    fn glRasterPos2s(x: GLshort, y: GLshort) = gl |c| c.raster_pos_2s(x, y);
    fn glRasterPos2sv(v: *const GLshort) = gl |c| if let Some(v) = arr(v) { c.raster_pos_2sv(&v) };
    fn glRasterPos2i(x: GLint, y: GLint) = gl |c| c.raster_pos_2i(x, y);
    fn glRasterPos2iv(v: *const GLint) = gl |c| if let Some(v) = arr(v) { c.raster_pos_2iv(&v) };
    fn glRasterPos2f(x: GLfloat, y: GLfloat) = gl |c| c.raster_pos_2f(x, y);
    fn glRasterPos2fv(v: *const GLfloat) = gl |c| if let Some(v) = arr(v) { c.raster_pos_2fv(&v) };
    fn glRasterPos2d(x: GLdouble, y: GLdouble) = gl |c| c.raster_pos_2d(x, y);
    fn glRasterPos2dv(v: *const GLdouble) = gl |c| if let Some(v) = arr(v) { c.raster_pos_2dv(&v) };
    fn glRasterPos3s(x: GLshort, y: GLshort, z: GLshort) = gl |c| c.raster_pos_3s(x, y, z);
    fn glRasterPos3sv(v: *const GLshort) = gl |c| if let Some(v) = arr(v) { c.raster_pos_3sv(&v) };
    fn glRasterPos3i(x: GLint, y: GLint, z: GLint) = gl |c| c.raster_pos_3i(x, y, z);
    fn glRasterPos3iv(v: *const GLint) = gl |c| if let Some(v) = arr(v) { c.raster_pos_3iv(&v) };
    fn glRasterPos3f(x: GLfloat, y: GLfloat, z: GLfloat) = gl |c| c.raster_pos_3f(x, y, z);
    fn glRasterPos3fv(v: *const GLfloat) = gl |c| if let Some(v) = arr(v) { c.raster_pos_3fv(&v) };
    fn glRasterPos3d(x: GLdouble, y: GLdouble, z: GLdouble) = gl |c| c.raster_pos_3d(x, y, z);
    fn glRasterPos3dv(v: *const GLdouble) = gl |c| if let Some(v) = arr(v) { c.raster_pos_3dv(&v) };
    fn glRasterPos4s(x: GLshort, y: GLshort, z: GLshort, w: GLshort) = gl |c| c.raster_pos_4s(x, y, z, w);
    fn glRasterPos4sv(v: *const GLshort) = gl |c| if let Some(v) = arr(v) { c.raster_pos_4sv(&v) };
    fn glRasterPos4i(x: GLint, y: GLint, z: GLint, w: GLint) = gl |c| c.raster_pos_4i(x, y, z, w);
    fn glRasterPos4iv(v: *const GLint) = gl |c| if let Some(v) = arr(v) { c.raster_pos_4iv(&v) };
    fn glRasterPos4f(x: GLfloat, y: GLfloat, z: GLfloat, w: GLfloat) = gl |c| c.raster_pos_4f(x, y, z, w);
    fn glRasterPos4fv(v: *const GLfloat) = gl |c| if let Some(v) = arr(v) { c.raster_pos_4fv(&v) };
    fn glRasterPos4d(x: GLdouble, y: GLdouble, z: GLdouble, w: GLdouble) = gl |c| c.raster_pos_4d(x, y, z, w);
    fn glRasterPos4dv(v: *const GLdouble) = gl |c| if let Some(v) = arr(v) { c.raster_pos_4dv(&v) };
    fn glWindowPos2s(x: GLshort, y: GLshort) = gl |c| c.window_pos_2s(x, y);
    fn glWindowPos2sv(v: *const GLshort) = gl |c| if let Some(v) = arr(v) { c.window_pos_2sv(&v) };
    fn glWindowPos2i(x: GLint, y: GLint) = gl |c| c.window_pos_2i(x, y);
    fn glWindowPos2iv(v: *const GLint) = gl |c| if let Some(v) = arr(v) { c.window_pos_2iv(&v) };
    fn glWindowPos2f(x: GLfloat, y: GLfloat) = gl |c| c.window_pos_2f(x, y);
    fn glWindowPos2fv(v: *const GLfloat) = gl |c| if let Some(v) = arr(v) { c.window_pos_2fv(&v) };
    fn glWindowPos2d(x: GLdouble, y: GLdouble) = gl |c| c.window_pos_2d(x, y);
    fn glWindowPos2dv(v: *const GLdouble) = gl |c| if let Some(v) = arr(v) { c.window_pos_2dv(&v) };
    fn glWindowPos3s(x: GLshort, y: GLshort, z: GLshort) = gl |c| c.window_pos_3s(x, y, z);
    fn glWindowPos3sv(v: *const GLshort) = gl |c| if let Some(v) = arr(v) { c.window_pos_3sv(&v) };
    fn glWindowPos3i(x: GLint, y: GLint, z: GLint) = gl |c| c.window_pos_3i(x, y, z);
    fn glWindowPos3iv(v: *const GLint) = gl |c| if let Some(v) = arr(v) { c.window_pos_3iv(&v) };
    fn glWindowPos3f(x: GLfloat, y: GLfloat, z: GLfloat) = gl |c| c.window_pos_3f(x, y, z);
    fn glWindowPos3fv(v: *const GLfloat) = gl |c| if let Some(v) = arr(v) { c.window_pos_3fv(&v) };
    fn glWindowPos3d(x: GLdouble, y: GLdouble, z: GLdouble) = gl |c| c.window_pos_3d(x, y, z);
    fn glWindowPos3dv(v: *const GLdouble) = gl |c| if let Some(v) = arr(v) { c.window_pos_3dv(&v) };
    fn glRects(x1: GLshort, y1: GLshort, x2: GLshort, y2: GLshort) = gl |c| c.rect_s(x1, y1, x2, y2);
    fn glRectsv(v1: *const GLshort, v2: *const GLshort) = gl |c| if let (Some(a), Some(b)) = (arr(v1), arr(v2)) { c.rect_sv(&a, &b) };
    fn glRecti(x1: GLint, y1: GLint, x2: GLint, y2: GLint) = gl |c| c.rect_i(x1, y1, x2, y2);
    fn glRectiv(v1: *const GLint, v2: *const GLint) = gl |c| if let (Some(a), Some(b)) = (arr(v1), arr(v2)) { c.rect_iv(&a, &b) };
    fn glRectf(x1: GLfloat, y1: GLfloat, x2: GLfloat, y2: GLfloat) = gl |c| c.rect_f(x1, y1, x2, y2);
    fn glRectfv(v1: *const GLfloat, v2: *const GLfloat) = gl |c| if let (Some(a), Some(b)) = (arr(v1), arr(v2)) { c.rect_fv(&a, &b) };
    fn glRectd(x1: GLdouble, y1: GLdouble, x2: GLdouble, y2: GLdouble) = gl |c| c.rect_d(x1, y1, x2, y2);
    fn glRectdv(v1: *const GLdouble, v2: *const GLdouble) = gl |c| if let (Some(a), Some(b)) = (arr(v1), arr(v2)) { c.rect_dv(&a, &b) };
    fn glDrawPixels(width: GLsizei, height: GLsizei, format: GLenum, type_: GLenum, pixels: *const c_void) = gl |c| {
        if c.pixel_buffer_bound(false) {
            return c.draw_pixels_from_buffer(width, height, format, type_, pixels as usize);
        }
        let data = unpacked(c, width, height, format, type_, pixels);
        c.draw_pixels(width, height, format, type_, data)
    };
    fn glBitmap(width: GLsizei, height: GLsizei, xorig: GLfloat, yorig: GLfloat, xmove: GLfloat, ymove: GLfloat, bitmap: *const GLubyte) = gl |c| {
        if c.pixel_buffer_bound(false) {
            return c.bitmap_from_buffer(width, height, xorig, yorig, xmove, ymove, bitmap as usize);
        }
        let data = unpacked(c, width, height, GL_COLOR_INDEX, GL_BITMAP, bitmap.cast());
        c.bitmap(width, height, xorig, yorig, xmove, ymove, data)
    };
    fn glCopyPixels(x: GLint, y: GLint, width: GLsizei, height: GLsizei, type_: GLenum) = gl |c| c.copy_pixels(x, y, width, height, type_);
    fn glPixelZoom(xfactor: GLfloat, yfactor: GLfloat) = gl |c| c.pixel_zoom(xfactor, yfactor);
    fn glPixelTransferf(pname: GLenum, param: GLfloat) = gl |c| c.pixel_transfer_f(pname, param);
    fn glPixelTransferi(pname: GLenum, param: GLint) = gl |c| c.pixel_transfer_i(pname, param);
    fn glPixelMapfv(map: GLenum, mapsize: GLsizei, values: *const GLfloat) = gl |c| pixel_map(c, map, mapsize, GL_FLOAT, values, Context::pixel_map_fv);
    fn glPixelMapuiv(map: GLenum, mapsize: GLsizei, values: *const GLuint) = gl |c| pixel_map(c, map, mapsize, GL_UNSIGNED_INT, values, Context::pixel_map_uiv);
    fn glPixelMapusv(map: GLenum, mapsize: GLsizei, values: *const GLushort) = gl |c| pixel_map(c, map, mapsize, GL_UNSIGNED_SHORT, values, Context::pixel_map_usv);
    fn glGetPixelMapfv(map: GLenum, values: *mut GLfloat) = gl |c| get_pixel_map(c, map, GL_FLOAT, values, Context::get_pixel_mapfv);
    fn glGetPixelMapuiv(map: GLenum, values: *mut GLuint) = gl |c| get_pixel_map(c, map, GL_UNSIGNED_INT, values, Context::get_pixel_mapuiv);
    fn glGetPixelMapusv(map: GLenum, values: *mut GLushort) = gl |c| get_pixel_map(c, map, GL_UNSIGNED_SHORT, values, Context::get_pixel_mapusv);
    fn glReadPixels(x: GLint, y: GLint, width: GLsizei, height: GLsizei, format: GLenum, type_: GLenum, pixels: *mut c_void) = gl |c| {
        if c.pixel_buffer_bound(true) {
            return c.read_pixels_to_buffer(x, y, width, height, format, type_, pixels as usize);
        }
        let dst = packed(c, width, height, format, type_, pixels);
        c.read_pixels_into(x, y, width, height, format, type_, dst)
    };
    fn glCopyTexImage1D(target: GLenum, level: GLint, internalformat: GLenum, x: GLint, y: GLint, width: GLsizei, border: GLint) = gl |c| c.copy_tex_image_1d(target, level, internalformat, x, y, width, border);
    fn glCopyTexImage2D(target: GLenum, level: GLint, internalformat: GLenum, x: GLint, y: GLint, width: GLsizei, height: GLsizei, border: GLint) = gl |c| c.copy_tex_image_2d(target, level, internalformat, x, y, width, height, border);
    fn glCopyTexSubImage1D(target: GLenum, level: GLint, xoffset: GLint, x: GLint, y: GLint, width: GLsizei) = gl |c| c.copy_tex_sub_image_1d(target, level, xoffset, x, y, width);
    fn glCopyTexSubImage2D(target: GLenum, level: GLint, xoffset: GLint, yoffset: GLint, x: GLint, y: GLint, width: GLsizei, height: GLsizei) = gl |c| c.copy_tex_sub_image_2d(target, level, xoffset, yoffset, x, y, width, height);
    fn glCopyTexSubImage3D(target: GLenum, level: GLint, xoffset: GLint, yoffset: GLint, zoffset: GLint, x: GLint, y: GLint, width: GLsizei, height: GLsizei) = gl |c| c.copy_tex_sub_image_3d(target, level, xoffset, yoffset, zoffset, x, y, width, height);
    fn glGetTexImage(target: GLenum, level: GLint, format: GLenum, type_: GLenum, pixels: *mut c_void) = gl |c| get_tex_image(c, target, level, format, type_, pixels);
    fn glGetCompressedTexImage(target: GLenum, level: GLint, img: *mut c_void) = gl |c| {
        // No image is compressed: the call fails and writes nothing, client memory or
        // pack buffer alike.
        let v = c.get_compressed_tex_image(target, level);
        if !c.pixel_buffer_bound(true) {
            out(img.cast::<u8>(), &v)
        }
    };
    fn glCompressedTexImage1D(target: GLenum, level: GLint, internalformat: GLenum, width: GLsizei, border: GLint, imageSize: GLsizei, data: *const c_void) = gl |c| if let Some(d) = compressed(c, imageSize, data) { c.compressed_tex_image_1d(target, level, internalformat, width, border, &d) };
    fn glCompressedTexImage2D(target: GLenum, level: GLint, internalformat: GLenum, width: GLsizei, height: GLsizei, border: GLint, imageSize: GLsizei, data: *const c_void) = gl |c| if let Some(d) = compressed(c, imageSize, data) { c.compressed_tex_image_2d(target, level, internalformat, width, height, border, &d) };
    fn glCompressedTexImage3D(target: GLenum, level: GLint, internalformat: GLenum, width: GLsizei, height: GLsizei, depth: GLsizei, border: GLint, imageSize: GLsizei, data: *const c_void) = gl |c| if let Some(d) = compressed(c, imageSize, data) { c.compressed_tex_image_3d(target, level, internalformat, width, height, depth, border, &d) };
    fn glCompressedTexSubImage1D(target: GLenum, level: GLint, xoffset: GLint, width: GLsizei, format: GLenum, imageSize: GLsizei, data: *const c_void) = gl |c| if let Some(d) = compressed(c, imageSize, data) { c.compressed_tex_sub_image_1d(target, level, xoffset, width, format, &d) };
    fn glCompressedTexSubImage2D(target: GLenum, level: GLint, xoffset: GLint, yoffset: GLint, width: GLsizei, height: GLsizei, format: GLenum, imageSize: GLsizei, data: *const c_void) = gl |c| if let Some(d) = compressed(c, imageSize, data) { c.compressed_tex_sub_image_2d(target, level, xoffset, yoffset, width, height, format, &d) };
    fn glCompressedTexSubImage3D(target: GLenum, level: GLint, xoffset: GLint, yoffset: GLint, zoffset: GLint, width: GLsizei, height: GLsizei, depth: GLsizei, format: GLenum, imageSize: GLsizei, data: *const c_void) = gl |c| if let Some(d) = compressed(c, imageSize, data) { c.compressed_tex_sub_image_3d(target, level, [xoffset, yoffset, zoffset], [width, height, depth], format, &d) };
    fn glAccum(op: GLenum, value: GLfloat) = gl |c| c.accum(op, value);
    fn glClearAccum(red: GLfloat, green: GLfloat, blue: GLfloat, alpha: GLfloat) = gl |c| c.clear_accum(red, green, blue, alpha);
}
