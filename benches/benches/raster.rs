//! Criterion benchmarks (raster): being written.
fn main() {}
