//! Vertex arrays, draws, clears, read-back and the points where the image reaches the
//! caller's buffer (`glFinish`, `glFlush`).
//!
//! A C vertex array is a bare address read at draw time, while the engine takes arrays as
//! bytes. The entry points keep each `gl*Pointer` call's arguments ([`ClientArrays`]); at a
//! draw, every enabled array that points into client memory is copied for the vertices the
//! draw reads (`first + count`, or up to the largest index of a `glDrawElements`) and handed
//! to the engine with the same size, type and stride. Arrays in buffer objects are passed as
//! offsets once, at the pointer call.

use std::ffi::c_void;

use tessera_engine::gl as e;
use tessera_engine::{ClientArray, Context, GlError, Pointer};

use super::{accepted, integer, out, slice};
use crate::osmesa::OsContext;
use crate::types::*;

/// Which array a pointer call set.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Slot {
    Vertex,
    Normal,
    Color,
    SecondaryColor,
    FogCoord,
    TexCoord(usize),
    Generic(u32),
    EdgeFlag,
    Index,
}

/// The arguments of one `gl*Pointer` call.
#[derive(Clone, Copy, Debug)]
pub(crate) struct ArrayPointer {
    size: GLint,
    ty: GLenum,
    normalized: GLboolean,
    stride: GLsizei,
    ptr: *const c_void,
    /// Whether it was given with no array buffer bound (an address, not an offset).
    client: bool,
}

impl ArrayPointer {
    /// Bytes of one element.
    fn element_bytes(&self) -> usize {
        usize::try_from(self.size).unwrap_or(0) * type_size(self.ty)
    }

    /// Bytes from one element to the next (a stride of 0 packs the elements).
    fn stride_bytes(&self) -> usize {
        if self.stride > 0 {
            self.stride as usize
        } else {
            self.element_bytes()
        }
    }
}

/// The pointer calls of a context, by slot.
#[derive(Clone, Debug, Default)]
pub(crate) struct ClientArrays {
    slots: Vec<(Slot, ArrayPointer)>,
}

impl ClientArrays {
    fn set(&mut self, slot: Slot, p: ArrayPointer) {
        match self.slots.iter_mut().find(|(s, _)| *s == slot) {
            Some(e) => e.1 = p,
            None => self.slots.push((slot, p)),
        }
    }

    /// The address last given for `slot` (`glGetPointerv`).
    pub(crate) fn pointer(&self, slot: Slot) -> *const c_void {
        self.slots
            .iter()
            .find(|(s, _)| *s == slot)
            .map_or(std::ptr::null(), |(_, p)| p.ptr)
    }
}

fn type_size(ty: GLenum) -> usize {
    match ty {
        e::BYTE | e::UNSIGNED_BYTE => 1,
        e::SHORT | e::UNSIGNED_SHORT => 2,
        e::DOUBLE => 8,
        _ => 4,
    }
}

/// `f` with texture unit `unit` client-active (the texture-coordinate array calls act on
/// the client-active unit), the application's choice restored afterwards.
fn on_client_unit<R>(c: &mut Context, unit: usize, f: impl FnOnce(&mut Context) -> R) -> R {
    let active = integer(c, e::CLIENT_ACTIVE_TEXTURE) as GLenum;
    c.client_active_texture(e::TEXTURE0 + unit as GLenum);
    let r = f(c);
    c.client_active_texture(active);
    r
}

/// The client-active texture unit.
fn client_unit(c: &mut Context) -> usize {
    (integer(c, e::CLIENT_ACTIVE_TEXTURE) as GLenum).wrapping_sub(e::TEXTURE0) as usize
}

/// `f` with no array buffer bound, its errors dropped and an error pending before kept: for
/// re-issuing pointer calls the application already made (and the engine validated then)
/// with client bytes, which the engine takes only with no array buffer bound, as GL reads
/// an address then. The binding at the draw does not change what the pointer call meant.
fn reissuing(c: &mut Context, f: impl FnOnce(&mut Context)) {
    let pending = c.get_error();
    let array_buffer = integer(c, e::ARRAY_BUFFER_BINDING) as GLuint;
    if array_buffer != 0 {
        c.bind_buffer(e::ARRAY_BUFFER, 0);
    }
    f(c);
    if array_buffer != 0 {
        c.bind_buffer(e::ARRAY_BUFFER, array_buffer);
    }
    let _ = c.get_error();
    if let Some(err) = pending {
        c.record_error(err);
    }
}

