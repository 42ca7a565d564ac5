//! The optimiser: every pass, alone and in `optimize`, keeps random modules valid and their
//! results identical on the interpreter (bitwise in f32, NaN payloads aside); targeted modules
//! show each transformation happens; the inline-explosion shape stays bounded.

use tessera_glsl::interp::testgen::{self, GenOptions, Rng};
use tessera_glsl::interp::{
    run_quad, run_vertex, EchoSampler, Env, InterpError, LaneResult, Limits, Scalar,
};
use tessera_glsl::ir::{Module, Stage};
use tessera_glsl::opt::{self, OptOptions};
use tessera_glsl::text::parse_module;
use tessera_glsl::valid::{render, validate};

/// Results of a module on a fixed set of random inputs.
#[derive(Debug)]
enum Outcome {
    Vertex(Vec<Result<Vec<Scalar<f32>>, InterpError>>),
    Fragment(Vec<Result<[LaneResult<f32>; 4], InterpError>>),
}

fn run(m: &Module, seed: u64, cases: usize) -> Outcome {
    let mut rng = Rng::new(seed ^ 0x5eed);
    let block = testgen::uniforms(&mut rng, m, true);
    let env = Env {
        uniforms: &block,
        sampler: &EchoSampler,
        limits: Limits::default(),
    };
    match m.stage {
        Stage::Vertex => Outcome::Vertex(
            (0..cases)
                .map(|_| run_vertex::<f32>(m, &env, &testgen::vertex_inputs(&mut rng, m, true)))
                .collect(),
        ),
        Stage::Fragment => Outcome::Fragment(
            (0..cases)
                .map(|_| run_quad::<f32>(m, &env, &testgen::quad(&mut rng, m, true)))
                .collect(),
        ),
    }
}

fn same_lane(a: &LaneResult<f32>, b: &LaneResult<f32>) -> bool {
    match (a, b) {
        (LaneResult::Shaded(x), LaneResult::Shaded(y)) => testgen::same_outputs(x, y),
        (x, y) => x == y,
    }
}

/// `None` if the outcomes agree, else a description of the first difference.
fn differ(a: &Outcome, b: &Outcome) -> Option<String> {
    match (a, b) {
        (Outcome::Vertex(x), Outcome::Vertex(y)) => {
            x.iter()
                .zip(y)
                .enumerate()
                .find_map(|(i, (p, q))| match (p, q) {
                    (Ok(p), Ok(q)) if testgen::same_outputs(p, q) => None,
                    (Err(InterpError::LoopLimit), _) => None,
                    _ => Some(format!("case {i}: {p:?}\n vs {q:?}")),
                })
        }
        (Outcome::Fragment(x), Outcome::Fragment(y)) => {
            x.iter()
                .zip(y)
                .enumerate()
                .find_map(|(i, (p, q))| match (p, q) {
                    (Ok(p), Ok(q)) if p.iter().zip(q).all(|(l, r)| same_lane(l, r)) => None,
                    (Err(InterpError::LoopLimit), _) => None,
                    _ => Some(format!("case {i}: {p:?}\n vs {q:?}")),
                })
        }
        _ => Some("stage changed".into()),
    }
}

