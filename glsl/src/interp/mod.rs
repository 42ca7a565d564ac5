//! The reference interpreter of the IR: the oracle the JIT is tested against, lane by lane.
//!
//! It runs everything a valid module can express, in two precisions: `f32` (IEEE binary32,
//! the bit-exact reference, and the arithmetic constant folding uses) and `f64` (every float
//! operation in double precision, to measure how far the JIT's results are from exact). The
//! semantics of each operation, including every case `docs/ir.md` leaves open, are in
//! [`eval`]; the JIT must make the same choices.
//!
//! A vertex invocation runs alone ([`run_vertex`]). A fragment invocation runs as one lane of a
//! 2x2 quad ([`run_quad`]), the four lanes in lockstep the way the JIT runs them: every
//! instruction of a block that any lane enters is computed for **all four lanes** (inactive
//! lanes compute with the values they hold), stores write only active lanes, and a block no lane
//! enters is skipped. So a variable of an inactive lane keeps its last stored value, and
//! `dFdx`/`dFdy` and implicit texture LOD inside divergent control flow (undefined in GLSL) are
//! deterministic and equal to the JIT's. Helper lanes (not covered) run like any other lane but
//! produce no output; discarded lanes stop storing but keep computing, as helpers do.
//!
//! Quad lane `q` is pixel `(x + (q & 1), y + (q >> 1))` (window y up), i.e. kernel lanes
//! {0, 1, 4, 5} (or {2, 3, 6, 7}) of `docs/kernel-abi.md`. Derivatives are coarse, as there:
//! `dFdx` at lanes 0 and 1 is `v1 - v0`, at 2 and 3 `v3 - v2`; `dFdy` at lanes 0 and 2 is
//! `v2 - v0`, at 1 and 3 `v3 - v1`.
//!
//! Loops count **back-edges** against [`Limits::loop_iterations`] (one per lockstep
//! iteration, like the kernel's `ThreadCtx::loop_budget`); calls plus nested blocks are bounded
//! by [`Limits::depth`]. Both give typed errors, never a hang or a stack overflow. No input
//! makes the interpreter panic: a module that breaks an invariant the validator checks gives
//! [`InterpError::Invalid`].
//!
//! Non-goals: speed (it evaluates instruction by instruction: about 13 ns per instruction and
//! lane in f32, 11 µs for a quad of a 199-instruction lighting shader, release build) and
//! texture filtering (a [`Sampler`] is supplied by the caller; [`EchoSampler`] is a
//! transparent one for tests).

pub mod eval;

use std::fmt;

use crate::ir::*;
pub use eval::{Real, Scalar};

/// Resource bounds of one run.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Limits {
    /// Loop back-edges one invocation (vertex) or one quad (fragment) may take.
    pub loop_iterations: u64,
    /// Deepest nesting of calls and blocks together.
    pub depth: u32,
}

impl Default for Limits {
    fn default() -> Self {
        Self {
            loop_iterations: 1 << 20,
            depth: 512,
        }
    }
}

/// Why a run failed.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum InterpError {
    /// More loop back-edges than [`Limits::loop_iterations`].
    LoopLimit,
    /// Calls and blocks nested deeper than [`Limits::depth`].
    TooDeep,
    /// The uniform block is too short for an entry the module reads.
    UniformBlock {
        /// The entry.
        entry: u32,
        /// Words the read needs.
        needed: u64,
        /// Words given.
        len: usize,
    },
    /// Fewer input values than the module reads.
    Inputs {
        /// The slot read.
        slot: u32,
        /// Values given.
        len: usize,
    },
    /// The module breaks an invariant the validator checks (run [`crate::valid::validate`]).
    Invalid(String),
}

impl fmt::Display for InterpError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            InterpError::LoopLimit => write!(f, "loop iteration limit exceeded"),
            InterpError::TooDeep => write!(f, "calls and blocks nested too deeply"),
            InterpError::UniformBlock { entry, needed, len } => write!(
                f,
                "uniform entry e{entry} needs {needed} words of the uniform block, which has {len}"
            ),
            InterpError::Inputs { slot, len } => {
                write!(f, "input slot {slot} read, but only {len} inputs given")
            }
            InterpError::Invalid(m) => write!(f, "invalid module: {m}"),
        }
    }
}

