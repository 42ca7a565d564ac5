//! Vertex specification (OpenGL 2.1 sections 2.6-2.9): current attribute values, immediate
//! mode (`glBegin`/`glEnd`), and vertex arrays (client memory or buffer objects).
//!
//! Client memory is a [`ClientArray`]: shared, immutable bytes the context keeps alive, the
//! safe stand-in for C's `const void *` (GL reads client arrays at draw time, so the data
//! must outlive the pointer call; an `Arc` makes that hold by construction).

use std::sync::Arc;

use crate::context::Context;
use crate::error::GlError;
use crate::gl::{self, GLboolean, GLenum, GLfloat, GLint, GLsizei, GLuint};
use crate::lists::slot;
use crate::macros::gl_enum;
use tessera_glsl::uniform_state::limits::{MAX_TEXTURE_COORDS, MAX_VERTEX_ATTRIBS};

const TEX_UNITS: usize = MAX_TEXTURE_COORDS as usize;
const GENERIC: usize = MAX_VERTEX_ATTRIBS as usize;

gl_enum! {
    /// A primitive type of `glBegin` and the draw calls.
    pub enum PrimitiveMode {
        /// Points.
        Points = gl::POINTS,
        /// Independent lines.
        Lines = gl::LINES,
        /// A closed line strip.
        LineLoop = gl::LINE_LOOP,
        /// A line strip.
        LineStrip = gl::LINE_STRIP,
        /// Independent triangles.
        Triangles = gl::TRIANGLES,
        /// A triangle strip.
        TriangleStrip = gl::TRIANGLE_STRIP,
        /// A triangle fan.
        TriangleFan = gl::TRIANGLE_FAN,
        /// Independent quads.
        Quads = gl::QUADS,
        /// A quad strip.
        QuadStrip = gl::QUAD_STRIP,
        /// A convex polygon.
        Polygon = gl::POLYGON,
    }
}

gl_enum! {
    /// The component type of a vertex array.
    pub enum AttribType {
        /// `GL_BYTE`.
        Byte = gl::BYTE,
        /// `GL_UNSIGNED_BYTE`.
        UnsignedByte = gl::UNSIGNED_BYTE,
        /// `GL_SHORT`.
        Short = gl::SHORT,
        /// `GL_UNSIGNED_SHORT`.
        UnsignedShort = gl::UNSIGNED_SHORT,
        /// `GL_INT`.
        Int = gl::INT,
        /// `GL_UNSIGNED_INT`.
        UnsignedInt = gl::UNSIGNED_INT,
        /// `GL_FLOAT`.
        Float = gl::FLOAT,
        /// `GL_DOUBLE`.
        Double = gl::DOUBLE,
    }
}

impl AttribType {
    /// Bytes per component.
    pub fn size(self) -> usize {
        match self {
            AttribType::Byte | AttribType::UnsignedByte => 1,
            AttribType::Short | AttribType::UnsignedShort => 2,
            AttribType::Int | AttribType::UnsignedInt | AttribType::Float => 4,
            AttribType::Double => 8,
        }
    }
}

mod sealed {
    pub trait Sealed {}
}

/// Element types a [`ClientArray`] can be built from.
pub trait VertexScalar: sealed::Sealed + Copy {
    /// Appends the native-endian bytes of `self`.
    fn push_bytes(self, out: &mut Vec<u8>);
}

macro_rules! vertex_scalar {
    ($($t:ty),*) => {$(
        impl sealed::Sealed for $t {}
        impl VertexScalar for $t {
            fn push_bytes(self, out: &mut Vec<u8>) {
                out.extend_from_slice(&self.to_ne_bytes());
            }
        }
    )*};
}
vertex_scalar!(u8, i8, u16, i16, u32, i32, f32, f64);

/// Client-side vertex or index data: immutable bytes shared with the context.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ClientArray(Arc<[u8]>);

impl ClientArray {
    /// From raw bytes, laid out as GL reads them (native endianness).
    pub fn from_bytes(bytes: impl Into<Arc<[u8]>>) -> Self {
        Self(bytes.into())
    }

    /// From a slice of scalars (`&[f32]`, `&[u16]`, ...).
    pub fn from_slice<T: VertexScalar>(data: &[T]) -> Self {
        let mut bytes = Vec::with_capacity(std::mem::size_of_val(data));
        for &v in data {
            v.push_bytes(&mut bytes);
        }
        Self(bytes.into())
    }

    /// The bytes.
    pub fn bytes(&self) -> &[u8] {
        &self.0
    }
}

/// The `pointer` argument of the `gl*Pointer` calls and of `glDrawElements`.
///
/// GL interprets the pointer by the buffer binding at the call: with a buffer bound it is
/// an offset into it, otherwise an address in client memory. Here the caller says which it
/// means, and a mismatch with the binding is `GL_INVALID_OPERATION` (C would silently read
/// from an arbitrary address).
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Pointer {
    /// Client memory (requires buffer binding 0).
    Client(ClientArray),
    /// A byte offset into the bound buffer object.
    Offset(usize),
}

