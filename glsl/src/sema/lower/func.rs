//! Lowering of function bodies: the instruction builder ([`FnLower`], which is the IR
//! implementation of [`Emit`]), statements, expressions, short circuits and calls.
//! Storage access (places, loads and stores) is in `place.rs`.

use super::place::UniformCursor;
use super::{SamplerRef, StageCx};
use crate::ast::ParamDir;
use crate::builtins::functions::{Func, Overload};
use crate::builtins::lower as bl;
use crate::diag::Span;
use crate::ir::{
    self, Arena, BinOp, Block, FuncId, Function, Index, LocalId, Op, ScalarType, Stmt, UnOp,
    ValueId, VarDecl, VarRef,
};
use crate::sema::emit::{Emit, TexLodArg, TexRequest};
use crate::sema::hir::{self, Cond, Cv, ExprId, ExprKind, FnId, Hir, LoopKind, VarId, VarKind};
use crate::sema::ops;
use crate::types::{Scalar, Type};
use crate::uniform_state::{StateField, StateVar};
use std::collections::HashMap;

/// The builder of one IR function.
pub(super) struct FnLower<'c, 'a, 'u> {
    pub cx: &'c mut StageCx<'a, 'u>,
    /// The shader whose HIR is being lowered (main's prologue runs the global initialisers
    /// of every shader of the stage).
    pub shader: usize,
    pub f: Function,
    blocks: Vec<Vec<Stmt>>,
    locals: HashMap<(usize, VarId), LocalId>,
    /// Parameters of this instance that hold samplers, bound to the uniforms passed.
    pub bindings: HashMap<VarId, UniformCursor>,
    /// The local holding the return value, and its type.
    ret: Option<(LocalId, Type)>,
}

/// The result type of a unary IR operation.
fn unop_type(op: UnOp) -> ir::Type {
    use UnOp::*;
    match op {
        INeg | IAbs | ISign | FToI | BToI => ir::Type::I,
        Not | FToB | IToB => ir::Type::B,
        _ => ir::Type::F,
    }
}

/// The result type of a binary IR operation.
fn binop_type(op: BinOp) -> ir::Type {
    use BinOp::*;
    match op {
        FAdd | FSub | FMul | FDiv | FMod | FMin | FMax | Pow | Atan2 => ir::Type::F,
        IAdd | ISub | IMul | IDiv | IRem | IMin | IMax => ir::Type::I,
        _ => ir::Type::B,
    }
}

/// Lowers `main`, preceded by the initialisers of the globals of every shader of the stage
/// (shader order, then declaration order).
pub(super) fn lower_main(cx: &mut StageCx<'_, '_>) -> FuncId {
    let plan = cx.plan;
    let (shader, f) = plan.main;
    let id = cx.module.functions.push(empty_function("main()"));
    let mut l = FnLower::new(cx, shader, "main()".into());
    for (k, hir) in plan.shaders.iter().enumerate() {
        for &v in &hir.globals {
            let var = hir.var(v);
            if let (VarKind::Global, Some(init)) = (var.kind, var.init) {
                l.shader = k;
                let ty = var.ty.clone();
                let vals = l.rvalue(init);
                let place = l.var_place(v, ty.clone());
                l.write(&place, vals);
            }
        }
    }
    l.shader = shader;
    if let Some(body) = &plan.shaders[shader].func(f).body {
        l.stmts(body);
    }
    let func = l.finish();
    cx.module.functions[id] = func;
    id
}

fn empty_function(name: &str) -> Function {
    Function {
        name: name.to_string(),
        params: Vec::new(),
        outs: Vec::new(),
        locals: Arena::new(),
        insts: Default::default(),
        body: Block::default(),
    }
}

