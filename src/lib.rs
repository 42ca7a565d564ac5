//! `tessera`: the command-line tool and the pieces of it other programs reuse (meshes of the
//! bundled scenes). The pipeline itself lives in the member crates: `tessera-glsl`,
//! `tessera-jit`, `tessera-raster`, `tessera-engine`.

#![warn(missing_docs)]

pub mod gallery;
pub mod mesh;
pub mod render;
pub mod scene;
