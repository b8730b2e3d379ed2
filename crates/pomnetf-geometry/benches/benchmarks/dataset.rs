use criterion::{Criterion, Throughput};
use pomnetf_geometry::dataset::{DatasetConfig, generate};
use pomnetf_geometry::sample::PairSamplerConfig;
use pomnetf_geometry::{AlwaysReachable, Scene};

/// Dataset generation for one object, 2048 tuples in `cabinet` (the per-object work of gen-data).
pub(crate) fn gen_data_chunk(c: &mut Criterion) {
    let scene = Scene::builtin("cabinet").unwrap();
    let objects = vec![super::sugar_box()];
    let cfg =
        DatasetConfig { tuples_per_object: 2048, seed: 0, sampler: PairSamplerConfig::default() };
    let mut group = c.benchmark_group("dataset");
    group.throughput(Throughput::Elements(2048));
    group.sample_size(10);
    group.bench_function("gen_data_2048", |b| {
        b.iter(|| {
            generate(&scene, &objects, &AlwaysReachable, &cfg, &pomnetf_geometry::progress::Silent)
        })
    });
    group.finish();
}
