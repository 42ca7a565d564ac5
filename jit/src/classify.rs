//! The uniformity classes the JIT compiles with.
//!
//! `glsl::analysis` owns the real classification (`docs/ir.md`, "Uniformity"). Until its
//! `uniformity` function lands this module supplies a conservative one that is correct for
//! every module: constants are `Constant`; pure arithmetic over uniforms and constants is
//! `PerDraw` (so the per-draw prologue is exercised); everything else, every variable and every
//! control statement is `Varying`/divergent. Being conservative only costs speed.

use glsl::analysis::{Class, FunctionInfo, Uniformity};
use glsl::ir::{Index, Module, Op, Stmt};

use crate::layout::visit_stmts;

/// A conservative classification of `module`.
pub(crate) fn uniformity(module: &Module) -> Uniformity {
    let functions = module
        .functions
        .iter()
        .map(|f| {
            let mut values: Vec<Class> = Vec::with_capacity(f.insts.len());
            for inst in &f.insts {
                let get = |v: glsl::ir::ValueId| values.get(v.0 as usize).copied().unwrap_or(Class::Varying);
                let class = match &inst.op {
                    Op::ConstF(_) | Op::ConstI(_) | Op::ConstB(_) => Class::Constant,
                    Op::Uniform { index: Index::Const(_), .. } => Class::PerDraw,
                    Op::Uniform { index: Index::Dynamic { index, .. }, .. } => get(*index).max(Class::PerDraw),
                    Op::Unary(_, a) | Op::Extract(a, _) => get(*a),
                    Op::Binary(_, a, b) => get(*a).max(get(*b)),
                    Op::Select(a, b, c) | Op::Fma(a, b, c) => get(*a).max(get(*b)).max(get(*c)),
                    Op::Noise { args, .. } => args.iter().map(|a| get(*a)).max().unwrap_or(Class::Constant),
                    Op::Param(_) | Op::Input(_) | Op::FragInput(_) | Op::Load { .. } | Op::Texture(_) => {
                        Class::Varying
                    }
                };
                values.push(class);
            }
            let mut control = 0;
            visit_stmts(&f.body, &mut |s| {
                if matches!(s, Stmt::If { .. } | Stmt::Loop { .. }) {
                    control += 1;
                }
            });
            FunctionInfo {
                values,
                locals: vec![Class::Varying; f.locals.len()],
                control: vec![false; control],
            }
        })
        .collect();
    Uniformity {
        functions,
        globals: vec![Class::Varying; module.globals.len()],
    }
}
