//! `tessera-raster`: everything after vertex shading, and the kernel ABI.
//!
//! Knows nothing of GLSL or Cranelift: kernels are `extern "C"` functions over the
//! `#[repr(C)]` types of [`abi`], written in Rust for this crate's tests.

#![warn(missing_docs)]

pub mod abi;
mod bin;
mod blend;
mod clip;
mod depth;
pub mod draw;
pub mod fpenv;
pub mod framebuffer;
pub mod kernel;
pub mod limits;
mod prim;
mod sched;
mod setup;
pub mod state;
mod stencil;
mod tile;
mod vertex;

pub use draw::{
    Draw, DrawError, DrawStats, Elements, FragInput, FragmentKernel, Program, VertexKernel,
    VertexOutputs,
};
pub use framebuffer::{ColorFormat, DepthFormat, Framebuffer, FramebufferError};
pub use sched::{draw, Renderer, TileOrder};
pub use state::RasterState;
