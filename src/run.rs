//! `tessera run`: find conformance tests under the given paths, run them in parallel in this
//! process, print one line per failing test and a summary line `N passed, N failed, N skipped`.
//!
//! Test kinds: piglit's glslparsertest files (`.vert`/`.frag` with a `[config]` comment block).
//! Each test runs isolated: a panic inside the compiler becomes that test's failure (named as
//! a crash) and the run goes on.

use std::panic::{catch_unwind, AssertUnwindSafe};
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Instant;

use rayon::prelude::*;
use tessera_glsl::conformance;

/// The verdict of one test.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Verdict {
    /// The outcome matched the expectation.
    Pass,
    /// It did not; the reason says how.
    Fail(String),
    /// The test needs something this build does not provide.
    Skip(String),
    /// The code under test panicked.
    Crash(String),
}

/// GLSL versions Tessera implements.
const SUPPORTED_GLSL: [u32; 2] = [110, 120];

/// Extensions a glslparsertest may require that Tessera provides.
const SUPPORTED_EXTENSIONS: &[&str] = &["GL_ARB_texture_rectangle", "GL_ARB_draw_buffers"];

/// Every test file under `paths` (files given directly are taken as they are), sorted.
pub fn collect(paths: &[PathBuf]) -> Vec<PathBuf> {
    let mut out = Vec::new();
    for p in paths {
        if p.is_dir() {
            out.extend(conformance::collect(p));
        } else {
            out.push(p.clone());
        }
    }
    out.sort();
    out.dedup();
    out
}

/// Runs one glslparsertest file.
fn run_parser_test(path: &Path) -> Verdict {
    let text = match std::fs::read(path) {
        Ok(b) => String::from_utf8_lossy(&b).into_owned(),
        Err(e) => return Verdict::Fail(format!("cannot read: {e}")),
    };
    let config = match conformance::parse_config(&text) {
        Ok(c) => c,
        Err(e) => return Verdict::Fail(format!("malformed test: {e}")),
    };
    if !SUPPORTED_GLSL.contains(&config.glsl_version) {
        return Verdict::Skip(format!(
            "GLSL {}.{:02} is not supported",
            config.glsl_version / 100,
            config.glsl_version % 100
        ));
    }
    if let Some(ext) = config
        .require_extensions
        .iter()
        .find(|e| !e.starts_with('!') && !SUPPORTED_EXTENSIONS.contains(&e.as_str()))
    {
        return Verdict::Skip(format!("{ext} is not supported"));
    }
    match conformance::run(path, &text) {
        None => Verdict::Skip("not a test file".into()),
        Some(Err(e)) => Verdict::Fail(format!("malformed test: {e}")),
        Some(Ok(o)) if o.passed() => Verdict::Pass,
        Some(Ok(o)) => {
            let first = o.log.lines().find(|l| l.contains("error")).unwrap_or("");
            Verdict::Fail(if o.config.expect_pass {
                format!("expected to compile, but: {first}")
            } else {
                "expected a compile/link error, but it compiled".into()
            })
        }
    }
}

/// Runs one test, turning a panic into a [`Verdict::Crash`].
fn run_isolated(path: &Path) -> Verdict {
    match catch_unwind(AssertUnwindSafe(|| run_parser_test(path))) {
        Ok(v) => v,
        Err(payload) => {
            let msg = payload
                .downcast_ref::<String>()
                .cloned()
                .or_else(|| payload.downcast_ref::<&str>().map(|s| s.to_string()))
                .unwrap_or_else(|| "panic".into());
            Verdict::Crash(msg)
        }
    }
}

/// The `run` command.
pub fn run(paths: &[PathBuf]) -> ExitCode {
    let files = collect(paths);
    if files.is_empty() {
        eprintln!("no tests found under the given paths");
        return ExitCode::from(2);
    }
    // Keep the default panic message off stderr for crashes we report ourselves.
    let hook = std::panic::take_hook();
    std::panic::set_hook(Box::new(|_| {}));
    let start = Instant::now();
    let verdicts: Vec<(PathBuf, Verdict)> = files
        .par_iter()
        .map(|p| (p.clone(), run_isolated(p)))
        .collect();
    std::panic::set_hook(hook);

    let (mut passed, mut failed, mut skipped) = (0, 0, 0);
    for (path, v) in &verdicts {
        match v {
            Verdict::Pass => passed += 1,
            Verdict::Skip(_) => skipped += 1,
            Verdict::Fail(why) => {
                failed += 1;
                println!("FAIL {}: {why}", path.display());
            }
            Verdict::Crash(why) => {
                failed += 1;
                println!("CRASH {}: {why}", path.display());
            }
        }
    }
    println!(
        "{passed} passed, {failed} failed, {skipped} skipped ({:.2} s)",
        start.elapsed().as_secs_f64()
    );
    if failed == 0 {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(1)
    }
}
