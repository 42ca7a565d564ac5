//! The abstract syntax tree of one GLSL shader (all its source strings, after preprocessing).
//!
//! Expressions live in an arena ([`Ast::exprs`]) addressed by [`ExprId`], with their spans in
//! the parallel vector [`Ast::expr_spans`]; statements and declarations form an owned tree and
//! carry their spans inline. The tree is purely syntactic: names are unresolved strings, types
//! are as written, and nothing has been checked beyond the grammar (the parser does apply the
//! version gate of grammar-level 1.20 features, so a 1.10 shader with `float[3](...)` is a
//! syntax error with a clear message).

use crate::diag::Span;

/// Index of an expression in [`Ast::exprs`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct ExprId(pub u32);

/// A parsed shader.
#[derive(Clone, Debug, Default)]
pub struct Ast {
    /// The `#version` (110 when absent).
    pub version: u32,
    /// Extensions named by `#extension` directives that are in effect (`enable`, `require`
    /// or `warn`), in order.
    pub extensions: Vec<String>,
    /// Top-level declarations in source order.
    pub decls: Vec<ExternalDecl>,
    /// The expression arena.
    pub exprs: Vec<Expr>,
    /// The span of each expression, parallel to `exprs`.
    pub expr_spans: Vec<Span>,
}

impl Ast {
    /// The expression `id`.
    pub fn expr(&self, id: ExprId) -> &Expr {
        &self.exprs[id.0 as usize]
    }

    /// The span of expression `id`.
    pub fn span(&self, id: ExprId) -> Span {
        self.expr_spans[id.0 as usize]
    }
}

/// An identifier with its span.
#[derive(Clone, Debug, PartialEq)]
pub struct Ident {
    /// The name.
    pub name: String,
    /// Where it was written.
    pub span: Span,
}

/// A top-level declaration.
#[derive(Clone, Debug)]
pub enum ExternalDecl {
    /// A function definition.
    Function(FunctionDef),
    /// A function prototype.
    Prototype(FunctionProto),
    /// Variables, a struct, or both.
    Declaration(Declaration),
}

/// `precision`/`invariant`-only statements and ordinary declarations.
#[derive(Clone, Debug)]
pub enum Declaration {
    /// `qualifiers type name [= init], name2[3], ...;` (the list may be empty: `struct S {..};`).
    Vars(VarDeclList),
    /// `invariant gl_Position, v;`: redeclaring outputs as invariant.
    Invariant(Vec<Ident>, Span),
    /// `precision mediump float;`, accepted and ignored.
    Precision(Span),
}

/// A declaration of zero or more variables sharing a type.
#[derive(Clone, Debug)]
pub struct VarDeclList {
    /// The shared type with its qualifiers.
    pub ty: FullType,
    /// The declared names.
    pub vars: Vec<InitDeclarator>,
    /// The whole declaration.
    pub span: Span,
}

/// One declared name.
#[derive(Clone, Debug)]
pub struct InitDeclarator {
    /// The name.
    pub name: Ident,
    /// `name[N]` or `name[]`.
    pub array: Option<ArraySpec>,
    /// `= init`.
    pub init: Option<ExprId>,
}

/// An array size as written.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ArraySpec {
    /// `[]`
    Unsized(Span),
    /// `[expr]`
    Sized(ExprId),
}

/// A storage qualifier.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Storage {
    /// `const`
    Const,
    /// `attribute`
    Attribute,
    /// `uniform`
    Uniform,
    /// `varying`
    Varying,
    /// `centroid varying` (1.20)
    CentroidVarying,
}

/// A parameter qualifier.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ParamDir {
    /// No qualifier or `in`.
    In,
    /// `out`
    Out,
    /// `inout`
    InOut,
}

/// A type with its qualifiers.
#[derive(Clone, Debug)]
pub struct FullType {
    /// Storage qualifier, if any.
    pub storage: Option<Storage>,
    /// `invariant` (1.20, on varyings).
    pub invariant: bool,
    /// The type.
    pub spec: TypeSpec,
    /// From the first qualifier to the end of the type.
    pub span: Span,
}

/// The sampler types.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[allow(missing_docs)]
pub enum SamplerKind {
    S1D,
    S2D,
    S3D,
    Cube,
    S1DShadow,
    S2DShadow,
    S2DRect,
    S2DRectShadow,
}

/// A type as written.
#[derive(Clone, Debug)]
pub enum TypeKind {
    /// `void`
    Void,
    /// `float`
    Float,
    /// `int`
    Int,
    /// `bool`
    Bool,
    /// `vecN` (2..=4)
    Vec(u8),
    /// `ivecN`
    IVec(u8),
    /// `bvecN`
    BVec(u8),
    /// `matCxR` (`matN` is `matNxN`); columns, rows.
    Mat(u8, u8),
    /// A sampler.
    Sampler(SamplerKind),
    /// A struct defined here.
    Struct(Box<StructDef>),
    /// A struct referred to by name.
    Named(Ident),
}

/// A type specifier, possibly an array (`float[3]` in 1.20).
#[derive(Clone, Debug)]
pub struct TypeSpec {
    /// The element type.
    pub kind: TypeKind,
    /// `[N]` after the type.
    pub array: Option<ArraySpec>,
    /// Where it was written.
    pub span: Span,
}

/// A struct definition.
#[derive(Clone, Debug)]
pub struct StructDef {
    /// The struct name (GLSL 1.10/1.20 allow anonymous structs in declarations).
    pub name: Option<Ident>,
    /// Member declarations.
    pub fields: Vec<StructField>,
    /// The whole definition.
    pub span: Span,
}

