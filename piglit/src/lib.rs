//! `tessera-piglit`: piglit's conformance tests on Tessera, the runner behind `tessera run`:
//! `.shader_test` files (what shader_runner runs) and glslparsertest files, thousands of them,
//! in one process (the 2009 GLSL 1.10 files in about 1.8 s on 2 cores, 60x piglit's own run
//! on llvmpipe: `docs/benchmarks.md`).
//!
//! Pipeline: [`discover`] the test files under the given paths and name them as piglit does
//! (relative to the suite root: `tests/spec/glsl-1.10/execution/foo.shader_test` is
//! `spec@glsl-1.10@execution@foo`); keep one [`shard`]; run them on a thread pool
//! ([`schedule`]), each in its own engine context ([`exec`]) and isolated (panics, timeouts,
//! memory), by default in a worker process that [`supervise`] restarts when a test kills it
//! (an abort, a stack overflow, a fault); report one line per failure, the summary `N passed, N failed, N skipped`,
//! optionally piglit's results JSON and JUnit XML ([`results`]), PNGs of failing probes, and
//! the comparison with an expectation file ([`expect`]).
//!
//! Modules: [`shader_test`] (the format, parsed to plain data; [`scan`] reads numbers like
//! piglit's C code), [`exec`] (commands to engine calls), [`probe`] and [`textures`] (piglit's
//! probe arithmetic and texture generators), [`glslparser`], [`report`] (program reports, and
//! the front-end-only compile and link of a test's shaders), [`merge`], [`progress`],
//! [`memory`] (the counting allocator the binary installs).
//!
//! Non-goals: a test scheduler across machines (see `docs/running-suites.md` for CI matrices
//! and Slurm arrays over `--shard`), GL features beyond 2.1 (tests needing them skip, as on a
//! GL 2.1 driver), piglit's C-level tests.

#![warn(missing_docs)]

pub mod exec;
pub mod expect;
pub mod glslparser;
pub mod memory;
pub mod merge;
pub mod probe;
pub mod progress;
pub mod report;
pub mod results;
pub mod scan;
pub mod schedule;
pub mod shader_test;
pub mod shard;
pub mod supervise;
pub mod textures;

use std::collections::{HashMap, HashSet};
use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::time::{Duration, SystemTime};

use tessera_engine::{gl, Context};
use tessera_jit::{Jit, JitOptions, Knobs, Precision};

use results::{Counts, Outcome, Run, Status, TestResult};
use schedule::Cancel;
use shader_test::Requirement;

/// What the engine offers, asked once per process (as shader_runner asks its context).
#[derive(Clone, Debug)]
pub struct Capabilities {
    /// `GL_VERSION` as 10 * major + minor.
    pub gl_version: u32,
    /// `GL_SHADING_LANGUAGE_VERSION` as 100 * major + minor.
    pub glsl_version: u32,
    extensions: HashSet<String>,
    limits: HashMap<&'static str, i64>,
}

