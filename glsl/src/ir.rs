//! The typed IR: what the front-end produces, the passes transform, the interpreter runs and
//! the JIT compiles. Its semantics are written down in `docs/ir.md`; this module is the
//! authoritative data definition and must stay in step with that document.
//!
//! In one paragraph: the IR is **scalar** (every GLSL vector, matrix, struct and array has been
//! split into 32-bit scalars), **structured** (`If`, `Loop`, `Break`, `Continue`, `Return`,
//! `Discard`; no gotos), and mixes **SSA values** (instructions in a per-function arena, each
//! defined once by a [`Stmt::Inst`] and visible in the rest of its block and in the blocks nested
//! inside it) with **variables** (mutable scalar slots, possibly dynamically indexed, used for
//! anything that flows across control flow). A value never changes after it is defined; an
//! instruction has no side effect; all side effects are statements.

use std::fmt;

pub use crate::arena::{Arena, Handle};

/// A 32-bit scalar type. Every IR value has one of these, except a texture lookup, which
/// produces a [`Type::Vec4`] that is only ever read through [`Op::Extract`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum ScalarType {
    /// IEEE binary32.
    Float,
    /// Two's-complement 32-bit; overflow wraps.
    Int,
    /// `true`/`false`; its bit pattern is the JIT's business (masks of all ones).
    Bool,
}

/// The type of an IR value.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Type {
    /// One scalar.
    Scalar(ScalarType),
    /// The four float components of a texture lookup; read with [`Op::Extract`].
    Vec4,
}

impl Type {
    /// Float scalar.
    pub const F: Type = Type::Scalar(ScalarType::Float);
    /// Int scalar.
    pub const I: Type = Type::Scalar(ScalarType::Int);
    /// Bool scalar.
    pub const B: Type = Type::Scalar(ScalarType::Bool);

    /// The scalar type, if this is a scalar.
    pub fn scalar(self) -> Option<ScalarType> {
        match self {
            Type::Scalar(s) => Some(s),
            Type::Vec4 => None,
        }
    }
}

/// Index of an instruction (and of the value it defines) in [`Function::insts`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct ValueId(pub u32);

/// Index of a function in [`Module::functions`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct FuncId(pub u32);

/// Index of a global variable in [`Module::globals`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct GlobalId(pub u32);

/// Index of a local variable in [`Function::locals`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct LocalId(pub u32);

// The ids are plain `u32` newtypes (the text form and the tests spell them `v3`, `ValueId(3)`);
// this is their one conversion to and from arena positions.
macro_rules! u32_handles {
    ($($id:ident),*) => {$(
        impl Handle for $id {
            fn from_index(index: usize) -> Self {
                $id(index as u32)
            }
            fn index(self) -> usize {
                self.0 as usize
            }
        }
    )*};
}

u32_handles!(ValueId, FuncId, GlobalId, LocalId);

/// A variable: either one of the module's globals (shared by all functions of one invocation:
/// GLSL globals and the stage outputs) or a local of the function that mentions it.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum VarRef {
    /// One of [`Module::globals`].
    Global(GlobalId),
    /// One of [`Function::locals`].
    Local(LocalId),
}

/// A variable declaration: `len` 32-bit slots. Aggregates are flattened in GLSL order
/// (array elements, then struct members in declaration order, matrices column-major).
/// Slots are untyped; every load and store names its scalar type.
#[derive(Clone, Debug, PartialEq)]
pub struct VarDecl {
    /// Source-level name with the path inside the aggregate root, for dumps and diagnostics.
    pub name: String,
    /// Number of 32-bit slots.
    pub len: u32,
    /// What the variable is for.
    pub kind: VarKind,
}

/// The role of a variable.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum VarKind {
    /// Ordinary storage, zero-initialised at the start of the invocation (globals) or of the
    /// function (locals). GLSL leaves uninitialised values undefined; zero is our choice.
    Plain,
    /// A stage output: slot `i` of this variable is written to output slot `base + i` when
    /// the invocation ends. Its value can be read back like any variable.
    Output {
        /// First flat output slot (see [`Module::outputs`]).
        base: u32,
    },
}

