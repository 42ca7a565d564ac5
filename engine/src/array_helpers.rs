//! Vertex-array conveniences over the `gl*Pointer` and draw calls: `glInterleavedArrays`
//! (GL 2.1 section 2.8, table 2.5) and `glMultiDrawArrays`/`glMultiDrawElements`
//! (section 2.8, as sequences of `glDrawArrays`/`glDrawElements`).

use crate::attribs::{ClientArray, Pointer};
use crate::context::Context;
use crate::error::GlError;
use crate::gl::{self, GLenum, GLint, GLsizei};

/// One row of table 2.5: which arrays an interleaved format holds, their sizes, the colour
/// type, and the byte offsets of colour, normal and vertex, and the element size.
struct Layout {
    /// Texture coordinates per element (0: none).
    st: i32,
    /// Colour components (0: none) and type.
    sc: i32,
    tc: GLenum,
    /// Normals present.
    en: bool,
    /// Vertex components.
    sv: i32,
    pc: usize,
    pn: usize,
    pv: usize,
    /// Element size in bytes (the stride when 0 is given).
    s: usize,
}

/// `f` and `c` of table 2.5: a float, and four unsigned bytes rounded up to a multiple of a
/// float.
const F: usize = 4;
const C: usize = 4;

fn layout(format: GLenum) -> Option<Layout> {
    let l = |st, sc, tc, en, sv, pc, pn, pv, s| Layout {
        st,
        sc,
        tc,
        en,
        sv,
        pc,
        pn,
        pv,
        s,
    };
    let (ub, fl) = (gl::UNSIGNED_BYTE, gl::FLOAT);
    Some(match format {
        gl::V2F => l(0, 0, fl, false, 2, 0, 0, 0, 2 * F),
        gl::V3F => l(0, 0, fl, false, 3, 0, 0, 0, 3 * F),
        gl::C4UB_V2F => l(0, 4, ub, false, 2, 0, 0, C, C + 2 * F),
        gl::C4UB_V3F => l(0, 4, ub, false, 3, 0, 0, C, C + 3 * F),
        gl::C3F_V3F => l(0, 3, fl, false, 3, 0, 0, 3 * F, 6 * F),
        gl::N3F_V3F => l(0, 0, fl, true, 3, 0, 0, 3 * F, 6 * F),
        gl::C4F_N3F_V3F => l(0, 4, fl, true, 3, 0, 4 * F, 7 * F, 10 * F),
        gl::T2F_V3F => l(2, 0, fl, false, 3, 0, 0, 2 * F, 5 * F),
        gl::T4F_V4F => l(4, 0, fl, false, 4, 0, 0, 4 * F, 8 * F),
        gl::T2F_C4UB_V3F => l(2, 4, ub, false, 3, 2 * F, 0, C + 2 * F, C + 5 * F),
        gl::T2F_C3F_V3F => l(2, 3, fl, false, 3, 2 * F, 0, 5 * F, 8 * F),
        gl::T2F_N3F_V3F => l(2, 0, fl, true, 3, 0, 2 * F, 5 * F, 8 * F),
        gl::T2F_C4F_N3F_V3F => l(2, 4, fl, true, 3, 2 * F, 6 * F, 9 * F, 12 * F),
        gl::T4F_C4F_N3F_V4F => l(4, 4, fl, true, 4, 4 * F, 8 * F, 11 * F, 15 * F),
        _ => return None,
    })
}

/// Where `glInterleavedArrays(format, ..)` points each array: the byte offsets in an
/// element of the texture coordinates, colour, normal and vertex (`None` for an array the
/// format lacks); `None` for an unknown format. For bindings that keep the client address
/// of each array themselves.
pub fn interleaved_offsets(format: GLenum) -> Option<[Option<usize>; 4]> {
    let l = layout(format)?;
    Some([
        (l.st > 0).then_some(0),
        (l.sc > 0).then_some(l.pc),
        l.en.then_some(l.pn),
        Some(l.pv),
    ])
}

