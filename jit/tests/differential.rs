//! Differential tests: random valid programs from `tessera_testkit::irgen` (every operation,
//! nested divergent ifs and loops with break/continue, return, discard, dynamic indexing by
//! varying values, non-inlined calls, all four sampler kinds) run on the JIT kernels and on the
//! reference interpreter with the same seeded inputs, compared per lane.
//!
//! Arithmetic is compared **bit for bit**: the JIT makes the interpreter's choices for every
//! case the IR leaves open. Transcendental functions are approximations with a stated error
//! (docs/accuracy.md), and one ulp can be amplified without bound by later operations (a
//! comparison, `floor`, a conversion to int), so in these programs they are replaced by exact
//! operations of the same signature; `transcendentals.rs` compares them with per-function
//! tolerances. Kernels run with FTZ/DAZ and the interpreter keeps denormals, so a case that
//! differs is run again with denormals enabled: if it then matches bit for bit it is counted as
//! a flushed intermediate (< 1 % of lanes), otherwise it fails. A mismatch prints the module's
//! IR text, the inputs and the lane.

mod common;

use common::diff::{check_fuzz_input, check_module};
use common::*;
use tessera_glsl::ir::*;
use tessera_jit::{CpuLevel, Jit, JitOptions};
use tessera_testkit::Rng;

/// Lanes whose only difference from the interpreter comes from FTZ/DAZ: the kernel run again
/// with denormals enabled matches it exactly.
static FLUSHED: std::sync::atomic::AtomicUsize = std::sync::atomic::AtomicUsize::new(0);

/// Runs `modules` seeds of one stage; returns the number of lanes compared.
fn run_stage(jit: &Jit, stage: Stage, seeds: std::ops::Range<u64>, calls: usize) -> usize {
    let mut lanes = 0;
    for seed in seeds {
        let c = check_module(
            jit,
            stage,
            &mut Rng::new(seed),
            calls,
            &format!("seed {seed}"),
        )
        .unwrap_or_else(|e| panic!("{e}"));
        FLUSHED.fetch_add(c.flushed, std::sync::atomic::Ordering::Relaxed);
        lanes += c.lanes;
    }
    lanes
}

#[test]
fn generated_fragment_programs_match_interpreter() {
    let lanes = run_stage(&jit(), Stage::Fragment, 0..200, 8);
    assert!(lanes >= 10_000, "{lanes} lanes compared");
}

#[test]
fn generated_vertex_programs_match_interpreter() {
    let lanes = run_stage(&jit(), Stage::Vertex, 1000..1200, 7);
    assert!(lanes >= 10_000, "{lanes} vertices compared");
    let flushed = FLUSHED.load(std::sync::atomic::Ordering::Relaxed);
    println!("{lanes} vertices and fragment blocks compared; {flushed} differed only by flushed denormals");
    // Under 1 % of the vertices (measured: 22 of 11,178, all in the vertex programs). The
    // counter is shared: run in parallel, it may include the other tests' fragment blocks.
    assert!(
        flushed * 100 < lanes,
        "{flushed} flushed-denormal differences"
    );
}

/// The same programs without AVX and FMA: the fallback code paths give the same bits.
#[test]
fn generated_programs_match_without_avx_fma() {
    let jit = jit_with(JitOptions {
        cpu: CpuLevel::Sse42,
        ..JitOptions::default()
    });
    assert!(!jit.fuses_multiply_add());
    run_stage(&jit, Stage::Fragment, 5000..5040, 4);
    run_stage(&jit, Stage::Vertex, 6000..6040, 2);
}

/// The inputs the `jit_diff` fuzz target found (`fuzz/fuzz_targets/jit_diff.rs`: the first
/// byte picks the stage, the rest is the generator's tape), replayed.
#[test]
fn fuzz_findings_stay_fixed() {
    let jit = jit();
    for (name, data) in [
        // dFdx of a uniform +inf: the kernel folded it to 0, the quad difference is NaN.
        (
            "dfdx_of_uniform_infinity",
            &include_bytes!("fuzz_regressions/dfdx_of_uniform_infinity")[..],
        ),
        // A vertex output of 1 / FLT_MAX, computed per draw: the prologue runs with FTZ even
        // when the kernel runs without it, so the harness counts it as flushed.
        (
            "per_draw_denormal_output",
            &include_bytes!("fuzz_regressions/per_draw_denormal_output")[..],
        ),
    ] {
        assert!(!data.is_empty(), "{name}: an empty input checks nothing");
        if let Err(e) = check_fuzz_input(&jit, data, name) {
            panic!("{e}");
        }
    }
}
