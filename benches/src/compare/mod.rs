//! The side-by-side comparison: the same workloads through Tessera, llvmpipe and lavapipe in
//! one process, interleaved renderer by renderer within each round, so that a change of
//! machine load during the run falls on all three alike.
//!
//! One *phase* runs every workload at one thread count. A process can hold Mesa at one
//! `LP_NUM_THREADS` only (see `mesa::env`), so `tessera-bench compare` runs each phase in a
//! child process (`compare-phase`) and merges the JSON they write ([`PhaseResult`]) into the
//! report ([`report`]).
//!
//! Per workload and renderer the figure is the median over rounds of the per-round median
//! frame time; the ratio against a rival is the median of the per-round ratios (each round
//! pairs frames taken seconds apart). Every workload's first image is compared across the
//! renderers, so a fast wrong answer shows up next to its time.

pub mod report;
pub mod suite;

use std::time::{Duration, Instant};

use serde::{Deserialize, Serialize};

use crate::lavapipe::Lavapipe;
use crate::mesa::MesaGl;
use crate::renderer::SceneRenderer;
use crate::rgba::{self, RgbaImage};
use crate::scene::{MeshChoice, TutorialScene, TutorialSet, CULLING_SCENES};
use crate::stats::{load_average, FrameStats};
use crate::tessera_gl::TesseraGl;

/// How much to measure.
#[derive(Clone, Copy, Debug, Serialize, Deserialize)]
pub struct Effort {
    /// Rounds per workload.
    pub rounds: usize,
    /// Frames per renderer per round.
    pub frames: usize,
    /// Repetitions of each program build.
    pub builds: usize,
    /// Render the 1920x1080 tutorial scenes.
    pub full_hd_scenes: bool,
    /// Render the culling scenes of `scenes/bench` (`city`, `closeup`: millions of
    /// triangles, mostly invisible).
    #[serde(default)]
    pub culling_scenes: bool,
}

impl Effort {
    /// `--quick`: the whole comparison in under two minutes on the 2-core machine.
    pub const QUICK: Effort = Effort {
        rounds: 3,
        frames: 2,
        builds: 1,
        full_hd_scenes: false,
        culling_scenes: false,
    };
    /// The default.
    pub const FULL: Effort = Effort {
        rounds: 5,
        frames: 5,
        builds: 3,
        full_hd_scenes: true,
        culling_scenes: true,
    };
}

/// A renderer the harness drives, with its scenes prepared behind a trait object so that
/// three renderers of different types take turns.
pub trait Bench {
    /// Short name: `tessera`, `llvmpipe`, `lavapipe`.
    fn name(&self) -> &'static str;
    /// The renderer's own description (driver, version, threads).
    fn describe(&self) -> String;
    /// Uploads `scene` for `width x height`.
    fn prepare<'s>(
        &'s self,
        scene: &TutorialScene,
        width: u32,
        height: u32,
    ) -> Result<Box<dyn PreparedBench + 's>, String>;
    /// A copy of this renderer whose next build compiles from scratch (Tessera: a JIT with
    /// an empty cache; Mesa compiles at the first draw anyway, its disk cache is disabled).
    fn fresh(&self) -> Option<Box<dyn Bench>> {
        None
    }
}

/// A prepared scene of a [`Bench`].
pub trait PreparedBench {
    /// One frame (clear, draw, finish): its wall time.
    fn frame(&mut self) -> Result<Duration, String>;
    /// The last frame, top row first.
    fn image(&self) -> Result<RgbaImage, String>;
    /// Sets the `time` uniform.
    fn set_time(&mut self, time: f32);
    /// What the renderer says about its last frame (see [`SceneRenderer::note`]).
    fn note(&self) -> Option<String>;
}

struct Held<'a, R: SceneRenderer + 'a> {
    renderer: &'a R,
    prepared: R::Prepared<'a>,
}

impl<'a, R: SceneRenderer> PreparedBench for Held<'a, R> {
    fn frame(&mut self) -> Result<Duration, String> {
        self.renderer
            .draw_frame(&mut self.prepared)
            .map_err(|e| e.to_string())
    }
    fn image(&self) -> Result<RgbaImage, String> {
        self.renderer
            .read_rgba(&self.prepared)
            .map_err(|e| e.to_string())
    }
    fn set_time(&mut self, time: f32) {
        R::set_time(&mut self.prepared, time);
    }
    fn note(&self) -> Option<String> {
        R::note(&self.prepared)
    }
}

