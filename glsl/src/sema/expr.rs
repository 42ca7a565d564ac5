//! Expressions: name resolution, the operator type rules of section 5, constructors,
//! overload resolution, l-values, and constant folding of constant expressions.

use super::check::{Checker, Symbol};
use super::const_eval::Folder;
use super::hir::*;
use super::ops;
use crate::ast::{self, BinaryOp, Callee, ParamDir, UnaryOp};
use crate::builtins::functions::{self as bf, Func, Overload};
use crate::builtins::lower as bl;
use crate::builtins::variables::Role;
use crate::diag::{Diagnostic, Span};
use crate::types::{Scalar, Type, MAX_SLOTS};
use crate::uniform_state::limits;

/// A candidate signature during overload resolution.
struct Candidate {
    params: Vec<(Type, ParamDir)>,
    target: Target,
}

#[derive(Clone, Copy)]
enum Target {
    User(FnId),
    Builtin(&'static Overload),
}

/// How a constant operand's scalars are passed to the folder.
fn lift(v: &[Cv]) -> Vec<Option<Cv>> {
    v.iter().map(|&c| Some(c)).collect()
}

/// All-`Some` results as a constant value.
fn collect(v: Vec<Option<Cv>>) -> Option<Box<[Cv]>> {
    v.into_iter()
        .collect::<Option<Vec<_>>>()
        .map(Vec::into_boxed_slice)
}

fn reserved_op(op: BinaryOp) -> Option<&'static str> {
    Some(match op {
        BinaryOp::Mod => "%",
        BinaryOp::BitAnd => "&",
        BinaryOp::BitOr => "|",
        BinaryOp::BitXor => "^",
        BinaryOp::Shl => "<<",
        BinaryOp::Shr => ">>",
        _ => return None,
    })
}

fn op_name(op: BinOp) -> &'static str {
    match op {
        BinOp::Add => "+",
        BinOp::Sub => "-",
        BinOp::Mul => "*",
        BinOp::Div => "/",
        BinOp::Lt => "<",
        BinOp::Gt => ">",
        BinOp::Le => "<=",
        BinOp::Ge => ">=",
        BinOp::Eq => "==",
        BinOp::Ne => "!=",
        BinOp::And => "&&",
        BinOp::Or => "||",
        BinOp::Xor => "^^",
    }
}

