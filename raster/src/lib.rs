//! `tessera-raster`: everything after vertex shading, and the kernel ABI.
//!
//! Role: given compiled kernels and GL 2.x raster state as plain data, draw into a
//! [`Framebuffer`]. It shades vertices, assembles every GL 2.x primitive mode, clips in
//! homogeneous space, sets up fixed-point edge functions and perspective-correct planes, bins
//! into 64x64 tiles and rasterizes each tile on its own rayon task, running the fragment
//! kernel on 4x2 blocks and the raster operations in GL's order. The shape is llvmpipe's
//! (scene → bins → tiles), with the front half (vertex shading, setup, binning) parallel too.
//!
//! Non-goals: GLSL and Cranelift (kernels are `extern "C"` functions over the `#[repr(C)]`
//! types of [`abi`]; this crate's tests write them in Rust), GL's state machine and texture
//! objects (the `engine` crate), multisample storage (the engine draws a multisample
//! framebuffer as one pass per sample, moved by [`RasterState::window_offset`]), polygon
//! antialiasing, dithering, accumulation. Polygon modes (with edge flags), polygon offset,
//! wide, stippled and antialiased lines, antialiased points and polygon stipple are drawn;
//! fill-mode triangles take the same path as without them.
//!
//! Measured: filling 1920x1080 with two triangles and a flat kernel costs 66 ms of CPU per
//! frame on one thread (31.6 Mpixels per CPU-second; the kernels and scenes of
//! `benches/benches/raster.rs`, timed on the 2-core machine under a load average of 16 from
//! other builds, so wall-clock figures were 10x worse and are not representative).
//!
//! # A draw
//!
//! ```text
//! let program = unsafe { Program::new(vertex_kernel, fragment_kernel, env) }; // the ABI contract
//! let draw = Draw { program: &program, vertices, elements, mode, outputs, inputs, state, loop_budget };
//! let stats = renderer.draw(&mut framebuffer, &draw)?;      // or raster::draw(fb, &draw, pool)
//! ```
//!
//! - [`Draw`]: vertex data (`n_inputs` floats per vertex), [`Elements`] (a range or u8/u16/u32
//!   indices), the [`pipeline_state::PrimitiveMode`], where the vertex kernel put position, point size
//!   and clip vertex ([`VertexOutputs`]), the fragment input map ([`FragInput`]: front slot,
//!   optional back slot, colour and clamp flags) and all [`RasterState`].
//! - [`Renderer`] owns a rayon pool of a chosen size; [`draw()`] uses a pool you pass (or the
//!   global one). Results are bit-identical for every thread count and tile order.
//! - Errors ([`DrawError`]) are data: bad slots, indices beyond the vertex data, ragged
//!   vertex data, a kernel's loop-limit status. No input makes a draw panic.
//! - [`kernel`] evaluates the ABI's planes for a 4x2 block, for kernels written in Rust.
//! - [`fpenv::FtzGuard`] sets FTZ|DAZ around kernel calls; anyone calling kernels uses it.
//!
//! Stages, one module each: `vertex` shading and reuse, `prim` assembly, `clip`,
//! `setup`, `bin`, `tile` (descent, lines, points, fragment pipeline), `stencil`, `depth`,
//! `blend`, [`framebuffer`], `sched` (the phases on the pool), [`limits`]; `avx2` holds the
//! 256-bit builds of the hot per-block loops (depth test, colour store, coverage, block
//! classification, small-triangle masks), chosen at run time when the CPU has AVX2 and
//! `TESSERA_CPU=baseline` is not set, bit for bit the baseline loops.

#![warn(missing_docs)]

pub mod abi;
mod avx2;
mod bin;
mod blend;
mod block;
mod clip;
mod depth;
pub mod draw;
pub mod feedback;
pub mod fpenv;
pub mod framebuffer;
pub mod kernel;
pub mod limits;
pub mod pipeline_state;
mod prim;
mod sched;
mod setup;
mod stencil;
mod tile;
mod vertex;

pub use draw::{
    early_fragment_tests, Draw, DrawError, DrawStats, Elements, FragInput, FragmentKernel, Program,
    VertexKernel, VertexOutputs,
};
pub use framebuffer::{
    ColorFormat, ColorPixels, ColorPixelsMut, DepthFormat, DepthPixels, DepthPixelsMut,
    Framebuffer, FramebufferError,
};
pub use pipeline_state::RasterState;
pub use sched::{draw, Renderer, TileOrder};
