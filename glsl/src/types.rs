//! GLSL 1.10/1.20 types: scalars, vectors, matrices (non-square in 1.20), samplers, structs
//! and one-dimensional arrays, with their flattened scalar layout.
//!
//! Role: the checker gives every expression a [`Type`]; the lowering and the linker flatten
//! types into 32-bit slots with [`Types::slots`] and [`Types::leaf_scalars`] (array elements
//! in order, struct members in declaration order, matrices column-major — the order of
//! `docs/ir.md`). Struct types have identity: two definitions are two types even with the
//! same members, so structs live in a per-shader table ([`Types`]) and a [`Type`] refers to
//! one by [`StructId`]. Across shaders (the linker), structs are compared by name and
//! members with [`Types::same_across`].
//!
//! Non-goals: arrays of arrays, integer/double types of later GLSL versions, precision
//! qualifiers (accepted and ignored by the parser).

use crate::ast::SamplerKind;
use crate::ir::{ScalarType, TexDim};
use crate::program::GlType;
use std::fmt;

/// The scalar base of a basic type.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Scalar {
    /// `float`
    Float,
    /// `int`
    Int,
    /// `bool`
    Bool,
}

impl Scalar {
    /// The IR scalar type of one slot.
    pub fn ir(self) -> ScalarType {
        match self {
            Scalar::Float => ScalarType::Float,
            Scalar::Int => ScalarType::Int,
            Scalar::Bool => ScalarType::Bool,
        }
    }
}

/// Index of a struct definition in a [`Types`] table.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct StructId(pub u32);

/// A GLSL type.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub enum Type {
    /// The type of an erroneous expression: it converts to and from everything silently, so
    /// one mistake gives one message.
    Error,
    /// `void` (function results only).
    Void,
    /// `float`, `int`, `bool`.
    Scalar(Scalar),
    /// `vecN`, `ivecN`, `bvecN` with N in 2..=4.
    Vector(Scalar, u8),
    /// `matCxR` (float only): `cols` columns of `rows` components.
    Matrix {
        /// Number of columns, 2..=4.
        cols: u8,
        /// Number of rows (components per column), 2..=4.
        rows: u8,
    },
    /// An opaque sampler (uniforms and `in` parameters only).
    Sampler(SamplerKind),
    /// A struct from the shader's [`Types`] table.
    Struct(StructId),
    /// An array of a non-array type; `None` is an unsized array (`gl_TexCoord[]`, or
    /// `float a[]` in 1.20) whose size the shader fixes later by redeclaration or by the
    /// largest constant index it uses.
    Array(Box<Type>, Option<u32>),
}

/// One member of a struct.
#[derive(Clone, Debug, PartialEq)]
pub struct Field {
    /// Member name.
    pub name: String,
    /// Member type.
    pub ty: Type,
}

/// A struct definition.
#[derive(Clone, Debug, PartialEq)]
pub struct StructDef {
    /// The name; empty for an anonymous struct (`uniform struct { float f; } s;`).
    pub name: String,
    /// Members in declaration order.
    pub fields: Vec<Field>,
}

/// The largest number of 32-bit slots one variable may have. GLSL has no explicit limit; we
/// need one so that `float a[1000000000]` is an error and not a 4 GB allocation. 65536 slots
/// is 4x the largest uniform storage we advertise.
pub const MAX_SLOTS: u32 = 1 << 16;

/// The struct table of one shader.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Types {
    /// All struct definitions; [`StructId`] indexes this.
    pub structs: Vec<StructDef>,
}

impl Type {
    /// `float`
    pub const FLOAT: Type = Type::Scalar(Scalar::Float);
    /// `int`
    pub const INT: Type = Type::Scalar(Scalar::Int);
    /// `bool`
    pub const BOOL: Type = Type::Scalar(Scalar::Bool);

    /// `vecN`/`ivecN`/`bvecN`, or the scalar when `n == 1`.
    pub fn vector(s: Scalar, n: u8) -> Type {
        if n == 1 {
            Type::Scalar(s)
        } else {
            Type::Vector(s, n)
        }
    }

    /// `vecN` (or `float`).
    pub fn vec(n: u8) -> Type {
        Type::vector(Scalar::Float, n)
    }

    /// `matCxR`.
    pub fn mat(cols: u8, rows: u8) -> Type {
        Type::Matrix { cols, rows }
    }

