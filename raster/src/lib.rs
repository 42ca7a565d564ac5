//! `tessera-raster`: everything after vertex shading, and the kernel ABI.
//!
//! Knows nothing of GLSL or Cranelift: kernels are `extern "C"` functions over the
//! `#[repr(C)]` types of [`abi`], written in Rust for this crate's tests.

#![warn(missing_docs)]

pub mod abi;
pub mod fpenv;
pub mod limits;