/// Lowers user function `f` of shader `shader`, with its sampler-holding parameters bound to
/// the uniforms `bindings` (in parameter order).
pub(super) fn lower_function(
    cx: &mut StageCx<'_, '_>,
    shader: usize,
    f: FnId,
    bindings: &[UniformCursor],
) -> Function {
    let hir = cx.plan.shaders[shader];
    let func = hir.func(f);
    let mut l = FnLower::new(cx, shader, func.mangled.clone());
    let mut samplers = bindings.iter();
    let mut outs = Vec::new();
    if func.ret != Type::Void {
        let n = hir.types.slots(&func.ret).unwrap_or(0);
        let local = l.temp("return value", n);
        l.ret = Some((local, func.ret.clone()));
        for (i, s) in hir.types.leaf_scalars(&func.ret).into_iter().enumerate() {
            outs.push((local, i as u32, s));
        }
    }
    for &p in &func.params {
        let var = hir.var(p);
        let dir = match var.kind {
            VarKind::Param { dir, .. } => dir,
            _ => ParamDir::In,
        };
        if var.ty.contains_sampler(&hir.types) {
            if let Some(b) = samplers.next() {
                l.bindings.insert(p, b.clone());
            }
            if only_samplers(&hir.types, &var.ty) {
                continue;
            }
        }
        let local = l.local(shader, p);
        let scalars = hir.types.leaf_scalars(&var.ty);
        if dir != ParamDir::Out {
            for (i, &s) in scalars.iter().enumerate() {
                let param = l.f.params.len() as u32;
                l.f.params.push(s);
                let v = l.inst(Op::Param(param), ir::Type::Scalar(s));
                l.push(Stmt::Store {
                    var: VarRef::Local(local),
                    index: Index::Const(i as u32),
                    value: v,
                });
            }
        }
        if dir != ParamDir::In {
            for (i, &s) in scalars.iter().enumerate() {
                outs.push((local, i as u32, s));
            }
        }
    }
    if let Some(body) = &func.body {
        l.stmts(body);
    }
    let mut function = l.finish();
    function.outs = outs;
    function
}

/// Whether every slot of `ty` is a sampler (such parameters pass no values).
fn only_samplers(types: &crate::types::Types, ty: &Type) -> bool {
    match ty {
        Type::Sampler(_) => true,
        Type::Array(e, _) => only_samplers(types, e),
        Type::Struct(id) => types
            .get(*id)
            .fields
            .iter()
            .all(|f| only_samplers(types, &f.ty)),
        _ => false,
    }
}

impl<'c, 'a, 'u> FnLower<'c, 'a, 'u> {
    fn new(cx: &'c mut StageCx<'a, 'u>, shader: usize, name: String) -> Self {
        let mut f = empty_function(&name);
        f.name = name;
        FnLower {
            cx,
            shader,
            f,
            blocks: vec![Vec::new()],
            locals: HashMap::new(),
            bindings: HashMap::new(),
            ret: None,
        }
    }

    fn finish(mut self) -> Function {
        self.f.body = Block(self.blocks.pop().unwrap_or_default());
        self.f
    }

