//! The error of every GLSL 1.20 float built-in (sections 8.1-8.4) per precision tier: each
//! function is compiled from GLSL (`r = f(a, b, c)` in a vertex shader, the inputs as
//! attributes so nothing folds), run through the JIT's vertex kernel over dense samples of
//! its domain, and compared per component with the same formula evaluated in f64 on the same
//! (f32) inputs. The special inputs (zeros, denormals, extremes, infinities, NaN, the
//! undefined cases) are run the same way and listed with the f64/C value and what the GLSL
//! 1.20 specification says.
//!
//! ulp = one unit in the last place of f32 at the magnitude of the exact result; functions
//! whose exact result can cancel to zero (dot, cross, mod, mix, ...) measure the ulp at the
//! magnitude of their largest term instead (`Scale::Terms`), which is what f32 arithmetic can
//! be held to.

use std::f64::consts::PI;

use tessera_glsl::{compile, link, LinkOptions, Program, Stage};
use tessera_jit::{Jit, JitOptions, Precision};

/// The tiers whose generated code differs (`draft` compiles as `fast`).
pub const MATH_TIERS: [Precision; 2] = [Precision::Precise, Precision::Fast];
use tessera_raster::abi::{KernelEnv, ThreadCtx, VertexBatch, LANES};
use tessera_raster::fpenv::FtzGuard;
use tessera_testkit::Rng;

/// Inputs of one evaluation: up to three vec4 attributes.
pub type Args = [[f32; 4]; 3];

/// How one argument's components are drawn.
#[derive(Clone, Copy, Debug)]
pub enum Range {
    /// Unused (0).
    None,
    /// Uniform on `[lo, hi]`.
    Uniform(f64, f64),
    /// Log-uniform on `[lo, hi]`, `lo > 0`.
    Log(f64, f64),
    /// Log-uniform magnitude on `[lo, hi]`, either sign.
    SignedLog(f64, f64),
}

impl Range {
    fn draw(self, rng: &mut Rng) -> f32 {
        match self {
            Range::None => 0.0,
            Range::Uniform(lo, hi) => uniform(rng, lo, hi),
            Range::Log(lo, hi) => log_uniform(rng, lo, hi),
            Range::SignedLog(lo, hi) => signed_log(rng, lo, hi),
        }
    }
}

/// How a function's error is scaled into ulp.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Scale {
    /// ulp of the exact result.
    Result,
    /// ulp of the largest term of the computation (given by the function's `terms`).
    Terms,
}