fn engine_pointer(c: &mut Context, slot: Slot, p: &ArrayPointer, ptr: Pointer) {
    match slot {
        Slot::Vertex => c.vertex_pointer(p.size, p.ty, p.stride, ptr),
        Slot::Normal => c.normal_pointer(p.ty, p.stride, ptr),
        Slot::Color => c.color_pointer(p.size, p.ty, p.stride, ptr),
        Slot::SecondaryColor => c.secondary_color_pointer(p.size, p.ty, p.stride, ptr),
        Slot::FogCoord => c.fog_coord_pointer(p.ty, p.stride, ptr),
        Slot::TexCoord(unit) => on_client_unit(c, unit, |c| {
            c.tex_coord_pointer(p.size, p.ty, p.stride, ptr)
        }),
        Slot::Generic(i) => {
            c.vertex_attrib_pointer(i, p.size, p.ty, p.normalized != 0, p.stride, ptr)
        }
        Slot::EdgeFlag => c.edge_flag_pointer(p.stride, ptr),
        Slot::Index => c.index_pointer(p.ty, p.stride, ptr),
    }
}

/// A pointer call: the engine gets an offset now when an array buffer is bound, and the
/// bytes at each draw otherwise (an empty array until then, so that its size, type and
/// stride are validated and queryable now).
fn set_pointer(
    os: &mut OsContext,
    slot: Slot,
    size: GLint,
    ty: GLenum,
    normalized: GLboolean,
    stride: GLsizei,
    ptr: *const c_void,
) {
    let c = &mut os.gl;
    let bound = integer(c, e::ARRAY_BUFFER_BINDING) != 0;
    let p = ArrayPointer {
        size,
        ty,
        normalized,
        stride,
        ptr,
        client: !bound,
    };
    let engine_ptr = if bound {
        Pointer::Offset(ptr as usize)
    } else {
        Pointer::Client(ClientArray::from_bytes(Vec::new()))
    };
    if accepted(c, |c| engine_pointer(c, slot, &p, engine_ptr)) {
        os.arrays.set(slot, p);
    }
}

/// Whether the array in `slot` is enabled.
fn enabled(c: &mut Context, slot: Slot) -> bool {
    let cap = match slot {
        Slot::Vertex => e::VERTEX_ARRAY,
        Slot::Normal => e::NORMAL_ARRAY,
        Slot::Color => e::COLOR_ARRAY,
        Slot::SecondaryColor => e::SECONDARY_COLOR_ARRAY,
        Slot::FogCoord => e::FOG_COORD_ARRAY,
        Slot::EdgeFlag => e::EDGE_FLAG_ARRAY,
        // GL_INDEX_ARRAY.
        Slot::Index => 0x8077,
        Slot::TexCoord(unit) => {
            return on_client_unit(c, unit, |c| c.is_enabled(e::TEXTURE_COORD_ARRAY))
        }
        Slot::Generic(i) => {
            let on = c.get_vertex_attrib_iv(i, e::VERTEX_ATTRIB_ARRAY_ENABLED);
            return on.first().is_some_and(|&v| v != 0);
        }
    };
    c.is_enabled(cap)
}

/// Hands the engine the client bytes of every enabled client array for `vertices`
/// vertices (indices `0..vertices`). Nothing to do, per draw, for arrays in buffer objects.
fn upload_client_arrays(os: &mut OsContext, vertices: usize) {
    if !os
        .arrays
        .slots
        .iter()
        .any(|(_, p)| p.client && !p.ptr.is_null())
    {
        return;
    }
    let slots = &os.arrays.slots;
    reissuing(&mut os.gl, |c| {
        for (slot, p) in slots {
            if !p.client || p.ptr.is_null() || !enabled(c, *slot) {
                continue;
            }
            let len = match vertices {
                0 => 0,
                n => (n - 1)
                    .saturating_mul(p.stride_bytes())
                    .saturating_add(p.element_bytes()),
            };
            // SAFETY: an enabled client array addresses the vertices a draw reads (GL's
            // contract for the application).
            let bytes: &[u8] = unsafe { slice(p.ptr.cast::<u8>(), len) };
            let client = Pointer::Client(ClientArray::from_bytes(bytes.to_vec()));
            engine_pointer(c, *slot, p, client);
        }
    });
}