    /// The HIR of the current shader.
    pub fn hir(&self) -> &'a Hir {
        let plan: &'a super::StagePlan<'a> = self.cx.plan;
        plan.shaders[self.shader]
    }

    pub fn push(&mut self, s: Stmt) {
        if let Some(b) = self.blocks.last_mut() {
            b.push(s);
        }
    }

    /// Appends an instruction to the current block.
    pub fn inst(&mut self, op: Op, ty: ir::Type) -> ValueId {
        let id = self.f.insts.push(ir::Inst { op, ty });
        self.push(Stmt::Inst(id));
        id
    }

    /// The statements `body` appends, as a block.
    pub fn block(&mut self, body: impl FnOnce(&mut Self)) -> Block {
        self.blocks.push(Vec::new());
        body(self);
        Block(self.blocks.pop().unwrap_or_default())
    }

    pub fn unsupported(&mut self, span: Span, msg: impl Into<String>) {
        self.cx.unsupported(span, msg);
    }

    /// A fresh local of `n` slots.
    pub fn temp(&mut self, name: &str, n: u32) -> LocalId {
        self.f.locals.push(VarDecl {
            name: name.to_string(),
            len: n.max(1),
            kind: ir::VarKind::Plain,
        })
    }

    /// The IR local of GLSL local `v` of shader `shader`.
    pub fn local(&mut self, shader: usize, v: VarId) -> LocalId {
        if let Some(&l) = self.locals.get(&(shader, v)) {
            return l;
        }
        let hir = self.cx.plan.shaders[shader];
        let var = hir.var(v);
        let n = hir.types.slots(&var.ty).unwrap_or(1);
        let l = self.temp(&var.name, n);
        self.locals.insert((shader, v), l);
        l
    }

    pub fn constant(&mut self, c: Cv) -> ValueId {
        match c {
            Cv::F(x) => self.float(x),
            Cv::I(i) => self.int(i),
            Cv::B(b) => self.boolean(b),
        }
    }

    /// Zero of every slot of `ty`.
    pub fn zeros(&mut self, ty: &Type) -> Vec<ValueId> {
        let leaves = self.hir().types.leaf_scalars(ty);
        leaves
            .into_iter()
            .map(|s| match s {
                ScalarType::Float => self.float(0.0),
                ScalarType::Int => self.int(0),
                ScalarType::Bool => self.boolean(false),
            })
            .collect()
    }

    /// Loads slots `from..from + leaves.len()` of local `local` with the given types.
    fn load_local(&mut self, local: LocalId, from: u32, leaves: &[ScalarType]) -> Vec<ValueId> {
        leaves
            .iter()
            .enumerate()
            .map(|(i, &s)| {
                self.inst(
                    Op::Load {
                        var: VarRef::Local(local),
                        index: Index::Const(from + i as u32),
                    },
                    ir::Type::Scalar(s),
                )
            })
            .collect()
    }

    pub fn store_all(&mut self, var: VarRef, vals: &[ValueId]) {
        for (i, &v) in vals.iter().enumerate() {
            self.push(Stmt::Store {
                var,
                index: Index::Const(i as u32),
                value: v,
            });
        }
    }

    // ----- statements -----

    fn stmts(&mut self, stmts: &[hir::Stmt]) {
        for s in stmts {
            self.stmt(s);
        }
    }

    fn stmt(&mut self, s: &hir::Stmt) {
        match s {
            hir::Stmt::Decl(v, init) => {
                let l = self.local(self.shader, *v);
                if let Some(i) = init {
                    let vals = self.rvalue(*i);
                    self.store_all(VarRef::Local(l), &vals);
                }
            }
            hir::Stmt::Expr(e) => {
                self.rvalue(*e);
            }
            hir::Stmt::Block(b) => self.stmts(b),
            hir::Stmt::If(c, t, e) => {
                // A constant condition keeps only the branch taken, so that calls in dead
                // branches need no definition (piglit glsl-const-folding-01; Mesa folds them).
                if let Some([Cv::B(b)]) = self.hir().expr(*c).value.as_deref() {
                    self.stmts(if *b { t } else { e });
                    return;
                }
                let cond = self.scalar(*c);
                let then_ = self.block(|l| l.stmts(t));
                let else_ = self.block(|l| l.stmts(e));
                self.push(Stmt::If { cond, then_, else_ });
            }
            hir::Stmt::Loop(lp) => self.lower_loop(lp),
            hir::Stmt::Break => self.push(Stmt::Break),
            hir::Stmt::Continue => self.push(Stmt::Continue),
            hir::Stmt::Discard => self.push(Stmt::Discard),
            hir::Stmt::Return(e) => {
                if let (Some(e), Some((local, _))) = (e, self.ret.clone()) {
                    let vals = self.rvalue(*e);
                    self.store_all(VarRef::Local(local), &vals);
                }
                self.push(Stmt::Return);
            }
        }
    }

    fn condition(&mut self, c: &Cond) -> ValueId {
        match c {
            Cond::Expr(e) => self.scalar(*e),
            Cond::Decl(v, init) => {
                let vals = self.rvalue(*init);
                let l = self.local(self.shader, *v);
                self.store_all(VarRef::Local(l), &vals);
                self.inst(
                    Op::Load {
                        var: VarRef::Local(l),
                        index: Index::Const(0),
                    },
                    ir::Type::B,
                )
            }
        }
    }

    /// `if (!c) break;`
    fn break_unless(&mut self, c: ValueId) {
        self.push(Stmt::If {
            cond: c,
            then_: Block::default(),
            else_: Block(vec![Stmt::Break]),
        });
    }

    fn lower_loop(&mut self, lp: &hir::Loop) {
        self.stmts(&lp.init);
        match lp.kind {
            LoopKind::While | LoopKind::For => {
                let body = self.block(|l| {
                    if let Some(c) = &lp.cond {
                        let c = l.condition(c);
                        l.break_unless(c);
                    }
                    l.stmts(&lp.body);
                });
                let continuing = self.block(|l| {
                    if let Some(st) = lp.step {
                        l.rvalue(st);
                    }
                });
                self.push(Stmt::Loop { body, continuing });
            }
            LoopKind::DoWhile => {
                // `continuing` may not break, so the condition is evaluated there into a
                // flag that the top of the next iteration tests; `continue` lands there too.
                let flag = self.temp("do-while exit", 1);
                let f = self.boolean(false);
                self.push(Stmt::Store {
                    var: VarRef::Local(flag),
                    index: Index::Const(0),
                    value: f,
                });
                let body = self.block(|l| {
                    let done = l.inst(
                        Op::Load {
                            var: VarRef::Local(flag),
                            index: Index::Const(0),
                        },
                        ir::Type::B,
                    );
                    l.push(Stmt::If {
                        cond: done,
                        then_: Block(vec![Stmt::Break]),
                        else_: Block::default(),
                    });
                    l.stmts(&lp.body);
                });
                let continuing = self.block(|l| {
                    let c = match &lp.cond {
                        Some(c) => l.condition(c),
                        None => l.boolean(true),
                    };
                    let exit = l.unary(UnOp::Not, c);
                    l.push(Stmt::Store {
                        var: VarRef::Local(flag),
                        index: Index::Const(0),
                        value: exit,
                    });
                });
                self.push(Stmt::Loop { body, continuing });
            }
        }
    }

    // ----- expressions -----

    /// Whether evaluating `e` has no side effects and no expensive operation (calls of user
    /// functions, texture lookups), so that both sides of `?:`/`&&`/`||` may be evaluated.
    fn cheap(&self, e: ExprId) -> bool {
        let hir = self.hir();
        let mut stack = vec![e];
        while let Some(e) = stack.pop() {
            let x = hir.expr(e);
            if x.value.is_some() {
                continue;
            }
            match &x.kind {
                ExprKind::Const | ExprKind::Var(_) => {}
                ExprKind::Assign(..) | ExprKind::IncDec { .. } | ExprKind::Call(..) => {
                    return false
                }
                ExprKind::Builtin(o, args) => {
                    if matches!(o.func, Func::Texture(_) | Func::Noise) {
                        return false;
                    }
                    stack.extend(args);
                }
                ExprKind::Index(a, b) | ExprKind::Binary(_, a, b) | ExprKind::Comma(a, b) => {
                    stack.push(*a);
                    stack.push(*b);
                }
                ExprKind::Field(a, _)
                | ExprKind::Swizzle(a, _)
                | ExprKind::Unary(_, a)
                | ExprKind::Convert(a) => stack.push(*a),
                ExprKind::Ternary(a, b, c) => stack.extend([*a, *b, *c]),
                ExprKind::Construct(args) => stack.extend(args),
            }
        }
        true
    }

    /// The flat scalars of `e`'s value. Always `slots(type)` values: should a construct be
    /// unsupported, it is reported and zeros stand in, so the rest still lowers.
    pub fn rvalue(&mut self, e: ExprId) -> Vec<ValueId> {
        let hir = self.hir();
        let x = hir.expr(e);
        let vals = match &x.value {
            Some(v) => v.iter().map(|&c| self.constant(c)).collect(),
            None => self.rvalue_inner(e),
        };
        let n = hir.types.slots(&x.ty).unwrap_or(0) as usize;
        if vals.len() == n || x.ty == Type::Void {
            return vals;
        }
        self.unsupported(
            x.span,
            "internal error: expression lowered to the wrong number of components",
        );
        self.zeros(&x.ty)
    }

    /// The value of a scalar expression (a condition, an index).
    pub fn scalar(&mut self, e: ExprId) -> ValueId {
        match self.rvalue(e).first() {
            Some(&v) => v,
            None => {
                let span = self.hir().expr(e).span;
                self.unsupported(span, "internal error: a scalar expression has no value");
                self.boolean(false)
            }
        }
    }

    fn rvalue_inner(&mut self, e: ExprId) -> Vec<ValueId> {
        let hir = self.hir();
        let x = hir.expr(e);
        let ty = |h: ExprId| &hir.expr(h).ty;
        match &x.kind {
            ExprKind::Const => self.zeros(&x.ty),
            ExprKind::Var(_)
            | ExprKind::Index(..)
            | ExprKind::Field(..)
            | ExprKind::Swizzle(..) => {
                let p = self.place(e);
                self.read(&p)
            }
            ExprKind::Unary(op, a) => {
                let v = self.rvalue(*a);
                ops::unary(self, *op, ty(*a), &v)
            }
            ExprKind::Binary(op @ (hir::BinOp::And | hir::BinOp::Or), a, b) if !self.cheap(*b) => {
                let l = self.scalar(*a);
                let tmp = self.temp("short circuit", 1);
                self.push(Stmt::Store {
                    var: VarRef::Local(tmp),
                    index: Index::Const(0),
                    value: l,
                });
                let rhs = self.block(|s| {
                    let r = s.scalar(*b);
                    s.push(Stmt::Store {
                        var: VarRef::Local(tmp),
                        index: Index::Const(0),
                        value: r,
                    });
                });
                let (then_, else_) = if *op == hir::BinOp::And {
                    (rhs, Block::default())
                } else {
                    (Block::default(), rhs)
                };
                self.push(Stmt::If {
                    cond: l,
                    then_,
                    else_,
                });
                self.load_local(tmp, 0, &[ScalarType::Bool])
            }
            ExprKind::Binary(op, a, b) => {
                let va = self.rvalue(*a);
                let vb = self.rvalue(*b);
                ops::binary(self, &hir.types, *op, ty(*a), &va, ty(*b), &vb)
            }
            ExprKind::Assign(op, l, r) => {
                let p = self.place(*l);
                let lt = ty(*l);
                let new = match op {
                    None => self.rvalue(*r),
                    Some(op) => {
                        let old = self.read(&p);
                        let rv = self.rvalue(*r);
                        ops::binary(self, &hir.types, *op, lt, &old, ty(*r), &rv)
                    }
                };
                self.write(&p, new.clone());
                new
            }
            ExprKind::IncDec { inc, post, operand } => {
                let p = self.place(*operand);
                let t = ty(*operand);
                let old = self.read(&p);
                let (one, op) = match (t.scalar(), inc) {
                    (Some(Scalar::Int), true) => (self.int(1), BinOp::IAdd),
                    (Some(Scalar::Int), false) => (self.int(1), BinOp::ISub),
                    (_, true) => (self.float(1.0), BinOp::FAdd),
                    (_, false) => (self.float(1.0), BinOp::FSub),
                };
                let new = ops::componentwise(self, op, &old, &[one]);
                self.write(&p, new.clone());
                if *post {
                    old
                } else {
                    new
                }
            }
            ExprKind::Ternary(c, a, b) => {
                let cond = self.scalar(*c);
                if self.cheap(*a) && self.cheap(*b) {
                    let va = self.rvalue(*a);
                    let vb = self.rvalue(*b);
                    va.into_iter()
                        .zip(vb)
                        .map(|(x, y)| self.select(cond, x, y))
                        .collect()
                } else {
                    let leaves = hir.types.leaf_scalars(&x.ty);
                    let tmp = self.temp("?: result", leaves.len() as u32);
                    let then_ = self.block(|l| {
                        let v = l.rvalue(*a);
                        l.store_all(VarRef::Local(tmp), &v);
                    });
                    let else_ = self.block(|l| {
                        let v = l.rvalue(*b);
                        l.store_all(VarRef::Local(tmp), &v);
                    });
                    self.push(Stmt::If { cond, then_, else_ });
                    self.load_local(tmp, 0, &leaves)
                }
            }
            ExprKind::Comma(a, b) => {
                self.rvalue(*a);
                self.rvalue(*b)
            }
            ExprKind::Call(f, args) => self.call(*f, args, x.span),
            ExprKind::Builtin(o, args) => self.builtin(o, args, x.span),
            ExprKind::Construct(args) => {
                let vals: Vec<(&Type, Vec<ValueId>)> =
                    args.iter().map(|&a| (ty(a), self.rvalue(a))).collect();
                ops::construct(self, &x.ty, &vals)
            }
            ExprKind::Convert(a) => {
                let v = self.rvalue(*a);
                v.into_iter().map(|x| self.unary(UnOp::IToF, x)).collect()
            }
        }
    }

    fn builtin(&mut self, o: &Overload, args: &[ExprId], span: Span) -> Vec<ValueId> {
        let hir = self.hir();
        let mut sampler = None;
        let mut vals = Vec::with_capacity(args.len());
        for &a in args {
            if let Type::Sampler(_) = hir.expr(a).ty {
                sampler = self.sampler_ref(a);
                vals.push(Vec::new());
            } else {
                vals.push(self.rvalue(a));
            }
        }
        if matches!(o.func, Func::Texture(_)) && sampler.is_none() {
            self.unsupported(span, "this sampler expression is not supported");
            return self.zeros(&o.ret);
        }
        let refs: Vec<bl::Arg<'_, ValueId>> = args
            .iter()
            .zip(&vals)
            .map(|(&a, v)| (&hir.expr(a).ty, v.as_slice()))
            .collect();
        bl::call(self, o, &refs, sampler)
    }

    /// A call of a user function: arguments evaluated left to right (`out` arguments as
    /// l-values), the callee's outs copied back into the arguments after the call, in order.
    fn call(&mut self, f: FnId, args: &[ExprId], span: Span) -> Vec<ValueId> {
        let hir = self.hir();
        let func = hir.func(f);
        let target = if func.body.is_some() {
            Some((self.shader, f))
        } else {
            self.cx.plan.defs.get(&func.mangled).copied()
        };
        let Some((ts, tf)) = target else {
            self.unsupported(
                span,
                format!("internal error: `{}' has no definition", func.name),
            );
            return self.zeros(&func.ret);
        };
        let mut ins = Vec::new();
        let mut writebacks = Vec::new();
        let mut bindings = Vec::new();
        for (&a, &p) in args.iter().zip(&func.params) {
            let var = hir.var(p);
            let dir = match var.kind {
                VarKind::Param { dir, .. } => dir,
                _ => ParamDir::In,
            };
            if var.ty.contains_sampler(&hir.types) {
                match self.uniform_cursor(a) {
                    Some((c, _)) if c.is_static() => bindings.push(c),
                    _ => {
                        self.unsupported(
                            span,
                            "passing a sampler indexed with a variable to a function is not supported",
                        );
                        return self.zeros(&func.ret);
                    }
                }
                if only_samplers(&hir.types, &var.ty) {
                    continue;
                }
            }
            let at = hir.expr(a).ty.clone();
            match dir {
                ParamDir::In => ins.extend(self.rvalue(a)),
                ParamDir::Out => writebacks.push((self.place(a), var.ty.clone(), at)),
                ParamDir::InOut => {
                    let p = self.place(a);
                    ins.extend(self.read(&p));
                    writebacks.push((p, var.ty.clone(), at));
                }
            }
        }
        let callee = self.cx.instance(ts, tf, bindings);
        let ret_leaves = hir.types.leaf_scalars(&func.ret);
        let total: u32 = ret_leaves.len() as u32
            + writebacks
                .iter()
                .map(|(_, t, _)| hir.types.slots(t).unwrap_or(0))
                .sum::<u32>();
        let tmp = self.temp("call results", total);
        let outs = (0..total).map(|i| (VarRef::Local(tmp), i)).collect();
        self.push(Stmt::Call {
            func: callee,
            args: ins,
            outs,
        });
        let mut k = ret_leaves.len() as u32;
        for (place, pt, at) in writebacks {
            let leaves = hir.types.leaf_scalars(&pt);
            let mut vals = self.load_local(tmp, k, &leaves);
            k += leaves.len() as u32;
            if pt != at {
                // `out int` into a float l-value (1.20 implicit conversion on copy-out).
                vals = vals
                    .into_iter()
                    .map(|v| self.unary(UnOp::IToF, v))
                    .collect();
            }
            self.write(&place, vals);
        }
        self.load_local(tmp, 0, &ret_leaves)
    }
}

