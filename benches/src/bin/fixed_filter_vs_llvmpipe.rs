//! `fixed-filter-vs-llvmpipe`: does the `fixed_filter` knob bring Tessera's images closer to
//! llvmpipe's? Per textured tutorial scene, renders the first frame on llvmpipe (which filters
//! unorm8 textures in 8-bit fixed point) and on Tessera with no knob (the precise float filter)
//! and with `fixed_filter` alone, and prints the differences precise-vs-fixed,
//! precise-vs-llvmpipe and fixed-vs-llvmpipe: pixels differing at all, by more than 1/255 and
//! by more than 2/255, the largest and the mean channel difference (in 1/255).
//!
//! ```text
//! cargo run --release -p tessera-bench --bin fixed-filter-vs-llvmpipe -- [--size WxH]
//!     [--scene NAME]... [--tutorial DIR]
//! ```

use std::path::PathBuf;
use std::process::ExitCode;

use clap::Parser;
use tessera_bench::mesa::MesaGl;
use tessera_bench::rgba::{self, RgbaImage};
use tessera_bench::scene::{TutorialScene, TutorialSet};
use tessera_bench::tessera_gl::TesseraGl;
use tessera_engine::Knobs;

/// Compare Tessera's images with and without fixed_filter against llvmpipe's.
#[derive(Parser, Debug)]
#[command(name = "fixed-filter-vs-llvmpipe")]
struct Args {
    /// Framebuffer size, WIDTHxHEIGHT.
    #[arg(long, default_value = "1920x1080", value_parser = parse_size)]
    size: (u32, u32),
    /// Scene to compare (repeatable); default: every tutorial scene with a texture.
    #[arg(long = "scene")]
    scenes: Vec<String>,
    /// Directory holding the tutorial scene files (NAME.toml).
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

/// Tessera's first frame of `scene` with `knobs` (the context's override of its tier's).
fn tessera(
    r: &TesseraGl,
    scene: &TutorialScene,
    (w, h): (u32, u32),
    knobs: Knobs,
) -> Result<RgbaImage, Box<dyn std::error::Error>> {
    let mut p = r.prepare(scene, w, h)?;
    p.set_knobs(Some(knobs));
    r.draw_frame(&mut p)?;
    Ok(r.read_rgba(&p))
}

/// One column of the report: `a` against `b`.
fn diff(a: &RgbaImage, b: &RgbaImage) -> Result<String, String> {
    let d = rgba::compare(a, b).ok_or("image sizes differ")?;
    Ok(format!(
        "{:>8} {:>8} {:>8} {:>4} {:>7.4}",
        d.differing,
        d.over_1,
        d.over_2,
        d.max,
        d.mean_channel()
    ))
}

fn run(args: Args) -> Result<(), Box<dyn std::error::Error>> {
    let set = TutorialSet::load(&args.tutorial)?;
    let scenes: Vec<&TutorialScene> = if args.scenes.is_empty() {
        set.scenes
            .iter()
            .filter(|s| !s.source.file.texture.is_empty())
            .collect()
    } else {
        let mut v = Vec::new();
        for name in &args.scenes {
            v.push(
                set.scene(name)
                    .ok_or_else(|| format!("--scene {name}: no such tutorial scene"))?,
            );
        }
        v
    };
    let mesa = MesaGl::new(1)?;
    let tess = TesseraGl::new(1)?;
    let fixed = Knobs::only("fixed_filter").ok_or("no knob named fixed_filter")?;
    let (w, h) = args.size;
    println!("{w}x{h}; per pair: pixels differing, >1/255, >2/255, max, mean per channel (1/255)");
    println!(
        "{:<18} | {:^39} | {:^39} | {:^39}",
        "scene", "precise vs fixed_filter", "precise vs llvmpipe", "fixed_filter vs llvmpipe"
    );
    for scene in scenes {
        let mut p = mesa.prepare(scene, w, h)?;
        mesa.draw_frame(&mut p)?;
        let lp = mesa.read_rgba(&p)?;
        let precise = tessera(&tess, scene, (w, h), Knobs::default())?;
        let ff = tessera(&tess, scene, (w, h), fixed)?;
        println!(
            "{:<18} | {} | {} | {}",
            scene.name,
            diff(&precise, &ff)?,
            diff(&precise, &lp)?,
            diff(&ff, &lp)?
        );
    }
    Ok(())
}

fn main() -> ExitCode {
    match run(Args::parse()) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("fixed-filter-vs-llvmpipe: {e}");
            ExitCode::FAILURE
        }
    }
}
