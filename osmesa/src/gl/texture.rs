//! Texture objects, images, parameters, environments and coordinate generation.
//!
//! A client image pointer carries no size: the bytes GL reads are the span the unpack
//! state gives for the image's size, format and type (`PixelLayout::client_len`), and that
//! many bytes are handed to the engine as a slice. While a pixel unpack buffer is bound the
//! pointer is an offset into it (NULL is offset 0), handed over as `Pixels::Buffer`.

use std::ffi::c_void;

use tessera_engine::{Context, Pixels};

use super::{out, slice};
use crate::types::*;

const GL_FLOAT: GLenum = 0x1406;

/// Owned float texels when the caller's pointer is not 4-byte aligned.
enum Texels<'a> {
    Borrowed(Pixels<'a>),
    Floats(Vec<f32>),
}

impl Texels<'_> {
    fn pixels(&self) -> Pixels<'_> {
        match self {
            Texels::Borrowed(p) => *p,
            Texels::Floats(v) => Pixels::F32(v),
        }
    }
}

/// The client image at `p` of `dims`, `format` and `ty` as the engine takes it. NULL is
/// "no data" (the image is allocated). An unknown format or type gives an empty slice,
/// which the engine rejects with the error GL names. While an unpack buffer is bound, `p`
/// is the offset of the image in it.
///
/// # Safety
/// `p` is NULL or addresses the image as the unpack state lays it out, or is an offset
/// while an unpack buffer is bound.
unsafe fn texels<'a>(
    c: &Context,
    dims: (i32, i32, i32),
    format: GLenum,
    ty: GLenum,
    p: *const c_void,
) -> Texels<'a> {
    if c.pixel_buffer_bound(false) {
        return Texels::Borrowed(Pixels::Buffer(p as usize));
    }
    if p.is_null() {
        return Texels::Borrowed(Pixels::None);
    }
    let size = |v: i32| usize::try_from(v).unwrap_or(0);
    let len = c
        .pixel_store()
        .unpack
        .client_len((size(dims.0), size(dims.1), size(dims.2)), format, ty)
        .unwrap_or(0);
    if ty == GL_FLOAT {
        let n = len / 4;
        if (p as usize).is_multiple_of(std::mem::align_of::<f32>()) {
            // SAFETY: per the contract; aligned.
            return Texels::Borrowed(Pixels::F32(unsafe { slice(p.cast::<f32>(), n) }));
        }
        // SAFETY: per the contract; read without the alignment.
        let bytes: &[u8] = unsafe { slice(p.cast::<u8>(), n * 4) };
        let v = bytes
            .chunks_exact(4)
            .map(|b| f32::from_ne_bytes([b[0], b[1], b[2], b[3]]))
            .collect();
        return Texels::Floats(v);
    }
    // SAFETY: per the contract.
    Texels::Borrowed(Pixels::U8(unsafe { slice(p.cast::<u8>(), len) }))
}

