//! The IR validator: checks every invariant of `docs/ir.md` that the passes, the interpreter
//! and the JIT rely on, and reports each violation with the function and value it concerns.
//! The JIT compiles only validated modules; every optimisation pass is tested to keep a
//! module valid (and, in debug builds, [`crate::opt::optimize`] validates after each pass).
//!
//! What is checked: operands are defined before use in a lexically dominating position (the
//! rest of the defining block and blocks nested in it; a loop's `continuing` does not see
//! values of its body), every value is placed exactly once, operand and result types agree
//! with each operation, `Vec4` values are read only by `Extract`, indices (constant and
//! dynamic ranges) stay inside their variable or uniform entry, references to variables,
//! entries, inputs, outputs, samplers, parameters and functions are in range, `Break` and
//! `Continue` appear only in a loop body and `Return` never in a `continuing` block,
//! `Discard`, `FragInput` and LOD bias occur only in fragment modules, calls match the
//! callee's signature, the call graph has no cycle, and the entry has no parameters or outs.
//!
//! Non-goals: semantic properties a valid module may lack (termination, a load reading the
//! type last stored into a slot). Two resource limits are enforced so that everything after
//! validation is free of stack overflows and huge allocations: block nesting depth
//! ([`MAX_NESTING`]) and the total size of the variables ([`MAX_VAR_SLOTS`]).
//!
//! Cost: about 80 ns per instruction (0.34 ms for a 4100-instruction module, release build),
//! cheap enough to run after every pass in debug builds.

use std::fmt;

use crate::ir::*;

/// Deepest nesting of `If`/`Loop` blocks a valid function may have.
pub const MAX_NESTING: usize = 256;

/// Most variable slots a module may have, all globals and every function's locals together
/// (each function has at most one activation at a time, so this bounds an invocation's
/// storage).
pub const MAX_VAR_SLOTS: u32 = 1 << 20;

/// One violated invariant.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ValidationError {
    /// The function it occurs in, with its name, or `None` for module-level problems.
    pub function: Option<(FuncId, String)>,
    /// The instruction it concerns, if any.
    pub value: Option<ValueId>,
    /// What is wrong.
    pub kind: ErrorKind,
}