impl Pointer {
    /// Client floats.
    pub fn floats(data: &[f32]) -> Self {
        Pointer::Client(ClientArray::from_slice(data))
    }
}

impl From<ClientArray> for Pointer {
    fn from(a: ClientArray) -> Self {
        Pointer::Client(a)
    }
}

/// Where an array's data lives.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum ArraySource {
    /// No pointer has been given (or its buffer was deleted).
    Unset,
    /// Client memory, from byte `offset`.
    Client(ClientArray),
    /// Buffer object `name`, from byte `offset`.
    Buffer {
        /// The buffer.
        name: GLuint,
        /// Byte offset of element 0.
        offset: usize,
    },
}

/// One vertex array (fixed-function or generic).
#[derive(Clone, Debug, PartialEq)]
pub struct ArraySpec {
    /// Enabled (`glEnableClientState` / `glEnableVertexAttribArray`).
    pub enabled: bool,
    /// Components per element, 1-4.
    pub size: i32,
    /// Component type.
    pub ty: AttribType,
    /// Integer components are mapped to [0, 1] or [-1, 1] (table 2.9).
    pub normalized: bool,
    /// Bytes between elements as given (0 = tightly packed).
    pub stride: i32,
    /// The data.
    pub source: ArraySource,
}

impl ArraySpec {
    fn new(size: i32) -> Self {
        Self {
            enabled: false,
            size,
            ty: AttribType::Float,
            normalized: false,
            stride: 0,
            source: ArraySource::Unset,
        }
    }

    /// The distance between elements in bytes.
    pub fn effective_stride(&self) -> usize {
        if self.stride > 0 {
            self.stride as usize
        } else {
            self.size as usize * self.ty.size()
        }
    }
}

/// All vertex arrays.
#[derive(Clone, Debug)]
pub struct Arrays {
    /// `glVertexPointer`.
    pub vertex: ArraySpec,
    /// `glNormalPointer` (always normalised).
    pub normal: ArraySpec,
    /// `glColorPointer` (always normalised).
    pub color: ArraySpec,
    /// `glSecondaryColorPointer` (always normalised).
    pub secondary_color: ArraySpec,
    /// `glFogCoordPointer`.
    pub fog_coord: ArraySpec,
    /// `glTexCoordPointer` per texture coordinate set.
    pub tex_coord: [ArraySpec; TEX_UNITS],
    /// `glVertexAttribPointer` per generic attribute.
    pub generic: [ArraySpec; GENERIC],
    /// `glEdgeFlagPointer` (one `GLboolean` byte per vertex).
    pub edge_flag: ArraySpec,
    /// `glIndexPointer`: colour-index state, never fetched in an RGBA context.
    pub index: ArraySpec,
    /// `glClientActiveTexture` - `GL_TEXTURE0`.
    pub client_active: usize,
}

impl Default for Arrays {
    fn default() -> Self {
        Self {
            vertex: ArraySpec::new(4),
            normal: ArraySpec::new(3),
            color: ArraySpec::new(4),
            secondary_color: ArraySpec::new(3),
            fog_coord: ArraySpec::new(1),
            tex_coord: std::array::from_fn(|_| ArraySpec::new(4)),
            generic: std::array::from_fn(|_| ArraySpec::new(4)),
            edge_flag: ArraySpec {
                ty: AttribType::UnsignedByte,
                ..ArraySpec::new(1)
            },
            index: ArraySpec::new(1),
            client_active: 0,
        }
    }
}

impl Arrays {
    pub(crate) fn forget_buffer(&mut self, name: GLuint) {
        let all = [
            &mut self.vertex,
            &mut self.normal,
            &mut self.color,
            &mut self.secondary_color,
            &mut self.fog_coord,
            &mut self.edge_flag,
            &mut self.index,
        ]
        .into_iter()
        .chain(self.tex_coord.iter_mut())
        .chain(self.generic.iter_mut());
        for a in all {
            if matches!(a.source, ArraySource::Buffer { name: n, .. } if n == name) {
                a.source = ArraySource::Unset;
            }
        }
    }
}

/// Current attribute values (the values disabled arrays supply).
#[derive(Clone, Debug, PartialEq)]
pub struct Current {
    /// `GL_CURRENT_COLOR`, initially (1, 1, 1, 1).
    pub color: [f32; 4],
    /// `GL_CURRENT_SECONDARY_COLOR`, initially (0, 0, 0, 1).
    pub secondary_color: [f32; 4],
    /// `GL_CURRENT_NORMAL`, initially (0, 0, 1).
    pub normal: [f32; 3],
    /// `GL_CURRENT_TEXTURE_COORDS` per set, initially (0, 0, 0, 1).
    pub tex_coord: [[f32; 4]; TEX_UNITS],
    /// `GL_CURRENT_FOG_COORD`, initially 0.
    pub fog_coord: f32,
    /// `GL_CURRENT_VERTEX_ATTRIB` per generic attribute, initially (0, 0, 0, 1).
    pub generic: [[f32; 4]; GENERIC],
    /// `GL_EDGE_FLAG`, initially true.
    pub edge_flag: bool,
}

