//! What the C-ABI tests share: the two libraries under comparison, the system C compiler, the
//! runs of one client program against each library, and the comparison of their outputs.
//!
//! Each client (a C program of `tests/c/`, a Python script of `tests/py/`) runs twice as the
//! same binary: against Mesa's `libOSMesa.so.8` (Debian libosmesa6, the reference) and
//! against ours, found first through `LD_LIBRARY_PATH` pointing at a directory that holds
//! `libOSMesa.so.8` (and the `.so` and `.so.6` names, which PyOpenGL and GLFW ask for) as
//! links to `target/release/libOSMesa.so`. The C programs are linked against Mesa's
//! `libOSMesa.so` (the `-dev` link), so the binary needs no rebuilding to switch libraries:
//! the dynamic loader picks whichever `libOSMesa.so.8` comes first.
//!
//! A program writes `values.txt` (one fact per line, `key value...`) and PAM images into the
//! directory it is given; [`compare_values`] and [`compare_images`] check ours against Mesa's
//! with the rules and tolerances each test states. Outputs are kept under
//! `target/osmesa-tests/<test>/{mesa,ours}` for inspection.
//!
//! A missing tool (cc, Mesa's library or headers, python3 and its modules) skips the test with
//! a message saying what is missing; under `CI=true`, where `.ci/run` installs them, it fails.
//! `TESSERA_OSMESA_LIB=/path/libOSMesa.so.8` tests that library instead of ours. Pointed at
//! Mesa's own, it checks the test programs themselves: every comparison is then exact, except
//! where a test expects ours to differ from Mesa (a 2.1 version, OSMESA_BGR, the refusals).
//!
//! `cargo test` builds and links the cdylib (`target/release/libOSMesa.so`) before it runs the
//! tests; only when that file is missing does [`setup`] run `cargo build -p tessera-osmesa`.

// Each test binary uses a part of this module.
#![allow(dead_code)]

use std::collections::HashMap;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use std::sync::{Mutex, OnceLock};

/// Where Debian's libosmesa6 installs Mesa's library.
pub const MESA_LIB: &str = "/usr/lib/x86_64-linux-gnu/libOSMesa.so.8";
/// The header of libosmesa6-dev, which the C programs are compiled against.
pub const OSMESA_HEADER: &str = "/usr/include/GL/osmesa.h";

/// Whether this is a CI run (`CI=true`), where a missing tool is a failure, not a skip.
pub fn ci() -> bool {
    std::env::var("CI").is_ok_and(|v| v == "true")
}

/// Reports a missing prerequisite: under CI a panic, else a printed skip. Returns `None` so
/// that callers can write `let Some(x) = ... else { return missing(..) }`.
pub fn missing<T>(what: &str) -> Option<T> {
    assert!(!ci(), "{what} (CI=true: .ci/run installs it)");
    println!("skipped: {what}");
    None
}

/// The repository root (the parent of this crate).
pub fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .map(Path::to_path_buf)
        .unwrap_or_else(|| PathBuf::from(".."))
}

/// `target/release`: this test runs as `target/release/deps/<test>-<hash>`.
pub fn target_release() -> PathBuf {
    let exe = std::env::current_exe().expect("the test binary's path");
    exe.parent()
        .and_then(Path::parent)
        .map(Path::to_path_buf)
        .expect("the test binary lives in target/<profile>/deps")
}

/// Which library a run loads.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Lib {
    /// Mesa's `libOSMesa.so.8`, the reference.
    Mesa,
    /// Ours (or `TESSERA_OSMESA_LIB`).
    Ours,
}

impl Lib {
    /// `mesa` or `ours`, the name of the run's output directory.
    pub fn name(self) -> &'static str {
        match self {
            Lib::Mesa => "mesa",
            Lib::Ours => "ours",
        }
    }
}

/// The libraries and the scratch space of this test binary.
pub struct Setup {
    /// A directory holding `libOSMesa.so.8`, `.so` and `.so.6`, all ours: `LD_LIBRARY_PATH`.
    pub ours_dir: PathBuf,
    /// The library those names point at.
    pub ours_lib: PathBuf,
    /// `target/osmesa-tests`.
    pub work: PathBuf,
}

