//! `tessera-engine`: the OpenGL 2.1 compatibility state machine of Tessera.
//!
//! **Role.** This crate is what an application talks to: a [`Context`] with GL's calls as
//! methods (`ctx.uniform_4fv(loc, 1, &v)`, `ctx.light_fv(gl::LIGHT0, gl::POSITION, &p)`),
//! GL's error model ([`Context::get_error`]), shader and program objects over the GLSL
//! front-end (`tessera_glsl`), uniform storage in each program's packed uniform block, vertex
//! arrays and immediate mode with the vertex fetch into the rasterizer's layout, matrix
//! stacks, lights, materials, fog, texture objects and environments, the built-in uniform
//! values derived from all that (`gl_NormalMatrix`, `gl_LightSource[i].halfVector`, ...), and
//! fixed-function processing as generated GLSL.
//!
//! **Non-goals.** Colour-index mode, the imaging subset, compressed texture formats, GL 3.x,
//! and any window system: rendering targets the offscreen framebuffer the context owns, or
//! its framebuffer objects.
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
//!   and rasterization state, hints ([`fixed_state`]);
//! - textures: 1D, 2D, 3D, cube maps and rectangles, the GL 2.1 internal formats and
//!   `ARB_texture_float`, sub-images, pixel storage, all sampler parameters, mipmap
//!   generation, completeness, eight fixed-function units with environments (including
//!   `GL_COMBINE`) and coordinate generation ([`texture`]);
//! - framebuffer objects (`ARB_framebuffer_object` on 2.1): renderbuffers, texture
//!   attachments (render to texture), completeness, `glDrawBuffers`/`glReadBuffer` with
//!   multiple render targets, `glBlitFramebuffer`, 4x multisample renderbuffers drawn one
//!   sample plane per rasterizer pass and resolved by blits ([`fbo`]);
//! - display lists: every compiled call, geometry gathered into vertex arrays, nesting,
//!   `glCallLists` of every type ([`lists`]); share groups ([`share`]);
//! - queries: `glGet*v`, `glIsEnabled`, `glGetString` ([`query`]), the integer and double
//!   forms of the parameter getters ([`getters`]), occlusion queries ([`queries`]);
//! - attribute stacks: `glPushAttrib`/`glPopAttrib`, `glPushClientAttrib`/`glPopClientAttrib`
//!   ([`attrib_stack`]);
//! - buffer mapping (`glMapBuffer`, [`buffer`]), `glInterleavedArrays` and the multi-draws
//!   ([`array_helpers`]), `glLogicOp` and the colour-index state of an RGBA context
//!   ([`color_ops`]);
//! - drawing: `glDrawArrays`, `glDrawElements`, `glDrawRangeElements` and `glEnd` in every
//!   primitive mode ([`draw`]), `glClear`, the image and PNG ([`framebuffer`]); context creation and options ([`options`]);
//! - pixels: the raster position (`glRasterPos`, `glWindowPos`), `glDrawPixels`, `glBitmap`,
//!   `glCopyPixels`, `glReadPixels` with every format and type, pixel transfer and maps,
//!   `glPixelZoom`, `glRect`, `glCopyTexImage`/`glCopyTexSubImage`, `glGetTexImage`, and the
//!   accumulation buffer ([`pixel`]);
//! - render modes: selection and feedback ([`feedback`]); evaluators ([`eval`]).
//!
//! **Rendering.** [`Context::with_framebuffer`] makes a context current on an offscreen
//! surface (RGBA8, optional 24-bit depth and 8-bit stencil; viewport and scissor box the
//! whole surface). A draw selects and packs the executable ([`Context::prepare_draw`]),
//! compiles it with the context's `tessera_jit::Jit` at its first use (the kernels are kept
//! in the executable, and the JIT's cache shares identical programs), runs the per-draw
//! uniform prologue, binds the textures the samplers name, fetches the vertices and hands
//! one `tessera_raster::Draw` to the rasterizer. GL errors are recorded as in C; failures GL
//! has no error for (a kernel exceeding the loop budget, a program the JIT rejects) are
//! reported by [`Context::draw_arrays_checked`] and [`Context::last_draw_failure`].
//!
//! **Threads.** A context draws on the rayon pool of the calling thread by default
//! ([`Threads::Caller`]: rayon's global pool, or the pool a caller runs it in, so hundreds
//! of contexts can share one pool), or on a pool it owns ([`Threads::Own`], through
//! [`Context::with_options`] or [`Context::set_threads`]). Results do not depend on the
//! choice. Contexts can share one JIT (`ContextOptions::jit`), and with it its compile cache.
//!
//! **Precision.** Programs compile at the context's [`Precision`] tier
//! ([`ContextOptions::precision`], [`Context::set_precision`]) or their own
//! ([`Context::set_program_precision`]); [`Context::set_reference_shading`] runs them on the
//! reference interpreter in f64 instead (module [`mod@reference`]), the yardstick of the tiers.
//! A tier is a promise about error; each draw makes the approximations ([`Knobs`]) of its
//! program's tier, unless [`ContextOptions::knobs`] or [`Context::set_knobs`] name others
//! (`docs/accuracy.md` has each knob's bound and measured trade).
//! A `Context` is `Send`: one thread uses it at a time, as a GL context is current on one
//! thread.
//!
//! Rendering a lit quad and reading its pixels:
//!
//! ```
//! use tessera_engine::{gl, Context};
//! let mut ctx = Context::with_framebuffer(64, 64, true);
//! ctx.enable(gl::LIGHTING);
//! ctx.enable(gl::LIGHT0);
//! ctx.clear(gl::COLOR_BUFFER_BIT | gl::DEPTH_BUFFER_BIT);
//! ctx.begin(gl::QUADS);
//! ctx.normal_3f(0.0, 0.0, 1.0);
//! for (x, y) in [(-0.5, -0.5), (0.5, -0.5), (0.5, 0.5), (-0.5, 0.5)] { ctx.vertex_2f(x, y); }
//! ctx.end();
//! let rgba: Vec<u8> = ctx.read_pixels_rgba8(0, 0, 64, 64); // bottom row first
//! // Light 0 from +z on the default material: 0.2 * 0.2 ambient + 0.8 diffuse = 0.84;
//! // alpha is the diffuse material's, 1.
//! assert_eq!(&rgba[(32 * 64 + 32) * 4..][..4], &[214, 214, 214, 255]);
//! ```