impl Current {
    /// Appends a vertex at `position` with these attributes in the immediate-mode layout
    /// ([`ImmediatePrimitive`]); also the raster position's vertex.
    /// Only the first `width` floats of the layout are stored (`ImmediatePrimitive::width`).
    pub(crate) fn push_vertex(&self, d: &mut Vec<f32>, position: [f32; 4], width: usize) {
        d.extend_from_slice(&position);
        d.extend_from_slice(&self.normal);
        d.extend_from_slice(&self.color);
        d.extend_from_slice(&self.secondary_color);
        d.push(self.fog_coord);
        if width > imm::TEX {
            let sets = ((width - imm::TEX) / 4).min(TEX_UNITS);
            self.tex_coord[..sets]
                .iter()
                .for_each(|t| d.extend_from_slice(t));
        }
        if width > imm::GENERIC_BASE {
            let n = ((width - imm::GENERIC_BASE) / 4).min(GENERIC);
            self.generic[..n]
                .iter()
                .for_each(|g| d.extend_from_slice(g));
        }
    }
}

impl Default for Current {
    fn default() -> Self {
        Self {
            color: [1.0; 4],
            secondary_color: [0.0, 0.0, 0.0, 1.0],
            normal: [0.0, 0.0, 1.0],
            tex_coord: [[0.0, 0.0, 0.0, 1.0]; TEX_UNITS],
            fog_coord: 0.0,
            generic: [[0.0, 0.0, 0.0, 1.0]; GENERIC],
            edge_flag: true,
        }
    }
}

/// Layout of one immediate-mode vertex: every attribute a program can read, in floats.
pub(crate) mod imm {
    use super::{GENERIC, TEX_UNITS};
    pub const POSITION: usize = 0;
    pub const NORMAL: usize = 4;
    pub const COLOR: usize = 7;
    pub const SECONDARY: usize = 11;
    pub const FOG: usize = 15;
    pub const TEX: usize = 16;
    pub const GENERIC_BASE: usize = TEX + 4 * TEX_UNITS;
    pub const STRIDE: usize = GENERIC_BASE + 4 * GENERIC;
}

/// A primitive specified between `glBegin` and `glEnd`: each vertex carries the value of
/// every attribute current when it was emitted.
///
/// Vertices store only a prefix of the [`imm`] layout, `width` floats: position, normal,
/// colours and fog always, texture coordinates and generic attributes only up to the last
/// one set between `glBegin` and `glEnd`. The rest cannot change within the primitive and
/// is kept once, in `tail`. A typical `glColor`/`glNormal`/`glVertex` stream copies 64 bytes
/// per vertex instead of the whole 448-byte layout.
#[derive(Clone, Debug, PartialEq)]
pub struct ImmediatePrimitive {
    /// The `glBegin` mode.
    pub mode: PrimitiveMode,
    pub(crate) data: Vec<f32>,
    /// Floats stored per vertex (a prefix of the layout, ending at an attribute boundary).
    pub(crate) width: usize,
    /// Layout floats `width..imm::STRIDE`, the same for every vertex.
    pub(crate) tail: Vec<f32>,
    /// Per vertex: the current edge flag when it was emitted.
    pub(crate) edge_flags: Vec<bool>,
}

impl ImmediatePrimitive {
    /// Number of vertices.
    pub fn vertex_count(&self) -> usize {
        self.data.len() / self.width
    }

    /// Layout float `at` of vertex `v`.
    pub(crate) fn value(&self, v: usize, at: usize) -> f32 {
        if at < self.width {
            self.data[v * self.width + at]
        } else {
            self.tail[at - self.width]
        }
    }

    fn field(&self, v: usize, at: usize, n: usize) -> &[f32] {
        if at < self.width {
            let base = v * self.width + at;
            &self.data[base..base + n]
        } else {
            &self.tail[at - self.width..at - self.width + n]
        }
    }

    /// Stores layout floats up to `end` per vertex (widening the prefix and re-laying the
    /// vertices emitted so far, which held the tail's values there).
    fn widen(&mut self, end: usize) -> Result<(), GlError> {
        if end <= self.width {
            return Ok(());
        }
        let n = self.vertex_count();
        let grown = end - self.width;
        let mut data = Vec::new();
        data.try_reserve_exact(n * end)
            .map_err(|_| GlError::OutOfMemory)?;
        for v in self.data.chunks_exact(self.width) {
            data.extend_from_slice(v);
            data.extend_from_slice(&self.tail[..grown]);
        }
        self.data = data;
        self.tail.drain(..grown);
        self.width = end;
        Ok(())
    }

    /// Position of vertex `v` (x, y, z, w).
    pub fn position(&self, v: usize) -> &[f32] {
        self.field(v, imm::POSITION, 4)
    }

