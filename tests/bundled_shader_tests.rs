//! The bundled `.shader_test` suites through the `tessera` binary, as a user runs them.
//!
//! - `tests/shader_tests`: the 16 tutorial shaders (and a perspective variant) as piglit
//!   tests whose expected colours `tests/shader_tests/gen/generate.py` computes from the GL
//!   2.1 equations. Every test must pass; the files must be what the generator writes.
//! - `tests/shader_tests_broken`: malformed, failing, explosive and endless tests. The run
//!   must finish with the listed verdict for each (`expected.txt`) and the right reason.
//! - Sharding, merging, JUnit and failure images on those runs.

use std::collections::BTreeMap;
use std::path::Path;
use std::process::Command;

use serde_json::Value;

mod common;
use common::*;

/// `name -> (result, out)` of a results file.
fn results(path: &Path) -> BTreeMap<String, (String, String)> {
    let v: Value = serde_json::from_str(&std::fs::read_to_string(path).expect("results file"))
        .expect("results JSON");
    assert_eq!(v["results_version"], 10);
    v["tests"]
        .as_object()
        .expect("tests")
        .iter()
        .map(|(k, t)| {
            (
                k.clone(),
                (
                    t["result"].as_str().unwrap_or("").to_string(),
                    t["out"].as_str().unwrap_or("").to_string(),
                ),
            )
        })
        .collect()
}

#[test]
fn tutorial_suite_passes() {
    let dir = scratch("bundled");
    let json = dir.join("r.json");
    let o = tessera(&[
        "run",
        "tests/shader_tests",
        "--quiet",
        "--results",
        json.to_str().unwrap_or(""),
    ]);
    assert!(o.status.success(), "{}", text(&o));
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert!(
        stdout.contains("17 passed, 0 failed, 0 skipped"),
        "{}",
        text(&o)
    );
    let r = results(&json);
    assert_eq!(r.len(), 17);
    for (name, (result, out)) in &r {
        assert!(name.starts_with("shader_tests@tutorial-"), "{name}");
        assert_eq!(result, "pass", "{name}: {out}");
    }
}

#[test]
fn tutorial_files_match_their_generator() {
    let script = repo().join("tests/shader_tests/gen/generate.py");
    match Command::new("python3").arg(&script).arg("--check").output() {
        Ok(o) => assert!(o.status.success(), "{}", text(&o)),
        Err(e) => println!(
            "skipped: python3 is not available ({e}); cannot check {}",
            script.display()
        ),
    }
}

/// Each broken test, its verdict and words its reason must contain.
const BROKEN: &[(&str, &str, &[&str])] = &[
    ("compile-error", "fail", &["Failed to compile FS"]),
    (
        "endless-loop-fs",
        "fail",
        &["loop iteration limit exceeded"],
    ),
    (
        "endless-loop-vs",
        "fail",
        &["loop iteration limit exceeded"],
    ),
    ("inline-explosion", "pass", &[]),
    ("link-error-expected", "pass", &[]),
    ("link-error-unexpected", "fail", &["Failed to link"]),
    (
        "missing-uniform",
        "fail",
        &["line 11", "cannot get location of uniform \"colour\""],
    ),
    (
        "needs-geometry-shader",
        "skip",
        &["GL_ARB_geometry_shader4"],
    ),
    (
        "needs-glsl-130",
        "skip",
        &["GLSL >= 1.30", "Actual version GLSL 1.20"],
    ),
    (
        "parse-bad-vertex-data",
        "fail",
        &[
            "parse-bad-vertex-data.shader_test:17:",
            "expected a Float value",
        ],
    ),
    (
        "parse-no-require",
        "fail",
        &[
            "parse-no-require.shader_test:1:",
            "[require] section missing",
        ],
    ),
    (
        "parse-short-probe",
        "fail",
        &[
            "parse-short-probe.shader_test:12:",
            "needs 6 numbers, found 3",
        ],
    ),
    (
        "parse-unknown-command",
        "fail",
        &[
            "parse-unknown-command.shader_test:13:",
            "unknown command `frobnicate the framebuffer'",
        ],
    ),
    (
        "parse-unknown-section",
        "fail",
        &["parse-unknown-section.shader_test:6:", "[fragmnet shader]"],
    ),
    (
        "slow-draws",
        "timeout",
        &["timeout: still running after 60 s"],
    ),
    (
        "probe-mismatch",
        "fail",
        &[
            "line 12",
            "Probe color at (10,20)",
            "Expected: 1.000000 0.000000 0.000000 1.000000",
            "Observed: 0.000000 1.000000 0.000000 1.000000",
        ],
    ),
    ("unroll-explosion", "pass", &[]),
];