    /// Whether this is the error type (or an array of it).
    pub fn is_error(&self) -> bool {
        match self {
            Type::Error => true,
            Type::Array(e, _) => e.is_error(),
            _ => false,
        }
    }

    /// The scalar base of a scalar, vector or matrix.
    pub fn scalar(&self) -> Option<Scalar> {
        match self {
            Type::Scalar(s) | Type::Vector(s, _) => Some(*s),
            Type::Matrix { .. } => Some(Scalar::Float),
            _ => None,
        }
    }

    /// Whether this is a scalar, vector or matrix.
    pub fn is_basic(&self) -> bool {
        matches!(
            self,
            Type::Scalar(_) | Type::Vector(..) | Type::Matrix { .. }
        )
    }

    /// Whether this is a scalar or vector of floats or ints (arithmetic operands).
    pub fn is_numeric(&self) -> bool {
        matches!(self.scalar(), Some(Scalar::Float | Scalar::Int))
    }

    /// Whether this is an array.
    pub fn is_array(&self) -> bool {
        matches!(self, Type::Array(..))
    }

    /// The element type of an array.
    pub fn element(&self) -> Option<&Type> {
        match self {
            Type::Array(e, _) => Some(e),
            _ => None,
        }
    }

    /// The declared length of a sized array.
    pub fn array_len(&self) -> Option<u32> {
        match self {
            Type::Array(_, n) => *n,
            _ => None,
        }
    }

    /// Whether this is an array without a size.
    pub fn is_unsized_array(&self) -> bool {
        matches!(self, Type::Array(_, None))
    }

    /// The same type with `int` components replaced by `float` (the 1.20 implicit
    /// conversion target), if such a conversion exists.
    pub fn int_to_float(&self) -> Option<Type> {
        match self {
            Type::Scalar(Scalar::Int) => Some(Type::FLOAT),
            Type::Vector(Scalar::Int, n) => Some(Type::Vector(Scalar::Float, *n)),
            _ => None,
        }
    }

    /// Whether the type is or contains a sampler.
    pub fn contains_sampler(&self, types: &Types) -> bool {
        match self {
            Type::Sampler(_) => true,
            Type::Array(e, _) => e.contains_sampler(types),
            Type::Struct(id) => types
                .get(*id)
                .fields
                .iter()
                .any(|f| f.ty.contains_sampler(types)),
            _ => false,
        }
    }

    /// Whether the type is or contains an array.
    pub fn contains_array(&self, types: &Types) -> bool {
        match self {
            Type::Array(..) => true,
            Type::Struct(id) => types
                .get(*id)
                .fields
                .iter()
                .any(|f| f.ty.contains_array(types)),
            _ => false,
        }
    }

    /// The IR scalar type of a basic type's slots.
    pub fn ir_scalar(&self) -> Option<ScalarType> {
        self.scalar().map(Scalar::ir)
    }

    /// For a basic type: the number of columns (1 for scalars and vectors) and the number of
    /// rows (components per column).
    pub fn shape(&self) -> Option<(u8, u8)> {
        match self {
            Type::Scalar(_) => Some((1, 1)),
            Type::Vector(_, n) => Some((1, *n)),
            Type::Matrix { cols, rows } => Some((*cols, *rows)),
            _ => None,
        }
    }

    /// Number of components of a basic type.
    pub fn components(&self) -> Option<u32> {
        self.shape().map(|(c, r)| c as u32 * r as u32)
    }

