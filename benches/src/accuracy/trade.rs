//! The speed/accuracy trade on the 17 tutorial scenes, knob by knob and tier by tier.
//!
//! A [`Variant`] is the precise pipeline, one knob of [`Knobs`] alone, or a tier with its own
//! knobs. Per scene and variant this measures the frame time at each [`TimingConfig`] (one
//! context per scene and configuration, the variant switched frame by frame so that a change
//! of machine load hits every variant alike) and the image error against the precise image at
//! the first configuration's size and against an f64 reference render (the same scene drawn
//! with [`tessera_engine::Context::set_reference_shading`]: the program on the reference
//! interpreter in f64, the rest of the pipeline precise).

use std::time::Duration;

use serde::{Deserialize, Serialize};
use tessera_engine::{Knobs, Precision};

use crate::rgba::RgbaImage;
use crate::scene::{TutorialScene, TutorialSet};
use crate::stats::FrameStats;
use crate::tessera_gl::TesseraGl;

/// One point of the trade: a tier, or one knob alone on top of the precise tier.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Variant {
    /// `precise`, `fast`, `draft`, or a knob's name.
    pub name: String,
    /// The tier the frames are drawn at.
    pub precision: Precision,
    /// The knobs in place of the tier's, for a knob alone.
    pub knobs: Option<Knobs>,
}

impl Variant {
    /// Whether this is a tier (else a knob alone).
    pub fn is_tier(&self) -> bool {
        self.knobs.is_none()
    }

    /// The `tessera run` arguments that select it.
    pub fn run_args(&self) -> Vec<String> {
        match self.knobs {
            Some(k) => vec!["--knobs".into(), k.to_string()],
            None => vec!["--precision".into(), self.precision.name().into()],
        }
    }
}

/// `precise` first (the baseline of every speed-up), each knob alone, then the other tiers.
pub fn variants() -> Vec<Variant> {
    let tier = |p: Precision| Variant {
        name: p.name().to_string(),
        precision: p,
        knobs: None,
    };
    let mut v = vec![tier(Precision::Precise)];
    for &name in Knobs::NAMES {
        if let Some(k) = Knobs::only(name) {
            v.push(Variant {
                name: name.to_string(),
                precision: Precision::Precise,
                knobs: Some(k),
            });
        }
    }
    v.extend(Precision::ALL[1..].iter().map(|&p| tier(p)));
    v
}

/// A framebuffer size and a thread count to time frames at.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct TimingConfig {
    /// Framebuffer (width, height).
    pub size: (u32, u32),
    /// Rasterizer threads.
    pub threads: usize,
}

impl TimingConfig {
    /// `1920x1080, 1 thread`.
    pub fn label(&self) -> String {
        let t = if self.threads == 1 {
            "thread"
        } else {
            "threads"
        };
        format!("{}x{}, {} {t}", self.size.0, self.size.1, self.threads)
    }
}

/// The difference of an image from a reference of the same size, over the R, G and B
/// channels (the tutorial scenes' alpha is 1 everywhere), in 1/255 steps. A pixel's error is
/// its largest channel difference.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct ImageError {
    /// Largest pixel error.
    pub max: u8,
    /// The pixel error that 99.9 % of pixels do not exceed.
    pub p999: u8,
    /// Mean channel difference.
    pub mean: f64,
    /// Peak signal-to-noise ratio, dB; `None` for identical images.
    pub psnr_db: Option<f64>,
    /// Fraction of pixels whose error exceeds 1.
    pub over_1: f64,
    /// Fraction of pixels whose error exceeds 2.
    pub over_2: f64,
}

