//! The C programs of `tests/c/`, each compiled once against Mesa's headers and library and run
//! against Mesa's `libOSMesa.so.8` and ours; ours must give Mesa's images and values within
//! the tolerance each test states (`support` explains the set-up).

mod support;

use std::ffi::OsStr;
use std::path::Path;

use support::{assert_none, compare_images, compare_values, compile, run, Lib, Rule, Tolerance};

/// Both runs of `program` (`tests/c/<program>.c`) with `args` after the output directory;
/// `None` when a prerequisite is missing (already reported).
fn both(program: &str, args: &[&OsStr]) -> Option<(std::path::PathBuf, std::path::PathBuf)> {
    let bin = compile(program)?;
    let mesa = run(&bin, program, Lib::Mesa, args);
    let ours = run(&bin, program, Lib::Ours, args);
    Some((mesa, ours))
}

fn shader_dir() -> std::path::PathBuf {
    support::repo().join("shaders/tutorial")
}

/// Program 1: the tutorial's setup chapters. The toon frame is the tutorial scene at 128x128:
/// the scene tolerance of `docs/testing.md` (at most 4 pixels beyond 2/255 on a band
/// threshold or silhouette, 100 beyond 1/255), scaled down it is at most 2 and 25. The quads of
/// the uniform and attribute examples are flat colours and a linear gradient, so only
/// rounding (1/255) may differ. The shader logs' wording is the implementation's; their
/// presence, the statuses and every GL error are compared exactly.
#[test]
fn tutorial_setup_chapter() {
    let dir = shader_dir();
    let Some((mesa, ours)) = both("tutorial_setup", &[dir.as_os_str()]) else {
        return;
    };
    let mut failures = compare_values(&mesa, &ours, &[]);
    failures.extend(compare_images(
        &mesa,
        &ours,
        &["toon3"],
        Tolerance(&[(1, 25), (2, 2)]),
    ));
    failures.extend(compare_images(
        &mesa,
        &ours,
        &["uniforms", "attribute_immediate", "attribute_arrays"],
        Tolerance::ROUNDING,
    ));
    assert_none("tutorial_setup", &failures);
}

#[allow(dead_code)]
fn _unused(_: &Path, _: Rule) {}