impl Emit for FnLower<'_, '_, '_> {
    type V = ValueId;
    type Sampler = SamplerRef;

    fn float(&mut self, x: f32) -> ValueId {
        self.inst(Op::ConstF(x), ir::Type::F)
    }
    fn int(&mut self, x: i32) -> ValueId {
        self.inst(Op::ConstI(x), ir::Type::I)
    }
    fn boolean(&mut self, x: bool) -> ValueId {
        self.inst(Op::ConstB(x), ir::Type::B)
    }
    fn unary(&mut self, op: UnOp, a: ValueId) -> ValueId {
        self.inst(Op::Unary(op, a), unop_type(op))
    }
    fn binary(&mut self, op: BinOp, a: ValueId, b: ValueId) -> ValueId {
        self.inst(Op::Binary(op, a, b), binop_type(op))
    }
    fn select(&mut self, c: ValueId, a: ValueId, b: ValueId) -> ValueId {
        let ty = self.f.insts.get(a).map_or(ir::Type::F, |i| i.ty);
        self.inst(Op::Select(c, a, b), ty)
    }
    fn texture(&mut self, req: TexRequest<ValueId, SamplerRef>) -> [ValueId; 4] {
        let lod = match req.lod {
            TexLodArg::Implicit => ir::TexLod::Implicit,
            TexLodArg::Bias(b) => ir::TexLod::Bias(b),
            TexLodArg::Explicit(l) => ir::TexLod::Explicit(l),
            TexLodArg::Grad(x, y) => ir::TexLod::Grad(x, y),
        };
        let lookup = |l: &mut Self, sampler: u32| -> [ValueId; 4] {
            let t = ir::Texture {
                sampler,
                dim: req.dim,
                coords: req.coords.clone(),
                shadow_ref: req.shadow_ref,
                lod,
            };
            let v = l.inst(Op::Texture(Box::new(t)), ir::Type::Vec4);
            [0u8, 1, 2, 3].map(|c| l.inst(Op::Extract(v, c), ir::Type::F))
        };
        match req.sampler {
            SamplerRef::Static(s) => lookup(self, s),
            SamplerRef::Dynamic { slots, index } => {
                // One lookup per element, then a clamped selection: index <= 0 picks the
                // first, index >= n-1 the last (the IR's robust-access rule).
                let mut acc = lookup(self, slots[0]);
                for (k, &s) in slots.iter().enumerate().skip(1) {
                    let r = lookup(self, s);
                    let kk = self.int(k as i32);
                    let c = self.binary(BinOp::IGe, index, kk);
                    acc = [0, 1, 2, 3].map(|i| self.select(c, r[i], acc[i]));
                }
                acc
            }
        }
    }
    fn noise(&mut self, comp: u8, args: &[ValueId]) -> ValueId {
        self.inst(
            Op::Noise {
                comp,
                args: args.to_vec(),
            },
            ir::Type::F,
        )
    }
    fn ftransform_operands(&mut self) -> (Vec<ValueId>, Vec<ValueId>) {
        let mvp = StateField {
            var: StateVar::ModelViewProjectionMatrix,
            element: 0,
            field: 0,
        };
        let entry = self.cx.uniforms.state(mvp, false);
        let m = (0..16)
            .map(|i| {
                self.inst(
                    Op::Uniform {
                        entry,
                        index: Index::Const(i),
                    },
                    ir::Type::F,
                )
            })
            .collect();
        let first = self.cx.builtin_attribute("gl_Vertex");
        let v = (0..4)
            .map(|i| self.inst(Op::Input(first + i), ir::Type::F))
            .collect();
        (m, v)
    }
}
