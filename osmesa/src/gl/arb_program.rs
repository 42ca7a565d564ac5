//! `GL_ARB_vertex_program` / `GL_ARB_fragment_program` program objects (the generic vertex
//! attribute calls they share with `GL_ARB_vertex_shader` are in `vertex.rs`).

use std::ffi::c_void;

use tessera_engine::{Context, GlError};

use super::{arr, out, out1, slice};
use crate::types::*;

/// `glDeleteProgramsARB`.
///
/// # Safety
/// `programs` is NULL or addresses `n` names.
unsafe fn delete_programs(c: &mut Context, n: GLsizei, programs: *const GLuint) {
    if n < 0 {
        return c.record_error(GlError::InvalidValue);
    }
    // SAFETY: per the contract.
    let names = unsafe { slice(programs, n) };
    c.delete_programs_arb(names);
}

/// Four doubles at `p` as floats (`None` for NULL).
///
/// # Safety
/// `p` is NULL or addresses four doubles.
unsafe fn doubles(p: *const GLdouble) -> Option<[f32; 4]> {
    // SAFETY: per the contract.
    unsafe { arr::<GLdouble, 4>(p) }.map(|v| v.map(|x| x as f32))
}

/// `glGetProgramStringARB`: the program string without a terminating NUL
/// (`GL_PROGRAM_LENGTH_ARB` bytes).
///
/// # Safety
/// `string` is NULL or has room for the program's length.
unsafe fn program_string(c: &mut Context, target: GLenum, pname: GLenum, string: *mut c_void) {
    if let Some(s) = c.get_program_string_arb(target, pname) {
        // SAFETY: per the contract.
        unsafe { out(string.cast::<u8>(), s.as_bytes()) };
    }
}

entries! {
    fn glGenProgramsARB(n: GLsizei, programs: *mut GLuint) = gl |c| out(programs, &c.gen_programs_arb(n));
    fn glDeleteProgramsARB(n: GLsizei, programs: *const GLuint) = gl |c| delete_programs(c, n, programs);
    fn glBindProgramARB(target: GLenum, program: GLuint) = gl |c| c.bind_program_arb(target, program);
    fn glIsProgramARB(program: GLuint) -> GLboolean = gl |c| GLboolean::from(c.is_program_arb(program));
    fn glProgramStringARB(target: GLenum, format: GLenum, len: GLsizei, string: *const c_void) = gl |c| {
        if len < 0 {
            return c.record_error(GlError::InvalidValue);
        }
        c.program_string_arb(target, format, slice(string.cast::<u8>(), len))
    };
    fn glGetProgramStringARB(target: GLenum, pname: GLenum, string: *mut c_void) = gl |c| program_string(c, target, pname, string);
    fn glGetProgramivARB(target: GLenum, pname: GLenum, params: *mut GLint) = gl |c| if let Some(v) = c.get_program_iv_arb(target, pname) { out1(params, v) };
    fn glProgramEnvParameter4fARB(target: GLenum, index: GLuint, x: GLfloat, y: GLfloat, z: GLfloat, w: GLfloat) = gl |c| c.program_env_parameter_4f_arb(target, index, [x, y, z, w]);
    fn glProgramEnvParameter4dARB(target: GLenum, index: GLuint, x: GLdouble, y: GLdouble, z: GLdouble, w: GLdouble) = gl |c| c.program_env_parameter_4f_arb(target, index, [x as f32, y as f32, z as f32, w as f32]);
    fn glProgramEnvParameter4fvARB(target: GLenum, index: GLuint, params: *const GLfloat) = gl |c| match arr::<GLfloat, 4>(params) {
        Some(v) => c.program_env_parameter_4f_arb(target, index, v),
        None => c.record_error(GlError::InvalidValue),
    };
    fn glProgramEnvParameter4dvARB(target: GLenum, index: GLuint, params: *const GLdouble) = gl |c| match doubles(params) {
        Some(v) => c.program_env_parameter_4f_arb(target, index, v),
        None => c.record_error(GlError::InvalidValue),
    };
    fn glProgramLocalParameter4fARB(target: GLenum, index: GLuint, x: GLfloat, y: GLfloat, z: GLfloat, w: GLfloat) = gl |c| c.program_local_parameter_4f_arb(target, index, [x, y, z, w]);
    fn glProgramLocalParameter4dARB(target: GLenum, index: GLuint, x: GLdouble, y: GLdouble, z: GLdouble, w: GLdouble) = gl |c| c.program_local_parameter_4f_arb(target, index, [x as f32, y as f32, z as f32, w as f32]);
    fn glProgramLocalParameter4fvARB(target: GLenum, index: GLuint, params: *const GLfloat) = gl |c| match arr::<GLfloat, 4>(params) {
        Some(v) => c.program_local_parameter_4f_arb(target, index, v),
        None => c.record_error(GlError::InvalidValue),
    };
    fn glProgramLocalParameter4dvARB(target: GLenum, index: GLuint, params: *const GLdouble) = gl |c| match doubles(params) {
        Some(v) => c.program_local_parameter_4f_arb(target, index, v),
        None => c.record_error(GlError::InvalidValue),
    };
    fn glGetProgramEnvParameterfvARB(target: GLenum, index: GLuint, params: *mut GLfloat) = gl |c| if let Some(v) = c.get_program_env_parameter_arb(target, index) { out(params, &v) };
    fn glGetProgramEnvParameterdvARB(target: GLenum, index: GLuint, params: *mut GLdouble) = gl |c| if let Some(v) = c.get_program_env_parameter_arb(target, index) { out(params, &v.map(f64::from)) };
    fn glGetProgramLocalParameterfvARB(target: GLenum, index: GLuint, params: *mut GLfloat) = gl |c| if let Some(v) = c.get_program_local_parameter_arb(target, index) { out(params, &v) };
    fn glGetProgramLocalParameterdvARB(target: GLenum, index: GLuint, params: *mut GLdouble) = gl |c| if let Some(v) = c.get_program_local_parameter_arb(target, index) { out(params, &v.map(f64::from)) };
}