/// GL limits a `[require]` section may name, with their enumerants. shader_runner queries
/// `GL_MAX_VERTEX_OUTPUT_COMPONENTS` only on GL 3.2 and `GL_NUM_PROGRAM_BINARY_FORMATS` only
/// with `GL_ARB_get_program_binary`, so on GL 2.1 they are 0.
const LIMITS: &[(&str, Option<gl::GLenum>)] = &[
    ("GL_MAX_VERTEX_OUTPUT_COMPONENTS", None),
    ("GL_NUM_PROGRAM_BINARY_FORMATS", None),
    (
        "GL_MAX_FRAGMENT_UNIFORM_COMPONENTS",
        Some(gl::MAX_FRAGMENT_UNIFORM_COMPONENTS),
    ),
    (
        "GL_MAX_VERTEX_UNIFORM_COMPONENTS",
        Some(gl::MAX_VERTEX_UNIFORM_COMPONENTS),
    ),
    ("GL_MAX_VERTEX_ATTRIBS", Some(gl::MAX_VERTEX_ATTRIBS)),
    (
        "GL_MAX_VARYING_COMPONENTS",
        Some(gl::MAX_VARYING_COMPONENTS),
    ),
    ("GL_MAX_VARYING_FLOATS", Some(gl::MAX_VARYING_FLOATS)),
    (
        "GL_MAX_TEXTURE_IMAGE_UNITS",
        Some(gl::MAX_TEXTURE_IMAGE_UNITS),
    ),
    (
        "GL_MAX_VERTEX_TEXTURE_IMAGE_UNITS",
        Some(gl::MAX_VERTEX_TEXTURE_IMAGE_UNITS),
    ),
    (
        "GL_MAX_COMBINED_TEXTURE_IMAGE_UNITS",
        Some(gl::MAX_COMBINED_TEXTURE_IMAGE_UNITS),
    ),
    ("GL_MAX_TEXTURE_COORDS", Some(gl::MAX_TEXTURE_COORDS)),
    ("GL_MAX_TEXTURE_UNITS", Some(gl::MAX_TEXTURE_UNITS)),
    ("GL_MAX_TEXTURE_SIZE", Some(gl::MAX_TEXTURE_SIZE)),
    ("GL_MAX_3D_TEXTURE_SIZE", Some(gl::MAX_3D_TEXTURE_SIZE)),
    (
        "GL_MAX_CUBE_MAP_TEXTURE_SIZE",
        Some(gl::MAX_CUBE_MAP_TEXTURE_SIZE),
    ),
    (
        "GL_MAX_RECTANGLE_TEXTURE_SIZE",
        Some(gl::MAX_RECTANGLE_TEXTURE_SIZE),
    ),
    ("GL_MAX_DRAW_BUFFERS", Some(gl::MAX_DRAW_BUFFERS)),
    ("GL_MAX_SAMPLES", Some(gl::MAX_SAMPLES)),
    ("GL_MAX_LIGHTS", Some(gl::MAX_LIGHTS)),
    ("GL_MAX_CLIP_PLANES", Some(gl::MAX_CLIP_PLANES)),
];

impl Capabilities {
    /// Asks a fresh engine context.
    pub fn tessera() -> Self {
        let mut ctx = Context::new();
        let version = |s: Option<&str>, scale: u32| -> u32 {
            let s = s.unwrap_or("");
            let mut c = scan::Cursor::new(s);
            match (c.scanf_int(), c.punct('.'), c.scanf_int()) {
                (Some(maj), true, Some(min)) => (maj.max(0) as u32) * scale + min.max(0) as u32,
                _ => 0,
            }
        };
        let gl_version = version(ctx.get_string(gl::VERSION), 10);
        let glsl_version = version(ctx.get_string(gl::SHADING_LANGUAGE_VERSION), 100);
        let extensions = ctx
            .get_string(gl::EXTENSIONS)
            .unwrap_or("")
            .split_whitespace()
            .map(str::to_string)
            .collect();
        let limits = LIMITS
            .iter()
            .map(|&(name, pname)| {
                let v = pname
                    .and_then(|p| ctx.get_integerv(p).first().copied())
                    .unwrap_or(0);
                (name, i64::from(v))
            })
            .collect();
        Self {
            gl_version,
            glsl_version,
            extensions,
            limits,
        }
    }

    /// Whether `GL_EXTENSIONS` lists `name` (case-sensitive, as GL names are).
    pub fn has_extension(&self, name: &str) -> bool {
        self.extensions.contains(name)
    }

    /// The value of a limit by its GL name, if the runner knows it.
    pub fn limit(&self, name: &str) -> Option<i64> {
        self.limits.get(name).copied()
    }
}

/// What every test of a run shares.
pub struct Env {
    /// What the engine offers.
    pub caps: Capabilities,
    /// One JIT for all contexts, so that identical programs in different tests compile
    /// once; `None` when it cannot start, and each context then reports that at its draw.
    pub jit: Option<Arc<Jit>>,
    /// The precision tier of every context.
    pub precision: Precision,
    /// The approximations every context makes in place of its tier's (`None`: the tier's).
    pub knobs: Option<Knobs>,
    /// Whether each `.shader_test` gets a program report ([`crate::report`]) in its outcome.
    pub report: bool,
}

impl Env {
    /// The engine's capabilities and a JIT tuned for many small programs: a piglit draw
    /// shades a few thousand 4x2 blocks, below the break-even of the backtracking allocator
    /// (docs/jit.md), so the single-pass allocator's faster compile wins.
    pub fn new(precision: Precision, knobs: Option<Knobs>, report: bool) -> Self {
        Self {
            caps: Capabilities::tessera(),
            jit: Jit::new(JitOptions::quick_compile()).ok().map(Arc::new),
            precision,
            knobs,
            report,
        }
    }
}

impl Default for Env {
    fn default() -> Self {
        Self::new(Precision::Precise, None, false)
    }
}

