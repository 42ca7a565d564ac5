//! Criterion benchmarks (jit): being written.
fn main() {}
