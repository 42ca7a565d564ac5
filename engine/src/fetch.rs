//! Vertex fetch: builds the vertex attributes of a draw in the layout `tessera_raster::Draw`
//! takes (`n_inputs` floats per vertex: slot `s` of vertex `v` at `data[v * n_inputs + s]`,
//! slots being the vertex module's flat inputs). The rasterizer gathers them into the
//! kernel's 8-lane groups itself, after it has decided which vertices an element list
//! reuses, so the fetch converts each vertex once and never pads.
//!
//! Each active attribute of the program is fed by its array when enabled, else by the
//! current value. Integer arrays are converted per GL 2.1 table 2.9 when normalised (normals
//! and colours always are), missing components default to (0, 0, 0, 1). Generic attribute 0
//! aliases the vertex position: its array, when enabled, takes precedence over
//! `glVertexPointer` (section 2.8).

use tessera_glsl::program::{ActiveAttribute, BuiltinAttrib, Program};

use crate::aligned::AlignedF32;
use crate::attribs::{imm, ArraySource, ArraySpec, AttribType, ImmediatePrimitive, Pointer};
use crate::context::Context;
use crate::error::GlError;
use crate::gl::{self, GLenum, GLsizei};
use tessera_glsl::uniform_state::limits::{MAX_TEXTURE_COORDS, MAX_VERTEX_ATTRIBS};

/// Which vertices a draw reads from the arrays.
#[derive(Clone, Copy, Debug)]
pub enum VertexRange<'a> {
    /// `glDrawArrays(first, count)`.
    Range {
        /// First vertex index.
        first: u32,
        /// Number of vertices.
        count: u32,
    },
    /// Explicit vertex indices (deduplicated element indices, for example).
    Indices(&'a [u32]),
}

impl VertexRange<'_> {
    fn len(&self) -> usize {
        match self {
            VertexRange::Range { count, .. } => *count as usize,
            VertexRange::Indices(i) => i.len(),
        }
    }

    /// The largest vertex index (`None` for an empty range).
    fn max_index(&self) -> Option<u64> {
        match self {
            VertexRange::Range { first, count } => {
                (*count > 0).then(|| *first as u64 + *count as u64 - 1)
            }
            VertexRange::Indices(i) => i.iter().max().map(|&m| m as u64),
        }
    }

    fn index(&self, v: usize) -> u64 {
        match self {
            VertexRange::Range { first, .. } => *first as u64 + v as u64,
            VertexRange::Indices(i) => i[v] as u64,
        }
    }
}

/// Fetched vertex inputs, reusable across draws (the buffer only grows).
#[derive(Clone, Debug, Default)]
pub struct VertexInputs {
    /// `vertices * n_inputs` floats, 16-byte aligned.
    pub data: AlignedF32,
    /// Number of vertices.
    pub vertices: u32,
    /// Floats per vertex (the vertex module's input slot count).
    pub n_inputs: u32,
}

impl VertexInputs {
    fn prepare(&mut self, vertices: usize, n_inputs: usize) -> Result<(), GlError> {
        let total = vertices.checked_mul(n_inputs).ok_or(GlError::OutOfMemory)?;
        self.data
            .try_reset(total)
            .map_err(|_| GlError::OutOfMemory)?;
        self.vertices = u32::try_from(vertices).map_err(|_| GlError::OutOfMemory)?;
        self.n_inputs = n_inputs as u32;
        Ok(())
    }

    fn put(&mut self, v: usize, slot: usize, value: f32) {
        let n = self.n_inputs as usize;
        self.data.as_mut_slice()[v * n + slot] = value;
    }

    /// Input slot `slot` of vertex `v` (for tests and debugging).
    pub fn get(&self, v: usize, slot: usize) -> f32 {
        self.data.as_slice()[v * self.n_inputs as usize + slot]
    }
}

/// Where one column of an attribute comes from.
pub(crate) enum Feed<'a> {
    Array(&'a ArraySpec),
    Constant([f32; 4]),
}

/// Rows (components) and columns of an attribute type (`matN` attributes use N locations).
fn shape(a: &ActiveAttribute) -> (usize, usize) {
    match a.ty.components() {
        16 => (4, 4),
        9 => (3, 3),
        4 if matches!(a.ty, tessera_glsl::program::GlType::FloatMat2) => (2, 2),
        n => (n as usize, 1),
    }
}

