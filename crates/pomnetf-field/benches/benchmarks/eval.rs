use std::hint::black_box;

use candle_core::{DType, Device};
use candle_nn::VarMap;
use criterion::{Criterion, Throughput};
use pomnetf_field::config::ModelConfig;
use pomnetf_field::eval::FieldEvaluator;
use pomnetf_field::model::{PoseNormalization, TimeFieldNet};
use pomnetf_geometry::{Object, Pose, Scene, TimeField, TimeSample};
use rand::SeedableRng;

/// T and both gradients with the fast evaluator, default architecture: one pair, and 64.
pub(crate) fn eval(c: &mut Criterion) {
    let scene = Scene::builtin("tabletop").unwrap();
    let config = ModelConfig::default();
    let varmap = VarMap::new();
    let norm = PoseNormalization::from_workspace(&scene.workspace, config.angle_feature_scale);
    let net = TimeFieldNet::new(&config, norm, &varmap, DType::F32, &Device::Cpu).unwrap();
    let evaluator = FieldEvaluator::new(&net, &varmap).unwrap();
    let field = evaluator.bind(Object::builtin("004_sugar_box").unwrap().cloud()).unwrap();
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(0);
    let mut draw = || pomnetf_geometry::sample::uniform_pose(&scene.workspace, &mut rng);
    let starts: Vec<Pose> = (0..64).map(|_| draw()).collect();
    let goals: Vec<Pose> = (0..64).map(|_| draw()).collect();
    let mut out = vec![TimeSample::default(); 64];
    let mut group = c.benchmark_group("eval");
    group.bench_function("time_and_gradients_b1", |b| {
        b.iter(|| field.eval_batch(black_box(&starts[..1]), black_box(&goals[..1]), &mut out[..1]))
    });
    group.throughput(Throughput::Elements(64));
    group.bench_function("time_and_gradients_b64", |b| {
        b.iter(|| field.eval_batch(black_box(&starts), black_box(&goals), &mut out))
    });
    group.finish();
}