/// A [`SceneRenderer`] as a [`Bench`].
pub struct Driver<R> {
    name: &'static str,
    renderer: R,
    /// Makes a copy whose next build starts from scratch (see [`Bench::fresh`]).
    fresh: Option<fn(&R) -> Option<R>>,
}

impl<R: SceneRenderer> Driver<R> {
    /// Wraps `renderer` under `name`.
    pub fn new(name: &'static str, renderer: R) -> Self {
        Driver {
            name,
            renderer,
            fresh: None,
        }
    }
}

impl<R: SceneRenderer + 'static> Bench for Driver<R> {
    fn name(&self) -> &'static str {
        self.name
    }
    fn describe(&self) -> String {
        self.renderer.describe()
    }
    fn prepare<'s>(
        &'s self,
        scene: &TutorialScene,
        width: u32,
        height: u32,
    ) -> Result<Box<dyn PreparedBench + 's>, String> {
        let prepared = self
            .renderer
            .prepare(scene, width, height)
            .map_err(|e| e.to_string())?;
        Ok(Box::new(Held {
            renderer: &self.renderer,
            prepared,
        }))
    }
    fn fresh(&self) -> Option<Box<dyn Bench>> {
        let renderer = (self.fresh?)(&self.renderer)?;
        Some(Box::new(Driver {
            name: self.name,
            renderer,
            fresh: self.fresh,
        }))
    }
}

/// The renderers available at `threads`, Tessera first; a Mesa driver that cannot start is
/// reported in `missing` with its error (which names the package to install).
pub fn renderers(threads: usize) -> (Vec<Box<dyn Bench>>, Vec<String>) {
    let mut benches: Vec<Box<dyn Bench>> = Vec::new();
    let mut missing = Vec::new();
    match TesseraGl::new(threads) {
        // A fresh TesseraGl has a JIT with an empty cache.
        Ok(gl) => benches.push(Box::new(Driver {
            fresh: Some(|gl: &TesseraGl| TesseraGl::new(gl.threads()).ok()),
            ..Driver::new("tessera", gl)
        })),
        Err(e) => missing.push(format!("tessera: {e}")),
    }
    match MesaGl::new(threads) {
        Ok(gl) => benches.push(Box::new(Driver::new("llvmpipe", gl))),
        Err(e) => missing.push(format!("llvmpipe: {e}")),
    }
    match Lavapipe::new(threads) {
        Ok(vk) => benches.push(Box::new(Driver::new("lavapipe", vk))),
        Err(e) => missing.push(format!("lavapipe: {e}")),
    }
    (benches, missing)
}

/// A renderer's figure for one workload.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Figure {
    /// The renderer.
    pub renderer: String,
    /// Median over rounds of each round's median, in milliseconds.
    pub median_ms: f64,
    /// Fastest frame (or build), ms.
    pub min_ms: f64,
    /// Slowest frame (or build), ms.
    pub max_ms: f64,
    /// Per-round medians, ms (the ratios pair them round by round).
    pub rounds_ms: Vec<f64>,
    /// Image difference from Tessera's first frame: pixels > 2/255 and the largest channel
    /// difference (`None` for Tessera itself or when the sizes differ).
    pub vs_tessera: Option<(u64, u8)>,
    /// The error, when this renderer failed the workload (then the timings are empty).
    pub error: Option<String>,
    /// What the renderer said about its first frame (Tessera: what culling did).
    #[serde(default)]
    pub note: Option<String>,
}

/// One workload's result.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct WorkloadResult {
    /// Group: `build`, `fill`, `scenes-256`, `scenes-1080`, `vertex`.
    pub group: String,
    /// The workload, e.g. `spotlight_pixel 256x256`.
    pub name: String,
    /// Pixels per frame (Mpix/s figures); 0 for builds.
    pub pixels: u64,
    /// Triangles per frame (Mtri/s figures).
    pub triangles: u64,
    /// Each renderer's figure.
    pub figures: Vec<Figure>,
}

impl WorkloadResult {
    /// The figure of `renderer`, when it ran without error.
    pub fn figure(&self, renderer: &str) -> Option<&Figure> {
        self.figures
            .iter()
            .find(|f| f.renderer == renderer && f.error.is_none())
    }

    /// Median over rounds of `rival time / tessera time` (above 1: Tessera is faster). A
    /// workload the rival ran and Tessera failed is a speed-up of 0, so it counts as a miss
    /// in every geometric mean it enters instead of leaving it; `None` when the rival did not
    /// run it.
    pub fn speedup(&self, rival: &str) -> Option<f64> {
        let r = self.figure(rival)?;
        let Some(t) = self.figure("tessera") else {
            return Some(0.0);
        };
        let mut ratios: Vec<f64> = t
            .rounds_ms
            .iter()
            .zip(&r.rounds_ms)
            .filter(|(a, _)| **a > 0.0)
            .map(|(a, b)| b / a)
            .collect();
        median(&mut ratios)
    }
}

