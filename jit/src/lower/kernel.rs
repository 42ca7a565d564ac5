//! The Cranelift functions of one stage: the kernel (`tessera_raster::abi` signature), the
//! non-inlined callees, and the scalar per-draw prologue.

use std::collections::{BTreeSet, HashMap};

use cranelift_codegen::ir::condcodes::IntCC;
use cranelift_codegen::ir::{
    types, AbiParam, InstBuilder, Signature, StackSlotData, StackSlotKind,
};
use cranelift_codegen::isa::CallConv;
use cranelift_codegen::Context;
use cranelift_frontend::{FunctionBuilder, FunctionBuilderContext};
use cranelift_jit::JITModule;
use cranelift_module::{FuncId as ClFuncId, Linkage, Module as _};
use tessera_glsl::analysis::Uniformity;
use tessera_glsl::ir::{self, Arena, FuncId, GlobalId, Op, ScalarType, Stage, Stmt, VarKind};

use super::flow::{param_is_uniform, Flow};
use super::{shared_globals_bytes, sty, vty, FnKind, FnLower, StageCtx, StageIo, Val};
use crate::error::JitError;
use crate::layout::{self, visit_stmts, DerivedLayout, V8_BYTES};
use crate::math::MathCtx;

/// What `compile_stage` needs to know about one stage.
pub(crate) struct StageInput<'a> {
    pub module: &'a ir::Module,
    pub uni: &'a Uniformity,
    pub derived: &'a DerivedLayout,
    /// First sampler-table index of this stage.
    pub sampler_base: u32,
    /// Fragment stage: number of colour outputs and the `gl_FragDepth` slot.
    pub color_outputs: u32,
    pub depth_slot: Option<u32>,
    pub math: MathCtx,
    pub keep_clif: bool,
}

/// The functions defined for one stage.
pub(crate) struct StageArtifacts {
    pub kernel: ClFuncId,
    pub prologue: Option<ClFuncId>,
    /// CLIF text of every function, if requested.
    pub clif: String,
    /// CLIF instructions of the kernel and its callees.
    pub kernel_insts: usize,
    /// CLIF instructions of the prologue.
    pub prologue_insts: usize,
}

const CC: CallConv = CallConv::SystemV;

fn sig(params: &[types::Type], rets: &[types::Type]) -> Signature {
    let mut s = Signature::new(CC);
    s.params.extend(params.iter().map(|&t| AbiParam::new(t)));
    s.returns.extend(rets.iter().map(|&t| AbiParam::new(t)));
    s
}

/// Functions reachable from the entry through calls (the call graph is a DAG).
fn reachable(m: &ir::Module) -> Vec<FuncId> {
    let mut seen = BTreeSet::new();
    let mut stack = vec![m.entry];
    while let Some(f) = stack.pop() {
        if !seen.insert(f) {
            continue;
        }
        if let Some(func) = m.functions.get(f) {
            visit_stmts(&func.body, &mut |s| {
                if let Stmt::Call { func, .. } = s {
                    stack.push(*func);
                }
            });
        }
    }
    seen.into_iter().collect()
}

/// Globals a callee reads or writes: they live in memory shared by pointer.
fn shared_globals(m: &ir::Module, funcs: &[FuncId]) -> Arena<GlobalId, bool> {
    let mut shared = Arena::filled(false, m.globals.len());
    for &f in funcs {
        if f == m.entry {
            continue;
        }
        let Some(func) = m.functions.get(f) else {
            continue;
        };
        let mut mark = |v: &ir::VarRef| {
            if let ir::VarRef::Global(g) = v {
                if let Some(s) = shared.get_mut(*g) {
                    *s = true;
                }
            }
        };
        for inst in &func.insts {
            if let Op::Load { var, .. } = &inst.op {
                mark(var);
            }
        }
        visit_stmts(&func.body, &mut |s| match s {
            Stmt::Store { var, .. } => mark(var),
            Stmt::Call { outs, .. } => outs.iter().for_each(|(v, _)| mark(v)),
            _ => {}
        });
    }
    shared
}