    /// GL type of a basic or sampler type (`glGetActiveUniform`).
    pub fn gl_type(&self) -> Option<GlType> {
        use GlType::*;
        Some(match self {
            Type::Scalar(Scalar::Float) => Float,
            Type::Scalar(Scalar::Int) => Int,
            Type::Scalar(Scalar::Bool) => Bool,
            Type::Vector(s, n) => match (s, n) {
                (Scalar::Float, 2) => FloatVec2,
                (Scalar::Float, 3) => FloatVec3,
                (Scalar::Float, 4) => FloatVec4,
                (Scalar::Int, 2) => IntVec2,
                (Scalar::Int, 3) => IntVec3,
                (Scalar::Int, 4) => IntVec4,
                (Scalar::Bool, 2) => BoolVec2,
                (Scalar::Bool, 3) => BoolVec3,
                (Scalar::Bool, 4) => BoolVec4,
                _ => return None,
            },
            Type::Matrix { cols, rows } => match (cols, rows) {
                (2, 2) => FloatMat2,
                (3, 3) => FloatMat3,
                (4, 4) => FloatMat4,
                (2, 3) => FloatMat2x3,
                (2, 4) => FloatMat2x4,
                (3, 2) => FloatMat3x2,
                (3, 4) => FloatMat3x4,
                (4, 2) => FloatMat4x2,
                (4, 3) => FloatMat4x3,
                _ => return None,
            },
            Type::Sampler(k) => match k {
                SamplerKind::S1D => Sampler1D,
                SamplerKind::S2D => Sampler2D,
                SamplerKind::S3D => Sampler3D,
                SamplerKind::Cube => SamplerCube,
                SamplerKind::S1DShadow => Sampler1DShadow,
                SamplerKind::S2DShadow => Sampler2DShadow,
                SamplerKind::S2DRect => Sampler2DRect,
                SamplerKind::S2DRectShadow => Sampler2DRectShadow,
            },
            _ => return None,
        })
    }
}

/// Dimensionality and shadow flag of a sampler kind.
pub fn sampler_dim(k: SamplerKind) -> (TexDim, bool) {
    match k {
        SamplerKind::S1D => (TexDim::D1, false),
        SamplerKind::S2D => (TexDim::D2, false),
        SamplerKind::S3D => (TexDim::D3, false),
        SamplerKind::Cube => (TexDim::Cube, false),
        SamplerKind::S1DShadow => (TexDim::D1, true),
        SamplerKind::S2DShadow => (TexDim::D2, true),
        SamplerKind::S2DRect => (TexDim::Rect, false),
        SamplerKind::S2DRectShadow => (TexDim::Rect, true),
    }
}

/// The GLSL spelling of a sampler kind.
pub fn sampler_name(k: SamplerKind) -> &'static str {
    match k {
        SamplerKind::S1D => "sampler1D",
        SamplerKind::S2D => "sampler2D",
        SamplerKind::S3D => "sampler3D",
        SamplerKind::Cube => "samplerCube",
        SamplerKind::S1DShadow => "sampler1DShadow",
        SamplerKind::S2DShadow => "sampler2DShadow",
        SamplerKind::S2DRect => "sampler2DRect",
        SamplerKind::S2DRectShadow => "sampler2DRectShadow",
    }
}

impl Types {
    /// The definition of struct `id`.
    pub fn get(&self, id: StructId) -> &StructDef {
        &self.structs[id.0 as usize]
    }

    /// Adds a struct definition.
    pub fn add(&mut self, def: StructDef) -> StructId {
        self.structs.push(def);
        StructId(self.structs.len() as u32 - 1)
    }

    /// Number of 32-bit slots of a value of type `ty`, or `None` if it has no storage
    /// (void, error, unsized arrays) or more than [`MAX_SLOTS`]. Samplers take one slot
    /// (their texture unit) in the uniform block only; they never live in variables.
    pub fn slots(&self, ty: &Type) -> Option<u32> {
        let n = match ty {
            Type::Error | Type::Void => return None,
            Type::Scalar(_) | Type::Sampler(_) => 1,
            Type::Vector(_, n) => *n as u32,
            Type::Matrix { cols, rows } => *cols as u32 * *rows as u32,
            Type::Struct(id) => {
                let mut total: u32 = 0;
                for f in &self.get(*id).fields {
                    total = total.checked_add(self.slots(&f.ty)?)?;
                }
                total
            }
            Type::Array(e, n) => self.slots(e)?.checked_mul((*n)?)?,
        };
        (n <= MAX_SLOTS).then_some(n)
    }

    /// Calls `f` with the scalar type of every slot of `ty`, in flat order. Types without
    /// storage produce nothing; a sampler produces an `Int` slot (its unit).
    pub fn for_each_leaf(&self, ty: &Type, f: &mut impl FnMut(ScalarType)) {
        match ty {
            Type::Error | Type::Void => {}
            Type::Sampler(_) => f(ScalarType::Int),
            Type::Scalar(s) => f(s.ir()),
            Type::Vector(s, n) => (0..*n).for_each(|_| f(s.ir())),
            Type::Matrix { cols, rows } => (0..cols * rows).for_each(|_| f(ScalarType::Float)),
            Type::Struct(id) => {
                for fl in &self.get(*id).fields {
                    self.for_each_leaf(&fl.ty, f);
                }
            }
            Type::Array(e, n) => {
                for _ in 0..n.unwrap_or(0) {
                    self.for_each_leaf(e, f);
                }
            }
        }
    }

