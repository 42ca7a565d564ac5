//! The differential check of one generated module: the module from `tessera_testkit::irgen`
//! drawn from a [`Rng`], compiled by the JIT and run on it and on the reference interpreter with
//! the same inputs, compared per lane, bit for bit (see `differential.rs` for what is exact).
//! Shared by the differential tests (seeded generators) and the `jit_diff` fuzz target (a
//! generator on the fuzzer's bytes).

use super::*;
use tessera_glsl::ir::*;
use tessera_jit::Jit;
use tessera_raster::abi::Plane;
use tessera_testkit::irgen::{self, GenOptions};
use tessera_testkit::Rng;

/// Flushes a denormal to a zero of the same sign, as the kernels' DAZ mode reads it.
pub fn daz(x: f32) -> f32 {
    if x != 0.0 && x.abs() < f32::MIN_POSITIVE {
        0.0f32.copysign(x)
    } else {
        x
    }
}

/// Replaces approximated operations with exact ones of the same type (see the file docs), and
/// flushes denormal constants (kernels run with FTZ/DAZ; the interpreter keeps denormals).
pub fn exact_only(m: &mut Module, fused: bool) {
    for f in &mut m.functions {
        for inst in &mut f.insts {
            match &mut inst.op {
                Op::ConstF(x) => *x = daz(*x),
                Op::Unary(op, _) => {
                    *op = match *op {
                        UnOp::Exp | UnOp::Sin | UnOp::Asin => UnOp::Floor,
                        UnOp::Log | UnOp::Cos | UnOp::Acos => UnOp::Fract,
                        UnOp::Exp2 | UnOp::Tan => UnOp::Sqrt,
                        UnOp::Log2 | UnOp::Atan => UnOp::Ceil,
                        UnOp::InverseSqrt => UnOp::FAbs,
                        other => other,
                    }
                }
                Op::Binary(op, _, _) => {
                    *op = match *op {
                        BinOp::Pow => BinOp::FMod,
                        BinOp::Atan2 => BinOp::FMax,
                        other => other,
                    }
                }
                Op::Fma(a, b, c) if !fused => {
                    // Without hardware FMA the kernel rounds twice; keep the shape, drop the op.
                    let (a, b, _) = (*a, *b, *c);
                    inst.op = Op::Binary(BinOp::FMul, a, b);
                }
                _ => {}
            }
        }
    }
}

pub fn frag_case(rng: &mut Rng, n_in: usize) -> FragCase {
    // Planes with small dyadic steps so every interpolated value is exact in f32.
    let step = |rng: &mut Rng| (rng.below(17) as f32 - 8.0) * 0.125;
    let plane = |rng: &mut Rng| Plane {
        a: irgen::float(rng, false),
        dx: step(rng),
        dy: step(rng),
    };
    FragCase {
        x: rng.below(64) as i32 * 4,
        y: rng.below(64) as i32 * 2,
        mask: 1 + rng.below(255) as u32,
        front: rng.chance(50),
        planes: (0..n_in).map(|_| plane(rng)).collect(),
        point: [plane(rng), plane(rng)],
    }
}

/// A float's bits with a denormal flushed to a zero of its sign.
fn flush_bits(b: u32) -> u32 {
    daz(f32::from_bits(b)).to_bits()
}

/// [`check_module`] on a fuzz input: the first byte picks the stage (even: fragment), the
/// rest is the generator's tape ([`Rng::from_tape`]); an empty input checks nothing.
pub fn check_fuzz_input(jit: &Jit, data: &[u8], label: &str) -> Result<Checked, String> {
    let Some((&first, tape)) = data.split_first() else {
        return Ok(Checked::default());
    };
    let stage = if first & 1 == 0 {
        Stage::Fragment
    } else {
        Stage::Vertex
    };
    check_module(jit, stage, &mut Rng::from_tape(tape), 2, label)
}

/// The interpreter's results with every denormal float output flushed: what the kernel
/// stores when the value was computed per draw, in the prologue that `prepare` always runs
/// with FTZ/DAZ (so the rerun with denormals kept cannot tell).
fn flush_lanes(expect: &[LaneResult<f32>; 8]) -> [LaneResult<f32>; 8] {
    expect.clone().map(|r| match r {
        LaneResult::Shaded(outs) => LaneResult::Shaded(
            outs.into_iter()
                .map(|s| match s {
                    Scalar::Float(f) => Scalar::Float(daz(f)),
                    other => other,
                })
                .collect(),
        ),
        other => other,
    })
}

/// What [`check_module`] compared.
#[derive(Clone, Copy, Debug, Default)]
pub struct Checked {
    /// Fragment lanes and vertices that matched bit for bit.
    pub lanes: usize,
    /// Those that matched only with denormals enabled in the kernel (a flushed intermediate,
    /// not a miscompile).
    pub flushed: usize,
}

