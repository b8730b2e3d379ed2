//! Criterion benchmarks of the geometry hot paths (STYLE.md §7: one harness, a module per area).

use criterion::{criterion_group, criterion_main};

mod benchmarks;

criterion_group!(
    benches,
    benchmarks::speed::speed_batch,
    benchmarks::speed::distance_single,
    benchmarks::dataset::gen_data_chunk
);
criterion_main!(benches);
