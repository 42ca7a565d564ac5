//! `mesa-ref`: renders the tutorial scenes with Mesa's llvmpipe into PNG reference images and,
//! with `--frames`, times them.
//!
//! ```text
//! cargo run --release -p tessera-bench --bin mesa-ref -- [--size WxH] [--out DIR]
//!     [--scene NAME]... [--threads N] [--frames N] [--torus-triangles 20000|200000]
//! ```
//!
//! Per scene it writes `DIR/<name>.png` (the first frame, `time` = 100) and, with `--frames N`,
//! prints the program build-to-first-pixel time (compile + link + the first draw, where llvmpipe
//! JIT-compiles; the shader cache is disabled), then the median, minimum and maximum of N frames
//! (clear + draw + `glFinish`, after one warm-up frame, `time` = 0, 1, 2, ...) and Mpix/s at the
//! median. The load average is printed before and after.

use std::path::PathBuf;
use std::process::ExitCode;
use std::time::Duration;

use clap::Parser;
use tessera_bench::mesa::MesaGl;
use tessera_bench::scene::{MeshChoice, TutorialSet};
use tessera_bench::stats::{load_average, FrameStats};

/// Render the tutorial scenes with Mesa llvmpipe (reference images and timings).
#[derive(Parser, Debug)]
#[command(name = "mesa-ref")]
struct Args {
    /// Framebuffer size, WIDTHxHEIGHT.
    #[arg(long, default_value = "512x512", value_parser = parse_size)]
    size: (u32, u32),
    /// Output directory for the PNGs.
    #[arg(long, default_value = "out/llvmpipe")]
    out: PathBuf,
    /// Scene to render (repeatable); default: all 17.
    #[arg(long = "scene")]
    scenes: Vec<String>,
    /// llvmpipe rasterizer threads (LP_NUM_THREADS); default: the CPU count.
    #[arg(long)]
    threads: Option<usize>,
    /// Timed frames per scene after one warm-up frame (0: images only).
    #[arg(long, default_value_t = 0)]
    frames: usize,
    /// Torus triangle count for the torus scenes (a grid of scene.json: 20000 or 200000).
    #[arg(long, default_value_t = 20_000)]
    torus_triangles: u64,
    /// Directory holding scene.json and the shaders.
    #[arg(long, default_value_os_t = TutorialSet::default_dir())]
    tutorial: PathBuf,
}

fn parse_size(s: &str) -> Result<(u32, u32), String> {
    let (w, h) = s
        .split_once('x')
        .ok_or_else(|| format!("expected WIDTHxHEIGHT, got {s:?}"))?;
    let side = |v: &str| {
        v.parse::<u32>()
            .ok()
            .filter(|&n| n > 0)
            .ok_or_else(|| format!("bad side {v:?} in {s:?}"))
    };
    Ok((side(w)?, side(h)?))
}

fn ms(d: Duration) -> f64 {
    d.as_secs_f64() * 1e3
}

fn print_load(when: &str) {
    match load_average() {
        Some([a, b, c]) => println!("load average {when}: {a:.2} {b:.2} {c:.2}"),
        None => println!("load average {when}: unavailable"),
    }
}

fn run(args: Args) -> Result<(), Box<dyn std::error::Error>> {
    let set = TutorialSet::load(&args.tutorial)?;
    let grid = *set.torus_grids.get(&args.torus_triangles).ok_or_else(|| {
        let known: Vec<String> = set.torus_grids.keys().map(|k| k.to_string()).collect();
        format!(
            "--torus-triangles {}: scene.json has grids for {}",
            args.torus_triangles,
            known.join(", ")
        )
    })?;
    let names: Vec<String> = if args.scenes.is_empty() {
        set.scenes.iter().map(|s| s.name.clone()).collect()
    } else {
        args.scenes.clone()
    };
    let threads = args
        .threads
        .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()));
    let gl = MesaGl::new(threads)?;
    let (w, h) = args.size;
    println!(
        "{} | {} | {}",
        gl.info().renderer,
        gl.info().version,
        gl.info().egl
    );
    println!(
        "LP_NUM_THREADS={threads}, {w}x{h}, torus {} triangles",
        args.torus_triangles
    );
    std::fs::create_dir_all(&args.out).map_err(|e| format!("{}: {e}", args.out.display()))?;
    print_load("before");
    if args.frames > 0 {
        println!(
            "{:<20} {:>9} {:>10} {:>10} {:>10} {:>9}",
            "scene", "build+1st", "median ms", "min ms", "max ms", "Mpix/s"
        );
    }
    for name in &names {
        let mut scene = set
            .scene(name)
            .ok_or_else(|| format!("--scene {name}: no such scene in scene.json"))?
            .clone();
        if let MeshChoice::Torus { grid: g, .. } = &mut scene.mesh {
            *g = grid;
        }
        let mut p = gl.prepare(&scene, w, h)?;
        let first = gl.draw_frame(&mut p)?;
        let path = args.out.join(format!("{name}.png"));
        gl.read_rgba(&p)?.write_png(&path)?;
        if args.frames == 0 {
            println!("{name}: {}", path.display());
            continue;
        }
        p.set_time(0.0);
        gl.draw_frame(&mut p)?;
        let mut times = Vec::with_capacity(args.frames);
        for frame in 1..=args.frames {
            p.set_time(frame as f32);
            times.push(gl.draw_frame(&mut p)?);
        }
        let Some(stats) = FrameStats::of(&times) else {
            continue;
        };
        println!(
            "{:<20} {:>9.1} {:>10.3} {:>10.3} {:>10.3} {:>9.1}",
            name,
            ms(p.build_time() + first),
            ms(stats.median),
            ms(stats.min),
            ms(stats.max),
            stats.mpix_per_s(u64::from(w) * u64::from(h))
        );
    }
    print_load("after");
    Ok(())
}

fn main() -> ExitCode {
    match run(Args::parse()) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("mesa-ref: {e}");
            ExitCode::FAILURE
        }
    }
}
