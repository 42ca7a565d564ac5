//! `tessera-bench accuracy`: measures what each precision tier costs and buys and writes
//! `docs/accuracy.md` (with `docs/accuracy.json` and the plot `docs/accuracy.png`):
//!
//! 1. [`builtins`]: max and mean error, in ulp and absolute, of every float built-in per tier
//!    over dense samples of its domain against f64, and the special inputs;
//! 2. [`trade`]: frame time and image error of the 17 tutorial scenes per knob and per tier,
//!    against the precise image and an f64 reference render;
//! 3. piglit's generated GLSL 1.10/1.20 tests (`generated_tests/spec/glsl-1.{10,20}`, 1452 +
//!    930 `.shader_test` files) run by `tessera run --precision T` (or `--knobs K`): pass
//!    counts per knob and tier.

pub mod builtins;
pub mod trade;

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use plotters::prelude::*;
use serde::{Deserialize, Serialize};
use tessera_engine::{Knobs, Precision};

use crate::compare::suite::{collect, piglit_dir, run_tessera_with};
use crate::scene::TutorialSet;
use builtins::{Errors, Special, MATH_TIERS};
use trade::{psnr, Group, SceneTrade, TimingConfig, TradeEffort};

/// One built-in's row.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct BuiltinRow {
    /// Function name.
    pub name: String,
    /// The sampled domain.
    pub domain: String,
    /// The later Khronos bound.
    pub required: String,
    /// Per tier, in [`MATH_TIERS`] order.
    pub errors: Vec<Errors>,
}

/// Pass counts of one tier or knob on piglit's generated tests.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct PiglitCount {
    /// The [`trade::Variant`]'s name.
    pub variant: String,
    /// Tests passed, tests run and the run's wall time in seconds, or why the run failed.
    pub result: Result<(usize, usize, f64), String>,
}

/// Everything one run measured.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Accuracy {
    /// When and where.
    pub machine: String,
    /// UTC time of the run.
    pub date: String,
    /// Samples per function.
    pub samples: usize,
    /// The function table.
    pub builtins: Vec<BuiltinRow>,
    /// The special inputs.
    pub specials: Vec<Special>,
    /// The scenes (empty with `--no-trade`).
    pub trade: Vec<SceneTrade>,
    /// The trade's frame count and reference size.
    pub trade_setup: String,
    /// Where the trade's frames were timed, in [`trade::VariantResult::frame_ms`] order.
    pub trade_configs: Vec<TimingConfig>,
    /// Piglit pass counts per variant (empty with `--no-piglit`).
    pub piglit: Vec<PiglitCount>,
}

/// What to run.
#[derive(Clone, Debug)]
pub struct Options {
    /// Samples per function.
    pub samples: usize,
    /// The scenes' trade, with this effort.
    pub trade: Option<TradeEffort>,
    /// The piglit counts.
    pub piglit: bool,
    /// The tutorial scene set.
    pub tutorial: PathBuf,
}

/// Runs the measurements; `progress` gets a line per step.
pub fn run(
    opts: &Options,
    machine: String,
    date: String,
    mut progress: impl FnMut(&str),
) -> Result<Accuracy, String> {
    let jit = builtins::jit()?;
    let mut rows = Vec::new();
    let mut specials = Vec::new();
    for (i, f) in builtins::builtins().iter().enumerate() {
        let m = builtins::measure(&jit, f, opts.samples, 0x5eed + i as u64)?;
        let line: Vec<String> = MATH_TIERS
            .iter()
            .zip(&m.errors)
            .map(|(t, e)| format!("{t} max {:.2} ulp", e.max_ulp))
            .collect();
        progress(&format!("{}: {}", f.name, line.join(", ")));
        rows.push(BuiltinRow {
            name: f.name.to_string(),
            domain: f.domain.to_string(),
            required: f.required.to_string(),
            errors: m.errors,
        });
        specials.extend(m.specials);
    }
    let (trade, trade_setup, trade_configs) = match &opts.trade {
        Some(effort) => {
            let set = TutorialSet::load(&opts.tutorial).map_err(|e| e.to_string())?;
            let rows = trade::measure(&set, effort, &mut progress)?;
            let setup = format!(
                "Frame times are medians of {} frames per variant, the variants interleaved \
                 frame by frame in one context per scene and configuration; the images compared \
                 with precise are {}x{}, the f64 reference and its comparisons {}x{}",
                effort.frames,
                effort.configs.first().map_or(0, |c| c.size.0),
                effort.configs.first().map_or(0, |c| c.size.1),
                effort.reference_size.0,
                effort.reference_size.1
            );
            (rows, setup, effort.configs.clone())
        }
        None => (Vec::new(), String::new(), Vec::new()),
    };
    let mut piglit = Vec::new();
    if opts.piglit {
        let files = generated_tests();
        for v in trade::variants() {
            let result = if files.is_empty() {
                Err(format!(
                    "no tests under {}: apt-get install -y piglit",
                    piglit_dir().display()
                ))
            } else {
                let args = v.run_args();
                let args: Vec<&str> = args.iter().map(String::as_str).collect();
                run_tessera_with(&files, 2, &args).map(|r| (r.passed, r.total, r.seconds))
            };
            progress(&format!("piglit generated tests, {}: {result:?}", v.name));
            piglit.push(PiglitCount {
                variant: v.name,
                result,
            });
        }
    }
    Ok(Accuracy {
        machine,
        date,
        samples: opts.samples,
        builtins: rows,
        specials,
        trade,
        trade_setup,
        trade_configs,
        piglit,
    })
}