/// The kinds of validation errors.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum ErrorKind {
    /// `Module::entry` is not a function of the module.
    NoEntry,
    /// The entry function has parameters or outs.
    EntrySignature,
    /// An output variable's slots go past the module's output table.
    OutputRange {
        /// The global.
        global: u32,
    },
    /// The module's variables have more than [`MAX_VAR_SLOTS`] slots together.
    TooManySlots,
    /// A uniform entry has no slots or an offset that is not a multiple of 4.
    UniformLayout {
        /// The entry.
        entry: u32,
    },
    /// An input slot is not of type float (attributes and varyings arrive as floats).
    InputType {
        /// The slot.
        slot: u32,
    },
    /// A sampler's unit does not name an element of an int uniform entry.
    SamplerUnit {
        /// The sampler.
        sampler: u32,
    },
    /// A function's out slot is not a slot of one of its locals.
    OutSlot {
        /// Position in `Function::outs`.
        out: usize,
    },
    /// The call graph has a cycle; the functions on it, in call order.
    Recursion {
        /// The cycle.
        cycle: Vec<FuncId>,
    },
    /// An operand names no instruction of the function.
    UnknownValue {
        /// The operand.
        operand: ValueId,
    },
    /// An operand is not visible here (defined later, in a sibling block, or never placed).
    NotDominating {
        /// The operand.
        operand: ValueId,
    },
    /// The value is placed by more than one `Stmt::Inst`.
    DefinedTwice,
    /// The value is in the arena but no `Stmt::Inst` places it.
    NeverPlaced,
    /// An operand, condition, index or stored value has the wrong type.
    OperandType {
        /// Which operand (`"operand 1"`, `"condition"`, ...).
        what: &'static str,
        /// The type the position requires.
        expected: Type,
        /// The operand's type.
        found: Type,
    },
    /// The instruction's declared type is not what its operation produces.
    ResultType {
        /// What the operation produces.
        expected: Type,
        /// `Inst::ty`.
        found: Type,
    },
    /// `Extract` of a component other than 0..4.
    ExtractIndex(u8),
    /// A dynamic index with `count` 0.
    ZeroCount,
    /// An index reaches past the end of its variable or uniform entry.
    IndexRange {
        /// One past the highest slot the index can address.
        reach: u64,
        /// Slots available.
        len: u64,
    },
    /// A variable reference is out of range.
    UnknownVar(VarRef),
    /// A uniform entry reference is out of range.
    UnknownUniform(u32),
    /// An input slot reference is out of range.
    UnknownInput(u32),
    /// A parameter reference is out of range.
    UnknownParam(u32),
    /// A sampler reference is out of range.
    UnknownSampler(u32),
    /// A call names no function of the module.
    UnknownFunction(FuncId),
    /// A texture lookup's dimensionality differs from its sampler's.
    TextureDim,
    /// A texture lookup has the wrong number of coordinates.
    TextureCoords {
        /// `dim.coords()`.
        expected: usize,
        /// Given.
        found: usize,
    },
    /// A shadow reference is missing for a shadow sampler or present for another one.
    ShadowRef,
    /// A fragment-only construct in a vertex module.
    FragmentOnly(&'static str),
    /// `FragCoord`/`PointCoord` component out of range.
    FragInputComponent,
    /// `Noise` with other than 1..=4 arguments or a component outside 0..4.
    NoiseShape,
    /// `Break` or `Continue` outside a loop body.
    OutsideLoop(&'static str),
    /// `Break`, `Continue` or `Return` that would leave a `continuing` block.
    InContinuing(&'static str),
    /// A call's arguments do not match the callee's parameters.
    CallArgs {
        /// Parameters of the callee.
        expected: usize,
        /// Arguments given.
        found: usize,
    },
    /// A call's out targets do not match the callee's outs.
    CallOuts {
        /// Outs of the callee.
        expected: usize,
        /// Targets given.
        found: usize,
    },
    /// Blocks nested deeper than [`MAX_NESTING`].
    TooDeep,
}

impl fmt::Display for ErrorKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        use ErrorKind::*;
        let var = |v: &VarRef| match v {
            VarRef::Global(g) => format!("g{}", g.0),
            VarRef::Local(l) => format!("l{}", l.0),
        };
        match self {
            NoEntry => write!(f, "the entry is not a function of the module"),
            EntrySignature => write!(f, "the entry function must have no parameters and no outs"),
            OutputRange { global } => {
                write!(f, "output variable g{global} goes past the output table")
            }
            TooManySlots => write!(
                f,
                "the variables have more than {MAX_VAR_SLOTS} slots together"
            ),
            UniformLayout { entry } => {
                write!(
                    f,
                    "uniform entry e{entry} has no slots or an offset that is not a multiple of 4"
                )
            }
            InputType { slot } => write!(f, "input slot {slot} is not a float"),
            SamplerUnit { sampler } => {
                write!(
                    f,
                    "sampler s{sampler}'s unit is not an element of an int uniform entry"
                )
            }
            OutSlot { out } => write!(f, "out {out} is not a slot of a local of the function"),
            Recursion { cycle } => {
                let names: Vec<String> = cycle.iter().map(|c| format!("f{}", c.0)).collect();
                write!(f, "recursion: {} -> f{}", names.join(" -> "), cycle[0].0)
            }
            UnknownValue { operand } => write!(f, "operand v{} does not exist", operand.0),
            NotDominating { operand } => {
                write!(
                    f,
                    "operand v{} is not defined before this use in an enclosing block",
                    operand.0
                )
            }
            DefinedTwice => write!(f, "the value is defined more than once"),
            NeverPlaced => write!(f, "the value is never placed in the body"),
            OperandType {
                what,
                expected,
                found,
            } => {
                write!(f, "{what} has type {found:?}, expected {expected:?}")
            }
            ResultType { expected, found } => {
                write!(
                    f,
                    "declared type {found:?}, but the operation produces {expected:?}"
                )
            }
            ExtractIndex(i) => write!(f, "extract of component {i} (must be 0..4)"),
            ZeroCount => write!(f, "dynamic index with count 0"),
            IndexRange { reach, len } => write!(f, "index reaches slot {} of {len}", reach - 1),
            UnknownVar(v) => write!(f, "variable {} does not exist", var(v)),
            UnknownUniform(e) => write!(f, "uniform entry e{e} does not exist"),
            UnknownInput(s) => write!(f, "input slot {s} does not exist"),
            UnknownParam(p) => write!(f, "parameter {p} does not exist"),
            UnknownSampler(s) => write!(f, "sampler s{s} does not exist"),
            UnknownFunction(g) => write!(f, "function f{} does not exist", g.0),
            TextureDim => write!(f, "texture dimensionality differs from the sampler's"),
            TextureCoords { expected, found } => {
                write!(
                    f,
                    "texture lookup with {found} coordinates, expected {expected}"
                )
            }
            ShadowRef => write!(
                f,
                "a shadow reference is required exactly for shadow samplers"
            ),
            FragmentOnly(what) => write!(f, "{what} is only allowed in fragment modules"),
            FragInputComponent => write!(f, "fragment input component out of range"),
            NoiseShape => write!(f, "noise needs 1 to 4 arguments and a component in 0..4"),
            OutsideLoop(what) => write!(f, "`{what}` outside a loop body"),
            InContinuing(what) => write!(f, "`{what}` would leave a continuing block"),
            CallArgs { expected, found } => write!(
                f,
                "call with {found} arguments, the callee takes {expected}"
            ),
            CallOuts { expected, found } => {
                write!(
                    f,
                    "call with {found} out targets, the callee has {expected} outs"
                )
            }
            TooDeep => write!(f, "blocks nested deeper than {MAX_NESTING}"),
        }
    }
}

