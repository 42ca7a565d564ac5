//! Runs the preprocessor and parser over piglit's GLSL 1.10/1.20 shaders.
//!
//! * `.vert`/`.frag` compiler tests under `tests/spec/glsl-1.{10,20}` and
//!   `tests/glslparsertest` (those whose `glsl_version` is 1.10 or 1.20): a test with
//!   `expect_result: pass` must parse without error, except the files listed in
//!   [`PASS_BUT_PARSE_FAILS`] (none today).
//! * The `[vertex shader]` and `[fragment shader]` sections of every `.shader_test` under
//!   `tests/spec/glsl-1.{10,20}` and `generated_tests/spec/glsl-1.{10,20}`: all must parse.
//! * `expect_result: fail` tests are counted (how many the front-end's first stage already
//!   rejects) but not asserted: most of them need the checker.
//!
//! Skipped, with a message, when piglit is not installed.

use std::path::{Path, PathBuf};

use tessera_glsl::diag::Diagnostics;
use tessera_glsl::parse::parse;

const PIGLIT: &str = "/usr/lib/x86_64-linux-gnu/piglit";

/// `expect_result: pass` files that the parser rejects, with the reason. Empty: every
/// failure would be a parser bug.
const PASS_BUT_PARSE_FAILS: &[(&str, &str)] = &[];

fn walk(dir: &Path, out: &mut Vec<PathBuf>) {
    let Ok(rd) = std::fs::read_dir(dir) else {
        return;
    };
    for e in rd.flatten() {
        let p = e.path();
        if p.is_dir() {
            walk(&p, out);
        } else {
            out.push(p);
        }
    }
}

fn files(roots: &[&str], exts: &[&str]) -> Vec<PathBuf> {
    let mut v = Vec::new();
    for r in roots {
        walk(&Path::new(PIGLIT).join(r), &mut v);
    }
    v.retain(|p| {
        p.extension()
            .and_then(|e| e.to_str())
            .is_some_and(|e| exts.contains(&e))
    });
    v.sort();
    v
}

/// The value of `key:` in a compiler test's `[config]` block.
fn config<'a>(src: &'a str, key: &str) -> Option<&'a str> {
    let start = src.find("[config]")?;
    let end = src[start..]
        .find("[end config]")
        .map_or(src.len(), |e| start + e);
    src[start..end].lines().find_map(|l| {
        let l = l.trim_start_matches(|c: char| c == '/' || c == '*' || c.is_whitespace());
        l.strip_prefix(key)?.strip_prefix(':').map(str::trim)
    })
}

/// The vertex and fragment shader sources of a `.shader_test` file.
pub fn shader_sections(text: &str) -> Vec<(String, String)> {
    let mut out = Vec::new();
    let mut current: Option<(String, String)> = None;
    for line in text.lines() {
        if line.starts_with('[') {
            if let Some(c) = current.take() {
                out.push(c);
            }
            let header = line.trim_end();
            if header == "[vertex shader]" || header == "[fragment shader]" {
                current = Some((header.to_owned(), String::new()));
            }
        } else if let Some((_, src)) = &mut current {
            src.push_str(line);
            src.push('\n');
        }
    }
    if let Some(c) = current {
        out.push(c);
    }
    out
}

fn errors(src: &str) -> Option<String> {
    let mut d = Diagnostics::default();
    parse(&[src], &mut d);
    d.has_errors().then(|| d.render())
}

/// The `N` of `GLSL >= x.yy` in a `.shader_test`'s `[require]` section, as an integer.
fn required_glsl(text: &str) -> Option<u32> {
    let req = text.split("[require]").nth(1)?;
    let line = req
        .lines()
        .take_while(|l| !l.starts_with('['))
        .find(|l| l.trim_start().starts_with("GLSL"))?;
    let v = line.split_whitespace().last()?;
    let (major, minor) = v.split_once('.')?;
    Some(major.parse::<u32>().ok()? * 100 + minor.parse::<u32>().ok()?)
}

