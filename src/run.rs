//! `tessera run` and `tessera merge`: the command-line side of [`tessera_piglit`] (arguments,
//! what is printed, exit status).
//!
//! Output of `run`: one line per test that did not pass or skip (`FAIL path: reason`,
//! `CRASH ...`, `TIMEOUT ...`, `WARN ...`, marked `[expected]` when the expectation file lists
//! it), then with `--expect` the differences from it, then the summary line
//! `N passed, N failed (N crashed, N timed out), N skipped in T s, precision <tier>`.
//!
//! By default the tests run in a worker process (this binary's hidden `__worker` command)
//! under [`tessera_piglit::supervise`], so a test that aborts or faults is a `crash` and the
//! run goes on; `--no-isolation` runs them in this process.
//!
//! Exit status: with `--expect`, 0 exactly when every result matches the file; without, 0
//! when nothing failed. 2 for usage errors (no tests, unreadable files).

use std::path::PathBuf;
use std::process::ExitCode;
use std::time::Duration;

use tessera_piglit::expect::Expectations;
use tessera_piglit::progress::Progress;
use tessera_piglit::results::{self, Status};
use tessera_piglit::shard::Shard;
use tessera_piglit::{self as runner, Kind, Options};

/// Arguments of `tessera run`.
#[derive(Debug)]
pub struct RunArgs {
    /// Files and directories.
    pub paths: Vec<PathBuf>,
    /// Suite root for names, shards and expectations (default: detected).
    pub root: Option<PathBuf>,
    /// Worker threads (default: the number of CPUs).
    pub jobs: Option<usize>,
    /// Per-test timeout in seconds.
    pub timeout: f64,
    /// Per-test heap budget in MiB (when the test has no `rlimit`).
    pub memory_budget_mib: u64,
    /// `K/N`.
    pub shard: Option<String>,
    /// Expectation file.
    pub expect: Option<PathBuf>,
    /// Accept skips of tests the expectation file does not list.
    pub allow_unlisted_skips: bool,
    /// Write an expectation file of this run's non-passing results here.
    pub write_expect: Option<PathBuf>,
    /// piglit results JSON to write.
    pub results: Option<PathBuf>,
    /// JUnit XML to write.
    pub junit: Option<PathBuf>,
    /// Directory for failing-probe PNGs.
    pub save_failures: Option<PathBuf>,
    /// Only this kind of test.
    pub only: Option<Kind>,
    /// Print the full log of each failure.
    pub verbose: bool,
    /// No progress output.
    pub quiet: bool,
    /// Print the time per phase.
    pub profile: bool,
    /// The JIT precision tier.
    pub precision: tessera_jit::Precision,
    /// The approximations in place of the tier's (`None`: the tier's).
    pub knobs: Option<tessera_jit::Knobs>,
    /// Add each test's program report to the results file.
    pub report: bool,
    /// Run in this process instead of a supervised worker process.
    pub no_isolation: bool,
}

impl RunArgs {
    /// The defaults of `tessera run DIR` (what `tessera` with no arguments runs on the
    /// bundled suite).
    pub fn bundled(dir: PathBuf) -> Self {
        Self {
            paths: vec![dir],
            root: None,
            jobs: None,
            timeout: 10.0,
            memory_budget_mib: 2048,
            shard: None,
            expect: None,
            allow_unlisted_skips: false,
            write_expect: None,
            results: None,
            junit: None,
            save_failures: None,
            only: None,
            verbose: false,
            quiet: false,
            profile: false,
            precision: tessera_jit::Precision::Precise,
            knobs: None,
            report: false,
            no_isolation: false,
        }
    }
}

fn usage(msg: String) -> ExitCode {
    eprintln!("tessera run: {msg}");
    ExitCode::from(2)
}