impl fmt::Display for ValidationError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if let Some((id, name)) = &self.function {
            write!(f, "in function `{name}` (f{}): ", id.0)?;
        }
        if let Some(v) = self.value {
            write!(f, "v{}: ", v.0)?;
        }
        write!(f, "{}", self.kind)
    }
}

impl std::error::Error for ValidationError {}

/// Checks `module`; on failure returns every violation found (at least one).
pub fn validate(module: &Module) -> Result<(), Vec<ValidationError>> {
    let mut errors = Vec::new();
    let mut module_error = |kind| {
        errors.push(ValidationError {
            function: None,
            value: None,
            kind,
        })
    };
    match module.functions.get(module.entry) {
        None => module_error(ErrorKind::NoEntry),
        Some(f) if !f.params.is_empty() || !f.outs.is_empty() => {
            module_error(ErrorKind::EntrySignature)
        }
        Some(_) => {}
    }
    if total_slots(module) > MAX_VAR_SLOTS as u64 {
        module_error(ErrorKind::TooManySlots);
    }
    for (g, decl) in module.globals.iter().enumerate() {
        if let VarKind::Output { base } = decl.kind {
            if base as u64 + decl.len as u64 > module.outputs.len() as u64 {
                module_error(ErrorKind::OutputRange { global: g as u32 });
            }
        }
    }
    for (e, u) in module.uniforms.iter().enumerate() {
        if u.components == 0 || u.array_len == 0 || u.offset % 4 != 0 {
            module_error(ErrorKind::UniformLayout { entry: e as u32 });
        }
    }
    for (s, slot) in module.inputs.iter().enumerate() {
        if slot.ty != ScalarType::Float {
            module_error(ErrorKind::InputType { slot: s as u32 });
        }
    }
    for (s, sampler) in module.samplers.iter().enumerate() {
        let ok = module
            .uniforms
            .get(sampler.unit_entry as usize)
            .is_some_and(|u| u.ty == ScalarType::Int && sampler.element < u.array_len);
        if !ok {
            module_error(ErrorKind::SamplerUnit { sampler: s as u32 });
        }
    }
    if let Some(cycle) = find_cycle(module) {
        module_error(ErrorKind::Recursion { cycle });
    }
    for (id, func) in module.functions.entries() {
        FunctionChecker::new(module, id, func, &mut errors).run();
    }
    if errors.is_empty() {
        Ok(())
    } else {
        Err(errors)
    }
}

/// The slots of all of a module's variables, globals and every function's locals.
pub fn total_slots(module: &Module) -> u64 {
    let slots = |d: &VarDecl| d.len as u64;
    module.globals.iter().map(slots).sum::<u64>()
        + module
            .functions
            .iter()
            .flat_map(|f| &f.locals)
            .map(slots)
            .sum::<u64>()
}

/// Renders validation errors one per line, for panics and logs.
pub fn render(errors: &[ValidationError]) -> String {
    errors.iter().map(|e| format!("{e}\n")).collect()
}