/// How a variable or uniform is indexed.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Index {
    /// A constant flat slot.
    Const(u32),
    /// Flat slot `offset + clamp(index, 0, count - 1) * stride`. The clamp is the IR's
    /// robust-access rule: an out-of-range index never touches other storage.
    Dynamic {
        /// An `Int` value.
        index: ValueId,
        /// Number of elements the index selects among.
        count: u32,
        /// Slots per element.
        stride: u32,
        /// Slot of the selected component inside element 0.
        offset: u32,
    },
}

impl Index {
    /// The dynamic index value, if any.
    pub fn value(&self) -> Option<ValueId> {
        match self {
            Index::Const(_) => None,
            Index::Dynamic { index, .. } => Some(*index),
        }
    }

    /// The one slot this index can address, if there is only one: a constant, or a dynamic
    /// index among one element (whatever its value, the clamp selects element 0). The IR keeps
    /// the latter dynamic so that its index value, often a uniform, stays used; code
    /// generators read it as the constant.
    pub fn single_slot(&self) -> Option<u32> {
        match *self {
            Index::Const(k) => Some(k),
            Index::Dynamic {
                count: 1, offset, ..
            } => Some(offset),
            Index::Dynamic { .. } => None,
        }
    }
}

/// Unary operators.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum UnOp {
    /// Float negation.
    FNeg,
    /// Int negation (wrapping).
    INeg,
    /// Bool not.
    Not,
    /// |x|.
    FAbs,
    /// |x| for ints (wrapping at INT_MIN).
    IAbs,
    /// -1, 0 or 1 (float).
    FSign,
    /// -1, 0 or 1 (int).
    ISign,
    /// Round towards -inf.
    Floor,
    /// Round towards +inf.
    Ceil,
    /// Round towards zero.
    Trunc,
    /// x - floor(x).
    Fract,
    /// Square root; NaN for x < 0.
    Sqrt,
    /// 1/sqrt(x); +inf at 0.
    InverseSqrt,
    /// e^x.
    Exp,
    /// ln x.
    Log,
    /// 2^x.
    Exp2,
    /// log2 x.
    Log2,
    /// Sine (radians).
    Sin,
    /// Cosine.
    Cos,
    /// Tangent.
    Tan,
    /// Arc sine, result in [-pi/2, pi/2].
    Asin,
    /// Arc cosine, result in [0, pi].
    Acos,
    /// Arc tangent of one argument, result in [-pi/2, pi/2].
    Atan,
    /// Derivative along window x within the 2x2 quad (fragment stage only; 0 elsewhere).
    DFdx,
    /// Derivative along window y within the 2x2 quad.
    DFdy,
    /// Int to float (round to nearest).
    IToF,
    /// Float to int, truncating; NaN and out-of-range results are unspecified (not UB).
    FToI,
    /// false/true to 0.0/1.0.
    BToF,
    /// false/true to 0/1.
    BToI,
    /// x != 0.0.
    FToB,
    /// x != 0.
    IToB,
}

/// Binary operators. Comparisons produce `Bool`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum BinOp {
    /// Float +.
    FAdd,
    /// Float -.
    FSub,
    /// Float *.
    FMul,
    /// Float /.
    FDiv,
    /// GLSL `mod`: x - y * floor(x / y).
    FMod,
    /// Smaller of two floats (GLSL leaves NaN behaviour open).
    FMin,
    /// Larger of two floats.
    FMax,
    /// x^y; GLSL leaves x < 0 and x = 0, y <= 0 undefined.
    Pow,
    /// atan(y, x) with the quadrant from the signs; arguments are (y, x).
    Atan2,
    /// Int + (wrapping).
    IAdd,
    /// Int - (wrapping).
    ISub,
    /// Int * (wrapping).
    IMul,
    /// Int / truncating; division by zero yields an unspecified value, never a trap.
    IDiv,
    /// Int remainder with the sign of the dividend; by zero unspecified, never a trap.
    IRem,
    /// Smaller int.
    IMin,
    /// Larger int.
    IMax,
    /// Float ==.
    FEq,
    /// Float !=.
    FNe,
    /// Float <.
    FLt,
    /// Float <=.
    FLe,
    /// Float >.
    FGt,
    /// Float >=.
    FGe,
    /// Int ==.
    IEq,
    /// Int !=.
    INe,
    /// Int <.
    ILt,
    /// Int <=.
    ILe,
    /// Int >.
    IGt,
    /// Int >=.
    IGe,
    /// Bool ==.
    BEq,
    /// Bool !=, also `^^`.
    BNe,
    /// Bool and (both operands already evaluated: the front-end turns `&&` with side
    /// effects on the right into an `If`).
    And,
    /// Bool or.
    Or,
}

