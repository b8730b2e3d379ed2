//! Criterion benchmarks of the field's hot paths (STYLE.md §7).

use criterion::{criterion_group, criterion_main};

mod benchmarks;

#[cfg(feature = "mimalloc")]
#[global_allocator]
static GLOBAL: mimalloc::MiMalloc = mimalloc::MiMalloc;

criterion_group!(benches, benchmarks::train_step::train_step, benchmarks::eval::eval);
criterion_main!(benches);
