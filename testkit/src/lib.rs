//! Test support shared by every Tessera crate's tests, benches and examples: one seeded
//! generator ([`Rng`]), one [`median`], one way to find piglit ([`piglit_dir`], honouring
//! `PIGLIT_DIR`), and one bless switch for snapshot and golden tests ([`bless`],
//! `TESSERA_BLESS=1`; [`check_snapshot`] applies it).
//!
//! With the `irgen` feature, [`irgen`] makes random valid IR modules and inputs for them, for
//! the optimiser's and the JIT's differential tests.
//!
//! Nothing here is a dependency of the product crates: they take it as a dev-dependency only
//! (the benchmark harness, itself a tool, is the exception). Without `irgen` it depends on no
//! other crate, so the rasterizer's tests use it without learning about GLSL.
//!
//! Non-goals: image comparison of rendered frames lives with the scenes
//! (`tessera_scene::compare`), because the default job compares against llvmpipe's images too.

#![warn(missing_docs)]

#[cfg(feature = "irgen")]
pub mod irgen;

use std::path::{Path, PathBuf};
use std::time::Duration;

/// A small, fast, seedable generator (SplitMix64), so that a failing case reproduces from its
/// seed and no test needs a dependency for randomness. [`Rng::from_tape`] makes one whose
/// first draws are given bytes, for fuzzing.
#[derive(Clone, Debug)]
pub struct Rng {
    state: u64,
    tape: Vec<u8>,
    pos: usize,
}

impl Rng {
    /// A generator for `seed`.
    pub fn new(seed: u64) -> Self {
        Rng {
            state: seed,
            tape: Vec::new(),
            pos: 0,
        }
    }

    /// A generator whose draws take their bits from `tape`, eight bytes a draw (little
    /// endian; the last draw's missing bytes and every later draw come from the SplitMix64
    /// sequence seeded by the tape's length): a fuzzer's mutations of the bytes then steer
    /// each choice of a generator built on it, and any tape is a valid input.
    pub fn from_tape(tape: &[u8]) -> Self {
        Rng {
            state: tape.len() as u64,
            tape: tape.to_vec(),
            pos: 0,
        }
    }

    /// The next 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        self.state = self.state.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.state;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^= z >> 31;
        let rest = &self.tape[self.pos.min(self.tape.len())..];
        if rest.is_empty() {
            return z;
        }
        let n = rest.len().min(8);
        let mut bytes = z.to_le_bytes();
        bytes[..n].copy_from_slice(&rest[..n]);
        self.pos += n;
        u64::from_le_bytes(bytes)
    }

    /// Uniform in `0..n` (0 when `n` is 0).
    pub fn below(&mut self, n: usize) -> usize {
        if n == 0 {
            0
        } else {
            (self.next_u64() % n as u64) as usize
        }
    }

    /// True with probability `percent` / 100.
    pub fn chance(&mut self, percent: u32) -> bool {
        self.below(100) < percent as usize
    }

    /// True one time in `n` (always for `n <= 1`).
    pub fn one_in(&mut self, n: u64) -> bool {
        n <= 1 || self.next_u64().is_multiple_of(n)
    }

    /// A random element of a non-empty slice.
    ///
    /// # Panics
    /// When `items` is empty: a test that picks from nothing is wrong.
    pub fn pick<T: Copy>(&mut self, items: &[T]) -> T {
        items[self.below(items.len())]
    }

    /// Uniform in `[0, 1)`, with 53 random bits.
    pub fn f64(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }

    /// Uniform in `[lo, hi)`.
    pub fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.f64()
    }

    /// Uniform in `[lo, hi)`, as `f32`.
    pub fn range_f32(&mut self, lo: f32, hi: f32) -> f32 {
        self.range(f64::from(lo), f64::from(hi)) as f32
    }
}

/// A sample that has a middle: totally ordered, and the two middle samples of an even count
/// are averaged.
pub trait Midpoint: Copy {
    /// The value half-way between `a` and `b`.
    fn midpoint(a: Self, b: Self) -> Self;
    /// A total order (for `f64`, `f64::total_cmp`: NaNs after every number).
    fn total_order(&self, other: &Self) -> std::cmp::Ordering;
}