/// A component type that arrays store.
trait Component: Copy {
    const SIZE: usize;
    fn read(b: &[u8]) -> Self;
    fn to_f32(self, normalized: bool) -> f32;
}

macro_rules! component {
    ($t:ty, $n:expr, |$v:ident| $norm:expr) => {
        impl Component for $t {
            const SIZE: usize = $n;
            fn read(b: &[u8]) -> Self {
                let mut a = [0u8; $n];
                a.copy_from_slice(&b[..$n]);
                <$t>::from_ne_bytes(a)
            }
            fn to_f32(self, normalized: bool) -> f32 {
                let $v = self;
                if normalized {
                    $norm
                } else {
                    $v as f32
                }
            }
        }
    };
}

// GL 2.1 table 2.9: unsigned c / (2^b - 1), signed (2c + 1) / (2^b - 1), in double.
component!(u8, 1, |c| (c as f64 / 255.0) as f32);
component!(i8, 1, |c| ((2.0 * c as f64 + 1.0) / 255.0) as f32);
component!(u16, 2, |c| (c as f64 / 65535.0) as f32);
component!(i16, 2, |c| ((2.0 * c as f64 + 1.0) / 65535.0) as f32);
component!(u32, 4, |c| (c as f64 / 4294967295.0) as f32);
component!(i32, 4, |c| ((2.0 * c as f64 + 1.0) / 4294967295.0) as f32);
component!(f32, 4, |c| c);
component!(f64, 8, |c| c as f32);

impl Context {
    /// Whether the arrays emit vertices at all: GL draws nothing when neither the vertex
    /// array nor generic array 0 is enabled.
    pub fn arrays_emit_vertices(&self) -> bool {
        self.arrays.vertex.enabled || self.arrays.generic[0].enabled
    }