fn uses_textures(m: &ir::Module) -> bool {
    m.functions
        .iter()
        .any(|f| f.insts.iter().any(|i| matches!(i.op, Op::Texture(_))))
}

/// Whether `m` has lookups with explicit gradients (they call the sampler's block entry).
fn uses_gradients(m: &ir::Module) -> bool {
    m.functions.iter().any(|f| {
        f.insts
            .iter()
            .any(|i| matches!(&i.op, Op::Texture(t) if matches!(t.lod, ir::TexLod::Grad(..))))
    })
}

fn count_insts(f: &cranelift_codegen::ir::Function) -> usize {
    f.layout
        .blocks()
        .map(|b| f.layout.block_insts(b).count())
        .sum()
}

/// Signature of the sampler entry point (`sample::sample_entry`).
fn sample_sig() -> Signature {
    let mut p = vec![types::I64, types::I32, types::I64];
    p.extend([types::F32X4; 8]);
    sig(&p, &[])
}

/// Signature of the entry point for lookups with more operands than registers
/// (`sample::sample_block_entry`): table, descriptor, out, operand block, operand count.
fn sample_block_sig() -> Signature {
    sig(
        &[types::I64, types::I32, types::I64, types::I64, types::I32],
        &[],
    )
}

/// Signature of callee `f`: env, tc, two stage pointers, shared globals, alive mask, outs,
/// the execution mask, then each parameter as a scalar or two vectors.
fn callee_sig(uni: &Uniformity, fid: FuncId, f: &ir::Function) -> Signature {
    let mut p = vec![types::I64; 7];
    p.extend([types::I32X4, types::I32X4]);
    for (i, &t) in f.params.iter().enumerate() {
        if param_is_uniform(uni, fid, f, i as u32) {
            p.push(sty(t));
        } else {
            p.extend([vty(t), vty(t)]);
        }
    }
    sig(&p, &[types::I32])
}