/// The libraries, found (and ours built) once per test binary; `None` (after saying why)
/// when Mesa's library is not installed or ours cannot be built.
pub fn setup() -> Option<&'static Setup> {
    static SETUP: OnceLock<Result<Setup, String>> = OnceLock::new();
    match SETUP.get_or_init(find_setup) {
        Ok(s) => Some(s),
        Err(why) => missing(why),
    }
}

fn find_setup() -> Result<Setup, String> {
    if !Path::new(MESA_LIB).exists() {
        return Err(format!(
            "Mesa's {MESA_LIB} is missing (apt-get install libosmesa6)"
        ));
    }
    let release = target_release();
    let ours_lib = match std::env::var_os("TESSERA_OSMESA_LIB") {
        Some(p) => PathBuf::from(p),
        None => {
            let lib = release.join("libOSMesa.so");
            if !lib.exists() {
                build_ours()?;
            }
            lib
        }
    };
    if !ours_lib.exists() {
        return Err(format!("our library {} is missing", ours_lib.display()));
    }
    let work = release
        .parent()
        .map(|t| t.join("osmesa-tests"))
        .unwrap_or_else(|| release.join("osmesa-tests"));
    let ours_dir = work.join("lib");
    std::fs::create_dir_all(&ours_dir).map_err(|e| format!("{}: {e}", ours_dir.display()))?;
    for name in ["libOSMesa.so.8", "libOSMesa.so", "libOSMesa.so.6"] {
        let link = ours_dir.join(name);
        let _ = std::fs::remove_file(&link);
        std::os::unix::fs::symlink(&ours_lib, &link)
            .map_err(|e| format!("{}: {e}", link.display()))?;
    }
    Ok(Setup {
        ours_dir,
        ours_lib,
        work,
    })
}

/// `cargo build --release -p tessera-osmesa`, for a test run before the cdylib was built
/// (`cargo test` builds the test binaries but need not have linked the library yet).
fn build_ours() -> Result<(), String> {
    let cargo = std::env::var_os("CARGO").unwrap_or_else(|| "cargo".into());
    let status = Command::new(cargo)
        .args(["build", "--release", "-p", "tessera-osmesa"])
        .current_dir(repo())
        .status()
        .map_err(|e| format!("running cargo to build libOSMesa.so: {e}"))?;
    if status.success() {
        Ok(())
    } else {
        Err(format!("cargo build -p tessera-osmesa failed: {status}"))
    }
}

/// The C program `tests/c/NAME.c` compiled by the system `cc` against Mesa's headers and
/// library, once per test binary; `None` (after saying why) without `cc` or the headers.
pub fn compile(name: &str) -> Option<PathBuf> {
    static BUILT: OnceLock<Mutex<HashMap<String, Result<PathBuf, String>>>> = OnceLock::new();
    let setup = setup()?;
    if !Path::new(OSMESA_HEADER).exists() {
        return missing(&format!(
            "{OSMESA_HEADER} is missing (apt-get install libosmesa6-dev mesa-common-dev)"
        ));
    }
    let built = BUILT.get_or_init(Default::default);
    let result = {
        let mut built = built.lock().unwrap_or_else(|e| e.into_inner());
        built
            .entry(name.to_string())
            .or_insert_with(|| cc(setup, name))
            .clone()
    };
    match result {
        Ok(bin) => Some(bin),
        Err(why) if why.starts_with("no C compiler") => missing(&why),
        Err(why) => panic!("{why}"),
    }
}

fn cc(setup: &Setup, name: &str) -> Result<PathBuf, String> {
    let src_dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/c");
    let bin_dir = setup.work.join("bin");
    std::fs::create_dir_all(&bin_dir).map_err(|e| e.to_string())?;
    let bin = bin_dir.join(name);
    let out = Command::new("cc")
        .args(["-O2", "-g", "-std=c99", "-D_POSIX_C_SOURCE=200809L"])
        .args(["-Wall", "-Wextra", "-Wno-unused-function"])
        .arg(src_dir.join(format!("{name}.c")))
        .arg("-o")
        .arg(&bin)
        .args(["-lOSMesa", "-lpthread", "-lm"])
        .output()
        .map_err(|e| format!("no C compiler: running cc: {e} (apt-get install gcc)"))?;
    if !out.status.success() {
        return Err(format!(
            "cc {name}.c failed:\n{}",
            String::from_utf8_lossy(&out.stderr)
        ));
    }
    Ok(bin)
}

