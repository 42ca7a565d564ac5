//! Dead-code elimination on the CLIF of one function, before Cranelift compiles it.
//!
//! At `opt_level=none` Cranelift runs no DCE: its lowering skips unused pure instructions but
//! still lowers every load, and every instruction costs time in each pass that walks the
//! function. The lowering emits some values that a given program never reads (the fragment
//! position data, the uniform and derived block pointers, the zero constants of variables that
//! are always written first), so removing them here makes compiles cheaper without changing
//! the generated code's behaviour.
//!
//! Removed: instructions whose results are all unused and that Cranelift itself calls pure
//! (no side effect and no trap, or a `readonly notrap` load), repeated until
//! nothing changes, in one backward walk per block plus a worklist.

use cranelift_codegen::entity::EntityRef as _;
use cranelift_codegen::ir::{Function, Inst, InstructionData, Opcode, Value};

/// Cranelift's `inst_predicates::is_pure_for_egraph` (not public): no side effect, no trap, or
/// a load that can neither trap nor see a store.
fn is_pure(func: &Function, inst: Inst) -> bool {
    let data = &func.dfg.insts[inst];
    let op = data.opcode();
    if let InstructionData::Load {
        opcode: Opcode::Load,
        flags,
        ..
    } = *data
    {
        let f = func.dfg.mem_flags[flags];
        return f.readonly() && f.notrap();
    }
    !(op.is_call()
        || op.is_branch()
        || op.is_terminator()
        || op.is_return()
        || op.can_trap()
        || op.other_side_effects()
        || op.can_store()
        || op.can_load())
}

/// Removes dead pure instructions from `func`; returns how many were removed.
pub(crate) fn run(func: &mut Function) -> usize {
    let n_values = func.dfg.num_values();
    let mut uses = vec![0u32; n_values];
    let mut insts: Vec<Inst> = Vec::new();
    for block in func.layout.blocks() {
        for inst in func.layout.block_insts(block) {
            insts.push(inst);
            for v in func.dfg.inst_values(inst) {
                let v = func.dfg.resolve_aliases(v);
                uses[v.index()] += 1;
            }
        }
    }
    let dead = |func: &Function, uses: &[u32], inst: Inst| {
        let results = func.dfg.inst_results(inst);
        !results.is_empty() && results.iter().all(|r| uses[r.index()] == 0) && is_pure(func, inst)
    };
    let mut removed = 0;
    // Walking backwards sees a value's uses before its definition, so most chains of dead
    // instructions go in this one pass; the worklist catches definitions that were visited
    // before their last use died (a use in a later block).
    let mut work: Vec<Inst> = Vec::new();
    let erase = |func: &mut Function, uses: &mut [u32], inst: Inst, work: &mut Vec<Inst>| {
        let args: Vec<Value> = func.dfg.inst_values(inst).collect();
        for v in args {
            let v = func.dfg.resolve_aliases(v);
            uses[v.index()] -= 1;
            if uses[v.index()] == 0 {
                if let Some(def) = func.dfg.value_def(v).inst() {
                    work.push(def);
                }
            }
        }
        func.layout.remove_inst(inst);
    };
    for &inst in insts.iter().rev() {
        if dead(func, &uses, inst) {
            erase(func, &mut uses, inst, &mut work);
            removed += 1;
        }
    }
    while let Some(inst) = work.pop() {
        if func.layout.inst_block(inst).is_some() && dead(func, &uses, inst) {
            erase(func, &mut uses, inst, &mut work);
            removed += 1;
        }
    }
    removed
}
