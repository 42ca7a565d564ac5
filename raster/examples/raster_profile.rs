//! Renders the benchmark scenes and reports process CPU time per frame, which stays
//! meaningful on a loaded machine where wall time does not; run it under
//! `valgrind --tool=callgrind` (one thread, one frame) for instruction counts.
//!
//! `cargo run --release -p tessera-raster --example raster_profile -- [SCENE] [THREADS] [FRAMES]`
//! with SCENE one of `fill-flat`, `fill-spot`, `torus-flat`, `torus-spot` (each with optional
//! suffixes `+over`, blended, and `+int`, the `integer_color` knob, e.g. `fill-flat+over+int`),
//! `all` (default) or `integer` (both fills, unblended and blended, without and with the knob),
//! THREADS 1,
//! FRAMES 20. Prints per scene: CPU ms and wall ms of the draw (medians; the depth clear
//! before each draw is not counted), the rate per
//! CPU-second, and an FNV-1a hash of the colour and depth buffers so that optimisations can
//! be checked for unchanged output.

#[path = "scenes/mod.rs"]
mod scenes;

use scenes::{Scene, Shading};
use std::time::Instant;
use tessera_raster::pipeline_state::Rect;
use tessera_raster::{Framebuffer, Renderer};

/// CPU time of every thread of this process so far, in nanoseconds (the first field of each
/// thread's schedstat; rayon's workers live for the whole run, so differences are exact).
fn process_cpu_ns() -> u64 {
    let Ok(tasks) = std::fs::read_dir("/proc/self/task") else {
        return 0;
    };
    tasks
        .filter_map(|t| t.ok())
        .filter_map(|t| std::fs::read_to_string(t.path().join("schedstat")).ok())
        .filter_map(|s| s.split_whitespace().next()?.parse::<u64>().ok())
        .sum()
}

fn fnv1a(hash: u64, bytes: &[u8]) -> u64 {
    bytes.iter().fold(hash, |h, &b| {
        (h ^ u64::from(b)).wrapping_mul(0x0000_0100_0000_01b3)
    })
}

fn buffers_hash(fb: &Framebuffer) -> u64 {
    let full = Rect::new(0, 0, fb.width() as i32, fb.height() as i32);
    let colour = fb.read_rgba8(0, full).unwrap_or_default();
    let depth: Vec<u8> = fb
        .read_depth_d24(full)
        .unwrap_or_default()
        .iter()
        .flat_map(|v| v.to_le_bytes())
        .collect();
    fnv1a(fnv1a(0xcbf2_9ce4_8422_2325, &colour), &depth)
}

fn median(v: &mut [f64]) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let which = args.get(1).map_or("all", String::as_str);
    let threads: usize = args.get(2).and_then(|s| s.parse().ok()).unwrap_or(1);
    let frames: usize = args.get(3).and_then(|s| s.parse().ok()).unwrap_or(20);
    // A single scene may carry the suffixes `+over` (blended) and `+int` (the knob).
    let (base, suffixes) = which.split_once('+').unwrap_or((which, ""));
    let single = |s: Scene| {
        suffixes.split('+').try_fold(s, |s, m| match m {
            "" => Some(s),
            "over" => Some(s.over()),
            "int" => Some(s.integer_color()),
            _ => None,
        })
    };
    let scenes: Option<Vec<Scene>> = match base {
        "fill-flat" => single(Scene::fill(Shading::Flat)).map(|s| vec![s]),
        "fill-spot" => single(Scene::fill(Shading::Spot)).map(|s| vec![s]),
        "torus-flat" => single(Scene::torus(Shading::Flat)).map(|s| vec![s]),
        "torus-spot" => single(Scene::torus(Shading::Spot)).map(|s| vec![s]),
        "integer" if suffixes.is_empty() => Some(
            [Shading::Flat, Shading::Spot]
                .into_iter()
                .flat_map(|s| {
                    [
                        Scene::fill(s),
                        Scene::fill(s).integer_color(),
                        Scene::fill(s).over(),
                        Scene::fill(s).over().integer_color(),
                    ]
                })
                .collect(),
        ),
        "all" if suffixes.is_empty() => Some(vec![
            Scene::fill(Shading::Flat),
            Scene::fill(Shading::Spot),
            Scene::torus(Shading::Flat),
            Scene::torus(Shading::Spot),
        ]),
        _ => None,
    };
    let Some(scenes) = scenes else {
        eprintln!(
            "unknown scene {which:?}: use fill-flat, fill-spot, torus-flat or torus-spot (each \
             with optional +over and +int), integer or all"
        );
        std::process::exit(2);
    };
    let renderer = match Renderer::new(threads) {
        Ok(r) => r,
        Err(e) => {
            eprintln!("cannot build a pool of {threads} threads: {e}");
            std::process::exit(2);
        }
    };
    for scene in &scenes {
        let mut fb = scene.framebuffer();
        let program = scene.program();
        let (mut cpu, mut wall) = (Vec::new(), Vec::new());
        let mut stats = None;
        for _ in 0..frames.max(1) {
            scene.clear(&mut fb);
            let (c0, t0) = (process_cpu_ns(), Instant::now());
            stats = Some(scene.draw(&renderer, &mut fb, &program));
            cpu.push((process_cpu_ns() - c0) as f64 * 1e-6);
            wall.push(t0.elapsed().as_secs_f64() * 1e3);
        }
        let (cpu_ms, wall_ms) = (median(&mut cpu), median(&mut wall));
        let per_cpu_s = |n: f64| n / (cpu_ms * 1e-3) * 1e-6;
        let rate = if scene.name.starts_with("fill") {
            let px = f64::from(scene.width * scene.height);
            format!("{:.1} Mpix/CPU-s", per_cpu_s(px))
        } else {
            format!("{:.2} Mtri/CPU-s", per_cpu_s(scene.mesh.triangles() as f64))
        };
        println!(
            "{:<11} threads {threads}  cpu {cpu_ms:8.2} ms  wall {wall_ms:8.2} ms  {rate}  hash {:016x}  {:?}",
            scene.name,
            buffers_hash(&fb),
            stats.unwrap_or_default()
        );
    }
}
