//! IR to CLIF. Every IR value becomes either one scalar Cranelift value (when the uniformity
//! analysis says it is the same in every lane: `Constant`, `PerDraw`, `Uniform`) or a pair of
//! 128-bit vectors, lanes 0-3 and 4-7 of the 4x2 block (`V8`; Cranelift lowers nothing wider
//! than 128 bits on x86-64). Scalars are splatted where they meet vectors, never earlier, so
//! no long-lived broadcast occupies one of the 16 xmm registers.
//!
//! Bools are all-ones/all-zero lanes (`i32x4`) or, as scalars, `i32` 0/-1, so a bool splats
//! straight into a mask. Variables become Cranelift `Variable`s, one per slot (a pair for
//! varying ones), or 32-byte stack cells when a variable is indexed dynamically or shared with
//! non-inlined callees. Divergent control flow runs under an execution mask (see `flow.rs`);
//! uniform control flow is plain branches.
//!
//! Sub-modules: `ops` (instructions), `flow` (statements and masks), `kernel` (the vertex,
//! fragment, callee and prologue function frames), `dce` (dead-code elimination on the CLIF).

mod dce;
mod flow;
mod kernel;
mod ops;

pub(crate) use kernel::{compile_stage, StageInput};

use std::collections::HashMap;

use cranelift_codegen::ir::{
    self as cl, types, AliasRegionData, Block, Endianness, FuncRef, InstBuilder, MemFlagsData,
    Value,
};
use cranelift_frontend::{FunctionBuilder, Variable};
use tessera_glsl::analysis::{Class, FunctionInfo};
use tessera_glsl::ir::{
    self, Arena, FuncId, GlobalId, Handle, LocalId, ScalarType, Stage, ValueId,
};

use crate::error::JitError;
use crate::math::MathCtx;

/// One IR value in a kernel.
#[derive(Clone, Copy, Debug)]
pub(crate) enum Val {
    /// The same in every lane: `f32` or `i32` (bools 0/-1).
    S(Value),
    /// Per lane: (lanes 0-3, lanes 4-7), `f32x4` or `i32x4`.
    V(Value, Value),
}

/// A lowered instruction result.
#[derive(Clone, Copy, Debug)]
pub(crate) enum Lowered {
    /// A scalar IR value.
    One(Val),
    /// A texture lookup's four channels.
    Vec4([Val; 4]),
}

/// A pair of `i32x4` execution-mask halves held in Cranelift variables.
#[derive(Clone, Copy, Debug)]
pub(crate) struct MaskVar(pub Variable, pub Variable);

/// A pair of SSA mask halves.
pub(crate) type Pair = (Value, Value);

/// Storage of one IR variable slot held in registers.
#[derive(Clone, Copy, Debug)]
enum SlotVar {
    /// Uniform slot: one scalar variable.
    S(Variable, ScalarType),
    /// Varying slot: two vector variables.
    V(Variable, Variable, ScalarType),
}

/// Storage of one IR variable.
#[derive(Clone, Debug)]
enum VarStore {
    /// One Cranelift variable (pair) per slot.
    Regs(Vec<SlotVar>),
    /// In memory at `base + offset`: 32 bytes per slot (varying) or 4 (uniform).
    Mem {
        base: Value,
        offset: i32,
        uniform: bool,
        len: u32,
    },
}

/// Memory-operation flags with the JIT's alias regions.
#[derive(Clone, Copy, Debug)]
pub(crate) struct MemKinds {
    /// Uniform and derived blocks: immutable for the draw, so readonly + can_move loads that
    /// Cranelift may delete, merge and sink.
    pub uniform: MemFlagsData,
    /// Vertex attributes and primitive planes: immutable during the call.
    pub input: MemFlagsData,
    /// Vertex outputs and the fragment quad.
    pub output: MemFlagsData,
    /// The kernel's own stack cells.
    pub stack: MemFlagsData,
    /// Thread context and sampler results.
    pub ctx: MemFlagsData,
}

impl MemKinds {
    fn new(func: &mut cl::Function) -> Self {
        let mut region = |id: u32, name: &'static str| {
            Some(func.dfg.alias_regions.insert(AliasRegionData {
                user_id: id,
                description: name.into(),
            }))
        };
        let ro = MemFlagsData::new()
            .with_notrap()
            .with_readonly()
            .with_can_move();
        MemKinds {
            uniform: ro.with_alias_region(region(1, "uniforms")),
            input: ro.with_alias_region(region(2, "inputs")),
            output: MemFlagsData::new()
                .with_notrap()
                .with_alias_region(region(3, "outputs")),
            stack: MemFlagsData::new()
                .with_notrap()
                .with_alias_region(region(4, "stack")),
            ctx: MemFlagsData::new()
                .with_notrap()
                .with_alias_region(region(5, "context")),
        }
    }
}