/// Checks `[require]` as shader_runner's `process_requirement` does, line by line: the first
/// unmet line is the skip, naming it; a malformed line reached first, or an `INT` limit the
/// engine cannot read, is the failure shader_runner reports. `SPIRV YES`/`ONLY` is checked
/// last, as shader_runner finds it out at the first SPIR-V section. `Ok` carries the heap
/// budget an `rlimit` line sets.
// The `Err` is the test's verdict, made once per test: boxing it would buy nothing.
#[allow(clippy::result_large_err)]
pub fn check_requirements(
    req: &shader_test::Require,
    caps: &Capabilities,
) -> Result<Option<u64>, Outcome> {
    let skip = |m: String| Err(Outcome::new(Status::Skip, m));
    let mut budget = None;
    for r in &req.items {
        match &r.item {
            Requirement::Glsl(v) => {
                if v.es || !v.cmp.holds(i64::from(caps.glsl_version), i64::from(v.num)) {
                    return skip(format!(
                        "Test requires GLSL{} {} {}.{:02}. Actual version GLSL {}.{:02}.",
                        if v.es { " ES" } else { "" },
                        v.cmp.as_str(),
                        v.num / 100,
                        v.num % 100,
                        caps.glsl_version / 100,
                        caps.glsl_version % 100
                    ));
                }
            }
            Requirement::Gl(v) => {
                // version_compare looks at ES and the number only: `CORE` chooses the context
                // (from GL 3.1 on, which a 2.1 engine fails by number anyway).
                if v.es || !v.cmp.holds(i64::from(caps.gl_version), i64::from(v.num)) {
                    return skip(format!(
                        "Test requires GL{}{} {} {}.{}. Actual version is GL {}.{} (compatibility).",
                        if v.es { " ES" } else { "" },
                        if v.core { " CORE" } else { "" },
                        v.cmp.as_str(),
                        v.num / 10,
                        v.num % 10,
                        caps.gl_version / 10,
                        caps.gl_version % 10
                    ));
                }
            }
            Requirement::Limit { name, cmp, value } => {
                let Some(actual) = caps.limit(name) else {
                    // glGetIntegerv raises GL_INVALID_ENUM for a name the GL does not have,
                    // and shader_runner fails ("Error reading"); piglit's tests guard such
                    // lines with the version or extension that has the enum.
                    return Err(Outcome::new(
                        Status::Fail,
                        format!(
                            "line {}: Error reading {name}: not an integer the engine's GL {}.{} has",
                            r.line,
                            caps.gl_version / 10,
                            caps.gl_version % 10
                        ),
                    ));
                };
                if !cmp.holds(actual, *value) {
                    return skip(format!(
                        "Test requires {name} {} {value}. The driver supports {actual}.",
                        cmp.as_str()
                    ));
                }
            }
            Requirement::Extension { name, present } => {
                if caps.has_extension(name) != *present {
                    return skip(if *present {
                        format!("Test requires unsupported extension {name}")
                    } else {
                        format!("Test requires the absence of extension {name}")
                    });
                }
            }
            Requirement::Rlimit(bytes) => budget = Some(*bytes),
            Requirement::SeparateShaderObjects(what) => {
                const EXT: &str = "GL_ARB_separate_shader_objects";
                return skip(if caps.gl_version < 41 && !caps.has_extension(EXT) {
                    format!("Test requires {EXT} (`{what}')")
                } else {
                    format!("`{what}': separate shader objects are not implemented")
                });
            }
            Requirement::Malformed(m) => {
                return Err(Outcome::new(Status::Fail, format!("line {}: {m}", r.line)))
            }
        }
    }
    if req.spirv {
        const EXT: &str = "GL_ARB_gl_spirv";
        return skip(if caps.has_extension(EXT) {
            "`SPIRV' in [require]: SPIR-V shaders are not implemented".to_string()
        } else {
            format!("Test requires unsupported extension {EXT} (`SPIRV' in [require]: the shaders are SPIR-V)")
        });
    }
    Ok(budget)
}