    /// Where column `column` of attribute `a` comes from.
    pub(crate) fn feed(&self, a: &ActiveAttribute, column: usize) -> Feed<'_> {
        let ar = &self.arrays;
        let cur = &self.current;
        match a.builtin {
            Some(BuiltinAttrib::Vertex) => self.position_feed(),
            Some(BuiltinAttrib::Normal) if ar.normal.enabled => Feed::Array(&ar.normal),
            Some(BuiltinAttrib::Normal) => {
                Feed::Constant([cur.normal[0], cur.normal[1], cur.normal[2], 1.0])
            }
            Some(BuiltinAttrib::Color) if ar.color.enabled => Feed::Array(&ar.color),
            Some(BuiltinAttrib::Color) => Feed::Constant(cur.color),
            Some(BuiltinAttrib::SecondaryColor) if ar.secondary_color.enabled => {
                Feed::Array(&ar.secondary_color)
            }
            Some(BuiltinAttrib::SecondaryColor) => Feed::Constant(cur.secondary_color),
            Some(BuiltinAttrib::FogCoord) if ar.fog_coord.enabled => Feed::Array(&ar.fog_coord),
            Some(BuiltinAttrib::FogCoord) => Feed::Constant([cur.fog_coord, 0.0, 0.0, 1.0]),
            Some(BuiltinAttrib::MultiTexCoord(u)) => match ar.tex_coord.get(u as usize) {
                Some(t) if t.enabled => Feed::Array(t),
                _ => Feed::Constant(
                    cur.tex_coord
                        .get(u as usize)
                        .copied()
                        .unwrap_or([0.0, 0.0, 0.0, 1.0]),
                ),
            },
            None => {
                let loc = a.location.unwrap_or(0) as usize + column;
                if loc == 0 {
                    return self.position_feed();
                }
                match ar.generic.get(loc) {
                    Some(g) if g.enabled => Feed::Array(g),
                    Some(_) => Feed::Constant(cur.generic[loc]),
                    None => Feed::Constant([0.0, 0.0, 0.0, 1.0]),
                }
            }
        }
    }

    /// The vertex position's source: generic array 0, else the vertex array, else the
    /// current value of generic attribute 0.
    fn position_feed(&self) -> Feed<'_> {
        let ar = &self.arrays;
        if ar.generic[0].enabled {
            Feed::Array(&ar.generic[0])
        } else if ar.vertex.enabled {
            Feed::Array(&ar.vertex)
        } else {
            Feed::Constant(self.current.generic[0])
        }
    }

    pub(crate) fn array_bytes<'a>(
        &'a self,
        spec: &'a ArraySpec,
    ) -> Result<(&'a [u8], usize), GlError> {
        match &spec.source {
            ArraySource::Client(c) => Ok((c.bytes(), 0)),
            ArraySource::Buffer { name, offset } => {
                let data = self.buffers.data(*name).ok_or(GlError::InvalidOperation)?;
                Ok((data, *offset))
            }
            ArraySource::Unset => Err(GlError::InvalidOperation),
        }
    }

    /// Element `index` of array `spec` as four floats, missing components (0, 0, 0, 1);
    /// `GL_INVALID_OPERATION` when it lies outside the data. For display lists, which read
    /// the arrays of a draw when it is compiled.
    pub(crate) fn array_element_value(
        &self,
        spec: &ArraySpec,
        index: u64,
    ) -> Result<[f32; 4], GlError> {
        let (bytes, offset) = self.array_bytes(spec)?;
        element_value(bytes, offset, spec, index)
    }

    /// `GL_INVALID_OPERATION` unless every enabled array `program` reads is set and holds
    /// vertex `max` (the check [`Context::fetch_vertices`] makes before fetching).
    pub(crate) fn check_array_bounds(&self, program: &Program, max: u64) -> Result<(), GlError> {
        for a in &program.attributes {
            for c in 0..shape(a).1 {
                if let Feed::Array(spec) = self.feed(a, c) {
                    let (bytes, offset) = self.array_bytes(spec)?;
                    // In u128: offsets and strides come from the application.
                    let end = offset as u128
                        + max as u128 * spec.effective_stride() as u128
                        + spec.size as u128 * spec.ty.size() as u128;
                    if end > bytes.len() as u128 {
                        return Err(GlError::InvalidOperation);
                    }
                }
            }
        }
        Ok(())
    }

    /// Fills `out` with the inputs of `program`'s vertex stage for the vertices of `range`.
    /// An enabled array that is unset, or too short for an index, is `GL_INVALID_OPERATION`
    /// (C would read out of bounds).
    pub fn fetch_vertices(
        &self,
        program: &Program,
        range: VertexRange,
        out: &mut VertexInputs,
    ) -> Result<(), GlError> {
        let n_inputs = program.vertex.inputs.len();
        let n = range.len();
        // Every array must hold the largest index before anything is allocated, so that a
        // bad draw fails fast and cannot ask for memory in proportion to a bogus count.
        if let Some(max) = range.max_index() {
            self.check_array_bounds(program, max)?;
        }
        out.prepare(n, n_inputs)?;
        for a in &program.attributes {
            let (rows, columns) = shape(a);
            for c in 0..columns {
                let first = a.first_slot as usize + c * rows;
                let slots = (first..first + rows).filter(|&s| s < n_inputs).count();
                if slots == 0 {
                    continue;
                }
                match self.feed(a, c) {
                    Feed::Constant(v) => {
                        for vtx in 0..n {
                            for (r, &x) in v.iter().take(slots).enumerate() {
                                out.put(vtx, first + r, x);
                            }
                        }
                    }
                    Feed::Array(spec) => {
                        let (bytes, offset) = self.array_bytes(spec)?;
                        let job = Column {
                            bytes,
                            offset,
                            spec,
                            first_slot: first,
                            slots,
                        };
                        match spec.ty {
                            AttribType::Byte => job.fill::<i8>(&range, out)?,
                            AttribType::UnsignedByte => job.fill::<u8>(&range, out)?,
                            AttribType::Short => job.fill::<i16>(&range, out)?,
                            AttribType::UnsignedShort => job.fill::<u16>(&range, out)?,
                            AttribType::Int => job.fill::<i32>(&range, out)?,
                            AttribType::UnsignedInt => job.fill::<u32>(&range, out)?,
                            AttribType::Float => job.fill::<f32>(&range, out)?,
                            AttribType::Double => job.fill::<f64>(&range, out)?,
                        }
                    }
                }
            }
        }
        Ok(())
    }

    /// Fills `out` from the vertices of an immediate-mode primitive.
    pub fn fetch_immediate(
        &self,
        program: &Program,
        prim: &ImmediatePrimitive,
        out: &mut VertexInputs,
    ) -> Result<(), GlError> {
        let n_inputs = program.vertex.inputs.len();
        let n = prim.vertex_count();
        out.prepare(n, n_inputs)?;
        for a in &program.attributes {
            let (rows, columns) = shape(a);
            for c in 0..columns {
                let first = a.first_slot as usize + c * rows;
                let at = match a.builtin {
                    Some(BuiltinAttrib::Vertex) => imm::POSITION,
                    Some(BuiltinAttrib::Normal) => imm::NORMAL,
                    Some(BuiltinAttrib::Color) => imm::COLOR,
                    Some(BuiltinAttrib::SecondaryColor) => imm::SECONDARY,
                    Some(BuiltinAttrib::FogCoord) => imm::FOG,
                    Some(BuiltinAttrib::MultiTexCoord(u)) if (u as u32) < MAX_TEXTURE_COORDS => {
                        imm::TEX + 4 * u as usize
                    }
                    Some(BuiltinAttrib::MultiTexCoord(_)) => continue,
                    None => {
                        let loc = a.location.unwrap_or(0) as usize + c;
                        match loc {
                            0 => imm::POSITION,
                            l if l < MAX_VERTEX_ATTRIBS as usize => imm::GENERIC_BASE + 4 * l,
                            _ => continue,
                        }
                    }
                };
                // The normal has 3 stored components and the fog coordinate 1; the rest
                // take the (0, 0, 0, 1) defaults.
                let stored = match at {
                    imm::NORMAL => 3,
                    imm::FOG => 1,
                    _ => 4,
                };
                for r in 0..rows.min(n_inputs.saturating_sub(first)) {
                    let slot = first + r;
                    if r >= stored {
                        let v = if r == 3 { 1.0 } else { 0.0 };
                        (0..n).for_each(|vtx| out.put(vtx, slot, v));
                    } else if at + r < prim.width {
                        let column = prim.data.iter().skip(at + r).step_by(prim.width);
                        column
                            .enumerate()
                            .for_each(|(vtx, &v)| out.put(vtx, slot, v));
                    } else {
                        let v = prim.value(0, at + r);
                        (0..n).for_each(|vtx| out.put(vtx, slot, v));
                    }
                }
            }
        }
        Ok(())
    }

    /// Reads `count` indices of type `ty` for `glDrawElements`: from the element array
    /// buffer at byte offset `Pointer::Offset` when one is bound, else from client memory.
    pub fn read_indices(
        &self,
        count: GLsizei,
        ty: GLenum,
        indices: &Pointer,
        out: &mut Vec<u32>,
    ) -> Result<(), GlError> {
        let src = self.index_bytes(count, ty, indices)?;
        out.clear();
        out.try_reserve(src.len() / index_size(ty)?)
            .map_err(|_| GlError::OutOfMemory)?;
        extend_indices(src, ty, out);
        Ok(())
    }

    /// The bytes of the `count` indices of type `ty` a `glDrawElements` reads, checked
    /// against their buffer as [`Context::read_indices`] checks them.
    pub(crate) fn index_bytes<'a>(
        &'a self,
        count: GLsizei,
        ty: GLenum,
        indices: &'a Pointer,
    ) -> Result<&'a [u8], GlError> {
        let count = usize::try_from(count).map_err(|_| GlError::InvalidValue)?;
        let (bytes, offset): (&[u8], usize) = match (indices, self.buffers.element) {
            (Pointer::Client(c), 0) => (c.bytes(), 0),
            (Pointer::Offset(o), name) if name != 0 => (
                self.buffers.data(name).ok_or(GlError::InvalidOperation)?,
                *o,
            ),
            _ => return Err(GlError::InvalidOperation),
        };
        index_range(bytes, offset, count, ty)
    }
}

