use std::hint::black_box;

use criterion::{Criterion, Throughput};
use pomnetf_geometry::speed;
use pomnetf_geometry::{AlwaysReachable, Scene, SpeedSample};

/// S* for 10k random poses of a YCB-sized object in `cabinet` (rayon over the batch).
pub(crate) fn speed_batch(c: &mut Criterion) {
    let scene = Scene::builtin("cabinet").unwrap();
    let object = super::sugar_box();
    let poses = super::random_poses(&scene, 10_000);
    let mut out = vec![SpeedSample::default(); poses.len()];
    let mut scratch = Vec::with_capacity(poses.len());
    let mut group = c.benchmark_group("speed");
    group.throughput(Throughput::Elements(poses.len() as u64));
    group.bench_function("speed_batch", |b| {
        b.iter(|| {
            speed::speed_batch(
                &scene,
                &object,
                &AlwaysReachable,
                black_box(&poses),
                &mut out,
                &mut scratch,
            )
        })
    });
    group.finish();
}

/// One clearance query on the calling thread (the planner's validity check).
pub(crate) fn distance_single(c: &mut Criterion) {
    let scene = Scene::builtin("cabinet").unwrap();
    let object = super::sugar_box();
    let poses = super::random_poses(&scene, 1024);
    let mut i = 0;
    c.bench_function("distance_single", |b| {
        b.iter(|| {
            i = (i + 1) % poses.len();
            pomnetf_geometry::distance::signed_distance(
                &scene,
                &object,
                &black_box(poses[i]).to_isometry(),
            )
        })
    });
}