/// `pointer + offset`: client bytes from `offset` on (a copy, which GL cannot tell from the
/// original: client arrays are immutable here), or a larger buffer offset.
fn advanced(ptr: &Pointer, offset: usize) -> Pointer {
    match ptr {
        Pointer::Client(c) => {
            let b = c.bytes();
            Pointer::Client(ClientArray::from_bytes(&b[offset.min(b.len())..]))
        }
        Pointer::Offset(o) => Pointer::Offset(o.saturating_add(offset)),
    }
}

impl Context {
    /// `glInterleavedArrays`: sets and enables the texture-coordinate (client-active set),
    /// colour, normal and vertex arrays of `format` over one block of data, disables the
    /// ones it lacks and the edge-flag and index arrays (as Mesa does).
    /// A `stride` of 0 is the format's element size. `GL_INVALID_ENUM` for an unknown
    /// format, `GL_INVALID_VALUE` for a negative stride, `GL_INVALID_OPERATION` when the
    /// pointer kind does not match the `GL_ARRAY_BUFFER` binding; nothing changes then.
    pub fn interleaved_arrays(&mut self, format: GLenum, stride: GLsizei, ptr: Pointer) {
        if !self.check_outside_begin_end() {
            return;
        }
        let Some(l) = layout(format) else {
            return self.record(GlError::InvalidEnum);
        };
        if stride < 0 {
            return self.record(GlError::InvalidValue);
        }
        let kind_ok = match ptr {
            Pointer::Client(_) => self.buffers.array == 0,
            Pointer::Offset(_) => self.buffers.array != 0,
        };
        if !kind_ok {
            return self.record(GlError::InvalidOperation);
        }
        let stride = if stride == 0 { l.s as GLsizei } else { stride };
        self.disable_client_state(gl::EDGE_FLAG_ARRAY);
        self.disable_client_state(gl::INDEX_ARRAY);
        if l.st > 0 {
            self.enable_client_state(gl::TEXTURE_COORD_ARRAY);
            self.tex_coord_pointer(l.st, gl::FLOAT, stride, ptr.clone());
        } else {
            self.disable_client_state(gl::TEXTURE_COORD_ARRAY);
        }
        if l.sc > 0 {
            self.enable_client_state(gl::COLOR_ARRAY);
            self.color_pointer(l.sc, l.tc, stride, advanced(&ptr, l.pc));
        } else {
            self.disable_client_state(gl::COLOR_ARRAY);
        }
        if l.en {
            self.enable_client_state(gl::NORMAL_ARRAY);
            self.normal_pointer(gl::FLOAT, stride, advanced(&ptr, l.pn));
        } else {
            self.disable_client_state(gl::NORMAL_ARRAY);
        }
        self.enable_client_state(gl::VERTEX_ARRAY);
        self.vertex_pointer(l.sv, gl::FLOAT, stride, advanced(&ptr, l.pv));
    }

    /// `glMultiDrawArrays`: `glDrawArrays(mode, first[i], count[i])` for each `i`.
    /// `first` and `count` of different lengths, or a negative entry, is `GL_INVALID_VALUE`
    /// and nothing is drawn.
    pub fn multi_draw_arrays(&mut self, mode: GLenum, first: &[GLint], count: &[GLsizei]) {
        if first.len() != count.len() || first.iter().chain(count).any(|&v| v < 0) {
            return self.record(GlError::InvalidValue);
        }
        for (&f, &c) in first.iter().zip(count) {
            self.draw_arrays(mode, f, c);
        }
    }

    /// `glMultiDrawElements`: `glDrawElements(mode, count[i], ty, indices[i])` for each `i`.
    /// `count` and `indices` of different lengths, or a negative count, is
    /// `GL_INVALID_VALUE` and nothing is drawn.
    pub fn multi_draw_elements(
        &mut self,
        mode: GLenum,
        count: &[GLsizei],
        ty: GLenum,
        indices: &[Pointer],
    ) {
        if count.len() != indices.len() || count.iter().any(|&c| c < 0) {
            return self.record(GlError::InvalidValue);
        }
        for (&c, ix) in count.iter().zip(indices) {
            self.draw_elements(mode, c, ty, ix);
        }
    }
}
