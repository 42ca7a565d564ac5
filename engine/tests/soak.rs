//! Soak: contexts created and dropped, draws with state changes on one context, and programs
//! compiled, drawn with and deleted, in one process. After a warm-up, resident memory
//! (`/proc/self/statm`) may grow by under 10 % to the end of each phase, and the process's
//! threads and file descriptors may not grow at all. JIT code goes with its program: each
//! program's kernels are one `cranelift_jit` module, freed when the last executable and the
//! JIT's cache (bounded, oldest first) let go of it.
//!
//! `bounded_soak_keeps_memory_threads_and_descriptors_flat` runs in `cargo test` at a small
//! size; the full size of `docs/testing.md` (10,000 contexts, 1,000,000 draws, 100,000
//! programs) is the ignored test:
//!
//! ```text
//! cargo test --release -p tessera-engine --test soak -- --ignored --nocapture
//! ```
//!
//! This file holds one test per size, so that no other test of the binary runs beside them
//! (the measurements are of the whole process).

mod common;

use std::sync::Arc;
use std::time::Instant;

use tessera_engine::{gl, Context, ContextOptions};
use tessera_jit::{Jit, JitOptions};

/// How much of each phase.
struct Sizes {
    contexts: usize,
    draws: usize,
    programs: usize,
    /// The JIT cache's capacity (programs): the program phase warms up past it.
    cache: usize,
}

/// Resident set size in KiB.
fn rss_kib() -> u64 {
    let statm = std::fs::read_to_string("/proc/self/statm").expect("/proc/self/statm");
    let pages: u64 = statm
        .split_whitespace()
        .nth(1)
        .and_then(|v| v.parse().ok())
        .expect("resident pages");
    pages * 4
}

fn threads() -> usize {
    std::fs::read_to_string("/proc/self/status")
        .expect("/proc/self/status")
        .lines()
        .find_map(|l| l.strip_prefix("Threads:"))
        .and_then(|v| v.trim().parse().ok())
        .expect("thread count")
}

fn fds() -> usize {
    std::fs::read_dir("/proc/self/fd")
        .expect("/proc/self/fd")
        .count()
}

/// What a phase measured.
struct Phase {
    name: &'static str,
    per_second: f64,
    warm_kib: u64,
    end_kib: u64,
    threads: (usize, usize),
    fds: (usize, usize),
}

impl Phase {
    fn growth(&self) -> f64 {
        self.end_kib as f64 / self.warm_kib as f64 - 1.0
    }

    fn print(&self) {
        println!(
            "{:9} {:>10.0}/s  RSS after warm-up {:>7} KiB, at the end {:>7} KiB ({:+.1} %), \
             threads {} -> {}, fds {} -> {}",
            self.name,
            self.per_second,
            self.warm_kib,
            self.end_kib,
            100.0 * self.growth(),
            self.threads.0,
            self.threads.1,
            self.fds.0,
            self.fds.1
        );
    }

    fn check(&self) {
        self.print();
        assert!(
            self.growth() < 0.10,
            "{}: resident memory grew by {:.1} % after warm-up",
            self.name,
            100.0 * self.growth()
        );
        assert!(
            self.threads.1 <= self.threads.0,
            "{}: threads grew",
            self.name
        );
        assert!(self.fds.1 <= self.fds.0, "{}: descriptors grew", self.name);
    }
}

/// Runs `n` steps of `step`, the first fifth as warm-up, and measures the rest.
fn phase(name: &'static str, n: usize, mut step: impl FnMut(usize)) -> Phase {
    let warm = (n / 5).max(1);
    for i in 0..warm {
        step(i);
    }
    let (warm_kib, t0, f0) = (rss_kib(), threads(), fds());
    let start = Instant::now();
    for i in warm..n {
        step(i);
    }
    let secs = start.elapsed().as_secs_f64();
    Phase {
        name,
        per_second: (n - warm) as f64 / secs.max(1e-9),
        warm_kib,
        end_kib: rss_kib(),
        threads: (t0, threads()),
        fds: (f0, fds()),
    }
}