/// Defines all functions of one stage in `jm`.
pub(crate) fn compile_stage(
    jm: &mut JITModule,
    ctx: &mut Context,
    fctx: &mut FunctionBuilderContext,
    input: &StageInput,
) -> Result<StageArtifacts, JitError> {
    let m = input.module;
    // Symbol names carry the stage: both stages are defined in one JIT module.
    let stage = m.stage;
    if !m.functions.contains(m.entry) {
        return Err(JitError::InvalidModule {
            stage,
            what: "the entry function does not exist".into(),
        });
    }
    let funcs = reachable(m);
    let shared = shared_globals(m, &funcs);
    let sc = StageCtx {
        module: m,
        uni: input.uni,
        derived: input.derived,
        shared_globals: &shared,
        math: input.math,
        sampler_base: input.sampler_base,
        helpers_observe_textures: tessera_glsl::analysis::helpers_observe_textures(m),
        frontend: jm.isa().frontend_config(),
    };
    let mut ids: HashMap<FuncId, ClFuncId> = HashMap::new();
    for &f in &funcs {
        if f != m.entry {
            let func = &m.functions[f];
            let id = jm.declare_function(
                &format!("{stage}_fn{}", f.0),
                Linkage::Local,
                &callee_sig(input.uni, f, func),
            )?;
            ids.insert(f, id);
        }
    }
    let sample = if uses_textures(m) {
        let block = if uses_gradients(m) {
            Some(jm.declare_function(
                crate::sample::SAMPLE_BLOCK_SYMBOL,
                Linkage::Import,
                &sample_block_sig(),
            )?)
        } else {
            None
        };
        Some((
            jm.declare_function(crate::sample::SAMPLE_SYMBOL, Linkage::Import, &sample_sig())?,
            block,
        ))
    } else {
        None
    };
    let kernel_sig = match m.stage {
        Stage::Vertex => sig(&[types::I64; 3], &[]),
        Stage::Fragment => sig(&[types::I64; 4], &[]),
    };
    let kernel = jm.declare_function(&format!("{stage}_kernel"), Linkage::Export, &kernel_sig)?;
    let mut clif = String::new();
    let mut kernel_insts = 0;

    let define = |jm: &mut JITModule,
                  ctx: &mut Context,
                  id: ClFuncId,
                  name: &str,
                  clif: &mut String|
     -> Result<usize, JitError> {
        super::dce::run(&mut ctx.func);
        let n = count_insts(&ctx.func);
        if input.keep_clif {
            clif.push_str(&format!("; {name}\n{}\n", ctx.func.display()));
        }
        jm.define_function(id, ctx).map_err(|e| match e {
            cranelift_module::ModuleError::Compilation(ce) => JitError::Cranelift(format!(
                "{name}: {}",
                cranelift_codegen::print_errors::pretty_error(&ctx.func, ce)
            )),
            other => JitError::Cranelift(format!("{name}: {other}")),
        })?;
        jm.clear_context(ctx);
        Ok(n)
    };

    // The kernel.
    ctx.func.signature = kernel_sig;
    {
        let b = FunctionBuilder::new(&mut ctx.func, fctx);
        build_kernel(b, &sc, input, jm, &ids, sample)?;
    }
    kernel_insts += define(jm, ctx, kernel, &format!("{stage}_kernel"), &mut clif)?;

    for &f in &funcs {
        if f == m.entry {
            continue;
        }
        let func = &m.functions[f];
        ctx.func.signature = callee_sig(input.uni, f, func);
        {
            let b = FunctionBuilder::new(&mut ctx.func, fctx);
            build_callee(b, &sc, f, jm, &ids, sample)?;
        }
        kernel_insts += define(jm, ctx, ids[&f], &format!("{stage}_fn{}", f.0), &mut clif)?;
    }

    let mut prologue = None;
    let mut prologue_insts = 0;
    if input.derived.words > 0 {
        let id = jm.declare_function(
            &format!("{stage}_prologue"),
            Linkage::Export,
            &sig(&[types::I64; 2], &[]),
        )?;
        ctx.func.signature = sig(&[types::I64; 2], &[]);
        {
            let b = FunctionBuilder::new(&mut ctx.func, fctx);
            build_prologue(b, &sc, &funcs)?;
        }
        prologue_insts = define(jm, ctx, id, &format!("{stage}_prologue"), &mut clif)?;
        prologue = Some(id);
    }
    Ok(StageArtifacts {
        kernel,
        prologue,
        clif,
        kernel_insts,
        prologue_insts,
    })
}

fn declare_refs(
    fl: &mut FnLower,
    jm: &mut JITModule,
    ids: &HashMap<FuncId, ClFuncId>,
    sample: Option<(ClFuncId, Option<ClFuncId>)>,
) {
    for (&f, &id) in ids {
        let r = jm.declare_func_in_func(id, fl.b.func);
        fl.callees.insert(f, r);
    }
    fl.sample_fn = sample.map(|(id, _)| jm.declare_func_in_func(id, fl.b.func));
    fl.sample_block_fn = sample
        .and_then(|(_, id)| id)
        .map(|id| jm.declare_func_in_func(id, fl.b.func));
}

/// Loads the uniform and derived block pointers and the loop budget.
fn load_env(fl: &mut FnLower) {
    let flags = fl.mem.uniform;
    fl.uniforms =
        fl.b.ins()
            .load(types::I64, flags, fl.env, layout::ENV_UNIFORMS);
    fl.derived =
        fl.b.ins()
            .load(types::I64, flags, fl.env, layout::ENV_DERIVED);
    let budget =
        fl.b.ins()
            .load(types::I64, fl.mem.ctx, fl.tc, layout::TC_BUDGET);
    fl.b.def_var(fl.budget, budget);
}