/// What a function being lowered is.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum FnKind {
    /// The body of `main` inside a kernel.
    Main,
    /// A non-inlined function, a real Cranelift function taking the mask.
    Callee,
    /// The scalar per-draw prologue.
    Prologue,
}

/// Stage-specific inputs of a function.
#[derive(Clone, Copy, Debug)]
pub(crate) enum StageIo {
    /// Vertex stage: the current group's attribute block.
    Vertex { inputs: Value },
    /// Fragment stage: the primitive, the quad, and per-lane position data.
    Fragment {
        prim: Value,
        /// `FragPrim::inputs`, loaded once.
        planes: Value,
        /// Pixel offsets from the primitive's reference pixel, per half.
        fx: Pair,
        fy: Pair,
        /// Window x and y of the lanes (integers as floats).
        px: Pair,
        py: Pair,
        /// 1 / w_plane per half.
        inv_w: Pair,
        /// w_plane per half (`gl_FragCoord.w`).
        w: Pair,
    },
    /// The prologue sees no stage inputs.
    None,
}

/// One enclosing loop.
struct LoopCtx {
    /// Lowered as plain branches.
    uniform: bool,
    /// Lanes that left by `break` (divergent loops).
    brk: Option<MaskVar>,
    /// Lanes that took `continue` this iteration (divergent loops).
    cont: Option<MaskVar>,
    /// Where the body ends and `continuing` starts.
    body_end: Block,
    /// `divergent` inside the body: a `continue` at this level is taken by all lanes.
    div_level: usize,
    /// After the loop.
    exit: Block,
}

/// Stage-wide facts every function lowering consults.
pub(crate) struct StageCtx<'a> {
    pub module: &'a ir::Module,
    pub uni: &'a tessera_glsl::analysis::Uniformity,
    pub derived: &'a crate::layout::DerivedLayout,
    /// Globals that live in memory because a callee touches them.
    pub shared_globals: &'a Arena<GlobalId, bool>,
    pub math: MathCtx,
    /// Index of this stage's first sampler in the draw's sampler table.
    pub sampler_base: u32,
    /// [`tessera_glsl::analysis::helpers_observe_textures`] of the module.
    pub helpers_observe_textures: bool,
    /// Pointer width and call conventions, for `FunctionBuilder::finalize`.
    pub frontend: cranelift_codegen::isa::TargetFrontendConfig,
}

impl StageCtx<'_> {
    fn stage(&self) -> Stage {
        self.module.stage
    }
}

/// The state of lowering one function.
pub(crate) struct FnLower<'a, 'b> {
    pub b: FunctionBuilder<'b>,
    pub sc: &'a StageCtx<'a>,
    pub fid: FuncId,
    pub func: &'a ir::Function,
    pub info: &'a FunctionInfo,
    pub kind: FnKind,
    pub mem: MemKinds,
    vals: Arena<ValueId, Option<Lowered>>,
    locals: Arena<LocalId, VarStore>,
    globals: Arena<GlobalId, Option<VarStore>>,
    pub env: Value,
    pub tc: Value,
    pub uniforms: Value,
    pub derived: Value,
    pub io: StageIo,
    /// The execution mask.
    pub exec: MaskVar,
    /// Statically known: every lane that entered the kernel is executing.
    pub full: bool,
    /// Lanes not discarded (fragment stage).
    pub alive: Option<MaskVar>,
    /// `ThreadCtx::loop_budget`, kept in a variable between calls.
    pub budget: Variable,
    loops: Vec<LoopCtx>,
    /// Pre-order index of the next `If`/`Loop` in `FunctionInfo::control`.
    ctl: usize,
    /// Enclosing statements lowered with masks, in this function.
    divergent: usize,
    /// Inside a `continuing` block (no early-out checks there).
    in_continuing: usize,
    /// Where to go when no lane is active any more: the end of the innermost masked branch,
    /// loop body, or the function.
    skip: Vec<Block>,
    /// Where `return` and the end of the body go.
    pub exit: Block,
    /// Where an exhausted loop budget goes.
    pub abort: Block,
    /// Callee parameters.
    pub params: Vec<Val>,
    /// Declared callees and runtime functions.
    pub callees: HashMap<FuncId, FuncRef>,
    pub sample_fn: Option<FuncRef>,
    /// The sampler's operand-block entry (lookups with gradients).
    pub sample_block_fn: Option<FuncRef>,
    /// Pointer to the shared-globals block (when the stage has callees).
    pub globals_ptr: Option<Value>,
    /// The two stage pointers passed on to callees (vertex: inputs, 0; fragment: prim, quad).
    pub stage_ptrs: (Value, Value),
}

pub(crate) fn vty(t: ScalarType) -> cl::Type {
    match t {
        ScalarType::Float => types::F32X4,
        ScalarType::Int | ScalarType::Bool => types::I32X4,
    }
}