/// One built-in under test.
pub struct Builtin {
    /// Name as in the specification.
    pub name: &'static str,
    /// The GLSL expression producing a vec4 from `a`, `b`, `c` (vec4 attributes).
    pub glsl: &'static str,
    /// The domain, for the table.
    pub domain: &'static str,
    /// How each argument is sampled (all four components alike).
    pub ranges: [Range; 3],
    /// The exact (f64) result components; unused components may be anything finite.
    pub exact: fn(&Args) -> [f64; 4],
    /// How many result components are meaningful.
    pub comps: usize,
    /// The magnitude of the largest term per component (for [`Scale::Terms`]).
    pub terms: Option<fn(&Args) -> [f64; 4]>,
    /// The accuracy the GLSL ES 3.0 / Vulkan precision tables require (GLSL 1.20 states none).
    pub required: &'static str,
    /// Special inputs for this function: a label and the arguments.
    pub specials: Vec<(&'static str, Args)>,
}

/// The errors of one function under one tier.
#[derive(Clone, Debug, Default, serde::Serialize, serde::Deserialize)]
pub struct Errors {
    /// Samples compared (components).
    pub samples: usize,
    /// Largest absolute error.
    pub max_abs: f64,
    /// Mean absolute error.
    pub mean_abs: f64,
    /// Largest error in ulp.
    pub max_ulp: f64,
    /// Mean error in ulp.
    pub mean_ulp: f64,
    /// Components where the result was NaN or infinite but the exact value is finite.
    pub non_finite: usize,
    /// The inputs of the largest ulp error, for the report.
    pub worst: String,
}

/// One row of the special-value table: the label, the f64 value and each tier's result.
#[derive(Clone, Debug, serde::Serialize, serde::Deserialize)]
pub struct Special {
    /// Function name.
    pub function: String,
    /// The input, as written in the table.
    pub input: String,
    /// The f64 (C libm) value of the first component.
    pub exact: f64,
    /// The result per tier, in [`MATH_TIERS`] order.
    pub got: Vec<f32>,
}

/// One ulp of f32 at magnitude `m`.
pub fn ulp(m: f64) -> f64 {
    let a = m.abs().max(f32::MIN_POSITIVE as f64);
    2f64.powi(a.log2().floor() as i32 - 23)
}

fn uniform(rng: &mut Rng, lo: f64, hi: f64) -> f32 {
    (lo + (hi - lo) * ((rng.next_u64() >> 11) as f64 / (1u64 << 53) as f64)) as f32
}

fn log_uniform(rng: &mut Rng, lo: f64, hi: f64) -> f32 {
    (uniform(rng, lo.ln(), hi.ln()) as f64).exp() as f32
}

fn signed_log(rng: &mut Rng, lo: f64, hi: f64) -> f32 {
    let m = log_uniform(rng, lo, hi);
    if rng.next_u64() & 1 == 0 {
        m
    } else {
        -m
    }
}

fn d(x: f32) -> f64 {
    x as f64
}

/// Componentwise f64 map of argument `a`.
fn map1(a: &Args, f: fn(f64) -> f64) -> [f64; 4] {
    a[0].map(|x| f(d(x)))
}

fn map2(a: &Args, f: fn(f64, f64) -> f64) -> [f64; 4] {
    [0, 1, 2, 3].map(|i| f(d(a[0][i]), d(a[1][i])))
}

fn map3(a: &Args, f: fn(f64, f64, f64) -> f64) -> [f64; 4] {
    [0, 1, 2, 3].map(|i| f(d(a[0][i]), d(a[1][i]), d(a[2][i])))
}

fn dot3(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

fn xyz(v: [f32; 4]) -> [f64; 3] {
    [d(v[0]), d(v[1]), d(v[2])]
}

fn normalized(v: [f64; 3]) -> [f64; 3] {
    let l = dot3(v, v).sqrt();
    [v[0] / l, v[1] / l, v[2] / l]
}

fn splat(x: f32) -> [f32; 4] {
    [x; 4]
}

fn one(x: f32) -> Args {
    [splat(x), [0.0; 4], [0.0; 4]]
}

fn two(x: f32, y: f32) -> Args {
    [splat(x), splat(y), [0.0; 4]]
}

/// The standard special inputs of a unary function.
fn unary_specials() -> Vec<(&'static str, Args)> {
    vec![
        ("+0", one(0.0)),
        ("-0", one(-0.0)),
        ("1e-40 (denormal)", one(1e-40)),
        ("1e-38", one(1e-38)),
        ("1e38", one(1e38)),
        ("-1e38", one(-1e38)),
        ("+Inf", one(f32::INFINITY)),
        ("-Inf", one(f32::NEG_INFINITY)),
        ("NaN", one(f32::NAN)),
    ]
}

fn with(
    mut v: Vec<(&'static str, Args)>,
    extra: &[(&'static str, Args)],
) -> Vec<(&'static str, Args)> {
    v.extend_from_slice(extra);
    v
}

const EXP_REQ: &str = "(3 + 2\\|x\\|) ulp";
const LOG_REQ: &str = "3 ulp outside [0.5, 2], abs 2^-21 inside";
const TRIG_REQ: &str = "abs 2^-11 on [-pi, pi]";
const INV_TRIG_REQ: &str = "4096 ulp";
const EXACT: &str = "exact (correctly rounded)";
const INHERITED: &str = "inherited from its formula";

/// The fields most entries of [`builtins`] share: four meaningful components, ulp of the
/// result, no special inputs.
const BASE: Builtin = Builtin {
    name: "",
    glsl: "",
    domain: "",
    ranges: [Range::None; 3],
    exact: |_| [0.0; 4],
    comps: 4,
    terms: None,
    required: "",
    specials: Vec::new(),
};

/// Every float built-in of GLSL 1.20 sections 8.1-8.4 with its domain and f64 formula.
pub fn builtins() -> Vec<Builtin> {
    let n_specials = unary_specials;
    vec![
        Builtin {
            name: "radians",
            glsl: "radians(a)",
            domain: "[-1e4, 1e4]",
            ranges: [Range::Uniform(-1e4, 1e4), Range::None, Range::None],
            exact: |a| map1(a, |x| x * PI / 180.0),
            required: INHERITED,
            specials: n_specials(),
            ..BASE
        },
        Builtin {
            name: "degrees",
            glsl: "degrees(a)",
            domain: "[-100, 100]",
            ranges: [Range::Uniform(-100.0, 100.0), Range::None, Range::None],
            exact: |a| map1(a, |x| x * 180.0 / PI),
            required: INHERITED,
            specials: n_specials(),
            ..BASE
        },
        Builtin {
            name: "sin",
            glsl: "sin(a)",
            domain: "[-pi, pi]",
            ranges: [Range::Uniform(-PI, PI), Range::None, Range::None],
            exact: |a| map1(a, f64::sin),
            terms: Some(|a| a[0].map(|x| d(x).abs().clamp(1e-30, 1.0))),
            required: TRIG_REQ,
            specials: with(
                n_specials(),
                &[
                    ("1e4", one(1e4)),
                    ("1e6", one(1e6)),
                    ("1e10", one(1e10)),
                    ("1e30", one(1e30)),
                ],
            ),
            ..BASE
        },
        Builtin {
            name: "sin (large)",
            glsl: "sin(a)",
            domain: "[-1e4, 1e4]",
            ranges: [Range::Uniform(-1e4, 1e4), Range::None, Range::None],
            exact: |a| map1(a, f64::sin),
            terms: Some(|_| [1.0; 4]),
            required: "(outside the required range)",
            ..BASE
        },
        Builtin {
            name: "cos",
            glsl: "cos(a)",
            domain: "[-pi, pi]",
            ranges: [Range::Uniform(-PI, PI), Range::None, Range::None],
            exact: |a| map1(a, f64::cos),
            terms: Some(|_| [1.0; 4]),
            required: TRIG_REQ,
            specials: with(n_specials(), &[("1e6", one(1e6)), ("1e30", one(1e30))]),
            ..BASE
        },
        Builtin {
            name: "tan",
            glsl: "tan(a)",
            domain: "[-1.5, 1.5]",
            ranges: [Range::Uniform(-1.5, 1.5), Range::None, Range::None],
            exact: |a| map1(a, f64::tan),
            required: "inherited from sin / cos",
            specials: with(n_specials(), &[("pi/2", one(std::f32::consts::FRAC_PI_2))]),
            ..BASE
        },
        Builtin {
            name: "asin",
            glsl: "asin(a)",
            domain: "[-1, 1]",
            ranges: [Range::Uniform(-1.0, 1.0), Range::None, Range::None],
            exact: |a| map1(a, f64::asin),
            required: INV_TRIG_REQ,
            specials: with(
                n_specials(),
                &[("1", one(1.0)), ("2 (undefined)", one(2.0))],
            ),
            ..BASE
        },
        Builtin {
            name: "acos",
            glsl: "acos(a)",
            domain: "[-1, 1]",
            ranges: [Range::Uniform(-1.0, 1.0), Range::None, Range::None],
            exact: |a| map1(a, f64::acos),
            required: INV_TRIG_REQ,
            specials: with(
                n_specials(),
                &[("-1", one(-1.0)), ("2 (undefined)", one(2.0))],
            ),
            ..BASE
        },
        Builtin {
            name: "atan",
            glsl: "atan(a)",
            domain: "\\|x\\| in [1e-4, 1e4], log-uniform",
            ranges: [Range::SignedLog(1e-4, 1e4), Range::None, Range::None],
            exact: |a| map1(a, f64::atan),
            required: INV_TRIG_REQ,
            specials: n_specials(),
            ..BASE
        },
        Builtin {
            name: "atan(y, x)",
            glsl: "atan(a, b)",
            domain: "y, x in [-100, 100]",
            ranges: [
                Range::Uniform(-100.0, 100.0),
                Range::Uniform(-100.0, 100.0),
                Range::None,
            ],
            exact: |a| map2(a, f64::atan2),
            required: INV_TRIG_REQ,
            specials: vec![
                ("(0, 0) (undefined)", two(0.0, 0.0)),
                ("(0, -1)", two(0.0, -1.0)),
                ("(-0, -1)", two(-0.0, -1.0)),
                ("(1, 0)", two(1.0, 0.0)),
                ("(1e38, 1e-38)", two(1e38, 1e-38)),
                ("(Inf, Inf)", two(f32::INFINITY, f32::INFINITY)),
            ],
            ..BASE
        },
        Builtin {
            name: "pow",
            glsl: "pow(a, b)",
            domain: "x in [1e-3, 1e3] log-uniform, y in [-8, 8]",
            ranges: [
                Range::Log(1e-3, 1e3),
                Range::Uniform(-8.0, 8.0),
                Range::None,
            ],
            exact: |a| map2(a, f64::powf),
            required: "inherited from exp2(y log2 x)",
            specials: vec![
                ("(0, 0) (undefined)", two(0.0, 0.0)),
                ("(0, 2)", two(0.0, 2.0)),
                ("(0, -1) (undefined)", two(0.0, -1.0)),
                ("(-1, 2) (undefined)", two(-1.0, 2.0)),
                ("(-2, 0.5) (undefined)", two(-2.0, 0.5)),
                ("(1, NaN)", two(1.0, f32::NAN)),
                ("(2, 128)", two(2.0, 128.0)),
                ("(0.5, 128)", two(0.5, 128.0)),
                ("(10, 40) (overflow)", two(10.0, 40.0)),
            ],
            ..BASE
        },
        Builtin {
            name: "exp",
            glsl: "exp(a)",
            domain: "[-87, 88]",
            ranges: [Range::Uniform(-87.0, 88.0), Range::None, Range::None],
            exact: |a| map1(a, f64::exp),
            required: EXP_REQ,
            specials: with(
                n_specials(),
                &[
                    ("89 (overflow)", one(89.0)),
                    ("-104 (underflow)", one(-104.0)),
                ],
            ),
            ..BASE
        },
        Builtin {
            name: "log",
            glsl: "log(a)",
            domain: "[1e-30, 1e30], log-uniform",
            ranges: [Range::Log(1e-30, 1e30), Range::None, Range::None],
            exact: |a| map1(a, f64::ln),
            terms: Some(|a| a[0].map(|x| d(x).ln().abs().max(0.5))),
            required: LOG_REQ,
            specials: with(n_specials(), &[("-1 (undefined)", one(-1.0))]),
            ..BASE
        },
        Builtin {
            name: "exp2",
            glsl: "exp2(a)",
            domain: "[-126, 127]",
            ranges: [Range::Uniform(-126.0, 127.0), Range::None, Range::None],
            exact: |a| map1(a, f64::exp2),
            required: EXP_REQ,
            specials: with(
                n_specials(),
                &[
                    ("128 (overflow)", one(128.0)),
                    ("-150 (underflow)", one(-150.0)),
                ],
            ),
            ..BASE
        },
        Builtin {
            name: "log2",
            glsl: "log2(a)",
            domain: "[1e-30, 1e30], log-uniform",
            ranges: [Range::Log(1e-30, 1e30), Range::None, Range::None],
            exact: |a| map1(a, f64::log2),
            terms: Some(|a| a[0].map(|x| d(x).log2().abs().max(0.5))),
            required: LOG_REQ,
            specials: with(n_specials(), &[("-1 (undefined)", one(-1.0))]),
            ..BASE
        },
        Builtin {
            name: "sqrt",
            glsl: "sqrt(a)",
            domain: "[1e-30, 1e30], log-uniform",
            ranges: [Range::Log(1e-30, 1e30), Range::None, Range::None],
            exact: |a| map1(a, f64::sqrt),
            required: "inherited from 1 / inversesqrt",
            specials: with(n_specials(), &[("-1 (undefined)", one(-1.0))]),
            ..BASE
        },
        Builtin {
            name: "inversesqrt",
            glsl: "inversesqrt(a)",
            domain: "[1e-30, 1e30], log-uniform",
            ranges: [Range::Log(1e-30, 1e30), Range::None, Range::None],
            exact: |a| map1(a, |x| 1.0 / x.sqrt()),
            required: "2 ulp",
            specials: with(n_specials(), &[("-1 (undefined)", one(-1.0))]),
            ..BASE
        },
        Builtin {
            name: "x / y (operator)",
            glsl: "a / b",
            domain: "x in [-100, 100], \\|y\\| in [1e-3, 1e3] log-uniform",
            ranges: [
                Range::Uniform(-100.0, 100.0),
                Range::SignedLog(1e-3, 1e3),
                Range::None,
            ],
            exact: |a| map2(a, |x, y| x / y),
            required: "2.5 ulp",
            specials: vec![
                ("(1, 0)", two(1.0, 0.0)),
                ("(1, -0)", two(1.0, -0.0)),
                ("(0, 0) (undefined)", two(0.0, 0.0)),
                ("(1, Inf)", two(1.0, f32::INFINITY)),
                ("(-1, Inf)", two(-1.0, f32::INFINITY)),
                ("(1e38, 1e-3) (overflow)", two(1e38, 1e-3)),
                ("(1, 1e-40) (denormal)", two(1.0, 1e-40)),
            ],
            ..BASE
        },
        Builtin {
            name: "abs",
            glsl: "abs(a)",
            domain: "[-1e4, 1e4]",
            ranges: [Range::Uniform(-1e4, 1e4), Range::None, Range::None],
            exact: |a| map1(a, f64::abs),
            required: EXACT,
            specials: n_specials(),
            ..BASE
        },
        Builtin {
            name: "sign",
            glsl: "sign(a)",
            domain: "[-1e4, 1e4]",
            ranges: [Range::Uniform(-1e4, 1e4), Range::None, Range::None],
            exact: |a| {
                map1(a, |x| {
                    if x > 0.0 {
                        1.0
                    } else if x < 0.0 {
                        -1.0
                    } else {
                        0.0
                    }
                })
            },
            required: EXACT,
            specials: n_specials(),
            ..BASE
        },
        Builtin {
            name: "floor",
            glsl: "floor(a)",
            domain: "[-1e4, 1e4]",
            ranges: [Range::Uniform(-1e4, 1e4), Range::None, Range::None],
            exact: |a| map1(a, f64::floor),
            terms: Some(|a| a[0].map(|x| d(x).abs().max(1.0))),
            required: EXACT,
            specials: n_specials(),
            ..BASE
        },
        Builtin {
            name: "ceil",
            glsl: "ceil(a)",
            domain: "[-1e4, 1e4]",
            ranges: [Range::Uniform(-1e4, 1e4), Range::None, Range::None],
            exact: |a| map1(a, f64::ceil),
            terms: Some(|a| a[0].map(|x| d(x).abs().max(1.0))),
            required: EXACT,
            specials: n_specials(),
            ..BASE
        },
        Builtin {
            name: "fract",
            glsl: "fract(a)",
            domain: "[-1e4, 1e4]",
            ranges: [Range::Uniform(-1e4, 1e4), Range::None, Range::None],
            exact: |a| map1(a, |x| x - x.floor()),
            terms: Some(|a| a[0].map(|x| d(x).abs().max(1.0))),
            required: INHERITED,
            specials: n_specials(),
            ..BASE
        },
        Builtin {
            name: "mod",
            glsl: "mod(a, b)",
            domain: "x in [-100, 100], y in [0.1, 10]",
            ranges: [
                Range::Uniform(-100.0, 100.0),
                Range::Uniform(0.1, 10.0),
                Range::None,
            ],
            exact: |a| map2(a, |x, y| x - y * (x / y).floor()),
            terms: Some(|a| a[0].map(|x| d(x).abs().max(1.0))),
            required: "inherited from x - y floor(x / y)",
            specials: vec![
                ("(1, 0) (undefined)", two(1.0, 0.0)),
                ("(-1, 3)", two(-1.0, 3.0)),
                ("(1e38, 3)", two(1e38, 3.0)),
            ],
            ..BASE
        },
        Builtin {
            name: "min",
            glsl: "min(a, b)",
            domain: "[-1e4, 1e4]",
            ranges: [
                Range::Uniform(-1e4, 1e4),
                Range::Uniform(-1e4, 1e4),
                Range::None,
            ],
            exact: |a| map2(a, f64::min),
            required: EXACT,
            specials: vec![
                ("(NaN, 1)", two(f32::NAN, 1.0)),
                ("(1, NaN)", two(1.0, f32::NAN)),
            ],
            ..BASE
        },
        Builtin {
            name: "max",
            glsl: "max(a, b)",
            domain: "[-1e4, 1e4]",
            ranges: [
                Range::Uniform(-1e4, 1e4),
                Range::Uniform(-1e4, 1e4),
                Range::None,
            ],
            exact: |a| map2(a, f64::max),
            required: EXACT,
            specials: vec![
                ("(NaN, 1)", two(f32::NAN, 1.0)),
                ("(1, NaN)", two(1.0, f32::NAN)),
            ],
            ..BASE
        },
        Builtin {
            name: "clamp",
            glsl: "clamp(a, b, b + c)",
            domain: "x in [-100, 100], lo in [-50, 50], hi = lo + [0, 50]",
            ranges: [
                Range::Uniform(-100.0, 100.0),
                Range::Uniform(-50.0, 50.0),
                Range::Uniform(0.0, 50.0),
            ],
            exact: |a| {
                [0, 1, 2, 3].map(|i| {
                    let hi = (a[1][i] + a[2][i]) as f64;
                    d(a[0][i]).max(d(a[1][i])).min(hi)
                })
            },
            required: EXACT,
            specials: vec![(
                "lo > hi (undefined): clamp(0, 1, 1 - 2)",
                [splat(0.0), splat(1.0), splat(-2.0)],
            )],
            ..BASE
        },
        Builtin {
            name: "mix",
            glsl: "mix(a, b, c)",
            domain: "x, y in [-100, 100], a in [0, 1]",
            ranges: [
                Range::Uniform(-100.0, 100.0),
                Range::Uniform(-100.0, 100.0),
                Range::Uniform(0.0, 1.0),
            ],
            exact: |a| map3(a, |x, y, t| x * (1.0 - t) + y * t),
            terms: Some(|a| [0, 1, 2, 3].map(|i| d(a[0][i]).abs().max(d(a[1][i]).abs()))),
            required: "inherited from x (1 - a) + y a",
            specials: vec![(
                "(1e38, -1e38, 0.5)",
                [splat(1e38), splat(-1e38), splat(0.5)],
            )],
            ..BASE
        },
        Builtin {
            name: "step",
            glsl: "step(a, b)",
            domain: "[-10, 10]",
            ranges: [
                Range::Uniform(-10.0, 10.0),
                Range::Uniform(-10.0, 10.0),
                Range::None,
            ],
            exact: |a| map2(a, |e, x| if x < e { 0.0 } else { 1.0 }),
            required: EXACT,
            specials: vec![
                ("(0, -0)", two(0.0, -0.0)),
                ("(0, NaN)", two(0.0, f32::NAN)),
            ],
            ..BASE
        },
        Builtin {
            name: "smoothstep",
            glsl: "smoothstep(a, a + b, c)",
            domain: "e0 in [-10, 10], e1 = e0 + [0.01, 10], x in [-20, 20]",
            ranges: [
                Range::Uniform(-10.0, 10.0),
                Range::Uniform(0.01, 10.0),
                Range::Uniform(-20.0, 20.0),
            ],
            exact: |a| {
                [0, 1, 2, 3].map(|i| {
                    let e0 = d(a[0][i]);
                    let e1 = (a[0][i] + a[1][i]) as f64;
                    let t = ((d(a[2][i]) - e0) / (e1 - e0)).clamp(0.0, 1.0);
                    t * t * (3.0 - 2.0 * t)
                })
            },
            terms: Some(|_| [1.0; 4]),
            required: INHERITED,
            specials: vec![
                (
                    "e0 = e1 = 0, x = 0 (undefined)",
                    [splat(0.0), splat(0.0), splat(0.0)],
                ),
                (
                    "e0 = 1, e1 = 0.2, x = 0.5 (e0 > e1, the tutorial's toon)",
                    [splat(1.0), splat(-0.8), splat(0.5)],
                ),
            ],
            ..BASE
        },
        Builtin {
            name: "length",
            glsl: "vec4(length(a.xyz))",
            domain: "components in [-100, 100]",
            ranges: [Range::Uniform(-100.0, 100.0), Range::None, Range::None],
            exact: |a| [dot3(xyz(a[0]), xyz(a[0])).sqrt(); 4],
            comps: 1,
            required: "inherited from sqrt(dot(x, x))",
            specials: vec![
                ("0 vector", one(0.0)),
                ("(1e20, 1e20, 1e20) (overflow)", one(1e20)),
                ("(1e-20, ...) (underflow)", one(1e-20)),
            ],
            ..BASE
        },
        Builtin {
            name: "distance",
            glsl: "vec4(distance(a.xyz, b.xyz))",
            domain: "components in [-100, 100]",
            ranges: [
                Range::Uniform(-100.0, 100.0),
                Range::Uniform(-100.0, 100.0),
                Range::None,
            ],
            exact: |a| {
                let (p, q) = (xyz(a[0]), xyz(a[1]));
                let v = [p[0] - q[0], p[1] - q[1], p[2] - q[2]];
                [dot3(v, v).sqrt(); 4]
            },
            comps: 1,
            terms: Some(|a| {
                [xyz(a[0])
                    .iter()
                    .chain(&xyz(a[1]))
                    .fold(1.0f64, |m, x| m.max(x.abs())); 4]
            }),
            required: "inherited from length(p0 - p1)",
            specials: vec![("same point", two(3.0, 3.0))],
        },
        Builtin {
            name: "dot",
            glsl: "vec4(dot(a, b))",
            domain: "vec4 components in [-100, 100]",
            ranges: [
                Range::Uniform(-100.0, 100.0),
                Range::Uniform(-100.0, 100.0),
                Range::None,
            ],
            exact: |a| [(0..4).map(|i| d(a[0][i]) * d(a[1][i])).sum(); 4],
            comps: 1,
            terms: Some(|a| {
                [(0..4)
                    .map(|i| (d(a[0][i]) * d(a[1][i])).abs())
                    .fold(0.0, f64::max); 4]
            }),
            required: "inherited from x0 y0 + x1 y1 + ...",
            specials: vec![("(1e20 vector) . itself (overflow)", two(1e20, 1e20))],
        },
        Builtin {
            name: "cross",
            glsl: "vec4(cross(a.xyz, b.xyz), 0.0)",
            domain: "components in [-100, 100]",
            ranges: [
                Range::Uniform(-100.0, 100.0),
                Range::Uniform(-100.0, 100.0),
                Range::None,
            ],
            exact: |a| {
                let (x, y) = (xyz(a[0]), xyz(a[1]));
                [
                    x[1] * y[2] - y[1] * x[2],
                    x[2] * y[0] - y[2] * x[0],
                    x[0] * y[1] - y[0] * x[1],
                    0.0,
                ]
            },
            comps: 3,
            terms: Some(|a| {
                let (x, y) = (xyz(a[0]), xyz(a[1]));
                let m = |p: f64, q: f64| p.abs().max(q.abs());
                [
                    m(x[1] * y[2], y[1] * x[2]),
                    m(x[2] * y[0], y[2] * x[0]),
                    m(x[0] * y[1], y[0] * x[1]),
                    1.0,
                ]
            }),
            required: "inherited from its formula",
            specials: vec![("parallel vectors", two(2.0, 2.0))],
        },
        Builtin {
            name: "normalize",
            glsl: "vec4(normalize(a.xyz), 0.0)",
            domain: "components in [-100, 100]",
            ranges: [Range::Uniform(-100.0, 100.0), Range::None, Range::None],
            exact: |a| {
                let n = normalized(xyz(a[0]));
                [n[0], n[1], n[2], 0.0]
            },
            comps: 3,
            terms: Some(|_| [1.0; 4]),
            required: "inherited from x / length(x)",
            specials: vec![
                ("zero vector (undefined)", one(0.0)),
                ("(1e-30, ...) tiny", one(1e-30)),
                ("(1e30, ...) huge", one(1e30)),
            ],
        },
        Builtin {
            name: "faceforward",
            glsl: "vec4(faceforward(a.xyz, b.xyz, c.xyz), 0.0)",
            domain: "components in [-10, 10]",
            ranges: [
                Range::Uniform(-10.0, 10.0),
                Range::Uniform(-10.0, 10.0),
                Range::Uniform(-10.0, 10.0),
            ],
            exact: |a| {
                let (n, i, nref) = (xyz(a[0]), xyz(a[1]), xyz(a[2]));
                let s = if dot3(nref, i) < 0.0 { 1.0 } else { -1.0 };
                [s * n[0], s * n[1], s * n[2], 0.0]
            },
            comps: 3,
            required: EXACT,
            ..BASE
        },
        Builtin {
            name: "reflect",
            glsl: "vec4(reflect(a.xyz, normalize(b.xyz)), 0.0)",
            domain: "I in [-10, 10]^3, N normalised",
            ranges: [
                Range::Uniform(-10.0, 10.0),
                Range::Uniform(-10.0, 10.0),
                Range::None,
            ],
            exact: |a| {
                let (i, n) = (xyz(a[0]), normalized(xyz(a[1])));
                let k = 2.0 * dot3(n, i);
                [i[0] - k * n[0], i[1] - k * n[1], i[2] - k * n[2], 0.0]
            },
            comps: 3,
            terms: Some(|a| [xyz(a[0]).iter().fold(1.0f64, |m, x| m.max(x.abs())) * 3.0; 4]),
            required: "inherited from I - 2 dot(N, I) N",
            ..BASE
        },
        Builtin {
            name: "refract",
            glsl: "vec4(refract(normalize(a.xyz), normalize(b.xyz), c.x), 0.0)",
            domain: "I, N normalised, eta in [0.5, 2]",
            ranges: [
                Range::Uniform(-10.0, 10.0),
                Range::Uniform(-10.0, 10.0),
                Range::Uniform(0.5, 2.0),
            ],
            exact: |a| {
                let (i, n, eta) = (normalized(xyz(a[0])), normalized(xyz(a[1])), d(a[2][0]));
                let dn = dot3(n, i);
                let k = 1.0 - eta * eta * (1.0 - dn * dn);
                if k < 0.0 {
                    [0.0; 4]
                } else {
                    let f = eta * dn + k.sqrt();
                    [
                        eta * i[0] - f * n[0],
                        eta * i[1] - f * n[1],
                        eta * i[2] - f * n[2],
                        0.0,
                    ]
                }
            },
            comps: 3,
            terms: Some(|a| [d(a[2][0]).max(1.0) * 2.0; 4]),
            required: "inherited from its formula",
            ..BASE
        },
    ]
}

/// A compiled measurement program: the vertex output slots of `r.x..r.w` and the input slots
/// of `a`, `b`, `c` (`None` when the expression does not read it).
type Harness = (Program, [u32; 4], [Option<u32>; 3]);

/// Compiles `r = expr` as a vertex program.
fn program(expr: &str) -> Result<Harness, String> {
    let vs = format!(
        "#version 120\nattribute vec4 a, b, c;\nvarying vec4 r;\n\
         void main() {{ gl_Position = vec4(0.0); r = {expr}; }}\n"
    );
    let fs = "#version 120\nvarying vec4 r;\nvoid main() { gl_FragColor = r; }\n";
    let v = compile(Stage::Vertex, &[&vs]);
    let f = compile(Stage::Fragment, &[fs]);
    for s in [&v, &f] {
        if !s.ok {
            return Err(format!("`{expr}`: {}", s.info_log));
        }
    }
    // Kept whole: a component that is constant (`cross(..), 0.0`) would otherwise move into
    // the fragment stage, and the vertex kernel would not write it.
    let options = LinkOptions {
        keep_per_draw_varyings: true,
        ..LinkOptions::default()
    };
    let p = link(&[&v, &f], &options)?;
    let mut out = [0u32; 4];
    for (k, o) in out.iter_mut().enumerate() {
        let link = p
            .varyings
            .get(k)
            .ok_or_else(|| format!("`{expr}`: r.{k} is not linked"))?;
        *o = link.front;
    }
    let slot = |name: &str| {
        p.attributes
            .iter()
            .find(|a| a.name == name)
            .map(|a| a.first_slot)
    };
    let ins = [slot("a"), slot("b"), slot("c")];
    Ok((p, out, ins))
}

/// Runs the vertex kernel of `program` compiled at `tier` on every sample.
fn run(
    jit: &Jit,
    p: &Program,
    tier: Precision,
    outs: [u32; 4],
    ins: [Option<u32>; 3],
    samples: &[Args],
) -> Result<Vec<[f32; 4]>, String> {
    let c = jit.compile_with(p, tier).map_err(|e| e.to_string())?;
    let block = vec![0.0f32; p.block_words as usize];
    let mut derived = Vec::new();
    c.prepare(&block, &mut derived).map_err(|e| e.to_string())?;
    let (n_in, n_out) = (p.vertex.inputs.len(), p.vertex.outputs.len());
    let groups = samples.len().div_ceil(LANES);
    let mut input = vec![0.0f32; groups * n_in * LANES];
    for (v, args) in samples.iter().enumerate() {
        for (arg, slot) in args.iter().zip(ins) {
            let Some(slot) = slot else { continue };
            for (k, &x) in arg.iter().enumerate() {
                input[(v / LANES) * n_in * LANES + (slot as usize + k) * LANES + v % LANES] = x;
            }
        }
    }
    let mut output = vec![0.0f32; groups * n_out * LANES];
    let batch = VertexBatch {
        inputs: input.as_ptr(),
        outputs: output.as_mut_ptr(),
        count: groups as u32,
        in_stride: (n_in * LANES) as u32,
        out_stride: (n_out * LANES) as u32,
        reserved: 0,
    };
    let env = KernelEnv {
        uniforms: block.as_ptr(),
        derived: derived.as_ptr(),
        samplers: std::ptr::null(),
    };
    let mut tc = ThreadCtx {
        loop_budget: 1 << 40,
        status: 0,
        reserved: 0,
    };
    // Kernels run with FTZ/DAZ, as the rasterizer runs them.
    let _ftz = FtzGuard::new();
    // SAFETY: the batch's buffers hold `groups` groups of the program's slot counts, the
    // uniform block has `block_words` words, `derived` is what `prepare` sized, and the
    // program samples no texture.
    unsafe { (c.vertex)(&env, &mut tc, &batch) };
    Ok((0..samples.len())
        .map(|v| outs.map(|s| output[(v / LANES) * n_out * LANES + s as usize * LANES + v % LANES]))
        .collect())
}

/// One function's measurements: the errors per tier and its special-value rows.
pub struct Measured {
    /// Per tier, in [`MATH_TIERS`] order.
    pub errors: Vec<Errors>,
    /// The special inputs.
    pub specials: Vec<Special>,
}

/// The arguments of one sample, each as its vec4.
fn fmt_args(a: &Args) -> String {
    let v: Vec<String> = a
        .iter()
        .filter(|x| x.iter().any(|&c| c != 0.0))
        .map(|x| format!("{x:?}"))
        .collect();
    v.join(", ")
}

/// Measures `f` over `n` seeded samples under every tier.
pub fn measure(jit: &Jit, f: &Builtin, n: usize, seed: u64) -> Result<Measured, String> {
    let (p, outs, ins) = program(f.glsl)?;
    let mut rng = Rng::new(seed);
    let samples: Vec<Args> = (0..n)
        .map(|_| f.ranges.map(|r| [0; 4].map(|_| r.draw(&mut rng))))
        .collect();
    // The special inputs ride along in the same batch: one compile and one run per tier.
    let batch: Vec<Args> = samples
        .iter()
        .copied()
        .chain(f.specials.iter().map(|s| s.1))
        .collect();
    let mut errors = Vec::new();
    let mut special_results = Vec::new();
    for tier in MATH_TIERS {
        let all = run(jit, &p, tier, outs, ins, &batch)?;
        let (got, special) = all.split_at(samples.len());
        special_results.push(special.to_vec());
        let mut e = Errors::default();
        let (mut sum_abs, mut sum_ulp) = (0.0, 0.0);
        for (args, g) in samples.iter().zip(got) {
            let exact = (f.exact)(args);
            let terms = f.terms.map(|t| t(args));
            for k in 0..f.comps {
                let want = exact[k];
                if !want.is_finite() {
                    continue;
                }
                let have = g[k] as f64;
                e.samples += 1;
                if !have.is_finite() {
                    e.non_finite += 1;
                    continue;
                }
                let abs = (have - want).abs();
                let scale = match terms {
                    Some(t) => t[k],
                    None => want,
                };
                let u = abs / ulp(scale);
                sum_abs += abs;
                sum_ulp += u;
                e.max_abs = e.max_abs.max(abs);
                if u > e.max_ulp {
                    e.max_ulp = u;
                    e.worst = fmt_args(args);
                }
            }
        }
        let counted = (e.samples - e.non_finite).max(1) as f64;
        e.mean_abs = sum_abs / counted;
        e.mean_ulp = sum_ulp / counted;
        errors.push(e);
    }
    let specials = f
        .specials
        .iter()
        .enumerate()
        .map(|(i, (label, a))| Special {
            function: f.name.to_string(),
            input: label.to_string(),
            exact: (f.exact)(a)[0],
            got: special_results.iter().map(|r| r[i][0]).collect(),
        })
        .collect();
    Ok(Measured { errors, specials })
}

/// A JIT for the measurements (no cache: every tier compiles).
pub fn jit() -> Result<Jit, String> {
    Jit::new(JitOptions {
        cache_capacity: 0,
        ..JitOptions::default()
    })
    .map_err(|e| e.to_string())
}
