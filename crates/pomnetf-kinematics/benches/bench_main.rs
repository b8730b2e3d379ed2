//! Criterion benches of pomnetf-kinematics (STYLE.md §7: one harness, a module per area).

use criterion::{criterion_group, criterion_main};

mod benchmarks;

criterion_group!(
    benches,
    benchmarks::kinematics::fk_panda,
    benchmarks::kinematics::jacobian_panda,
    benchmarks::kinematics::ik_panda_warm,
    benchmarks::kinematics::ik_panda_cold,
    benchmarks::grasp::grasps_sample
);
criterion_main!(benches);
