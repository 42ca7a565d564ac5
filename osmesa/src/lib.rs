//! `tessera-osmesa`: a drop-in `libOSMesa.so.8` over the Tessera engine.
//!
//! **Role.** Programs written in C, C++ or Python that render offscreen load `libOSMesa.so.8`
//! by name (PyOpenGL, MuJoCo, GLFW, Wine, batch renderers linked against it); Mesa removed
//! OSMesa in 25.1. This crate is a `cdylib` with that SONAME that exports the 13 functions
//! of Mesa 22.3's `GL/osmesa.h` ([`osmesa`]) and every GL 1.0-2.1 entry point (the 551 names
//! of `symbols/gl21-entry-points.txt`, plus the `ARB_framebuffer_object`,
//! `EXT_framebuffer_object` and `ARB_vertex_buffer_object` names of `symbols/exports.txt`),
//! and nothing else. It translates C calls (pointers, counts, out-parameters) into
//! `tessera_engine::Context` calls and does nothing else: GL's semantics live in the engine.
//!
//! **Layout.** `current` holds each thread's current context and the wrapper every entry
//! point runs in (no context: nothing happens; a panic: one line on stderr and a GL error,
//! never an unwind into C). `buffer` converts between the engine's surface and the
//! caller's buffer. `gl/` has the hand-written bindings by area. The build script generates,
//! from `symbols/gl.sig` (the prototypes of the Debian headers), an entry point that records
//! `GL_INVALID_OPERATION` for each name not bound yet ([`NOT_IMPLEMENTED`] lists them), a
//! compile-time check of every hand-written signature against the header, and the table
//! `OSMesaGetProcAddress` searches.
//!
//! **Non-goals.** Colour-index contexts, GL 3.x and core profiles (`OSMesaCreateContextAttribs`
//! returns NULL for them), Mesa's post-processing filters. See docs/osmesa.md for what
//! differs from Mesa.

// Every entry point is `unsafe extern "C"`: its safety contract is the GL specification's
// (pointer arguments address as many values as the call reads), not repeated 600 times.
#![allow(clippy::missing_safety_doc)]
#![allow(non_snake_case)]

mod buffer;
mod current;
mod gl;
pub mod osmesa;
pub mod types;

pub use gl::*;
pub use osmesa::*;
use types::*;

include!(concat!(env!("OUT_DIR"), "/exports.rs"));

/// A function's address in the export table.
pub(crate) struct Proc(pub(crate) *const std::ffi::c_void);

// SAFETY: the addresses of functions are immutable and valid from every thread.
unsafe impl Sync for Proc {}

#[cfg(test)]
mod tests {
    /// docs/osmesa.md lists exactly the entry points that only record "not implemented"
    /// (`TESSERA_BLESS=1` rewrites the list).
    #[test]
    fn docs_list_the_entry_points_that_are_not_implemented() {
        let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../docs/osmesa.md");
        let doc = std::fs::read_to_string(path).expect("docs/osmesa.md");
        let (head, rest) = doc
            .split_once("<!-- not-implemented:begin -->")
            .expect("begin marker");
        let (list, tail) = rest
            .split_once("<!-- not-implemented:end -->")
            .expect("end marker");
        if std::env::var("TESSERA_BLESS").is_ok_and(|v| v == "1") {
            let mut names = super::NOT_IMPLEMENTED.to_vec();
            names.sort_unstable();
            let items: String = names.iter().map(|n| format!("- `{n}`\n")).collect();
            let text = format!(
                "{head}<!-- not-implemented:begin -->\n{items}<!-- not-implemented:end -->{tail}"
            );
            std::fs::write(path, text).expect("write docs/osmesa.md");
            return;
        }
        let documented: Vec<&str> = list
            .lines()
            .filter_map(|l| l.trim().strip_prefix("- `")?.strip_suffix('`'))
            .collect();
        let mut actual = super::NOT_IMPLEMENTED.to_vec();
        actual.sort_unstable();
        let mut sorted = documented.clone();
        sorted.sort_unstable();
        assert_eq!(sorted, actual, "update the list in docs/osmesa.md");
    }

    /// `OSMesaGetProcAddress` searches the table by binary search: sorted, no duplicates,
    /// every name of `symbols/` present.
    #[test]
    fn the_export_table_is_sorted_and_complete() {
        let names: Vec<&str> = super::EXPORTS.iter().map(|e| e.0).collect();
        assert!(names.windows(2).all(|w| w[0] < w[1]));
        let listed = include_str!("../symbols/exports.txt")
            .split_whitespace()
            .chain(
                include_str!("../symbols/extensions.txt")
                    .lines()
                    .filter(|l| !l.starts_with('#'))
                    .flat_map(str::split_whitespace),
            );
        for n in listed {
            assert!(names.binary_search(&n).is_ok(), "{n} is not exported");
        }
        assert_eq!(names.len(), 789);
    }
}
