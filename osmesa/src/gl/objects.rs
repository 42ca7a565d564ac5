//! Shader and program objects, uniforms and buffer objects.

use std::ffi::c_void;

use tessera_engine::{Context, GlError};

use super::{cstr, out, out1, out_str, slice};
use crate::types::*;

/// The strings of `glShaderSource`: each NUL-terminated, or `length[i]` bytes when `length`
/// is given and `length[i] >= 0`.
///
/// # Safety
/// As `glShaderSource`'s arguments.
unsafe fn sources(
    count: GLsizei,
    strings: *const *const GLchar,
    length: *const GLint,
) -> Option<Vec<String>> {
    let ptrs: &[*const GLchar] = slice(strings, count);
    let lens: &[GLint] = slice(length, if length.is_null() { 0 } else { count });
    ptrs.iter()
        .enumerate()
        .map(|(i, &p)| match lens.get(i) {
            Some(&n) if n >= 0 && !p.is_null() => {
                let bytes: &[u8] = slice(p.cast::<u8>(), n);
                Some(String::from_utf8_lossy(bytes).into_owned())
            }
            _ => cstr(p),
        })
        .collect()
}

/// `glGetActive{Uniform,Attrib}`'s out-parameters.
///
/// # Safety
/// As the GL calls' arguments.
unsafe fn active(
    info: Option<tessera_engine::objects::ActiveInfo>,
    buf_size: GLsizei,
    length: *mut GLsizei,
    size: *mut GLint,
    ty: *mut GLenum,
    name: *mut GLchar,
) {
    if let Some(i) = info {
        out_str(&i.name, buf_size, length, name);
        out1(size, i.size);
        out1(ty, i.ty);
    }
}

/// `glBufferData`'s source bytes: `size` bytes at `data`, `None` for NULL.
///
/// # Safety
/// `data` is NULL or addresses `size` bytes.
unsafe fn bytes<'a>(data: *const c_void, size: GLsizeiptr) -> Option<&'a [u8]> {
    (!data.is_null()).then(|| slice(data.cast::<u8>(), size))
}

fn delete_buffers(c: &mut Context, n: GLsizei, names: *const GLuint) {
    if n < 0 {
        return c.record_error(GlError::InvalidValue);
    }
    // SAFETY: `names` holds `n` names (GL's contract).
    c.delete_buffers(unsafe { slice(names, n) });
}