impl Midpoint for f64 {
    fn midpoint(a: f64, b: f64) -> f64 {
        (a + b) / 2.0
    }
    fn total_order(&self, other: &f64) -> std::cmp::Ordering {
        self.total_cmp(other)
    }
}

impl Midpoint for Duration {
    fn midpoint(a: Duration, b: Duration) -> Duration {
        (a + b) / 2
    }
    fn total_order(&self, other: &Duration) -> std::cmp::Ordering {
        self.cmp(other)
    }
}

/// The median of `samples` (the mean of the two middle ones for an even count); `None` for
/// none. NaNs sort last, as `f64::total_cmp` orders them.
pub fn median<T: Midpoint>(samples: &[T]) -> Option<T> {
    let mut v = samples.to_vec();
    v.sort_by(T::total_order);
    let n = v.len();
    match n {
        0 => None,
        _ if n % 2 == 1 => Some(v[n / 2]),
        _ => Some(T::midpoint(v[n / 2 - 1], v[n / 2])),
    }
}

/// Where Debian's `piglit` package installs the corpus and its binaries: the default of
/// [`piglit_dir`].
pub const DEBIAN_PIGLIT_DIR: &str = "/usr/lib/x86_64-linux-gnu/piglit";

/// The piglit installation the tests use: `PIGLIT_DIR` when set, else Debian's directory.
/// `None` when that directory holds no `tests/` folder, so that a test can say it skipped.
pub fn piglit_dir() -> Option<PathBuf> {
    let dir = std::env::var_os("PIGLIT_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from(DEBIAN_PIGLIT_DIR));
    dir.join("tests").is_dir().then_some(dir)
}

/// `piglit_dir()/rel` when piglit is installed and that path exists. When it is not, prints
/// why the calling test has nothing to run (so a skipped run is visible in the test output)
/// and returns `None`. Under CI (`CI` set), where `.ci/run` installs piglit, a missing corpus
/// is an error instead: a gate that silently finds nothing is no gate.
///
/// # Panics
/// Under CI when the path is missing.
pub fn piglit_path(rel: impl AsRef<Path>) -> Option<PathBuf> {
    let rel = rel.as_ref();
    let found = piglit_dir().map(|d| d.join(rel)).filter(|p| p.exists());
    if found.is_none() {
        let msg = format!(
            "piglit's {} is not installed (set PIGLIT_DIR; default {DEBIAN_PIGLIT_DIR})",
            rel.display()
        );
        assert!(
            std::env::var_os("CI").is_none(),
            "{msg}; CI installs piglit"
        );
        println!("skipped: {msg}");
    }
    found
}

/// Every file under `dir` (recursively) whose extension is one of `exts`, sorted; an
/// unreadable directory contributes nothing.
pub fn files_with_extensions(dir: &Path, exts: &[&str]) -> Vec<PathBuf> {
    let mut out = Vec::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for e in std::fs::read_dir(&d).into_iter().flatten().flatten() {
            let p = e.path();
            if p.is_dir() {
                stack.push(p);
            } else if p
                .extension()
                .and_then(|x| x.to_str())
                .is_some_and(|x| exts.contains(&x))
            {
                out.push(p);
            }
        }
    }
    out.sort();
    out
}

/// The Lighthouse3D tutorial's shader pairs bundled in `shaders/tutorial`, as
/// `(name, vertex source, fragment source)` sorted by name: every `NAME.vert` with its
/// `NAME.frag`.
///
/// # Panics
/// When the directory or a partner file cannot be read: the repository is incomplete.
pub fn tutorial_pairs() -> Vec<(String, String, String)> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../shaders/tutorial");
    let read =
        |p: &Path| std::fs::read_to_string(p).unwrap_or_else(|e| panic!("{}: {e}", p.display()));
    files_with_extensions(&dir, &["vert"])
        .iter()
        .filter_map(|vert| {
            let name = vert.file_stem()?.to_str()?.to_string();
            Some((name, read(vert), read(&vert.with_extension("frag"))))
        })
        .collect()
}