    /// The scalar type of every slot of `ty`, in flat order.
    pub fn leaf_scalars(&self, ty: &Type) -> Vec<ScalarType> {
        let mut v = Vec::new();
        self.for_each_leaf(ty, &mut |s| v.push(s));
        v
    }

    /// Slot offset of member `field` inside struct `id`.
    pub fn field_offset(&self, id: StructId, field: usize) -> u32 {
        self.get(id).fields[..field]
            .iter()
            .map(|f| self.slots(&f.ty).unwrap_or(0))
            .sum()
    }

    /// A displayable GLSL spelling of `ty` (`vec3`, `mat2x3`, `S`, `float[4]`).
    pub fn name<'a>(&'a self, ty: &'a Type) -> TypeName<'a> {
        TypeName { types: self, ty }
    }

    /// The mangled form of `ty` used in function signatures (`vf3`, `mf34`, `Sname`,
    /// `[4]f1`), following the `f(vf3;i1;)` convention of `ir::Function::name`.
    pub fn mangle(&self, ty: &Type) -> String {
        let mut s = String::new();
        self.mangle_into(ty, &mut s);
        s
    }

    fn mangle_into(&self, ty: &Type, s: &mut String) {
        let sc = |c: &Scalar| match c {
            Scalar::Float => 'f',
            Scalar::Int => 'i',
            Scalar::Bool => 'b',
        };
        match ty {
            Type::Error => s.push('?'),
            Type::Void => s.push('v'),
            Type::Scalar(c) => {
                s.push(sc(c));
                s.push('1');
            }
            Type::Vector(c, n) => {
                s.push('v');
                s.push(sc(c));
                s.push_str(&n.to_string());
            }
            Type::Matrix { cols, rows } => s.push_str(&format!("mf{cols}{rows}")),
            Type::Sampler(k) => s.push_str(sampler_name(*k)),
            Type::Struct(id) => {
                s.push('S');
                s.push_str(&self.get(*id).name);
            }
            Type::Array(e, n) => {
                match n {
                    Some(n) => s.push_str(&format!("[{n}]")),
                    None => s.push_str("[]"),
                }
                self.mangle_into(e, s);
            }
        }
    }

    /// Whether `a` (a type of this table) and `b` (a type of `other`) are the same type for
    /// the linker: identical basic types, or structs with the same name and the same members
    /// (GLSL 1.20 section 4.2: a uniform struct shared by shaders must be declared the same).
    pub fn same_across(&self, a: &Type, other: &Types, b: &Type) -> bool {
        match (a, b) {
            (Type::Struct(x), Type::Struct(y)) => {
                let (dx, dy) = (self.get(*x), other.get(*y));
                // Anonymous structs match by members (piglit glsl-link-unnamed-types).
                dx.name == dy.name
                    && dx.fields.len() == dy.fields.len()
                    && dx
                        .fields
                        .iter()
                        .zip(&dy.fields)
                        .all(|(f, g)| f.name == g.name && self.same_across(&f.ty, other, &g.ty))
            }
            (Type::Array(x, n), Type::Array(y, m)) => n == m && self.same_across(x, other, y),
            _ => a == b,
        }
    }
}

/// [`Types::name`]'s display adapter.
pub struct TypeName<'a> {
    types: &'a Types,
    ty: &'a Type,
}

