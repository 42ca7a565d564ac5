//! `tessera-bench`: Tessera's benchmarks and its independent references, Mesa's llvmpipe (through
//! EGL and desktop OpenGL) and lavapipe (through Vulkan).
//!
//! - [`scene`]: the 17 tutorial scenes of `shaders/tutorial/scene.json` as plain data.
//! - [`mesa`]: [`mesa::MesaGl`], which draws those scenes exactly as a GLUT program of the
//!   tutorial would, on llvmpipe, in process (the `mesa-ref` binary writes the reference images).
//! - [`rgba`], [`stats`]: images (PNG, comparison) and timing statistics shared by the renderers.
//!
//! Mesa is loaded at run time (`libloading`), so this crate builds without Mesa; a missing
//! library is a [`mesa::MesaError`] naming the Debian package to install.
//!
//! Non-goals: rendering anything but the tutorial scenes; Mesa drivers other than llvmpipe.

pub mod math;
pub mod mesa;
pub mod rgba;
pub mod scene;
pub mod stats;
