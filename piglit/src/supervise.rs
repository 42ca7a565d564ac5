//! Running tests in a worker process, so that a run survives what `catch_unwind` cannot: an
//! abort, a failed allocation, a stack overflow, a fault in JIT code.
//!
//! The supervisor ([`run`]) starts a worker (the same binary, through a command its caller
//! builds) and writes it one JSON line of options and one line per test on stdin. The worker
//! ([`worker_main`]) runs them with [`crate::run_tests_with`], in process and in parallel as
//! before, and writes a JSON line on stdout when a test starts and when it finishes. When
//! the worker dies, the tests it had started and not finished are the suspects; the others
//! that had not started go to a new worker.
//!
//! One worker with `jobs` threads (rather than `jobs` one-thread workers) keeps the
//! in-process speed: one JIT and one rasterizer pool per run, no per-process start-up per
//! test, the same scheduling as `--no-isolation`. The price is that a death takes every
//! test in flight with it and does not say which one caused it; so when several were in
//! flight they are run again one at a time in a one-thread worker, where a death has exactly
//! one suspect, and only that test is recorded as `crash`. The others get their own result.
//!
//! The worker's own watchdog reports timeouts as before; the supervisor only steps in when
//! the worker says nothing for much longer than the timeout (it is stuck as a whole), and
//! then kills it and records the tests in flight as crashes.

use std::collections::VecDeque;
use std::io::{BufRead, BufReader, Read, Write};
use std::process::{Command, ExitStatus, Stdio};
use std::sync::mpsc::{self, RecvTimeoutError};
use std::thread;
use std::time::{Duration, Instant, SystemTime};

use serde::{Deserialize, Serialize};

use crate::results::{Outcome, Run, Status, TestResult};
use crate::{Options, TestFile};

/// Lines of the worker's stderr kept for a crash's log.
const STDERR_TAIL: usize = 20;

/// The options line of a worker's input.
#[derive(Serialize, Deserialize)]
struct WireOptions {
    jobs: usize,
    timeout: Duration,
    memory_budget: u64,
    precision: String,
    /// `None`: the tier's knobs; else [`tessera_jit::Knobs`]' text form.
    knobs: Option<String>,
    report: bool,
}

/// A test line of a worker's input: the supervisor's index and the test.
#[derive(Serialize, Deserialize)]
struct WireTest {
    index: usize,
    test: TestFile,
}

/// A line of a worker's output.
#[derive(Serialize, Deserialize)]
#[serde(tag = "event", rename_all = "snake_case")]
enum Message {
    /// Test `index` (the supervisor's) is about to run.
    Started { index: usize },
    /// Test `index` finished.
    Finished {
        index: usize,
        // Boxed: a result is far larger than a start message.
        outcome: Box<Outcome>,
        start: SystemTime,
        duration: Duration,
        peak_bytes: Option<u64>,
    },
}

/// The worker side: reads the options and tests from stdin, runs them, and writes a
/// [`Message`] line to stdout as each test starts and finishes. Errors are about the input.
pub fn worker_main() -> Result<(), String> {
    let mut input = String::new();
    std::io::stdin()
        .read_to_string(&mut input)
        .map_err(|e| format!("reading the test list: {e}"))?;
    let mut lines = input.lines();
    let wire: WireOptions = serde_json::from_str(lines.next().unwrap_or_default())
        .map_err(|e| format!("bad options line: {e}"))?;
    let precision = wire
        .precision
        .parse()
        .map_err(|e| format!("bad precision `{}': {e}", wire.precision))?;
    let knobs = wire
        .knobs
        .as_deref()
        .map(str::parse)
        .transpose()
        .map_err(|e| format!("bad knobs: {e}"))?;
    let opts = Options {
        jobs: wire.jobs,
        timeout: wire.timeout,
        memory_budget: wire.memory_budget,
        precision,
        knobs,
        report: wire.report,
    };
    let mut indices = Vec::new();
    let mut tests = Vec::new();
    for l in lines {
        let t: WireTest = serde_json::from_str(l).map_err(|e| format!("bad test line: {e}"))?;
        indices.push(t.index);
        tests.push(t.test);
    }
    let indices = std::sync::Arc::new(indices);
    let start_indices = std::sync::Arc::clone(&indices);
    crate::run_tests_with(
        tests,
        &opts,
        move |i| {
            emit(&Message::Started {
                index: start_indices[i],
            })
        },
        |i, r| {
            emit(&Message::Finished {
                index: indices[i],
                outcome: Box::new(r.outcome.clone()),
                start: r.start,
                duration: r.duration,
                peak_bytes: r.peak_bytes,
            })
        },
    )?;
    Ok(())
}