/// Whether snapshot and golden tests should rewrite their expected files
/// (`TESSERA_BLESS=1`) instead of comparing against them.
pub fn bless() -> bool {
    std::env::var_os("TESSERA_BLESS").is_some_and(|v| v != "0" && !v.is_empty())
}

/// Compares `actual` with the snapshot file at `path`, or writes it when blessing.
/// `Err` says what differs (the first differing line) and how to bless; a missing snapshot is
/// an error, never a pass.
pub fn check_snapshot(path: &Path, actual: &str) -> Result<(), String> {
    if bless() {
        if let Some(dir) = path.parent() {
            std::fs::create_dir_all(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
        }
        return std::fs::write(path, actual).map_err(|e| format!("{}: {e}", path.display()));
    }
    let expected = std::fs::read_to_string(path).map_err(|e| {
        format!(
            "missing snapshot {} ({e}): review the output and create it with TESSERA_BLESS=1",
            path.display()
        )
    })?;
    if expected == actual {
        return Ok(());
    }
    let line = expected
        .lines()
        .zip(actual.lines())
        .position(|(a, b)| a != b)
        .unwrap_or_else(|| expected.lines().count().min(actual.lines().count()));
    Err(format!(
        "{} differs from the output at line {}:\n  snapshot: {:?}\n  output:   {:?}\n\
         review the change and re-bless with TESSERA_BLESS=1",
        path.display(),
        line + 1,
        expected.lines().nth(line).unwrap_or("<end of file>"),
        actual.lines().nth(line).unwrap_or("<end of output>"),
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rng_is_splitmix64() {
        // The first outputs of SplitMix64 seeded with 0, from the reference implementation.
        let mut r = Rng::new(0);
        assert_eq!(r.next_u64(), 0xe220_a839_7b1d_cdaf);
        assert_eq!(r.next_u64(), 0x6e78_9e6a_a1b9_65f4);
        let mut r = Rng::new(7);
        for _ in 0..1000 {
            let x = r.range(-2.0, 3.0);
            assert!((-2.0..3.0).contains(&x));
            assert!(r.below(5) < 5);
        }
        assert_eq!(r.below(0), 0);
    }

    #[test]
    fn tape_bytes_come_first_then_the_sequence_of_its_length() {
        let mut r = Rng::from_tape(&[1, 2, 3, 4, 5, 6, 7, 8, 0xaa]);
        assert_eq!(r.next_u64(), 0x0807_0605_0403_0201);
        // The ninth byte is the low byte of the next draw; the rest is SplitMix64 seeded 9.
        let mut seq = Rng::new(9);
        seq.next_u64();
        let second = seq.next_u64();
        assert_eq!(r.next_u64(), (second & !0xff) | 0xaa);
        assert_eq!(r.next_u64(), seq.next_u64());
        assert_eq!(Rng::from_tape(&[]).next_u64(), Rng::new(0).next_u64());
    }

    #[test]
    fn median_of_odd_and_even_counts() {
        assert_eq!(median(&[5.0, 1.0, 3.0]), Some(3.0));
        assert_eq!(median(&[4.0, 1.0, 2.0, 10.0]), Some(3.0));
        assert_eq!(median(&[f64::NAN, 1.0, 2.0]), Some(2.0));
        assert_eq!(median::<f64>(&[]), None);
        let ms = Duration::from_millis;
        assert_eq!(median(&[ms(4), ms(1), ms(2), ms(10)]), Some(ms(3)));
    }

    #[test]
    fn snapshots_fail_when_missing_or_different() {
        let dir = std::env::temp_dir().join(format!("testkit-{}", std::process::id()));
        let path = dir.join("a.txt");
        if !bless() {
            assert!(check_snapshot(&path, "x\n").is_err());
            std::fs::create_dir_all(&dir).expect("temp dir");
            std::fs::write(&path, "a\nb\n").expect("write");
            assert!(check_snapshot(&path, "a\nb\n").is_ok());
            let e = check_snapshot(&path, "a\nc\n").expect_err("differs");
            assert!(e.contains("line 2"), "{e}");
        }
        let _ = std::fs::remove_dir_all(&dir);
    }
}