/// Texture dimensionality of a sampler.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum TexDim {
    /// `sampler1D`, `sampler1DShadow`: coordinate s.
    D1,
    /// `sampler2D`, `sampler2DShadow`: s, t.
    D2,
    /// `sampler3D`: s, t, r.
    D3,
    /// `samplerCube`: a direction s, t, r.
    Cube,
    /// `sampler2DRect`, `sampler2DRectShadow`: unnormalised s, t.
    Rect,
}

impl TexDim {
    /// Number of coordinates the lookup takes, not counting a shadow reference.
    pub fn coords(self) -> usize {
        match self {
            TexDim::D1 => 1,
            TexDim::D2 | TexDim::Rect => 2,
            TexDim::D3 | TexDim::Cube => 3,
        }
    }
}

/// How a texture lookup chooses its level of detail.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum TexLod {
    /// From the coordinate derivatives of the quad (fragment stage); level 0 in the vertex stage.
    Implicit,
    /// Implicit plus a bias value (fragment stage only).
    Bias(ValueId),
    /// An explicit level (the `*Lod` functions, vertex stage).
    Explicit(ValueId),
    /// Explicit derivatives of the coordinates (`GL_ARB_shader_texture_lod`'s `*GradARB`
    /// functions), d/dx then d/dy: the first `dim.coords()` of each are the operands (the rest
    /// repeat the first and are not operands).
    Grad([ValueId; 3], [ValueId; 3]),
}

impl TexLod {
    /// The operands of this LOD selection for a lookup of `dim`, in order.
    pub fn operands(&self, dim: TexDim) -> impl Iterator<Item = ValueId> + '_ {
        let n = dim.coords();
        let (one, grads): (Option<ValueId>, &[ValueId]) = match self {
            TexLod::Implicit => (None, &[]),
            TexLod::Bias(v) | TexLod::Explicit(v) => (Some(*v), &[]),
            TexLod::Grad(x, _) => (None, &x[..n]),
        };
        let dy: &[ValueId] = match self {
            TexLod::Grad(_, y) => &y[..n],
            _ => &[],
        };
        one.into_iter()
            .chain(grads.iter().copied())
            .chain(dy.iter().copied())
    }
}

/// A texture lookup. Projective forms are lowered by the front-end into a division before the
/// lookup, so none exists here.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub struct Texture {
    /// Index into [`Module::samplers`].
    pub sampler: u32,
    /// Dimensionality (must equal the sampler's).
    pub dim: TexDim,
    /// Coordinates, `dim.coords()` floats.
    pub coords: Vec<ValueId>,
    /// Depth-comparison reference for shadow samplers (the `r` or `p` component).
    pub shadow_ref: Option<ValueId>,
    /// Level-of-detail selection.
    pub lod: TexLod,
}

/// Where a fragment-stage intrinsic input comes from.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum FragInput {
    /// `gl_FragCoord.{x,y,z,w}`: window x and y at the pixel centre, window depth, 1/w_clip.
    FragCoord(u8),
    /// `gl_FrontFacing`.
    FrontFacing,
    /// `gl_PointCoord.{s,t}` (point sprites; 0 otherwise).
    PointCoord(u8),
}

