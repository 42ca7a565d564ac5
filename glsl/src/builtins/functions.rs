//! The built-in functions of GLSL 1.10 and 1.20 (chapter 8 of both specifications), written
//! once as data.
//!
//! Each [`PROTOS`] line is a signature in the specification's own notation
//! (`genType clamp(genType, float, float)`) plus the operation it performs and where it is
//! available. [`overloads`] expands the generic names into concrete overloads once:
//!
//! - `genType`: `float`, `vec2`, `vec3`, `vec4` (the same size everywhere in one signature);
//! - `vec`, `ivec`, `bvec`: the vectors of size 2..=4 (again one size per signature);
//! - `matCxR` / `matRxC`: the 1.20 matrices with C columns and R rows (and their transpose);
//!   `vecC` / `vecR`: vectors of those sizes. Overloads with a non-square matrix need 1.20.
//!
//! The 151 lines expand to 358 overloads of 99 functions. The semantics of every [`Func`]
//! live in `builtins::lower`, the only place that knows what a built-in computes.

use crate::ast::SamplerKind;
use crate::ir::Stage;
use crate::types::{Scalar, Type};
use std::collections::HashMap;
use std::sync::OnceLock;

/// How a texture lookup picks its level of detail.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum LodArg {
    /// No extra argument.
    Implicit,
    /// A trailing `bias` argument (fragment shaders only).
    Bias,
    /// A trailing `lod` argument (the `*Lod` functions, vertex shaders only in 1.10/1.20,
    /// and fragment shaders with `GL_ARB_shader_texture_lod`).
    Lod,
    /// Trailing `dPdx` and `dPdy` arguments (`GL_ARB_shader_texture_lod`'s `*GradARB`).
    Grad,
}

/// A texture lookup function: the sampler argument gives the dimensionality.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct TexFunc {
    /// The coordinate is divided by its last component first (`*Proj`).
    pub proj: bool,
    /// Extra LOD argument.
    pub lod: LodArg,
}

/// What a built-in function computes.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[allow(missing_docs)] // the variants are the GLSL function names
pub enum Func {
    Radians,
    Degrees,
    Sin,
    Cos,
    Tan,
    Asin,
    Acos,
    /// `atan(y_over_x)`.
    Atan,
    /// `atan(y, x)`.
    Atan2,
    Pow,
    Exp,
    Log,
    Exp2,
    Log2,
    Sqrt,
    InverseSqrt,
    Abs,
    Sign,
    Floor,
    Ceil,
    Fract,
    Mod,
    Min,
    Max,
    Clamp,
    Mix,
    Step,
    Smoothstep,
    Length,
    Distance,
    Dot,
    Cross,
    Normalize,
    Ftransform,
    Faceforward,
    Reflect,
    Refract,
    MatrixCompMult,
    OuterProduct,
    Transpose,
    LessThan,
    LessThanEqual,
    GreaterThan,
    GreaterThanEqual,
    Equal,
    NotEqual,
    Any,
    All,
    Not,
    Texture(TexFunc),
    DFdx,
    DFdy,
    Fwidth,
    /// `noise1`..`noise4`: the result size says which.
    Noise,
    /// `min3` (`GL_AMD_shader_trinary_minmax`).
    Min3,
    /// `max3` (`GL_AMD_shader_trinary_minmax`).
    Max3,
    /// `mid3` (`GL_AMD_shader_trinary_minmax`): the median.
    Mid3,
}

/// Where a built-in function exists.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Avail {
    /// Only in this stage.
    pub stage: Option<Stage>,
    /// First GLSL version (110 or 120).
    pub min_version: u32,
    /// The extension a shader must enable (`#extension NAME : enable`) to see it.
    pub extension: Option<&'static str>,
}

const ALL: Avail = Avail {
    stage: None,
    min_version: 110,
    extension: None,
};
const V120: Avail = Avail {
    stage: None,
    min_version: 120,
    extension: None,
};
const VS: Avail = Avail {
    stage: Some(Stage::Vertex),
    min_version: 110,
    extension: None,
};
const FS: Avail = Avail {
    stage: Some(Stage::Fragment),
    min_version: 110,
    extension: None,
};
const TEX_LOD: Avail = Avail {
    stage: None,
    min_version: 110,
    extension: Some("GL_ARB_shader_texture_lod"),
};
const FS_TEX_LOD: Avail = Avail {
    stage: Some(Stage::Fragment),
    min_version: 110,
    extension: Some("GL_ARB_shader_texture_lod"),
};
const TRINARY: Avail = Avail {
    stage: None,
    min_version: 110,
    extension: Some("GL_AMD_shader_trinary_minmax"),
};