impl Checker<'_> {
    pub fn ty(&self, h: ExprId) -> &Type {
        &self.hir.expr(h).ty
    }

    fn value(&self, h: ExprId) -> Option<&[Cv]> {
        self.hir.expr(h).value.as_deref()
    }

    fn reserved(&mut self, span: Span, sym: &str) {
        let v = self.hir.version;
        self.error(
            span,
            format!(
                "operator '{sym}' is reserved in GLSL {}.{:02} (GLSL 1.30 or GLSL ES 3.00 required)",
                v / 100,
                v % 100
            ),
        );
    }

    /// Checks an expression.
    pub fn expr(&mut self, id: ast::ExprId) -> ExprId {
        let span = self.ast.span(id);
        if !self.enter(span) {
            return self.error_expr(span);
        }
        let h = self.expr_inner(id, span);
        self.leave();
        h
    }

    fn expr_inner(&mut self, id: ast::ExprId, span: Span) -> ExprId {
        let ast = self.ast;
        match ast.expr(id) {
            ast::Expr::IntLit(v) => {
                if *v > u32::MAX as u64 {
                    self.error(span, format!("literal value `{v}' out of range"));
                    return self.error_expr(span);
                }
                // Values above INT_MAX wrap, as in C (and Mesa).
                let i = *v as u32 as i32;
                self.add_expr(
                    ExprKind::Const,
                    Type::INT,
                    span,
                    Some(vec![Cv::I(i)].into()),
                )
            }
            ast::Expr::FloatLit(f) => self.add_expr(
                ExprKind::Const,
                Type::FLOAT,
                span,
                Some(vec![Cv::F(*f)].into()),
            ),
            ast::Expr::BoolLit(b) => self.add_expr(
                ExprKind::Const,
                Type::BOOL,
                span,
                Some(vec![Cv::B(*b)].into()),
            ),
            ast::Expr::Ident(name) => self.ident(name, span),
            ast::Expr::Unary(op, e) => self.unary(*op, *e, span),
            ast::Expr::Binary(op, a, b) => self.binary(*op, *a, *b, span),
            ast::Expr::Assign(op, l, r) => self.assign(*op, *l, *r, span),
            ast::Expr::Ternary(c, a, b) => self.ternary(*c, *a, *b, span),
            ast::Expr::Comma(a, b) => {
                let a = self.expr(*a);
                let b = self.expr(*b);
                let ty = self.ty(b).clone();
                self.add_expr(ExprKind::Comma(a, b), ty, span, None)
            }
            ast::Expr::Call(callee, args) => self.call(callee, args, span),
            ast::Expr::Index(b, i) => self.index(*b, *i, span),
            ast::Expr::Field(b, f) => self.field(*b, f, span),
            ast::Expr::Method(b, m, args) => self.method(*b, m, args, span),
        }
    }

    fn ident(&mut self, name: &str, span: Span) -> ExprId {
        if let Some(Symbol::Struct(_)) = self.lookup(name) {
            self.error(
                span,
                format!("`{name}' is a structure type, not a variable"),
            );
            return self.error_expr(span);
        }
        let Some(v) = self.lookup_var(name, span) else {
            self.error(span, format!("`{name}' undeclared"));
            return self.error_expr(span);
        };
        let var = self.var_mut(v);
        var.read = true;
        let ty = var.ty.clone();
        let value = match var.kind {
            VarKind::Const | VarKind::Builtin(Role::Constant(_)) => {
                var.value.as_ref().map(|v| v.clone().into_boxed_slice())
            }
            _ => None,
        };
        self.add_expr(ExprKind::Var(v), ty, span, value)
    }

    /// Reports (and returns true) when `h` is a whole unsized array, which has no value.
    pub fn unsized_use(&mut self, h: ExprId) -> bool {
        if self.ty(h).is_unsized_array() {
            let span = self.hir.expr(h).span;
            self.error(span, "unsized array used where its size is required");
            return true;
        }
        false
    }

    // ----- operators -----

    fn unary(&mut self, op: UnaryOp, e: ast::ExprId, span: Span) -> ExprId {
        let h = self.expr(e);
        let ty = self.ty(h).clone();
        if ty.is_error() {
            return self.error_expr(span);
        }
        match op {
            UnaryOp::BitNot => {
                self.reserved(span, "~");
                self.error_expr(span)
            }
            UnaryOp::Plus | UnaryOp::Minus => {
                if !ty.is_numeric() {
                    self.error(span, "operands to arithmetic operators must be numeric");
                    return self.error_expr(span);
                }
                if op == UnaryOp::Plus {
                    return h;
                }
                let value = self
                    .value(h)
                    .map(lift)
                    .map(|v| ops::unary(&mut Folder, UnOp::Neg, &ty, &v));
                self.add_expr(
                    ExprKind::Unary(UnOp::Neg, h),
                    ty,
                    span,
                    value.and_then(collect),
                )
            }
            UnaryOp::Not => {
                if ty != Type::BOOL {
                    self.error(span, "operand of `!' must be scalar boolean");
                    return self.error_expr(span);
                }
                let value = self
                    .value(h)
                    .map(lift)
                    .map(|v| ops::unary(&mut Folder, UnOp::Not, &ty, &v));
                self.add_expr(
                    ExprKind::Unary(UnOp::Not, h),
                    ty,
                    span,
                    value.and_then(collect),
                )
            }
            UnaryOp::PreInc | UnaryOp::PreDec | UnaryOp::PostInc | UnaryOp::PostDec => {
                let inc = matches!(op, UnaryOp::PreInc | UnaryOp::PostInc);
                let post = matches!(op, UnaryOp::PostInc | UnaryOp::PostDec);
                let sym = if inc { "++" } else { "--" };
                if !ty.is_numeric() {
                    self.error(span, format!("operand of `{sym}' must be an integer or floating-point scalar, vector or matrix"));
                    return self.error_expr(span);
                }
                if let Err(msg) = self.lvalue(h, true) {
                    self.error(span, msg);
                    return self.error_expr(span);
                }
                self.add_expr(
                    ExprKind::IncDec {
                        inc,
                        post,
                        operand: h,
                    },
                    ty,
                    span,
                    None,
                )
            }
        }
    }

    /// 1.20 implicit conversions for a binary operator: an int operand next to a float one
    /// becomes float.
    fn unify(&mut self, a: ExprId, b: ExprId) -> (ExprId, ExprId) {
        if !self.v120() {
            return (a, b);
        }
        let (at, bt) = (self.ty(a).clone(), self.ty(b).clone());
        match (at.scalar(), bt.scalar()) {
            (Some(Scalar::Int), Some(Scalar::Float)) => match at.int_to_float() {
                Some(t) => (self.convert(a, t), b),
                None => (a, b),
            },
            (Some(Scalar::Float), Some(Scalar::Int)) => match bt.int_to_float() {
                Some(t) => (a, self.convert(b, t)),
                None => (a, b),
            },
            _ => {
                // Whole values (`==`, `?:`) convert when they are int and float versions of
                // one shape.
                if at.int_to_float().as_ref() == Some(&bt) {
                    (self.convert(a, bt), b)
                } else if bt.int_to_float().as_ref() == Some(&at) {
                    (a, self.convert(b, at))
                } else {
                    (a, b)
                }
            }
        }
    }

    /// The result type of arithmetic `l op r` (section 5.9), or the error message.
    pub fn arith_type(&self, op: BinOp, l: &Type, r: &Type) -> Result<Type, String> {
        if !l.is_numeric() || !r.is_numeric() {
            return Err("operands to arithmetic operators must be numeric".into());
        }
        if l.scalar() != r.scalar() {
            return Err(format!(
                "could not implicitly convert operands to arithmetic operator (`{}' {} `{}')",
                self.type_name(l),
                op_name(op),
                self.type_name(r)
            ));
        }
        use Type::*;
        Ok(match (l, r) {
            (Scalar(_), t) | (t, Scalar(_)) => t.clone(),
            (Vector(s, n), Vector(_, m)) => {
                if n != m {
                    return Err("vector size mismatch for arithmetic operator".into());
                }
                Vector(*s, *n)
            }
            (Matrix { cols: c1, rows: r1 }, Matrix { cols: c2, rows: r2 }) => {
                if op == BinOp::Mul {
                    if c1 != r2 {
                        return Err("size mismatch for matrix multiplication".into());
                    }
                    Type::mat(*c2, *r1)
                } else {
                    if (c1, r1) != (c2, r2) {
                        return Err("operands of matrix arithmetic must have the same shape".into());
                    }
                    l.clone()
                }
            }
            (Matrix { cols, rows }, Vector(_, n)) if op == BinOp::Mul => {
                if cols != n {
                    return Err("size mismatch for matrix multiplication".into());
                }
                Type::vec(*rows)
            }
            (Vector(_, n), Matrix { cols, rows }) if op == BinOp::Mul => {
                if rows != n {
                    return Err("size mismatch for matrix multiplication".into());
                }
                Type::vec(*cols)
            }
            _ => return Err("vector/matrix operands of arithmetic operators must be multiplied, not added, subtracted or divided".into()),
        })
    }

    fn binary(&mut self, op: BinaryOp, a: ast::ExprId, b: ast::ExprId, span: Span) -> ExprId {
        let ha = self.expr(a);
        let hb = self.expr(b);
        if let Some(sym) = reserved_op(op) {
            self.reserved(span, sym);
            return self.error_expr(span);
        }
        let op = match op {
            BinaryOp::Add => BinOp::Add,
            BinaryOp::Sub => BinOp::Sub,
            BinaryOp::Mul => BinOp::Mul,
            BinaryOp::Div => BinOp::Div,
            BinaryOp::Lt => BinOp::Lt,
            BinaryOp::Gt => BinOp::Gt,
            BinaryOp::Le => BinOp::Le,
            BinaryOp::Ge => BinOp::Ge,
            BinaryOp::Eq => BinOp::Eq,
            BinaryOp::Ne => BinOp::Ne,
            BinaryOp::And => BinOp::And,
            BinaryOp::Or => BinOp::Or,
            _ => BinOp::Xor,
        };
        if self.ty(ha).is_error() || self.ty(hb).is_error() {
            return self.error_expr(span);
        }
        self.binary_checked(op, ha, hb, span)
    }

    /// A binary operator on checked operands (also used by compound assignment).
    fn binary_checked(&mut self, op: BinOp, ha: ExprId, hb: ExprId, span: Span) -> ExprId {
        let (ha, hb) = match op {
            BinOp::And | BinOp::Or | BinOp::Xor => (ha, hb),
            _ => self.unify(ha, hb),
        };
        let (lt, rt) = (self.ty(ha).clone(), self.ty(hb).clone());
        let result = match op {
            BinOp::Add | BinOp::Sub | BinOp::Mul | BinOp::Div => self.arith_type(op, &lt, &rt),
            BinOp::Lt | BinOp::Gt | BinOp::Le | BinOp::Ge => {
                if matches!(lt, Type::Scalar(Scalar::Int | Scalar::Float)) && lt == rt {
                    Ok(Type::BOOL)
                } else {
                    Err("operands to relational operators must be scalar and numeric".into())
                }
            }
            BinOp::Eq | BinOp::Ne => {
                if self.unsized_use(ha) || self.unsized_use(hb) {
                    return self.error_expr(span);
                }
                if lt != rt {
                    Err(format!(
                        "operands of `{}' must have the same type",
                        op_name(op)
                    ))
                } else if lt == Type::Void || lt.contains_sampler(&self.hir.types) {
                    Err(format!(
                        "operands of `{}' cannot be of type {}",
                        op_name(op),
                        self.type_name(&lt)
                    ))
                } else if lt.contains_array(&self.hir.types) && !self.v120() {
                    Err("array comparisons require GLSL 1.20".into())
                } else {
                    Ok(Type::BOOL)
                }
            }
            BinOp::And | BinOp::Or | BinOp::Xor => {
                if lt != Type::BOOL {
                    Err(format!("LHS of `{}' must be scalar boolean", op_name(op)))
                } else if rt != Type::BOOL {
                    Err(format!("RHS of `{}' must be scalar boolean", op_name(op)))
                } else {
                    Ok(Type::BOOL)
                }
            }
        };
        let ty = match result {
            Ok(t) => t,
            Err(msg) => {
                self.error(span, msg);
                return self.error_expr(span);
            }
        };
        let value = match (self.value(ha), self.value(hb)) {
            (Some(a), Some(b)) => {
                let (a, b) = (lift(a), lift(b));
                collect(ops::binary(
                    &mut Folder,
                    &self.hir.types,
                    op,
                    &lt,
                    &a,
                    &rt,
                    &b,
                ))
            }
            _ => None,
        };
        self.add_expr(ExprKind::Binary(op, ha, hb), ty, span, value)
    }

    fn assign(
        &mut self,
        op: Option<BinaryOp>,
        l: ast::ExprId,
        r: ast::ExprId,
        span: Span,
    ) -> ExprId {
        let hl = self.expr(l);
        let hr = self.expr(r);
        if let Some(sym) = op.and_then(reserved_op) {
            self.reserved(span, &format!("{sym}="));
            return self.error_expr(span);
        }
        let (lt, rt) = (self.ty(hl).clone(), self.ty(hr).clone());
        if lt.is_error() || rt.is_error() {
            return self.error_expr(span);
        }
        let lspan = self.hir.expr(hl).span;
        if self.unsized_use(hl) || self.unsized_use(hr) {
            return self.error_expr(span);
        }
        if let Err(msg) = self.lvalue(hl, op.is_some()) {
            self.error(lspan, msg);
            return self.error_expr(span);
        }
        let rhs = match op {
            None => {
                let rspan = self.hir.expr(hr).span;
                match self.coerce(hr, &lt, rspan, |c, from, to| {
                    format!(
                        "value of type {} cannot be assigned to variable of type {}",
                        c.type_name(from),
                        c.type_name(to)
                    )
                }) {
                    Some(h) => h,
                    None => return self.error_expr(span),
                }
            }
            Some(op) => {
                let bop = match op {
                    BinaryOp::Add => BinOp::Add,
                    BinaryOp::Sub => BinOp::Sub,
                    BinaryOp::Mul => BinOp::Mul,
                    _ => BinOp::Div,
                };
                let hr = if self.v120()
                    && rt.scalar() == Some(Scalar::Int)
                    && lt.scalar() == Some(Scalar::Float)
                {
                    match rt.int_to_float() {
                        Some(t) => self.convert(hr, t),
                        None => hr,
                    }
                } else {
                    hr
                };
                let rt = self.ty(hr).clone();
                match self.arith_type(bop, &lt, &rt) {
                    Ok(t) if t == lt => {}
                    Ok(t) => {
                        let msg = format!(
                            "result of `{}=' has type {}, which cannot be assigned to {}",
                            op_name(bop),
                            self.type_name(&t),
                            self.type_name(&lt)
                        );
                        self.error(span, msg);
                        return self.error_expr(span);
                    }
                    Err(msg) => {
                        self.error(span, msg);
                        return self.error_expr(span);
                    }
                }
                let kind = ExprKind::Assign(Some(bop), hl, hr);
                return self.add_expr(kind, lt, span, None);
            }
        };
        self.add_expr(ExprKind::Assign(None, hl, rhs), lt, span, None)
    }

    /// Checks that `h` is an l-value and marks its root variable written (and read, for
    /// `+=` and `inout`). Returns the reason when it is not.
    pub fn lvalue(&mut self, h: ExprId, also_read: bool) -> Result<VarId, String> {
        let ty = self.ty(h).clone();
        if ty.is_array() && !self.v120() {
            return Err("arrays cannot be assigned in GLSL 1.10".into());
        }
        let span = self.hir.expr(h).span;
        let mut cur = h;
        loop {
            match &self.hir.expr(cur).kind {
                ExprKind::Var(v) => {
                    let v = *v;
                    if let Some(why) = self.read_only_reason(v) {
                        return Err(format!("assignment to {why} `{}'", self.hir.var(v).name));
                    }
                    let var = self.var_mut(v);
                    var.written = true;
                    var.read |= also_read;
                    self.note_write(v, span);
                    return Ok(v);
                }
                ExprKind::Index(b, _) | ExprKind::Field(b, _) => cur = *b,
                ExprKind::Swizzle(b, s) => {
                    let c = s.comps();
                    if (1..c.len()).any(|i| c[..i].contains(&c[i])) {
                        return Err("swizzle with repeated components cannot be assigned".into());
                    }
                    cur = *b;
                }
                _ => return Err("non-lvalue in assignment".into()),
            }
        }
    }

    fn ternary(&mut self, c: ast::ExprId, a: ast::ExprId, b: ast::ExprId, span: Span) -> ExprId {
        let hc = self.expr(c);
        let ha = self.expr(a);
        let hb = self.expr(b);
        if self.ty(hc).is_error() || self.ty(ha).is_error() || self.ty(hb).is_error() {
            return self.error_expr(span);
        }
        if *self.ty(hc) != Type::BOOL {
            let cs = self.hir.expr(hc).span;
            self.error(cs, "?: condition must be scalar boolean");
            return self.error_expr(span);
        }
        let (ha, hb) = self.unify(ha, hb);
        let (at, bt) = (self.ty(ha).clone(), self.ty(hb).clone());
        if at != bt {
            self.error(
                span,
                "second and third operands of ?: must have the same type",
            );
            return self.error_expr(span);
        }
        if at.is_array() && !self.v120() {
            self.error(span, "?: on arrays requires GLSL 1.20");
            return self.error_expr(span);
        }
        if at.contains_sampler(&self.hir.types) {
            self.error(span, "?: cannot select samplers");
            return self.error_expr(span);
        }
        let value = match self.value(hc) {
            Some([Cv::B(true)]) => self.value(ha).map(Box::from),
            Some([Cv::B(false)]) => self.value(hb).map(Box::from),
            _ => None,
        }
        .filter(|_| self.value(ha).is_some() && self.value(hb).is_some());
        self.add_expr(ExprKind::Ternary(hc, ha, hb), at, span, value)
    }

    // ----- selection -----

    fn index(&mut self, b: ast::ExprId, i: ast::ExprId, span: Span) -> ExprId {
        let hb = self.expr(b);
        let hi = self.expr(i);
        let (bt, it) = (self.ty(hb).clone(), self.ty(hi).clone());
        if bt.is_error() || it.is_error() {
            return self.error_expr(span);
        }
        let (elem, bound, what) = match &bt {
            Type::Array(e, n) => {
                // gl_TexCoord[] may be indexed up to gl_MaxTextureCoords before it has a size.
                let builtin_max = match self.hir.expr(hb).kind {
                    ExprKind::Var(v) if matches!(self.hir.var(v).kind, VarKind::Builtin(_)) => {
                        Some(limits::MAX_TEXTURE_COORDS)
                    }
                    _ => None,
                };
                ((**e).clone(), n.or(builtin_max), "array")
            }
            Type::Vector(s, n) => (Type::Scalar(*s), Some(*n as u32), "vector"),
            Type::Matrix { cols, rows } => (Type::vec(*rows), Some(*cols as u32), "matrix"),
            _ => {
                self.error(
                    span,
                    "cannot dereference non-array / non-matrix / non-vector",
                );
                return self.error_expr(span);
            }
        };
        if it != Type::INT {
            let s = self.hir.expr(hi).span;
            self.error(s, format!("{what} index must be of type int"));
            return self.error_expr(span);
        }
        let root = match self.hir.expr(hb).kind {
            ExprKind::Var(v) => Some(v),
            _ => None,
        };
        let index = self
            .value(hi)
            .and_then(|v| v.first().copied())
            .and_then(Cv::as_int);
        match index {
            Some(k) => {
                if k < 0 {
                    self.error(span, format!("{what} index must be >= 0"));
                    return self.error_expr(span);
                }
                let k = k as u32;
                if let Some(n) = bound {
                    if k >= n {
                        self.error(span, format!("{what} index must be < {n}"));
                        return self.error_expr(span);
                    }
                }
                let elem_slots = self.hir.types.slots(&elem).unwrap_or(1);
                if (k as u64 + 1) * elem_slots as u64 > MAX_SLOTS as u64 {
                    self.push_diag(Diagnostic::limit(
                        span,
                        format!("array index {k} is too large"),
                    ));
                    return self.error_expr(span);
                }
                if let (Some(v), true) = (root, bt.is_array()) {
                    let var = self.var_mut(v);
                    var.max_index = Some(var.max_index.map_or(k, |m| m.max(k)));
                }
            }
            None => {
                if bt.is_unsized_array() {
                    let name = root
                        .map(|v| self.hir.var(v).name.clone())
                        .unwrap_or_default();
                    self.error(
                        span,
                        format!(
                            "unsized array `{name}' can only be indexed with a constant expression"
                        ),
                    );
                    return self.error_expr(span);
                }
                if let (Some(v), true) = (root, bt.is_array()) {
                    self.var_mut(v).dynamic_index = true;
                }
            }
        }
        let value = match (self.value(hb), index) {
            (Some(v), Some(k)) => {
                let n = self.hir.types.slots(&elem).unwrap_or(1) as usize;
                v.get(k as usize * n..(k as usize + 1) * n).map(Box::from)
            }
            _ => None,
        };
        self.add_expr(ExprKind::Index(hb, hi), elem, span, value)
    }

    fn field(&mut self, b: ast::ExprId, f: &ast::Ident, span: Span) -> ExprId {
        let hb = self.expr(b);
        let bt = self.ty(hb).clone();
        match &bt {
            Type::Error => self.error_expr(span),
            Type::Struct(id) => {
                let def = self.hir.types.get(*id);
                let Some(i) = def.fields.iter().position(|x| x.name == f.name) else {
                    let msg = format!("`{}' is not a member of structure `{}'", f.name, def.name);
                    self.error(f.span, msg);
                    return self.error_expr(span);
                };
                let ty = def.fields[i].ty.clone();
                let off = self.hir.types.field_offset(*id, i) as usize;
                let n = self.hir.types.slots(&ty).unwrap_or(0) as usize;
                let value = self
                    .value(hb)
                    .and_then(|v| v.get(off..off + n))
                    .map(Box::from);
                self.add_expr(ExprKind::Field(hb, i as u32), ty, span, value)
            }
            Type::Vector(s, n) => {
                let Some(sw) = parse_swizzle(&f.name, *n) else {
                    self.error(f.span, format!("invalid swizzle / mask `{}'", f.name));
                    return self.error_expr(span);
                };
                let ty = Type::vector(*s, sw.len);
                let value = self.value(hb).map(|v| {
                    sw.comps()
                        .iter()
                        .map(|&c| v[c as usize])
                        .collect::<Box<[Cv]>>()
                });
                self.add_expr(ExprKind::Swizzle(hb, sw), ty, span, value)
            }
            _ => {
                let msg = if bt.is_array() && f.name == "length" {
                    "length is a method: write `length()'".to_string()
                } else {
                    format!(
                        "cannot access field `{}' of non-structure / non-vector",
                        f.name
                    )
                };
                self.error(f.span, msg);
                self.error_expr(span)
            }
        }
    }

    fn method(
        &mut self,
        b: ast::ExprId,
        m: &ast::Ident,
        args: &[ast::ExprId],
        span: Span,
    ) -> ExprId {
        let hb = self.expr(b);
        for &a in args {
            self.expr(a);
        }
        let bt = self.ty(hb).clone();
        if bt.is_error() {
            return self.error_expr(span);
        }
        if m.name != "length" {
            self.error(m.span, format!("unknown method `{}'", m.name));
            return self.error_expr(span);
        }
        if !args.is_empty() {
            self.error(span, "length() takes no arguments");
            return self.error_expr(span);
        }
        if !self.v120() {
            self.error(span, "array.length() requires GLSL 1.20");
            return self.error_expr(span);
        }
        match bt {
            Type::Array(_, Some(n)) => self.add_expr(
                ExprKind::Const,
                Type::INT,
                span,
                Some(vec![Cv::I(n as i32)].into()),
            ),
            Type::Array(_, None) => {
                self.error(
                    span,
                    "length() called on an array that is not explicitly sized",
                );
                self.error_expr(span)
            }
            _ => {
                self.error(span, "length() can only be called on arrays");
                self.error_expr(span)
            }
        }
    }

    // ----- calls and constructors -----

    fn call(&mut self, callee: &Callee, args: &[ast::ExprId], span: Span) -> ExprId {
        let hargs: Vec<ExprId> = args.iter().map(|&a| self.expr(a)).collect();
        let any_error = hargs.iter().any(|&h| self.ty(h).is_error());
        match callee {
            Callee::Type(spec) => {
                let ty = self.type_spec(spec);
                if ty.is_error() || any_error {
                    return self.error_expr(span);
                }
                self.constructor(ty, hargs, span)
            }
            Callee::Name(id) => {
                if let Some(Symbol::Struct(s)) = self.lookup(&id.name) {
                    if any_error {
                        return self.error_expr(span);
                    }
                    return self.constructor(Type::Struct(s), hargs, span);
                }
                if self.v120() {
                    if let Some(Symbol::Var(_)) = self.lookup(&id.name) {
                        self.error(id.span, format!("`{}' is not a function", id.name));
                        return self.error_expr(span);
                    }
                }
                if any_error {
                    return self.error_expr(span);
                }
                self.function_call(&id.name, hargs, span)
            }
        }
    }

    fn function_call(&mut self, name: &str, args: Vec<ExprId>, span: Span) -> ExprId {
        // A user signature hides every built-in of the same name (desktop GLSL, as Mesa).
        let candidates: Vec<Candidate> = match self.functions.get(name) {
            Some(fs) => fs
                .iter()
                .map(|&f| Candidate {
                    params: self
                        .hir
                        .func(f)
                        .params
                        .iter()
                        .map(|&p| {
                            let v = self.hir.var(p);
                            let dir = match v.kind {
                                VarKind::Param { dir, .. } => dir,
                                _ => ParamDir::In,
                            };
                            (v.ty.clone(), dir)
                        })
                        .collect(),
                    target: Target::User(f),
                })
                .collect(),
            None => bf::lookup_with(name, self.hir.stage, self.hir.version, &self.ast.extensions)
                .into_iter()
                .map(|o| Candidate {
                    params: o.params.iter().map(|t| (t.clone(), ParamDir::In)).collect(),
                    target: Target::Builtin(o),
                })
                .collect(),
        };
        if candidates.is_empty() {
            let exists_elsewhere = bf::overloads().get(name);
            let needs = exists_elsewhere
                .and_then(|v| v.iter().find_map(|o| o.avail.extension))
                .filter(|e| !self.ast.extensions.iter().any(|x| x == e));
            let msg = if let Some(ext) = needs {
                format!("function '{name}' needs `#extension {ext} : enable`")
            } else if exists_elsewhere.is_some() {
                format!("no function with name '{name}' in this stage or version")
            } else {
                format!("no function with name '{name}'")
            };
            self.error(span, msg);
            return self.error_expr(span);
        }
        for &a in &args {
            if self.unsized_use(a) {
                return self.error_expr(span);
            }
        }
        let arg_types: Vec<Type> = args.iter().map(|&a| self.ty(a).clone()).collect();
        let exact: Vec<usize> = candidates
            .iter()
            .enumerate()
            .filter(|(_, c)| {
                c.params.len() == args.len()
                    && c.params.iter().zip(&arg_types).all(|((p, _), a)| p == a)
            })
            .map(|(i, _)| i)
            .collect();
        let chosen = if let Some(&i) = exact.first() {
            Some(i)
        } else if self.v120() {
            let convertible = |p: &Type, dir: ParamDir, a: &Type| match dir {
                ParamDir::In => p == a || a.int_to_float().as_ref() == Some(p),
                ParamDir::Out => p == a || p.int_to_float().as_ref() == Some(a),
                ParamDir::InOut => p == a,
            };
            let ok: Vec<usize> = candidates
                .iter()
                .enumerate()
                .filter(|(_, c)| {
                    c.params.len() == args.len()
                        && c.params
                            .iter()
                            .zip(&arg_types)
                            .all(|((p, d), a)| convertible(p, *d, a))
                })
                .map(|(i, _)| i)
                .collect();
            if ok.len() > 1 {
                self.error(span, format!("call to `{name}' is ambiguous"));
                return self.error_expr(span);
            }
            ok.first().copied()
        } else {
            None
        };
        let Some(ci) = chosen else {
            let sig = arg_types
                .iter()
                .map(|t| self.type_name(t))
                .collect::<Vec<_>>()
                .join(", ");
            let mut d = Diagnostic::error(
                span,
                format!("no matching function for call to `{name}({sig})'"),
            );
            for c in &candidates {
                let ret = match c.target {
                    Target::User(f) => self.hir.func(f).ret.clone(),
                    Target::Builtin(o) => o.ret.clone(),
                };
                let ps = c
                    .params
                    .iter()
                    .map(|(t, d)| {
                        let q = match d {
                            ParamDir::In => "",
                            ParamDir::Out => "out ",
                            ParamDir::InOut => "inout ",
                        };
                        format!("{q}{}", self.type_name(t))
                    })
                    .collect::<Vec<_>>()
                    .join(", ");
                d = d.with_note(
                    None,
                    format!("candidate: {} {name}({ps})", self.type_name(&ret)),
                );
            }
            self.push_diag(d);
            return self.error_expr(span);
        };
        let cand = &candidates[ci];
        let mut final_args = Vec::with_capacity(args.len());
        for (k, (&a, (p, dir))) in args.iter().zip(&cand.params).enumerate() {
            match dir {
                ParamDir::In => {
                    let a = if self.ty(a) != p {
                        self.convert(a, p.clone())
                    } else {
                        a
                    };
                    final_args.push(a);
                }
                ParamDir::Out | ParamDir::InOut => {
                    if let Err(msg) = self.lvalue(a, *dir == ParamDir::InOut) {
                        let s = self.hir.expr(a).span;
                        self.error(
                            s,
                            format!("argument {} of `{name}' is an `out' argument: {msg}", k + 1),
                        );
                        return self.error_expr(span);
                    }
                    final_args.push(a);
                }
            }
        }
        match cand.target {
            Target::User(f) => {
                let ret = self.hir.func(f).ret.clone();
                self.add_expr(ExprKind::Call(f, final_args), ret, span, None)
            }
            Target::Builtin(o) => {
                let value = self.fold_builtin(o, &final_args);
                self.add_expr(ExprKind::Builtin(o, final_args), o.ret.clone(), span, value)
            }
        }
    }

    fn fold_builtin(&self, o: &Overload, args: &[ExprId]) -> Option<Box<[Cv]>> {
        if matches!(o.func, Func::Texture(_)) {
            return None;
        }
        let vals: Vec<Vec<Option<Cv>>> = args
            .iter()
            .map(|&a| self.value(a).map(lift))
            .collect::<Option<_>>()?;
        let a: Vec<bl::Arg<'_, Option<Cv>>> = args
            .iter()
            .zip(&vals)
            .map(|(&h, v)| (self.ty(h), v.as_slice()))
            .collect();
        collect(bl::call(&mut Folder, o, &a, None))
    }

    fn constructor(&mut self, ty: Type, args: Vec<ExprId>, span: Span) -> ExprId {
        let name = self.type_name(&ty);
        for &a in &args {
            if self.unsized_use(a) {
                return self.error_expr(span);
            }
        }
        let args = match &ty {
            Type::Array(elem, n) => {
                if !self.v120() {
                    self.error(span, "array constructors require GLSL 1.20");
                    return self.error_expr(span);
                }
                if args.is_empty() || n.is_some_and(|n| n as usize != args.len()) {
                    let msg = match n {
                        Some(n) => format!(
                            "array constructor `{name}' must have exactly {n} arguments, not {}",
                            args.len()
                        ),
                        None => format!("array constructor `{name}' needs at least one argument"),
                    };
                    self.error(span, msg);
                    return self.error_expr(span);
                }
                let elem = (**elem).clone();
                let mut out = Vec::new();
                for a in args {
                    let s = self.hir.expr(a).span;
                    match self.coerce(a, &elem, s, |c, from, to| {
                        format!(
                            "array constructor argument of type {} where {} is expected",
                            c.type_name(from),
                            c.type_name(to)
                        )
                    }) {
                        Some(h) => out.push(h),
                        None => return self.error_expr(span),
                    }
                }
                let ty = Type::Array(Box::new(elem), Some(out.len() as u32));
                return self.finish_constructor(ty, out, span);
            }
            Type::Struct(id) => {
                let fields: Vec<Type> = self
                    .hir
                    .types
                    .get(*id)
                    .fields
                    .iter()
                    .map(|f| f.ty.clone())
                    .collect();
                if fields.len() != args.len() {
                    self.error(
                        span,
                        format!(
                            "constructor of `{name}' takes {} arguments, not {}",
                            fields.len(),
                            args.len()
                        ),
                    );
                    return self.error_expr(span);
                }
                let mut out = Vec::new();
                for (a, f) in args.into_iter().zip(&fields) {
                    let s = self.hir.expr(a).span;
                    match self.coerce(a, f, s, |c, from, to| {
                        format!(
                            "constructor of `{name}': argument of type {} where {} is expected",
                            c.type_name(from),
                            c.type_name(to)
                        )
                    }) {
                        Some(h) => out.push(h),
                        None => return self.error_expr(span),
                    }
                }
                out
            }
            t if t.is_basic() => {
                if !self.basic_constructor_ok(&ty, &args, span) {
                    return self.error_expr(span);
                }
                args
            }
            _ => {
                self.error(span, format!("cannot construct a value of type `{name}'"));
                return self.error_expr(span);
            }
        };
        self.finish_constructor(ty, args, span)
    }

    fn finish_constructor(&mut self, ty: Type, args: Vec<ExprId>, span: Span) -> ExprId {
        let value = args
            .iter()
            .map(|&a| self.value(a).map(|v| (self.ty(a), lift(v))))
            .collect::<Option<Vec<_>>>()
            .and_then(|a| collect(ops::construct(&mut Folder, &ty, &a)));
        self.add_expr(ExprKind::Construct(args), ty, span, value)
    }

    /// Section 5.4 rules for scalar, vector and matrix constructors.
    fn basic_constructor_ok(&mut self, ty: &Type, args: &[ExprId], span: Span) -> bool {
        let name = self.type_name(ty);
        if args.is_empty() {
            self.error(span, format!("too few components to construct `{name}'"));
            return false;
        }
        let mut sizes = Vec::new();
        for &a in args {
            let t = self.ty(a);
            if !t.is_basic() {
                let msg = format!(
                    "cannot construct `{name}' from a non-numeric data type ({})",
                    self.type_name(t)
                );
                self.error(span, msg);
                return false;
            }
            sizes.push((
                t.components().unwrap_or(1),
                matches!(t, Type::Matrix { .. }),
            ));
        }
        let target_matrix = matches!(ty, Type::Matrix { .. });
        if target_matrix && sizes.iter().any(|s| s.1) {
            if args.len() > 1 {
                self.error(
                    span,
                    format!(
                        "`{name}' constructor with a matrix argument must have no other arguments"
                    ),
                );
                return false;
            }
            if !self.v120() {
                self.error(
                    span,
                    "constructing a matrix from a matrix requires GLSL 1.20",
                );
                return false;
            }
            return true;
        }
        if args.len() == 1 && sizes[0].0 == 1 {
            return true;
        }
        let need = ty.components().unwrap_or(1);
        let mut have = 0;
        for (i, (n, _)) in sizes.iter().enumerate() {
            if have >= need {
                let s = self.hir.expr(args[i]).span;
                self.error(s, format!("too many parameters to `{name}' constructor"));
                return false;
            }
            have += n;
        }
        if have < need {
            self.error(span, format!("too few components to construct `{name}'"));
            return false;
        }
        true
    }
}