fn calls_of(b: &Block, out: &mut Vec<FuncId>) {
    for s in &b.0 {
        match s {
            Stmt::Call { func, .. } => out.push(*func),
            Stmt::If { then_, else_, .. } => {
                calls_of(then_, out);
                calls_of(else_, out);
            }
            Stmt::Loop { body, continuing } => {
                calls_of(body, out);
                calls_of(continuing, out);
            }
            _ => {}
        }
    }
}

/// A cycle of the call graph, if any (iterative DFS, so deep call chains cannot overflow).
fn find_cycle(module: &Module) -> Option<Vec<FuncId>> {
    let n = module.functions.len();
    let edges: Arena<FuncId, Vec<FuncId>> = module
        .functions
        .iter()
        .map(|f| {
            let mut c = Vec::new();
            calls_of(&f.body, &mut c);
            c.retain(|g| module.functions.contains(*g));
            c.sort();
            c.dedup();
            c
        })
        .collect();
    // 0 = unvisited, 1 = on the stack, 2 = done.
    let mut state = Arena::<FuncId, u8>::filled(0, n);
    for root in module.functions.handles() {
        if state[root] != 0 {
            continue;
        }
        let mut stack: Vec<(FuncId, usize)> = vec![(root, 0)];
        state[root] = 1;
        while let Some(&mut (f, ref mut next)) = stack.last_mut() {
            if let Some(&g) = edges[f].get(*next) {
                *next += 1;
                match state[g] {
                    0 => {
                        state[g] = 1;
                        stack.push((g, 0));
                    }
                    1 => {
                        let start = stack.iter().position(|(h, _)| *h == g).unwrap_or(0);
                        return Some(stack[start..].iter().map(|(h, _)| *h).collect());
                    }
                    _ => {}
                }
            } else {
                state[f] = 2;
                stack.pop();
            }
        }
    }
    None
}

/// Where a statement sits relative to loops.
#[derive(Clone, Copy)]
struct Ctx {
    /// Inside the body of a loop (the innermost loop part is a body).
    loop_body: bool,
    /// Inside some `continuing` block of this function.
    in_continuing: bool,
    depth: usize,
}

struct FunctionChecker<'a> {
    module: &'a Module,
    id: FuncId,
    func: &'a Function,
    errors: &'a mut Vec<ValidationError>,
    /// Whether each value is visible at the current point.
    visible: Arena<ValueId, bool>,
    /// How often each value is placed.
    placed: Arena<ValueId, u32>,
    /// Values made visible, innermost block last, to hide them again on block exit.
    scope: Vec<ValueId>,
}

impl<'a> FunctionChecker<'a> {
    fn new(
        module: &'a Module,
        id: FuncId,
        func: &'a Function,
        errors: &'a mut Vec<ValidationError>,
    ) -> Self {
        let n = func.insts.len();
        Self {
            module,
            id,
            func,
            errors,
            visible: Arena::filled(false, n),
            placed: Arena::filled(0, n),
            scope: Vec::new(),
        }
    }

    fn error(&mut self, value: Option<ValueId>, kind: ErrorKind) {
        self.errors.push(ValidationError {
            function: Some((self.id, self.func.name.clone())),
            value,
            kind,
        });
    }

    fn run(&mut self) {
        for (i, (local, slot, _)) in self.func.outs.iter().enumerate() {
            if self.func.locals.get(*local).is_none_or(|l| *slot >= l.len) {
                self.error(None, ErrorKind::OutSlot { out: i });
            }
        }
        let ctx = Ctx {
            loop_body: false,
            in_continuing: false,
            depth: 0,
        };
        let func = self.func;
        self.block(&func.body, ctx);
        for (v, n) in self.placed.clone().entries() {
            if *n == 0 {
                self.error(Some(v), ErrorKind::NeverPlaced);
            }
        }
    }

    fn block(&mut self, b: &Block, ctx: Ctx) {
        if ctx.depth > MAX_NESTING {
            self.error(None, ErrorKind::TooDeep);
            return;
        }
        let mark = self.scope.len();
        for s in &b.0 {
            self.stmt(s, ctx);
        }
        for v in self.scope.drain(mark..) {
            self.visible[v] = false;
        }
    }