/// The index pointer of `glDrawElements`: an offset with an element buffer bound, else
/// `count` indices copied from client memory.
fn index_pointer(c: &mut Context, count: GLsizei, ty: GLenum, indices: *const c_void) -> Pointer {
    let bound = integer(c, e::ELEMENT_ARRAY_BUFFER_BINDING) != 0;
    if bound {
        return Pointer::Offset(indices as usize);
    }
    let len = usize::try_from(count).unwrap_or(0) * type_size(ty);
    // SAFETY: client indices address `count` values (GL's contract).
    let bytes: &[u8] = unsafe { slice(indices.cast::<u8>(), len) };
    Pointer::Client(ClientArray::from_bytes(bytes.to_vec()))
}

fn draw_elements(
    os: &mut OsContext,
    mode: GLenum,
    range: Option<(GLuint, GLuint)>,
    count: GLsizei,
    ty: GLenum,
    indices: *const c_void,
) {
    let ptr = index_pointer(&mut os.gl, count, ty, indices);
    let mut idx = Vec::new();
    let vertices = match os.gl.read_indices(count, ty, &ptr, &mut idx) {
        Ok(()) => idx.iter().max().map_or(0, |&m| m as usize + 1),
        Err(_) => 0,
    };
    upload_client_arrays(os, vertices);
    match range {
        Some((start, end)) => os.gl.draw_range_elements(mode, start, end, count, ty, &ptr),
        None => os.gl.draw_elements(mode, count, ty, &ptr),
    }
}

/// `glArrayElement`: when every enabled array is in client memory, element `i` of each is
/// handed to the engine as element 0 (one element copied per call, not `i + 1`); with an
/// array in a buffer object, the client arrays are handed over up to element `i`.
fn array_element(os: &mut OsContext, i: GLint) {
    let Ok(index) = usize::try_from(i) else {
        return os.gl.array_element(i);
    };
    let mut all_client = true;
    let mut enabled_slots = Vec::new();
    for (slot, p) in &os.arrays.slots {
        if enabled(&mut os.gl, *slot) {
            all_client &= p.client;
            enabled_slots.push(*slot);
        }
    }
    if !all_client || enabled_slots.is_empty() {
        upload_client_arrays(os, index + 1);
        return os.gl.array_element(i);
    }
    let slots = &os.arrays.slots;
    reissuing(&mut os.gl, |c| {
        for (slot, p) in slots {
            if !enabled_slots.contains(slot) || p.ptr.is_null() {
                continue;
            }
            let at = p.ptr.cast::<u8>().wrapping_add(index * p.stride_bytes());
            // SAFETY: an enabled client array addresses element `i` (GL's contract).
            let bytes: &[u8] = unsafe { slice(at, p.element_bytes()) };
            let client = Pointer::Client(ClientArray::from_bytes(bytes.to_vec()));
            engine_pointer(c, *slot, p, client);
        }
    });
    os.gl.array_element(0);
}

