//! `tessera-engine`: the OpenGL 2.1 compatibility state machine of Tessera.
//!
//! **Role.** This crate is what an application talks to: a [`Context`] with GL's calls as
//! methods (`ctx.uniform_4fv(loc, 1, &v)`, `ctx.light_fv(gl::LIGHT0, gl::POSITION, &p)`),
//! GL's error model ([`Context::get_error`]), shader and program objects over the GLSL
//! front-end (`tessera_glsl`), uniform storage in each program's packed uniform block, vertex
//! arrays and immediate mode with the vertex fetch into the kernel's SoA layout, matrix
//! stacks, lights, materials, fog, texture objects and environments, the built-in uniform
//! values derived from all that (`gl_NormalMatrix`, `gl_LightSource[i].halfVector`, ...), and
//! fixed-function processing as generated GLSL.
//!
//! **Non-goals.** Display lists, evaluators, selection and feedback, colour-index mode,
//! accumulation buffers, the imaging subset, `glBitmap`/`glDrawPixels`, GL 3.x, and any window
//! system: rendering targets an offscreen framebuffer owned by the rasterizer.
//!
//! **GL subset covered** (every call validates its arguments as the specification says and
//! records `GL_INVALID_ENUM`/`_VALUE`/`_OPERATION`, `GL_STACK_OVERFLOW`/`_UNDERFLOW` or
//! `GL_OUT_OF_MEMORY`; none panics):
//! - shaders and programs: create, source, compile, attach, detach, bind attribute location,
//!   link (a missing stage is generated from fixed-function state), validate, use, delete
//!   with GL's deferred deletion, every `glGetShaderiv`/`glGetProgramiv` query, active
//!   uniforms and attributes ([`objects`]);
//! - uniforms: locations including `t[1]`, `s.f`, `a[2].b`, all `glUniform*` and
//!   `glUniformMatrix*` forms, `glGetUniform*` ([`uniforms`]);
//! - vertex specification: current values, `glBegin`/`glEnd`, vertex arrays in client memory
//!   or buffer objects, generic attributes ([`attribs`], [`buffer`], [`fetch`]);
//! - transformation: matrix stacks, `glRotate`/`glTranslate`/`glScale`/`glOrtho`/`glFrustum`,
//!   `gluPerspective`/`gluLookAt`, user clip planes ([`matrix`], with Mesa's matrix
//!   arithmetic in [`math`]);
//! - lighting, materials, colour material, light model, fog, point parameters, per-fragment
//!   and rasterization state, hints ([`state`]);
//! - textures: 1D, 2D, 3D, cube maps and rectangles, the GL 2.1 internal formats and
//!   `ARB_texture_float`, sub-images, pixel storage, all sampler parameters, mipmap
//!   generation, completeness, eight fixed-function units with environments (including
//!   `GL_COMBINE`) and coordinate generation ([`texture`]);
//! - queries: `glGet*v`, `glIsEnabled`, `glGetString` ([`query`]).
//!
//! **Draw integration** (not in this crate yet): a draw calls [`Context::prepare_draw`] (which
//! selects the executable and packs its uniform block), takes
//! [`Context::current_executable`] (the linked IR program for the JIT and the block for
//! `KernelEnv::uniforms`), fetches vertices with [`Context::fetch_vertices`] /
//! [`Context::fetch_immediate`] into the kernel ABI's layout, binds the textures that the
//! program's samplers name ([`Context::sampler_texture`]), and rasterizes with
//! [`Context::raster_state`] and [`Context::draw_config`] (back colours, point size source,
//! clip planes). Reading pixels back will convert the rasterizer's framebuffer
//! to an `image::RgbaImage`.
//!
//! Once the draw path lands, rendering a lit torus and reading the pixels takes about ten
//! lines (the example is not compiled yet because `draw_elements` and `read_pixels` do not
//! exist):
//!
//! ```ignore
//! use tessera_engine::{gl, Context};
//! let mut ctx = Context::new();
//! ctx.viewport(0, 0, 256, 256);
//! ctx.matrix_mode(gl::PROJECTION);
//! ctx.glu_perspective(45.0, 1.0, 1.0, 100.0);
//! ctx.matrix_mode(gl::MODELVIEW);
//! ctx.glu_look_at(0.0, 0.0, 4.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0);
//! ctx.enable(gl::LIGHTING);
//! ctx.enable(gl::LIGHT0);
//! ctx.begin(gl::TRIANGLES); /* glNormal3f / glVertex3f ... */ ctx.end();
//! let image: image::RgbaImage = ctx.read_pixels_rgba8(0, 0, 256, 256);
//! ```

#![warn(missing_docs)]
// `!(x >= 0.0)` is how the argument checks reject NaN together with negative values.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

mod macros;

pub mod aligned;
pub mod attribs;
pub mod buffer;
pub mod context;
mod derived;
pub mod draw;
pub mod error;
pub mod fetch;
pub mod fixed;
pub mod gl;
pub mod math;
pub mod matrix;
pub mod objects;
pub mod output;
pub mod pack;
mod prepare;
pub mod query;
pub mod state;
pub mod texture;
pub mod uniforms;

pub use attribs::{ClientArray, Pointer};
pub use context::Context;
pub use error::GlError;
pub use fetch::{VertexInputs, VertexRange};
pub use output::{ContextError, ContextOptions, Threads};
pub use pack::Executable;
pub use prepare::DrawConfig;
pub use texture::format::Pixels;
