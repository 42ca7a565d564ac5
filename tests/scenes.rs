//! Acceptance tests of the bundled scenes.
//!
//! - Each of the 17 scenes of `shaders/tutorial/scene.json`, rendered by Tessera at 512x512
//!   from `scenes/tutorial/<name>.toml`, against Mesa llvmpipe's image of the same scene
//!   (`tests/reference/llvmpipe/<name>.png`, made from `scene.json` by the bench harness).
//! - Golden-image regression tests for the other bundled scenes (teapot versions and
//!   fixed-function counterparts), which llvmpipe has no reference for, against
//!   `tests/golden/<name>.png` (Tessera's own images at 256x256, reviewed by eye against the
//!   tutorial and against the llvmpipe images of the torus scenes they correspond to).
//!   `TESSERA_BLESS=1 cargo test --release -p tessera --test scenes` rewrites them.
//!
//! Run with `cargo test --release -p tessera --test scenes -- --nocapture` to see the tables.

use std::path::{Path, PathBuf};

use tessera_scene::compare::{compare, ImageDiff};
use tessera_scene::render::{render, RenderOptions};
use tessera_scene::Scene;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// The scene names of `scene.json["shaders"]`, read from the file itself.
fn tutorial_names() -> Vec<String> {
    let text = std::fs::read_to_string(root().join("shaders/tutorial/scene.json")).unwrap();
    let json: serde_json::Value = serde_json::from_str(&text).unwrap();
    let mut names: Vec<String> = json["shaders"]
        .as_object()
        .unwrap()
        .keys()
        .cloned()
        .collect();
    names.sort();
    names
}

fn render_scene(path: &Path, size: (u32, u32)) -> image::RgbaImage {
    let scene = Scene::load(path).unwrap_or_else(|e| panic!("{e}"));
    let opts = RenderOptions {
        size: Some(size),
        frames: 0,
        threads: None,
        precision: None,
        cull: None,
        knobs: None,
    };
    render(&scene, &opts)
        .unwrap_or_else(|e| panic!("{e}"))
        .image
}

/// Largest number of pixels per scene allowed to differ from llvmpipe by more than 2/255, and
/// by more than 1/255.
///
/// Why these numbers: two correct Mesa drivers (softpipe against llvmpipe) differ on these
/// scenes by at most 1/255 except 2 silhouette pixels (coverage tie-breaking) and a few
/// dozen pixels on checker edges in the texture shaders; see `docs/tutorial.md`.
/// Tessera is held to that: at most 4 pixels per scene beyond 2/255 (measured: 3 in
/// `fill_spotlight_quad` on the spot cone's edge, 1 in `toon1`/`toon2`/`spotlight_pixel` where
/// an intensity sits on a threshold), and at most 100 beyond 1/255 (measured: 58 in
/// `multitex_add`, where two texels are summed before the rounding). A wrong light, matrix,
/// texel centre or rounding rule moves thousands of pixels.
const MAX_OVER_2: u64 = 4;
const MAX_OVER_1: u64 = 100;

#[test]
fn tutorial_scenes_match_llvmpipe() {
    let names = tutorial_names();
    assert_eq!(names.len(), 17);
    let mut rows = Vec::new();
    for name in &names {
        let img = render_scene(
            &root().join(format!("scenes/tutorial/{name}.toml")),
            (512, 512),
        );
        let reference = image::open(root().join(format!("tests/reference/llvmpipe/{name}.png")))
            .unwrap()
            .to_rgba8();
        let d = compare(&img, &reference).expect("512x512 reference");
        if std::env::var_os("TESSERA_SAVE_DIFFS").is_some() {
            let dir = root().join("out/diffs");
            std::fs::create_dir_all(&dir).unwrap();
            img.save(dir.join(format!("{name}.png"))).unwrap();
        }
        rows.push((name.clone(), d));
    }
    println!("| scene | differing | > 1/255 | > 2/255 | max |\n|---|---:|---:|---:|---:|");
    for (name, d) in &rows {
        println!(
            "| `{name}` | {} | {} | {} | {} |",
            d.differing, d.over_1, d.over_2, d.max
        );
    }
    let bad: Vec<&(String, ImageDiff)> = rows
        .iter()
        .filter(|(_, d)| d.over_2 > MAX_OVER_2 || d.over_1 > MAX_OVER_1)
        .collect();
    assert!(
        bad.is_empty(),
        "scenes over the tolerance ({MAX_OVER_2} pixels > 2/255, {MAX_OVER_1} > 1/255): {bad:?}"
    );
}

/// Golden images: at most this many pixels may differ at all, by at most 1/255.
///
/// Why: the renderer is deterministic (the same binary gives byte-identical images for any
/// thread count), so on one machine the images match exactly. The allowance is for another CPU
/// or Cranelift version rounding a few transcendental results (`pow`, `normalize`) one ulp
/// apart, which can move a handful of pixels by one step; anything else is a change to review.
const GOLDEN_MAX_DIFFERING: u64 = 32;
const GOLDEN_SIZE: (u32, u32) = (256, 256);