/// Everything one phase measured.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct PhaseResult {
    /// Threads of every renderer (`LP_NUM_THREADS` for Mesa).
    pub threads: usize,
    /// Each renderer's description.
    pub renderers: Vec<(String, String)>,
    /// Renderers that could not start, with the reason.
    pub missing: Vec<String>,
    /// Load averages before and after.
    pub load: [Option<[f64; 3]>; 2],
    /// The workloads.
    pub workloads: Vec<WorkloadResult>,
    /// Wall time of the phase, s.
    pub seconds: f64,
}

impl Figure {
    /// A figure of `renderer` about to be measured.
    fn new(renderer: &str) -> Figure {
        Figure {
            renderer: renderer.into(),
            median_ms: 0.0,
            min_ms: f64::INFINITY,
            max_ms: 0.0,
            rounds_ms: Vec::new(),
            vs_tessera: None,
            error: None,
            note: None,
        }
    }

    /// Records one round's median and its fastest and slowest sample.
    fn record(&mut self, round: f64, min: f64, max: f64) {
        self.rounds_ms.push(round);
        self.min_ms = self.min_ms.min(min);
        self.max_ms = self.max_ms.max(max);
    }

    /// Computes the median over rounds once all are recorded.
    fn finish(&mut self) {
        let mut r = self.rounds_ms.clone();
        self.median_ms = median(&mut r).unwrap_or(0.0);
        if !self.min_ms.is_finite() {
            self.min_ms = 0.0;
        }
    }
}

fn median(v: &mut [f64]) -> Option<f64> {
    v.sort_by(f64::total_cmp);
    let n = v.len();
    match n {
        0 => None,
        _ if n % 2 == 1 => Some(v[n / 2]),
        _ => Some((v[n / 2 - 1] + v[n / 2]) / 2.0),
    }
}

fn ms(d: Duration) -> f64 {
    d.as_secs_f64() * 1e3
}

/// The scenes of `set` with torus meshes switched to the grid of `triangles` triangles.
fn with_torus(set: &TutorialSet, triangles: u64) -> Result<Vec<TutorialScene>, String> {
    let grid = *set
        .torus_grids
        .get(&triangles)
        .ok_or_else(|| format!("no torus grid of {triangles} triangles"))?;
    set.with_torus_grid(grid).map_err(|e| e.to_string())
}

/// Frames of one workload on every renderer, interleaved round by round.
fn frames(
    benches: &[Box<dyn Bench>],
    group: &str,
    scene: &TutorialScene,
    (w, h): (u32, u32),
    effort: Effort,
) -> WorkloadResult {
    let mut figures = Vec::new();
    let mut prepared: Vec<Option<Box<dyn PreparedBench + '_>>> = Vec::new();
    let mut reference: Option<RgbaImage> = None;
    for b in benches {
        let p = b.prepare(scene, w, h).and_then(|mut p| {
            // The first frame includes the JIT (llvmpipe's and Tessera's); it is the image
            // compared across renderers, at the scene's own time value.
            p.frame()?;
            let note = p.note();
            let image = p.image()?;
            let vs = reference
                .as_ref()
                .and_then(|r| rgba::compare(r, &image))
                .map(|d| (d.over_2, d.max));
            if reference.is_none() {
                reference = Some(image);
            }
            Ok((p, vs, note))
        });
        match p {
            Ok((p, vs, note)) => {
                figures.push(Figure {
                    vs_tessera: vs,
                    note,
                    ..Figure::new(b.name())
                });
                prepared.push(Some(p));
            }
            Err(e) => {
                figures.push(Figure {
                    error: Some(e),
                    ..Figure::new(b.name())
                });
                prepared.push(None);
            }
        }
    }
    let mut t = 0.0;
    for _ in 0..effort.rounds {
        for (p, f) in prepared.iter_mut().zip(&mut figures) {
            let Some(p) = p else { continue };
            let mut times = Vec::with_capacity(effort.frames);
            for _ in 0..effort.frames {
                p.set_time(t);
                match p.frame() {
                    Ok(d) => times.push(d),
                    Err(e) => f.error = Some(e),
                }
            }
            if let Some(s) = FrameStats::of(&times) {
                f.record(ms(s.median), ms(s.min), ms(s.max));
            }
        }
        t += 1.0;
    }
    figures.iter_mut().for_each(Figure::finish);
    let triangles = scene.mesh.triangle_count();
    WorkloadResult {
        group: group.into(),
        name: format!("{} {w}x{h}", scene.name),
        pixels: u64::from(w) * u64::from(h),
        triangles,
        figures,
    }
}

