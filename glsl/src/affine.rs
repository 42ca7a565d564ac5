//! The proof that a linked program's vertex stage computes `gl_Position` (and
//! `gl_ClipVertex`, when written) as an affine function `M * a + c` of one vertex attribute
//! `a`, with `M` and `c` functions of uniforms and constants only. The engine's culling
//! (`engine/src/cull`) evaluates `M` from the packed uniform block at each draw and tests
//! bounding boxes of `a` in clip space; it may only do so for a proved program.
//!
//! The proof is a symbolic execution of the entry function over the IR: every `Float` value
//! is either an affine form `c + sum_k m_k * input_k` whose coefficients are expression
//! trees over uniform words and constants ([`Node`]), or unknown with the reason why.
//! Arithmetic that keeps affinity is followed (`+`, `-`, negation, multiplication and
//! division by an input-free value, `fma`); everything else that touches an input makes the
//! value unknown, and so does a variable written under control flow or through a dynamic
//! index, or a call that survived inlining. Input-free values that are not products and
//! sums of uniforms (`sin(time)` as a coefficient) are unknown too: the engine evaluates the
//! coefficients in `f64` and only sums, products and quotients are evaluated there.
//!
//! The coefficient trees keep every operation the shader performs, in its order, so that a
//! uniform that is infinite or NaN makes the evaluated matrix non-finite (as the shader's
//! result would be), which the engine treats as "do not cull". The shader rounds to `f32`
//! where the evaluation does not; the engine's tests carry a relative margin for that.
//!
//! Cost: one walk over the entry function's statements, about a microsecond per hundred
//! instructions.

use std::collections::HashMap;
use std::fmt;

use crate::ir::*;
use crate::program::Program;

/// One node of a coefficient expression: a function of the uniform block.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Node {
    /// A constant.
    Const(f32),
    /// Word `w` of the packed uniform block, as a float.
    Word(u32),
    /// `a + b`.
    Add(u32, u32),
    /// `a - b`.
    Sub(u32, u32),
    /// `a * b`.
    Mul(u32, u32),
    /// `a / b`.
    Div(u32, u32),
    /// `-a`.
    Neg(u32),
}

/// A proved affine map `clip = M * a + c` from the components of one attribute.
#[derive(Clone, Debug, PartialEq)]
pub struct AffineMap {
    /// The attribute `a`: an index into [`Program::attributes`].
    pub attribute: usize,
    /// The coefficient expressions; a row entry names one of them.
    pub nodes: Vec<Node>,
    /// Row `r` (output component `r`): the coefficients of attribute components 0..4, then
    /// the constant term; `None` is an exact zero (the output does not use that term).
    pub rows: [[Option<u32>; 5]; 4],
}

impl AffineMap {
    /// The map's coefficients for the uniform block `block`: row `r`, columns 0..4 multiply
    /// the attribute's components, column 4 is the constant. A word outside the block reads
    /// as NaN (the caller then finds a non-finite matrix and does not use it).
    pub fn evaluate(&self, block: &[f32]) -> [[f64; 5]; 4] {
        let mut values = Vec::with_capacity(self.nodes.len());
        for n in &self.nodes {
            let v = |i: &u32| values.get(*i as usize).copied().unwrap_or(f64::NAN);
            let x = match n {
                Node::Const(c) => *c as f64,
                Node::Word(w) => block.get(*w as usize).map_or(f64::NAN, |&f| f as f64),
                Node::Add(a, b) => v(a) + v(b),
                Node::Sub(a, b) => v(a) - v(b),
                Node::Mul(a, b) => v(a) * v(b),
                Node::Div(a, b) => v(a) / v(b),
                Node::Neg(a) => -v(a),
            };
            values.push(x);
        }
        let mut out = [[0.0; 5]; 4];
        for (row, coefs) in out.iter_mut().zip(&self.rows) {
            for (o, c) in row.iter_mut().zip(coefs) {
                if let Some(i) = c {
                    *o = values.get(*i as usize).copied().unwrap_or(f64::NAN);
                }
            }
        }
        out
    }
}