    /// The type of operand `v` where `at` uses it, or `None` (after reporting) if it is not
    /// usable there.
    fn operand(&mut self, at: Option<ValueId>, v: ValueId) -> Option<Type> {
        let Some(inst) = self.func.insts.get(v) else {
            self.error(at, ErrorKind::UnknownValue { operand: v });
            return None;
        };
        if !self.visible[v] {
            self.error(at, ErrorKind::NotDominating { operand: v });
            return None;
        }
        Some(inst.ty)
    }

    /// Checks that `v` is usable at `at` and has type `expected`.
    fn expect(&mut self, at: Option<ValueId>, v: ValueId, expected: Type, what: &'static str) {
        if let Some(found) = self.operand(at, v) {
            if found != expected {
                self.error(
                    at,
                    ErrorKind::OperandType {
                        what,
                        expected,
                        found,
                    },
                );
            }
        }
    }

    /// Checks an operand that must be a scalar of any type; returns its type.
    fn scalar(
        &mut self,
        at: Option<ValueId>,
        v: ValueId,
        what: &'static str,
    ) -> Option<ScalarType> {
        match self.operand(at, v)? {
            Type::Scalar(s) => Some(s),
            Type::Vec4 => {
                self.error(
                    at,
                    ErrorKind::OperandType {
                        what,
                        expected: Type::F,
                        found: Type::Vec4,
                    },
                );
                None
            }
        }
    }

    fn index(&mut self, at: Option<ValueId>, index: &Index, len: u64) {
        let reach = match *index {
            Index::Const(k) => k as u64 + 1,
            Index::Dynamic {
                index,
                count,
                stride,
                offset,
            } => {
                self.expect(at, index, Type::I, "dynamic index");
                if count == 0 {
                    self.error(at, ErrorKind::ZeroCount);
                    return;
                }
                offset as u64 + (count as u64 - 1) * stride as u64 + 1
            }
        };
        if reach > len {
            self.error(at, ErrorKind::IndexRange { reach, len });
        }
    }

    fn var_len(&mut self, at: Option<ValueId>, var: VarRef) -> Option<u64> {
        let decl = match var {
            VarRef::Global(g) => self.module.globals.get(g),
            VarRef::Local(l) => self.func.locals.get(l),
        };
        match decl {
            Some(d) => Some(d.len as u64),
            None => {
                self.error(at, ErrorKind::UnknownVar(var));
                None
            }
        }
    }