/// A fresh output directory for `test`'s run against `lib`.
pub fn out_dir(test: &str, lib: Lib) -> PathBuf {
    let setup = setup().expect("setup() succeeded before");
    let dir = setup.work.join(test).join(lib.name());
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("creating the output directory");
    dir
}

/// `cmd` set up to load `lib`: ours first on `LD_LIBRARY_PATH`, or no `LD_LIBRARY_PATH` at
/// all for Mesa's (the loader's default path finds Debian's).
pub fn with_lib(cmd: &mut Command, lib: Lib) -> &mut Command {
    let setup = setup().expect("setup() succeeded before");
    match lib {
        Lib::Mesa => cmd.env_remove("LD_LIBRARY_PATH"),
        Lib::Ours => cmd.env("LD_LIBRARY_PATH", &setup.ours_dir),
    }
}

/// Describes how a child ended: its exit code or the signal that killed it.
pub fn describe_exit(out: &Output) -> String {
    use std::os::unix::process::ExitStatusExt;
    match (out.status.code(), out.status.signal()) {
        (Some(c), _) => format!("exit code {c}"),
        (None, Some(s)) => format!("killed by signal {s} (a crash)"),
        _ => format!("{}", out.status),
    }
}

/// Checks the `library.txt` a run wrote (the libOSMesa it had mapped): Mesa's file for
/// [`Lib::Mesa`], ours for [`Lib::Ours`]; otherwise the comparison would prove nothing.
pub fn check_library(dir: &Path, lib: Lib) {
    let setup = setup().expect("setup() succeeded before");
    let text = std::fs::read_to_string(dir.join("library.txt")).unwrap_or_default();
    let mapped = std::fs::canonicalize(text.trim()).unwrap_or_else(|_| PathBuf::from(text.trim()));
    let want = match lib {
        Lib::Mesa => std::fs::canonicalize(MESA_LIB).unwrap_or_else(|_| MESA_LIB.into()),
        Lib::Ours => {
            std::fs::canonicalize(&setup.ours_lib).unwrap_or_else(|_| setup.ours_lib.clone())
        }
    };
    assert_eq!(
        mapped,
        want,
        "the {} run loaded {:?}, not {}",
        lib.name(),
        text.trim(),
        want.display()
    );
}

/// Runs `bin OUT_DIR args...` against `lib`; panics with its output when it does not exit 0.
pub fn run(bin: &Path, test: &str, lib: Lib, args: &[&std::ffi::OsStr]) -> PathBuf {
    let dir = out_dir(test, lib);
    let out = with_lib(&mut Command::new(bin), lib)
        .arg(&dir)
        .args(args)
        .output()
        .expect("starting the test program");
    std::fs::write(dir.join("stdout.txt"), &out.stdout).expect("saving stdout");
    assert!(
        out.status.success(),
        "{} against {} library: {}\nstdout:\n{}\nstderr:\n{}",
        bin.display(),
        lib.name(),
        describe_exit(&out),
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
    check_library(&dir, lib);
    let stderr = String::from_utf8_lossy(&out.stderr);
    // Our library catches a panic at the C boundary and reports it there; no call of a test
    // program may reach one.
    if let Some(line) = stderr.lines().find(|l| l.contains("internal error")) {
        panic!("{} against {} library: {line}", bin.display(), lib.name());
    }
    dir
}

/// An RGBA8 image, top row first, as the programs write them (PAM, `TUPLTYPE RGB_ALPHA`).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Image {
    /// Width in pixels.
    pub width: usize,
    /// Height in pixels.
    pub height: usize,
    /// `width * height * 4` bytes.
    pub data: Vec<u8>,
}