/// What the proof found for a program's vertex stage.
#[derive(Clone, Debug, PartialEq)]
pub struct VertexAffinity {
    /// `gl_Position`, or why it is not an affine function of one attribute.
    pub position: Result<AffineMap, String>,
    /// `gl_ClipVertex` when the program writes it (`None` when it does not).
    pub clip_vertex: Option<Result<AffineMap, String>>,
}

/// Proves (or refutes) that `program`'s vertex stage computes `gl_Position` and
/// `gl_ClipVertex` as affine functions of one attribute; see the module documentation.
pub fn vertex_affinity(program: &Program) -> VertexAffinity {
    let mut run = Run::new(program);
    run.execute();
    let position = run.output_map(program.position_slot, "gl_Position");
    let clip_vertex = program
        .clip_vertex_slot
        .map(|s| run.output_map(s, "gl_ClipVertex"));
    VertexAffinity {
        position,
        clip_vertex,
    }
}

/// A symbolic scalar.
#[derive(Clone, Debug)]
enum Sym {
    /// `c + sum m_k * input_k`, the terms sorted by input slot; `c: None` is an exact zero.
    Affine {
        c: Option<u32>,
        terms: Vec<(u32, u32)>,
    },
    /// Not provably affine, and why.
    Unknown(Why),
}

/// Why a value is not affine (a short phrase completed by the output's name).
#[derive(Clone, Debug)]
struct Why(String);

impl fmt::Display for Why {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.0)
    }
}

fn unknown(why: impl Into<String>) -> Sym {
    Sym::Unknown(Why(why.into()))
}

struct Run<'a> {
    program: &'a Program,
    module: &'a Module,
    nodes: Vec<Node>,
    /// Memoised nodes, so that shared subexpressions stay shared.
    interned: HashMap<NodeKey, u32>,
    values: HashMap<ValueId, Sym>,
    vars: HashMap<(VarRef, u32), Sym>,
    /// Variables written in a way this proof does not follow, with the reason.
    clobbered: HashMap<VarRef, Why>,
    /// Set when `main` can return from inside control flow.
    early_return: bool,
}

/// [`Node`] as a hash key (constants by their bits).
#[derive(Clone, Copy, PartialEq, Eq, Hash)]
enum NodeKey {
    Const(u32),
    Word(u32),
    Bin(u8, u32, u32),
    Neg(u32),
}

impl<'a> Run<'a> {
    fn new(program: &'a Program) -> Self {
        Self {
            program,
            module: &program.vertex,
            nodes: Vec::new(),
            interned: HashMap::new(),
            values: HashMap::new(),
            vars: HashMap::new(),
            clobbered: HashMap::new(),
            early_return: false,
        }
    }

    fn node(&mut self, n: Node) -> u32 {
        let key = match n {
            Node::Const(c) => NodeKey::Const(c.to_bits()),
            Node::Word(w) => NodeKey::Word(w),
            Node::Add(a, b) => NodeKey::Bin(0, a, b),
            Node::Sub(a, b) => NodeKey::Bin(1, a, b),
            Node::Mul(a, b) => NodeKey::Bin(2, a, b),
            Node::Div(a, b) => NodeKey::Bin(3, a, b),
            Node::Neg(a) => NodeKey::Neg(a),
        };
        if let Some(&i) = self.interned.get(&key) {
            return i;
        }
        let i = self.nodes.len() as u32;
        self.nodes.push(n);
        self.interned.insert(key, i);
        i
    }

    fn input_name(&self, slot: u32) -> String {
        self.module
            .inputs
            .get(slot as usize)
            .map_or_else(|| format!("input {slot}"), |i| i.name.clone())
    }

    fn execute(&mut self) {
        let f = self.module.main();
        let body = &f.body;
        self.block(f, body);
    }

