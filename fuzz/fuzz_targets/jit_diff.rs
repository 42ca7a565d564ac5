//! Differential fuzzing of the JIT against the reference interpreter: the input's bytes drive
//! the random-module generator (`tessera_testkit::irgen` on `Rng::from_tape`), so the
//! fuzzer's mutations steer the program's shape, types and control flow and its inputs. The
//! first byte picks the stage; the module is compiled by the JIT and run on it and on the
//! interpreter (the harness of `jit/tests/differential.rs`, `jit/tests/common/diff.rs`), and
//! any difference beyond a flushed denormal, a compile failure of a valid module, a panic or
//! a hang is a finding.

#![no_main]

#[allow(dead_code, unused_imports)]
#[path = "../../jit/tests/common/mod.rs"]
mod common;

use std::sync::OnceLock;

use libfuzzer_sys::fuzz_target;
use tessera_jit::{Jit, JitOptions};

/// One JIT for the run, without a cache: every input is a new program.
fn jit() -> &'static Jit {
    static JIT: OnceLock<Jit> = OnceLock::new();
    JIT.get_or_init(|| {
        common::jit_with(JitOptions {
            cache_capacity: 0,
            ..JitOptions::default()
        })
    })
}

fuzz_target!(|data: &[u8]| {
    if let Err(e) = common::diff::check_fuzz_input(jit(), data, "input") {
        panic!("{e}");
    }
});