/// Parses `name` as a swizzle of a vector with `n` components.
fn parse_swizzle(name: &str, n: u8) -> Option<Swizzle> {
    const SETS: [&[u8; 4]; 3] = [b"xyzw", b"rgba", b"stpq"];
    let bytes = name.as_bytes();
    if bytes.is_empty() || bytes.len() > 4 {
        return None;
    }
    let set = SETS.iter().find(|s| s.contains(&bytes[0]))?;
    let mut comps = [0u8; 4];
    for (i, b) in bytes.iter().enumerate() {
        let c = set.iter().position(|x| x == b)? as u8;
        if c >= n {
            return None;
        }
        comps[i] = c;
    }
    Some(Swizzle {
        comps,
        len: bytes.len() as u8,
    })
}

#[cfg(test)]
mod tests {
    use super::parse_swizzle;

    #[test]
    fn swizzles() {
        assert_eq!(
            parse_swizzle("zyx", 3).map(|s| s.comps().to_vec()),
            Some(vec![2, 1, 0])
        );
        assert!(parse_swizzle("xyzw", 3).is_none());
        assert!(parse_swizzle("xg", 4).is_none());
        assert!(parse_swizzle("stpq", 4).is_some());
        assert!(parse_swizzle("xxxxx", 4).is_none());
    }
}