#![warn(missing_docs)]
// `!(x >= 0.0)` is how the argument checks reject NaN together with negative values.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

mod macros;

pub mod aligned;
pub mod arb_program;
pub mod array_helpers;
pub mod attrib_stack;
pub mod attribs;
pub mod buffer;
pub mod color_clamp;
pub mod color_ops;
pub mod context;
pub mod cull;
mod derived;
pub mod draw;
pub mod error;
pub mod eval;
pub mod fbo;
pub mod feedback;
pub mod fetch;
pub mod fixed;
pub mod fixed_state;
pub mod framebuffer;
pub mod getters;
pub mod gl;
pub mod lists;
pub mod math;
pub mod matrix;
pub mod objects;
pub mod options;
pub mod pack;
pub mod pixel;
mod prepare;
pub mod queries;
pub mod query;
pub mod reference;
pub mod share;
pub mod texture;
pub mod uniforms;

pub use attribs::{ClientArray, Pointer};
pub use context::Context;
pub use error::GlError;
pub use fetch::{VertexInputs, VertexRange};
pub use options::{ContextError, ContextOptions, Threads, MAX_SURFACE_SIZE};
pub use pack::Executable;
pub use prepare::DrawConfig;
pub use share::ShareGroup;
pub use tessera_jit::{Knobs, Precision};
pub use tessera_raster::{
    ColorFormat, ColorPixels, ColorPixelsMut, DepthFormat, DepthPixels, Framebuffer,
};
pub use texture::format::Pixels;
