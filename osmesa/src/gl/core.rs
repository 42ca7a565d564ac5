//! Attribute stacks, buffer mapping, occlusion queries, logic op, colour-index state,
//! texture residency and the integer/double getters.

use std::ffi::c_void;

use tessera_engine::GlError;

use super::{accepted, arr, out, out1, slice};
use crate::osmesa::OsContext;
use crate::types::*;

/// `GL_CLIENT_VERTEX_ARRAY_BIT`.
const CLIENT_VERTEX_ARRAY_BIT: GLbitfield = 0x2;

/// `glPushClientAttrib`: the engine saves its state; the client addresses of the arrays,
/// which only this crate knows, are saved beside it when the engine accepted the push.
fn push_client_attrib(os: &mut OsContext, mask: GLbitfield) {
    if accepted(&mut os.gl, |c| c.push_client_attrib(mask)) {
        let saved = (mask & CLIENT_VERTEX_ARRAY_BIT != 0).then(|| os.arrays.clone());
        os.client_stack.push(saved);
    }
}

fn pop_client_attrib(os: &mut OsContext) {
    if accepted(&mut os.gl, |c| c.pop_client_attrib()) {
        if let Some(Some(arrays)) = os.client_stack.pop() {
            os.arrays = arrays;
        }
    }
}

entries! {
    fn glPushAttrib(mask: GLbitfield) = gl |c| c.push_attrib(mask);
    fn glPopAttrib() = gl |c| c.pop_attrib();
    fn glPushClientAttrib(mask: GLbitfield) = os |o| push_client_attrib(o, mask);
    fn glPopClientAttrib() = os |o| pop_client_attrib(o);

    fn glMapBuffer(target: GLenum, access: GLenum) -> *mut c_void = gl |c| c.map_buffer(target, access).map_or(std::ptr::null_mut(), |p| p.cast());
    fn glMapBufferARB(target: GLenum, access: GLenum) -> *mut c_void = gl |c| c.map_buffer(target, access).map_or(std::ptr::null_mut(), |p| p.cast());
    fn glUnmapBuffer(target: GLenum) -> GLboolean = gl |c| GLboolean::from(c.unmap_buffer(target));
    fn glUnmapBufferARB(target: GLenum) -> GLboolean = gl |c| GLboolean::from(c.unmap_buffer(target));
    fn glGetBufferPointerv(target: GLenum, pname: GLenum, params: *mut *mut c_void) = gl |c| if let Some(p) = c.get_buffer_pointer_v(target, pname) { out1(params, p.cast()) };
    fn glGetBufferPointervARB(target: GLenum, pname: GLenum, params: *mut *mut c_void) = gl |c| if let Some(p) = c.get_buffer_pointer_v(target, pname) { out1(params, p.cast()) };

    fn glGenQueries(n: GLsizei, ids: *mut GLuint) = gl |c| out(ids, &c.gen_queries(n));
    fn glDeleteQueries(n: GLsizei, ids: *const GLuint) = gl |c| if n < 0 { c.record_error(GlError::InvalidValue) } else { c.delete_queries(slice(ids, n)) };
    fn glIsQuery(id: GLuint) -> GLboolean = gl |c| GLboolean::from(c.is_query(id));
    fn glBeginQuery(target: GLenum, id: GLuint) = gl |c| c.begin_query(target, id);
    fn glEndQuery(target: GLenum) = gl |c| c.end_query(target);
    fn glGetQueryiv(target: GLenum, pname: GLenum, params: *mut GLint) = gl |c| if let Some(v) = c.get_query_iv(target, pname) { out1(params, v) };
    fn glGetQueryObjectiv(id: GLuint, pname: GLenum, params: *mut GLint) = gl |c| if let Some(v) = c.get_query_object_iv(id, pname) { out1(params, v) };
    fn glGetQueryObjectuiv(id: GLuint, pname: GLenum, params: *mut GLuint) = gl |c| if let Some(v) = c.get_query_object_uiv(id, pname) { out1(params, v) };

    fn glLogicOp(opcode: GLenum) = gl |c| c.logic_op(opcode);
    fn glIndexMask(mask: GLuint) = gl |c| c.index_mask(mask);
    fn glClearIndex(c_: GLfloat) = gl |c| c.clear_index(c_);
    fn glIndexf(c_: GLfloat) = gl |c| c.index_f(c_);
    fn glIndexd(c_: GLdouble) = gl |c| c.index_d(c_);
    fn glIndexi(c_: GLint) = gl |c| c.index_i(c_);
    fn glIndexs(c_: GLshort) = gl |c| c.index_s(c_);
    fn glIndexub(c_: GLubyte) = gl |c| c.index_ub(c_);
    fn glIndexfv(c_: *const GLfloat) = gl |c| if let Some([v]) = arr::<_, 1>(c_) { c.index_f(v) };
    fn glIndexdv(c_: *const GLdouble) = gl |c| if let Some([v]) = arr::<_, 1>(c_) { c.index_d(v) };
    fn glIndexiv(c_: *const GLint) = gl |c| if let Some([v]) = arr::<_, 1>(c_) { c.index_i(v) };
    fn glIndexsv(c_: *const GLshort) = gl |c| if let Some([v]) = arr::<_, 1>(c_) { c.index_s(v) };
    fn glIndexubv(c_: *const GLubyte) = gl |c| if let Some([v]) = arr::<_, 1>(c_) { c.index_ub(v) };
    fn glPrioritizeTextures(n: GLsizei, textures: *const GLuint, priorities: *const GLclampf) = gl |c| {
        if n < 0 {
            return c.record_error(GlError::InvalidValue);
        }
        c.prioritize_textures(slice(textures, n), slice(priorities, n))
    };
    fn glAreTexturesResident(n: GLsizei, textures: *const GLuint, residences: *mut GLboolean) -> GLboolean = gl |c| {
        if n < 0 {
            c.record_error(GlError::InvalidValue);
            return 0;
        }
        let mut r = vec![false; n as usize];
        let all = c.are_textures_resident(slice(textures, n), &mut r);
        if !all {
            out(residences, &r.iter().map(|&b| GLboolean::from(b)).collect::<Vec<_>>());
        }
        GLboolean::from(all)
    };

    fn glGetLightiv(light: GLenum, pname: GLenum, params: *mut GLint) = gl |c| out(params, &c.get_light_iv(light, pname));
    fn glGetMaterialiv(face: GLenum, pname: GLenum, params: *mut GLint) = gl |c| out(params, &c.get_material_iv(face, pname));
    fn glGetTexEnviv(target: GLenum, pname: GLenum, params: *mut GLint) = gl |c| out(params, &c.get_tex_env_iv(target, pname));
    fn glGetTexGeniv(coord: GLenum, pname: GLenum, params: *mut GLint) = gl |c| out(params, &c.get_tex_gen_iv(coord, pname));
    fn glGetTexGendv(coord: GLenum, pname: GLenum, params: *mut GLdouble) = gl |c| out(params, &c.get_tex_gen_dv(coord, pname));
    fn glGetInteger64v(pname: GLenum, data: *mut GLint64) = gl |c| out(data, &c.get_integer64v(pname));
}
