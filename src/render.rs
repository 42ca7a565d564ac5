//! `tessera render`: renders one scene file to a PNG and prints its build and frame times
//! (`tessera_scene::render` does the work).

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use tessera_scene::render::{ms, parse_size, render, RenderError, RenderOptions};
use tessera_scene::Scene;

/// The `tessera render` command: renders `scene_path`, writes the PNG (default
/// `<scene name>.png` in the current directory) and prints the times.
pub fn run(
    scene_path: &Path,
    size: Option<&str>,
    output: Option<&Path>,
    opts: RenderOptions,
) -> ExitCode {
    let threads = opts.threads;
    let run = || -> Result<(), String> {
        let opts = RenderOptions {
            size: size.map(parse_size).transpose()?,
            ..opts
        };
        let scene = Scene::load(scene_path).map_err(|e| e.to_string())?;
        let report = render(&scene, &opts).map_err(|e| e.to_string())?;
        for w in &report.warnings {
            eprintln!("warning: {w}");
        }
        let out = output
            .map(Path::to_owned)
            .unwrap_or_else(|| PathBuf::from(format!("{}.png", report.name)));
        report.image.save(&out).map_err(|e| {
            RenderError::Write {
                path: out.clone(),
                message: e.to_string(),
            }
            .to_string()
        })?;
        println!(
            "{}: {}x{}, {} triangles, {}, precision {} (knobs {})",
            report.name,
            report.width,
            report.height,
            report.triangles,
            match threads {
                Some(n) => format!("{n} rasterizer threads"),
                None => format!("{} rasterizer threads", rayon::current_num_threads()),
            },
            report.precision,
            report.knobs
        );
        println!(
            "  build {:.2} ms (compile+link {:.2} ms, kernels {:.2} ms); warm-up frame {:.2} ms",
            ms(report.build_time()),
            ms(report.compile_link),
            ms(report.kernels),
            ms(report.warm_up)
        );
        if let (Some(med), Some(min), Some(max), Some(mpix)) = (
            report.median(),
            report.min(),
            report.max(),
            report.mpix_per_s(),
        ) {
            println!(
                "  {} frames: median {:.3} ms, min {:.3} ms, max {:.3} ms; {:.1} Mpix/s",
                report.frames.len(),
                ms(med),
                ms(min),
                ms(max),
                mpix
            );
        }
        println!("  culling: {}", report.cull);
        println!("  wrote {}", out.display());
        Ok(())
    };
    match run() {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("tessera render: {e}");
            ExitCode::FAILURE
        }
    }
}