impl Image {
    /// Reads a PAM file with depth 4 and maxval 255.
    pub fn read(path: &Path) -> Result<Image, String> {
        let bytes = std::fs::read(path).map_err(|e| format!("{}: {e}", path.display()))?;
        let end = b"ENDHDR\n";
        let at = bytes
            .windows(end.len())
            .position(|w| w == end)
            .ok_or_else(|| format!("{}: no PAM header", path.display()))?;
        let header = String::from_utf8_lossy(&bytes[..at]);
        let field = |k: &str| -> Result<usize, String> {
            header
                .lines()
                .find_map(|l| l.strip_prefix(k).map(str::trim))
                .and_then(|v| v.parse().ok())
                .ok_or_else(|| format!("{}: no {k} in the PAM header", path.display()))
        };
        let (width, height) = (field("WIDTH")?, field("HEIGHT")?);
        if field("DEPTH")? != 4 || field("MAXVAL")? != 255 {
            return Err(format!("{}: not an RGBA8 PAM", path.display()));
        }
        let data = bytes[at + end.len()..].to_vec();
        if data.len() != width * height * 4 {
            return Err(format!(
                "{}: {} bytes of pixels for {width}x{height}",
                path.display(),
                data.len()
            ));
        }
        Ok(Image {
            width,
            height,
            data,
        })
    }
}