/// The `count` indices of type `ty` at byte `offset` of `bytes`; `GL_INVALID_OPERATION` when
/// they lie outside.
pub(crate) fn index_range(
    bytes: &[u8],
    offset: usize,
    count: usize,
    ty: GLenum,
) -> Result<&[u8], GlError> {
    let end = count
        .checked_mul(index_size(ty)?)
        .and_then(|n| n.checked_add(offset))
        .ok_or(GlError::InvalidOperation)?;
    bytes.get(offset..end).ok_or(GlError::InvalidOperation)
}

/// Bytes per index of type `ty`.
pub(crate) fn index_size(ty: GLenum) -> Result<usize, GlError> {
    match ty {
        gl::UNSIGNED_BYTE => Ok(1),
        gl::UNSIGNED_SHORT => Ok(2),
        gl::UNSIGNED_INT => Ok(4),
        _ => Err(GlError::InvalidEnum),
    }
}

/// Appends the indices of type `ty` held in `src` (a whole number of them) to `out`.
pub(crate) fn extend_indices(src: &[u8], ty: GLenum, out: &mut Vec<u32>) {
    // One loop per type, so that each converts without a branch per index.
    match ty {
        gl::UNSIGNED_BYTE => out.extend(src.iter().map(|&b| b as u32)),
        gl::UNSIGNED_SHORT => out.extend(
            src.chunks_exact(2)
                .map(|c| u16::from_ne_bytes([c[0], c[1]]) as u32),
        ),
        _ => out.extend(
            src.chunks_exact(4)
                .map(|c| u32::from_ne_bytes([c[0], c[1], c[2], c[3]])),
        ),
    }
}