/// Per-lane position data of the 4x2 block at `quad` for primitive `prim`.
fn fragment_io(
    fl: &mut FnLower,
    prim: cranelift_codegen::ir::Value,
    quad: cranelift_codegen::ir::Value,
) -> StageIo {
    let fi = fl.mem.input;
    let qx = fl.b.ins().load(types::I32, fi, quad, layout::FQ_X);
    let qy = fl.b.ins().load(types::I32, fi, quad, layout::FQ_Y);
    let rx = fl.b.ins().load(types::I32, fi, prim, layout::FP_REF_X);
    let ry = fl.b.ins().load(types::I32, fi, prim, layout::FP_REF_Y);
    let lanes = fl.vconst4(
        types::F32X4,
        [
            0.0f32.to_bits(),
            1.0f32.to_bits(),
            2.0f32.to_bits(),
            3.0f32.to_bits(),
        ],
    );
    let one = fl.vf(1.0);
    let splat_int = |fl: &mut FnLower, i| {
        let f = fl.b.ins().fcvt_from_sint(types::F32, i);
        fl.b.ins().splat(types::F32X4, f)
    };
    let dxi = fl.b.ins().isub(qx, rx);
    let dyi = fl.b.ins().isub(qy, ry);
    let fx0 = splat_int(fl, dxi);
    let fx = fl.b.ins().fadd(fx0, lanes);
    let fy_lo = splat_int(fl, dyi);
    let fy_hi = fl.b.ins().fadd(fy_lo, one);
    let px0 = splat_int(fl, qx);
    let px = fl.b.ins().fadd(px0, lanes);
    let py_lo = splat_int(fl, qy);
    let py_hi = fl.b.ins().fadd(py_lo, one);
    let w = fl.plane_at(prim, layout::FP_W, (fx, fx), (fy_lo, fy_hi));
    let inv_w = (fl.b.ins().fdiv(one, w.0), fl.b.ins().fdiv(one, w.1));
    let planes = fl.b.ins().load(types::I64, fi, prim, layout::FP_INPUTS);
    StageIo::Fragment {
        prim,
        planes,
        fx: (fx, fx),
        fy: (fy_lo, fy_hi),
        px: (px, px),
        py: (py_lo, py_hi),
        inv_w,
        w,
    }
}

/// Sets `status |= STATUS_LOOP_LIMIT` and stores the budget back.
fn emit_abort_state(fl: &mut FnLower) {
    let budget = fl.b.use_var(fl.budget);
    fl.b.ins()
        .store(fl.mem.ctx, budget, fl.tc, layout::TC_BUDGET);
    let st =
        fl.b.ins()
            .load(types::I32, fl.mem.ctx, fl.tc, layout::TC_STATUS);
    let st =
        fl.b.ins()
            .bor_imm_s(st, tessera_raster::abi::STATUS_LOOP_LIMIT as i64);
    fl.b.ins().store(fl.mem.ctx, st, fl.tc, layout::TC_STATUS);
}

fn shared_block(fl: &mut FnLower, sc: &StageCtx) {
    let bytes = shared_globals_bytes(sc);
    if bytes > 0 {
        let ss =
            fl.b.create_sized_stack_slot(StackSlotData::new(StackSlotKind::ExplicitSlot, bytes, 4));
        fl.globals_ptr = Some(fl.b.ins().stack_addr(types::I64, ss, 0));
    }
}

/// Zeroes the shared-globals block (main owns it).
fn zero_shared(fl: &mut FnLower, sc: &StageCtx) {
    if let Some(p) = fl.globals_ptr {
        let z = fl.vi(0);
        for k in 0..(shared_globals_bytes(sc) as i32 / 16) {
            fl.b.ins().store(fl.mem.stack, z, p, k * 16);
        }
    }
}