/// An instruction. It defines exactly one value of [`Inst::ty`]. Operands are values defined
/// earlier in the same block or in an enclosing block of the same function.
#[derive(Clone, Debug, PartialEq)]
pub enum Op {
    /// A float constant.
    ConstF(f32),
    /// An int constant.
    ConstI(i32),
    /// A bool constant.
    ConstB(bool),
    /// Parameter `i` of the enclosing function.
    Param(u32),
    /// Flat input slot `i` of the stage: a vertex attribute component (vertex stage) or an
    /// interpolated varying component (fragment stage); see [`Module::inputs`].
    Input(u32),
    /// A fragment-stage intrinsic input.
    FragInput(FragInput),
    /// A uniform scalar: `Index` addresses the slots of uniform entry `entry`
    /// (see [`Module::uniforms`]).
    Uniform {
        /// Index into [`Module::uniforms`].
        entry: u32,
        /// The slot inside the entry.
        index: Index,
    },
    /// Read a variable slot.
    Load {
        /// The variable.
        var: VarRef,
        /// The slot.
        index: Index,
    },
    /// A unary operation.
    Unary(UnOp, ValueId),
    /// A binary operation.
    Binary(BinOp, ValueId, ValueId),
    /// `cond ? a : b` with both sides already evaluated (no side effects possible).
    Select(ValueId, ValueId, ValueId),
    /// `a * b + c`, fused or not as the precision tier allows.
    Fma(ValueId, ValueId, ValueId),
    /// A texture lookup producing [`Type::Vec4`].
    Texture(Box<Texture>),
    /// Component `i` (0..4) of a `Vec4` value.
    Extract(ValueId, u8),
    /// Component `comp` of `noiseN(args)` where N = `args.len()` (1..=4); result in [-1, 1].
    Noise {
        /// Output component (0..4).
        comp: u8,
        /// The float arguments.
        args: Vec<ValueId>,
    },
}

impl Op {
    /// Calls `f` on every value operand of the instruction, dynamic indices included, in
    /// the order the text form writes them. The one list of where an `Op` keeps its operands:
    /// the passes, the analyses and the JIT all walk operands through it (or through
    /// [`Op::for_each_operand_mut`]), so a new variant is added in one place.
    pub fn for_each_operand(&self, mut f: impl FnMut(ValueId)) {
        match self {
            Op::ConstF(_)
            | Op::ConstI(_)
            | Op::ConstB(_)
            | Op::Param(_)
            | Op::Input(_)
            | Op::FragInput(_) => {}
            Op::Uniform { index, .. } | Op::Load { index, .. } => {
                if let Some(v) = index.value() {
                    f(v)
                }
            }
            Op::Unary(_, a) | Op::Extract(a, _) => f(*a),
            Op::Binary(_, a, b) => {
                f(*a);
                f(*b)
            }
            Op::Select(a, b, c) | Op::Fma(a, b, c) => {
                f(*a);
                f(*b);
                f(*c)
            }
            Op::Texture(t) => {
                t.coords.iter().for_each(|v| f(*v));
                if let Some(r) = t.shadow_ref {
                    f(r)
                }
                t.lod.operands(t.dim).for_each(&mut f);
            }
            Op::Noise { args, .. } => args.iter().for_each(|v| f(*v)),
        }
    }

    /// [`Op::for_each_operand`] with the operands handed out for rewriting, in the same order.
    pub fn for_each_operand_mut(&mut self, mut f: impl FnMut(&mut ValueId)) {
        match self {
            Op::ConstF(_)
            | Op::ConstI(_)
            | Op::ConstB(_)
            | Op::Param(_)
            | Op::Input(_)
            | Op::FragInput(_) => {}
            Op::Uniform { index, .. } | Op::Load { index, .. } => {
                if let Index::Dynamic { index, .. } = index {
                    f(index)
                }
            }
            Op::Unary(_, a) | Op::Extract(a, _) => f(a),
            Op::Binary(_, a, b) => {
                f(a);
                f(b)
            }
            Op::Select(a, b, c) | Op::Fma(a, b, c) => {
                f(a);
                f(b);
                f(c)
            }
            Op::Texture(t) => {
                t.coords.iter_mut().for_each(&mut f);
                if let Some(r) = &mut t.shadow_ref {
                    f(r)
                }
                let n = t.dim.coords();
                match &mut t.lod {
                    TexLod::Implicit => {}
                    TexLod::Bias(v) | TexLod::Explicit(v) => f(v),
                    TexLod::Grad(x, y) => {
                        x[..n].iter_mut().for_each(&mut f);
                        y[..n].iter_mut().for_each(&mut f);
                        // The padding follows the first derivative it repeats.
                        let (x0, y0) = (x[0], y[0]);
                        x[n..].fill(x0);
                        y[n..].fill(y0);
                    }
                }
            }
            Op::Noise { args, .. } => args.iter_mut().for_each(f),
        }
    }
}