/// Element `index` of array `spec` whose data are `bytes` from byte `offset`, as four floats
/// (missing components (0, 0, 0, 1)); `GL_INVALID_OPERATION` when it lies outside them.
pub(crate) fn element_value(
    bytes: &[u8],
    offset: usize,
    spec: &ArraySpec,
    index: u64,
) -> Result<[f32; 4], GlError> {
    match spec.ty {
        AttribType::Byte => element::<i8>(bytes, offset, spec, index),
        AttribType::UnsignedByte => element::<u8>(bytes, offset, spec, index),
        AttribType::Short => element::<i16>(bytes, offset, spec, index),
        AttribType::UnsignedShort => element::<u16>(bytes, offset, spec, index),
        AttribType::Int => element::<i32>(bytes, offset, spec, index),
        AttribType::UnsignedInt => element::<u32>(bytes, offset, spec, index),
        AttribType::Float => element::<f32>(bytes, offset, spec, index),
        AttribType::Double => element::<f64>(bytes, offset, spec, index),
    }
}

/// Element `index` of an array of `T` (see [`Context::array_element_value`]).
fn element<T: Component>(
    bytes: &[u8],
    offset: usize,
    spec: &ArraySpec,
    index: u64,
) -> Result<[f32; 4], GlError> {
    let size = spec.size as usize;
    // In u128: offsets and strides come from the application.
    let start = offset as u128 + index as u128 * spec.effective_stride() as u128;
    if start + (size * T::SIZE) as u128 > bytes.len() as u128 {
        return Err(GlError::InvalidOperation);
    }
    let start = start as usize;
    let mut value = [0.0, 0.0, 0.0, 1.0];
    for (c, dst) in value.iter_mut().take(size).enumerate() {
        *dst = T::read(&bytes[start + c * T::SIZE..]).to_f32(spec.normalized);
    }
    Ok(value)
}

/// One array feeding `slots` consecutive input slots.
struct Column<'a> {
    bytes: &'a [u8],
    offset: usize,
    spec: &'a ArraySpec,
    first_slot: usize,
    slots: usize,
}

impl Column<'_> {
    fn fill<T: Component>(
        &self,
        range: &VertexRange,
        out: &mut VertexInputs,
    ) -> Result<(), GlError> {
        let stride = self.spec.effective_stride() as u128;
        let size = self.spec.size as usize;
        let need = (size * T::SIZE) as u128;
        let len = self.bytes.len() as u128;
        let normalized = self.spec.normalized;
        for v in 0..range.len() {
            let start = self.offset as u128 + range.index(v) as u128 * stride;
            if start + need > len {
                return Err(GlError::InvalidOperation);
            }
            let start = start as usize;
            let mut value = [0.0, 0.0, 0.0, 1.0];
            for (c, dst) in value.iter_mut().take(size).enumerate() {
                *dst = T::read(&self.bytes[start + c * T::SIZE..]).to_f32(normalized);
            }
            for (r, &x) in value.iter().take(self.slots).enumerate() {
                out.put(v, self.first_slot + r, x);
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn table_2_9_normalisation() {
        assert_eq!(255u8.to_f32(true), 1.0);
        assert_eq!(0u8.to_f32(true), 0.0);
        assert_eq!(127i8.to_f32(true), 1.0);
        assert_eq!((-128i8).to_f32(true), -1.0);
        assert_eq!(0i16.to_f32(true), (1.0 / 65535.0f64) as f32);
        assert_eq!(65535u16.to_f32(true), 1.0);
        assert_eq!(i32::MAX.to_f32(true), 1.0);
        assert_eq!(u32::MAX.to_f32(true), 1.0);
        assert_eq!((-5i16).to_f32(false), -5.0);
        assert_eq!(200u8.to_f32(false), 200.0);
    }
}
