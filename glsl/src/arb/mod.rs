//! The ARB assembly languages (`GL_ARB_vertex_program`, `GL_ARB_fragment_program`,
//! `GL_ARB_fragment_program_shadow`) as a second front-end into the same typed IR.
//!
//! A program string is tokenized ([`lex`]), parsed and checked against the grammar and the
//! resource limits of its target, and translated ([`translate`]) into GLSL 1.20 source in
//! which:
//! - each instruction is one statement on `vec4` values, written to follow the pseudo-code
//!   of the specifications exactly (scalar operands take one component, `RSQ` and `LOG` the
//!   absolute value, `LIT` clamps the exponent to ±128 and takes 0^0 = 1, `SWZ` builds its
//!   components from 0, 1 and signed source components, `TXP` divides by q, `KIL` discards
//!   when any component is negative);
//! - the state bindings read the GLSL built-in uniforms (`state.matrix.mvp.row[1]` is row 1
//!   of `gl_ModelViewProjectionMatrix`, `state.light[2].half` is `gl_LightSource[2]
//!   .halfVector`, ...), so the engine's state packing serves them unchanged;
//! - `program.env[n]` / `program.local[n]` are elements of the reserved uniform arrays named
//!   by [`param_array_name`], which the engine fills from the program object before a draw;
//! - `state.matrix.program[n]` reads the reserved array [`PROGRAM_MATRIX_ARRAY`];
//! - `vertex.attrib[n]` is a reserved attribute bound to generic location `n` (0 is
//!   `gl_Vertex`), and `texture[n]` a reserved sampler set to unit `n`.
//!
//! The generated source is compiled by [`crate::compile`] like an application shader, so the
//! JIT, the packing, the rasterizer and the reference interpreter are shared. Source that
//! does not compile is an internal error, never the application's (the tests compile every
//! instruction and binding).
//!
//! Not supported (a load error naming it): `state.matrix.palette[n]` (`ARB_matrix_palette`),
//! `state.matrix.modelview[n]` for n > 0, `vertex.weight` and
//! `vertex.matrixindex` (`ARB_vertex_blend`), `result.color[n]` (`ARB_draw_buffers`).

mod lex;
#[cfg(test)]
mod tests;
mod translate;

pub use translate::translate;

/// Which language a program is written in.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Target {
    /// `!!ARBvp1.0`.
    Vertex,
    /// `!!ARBfp1.0`.
    Fragment,
}

/// A load error: `GL_PROGRAM_ERROR_POSITION_ARB` and `GL_PROGRAM_ERROR_STRING_ARB`.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ArbError {
    /// Byte offset in the program string of the token the error was found at.
    pub position: usize,
    /// What is wrong.
    pub message: String,
}

impl std::fmt::Display for ArbError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "error at byte {}: {}", self.position, self.message)
    }
}

/// The resource limits of a target (`GL_MAX_PROGRAM_*_ARB`); native limits are the same.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Limits {
    /// `GL_MAX_PROGRAM_INSTRUCTIONS_ARB`.
    pub instructions: u32,
    /// `GL_MAX_PROGRAM_ALU_INSTRUCTIONS_ARB` (fragment programs).
    pub alu_instructions: u32,
    /// `GL_MAX_PROGRAM_TEX_INSTRUCTIONS_ARB` (fragment programs).
    pub tex_instructions: u32,
    /// `GL_MAX_PROGRAM_TEX_INDIRECTIONS_ARB` (fragment programs).
    pub tex_indirections: u32,
    /// `GL_MAX_PROGRAM_TEMPORARIES_ARB`.
    pub temporaries: u32,
    /// `GL_MAX_PROGRAM_PARAMETERS_ARB`.
    pub parameters: u32,
    /// `GL_MAX_PROGRAM_ATTRIBS_ARB`.
    pub attribs: u32,
    /// `GL_MAX_PROGRAM_ADDRESS_REGISTERS_ARB` (0 for fragment programs).
    pub address_registers: u32,
    /// `GL_MAX_PROGRAM_LOCAL_PARAMETERS_ARB`.
    pub local_parameters: u32,
    /// `GL_MAX_PROGRAM_ENV_PARAMETERS_ARB`.
    pub env_parameters: u32,
}