/// Writes one message line, flushed so that the supervisor has it before any crash.
fn emit(m: &Message) {
    let Ok(line) = serde_json::to_string(m) else {
        return;
    };
    let mut out = std::io::stdout().lock();
    // A write error means the supervisor is gone; the worker's results have nowhere to go
    // and it ends when the supervisor's pipe closes, so there is nothing better to do.
    let _ = writeln!(out, "{line}").and_then(|()| out.flush());
}

/// Where a test is in the supervised run.
#[derive(Clone, Copy, PartialEq, Eq)]
enum State {
    /// Not started (or to run again after a worker died).
    Pending,
    /// A worker announced it, at this time.
    Started(Instant, SystemTime),
    /// Its result is in.
    Done,
}

/// How a worker ended.
struct Ended {
    /// Tests it started and did not finish.
    in_flight: Vec<usize>,
    /// Whether it reported any result.
    progressed: bool,
    /// Why it died, when it did: its exit status and last stderr line.
    death: Option<String>,
    /// The last lines of its stderr.
    stderr: String,
}

/// The supervisor: runs `tests` in worker processes started by `worker()` (the caller's
/// binary with its hidden worker command; stdin, stdout and stderr are set here), calling
/// `on_result` as each finishes, as [`crate::run_tests`] does. A test whose worker died
/// under it is a `crash` whose reason names the signal or exit status and the last stderr
/// line; the run goes on in a new worker.
pub fn run(
    tests: Vec<TestFile>,
    opts: &Options,
    worker: impl Fn() -> Command,
    mut on_result: impl FnMut(&TestResult),
) -> Result<Run, String> {
    let start = SystemTime::now();
    let mut state = vec![State::Pending; tests.len()];
    let mut results = Vec::with_capacity(tests.len());
    // Tests in flight in a worker that died with several in flight: each runs again alone.
    let mut suspects: Vec<usize> = Vec::new();
    // Workers in a row that died before starting a test: one may be bad luck (killed from
    // outside), several mean a worker cannot run at all.
    let mut barren = 0;
    loop {
        let serial = !suspects.is_empty();
        let batch: Vec<usize> = if serial {
            std::mem::take(&mut suspects)
        } else {
            (0..tests.len())
                .filter(|&i| state[i] == State::Pending)
                .collect()
        };
        if batch.is_empty() {
            break;
        }
        let jobs = if serial { 1 } else { opts.jobs };
        // Callers mark the test done in `state` first.
        let mut finish = |r: TestResult| {
            on_result(&r);
            results.push(r);
        };
        let ended = run_worker(&tests, &batch, opts, jobs, &worker, &mut state, &mut finish)?;
        let Some(death) = ended.death else {
            continue;
        };
        if ended.in_flight.is_empty() && !ended.progressed {
            barren += 1;
            if barren < 3 {
                if serial {
                    suspects = batch;
                }
                continue;
            }
            return Err(format!(
                "the worker process {death} before starting a test{}",
                if ended.stderr.is_empty() {
                    String::new()
                } else {
                    format!(":\n{}", ended.stderr)
                }
            ));
        }
        barren = 0;
        if ended.in_flight.len() > 1 && !serial {
            for &i in &ended.in_flight {
                state[i] = State::Pending;
            }
            suspects = ended.in_flight;
        } else {
            for &i in &ended.in_flight {
                let (duration, t0) = match state[i] {
                    State::Started(at, wall) => (at.elapsed(), wall),
                    _ => (Duration::ZERO, SystemTime::now()),
                };
                let mut outcome = Outcome::new(Status::Crash, death.clone());
                outcome.log = ended.stderr.clone();
                state[i] = State::Done;
                finish(tests[i].result(outcome, t0, duration, None));
            }
        }
        // In a serial batch the suspects after the one that crashed have not run yet.
        if serial {
            suspects = batch
                .into_iter()
                .filter(|&i| state[i] != State::Done)
                .collect();
            for &i in &suspects {
                state[i] = State::Pending;
            }
        }
    }
    Ok(Run::finished(results, start, opts.precision))
}