/// How far ours may be from Mesa's image: for each `(channel, pixels)` tier, at most `pixels`
/// pixels may differ from Mesa's by more than `channel`/255 in some channel.
#[derive(Clone, Copy, Debug)]
pub struct Tolerance(pub &'static [(u8, usize)]);

impl Tolerance {
    /// Byte for byte.
    pub const EXACT: Tolerance = Tolerance(&[(0, 0)]);
    /// Flat colours and exactly representable interpolants: rounding may move a value by one
    /// step (a different but correct f32 evaluation order), nothing more.
    pub const ROUNDING: Tolerance = Tolerance(&[(1, 0)]);
}

/// What a comparison found: the largest channel difference and how many pixels exceed each
/// tier of the tolerance.
#[derive(Clone, Debug)]
pub struct Difference {
    /// The largest absolute difference of one channel, in 1/255 steps.
    pub largest: u8,
    /// Where (x, y from the top) the first pixel with that difference is.
    pub at: (usize, usize),
    /// For each tier, the number of pixels beyond its channel difference.
    pub beyond: Vec<(u8, usize, usize)>,
}

/// Compares two images under `tol`; `Err` says what went over.
pub fn diff_images(mesa: &Image, ours: &Image, tol: Tolerance) -> Result<Difference, String> {
    if (mesa.width, mesa.height) != (ours.width, ours.height) {
        return Err(format!(
            "size {}x{} vs Mesa's {}x{}",
            ours.width, ours.height, mesa.width, mesa.height
        ));
    }
    let mut largest = 0u8;
    let mut at = (0, 0);
    let mut beyond: Vec<(u8, usize, usize)> = tol.0.iter().map(|&(c, n)| (c, n, 0)).collect();
    for (i, (m, o)) in mesa
        .data
        .chunks_exact(4)
        .zip(ours.data.chunks_exact(4))
        .enumerate()
    {
        let d = m
            .iter()
            .zip(o)
            .map(|(a, b)| a.abs_diff(*b))
            .max()
            .unwrap_or(0);
        if d > largest {
            largest = d;
            at = (i % mesa.width, i / mesa.width);
        }
        for b in &mut beyond {
            if d > b.0 {
                b.2 += 1;
            }
        }
    }
    let found = Difference {
        largest,
        at,
        beyond,
    };
    if found.beyond.iter().any(|&(_, allowed, n)| n > allowed) {
        Err(format!("{found:?}"))
    } else {
        Ok(found)
    }
}

/// Compares `NAME.pam` of the two runs, printing the largest difference; `Err` names the
/// image and what went over.
pub fn compare_images(
    mesa_dir: &Path,
    ours_dir: &Path,
    names: &[&str],
    tol: Tolerance,
) -> Vec<String> {
    let mut failures = Vec::new();
    for name in names {
        let file = format!("{name}.pam");
        let result = Image::read(&mesa_dir.join(&file)).and_then(|m| {
            let o = Image::read(&ours_dir.join(&file))?;
            diff_images(&m, &o, tol)
        });
        match result {
            Ok(d) => println!(
                "{name}: largest difference {}/255 at {:?}; pixels beyond (step, allowed, found): {:?}",
                d.largest, d.at, d.beyond
            ),
            Err(e) => failures.push(format!("image {name}: {e}")),
        }
    }
    failures
}

/// The lines of a run's `values.txt` as (key, value) pairs, in order.
pub fn values(dir: &Path) -> Vec<(String, String)> {
    let text = std::fs::read_to_string(dir.join("values.txt")).unwrap_or_default();
    text.lines()
        .map(|l| match l.split_once(' ') {
            Some((k, v)) => (k.to_string(), v.to_string()),
            None => (l.to_string(), String::new()),
        })
        .collect()
}

/// An exception to "ours must print what Mesa prints" for the lines (`key value`) that start
/// with a prefix.
#[derive(Clone, Copy, Debug)]
pub enum Rule {
    /// Ours must print exactly this value (Mesa's may differ), for the reason given.
    Ours(&'static str, &'static str, &'static str),
    /// Any value, for the reason given (implementation-defined: strings, limits).
    Any(&'static str, &'static str),
    /// Space-separated numbers, each within this absolute difference of Mesa's.
    Within(&'static str, f64),
    /// Lines only ours prints (Mesa refuses what they are about), for the reason given: left
    /// out of the comparison, the test checks them itself.
    OursOnly(&'static str, &'static str),
}

impl Rule {
    fn prefix(&self) -> &'static str {
        match self {
            Rule::Ours(p, ..) | Rule::Any(p, _) | Rule::Within(p, _) | Rule::OursOnly(p, _) => p,
        }
    }
}

/// Compares the `values.txt` of the two runs line by line under `rules` (the first rule whose
/// prefix starts a line applies); returns one message per disagreement.
pub fn compare_values(mesa_dir: &Path, ours_dir: &Path, rules: &[Rule]) -> Vec<String> {
    let only_ours = |(k, v): &(String, String)| {
        let line = format!("{k} {v}");
        rules
            .iter()
            .any(|r| matches!(r, Rule::OursOnly(..)) && line.starts_with(r.prefix()))
    };
    let mesa: Vec<_> = values(mesa_dir)
        .into_iter()
        .filter(|l| !only_ours(l))
        .collect();
    let ours: Vec<_> = values(ours_dir)
        .into_iter()
        .filter(|l| !only_ours(l))
        .collect();
    let mut failures = Vec::new();
    if mesa.is_empty() {
        failures.push("Mesa's run wrote no values".to_string());
    }
    for i in 0..mesa.len().max(ours.len()) {
        let (m, o) = (mesa.get(i), ours.get(i));
        let (Some((mk, mv)), Some((ok, ov))) = (m, o) else {
            failures.push(format!("line {}: Mesa {m:?}, ours {o:?}", i + 1));
            continue;
        };
        if mk != ok {
            failures.push(format!(
                "line {}: Mesa's is `{mk} {mv}`, ours `{ok} {ov}` (the runs went different ways)",
                i + 1
            ));
            break;
        }
        let line = format!("{mk} {mv}");
        let rule = rules.iter().find(|r| line.starts_with(r.prefix()));
        let ok_value = match rule {
            None | Some(Rule::OursOnly(..)) => mv == ov,
            Some(Rule::Ours(_, want, _)) => ov == want,
            Some(Rule::Any(..)) => true,
            Some(Rule::Within(_, tol)) => numbers_within(mv, ov, *tol),
        };
        if !ok_value {
            let want = match rule {
                Some(Rule::Ours(_, want, why)) => format!("`{want}` ({why})"),
                Some(Rule::Within(_, tol)) => format!("Mesa's `{mv}` within {tol}"),
                _ => format!("Mesa's `{mv}`"),
            };
            failures.push(format!("{mk}: ours `{ov}`, expected {want}"));
        }
    }
    failures
}

fn numbers_within(a: &str, b: &str, tol: f64) -> bool {
    let parse =
        |s: &str| -> Option<Vec<f64>> { s.split_whitespace().map(|w| w.parse().ok()).collect() };
    match (parse(a), parse(b)) {
        (Some(x), Some(y)) => {
            x.len() == y.len() && x.iter().zip(&y).all(|(p, q)| (p - q).abs() <= tol)
        }
        _ => a == b,
    }
}

/// Panics listing every failure, if there is any.
pub fn assert_none(test: &str, failures: &[String]) {
    if failures.is_empty() {
        return;
    }
    let mut msg = format!("{test}: {} disagreement(s) with Mesa:\n", failures.len());
    for f in failures {
        let _ = writeln!(msg, "  {f}");
    }
    let setup = setup().expect("setup() succeeded before");
    let _ = write!(msg, "outputs: {}", setup.work.join(test).display());
    panic!("{msg}");
}