/// The skip of a test with a section of a stage GL 2.1 lacks (the first one), naming what
/// shader_runner checks before it compiles that section ([`shader_test::stage_requirement`]).
/// `None` when the test has no such section.
pub fn stage_skip(test: &shader_test::ShaderTest, caps: &Capabilities) -> Option<Outcome> {
    // shader_runner's `compile_and_bind_program` checks the extension of each ARB program
    // section.
    for p in &test.programs {
        let (ext, name) = p.requirement();
        if !caps.has_extension(ext) {
            return Some(Outcome::new(
                Status::Skip,
                format!(
                    "Test requires unsupported extension {ext} ([{name}] at line {})",
                    p.line
                ),
            ));
        }
    }
    let s = test.unsupported_stage.as_ref()?;
    let at = format!("[{}] at line {}", s.item, s.line);
    let reason = match shader_test::stage_requirement(&s.item) {
        Some((ext, core))
            if !caps.has_extension(ext) && core.is_none_or(|v| caps.gl_version < v) =>
        {
            match core {
                Some(v) => format!(
                    "Test requires GL {}.{} or extension {ext} ({at})",
                    v / 10,
                    v % 10
                ),
                None => format!("Test requires unsupported extension {ext} ({at})"),
            }
        }
        // The GL would have it; Tessera's runner does not drive it.
        _ => format!("{at}: not implemented by Tessera"),
    };
    Some(Outcome::new(Status::Skip, reason))
}

/// The kind of a test file.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum Kind {
    /// `.shader_test`.
    ShaderTest,
    /// A glslparsertest `.vert` / `.frag`.
    GlslParser,
}

/// A test file found under the paths.
#[derive(Clone, Debug, serde::Serialize, serde::Deserialize)]
pub struct TestFile {
    /// Its path.
    pub path: PathBuf,
    /// The path relative to the suite root, `/`-separated.
    pub rel: String,
    /// piglit's name for it.
    pub name: String,
    /// What it is.
    pub kind: Kind,
}

impl TestFile {
    /// The result of running this file.
    pub fn result(
        &self,
        outcome: Outcome,
        start: SystemTime,
        duration: Duration,
        peak_bytes: Option<u64>,
    ) -> TestResult {
        TestResult {
            path: self.path.clone(),
            rel: self.rel.clone(),
            name: self.name.clone(),
            outcome,
            start,
            duration,
            peak_bytes,
        }
    }
}

/// The suite root for `path`: the directory above the outermost `tests` or
/// `generated_tests` directory on the path (piglit's layout, and this repository's), or the
/// path itself (its directory, for a file).
pub fn default_root(path: &Path) -> PathBuf {
    let abs = std::path::absolute(path).unwrap_or_else(|_| path.to_path_buf());
    let mut root = None;
    for a in abs.ancestors() {
        if matches!(
            a.file_name().and_then(|n| n.to_str()),
            Some("tests" | "generated_tests")
        ) {
            root = a.parent().map(Path::to_path_buf);
        }
    }
    root.unwrap_or_else(|| {
        if abs.is_dir() {
            abs
        } else {
            abs.parent().map(Path::to_path_buf).unwrap_or(abs)
        }
    })
}

fn rel_path(path: &Path, root: &Path) -> String {
    let abs = std::path::absolute(path).unwrap_or_else(|_| path.to_path_buf());
    let rel = abs.strip_prefix(root).unwrap_or(&abs);
    rel.components()
        .map(|c| c.as_os_str().to_string_lossy())
        .collect::<Vec<_>>()
        .join("/")
}

/// piglit's test name for a root-relative path: without the leading `tests/` or
/// `generated_tests/`, without `.shader_test`, `/` as `@`, lower case.
pub fn test_name(rel: &str) -> String {
    let r = rel
        .strip_prefix("tests/")
        .or_else(|| rel.strip_prefix("generated_tests/"))
        .unwrap_or(rel);
    let r = r.strip_suffix(".shader_test").unwrap_or(r);
    r.replace('/', "@").to_lowercase()
}

fn kind_of(path: &Path) -> Option<Kind> {
    match path.extension().and_then(|e| e.to_str()) {
        Some("shader_test") => Some(Kind::ShaderTest),
        Some("vert" | "frag") => Some(Kind::GlslParser),
        _ => None,
    }
}