    fn inst(&mut self, v: ValueId) {
        let at = Some(v);
        let (func, module) = (self.func, self.module);
        let Some(inst) = func.insts.get(v) else {
            self.error(at, ErrorKind::UnknownValue { operand: v });
            return;
        };
        let fragment = self.module.stage == Stage::Fragment;
        let result: Option<Type> = match &inst.op {
            Op::ConstF(_) => Some(Type::F),
            Op::ConstI(_) => Some(Type::I),
            Op::ConstB(_) => Some(Type::B),
            Op::Param(i) => match func.params.get(*i as usize) {
                Some(t) => Some(Type::Scalar(*t)),
                None => {
                    self.error(at, ErrorKind::UnknownParam(*i));
                    None
                }
            },
            Op::Input(s) => match module.inputs.get(*s as usize) {
                Some(slot) => Some(Type::Scalar(slot.ty)),
                None => {
                    self.error(at, ErrorKind::UnknownInput(*s));
                    None
                }
            },
            Op::FragInput(fi) => {
                if !fragment {
                    self.error(at, ErrorKind::FragmentOnly("a fragment input"));
                }
                match fi {
                    FragInput::FragCoord(c) if *c < 4 => Some(Type::F),
                    FragInput::PointCoord(c) if *c < 2 => Some(Type::F),
                    FragInput::FrontFacing => Some(Type::B),
                    _ => {
                        self.error(at, ErrorKind::FragInputComponent);
                        None
                    }
                }
            }
            Op::Uniform { entry, index } => match module.uniforms.get(*entry as usize) {
                Some(u) => {
                    let len = u.components as u64 * u.array_len as u64;
                    let ty = u.ty;
                    self.index(at, index, len);
                    Some(Type::Scalar(ty))
                }
                None => {
                    self.error(at, ErrorKind::UnknownUniform(*entry));
                    None
                }
            },
            Op::Load { var, index } => {
                if let Some(len) = self.var_len(at, *var) {
                    self.index(at, index, len);
                }
                match inst.ty {
                    Type::Scalar(_) => Some(inst.ty),
                    Type::Vec4 => Some(Type::F),
                }
            }
            Op::Unary(op, a) => {
                let (operand, result) = unary_signature(*op);
                self.expect(at, *a, operand, "operand");
                Some(result)
            }
            Op::Binary(op, a, b) => {
                let (operand, result) = binary_signature(*op);
                self.expect(at, *a, operand, "operand 1");
                self.expect(at, *b, operand, "operand 2");
                Some(result)
            }
            Op::Select(c, a, b) => {
                self.expect(at, *c, Type::B, "condition");
                let ta = self.scalar(at, *a, "operand 2");
                let tb = self.scalar(at, *b, "operand 3");
                if let (Some(ta), Some(tb)) = (ta, tb) {
                    if ta != tb {
                        self.error(
                            at,
                            ErrorKind::OperandType {
                                what: "operand 3",
                                expected: Type::Scalar(ta),
                                found: Type::Scalar(tb),
                            },
                        );
                    }
                }
                ta.map(Type::Scalar)
            }
            Op::Fma(a, b, c) => {
                self.expect(at, *a, Type::F, "operand 1");
                self.expect(at, *b, Type::F, "operand 2");
                self.expect(at, *c, Type::F, "operand 3");
                Some(Type::F)
            }
            Op::Texture(t) => {
                match module.samplers.get(t.sampler as usize) {
                    Some(s) => {
                        let (dim, shadow) = (s.dim, s.shadow);
                        if dim != t.dim {
                            self.error(at, ErrorKind::TextureDim);
                        }
                        if shadow != t.shadow_ref.is_some() {
                            self.error(at, ErrorKind::ShadowRef);
                        }
                    }
                    None => self.error(at, ErrorKind::UnknownSampler(t.sampler)),
                }
                if t.coords.len() != t.dim.coords() {
                    self.error(
                        at,
                        ErrorKind::TextureCoords {
                            expected: t.dim.coords(),
                            found: t.coords.len(),
                        },
                    );
                }
                for c in &t.coords {
                    self.expect(at, *c, Type::F, "texture coordinate");
                }
                if let Some(r) = t.shadow_ref {
                    self.expect(at, r, Type::F, "shadow reference");
                }
                match t.lod {
                    TexLod::Implicit => {}
                    TexLod::Bias(b) => {
                        if !fragment {
                            self.error(at, ErrorKind::FragmentOnly("a LOD bias"));
                        }
                        self.expect(at, b, Type::F, "LOD bias");
                    }
                    TexLod::Explicit(l) => self.expect(at, l, Type::F, "LOD"),
                    TexLod::Grad(..) => {
                        for d in t.lod.operands(t.dim) {
                            self.expect(at, d, Type::F, "derivative");
                        }
                    }
                }
                Some(Type::Vec4)
            }
            Op::Extract(a, i) => {
                self.expect(at, *a, Type::Vec4, "operand");
                if *i >= 4 {
                    self.error(at, ErrorKind::ExtractIndex(*i));
                }
                Some(Type::F)
            }
            Op::Noise { comp, args } => {
                if args.is_empty() || args.len() > 4 || *comp >= 4 {
                    self.error(at, ErrorKind::NoiseShape);
                }
                for a in args {
                    self.expect(at, *a, Type::F, "noise argument");
                }
                Some(Type::F)
            }
        };
        if let Some(expected) = result {
            if expected != inst.ty {
                self.error(
                    at,
                    ErrorKind::ResultType {
                        expected,
                        found: inst.ty,
                    },
                );
            }
        }
        self.placed[v] += 1;
        if self.placed[v] == 2 {
            self.error(at, ErrorKind::DefinedTwice);
        }
        if !self.visible[v] {
            self.visible[v] = true;
            self.scope.push(v);
        }
    }

