//! The checker: names, types, built-ins, constant folding of constant expressions, and the
//! lowering of a checked shader to the IR. (Being written: `compile` reports "not implemented".)

use crate::diag::{Diagnostic, Diagnostics, Kind, Loc, Severity, Span};
use crate::ir::Stage;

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
}

/// Compiles the source strings of one shader (`glShaderSource` + `glCompileShader`).
pub fn compile(stage: Stage, sources: &[&str]) -> Shader {
    let _ = sources;
    let mut diagnostics = Diagnostics::default();
    diagnostics.push(Diagnostic {
        severity: Severity::Error,
        kind: Kind::Unsupported,
        message: "the GLSL checker is not implemented yet".into(),
        span: Some(Span {
            start: Loc { source: 0, line: 1, col: 1 },
            end: Loc { source: 0, line: 1, col: 1 },
        }),
        notes: Vec::new(),
    });
    Shader {
        stage,
        version: 110,
        ok: false,
        info_log: diagnostics.render(),
        diagnostics,
    }
}