impl ImageError {
    /// The error of `got` against `want`; `None` when their sizes differ or they are empty.
    pub fn of(got: &RgbaImage, want: &RgbaImage) -> Option<ImageError> {
        if (got.width, got.height) != (want.width, want.height) || got.data.is_empty() {
            return None;
        }
        let mut histogram = [0u64; 256];
        let (mut sum, mut sum_sq) = (0u64, 0u64);
        for (g, w) in got.data.chunks_exact(4).zip(want.data.chunks_exact(4)) {
            let mut worst = 0u8;
            for c in 0..3 {
                let d = g[c].abs_diff(w[c]);
                worst = worst.max(d);
                sum += u64::from(d);
                sum_sq += u64::from(d) * u64::from(d);
            }
            histogram[usize::from(worst)] += 1;
        }
        let pixels: u64 = histogram.iter().sum();
        let channels = (pixels * 3) as f64;
        let max = (0..=255u8).rev().find(|&e| histogram[usize::from(e)] > 0)?;
        // The smallest e with at least 99.9 % of pixels at or below it.
        let mut below = 0u64;
        let p999 = (0..=255u8)
            .find(|&e| {
                below += histogram[usize::from(e)];
                below * 1000 >= pixels * 999
            })
            .unwrap_or(max);
        let over = |e: usize| histogram[e + 1..].iter().sum::<u64>() as f64 / pixels as f64;
        let mse = sum_sq as f64 / channels;
        Some(ImageError {
            max,
            p999,
            mean: sum as f64 / channels,
            psnr_db: (mse > 0.0).then(|| 10.0 * (255.0f64 * 255.0 / mse).log10()),
            over_1: over(1),
            over_2: over(2),
        })
    }

    /// Whether the image meets the promise of `tier` (docs/accuracy.md): `fast` at most 2/255
    /// on 99.9 % of pixels, `draft` a PSNR of 40 dB; `precise` promises the fast tier's bound
    /// too (it differs from f64 by f32 rounding).
    pub fn meets(&self, tier: Precision) -> bool {
        match tier {
            Precision::Precise | Precision::Fast => self.over_2 <= 1e-3,
            Precision::Draft => self.psnr_db.is_none_or(|p| p >= 40.0),
        }
    }
}

/// One scene under one variant.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct VariantResult {
    /// [`Variant::name`].
    pub variant: String,
    /// Median frame time per timing configuration (in [`TradeEffort::configs`] order), ms.
    pub frame_ms: Vec<f64>,
    /// Against the precise image at the first configuration's size.
    pub vs_precise: ImageError,
    /// Against the f64 reference render at the reference size.
    pub vs_reference: ImageError,
}

/// The scene groups of the plot.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Group {
    /// The fragment shader samples a texture.
    Textured,
    /// Otherwise, a stage reads `gl_LightSource`.
    Lighting,
    /// The rest.
    Simple,
}

impl Group {
    /// All groups, in the plot's order.
    pub const ALL: [Group; 3] = [Group::Lighting, Group::Textured, Group::Simple];

    /// The group's name.
    pub fn name(self) -> &'static str {
        match self {
            Group::Textured => "textured",
            Group::Lighting => "lighting",
            Group::Simple => "simple",
        }
    }

    /// The group of `scene`, from its shader sources.
    pub fn of(scene: &TutorialScene) -> Result<Group, String> {
        let read = |p: &std::path::Path| {
            std::fs::read_to_string(p).map_err(|e| format!("{}: {e}", p.display()))
        };
        let vs = read(&scene.vertex_shader)?;
        let fs = read(&scene.fragment_shader)?;
        Ok(if fs.contains("texture") {
            Group::Textured
        } else if vs.contains("gl_LightSource") || fs.contains("gl_LightSource") {
            Group::Lighting
        } else {
            Group::Simple
        })
    }
}

/// One scene's row.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct SceneTrade {
    /// Scene name.
    pub scene: String,
    /// Its group.
    pub group: Group,
    /// Per variant, in [`variants`] order.
    pub variants: Vec<VariantResult>,
}

/// How much work the measurement does.
#[derive(Clone, Debug)]
pub struct TradeEffort {
    /// Where frames are timed; the first also gives the images compared with precise.
    pub configs: Vec<TimingConfig>,
    /// Timed frames per variant and configuration.
    pub frames: usize,
    /// The f64 reference's framebuffer.
    pub reference_size: (u32, u32),
}

fn err(e: impl std::fmt::Display) -> String {
    e.to_string()
}

