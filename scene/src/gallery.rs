//! The gallery: every bundled scene rendered into a directory, a table of build and frame
//! times, a comparison with the llvmpipe reference images, and a Markdown page showing the
//! images side by side the way the tutorial compares them (shader against fixed function,
//! torus against teapot). [`run`] is the scene half of the default job of `tessera` with no
//! arguments, which writes `out/gallery.md` ([`GalleryOptions::default_job`]);
//! `tessera gallery --write-docs` refreshes the tracked `docs/gallery.md`
//! ([`GalleryOptions::docs`]).

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use crate::compare::{compare, ImageDiff};
use crate::render::{render, RenderOptions, RenderReport};
use crate::Scene;

/// The `.toml` scene files of `dir`, sorted by name.
pub fn scene_files(dir: &Path) -> Result<Vec<PathBuf>, String> {
    let rd = std::fs::read_dir(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    let mut v: Vec<PathBuf> = rd
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .collect();
    v.sort();
    Ok(v)
}

/// What the gallery does.
#[derive(Clone, Debug)]
pub struct GalleryOptions {
    /// The scene files (normally [`scene_files`] of `scenes/tutorial`).
    pub scenes: Vec<PathBuf>,
    /// Where the PNGs go (created if missing).
    pub out_dir: PathBuf,
    /// The Markdown page to write, if any; its image links are relative to its directory.
    pub doc: Option<PathBuf>,
    /// Reference images `<name>.png` to compare with, where they exist.
    pub reference_dir: Option<PathBuf>,
    /// Timed frames per scene after the warm-up.
    pub frames: u32,
    /// Rasterizer threads (`None`: the caller's pool).
    pub threads: Option<usize>,
    /// Where the page's own copies of the images go (256 pixels wide, so the page renders
    /// from the repository without running the job); `None`: the page links `out_dir`.
    pub doc_images: Option<PathBuf>,
    /// The JIT precision tier for every scene in place of the scene's own `precision`
    /// (`None`: each scene's, see [`crate::render::RenderOptions::precision`]).
    pub precision: Option<tessera_engine::Precision>,
}

impl GalleryOptions {
    /// The default job's gallery: every bundled scene of the source tree `repo` into
    /// `repo/out/`, with its page `out/gallery.md` beside the images, compared with
    /// `tests/reference/llvmpipe`, 20 timed frames per scene on the caller's rayon pool.
    /// Nothing tracked by git is written, so the checkout stays clean.
    pub fn default_job(repo: &Path) -> Result<GalleryOptions, String> {
        Ok(GalleryOptions {
            scenes: scene_files(&repo.join("scenes/tutorial"))?,
            out_dir: repo.join("out"),
            doc: Some(repo.join("out/gallery.md")),
            reference_dir: Some(repo.join("tests/reference/llvmpipe")),
            frames: 20,
            threads: None,
            doc_images: None,
            precision: None,
        })
    }

    /// The default job's gallery writing the tracked page instead: `docs/gallery.md` with its
    /// own 256-pixel copies of the images in `docs/gallery/`, so the page renders from the
    /// repository (`tessera gallery --write-docs`).
    pub fn docs(repo: &Path) -> Result<GalleryOptions, String> {
        Ok(GalleryOptions {
            doc: Some(repo.join("docs/gallery.md")),
            doc_images: Some(repo.join("docs/gallery")),
            ..GalleryOptions::default_job(repo)?
        })
    }
}

/// One rendered scene.
#[derive(Debug)]
pub struct GalleryEntry {
    /// The scene's description.
    pub description: String,
    /// The PNG written.
    pub png: PathBuf,
    /// The page's copy of it, when [`GalleryOptions::doc_images`] is set.
    pub doc_png: Option<PathBuf>,
    /// Times and image.
    pub report: RenderReport,
    /// Against the reference image of the same name, if there is one of the same size.
    pub reference: Option<ImageDiff>,
}

/// The result of [`run`]: what rendered and what failed (scene file and message).
#[derive(Debug, Default)]
pub struct Gallery {
    /// Rendered scenes, in file order.
    pub entries: Vec<GalleryEntry>,
    /// Scenes that failed.
    pub failures: Vec<(PathBuf, String)>,
}

/// Renders every scene into `out_dir`, prints the table of build and frame times (and the
/// reference comparison), and writes the Markdown page. A scene that fails is reported and
/// the others still render; only I/O errors on the output are `Err`.
pub fn run(opts: &GalleryOptions) -> Result<Gallery, String> {
    std::fs::create_dir_all(&opts.out_dir)
        .map_err(|e| format!("{}: {e}", opts.out_dir.display()))?;
    let mut g = Gallery::default();
    let render_opts = RenderOptions {
        size: None,
        frames: opts.frames,
        threads: opts.threads,
        precision: opts.precision,
        cull: None,
        knobs: None,
    };
    for path in &opts.scenes {
        let result = Scene::load(path)
            .map_err(|e| e.to_string())
            .and_then(|scene| {
                let report = render(&scene, &render_opts).map_err(|e| e.to_string())?;
                Ok((scene, report))
            });
        let (scene, report) = match result {
            Ok(r) => r,
            Err(e) => {
                eprintln!("gallery: {e}");
                g.failures.push((path.clone(), e));
                continue;
            }
        };
        let png = opts.out_dir.join(format!("{}.png", scene.name));
        report
            .image
            .save(&png)
            .map_err(|e| format!("{}: {e}", png.display()))?;
        let doc_png = match &opts.doc_images {
            Some(dir) => {
                std::fs::create_dir_all(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
                let (w, h) = report.image.dimensions();
                let small = image::imageops::resize(
                    &report.image,
                    256,
                    (256 * h / w.max(1)).max(1),
                    image::imageops::FilterType::Triangle,
                );
                let p = dir.join(format!("{}.png", scene.name));
                small
                    .save(&p)
                    .map_err(|e| format!("{}: {e}", p.display()))?;
                Some(p)
            }
            None => None,
        };
        let reference = opts.reference_dir.as_ref().and_then(|dir| {
            let r = image::open(dir.join(format!("{}.png", scene.name))).ok()?;
            compare(&report.image, &r.to_rgba8())
        });
        g.entries.push(GalleryEntry {
            description: scene.file.description.clone(),
            png,
            doc_png,
            report,
            reference,
        });
    }
    print!("{}", table(&g));
    if let Some(doc) = &opts.doc {
        let text = markdown(&g, doc, opts);
        if let Some(dir) = doc.parent() {
            std::fs::create_dir_all(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
        }
        std::fs::write(doc, text).map_err(|e| format!("{}: {e}", doc.display()))?;
        println!("wrote {}", doc.display());
    }
    Ok(g)
}

fn ms(d: Option<std::time::Duration>) -> String {
    d.map_or("-".into(), |d| format!("{:.3}", d.as_secs_f64() * 1e3))
}

/// The plain-text table `run` prints.
pub fn table(g: &Gallery) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "{:<28} {:>7} {:>9} {:>9} {:>9} {:>9} {:>8}  {:>18}",
        "scene", "tris", "build ms", "median", "min", "max", "Mpix/s", "vs llvmpipe >1 >2 max"
    );
    for e in &g.entries {
        let r = &e.report;
        let reference = e.reference.map_or(String::new(), |d| {
            format!("{:>6} {:>6} {:>3}", d.over_1, d.over_2, d.max)
        });
        let _ = writeln!(
            s,
            "{:<28} {:>7} {:>9.2} {:>9} {:>9} {:>9} {:>8}  {:>18}",
            r.name,
            r.triangles,
            r.build_time().as_secs_f64() * 1e3,
            ms(r.median()),
            ms(r.min()),
            ms(r.max()),
            r.mpix_per_s().map_or("-".into(), |m| format!("{m:.1}")),
            reference
        );
    }
    for (p, e) in &g.failures {
        let _ = writeln!(s, "FAILED {}: {e}", p.display());
    }
    s
}

/// The comparisons of the tutorial: a title and the scenes shown side by side.
const COMPARISONS: &[(&str, &[&str])] = &[
    (
        "Per-vertex against per-pixel lighting: GL's fixed-function lighting, the per-vertex \
         shaders, the per-pixel shader (directional light)",
        &["ff_dirlight", "dirlight1", "dirlight2", "dirlight_pixel"],
    ),
    (
        "Point light: fixed function (per vertex) against the per-pixel shader",
        &["ff_pointlight", "pointlight_pixel"],
    ),
    (
        "Spot light: fixed function (per vertex) against the per-pixel shader",
        &["ff_spotlight", "spotlight_pixel", "fill_spotlight_quad"],
    ),
    (
        "Texturing: GL_REPLACE against `texture_simple`, GL_MODULATE (with GL lighting) \
         against `texture_modulate`",
        &[
            "ff_texture_replace",
            "texture_simple",
            "ff_texture_modulate",
            "texture_modulate",
        ],
    ),
    ("Multitexturing", &["multitex_add", "multitex_glow"]),
    ("Toon shading, three ways", &["toon1", "toon2", "toon3"]),
    ("The first shaders", &["hello", "color", "flatten", "wave"]),
];

/// A path to `target` relative to the directory of `doc` (both relative to the current
/// directory or both absolute).
fn relative_link(doc: &Path, target: &Path) -> String {
    let abs = |p: &Path| {
        if p.is_absolute() {
            p.to_owned()
        } else {
            std::env::current_dir().unwrap_or_default().join(p)
        }
    };
    let from = abs(doc.parent().unwrap_or(Path::new(".")));
    let to = abs(target);
    let (f, t): (Vec<_>, Vec<_>) = (from.components().collect(), to.components().collect());
    let common = f.iter().zip(&t).take_while(|(a, b)| a == b).count();
    let mut out = PathBuf::new();
    for _ in common..f.len() {
        out.push("..");
    }
    for c in &t[common..] {
        out.push(c);
    }
    out.to_string_lossy().replace('\\', "/")
}

/// The Markdown page.
fn markdown(g: &Gallery, doc: &Path, opts: &GalleryOptions) -> String {
    let by_name = |n: &str| g.entries.iter().find(|e| e.report.name == n);
    let img = |n: &str, width: u32| match by_name(n) {
        Some(e) => format!(
            "<img src=\"{}\" width=\"{width}\" alt=\"{n}\">",
            relative_link(doc, e.doc_png.as_ref().unwrap_or(&e.png))
        ),
        None => "(not rendered)".into(),
    };
    let mut s = String::new();
    let _ = writeln!(s, "# Gallery: the tutorial, rendered by Tessera\n");
    let _ = writeln!(
        s,
        "Written by `tessera::gallery::run` (the default job, `cargo run --release`): every scene \
         of `scenes/tutorial/` rendered at its size (512x512) into `{}`, {} timed frames each \
         after one warm-up. The images are the warm-up frame (animated `time` = its start \
         value). Scene files are described in [scenes.md](scenes.md).\n",
        relative_link(doc, &opts.out_dir),
        opts.frames
    );
    if let Some(p) = opts.precision {
        let _ = writeln!(
            s,
            "Every scene was rendered with the JIT's `{p}` precision tier (`--precision {p}`).\n"
        );
    }
    for (title, names) in COMPARISONS {
        let _ = writeln!(s, "## {title}\n");
        for suffix in ["", "_teapot"] {
            let row: Vec<String> = names
                .iter()
                .map(|n| format!("{n}{suffix}"))
                .filter(|n| by_name(n).is_some())
                .collect();
            if row.is_empty() {
                continue;
            }
            let _ = writeln!(
                s,
                "| {} |",
                row.iter()
                    .map(|n| format!("`{n}`"))
                    .collect::<Vec<_>>()
                    .join(" | ")
            );
            let _ = writeln!(s, "|{}", "---|".repeat(row.len()));
            let _ = writeln!(
                s,
                "| {} |\n",
                row.iter()
                    .map(|n| img(n, 200))
                    .collect::<Vec<_>>()
                    .join(" | ")
            );
        }
    }

    let _ = writeln!(s, "## Torus against teapot, every scene\n");
    let _ = writeln!(s, "| scene | torus | teapot |\n|---|---|---|");
    for e in &g.entries {
        let n = &e.report.name;
        if n.ends_with("_teapot") {
            continue;
        }
        let teapot = format!("{n}_teapot");
        let _ = writeln!(
            s,
            "| `{n}`: {} | {} | {} |",
            e.description
                .split_once(": ")
                .map_or(e.description.as_str(), |d| d.1),
            img(n, 160),
            if by_name(&teapot).is_some() {
                img(&teapot, 160)
            } else {
                "-".into()
            }
        );
    }

    let compared: Vec<&GalleryEntry> = g.entries.iter().filter(|e| e.reference.is_some()).collect();
    if !compared.is_empty() {
        let _ = writeln!(
            s,
            "\n## Against Mesa llvmpipe\n\nEach tutorial scene against \
             `tests/reference/llvmpipe/<scene>.png` (llvmpipe, same `scene.json`, same size): \
             pixels whose largest channel difference exceeds 1/255 and 2/255, and the largest \
             difference. Two correct Mesa drivers (softpipe, llvmpipe) differ by at most 2/255 \
             except 2-3 silhouette pixels and a few dozen checker-edge texels.\n"
        );
        let _ = writeln!(s, "| scene | pixels | differing | > 1/255 | > 2/255 | max |\n|---|---:|---:|---:|---:|---:|");
        for e in compared {
            if let Some(d) = e.reference {
                let _ = writeln!(
                    s,
                    "| `{}` | {} | {} | {} | {} | {} |",
                    e.report.name, d.pixels, d.differing, d.over_1, d.over_2, d.max
                );
            }
        }
    }

    let _ = writeln!(
        s,
        "\n## Times\n\nBuild: GLSL compile + link and the first draw (JIT of the kernels). Frame: \
         clear + draw + finish; Mpix/s = framebuffer pixels / median frame time. Threads: {}.\n",
        opts.threads.map_or_else(
            || format!("{} (one per core)", rayon::current_num_threads()),
            |n| n.to_string()
        )
    );
    let _ = writeln!(s, "| scene | triangles | build ms | median ms | min ms | max ms | Mpix/s |\n|---|---:|---:|---:|---:|---:|---:|");
    for e in &g.entries {
        let r = &e.report;
        let _ = writeln!(
            s,
            "| `{}` | {} | {:.2} | {} | {} | {} | {} |",
            r.name,
            r.triangles,
            r.build_time().as_secs_f64() * 1e3,
            ms(r.median()),
            ms(r.min()),
            ms(r.max()),
            r.mpix_per_s().map_or("-".into(), |m| format!("{m:.1}"))
        );
    }
    for (p, e) in &g.failures {
        let _ = writeln!(
            s,
            "\n**Failed:** `{}`: {}",
            p.display(),
            e.replace('\n', " ")
        );
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn links_are_relative_to_the_page() {
        assert_eq!(
            relative_link(Path::new("/r/docs/gallery.md"), Path::new("/r/out/a.png")),
            "../out/a.png"
        );
        assert_eq!(
            relative_link(Path::new("/r/gallery.md"), Path::new("/r/out/a.png")),
            "out/a.png"
        );
    }

    #[test]
    fn every_comparison_names_a_bundled_scene() {
        let repo = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
        let files = scene_files(&repo.join("scenes/tutorial")).expect("bundled scenes");
        let names: Vec<String> = files
            .iter()
            .filter_map(|p| p.file_stem().map(|s| s.to_string_lossy().into_owned()))
            .collect();
        for (_, row) in COMPARISONS {
            for n in *row {
                assert!(names.iter().any(|m| m == n), "{n} is not a bundled scene");
            }
        }
        assert_eq!(names.len(), 17 + 16 + 10);
    }
}
