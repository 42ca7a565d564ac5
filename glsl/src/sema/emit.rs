//! The one abstraction that lets the same code both *compute* GLSL operations on constants
//! (constant expressions: array sizes, `const` initialisers) and *emit* them as IR
//! instructions (the lowering). Every operator, constructor and built-in function is written
//! once against [`Emit`]; `const_eval::Folder` implements it with `f32`/`i32` arithmetic that
//! performs exactly the IR operations, `lower::Builder` implements it by appending
//! instructions. So a constant folded by the checker has the value the IR would compute.

use crate::ir::{BinOp, TexDim, UnOp};

/// A texture lookup request, coordinates already projected.
#[derive(Clone, Debug)]
pub(crate) struct TexRequest<V, S> {
    /// The sampler.
    pub sampler: S,
    /// Dimensionality (from the sampler type).
    pub dim: TexDim,
    /// `dim.coords()` coordinates.
    pub coords: Vec<V>,
    /// Depth reference of a shadow lookup.
    pub shadow_ref: Option<V>,
    /// LOD selection.
    pub lod: TexLodArg<V>,
}

/// LOD of a texture request.
#[derive(Clone, Copy, Debug)]
pub(crate) enum TexLodArg<V> {
    Implicit,
    Bias(V),
    Explicit(V),
    /// d/dx and d/dy of the coordinates, padded to 3 with the first ([`crate::ir::TexLod::Grad`]).
    Grad([V; 3], [V; 3]),
}

/// Something that can evaluate or emit scalar operations. `V` is a scalar value (a constant
/// or an IR value id); operations derive their result type from the operator as the IR does.
pub(crate) trait Emit {
    /// A scalar value.
    type V: Copy;
    /// A resolved sampler (`()` for the constant folder, which cannot sample).
    type Sampler: Clone;

    /// A float constant.
    fn float(&mut self, x: f32) -> Self::V;
    /// An int constant.
    fn int(&mut self, x: i32) -> Self::V;
    /// A bool constant.
    fn boolean(&mut self, x: bool) -> Self::V;
    /// A unary operation.
    fn unary(&mut self, op: UnOp, a: Self::V) -> Self::V;
    /// A binary operation.
    fn binary(&mut self, op: BinOp, a: Self::V, b: Self::V) -> Self::V;
    /// `c ? a : b` on already evaluated operands.
    fn select(&mut self, c: Self::V, a: Self::V, b: Self::V) -> Self::V;
    /// A texture lookup: RGBA.
    fn texture(&mut self, req: TexRequest<Self::V, Self::Sampler>) -> [Self::V; 4];
    /// Component `comp` of `noiseN(args)`.
    fn noise(&mut self, comp: u8, args: &[Self::V]) -> Self::V;
    /// The operands of `ftransform()`: `gl_ModelViewProjectionMatrix` (16 floats,
    /// column-major) and `gl_Vertex` (4 floats).
    fn ftransform_operands(&mut self) -> (Vec<Self::V>, Vec<Self::V>);
}