/// An instruction with its result type.
#[derive(Clone, Debug, PartialEq)]
pub struct Inst {
    /// The operation.
    pub op: Op,
    /// The type of the defined value.
    pub ty: Type,
}

/// A statement. Blocks are sequences of statements, executed in order.
#[derive(Clone, Debug, PartialEq)]
pub enum Stmt {
    /// Define the value of instruction `ValueId` here.
    Inst(ValueId),
    /// Write `value` to a variable slot.
    Store {
        /// The variable.
        var: VarRef,
        /// The slot.
        index: Index,
        /// The value (its scalar type is the slot's type from now on).
        value: ValueId,
    },
    /// Two-way branch on a `Bool` value.
    If {
        /// The condition.
        cond: ValueId,
        /// Runs where `cond` is true.
        then_: Block,
        /// Runs where `cond` is false.
        else_: Block,
    },
    /// A loop: `body`, then `continuing`, repeated until a `Break` (or `Return`/`Discard`).
    /// `Continue` in `body` jumps to `continuing`. `continuing` may not contain `Break`,
    /// `Continue` or `Return`. Every iteration counts against the loop budget.
    Loop {
        /// The loop body.
        body: Block,
        /// The part that runs after the body and after each `Continue` (a `for` step).
        continuing: Block,
    },
    /// Leave the innermost loop.
    Break,
    /// Go to the `continuing` block of the innermost loop.
    Continue,
    /// Leave the function. Out values are in the function's `outs` variables.
    Return,
    /// Kill the invocation (fragment stage only): no output, and it takes no further part
    /// except as a helper lane for derivatives.
    Discard,
    /// Call a function that was not inlined. Its `outs` are stored into `outs` here, in order.
    Call {
        /// The callee.
        func: FuncId,
        /// One value per callee parameter.
        args: Vec<ValueId>,
        /// One `(variable, slot)` per callee out slot.
        outs: Vec<(VarRef, u32)>,
    },
}

impl Stmt {
    /// Calls `f` on every value the statement itself reads: a store's dynamic index and value,
    /// a branch condition, call arguments. Not the value a `Stmt::Inst` places (its operands
    /// are the instruction's, see [`Op::for_each_operand`]) and nothing in nested blocks.
    pub fn for_each_operand(&self, mut f: impl FnMut(ValueId)) {
        match self {
            Stmt::Store { index, value, .. } => {
                if let Some(v) = index.value() {
                    f(v)
                }
                f(*value)
            }
            Stmt::If { cond, .. } => f(*cond),
            Stmt::Call { args, .. } => args.iter().for_each(|v| f(*v)),
            Stmt::Inst(_)
            | Stmt::Loop { .. }
            | Stmt::Break
            | Stmt::Continue
            | Stmt::Return
            | Stmt::Discard => {}
        }
    }

    /// [`Stmt::for_each_operand`] with the operands handed out for rewriting, in the same
    /// order.
    pub fn for_each_operand_mut(&mut self, mut f: impl FnMut(&mut ValueId)) {
        match self {
            Stmt::Store { index, value, .. } => {
                if let Index::Dynamic { index, .. } = index {
                    f(index)
                }
                f(value)
            }
            Stmt::If { cond, .. } => f(cond),
            Stmt::Call { args, .. } => args.iter_mut().for_each(f),
            Stmt::Inst(_)
            | Stmt::Loop { .. }
            | Stmt::Break
            | Stmt::Continue
            | Stmt::Return
            | Stmt::Discard => {}
        }
    }
}

/// A sequence of statements.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Block(pub Vec<Stmt>);

/// A function. `main` has no parameters and no outs.
#[derive(Clone, Debug, PartialEq)]
pub struct Function {
    /// The GLSL name with its mangled signature (`f(vf3;i1;)`), for dumps.
    pub name: String,
    /// Scalar parameter types, read with [`Op::Param`]; aggregates are flattened.
    pub params: Vec<ScalarType>,
    /// Out slots (the return value first, then `out`/`inout` parameters, flattened), as
    /// `(local variable, slot, type)`: their values at `Return` are the function's results.
    pub outs: Vec<(LocalId, u32, ScalarType)>,
    /// Local variables.
    pub locals: Arena<LocalId, VarDecl>,
    /// The instruction arena; [`ValueId`] indexes it.
    pub insts: Arena<ValueId, Inst>,
    /// The body.
    pub body: Block,
}