    /// Runs a top-level block; returns false after a `Return` (nothing after it runs).
    fn block(&mut self, f: &Function, b: &Block) -> bool {
        for stmt in &b.0 {
            match stmt {
                Stmt::Inst(v) => {
                    let s = self.inst(f, *v);
                    self.values.insert(*v, s);
                }
                Stmt::Store { var, index, value } => {
                    let s = self.value(*value);
                    match index.single_slot() {
                        Some(slot) => {
                            self.vars.insert((*var, slot), s);
                        }
                        None => {
                            self.clobbered
                                .insert(*var, Why("is written through a dynamic index".into()));
                        }
                    }
                }
                Stmt::Return => return false,
                Stmt::Break | Stmt::Continue | Stmt::Discard => return false,
                Stmt::If { then_, else_, .. } => {
                    self.clobber_nested(then_, "is written under a condition");
                    self.clobber_nested(else_, "is written under a condition");
                }
                Stmt::Loop { body, continuing } => {
                    self.clobber_nested(body, "is written in a loop");
                    self.clobber_nested(continuing, "is written in a loop");
                }
                Stmt::Call { outs, .. } => {
                    for (var, _) in outs {
                        self.clobbered
                            .insert(*var, Why("is written by a function call".into()));
                    }
                }
            }
        }
        true
    }

    /// Marks every variable a nested block writes as not followed.
    fn clobber_nested(&mut self, b: &Block, why: &str) {
        for stmt in &b.0 {
            match stmt {
                Stmt::Store { var, .. } => {
                    self.clobbered.insert(*var, Why(why.into()));
                }
                Stmt::Call { outs, .. } => {
                    for (var, _) in outs {
                        self.clobbered.insert(*var, Why(why.into()));
                    }
                }
                Stmt::Return => self.early_return = true,
                Stmt::If { then_, else_, .. } => {
                    self.clobber_nested(then_, why);
                    self.clobber_nested(else_, why);
                }
                Stmt::Loop { body, continuing } => {
                    self.clobber_nested(body, why);
                    self.clobber_nested(continuing, why);
                }
                Stmt::Inst(_) | Stmt::Break | Stmt::Continue | Stmt::Discard => {}
            }
        }
    }

    fn value(&self, v: ValueId) -> Sym {
        self.values
            .get(&v)
            .cloned()
            .unwrap_or_else(|| unknown("uses a value defined under control flow"))
    }

    fn load(&self, var: VarRef, slot: u32) -> Sym {
        if let Some(why) = self.clobbered.get(&var) {
            return Sym::Unknown(Why(format!("reads a variable that {why}")));
        }
        // Variables start as zero.
        self.vars.get(&(var, slot)).cloned().unwrap_or(Sym::Affine {
            c: None,
            terms: Vec::new(),
        })
    }

    fn inst(&mut self, f: &Function, v: ValueId) -> Sym {
        let inst = f.inst(v);
        if inst.ty != Type::F {
            return unknown("uses a value that is not a float");
        }
        match &inst.op {
            Op::ConstF(c) => {
                let n = self.node(Node::Const(*c));
                Sym::Affine {
                    c: Some(n),
                    terms: Vec::new(),
                }
            }
            Op::Input(s) => {
                let one = self.node(Node::Const(1.0));
                Sym::Affine {
                    c: None,
                    terms: vec![(*s, one)],
                }
            }
            Op::Uniform { entry, index } => {
                let Some(slot) = index.single_slot() else {
                    return unknown("reads a uniform through a dynamic index");
                };
                let Some(e) = self.module.uniforms.get(*entry as usize) else {
                    return unknown("reads an unknown uniform");
                };
                let n = self.node(Node::Word(e.offset + slot));
                Sym::Affine {
                    c: Some(n),
                    terms: Vec::new(),
                }
            }
            Op::Load { var, index } => match index.single_slot() {
                Some(slot) => self.load(*var, slot),
                None => unknown("reads a variable through a dynamic index"),
            },
            Op::Unary(UnOp::FNeg, a) => {
                let a = self.value(*a);
                self.map(a, |r, n| r.node(Node::Neg(n)))
            }
            Op::Binary(op @ (BinOp::FAdd | BinOp::FSub), a, b) => {
                let (a, b) = (self.value(*a), self.value(*b));
                self.add(a, b, *op == BinOp::FSub)
            }
            Op::Binary(BinOp::FMul, a, b) => {
                let (a, b) = (self.value(*a), self.value(*b));
                self.mul(a, b)
            }
            Op::Binary(BinOp::FDiv, a, b) => {
                let (a, b) = (self.value(*a), self.value(*b));
                match b {
                    Sym::Affine { c, ref terms } if terms.is_empty() => {
                        let d = match c {
                            Some(d) => d,
                            // x / 0: infinite or NaN, never a finite matrix.
                            None => self.node(Node::Const(0.0)),
                        };
                        self.map(a, |r, n| r.node(Node::Div(n, d)))
                    }
                    Sym::Affine { ref terms, .. } => unknown(format!(
                        "divides by attribute `{}`",
                        self.input_name(terms[0].0)
                    )),
                    u @ Sym::Unknown(_) => u,
                }
            }
            Op::Fma(a, b, c) => {
                let (a, b, c) = (self.value(*a), self.value(*b), self.value(*c));
                let p = self.mul(a, b);
                self.add(p, c, false)
            }
            op => {
                let mut first_input = None;
                let mut any_unknown = None;
                op.for_each_operand(|o| match self.values.get(&o) {
                    Some(Sym::Affine { terms, .. }) if !terms.is_empty() => {
                        first_input = first_input.or(Some(terms[0].0))
                    }
                    Some(Sym::Unknown(w)) => any_unknown = any_unknown.clone().or(Some(w.clone())),
                    _ => {}
                });
                let what = op_name(op);
                match (first_input, any_unknown) {
                    (Some(s), _) => unknown(format!(
                        "depends on attribute `{}` through {what}",
                        self.input_name(s)
                    )),
                    (None, Some(w)) => Sym::Unknown(w),
                    (None, None) => unknown(format!("uses {what} of uniforms")),
                }
            }
        }
    }