    fn stmt(&mut self, s: &Stmt, ctx: Ctx) {
        match s {
            Stmt::Inst(v) => self.inst(*v),
            Stmt::Store { var, index, value } => {
                if let Some(len) = self.var_len(None, *var) {
                    self.index(None, index, len);
                }
                let ty = self.scalar(None, *value, "stored value");
                if let (Some(ty), VarRef::Global(g), Index::Const(k)) = (ty, var, index) {
                    let module = self.module;
                    if let Some(VarKind::Output { base }) = module.globals.get(*g).map(|d| d.kind) {
                        let slot = module.outputs.get((base as u64 + *k as u64) as usize);
                        if let Some(slot) = slot.filter(|o| o.ty != ty) {
                            let expected = Type::Scalar(slot.ty);
                            self.error(
                                None,
                                ErrorKind::OperandType {
                                    what: "value stored to an output",
                                    expected,
                                    found: Type::Scalar(ty),
                                },
                            );
                        }
                    }
                }
            }
            Stmt::If { cond, then_, else_ } => {
                self.expect(None, *cond, Type::B, "if condition");
                let inner = Ctx {
                    depth: ctx.depth + 1,
                    ..ctx
                };
                self.block(then_, inner);
                self.block(else_, inner);
            }
            Stmt::Loop { body, continuing } => {
                let b = Ctx {
                    loop_body: true,
                    depth: ctx.depth + 1,
                    ..ctx
                };
                self.block(body, b);
                let c = Ctx {
                    loop_body: false,
                    in_continuing: true,
                    depth: ctx.depth + 1,
                };
                self.block(continuing, c);
            }
            Stmt::Break | Stmt::Continue => {
                let what = if matches!(s, Stmt::Break) {
                    "break"
                } else {
                    "continue"
                };
                if !ctx.loop_body {
                    let kind = if ctx.in_continuing {
                        ErrorKind::InContinuing(what)
                    } else {
                        ErrorKind::OutsideLoop(what)
                    };
                    self.error(None, kind);
                }
            }
            Stmt::Return => {
                if ctx.in_continuing {
                    self.error(None, ErrorKind::InContinuing("return"));
                }
            }
            Stmt::Discard => {
                if self.module.stage != Stage::Fragment {
                    self.error(None, ErrorKind::FragmentOnly("discard"));
                }
            }
            Stmt::Call { func, args, outs } => {
                let module = self.module;
                let Some(callee) = module.functions.get(*func) else {
                    self.error(None, ErrorKind::UnknownFunction(*func));
                    return;
                };
                if callee.params.len() != args.len() {
                    self.error(
                        None,
                        ErrorKind::CallArgs {
                            expected: callee.params.len(),
                            found: args.len(),
                        },
                    );
                }
                for (a, p) in args.iter().zip(&callee.params) {
                    self.expect(None, *a, Type::Scalar(*p), "call argument");
                }
                if callee.outs.len() != outs.len() {
                    self.error(
                        None,
                        ErrorKind::CallOuts {
                            expected: callee.outs.len(),
                            found: outs.len(),
                        },
                    );
                }
                for (var, slot) in outs {
                    if let Some(len) = self.var_len(None, *var) {
                        self.index(None, &Index::Const(*slot), len);
                    }
                }
            }
        }
    }
}

/// Operand and result type of a unary operator.
pub fn unary_signature(op: UnOp) -> (Type, Type) {
    use UnOp::*;
    match op {
        INeg | IAbs | ISign => (Type::I, Type::I),
        Not => (Type::B, Type::B),
        IToF => (Type::I, Type::F),
        FToI => (Type::F, Type::I),
        BToF => (Type::B, Type::F),
        BToI => (Type::B, Type::I),
        FToB => (Type::F, Type::B),
        IToB => (Type::I, Type::B),
        FNeg | FAbs | FSign | Floor | Ceil | Trunc | Fract | Sqrt | InverseSqrt | Exp | Log
        | Exp2 | Log2 | Sin | Cos | Tan | Asin | Acos | Atan | DFdx | DFdy => (Type::F, Type::F),
    }
}

/// Operand type (both operands) and result type of a binary operator.
pub fn binary_signature(op: BinOp) -> (Type, Type) {
    use BinOp::*;
    match op {
        FAdd | FSub | FMul | FDiv | FMod | FMin | FMax | Pow | Atan2 => (Type::F, Type::F),
        IAdd | ISub | IMul | IDiv | IRem | IMin | IMax => (Type::I, Type::I),
        FEq | FNe | FLt | FLe | FGt | FGe => (Type::F, Type::B),
        IEq | INe | ILt | ILe | IGt | IGe => (Type::I, Type::B),
        BEq | BNe | And | Or => (Type::B, Type::B),
    }
}
