//! Errors, state queries and strings.

use std::ffi::CString;
use std::sync::OnceLock;

use super::out;
use crate::types::*;
use tessera_engine::Context;

/// The NUL-terminated copy of each `glGetString` answer, made once: the engine's strings
/// are constants, and C callers keep the pointer.
fn c_string(name: GLenum, s: &'static str) -> *const GLubyte {
    static STRINGS: [OnceLock<CString>; 5] = [const { OnceLock::new() }; 5];
    // GL_VENDOR, GL_RENDERER, GL_VERSION, GL_EXTENSIONS are 0x1F00..=0x1F03; the shading
    // language version is 0x8B8C.
    let i = match name {
        0x1F00..=0x1F03 => (name - 0x1F00) as usize,
        _ => 4,
    };
    STRINGS[i]
        .get_or_init(|| CString::new(s).unwrap_or_default())
        .as_ptr()
        .cast()
}

thread_local! {
    /// The last `GL_PROGRAM_ERROR_STRING_ARB` returned on this thread: the string changes
    /// with every program load, and the pointer must stay valid after `glGetString`
    /// returns (until the next such call, as in Mesa).
    static PROGRAM_ERROR: std::cell::RefCell<CString> = std::cell::RefCell::default();
}

/// `glGetString(GL_PROGRAM_ERROR_STRING_ARB)`.
fn program_error_string(c: &Context) -> *const GLubyte {
    let s = CString::new(c.program_error_string_arb().replace('\0', " ")).unwrap_or_default();
    PROGRAM_ERROR.with(|cell| {
        *cell.borrow_mut() = s;
        cell.borrow().as_ptr().cast()
    })
}

entries! {
    fn glGetError() -> GLenum = gl |c| c.get_error().map_or(0, |e| e.as_enum());
    fn glGetString(name: GLenum) -> *const GLubyte = gl |c| if name == tessera_engine::gl::PROGRAM_ERROR_STRING_ARB {
        program_error_string(c)
    } else {
        c.get_string(name).map_or(std::ptr::null(), |s| c_string(name, s))
    };
    fn glGetBooleanv(pname: GLenum, params: *mut GLboolean) = gl |c| out(params, &c.get_booleanv(pname).into_iter().map(u8::from).collect::<Vec<_>>());
    fn glGetIntegerv(pname: GLenum, params: *mut GLint) = gl |c| out(params, &c.get_integerv(pname));
    fn glGetFloatv(pname: GLenum, params: *mut GLfloat) = gl |c| out(params, &c.get_floatv(pname));
    fn glGetDoublev(pname: GLenum, params: *mut GLdouble) = gl |c| out(params, &c.get_doublev(pname));
}
