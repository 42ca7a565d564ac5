//! `tessera-glsl`: the GLSL 1.10/1.20 front-end of Tessera.
//!
//! Source strings go through the preprocessor ([`pp`]), the lexer ([`lex`]) and the parser
//! ([`parse`]) into an [`ast::Ast`]; the checker ([`sema`]) resolves names and types ([`types`])
//! against the built-in tables ([`builtins`], [`uniform_state`]) and lowers the shader to the scalar,
//! typed IR ([`ir`], semantics in `docs/ir.md`); the linker ([`link`]) joins the shaders of a
//! program, assigns the uniform block layout and the varying slots, runs the optimisation
//! passes ([`opt`]) and the uniformity analysis ([`analysis`]), and validates the result
//! ([`valid`]). [`interp`] is the reference interpreter of the IR, the oracle for the JIT;
//! [`text`] prints and parses the IR's textual form for snapshots and reproducers.
//!
//! Non-goals: GLSL 1.30 and later, GLSL ES, SPIR-V.
//!
//! ```text
//! compile(Stage, &[source])  -> Shader  (info log, ok)
//! link(&[&Shader], &options) -> Result<Program, info log>
//! ```

#![warn(missing_docs)]

pub mod affine;
pub mod analysis;
pub mod arb;
pub mod arena;
pub mod ast;
pub mod builtins;
pub mod coarse;
pub mod diag;
pub mod interp;
pub mod ir;
pub mod lex;
pub mod link;
pub mod opt;
pub mod parse;
pub mod pp;
pub mod program;
pub mod sema;
pub mod text;
pub mod types;
pub mod uniform_state;
pub mod valid;

pub use ir::Stage;
pub use link::{fixed_function_stand_in, link, LinkOptions};
pub use program::Program;
pub use sema::{compile, Shader};
