//! Statements (GLSL 1.20 section 6 and chapter 9).

use super::decl::Declared;
use super::{PResult, Parser, Reported};
use crate::ast::{Condition, Stmt, StmtKind};
use crate::diag::Span;
use crate::lex::{Keyword, TokenKind};
use crate::pp::Punct;

impl Parser<'_> {
    /// Statements up to and including the `}` that closes the current block (whose `{` has
    /// been consumed); returns them and the span of the `}`. Errors inside are recovered
    /// from statement by statement. `function_body` says the block is a function's body.
    pub(super) fn block_body(&mut self, function_body: bool) -> PResult<(Vec<Stmt>, Span)> {
        let mut stmts = Vec::new();
        loop {
            match self.kind() {
                TokenKind::Punct(Punct::RBrace) => {
                    if function_body {
                        // A `#pragma` right after the closing brace is outside the function.
                        self.in_function = false;
                    }
                    let end = self.bump().span;
                    return Ok((stmts, end));
                }
                TokenKind::Eof => return Err(self.unexpected("`}` to close the block")),
                _ => {}
            }
            match self.statement() {
                Ok(s) => stmts.push(s),
                Err(Reported) => {
                    if self.aborted {
                        return Err(Reported);
                    }
                    self.recover_stmt();
                }
            }
        }
    }

    /// One statement, counted against the nesting limit.
    pub(super) fn statement(&mut self) -> PResult<Stmt> {
        self.enter()?;
        let r = self.statement_inner();
        self.leave();
        r
    }

    /// A statement in a scope of its own (the branches of `if`, loop bodies).
    fn scoped_statement(&mut self) -> PResult<Stmt> {
        self.scopes.push();
        let r = self.statement();
        self.scopes.pop();
        r
    }

    fn statement_inner(&mut self) -> PResult<Stmt> {
        use Keyword as K;
        let start = self.span();
        let kind = match self.kind() {
            TokenKind::Punct(Punct::LBrace) => {
                self.bump();
                self.scopes.push();
                let body = self.block_body(false);
                self.scopes.pop();
                StmtKind::Compound(body?.0)
            }
            TokenKind::Punct(Punct::Semicolon) => {
                self.bump();
                StmtKind::Empty
            }
            TokenKind::Keyword(K::If) => {
                self.bump();
                self.expect(Punct::LParen, "after `if`")?;
                let cond = self.expression()?;
                self.expect(Punct::RParen, "after the `if` condition")?;
                let then_ = Box::new(self.scoped_statement()?);
                let else_ = if self.eat_kw(K::Else) {
                    Some(Box::new(self.scoped_statement()?))
                } else {
                    None
                };
                StmtKind::If { cond, then_, else_ }
            }
            TokenKind::Keyword(K::While) => {
                self.bump();
                self.expect(Punct::LParen, "after `while`")?;
                self.scopes.push();
                let r = self.while_rest();
                self.scopes.pop();
                r?
            }
            TokenKind::Keyword(K::Do) => {
                self.bump();
                let body = Box::new(self.scoped_statement()?);
                if !self.eat_kw(K::While) {
                    return Err(self.unexpected("`while` after the body of `do`"));
                }
                self.expect(Punct::LParen, "after `while`")?;
                let cond = self.expression()?;
                self.expect(Punct::RParen, "after the loop condition")?;
                self.expect(Punct::Semicolon, "after `do ... while (...)`")?;
                StmtKind::DoWhile { body, cond }
            }
            TokenKind::Keyword(K::For) => {
                self.bump();
                self.expect(Punct::LParen, "after `for`")?;
                self.scopes.push();
                let r = self.for_rest();
                self.scopes.pop();
                r?
            }
            TokenKind::Keyword(k @ (K::Break | K::Continue | K::Discard)) => {
                self.bump();
                self.expect(Punct::Semicolon, &format!("after `{}`", k.as_str()))?;
                match k {
                    K::Break => StmtKind::Break,
                    K::Continue => StmtKind::Continue,
                    _ => StmtKind::Discard,
                }
            }
            TokenKind::Keyword(K::Return) => {
                self.bump();
                let value = if self.is_punct(Punct::Semicolon) {
                    None
                } else {
                    Some(self.expression()?)
                };
                self.expect(Punct::Semicolon, "after the return value")?;
                StmtKind::Return(value)
            }
            TokenKind::Reserved(sym) if self.name_of(sym) == "precision" => {
                StmtKind::Decl(self.precision_statement())
            }
            TokenKind::Reserved(_) if !self.is_precision_qualifier() => {
                // Reported by the lexer.
                return Err(Reported);
            }
            _ if self.starts_declaration() => match self.declaration(false)? {
                Declared::Decl(d) => StmtKind::Decl(d),
                // A function inside a function: reported by `declaration`.
                Declared::Function(_) | Declared::Prototype(_) => StmtKind::Empty,
            },
            _ => {
                let e = self.expression()?;
                self.expect(Punct::Semicolon, "after the expression")?;
                StmtKind::Expr(e)
            }
        };
        Ok(Stmt {
            kind,
            span: self.since(start),
        })
    }

    /// `while (` has been read.
    fn while_rest(&mut self) -> PResult<StmtKind> {
        let cond = self.condition()?;
        self.expect(Punct::RParen, "after the loop condition")?;
        let body = Box::new(self.statement()?);
        Ok(StmtKind::While { cond, body })
    }

    /// `for (` has been read.
    fn for_rest(&mut self) -> PResult<StmtKind> {
        let init_start = self.span();
        let init = if self.is_punct(Punct::Semicolon) {
            self.bump();
            StmtKind::Empty
        } else if self.starts_declaration() {
            match self.declaration(false)? {
                Declared::Decl(d) => StmtKind::Decl(d),
                Declared::Function(_) | Declared::Prototype(_) => StmtKind::Empty,
            }
        } else {
            let e = self.expression()?;
            self.expect(Punct::Semicolon, "after the loop initializer")?;
            StmtKind::Expr(e)
        };
        let init = Box::new(Stmt {
            kind: init,
            span: self.since(init_start),
        });
        let cond = if self.is_punct(Punct::Semicolon) {
            None
        } else {
            Some(self.condition()?)
        };
        self.expect(Punct::Semicolon, "after the loop condition")?;
        let step = if self.is_punct(Punct::RParen) {
            None
        } else {
            Some(self.expression()?)
        };
        self.expect(Punct::RParen, "after the loop header")?;
        let body = Box::new(self.statement()?);
        Ok(StmtKind::For {
            init,
            cond,
            step,
            body,
        })
    }

    /// A loop condition: an expression or `type name = initializer`.
    fn condition(&mut self) -> PResult<Condition> {
        if !self.starts_declaration() {
            return Ok(Condition::Expr(self.expression()?));
        }
        let ty = self.full_type(Some("in a condition"))?;
        let TokenKind::Ident(sym) = self.kind() else {
            return Err(self.unexpected("a variable name in the condition"));
        };
        let t = self.bump();
        let name = self.ident(sym, t.span);
        self.expect(
            Punct::Assign,
            "after the variable declared in a condition (it must be initialized)",
        )?;
        let init = self.assignment()?;
        self.scopes.declare(sym, false);
        Ok(Condition::Decl { ty, name, init })
    }
}
