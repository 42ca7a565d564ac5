//! Criterion benchmarks (engine): being written.
fn main() {}
