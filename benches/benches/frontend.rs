//! Criterion benchmarks (frontend): being written.
fn main() {}