/// Parses a shader the way piglit's shader_runner compiles it: when the source has no
/// `#version `, a `#version N` line for the required GLSL version goes in front, as a
/// separate source string.
fn shader_runner_errors(src: &str, required: Option<u32>) -> Option<String> {
    let mut d = Diagnostics::default();
    match required {
        Some(v) if !src.contains("#version ") => {
            let header = format!("#version {v}\n");
            parse(&[&header, src], &mut d);
        }
        _ => {
            parse(&[src], &mut d);
        }
    }
    d.has_errors().then(|| d.render())
}

#[test]
fn section_extraction() {
    let t = "[require]\nGLSL >= 1.10\n\n[vertex shader]\nvoid main() {}\n[fragment shader]\n#version 120\nvoid main() {}\n\n[test]\ndraw rect -1 -1 2 2\n";
    let s = shader_sections(t);
    assert_eq!(s.len(), 2);
    assert_eq!(
        s[0],
        ("[vertex shader]".to_owned(), "void main() {}\n".to_owned())
    );
    assert_eq!(s[1].1, "#version 120\nvoid main() {}\n\n");
}

#[test]
fn piglit_compiler_tests() {
    if !Path::new(PIGLIT).is_dir() {
        eprintln!("piglit not installed at {PIGLIT}; skipping");
        return;
    }
    let roots = [
        "tests/spec/glsl-1.10",
        "tests/spec/glsl-1.20",
        "tests/glslparsertest/glsl2",
        "tests/glslparsertest/shaders",
    ];
    let (mut pass_ok, mut pass_bad, mut fail_caught, mut fail_total) = (0, Vec::new(), 0, 0);
    for p in files(&roots, &["vert", "frag"]) {
        let Ok(src) = std::fs::read_to_string(&p) else {
            continue;
        };
        let version = config(&src, "glsl_version").unwrap_or("");
        if version != "1.10" && version != "1.20" {
            continue;
        }
        let rel = p.strip_prefix(PIGLIT).unwrap_or(&p).display().to_string();
        match config(&src, "expect_result") {
            Some("pass") => match errors(&src) {
                None => pass_ok += 1,
                Some(log) => {
                    if !PASS_BUT_PARSE_FAILS.iter().any(|(f, _)| *f == rel) {
                        pass_bad.push(format!("{rel}:\n{log}"));
                    }
                }
            },
            Some("fail") => {
                fail_total += 1;
                if errors(&src).is_some() {
                    fail_caught += 1;
                }
            }
            _ => {}
        }
    }
    eprintln!(
        "piglit compiler tests: {pass_ok} expect-pass parse cleanly, {} do not; \
         {fail_caught}/{fail_total} expect-fail already rejected by pp/lex/parse",
        pass_bad.len()
    );
    assert!(pass_bad.is_empty(), "{}", pass_bad.join("\n"));
}

#[test]
fn piglit_shader_tests() {
    if !Path::new(PIGLIT).is_dir() {
        eprintln!("piglit not installed at {PIGLIT}; skipping");
        return;
    }
    let roots = [
        "tests/spec/glsl-1.10",
        "tests/spec/glsl-1.20",
        "generated_tests/spec/glsl-1.10",
        "generated_tests/spec/glsl-1.20",
    ];
    let (mut ok, mut bad, mut files_n, mut later) = (0, Vec::new(), 0, 0);
    for p in files(&roots, &["shader_test"]) {
        let Ok(text) = std::fs::read_to_string(&p) else {
            continue;
        };
        let required = required_glsl(&text);
        if required.is_some_and(|v| v > 120) {
            // A test of a later version that lives in the 1.10/1.20 directories.
            later += 1;
            continue;
        }
        files_n += 1;
        for (header, src) in shader_sections(&text) {
            match shader_runner_errors(&src, required) {
                None => ok += 1,
                Some(log) => bad.push(format!("{} {header}:\n{log}", p.display())),
            }
        }
    }
    eprintln!(
        "piglit shader_test files: {files_n} (and {later} requiring GLSL > 1.20, skipped), \
         shaders parsed cleanly: {ok}, failing: {}",
        bad.len()
    );
    assert!(bad.is_empty(), "{}", bad.join("\n"));
}
