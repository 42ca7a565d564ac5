//! Framebuffer and renderbuffer objects, blits, and the draw and read buffers, under their
//! core names and the `EXT_framebuffer_object`/`_blit`/`_multisample` ones.

use tessera_engine::GlError;

use super::{out, out1, slice};
use crate::types::*;

entries! {
    fn glGenFramebuffers(n: GLsizei, framebuffers: *mut GLuint) = gl |c| out(framebuffers, &c.gen_framebuffers(n));
    fn glGenFramebuffersEXT(n: GLsizei, framebuffers: *mut GLuint) = gl |c| out(framebuffers, &c.gen_framebuffers(n));
    fn glGenRenderbuffers(n: GLsizei, renderbuffers: *mut GLuint) = gl |c| out(renderbuffers, &c.gen_renderbuffers(n));
    fn glGenRenderbuffersEXT(n: GLsizei, renderbuffers: *mut GLuint) = gl |c| out(renderbuffers, &c.gen_renderbuffers(n));
    fn glIsFramebuffer(framebuffer: GLuint) -> GLboolean = gl |c| GLboolean::from(c.is_framebuffer(framebuffer));
    fn glIsFramebufferEXT(framebuffer: GLuint) -> GLboolean = gl |c| GLboolean::from(c.is_framebuffer(framebuffer));
    fn glIsRenderbuffer(renderbuffer: GLuint) -> GLboolean = gl |c| GLboolean::from(c.is_renderbuffer(renderbuffer));
    fn glIsRenderbufferEXT(renderbuffer: GLuint) -> GLboolean = gl |c| GLboolean::from(c.is_renderbuffer(renderbuffer));
    fn glBindFramebuffer(target: GLenum, framebuffer: GLuint) = gl |c| c.bind_framebuffer(target, framebuffer);
    fn glBindFramebufferEXT(target: GLenum, framebuffer: GLuint) = gl |c| c.bind_framebuffer(target, framebuffer);
    fn glBindRenderbuffer(target: GLenum, renderbuffer: GLuint) = gl |c| c.bind_renderbuffer(target, renderbuffer);
    fn glBindRenderbufferEXT(target: GLenum, renderbuffer: GLuint) = gl |c| c.bind_renderbuffer(target, renderbuffer);
    fn glDeleteFramebuffers(n: GLsizei, framebuffers: *const GLuint) = gl |c| if n < 0 { c.record_error(GlError::InvalidValue) } else { c.delete_framebuffers(slice(framebuffers, n)) };
    fn glDeleteFramebuffersEXT(n: GLsizei, framebuffers: *const GLuint) = gl |c| if n < 0 { c.record_error(GlError::InvalidValue) } else { c.delete_framebuffers(slice(framebuffers, n)) };
    fn glDeleteRenderbuffers(n: GLsizei, renderbuffers: *const GLuint) = gl |c| if n < 0 { c.record_error(GlError::InvalidValue) } else { c.delete_renderbuffers(slice(renderbuffers, n)) };
    fn glDeleteRenderbuffersEXT(n: GLsizei, renderbuffers: *const GLuint) = gl |c| if n < 0 { c.record_error(GlError::InvalidValue) } else { c.delete_renderbuffers(slice(renderbuffers, n)) };
    fn glRenderbufferStorage(target: GLenum, internalformat: GLenum, width: GLsizei, height: GLsizei) = gl |c| c.renderbuffer_storage(target, internalformat, width, height);
    fn glRenderbufferStorageEXT(target: GLenum, internalformat: GLenum, width: GLsizei, height: GLsizei) = gl |c| c.renderbuffer_storage(target, internalformat, width, height);
    fn glRenderbufferStorageMultisample(target: GLenum, samples: GLsizei, internalformat: GLenum, width: GLsizei, height: GLsizei) = gl |c| c.renderbuffer_storage_multisample(target, samples, internalformat, width, height);
    fn glRenderbufferStorageMultisampleEXT(target: GLenum, samples: GLsizei, internalformat: GLenum, width: GLsizei, height: GLsizei) = gl |c| c.renderbuffer_storage_multisample(target, samples, internalformat, width, height);
    fn glGetRenderbufferParameteriv(target: GLenum, pname: GLenum, params: *mut GLint) = gl |c| if let Some(v) = c.get_renderbuffer_parameter_iv(target, pname) { out1(params, v) };
    fn glGetRenderbufferParameterivEXT(target: GLenum, pname: GLenum, params: *mut GLint) = gl |c| if let Some(v) = c.get_renderbuffer_parameter_iv(target, pname) { out1(params, v) };
    fn glFramebufferRenderbuffer(target: GLenum, attachment: GLenum, renderbuffertarget: GLenum, renderbuffer: GLuint) = gl |c| c.framebuffer_renderbuffer(target, attachment, renderbuffertarget, renderbuffer);
    fn glFramebufferRenderbufferEXT(target: GLenum, attachment: GLenum, renderbuffertarget: GLenum, renderbuffer: GLuint) = gl |c| c.framebuffer_renderbuffer(target, attachment, renderbuffertarget, renderbuffer);
    fn glFramebufferTexture1D(target: GLenum, attachment: GLenum, textarget: GLenum, texture: GLuint, level: GLint) = gl |c| c.framebuffer_texture_1d(target, attachment, textarget, texture, level);
    fn glFramebufferTexture1DEXT(target: GLenum, attachment: GLenum, textarget: GLenum, texture: GLuint, level: GLint) = gl |c| c.framebuffer_texture_1d(target, attachment, textarget, texture, level);
    fn glFramebufferTexture2D(target: GLenum, attachment: GLenum, textarget: GLenum, texture: GLuint, level: GLint) = gl |c| c.framebuffer_texture_2d(target, attachment, textarget, texture, level);
    fn glFramebufferTexture2DEXT(target: GLenum, attachment: GLenum, textarget: GLenum, texture: GLuint, level: GLint) = gl |c| c.framebuffer_texture_2d(target, attachment, textarget, texture, level);
    fn glFramebufferTexture3D(target: GLenum, attachment: GLenum, textarget: GLenum, texture: GLuint, level: GLint, zoffset: GLint) = gl |c| c.framebuffer_texture_3d(target, attachment, textarget, texture, level, zoffset);
    fn glFramebufferTexture3DEXT(target: GLenum, attachment: GLenum, textarget: GLenum, texture: GLuint, level: GLint, zoffset: GLint) = gl |c| c.framebuffer_texture_3d(target, attachment, textarget, texture, level, zoffset);
    fn glCheckFramebufferStatus(target: GLenum) -> GLenum = gl |c| c.check_framebuffer_status(target);
    fn glCheckFramebufferStatusEXT(target: GLenum) -> GLenum = gl |c| c.check_framebuffer_status(target);
    fn glGetFramebufferAttachmentParameteriv(target: GLenum, attachment: GLenum, pname: GLenum, params: *mut GLint) = gl |c| if let Some(v) = c.get_framebuffer_attachment_parameter_iv(target, attachment, pname) { out1(params, v) };
    fn glGetFramebufferAttachmentParameterivEXT(target: GLenum, attachment: GLenum, pname: GLenum, params: *mut GLint) = gl |c| if let Some(v) = c.get_framebuffer_attachment_parameter_iv(target, attachment, pname) { out1(params, v) };
    fn glBlitFramebuffer(srcX0: GLint, srcY0: GLint, srcX1: GLint, srcY1: GLint, dstX0: GLint, dstY0: GLint, dstX1: GLint, dstY1: GLint, mask: GLbitfield, filter: GLenum) = gl |c| c.blit_framebuffer(srcX0, srcY0, srcX1, srcY1, dstX0, dstY0, dstX1, dstY1, mask, filter);
    fn glBlitFramebufferEXT(srcX0: GLint, srcY0: GLint, srcX1: GLint, srcY1: GLint, dstX0: GLint, dstY0: GLint, dstX1: GLint, dstY1: GLint, mask: GLbitfield, filter: GLenum) = gl |c| c.blit_framebuffer(srcX0, srcY0, srcX1, srcY1, dstX0, dstY0, dstX1, dstY1, mask, filter);
    fn glFramebufferTextureLayer(target: GLenum, attachment: GLenum, texture: GLuint, level: GLint, layer: GLint) = gl |c| c.framebuffer_texture_layer(target, attachment, texture, level, layer);
    fn glDrawBuffer(mode: GLenum) = gl |c| c.draw_buffer(mode);
    fn glReadBuffer(mode: GLenum) = gl |c| c.read_buffer(mode);
    fn glDrawBuffers(n: GLsizei, bufs: *const GLenum) = gl |c| if n < 0 { c.record_error(GlError::InvalidValue) } else { c.draw_buffers(slice(bufs, n)) };
}