/// One line of the table: a signature in the specification's notation, its operation and
/// its availability.
pub type Proto = (&'static str, Func, Avail);

const fn tex(proj: bool, lod: LodArg) -> Func {
    Func::Texture(TexFunc { proj, lod })
}
const T: Func = tex(false, LodArg::Implicit);
const TB: Func = tex(false, LodArg::Bias);
const TL: Func = tex(false, LodArg::Lod);
const TP: Func = tex(true, LodArg::Implicit);
const TPB: Func = tex(true, LodArg::Bias);
const TPL: Func = tex(true, LodArg::Lod);
const TG: Func = tex(false, LodArg::Grad);
const TPG: Func = tex(true, LodArg::Grad);

use Func::*;

/// Every built-in function of GLSL 1.10 and 1.20.
pub const PROTOS: &[Proto] = &[
    // 8.1 Angle and trigonometry functions.
    ("genType radians(genType)", Radians, ALL),
    ("genType degrees(genType)", Degrees, ALL),
    ("genType sin(genType)", Sin, ALL),
    ("genType cos(genType)", Cos, ALL),
    ("genType tan(genType)", Tan, ALL),
    ("genType asin(genType)", Asin, ALL),
    ("genType acos(genType)", Acos, ALL),
    ("genType atan(genType, genType)", Atan2, ALL),
    ("genType atan(genType)", Atan, ALL),
    // 8.2 Exponential functions.
    ("genType pow(genType, genType)", Pow, ALL),
    ("genType exp(genType)", Exp, ALL),
    ("genType log(genType)", Log, ALL),
    ("genType exp2(genType)", Exp2, ALL),
    ("genType log2(genType)", Log2, ALL),
    ("genType sqrt(genType)", Sqrt, ALL),
    ("genType inversesqrt(genType)", InverseSqrt, ALL),
    // 8.3 Common functions.
    ("genType abs(genType)", Abs, ALL),
    ("genType sign(genType)", Sign, ALL),
    ("genType floor(genType)", Floor, ALL),
    ("genType ceil(genType)", Ceil, ALL),
    ("genType fract(genType)", Fract, ALL),
    ("genType mod(genType, float)", Mod, ALL),
    ("genType mod(genType, genType)", Mod, ALL),
    ("genType min(genType, genType)", Min, ALL),
    ("genType min(genType, float)", Min, ALL),
    ("genType max(genType, genType)", Max, ALL),
    ("genType max(genType, float)", Max, ALL),
    ("genType clamp(genType, genType, genType)", Clamp, ALL),
    ("genType clamp(genType, float, float)", Clamp, ALL),
    ("genType mix(genType, genType, genType)", Mix, ALL),
    ("genType mix(genType, genType, float)", Mix, ALL),
    ("genType step(genType, genType)", Step, ALL),
    ("genType step(float, genType)", Step, ALL),
    (
        "genType smoothstep(genType, genType, genType)",
        Smoothstep,
        ALL,
    ),
    ("genType smoothstep(float, float, genType)", Smoothstep, ALL),
    // 8.4 Geometric functions.
    ("float length(genType)", Length, ALL),
    ("float distance(genType, genType)", Distance, ALL),
    ("float dot(genType, genType)", Dot, ALL),
    ("vec3 cross(vec3, vec3)", Cross, ALL),
    ("genType normalize(genType)", Normalize, ALL),
    ("vec4 ftransform()", Ftransform, VS),
    (
        "genType faceforward(genType, genType, genType)",
        Faceforward,
        ALL,
    ),
    ("genType reflect(genType, genType)", Reflect, ALL),
    ("genType refract(genType, genType, float)", Refract, ALL),
    // 8.5 Matrix functions.
    ("matCxR matrixCompMult(matCxR, matCxR)", MatrixCompMult, ALL),
    ("matCxR outerProduct(vecR, vecC)", OuterProduct, V120),
    ("matRxC transpose(matCxR)", Transpose, V120),
    // 8.6 Vector relational functions.
    ("bvec lessThan(vec, vec)", LessThan, ALL),
    ("bvec lessThan(ivec, ivec)", LessThan, ALL),
    ("bvec lessThanEqual(vec, vec)", LessThanEqual, ALL),
    ("bvec lessThanEqual(ivec, ivec)", LessThanEqual, ALL),
    ("bvec greaterThan(vec, vec)", GreaterThan, ALL),
    ("bvec greaterThan(ivec, ivec)", GreaterThan, ALL),
    ("bvec greaterThanEqual(vec, vec)", GreaterThanEqual, ALL),
    ("bvec greaterThanEqual(ivec, ivec)", GreaterThanEqual, ALL),
    ("bvec equal(vec, vec)", Equal, ALL),
    ("bvec equal(ivec, ivec)", Equal, ALL),
    ("bvec equal(bvec, bvec)", Equal, ALL),
    ("bvec notEqual(vec, vec)", NotEqual, ALL),
    ("bvec notEqual(ivec, ivec)", NotEqual, ALL),
    ("bvec notEqual(bvec, bvec)", NotEqual, ALL),
    ("bool any(bvec)", Any, ALL),
    ("bool all(bvec)", All, ALL),
    ("bvec not(bvec)", Not, ALL),
    // 8.7 Texture lookup functions. Bias forms exist only in fragment shaders and the Lod
    // forms only in vertex shaders (GLSL 1.10/1.20 section 8.7).
    ("vec4 texture1D(sampler1D, float)", T, ALL),
    ("vec4 texture1D(sampler1D, float, float)", TB, FS),
    ("vec4 texture1DProj(sampler1D, vec2)", TP, ALL),
    ("vec4 texture1DProj(sampler1D, vec2, float)", TPB, FS),
    ("vec4 texture1DProj(sampler1D, vec4)", TP, ALL),
    ("vec4 texture1DProj(sampler1D, vec4, float)", TPB, FS),
    ("vec4 texture1DLod(sampler1D, float, float)", TL, VS),
    ("vec4 texture1DProjLod(sampler1D, vec2, float)", TPL, VS),
    ("vec4 texture1DProjLod(sampler1D, vec4, float)", TPL, VS),
    ("vec4 texture2D(sampler2D, vec2)", T, ALL),
    ("vec4 texture2D(sampler2D, vec2, float)", TB, FS),
    ("vec4 texture2DProj(sampler2D, vec3)", TP, ALL),
    ("vec4 texture2DProj(sampler2D, vec3, float)", TPB, FS),
    ("vec4 texture2DProj(sampler2D, vec4)", TP, ALL),
    ("vec4 texture2DProj(sampler2D, vec4, float)", TPB, FS),
    ("vec4 texture2DLod(sampler2D, vec2, float)", TL, VS),
    ("vec4 texture2DProjLod(sampler2D, vec3, float)", TPL, VS),
    ("vec4 texture2DProjLod(sampler2D, vec4, float)", TPL, VS),
    ("vec4 texture3D(sampler3D, vec3)", T, ALL),
    ("vec4 texture3D(sampler3D, vec3, float)", TB, FS),
    ("vec4 texture3DProj(sampler3D, vec4)", TP, ALL),
    ("vec4 texture3DProj(sampler3D, vec4, float)", TPB, FS),
    ("vec4 texture3DLod(sampler3D, vec3, float)", TL, VS),
    ("vec4 texture3DProjLod(sampler3D, vec4, float)", TPL, VS),
    ("vec4 textureCube(samplerCube, vec3)", T, ALL),
    ("vec4 textureCube(samplerCube, vec3, float)", TB, FS),
    ("vec4 textureCubeLod(samplerCube, vec3, float)", TL, VS),
    ("vec4 shadow1D(sampler1DShadow, vec3)", T, ALL),
    ("vec4 shadow1D(sampler1DShadow, vec3, float)", TB, FS),
    ("vec4 shadow1DProj(sampler1DShadow, vec4)", TP, ALL),
    ("vec4 shadow1DProj(sampler1DShadow, vec4, float)", TPB, FS),
    ("vec4 shadow1DLod(sampler1DShadow, vec3, float)", TL, VS),
    (
        "vec4 shadow1DProjLod(sampler1DShadow, vec4, float)",
        TPL,
        VS,
    ),
    ("vec4 shadow2D(sampler2DShadow, vec3)", T, ALL),
    ("vec4 shadow2D(sampler2DShadow, vec3, float)", TB, FS),
    ("vec4 shadow2DProj(sampler2DShadow, vec4)", TP, ALL),
    ("vec4 shadow2DProj(sampler2DShadow, vec4, float)", TPB, FS),
    ("vec4 shadow2DLod(sampler2DShadow, vec3, float)", TL, VS),
    (
        "vec4 shadow2DProjLod(sampler2DShadow, vec4, float)",
        TPL,
        VS,
    ),
    // GL_ARB_texture_rectangle. Mesa enables it in every desktop GLSL shader without an
    // #extension directive, and so do we.
    ("vec4 texture2DRect(sampler2DRect, vec2)", T, ALL),
    ("vec4 texture2DRectProj(sampler2DRect, vec3)", TP, ALL),
    ("vec4 texture2DRectProj(sampler2DRect, vec4)", TP, ALL),
    ("vec4 shadow2DRect(sampler2DRectShadow, vec3)", T, ALL),
    ("vec4 shadow2DRectProj(sampler2DRectShadow, vec4)", TP, ALL),
    // GL_ARB_shader_texture_lod: the *Lod functions in fragment shaders too, and the
    // *GradARB functions (rectangle forms included) in both stages.
    ("vec4 texture1DLod(sampler1D, float, float)", TL, FS_TEX_LOD),
    (
        "vec4 texture1DProjLod(sampler1D, vec2, float)",
        TPL,
        FS_TEX_LOD,
    ),
    (
        "vec4 texture1DProjLod(sampler1D, vec4, float)",
        TPL,
        FS_TEX_LOD,
    ),
    ("vec4 texture2DLod(sampler2D, vec2, float)", TL, FS_TEX_LOD),
    (
        "vec4 texture2DProjLod(sampler2D, vec3, float)",
        TPL,
        FS_TEX_LOD,
    ),
    (
        "vec4 texture2DProjLod(sampler2D, vec4, float)",
        TPL,
        FS_TEX_LOD,
    ),
    ("vec4 texture3DLod(sampler3D, vec3, float)", TL, FS_TEX_LOD),
    (
        "vec4 texture3DProjLod(sampler3D, vec4, float)",
        TPL,
        FS_TEX_LOD,
    ),
    (
        "vec4 textureCubeLod(samplerCube, vec3, float)",
        TL,
        FS_TEX_LOD,
    ),
    (
        "vec4 shadow1DLod(sampler1DShadow, vec3, float)",
        TL,
        FS_TEX_LOD,
    ),
    (
        "vec4 shadow1DProjLod(sampler1DShadow, vec4, float)",
        TPL,
        FS_TEX_LOD,
    ),
    (
        "vec4 shadow2DLod(sampler2DShadow, vec3, float)",
        TL,
        FS_TEX_LOD,
    ),
    (
        "vec4 shadow2DProjLod(sampler2DShadow, vec4, float)",
        TPL,
        FS_TEX_LOD,
    ),
    (
        "vec4 texture1DGradARB(sampler1D, float, float, float)",
        TG,
        TEX_LOD,
    ),
    (
        "vec4 texture1DProjGradARB(sampler1D, vec2, float, float)",
        TPG,
        TEX_LOD,
    ),
    (
        "vec4 texture1DProjGradARB(sampler1D, vec4, float, float)",
        TPG,
        TEX_LOD,
    ),
    (
        "vec4 texture2DGradARB(sampler2D, vec2, vec2, vec2)",
        TG,
        TEX_LOD,
    ),
    (
        "vec4 texture2DProjGradARB(sampler2D, vec3, vec2, vec2)",
        TPG,
        TEX_LOD,
    ),
    (
        "vec4 texture2DProjGradARB(sampler2D, vec4, vec2, vec2)",
        TPG,
        TEX_LOD,
    ),
    (
        "vec4 texture3DGradARB(sampler3D, vec3, vec3, vec3)",
        TG,
        TEX_LOD,
    ),
    (
        "vec4 texture3DProjGradARB(sampler3D, vec4, vec3, vec3)",
        TPG,
        TEX_LOD,
    ),
    (
        "vec4 textureCubeGradARB(samplerCube, vec3, vec3, vec3)",
        TG,
        TEX_LOD,
    ),
    (
        "vec4 shadow1DGradARB(sampler1DShadow, vec3, float, float)",
        TG,
        TEX_LOD,
    ),
    (
        "vec4 shadow1DProjGradARB(sampler1DShadow, vec4, float, float)",
        TPG,
        TEX_LOD,
    ),
    (
        "vec4 shadow2DGradARB(sampler2DShadow, vec3, vec2, vec2)",
        TG,
        TEX_LOD,
    ),
    (
        "vec4 shadow2DProjGradARB(sampler2DShadow, vec4, vec2, vec2)",
        TPG,
        TEX_LOD,
    ),
    (
        "vec4 texture2DRectGradARB(sampler2DRect, vec2, vec2, vec2)",
        TG,
        TEX_LOD,
    ),
    (
        "vec4 texture2DRectProjGradARB(sampler2DRect, vec3, vec2, vec2)",
        TPG,
        TEX_LOD,
    ),
    (
        "vec4 texture2DRectProjGradARB(sampler2DRect, vec4, vec2, vec2)",
        TPG,
        TEX_LOD,
    ),
    (
        "vec4 shadow2DRectGradARB(sampler2DRectShadow, vec3, vec2, vec2)",
        TG,
        TEX_LOD,
    ),
    (
        "vec4 shadow2DRectProjGradARB(sampler2DRectShadow, vec4, vec2, vec2)",
        TPG,
        TEX_LOD,
    ),
    // 8.8 Fragment processing functions.
    ("genType dFdx(genType)", DFdx, FS),
    ("genType dFdy(genType)", DFdy, FS),
    ("genType fwidth(genType)", Fwidth, FS),
    // 8.9 Noise functions.
    ("float noise1(genType)", Noise, ALL),
    ("vec2 noise2(genType)", Noise, ALL),
    ("vec3 noise3(genType)", Noise, ALL),
    ("vec4 noise4(genType)", Noise, ALL),
    // GL_AMD_shader_trinary_minmax (its integer forms need GLSL 1.30).
    ("genType min3(genType, genType, genType)", Min3, TRINARY),
    ("genType max3(genType, genType, genType)", Max3, TRINARY),
    ("genType mid3(genType, genType, genType)", Mid3, TRINARY),
];

/// One concrete overload of a built-in function.
#[derive(Clone, Debug, PartialEq)]
pub struct Overload {
    /// Result type.
    pub ret: Type,
    /// Parameter types (all `in`).
    pub params: Vec<Type>,
    /// What it computes.
    pub func: Func,
    /// Where it exists (non-square matrices raise `min_version` to 120).
    pub avail: Avail,
}

impl Overload {
    /// Whether the overload exists in `stage` at `version` with these extensions enabled.
    pub fn available(&self, stage: Stage, version: u32, extensions: &[String]) -> bool {
        self.avail.stage.is_none_or(|s| s == stage)
            && version >= self.avail.min_version
            && self
                .avail
                .extension
                .is_none_or(|e| extensions.iter().any(|x| x == e))
    }
}

/// A type in a signature line, before expansion.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Pat {
    Concrete(Concrete),
    /// `genType`: float vector of size n in 1..=4.
    Gen,
    /// `vec`, `ivec`, `bvec`: vector of size n in 2..=4.
    Vec(Scalar),
    /// `vecC` / `vecR`.
    VecC,
    VecR,
    /// `matCxR` / `matRxC`.
    MatCR,
    MatRC,
}