    /// Normal of vertex `v`.
    pub fn normal(&self, v: usize) -> &[f32] {
        self.field(v, imm::NORMAL, 3)
    }

    /// Primary colour of vertex `v`.
    pub fn color(&self, v: usize) -> &[f32] {
        self.field(v, imm::COLOR, 4)
    }

    /// Secondary colour of vertex `v`.
    pub fn secondary_color(&self, v: usize) -> &[f32] {
        self.field(v, imm::SECONDARY, 4)
    }

    /// Fog coordinate of vertex `v`.
    pub fn fog_coord(&self, v: usize) -> f32 {
        self.field(v, imm::FOG, 1)[0]
    }

    /// Texture coordinates of set `unit` of vertex `v`.
    pub fn tex_coord(&self, v: usize, unit: usize) -> &[f32] {
        self.field(v, imm::TEX + 4 * unit.min(TEX_UNITS - 1), 4)
    }

    /// Generic attribute `index` of vertex `v` (index 0 is the position).
    pub fn generic(&self, v: usize, index: usize) -> &[f32] {
        if index == 0 {
            return self.position(v);
        }
        self.field(v, imm::GENERIC_BASE + 4 * index.min(GENERIC - 1), 4)
    }
}

/// An open `glBegin`.
#[derive(Clone, Debug)]
pub(crate) struct Immediate {
    prim: ImmediatePrimitive,
}

impl Context {
    /// `glBegin`.
    pub fn begin(&mut self, mode: GLenum) {
        if self.lists.compiling() && !self.compile_begin(mode) {
            return;
        }
        if self.immediate.is_some() {
            return self.record(GlError::InvalidOperation);
        }
        match PrimitiveMode::from_gl(mode) {
            Some(mode) => {
                let c = &self.current;
                let mut tail = Vec::with_capacity(imm::STRIDE - imm::TEX);
                c.tex_coord.iter().for_each(|t| tail.extend_from_slice(t));
                c.generic.iter().for_each(|g| tail.extend_from_slice(g));
                self.immediate = Some(Immediate {
                    prim: ImmediatePrimitive {
                        mode,
                        data: Vec::new(),
                        width: imm::TEX,
                        tail,
                        edge_flags: Vec::new(),
                    },
                })
            }
            None => self.record(GlError::InvalidEnum),
        }
    }

    /// `glEnd`: the primitive is complete and is drawn (errors as for `glDrawArrays`, the
    /// cause in [`Context::last_draw_failure`]).
    pub fn end(&mut self) {
        if self.lists.compiling() && !self.compile_end() {
            return;
        }
        match self.immediate.take() {
            Some(imm) => {
                self.draw_immediate(&imm.prim);
                self.submitted = Some(imm.prim);
            }
            None => self.record(GlError::InvalidOperation),
        }
    }

    /// The primitive of the last `glEnd` (already drawn), taken, for inspection.
    pub fn take_immediate_primitive(&mut self) -> Option<ImmediatePrimitive> {
        self.submitted.take()
    }

    /// Emits a vertex at `position` with the current attributes (inside `glBegin` only;
    /// GL leaves a vertex outside undefined, here it is ignored).
    #[inline]
    fn emit_vertex(&mut self, position: [f32; 4]) {
        if self.lists.compiling() && !self.compile_attrib(slot::POSITION, position) {
            return;
        }
        self.push_vertex(position);
    }

    /// [`Self::emit_vertex`] after its display-list line.
    fn push_vertex(&mut self, position: [f32; 4]) {
        let c = &self.current;
        let Some(imm) = self.immediate.as_mut() else {
            return;
        };
        let width = imm.prim.width;
        let d = &mut imm.prim.data;
        if d.try_reserve(width).is_err() {
            return self.record(GlError::OutOfMemory);
        }
        c.push_vertex(d, position, width);
        imm.prim.edge_flags.push(c.edge_flag);
    }

    /// After a current attribute whose layout floats end at `end` changed: inside
    /// `glBegin`/`glEnd` the primitive stores it per vertex from now on.
    fn attribute_changed(&mut self, end: usize) {
        if let Some(imm) = self.immediate.as_mut() {
            if let Err(e) = imm.prim.widen(end) {
                self.record(e);
            }
        }
    }

    /// `glEdgeFlag` (allowed between `glBegin` and `glEnd`). Compiled into a display list
    /// inside a primitive, it takes effect before the primitive's draw (the list's arrays
    /// carry no edge flags), so such a primitive's vertices share the last flag.
    pub fn edge_flag(&mut self, flag: GLboolean) {
        crate::lists::compiled_in_begin!(self, move |c| c.edge_flag(flag));
        self.current.edge_flag = flag;
    }

    /// `glEdgeFlagv`.
    pub fn edge_flag_v(&mut self, flag: &[GLboolean; 1]) {
        self.edge_flag(flag[0]);
    }