/// `glInterleavedArrays`: the engine sets the arrays up (its table 2.5) and this crate
/// keeps each array's client address, as for the separate pointer calls.
fn interleaved_arrays(os: &mut OsContext, format: GLenum, stride: GLsizei, ptr: *const c_void) {
    let bound = integer(&mut os.gl, e::ARRAY_BUFFER_BINDING) != 0;
    let engine_ptr = if bound {
        Pointer::Offset(ptr as usize)
    } else {
        Pointer::Client(ClientArray::from_bytes(Vec::new()))
    };
    if !accepted(&mut os.gl, |c| {
        c.interleaved_arrays(format, stride, engine_ptr)
    }) {
        return;
    }
    let Some(offsets) = tessera_engine::array_helpers::interleaved_offsets(format) else {
        return;
    };
    // The sizes, types and stride the engine chose, read back by slot.
    let get = integer;
    let slots = [
        (
            Slot::TexCoord(client_unit(&mut os.gl)),
            0x8088,
            0x8089,
            0x808A,
        ),
        (Slot::Color, 0x8081, 0x8082, 0x8083),
        (Slot::Normal, 0, 0x807E, 0x807F),
        (Slot::Vertex, 0x807A, 0x807B, 0x807C),
    ];
    for ((slot, size, ty, stride), offset) in slots.into_iter().zip(offsets) {
        let Some(offset) = offset else { continue };
        let p = ArrayPointer {
            size: if size == 0 { 3 } else { get(&mut os.gl, size) },
            ty: get(&mut os.gl, ty) as GLenum,
            normalized: GLboolean::from(slot == Slot::Color || slot == Slot::Normal),
            stride: get(&mut os.gl, stride),
            ptr: ptr.cast::<u8>().wrapping_add(offset).cast(),
            client: !bound,
        };
        os.arrays.set(slot, p);
    }
}

fn draw_arrays(os: &mut OsContext, mode: GLenum, first: GLint, count: GLsizei) {
    if first >= 0 && count > 0 {
        upload_client_arrays(os, first as usize + count as usize);
    }
    os.gl.draw_arrays(mode, first, count);
}