#[derive(Clone, Copy, Debug, PartialEq)]
enum Concrete {
    Scalar(Scalar),
    Vector(Scalar, u8),
    Matrix(u8, u8),
    Sampler(SamplerKind),
}

impl Concrete {
    fn ty(self) -> Type {
        match self {
            Concrete::Scalar(s) => Type::Scalar(s),
            Concrete::Vector(s, n) => Type::Vector(s, n),
            Concrete::Matrix(c, r) => Type::mat(c, r),
            Concrete::Sampler(k) => Type::Sampler(k),
        }
    }
}

fn parse_type(word: &str) -> Option<Pat> {
    let scalar = |p: &str| match p {
        "" => Some(Scalar::Float),
        "i" => Some(Scalar::Int),
        "b" => Some(Scalar::Bool),
        _ => None,
    };
    Some(match word {
        "genType" => Pat::Gen,
        "vecC" => Pat::VecC,
        "vecR" => Pat::VecR,
        "matCxR" => Pat::MatCR,
        "matRxC" => Pat::MatRC,
        "float" => Pat::Concrete(Concrete::Scalar(Scalar::Float)),
        "int" => Pat::Concrete(Concrete::Scalar(Scalar::Int)),
        "bool" => Pat::Concrete(Concrete::Scalar(Scalar::Bool)),
        "sampler1D" => Pat::Concrete(Concrete::Sampler(SamplerKind::S1D)),
        "sampler2D" => Pat::Concrete(Concrete::Sampler(SamplerKind::S2D)),
        "sampler3D" => Pat::Concrete(Concrete::Sampler(SamplerKind::S3D)),
        "samplerCube" => Pat::Concrete(Concrete::Sampler(SamplerKind::Cube)),
        "sampler1DShadow" => Pat::Concrete(Concrete::Sampler(SamplerKind::S1DShadow)),
        "sampler2DShadow" => Pat::Concrete(Concrete::Sampler(SamplerKind::S2DShadow)),
        "sampler2DRect" => Pat::Concrete(Concrete::Sampler(SamplerKind::S2DRect)),
        "sampler2DRectShadow" => Pat::Concrete(Concrete::Sampler(SamplerKind::S2DRectShadow)),
        _ => {
            if let Some(n) = word.strip_prefix("mat") {
                let n: u8 = n.parse().ok().filter(|n| (2..=4).contains(n))?;
                Pat::Concrete(Concrete::Matrix(n, n))
            } else {
                let at = word.find("vec")?;
                let s = scalar(&word[..at])?;
                let rest = &word[at + 3..];
                if rest.is_empty() {
                    Pat::Vec(s)
                } else {
                    let n: u8 = rest.parse().ok().filter(|n| (2..=4).contains(n))?;
                    Pat::Concrete(Concrete::Vector(s, n))
                }
            }
        }
    })
}

