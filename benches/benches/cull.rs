//! Criterion benchmark of selection on the culling scene `scenes/bench/city.toml` (1000
//! teapots, 3.1M triangles in one buffer object): one `gluPickMatrix` pick (a 5x5 pixel
//! region, `glRenderMode(GL_SELECT)`, the draw, the hit records back) with the BVH and
//! without it. The `pick` workload of the culling issue is 1000 of these picks, over a
//! grid of window positions; the bench cycles through the same grid.

use std::path::PathBuf;

use criterion::{criterion_group, criterion_main, Criterion};
use std::hint::black_box;
use tessera_engine::{gl, Context, ContextOptions, Pointer, Threads};
use tessera_scene::Scene;

/// A context with the city scene in buffer objects, its projection matrix, and the index
/// count.
fn city(cull: bool) -> (Context, [f64; 16], i32) {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../scenes/bench/city.toml");
    let scene = Scene::load(&path).expect("scenes/bench/city.toml loads");
    let (w, h) = scene.size();
    let mut ctx = Context::with_options(ContextOptions {
        threads: Threads::Own(1),
        cull,
        ..ContextOptions::new(w, h)
    })
    .expect("a context");
    let prepared = scene
        .setup_in_buffers(&mut ctx, w, h)
        .expect("city sets up");
    let projection: [f64; 16] = ctx
        .get_doublev(gl::PROJECTION_MATRIX)
        .try_into()
        .expect("16 values");
    (ctx, projection, prepared.indices.len() as i32)
}

/// One pick at window position `(x, y)`: the number of hits.
fn pick(ctx: &mut Context, projection: &[f64; 16], count: i32, x: f64, y: f64) -> i32 {
    ctx.select_buffer(1024);
    ctx.render_mode(gl::SELECT);
    ctx.init_names();
    ctx.push_name(1);
    ctx.matrix_mode(gl::PROJECTION);
    ctx.load_identity();
    ctx.glu_pick_matrix(x, y, 5.0, 5.0, [0, 0, 512, 512]);
    ctx.mult_matrix_d(projection);
    ctx.matrix_mode(gl::MODELVIEW);
    ctx.draw_elements_checked(gl::TRIANGLES, count, gl::UNSIGNED_INT, &Pointer::Offset(0))
        .expect("the pick draws");
    ctx.render_mode(gl::RENDER)
}

fn picks(c: &mut Criterion) {
    let mut g = c.benchmark_group("pick_city");
    g.sample_size(10);
    for cull in [true, false] {
        let (mut ctx, projection, count) = city(cull);
        // A 40 x 25 grid of window positions (1000 picks), visited in turn.
        let mut k = 0u32;
        g.bench_function(if cull { "bvh" } else { "no_bvh" }, |b| {
            b.iter(|| {
                let (x, y) = (
                    6.0 + 12.8 * (k % 40) as f64,
                    10.0 + 20.0 * (k / 40 % 25) as f64,
                );
                k += 1;
                black_box(pick(&mut ctx, &projection, count, x, y))
            })
        });
    }
    g.finish();
}

criterion_group!(benches, picks);
criterion_main!(benches);