/// The test files under `paths` (directories recursively; files as given), sorted by
/// relative path. `.vert`/`.frag` files without a `[config]` block are shaders other tests
/// use, not tests, and are left out. `only` keeps one kind.
pub fn discover(
    paths: &[PathBuf],
    root: &Path,
    only: Option<Kind>,
) -> Result<Vec<TestFile>, String> {
    let mut found = Vec::new();
    for p in paths {
        if p.is_dir() {
            let mut stack = vec![p.clone()];
            while let Some(d) = stack.pop() {
                let rd = std::fs::read_dir(&d).map_err(|e| format!("{}: {e}", d.display()))?;
                for e in rd.flatten() {
                    let path = e.path();
                    if path.is_dir() {
                        stack.push(path);
                    } else if let Some(k) = kind_of(&path) {
                        found.push((path, k));
                    }
                }
            }
        } else if p.is_file() {
            match kind_of(p) {
                Some(k) => found.push((p.clone(), k)),
                None => {
                    return Err(format!(
                        "{}: not a test file (.shader_test, .vert or .frag)",
                        p.display()
                    ))
                }
            }
        } else {
            return Err(format!("{}: no such file or directory", p.display()));
        }
    }
    let mut tests: Vec<TestFile> = found
        .into_iter()
        .filter(|(_, k)| only.is_none_or(|o| o == *k))
        .filter(|(path, k)| {
            *k == Kind::ShaderTest
                || std::fs::read(path)
                    .map(|b| glslparser::is_test(&String::from_utf8_lossy(&b)))
                    .unwrap_or(true)
        })
        .map(|(path, kind)| {
            let rel = rel_path(&path, root);
            TestFile {
                name: test_name(&rel),
                rel,
                path,
                kind,
            }
        })
        .collect();
    tests.sort_by(|a, b| a.rel.cmp(&b.rel));
    tests.dedup_by(|a, b| a.rel == b.rel);
    Ok(tests)
}

/// How to run.
#[derive(Clone, Debug)]
pub struct Options {
    /// Worker threads.
    pub jobs: usize,
    /// Per-test time limit.
    pub timeout: Duration,
    /// Heap budget per test when its `[require]` has no `rlimit`.
    pub memory_budget: u64,
    /// The JIT precision tier of every test's context.
    pub precision: Precision,
    /// The approximations of every test's context in place of the tier's (`None`: the tier's).
    pub knobs: Option<Knobs>,
    /// Attach a program report to each `.shader_test` result.
    pub report: bool,
}

/// Runs one file: the job of one worker.
pub fn run_file(file: &TestFile, env: &Env, cancel: &Cancel) -> Outcome {
    let caps = &env.caps;
    let t0 = std::time::Instant::now();
    let text = match std::fs::read(&file.path) {
        Ok(b) => String::from_utf8_lossy(&b).into_owned(),
        Err(e) => return Outcome::new(Status::Fail, format!("cannot read: {e}")),
    };
    let at = |line: usize, msg: &str| format!("{}:{line}: {msg}", file.path.display());
    match file.kind {
        Kind::GlslParser => glslparser::run(&file.path, &text, caps),
        Kind::ShaderTest => {
            let req = match shader_test::parse_require(&text) {
                Ok(r) => r,
                Err(e) => return Outcome::new(Status::Fail, at(e.line, &e.message)),
            };
            let budget = match check_requirements(&req, caps) {
                Ok(b) => b,
                Err(o) => return o,
            };
            let test = match shader_test::parse(&text) {
                Ok(t) => t,
                Err(e) => return Outcome::new(Status::Fail, at(e.line, &e.message)),
            };
            let parse = t0.elapsed();
            let mut o = exec::run(&test, env, cancel);
            o.phases.parse = parse;
            if env.report && !test.shaders.is_empty() {
                o.report = Some(test_report(file, &test, env));
            }
            if o.budget.is_none() {
                o.budget = budget;
            }
            o
        }
    }
}

/// The program report of a test for the run's tier, as JSON (an `error` object when the
/// program does not build, or the JIT did not start).
fn test_report(file: &TestFile, test: &shader_test::ShaderTest, env: &Env) -> serde_json::Value {
    let built = crate::report::Input::from_shader_test(&file.rel, test).and_then(|input| {
        let jit = env.jit.as_deref().ok_or("the JIT did not start")?;
        crate::report::build(&input, &[env.precision], jit)
    });
    match built {
        Ok(r) => serde_json::to_value(r).unwrap_or(serde_json::Value::Null),
        Err(e) => serde_json::json!({ "error": e }),
    }
}

/// Runs `tests`, calling `on_result` as each finishes; returns the run.
pub fn run_tests(
    tests: Vec<TestFile>,
    opts: &Options,
    mut on_result: impl FnMut(&TestResult),
) -> Result<Run, String> {
    run_tests_with(tests, opts, |_| {}, |_, r| on_result(r))
}