/// A parsed signature line: result, name, parameters.
struct Sig {
    ret: Pat,
    name: &'static str,
    params: Vec<Pat>,
}

fn parse_sig(line: &'static str) -> Option<Sig> {
    let (head, rest) = line.split_once('(')?;
    let (ret, name) = head.trim().split_once(' ')?;
    let params = rest.strip_suffix(')')?.trim();
    let params = if params.is_empty() {
        Vec::new()
    } else {
        params
            .split(',')
            .map(|p| parse_type(p.trim()))
            .collect::<Option<Vec<_>>>()?
    };
    Some(Sig {
        ret: parse_type(ret)?,
        name: name.trim(),
        params,
    })
}

fn instantiate(p: Pat, n: u8, c: u8, r: u8) -> Type {
    match p {
        Pat::Concrete(k) => k.ty(),
        Pat::Gen => Type::vec(n),
        Pat::Vec(s) => Type::Vector(s, n),
        Pat::VecC => Type::vec(c),
        Pat::VecR => Type::vec(r),
        Pat::MatCR => Type::mat(c, r),
        Pat::MatRC => Type::mat(r, c),
    }
}

/// Expands one signature line into its concrete overloads.
fn expand(sig: &Sig, func: Func, avail: Avail, out: &mut Vec<Overload>) {
    let pats = || std::iter::once(sig.ret).chain(sig.params.iter().copied());
    let sizes: &[u8] = if pats().any(|p| p == Pat::Gen) {
        &[1, 2, 3, 4]
    } else if pats().any(|p| matches!(p, Pat::Vec(_))) {
        &[2, 3, 4]
    } else {
        &[1]
    };
    let matrix = pats().any(|p| matches!(p, Pat::VecC | Pat::VecR | Pat::MatCR | Pat::MatRC));
    let dims: &[u8] = if matrix { &[2, 3, 4] } else { &[2] };
    for &n in sizes {
        for &c in dims {
            for &r in dims {
                if !matrix && r != c {
                    continue;
                }
                let params: Vec<Type> = sig
                    .params
                    .iter()
                    .map(|&p| instantiate(p, n, c, r))
                    .collect();
                let ret = instantiate(sig.ret, n, c, r);
                let mut avail = avail;
                if c != r && matrix {
                    // Non-square matrices are GLSL 1.20 types.
                    avail.min_version = avail.min_version.max(120);
                }
                // `mod(genType, float)` with genType = float repeats `mod(float, float)`.
                if !out.iter().any(|o| o.params == params && o.avail == avail) {
                    out.push(Overload {
                        ret,
                        params,
                        func,
                        avail,
                    });
                }
            }
        }
    }
}

