//! Accuracy of the precise tier, per function: the JIT's kernels over dense samples against
//! f64 references, and against the reference interpreter (which evaluates the f64 libm
//! function and rounds once) on the first 10,000 samples of each, with the tolerance of each
//! function's yardstick. `--nocapture` prints the table of docs/accuracy.md.
//!
//! Yardstick: the GLSL 1.20 specification gives no error bounds, so these are the later
//! Khronos ones (Vulkan's precision table for GLSL.std.450): exp/exp2 (3 + 2|x|) ulp;
//! log/log2 3 ulp outside [0.5, 2] and absolute 2^-21 inside; pow inherited from
//! exp2(y log2 x); inversesqrt 2 ulp; sqrt inherited from 1/inversesqrt (ours is correctly
//! rounded); sin/cos absolute 2^-11 on [-pi, pi]; tan inherited from sin/cos; asin, acos,
//! atan, atan2 4096 ulp. Each function is also held to a budget close to what it achieves, so
//! a regression shows even while inside the yardstick.

mod common;

use common::*;
use glsl::interp::testgen::Rng;

/// A vertex program computing `out0 = op(in0[, in1])`.
fn program(op: &str, binary: bool) -> glsl::Program {
    let args = if binary { "v0, v1" } else { "v0" };
    let text = format!(
        "module vertex\nentry f0\nglobal g0 \"out\" 1 output 0\ninput 0 f32 \"x\"\ninput 1 f32 \"y\"\noutput 0 f32 \"r\"\n\
         fn f0 \"main\" () -> () {{\n  v0 = input 0 : f32\n  v1 = input 1 : f32\n  v2 = {op} {args} : f32\n  store g0[0], v2\n}}\n"
    );
    let m = glsl::text::parse_module(&text).unwrap_or_else(|e| panic!("{op}: {e:?}"));
    glsl::valid::validate(&m).unwrap_or_else(|e| panic!("{}", glsl::valid::render(&e)));
    program_of(m)
}

/// One ulp of f32 at the magnitude of `r`.
fn ulp(r: f64) -> f64 {
    let a = r.abs().max(f32::MIN_POSITIVE as f64);
    2f64.powi(a.log2().floor() as i32 - 23)
}

struct Case {
    name: &'static str,
    op: &'static str,
    domain: &'static str,
    binary: bool,
    gen: fn(&mut Rng) -> (f32, f32),
    reference: fn(f64, f64) -> f64,
    /// Allowed |error| for one sample (the yardstick), given x, y and the reference.
    yardstick: fn(f64, f64, f64) -> f64,
    /// Our own budget in ulp (or absolute, for sin/cos on [-pi, pi]).
    budget: f64,
    absolute: bool,
}

fn uniform(rng: &mut Rng, lo: f64, hi: f64) -> f64 {
    lo + (hi - lo) * ((rng.next_u64() >> 11) as f64 / (1u64 << 53) as f64)
}

fn log_uniform(rng: &mut Rng, lo: f64, hi: f64) -> f64 {
    uniform(rng, lo.ln(), hi.ln()).exp()
}

fn log2_tol(x: f64, r: f64) -> f64 {
    if (0.5..=2.0).contains(&x) {
        2f64.powi(-21)
    } else {
        3.0 * ulp(r)
    }
}

const N: usize = 1 << 18;

/// `e > t`, counting a NaN error as exceeding.
fn exceeds(e: f64, t: f64) -> bool {
    e.is_nan() || e > t
}