/// One member declaration line of a struct: a type and several names.
#[derive(Clone, Debug)]
pub struct StructField {
    /// The member type.
    pub ty: TypeSpec,
    /// The names, each possibly an array.
    pub names: Vec<(Ident, Option<ArraySpec>)>,
}

/// A function parameter.
#[derive(Clone, Debug)]
pub struct Param {
    /// `in`, `out`, `inout`.
    pub dir: ParamDir,
    /// `const in`.
    pub is_const: bool,
    /// The type.
    pub ty: TypeSpec,
    /// The name (prototypes may omit it).
    pub name: Option<Ident>,
    /// `name[N]`.
    pub array: Option<ArraySpec>,
    /// The whole parameter.
    pub span: Span,
}

/// A function header.
#[derive(Clone, Debug)]
pub struct FunctionProto {
    /// The return type.
    pub ret: FullType,
    /// The name.
    pub name: Ident,
    /// The parameters (`f(void)` has none).
    pub params: Vec<Param>,
    /// From the return type to the closing parenthesis.
    pub span: Span,
}

/// A function definition.
#[derive(Clone, Debug)]
pub struct FunctionDef {
    /// The header.
    pub proto: FunctionProto,
    /// The body's statements.
    pub body: Vec<Stmt>,
    /// The closing brace, where a missing return is reported.
    pub end: Span,
}

/// A statement.
#[derive(Clone, Debug)]
pub struct Stmt {
    /// What it is.
    pub kind: StmtKind,
    /// Where it is.
    pub span: Span,
}

/// The condition of `while` and `for`, which may declare a variable.
#[derive(Clone, Debug)]
pub enum Condition {
    /// An expression.
    Expr(ExprId),
    /// `type name = init`.
    Decl {
        /// The type.
        ty: FullType,
        /// The name.
        name: Ident,
        /// The initialiser.
        init: ExprId,
    },
}

/// Statement kinds.
#[derive(Clone, Debug)]
pub enum StmtKind {
    /// A declaration statement.
    Decl(Declaration),
    /// `expr;`
    Expr(ExprId),
    /// `;`
    Empty,
    /// `{ ... }` (a new scope).
    Compound(Vec<Stmt>),
    /// `if (cond) then [else else_]`
    If {
        /// Condition.
        cond: ExprId,
        /// Then branch.
        then_: Box<Stmt>,
        /// Else branch.
        else_: Option<Box<Stmt>>,
    },
    /// `while (cond) body`
    While {
        /// Condition.
        cond: Condition,
        /// Body.
        body: Box<Stmt>,
    },
    /// `do body while (cond);`
    DoWhile {
        /// Body.
        body: Box<Stmt>,
        /// Condition.
        cond: ExprId,
    },
    /// `for (init; cond; step) body`
    For {
        /// Init statement (a declaration or expression statement, possibly empty).
        init: Box<Stmt>,
        /// Condition (absent means true).
        cond: Option<Condition>,
        /// Step expression.
        step: Option<ExprId>,
        /// Body.
        body: Box<Stmt>,
    },
    /// `break;`
    Break,
    /// `continue;`
    Continue,
    /// `return [expr];`
    Return(Option<ExprId>),
    /// `discard;`
    Discard,
}

/// Unary operators.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum UnaryOp {
    /// `+x`
    Plus,
    /// `-x`
    Minus,
    /// `!x`
    Not,
    /// `~x` (reserved in 1.10/1.20: the checker reports it)
    BitNot,
    /// `++x`
    PreInc,
    /// `--x`
    PreDec,
    /// `x++`
    PostInc,
    /// `x--`
    PostDec,
}

/// Binary operators, including the reserved ones the checker rejects.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[allow(missing_docs)]
pub enum BinaryOp {
    Add,
    Sub,
    Mul,
    Div,
    /// `%` (reserved in 1.10/1.20)
    Mod,
    Lt,
    Gt,
    Le,
    Ge,
    Eq,
    Ne,
    /// `&&`
    And,
    /// `||`
    Or,
    /// `^^`
    Xor,
    /// `&` `|` `^` `<<` `>>` (reserved)
    BitAnd,
    BitOr,
    BitXor,
    Shl,
    Shr,
}

/// What is called: a function name or a constructor type.
#[derive(Clone, Debug)]
pub enum Callee {
    /// A function (or struct constructor) by name.
    Name(Ident),
    /// A constructor of a built-in type, or of an array type (`float[3](...)`, 1.20).
    Type(TypeSpec),
}

/// An expression.
#[derive(Clone, Debug)]
pub enum Expr {
    /// A name.
    Ident(String),
    /// An integer literal (decimal, octal or hex), as written; range checked later.
    IntLit(u64),
    /// A float literal, rounded to binary32.
    FloatLit(f32),
    /// `true` / `false`.
    BoolLit(bool),
    /// A unary operation.
    Unary(UnaryOp, ExprId),
    /// A binary operation.
    Binary(BinaryOp, ExprId, ExprId),
    /// `lhs = rhs` (op `None`) or `lhs op= rhs`.
    Assign(Option<BinaryOp>, ExprId, ExprId),
    /// `c ? a : b`
    Ternary(ExprId, ExprId, ExprId),
    /// `a, b`
    Comma(ExprId, ExprId),
    /// A function call or constructor.
    Call(Callee, Vec<ExprId>),
    /// `base[index]`
    Index(ExprId, ExprId),
    /// `base.name`: a struct member or a swizzle.
    Field(ExprId, Ident),
    /// `base.name()`: only `length()` exists (1.20 arrays).
    Method(ExprId, Ident, Vec<ExprId>),
}
