//! Concurrency: 8 threads, each with its own context, sharing one JIT (so they meet in its
//! cache, compiles in flight included), compile and draw programs of a shared set with
//! per-item uniforms and textures; every image equals the one the same item gives when all
//! the work runs serially on one thread (tolerance 0: nothing may depend on the schedule).
//!
//! The bounded run is in `cargo test`; a longer one takes a number of seconds:
//!
//! ```text
//! TESSERA_CONCURRENCY_SECS=300 cargo test --release -p tessera-engine --test concurrency -- --ignored --nocapture
//! ```

mod common;

use std::sync::Arc;
use std::time::{Duration, Instant};

use tessera_engine::{gl, Context, ContextOptions, Pixels};
use tessera_jit::Jit;

const THREADS: usize = 8;
const SIZE: u32 = 48;
/// Distinct programs: more than the threads, so that several threads compile the same one at
/// once and others find it cached.
const PROGRAMS: usize = 12;

fn fragment_source(p: usize) -> String {
    let body = match p % 4 {
        0 => "vec4(fract(uv * 3.0 + k), 0.5, 1.0)",
        1 => "texture2D(tex, uv * 2.0 + k) * vec4(0.5, 1.0, 1.0, 1.0)",
        2 => "vec4(sin(uv.x * 9.0 + k) * 0.5 + 0.5, cos(uv.y * 7.0) * 0.5 + 0.5, k, 1.0)",
        _ => "mix(texture2D(tex, uv), vec4(uv, k, 1.0), 0.5)",
    };
    format!(
        "uniform sampler2D tex; uniform float k; varying vec2 uv;
         void main() {{ gl_FragColor = {body} * {}.0 / {PROGRAMS}.0; }}",
        p + 1
    )
}

const VERTEX: &str = "varying vec2 uv;
    void main() { uv = gl_Vertex.xy * 0.5 + 0.5; gl_Position = ftransform(); }";

/// One work item: program `p` drawn with uniform `k` over a rotated quad; its image.
fn item(ctx: &mut Context, programs: &mut [Option<u32>], p: usize, k: f32) -> Vec<u8> {
    let prog = *programs[p]
        .get_or_insert_with(|| common::program(ctx, Some(VERTEX), Some(&fragment_source(p))));
    ctx.use_program(prog);
    let loc = ctx.get_uniform_location(prog, "k");
    ctx.uniform_1f(loc, k);
    ctx.matrix_mode(gl::MODELVIEW);
    ctx.load_identity();
    ctx.rotate_f(k * 90.0, 0.0, 0.0, 1.0);
    ctx.clear_color(0.1, 0.2, 0.3, 1.0);
    ctx.clear(gl::COLOR_BUFFER_BIT);
    ctx.begin(gl::QUADS);
    for (x, y) in [(-0.8, -0.8), (0.8, -0.8), (0.8, 0.8), (-0.8, 0.8)] {
        ctx.vertex_2f(x, y);
    }
    ctx.end();
    assert_eq!(ctx.last_draw_failure(), None);
    assert_eq!(ctx.get_error(), None);
    ctx.read_pixels(0, 0, SIZE as i32, SIZE as i32, gl::RGBA, gl::UNSIGNED_BYTE)
}

/// A context on the shared JIT with the test texture bound.
fn context(jit: &Arc<Jit>) -> Context {
    let mut ctx = Context::with_options(ContextOptions {
        jit: Some(jit.clone()),
        ..ContextOptions::new(SIZE, SIZE)
    })
    .expect("context");
    let tex = ctx.gen_textures(1)[0];
    ctx.bind_texture(gl::TEXTURE_2D, tex);
    let texels: Vec<u8> = (0..16 * 16 * 4).map(|i| (i * 29 % 251) as u8).collect();
    ctx.tex_image_2d(
        gl::TEXTURE_2D,
        0,
        gl::RGBA as i32,
        16,
        16,
        0,
        gl::RGBA,
        gl::UNSIGNED_BYTE,
        Pixels::U8(&texels),
    );
    ctx.tex_parameter_i(gl::TEXTURE_2D, gl::TEXTURE_MIN_FILTER, gl::LINEAR as i32);
    ctx
}

/// The `i`-th item of thread `t`: (program, uniform).
fn work(t: usize, i: usize) -> (usize, f32) {
    (
        (t * 5 + i * 7) % PROGRAMS,
        ((t * 31 + i * 17) % 64) as f32 / 64.0,
    )
}

/// Runs `items` items per thread on 8 threads at once, then the same items serially, and
/// compares every image.
fn run(items: impl Fn(usize) -> bool + Sync) -> usize {
    let jit = Arc::new(Jit::new(Default::default()).expect("jit"));
    let parallel: Vec<Vec<Vec<u8>>> = std::thread::scope(|s| {
        let handles: Vec<_> = (0..THREADS)
            .map(|t| {
                let (jit, items) = (&jit, &items);
                s.spawn(move || {
                    let mut ctx = context(jit);
                    let mut programs = vec![None; PROGRAMS];
                    let mut images = Vec::new();
                    let mut i = 0;
                    while items(i) {
                        let (p, k) = work(t, i);
                        images.push(item(&mut ctx, &mut programs, p, k));
                        i += 1;
                    }
                    images
                })
            })
            .collect();
        handles
            .into_iter()
            .map(|h| h.join().expect("a drawing thread panicked"))
            .collect()
    });
    assert!(
        parallel
            .iter()
            .flatten()
            .all(|img| img.chunks_exact(4).any(|px| px != [26, 51, 77, 255])),
        "an item drew nothing over the clear colour"
    );
    // Serially, on a JIT of its own (nothing cached from the parallel run).
    let jit = Arc::new(Jit::new(Default::default()).expect("jit"));
    let mut ctx = context(&jit);
    let mut programs = vec![None; PROGRAMS];
    let mut total = 0;
    for (t, images) in parallel.iter().enumerate() {
        for (i, image) in images.iter().enumerate() {
            let (p, k) = work(t, i);
            assert!(
                item(&mut ctx, &mut programs, p, k) == *image,
                "thread {t}, item {i} (program {p}, k = {k}) differs from the serial run"
            );
            total += 1;
        }
    }
    total
}

#[test]
fn eight_threads_sharing_a_jit_draw_what_one_thread_draws() {
    let n = run(|i| i < 24);
    assert_eq!(n, THREADS * 24);
}

/// The long run: `TESSERA_CONCURRENCY_SECS` seconds (default 60) of drawing per thread.
#[test]
#[ignore]
fn eight_threads_for_minutes() {
    let secs = std::env::var("TESSERA_CONCURRENCY_SECS")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(60);
    let end = Instant::now() + Duration::from_secs(secs);
    let n = run(|_| Instant::now() < end);
    println!("{n} items on {THREADS} threads in {secs} s, each equal to the serial run");
}