/// [`run_tests`] with a hook: `on_start(i)` runs on the test's thread just before test `i`
/// (an index into `tests`) starts, and `on_result` gets each result with its index. The
/// worker process announces both to its supervisor (see [`supervise`]).
pub fn run_tests_with(
    tests: Vec<TestFile>,
    opts: &Options,
    on_start: impl Fn(usize) + Send + Sync + 'static,
    mut on_result: impl FnMut(usize, &TestResult),
) -> Result<Run, String> {
    let env = Arc::new(Env::new(opts.precision, opts.knobs, opts.report));
    let tests = Arc::new(tests);
    let start = SystemTime::now();
    let mut results: Vec<TestResult> = Vec::with_capacity(tests.len());
    let job_tests = Arc::clone(&tests);
    let job_env = Arc::clone(&env);
    let cfg = schedule::Config {
        threads: opts.jobs,
        timeout: opts.timeout,
        stack_size: 64 << 20,
    };
    schedule::run(
        tests.len(),
        &cfg,
        move |i, cancel| {
            on_start(i);
            run_file(&job_tests[i], &job_env, cancel)
        },
        |f| {
            let t = &tests[f.index];
            let mut outcome = f.outcome;
            let budget = outcome.budget.unwrap_or(opts.memory_budget);
            if let Some(peak) = f.peak_bytes {
                if peak > budget && !matches!(outcome.status, Status::Crash | Status::Timeout) {
                    outcome.status = Status::Fail;
                    outcome.reason = format!(
                        "memory budget exceeded: peak heap {} MiB > budget {} MiB",
                        peak >> 20,
                        budget >> 20
                    );
                }
            }
            let r = t.result(outcome, f.start, f.duration, f.peak_bytes);
            on_result(f.index, &r);
            results.push(r);
        },
    )?;
    Ok(Run::finished(results, start, opts.precision))
}