/// Stores every output slot of the module from its output variable.
fn write_outputs(
    fl: &mut FnLower,
    sc: &StageCtx,
    mut dest: impl FnMut(u32) -> Option<(cranelift_codegen::ir::Value, i32)>,
) -> Result<(), JitError> {
    let flags = fl.mem.output;
    for (g, decl) in sc.module.globals.entries() {
        let VarKind::Output { base } = decl.kind else {
            continue;
        };
        for k in 0..decl.len {
            let Some((ptr, off)) = dest(base + k) else {
                continue;
            };
            let t = sc
                .module
                .outputs
                .get((base + k) as usize)
                .map_or(ScalarType::Float, |o| o.ty);
            let v = fl.load_var(ir::VarRef::Global(g), &ir::Index::Const(k), t)?;
            let (lo, hi) = fl.vec(v, t);
            fl.b.ins().store(flags, lo, ptr, off);
            fl.b.ins().store(flags, hi, ptr, off + 16);
        }
    }
    Ok(())
}

fn build_kernel(
    mut b: FunctionBuilder,
    sc: &StageCtx,
    input: &StageInput,
    jm: &mut JITModule,
    ids: &HashMap<FuncId, ClFuncId>,
    sample: Option<(ClFuncId, Option<ClFuncId>)>,
) -> Result<(), JitError> {
    let entry = b.create_block();
    b.append_block_params_for_function_params(entry);
    b.switch_to_block(entry);
    b.seal_block(entry);
    let params = b.block_params(entry).to_vec();
    let exit = b.create_block();
    let abort = b.create_block();
    let mut fl = FnLower::new(
        b,
        sc,
        sc.module.entry,
        FnKind::Main,
        params[0],
        params[1],
        exit,
        abort,
    )?;
    load_env(&mut fl);
    declare_refs(&mut fl, jm, ids, sample);
    shared_block(&mut fl, sc);
    fl.init_vars(true)?;
    let ones = fl.ones();
    fl.set_mask(fl.exec, ones);
    fl.full = true;
    let body = &sc.module.main().body;
    match sc.module.stage {
        Stage::Fragment => {
            let (prim, quad) = (params[2], params[3]);
            fl.io = fragment_io(&mut fl, prim, quad);
            fl.stage_ptrs = (prim, quad);
            fl.alive = Some(fl.new_mask(ones));
            fl.zero_vars();
            zero_shared(&mut fl, sc);
            if fl.lower_block(body)? != Flow::Closed {
                fl.b.ins().jump(exit, &[]);
            }
            fl.b.seal_block(exit);
            fl.b.switch_to_block(exit);
            let (colors, depth) = (input.color_outputs, input.depth_slot);
            write_outputs(&mut fl, sc, |slot| {
                layout::frag_output_offset(slot, colors, depth).map(|o| (quad, o))
            })?;
            let alive = fl.alive.map(|a| fl.get_mask(a)).unwrap_or(ones);
            let lo = fl.b.ins().vhigh_bits(types::I32, alive.0);
            let hi = fl.b.ins().vhigh_bits(types::I32, alive.1);
            let hi = fl.b.ins().ishl_imm_u(hi, 4);
            let bits = fl.b.ins().bor(lo, hi);
            let inm =
                fl.b.ins()
                    .load(types::I32, fl.mem.output, quad, layout::FQ_MASK);
            let outm = fl.b.ins().band(bits, inm);
            fl.b.ins().store(fl.mem.output, outm, quad, layout::FQ_MASK);
            let budget = fl.b.use_var(fl.budget);
            fl.b.ins()
                .store(fl.mem.ctx, budget, fl.tc, layout::TC_BUDGET);
            fl.b.ins().return_(&[]);
        }
        Stage::Vertex => {
            let batch = params[2];
            let fi = fl.mem.input;
            let count = fl.b.ins().load(types::I32, fi, batch, layout::VB_COUNT);
            let inputs = fl.b.ins().load(types::I64, fi, batch, layout::VB_INPUTS);
            let outputs = fl.b.ins().load(types::I64, fi, batch, layout::VB_OUTPUTS);
            let in_stride = fl.b.ins().load(types::I32, fi, batch, layout::VB_IN_STRIDE);
            let out_stride =
                fl.b.ins()
                    .load(types::I32, fi, batch, layout::VB_OUT_STRIDE);
            let count = fl.b.ins().uextend(types::I64, count);
            let in_stride = fl.b.ins().uextend(types::I64, in_stride);
            let in_stride = fl.b.ins().ishl_imm_u(in_stride, 2);
            let out_stride = fl.b.ins().uextend(types::I64, out_stride);
            let out_stride = fl.b.ins().ishl_imm_u(out_stride, 2);
            let g = fl.b.declare_var(types::I64);
            let zero = fl.b.ins().iconst(types::I64, 0);
            fl.b.def_var(g, zero);
            let head = fl.b.create_block();
            let done = fl.b.create_block();
            let empty = fl.b.ins().icmp_imm_s(IntCC::Equal, count, 0);
            fl.b.ins().brif(empty, done, &[], head, &[]);
            fl.b.switch_to_block(head);
            let gv = fl.b.use_var(g);
            let ioff = fl.b.ins().imul(gv, in_stride);
            let in_ptr = fl.b.ins().iadd(inputs, ioff);
            let ooff = fl.b.ins().imul(gv, out_stride);
            let out_ptr = fl.b.ins().iadd(outputs, ooff);
            fl.io = StageIo::Vertex { inputs: in_ptr };
            let null = fl.b.ins().iconst(types::I64, 0);
            fl.stage_ptrs = (in_ptr, null);
            let ones = fl.ones();
            fl.set_mask(fl.exec, ones);
            fl.full = true;
            fl.zero_vars();
            zero_shared(&mut fl, sc);
            if fl.lower_block(body)? != Flow::Closed {
                fl.b.ins().jump(exit, &[]);
            }
            fl.b.seal_block(exit);
            fl.b.switch_to_block(exit);
            write_outputs(&mut fl, sc, |slot| Some((out_ptr, slot as i32 * V8_BYTES)))?;
            let gv = fl.b.use_var(g);
            let g1 = fl.b.ins().iadd_imm_s(gv, 1);
            fl.b.def_var(g, g1);
            let more = fl.b.ins().icmp(IntCC::UnsignedLessThan, g1, count);
            fl.b.ins().brif(more, head, &[], done, &[]);
            fl.b.seal_block(head);
            fl.b.seal_block(done);
            fl.b.switch_to_block(done);
            let budget = fl.b.use_var(fl.budget);
            fl.b.ins()
                .store(fl.mem.ctx, budget, fl.tc, layout::TC_BUDGET);
            fl.b.ins().return_(&[]);
        }
    }
    fl.b.seal_block(abort);
    fl.b.switch_to_block(abort);
    emit_abort_state(&mut fl);
    fl.b.ins().return_(&[]);
    fl.b.finalize(fl.sc.frontend);
    Ok(())
}

