//! llvmpipe on the harness's fill workload, alone: `fill_spotlight_quad` at 1920x1080 through
//! `MesaGl` (what `tessera-bench compare` times), with and without the per-frame clear and
//! finish, to compare with `benches/sanity/llvmpipe_fill.py` (piglit's shader_runner). A
//! measurement to read, not a check:
//! `LP_NUM_THREADS=1 cargo test --release -p tessera-bench --test llvmpipe_fill_profile -- --ignored --nocapture`

use std::time::Instant;

use tessera_bench::mesa::MesaGl;
use tessera_bench::scene::TutorialSet;

#[test]
#[ignore]
fn fill_frames() {
    let threads = std::env::var("LP_NUM_THREADS")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(1);
    let set = TutorialSet::load(&TutorialSet::default_dir()).expect("tutorial scene set");
    let scene = set
        .scenes
        .iter()
        .find(|s| s.name == "fill_spotlight_quad")
        .expect("the fill scene");
    let gl = match MesaGl::new(threads) {
        Ok(gl) => gl,
        Err(e) => {
            println!("llvmpipe not available: {e}");
            return;
        }
    };
    let mut p = gl.prepare(scene, 1920, 1080).expect("prepare");
    gl.draw_frame(&mut p).expect("first frame");
    let mut times: Vec<f64> = (0..30)
        .map(|_| gl.draw_frame(&mut p).expect("frame").as_secs_f64() * 1e3)
        .collect();
    times.sort_by(f64::total_cmp);
    let t = Instant::now();
    for _ in 0..30 {
        gl.draw_frame(&mut p).expect("frame");
    }
    let wall = t.elapsed().as_secs_f64() * 1e3 / 30.0;
    println!(
        "llvmpipe, {threads} thread(s), fill_spotlight_quad 1920x1080: median {:.2} ms per frame \
         (clear + draw + finish), {:.1} Mpix/s; 30 frames back to back {wall:.2} ms each",
        times[15],
        1920.0 * 1080.0 / times[15] / 1e3
    );
}