/// Writes the frame and failure-mask PNGs of each failed probe to `dir`, named after the
/// test and the probe's line. Returns the files written.
pub fn save_failures(run: &Run, dir: &Path) -> Result<Vec<PathBuf>, String> {
    std::fs::create_dir_all(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    let mut written = Vec::new();
    for r in &run.results {
        for f in &r.outcome.frames {
            let frame = probe::Frame::full(f.width, f.height, f.rgba.clone());
            let (shot, mask) = probe::failure_images(&frame, &f.bad);
            let stem = r.name.replace('@', "__");
            for (img, suffix) in [(shot, "frame"), (mask, "failed")] {
                let p = dir.join(format!("{stem}.line{}.{suffix}.png", f.line));
                img.save(&p).map_err(|e| format!("{}: {e}", p.display()))?;
                written.push(p);
            }
        }
    }
    Ok(written)
}

/// Counts of a run.
pub fn counts(results: &[TestResult]) -> Counts {
    let mut c = Counts::default();
    for r in results {
        c.add(r.outcome.status);
    }
    c
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_follow_piglit() {
        assert_eq!(
            test_name("tests/spec/glsl-1.10/execution/Fs-Abs.shader_test"),
            "spec@glsl-1.10@execution@fs-abs"
        );
        assert_eq!(
            test_name("generated_tests/spec/glsl-1.10/compiler/a.vert"),
            "spec@glsl-1.10@compiler@a.vert"
        );
        assert_eq!(test_name("shader_tests/x.shader_test"), "shader_tests@x");
    }

    #[test]
    fn root_detection() {
        assert_eq!(
            default_root(Path::new("/usr/lib/piglit/tests/spec/glsl-1.10")),
            PathBuf::from("/usr/lib/piglit")
        );
        assert_eq!(
            default_root(Path::new(
                "/usr/lib/piglit/generated_tests/spec/a.shader_test"
            )),
            PathBuf::from("/usr/lib/piglit")
        );
        assert_eq!(
            rel_path(Path::new("/r/tests/a/b.shader_test"), Path::new("/r")),
            "tests/a/b.shader_test"
        );
    }

    #[test]
    #[allow(clippy::result_large_err)]
    fn requirement_checks() {
        let caps = Capabilities::tessera();
        assert_eq!((caps.gl_version, caps.glsl_version), (21, 120));
        let check = |text: &str| {
            let req = shader_test::parse_require(text).expect("require");
            check_requirements(&req, &caps)
        };
        assert_eq!(
            check("[require]\nGLSL >= 1.10\nGL >= 2.1\n").ok(),
            Some(None)
        );
        assert_eq!(check("[require]\nrlimit 1024\n").ok(), Some(Some(1024)));
        let skip = |text: &str| match check(text) {
            Err(o) => (o.status, o.reason),
            Ok(_) => panic!("{text} should not pass"),
        };
        assert_eq!(
            skip("[require]\nGLSL >= 1.30\n"),
            (
                Status::Skip,
                "Test requires GLSL >= 1.30. Actual version GLSL 1.20.".into()
            )
        );
        assert_eq!(skip("[require]\nGL >= 3.0\n").0, Status::Skip);
        assert_eq!(
            skip("[require]\nGL ES >= 2.0\nGLSL ES >= 1.00\n").0,
            Status::Skip
        );
        assert_eq!(skip("[require]\nGL_ARB_DRAW_BUFFERS\n").0, Status::Skip);
        assert_eq!(
            skip("[require]\nGL_MAX_VARYING_COMPONENTS >= 100000\n").0,
            Status::Skip
        );
        assert_eq!(skip("[require]\nINT GL_BOGUS >= 1\n").0, Status::Fail);
        assert!(check("[require]\nGL_MAX_VARYING_COMPONENTS >= 16\n!GL_ARB_nonexistent\n").is_ok());
        assert!(check("[require]\nGL_ARB_texture_rectangle\n").is_ok());
    }

    /// Each requirement form checked against the engine (GL 2.1, GLSL 1.20), with the
    /// verdict shader_runner's process_requirement gives and a reason naming the line.
    #[test]
    #[allow(clippy::result_large_err)]
    fn requirement_forms_checked() {
        let caps = Capabilities::tessera();
        let check = |body: &str| {
            let req = shader_test::parse_require(&format!("[require]\n{body}\n"))
                .expect("require parses");
            check_requirements(&req, &caps)
        };
        let verdict = |body: &str| match check(body) {
            Err(o) => (o.status, o.reason),
            Ok(_) => (Status::Pass, String::new()),
        };
        let skip = |body: &str, reason: &str| {
            assert_eq!(verdict(body), (Status::Skip, reason.to_string()), "{body}");
        };
        // Met requirements run: a test Tessera can run is never a skip.
        for body in [
            "GL >= 2.1",
            "GL >= 1.3\nARB_vertex_program\nARB_fragment_program",
            "GL < 3.0\nGL == 2.1\nGL COMPAT >= 2.0\nGL CORE >= 2.0",
            "GLSL >= 1.20",
            "!GL_ARB_gl_spirv\n! GL_ARB_separate_shader_objects",
            "GL_MAX_VERTEX_ATTRIBS >= 16\nINT GL_MAX_TEXTURE_SIZE >= 4096\nINT GL_MAX_SAMPLES >= 4",
            "SSO DISABLED\nSPIRV NO\nSIZE 10 10\ndepthbuffer\nrequire GL_ARB_bogus",
            "FLOAT GL_MAX_TEXTURE_LOD_BIAS >= 2.0\n# GL_ARB_bogus",
        ] {
            assert!(check(body).is_ok(), "{body}");
        }
        // Versions: GL and GLSL compare ES and the number (version_compare).
        skip(
            "GL >= 3.0",
            "Test requires GL >= 3.0. Actual version is GL 2.1 (compatibility).",
        );
        skip(
            "GL ES >= 2.0",
            "Test requires GL ES >= 2.0. Actual version is GL 2.1 (compatibility).",
        );
        skip(
            "GL CORE >= 3.1",
            "Test requires GL CORE >= 3.1. Actual version is GL 2.1 (compatibility).",
        );
        skip(
            "GL ES >= 3.0\nGLSL ES >= 3.00",
            "Test requires GL ES >= 3.0. Actual version is GL 2.1 (compatibility).",
        );
        skip(
            "GLSL >= 1.30",
            "Test requires GLSL >= 1.30. Actual version GLSL 1.20.",
        );
        // Extensions, present and absent (`!`).
        skip(
            "GL_ARB_gpu_shader5",
            "Test requires unsupported extension GL_ARB_gpu_shader5",
        );
        skip(
            "GL_MAX_CLIP_PLANES >= 8",
            "Test requires unsupported extension GL_MAX_CLIP_PLANES",
        );
        skip(
            "!GL_ARB_texture_rectangle",
            "Test requires the absence of extension GL_ARB_texture_rectangle",
        );
        // Limits, named and INT.
        let max_attribs = caps.limit("GL_MAX_VERTEX_ATTRIBS").expect("known limit");
        skip(
            "GL_MAX_VERTEX_ATTRIBS > 1000",
            &format!(
                "Test requires GL_MAX_VERTEX_ATTRIBS > 1000. The driver supports {max_attribs}."
            ),
        );
        skip(
            "INT GL_MAX_VERTEX_ATTRIBS >= 0x1000",
            &format!(
                "Test requires GL_MAX_VERTEX_ATTRIBS >= 4096. The driver supports {max_attribs}."
            ),
        );
        // Directives.
        skip(
            "SSO ENABLED",
            "Test requires GL_ARB_separate_shader_objects (`SSO ENABLED')",
        );
        skip(
            "SEPARABLE PROGRAM ENABLED",
            "Test requires GL_ARB_separate_shader_objects (`SEPARABLE PROGRAM ENABLED')",
        );
        skip(
            "SPIRV YES",
            "Test requires unsupported extension GL_ARB_gl_spirv (`SPIRV' in [require]: the shaders are SPIR-V)",
        );
        // SPIR-V is found out at the first SPIR-V section, after every requirement line.
        skip(
            "SPIRV ONLY\nGL >= 4.5",
            "Test requires GL >= 4.5. Actual version is GL 2.1 (compatibility).",
        );
        // In order: the first unmet line decides, and a malformed line is a FAIL only when
        // reached (process_requirement's REQUIREs), so an earlier skip wins.
        skip(
            "GL_ARB_bogus\nINT GL_MAX_SAMPLES lots",
            "Test requires unsupported extension GL_ARB_bogus",
        );
        let fail = |body: &str, reason: &str| {
            assert_eq!(verdict(body), (Status::Fail, reason.to_string()), "{body}");
        };
        fail(
            "INT GL_MAX_SAMPLES lots",
            "line 2: Invalid comparison operation at: lots",
        );
        fail(
            "GLSL == 1.10",
            "line 2: Unsupported GLSL version comparison",
        );
        fail("SPIRV MAYBE", "line 2: Unknown SPIRV line in [require]");
        fail("rlimit -", "line 2: Invalid rlimit argument at: -");
        // glGetIntegerv of an enum the GL lacks raises GL_INVALID_ENUM: "Error reading".
        fail(
            "INT GL_MAX_GEOMETRY_OUTPUT_VERTICES >= 4",
            "line 2: Error reading GL_MAX_GEOMETRY_OUTPUT_VERTICES: not an integer the engine's GL 2.1 has",
        );
        assert_eq!(check("rlimit 0x100000").ok(), Some(Some(1 << 20)));
    }

    /// A section of a stage GL 2.1 lacks skips naming the extension shader_runner checks,
    /// whatever the commands after it say.
    #[test]
    fn stage_skips_name_the_extension() {
        let mut caps = Capabilities::tessera();
        caps.extensions.remove("GL_ARB_vertex_program");
        caps.extensions.remove("GL_ARB_fragment_program");
        let reason = |text: &str| {
            let t = shader_test::parse(text).expect("parses");
            stage_skip(&t, &caps).map(|o| (o.status, o.reason))
        };
        assert_eq!(
            reason("[require]\nGL >= 1.3\nARB_vertex_program\n[vertex program]\n!!ARBvp1.0\nEND\n[test]\nparameter local_vp 0 (1, 0, 0, 0)\n"),
            Some((
                Status::Skip,
                "Test requires unsupported extension GL_ARB_vertex_program ([vertex program] at line 4)".into()
            ))
        );
        assert_eq!(
            reason("[require]\nGL_ARB_fragment_program\n[vertex shader passthrough]\n[fragment program]\n!!ARBfp1.0\nEND\n[test]\nparameter local_fp 0 (1, 0, 0, 0)\n"),
            Some((
                Status::Skip,
                "Test requires unsupported extension GL_ARB_fragment_program ([fragment program] at line 4)".into()
            ))
        );
        assert_eq!(
            reason("[require]\nGLSL >= 1.10\n[geometry shader]\nvoid main() {}\n"),
            Some((
                Status::Skip,
                "Test requires GL 3.2 or extension GL_ARB_geometry_shader4 ([geometry shader] at line 3)".into()
            ))
        );
        assert_eq!(
            reason("[require]\nGLSL >= 1.10\n[vertex shader passthrough]\n[test]\ndraw rect -1 -1 2 2\n"),
            None
        );
    }
}