#[test]
fn broken_suite_gets_each_verdict() {
    let dir = scratch("broken");
    let json = dir.join("r.json");
    let junit = dir.join("j.xml");
    let pngs = dir.join("png");
    let o = tessera(&[
        "run",
        "tests/shader_tests_broken",
        "--quiet",
        // Long enough for the endless loops to reach the JIT's loop budget on a loaded
        // machine, far too short for slow-draws.
        "--timeout",
        "60",
        // One file at a time: a file's draw waiting for its tiles may run a stolen tile of
        // slow-draws (seconds each), which once pushed endless-loop-fs past the timeout on a
        // loaded machine.
        "--jobs",
        "1",
        "--expect",
        "tests/shader_tests_broken/expected.txt",
        "--results",
        json.to_str().unwrap_or(""),
        "--junit",
        junit.to_str().unwrap_or(""),
        "--save-failures",
        pngs.to_str().unwrap_or(""),
    ]);
    assert!(o.status.success(), "{}", text(&o));
    let r = results(&json);
    assert_eq!(r.len(), BROKEN.len(), "{r:?}");
    for (file, want, words) in BROKEN {
        let name = format!("shader_tests_broken@{file}");
        let (got, out) = r
            .get(&name)
            .unwrap_or_else(|| panic!("no result for {name}"));
        assert_eq!(got, want, "{name}: {out}");
        for w in *words {
            assert!(out.contains(w), "{name}: `{w}' not in\n{out}");
        }
    }
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert!(stdout.contains("0 result(s) differ"), "{}", text(&o));
    assert!(
        stdout.contains("3 passed, 12 failed (1 timed out), 2 skipped"),
        "{}",
        text(&o)
    );
    assert!(
        stdout.contains("TIMEOUT tests/shader_tests_broken/slow-draws.shader_test"),
        "{}",
        text(&o)
    );

    let x = std::fs::read_to_string(&junit).expect("junit");
    assert!(
        x.contains("tests=\"17\" failures=\"11\" errors=\"1\" skipped=\"2\""),
        "{x}"
    );
    assert!(x.contains("name=\"probe-mismatch\""));

    // probe-mismatch has two probes and only the first fails (the second checks that the
    // frame really is the green drawn): one frame and one mask.
    let mut files: Vec<String> = std::fs::read_dir(&pngs)
        .expect("png dir")
        .flatten()
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .collect();
    files.sort();
    assert_eq!(
        files,
        [
            "shader_tests_broken__probe-mismatch.line12.failed.png",
            "shader_tests_broken__probe-mismatch.line12.frame.png",
        ]
    );
    let frame = image::open(pngs.join(&files[1])).expect("png").to_rgba8();
    assert_eq!(frame.dimensions(), (250, 250));
    assert_eq!(frame.get_pixel(10, 249 - 20).0, [0, 255, 0, 255]);
    let mask = image::open(pngs.join(&files[0])).expect("png").to_rgba8();
    assert_eq!(mask.get_pixel(10, 249 - 20).0, [255, 0, 255, 255]);
    assert_eq!(mask.get_pixel(11, 249 - 20).0, [0, 63, 0, 255]);
}

#[test]
fn mismatching_expectations_fail_the_run() {
    let dir = scratch("expect");
    let e = dir.join("e.txt");
    // Claims a passing test fails and forgets a failing one.
    std::fs::write(
        &e,
        "tests/shader_tests_broken/link-error-expected.shader_test,fail # wrong on purpose\n",
    )
    .expect("write");
    let o = tessera(&[
        "run",
        "tests/shader_tests_broken/link-error-expected.shader_test",
        "tests/shader_tests_broken/probe-mismatch.shader_test",
        "--quiet",
        "--expect",
        e.to_str().unwrap_or(""),
    ]);
    assert_eq!(o.status.code(), Some(1), "{}", text(&o));
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert!(
        stdout.contains(
            "UNEXPECTED tests/shader_tests_broken/link-error-expected.shader_test: unexpected pass"
        ),
        "{}",
        text(&o)
    );
    assert!(stdout.contains("UNEXPECTED tests/shader_tests_broken/probe-mismatch.shader_test: expected pass, got fail"), "{}", text(&o));
    let bad = dir.join("bad.txt");
    std::fs::write(&bad, "x.shader_test,sometimes\n").expect("write");
    let o = tessera(&[
        "run",
        "tests/shader_tests",
        "--expect",
        bad.to_str().unwrap_or(""),
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        String::from_utf8_lossy(&o.stderr).contains("bad.txt:1:"),
        "{}",
        text(&o)
    );
}

#[test]
fn shards_partition_and_merge() {
    let dir = scratch("shards");
    let mut files = Vec::new();
    let mut names = Vec::new();
    for k in 1..=3 {
        let p = dir.join(format!("s{k}.json"));
        let o = tessera(&[
            "run",
            "tests/shader_tests",
            "--quiet",
            "--shard",
            &format!("{k}/3"),
            "--results",
            p.to_str().unwrap_or(""),
        ]);
        assert!(o.status.success(), "shard {k}: {}", text(&o));
        names.extend(results(&p).into_keys());
        files.push(p);
    }
    let total = names.len();
    names.sort();
    names.dedup();
    assert_eq!(
        (total, names.len()),
        (17, 17),
        "shards overlap or miss tests"
    );
    let merged = dir.join("all.json");
    let mut args = vec!["merge"];
    let paths: Vec<String> = files
        .iter()
        .map(|p| p.to_string_lossy().into_owned())
        .collect();
    args.extend(paths.iter().map(String::as_str));
    args.extend(["-o", merged.to_str().unwrap_or("")]);
    let o = tessera(&args);
    assert!(o.status.success(), "{}", text(&o));
    assert_eq!(
        String::from_utf8_lossy(&o.stdout).trim(),
        "17 passed, 0 failed, 0 skipped"
    );
    assert_eq!(results(&merged).len(), 17);
    // Shards are a function of the path only: a second run picks the same tests.
    let again = dir.join("again.json");
    let o = tessera(&[
        "run",
        "tests/shader_tests",
        "--quiet",
        "--shard",
        "2/3",
        "--results",
        again.to_str().unwrap_or(""),
    ]);
    assert!(o.status.success(), "{}", text(&o));
    assert_eq!(
        results(&again).into_keys().collect::<Vec<_>>(),
        results(&files[1]).into_keys().collect::<Vec<_>>()
    );
}
