//! Expressions (GLSL 1.20 sections 5.1 and 9: precedence from `,` up to postfix).

use super::{PResult, Parser};
use crate::ast::{ArraySpec, BinaryOp, Callee, Expr, ExprId, TypeKind, TypeSpec, UnaryOp};
use crate::diag::Span;
use crate::lex::{Keyword, TokenKind};
use crate::pp::Punct;

/// The binary operators with their precedence (higher binds tighter); all are
/// left-associative.
fn binary_op(k: TokenKind) -> Option<(BinaryOp, u8)> {
    let TokenKind::Punct(p) = k else { return None };
    Some(match p {
        Punct::OrOr => (BinaryOp::Or, 1),
        Punct::XorXor => (BinaryOp::Xor, 2),
        Punct::AndAnd => (BinaryOp::And, 3),
        Punct::Pipe => (BinaryOp::BitOr, 4),
        Punct::Caret => (BinaryOp::BitXor, 5),
        Punct::Amp => (BinaryOp::BitAnd, 6),
        Punct::EqEq => (BinaryOp::Eq, 7),
        Punct::Ne => (BinaryOp::Ne, 7),
        Punct::Lt => (BinaryOp::Lt, 8),
        Punct::Gt => (BinaryOp::Gt, 8),
        Punct::Le => (BinaryOp::Le, 8),
        Punct::Ge => (BinaryOp::Ge, 8),
        Punct::Shl => (BinaryOp::Shl, 9),
        Punct::Shr => (BinaryOp::Shr, 9),
        Punct::Plus => (BinaryOp::Add, 10),
        Punct::Minus => (BinaryOp::Sub, 10),
        Punct::Star => (BinaryOp::Mul, 11),
        Punct::Slash => (BinaryOp::Div, 11),
        Punct::Percent => (BinaryOp::Mod, 11),
        _ => return None,
    })
}

/// `=` gives `Some(None)`, `op=` gives `Some(Some(op))`.
fn assign_op(k: TokenKind) -> Option<Option<BinaryOp>> {
    let TokenKind::Punct(p) = k else { return None };
    Some(match p {
        Punct::Assign => None,
        Punct::AddAssign => Some(BinaryOp::Add),
        Punct::SubAssign => Some(BinaryOp::Sub),
        Punct::MulAssign => Some(BinaryOp::Mul),
        Punct::DivAssign => Some(BinaryOp::Div),
        Punct::ModAssign => Some(BinaryOp::Mod),
        Punct::ShlAssign => Some(BinaryOp::Shl),
        Punct::ShrAssign => Some(BinaryOp::Shr),
        Punct::AndAssign => Some(BinaryOp::BitAnd),
        Punct::OrAssign => Some(BinaryOp::BitOr),
        Punct::XorAssign => Some(BinaryOp::BitXor),
        _ => return None,
    })
}

/// The type named by a type keyword, if it is one.
pub(super) fn basic_type(k: Keyword) -> Option<TypeKind> {
    use crate::ast::SamplerKind as S;
    use Keyword as K;
    Some(match k {
        K::Void => TypeKind::Void,
        K::Float => TypeKind::Float,
        K::Int => TypeKind::Int,
        K::Bool => TypeKind::Bool,
        K::Vec2 => TypeKind::Vec(2),
        K::Vec3 => TypeKind::Vec(3),
        K::Vec4 => TypeKind::Vec(4),
        K::IVec2 => TypeKind::IVec(2),
        K::IVec3 => TypeKind::IVec(3),
        K::IVec4 => TypeKind::IVec(4),
        K::BVec2 => TypeKind::BVec(2),
        K::BVec3 => TypeKind::BVec(3),
        K::BVec4 => TypeKind::BVec(4),
        K::Mat2 | K::Mat2x2 => TypeKind::Mat(2, 2),
        K::Mat3 | K::Mat3x3 => TypeKind::Mat(3, 3),
        K::Mat4 | K::Mat4x4 => TypeKind::Mat(4, 4),
        K::Mat2x3 => TypeKind::Mat(2, 3),
        K::Mat2x4 => TypeKind::Mat(2, 4),
        K::Mat3x2 => TypeKind::Mat(3, 2),
        K::Mat3x4 => TypeKind::Mat(3, 4),
        K::Mat4x2 => TypeKind::Mat(4, 2),
        K::Mat4x3 => TypeKind::Mat(4, 3),
        K::Sampler1D => TypeKind::Sampler(S::S1D),
        K::Sampler2D => TypeKind::Sampler(S::S2D),
        K::Sampler3D => TypeKind::Sampler(S::S3D),
        K::SamplerCube => TypeKind::Sampler(S::Cube),
        K::Sampler1DShadow => TypeKind::Sampler(S::S1DShadow),
        K::Sampler2DShadow => TypeKind::Sampler(S::S2DShadow),
        K::Sampler2DRect => TypeKind::Sampler(S::S2DRect),
        K::Sampler2DRectShadow => TypeKind::Sampler(S::S2DRectShadow),
        _ => return None,
    })
}