fn cases() -> Vec<Case> {
    use std::f64::consts::PI;
    vec![
        Case {
            name: "exp2",
            op: "exp2",
            domain: "[-126, 127]",
            binary: false,
            gen: |r| (uniform(r, -126.0, 127.0) as f32, 0.0),
            reference: |x, _| x.exp2(),
            yardstick: |x, _, r| (3.0 + 2.0 * x.abs()) * ulp(r),
            budget: 1.5,
            absolute: false,
        },
        Case {
            name: "exp",
            op: "exp",
            domain: "[-87, 88]",
            binary: false,
            gen: |r| (uniform(r, -87.0, 88.0) as f32, 0.0),
            reference: |x, _| x.exp(),
            yardstick: |x, _, r| (3.0 + 2.0 * x.abs()) * ulp(r),
            budget: 1.5,
            absolute: false,
        },
        Case {
            name: "log2",
            op: "log2",
            domain: "[1e-30, 1e30], log-uniform",
            binary: false,
            gen: |r| (log_uniform(r, 1e-30, 1e30) as f32, 0.0),
            reference: |x, _| x.log2(),
            yardstick: |x, _, r| log2_tol(x, r),
            budget: 2.5,
            absolute: false,
        },
        Case {
            name: "log",
            op: "log",
            domain: "[1e-30, 1e30], log-uniform",
            binary: false,
            gen: |r| (log_uniform(r, 1e-30, 1e30) as f32, 0.0),
            reference: |x, _| x.ln(),
            yardstick: |x, _, r| log2_tol(x, r),
            budget: 2.5,
            absolute: false,
        },
        Case {
            name: "pow",
            op: "pow",
            domain: "x in [1e-3, 1e3] log-uniform, y in [-8, 8]",
            binary: true,
            gen: |r| {
                (
                    log_uniform(r, 1e-3, 1e3) as f32,
                    uniform(r, -8.0, 8.0) as f32,
                )
            },
            reference: |x, y| x.powf(y),
            // exp2's bound at p = y log2 x, plus log2's error amplified by y.
            yardstick: |x, y, r| {
                let p = y * x.log2();
                (3.0 + 2.0 * p.abs()) * ulp(r)
                    + r.abs() * std::f64::consts::LN_2 * y.abs() * log2_tol(x, x.log2())
            },
            budget: 96.0,
            absolute: false,
        },
        Case {
            name: "sqrt",
            op: "sqrt",
            domain: "[1e-30, 1e30], log-uniform",
            binary: false,
            gen: |r| (log_uniform(r, 1e-30, 1e30) as f32, 0.0),
            reference: |x, _| x.sqrt(),
            yardstick: |_, _, r| 2.0 * ulp(r),
            budget: 0.5,
            absolute: false,
        },
        Case {
            name: "inversesqrt",
            op: "inversesqrt",
            domain: "[1e-30, 1e30], log-uniform",
            binary: false,
            gen: |r| (log_uniform(r, 1e-30, 1e30) as f32, 0.0),
            reference: |x, _| 1.0 / x.sqrt(),
            yardstick: |_, _, r| 2.0 * ulp(r),
            budget: 1.5,
            absolute: false,
        },
        Case {
            name: "sin",
            op: "sin",
            domain: "[-pi, pi] (absolute)",
            binary: false,
            gen: |r| (uniform(r, -PI, PI) as f32, 0.0),
            reference: |x, _| x.sin(),
            yardstick: |_, _, _| 2f64.powi(-11),
            budget: 1e-7,
            absolute: true,
        },
        Case {
            name: "cos",
            op: "cos",
            domain: "[-pi, pi] (absolute)",
            binary: false,
            gen: |r| (uniform(r, -PI, PI) as f32, 0.0),
            reference: |x, _| x.cos(),
            yardstick: |_, _, _| 2f64.powi(-11),
            budget: 1e-7,
            absolute: true,
        },
        Case {
            name: "sin, large",
            op: "sin",
            domain: "[-1e4, 1e4] (absolute)",
            binary: false,
            gen: |r| (uniform(r, -1e4, 1e4) as f32, 0.0),
            reference: |x, _| x.sin(),
            yardstick: |_, _, _| 2f64.powi(-11),
            budget: 5e-7,
            absolute: true,
        },
        Case {
            name: "tan",
            op: "tan",
            domain: "[-1.5, 1.5]",
            binary: false,
            gen: |r| (uniform(r, -1.5, 1.5) as f32, 0.0),
            reference: |x, _| x.tan(),
            // Inherited from sin/cos: 2^-11 in each, divided.
            yardstick: |x, _, r| 2f64.powi(-11) * (1.0 + r.abs()) / x.cos().abs(),
            budget: 3.5,
            absolute: false,
        },
        Case {
            name: "asin",
            op: "asin",
            domain: "[-1, 1]",
            binary: false,
            gen: |r| (uniform(r, -1.0, 1.0) as f32, 0.0),
            reference: |x, _| x.asin(),
            yardstick: |_, _, r| 4096.0 * ulp(r),
            budget: 2.5,
            absolute: false,
        },
        Case {
            name: "acos",
            op: "acos",
            domain: "[-1, 1]",
            binary: false,
            gen: |r| (uniform(r, -1.0, 1.0) as f32, 0.0),
            reference: |x, _| x.acos(),
            yardstick: |_, _, r| 4096.0 * ulp(r),
            budget: 1.5,
            absolute: false,
        },
        Case {
            name: "atan",
            op: "atan",
            domain: "[-1e4, 1e4], log-uniform magnitude",
            binary: false,
            gen: |r| {
                let s = if r.chance(50) { -1.0 } else { 1.0 };
                ((s * log_uniform(r, 1e-4, 1e4)) as f32, 0.0)
            },
            reference: |x, _| x.atan(),
            yardstick: |_, _, r| 4096.0 * ulp(r),
            budget: 3.0,
            absolute: false,
        },
        Case {
            name: "atan2",
            op: "atan2",
            domain: "y, x in [-100, 100]",
            binary: true,
            gen: |r| {
                (
                    uniform(r, -100.0, 100.0) as f32,
                    uniform(r, -100.0, 100.0) as f32,
                )
            },
            reference: |y, x| y.atan2(x),
            yardstick: |_, _, r| 4096.0 * ulp(r),
            budget: 3.0,
            absolute: false,
        },
    ]
}