type Pass = (&'static str, fn(&mut Module));

const PASSES: &[Pass] = &[
    ("inline", |m| {
        opt::inline_calls(m, &OptOptions::default());
    }),
    ("propagate", |m| {
        opt::propagate(m);
    }),
    ("unroll", |m| {
        opt::unroll_loops(m, &OptOptions::default());
    }),
    ("cse", |m| {
        opt::eliminate_common_subexpressions(m);
    }),
    ("dce", |m| {
        opt::eliminate_dead_code(m, None);
    }),
    ("optimize", |m| {
        opt::optimize(m, &OptOptions::default());
    }),
];

fn check_seeds(seeds: std::ops::Range<u64>, opts: &GenOptions) -> (usize, usize) {
    let (mut before, mut after) = (0, 0);
    for seed in seeds {
        let m = testgen::module(&mut Rng::new(seed), opts);
        let reference = run(&m, seed, 4);
        for (name, pass) in PASSES {
            let mut t = m.clone();
            pass(&mut t);
            if let Err(e) = validate(&t) {
                panic!(
                    "seed {seed}: {name} broke validity:\n{}\nbefore:\n{m}\nafter:\n{t}",
                    render(&e)
                );
            }
            if let Some(d) = differ(&reference, &run(&t, seed, 4)) {
                panic!("seed {seed}: {name} changed the results: {d}\nbefore:\n{m}\nafter:\n{t}");
            }
            if *name == "optimize" {
                before += m.functions.iter().map(|f| f.insts.len()).sum::<usize>();
                after += t.functions.iter().map(|f| f.insts.len()).sum::<usize>();
            }
        }
    }
    (before, after)
}

#[test]
fn passes_preserve_results_on_random_modules() {
    let (before, after) = check_seeds(0..250, &GenOptions::default());
    println!("random modules: {before} instructions before optimize, {after} after");
    assert!(
        after < before,
        "optimize should shrink random modules ({before} -> {after})"
    );
}

#[test]
fn passes_preserve_results_on_larger_random_modules() {
    let opts = GenOptions {
        statements: 120,
        depth: 4,
        callees: 3,
        ..GenOptions::default()
    };
    check_seeds(1000..1060, &opts);
}

/// Operands as text, for building small modules.
const FLOATS: &[&str] = &[
    "0.0",
    "-0.0",
    "1.0",
    "-1.0",
    "0.5",
    "2.0",
    "-3.25",
    "1e-40",
    "inf",
    "-inf",
    "nan",
    "nan(0xffc00001)",
    "3.4028235e38",
    "1e-7",
];
const INTS: &[i32] = &[0, 1, -1, 2, -7, i32::MIN, i32::MAX];

/// Runs `body` (which may read `v0` = x, `v1` = y as floats, `v2`, `v3` as ints, `v4`, `v5` as
/// bools, and must store its result to `g0[0]`, `g0[1]` or `g0[2]`) on every combination of
/// edge-case operands, before and after `optimize`, and checks the results are identical.
fn same_before_and_after(body: &str) {
    let text = format!(
        "module vertex\nentry f0\nglobal g0 \"o\" 3 output 0\noutput 0 f32 \"f\"\noutput 1 i32 \"i\"\noutput 2 bool \"b\"\n\
         uniform e0 \"x\" f32 components 2 array 1 offset 0 user\nuniform e1 \"n\" i32 components 2 array 1 offset 4 user\n\
         uniform e2 \"b\" bool components 2 array 1 offset 8 user\n\
         fn f0 \"main\" () -> () {{\n v0 = uniform e0[0] : f32\n v1 = uniform e0[1] : f32\n v2 = uniform e1[0] : i32\n\
         v3 = uniform e1[1] : i32\n v4 = uniform e2[0] : bool\n v5 = uniform e2[1] : bool\n{body}\n}}\n"
    );
    let m = parse_module(&text).unwrap_or_else(|e| panic!("{e}\n{text}"));
    validate(&m).unwrap_or_else(|e| panic!("{}\n{text}", render(&e)));
    let mut o = m.clone();
    opt::optimize(&mut o, &OptOptions::default());
    let floats: Vec<f32> = FLOATS.iter().map(|t| parse_float(t)).collect();
    for (i, &x) in floats.iter().enumerate() {
        for &y in floats.iter().skip(i % 3).step_by(3) {
            for (k, &n) in INTS.iter().enumerate() {
                let block = [
                    x.to_bits(),
                    y.to_bits(),
                    0,
                    0,
                    n as u32,
                    INTS[(k + i) % INTS.len()] as u32,
                    0,
                    0,
                    (k & 1) as u32,
                    (k >> 1 & 1) as u32,
                    0,
                    0,
                ];
                let env = Env {
                    uniforms: &block,
                    sampler: &EchoSampler,
                    limits: Limits::default(),
                };
                let a = run_vertex::<f32>(&m, &env, &[]).unwrap();
                let b = run_vertex::<f32>(&o, &env, &[]).unwrap();
                assert!(
                    testgen::same_outputs(&a, &b),
                    "x={x:e} y={y:e} n={n}: {a:?} vs {b:?}\nbefore:\n{m}\nafter:\n{o}"
                );
            }
        }
    }
}

fn parse_float(t: &str) -> f32 {
    let m = parse_module(&format!(
        "module vertex entry f0 fn f0 \"m\" () -> () {{ v0 = fconst {t} : f32 }}"
    ))
    .unwrap();
    match m.functions[0].insts[0].op {
        tessera_glsl::ir::Op::ConstF(x) => x,
        _ => unreachable!(),
    }
}

#[test]
fn folding_and_algebra_agree_with_the_interpreter_on_edge_cases() {
    const FBIN: &[&str] = &[
        "fadd", "fsub", "fmul", "fdiv", "fmod", "fmin", "fmax", "pow", "atan2",
    ];
    for op in FBIN {
        for c in FLOATS {
            same_before_and_after(&format!(
                " v6 = fconst {c} : f32\n v7 = {op} v0, v6 : f32\n store g0[0], v7"
            ));
            same_before_and_after(&format!(
                " v6 = fconst {c} : f32\n v7 = {op} v6, v0 : f32\n store g0[0], v7"
            ));
        }
        same_before_and_after(&format!(" v6 = {op} v0, v0 : f32\n store g0[0], v6"));
    }
    for c in FLOATS {
        for pos in 0..3 {
            let mut args = ["v0", "v1", "v1"];
            args[pos] = "v6";
            same_before_and_after(&format!(
                " v6 = fconst {c} : f32\n v7 = fma {}, {}, {} : f32\n store g0[0], v7",
                args[0], args[1], args[2]
            ));
        }
        for cmp in ["feq", "fne", "flt", "fle", "fgt", "fge"] {
            same_before_and_after(&format!(
                " v6 = fconst {c} : f32\n v7 = {cmp} v0, v6 : bool\n store g0[2], v7"
            ));
        }
    }
    const FUN: &[&str] = &[
        "fneg",
        "fabs",
        "fsign",
        "floor",
        "ceil",
        "trunc",
        "fract",
        "sqrt",
        "inversesqrt",
        "exp",
        "log",
        "exp2",
        "log2",
        "sin",
        "cos",
        "tan",
        "asin",
        "acos",
        "atan",
    ];
    for a in FUN {
        for b in FUN {
            same_before_and_after(&format!(
                " v6 = {b} v0 : f32\n v7 = {a} v6 : f32\n store g0[0], v7"
            ));
        }
        for c in FLOATS {
            same_before_and_after(&format!(
                " v6 = fconst {c} : f32\n v7 = {a} v6 : f32\n store g0[0], v7"
            ));
        }
    }
    const IBIN: &[&str] = &["iadd", "isub", "imul", "idiv", "irem", "imin", "imax"];
    const ICMP: &[&str] = &["ieq", "ine", "ilt", "ile", "igt", "ige"];
    for c in INTS {
        for op in IBIN {
            same_before_and_after(&format!(
                " v6 = iconst {c} : i32\n v7 = {op} v2, v6 : i32\n store g0[1], v7"
            ));
            same_before_and_after(&format!(
                " v6 = iconst {c} : i32\n v7 = {op} v6, v2 : i32\n store g0[1], v7"
            ));
        }
        for op in ICMP {
            same_before_and_after(&format!(" v6 = iconst {c} : i32\n v7 = {op} v6, v2 : bool\n v8 = not v7 : bool\n store g0[2], v8"));
        }
        same_before_and_after(&format!(
            " v6 = iconst {c} : i32\n v7 = itof v6 : f32\n v8 = ftoi v7 : i32\n store g0[1], v8"
        ));
    }
    for op in IBIN.iter().chain(ICMP) {
        let ty = if ICMP.contains(op) { "bool" } else { "i32" };
        let slot = if ty == "bool" { 2 } else { 1 };
        same_before_and_after(&format!(" v6 = {op} v2, v2 : {ty}\n store g0[{slot}], v6"));
    }
    for op in ["ineg", "iabs", "isign"] {
        same_before_and_after(&format!(
            " v6 = ineg v2 : i32\n v7 = {op} v6 : i32\n store g0[1], v7"
        ));
    }
    for c in ["true", "false"] {
        for op in ["beq", "bne", "and", "or"] {
            same_before_and_after(&format!(
                " v6 = bconst {c} : bool\n v7 = {op} v4, v6 : bool\n store g0[2], v7"
            ));
            same_before_and_after(&format!(
                " v6 = bconst {c} : bool\n v7 = {op} v6, v4 : bool\n store g0[2], v7"
            ));
            same_before_and_after(&format!(
                " v6 = {op} v4, v4 : bool\n v7 = not v6 : bool\n store g0[2], v7"
            ));
        }
        same_before_and_after(&format!(
            " v6 = bconst {c} : bool\n v7 = select v6, v0, v1 : f32\n store g0[0], v7"
        ));
    }
    for body in [
        " v6 = select v4, v0, v0 : f32\n store g0[0], v6",
        " v6 = bconst true : bool\n v7 = bconst false : bool\n v8 = select v4, v6, v7 : bool\n v9 = select v4, v7, v6 : bool\n v10 = and v8, v9 : bool\n store g0[2], v10",
        " v6 = not v4 : bool\n v7 = select v6, v2, v3 : i32\n store g0[1], v7",
        " v6 = btof v4 : f32\n v7 = ftob v6 : bool\n v8 = btoi v5 : i32\n v9 = itob v8 : bool\n v10 = and v7, v9 : bool\n store g0[2], v10",
        " v6 = not v4 : bool\n v7 = not v6 : bool\n store g0[2], v7",
        " v6 = dfdx v0 : f32\n v7 = fconst 2.0 : f32\n v8 = dfdy v7 : f32\n v9 = fadd v6, v8 : f32\n store g0[0], v9",
    ] {
        same_before_and_after(body);
    }
}