impl fmt::Display for TypeName<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let prefix = |s: &Scalar| match s {
            Scalar::Float => "",
            Scalar::Int => "i",
            Scalar::Bool => "b",
        };
        match self.ty {
            Type::Error => f.write_str("error"),
            Type::Void => f.write_str("void"),
            Type::Scalar(Scalar::Float) => f.write_str("float"),
            Type::Scalar(Scalar::Int) => f.write_str("int"),
            Type::Scalar(Scalar::Bool) => f.write_str("bool"),
            Type::Vector(s, n) => write!(f, "{}vec{}", prefix(s), n),
            Type::Matrix { cols, rows } if cols == rows => write!(f, "mat{cols}"),
            Type::Matrix { cols, rows } => write!(f, "mat{cols}x{rows}"),
            Type::Sampler(k) => f.write_str(sampler_name(*k)),
            Type::Struct(id) => match self.types.get(*id).name.as_str() {
                "" => f.write_str("(anonymous struct)"),
                n => f.write_str(n),
            },
            Type::Array(e, n) => {
                write!(f, "{}", self.types.name(e))?;
                match n {
                    Some(n) => write!(f, "[{n}]"),
                    None => f.write_str("[]"),
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn light_struct(t: &mut Types) -> StructId {
        t.add(StructDef {
            name: "L".into(),
            fields: vec![
                Field {
                    name: "pos".into(),
                    ty: Type::vec(3),
                },
                Field {
                    name: "m".into(),
                    ty: Type::mat(2, 3),
                },
                Field {
                    name: "on".into(),
                    ty: Type::BOOL,
                },
                Field {
                    name: "w".into(),
                    ty: Type::Array(Box::new(Type::INT), Some(2)),
                },
            ],
        })
    }

    #[test]
    fn layout_follows_the_spec_order() {
        let mut t = Types::default();
        let l = light_struct(&mut t);
        let arr = Type::Array(Box::new(Type::Struct(l)), Some(3));
        // 3 + 6 + 1 + 2 slots per element.
        assert_eq!(t.slots(&Type::Struct(l)), Some(12));
        assert_eq!(t.slots(&arr), Some(36));
        assert_eq!(t.field_offset(l, 2), 9);
        let leaves = t.leaf_scalars(&Type::Struct(l));
        use ScalarType::*;
        assert_eq!(
            leaves,
            vec![Float, Float, Float, Float, Float, Float, Float, Float, Float, Bool, Int, Int]
        );
    }

    #[test]
    fn huge_arrays_have_no_storage() {
        let t = Types::default();
        let big = Type::Array(Box::new(Type::mat(4, 4)), Some(1_000_000_000));
        assert_eq!(t.slots(&big), None);
        assert_eq!(t.slots(&Type::Array(Box::new(Type::FLOAT), None)), None);
    }

    #[test]
    fn names_and_mangling() {
        let mut t = Types::default();
        let l = light_struct(&mut t);
        assert_eq!(t.name(&Type::mat(2, 2)).to_string(), "mat2");
        assert_eq!(t.name(&Type::mat(2, 4)).to_string(), "mat2x4");
        assert_eq!(t.name(&Type::Vector(Scalar::Bool, 3)).to_string(), "bvec3");
        let a = Type::Array(Box::new(Type::Struct(l)), Some(2));
        assert_eq!(t.name(&a).to_string(), "L[2]");
        assert_eq!(t.mangle(&Type::vec(3)), "vf3");
        assert_eq!(t.mangle(&Type::INT), "i1");
        assert_eq!(t.mangle(&a), "[2]SL");
    }

    #[test]
    fn struct_identity_and_cross_shader_equality() {
        let mut a = Types::default();
        let mut b = Types::default();
        let la = light_struct(&mut a);
        let la2 = light_struct(&mut a);
        let lb = light_struct(&mut b);
        // Two definitions in one shader are two types...
        assert_ne!(Type::Struct(la), Type::Struct(la2));
        // ...but the linker matches identical declarations across shaders.
        assert!(a.same_across(&Type::Struct(la), &b, &Type::Struct(lb)));
        b.structs[0].fields[0].ty = Type::vec(4);
        assert!(!a.same_across(&Type::Struct(la), &b, &Type::Struct(lb)));
    }

    #[test]
    fn gl_types() {
        assert_eq!(Type::mat(3, 2).gl_type(), Some(GlType::FloatMat3x2));
        assert_eq!(
            Type::Vector(Scalar::Int, 4).gl_type(),
            Some(GlType::IntVec4)
        );
        assert_eq!(
            Type::Sampler(SamplerKind::S2DRectShadow).gl_type(),
            Some(GlType::Sampler2DRectShadow)
        );
        for (ty, n) in [(Type::mat(4, 3), 12), (Type::vec(2), 2), (Type::BOOL, 1)] {
            assert_eq!(ty.gl_type().map(|g| g.components()), Some(n));
        }
    }
}