#[test]
fn precise_tier_meets_yardsticks_and_matches_interpreter() {
    let jit = jit();
    let sampler = glsl::interp::EchoSampler;
    let mut table = String::from(
        "| function | domain | max abs error | max ulp | mean ulp | yardstick |\n|---|---|---|---|---|---|\n",
    );
    let mut failures = Vec::new();
    for (ci, c) in cases().iter().enumerate() {
        let prog = program(c.op, c.binary);
        let p = jit.compile(&prog).expect("compile");
        let mut rng = Rng::new(0x5eed + ci as u64);
        let verts: Vec<Vec<f32>> = (0..N)
            .map(|_| {
                let (x, y) = (c.gen)(&mut rng);
                vec![x, y]
            })
            .collect();
        let (outs, _) = run_vertex(&p, 2, 1, &[], None, &verts);
        let (mut max_abs, mut max_ulp, mut sum_ulp) = (0f64, 0f64, 0f64);
        for (i, v) in verts.iter().enumerate() {
            let (x, y) = (v[0] as f64, v[1] as f64);
            let r = (c.reference)(x, y);
            let got = outs[i][0] as f64;
            let err = (got - r).abs();
            let u = err / ulp(r);
            max_abs = max_abs.max(err);
            max_ulp = max_ulp.max(u);
            sum_ulp += u;
            let tol = (c.yardstick)(x, y, r);
            if exceeds(err, tol) && failures.len() < 10 {
                failures.push(format!(
                    "{}: x = {x:e}, y = {y:e}: JIT {got:e}, exact {r:e}, error {err:e} > yardstick {tol:e}",
                    c.name
                ));
            }
            let own = if c.absolute {
                c.budget
            } else {
                c.budget * ulp(r)
            };
            if exceeds(err, own) && failures.len() < 10 {
                failures.push(format!(
                    "{}: x = {x:e}, y = {y:e}: JIT {got:e}, exact {r:e}, error {err:e} over budget {own:e}",
                    c.name
                ));
            }
            if i < 10_000 {
                let m = &prog.vertex;
                let interp = interp_vertex(m, &[], &sampler, &[v[0], v[1]]).expect("interpreter");
                let ir = f32::from_bits(interp[0]) as f64;
                let d = (got - ir).abs();
                let allowed = tol + ulp(r);
                if exceeds(d, allowed) && failures.len() < 10 {
                    failures.push(format!(
                        "{}: x = {x:e}, y = {y:e}: JIT {got:e}, interpreter {ir:e}, difference {d:e} > {allowed:e}",
                        c.name
                    ));
                }
            }
        }
        let yard = match c.name {
            "exp2" | "exp" => "(3 + 2\\|x\\|) ulp",
            "log2" | "log" => "3 ulp; abs 2^-21 in [0.5, 2]",
            "pow" => "inherited: exp2(y log2 x)",
            "sqrt" => "inherited: 1/inversesqrt",
            "inversesqrt" => "2 ulp",
            "sin" | "cos" | "sin, large" => "abs 2^-11 on [-pi, pi]",
            "tan" => "inherited: sin/cos",
            _ => "4096 ulp",
        };
        table.push_str(&format!(
            "| {} | {} | {:.2e} | {:.2} | {:.3} | {} |\n",
            c.name,
            c.domain,
            max_abs,
            max_ulp,
            sum_ulp / N as f64,
            yard
        ));
    }
    println!("{N} samples per function\n{table}");
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}