entries! {
    fn glCreateShader(type_: GLenum) -> GLuint = gl |c| c.create_shader(type_);
    fn glShaderSource(shader: GLuint, count: GLsizei, string: *const *const GLchar, length: *const GLint) = gl |c| {
        if count < 0 {
            return c.record_error(GlError::InvalidValue);
        }
        match sources(count, string, length) {
            Some(s) => c.shader_source(shader, &s.iter().map(String::as_str).collect::<Vec<_>>()),
            None => c.record_error(GlError::InvalidValue),
        }
    };
    fn glCompileShader(shader: GLuint) = gl |c| c.compile_shader(shader);
    fn glDeleteShader(shader: GLuint) = gl |c| c.delete_shader(shader);
    fn glIsShader(shader: GLuint) -> GLboolean = gl |c| GLboolean::from(c.is_shader(shader));
    fn glGetShaderiv(shader: GLuint, pname: GLenum, params: *mut GLint) = gl |c| if let Some(v) = c.get_shader_iv(shader, pname) { out1(params, v) };
    fn glGetShaderInfoLog(shader: GLuint, bufSize: GLsizei, length: *mut GLsizei, infoLog: *mut GLchar) = gl |c| {
        if bufSize < 0 {
            return c.record_error(GlError::InvalidValue);
        }
        out_str(&c.get_shader_info_log(shader), bufSize, length, infoLog)
    };
    fn glGetShaderSource(shader: GLuint, bufSize: GLsizei, length: *mut GLsizei, source: *mut GLchar) = gl |c| {
        if bufSize < 0 {
            return c.record_error(GlError::InvalidValue);
        }
        out_str(&c.get_shader_source(shader), bufSize, length, source)
    };
    fn glCreateProgram() -> GLuint = gl |c| c.create_program();
    fn glAttachShader(program: GLuint, shader: GLuint) = gl |c| c.attach_shader(program, shader);
    fn glDetachShader(program: GLuint, shader: GLuint) = gl |c| c.detach_shader(program, shader);
    fn glGetAttachedShaders(program: GLuint, maxCount: GLsizei, count: *mut GLsizei, obj: *mut GLuint) = gl |c| {
        if maxCount < 0 {
            return c.record_error(GlError::InvalidValue);
        }
        let s = c.get_attached_shaders(program);
        let n = s.len().min(maxCount as usize);
        out(obj, &s[..n]);
        out1(count, n as GLsizei)
    };
    fn glBindAttribLocation(program: GLuint, index: GLuint, name: *const GLchar) = gl |c| match cstr(name) {
        Some(n) => c.bind_attrib_location(program, index, &n),
        None => c.record_error(GlError::InvalidValue),
    };
    fn glLinkProgram(program: GLuint) = gl |c| c.link_program(program);
    fn glUseProgram(program: GLuint) = gl |c| c.use_program(program);
    fn glDeleteProgram(program: GLuint) = gl |c| c.delete_program(program);
    fn glIsProgram(program: GLuint) -> GLboolean = gl |c| GLboolean::from(c.is_program(program));
    fn glValidateProgram(program: GLuint) = gl |c| c.validate_program(program);
    fn glGetProgramiv(program: GLuint, pname: GLenum, params: *mut GLint) = gl |c| if let Some(v) = c.get_program_iv(program, pname) { out1(params, v) };
    fn glGetProgramInfoLog(program: GLuint, bufSize: GLsizei, length: *mut GLsizei, infoLog: *mut GLchar) = gl |c| {
        if bufSize < 0 {
            return c.record_error(GlError::InvalidValue);
        }
        out_str(&c.get_program_info_log(program), bufSize, length, infoLog)
    };
    fn glGetActiveUniform(program: GLuint, index: GLuint, bufSize: GLsizei, length: *mut GLsizei, size: *mut GLint, type_: *mut GLenum, name: *mut GLchar) = gl |c| {
        if bufSize < 0 {
            return c.record_error(GlError::InvalidValue);
        }
        active(c.get_active_uniform(program, index), bufSize, length, size, type_, name)
    };
    fn glGetActiveAttrib(program: GLuint, index: GLuint, bufSize: GLsizei, length: *mut GLsizei, size: *mut GLint, type_: *mut GLenum, name: *mut GLchar) = gl |c| {
        if bufSize < 0 {
            return c.record_error(GlError::InvalidValue);
        }
        active(c.get_active_attrib(program, index), bufSize, length, size, type_, name)
    };
    fn glGetAttribLocation(program: GLuint, name: *const GLchar) -> GLint = gl |c| match cstr(name) {
        Some(n) => c.get_attrib_location(program, &n),
        None => -1,
    };
    fn glGetUniformLocation(program: GLuint, name: *const GLchar) -> GLint = gl |c| match cstr(name) {
        Some(n) => c.get_uniform_location(program, &n),
        None => -1,
    };

    fn glUniform1f(location: GLint, v0: GLfloat) = gl |c| c.uniform_1f(location, v0);
    fn glUniform2f(location: GLint, v0: GLfloat, v1: GLfloat) = gl |c| c.uniform_2f(location, v0, v1);
    fn glUniform3f(location: GLint, v0: GLfloat, v1: GLfloat, v2: GLfloat) = gl |c| c.uniform_3f(location, v0, v1, v2);
    fn glUniform4f(location: GLint, v0: GLfloat, v1: GLfloat, v2: GLfloat, v3: GLfloat) = gl |c| c.uniform_4f(location, v0, v1, v2, v3);
    fn glUniform1i(location: GLint, v0: GLint) = gl |c| c.uniform_1i(location, v0);
    fn glUniform2i(location: GLint, v0: GLint, v1: GLint) = gl |c| c.uniform_2i(location, v0, v1);
    fn glUniform3i(location: GLint, v0: GLint, v1: GLint, v2: GLint) = gl |c| c.uniform_3i(location, v0, v1, v2);
    fn glUniform4i(location: GLint, v0: GLint, v1: GLint, v2: GLint, v3: GLint) = gl |c| c.uniform_4i(location, v0, v1, v2, v3);
    fn glUniform1fv(location: GLint, count: GLsizei, value: *const GLfloat) = gl |c| c.uniform_1fv(location, count, slice(value, count.max(0) as usize));
    fn glUniform2fv(location: GLint, count: GLsizei, value: *const GLfloat) = gl |c| c.uniform_2fv(location, count, slice(value, count.max(0) as usize * 2));
    fn glUniform3fv(location: GLint, count: GLsizei, value: *const GLfloat) = gl |c| c.uniform_3fv(location, count, slice(value, count.max(0) as usize * 3));
    fn glUniform4fv(location: GLint, count: GLsizei, value: *const GLfloat) = gl |c| c.uniform_4fv(location, count, slice(value, count.max(0) as usize * 4));
    fn glUniform1iv(location: GLint, count: GLsizei, value: *const GLint) = gl |c| c.uniform_1iv(location, count, slice(value, count.max(0) as usize));
    fn glUniform2iv(location: GLint, count: GLsizei, value: *const GLint) = gl |c| c.uniform_2iv(location, count, slice(value, count.max(0) as usize * 2));
    fn glUniform3iv(location: GLint, count: GLsizei, value: *const GLint) = gl |c| c.uniform_3iv(location, count, slice(value, count.max(0) as usize * 3));
    fn glUniform4iv(location: GLint, count: GLsizei, value: *const GLint) = gl |c| c.uniform_4iv(location, count, slice(value, count.max(0) as usize * 4));
    fn glUniformMatrix2fv(location: GLint, count: GLsizei, transpose: GLboolean, value: *const GLfloat) = gl |c| c.uniform_matrix_2fv(location, count, transpose != 0, slice(value, count.max(0) as usize * 4));
    fn glUniformMatrix3fv(location: GLint, count: GLsizei, transpose: GLboolean, value: *const GLfloat) = gl |c| c.uniform_matrix_3fv(location, count, transpose != 0, slice(value, count.max(0) as usize * 9));
    fn glUniformMatrix4fv(location: GLint, count: GLsizei, transpose: GLboolean, value: *const GLfloat) = gl |c| c.uniform_matrix_4fv(location, count, transpose != 0, slice(value, count.max(0) as usize * 16));
    fn glUniformMatrix2x3fv(location: GLint, count: GLsizei, transpose: GLboolean, value: *const GLfloat) = gl |c| c.uniform_matrix_2x3fv(location, count, transpose != 0, slice(value, count.max(0) as usize * 6));
    fn glUniformMatrix3x2fv(location: GLint, count: GLsizei, transpose: GLboolean, value: *const GLfloat) = gl |c| c.uniform_matrix_3x2fv(location, count, transpose != 0, slice(value, count.max(0) as usize * 6));
    fn glUniformMatrix2x4fv(location: GLint, count: GLsizei, transpose: GLboolean, value: *const GLfloat) = gl |c| c.uniform_matrix_2x4fv(location, count, transpose != 0, slice(value, count.max(0) as usize * 8));
    fn glUniformMatrix4x2fv(location: GLint, count: GLsizei, transpose: GLboolean, value: *const GLfloat) = gl |c| c.uniform_matrix_4x2fv(location, count, transpose != 0, slice(value, count.max(0) as usize * 8));
    fn glUniformMatrix3x4fv(location: GLint, count: GLsizei, transpose: GLboolean, value: *const GLfloat) = gl |c| c.uniform_matrix_3x4fv(location, count, transpose != 0, slice(value, count.max(0) as usize * 12));
    fn glUniformMatrix4x3fv(location: GLint, count: GLsizei, transpose: GLboolean, value: *const GLfloat) = gl |c| c.uniform_matrix_4x3fv(location, count, transpose != 0, slice(value, count.max(0) as usize * 12));
    fn glGetUniformfv(program: GLuint, location: GLint, params: *mut GLfloat) = gl |c| out(params, &c.get_uniform_fv(program, location));
    fn glGetUniformiv(program: GLuint, location: GLint, params: *mut GLint) = gl |c| out(params, &c.get_uniform_iv(program, location));

    fn glGenBuffers(n: GLsizei, buffers: *mut GLuint) = gl |c| out(buffers, &c.gen_buffers(n));
    fn glGenBuffersARB(n: GLsizei, buffers: *mut GLuint) = gl |c| out(buffers, &c.gen_buffers(n));
    fn glBindBuffer(target: GLenum, buffer: GLuint) = gl |c| c.bind_buffer(target, buffer);
    fn glBindBufferARB(target: GLenum, buffer: GLuint) = gl |c| c.bind_buffer(target, buffer);
    fn glDeleteBuffers(n: GLsizei, buffers: *const GLuint) = gl |c| delete_buffers(c, n, buffers);
    fn glDeleteBuffersARB(n: GLsizei, buffers: *const GLuint) = gl |c| delete_buffers(c, n, buffers);
    fn glIsBuffer(buffer: GLuint) -> GLboolean = gl |c| GLboolean::from(c.is_buffer(buffer));
    fn glIsBufferARB(buffer: GLuint) -> GLboolean = gl |c| GLboolean::from(c.is_buffer(buffer));
    fn glBufferData(target: GLenum, size: GLsizeiptr, data: *const c_void, usage: GLenum) = gl |c| c.buffer_data(target, size, bytes(data, size), usage);
    fn glBufferDataARB(target: GLenum, size: GLsizeiptr, data: *const c_void, usage: GLenum) = gl |c| c.buffer_data(target, size, bytes(data, size), usage);
    fn glBufferSubData(target: GLenum, offset: GLintptr, size: GLsizeiptr, data: *const c_void) = gl |c| sub_data(c, target, offset, size, data);
    fn glBufferSubDataARB(target: GLenum, offset: GLintptr, size: GLsizeiptr, data: *const c_void) = gl |c| sub_data(c, target, offset, size, data);
    fn glGetBufferSubData(target: GLenum, offset: GLintptr, size: GLsizeiptr, data: *mut c_void) = gl |c| get_sub_data(c, target, offset, size, data);
    fn glGetBufferSubDataARB(target: GLenum, offset: GLintptr, size: GLsizeiptr, data: *mut c_void) = gl |c| get_sub_data(c, target, offset, size, data);
    fn glGetBufferParameteriv(target: GLenum, pname: GLenum, params: *mut GLint) = gl |c| if let Some(v) = c.get_buffer_parameter_iv(target, pname) { out1(params, v) };
    fn glGetBufferParameterivARB(target: GLenum, pname: GLenum, params: *mut GLint) = gl |c| if let Some(v) = c.get_buffer_parameter_iv(target, pname) { out1(params, v) };
}