    /// `glVertex2f`.
    // Inline: the per-vertex calls stay small enough for callers in other crates (the C
    // entry points) with their display-list line.
    #[inline]
    pub fn vertex_2f(&mut self, x: GLfloat, y: GLfloat) {
        self.emit_vertex([x, y, 0.0, 1.0]);
    }

    /// `glVertex3f`.
    #[inline]
    pub fn vertex_3f(&mut self, x: GLfloat, y: GLfloat, z: GLfloat) {
        self.emit_vertex([x, y, z, 1.0]);
    }

    /// `glVertex4f`.
    #[inline]
    pub fn vertex_4f(&mut self, x: GLfloat, y: GLfloat, z: GLfloat, w: GLfloat) {
        self.emit_vertex([x, y, z, w]);
    }

    /// `glVertex3fv`.
    pub fn vertex_3fv(&mut self, v: &[GLfloat; 3]) {
        self.vertex_3f(v[0], v[1], v[2]);
    }

    /// `glColor3f` (alpha 1).
    pub fn color_3f(&mut self, r: GLfloat, g: GLfloat, b: GLfloat) {
        self.color_4f(r, g, b, 1.0);
    }

    /// `glColor4f`. Under `GL_COLOR_MATERIAL` the tracked material colours follow.
    #[inline]
    pub fn color_4f(&mut self, r: GLfloat, g: GLfloat, b: GLfloat, a: GLfloat) {
        if self.lists.compiling() && !self.compile_attrib(slot::COLOR, [r, g, b, a]) {
            return;
        }
        self.current.color = [r, g, b, a];
        self.sync_color_material();
    }

    /// `glColor3fv`.
    pub fn color_3fv(&mut self, v: &[GLfloat; 3]) {
        self.color_3f(v[0], v[1], v[2]);
    }

    /// `glColor4fv`.
    pub fn color_4fv(&mut self, v: &[GLfloat; 4]) {
        self.color_4f(v[0], v[1], v[2], v[3]);
    }

    /// `glColor4ub` (components / 255).
    pub fn color_4ub(&mut self, r: u8, g: u8, b: u8, a: u8) {
        let f = |c: u8| c as f32 / 255.0;
        self.color_4f(f(r), f(g), f(b), f(a));
    }

    /// `glColor3ub`.
    pub fn color_3ub(&mut self, r: u8, g: u8, b: u8) {
        self.color_4ub(r, g, b, 255);
    }

    /// `glSecondaryColor3f`.
    pub fn secondary_color_3f(&mut self, r: GLfloat, g: GLfloat, b: GLfloat) {
        if self.lists.compiling() && !self.compile_attrib(slot::SECONDARY, [r, g, b, 1.0]) {
            return;
        }
        self.current.secondary_color = [r, g, b, 1.0];
    }

    /// `glNormal3f`.
    #[inline]
    pub fn normal_3f(&mut self, x: GLfloat, y: GLfloat, z: GLfloat) {
        if self.lists.compiling() && !self.compile_attrib(slot::NORMAL, [x, y, z, 1.0]) {
            return;
        }
        self.current.normal = [x, y, z];
    }

    /// `glNormal3fv`.
    pub fn normal_3fv(&mut self, v: &[GLfloat; 3]) {
        self.normal_3f(v[0], v[1], v[2]);
    }

    /// `glTexCoord1f` (set 0).
    pub fn tex_coord_1f(&mut self, s: GLfloat) {
        if self.lists.compiling() && !self.compile_attrib(slot::tex(0), [s, 0.0, 0.0, 1.0]) {
            return;
        }
        self.current.tex_coord[0] = [s, 0.0, 0.0, 1.0];
        self.attribute_changed(imm::TEX + 4);
    }

    /// `glTexCoord2f`.
    #[inline]
    pub fn tex_coord_2f(&mut self, s: GLfloat, t: GLfloat) {
        if self.lists.compiling() && !self.compile_attrib(slot::tex(0), [s, t, 0.0, 1.0]) {
            return;
        }
        self.current.tex_coord[0] = [s, t, 0.0, 1.0];
        self.attribute_changed(imm::TEX + 4);
    }

    /// `glTexCoord3f`.
    pub fn tex_coord_3f(&mut self, s: GLfloat, t: GLfloat, r: GLfloat) {
        if self.lists.compiling() && !self.compile_attrib(slot::tex(0), [s, t, r, 1.0]) {
            return;
        }
        self.current.tex_coord[0] = [s, t, r, 1.0];
        self.attribute_changed(imm::TEX + 4);
    }

    /// `glTexCoord4f`.
    pub fn tex_coord_4f(&mut self, s: GLfloat, t: GLfloat, r: GLfloat, q: GLfloat) {
        if self.lists.compiling() && !self.compile_attrib(slot::tex(0), [s, t, r, q]) {
            return;
        }
        self.current.tex_coord[0] = [s, t, r, q];
        self.attribute_changed(imm::TEX + 4);
    }