entries! {
    fn glActiveTexture(texture: GLenum) = gl |c| c.active_texture(texture);
    fn glGenTextures(n: GLsizei, textures: *mut GLuint) = gl |c| out(textures, &c.gen_textures(n));
    fn glBindTexture(target: GLenum, texture: GLuint) = gl |c| c.bind_texture(target, texture);
    fn glDeleteTextures(n: GLsizei, textures: *const GLuint) = gl |c| if n < 0 { c.record_error(tessera_engine::GlError::InvalidValue) } else { c.delete_textures(slice(textures, n)) };
    fn glIsTexture(texture: GLuint) -> GLboolean = gl |c| GLboolean::from(c.is_texture(texture));
    fn glTexImage1D(target: GLenum, level: GLint, internalFormat: GLint, width: GLsizei, border: GLint, format: GLenum, type_: GLenum, pixels: *const c_void) = gl |c| {
        let t = texels(c, (width, 1, 1), format, type_, pixels);
        c.tex_image_1d(target, level, internalFormat, width, border, format, type_, t.pixels())
    };
    fn glTexImage2D(target: GLenum, level: GLint, internalFormat: GLint, width: GLsizei, height: GLsizei, border: GLint, format: GLenum, type_: GLenum, pixels: *const c_void) = gl |c| {
        let t = texels(c, (width, height, 1), format, type_, pixels);
        c.tex_image_2d(target, level, internalFormat, width, height, border, format, type_, t.pixels())
    };
    fn glTexImage3D(target: GLenum, level: GLint, internalFormat: GLint, width: GLsizei, height: GLsizei, depth: GLsizei, border: GLint, format: GLenum, type_: GLenum, pixels: *const c_void) = gl |c| {
        let t = texels(c, (width, height, depth), format, type_, pixels);
        c.tex_image_3d(target, level, internalFormat, width, height, depth, border, format, type_, t.pixels())
    };
    fn glTexSubImage1D(target: GLenum, level: GLint, xoffset: GLint, width: GLsizei, format: GLenum, type_: GLenum, pixels: *const c_void) = gl |c| {
        let t = texels(c, (width, 1, 1), format, type_, pixels);
        c.tex_sub_image_1d(target, level, xoffset, width, format, type_, t.pixels())
    };
    fn glTexSubImage2D(target: GLenum, level: GLint, xoffset: GLint, yoffset: GLint, width: GLsizei, height: GLsizei, format: GLenum, type_: GLenum, pixels: *const c_void) = gl |c| {
        let t = texels(c, (width, height, 1), format, type_, pixels);
        c.tex_sub_image_2d(target, level, xoffset, yoffset, width, height, format, type_, t.pixels())
    };
    fn glTexSubImage3D(target: GLenum, level: GLint, xoffset: GLint, yoffset: GLint, zoffset: GLint, width: GLsizei, height: GLsizei, depth: GLsizei, format: GLenum, type_: GLenum, pixels: *const c_void) = gl |c| {
        let t = texels(c, (width, height, depth), format, type_, pixels);
        c.tex_sub_image_3d(target, level, xoffset, yoffset, zoffset, width, height, depth, format, type_, t.pixels())
    };
    fn glGenerateMipmap(target: GLenum) = gl |c| c.generate_mipmap(target);
    fn glGenerateMipmapEXT(target: GLenum) = gl |c| c.generate_mipmap(target);
    fn glTexParameterf(target: GLenum, pname: GLenum, param: GLfloat) = gl |c| c.tex_parameter_f(target, pname, param);
    fn glTexParameteri(target: GLenum, pname: GLenum, param: GLint) = gl |c| c.tex_parameter_i(target, pname, param);
    fn glTexParameterfv(target: GLenum, pname: GLenum, params: *const GLfloat) = gl |c| c.tex_parameter_fv(target, pname, slice(params, tex_count(pname)));
    fn glTexParameteriv(target: GLenum, pname: GLenum, params: *const GLint) = gl |c| c.tex_parameter_iv(target, pname, slice(params, tex_count(pname)));
    fn glGetTexParameterfv(target: GLenum, pname: GLenum, params: *mut GLfloat) = gl |c| out(params, &c.get_tex_parameter_fv(target, pname));
    fn glGetTexParameteriv(target: GLenum, pname: GLenum, params: *mut GLint) = gl |c| out(params, &c.get_tex_parameter_iv(target, pname));
    fn glGetTexLevelParameteriv(target: GLenum, level: GLint, pname: GLenum, params: *mut GLint) = gl |c| if let Some(v) = c.get_tex_level_parameter_iv(target, level, pname) { out(params, &[v]) };
    fn glGetTexLevelParameterfv(target: GLenum, level: GLint, pname: GLenum, params: *mut GLfloat) = gl |c| if let Some(v) = c.get_tex_level_parameter_fv(target, level, pname) { out(params, &[v]) };
    fn glTexEnvf(target: GLenum, pname: GLenum, param: GLfloat) = gl |c| c.tex_env_f(target, pname, param);
    fn glTexEnvi(target: GLenum, pname: GLenum, param: GLint) = gl |c| c.tex_env_i(target, pname, param);
    fn glTexEnvfv(target: GLenum, pname: GLenum, params: *const GLfloat) = gl |c| c.tex_env_fv(target, pname, slice(params, tex_count(pname)));
    fn glTexEnviv(target: GLenum, pname: GLenum, params: *const GLint) = gl |c| c.tex_env_iv(target, pname, slice(params, tex_count(pname)));
    fn glGetTexEnvfv(target: GLenum, pname: GLenum, params: *mut GLfloat) = gl |c| out(params, &c.get_tex_env_fv(target, pname));
    fn glTexGenf(coord: GLenum, pname: GLenum, param: GLfloat) = gl |c| c.tex_gen_f(coord, pname, param);
    fn glTexGend(coord: GLenum, pname: GLenum, param: GLdouble) = gl |c| c.tex_gen_dv(coord, pname, &[param]);
    fn glTexGeni(coord: GLenum, pname: GLenum, param: GLint) = gl |c| c.tex_gen_i(coord, pname, param);
    fn glTexGenfv(coord: GLenum, pname: GLenum, params: *const GLfloat) = gl |c| c.tex_gen_fv(coord, pname, slice(params, tex_count(pname)));
    fn glTexGendv(coord: GLenum, pname: GLenum, params: *const GLdouble) = gl |c| c.tex_gen_dv(coord, pname, slice(params, tex_count(pname)));
    fn glTexGeniv(coord: GLenum, pname: GLenum, params: *const GLint) = gl |c| c.tex_gen_iv(coord, pname, slice(params, tex_count(pname)));
    fn glGetTexGenfv(coord: GLenum, pname: GLenum, params: *mut GLfloat) = gl |c| out(params, &c.get_tex_gen_fv(coord, pname));
}

/// Values a texture `*v` setter reads for `pname`: four for the border colour, the
/// environment colour and the texgen planes, one otherwise.
fn tex_count(pname: GLenum) -> usize {
    match pname {
        // GL_TEXTURE_BORDER_COLOR, GL_TEXTURE_ENV_COLOR, GL_OBJECT_PLANE, GL_EYE_PLANE.
        0x1004 | 0x2201 | 0x2501 | 0x2502 => 4,
        _ => 1,
    }
}