impl Target {
    /// The limits Tessera advertises: the specifications' minimums raised to Mesa's
    /// software drivers' figures (4096 local parameters, 256 environment parameters), which
    /// piglit's tests rely on (`big-param` binds `program.local[0..1020]`).
    pub fn limits(self) -> Limits {
        match self {
            Target::Vertex => Limits {
                instructions: 4096,
                alu_instructions: 0,
                tex_instructions: 0,
                tex_indirections: 0,
                temporaries: 64,
                parameters: 4096,
                attribs: crate::uniform_state::limits::MAX_VERTEX_ATTRIBS,
                address_registers: 1,
                local_parameters: 4096,
                env_parameters: 256,
            },
            Target::Fragment => Limits {
                instructions: 4096,
                alu_instructions: 4096,
                tex_instructions: 4096,
                tex_indirections: 4096,
                temporaries: 64,
                parameters: 4096,
                attribs: 12,
                address_registers: 0,
                local_parameters: 4096,
                env_parameters: 256,
            },
        }
    }

    /// The header a program string of this target starts with.
    pub fn header(self) -> &'static str {
        match self {
            Target::Vertex => "!!ARBvp1.0",
            Target::Fragment => "!!ARBfp1.0",
        }
    }
}

/// The GLSL name of the uniform array holding `program.env[]` (`env`) or `program.local[]`
/// of a target's programs.
pub fn param_array_name(target: Target, env: bool) -> &'static str {
    match (target, env) {
        (Target::Vertex, true) => "_tessera_ff_arbvp_env",
        (Target::Vertex, false) => "_tessera_ff_arbvp_local",
        (Target::Fragment, true) => "_tessera_ff_arbfp_env",
        (Target::Fragment, false) => "_tessera_ff_arbfp_local",
    }
}

/// `GL_MAX_PROGRAM_MATRICES_ARB`.
pub const MAX_PROGRAM_MATRICES: u32 = 8;

/// The reserved `mat4` uniform array holding the program matrices (`GL_MATRIXi_ARB`),
/// `4 * MAX_PROGRAM_MATRICES` entries: matrix `n` at `4n`, its inverse at `4n + 1`, its
/// transpose at `4n + 2` and its inverse transpose at `4n + 3`. The engine fills it before a
/// draw of a program that declares it.
pub const PROGRAM_MATRIX_ARRAY: &str = "_tessera_ff_arb_matrix";

/// The GLSL name of the attribute `vertex.attrib[n]` (n > 0) reads.
pub fn attrib_name(n: u32) -> String {
    format!("_tessera_ff_arb_attrib{n}")
}

/// What a successfully parsed program uses, as `glGetProgramivARB` reports it, with its
/// GLSL translation.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Translation {
    /// The language.
    pub target: Target,
    /// GLSL 1.20 source of one shader of the target's stage.
    pub glsl: String,
    /// `GL_PROGRAM_INSTRUCTIONS_ARB`.
    pub instructions: u32,
    /// `GL_PROGRAM_ALU_INSTRUCTIONS_ARB`.
    pub alu_instructions: u32,
    /// `GL_PROGRAM_TEX_INSTRUCTIONS_ARB`.
    pub tex_instructions: u32,
    /// `GL_PROGRAM_TEX_INDIRECTIONS_ARB`.
    pub tex_indirections: u32,
    /// `GL_PROGRAM_TEMPORARIES_ARB`.
    pub temporaries: u32,
    /// `GL_PROGRAM_PARAMETERS_ARB`.
    pub parameters: u32,
    /// `GL_PROGRAM_ATTRIBS_ARB`.
    pub attribs: u32,
    /// `GL_PROGRAM_ADDRESS_REGISTERS_ARB`.
    pub address_registers: u32,
    /// `(name, generic index)` of the generic attributes read, for the linker's bindings.
    pub attrib_bindings: Vec<(String, u32)>,
}
