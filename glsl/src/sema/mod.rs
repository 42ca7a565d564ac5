//! The checker: resolves names, types every expression against the built-in tables, folds
//! constant expressions, enforces the rules of GLSL 1.10/1.20 (chapters 4 to 8 of the
//! specifications; Mesa's behaviour where they are open), and produces the checked form
//! ([`hir`]) that the linker lowers to the IR (`lower`).
//!
//! ```text
//! compile(stage, sources) = parse (pp, lex, parse)  ->  check  ->  Shader { ok, info_log, hir }
//! link(shaders)           = plan per stage  ->  lower both stages  ->  opt  ->  Program
//! ```
//!
//! Inside: `check.rs` (scopes, declarations, functions, whole-shader rules), `expr.rs`
//! (operators, constructors, overloads, l-values), `stmt.rs`; `ops.rs` and
//! `builtins::lower` say what operators and built-ins compute, once, over `emit::Emit`, which
//! `const_eval` implements with constants and `lower` with IR instructions.
//!
//! piglit agreement: 176/176 glslparsertest files of GLSL 1.10 and 201/201 of GLSL 1.20
//! (`cargo test -p tessera-glsl --test sema_piglit_compiler`).
//!
//! Errors are [`crate::diag::Diagnostic`]s with spans and Mesa-style messages; the checker reports as
//! many as it can per compile: an erroneous expression gets [`crate::types::Type::Error`],
//! which converts silently so one mistake gives one message. Recursion over the syntax tree
//! is bounded ([`MAX_DEPTH`]), so no input overflows the stack.
//!
//! Non-goals: GLSL 1.30+ rules; optimisation (the IR passes of [`crate::opt`] do it).

mod check;
pub(crate) mod const_eval;
pub(crate) mod emit;
mod expr;
pub mod hir;
pub(crate) mod lower;
pub(crate) mod ops;
mod stmt;

use crate::diag::Diagnostics;
use crate::ir::Stage;
use std::sync::Arc;

/// The deepest nesting of expressions and statements the checker and the lowering accept.
/// Each level costs a few hundred bytes of stack in each pass; 1200 levels (the parser's
/// deepest expression tree plus its deepest statement nesting, 1024 + 128, fit) stay below the
/// 2 MiB of a default thread (`sema_robustness::long_flat_chains_compile` checks 1000).
pub const MAX_DEPTH: u32 = 1200;

/// A compiled shader object: its info log, whether it compiled, and what the linker needs.
#[derive(Clone, Debug)]
pub struct Shader {
    /// The stage.
    pub stage: Stage,
    /// `#version` (110 when absent).
    pub version: u32,
    /// Whether compilation succeeded.
    pub ok: bool,
    /// The info log (Mesa style).
    pub info_log: String,
    /// All diagnostics, for tools that want them as data.
    pub diagnostics: Diagnostics,
    /// The checked shader, for the linker (present when `ok`).
    pub hir: Option<Arc<hir::Hir>>,
}

/// Compiles the source strings of one shader (`glShaderSource` + `glCompileShader`).
pub fn compile(stage: Stage, sources: &[&str]) -> Shader {
    let mut diagnostics = Diagnostics::default();
    let ast = crate::parse::parse(sources, &mut diagnostics);
    let version = ast.version;
    let hir = if diagnostics.has_errors() {
        None
    } else {
        Some(check::check(stage, &ast, &mut diagnostics))
    };
    let ok = !diagnostics.has_errors();
    Shader {
        stage,
        version,
        ok,
        info_log: diagnostics.render(),
        diagnostics,
        hir: if ok { hir.map(Arc::new) } else { None },
    }
}