impl std::error::Error for InterpError {}

/// How a texture lookup chooses its level of detail, as the sampler receives it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum LodInput {
    /// Implicit LOD (fragment stage): the derivatives of the coordinates across the quad,
    /// per coordinate (unused coordinates 0).
    Implicit {
        /// d coords / dx.
        ddx: [f32; 3],
        /// d coords / dy.
        ddy: [f32; 3],
    },
    /// Implicit LOD plus a bias.
    Bias {
        /// d coords / dx.
        ddx: [f32; 3],
        /// d coords / dy.
        ddy: [f32; 3],
        /// The bias.
        bias: f32,
    },
    /// An explicit level; also what the vertex stage's implicit lookups get (level 0, plus the
    /// bias if any).
    Explicit(f32),
}

/// Texture lookups, supplied by the caller (the real one lives in the `jit` crate).
pub trait Sampler {
    /// Looks up sampler `sampler` (index into `Module::samplers`) at `coords` (unused ones 0).
    fn sample(
        &self,
        sampler: u32,
        dim: TexDim,
        coords: [f32; 3],
        shadow_ref: Option<f32>,
        lod: LodInput,
    ) -> [f32; 4];
}

/// A sampler that shows what reached it: `[s, t, r, lod]` where `lod` is the explicit level
/// or, for implicit LOD, `log2(256 * max(|ddx|, |ddy|)) (+ bias)` (a 256-texel texture,
/// Euclidean lengths), plus `1000 * sampler`. A shadow lookup returns `ref <= s` (as 0 or 1)
/// in the first three components instead.
#[derive(Clone, Copy, Debug, Default)]
pub struct EchoSampler;

impl EchoSampler {
    /// The implicit level of detail this sampler computes from derivatives.
    pub fn implicit_lod(ddx: [f32; 3], ddy: [f32; 3]) -> f32 {
        let len = |d: [f32; 3]| (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt();
        (256.0 * len(ddx).max(len(ddy))).log2()
    }
}

impl Sampler for EchoSampler {
    fn sample(
        &self,
        sampler: u32,
        _dim: TexDim,
        c: [f32; 3],
        shadow_ref: Option<f32>,
        lod: LodInput,
    ) -> [f32; 4] {
        let level = match lod {
            LodInput::Explicit(l) => l,
            LodInput::Implicit { ddx, ddy } => Self::implicit_lod(ddx, ddy),
            LodInput::Bias { ddx, ddy, bias } => Self::implicit_lod(ddx, ddy) + bias,
        };
        let a = level + 1000.0 * sampler as f32;
        match shadow_ref {
            Some(r) => {
                let v = if r <= c[0] { 1.0 } else { 0.0 };
                [v, v, v, a]
            }
            None => [c[0], c[1], c[2], a],
        }
    }
}

/// What a run reads besides its per-invocation inputs.
#[derive(Clone, Copy)]
pub struct Env<'a> {
    /// The packed uniform block: raw words (f32 bits for floats, i32 for ints and bools),
    /// addressed through `Module::uniforms[e].offset`.
    pub uniforms: &'a [u32],
    /// Texture lookups.
    pub sampler: &'a dyn Sampler,
    /// Resource bounds.
    pub limits: Limits,
}

/// The per-lane inputs of one 2x2 fragment quad (lane order in the module docs).
#[derive(Clone, Debug, PartialEq)]
pub struct Quad {
    /// Input slot values (interpolated varyings) of each lane.
    pub inputs: [Vec<f32>; 4],
    /// `gl_FragCoord` of each lane.
    pub frag_coord: [[f32; 4]; 4],
    /// `gl_PointCoord` of each lane.
    pub point_coord: [[f32; 2]; 4],
    /// `gl_FrontFacing` (one primitive per quad).
    pub front_facing: bool,
    /// Bit `q` set: lane `q` is covered; the others run as helpers.
    pub coverage: u8,
}