impl Parser<'_> {
    /// `expression`: assignments separated by commas.
    pub(super) fn expression(&mut self) -> PResult<ExprId> {
        let start = self.span();
        let mut lhs = self.assignment()?;
        while self.eat_punct(Punct::Comma) {
            let rhs = self.assignment()?;
            let span = self.since(start);
            lhs = self.push_expr(Expr::Comma(lhs, rhs), span);
        }
        Ok(lhs)
    }

    /// `assignment_expression`. Every recursion of the expression grammar goes through here,
    /// so this is where nesting is counted.
    pub(super) fn assignment(&mut self) -> PResult<ExprId> {
        self.enter()?;
        let r = self.assignment_inner();
        self.leave();
        r
    }

    fn assignment_inner(&mut self) -> PResult<ExprId> {
        let start = self.span();
        let (lhs, is_unary) = self.conditional_inner()?;
        let Some(op) = assign_op(self.kind()) else {
            return Ok(lhs);
        };
        if !is_unary {
            let span = self.expr_span(lhs);
            self.error(
                span,
                "syntax error: the left-hand side of an assignment must be a unary expression",
            );
        }
        self.bump();
        let rhs = self.assignment()?;
        let span = self.since(start);
        Ok(self.push_expr(Expr::Assign(op, lhs, rhs), span))
    }

    /// `conditional_expression`, which is also the grammar of array sizes
    /// (`constant_expression`).
    pub(super) fn conditional(&mut self) -> PResult<ExprId> {
        self.enter()?;
        let r = self.conditional_inner();
        self.leave();
        Ok(r?.0)
    }

    /// Also returns whether the expression is a `unary_expression` (a valid assignment
    /// target for the grammar).
    fn conditional_inner(&mut self) -> PResult<(ExprId, bool)> {
        let start = self.span();
        let (cond, is_unary) = self.binary(1)?;
        if !self.eat_punct(Punct::Question) {
            return Ok((cond, is_unary));
        }
        let then_ = self.expression()?;
        self.expect(Punct::Colon, "in conditional expression")?;
        let else_ = self.assignment()?;
        let span = self.since(start);
        Ok((
            self.push_expr(Expr::Ternary(cond, then_, else_), span),
            false,
        ))
    }

    /// Binary operators of precedence `min` and above.
    fn binary(&mut self, min: u8) -> PResult<(ExprId, bool)> {
        let start = self.span();
        let mut lhs = self.unary()?;
        let mut is_unary = true;
        while let Some((op, prec)) = binary_op(self.kind()) {
            if prec < min {
                break;
            }
            self.bump();
            let (rhs, _) = self.binary(prec + 1)?;
            let span = self.since(start);
            lhs = self.push_expr(Expr::Binary(op, lhs, rhs), span);
            is_unary = false;
        }
        Ok((lhs, is_unary))
    }

    /// Prefix operators (applied iteratively: long chains do not recurse) over a postfix
    /// expression.
    fn unary(&mut self) -> PResult<ExprId> {
        let mut ops: Vec<(UnaryOp, Span)> = Vec::new();
        loop {
            let op = match self.kind() {
                TokenKind::Punct(Punct::Plus) => UnaryOp::Plus,
                TokenKind::Punct(Punct::Minus) => UnaryOp::Minus,
                TokenKind::Punct(Punct::Bang) => UnaryOp::Not,
                TokenKind::Punct(Punct::Tilde) => UnaryOp::BitNot,
                TokenKind::Punct(Punct::Inc) => UnaryOp::PreInc,
                TokenKind::Punct(Punct::Dec) => UnaryOp::PreDec,
                _ => break,
            };
            ops.push((op, self.bump().span));
        }
        let mut e = self.postfix()?;
        for (op, span) in ops.into_iter().rev() {
            let span = self.since(span);
            e = self.push_expr(Expr::Unary(op, e), span);
        }
        Ok(e)
    }

    fn postfix(&mut self) -> PResult<ExprId> {
        let start = self.span();
        let mut e = self.primary()?;
        loop {
            match self.kind() {
                TokenKind::Punct(Punct::LBracket) => {
                    self.bump();
                    let index = self.expression()?;
                    self.expect(Punct::RBracket, "after array index")?;
                    let span = self.since(start);
                    e = self.push_expr(Expr::Index(e, index), span);
                }
                TokenKind::Punct(Punct::Dot) => {
                    self.bump();
                    let TokenKind::Ident(sym) = self.kind() else {
                        return Err(self.unexpected("a field name or swizzle after `.`"));
                    };
                    let t = self.bump();
                    let name = self.ident(sym, t.span);
                    if self.is_punct(Punct::LParen) {
                        let open = self.bump().span;
                        self.gate_120(name.span.to(open), "method calls such as `.length()`");
                        let args = self.call_args()?;
                        let span = self.since(start);
                        e = self.push_expr(Expr::Method(e, name, args), span);
                    } else {
                        let span = self.since(start);
                        e = self.push_expr(Expr::Field(e, name), span);
                    }
                }
                TokenKind::Punct(Punct::Inc) => {
                    self.bump();
                    let span = self.since(start);
                    e = self.push_expr(Expr::Unary(UnaryOp::PostInc, e), span);
                }
                TokenKind::Punct(Punct::Dec) => {
                    self.bump();
                    let span = self.since(start);
                    e = self.push_expr(Expr::Unary(UnaryOp::PostDec, e), span);
                }
                _ => return Ok(e),
            }
        }
    }

    /// The arguments of a call after its `(`, through the `)`. `f()` and `f(void)` have
    /// none.
    fn call_args(&mut self) -> PResult<Vec<crate::ast::ExprId>> {
        let mut args = Vec::new();
        if self.eat_punct(Punct::RParen) {
            return Ok(args);
        }
        if self.is_kw(Keyword::Void) && self.nth(1).kind == TokenKind::Punct(Punct::RParen) {
            self.bump();
            self.bump();
            return Ok(args);
        }
        loop {
            args.push(self.assignment()?);
            if self.eat_punct(Punct::RParen) {
                return Ok(args);
            }
            if !self.eat_punct(Punct::Comma) {
                return Err(self.unexpected("`,` or `)` in argument list"));
            }
        }
    }

    fn primary(&mut self) -> PResult<ExprId> {
        let t = self.tok();
        match t.kind {
            TokenKind::Ident(sym) => {
                self.bump();
                let name = self.ident(sym, t.span);
                if self.scopes.is_type(sym) {
                    let kind = TypeKind::Named(name);
                    return self.constructor(kind, t.span);
                }
                if self.eat_punct(Punct::LParen) {
                    let args = self.call_args()?;
                    let span = self.since(t.span);
                    return Ok(self.push_expr(Expr::Call(Callee::Name(name), args), span));
                }
                let n = name.name;
                Ok(self.push_expr(Expr::Ident(n), t.span))
            }
            TokenKind::IntLit(v) => {
                self.bump();
                Ok(self.push_expr(Expr::IntLit(v), t.span))
            }
            TokenKind::FloatLit(v) => {
                self.bump();
                Ok(self.push_expr(Expr::FloatLit(v), t.span))
            }
            TokenKind::BoolLit(b) => {
                self.bump();
                Ok(self.push_expr(Expr::BoolLit(b), t.span))
            }
            TokenKind::Punct(Punct::LParen) => {
                self.bump();
                let e = self.expression()?;
                self.expect(Punct::RParen, "to close the parenthesis")?;
                Ok(e)
            }
            TokenKind::Keyword(k) => match basic_type(k) {
                Some(kind) => {
                    self.bump();
                    self.constructor(kind, t.span)
                }
                None => Err(self.unexpected("an expression")),
            },
            _ => Err(self.unexpected("an expression")),
        }
    }

    /// A constructor call after its type name: `T(args)`, or in 1.20 `T[n](args)` and
    /// `T[](args)`. A struct constructor without array is a call by name.
    fn constructor(&mut self, kind: TypeKind, start: Span) -> PResult<ExprId> {
        let mut array = None;
        if self.is_punct(Punct::LBracket) {
            let open = self.bump().span;
            array = Some(self.array_size(open)?);
            let span = self.since(open);
            self.gate_120(span, "array constructors");
        }
        if !self.eat_punct(Punct::LParen) {
            let what = match &kind {
                TypeKind::Named(n) => format!("`(` after type name `{}` (a constructor)", n.name),
                _ => "`(` after a type name (a constructor)".to_owned(),
            };
            return Err(self.unexpected(&what));
        }
        let args = self.call_args()?;
        let span = self.since(start);
        let callee = match (kind, array) {
            (TypeKind::Named(n), None) => Callee::Name(n),
            (kind, array) => Callee::Type(TypeSpec {
                kind,
                array,
                span: start,
            }),
        };
        Ok(self.push_expr(Expr::Call(callee, args), span))
    }

    /// The rest of `[` ... `]` after the `[`: empty (unsized) or a constant expression.
    pub(super) fn array_size(&mut self, open: Span) -> PResult<ArraySpec> {
        if self.is_punct(Punct::RBracket) {
            let close = self.bump().span;
            return Ok(ArraySpec::Unsized(open.to(close)));
        }
        let e = self.conditional()?;
        self.expect(Punct::RBracket, "after array size")?;
        Ok(ArraySpec::Sized(e))
    }
}