/// The `.shader_test` files of piglit's generated GLSL 1.10 and 1.20 tests.
fn generated_tests() -> Vec<PathBuf> {
    let mut files = Vec::new();
    for v in ["glsl-1.10", "glsl-1.20"] {
        collect(
            &piglit_dir().join("generated_tests/spec").join(v),
            &mut files,
        );
    }
    files.sort();
    files
}

fn g(x: f64) -> String {
    if x == 0.0 {
        "0".into()
    } else if (1e-3..1e5).contains(&x.abs()) {
        format!("{x:.3}")
    } else {
        format!("{x:.2e}")
    }
}

fn value(x: f64) -> String {
    if x.is_nan() {
        "NaN".into()
    } else if x.is_infinite() {
        if x > 0.0 { "+Inf" } else { "-Inf" }.into()
    } else if x == 0.0 {
        if x.is_sign_negative() { "-0" } else { "0" }.into()
    } else {
        format!("{x:.7e}")
    }
}

const TIERS_TEXT: &str = "\
| tier | what it does |
|---|---|
| `precise` (default) | Remez polynomials of degree 4-6 after exact Cody-Waite reductions (`jit/src/math`), `inversesqrt` as `1 / sqrtps`, every `a * b + c` rounded twice as written (bit-exact with the reference interpreter's f32), C's special values |
| `fast` | degree 1-3 fits on the same reductions (`coeffs::fast`, same Remez fit), `exp`/`log` through `exp2`/`log2`, a two-part pi/2, `inversesqrt` (so `normalize`) as a bit-trick seed plus two Newton steps, `a * b + c` contracted into one `fma`, no special-value fix-ups in `exp2`/`log2` |

Both tiers run with flush-to-zero and denormals-are-zero (the rasterizer sets MXCSR around every
kernel), so a denormal input reads as 0 and a denormal result is 0 in both. Select a tier with
`ContextOptions::precision`, `Context::set_precision`, `Context::set_program_precision`,
`tessera run|render|check --precision fast|draft`, or `precision = \"fast\"` in a scene file;
it is part of the JIT's cache key (`draft` compiles as `fast`).

The yardstick: GLSL 1.20 states no error bounds. The *required* column gives the bounds Khronos
later wrote down for single precision (the precision table of GLSL.std.450 in the Vulkan
specification, as in GLSL ES 3.0), which the `precise` tier meets everywhere.
";

const KNOBS_TEXT: &str = "\
| knob | what it does | bound against the precise pipeline |
|---|---|---|
| `fast_math` | the `fast` math of the table below | per built-in, in the function table |
| `fixed_filter` | complete 2D unorm8 textures whose wrap modes never read the border (REPEAT, CLAMP_TO_EDGE, MIRRORED_REPEAT) filtered as llvmpipe filters them: coordinates rounded to 1/256 texel, 8-bit weights, each lerp rounded to a byte in 16-bit lanes, one conversion to float (`jit/src/sample/filter/fixed.rs`, `docs/knobs/fixed_filter.md`) | per channel: bilinear 1 + 2 * 255/512 = 1.996/255, with a mip lerp 2.994/255, NEAREST exact; measured max 1.40/255, mean 0.15/255 over 528,000 random bilinear channels |
| `integer_color` | colour into RGBA8 buffers in integer SIMD on the whole-block path: the conversion `trunc(clamp(c) * 255 + 1/2)` in f32, and blending (every GL 2.0 factor and equation) in unorm8 with exact 16-bit products, saturating sums and one rounded division by 255 (`raster/src/blend.rs`, `docs/raster.md`) | conversion: one step above GL's only where `c * 255` lies within half an ulp below `k + 1/2`; blending within 2/255 of GL's formula in exact arithmetic (measured over 2.88 M random channels: 92.8 % exact, 7.2 % at 1/255, 0.003 % at 2/255) |
| `coarse_shading` | one fragment call per 2x2 pixels (variable-rate shading) for opaque draws of programs `tessera_glsl::coarse` finds eligible (no `discard`, `gl_FragDepth`, derivatives or `gl_FragCoord.xy`) whose kernels pay for it (at least 48 CLIF instructions per fragment, or a texture lookup) and whose implicit-LOD lookups read textures without mipmaps; coverage, depth and stencil stay per pixel (`raster/src/tile.rs`, `docs/raster.md`) | every input is taken at the coarse pixel's centre, half a pixel from the pixel's own in x and y: a colour affine in screen space is off by at most `(abs(dc/dx) + abs(dc/dy)) / 2`; texture and lighting edges inside a coarse pixel are smeared (the error tables below) |

The tutorial scenes do not blend, so `integer_color` is the conversion alone there (under 2 % on every scene, table below);
it is kept for blended draws, where the whole-block unorm8 path makes a full-screen `SRC_ALPHA, ONE_MINUS_SRC_ALPHA`
fill 5.0x faster and a blended spot-light fill 3.3x (`cargo run --release -p tessera-raster --example raster_profile --
integer 1 40`). Affine in place of perspective-correct interpolation was measured and not built: its error is at most
`R (sqrt(r) - 1) / (sqrt(r) + 1)` for a varying of range `R` over a primitive whose vertices' `1/w` differ by the ratio
`r`, and its ceiling (every division and multiply of the interpolation removed, wrong images) is 4-12 % on the
pixel-lit scenes and 0 % on `hello`, while removing the division alone buys 0.3-1.9 % (`docs/raster.md`).
";

/// Writes the Markdown report.
pub fn markdown(a: &Accuracy, command: &str) -> String {
    let mut s = String::new();
    let tiers: Vec<&str> = MATH_TIERS.iter().map(|t| t.name()).collect();
    let _ = writeln!(s, "# Accuracy of the precision tiers\n");
    let _ = writeln!(
        s,
        "Generated by `{command}` on {} ({}); {} samples per function. Do not edit by hand.\n",
        a.date, a.machine, a.samples
    );
    let _ = writeln!(s, "## The tiers\n");
    let _ = writeln!(
        s,
        "A tier is a promise about the image against the f64 reference render; it turns on \
         the approximations (knobs, `tessera_engine::Knobs`) that keep it. Each knob can also \
         be set alone (`ContextOptions::knobs`, `Context::set_knobs`, `tessera run|render \
         --knobs a,b`), which is how the trade below measures them one at a time.\n"
    );
    let _ = writeln!(
        s,
        "| tier | promise against the f64 reference render | knobs |\n|---|---|---|"
    );
    for t in Precision::ALL {
        let promise = match t {
            Precision::Precise => {
                "spec-exact: the reference interpreter's f32 results, bit for bit"
            }
            Precision::Fast => "at most 2/255 on at least 99.9 % of pixels",
            Precision::Draft => "a PSNR of at least 40 dB",
        };
        let _ = writeln!(s, "| `{t}` | {promise} | {} |", tier_knobs(t));
    }
    let _ = writeln!(s, "\nThe knobs:\n\n{KNOBS_TEXT}");
    let _ = writeln!(s, "The math of the two code tiers:\n\n{TIERS_TEXT}");
    let _ = writeln!(s, "## Error of every float built-in, per tier\n");
    let _ = writeln!(
        s,
        "Each function is compiled from GLSL and run through the JIT's vertex kernel on the \
         sampled inputs (as f32); the exact value is the same formula in f64 on the same \
         inputs. ulp: one unit in the last place of f32 at the magnitude of the exact result, \
         or for functions whose result can cancel (dot, cross, mod, mix, fract, distance, \
         reflect, refract, floor/ceil, sin and log near their zeros) at the magnitude of their \
         largest term, which is what f32 arithmetic can be held to. \"non-finite\" counts \
         results that were NaN or infinite where the exact value is finite.\n"
    );
    let mut head = String::from("| function | domain | required |");
    let mut rule = String::from("|---|---|---|");
    for t in &tiers {
        let _ = write!(
            head,
            " {t} max abs | {t} mean abs | {t} max ulp | {t} mean ulp |"
        );
        rule.push_str("---|---|---|---|");
    }
    let _ = writeln!(s, "{head}\n{rule}");
    for r in &a.builtins {
        let mut line = format!("| {} | {} | {} |", r.name, r.domain, r.required);
        for e in &r.errors {
            let nf = if e.non_finite > 0 {
                format!(" ({} non-finite)", e.non_finite)
            } else {
                String::new()
            };
            let _ = write!(
                line,
                " {} | {} | {}{nf} | {} |",
                g(e.max_abs),
                g(e.mean_abs),
                g(e.max_ulp),
                g(e.mean_ulp)
            );
        }
        let _ = writeln!(s, "{line}");
    }
    let _ = writeln!(
        s,
        "\nThe inputs of the largest ulp error per function and tier are in `docs/accuracy.json` \
         (`worst`).\n"
    );
    let _ = writeln!(s, "## Special inputs\n");
    let _ = writeln!(
        s,
        "The first component of each function at the inputs GLSL leaves open or that sit at the \
         edges of f32. \"undefined\" marks inputs where GLSL 1.20 (section 8) leaves the result \
         undefined; everywhere else the exact column is what the specification's formula gives. \
         Denormal inputs read as 0 (DAZ) in both tiers.\n"
    );
    let mut head = String::from("| function | input | exact (f64, C libm) |");
    let mut rule = String::from("|---|---|---|");
    for t in &tiers {
        let _ = write!(head, " {t} |");
        rule.push_str("---|");
    }
    let _ = writeln!(s, "{head} GLSL 1.20 |\n{rule}---|");
    for sp in &a.specials {
        let mut line = format!("| {} | {} | {} |", sp.function, sp.input, value(sp.exact));
        for v in &sp.got {
            let _ = write!(line, " {} |", value(*v as f64));
        }
        let spec = if sp.input.contains("undefined") {
            "undefined"
        } else {
            "defined"
        };
        let _ = writeln!(s, "{line} {spec} |");
    }
    if !a.trade.is_empty() {
        trade_section(&mut s, a);
    }
    if !a.piglit.is_empty() {
        let _ = writeln!(
            s,
            "\n## Piglit's generated built-in tests per knob and tier\n"
        );
        let _ = writeln!(
            s,
            "`tessera run --precision T` (a tier) or `tessera run --knobs K` (one knob on the \
             precise tier) over `generated_tests/spec/glsl-1.10` and `glsl-1.20` (every \
             `.shader_test`: the built-in function tests with piglit's own tolerances, plus \
             interpolation, variable indexing, uniform initialisers and outerProduct). \
             llvmpipe passes all of them.\n"
        );
        let _ = writeln!(
            s,
            "| tier or knob | passed | of | wall time (2 jobs) |\n|---|---|---|---|"
        );
        for p in &a.piglit {
            match &p.result {
                Ok((passed, total, secs)) => {
                    let _ = writeln!(s, "| {} | {passed} | {total} | {secs:.2} s |", p.variant);
                }
                Err(e) => {
                    let _ = writeln!(s, "| {} | not run: {e} | | |", p.variant);
                }
            }
        }
    }
    s
}

fn geomean(v: impl IntoIterator<Item = f64>) -> Option<f64> {
    let (mut sum, mut n) = (0.0, 0usize);
    for x in v {
        sum += x.ln();
        n += 1;
    }
    (n > 0).then(|| (sum / n as f64).exp())
}

/// The speed-up of variant `v` over precise (variant 0) on `row` at configuration `c`.
fn speedup(row: &SceneTrade, v: usize, c: usize) -> Option<f64> {
    let base = row.variants.first()?.frame_ms.get(c)?;
    let t = row.variants.get(v)?.frame_ms.get(c)?;
    Some(base / t)
}

fn percent(f: f64) -> String {
    if f == 0.0 {
        "0".into()
    } else {
        format!("{:.3} %", f * 100.0)
    }
}

fn trade_section(s: &mut String, a: &Accuracy) {
    let variants = trade::variants();
    let names: Vec<&str> = variants.iter().map(|v| v.name.as_str()).collect();
    let configs: Vec<String> = a.trade_configs.iter().map(TimingConfig::label).collect();
    let _ = writeln!(s, "\n## The trade on the tutorial scenes\n");
    let _ = writeln!(
        s,
        "One point per knob (alone, on the precise tier) and per tier. {}. Image errors are \
         over the R, G and B channels in 1/255 steps; a pixel's error is its largest channel \
         difference: max and p99.9 (the error 99.9 % of pixels stay within) are pixel errors, \
         mean is the mean channel difference, PSNR is over all channels (inf: identical), and \
         \"> 1\" and \"> 2\" are the fractions of pixels whose error exceeds 1/255 and 2/255. \
         \"f64\" is the scene drawn with reference shading (the program on the reference \
         interpreter in f64, the rest of the pipeline precise). The plot is \
         `docs/accuracy.png`.\n",
        a.trade_setup
    );

    let _ = writeln!(s, "### Summary\n");
    let mut head = String::from("| tier or knob |");
    let mut rule = String::from("|---|");
    for c in &configs {
        let _ = write!(head, " geomean speed-up, {c} |");
        rule.push_str("---|");
    }
    let _ = writeln!(
        s,
        "{head} worst p99.9 vs f64 | lowest PSNR vs f64 | scenes within the fast tier's bound | scenes at 40 dB or more |\n{rule}---|---|---|---|"
    );
    for (vi, v) in variants.iter().enumerate() {
        let mut line = format!("| {} |", v.name);
        for ci in 0..configs.len() {
            let g = geomean(a.trade.iter().filter_map(|r| speedup(r, vi, ci)));
            let _ = write!(line, " {} |", g.map_or("-".into(), |g| format!("{g:.3}x")));
        }
        let errs: Vec<_> = a
            .trade
            .iter()
            .filter_map(|r| r.variants.get(vi).map(|x| x.vs_reference))
            .collect();
        let worst = errs.iter().map(|e| e.p999).max().unwrap_or(0);
        let lowest = errs.iter().filter_map(|e| e.psnr_db).min_by(f64::total_cmp);
        let fast = errs.iter().filter(|e| e.meets(Precision::Fast)).count();
        let draft = errs.iter().filter(|e| e.meets(Precision::Draft)).count();
        let _ = writeln!(
            s,
            "{line} {worst} | {} | {fast} of {} | {draft} of {} |",
            psnr(lowest),
            errs.len(),
            errs.len()
        );
    }
    let _ = writeln!(s);
    for (vi, v) in variants.iter().enumerate().skip(1) {
        if v.is_tier() {
            continue;
        }
        let best = a
            .trade
            .iter()
            .filter_map(|r| speedup(r, vi, 0))
            .fold(0.0f64, f64::max);
        if best < 1.02 {
            let _ = writeln!(
                s,
                "- `{}` buys less than 2 % on every scene at {} (best {best:.3}x).",
                v.name,
                configs.first().map_or("", String::as_str)
            );
        }
    }

    for (ci, c) in configs.iter().enumerate() {
        let _ = writeln!(s, "\n### Speed-up over precise, {c}\n");
        let mut head = String::from("| scene | group | precise ms |");
        let mut rule = String::from("|---|---|---|");
        for n in &names[1..] {
            let _ = write!(head, " {n} |");
            rule.push_str("---|");
        }
        let _ = writeln!(s, "{head}\n{rule}");
        for r in &a.trade {
            let base = r
                .variants
                .first()
                .and_then(|v| v.frame_ms.get(ci))
                .copied()
                .unwrap_or(0.0);
            let mut line = format!("| {} | {} | {base:.2} |", r.scene, r.group.name());
            for vi in 1..names.len() {
                let _ = write!(
                    line,
                    " {} |",
                    speedup(r, vi, ci).map_or("-".into(), |x| format!("{x:.3}x"))
                );
            }
            let _ = writeln!(s, "{line}");
        }
    }

    for (vi, v) in variants.iter().enumerate() {
        let _ = writeln!(s, "\n### Error of `{}`\n", v.name);
        let _ = writeln!(
            s,
            "| scene | vs f64: max | p99.9 | mean | PSNR dB | > 1 | > 2 | vs precise: max | p99.9 | PSNR dB |\n|---|---|---|---|---|---|---|---|---|---|"
        );
        for r in &a.trade {
            let Some(x) = r.variants.get(vi) else {
                continue;
            };
            let (e, p) = (x.vs_reference, x.vs_precise);
            let _ = writeln!(
                s,
                "| {} | {} | {} | {:.4} | {} | {} | {} | {} | {} | {} |",
                r.scene,
                e.max,
                e.p999,
                e.mean,
                psnr(e.psnr_db),
                percent(e.over_1),
                percent(e.over_2),
                p.max,
                p.p999,
                psnr(p.psnr_db)
            );
        }
    }
}

/// The plot's cap on PSNR: identical images and anything above sit on this line.
const PSNR_CAP: f64 = 100.0;

/// Draws the trade: one panel per scene group; in each, one point per knob and tier at its
/// geometric-mean speed-up over precise (first timing configuration) and the lowest PSNR
/// against the f64 reference over the group's scenes.
pub fn plot(a: &Accuracy, path: &Path) -> Result<(), String> {
    crate::compare::report::register_font()?;
    let variants = trade::variants();
    let root = BitMapBackend::new(path, (1200, 480)).into_drawing_area();
    let e = |e: DrawingAreaErrorKind<_>| format!("{}: {e:?}", path.display());
    root.fill(&WHITE).map_err(e)?;
    let panels = root.split_evenly((1, Group::ALL.len()));
    let config = a
        .trade_configs
        .first()
        .map_or(String::new(), TimingConfig::label);
    let points = |group: Group| -> Vec<(String, bool, f64, f64)> {
        let rows: Vec<&SceneTrade> = a.trade.iter().filter(|r| r.group == group).collect();
        variants
            .iter()
            .enumerate()
            .filter_map(|(vi, v)| {
                let x = geomean(rows.iter().filter_map(|r| speedup(r, vi, 0)))?;
                let y = rows
                    .iter()
                    .filter_map(|r| r.variants.get(vi))
                    .map(|x| x.vs_reference.psnr_db.unwrap_or(PSNR_CAP).min(PSNR_CAP))
                    .fold(PSNR_CAP, f64::min);
                Some((v.name.clone(), v.is_tier(), x, y))
            })
            .collect()
    };
    let all: Vec<_> = Group::ALL.iter().flat_map(|&g| points(g)).collect();
    let xmax = all.iter().map(|p| p.2).fold(1.2f64, f64::max) * 1.1;
    let xmin = all.iter().map(|p| p.2).fold(0.9f64, f64::min) * 0.95;
    let ymin = all.iter().map(|p| p.3).fold(35.0f64, f64::min) - 3.0;
    for (panel, &group) in panels.iter().zip(&Group::ALL) {
        let n = a.trade.iter().filter(|r| r.group == group).count();
        let mut chart = ChartBuilder::on(panel)
            .caption(format!("{} ({n} scenes)", group.name()), ("sans-serif", 18))
            .margin(12)
            .x_label_area_size(40)
            .y_label_area_size(50)
            .build_cartesian_2d(xmin..xmax, ymin..PSNR_CAP + 3.0)
            .map_err(e)?;
        chart
            .configure_mesh()
            .x_desc(format!("geomean speed-up over precise ({config})"))
            .y_desc("lowest PSNR vs f64 (dB; 100 = identical)")
            .draw()
            .map_err(e)?;
        // The draft tier's promise.
        chart
            .draw_series(std::iter::once(PathElement::new(
                vec![(xmin, 40.0), (xmax, 40.0)],
                RGBColor(180, 180, 180).stroke_width(1),
            )))
            .map_err(e)?;
        for (name, tier, x, y) in points(group) {
            let c = if tier {
                RGBColor(220, 120, 40)
            } else {
                RGBColor(66, 110, 180)
            };
            chart
                .draw_series(std::iter::once(Circle::new((x, y), 5, c.filled())))
                .map_err(e)?;
            chart
                .draw_series(std::iter::once(Text::new(
                    name,
                    (x, y),
                    ("sans-serif", 13).into_font().color(&BLACK),
                )))
                .map_err(e)?;
        }
    }
    root.present().map_err(e)?;
    Ok(())
}

/// The knobs a tier turns on, for the tier table.
pub fn tier_knobs(tier: Precision) -> String {
    let k = Knobs::of(tier);
    let names: Vec<String> = k.on().map(|n| format!("`{n}`")).collect();
    if names.is_empty() {
        "none".into()
    } else {
        names.join(", ")
    }
}