    /// Applies `f` to every coefficient of `a` (the constant term included).
    fn map(&mut self, a: Sym, mut f: impl FnMut(&mut Self, u32) -> u32) -> Sym {
        match a {
            Sym::Affine { c, terms } => {
                let c = c.map(|n| f(self, n));
                let terms = terms.into_iter().map(|(s, n)| (s, f(self, n))).collect();
                Sym::Affine { c, terms }
            }
            u => u,
        }
    }

    fn add(&mut self, a: Sym, b: Sym, sub: bool) -> Sym {
        let ((ca, ta), (cb, tb)) = match (a, b) {
            (Sym::Unknown(w), _) | (_, Sym::Unknown(w)) => return Sym::Unknown(w),
            (Sym::Affine { c: ca, terms: ta }, Sym::Affine { c: cb, terms: tb }) => {
                ((ca, ta), (cb, tb))
            }
        };
        let combine = |r: &mut Self, x: Option<u32>, y: Option<u32>| match (x, y) {
            (Some(x), Some(y)) => Some(r.node(if sub {
                Node::Sub(x, y)
            } else {
                Node::Add(x, y)
            })),
            (Some(x), None) => Some(x),
            (None, Some(y)) if sub => Some(r.node(Node::Neg(y))),
            (None, y) => y,
        };
        let c = combine(self, ca, cb);
        let mut terms = Vec::with_capacity(ta.len() + tb.len());
        let (mut i, mut j) = (0, 0);
        while i < ta.len() || j < tb.len() {
            let si = ta.get(i).map_or(u32::MAX, |t| t.0);
            let sj = tb.get(j).map_or(u32::MAX, |t| t.0);
            let slot = si.min(sj);
            let x = (si == slot).then(|| ta[i].1);
            let y = (sj == slot).then(|| tb[j].1);
            i += usize::from(x.is_some());
            j += usize::from(y.is_some());
            if let Some(n) = combine(self, x, y) {
                terms.push((slot, n));
            }
        }
        Sym::Affine { c, terms }
    }

    fn mul(&mut self, a: Sym, b: Sym) -> Sym {
        match (a, b) {
            (Sym::Unknown(w), _) | (_, Sym::Unknown(w)) => Sym::Unknown(w),
            (Sym::Affine { terms: ta, .. }, Sym::Affine { terms: tb, .. })
                if !ta.is_empty() && !tb.is_empty() =>
            {
                unknown(format!(
                    "multiplies attribute `{}` by attribute `{}`",
                    self.input_name(ta[0].0),
                    self.input_name(tb[0].0)
                ))
            }
            (x, Sym::Affine { c, terms }) if terms.is_empty() => self.scale(x, c, false),
            (Sym::Affine { c, .. }, x) => self.scale(x, c, true),
        }
    }

