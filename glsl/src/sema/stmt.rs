//! Statements: scopes of compound statements and loop bodies, conditions, jumps, returns.

use super::check::Checker;
use super::hir::*;
use crate::ast::{self, StmtKind};
use crate::ir::Stage;
use crate::types::Type;

impl Checker<'_> {
    /// The statements of a block that shares the current scope (a function body).
    pub fn block_stmts(&mut self, stmts: &[ast::Stmt]) -> Vec<Stmt> {
        let mut out = Vec::new();
        for s in stmts {
            self.stmt(s, &mut out);
        }
        out
    }

    /// A sub-statement with its own scope (`if` branches, loop bodies).
    fn scoped(&mut self, s: &ast::Stmt) -> Vec<Stmt> {
        self.push_scope();
        let mut out = Vec::new();
        self.stmt(s, &mut out);
        self.pop_scope();
        out
    }

    fn condition(&mut self, e: ast::ExprId, what: &str) -> ExprId {
        let h = self.expr(e);
        let ty = self.ty(h);
        if !ty.is_error() && *ty != Type::BOOL {
            let span = self.ast.span(e);
            self.error(span, format!("{what} condition must be scalar boolean"));
        }
        h
    }

    fn loop_condition(&mut self, c: &ast::Condition) -> Cond {
        match c {
            ast::Condition::Expr(e) => Cond::Expr(self.condition(*e, "loop")),
            ast::Condition::Decl { ty, name, init } => {
                let t = self.type_spec(&ty.spec);
                let h = self.expr(*init);
                let span = self.ast.span(*init);
                if !t.is_error() && t != Type::BOOL {
                    self.error(name.span, "loop condition must be scalar boolean");
                }
                if ty.storage.is_some() {
                    self.error(ty.span, "a loop condition cannot have storage qualifiers");
                }
                let h = self
                    .coerce(h, &t, span, |c, from, to| {
                        format!(
                            "initializer of type {} cannot be assigned to variable of type {}",
                            c.type_name(from),
                            c.type_name(to)
                        )
                    })
                    .unwrap_or(h);
                let v = self.new_var(&name.name, t, VarKind::Local, name.span);
                self.declare_local(&name.name, v, name.span);
                Cond::Decl(v, h)
            }
        }
    }

    fn stmt(&mut self, s: &ast::Stmt, out: &mut Vec<Stmt>) {
        if !self.enter(s.span) {
            return;
        }
        match &s.kind {
            StmtKind::Decl(d) => out.extend(self.declaration(d, false)),
            StmtKind::Expr(e) => {
                let h = self.expr(*e);
                out.push(Stmt::Expr(h));
            }
            StmtKind::Empty => {}
            StmtKind::Compound(stmts) => {
                self.push_scope();
                let b = self.block_stmts(stmts);
                self.pop_scope();
                out.push(Stmt::Block(b));
            }
            StmtKind::If { cond, then_, else_ } => {
                let c = self.condition(*cond, "if-statement");
                let t = self.scoped(then_);
                let e = else_.as_ref().map(|e| self.scoped(e)).unwrap_or_default();
                out.push(Stmt::If(c, t, e));
            }
            StmtKind::While { cond, body } => {
                self.push_scope();
                let c = self.loop_condition(cond);
                self.loop_depth += 1;
                let b = self.scoped(body);
                self.loop_depth -= 1;
                self.pop_scope();
                out.push(Stmt::Loop(Box::new(Loop {
                    kind: LoopKind::While,
                    init: Vec::new(),
                    cond: Some(c),
                    step: None,
                    body: b,
                })));
            }
            StmtKind::DoWhile { body, cond } => {
                self.loop_depth += 1;
                let b = self.scoped(body);
                self.loop_depth -= 1;
                let c = self.condition(*cond, "loop");
                out.push(Stmt::Loop(Box::new(Loop {
                    kind: LoopKind::DoWhile,
                    init: Vec::new(),
                    cond: Some(Cond::Expr(c)),
                    step: None,
                    body: b,
                })));
            }
            StmtKind::For {
                init,
                cond,
                step,
                body,
            } => {
                // The init statement's names are visible until the end of the loop.
                self.push_scope();
                let mut i = Vec::new();
                self.stmt(init, &mut i);
                let c = cond.as_ref().map(|c| self.loop_condition(c));
                let st = step.map(|e| self.expr(e));
                self.loop_depth += 1;
                let b = self.scoped(body);
                self.loop_depth -= 1;
                self.pop_scope();
                out.push(Stmt::Loop(Box::new(Loop {
                    kind: LoopKind::For,
                    init: i,
                    cond: c,
                    step: st,
                    body: b,
                })));
            }
            StmtKind::Break | StmtKind::Continue => {
                let word = if matches!(s.kind, StmtKind::Break) {
                    "break"
                } else {
                    "continue"
                };
                if self.loop_depth == 0 {
                    self.error(s.span, format!("{word} may only appear in a loop"));
                } else {
                    out.push(if word == "break" {
                        Stmt::Break
                    } else {
                        Stmt::Continue
                    });
                }
            }
            StmtKind::Return(e) => self.return_stmt(*e, s, out),
            StmtKind::Discard => {
                if self.hir.stage != Stage::Fragment {
                    self.error(s.span, "`discard' may only appear in a fragment shader");
                } else {
                    self.hir.discards = true;
                    out.push(Stmt::Discard);
                }
            }
        }
        self.leave();
    }

    fn return_stmt(&mut self, e: Option<ast::ExprId>, s: &ast::Stmt, out: &mut Vec<Stmt>) {
        let h = e.map(|e| self.expr(e));
        let Some(ctx) = self.func.as_mut() else {
            return;
        };
        ctx.has_return = true;
        let ret = ctx.ret.clone();
        let fname = self.hir.func(ctx.id).name.clone();
        match h {
            None => {
                if ret != Type::Void && !ret.is_error() {
                    self.error(
                        s.span,
                        format!("`return' with no value, in function `{fname}' returning non-void"),
                    );
                }
                out.push(Stmt::Return(None));
            }
            Some(h) => {
                let t = self.ty(h).clone();
                if t.is_error() || ret.is_error() {
                    return;
                }
                if ret == Type::Void {
                    self.error(
                        s.span,
                        format!("`return' with a value, in function `{fname}' returning void"),
                    );
                } else if t != ret {
                    let msg = format!(
                        "`return' with wrong type {}, in function `{fname}' returning {}",
                        self.type_name(&t),
                        self.type_name(&ret)
                    );
                    self.error(s.span, msg);
                } else {
                    out.push(Stmt::Return(Some(h)));
                }
            }
        }
    }
}
