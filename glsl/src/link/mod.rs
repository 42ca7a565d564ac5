//! The linker: joins the shaders of a program. (Being written.)

use crate::ir::Stage;
use crate::program::Program;
use crate::sema::Shader;

/// Options of a link (`glBindAttribLocation` calls made before `glLinkProgram`, ...).
#[derive(Clone, Debug, Default)]
pub struct LinkOptions {
    /// `(name, location)` pairs from `glBindAttribLocation`.
    pub attrib_bindings: Vec<(String, u32)>,
    /// The stage whose shader the caller generated to stand in for fixed-function processing.
    pub generated_stage: Option<Stage>,
}

/// Links shaders into a program, or returns the link info log.
pub fn link(shaders: &[&Shader], options: &LinkOptions) -> Result<Program, String> {
    let _ = (shaders, options);
    Err("error: the linker is not implemented yet\n".into())
}
