//! The C types of `GL/gl.h`, `GL/glext.h` and `GL/osmesa.h` on the platforms Tessera
//! targets (LP64 Linux).

#![allow(non_camel_case_types)]

/// `GLenum`.
pub type GLenum = u32;
/// `GLboolean`.
pub type GLboolean = u8;
/// `GLbitfield`.
pub type GLbitfield = u32;
/// `GLbyte`.
pub type GLbyte = i8;
/// `GLshort`.
pub type GLshort = i16;
/// `GLint`.
pub type GLint = i32;
/// `GLsizei`.
pub type GLsizei = i32;
/// `GLubyte`.
pub type GLubyte = u8;
/// `GLushort`.
pub type GLushort = u16;
/// `GLuint`.
pub type GLuint = u32;
/// `GLfloat`.
pub type GLfloat = f32;
/// `GLclampf`.
pub type GLclampf = f32;
/// `GLdouble`.
pub type GLdouble = f64;
/// `GLclampd`.
pub type GLclampd = f64;
/// `GLchar` (and `GLcharARB`).
pub type GLchar = std::ffi::c_char;
/// `GLintptr` (and `GLintptrARB`).
pub type GLintptr = isize;
/// `GLsizeiptr` (and `GLsizeiptrARB`).
pub type GLsizeiptr = isize;
/// `GLint64`.
pub type GLint64 = i64;
/// `GLhandleARB` (an `unsigned int` on Linux).
pub type GLhandleARB = u32;
