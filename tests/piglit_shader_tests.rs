//! piglit's GLSL 1.10 `.shader_test` files (`tests/spec/glsl-1.10` and
//! `generated_tests/spec/glsl-1.10` of the installed piglit) through `tessera run`, against
//! `tests/expected-fails-shader-tests.txt`: the run must match it exactly (known failures
//! fail, everything else passes or skips), so a regression or a fix both show up here.
//!
//! Without piglit installed (`PIGLIT_DIR`, default the Debian package's directory) the test
//! says so and passes. Run it in release mode: `cargo test --release --test
//! piglit_shader_tests`.

use std::path::PathBuf;
use std::process::Command;

fn piglit_dir() -> PathBuf {
    std::env::var_os("PIGLIT_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from("/usr/lib/x86_64-linux-gnu/piglit"))
}

#[test]
fn glsl_110_matches_expectations() {
    let piglit = piglit_dir();
    let sets = ["tests/spec/glsl-1.10", "generated_tests/spec/glsl-1.10"];
    let dirs: Vec<PathBuf> = sets.iter().map(|s| piglit.join(s)).collect();
    if let Some(missing) = dirs.iter().find(|d| !d.is_dir()) {
        println!(
            "skipped: piglit's tests are not installed ({} is missing; set PIGLIT_DIR)",
            missing.display()
        );
        return;
    }
    let repo = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let o = Command::new(env!("CARGO_BIN_EXE_tessera"))
        .arg("run")
        .args(&dirs)
        // The two inline-explosion tests take about 2 s of CPU each; a generous timeout
        // keeps their verdict (a memory-budget failure) stable on a loaded machine.
        .args([
            "--only",
            "shader-test",
            "--quiet",
            "--timeout",
            "120",
            "--root",
        ])
        .arg(&piglit)
        .arg("--expect")
        .arg(repo.join("tests/expected-fails-shader-tests.txt"))
        .output()
        .expect("run tessera");
    let stdout = String::from_utf8_lossy(&o.stdout);
    println!("{stdout}");
    assert!(
        o.status.success(),
        "results differ from tests/expected-fails-shader-tests.txt:\n{stdout}\n{}",
        String::from_utf8_lossy(&o.stderr)
    );
}
