//! Display lists.

use std::ffi::c_void;

use super::slice;
use crate::types::*;

/// Bytes of one `glCallLists` name of type `ty` (0 for a type GL does not define, which the
/// engine rejects).
fn name_size(ty: GLenum) -> usize {
    match ty {
        // GL_BYTE, GL_UNSIGNED_BYTE.
        0x1400 | 0x1401 => 1,
        // GL_SHORT, GL_UNSIGNED_SHORT, GL_2_BYTES.
        0x1402 | 0x1403 | 0x1407 => 2,
        // GL_3_BYTES.
        0x1408 => 3,
        // GL_INT, GL_UNSIGNED_INT, GL_FLOAT, GL_4_BYTES.
        0x1404 | 0x1405 | 0x1406 | 0x1409 => 4,
        _ => 0,
    }
}

entries! {
    fn glGenLists(range: GLsizei) -> GLuint = gl |c| c.gen_lists(range);
    fn glNewList(list: GLuint, mode: GLenum) = gl |c| c.new_list(list, mode);
    fn glEndList() = gl |c| c.end_list();
    fn glCallList(list: GLuint) = gl |c| c.call_list(list);
    fn glCallLists(n: GLsizei, type_: GLenum, lists: *const c_void) = gl |c| {
        let len = usize::try_from(n).unwrap_or(0) * name_size(type_);
        c.call_lists(n, type_, slice(lists.cast::<u8>(), len))
    };
    fn glListBase(base: GLuint) = gl |c| c.list_base(base);
    fn glDeleteLists(list: GLuint, range: GLsizei) = gl |c| c.delete_lists(list, range);
    fn glIsList(list: GLuint) -> GLboolean = gl |c| GLboolean::from(c.is_list(list));
}