/// Median frame times of every variant of `scene` under `config` (variants interleaved
/// frame by frame) and, when `images`, each variant's last frame.
fn time_variants(
    renderer: &TesseraGl,
    scene: &TutorialScene,
    variants: &[Variant],
    config: TimingConfig,
    frames: usize,
    images: bool,
) -> Result<(Vec<f64>, Vec<RgbaImage>), String> {
    let (w, h) = config.size;
    let mut p = renderer.prepare(scene, w, h).map_err(err)?;
    let select = |p: &mut crate::tessera_gl::Prepared, v: &Variant| {
        p.set_precision(v.precision);
        p.set_knobs(v.knobs);
    };
    // Warm-up: every variant's kernels compiled, caches touched.
    for v in variants {
        select(&mut p, v);
        renderer.draw_frame(&mut p).map_err(err)?;
    }
    let mut times: Vec<Vec<Duration>> = vec![Vec::new(); variants.len()];
    for _ in 0..frames {
        for (v, t) in variants.iter().zip(&mut times) {
            select(&mut p, v);
            t.push(renderer.draw_frame(&mut p).map_err(err)?);
        }
    }
    let medians = times
        .iter()
        .map(|t| {
            FrameStats::of(t)
                .map(|s| s.median.as_secs_f64() * 1e3)
                .ok_or("no frames timed")
        })
        .collect::<Result<Vec<f64>, _>>()?;
    let mut shots = Vec::new();
    if images {
        for v in variants {
            select(&mut p, v);
            renderer.draw_frame(&mut p).map_err(err)?;
            shots.push(renderer.read_rgba(&p));
        }
    }
    Ok((medians, shots))
}

/// Measures every scene of `set` under every [`variants`] entry; `progress` receives one
/// line per scene.
pub fn measure(
    set: &TutorialSet,
    effort: &TradeEffort,
    mut progress: impl FnMut(&str),
) -> Result<Vec<SceneTrade>, String> {
    let variants = variants();
    let renderers = effort
        .configs
        .iter()
        .map(|c| TesseraGl::new(c.threads).map_err(err))
        .collect::<Result<Vec<_>, _>>()?;
    let small = TesseraGl::new(1).map_err(err)?;
    let mut rows = Vec::new();
    for scene in &set.scenes {
        let mut frame_ms = vec![Vec::new(); variants.len()];
        let mut images = Vec::new();
        for (i, (config, renderer)) in effort.configs.iter().zip(&renderers).enumerate() {
            let (medians, shots) =
                time_variants(renderer, scene, &variants, *config, effort.frames, i == 0)?;
            for (f, m) in frame_ms.iter_mut().zip(medians) {
                f.push(m);
            }
            if i == 0 {
                images = shots;
            }
        }

        let (rw, rh) = effort.reference_size;
        let draw_small = |v: &Variant, reference: bool| -> Result<RgbaImage, String> {
            let mut p = small.prepare(scene, rw, rh).map_err(err)?;
            p.set_precision(v.precision);
            p.set_knobs(v.knobs);
            p.set_reference_shading(reference);
            small.draw_frame(&mut p).map_err(err)?;
            Ok(small.read_rgba(&p))
        };
        let reference = draw_small(&variants[0], true)?;
        let mut results = Vec::new();
        for (i, v) in variants.iter().enumerate() {
            let vs_precise = match (images.get(i), images.first()) {
                (Some(a), Some(b)) => ImageError::of(a, b).ok_or("image sizes differ")?,
                _ => return Err("no images at the first timing configuration".into()),
            };
            let vs_reference =
                ImageError::of(&draw_small(v, false)?, &reference).ok_or("image sizes differ")?;
            results.push(VariantResult {
                variant: v.name.clone(),
                frame_ms: std::mem::take(&mut frame_ms[i]),
                vs_precise,
                vs_reference,
            });
        }
        let base = results
            .first()
            .map(|r| r.frame_ms.clone())
            .unwrap_or_default();
        let line: Vec<String> = results
            .iter()
            .map(|r| {
                let speedups: Vec<String> = base
                    .iter()
                    .zip(&r.frame_ms)
                    .map(|(b, t)| format!("{:.2}x", b / t))
                    .collect();
                format!(
                    "{} {} (vs f64 max {} p99.9 {} psnr {})",
                    r.variant,
                    speedups.join("/"),
                    r.vs_reference.max,
                    r.vs_reference.p999,
                    psnr(r.vs_reference.psnr_db)
                )
            })
            .collect();
        progress(&format!("{}: {}", scene.name, line.join("; ")));
        rows.push(SceneTrade {
            scene: scene.name.clone(),
            group: Group::of(scene)?,
            variants: results,
        });
    }
    Ok(rows)
}