impl Function {
    /// The instruction defining `v`.
    pub fn inst(&self, v: ValueId) -> &Inst {
        &self.insts[v]
    }
}

/// The pipeline stage of a module.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Stage {
    /// Vertex shader.
    Vertex,
    /// Fragment shader.
    Fragment,
}

impl fmt::Display for Stage {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Stage::Vertex => "vertex",
            Stage::Fragment => "fragment",
        })
    }
}

/// One entry of the program's uniform block: a user uniform leaf (a scalar, vector or matrix,
/// or an array of them, with struct members split into their own entries) or one field of
/// the GL state. The entry's slots are consecutive 32-bit words of the block, starting at a
/// 16-byte-aligned offset that the linker assigns.
#[derive(Clone, Debug, PartialEq)]
pub struct UniformEntry {
    /// GL name of the leaf with `[]` for an array dimension: `t[]`, `s.f`, `lights[].pos`,
    /// `gl_LightSource[0].diffuse`.
    pub name: String,
    /// Who provides the value.
    pub source: UniformSource,
    /// Scalar type of every slot.
    pub ty: ScalarType,
    /// Slots per element (16 for a `mat4`, 3 for a `vec3`; matrices column-major).
    pub components: u32,
    /// Number of array elements (1 if not an array).
    pub array_len: u32,
    /// Offset of slot 0 in the block, in 32-bit words; a multiple of 4. Assigned by the linker.
    pub offset: u32,
}

/// Who writes a uniform entry.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub enum UniformSource {
    /// The application, through `glUniform*` (samplers too: the slot holds the texture unit).
    User,
    /// The engine, from GL state; the value names which field (see `builtins::state`).
    State(crate::uniform_state::StateField),
}

/// A flat input slot of a stage.
#[derive(Clone, Debug, PartialEq)]
pub struct InputSlot {
    /// Attribute or varying name and component: `gl_Vertex.x`, `height`, `v[1].z`.
    pub name: String,
    /// Scalar type (attributes may be int in the IR only after conversion; always Float here).
    pub ty: ScalarType,
}

/// A flat output slot of a stage.
#[derive(Clone, Debug, PartialEq)]
pub struct OutputSlot {
    /// Output name and component: `gl_Position.w`, `gl_TexCoord[0].s`, `gl_FragData[1].a`.
    pub name: String,
    /// Scalar type of the slot.
    pub ty: ScalarType,
}

/// A sampler the module uses.
#[derive(Clone, Debug, PartialEq)]
pub struct SamplerSlot {
    /// GL name of the sampler uniform (`tex`, `texs[1]`).
    pub name: String,
    /// The uniform entry holding its texture unit.
    pub unit_entry: u32,
    /// The element of that entry (for sampler arrays).
    pub element: u32,
    /// Dimensionality.
    pub dim: TexDim,
    /// Depth-comparison sampler.
    pub shadow: bool,
}

/// One stage of a linked program (or one compiled shader before linking).
#[derive(Clone, Debug, PartialEq)]
pub struct Module {
    /// The stage.
    pub stage: Stage,
    /// All functions; `entry` is `main`.
    pub functions: Arena<FuncId, Function>,
    /// The entry point.
    pub entry: FuncId,
    /// Global variables (GLSL globals and outputs).
    pub globals: Arena<GlobalId, VarDecl>,
    /// Flat input slots, referenced by [`Op::Input`].
    pub inputs: Vec<InputSlot>,
    /// Flat output slots, written by [`VarKind::Output`] variables.
    pub outputs: Vec<OutputSlot>,
    /// The uniform entries the module reads, referenced by [`Op::Uniform`].
    pub uniforms: Vec<UniformEntry>,
    /// Samplers, referenced by [`Texture::sampler`].
    pub samplers: Vec<SamplerSlot>,
}

impl Module {
    /// The function with id `f`.
    pub fn function(&self, f: FuncId) -> &Function {
        &self.functions[f]
    }

    /// The entry function.
    pub fn main(&self) -> &Function {
        self.function(self.entry)
    }
}
