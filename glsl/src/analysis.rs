//! Analyses over the IR that the JIT consumes: the uniformity classification (`docs/ir.md`,
//! "Uniformity").

/// How a value or variable varies across the lanes of a kernel call.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Class {
    /// A compile-time constant.
    Constant,
    /// Computed from uniforms and constants only, by pure arithmetic: hoistable per draw.
    PerDraw,
    /// The same in every lane of one call (a scalar), but not hoistable.
    Uniform,
    /// May differ per lane.
    Varying,
}

/// Uniformity of one function.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct FunctionInfo {
    /// Class of every value, indexed by `ValueId`.
    pub values: Vec<Class>,
    /// Class of every local variable (all its slots).
    pub locals: Vec<Class>,
    /// For each `If` and `Loop` statement, in pre-order (a statement before its children,
    /// `then_` before `else_`, `body` before `continuing`): whether it is uniform, i.e. its
    /// condition is uniform and no lane can leave it by a divergent `Break`, `Continue`,
    /// `Return` or `Discard`.
    pub control: Vec<bool>,
}

/// Uniformity of a module.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Uniformity {
    /// Per function, indexed by `FuncId`.
    pub functions: Vec<FunctionInfo>,
    /// Class of every global variable.
    pub globals: Vec<Class>,
}