    /// `x * k` for an input-free `k` (`None`: an exact zero), keeping the operand order of
    /// the shader (`k * x` when `k_first`).
    fn scale(&mut self, x: Sym, k: Option<u32>, k_first: bool) -> Sym {
        let k = match k {
            Some(k) => k,
            None => self.node(Node::Const(0.0)),
        };
        // A missing term of `x` is an exact zero that the shader still multiplies: keep the
        // constant as `0 * k` so that an infinite `k` gives NaN as in the shader.
        let x = match x {
            Sym::Affine { c: None, terms } => {
                let z = self.node(Node::Const(0.0));
                Sym::Affine { c: Some(z), terms }
            }
            x => x,
        };
        self.map(x, |r, n| {
            r.node(if k_first {
                Node::Mul(k, n)
            } else {
                Node::Mul(n, k)
            })
        })
    }

    /// The map of output slots `first..first + 4`, or why it is not one.
    fn output_map(&mut self, first: u32, name: &str) -> Result<AffineMap, String> {
        if self.early_return {
            return Err(format!("{name}: main can return early (under a condition)"));
        }
        let mut syms = Vec::with_capacity(4);
        for k in 0..4 {
            let slot = first + k;
            let globals = &self.module.globals;
            let var = globals
                .handles()
                .zip(globals.iter())
                .find_map(|(id, g)| match g.kind {
                    VarKind::Output { base } if base <= slot && slot < base + g.len => {
                        Some((VarRef::Global(id), slot - base))
                    }
                    _ => None,
                });
            let Some((var, s)) = var else {
                return Err(format!("{name} is not written"));
            };
            let comp = ["x", "y", "z", "w"][k as usize];
            match self.load(var, s) {
                Sym::Unknown(w) => return Err(format!("{name}.{comp} {w}")),
                a => syms.push(a),
            }
        }
        let mut attribute = None;
        let mut rows = [[None; 5]; 4];
        for (row, sym) in rows.iter_mut().zip(syms) {
            let Sym::Affine { c, terms } = sym else {
                continue;
            };
            row[4] = c;
            for (slot, n) in terms {
                let (a, comp) = self.attribute_of(slot).ok_or_else(|| {
                    format!(
                        "{name} depends on input `{}`, which is not a vector attribute",
                        self.input_name(slot)
                    )
                })?;
                match attribute {
                    None => attribute = Some(a),
                    Some(b) if b != a => {
                        return Err(format!(
                            "{name} depends on two attributes, `{}` and `{}`",
                            self.program.attributes[b].name, self.program.attributes[a].name
                        ))
                    }
                    Some(_) => {}
                }
                row[comp] = Some(n);
            }
        }
        let attribute = attribute.ok_or_else(|| format!("{name} depends on no attribute"))?;
        Ok(AffineMap {
            attribute,
            nodes: self.nodes.clone(),
            rows,
        })
    }

    /// The attribute (index into `Program::attributes`) and component of an input slot of a
    /// vector (not matrix) attribute.
    fn attribute_of(&self, slot: u32) -> Option<(usize, usize)> {
        self.program
            .attributes
            .iter()
            .enumerate()
            .find_map(|(i, a)| {
                let n = a.ty.components();
                let vector = n <= 4 && !matches!(a.ty, crate::program::GlType::FloatMat2);
                (vector && a.first_slot <= slot && slot < a.first_slot + n)
                    .then(|| (i, (slot - a.first_slot) as usize))
            })
    }
}

/// How a reason names an operation.
fn op_name(op: &Op) -> String {
    match op {
        Op::Unary(u, _) => format!("{}()", format!("{u:?}").to_lowercase()),
        Op::Binary(b, _, _) => format!("{}()", format!("{b:?}").to_lowercase()),
        Op::Select(..) => "a selection".into(),
        Op::Texture(_) => "a texture lookup".into(),
        Op::Noise { .. } => "noise()".into(),
        Op::Extract(..) => "a texture result".into(),
        _ => "an unsupported operation".into(),
    }
}
