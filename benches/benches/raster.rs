//! Rasterizer throughput with kernels written in Rust (no JIT involved); the scenes are
//! `raster/examples/scenes/mod.rs`, shared with the `raster_profile` example, which reports
//! CPU time per frame (the number to trust on a loaded machine) and runs under callgrind.
//!
//! - `fill/*`: Mpixels/s filling 1920x1080 with two screen-sized triangles per frame, depth
//!   test on, with a flat-colour kernel (rasterizer and framebuffer cost) and a spot-light
//!   kernel (perspective-correct normal and position, diffuse, cone falloff, attenuation).
//! - `torus/*`: Mtriangles/s for an indexed 200 000-triangle torus at 256x256 (most triangles
//!   cover less than a pixel), vertex kernel = 4x4 transform of position and normal, flat
//!   and spot-light fragment kernels.
//! - `blend/*`: the flat fill blended with `(SRC_ALPHA, ONE_MINUS_SRC_ALPHA)`, in f32 and with
//!   the `integer_color` knob (`+int`).
//!
//! Each at 1 and 2 threads; a frame is a depth clear and the draw. Run:
//! `cargo bench -p tessera-bench --bench raster`.

#[path = "../../raster/examples/scenes/mod.rs"]
mod scenes;

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};
use scenes::{Scene, Shading};
use std::time::Duration;
use tessera_raster::Renderer;

fn group(c: &mut Criterion, name: &str, scenes: &[Scene], per_frame: u64) {
    let mut g = c.benchmark_group(name);
    g.sample_size(20)
        .measurement_time(Duration::from_secs(6))
        .warm_up_time(Duration::from_secs(1));
    g.throughput(Throughput::Elements(per_frame));
    for scene in scenes {
        let program = scene.program();
        for threads in [1, 2] {
            let r = Renderer::new(threads).expect("a pool of 1 or 2 threads");
            let mut fb = scene.framebuffer();
            let id = BenchmarkId::new(scene.name.rsplit('/').next().unwrap_or(""), threads);
            g.bench_with_input(id, &threads, |b, _| {
                b.iter(|| {
                    scene.clear(&mut fb);
                    scene.draw(&r, &mut fb, &program)
                })
            });
        }
    }
    g.finish();
}

fn bench(c: &mut Criterion) {
    group(
        c,
        "fill",
        &[Scene::fill(Shading::Flat), Scene::fill(Shading::Spot)],
        1920 * 1080,
    );
    let torus = [Scene::torus(Shading::Flat), Scene::torus(Shading::Spot)];
    let triangles = torus[0].mesh.triangles() as u64;
    group(c, "torus", &torus, triangles);
    let over = || Scene::fill(Shading::Flat).over();
    group(c, "blend", &[over(), over().integer_color()], 1920 * 1080);
}

criterion_group!(benches, bench);
criterion_main!(benches);