impl Quad {
    /// A fully covered, front-facing quad at window pixel `(x, y)` with depth 0.5, `w` 1 and
    /// the given inputs per lane.
    pub fn new(x: f32, y: f32, inputs: [Vec<f32>; 4]) -> Self {
        let at = |q: usize| {
            [
                x + (q & 1) as f32 + 0.5,
                y + (q >> 1) as f32 + 0.5,
                0.5,
                1.0,
            ]
        };
        Self {
            inputs,
            frag_coord: [at(0), at(1), at(2), at(3)],
            point_coord: [[0.0; 2]; 4],
            front_facing: true,
            coverage: 0xf,
        }
    }
}

/// The outcome of one fragment lane.
#[derive(Clone, Debug, PartialEq)]
pub enum LaneResult<F> {
    /// Not covered: ran for derivatives only.
    Helper,
    /// Covered but discarded.
    Discarded,
    /// Covered and shaded: the value of every output slot (`Module::outputs`).
    Shaded(Vec<Scalar<F>>),
}

/// Runs one vertex invocation on its input slot values; returns every output slot.
pub fn run_vertex<F: Real>(
    module: &Module,
    env: &Env,
    inputs: &[f32],
) -> Result<Vec<Scalar<F>>, InterpError> {
    let lanes = [inputs];
    let mut m = Machine::<F>::new(module, env, 1, &lanes, None)?;
    m.run_main()?;
    Ok(m.outputs(0))
}

/// Runs a 2x2 fragment quad in lockstep; returns each lane's outcome.
pub fn run_quad<F: Real>(
    module: &Module,
    env: &Env,
    quad: &Quad,
) -> Result<[LaneResult<F>; 4], InterpError> {
    let lanes = [
        &quad.inputs[0][..],
        &quad.inputs[1],
        &quad.inputs[2],
        &quad.inputs[3],
    ];
    let mut m = Machine::<F>::new(module, env, 4, &lanes, Some(quad))?;
    m.run_main()?;
    let result = |q: usize| {
        if quad.coverage & (1 << q) == 0 {
            LaneResult::Helper
        } else if m.killed & (1 << q) != 0 {
            LaneResult::Discarded
        } else {
            LaneResult::Shaded(m.outputs(q))
        }
    };
    Ok([result(0), result(1), result(2), result(3)])
}

/// A set of lanes, bit `l` = lane `l`.
type Mask = u8;

#[derive(Clone, Copy, Debug)]
enum Val<F> {
    S(Scalar<F>),
    V4([F; 4]),
}

fn invalid<T>(what: impl Into<String>) -> Result<T, InterpError> {
    Err(InterpError::Invalid(what.into()))
}

/// One activation of a function.
struct Frame<'m, F> {
    func: &'m Function,
    /// `values[v * lanes + l]`.
    values: Vec<Val<F>>,
    /// First slot of each local in `locals`.
    local_base: Arena<LocalId, usize>,
    /// `locals[(base + slot) * lanes + l]`: slot bits.
    locals: Vec<u64>,
    /// Argument values, `args[p * lanes + l]`.
    args: Vec<Scalar<F>>,
    /// Lanes that executed `Return`.
    returned: Mask,
    /// Lanes that left the innermost loop by `Break` / went to its continuing by `Continue`.
    broke: Mask,
    continued: Mask,
}

struct Machine<'m, F> {
    module: &'m Module,
    env: &'m Env<'m>,
    lanes: usize,
    inputs: &'m [&'m [f32]],
    quad: Option<&'m Quad>,
    global_base: Arena<GlobalId, usize>,
    globals: Vec<u64>,
    killed: Mask,
    iterations: u64,
    depth: u32,
    _f: std::marker::PhantomData<F>,
}

/// First slot of each variable and the total (the module's size is checked in `new`).
fn var_bases<H: Handle>(decls: &Arena<H, VarDecl>) -> (Arena<H, usize>, usize) {
    let mut bases = Arena::with_capacity(decls.len());
    let mut total = 0usize;
    for d in decls {
        bases.push(total);
        total += d.len as usize;
    }
    (bases, total)
}