/// A line the supervisor reads from a worker's stdout.
enum Event {
    Line(Vec<u8>),
    Eof,
}

/// Runs `batch` in one worker with `jobs` threads until it exits.
fn run_worker(
    tests: &[TestFile],
    batch: &[usize],
    opts: &Options,
    jobs: usize,
    worker: &impl Fn() -> Command,
    state: &mut [State],
    finish: &mut impl FnMut(TestResult),
) -> Result<Ended, String> {
    let mut child = worker()
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .map_err(|e| format!("cannot start the worker process: {e}"))?;
    let mut input = String::new();
    let wire = WireOptions {
        jobs,
        timeout: opts.timeout,
        memory_budget: opts.memory_budget,
        precision: opts.precision.name().to_string(),
        knobs: opts.knobs.map(|k| k.to_string()),
        report: opts.report,
    };
    let line = |v: Result<String, serde_json::Error>| v.map_err(|e| format!("worker input: {e}"));
    input.push_str(&line(serde_json::to_string(&wire))?);
    input.push('\n');
    for &index in batch {
        let test = tests[index].clone();
        input.push_str(&line(serde_json::to_string(&WireTest { index, test }))?);
        input.push('\n');
    }
    // Written from a thread: the worker reads it all before it writes, but a large list
    // must not block the supervisor if the worker dies reading it.
    let writer = child.stdin.take().map(|mut stdin| {
        thread::spawn(move || {
            // A failed write means the worker died; its exit status says why.
            let _ = stdin.write_all(input.as_bytes());
        })
    });
    // The worker's stderr goes on to ours, its tail kept for the crash log.
    let stderr = child.stderr.take().map(|err| {
        thread::spawn(move || {
            let mut tail = VecDeque::new();
            let mut r = BufReader::new(err);
            let mut buf = Vec::new();
            while matches!(r.read_until(b'\n', &mut buf), Ok(n) if n > 0) {
                let l = String::from_utf8_lossy(&buf).trim_end().to_string();
                eprintln!("{l}");
                if tail.len() == STDERR_TAIL {
                    tail.pop_front();
                }
                tail.push_back(l);
                buf.clear();
            }
            tail
        })
    });
    let (tx, rx) = mpsc::channel();
    if let Some(out) = child.stdout.take() {
        thread::spawn(move || {
            let mut r = BufReader::new(out);
            loop {
                let mut buf = Vec::new();
                match r.read_until(b'\n', &mut buf) {
                    Ok(n) if n > 0 => {
                        if tx.send(Event::Line(buf)).is_err() {
                            return;
                        }
                    }
                    _ => {
                        let _ = tx.send(Event::Eof);
                        return;
                    }
                }
            }
        });
    }
    // The worker reports a timeout itself shortly after `opts.timeout`; silence for much
    // longer while tests are in flight means the worker as a whole is stuck.
    let silence = opts.timeout * 2 + Duration::from_secs(10);
    let mut progressed = false;
    let mut hung = false;
    let mut last = Instant::now();
    loop {
        match rx.recv_timeout(Duration::from_millis(500)) {
            Ok(Event::Line(l)) => {
                last = Instant::now();
                let (stray, message) = parse_line(&l);
                if !stray.is_empty() {
                    // Not the worker's protocol (a `print!` in the code under test): pass it on.
                    eprintln!("{}", String::from_utf8_lossy(stray).trim_end());
                }
                match message {
                    Some(Message::Started { index })
                        if state.get(index) == Some(&State::Pending) =>
                    {
                        state[index] = State::Started(Instant::now(), SystemTime::now());
                    }
                    Some(Message::Finished {
                        index,
                        outcome,
                        start,
                        duration,
                        peak_bytes,
                    }) if state.get(index).is_some_and(|s| *s != State::Done) => {
                        progressed = true;
                        state[index] = State::Done;
                        finish(tests[index].result(*outcome, start, duration, peak_bytes));
                    }
                    _ => {}
                }
            }
            Ok(Event::Eof) | Err(RecvTimeoutError::Disconnected) => break,
            Err(RecvTimeoutError::Timeout) => {
                let in_flight = batch
                    .iter()
                    .any(|&i| matches!(state[i], State::Started(..)));
                if in_flight && last.elapsed() > silence {
                    hung = true;
                    // An error here means it already exited; `wait` below reaps it.
                    let _ = child.kill();
                    break;
                }
            }
        }
    }
    let status = child
        .wait()
        .map_err(|e| format!("waiting for the worker process: {e}"))?;
    if let Some(w) = writer {
        let _ = w.join();
    }
    let tail: Vec<String> = stderr
        .and_then(|h| h.join().ok())
        .map(Vec::from)
        .unwrap_or_default();
    let in_flight: Vec<usize> = batch
        .iter()
        .copied()
        .filter(|&i| matches!(state[i], State::Started(..)))
        .collect();
    let all_done = batch.iter().all(|&i| state[i] == State::Done);
    let death = (!all_done).then(|| {
        let what = if hung {
            format!(
                "stopped responding (nothing for {} s) and was killed",
                silence.as_secs()
            )
        } else {
            describe(status)
        };
        match tail.iter().rev().find(|l| !l.trim().is_empty()) {
            Some(l) => format!("worker process {what}: {l}"),
            None => format!("worker process {what}"),
        }
    });
    Ok(Ended {
        in_flight,
        progressed,
        death,
        stderr: tail.join("\n"),
    })
}

