//! Filter benchmarks (placeholder).
fn main() {}