/// Program build to first pixel: compile, link and the first draw (where llvmpipe
/// JIT-compiles), each repetition from scratch, interleaved renderer by renderer.
fn build(benches: &[Box<dyn Bench>], scene: &TutorialScene, effort: Effort) -> WorkloadResult {
    let mut figures: Vec<Figure> = benches.iter().map(|b| Figure::new(b.name())).collect();
    for _ in 0..effort.builds.max(1) {
        for (b, f) in benches.iter().zip(&mut figures) {
            let fresh = b.fresh();
            let b = fresh.as_deref().unwrap_or(b.as_ref());
            let start = Instant::now();
            let r = b.prepare(scene, 64, 64).and_then(|mut p| p.frame());
            match r {
                Ok(_) => {
                    let d = ms(start.elapsed());
                    f.record(d, d, d);
                }
                Err(e) => f.error = Some(e),
            }
        }
    }
    figures.iter_mut().for_each(Figure::finish);
    WorkloadResult {
        group: "build".into(),
        name: scene.name.clone(),
        pixels: 0,
        triangles: 0,
        figures,
    }
}

/// Runs every workload at `threads` threads; `progress` gets a line per workload.
pub fn run_phase(
    set: &TutorialSet,
    threads: usize,
    effort: Effort,
    only: &[String],
    mut progress: impl FnMut(&str),
) -> Result<PhaseResult, String> {
    let wanted = |group: &str| only.is_empty() || only.iter().any(|g| g == group);
    let start = Instant::now();
    let load_before = load_average();
    let (benches, missing) = renderers(threads);
    for m in &missing {
        progress(&format!("not measured: {m}"));
    }
    let small = with_torus(set, 20_000)?;
    let big = with_torus(set, 200_000)?;
    let torus_scenes: Vec<&TutorialScene> = small
        .iter()
        .filter(|s| matches!(s.mesh, MeshChoice::Torus { .. }))
        .collect();
    let mut workloads = Vec::new();
    let mut push = |w: WorkloadResult, progress: &mut dyn FnMut(&str)| {
        let line: Vec<String> = w
            .figures
            .iter()
            .map(|f| match &f.error {
                Some(e) => format!("{} failed: {e}", f.renderer),
                None => format!("{} {:.2} ms", f.renderer, f.median_ms),
            })
            .collect();
        progress(&format!(
            "[{}t] {} {}: {}",
            threads,
            w.group,
            w.name,
            line.join(", ")
        ));
        workloads.push(w);
    };
    for s in torus_scenes.iter().filter(|_| wanted("build")) {
        push(build(&benches, s, effort), &mut progress);
    }
    if let Some(fill) = small
        .iter()
        .find(|s| s.name == "fill_spotlight_quad" && wanted("fill"))
    {
        push(
            frames(&benches, "fill", fill, (1920, 1080), effort),
            &mut progress,
        );
    }
    for s in torus_scenes.iter().filter(|_| wanted("scenes-256")) {
        push(
            frames(&benches, "scenes-256", s, (256, 256), effort),
            &mut progress,
        );
    }
    if effort.full_hd_scenes && wanted("scenes-1080") {
        for s in &torus_scenes {
            push(
                frames(&benches, "scenes-1080", s, (1920, 1080), effort),
                &mut progress,
            );
        }
    }
    if let Some(s) = big
        .iter()
        .find(|s| s.name == "dirlight2" && wanted("vertex"))
    {
        push(
            frames(&benches, "vertex", s, (256, 256), effort),
            &mut progress,
        );
    }
    if effort.culling_scenes && wanted("cull") {
        for name in CULLING_SCENES {
            let path = TutorialSet::bench_dir().join(format!("{name}.toml"));
            let s = TutorialScene::load(&path).map_err(|e| e.to_string())?;
            push(
                frames(&benches, "cull", &s, s.source.size(), effort),
                &mut progress,
            );
        }
    }
    Ok(PhaseResult {
        threads,
        renderers: benches
            .iter()
            .map(|b| (b.name().to_string(), b.describe()))
            .collect(),
        missing,
        load: [load_before, load_average()],
        workloads,
        seconds: start.elapsed().as_secs_f64(),
    })
}