impl<'m, F: Real> Machine<'m, F> {
    fn new(
        module: &'m Module,
        env: &'m Env<'m>,
        lanes: usize,
        inputs: &'m [&'m [f32]],
        quad: Option<&'m Quad>,
    ) -> Result<Self, InterpError> {
        if crate::valid::total_slots(module) > crate::valid::MAX_VAR_SLOTS as u64 {
            return invalid("the variables are too large");
        }
        let (global_base, total) = var_bases(&module.globals);
        Ok(Self {
            module,
            env,
            lanes,
            inputs,
            quad,
            global_base,
            globals: vec![0; total * lanes],
            killed: 0,
            iterations: 0,
            depth: 0,
            _f: std::marker::PhantomData,
        })
    }

    fn all(&self) -> Mask {
        ((1u16 << self.lanes) - 1) as Mask
    }

    fn run_main(&mut self) -> Result<(), InterpError> {
        let entry = self.module.entry;
        let all = self.all();
        self.call(entry, Vec::new(), all).map(|_| ())
    }

    fn outputs(&self, lane: usize) -> Vec<Scalar<F>> {
        let mut out: Vec<Scalar<F>> = self
            .module
            .outputs
            .iter()
            .map(|o| eval::from_slot(0, o.ty))
            .collect();
        for (g, decl) in self.module.globals.entries() {
            if let VarKind::Output { base } = decl.kind {
                for i in 0..decl.len as usize {
                    let Some(slot) = self.module.outputs.get(base as usize + i) else {
                        continue;
                    };
                    let bits = self.globals[(self.global_base[g] + i) * self.lanes + lane];
                    out[base as usize + i] = eval::from_slot(bits, slot.ty);
                }
            }
        }
        out
    }

    /// Runs `f` for the lanes in `mask`; returns the frame (for its outs) and the lanes that
    /// came back (not discarded).
    fn call(
        &mut self,
        f: FuncId,
        args: Vec<Scalar<F>>,
        mask: Mask,
    ) -> Result<(Frame<'m, F>, Mask), InterpError> {
        let Some(func) = self.module.functions.get(f) else {
            return invalid(format!("call of missing function f{}", f.0));
        };
        if args.len() != func.params.len() * self.lanes {
            return invalid(format!(
                "call of `{}` with the wrong number of arguments",
                func.name
            ));
        }
        self.enter()?;
        let (local_base, total) = var_bases(&func.locals);
        let mut frame = Frame {
            func,
            values: vec![Val::S(Scalar::Int(0)); func.insts.len() * self.lanes],
            local_base,
            locals: vec![0; total * self.lanes],
            args,
            returned: 0,
            broke: 0,
            continued: 0,
        };
        let fell_through = self.block(&mut frame, &func.body, mask)?;
        self.depth -= 1;
        let back = (fell_through | frame.returned) & !self.killed;
        Ok((frame, back))
    }

    fn enter(&mut self) -> Result<(), InterpError> {
        self.depth += 1;
        if self.depth > self.env.limits.depth {
            return Err(InterpError::TooDeep);
        }
        Ok(())
    }

    /// Runs a block for the lanes in `mask` (not empty); returns the lanes that reach its end.
    fn block(
        &mut self,
        frame: &mut Frame<'m, F>,
        b: &'m Block,
        mut mask: Mask,
    ) -> Result<Mask, InterpError> {
        self.enter()?;
        for s in &b.0 {
            if mask == 0 {
                break;
            }
            mask = self.stmt(frame, s, mask)?;
        }
        self.depth -= 1;
        Ok(mask)
    }

    fn stmt(
        &mut self,
        frame: &mut Frame<'m, F>,
        s: &'m Stmt,
        mask: Mask,
    ) -> Result<Mask, InterpError> {
        match s {
            Stmt::Inst(v) => {
                self.inst(frame, *v)?;
                Ok(mask)
            }
            Stmt::Store { var, index, value } => {
                for l in 0..self.lanes {
                    if mask & (1 << l) != 0 {
                        let bits = match self.value(frame, *value, l)? {
                            Val::S(s) => s.to_slot(),
                            Val::V4(_) => return invalid("a vec4 value is stored"),
                        };
                        let slot = self.slot_index(frame, *var, index, l)?;
                        *self.slot_mut(frame, *var, slot, l)? = bits;
                    }
                }
                Ok(mask)
            }
            Stmt::If { cond, then_, else_ } => {
                let mut t: Mask = 0;
                for l in 0..self.lanes {
                    match self.value(frame, *cond, l)? {
                        Val::S(Scalar::Bool(true)) => t |= 1 << l,
                        Val::S(Scalar::Bool(false)) => {}
                        _ => return invalid("an if condition is not a bool"),
                    }
                }
                let (then_mask, else_mask) = (mask & t, mask & !t);
                let mut after = 0;
                if then_mask != 0 {
                    after |= self.block(frame, then_, then_mask)?;
                }
                if else_mask != 0 {
                    after |= self.block(frame, else_, else_mask)?;
                }
                Ok(after)
            }
            Stmt::Loop { body, continuing } => {
                let (outer_broke, outer_continued) = (frame.broke, frame.continued);
                frame.broke = 0;
                let mut active = mask;
                loop {
                    frame.continued = 0;
                    let end = self.block(frame, body, active)?;
                    let next = end | frame.continued;
                    active = if next != 0 {
                        self.block(frame, continuing, next)?
                    } else {
                        0
                    };
                    if active == 0 {
                        break;
                    }
                    self.iterations += 1;
                    if self.iterations > self.env.limits.loop_iterations {
                        return Err(InterpError::LoopLimit);
                    }
                }
                let out = frame.broke;
                frame.broke = outer_broke;
                frame.continued = outer_continued;
                Ok(out)
            }
            Stmt::Break => {
                frame.broke |= mask;
                Ok(0)
            }
            Stmt::Continue => {
                frame.continued |= mask;
                Ok(0)
            }
            Stmt::Return => {
                frame.returned |= mask;
                Ok(0)
            }
            Stmt::Discard => {
                self.killed |= mask;
                Ok(0)
            }
            Stmt::Call { func, args, outs } => {
                let mut arg_values = Vec::with_capacity(args.len() * self.lanes);
                for a in args {
                    for l in 0..self.lanes {
                        match self.value(frame, *a, l)? {
                            Val::S(s) => arg_values.push(s),
                            Val::V4(_) => return invalid("a vec4 value is passed to a call"),
                        }
                    }
                }
                let (callee, back) = self.call(*func, arg_values, mask)?;
                if callee.func.outs.len() != outs.len() {
                    return invalid(format!(
                        "call of `{}` with the wrong number of outs",
                        callee.func.name
                    ));
                }
                for ((local, slot, _), (var, target)) in callee.func.outs.iter().zip(outs) {
                    for l in 0..self.lanes {
                        if back & (1 << l) != 0 {
                            let bits =
                                *Self::local_slot(&callee, *local, *slot as usize, self.lanes, l)?;
                            *self.slot_mut(frame, *var, *target as usize, l)? = bits;
                        }
                    }
                }
                Ok(back)
            }
        }
    }

    fn value(&self, frame: &Frame<'m, F>, v: ValueId, lane: usize) -> Result<Val<F>, InterpError> {
        match frame.values.get(v.index() * self.lanes + lane) {
            Some(x) => Ok(*x),
            None => invalid(format!("operand v{} does not exist", v.0)),
        }
    }

    fn scalar(
        &self,
        frame: &Frame<'m, F>,
        v: ValueId,
        lane: usize,
    ) -> Result<Scalar<F>, InterpError> {
        match self.value(frame, v, lane)? {
            Val::S(s) => Ok(s),
            Val::V4(_) => invalid(format!("vec4 value v{} used as a scalar", v.0)),
        }
    }

    fn float(&self, frame: &Frame<'m, F>, v: ValueId, lane: usize) -> Result<F, InterpError> {
        match self.scalar(frame, v, lane)? {
            Scalar::Float(x) => Ok(x),
            _ => invalid(format!("v{} is not a float", v.0)),
        }
    }

    /// The slot an index addresses in `lane`, before the bounds check of the variable.
    fn resolve(
        &self,
        frame: &Frame<'m, F>,
        index: &Index,
        lane: usize,
    ) -> Result<u64, InterpError> {
        match *index {
            Index::Const(k) => Ok(k as u64),
            Index::Dynamic {
                index,
                count,
                stride,
                offset,
            } => {
                let i = match self.scalar(frame, index, lane)? {
                    Scalar::Int(i) => i,
                    _ => return invalid("a dynamic index is not an int"),
                };
                let clamped = (i.max(0) as u64).min((count as u64).saturating_sub(1));
                Ok(offset as u64 + clamped * stride as u64)
            }
        }
    }

    fn slot_index(
        &self,
        frame: &Frame<'m, F>,
        var: VarRef,
        index: &Index,
        lane: usize,
    ) -> Result<usize, InterpError> {
        let slot = self.resolve(frame, index, lane)?;
        let len = match var {
            VarRef::Global(g) => self.module.globals.get(g).map(|d| d.len),
            VarRef::Local(l) => frame.func.locals.get(l).map(|d| d.len),
        };
        match len {
            Some(len) if slot < len as u64 => Ok(slot as usize),
            Some(_) => invalid("an index is out of its variable's range"),
            None => invalid("a variable does not exist"),
        }
    }

    fn local_slot<'a>(
        frame: &'a Frame<'m, F>,
        local: LocalId,
        slot: usize,
        lanes: usize,
        lane: usize,
    ) -> Result<&'a u64, InterpError> {
        let i = frame
            .local_base
            .get(local)
            .map(|b| (b + slot) * lanes + lane);
        match i.and_then(|i| frame.locals.get(i)) {
            Some(x) => Ok(x),
            None => invalid("an out slot is not a slot of a local"),
        }
    }

    fn slot_mut<'a>(
        &'a mut self,
        frame: &'a mut Frame<'m, F>,
        var: VarRef,
        slot: usize,
        lane: usize,
    ) -> Result<&'a mut u64, InterpError> {
        let lanes = self.lanes;
        let r = match var {
            VarRef::Global(g) => self
                .global_base
                .get(g)
                .and_then(|b| self.globals.get_mut((b + slot) * lanes + lane)),
            VarRef::Local(l) => frame
                .local_base
                .get(l)
                .and_then(|b| frame.locals.get_mut((b + slot) * lanes + lane)),
        };
        match r {
            Some(x) => Ok(x),
            None => invalid("a store or out target is outside its variable"),
        }
    }

    fn slot_bits(
        &self,
        frame: &Frame<'m, F>,
        var: VarRef,
        slot: usize,
        lane: usize,
    ) -> Result<u64, InterpError> {
        let lanes = self.lanes;
        let r = match var {
            VarRef::Global(g) => self
                .global_base
                .get(g)
                .and_then(|b| self.globals.get((b + slot) * lanes + lane)),
            VarRef::Local(l) => frame
                .local_base
                .get(l)
                .and_then(|b| frame.locals.get((b + slot) * lanes + lane)),
        };
        match r {
            Some(x) => Ok(*x),
            None => invalid("a load is outside its variable"),
        }
    }

    /// The partner lanes of a derivative: `(minuend, subtrahend)` for lane `l`.
    fn deriv_lanes(op: UnOp, l: usize) -> (usize, usize) {
        match op {
            UnOp::DFdx => (l | 1, l & !1),
            _ => ((l & 1) + 2, l & 1),
        }
    }

    /// Computes instruction `v` for every lane.
    fn inst(&mut self, frame: &mut Frame<'m, F>, v: ValueId) -> Result<(), InterpError> {
        let Some(inst) = frame.func.insts.get(v) else {
            return invalid(format!("v{} does not exist", v.0));
        };
        let lanes = self.lanes;
        let fragment = self.quad.is_some();
        for l in 0..lanes {
            let r: Val<F> = match &inst.op {
                Op::ConstF(x) => Val::S(Scalar::Float(F::from_f32(*x))),
                Op::ConstI(x) => Val::S(Scalar::Int(*x)),
                Op::ConstB(x) => Val::S(Scalar::Bool(*x)),
                Op::Param(p) => match frame.args.get(*p as usize * lanes + l) {
                    Some(s) => Val::S(*s),
                    None => return invalid(format!("parameter {p} does not exist")),
                },
                Op::Input(s) => {
                    let input = self.inputs.get(l).copied().unwrap_or(&[]);
                    match input.get(*s as usize) {
                        Some(x) => Val::S(Scalar::Float(F::from_f32(*x))),
                        None => {
                            return Err(InterpError::Inputs {
                                slot: *s,
                                len: input.len(),
                            })
                        }
                    }
                }
                Op::FragInput(fi) => {
                    let Some(q) = self.quad else {
                        return invalid("a fragment input in a vertex module");
                    };
                    match *fi {
                        FragInput::FragCoord(c) if c < 4 => {
                            Val::S(Scalar::Float(F::from_f32(q.frag_coord[l][c as usize])))
                        }
                        FragInput::PointCoord(c) if c < 2 => {
                            Val::S(Scalar::Float(F::from_f32(q.point_coord[l][c as usize])))
                        }
                        FragInput::FrontFacing => Val::S(Scalar::Bool(q.front_facing)),
                        _ => return invalid("a fragment input component is out of range"),
                    }
                }
                Op::Uniform { entry, index } => {
                    let Some(u) = self.module.uniforms.get(*entry as usize) else {
                        return invalid(format!("uniform entry e{entry} does not exist"));
                    };
                    let slot = self.resolve(frame, index, l)?;
                    if slot >= u.components as u64 * u.array_len as u64 {
                        return invalid(format!("a uniform index is outside entry e{entry}"));
                    }
                    let word = u.offset as u64 + slot;
                    let Some(bits) = self.env.uniforms.get(word as usize) else {
                        return Err(InterpError::UniformBlock {
                            entry: *entry,
                            needed: word + 1,
                            len: self.env.uniforms.len(),
                        });
                    };
                    let Some(ty) = inst.ty.scalar() else {
                        return invalid("a uniform load of type vec4");
                    };
                    Val::S(match ty {
                        ScalarType::Float => Scalar::Float(F::from_f32(f32::from_bits(*bits))),
                        ScalarType::Int => Scalar::Int(*bits as i32),
                        ScalarType::Bool => Scalar::Bool(*bits != 0),
                    })
                }
                Op::Load { var, index } => {
                    let slot = self.slot_index(frame, *var, index, l)?;
                    let bits = self.slot_bits(frame, *var, slot, l)?;
                    let Some(ty) = inst.ty.scalar() else {
                        return invalid("a load of type vec4");
                    };
                    Val::S(eval::from_slot(bits, ty))
                }
                Op::Unary(op @ (UnOp::DFdx | UnOp::DFdy), a) => {
                    let x = if fragment && lanes == 4 {
                        let (hi, lo) = Self::deriv_lanes(*op, l);
                        self.float(frame, *a, hi)?.sub(self.float(frame, *a, lo)?)
                    } else {
                        self.float(frame, *a, l)?;
                        F::ZERO
                    };
                    Val::S(Scalar::Float(x))
                }
                Op::Unary(op, a) => match eval::unary(*op, self.scalar(frame, *a, l)?) {
                    Some(s) => Val::S(s),
                    None => return invalid(format!("operand type of {op:?}")),
                },
                Op::Binary(op, a, b) => {
                    match eval::binary(*op, self.scalar(frame, *a, l)?, self.scalar(frame, *b, l)?)
                    {
                        Some(s) => Val::S(s),
                        None => return invalid(format!("operand types of {op:?}")),
                    }
                }
                Op::Select(c, a, b) => {
                    let r = eval::select(
                        self.scalar(frame, *c, l)?,
                        self.scalar(frame, *a, l)?,
                        self.scalar(frame, *b, l)?,
                    );
                    match r {
                        Some(s) => Val::S(s),
                        None => return invalid("select condition is not a bool"),
                    }
                }
                Op::Fma(a, b, c) => {
                    match eval::fma(
                        self.scalar(frame, *a, l)?,
                        self.scalar(frame, *b, l)?,
                        self.scalar(frame, *c, l)?,
                    ) {
                        Some(s) => Val::S(s),
                        None => return invalid("fma of non-floats"),
                    }
                }
                Op::Texture(t) => Val::V4(self.texture(frame, t, l)?),
                Op::Extract(a, i) => match self.value(frame, *a, l)? {
                    Val::V4(x) if *i < 4 => Val::S(Scalar::Float(x[*i as usize])),
                    _ => return invalid("extract of a non-vec4 or of a component past 3"),
                },
                Op::Noise { args, .. } => {
                    for a in args {
                        self.float(frame, *a, l)?;
                    }
                    Val::S(Scalar::Float(F::ZERO))
                }
            };
            frame.values[v.index() * lanes + l] = r;
        }
        Ok(())
    }

    fn texture(&self, frame: &Frame<'m, F>, t: &Texture, l: usize) -> Result<[F; 4], InterpError> {
        let n = t.dim.coords();
        if t.coords.len() != n {
            return invalid("a texture lookup with the wrong number of coordinates");
        }
        let at = |lane: usize| -> Result<[F; 3], InterpError> {
            let mut c = [F::ZERO; 3];
            for (k, v) in t.coords.iter().enumerate() {
                c[k] = self.float(frame, *v, lane)?;
            }
            Ok(c)
        };
        let coords = at(l)?;
        let derivs = || -> Result<([f32; 3], [f32; 3]), InterpError> {
            let (mut ddx, mut ddy) = ([0.0; 3], [0.0; 3]);
            if self.quad.is_some() && self.lanes == 4 {
                let (xh, xl) = Self::deriv_lanes(UnOp::DFdx, l);
                let (yh, yl) = Self::deriv_lanes(UnOp::DFdy, l);
                let (cxh, cxl, cyh, cyl) = (at(xh)?, at(xl)?, at(yh)?, at(yl)?);
                for k in 0..n {
                    ddx[k] = cxh[k].sub(cxl[k]).to_f32();
                    ddy[k] = cyh[k].sub(cyl[k]).to_f32();
                }
            }
            Ok((ddx, ddy))
        };
        let fragment = self.quad.is_some();
        let lod = match t.lod {
            TexLod::Implicit if fragment => {
                let (ddx, ddy) = derivs()?;
                LodInput::Implicit { ddx, ddy }
            }
            TexLod::Implicit => LodInput::Explicit(0.0),
            TexLod::Bias(b) if fragment => {
                let (ddx, ddy) = derivs()?;
                LodInput::Bias {
                    ddx,
                    ddy,
                    bias: self.float(frame, b, l)?.to_f32(),
                }
            }
            TexLod::Bias(b) => LodInput::Explicit(self.float(frame, b, l)?.to_f32()),
            TexLod::Explicit(x) => LodInput::Explicit(self.float(frame, x, l)?.to_f32()),
            // The derivatives are given, in either stage: the implicit rule on them.
            TexLod::Grad(x, y) => {
                let (mut ddx, mut ddy) = ([0.0; 3], [0.0; 3]);
                for k in 0..n {
                    ddx[k] = self.float(frame, x[k], l)?.to_f32();
                    ddy[k] = self.float(frame, y[k], l)?.to_f32();
                }
                LodInput::Implicit { ddx, ddy }
            }
        };
        let shadow_ref = match t.shadow_ref {
            Some(r) => Some(self.float(frame, r, l)?.to_f32()),
            None => None,
        };
        let c32 = [coords[0].to_f32(), coords[1].to_f32(), coords[2].to_f32()];
        let texel = self
            .env
            .sampler
            .sample(t.sampler, t.dim, c32, shadow_ref, lod);
        Ok(texel.map(F::from_f32))
    }
}