#[test]
fn bundled_scenes_match_their_golden_images() {
    let tutorial = tutorial_names();
    let bless = tessera_testkit::bless();
    let dir = root().join("tests/golden");
    let scenes = tessera_scene::gallery::scene_files(&root().join("scenes/tutorial")).unwrap();
    let mut checked = 0;
    let mut failures = Vec::new();
    for path in scenes {
        let name = path.file_stem().unwrap().to_string_lossy().into_owned();
        if tutorial.contains(&name) {
            continue; // compared with llvmpipe above
        }
        let img = render_scene(&path, GOLDEN_SIZE);
        let golden = dir.join(format!("{name}.png"));
        if bless {
            std::fs::create_dir_all(&dir).unwrap();
            img.save(&golden).unwrap();
            continue;
        }
        let want = image::open(&golden)
            .unwrap_or_else(|e| panic!("{}: {e} (bless with TESSERA_BLESS=1)", golden.display()))
            .to_rgba8();
        let d = compare(&img, &want).expect("golden size");
        println!("{name}: {} differing, max {}", d.differing, d.max);
        if d.differing > GOLDEN_MAX_DIFFERING || d.max > 1 {
            failures.push((name, d));
        }
        checked += 1;
    }
    assert!(failures.is_empty(), "golden mismatches: {failures:?}");
    assert!(bless || checked == 26, "checked {checked} golden images");
}

#[test]
fn thread_counts_give_identical_images() {
    let path = root().join("scenes/tutorial/texture_modulate.toml");
    let scene = Scene::load(&path).unwrap();
    let image = |threads| {
        let opts = RenderOptions {
            size: Some((256, 256)),
            frames: 0,
            threads: Some(threads),
            precision: None,
            cull: None,
            knobs: None,
        };
        render(&scene, &opts).unwrap().image
    };
    assert_eq!(image(1), image(3));
}

#[test]
fn wave_animates_with_frames_but_the_image_is_frame_zero() {
    let scene = Scene::load(root().join("scenes/tutorial/wave.toml")).unwrap();
    let once = render(
        &scene,
        &RenderOptions {
            size: Some((128, 128)),
            frames: 0,
            threads: None,
            precision: None,
            cull: None,
            knobs: None,
        },
    )
    .unwrap();
    let timed = render(
        &scene,
        &RenderOptions {
            size: Some((128, 128)),
            frames: 3,
            threads: None,
            precision: None,
            cull: None,
            knobs: None,
        },
    )
    .unwrap();
    assert_eq!(once.image, timed.image);
    assert_eq!(timed.frames.len(), 3);
    assert!(timed.median().is_some() && timed.mpix_per_s().unwrap() > 0.0);
    assert!(timed.kernels > std::time::Duration::ZERO);
}

#[test]
fn animated_time_moves_the_wave() {
    use tessera_engine::{gl, ClientArray, Context, Pointer};
    let scene = Scene::load(root().join("scenes/tutorial/wave.toml")).unwrap();
    let mut ctx = Context::with_framebuffer(128, 128, true);
    let prepared = scene.setup(&mut ctx, 128, 128).unwrap();
    let indices = Pointer::Client(ClientArray::from_slice(&prepared.indices));
    let count = prepared.indices.len() as i32;
    let mut frame = |k: u64| {
        prepared.set_frame(&mut ctx, k);
        ctx.clear(gl::COLOR_BUFFER_BIT | gl::DEPTH_BUFFER_BIT);
        ctx.draw_elements_checked(gl::TRIANGLES, count, gl::UNSIGNED_INT, &indices)
            .unwrap();
        ctx.image()
    };
    let (a, b, a_again) = (frame(0), frame(157), frame(0));
    // time = 100 + 157 moves the phase 5x + time/100 by 1.57 rad: the wave changes shape.
    let d = compare(&a, &b).unwrap();
    assert!(d.differing > 500, "{d:?}");
    assert_eq!(a, a_again);
}

/// The culling benchmarks (`scenes/bench/`) and every tutorial scene, drawn from buffer
/// objects with culling before vertex shading on and off: identical images (tolerance 0),
/// identical to the client-array rendering, and on the benchmarks most clusters culled.
#[test]
fn culling_on_and_off_give_identical_images() {
    let draw = |path: &Path, cull: Option<bool>| {
        let scene = Scene::load(path).unwrap_or_else(|e| panic!("{e}"));
        let opts = RenderOptions {
            size: Some((192, 192)),
            frames: 0,
            threads: None,
            precision: None,
            cull,
            knobs: None,
        };
        render(&scene, &opts).unwrap_or_else(|e| panic!("{e}"))
    };
    let mut paths: Vec<PathBuf> = ["city", "closeup"]
        .iter()
        .map(|n| root().join(format!("scenes/bench/{n}.toml")))
        .collect();
    paths.extend(
        tutorial_names()
            .iter()
            .map(|n| root().join(format!("scenes/tutorial/{n}.toml"))),
    );
    for path in &paths {
        let on = draw(path, Some(true));
        let off = draw(path, Some(false));
        let name = path.display();
        assert!(on.image == off.image, "{name}: culling changes the image");
        assert_eq!(off.cull.skipped.as_deref(), Some("culling is off"));
        if path.parent().is_some_and(|p| p.ends_with("bench")) {
            let c = &on.cull;
            assert_eq!(c.skipped, None, "{name}");
            assert!(c.drawn * 4 < c.clusters, "{name}: {c:?}");
        } else {
            let client = draw(path, None);
            assert!(
                on.image == client.image,
                "{name}: buffer objects change the image"
            );
        }
    }
}