    /// `glMultiTexCoord4f`: `GL_INVALID_ENUM` beyond `GL_MAX_TEXTURE_COORDS`.
    pub fn multi_tex_coord_4f(
        &mut self,
        target: GLenum,
        s: GLfloat,
        t: GLfloat,
        r: GLfloat,
        q: GLfloat,
    ) {
        let unit = target.wrapping_sub(gl::TEXTURE0) as usize;
        if self.lists.compiling() {
            let go_on = match unit < TEX_UNITS {
                true => self.compile_attrib(slot::tex(unit), [s, t, r, q]),
                false => self.compile_error(GlError::InvalidEnum),
            };
            if !go_on {
                return;
            }
        }
        match self.current.tex_coord.get_mut(unit) {
            Some(tc) => {
                *tc = [s, t, r, q];
                self.attribute_changed(imm::TEX + 4 * (unit + 1));
            }
            None => self.record(GlError::InvalidEnum),
        }
    }

    /// `glMultiTexCoord1f`.
    pub fn multi_tex_coord_1f(&mut self, target: GLenum, s: GLfloat) {
        self.multi_tex_coord_4f(target, s, 0.0, 0.0, 1.0);
    }

    /// `glMultiTexCoord2f`.
    pub fn multi_tex_coord_2f(&mut self, target: GLenum, s: GLfloat, t: GLfloat) {
        self.multi_tex_coord_4f(target, s, t, 0.0, 1.0);
    }

    /// `glMultiTexCoord3f`.
    pub fn multi_tex_coord_3f(&mut self, target: GLenum, s: GLfloat, t: GLfloat, r: GLfloat) {
        self.multi_tex_coord_4f(target, s, t, r, 1.0);
    }

    /// `glFogCoordf`.
    pub fn fog_coord_f(&mut self, c: GLfloat) {
        if self.lists.compiling() && !self.compile_attrib(slot::FOG, [c, 0.0, 0.0, 1.0]) {
            return;
        }
        self.current.fog_coord = c;
    }

    /// `glVertexAttrib4f`. Attribute 0 is the vertex position: between `glBegin` and
    /// `glEnd` it emits a vertex, like `glVertex`.
    pub fn vertex_attrib_4f(
        &mut self,
        index: GLuint,
        x: GLfloat,
        y: GLfloat,
        z: GLfloat,
        w: GLfloat,
    ) {
        if self.lists.compiling() {
            let go_on = match index < MAX_VERTEX_ATTRIBS {
                true => self.compile_attrib(slot::generic(index as usize), [x, y, z, w]),
                false => self.compile_error(GlError::InvalidValue),
            };
            if !go_on {
                return;
            }
        }
        if index >= MAX_VERTEX_ATTRIBS {
            return self.record(GlError::InvalidValue);
        }
        if index == 0 && self.immediate.is_some() {
            return self.push_vertex([x, y, z, w]);
        }
        self.current.generic[index as usize] = [x, y, z, w];
        self.attribute_changed(imm::GENERIC_BASE + 4 * (index as usize + 1));
    }

    /// `glVertexAttrib1f`.
    pub fn vertex_attrib_1f(&mut self, index: GLuint, x: GLfloat) {
        self.vertex_attrib_4f(index, x, 0.0, 0.0, 1.0);
    }

    /// `glVertexAttrib2f`.
    pub fn vertex_attrib_2f(&mut self, index: GLuint, x: GLfloat, y: GLfloat) {
        self.vertex_attrib_4f(index, x, y, 0.0, 1.0);
    }

    /// `glVertexAttrib3f`.
    pub fn vertex_attrib_3f(&mut self, index: GLuint, x: GLfloat, y: GLfloat, z: GLfloat) {
        self.vertex_attrib_4f(index, x, y, z, 1.0);
    }

    /// `glVertexAttrib1fv`.
    pub fn vertex_attrib_1fv(&mut self, index: GLuint, v: &[GLfloat; 1]) {
        self.vertex_attrib_1f(index, v[0]);
    }

    /// `glVertexAttrib2fv`.
    pub fn vertex_attrib_2fv(&mut self, index: GLuint, v: &[GLfloat; 2]) {
        self.vertex_attrib_2f(index, v[0], v[1]);
    }

    /// `glVertexAttrib3fv`.
    pub fn vertex_attrib_3fv(&mut self, index: GLuint, v: &[GLfloat; 3]) {
        self.vertex_attrib_3f(index, v[0], v[1], v[2]);
    }

    /// `glVertexAttrib4fv`.
    pub fn vertex_attrib_4fv(&mut self, index: GLuint, v: &[GLfloat; 4]) {
        self.vertex_attrib_4f(index, v[0], v[1], v[2], v[3]);
    }

    /// The current attribute values.
    pub fn current_attribs(&self) -> &Current {
        &self.current
    }

    /// `glEnableVertexAttribArray`.
    pub fn enable_vertex_attrib_array(&mut self, index: GLuint) {
        self.set_generic_enabled(index, true);
    }

    /// `glDisableVertexAttribArray`.
    pub fn disable_vertex_attrib_array(&mut self, index: GLuint) {
        self.set_generic_enabled(index, false);
    }