fn quad(ctx: &mut Context, z: f32) {
    ctx.begin(gl::QUADS);
    for (x, y) in [(-0.5, -0.5), (0.5, -0.5), (0.5, 0.5), (-0.5, 0.5)] {
        ctx.vertex_3f(x, y, z);
    }
    ctx.end();
}

fn soak(s: &Sizes) -> Vec<Phase> {
    let jit = Arc::new(
        Jit::new(JitOptions {
            cache_capacity: s.cache,
            ..JitOptions::default()
        })
        .expect("jit"),
    );
    let options = || ContextOptions {
        jit: Some(jit.clone()),
        ..ContextOptions::new(64, 64)
    };
    let mut phases = Vec::new();

    phases.push(phase("contexts", s.contexts, |i| {
        let mut ctx = Context::with_options(options()).expect("context");
        ctx.color_4f(1.0, (i % 7) as f32 / 7.0, 0.0, 1.0);
        ctx.clear(gl::COLOR_BUFFER_BIT | gl::DEPTH_BUFFER_BIT);
        quad(&mut ctx, 0.0);
        assert_eq!(ctx.last_draw_failure(), None);
    }));

    let mut ctx = Context::with_options(options()).expect("context");
    phases.push(phase("draws", s.draws, |i| {
        // A state change per draw: colour, matrices, enables, blending, viewport.
        ctx.color_4f((i % 5) as f32 / 5.0, 0.5, 1.0, 0.5);
        ctx.rotate_f(7.0, 0.0, 0.0, 1.0);
        if i % 3 == 0 {
            ctx.enable(gl::BLEND);
            ctx.blend_func(gl::SRC_ALPHA, gl::ONE_MINUS_SRC_ALPHA);
        } else {
            ctx.disable(gl::BLEND);
        }
        if i % 2 == 0 {
            ctx.enable(gl::DEPTH_TEST);
        } else {
            ctx.disable(gl::DEPTH_TEST);
        }
        let v = 16 + (i % 48) as i32;
        ctx.viewport(0, 0, v, v);
        if i % 1000 == 0 {
            ctx.clear(gl::COLOR_BUFFER_BIT | gl::DEPTH_BUFFER_BIT);
        }
        quad(&mut ctx, (i % 9) as f32 / 10.0 - 0.4);
        assert_eq!(ctx.last_draw_failure(), None);
    }));

    let mut ctx = Context::with_options(options()).expect("context");
    phases.push(phase("programs", s.programs, |i| {
        // A distinct constant per program makes each a new compile, not a cache hit.
        let fs = format!(
            "uniform float k; void main() {{ gl_FragColor = vec4(k * {}.0, 0.25, 0.5, 1.0); }}",
            i + 1
        );
        let p = common::program(
            &mut ctx,
            Some("void main() { gl_Position = ftransform(); }"),
            Some(&fs),
        );
        ctx.use_program(p);
        quad(&mut ctx, 0.0);
        assert_eq!(ctx.last_draw_failure(), None);
        ctx.use_program(0);
        for s in ctx.get_attached_shaders(p) {
            ctx.delete_shader(s);
        }
        ctx.delete_program(p);
        assert_eq!(ctx.get_error(), None);
    }));
    phases
}

#[test]
fn bounded_soak_keeps_memory_threads_and_descriptors_flat() {
    let phases = soak(&Sizes {
        contexts: 1000,
        draws: 20_000,
        programs: 400,
        cache: 32,
    });
    for p in &phases {
        p.check();
    }
}

/// The full soak (a few minutes); its figures are in `docs/testing.md`.
#[test]
#[ignore]
fn full_soak() {
    let phases = soak(&Sizes {
        contexts: 10_000,
        draws: 1_000_000,
        programs: 100_000,
        cache: 4096,
    });
    for p in &phases {
        p.check();
    }
}
