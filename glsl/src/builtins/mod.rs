//! The built-ins of GLSL 1.10/1.20 as data: the functions of chapter 8 ([`functions`],
//! generic signatures expanded into overloads), the special variables, attributes, varyings
//! and constants of chapter 7 ([`variables`]; the uniform state comes from
//! [`crate::uniform_state`]), and what each function computes (`lower`, shared by the constant
//! folder and the IR lowering).
//!
//! Non-goals: the built-ins of GLSL 1.30+ and of extensions other than
//! `GL_ARB_texture_rectangle`, `GL_AMD_shader_trinary_minmax` and `GL_ARB_shader_texture_lod`
//! (whose functions exist only in shaders that enable them, [`functions::Avail::extension`]).

pub mod functions;
pub(crate) mod lower;
pub mod variables;