pub(crate) fn sty(t: ScalarType) -> cl::Type {
    match t {
        ScalarType::Float => types::F32,
        ScalarType::Int | ScalarType::Bool => types::I32,
    }
}

/// Flags for a vector bitcast that changes the lane count (x86 is little-endian).
pub(crate) fn le() -> MemFlagsData {
    MemFlagsData::new().with_endianness(Endianness::Little)
}

impl<'a, 'b> FnLower<'a, 'b> {
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        mut b: FunctionBuilder<'b>,
        sc: &'a StageCtx<'a>,
        fid: FuncId,
        kind: FnKind,
        env: Value,
        tc: Value,
        exit: Block,
        abort: Block,
    ) -> Result<Self, JitError> {
        let func = sc
            .module
            .functions
            .get(fid)
            .ok_or_else(|| JitError::InvalidModule {
                stage: sc.stage(),
                what: format!("function {} does not exist", fid.0),
            })?;
        let info = sc
            .uni
            .functions
            .get(fid)
            .ok_or_else(|| JitError::InvalidModule {
                stage: sc.stage(),
                what: format!("no uniformity information for function {}", func.name),
            })?;
        if info.values.len() != func.insts.len() {
            return Err(JitError::InvalidModule {
                stage: sc.stage(),
                what: format!(
                    "uniformity table of {} does not match its instructions",
                    func.name
                ),
            });
        }
        let mem = MemKinds::new(b.func);
        let exec = MaskVar(b.declare_var(types::I32X4), b.declare_var(types::I32X4));
        let budget = b.declare_var(types::I64);
        let dummy = b.ins().iconst(types::I64, 0);
        Ok(FnLower {
            b,
            sc,
            fid,
            func,
            info,
            kind,
            mem,
            vals: Arena::filled(None, func.insts.len()),
            locals: Arena::new(),
            globals: Arena::new(),
            env,
            tc,
            uniforms: dummy,
            derived: dummy,
            io: StageIo::None,
            exec,
            full: true,
            alive: None,
            budget,
            loops: Vec::new(),
            ctl: 0,
            divergent: 0,
            in_continuing: 0,
            skip: Vec::new(),
            exit,
            abort,
            params: Vec::new(),
            callees: HashMap::new(),
            sample_fn: None,
            sample_block_fn: None,
            globals_ptr: None,
            stage_ptrs: (dummy, dummy),
        })
    }

    /// Points the lowering at another IR function (the prologue walks them all in one CLIF
    /// function).
    pub fn retarget(&mut self, fid: FuncId) -> Result<(), JitError> {
        let func = self
            .sc
            .module
            .functions
            .get(fid)
            .ok_or_else(|| self.err_invalid("no such function"))?;
        let info = self
            .sc
            .uni
            .functions
            .get(fid)
            .ok_or_else(|| self.err_invalid("no uniformity info"))?;
        if info.values.len() != func.insts.len() {
            return Err(
                self.err_invalid(format!("uniformity table of {} does not match", func.name))
            );
        }
        self.fid = fid;
        self.func = func;
        self.info = info;
        self.vals = Arena::filled(None, func.insts.len());
        Ok(())
    }

    pub fn err_invalid(&self, what: impl Into<String>) -> JitError {
        JitError::InvalidModule {
            stage: self.sc.stage(),
            what: format!("in {}: {}", self.func.name, what.into()),
        }
    }

    pub fn err_unsupported(&self, what: impl Into<String>) -> JitError {
        JitError::Unsupported {
            stage: self.sc.stage(),
            what: what.into(),
        }
    }

    pub fn class(&self, v: ValueId) -> Class {
        self.info.values.get(v).copied().unwrap_or(Class::Varying)
    }

    // ---- constants and shapes ----

    pub fn vconst_bits(&mut self, ty: cl::Type, bits: u32) -> Value {
        let bytes: Vec<u8> = (0..4).flat_map(|_| bits.to_le_bytes()).collect();
        let c = self.b.func.dfg.constants.insert(bytes.into());
        self.b.ins().vconst(ty, c)
    }

    pub fn vf(&mut self, x: f32) -> Value {
        self.vconst_bits(types::F32X4, x.to_bits())
    }

    pub fn vi(&mut self, x: i32) -> Value {
        self.vconst_bits(types::I32X4, x as u32)
    }

    /// A per-lane constant `[a, b, c, d]`.
    pub fn vconst4(&mut self, ty: cl::Type, lanes: [u32; 4]) -> Value {
        let bytes: Vec<u8> = lanes.iter().flat_map(|l| l.to_le_bytes()).collect();
        let c = self.b.func.dfg.constants.insert(bytes.into());
        self.b.ins().vconst(ty, c)
    }

    pub fn ones(&mut self) -> Pair {
        let m = self.vi(-1);
        (m, m)
    }

    pub fn zeros(&mut self) -> Pair {
        let m = self.vi(0);
        (m, m)
    }

    /// The value as a vector pair, splatting a scalar.
    pub fn vec(&mut self, v: Val, t: ScalarType) -> Pair {
        match v {
            Val::V(lo, hi) => (lo, hi),
            Val::S(s) => {
                let x = self.b.ins().splat(vty(t), s);
                (x, x)
            }
        }
    }

    /// The value as a scalar; a vector's lane 0 (only used where the analysis says all lanes
    /// agree).
    pub fn scalar(&mut self, v: Val) -> Value {
        match v {
            Val::S(s) => s,
            Val::V(lo, _) => self.b.ins().extractlane(lo, 0),
        }
    }

    pub fn int_bits(&mut self, v: Value) -> Value {
        match self.b.func.dfg.value_type(v) {
            types::F32X4 => self.b.ins().bitcast(types::I32X4, MemFlagsData::new(), v),
            types::F32 => self.b.ins().bitcast(types::I32, MemFlagsData::new(), v),
            _ => v,
        }
    }

    /// Reinterprets `v` (an `i32x4`/`f32x4`/`i32`/`f32`) as type `t`'s register type.
    pub fn as_type(&mut self, v: Value, to: cl::Type) -> Value {
        if self.b.func.dfg.value_type(v) == to {
            v
        } else {
            self.b.ins().bitcast(to, MemFlagsData::new(), v)
        }
    }

    /// `m ? t : f` per lane for any 32-bit lane type, as one `blendvps`.
    pub fn blend(&mut self, m: Value, t: Value, f: Value) -> Value {
        let ty = self.b.func.dfg.value_type(t);
        let ti = self.int_bits(t);
        let fi = self.int_bits(f);
        let r = self.b.ins().blendv(m, ti, fi);
        self.as_type(r, ty)
    }

    pub fn blend2(&mut self, m: Pair, t: Pair, f: Pair) -> Pair {
        (self.blend(m.0, t.0, f.0), self.blend(m.1, t.1, f.1))
    }

    /// Whether any lane of the pair is set (an `i8` for `brif`).
    pub fn any(&mut self, m: Pair) -> Value {
        let o = self.b.ins().bor(m.0, m.1);
        self.b.ins().vany_true(o)
    }

    pub fn get_mask(&mut self, m: MaskVar) -> Pair {
        (self.b.use_var(m.0), self.b.use_var(m.1))
    }

    pub fn set_mask(&mut self, m: MaskVar, v: Pair) {
        self.b.def_var(m.0, v.0);
        self.b.def_var(m.1, v.1);
    }

    pub fn new_mask(&mut self, init: Pair) -> MaskVar {
        let m = MaskVar(
            self.b.declare_var(types::I32X4),
            self.b.declare_var(types::I32X4),
        );
        self.set_mask(m, init);
        m
    }

    /// The execution mask, or `None` when every lane runs.
    pub fn exec_mask(&mut self) -> Option<Pair> {
        if self.full {
            None
        } else {
            Some(self.get_mask(self.exec))
        }
    }

    pub fn exec_now(&mut self) -> Pair {
        self.get_mask(self.exec)
    }

    // ---- values ----

    pub fn set_val(&mut self, v: ValueId, l: Lowered) {
        if let Some(slot) = self.vals.get_mut(v) {
            *slot = Some(l);
        }
    }

    pub fn val(&self, v: ValueId) -> Result<Val, JitError> {
        match self.vals.get(v) {
            Some(Some(Lowered::One(x))) => Ok(*x),
            Some(Some(Lowered::Vec4(_))) => {
                Err(self.err_invalid(format!("v{} is a vec4 used as a scalar", v.0)))
            }
            _ => Err(self.err_invalid(format!("v{} used before its definition", v.0))),
        }
    }

    pub fn val4(&self, v: ValueId) -> Result<[Val; 4], JitError> {
        match self.vals.get(v) {
            Some(Some(Lowered::Vec4(x))) => Ok(*x),
            _ => Err(self.err_invalid(format!("v{} is not a texture result", v.0))),
        }
    }

    /// The scalar type of value `v`.
    pub fn ty(&self, v: ValueId) -> Result<ScalarType, JitError> {
        self.func
            .insts
            .get(v)
            .and_then(|i| i.ty.scalar())
            .ok_or_else(|| self.err_invalid(format!("v{} has no scalar type", v.0)))
    }

    // ---- variables ----

    /// Sets up storage for the function's locals (and, for `main`, the globals). Slots that
    /// are dynamically indexed go to memory; slot register types follow the stores.
    pub fn init_vars(&mut self, globals_in_regs: bool) -> Result<(), JitError> {
        let func = self.func;
        let n_globals = self.sc.module.globals.len();
        let mut dyn_local = Arena::filled(false, func.locals.len());
        let mut dyn_global = Arena::filled(false, n_globals);
        let mut local_ty: Arena<LocalId, Vec<Option<ScalarType>>> = func
            .locals
            .iter()
            .map(|d| vec![None; d.len as usize])
            .collect();
        let mut global_ty: Arena<GlobalId, Vec<Option<ScalarType>>> = self
            .sc
            .module
            .globals
            .iter()
            .map(|d| vec![None; d.len as usize])
            .collect();
        let mut note = |var: &ir::VarRef, index: &ir::Index, t: Option<ScalarType>| {
            let (dynflag, tys) = match var {
                ir::VarRef::Local(l) => (dyn_local.get_mut(*l), local_ty.get_mut(*l)),
                ir::VarRef::Global(g) => (dyn_global.get_mut(*g), global_ty.get_mut(*g)),
            };
            // A dynamic index among one element addresses one slot, like a constant, and
            // does not need the variable in memory.
            match index.single_slot() {
                Some(k) => {
                    if let (Some(t), Some(tys)) = (t, tys) {
                        if let Some(slot) = tys.get_mut(k as usize) {
                            merge_ty(slot, t);
                        }
                    }
                }
                None => {
                    if let Some(d) = dynflag {
                        *d = true;
                    }
                }
            }
        };
        for inst in &func.insts {
            if let ir::Op::Load { var, index } = &inst.op {
                note(var, index, inst.ty.scalar());
            }
        }
        let mut stores = Vec::new();
        crate::layout::visit_stmts(&func.body, &mut |s| match s {
            ir::Stmt::Store { var, index, value } => stores.push((*var, *index, *value)),
            ir::Stmt::Call {
                outs, func: callee, ..
            } => {
                for (i, (var, slot)) in outs.iter().enumerate() {
                    let t = self
                        .sc
                        .module
                        .functions
                        .get(*callee)
                        .and_then(|f| f.outs.get(i))
                        .map(|o| o.2);
                    stores.push((*var, ir::Index::Const(*slot), ValueId(u32::MAX)));
                    if let Some(t) = t {
                        note(var, &ir::Index::Const(*slot), Some(t));
                    }
                }
            }
            _ => {}
        });
        for (var, index, value) in stores {
            let t = func.insts.get(value).and_then(|i| i.ty.scalar());
            note(&var, &index, t);
        }
        // Out slots are read back at return time, as the function's results.
        for (local, slot, t) in &func.outs {
            if let Some(Some(s)) = local_ty.get_mut(*local).map(|v| v.get_mut(*slot as usize)) {
                merge_ty(s, *t);
            }
        }

        self.locals = Arena::with_capacity(func.locals.len());
        for (i, decl) in func.locals.entries() {
            let uniform =
                self.info.locals.get(i).copied().unwrap_or(Class::Varying) != Class::Varying;
            let store = if dyn_local[i] {
                self.mem_var(decl.len, uniform)
            } else {
                self.reg_var(&local_ty[i], uniform)
            };
            self.locals.push(store);
        }
        self.globals = Arena::with_capacity(n_globals);
        for (g, decl) in self.sc.module.globals.entries() {
            let uniform = self
                .sc
                .uni
                .globals
                .get(g)
                .copied()
                .unwrap_or(Class::Varying)
                != Class::Varying;
            let shared = self.sc.shared_globals.get(g).copied().unwrap_or(false);
            let store = if shared {
                match self.globals_ptr {
                    Some(base) => Some(VarStore::Mem {
                        base,
                        offset: shared_global_offset(self.sc, g),
                        uniform,
                        len: decl.len,
                    }),
                    None => None,
                }
            } else if !globals_in_regs {
                None
            } else if dyn_global[g] {
                Some(self.mem_var(decl.len, uniform))
            } else {
                Some(self.reg_var(&global_ty[g], uniform))
            };
            self.globals.push(store);
        }
        Ok(())
    }

    fn reg_var(&mut self, tys: &[Option<ScalarType>], uniform: bool) -> VarStore {
        VarStore::Regs(
            tys.iter()
                .map(|t| {
                    let t = t.unwrap_or(ScalarType::Float);
                    if uniform {
                        SlotVar::S(self.b.declare_var(sty(t)), t)
                    } else {
                        SlotVar::V(self.b.declare_var(vty(t)), self.b.declare_var(vty(t)), t)
                    }
                })
                .collect(),
        )
    }

    fn mem_var(&mut self, len: u32, uniform: bool) -> VarStore {
        let cell = if uniform {
            4
        } else {
            crate::layout::V8_BYTES as u32
        };
        let ss = self.b.create_sized_stack_slot(cl::StackSlotData::new(
            cl::StackSlotKind::ExplicitSlot,
            len.max(1) * cell,
            4,
        ));
        let base = self.b.ins().stack_addr(types::I64, ss, 0);
        VarStore::Mem {
            base,
            offset: 0,
            uniform,
            len,
        }
    }

    /// Sets every variable to zero (the IR's initial value), at function or group start.
    pub fn zero_vars(&mut self) {
        let zf = self.vf(0.0);
        let zi = self.vi(0);
        let sf = self.b.ins().f32const(0.0);
        let si = self.b.ins().iconst(types::I32, 0);
        let stores: Vec<VarStore> = self
            .locals
            .iter()
            .cloned()
            .chain(self.globals.iter().flatten().cloned())
            .collect();
        for store in stores {
            match store {
                VarStore::Regs(slots) => {
                    for s in slots {
                        match s {
                            SlotVar::S(v, ScalarType::Float) => self.b.def_var(v, sf),
                            SlotVar::S(v, _) => self.b.def_var(v, si),
                            SlotVar::V(lo, hi, t) => {
                                let z = if t == ScalarType::Float { zf } else { zi };
                                self.b.def_var(lo, z);
                                self.b.def_var(hi, z);
                            }
                        }
                    }
                }
                VarStore::Mem {
                    base,
                    offset,
                    uniform,
                    len,
                } => {
                    // Shared globals are zeroed by their owner (main), not by every callee.
                    if self.kind == FnKind::Callee && Some(base) == self.globals_ptr {
                        continue;
                    }
                    let cell = if uniform { 4 } else { crate::layout::V8_BYTES };
                    for k in 0..len as i32 {
                        if uniform {
                            self.b
                                .ins()
                                .store(self.mem.stack, si, base, offset + k * cell);
                        } else {
                            self.b
                                .ins()
                                .store(self.mem.stack, zi, base, offset + k * cell);
                            self.b
                                .ins()
                                .store(self.mem.stack, zi, base, offset + k * cell + 16);
                        }
                    }
                }
            }
        }
    }

    fn var_store(&self, var: ir::VarRef) -> Result<VarStore, JitError> {
        let s = match var {
            ir::VarRef::Local(l) => self.locals.get(l).cloned(),
            ir::VarRef::Global(g) => self.globals.get(g).cloned().flatten(),
        };
        s.ok_or_else(|| self.err_invalid(format!("variable {var:?} has no storage")))
    }

    /// The number of slots of `var`.
    fn var_len(&self, var: ir::VarRef) -> u32 {
        match var {
            ir::VarRef::Local(l) => self.func.locals.get(l).map_or(0, |d| d.len),
            ir::VarRef::Global(g) => self.sc.module.globals.get(g).map_or(0, |d| d.len),
        }
    }

    /// Reads slot `index` of `var` as type `t`.
    pub fn load_var(
        &mut self,
        var: ir::VarRef,
        index: &ir::Index,
        t: ScalarType,
    ) -> Result<Val, JitError> {
        let store = self.var_store(var)?;
        let len = self.var_len(var);
        // A dynamic index among one element is that element (`Index::single_slot`); the
        // variable may be in registers.
        let single = index.single_slot().map(ir::Index::Const);
        let index = single.as_ref().unwrap_or(index);
        match (store, index) {
            (VarStore::Regs(slots), ir::Index::Const(k)) => {
                let slot = *slots
                    .get(*k as usize)
                    .ok_or_else(|| self.err_invalid(format!("slot {k} of {var:?} out of range")))?;
                Ok(match slot {
                    SlotVar::S(v, _) => {
                        let x = self.b.use_var(v);
                        Val::S(self.as_type(x, sty(t)))
                    }
                    SlotVar::V(lo, hi, _) => {
                        let (l, h) = (self.b.use_var(lo), self.b.use_var(hi));
                        Val::V(self.as_type(l, vty(t)), self.as_type(h, vty(t)))
                    }
                })
            }
            (VarStore::Regs(_), ir::Index::Dynamic { .. }) => {
                Err(self.err_invalid(format!("dynamic index of register variable {var:?}")))
            }
            (
                VarStore::Mem {
                    base,
                    offset,
                    uniform,
                    ..
                },
                index,
            ) => {
                let cell = if uniform { 4 } else { crate::layout::V8_BYTES };
                let flags = self.mem.stack;
                match self.slot_index(index, len)? {
                    SlotIndex::Const(k) => {
                        let off = offset + k as i32 * cell;
                        if uniform {
                            Ok(Val::S(self.b.ins().load(sty(t), flags, base, off)))
                        } else {
                            let lo = self.b.ins().load(vty(t), flags, base, off);
                            let hi = self.b.ins().load(vty(t), flags, base, off + 16);
                            Ok(Val::V(lo, hi))
                        }
                    }
                    SlotIndex::Scalar(slot) => {
                        let addr = self.cell_addr(base, offset, slot, cell);
                        if uniform {
                            Ok(Val::S(self.b.ins().load(sty(t), flags, addr, 0)))
                        } else {
                            let lo = self.b.ins().load(vty(t), flags, addr, 0);
                            let hi = self.b.ins().load(vty(t), flags, addr, 16);
                            Ok(Val::V(lo, hi))
                        }
                    }
                    SlotIndex::Lanes(slots) => {
                        let mut halves = [self.vconst_bits(vty(t), 0), self.vconst_bits(vty(t), 0)];
                        for lane in 0..8u8 {
                            let half = (lane / 4) as usize;
                            let s = self
                                .b
                                .ins()
                                .extractlane(if half == 0 { slots.0 } else { slots.1 }, lane % 4);
                            let addr = self.cell_addr(base, offset, s, cell);
                            let lane_off = if uniform { 0 } else { lane as i32 * 4 };
                            let x = self.b.ins().load(sty(t), flags, addr, lane_off);
                            halves[half] = self.b.ins().insertlane(halves[half], x, lane % 4);
                        }
                        Ok(Val::V(halves[0], halves[1]))
                    }
                }
            }
        }
    }

    /// Writes `value` to slot `index` of `var` for the executing lanes.
    pub fn store_var(
        &mut self,
        var: ir::VarRef,
        index: &ir::Index,
        value: Val,
        t: ScalarType,
    ) -> Result<(), JitError> {
        let store = self.var_store(var)?;
        let len = self.var_len(var);
        // A dynamic index among one element is that element (`Index::single_slot`); the
        // variable may be in registers.
        let single = index.single_slot().map(ir::Index::Const);
        let index = single.as_ref().unwrap_or(index);
        let mask = self.exec_mask();
        match (store, index) {
            (VarStore::Regs(slots), ir::Index::Const(k)) => {
                let slot = *slots
                    .get(*k as usize)
                    .ok_or_else(|| self.err_invalid(format!("slot {k} of {var:?} out of range")))?;
                match slot {
                    SlotVar::S(v, st) => {
                        let x = self.scalar(value);
                        let x = self.as_type(x, sty(st));
                        self.b.def_var(v, x);
                    }
                    SlotVar::V(lo, hi, st) => {
                        let (l, h) = self.vec(value, t);
                        let mut new = (self.as_type(l, vty(st)), self.as_type(h, vty(st)));
                        if let Some(m) = mask {
                            let old = (self.b.use_var(lo), self.b.use_var(hi));
                            new = self.blend2(m, new, old);
                        }
                        self.b.def_var(lo, new.0);
                        self.b.def_var(hi, new.1);
                    }
                }
                Ok(())
            }
            (VarStore::Regs(_), ir::Index::Dynamic { .. }) => {
                Err(self.err_invalid(format!("dynamic index of register variable {var:?}")))
            }
            (
                VarStore::Mem {
                    base,
                    offset,
                    uniform,
                    ..
                },
                index,
            ) => {
                let cell = if uniform { 4 } else { crate::layout::V8_BYTES };
                let flags = self.mem.stack;
                let slot = self.slot_index(index, len)?;
                if uniform {
                    let x = self.scalar(value);
                    let addr = self.fixed_addr(base, offset, slot, cell);
                    self.b.ins().store(flags, x, addr, 0);
                    return Ok(());
                }
                let (l, h) = self.vec(value, t);
                if let SlotIndex::Lanes(slots) = slot {
                    // Each lane owns its column of the cell, so lanes never conflict; an
                    // inactive lane writes back what it read.
                    let m = match mask {
                        Some(m) => m,
                        None => self.ones(),
                    };
                    for lane in 0..8u8 {
                        let (sl, vl, ml) = if lane < 4 {
                            (slots.0, l, m.0)
                        } else {
                            (slots.1, h, m.1)
                        };
                        let s = self.b.ins().extractlane(sl, lane % 4);
                        let addr = self.cell_addr(base, offset, s, cell);
                        let x = self.b.ins().extractlane(vl, lane % 4);
                        let on = self.b.ins().extractlane(ml, lane % 4);
                        let old = self.b.ins().load(sty(t), flags, addr, lane as i32 * 4);
                        let y = self.b.ins().select(on, x, old);
                        self.b.ins().store(flags, y, addr, lane as i32 * 4);
                    }
                    return Ok(());
                }
                let addr = self.fixed_addr(base, offset, slot, cell);
                let mut new = (l, h);
                if let Some(m) = mask {
                    let old_lo = self.b.ins().load(vty(t), flags, addr, 0);
                    let old_hi = self.b.ins().load(vty(t), flags, addr, 16);
                    new = self.blend2(m, new, (old_lo, old_hi));
                }
                self.b.ins().store(flags, new.0, addr, 0);
                self.b.ins().store(flags, new.1, addr, 16);
                Ok(())
            }
        }
    }

    /// The address of a slot that is the same for all lanes (for per-lane slots, lane 0's:
    /// used for uniform variables, whose index the analysis guarantees to be uniform).
    fn fixed_addr(&mut self, base: Value, offset: i32, slot: SlotIndex, cell: i32) -> Value {
        match slot {
            SlotIndex::Const(k) => self
                .b
                .ins()
                .iadd_imm_s(base, (offset + k as i32 * cell) as i64),
            SlotIndex::Scalar(s) => self.cell_addr(base, offset, s, cell),
            SlotIndex::Lanes(s) => {
                let s0 = self.b.ins().extractlane(s.0, 0);
                self.cell_addr(base, offset, s0, cell)
            }
        }
    }

    /// `base + offset + slot * cell` for an `i32` slot number.
    fn cell_addr(&mut self, base: Value, offset: i32, slot: Value, cell: i32) -> Value {
        let s = self.b.ins().uextend(types::I64, slot);
        let s = self.b.ins().imul_imm_s(s, cell as i64);
        let a = self.b.ins().iadd(base, s);
        if offset != 0 {
            self.b.ins().iadd_imm_s(a, offset as i64)
        } else {
            a
        }
    }

    /// Resolves an index into a slot number: constant, one scalar for all lanes, or per lane.
    /// Dynamic indices are clamped to the IR's `[0, count - 1]`.
    fn slot_index(&mut self, index: &ir::Index, len: u32) -> Result<SlotIndex, JitError> {
        // The IR keeps a non-constant index among one element (so the uniforms it reads stay
        // active); every clamped value is that element, so it resolves like a constant.
        let single = index.single_slot().map(ir::Index::Const);
        match *single.as_ref().unwrap_or(index) {
            ir::Index::Const(k) => {
                if k >= len {
                    return Err(self.err_invalid(format!("constant slot {k} out of range {len}")));
                }
                Ok(SlotIndex::Const(k))
            }
            ir::Index::Dynamic {
                index,
                count,
                stride,
                offset,
            } => {
                let last = offset as u64 + (count.max(1) as u64 - 1) * stride as u64;
                if count == 0 || last >= len as u64 {
                    return Err(self.err_invalid(format!(
                        "dynamic index (count {count}, stride {stride}, offset {offset}) exceeds {len} slots"
                    )));
                }
                let i = self.val(index)?;
                match i {
                    Val::S(s) => {
                        let lo = self.b.ins().iconst(types::I32, 0);
                        let hi = self.b.ins().iconst(types::I32, count as i64 - 1);
                        let c = self.b.ins().smax(s, lo);
                        let c = self.b.ins().smin(c, hi);
                        let c = self.b.ins().imul_imm_s(c, stride as i64);
                        Ok(SlotIndex::Scalar(self.b.ins().iadd_imm_s(c, offset as i64)))
                    }
                    Val::V(l, h) => {
                        let zero = self.vi(0);
                        let top = self.vi(count as i32 - 1);
                        let st = self.vi(stride as i32);
                        let off = self.vi(offset as i32);
                        let f = |x: Value, me: &mut Self| {
                            let c = me.b.ins().smax(x, zero);
                            let c = me.b.ins().smin(c, top);
                            let c = me.b.ins().imul(c, st);
                            me.b.ins().iadd(c, off)
                        };
                        let lo = f(l, self);
                        let hi = f(h, self);
                        Ok(SlotIndex::Lanes((lo, hi)))
                    }
                }
            }
        }
    }
}

/// A resolved variable slot.
#[derive(Clone, Copy)]
enum SlotIndex {
    Const(u32),
    Scalar(Value),
    Lanes(Pair),
}

fn merge_ty(slot: &mut Option<ScalarType>, t: ScalarType) {
    let t = if t == ScalarType::Bool {
        ScalarType::Int
    } else {
        t
    };
    *slot = match *slot {
        None => Some(t),
        Some(old) if old == t => Some(t),
        // Mixed float/int slots are held as ints and bitcast on access.
        Some(_) => Some(ScalarType::Int),
    };
}

/// Byte offset of shared global `g` in the shared-globals block.
pub(crate) fn shared_global_offset(sc: &StageCtx, g: GlobalId) -> i32 {
    let mut off = 0i32;
    for (i, decl) in sc.module.globals.entries().take(g.index()) {
        if sc.shared_globals.get(i).copied().unwrap_or(false) {
            off += decl.len as i32 * crate::layout::V8_BYTES;
        }
    }
    off
}

/// Bytes of the shared-globals block.
pub(crate) fn shared_globals_bytes(sc: &StageCtx) -> u32 {
    shared_global_offset(sc, sc.module.globals.next_handle()) as u32
}