/// Splits a line of the worker's stdout into what precedes its message (output of the code
/// under test without a newline, which the message then ended) and the message, if any.
fn parse_line(l: &[u8]) -> (&[u8], Option<Message>) {
    if let Ok(m) = serde_json::from_slice::<Message>(l) {
        return (&[], Some(m));
    }
    // The first tag: a later one may be inside the message (a report's JSON).
    const TAG: &[u8] = b"{\"event\":";
    let at = l.windows(TAG.len()).position(|w| w == TAG);
    match at.map(|at| (at, serde_json::from_slice::<Message>(&l[at..]))) {
        Some((at, Ok(m))) => (&l[..at], Some(m)),
        _ => (l, None),
    }
}

/// "was killed by SIGABRT", "exited with status 3".
fn describe(status: ExitStatus) -> String {
    #[cfg(unix)]
    {
        use std::os::unix::process::ExitStatusExt;
        if let Some(sig) = status.signal() {
            return format!("was killed by {}", signal_name(sig));
        }
    }
    match status.code() {
        Some(c) => format!("exited with status {c}"),
        None => format!("ended ({status})"),
    }
}

/// The usual name of a signal number (Linux numbering), else `signal N`.
fn signal_name(sig: i32) -> String {
    let name = match sig {
        1 => "SIGHUP",
        2 => "SIGINT",
        3 => "SIGQUIT",
        4 => "SIGILL",
        5 => "SIGTRAP",
        6 => "SIGABRT",
        7 => "SIGBUS",
        8 => "SIGFPE",
        9 => "SIGKILL",
        11 => "SIGSEGV",
        13 => "SIGPIPE",
        15 => "SIGTERM",
        24 => "SIGXCPU",
        25 => "SIGXFSZ",
        31 => "SIGSYS",
        _ => return format!("signal {sig}"),
    };
    name.to_string()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn messages_round_trip() {
        let m = Message::Finished {
            index: 3,
            outcome: Box::new(Outcome::new(Status::Fail, "probe at line 7")),
            start: SystemTime::now(),
            duration: Duration::from_millis(12),
            peak_bytes: Some(1 << 20),
        };
        let line = serde_json::to_string(&m).expect("serialize");
        match serde_json::from_str::<Message>(&line).expect("parse") {
            Message::Finished {
                index,
                outcome,
                peak_bytes,
                ..
            } => {
                assert_eq!(
                    (index, outcome.status, peak_bytes),
                    (3, Status::Fail, Some(1 << 20))
                );
                assert_eq!(outcome.reason, "probe at line 7");
            }
            Message::Started { .. } => panic!("wrong message"),
        }
        let mixed = format!("partial output{line}\n");
        match parse_line(mixed.as_bytes()) {
            (stray, Some(Message::Finished { index: 3, .. })) => {
                assert_eq!(stray, b"partial output")
            }
            _ => panic!("message not found in `{mixed}'"),
        }
        assert!(parse_line(b"hello\n").1.is_none());
        assert_eq!(signal_name(6), "SIGABRT");
        assert_eq!(signal_name(64), "signal 64");
    }
}
