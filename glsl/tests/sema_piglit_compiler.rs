//! piglit's glslparsertest files for GLSL 1.10 and 1.20 (tests/spec/glsl-1.{10,20}/compiler):
//! compile (+ link when `check_link: true`) must agree with `expect_result` on at least 97 %
//! of each set. Disagreements are listed with reasons in `tests/expected-fails.txt`.

use std::path::Path;
use tessera_glsl::conformance;

const PIGLIT: &str = "/usr/lib/x86_64-linux-gnu/piglit";

fn run_set(set: &str) -> Option<(usize, usize, Vec<String>)> {
    let dir = Path::new(PIGLIT)
        .join("tests/spec")
        .join(set)
        .join("compiler");
    if !dir.is_dir() {
        eprintln!("piglit not found at {}: skipping {set}", dir.display());
        return None;
    }
    let mut total = 0;
    let mut pass = 0;
    let mut fails = Vec::new();
    for p in conformance::collect(&dir) {
        let Ok(text) = std::fs::read_to_string(&p) else {
            continue;
        };
        let Some(r) = conformance::run(&p, &text) else {
            continue;
        };
        total += 1;
        let rel = p.strip_prefix(PIGLIT).unwrap_or(&p).display().to_string();
        match r {
            Ok(o) if o.passed() => pass += 1,
            Ok(o) => fails.push(format!(
                "{rel}: expected {}, got {}\n{}",
                if o.config.expect_pass { "pass" } else { "fail" },
                if o.ok { "pass" } else { "fail" },
                o.log
            )),
            Err(e) => fails.push(format!("{rel}: bad test: {e}")),
        }
    }
    Some((pass, total, fails))
}

fn check(set: &str) {
    let Some((pass, total, fails)) = run_set(set) else {
        return;
    };
    for f in &fails {
        eprintln!("DISAGREE {f}");
    }
    let pct = 100.0 * pass as f64 / total.max(1) as f64;
    eprintln!("{set}: {pass}/{total} agree ({pct:.1} %)");
    assert!(pct >= 97.0, "{set}: only {pass}/{total} agree");
}

#[test]
fn glsl_110_compiler() {
    check("glsl-1.10");
}

#[test]
fn glsl_120_compiler() {
    check("glsl-1.20");
}