    fn set_generic_enabled(&mut self, index: GLuint, on: bool) {
        if !self.check_outside_begin_end() {
            return;
        }
        match self.arrays.generic.get_mut(index as usize) {
            Some(a) => a.enabled = on,
            None => self.record(GlError::InvalidValue),
        }
    }

    /// The array a client capability names (`GL_TEXTURE_COORD_ARRAY`: the client-active set).
    fn client_array(&mut self, cap: GLenum) -> Option<&mut ArraySpec> {
        let a = &mut self.arrays;
        Some(match cap {
            gl::VERTEX_ARRAY => &mut a.vertex,
            gl::NORMAL_ARRAY => &mut a.normal,
            gl::COLOR_ARRAY => &mut a.color,
            gl::SECONDARY_COLOR_ARRAY => &mut a.secondary_color,
            gl::FOG_COORD_ARRAY => &mut a.fog_coord,
            gl::TEXTURE_COORD_ARRAY => &mut a.tex_coord[a.client_active],
            gl::EDGE_FLAG_ARRAY => &mut a.edge_flag,
            gl::INDEX_ARRAY => &mut a.index,
            _ => return None,
        })
    }

    /// The client capability `cap`, if it is one.
    pub(crate) fn client_capability(&mut self, cap: GLenum) -> Option<bool> {
        self.client_array(cap).map(|a| a.enabled)
    }

    /// `glEnableClientState`.
    pub fn enable_client_state(&mut self, array: GLenum) {
        self.set_client_state(array, true);
    }

    /// `glDisableClientState`.
    pub fn disable_client_state(&mut self, array: GLenum) {
        self.set_client_state(array, false);
    }

    fn set_client_state(&mut self, array: GLenum, on: bool) {
        if !self.check_outside_begin_end() {
            return;
        }
        match self.client_array(array) {
            Some(a) => a.enabled = on,
            None => self.record(GlError::InvalidEnum),
        }
    }

    /// `glClientActiveTexture`.
    pub fn client_active_texture(&mut self, texture: GLenum) {
        let unit = texture.wrapping_sub(gl::TEXTURE0) as usize;
        if unit >= TEX_UNITS {
            return self.record(GlError::InvalidEnum);
        }
        self.arrays.client_active = unit;
    }

    /// Resolves a pointer against the `GL_ARRAY_BUFFER` binding.
    fn array_source(&self, ptr: Pointer) -> Result<ArraySource, GlError> {
        match (ptr, self.buffers.array) {
            (Pointer::Client(c), 0) => Ok(ArraySource::Client(c)),
            (Pointer::Offset(offset), name) if name != 0 => {
                Ok(ArraySource::Buffer { name, offset })
            }
            _ => Err(GlError::InvalidOperation),
        }
    }

    /// Validates and stores one array's format and pointer.
    #[allow(clippy::too_many_arguments)] // the fields of one array
    pub(crate) fn set_pointer(
        &mut self,
        which: impl FnOnce(&mut Arrays) -> &mut ArraySpec,
        sizes: &[i32],
        types: &[AttribType],
        size: GLint,
        ty: GLenum,
        normalized: bool,
        stride: GLsizei,
        ptr: Pointer,
    ) {
        if !self.check_outside_begin_end() {
            return;
        }
        if !sizes.contains(&size) || stride < 0 {
            return self.record(GlError::InvalidValue);
        }
        let Some(ty) = AttribType::from_gl(ty).filter(|t| types.contains(t)) else {
            return self.record(GlError::InvalidEnum);
        };
        let source = match self.array_source(ptr) {
            Ok(s) => s,
            Err(e) => return self.record(e),
        };
        let a = which(&mut self.arrays);
        a.size = size;
        a.ty = ty;
        a.normalized = normalized;
        a.stride = stride;
        a.source = source;
    }

    /// `glVertexAttribPointer`.
    pub fn vertex_attrib_pointer(
        &mut self,
        index: GLuint,
        size: GLint,
        ty: GLenum,
        normalized: GLboolean,
        stride: GLsizei,
        ptr: Pointer,
    ) {
        if index >= MAX_VERTEX_ATTRIBS {
            return self.record(GlError::InvalidValue);
        }
        use AttribType::*;
        let all = [
            Byte,
            UnsignedByte,
            Short,
            UnsignedShort,
            Int,
            UnsignedInt,
            Float,
            Double,
        ];
        self.set_pointer(
            |a| &mut a.generic[index as usize],
            &[1, 2, 3, 4],
            &all,
            size,
            ty,
            normalized,
            stride,
            ptr,
        );
    }

    /// `glVertexPointer` (size 2-4; short, int, float, double).
    pub fn vertex_pointer(&mut self, size: GLint, ty: GLenum, stride: GLsizei, ptr: Pointer) {
        use AttribType::*;
        self.set_pointer(
            |a| &mut a.vertex,
            &[2, 3, 4],
            &[Short, Int, Float, Double],
            size,
            ty,
            false,
            stride,
            ptr,
        );
    }