fn build_callee(
    mut b: FunctionBuilder,
    sc: &StageCtx,
    fid: FuncId,
    jm: &mut JITModule,
    ids: &HashMap<FuncId, ClFuncId>,
    sample: Option<(ClFuncId, Option<ClFuncId>)>,
) -> Result<(), JitError> {
    let entry = b.create_block();
    b.append_block_params_for_function_params(entry);
    b.switch_to_block(entry);
    b.seal_block(entry);
    let p = b.block_params(entry).to_vec();
    let exit = b.create_block();
    let abort = b.create_block();
    let mut fl = FnLower::new(b, sc, fid, FnKind::Callee, p[0], p[1], exit, abort)?;
    load_env(&mut fl);
    declare_refs(&mut fl, jm, ids, sample);
    let (a, c, globals, alive_ptr, outs_ptr) = (p[2], p[3], p[4], p[5], p[6]);
    fl.stage_ptrs = (a, c);
    fl.globals_ptr = Some(globals);
    fl.io = match sc.module.stage {
        Stage::Vertex => StageIo::Vertex { inputs: a },
        Stage::Fragment => fragment_io(&mut fl, a, c),
    };
    fl.set_mask(fl.exec, (p[7], p[8]));
    fl.full = false;
    if sc.module.stage == Stage::Fragment {
        let lo = fl.b.ins().load(types::I32X4, fl.mem.stack, alive_ptr, 0);
        let hi = fl.b.ins().load(types::I32X4, fl.mem.stack, alive_ptr, 16);
        fl.alive = Some(fl.new_mask((lo, hi)));
    }
    let func = fl.func;
    let mut k = 9;
    let mut params = Vec::with_capacity(func.params.len());
    for i in 0..func.params.len() {
        if param_is_uniform(sc.uni, fid, func, i as u32) {
            params.push(Val::S(p[k]));
            k += 1;
        } else {
            params.push(Val::V(p[k], p[k + 1]));
            k += 2;
        }
    }
    fl.params = params;
    fl.init_vars(false)?;
    fl.zero_vars();
    if fl.lower_block(&func.body)? != Flow::Closed {
        fl.b.ins().jump(exit, &[]);
    }
    fl.b.seal_block(exit);
    fl.b.switch_to_block(exit);
    fl.full = true;
    for (i, &(local, slot, t)) in func.outs.iter().enumerate() {
        let v = fl.load_var(ir::VarRef::Local(local), &ir::Index::Const(slot), t)?;
        let (lo, hi) = fl.vec(v, t);
        fl.b.ins()
            .store(fl.mem.stack, lo, outs_ptr, i as i32 * V8_BYTES);
        fl.b.ins()
            .store(fl.mem.stack, hi, outs_ptr, i as i32 * V8_BYTES + 16);
    }
    if let Some(alive) = fl.alive {
        let m = fl.get_mask(alive);
        fl.b.ins().store(fl.mem.stack, m.0, alive_ptr, 0);
        fl.b.ins().store(fl.mem.stack, m.1, alive_ptr, 16);
    }
    let budget = fl.b.use_var(fl.budget);
    fl.b.ins()
        .store(fl.mem.ctx, budget, fl.tc, layout::TC_BUDGET);
    let ok = fl.b.ins().iconst(types::I32, 0);
    fl.b.ins().return_(&[ok]);
    fl.b.seal_block(abort);
    fl.b.switch_to_block(abort);
    emit_abort_state(&mut fl);
    let bad = fl.b.ins().iconst(types::I32, 1);
    fl.b.ins().return_(&[bad]);
    fl.b.finalize(fl.sc.frontend);
    Ok(())
}