fn sub_data(
    c: &mut Context,
    target: GLenum,
    offset: GLintptr,
    size: GLsizeiptr,
    data: *const c_void,
) {
    if size < 0 || (data.is_null() && size > 0) {
        return c.record_error(GlError::InvalidValue);
    }
    // SAFETY: `data` addresses `size` bytes (GL's contract).
    c.buffer_sub_data(target, offset, unsafe { slice(data.cast::<u8>(), size) });
}

fn get_sub_data(
    c: &mut Context,
    target: GLenum,
    offset: GLintptr,
    size: GLsizeiptr,
    data: *mut c_void,
) {
    if size < 0 || (data.is_null() && size > 0) {
        return c.record_error(GlError::InvalidValue);
    }
    if size == 0 {
        return;
    }
    // SAFETY: `data` has room for `size` bytes (GL's contract).
    let dst = unsafe { std::slice::from_raw_parts_mut(data.cast::<u8>(), size as usize) };
    c.get_buffer_sub_data(target, offset, dst);
}

/// `GL_OBJECT_TYPE_ARB`, `GL_OBJECT_SUBTYPE_ARB` and the values ARB_shader_objects
/// answers with.
const OBJECT_TYPE_ARB: GLenum = 0x8B4E;
const OBJECT_SUBTYPE_ARB: GLenum = 0x8B4F;
const PROGRAM_OBJECT_ARB: GLenum = 0x8B40;
const SHADER_OBJECT_ARB: GLenum = 0x8B48;
const SHADER_TYPE: GLenum = 0x8B4F;