    /// `glNormalPointer` (byte, short, int, float, double; integers normalised).
    pub fn normal_pointer(&mut self, ty: GLenum, stride: GLsizei, ptr: Pointer) {
        use AttribType::*;
        self.set_pointer(
            |a| &mut a.normal,
            &[3],
            &[Byte, Short, Int, Float, Double],
            3,
            ty,
            true,
            stride,
            ptr,
        );
    }

    /// `glColorPointer` (size 3-4; every type; integers normalised).
    pub fn color_pointer(&mut self, size: GLint, ty: GLenum, stride: GLsizei, ptr: Pointer) {
        use AttribType::*;
        let all = [
            Byte,
            UnsignedByte,
            Short,
            UnsignedShort,
            Int,
            UnsignedInt,
            Float,
            Double,
        ];
        self.set_pointer(|a| &mut a.color, &[3, 4], &all, size, ty, true, stride, ptr);
    }

    /// `glSecondaryColorPointer` (size 3; every type; integers normalised).
    pub fn secondary_color_pointer(
        &mut self,
        size: GLint,
        ty: GLenum,
        stride: GLsizei,
        ptr: Pointer,
    ) {
        use AttribType::*;
        let all = [
            Byte,
            UnsignedByte,
            Short,
            UnsignedShort,
            Int,
            UnsignedInt,
            Float,
            Double,
        ];
        self.set_pointer(
            |a| &mut a.secondary_color,
            &[3],
            &all,
            size,
            ty,
            true,
            stride,
            ptr,
        );
    }

    /// `glFogCoordPointer` (float, double).
    pub fn fog_coord_pointer(&mut self, ty: GLenum, stride: GLsizei, ptr: Pointer) {
        use AttribType::*;
        self.set_pointer(
            |a| &mut a.fog_coord,
            &[1],
            &[Float, Double],
            1,
            ty,
            false,
            stride,
            ptr,
        );
    }

    /// `glEdgeFlagPointer`: one `GLboolean` byte per vertex, `stride` bytes apart (0: packed).
    pub fn edge_flag_pointer(&mut self, stride: GLsizei, ptr: Pointer) {
        use AttribType::*;
        self.set_pointer(
            |a| &mut a.edge_flag,
            &[1],
            &[UnsignedByte],
            1,
            gl::UNSIGNED_BYTE,
            false,
            stride,
            ptr,
        );
    }

    /// `glTexCoordPointer` for the client-active texture set (size 1-4; short, int, float,
    /// double).
    pub fn tex_coord_pointer(&mut self, size: GLint, ty: GLenum, stride: GLsizei, ptr: Pointer) {
        use AttribType::*;
        let unit = self.arrays.client_active;
        self.set_pointer(
            |a| &mut a.tex_coord[unit],
            &[1, 2, 3, 4],
            &[Short, Int, Float, Double],
            size,
            ty,
            false,
            stride,
            ptr,
        );
    }

    /// `glGetVertexAttribfv`; empty on error. `GL_CURRENT_VERTEX_ATTRIB` of attribute 0 is
    /// `GL_INVALID_OPERATION` (it aliases the vertex position, which has no current value).
    pub fn get_vertex_attrib_fv(&mut self, index: GLuint, pname: GLenum) -> Vec<GLfloat> {
        let Some(a) = self.arrays.generic.get(index as usize) else {
            self.record(GlError::InvalidValue);
            return Vec::new();
        };
        match pname {
            gl::VERTEX_ATTRIB_ARRAY_ENABLED => vec![a.enabled as u8 as f32],
            gl::VERTEX_ATTRIB_ARRAY_SIZE => vec![a.size as f32],
            gl::VERTEX_ATTRIB_ARRAY_STRIDE => vec![a.stride as f32],
            gl::VERTEX_ATTRIB_ARRAY_TYPE => vec![a.ty.to_gl() as f32],
            gl::VERTEX_ATTRIB_ARRAY_NORMALIZED => vec![a.normalized as u8 as f32],
            gl::VERTEX_ATTRIB_ARRAY_BUFFER_BINDING => match a.source {
                ArraySource::Buffer { name, .. } => vec![name as f32],
                _ => vec![0.0],
            },
            gl::CURRENT_VERTEX_ATTRIB if index == 0 => {
                self.record(GlError::InvalidOperation);
                Vec::new()
            }
            gl::CURRENT_VERTEX_ATTRIB => self.current.generic[index as usize].to_vec(),
            _ => {
                self.record(GlError::InvalidEnum);
                Vec::new()
            }
        }
    }

    /// `glGetVertexAttribiv` (values rounded to integers).
    pub fn get_vertex_attrib_iv(&mut self, index: GLuint, pname: GLenum) -> Vec<GLint> {
        self.get_vertex_attrib_fv(index, pname)
            .into_iter()
            .map(|v| v.round() as GLint)
            .collect()
    }
}
