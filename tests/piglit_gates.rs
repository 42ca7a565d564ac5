//! The piglit sets Tessera claims, run by `tessera run` through the real pipeline (engine,
//! JIT, rasterizer) against expectation files with exact outcomes:
//!
//! | set | files | expectations |
//! |---|---|---|
//! | GLSL 1.10: `tests/spec/glsl-1.10`, `generated_tests/spec/glsl-1.10` | `.shader_test` and glslparsertest | `tests/expected/glsl-1.10.txt` |
//! | GLSL 1.20: `tests/spec/glsl-1.20`, `generated_tests/spec/glsl-1.20` | `.shader_test` and glslparsertest | `tests/expected/glsl-1.20.txt` |
//! | `tests/shaders` | `.shader_test` | `tests/expected/shaders.txt` |
//! | the GL 2.x-era extension sets (`AMD_shader_trinary_minmax`, `ARB_shader_texture_lod`, `ARB_texture_rectangle`, the ARB assembly languages, ...) | both | `tests/expected/extensions.txt`, failures only, and a minimum pass count |
//!
//! Every non-passing test is listed with its status and a reason, skips included, so a fix, a
//! regression and a pass that turns into a skip all fail the gate. Refresh a file after a
//! reviewed change with the command the failure message prints (`--write-expect` keeps the
//! reasons already written).
//!
//! piglit is found through `PIGLIT_DIR` (default: Debian's directory). Without it the test
//! says it skipped; under CI, which installs piglit, a missing corpus fails.

use std::path::{Path, PathBuf};
use std::process::Command;

/// Runs `sets` (relative to the piglit directory) against `expect` (relative to the
/// repository); panics with the differences and the command that refreshes the file.
fn gate(sets: &[&str], only: Option<&str>, expect: &str) {
    gate_with(sets, only, expect, None)
}

/// [`gate`]; with `min_passed`, skips need not be listed (most of these sets need GL 3 or
/// later), and instead at least that many tests must pass, so that passes turning into skips
/// still fail the gate.
fn gate_with(sets: &[&str], only: Option<&str>, expect: &str, min_passed: Option<usize>) {
    let Some(dirs) = sets
        .iter()
        .map(tessera_testkit::piglit_path)
        .collect::<Option<Vec<PathBuf>>>()
    else {
        return;
    };
    let Some(piglit) = tessera_testkit::piglit_dir() else {
        return;
    };
    let repo = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut cmd = Command::new(env!("CARGO_BIN_EXE_tessera"));
    cmd.arg("run").args(&dirs);
    if let Some(kind) = only {
        cmd.args(["--only", kind]);
    }
    // The inline-explosion tests take about 2 s of CPU each; a generous timeout keeps their
    // verdict (a memory-budget failure) stable on a loaded machine.
    cmd.args(["--quiet", "--timeout", "120", "--root"])
        .arg(&piglit)
        .arg("--expect")
        .arg(repo.join(expect));
    if min_passed.is_some() {
        cmd.arg("--allow-unlisted-skips");
    }
    let o = cmd.output().expect("run tessera");
    let stdout = String::from_utf8_lossy(&o.stdout);
    println!("{stdout}");
    if let Some(min) = min_passed {
        let passed = stdout
            .lines()
            .find_map(|l| {
                l.split_once(" passed, ")
                    .map(|(n, _)| n.trim().parse::<usize>())
            })
            .and_then(Result::ok);
        assert!(
            passed.is_some_and(|n| n >= min),
            "{passed:?} tests passed in {sets:?}, fewer than the {min} this gate expects"
        );
    }
    assert!(
        o.status.success(),
        "results differ from {expect}:\n{stdout}\n{}\nAfter reviewing the change, refresh the \
         file with:\n  target/release/tessera run {} {}--root {} --expect {expect} \
         --write-expect {expect}",
        String::from_utf8_lossy(&o.stderr),
        sets.iter()
            .map(|s| piglit.join(s).display().to_string())
            .collect::<Vec<_>>()
            .join(" "),
        only.map(|k| format!("--only {k} ")).unwrap_or_default(),
        piglit.display(),
    );
}

#[test]
fn glsl_110_matches_expectations() {
    gate(
        &["tests/spec/glsl-1.10", "generated_tests/spec/glsl-1.10"],
        None,
        "tests/expected/glsl-1.10.txt",
    );
}

#[test]
fn glsl_120_matches_expectations() {
    gate(
        &["tests/spec/glsl-1.20", "generated_tests/spec/glsl-1.20"],
        None,
        "tests/expected/glsl-1.20.txt",
    );
}

#[test]
fn piglit_tests_shaders_match_expectations() {
    gate(
        &["tests/shaders"],
        Some("shader-test"),
        "tests/expected/shaders.txt",
    );
}

/// The piglit extension sets with tests a GL 2.1 implementation can run (the GL 2.x-era
/// extensions and the ARB assembly languages), against `tests/expected/extensions.txt`, which
/// lists the failures; the many tests that need GL 3 or later skip unlisted.
#[test]
fn gl2_extension_sets_match_expectations() {
    gate_with(
        &[
            "tests/spec/amd_shader_trinary_minmax",
            "generated_tests/spec/amd_shader_trinary_minmax",
            "tests/spec/amd_texture_texture4",
            "tests/spec/arb_arrays_of_arrays",
            "generated_tests/spec/arb_arrays_of_arrays",
            "tests/spec/arb_draw_instanced",
            "generated_tests/spec/arb_draw_instanced",
            "tests/spec/arb_fragment_coord_conventions",
            "generated_tests/spec/arb_fragment_coord_conventions",
            "tests/spec/arb_fragment_program",
            "tests/spec/arb_fragment_program_shadow",
            "tests/spec/arb_geometry_shader4",
            "generated_tests/spec/arb_geometry_shader4",
            "tests/spec/arb_get_program_binary",
            "tests/spec/arb_shader_texture_lod",
            "generated_tests/spec/arb_shader_texture_lod",
            "tests/spec/arb_shading_language_include",
            "tests/spec/arb_texture_rectangle",
            "generated_tests/spec/arb_texture_rectangle",
            "tests/spec/arb_texture_rg",
            "tests/spec/arb_vertex_program",
            "tests/spec/ext_gpu_shader4",
            "generated_tests/spec/ext_gpu_shader4",
            "tests/spec/ext_texture_array",
            "generated_tests/spec/ext_texture_array",
            "tests/spec/nv_fill_rectangle",
            "tests/spec/nv_viewport_swizzle",
            "tests/spec/scope_limits_in_loop",
            "tests/fast_color_clear",
        ],
        None,
        "tests/expected/extensions.txt",
        Some(242),
    );
}