/// All overloads of every built-in function, by name (built on first use).
pub fn overloads() -> &'static HashMap<&'static str, Vec<Overload>> {
    static TABLE: OnceLock<HashMap<&'static str, Vec<Overload>>> = OnceLock::new();
    TABLE.get_or_init(|| {
        let mut map: HashMap<&'static str, Vec<Overload>> = HashMap::new();
        for &(line, func, avail) in PROTOS {
            // A malformed line is a bug in the table, caught by the unit test below; skipping
            // it keeps the front-end panic-free.
            let Some(sig) = parse_sig(line) else { continue };
            expand(&sig, func, avail, map.entry(sig.name).or_default());
        }
        map
    })
}

/// The overloads of built-in `name` available in `stage` at `version` without extensions.
pub fn lookup(name: &str, stage: Stage, version: u32) -> Vec<&'static Overload> {
    lookup_with(name, stage, version, &[])
}

/// [`lookup`] in a shader that enabled `extensions`.
pub fn lookup_with(
    name: &str,
    stage: Stage,
    version: u32,
    extensions: &[String],
) -> Vec<&'static Overload> {
    overloads()
        .get(name)
        .map(|v| {
            v.iter()
                .filter(|o| o.available(stage, version, extensions))
                .collect()
        })
        .unwrap_or_default()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_line_parses() {
        for (line, ..) in PROTOS {
            assert!(parse_sig(line).is_some(), "{line}");
        }
    }

    fn count(name: &str, stage: Stage, version: u32) -> usize {
        lookup(name, stage, version).len()
    }

    #[test]
    fn expansion_matches_the_specification() {
        use Stage::*;
        // genType x 4 sizes.
        assert_eq!(count("sin", Vertex, 110), 4);
        // mod(genType, float) and mod(genType, genType) share mod(float, float).
        assert_eq!(count("mod", Fragment, 110), 7);
        assert_eq!(count("clamp", Fragment, 110), 7);
        assert_eq!(count("step", Fragment, 110), 7);
        // lessThan: vec and ivec, sizes 2..4; equal adds bvec.
        assert_eq!(count("lessThan", Vertex, 110), 6);
        assert_eq!(count("equal", Vertex, 110), 9);
        // matrixCompMult: 3 square matrices in 1.10, all 9 shapes in 1.20.
        assert_eq!(count("matrixCompMult", Vertex, 110), 3);
        assert_eq!(count("matrixCompMult", Vertex, 120), 9);
        assert_eq!(count("transpose", Vertex, 110), 0);
        // Extension functions exist only where the shader enables their extension.
        assert_eq!(count("mid3", Fragment, 110), 0);
        let on = ["GL_AMD_shader_trinary_minmax".to_string()];
        assert_eq!(lookup_with("mid3", Fragment, 110, &on).len(), 4);
        assert_eq!(lookup_with("min3", Vertex, 120, &on).len(), 4);
        assert_eq!(count("outerProduct", Vertex, 120), 9);
        // Stage restrictions.
        assert_eq!(count("ftransform", Fragment, 110), 0);
        assert_eq!(count("dFdx", Vertex, 120), 0);
        assert_eq!(count("texture2DLod", Fragment, 110), 0);
        assert_eq!(count("texture2D", Vertex, 110), 1);
        assert_eq!(count("texture2D", Fragment, 110), 2);
        assert_eq!(count("texture2DProj", Fragment, 110), 4);
    }

    #[test]
    fn shapes_of_matrix_functions() {
        let t = lookup("transpose", Stage::Vertex, 120);
        let o = t
            .iter()
            .find(|o| o.params[0] == Type::mat(2, 4))
            .expect("transpose(mat2x4)");
        assert_eq!(o.ret, Type::mat(4, 2));
        // outerProduct(c, r): c is a column (R rows), r a row (C columns).
        let t = lookup("outerProduct", Stage::Vertex, 120);
        let o = t
            .iter()
            .find(|o| o.params == [Type::vec(3), Type::vec(2)])
            .expect("op");
        assert_eq!(o.ret, Type::mat(2, 3));
    }
}