/// `glGetObjectParameterivARB`: a shader's or a program's parameter, by what `obj` is.
fn object_parameter(c: &mut Context, obj: GLhandleARB, pname: GLenum) -> Option<GLint> {
    if c.is_shader(obj) {
        match pname {
            OBJECT_TYPE_ARB => Some(SHADER_OBJECT_ARB as GLint),
            // OBJECT_SUBTYPE_ARB has the value of SHADER_TYPE.
            _ => c.get_shader_iv(
                obj,
                if pname == OBJECT_SUBTYPE_ARB {
                    SHADER_TYPE
                } else {
                    pname
                },
            ),
        }
    } else if c.is_program(obj) {
        match pname {
            OBJECT_TYPE_ARB => Some(PROGRAM_OBJECT_ARB as GLint),
            _ => c.get_program_iv(obj, pname),
        }
    } else {
        c.record_error(GlError::InvalidValue);
        None
    }
}

entries! {
    fn glDeleteObjectARB(obj: GLhandleARB) = gl |c| if c.is_shader(obj) { c.delete_shader(obj) } else { c.delete_program(obj) };
    fn glGetHandleARB(pname: GLenum) -> GLhandleARB = gl |c| {
        if pname != PROGRAM_OBJECT_ARB {
            c.record_error(GlError::InvalidEnum);
            return 0;
        }
        // GL_CURRENT_PROGRAM.
        super::integer(c, 0x8B8D) as GLhandleARB
    };
    fn glGetObjectParameterivARB(obj: GLhandleARB, pname: GLenum, params: *mut GLint) = gl |c| if let Some(v) = object_parameter(c, obj, pname) { out1(params, v) };
    fn glGetObjectParameterfvARB(obj: GLhandleARB, pname: GLenum, params: *mut GLfloat) = gl |c| if let Some(v) = object_parameter(c, obj, pname) { out1(params, v as GLfloat) };
    fn glGetInfoLogARB(obj: GLhandleARB, maxLength: GLsizei, length: *mut GLsizei, infoLog: *mut GLchar) = gl |c| {
        if maxLength < 0 {
            return c.record_error(GlError::InvalidValue);
        }
        let log = if c.is_shader(obj) { c.get_shader_info_log(obj) } else { c.get_program_info_log(obj) };
        out_str(&log, maxLength, length, infoLog)
    };
}