/// The `run` command.
pub fn run(args: RunArgs) -> ExitCode {
    let Some(first) = args.paths.first() else {
        return usage("no paths given".into());
    };
    let root = args
        .root
        .clone()
        .map(|r| std::path::absolute(&r).unwrap_or(r))
        .unwrap_or_else(|| runner::default_root(first));
    let shard = match args.shard.as_deref().map(Shard::parse).transpose() {
        Ok(s) => s,
        Err(e) => return usage(e),
    };
    if !(args.timeout > 0.0 && args.timeout.is_finite()) {
        return usage(format!(
            "--timeout must be a positive number of seconds, got {}",
            args.timeout
        ));
    }
    // The expectation file's leading comment block, kept by --write-expect.
    let mut expect_header = None;
    let expectations = match &args.expect {
        Some(p) => match std::fs::read_to_string(p) {
            Ok(text) => {
                let header: Vec<&str> = text
                    .lines()
                    .take_while(|l| l.starts_with('#'))
                    .map(|l| l.trim_start_matches('#').strip_prefix(' ').unwrap_or(""))
                    .collect();
                expect_header = (!header.is_empty()).then(|| header.join("\n"));
                match Expectations::parse(p, &text, &root) {
                    Ok(e) if args.allow_unlisted_skips => Some(e.allow_unlisted_skips()),
                    Ok(e) => Some(e),
                    Err(e) => return usage(e),
                }
            }
            Err(e) => return usage(format!("{}: {e}", p.display())),
        },
        None => None,
    };
    let mut tests = match runner::discover(&args.paths, &root, args.only) {
        Ok(t) => t,
        Err(e) => return usage(e),
    };
    if tests.is_empty() {
        return usage("no tests found under the given paths".into());
    }
    // An empty shard is normal (more shards than tests in a directory) and runs nothing.
    if let Some(s) = shard {
        tests.retain(|t| s.contains(&t.rel));
    }
    let opts = Options {
        jobs: args
            .jobs
            .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get())),
        timeout: Duration::from_secs_f64(args.timeout),
        memory_budget: args.memory_budget_mib.saturating_mul(1 << 20),
        precision: args.precision,
        knobs: args.knobs,
        report: args.report,
    };
    let opts_jobs = opts.jobs;
    let mut progress = Progress::new(tests.len(), args.quiet);
    let on_result = |r: &results::TestResult| progress.finished(r.outcome.status);
    let run = if args.no_isolation {
        runner::run_tests(tests, &opts, on_result)
    } else {
        match std::env::current_exe() {
            Ok(exe) => tessera_piglit::supervise::run(
                tests,
                &opts,
                || {
                    let mut c = std::process::Command::new(&exe);
                    c.arg("__worker");
                    c
                },
                on_result,
            ),
            Err(e) => Err(format!(
                "cannot find this executable to start a worker: {e}"
            )),
        }
    };
    let run = match run {
        Ok(r) => r,
        Err(e) => {
            progress.finish();
            eprintln!("tessera run: {e}");
            return ExitCode::from(2);
        }
    };
    progress.finish();

    for r in &run.results {
        let label = match r.outcome.status {
            Status::Pass | Status::Skip => continue,
            Status::Fail => "FAIL",
            Status::Warn => "WARN",
            Status::Crash => "CRASH",
            Status::Timeout => "TIMEOUT",
        };
        let known = expectations
            .as_ref()
            .and_then(|e| e.get(&r.rel))
            .is_some_and(|e| e.status == r.outcome.status);
        println!(
            "{label} {}: {}{}",
            r.rel,
            r.outcome.reason,
            if known { " [expected]" } else { "" }
        );
        if args.verbose && !r.outcome.log.is_empty() {
            for l in r.outcome.log.lines() {
                println!("    {l}");
            }
        }
    }

    let mut ok = true;
    let mut io_error = false;
    if let Some(e) = &expectations {
        let report = e.check(&run.results);
        for m in &report.mismatches {
            let what = if m.got == Status::Pass {
                "unexpected pass".to_string()
            } else {
                format!("expected {}, got {}", m.expected, m.got)
            };
            println!(
                "UNEXPECTED {}: {what}{}",
                m.rel,
                if m.reason.is_empty() {
                    String::new()
                } else {
                    format!(": {}", m.reason)
                }
            );
        }
        if shard.is_none() && !report.unmatched.is_empty() {
            println!(
                "note: {} expectation entries match no test that ran (first: {})",
                report.unmatched.len(),
                report.unmatched[0]
            );
        }
        ok = report.mismatches.is_empty();
        println!(
            "{} result(s) differ from {} ({} entries)",
            report.mismatches.len(),
            args.expect
                .as_ref()
                .map(|p| p.display().to_string())
                .unwrap_or_default(),
            e.len()
        );
    }
    if let Some(p) = &args.write_expect {
        let header = expect_header.clone().unwrap_or_else(|| {
            format!(
                "Non-passing results of `tessera run` (precision {}), with reasons: an entry's \
                 old\nreason is kept, a new one has the runner's. Review before committing.",
                args.precision
            )
        });
        let text = tessera_piglit::expect::write(&run.results, expectations.as_ref(), &header);
        if let Err(e) = std::fs::write(p, text) {
            eprintln!("tessera run: {}: {e}", p.display());
            io_error = true;
        }
    }
    let counts = runner::counts(&run.results);
    if expectations.is_none() {
        ok = counts.failed() == 0;
    }
    if let Some(p) = &args.results {
        let name = p
            .file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_else(|| "tessera".into());
        if let Err(e) = results::write_json(p, &results::piglit_json(&run, &name)) {
            eprintln!("tessera run: {e}");
            io_error = true;
        }
    }
    if let Some(p) = &args.junit {
        if let Err(e) = std::fs::write(p, results::junit_xml(&run)) {
            eprintln!("tessera run: {}: {e}", p.display());
            io_error = true;
        }
    }
    if let Some(dir) = &args.save_failures {
        match runner::save_failures(&run, dir) {
            Ok(files) if !files.is_empty() => {
                println!("wrote {} PNG files to {}", files.len(), dir.display())
            }
            Ok(_) => {}
            Err(e) => {
                eprintln!("tessera run: {e}");
                io_error = true;
            }
        }
    }
    let secs = run
        .end
        .duration_since(run.start)
        .unwrap_or_default()
        .as_secs_f64();
    if args.profile {
        let mut p = results::Phases::default();
        for r in &run.results {
            p.add(&r.outcome.phases);
        }
        println!(
            "time in tests (summed over {} threads): parse {:.2} s, GLSL compile and link {:.2} s, \
             first draw of each program (JIT compile + raster) {:.2} s, other draws {:.2} s, \
             probes {:.2} s",
            opts_jobs,
            p.parse.as_secs_f64(),
            p.compile_link.as_secs_f64(),
            p.first_draws.as_secs_f64(),
            p.draws.as_secs_f64(),
            p.probes.as_secs_f64()
        );
    }
    match args.knobs {
        Some(k) => println!(
            "{counts} in {secs:.2} s, precision {}, knobs {k}",
            args.precision
        ),
        None => println!("{counts} in {secs:.2} s, precision {}", args.precision),
    }
    if io_error {
        ExitCode::from(2)
    } else if ok {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(1)
    }
}

/// The `merge` command: combines results files into `out` and prints the summary line.
pub fn merge(files: &[PathBuf], out: &std::path::Path) -> ExitCode {
    let merged = match runner::merge::merge(files) {
        Ok(m) => m,
        Err(e) => return usage_merge(e),
    };
    for d in &merged.duplicates {
        eprintln!("tessera merge: `{d}' appears in several files; kept the last");
    }
    if let Err(e) = results::write_json(out, &merged.value) {
        return usage_merge(e);
    }
    println!("{}", merged.counts);
    ExitCode::SUCCESS
}

fn usage_merge(msg: String) -> ExitCode {
    eprintln!("tessera merge: {msg}");
    ExitCode::from(2)
}