/// A PSNR for tables: `inf` for identical images.
pub fn psnr(db: Option<f64>) -> String {
    match db {
        Some(d) => format!("{d:.1}"),
        None => "inf".into(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn image(pixels: &[[u8; 4]]) -> RgbaImage {
        RgbaImage {
            width: pixels.len() as u32,
            height: 1,
            data: pixels.iter().flatten().copied().collect(),
        }
    }

    #[test]
    fn error_statistics_of_known_differences() {
        // 1000 pixels: 997 equal, one off by 1 (red), one by 2 (green), one by 10 (blue).
        let want = image(&[[100, 100, 100, 255]; 1000]);
        let mut g = vec![[100, 100, 100, 255]; 1000];
        g[0][0] = 101;
        g[1][1] = 102;
        g[2][2] = 90;
        // Alpha is not counted.
        g[3][3] = 0;
        let e = ImageError::of(&image(&g), &want).unwrap();
        assert_eq!(e.max, 10);
        // 998 of 1000 pixels (99.8 %) are within 1, 999 (99.9 %) within 2.
        assert_eq!(e.p999, 2);
        assert_eq!(e.over_1, 2.0 / 1000.0);
        assert_eq!(e.over_2, 1.0 / 1000.0);
        assert!((e.mean - 13.0 / 3000.0).abs() < 1e-12);
        let mse = (1.0 + 4.0 + 100.0) / 3000.0;
        let want_psnr = 10.0 * (65025.0f64 / mse).log10();
        assert!((e.psnr_db.unwrap() - want_psnr).abs() < 1e-9);
        assert!(e.meets(Precision::Fast));
        assert!(e.meets(Precision::Draft));
    }

    #[test]
    fn identical_images_have_no_psnr_and_sizes_must_match() {
        let a = image(&[[1, 2, 3, 4], [5, 6, 7, 8]]);
        let e = ImageError::of(&a, &a).unwrap();
        assert_eq!((e.max, e.p999, e.psnr_db), (0, 0, None));
        assert!(ImageError::of(&a, &image(&[[1, 2, 3, 4]])).is_none());
    }

    #[test]
    fn the_promises() {
        // 2 of 1000 pixels off by 3: over the fast tier's 0.1 %.
        let want = image(&[[0, 0, 0, 255]; 1000]);
        let mut g = vec![[0, 0, 0, 255]; 1000];
        g[0][0] = 3;
        g[1][0] = 3;
        let e = ImageError::of(&image(&g), &want).unwrap();
        assert!(!e.meets(Precision::Fast));
        // Every channel off by 3: PSNR 38.6 dB, under the draft tier's 40.
        let e =
            ImageError::of(&image(&[[3, 3, 3, 255]; 10]), &image(&[[0, 0, 0, 255]; 10])).unwrap();
        assert!(!e.meets(Precision::Draft));
    }

    #[test]
    fn variants_start_with_precise_and_list_every_knob_and_tier() {
        let v = variants();
        assert_eq!(v[0].name, "precise");
        assert!(v[0].is_tier());
        assert_eq!(v.len(), 1 + Knobs::NAMES.len() + Precision::ALL.len() - 1);
        for &n in Knobs::NAMES {
            let k = v.iter().find(|x| x.name == n).unwrap();
            assert_eq!(k.run_args(), ["--knobs", n]);
        }
        assert_eq!(v.last().unwrap().run_args(), ["--precision", "draft"]);
    }
}