/// Generates one `stage` module from `rng`, runs it on `calls` random blocks (fragment) or
/// `8 * calls` vertices, and compares the JIT with the interpreter; `Err` describes the first
/// difference (or an invalid module, or a failed compile) with the module's IR text.
pub fn check_module(
    jit: &Jit,
    stage: Stage,
    rng: &mut Rng,
    calls: usize,
    label: &str,
) -> Result<Checked, String> {
    // The interpreter fuses `fma` exactly when the kernels do (the host's FMA, the CPU level,
    // `TESSERA_CPU=baseline`), so the comparison stays bit for bit either way.
    let fused = jit.fuses_multiply_add();
    let mut m = irgen::module(
        rng,
        &GenOptions {
            stage: Some(stage),
            ..GenOptions::default()
        },
    );
    exact_only(&mut m, fused);
    if let Err(e) = tessera_glsl::valid::validate(&m) {
        return Err(format!(
            "{label}: generated module invalid: {}\n{m}",
            tessera_glsl::valid::render(&e)
        ));
    }
    check_stage(jit, &program_of(m), stage, rng, calls, label)
}

/// Compiles `prog` and compares its `stage` kernel with the interpreter running that stage's
/// module, on inputs and uniforms drawn from `rng` (as [`check_module`]). The module should
/// be [`exact_only`] for a bit-for-bit comparison.
pub fn check_stage(
    jit: &Jit,
    prog: &tessera_glsl::Program,
    stage: Stage,
    rng: &mut Rng,
    calls: usize,
    label: &str,
) -> Result<Checked, String> {
    let mut checked = Checked::default();
    let m = match stage {
        Stage::Vertex => &prog.vertex,
        Stage::Fragment => &prog.fragment,
    };
    let p = jit
        .compile(prog)
        .map_err(|e| format!("{label}: {e}\n{m}"))?;
    let table = test_table(&p);
    let mut uniforms = irgen::uniforms(rng, m, true);
    for u in &m.uniforms {
        if u.ty == ScalarType::Float {
            let at = u.offset as usize;
            for w in &mut uniforms[at..at + (u.components * u.array_len) as usize] {
                *w = daz(f32::from_bits(*w)).to_bits();
            }
        }
    }
    match stage {
        Stage::Fragment => {
            let sampler = table.for_stage(0);
            for call in 0..calls {
                let case = frag_case(rng, m.inputs.len());
                let Some(expect) = interp_fragment(m, &uniforms, &sampler, &case) else {
                    continue;
                };
                let (quad, status) = run_fragment(&p, &uniforms, Some(&table), &case);
                if status != 0 {
                    return Err(format!("{label}: loop limit\n{m}"));
                }
                let depth = prog.frag_depth_slot;
                if let Err(e) = compare_fragment_depth(&quad, &expect, depth) {
                    // The interpreter keeps denormals; if the kernel agrees once it does
                    // too, or stored a denormal result as zero, the difference is a flushed
                    // value, not a miscompile.
                    let (q2, _) = run_fragment_mode(&p, &uniforms, Some(&table), &case, false);
                    if compare_fragment_depth(&q2, &expect, depth).is_ok()
                        || compare_fragment_depth(&quad, &flush_lanes(&expect), depth).is_ok()
                    {
                        checked.flushed += 1;
                        continue;
                    }
                    return Err(format!(
                        "{label} call {call}: {e}\ninputs: {case:?}\nuniforms: {uniforms:x?}\n{m}"
                    ));
                }
                checked.lanes += 8;
            }
        }
        Stage::Vertex => {
            let sampler = table.for_stage(0);
            let verts: Vec<Vec<f32>> = (0..8 * calls)
                .map(|_| irgen::vertex_inputs(rng, m, false))
                .collect();
            let run = |ftz| {
                let (n_in, n_out) = (m.inputs.len(), m.outputs.len());
                run_vertex_mode(&p, n_in, n_out, &uniforms, Some(&table), &verts, ftz)
            };
            let (outs, status) = run(true);
            let (exact_outs, _) = run(false);
            if status != 0 {
                return Err(format!("{label}: loop limit\n{m}"));
            }
            for (v, vin) in verts.iter().enumerate() {
                let Some(expect) = interp_vertex(m, &uniforms, &sampler, vin) else {
                    continue;
                };
                let matches = |got: &[f32], flush: bool| {
                    expect.iter().zip(got).zip(&m.outputs).all(|((&e, g), o)| {
                        let e = if flush && o.ty == ScalarType::Float {
                            flush_bits(e)
                        } else {
                            e
                        };
                        same_bits(g.to_bits(), e)
                    })
                };
                let flushed = !matches(&outs[v], false)
                    && (matches(&exact_outs[v], false) || matches(&outs[v], true));
                if flushed {
                    checked.flushed += 1;
                    continue;
                }
                for (k, &e) in expect.iter().enumerate() {
                    let got = outs[v][k].to_bits();
                    if !same_bits(got, e) {
                        return Err(format!(
                            "{label} vertex {v} output {k}: JIT {:e} ({got:#x}), interpreter {:e} ({e:#x})\ninputs: {vin:?}\nuniforms: {uniforms:x?}\n{m}",
                            f32::from_bits(got),
                            f32::from_bits(e)
                        ));
                    }
                }
                checked.lanes += 1;
            }
        }
    }
    Ok(checked)
}