entries! {
    fn glVertexPointer(size: GLint, type_: GLenum, stride: GLsizei, ptr: *const c_void) = os |o| set_pointer(o, Slot::Vertex, size, type_, 0, stride, ptr);
    fn glNormalPointer(type_: GLenum, stride: GLsizei, ptr: *const c_void) = os |o| set_pointer(o, Slot::Normal, 3, type_, 1, stride, ptr);
    fn glColorPointer(size: GLint, type_: GLenum, stride: GLsizei, ptr: *const c_void) = os |o| set_pointer(o, Slot::Color, size, type_, 1, stride, ptr);
    fn glSecondaryColorPointer(size: GLint, type_: GLenum, stride: GLsizei, ptr: *const c_void) = os |o| set_pointer(o, Slot::SecondaryColor, size, type_, 1, stride, ptr);
    fn glFogCoordPointer(type_: GLenum, stride: GLsizei, ptr: *const c_void) = os |o| set_pointer(o, Slot::FogCoord, 1, type_, 0, stride, ptr);
    fn glTexCoordPointer(size: GLint, type_: GLenum, stride: GLsizei, ptr: *const c_void) = os |o| {
        let unit = client_unit(&mut o.gl);
        set_pointer(o, Slot::TexCoord(unit), size, type_, 0, stride, ptr)
    };
    fn glVertexAttribPointer(index: GLuint, size: GLint, type_: GLenum, normalized: GLboolean, stride: GLsizei, pointer: *const c_void) = os |o| set_pointer(o, Slot::Generic(index), size, type_, normalized, stride, pointer);
    // An edge flag is one GLboolean (an unsigned byte) per vertex.
    fn glEdgeFlagPointer(stride: GLsizei, ptr: *const c_void) = os |o| set_pointer(o, Slot::EdgeFlag, 1, e::UNSIGNED_BYTE, 0, stride, ptr);
    fn glIndexPointer(type_: GLenum, stride: GLsizei, ptr: *const c_void) = os |o| set_pointer(o, Slot::Index, 1, type_, 0, stride, ptr);
    fn glEnableClientState(cap: GLenum) = gl |c| c.enable_client_state(cap);
    fn glDisableClientState(cap: GLenum) = gl |c| c.disable_client_state(cap);
    fn glClientActiveTexture(texture: GLenum) = gl |c| c.client_active_texture(texture);
    fn glEnableVertexAttribArray(index: GLuint) = gl |c| c.enable_vertex_attrib_array(index);
    fn glDisableVertexAttribArray(index: GLuint) = gl |c| c.disable_vertex_attrib_array(index);
    fn glGetVertexAttribfv(index: GLuint, pname: GLenum, params: *mut GLfloat) = gl |c| out(params, &c.get_vertex_attrib_fv(index, pname));
    fn glGetVertexAttribiv(index: GLuint, pname: GLenum, params: *mut GLint) = gl |c| out(params, &c.get_vertex_attrib_iv(index, pname));
    fn glGetVertexAttribdv(index: GLuint, pname: GLenum, params: *mut GLdouble) = gl |c| out(params, &c.get_vertex_attrib_dv(index, pname));
    fn glGetVertexAttribPointerv(index: GLuint, pname: GLenum, pointer: *mut *mut c_void) = os |o| {
        // GL_VERTEX_ATTRIB_ARRAY_POINTER.
        if pname != 0x8645 {
            return o.gl.record_error(GlError::InvalidEnum);
        }
        if index >= 16 {
            return o.gl.record_error(GlError::InvalidValue);
        }
        out(pointer, &[o.arrays.pointer(Slot::Generic(index)).cast_mut()])
    };
    fn glGetPointerv(pname: GLenum, params: *mut *mut c_void) = os |o| {
        let slot = match pname {
            0x808E => Slot::Vertex,
            0x808F => Slot::Normal,
            0x8090 => Slot::Color,
            0x845D => Slot::SecondaryColor,
            0x8456 => Slot::FogCoord,
            0x8093 => Slot::EdgeFlag,
            0x8091 => Slot::Index,
            0x8092 => Slot::TexCoord(client_unit(&mut o.gl)),
            // GL_FEEDBACK_BUFFER_POINTER, GL_SELECTION_BUFFER_POINTER.
            0x0DF0 => return out(params, &[o.feedback_buffer.cast()]),
            0x0DF3 => return out(params, &[o.select_buffer.cast()]),
            _ => return o.gl.record_error(GlError::InvalidEnum),
        };
        out(params, &[o.arrays.pointer(slot).cast_mut()])
    };

    fn glDrawArrays(mode: GLenum, first: GLint, count: GLsizei) = os |o| draw_arrays(o, mode, first, count);
    fn glArrayElement(i: GLint) = os |o| array_element(o, i);
    fn glDrawElements(mode: GLenum, count: GLsizei, type_: GLenum, indices: *const c_void) = os |o| draw_elements(o, mode, None, count, type_, indices);
    fn glDrawRangeElements(mode: GLenum, start: GLuint, end: GLuint, count: GLsizei, type_: GLenum, indices: *const c_void) = os |o| draw_elements(o, mode, Some((start, end)), count, type_, indices);
    fn glMultiDrawArrays(mode: GLenum, first: *const GLint, count: *const GLsizei, primcount: GLsizei) = os |o| {
        if primcount < 0 {
            return o.gl.record_error(GlError::InvalidValue);
        }
        let (firsts, counts): (&[GLint], &[GLsizei]) = (slice(first, primcount), slice(count, primcount));
        let end = firsts.iter().zip(counts).map(|(&f, &n)| f.max(0) as usize + n.max(0) as usize).max().unwrap_or(0);
        upload_client_arrays(o, end);
        o.gl.multi_draw_arrays(mode, firsts, counts)
    };
    fn glMultiDrawElements(mode: GLenum, count: *const GLsizei, type_: GLenum, indices: *const *const c_void, primcount: GLsizei) = os |o| {
        if primcount < 0 {
            return o.gl.record_error(GlError::InvalidValue);
        }
        let (counts, lists): (&[GLsizei], &[*const c_void]) = (slice(count, primcount), slice(indices, primcount));
        let pointers: Vec<Pointer> = counts.iter().zip(lists).map(|(&n, &p)| index_pointer(&mut o.gl, n, type_, p)).collect();
        let mut vertices = 0;
        for (p, &n) in pointers.iter().zip(counts) {
            let mut idx = Vec::new();
            if o.gl.read_indices(n, type_, p, &mut idx).is_ok() {
                vertices = vertices.max(idx.iter().max().map_or(0, |&m| m as usize + 1));
            }
        }
        upload_client_arrays(o, vertices);
        o.gl.multi_draw_elements(mode, counts, type_, &pointers)
    };
    fn glInterleavedArrays(format: GLenum, stride: GLsizei, pointer: *const c_void) = os |o| interleaved_arrays(o, format, stride, pointer);

    fn glClear(mask: GLbitfield) = gl |c| c.clear(mask);
    fn glFinish() = os |o| { o.gl.finish(); o.present() };
    fn glFlush() = os |o| { o.gl.flush(); o.present() };
}