/// The per-draw prologue: computes every derived value of every function, in program order,
/// as scalars, and stores the ones the kernels read.
fn build_prologue(mut b: FunctionBuilder, sc: &StageCtx, funcs: &[FuncId]) -> Result<(), JitError> {
    let entry = b.create_block();
    b.append_block_params_for_function_params(entry);
    b.switch_to_block(entry);
    b.seal_block(entry);
    let p = b.block_params(entry).to_vec();
    let exit = b.create_block();
    let abort = b.create_block();
    let mut fl = FnLower::new(
        b,
        sc,
        sc.module.entry,
        FnKind::Prologue,
        p[0],
        p[0],
        exit,
        abort,
    )?;
    fl.uniforms = p[0];
    fl.derived = p[1];
    for &f in funcs {
        fl.retarget(f)?;
        let Some(needed) = sc.derived.needed.get(&f) else {
            continue;
        };
        let func = fl.func;
        let mut order = Vec::new();
        visit_stmts(&func.body, &mut |s| {
            if let Stmt::Inst(v) = s {
                if needed.get(*v).copied().unwrap_or(false) {
                    order.push(*v);
                }
            }
        });
        for v in order {
            fl.lower_inst(v)?;
            if let Some(&slot) = sc.derived.values.get(&(f, v)) {
                let x = fl.val(v)?;
                let s = fl.scalar(x);
                fl.b.ins()
                    .store(fl.mem.stack, s, fl.derived, slot as i32 * 4);
            }
        }
    }
    fl.b.ins().return_(&[]);
    // The prologue has no loops; its exit and abort blocks stay empty and unreachable.
    fl.b.seal_block(exit);
    fl.b.seal_block(abort);
    fl.b.finalize(fl.sc.frontend);
    Ok(())
}
