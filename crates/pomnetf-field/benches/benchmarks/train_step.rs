use std::hint::black_box;

use candle_core::{DType, Device};
use candle_nn::{AdamW, Optimizer, ParamsAdamW, VarMap};
use criterion::Criterion;
use pomnetf_field::config::ModelConfig;
use pomnetf_field::convert::PairBatch;
use pomnetf_field::loss;
use pomnetf_field::model::{FOURIER_B, PoseNormalization, TimeFieldNet};
use pomnetf_field::pointnet::ShapeInput;
use pomnetf_geometry::dataset::{DatasetConfig, generate};
use pomnetf_geometry::sample::PairSamplerConfig;
use pomnetf_geometry::{AlwaysReachable, Object, PoseMetric, Scene};

/// One optimizer step at batch 1000 with the default architecture on tabletop data, per variant:
/// forward with input gradients, loss, backward, AdamW update.
pub(crate) fn train_step(c: &mut Criterion) {
    let scene = Scene::builtin("tabletop").unwrap();
    let objects: Vec<Object> = ["004_sugar_box", "025_mug", "006_mustard_bottle"]
        .iter()
        .map(|n| Object::builtin(n).unwrap())
        .collect();
    let data_cfg =
        DatasetConfig { tuples_per_object: 1000, seed: 0, sampler: PairSamplerConfig::default() };
    let data = generate(&scene, &objects, &AlwaysReachable, &data_cfg, false);
    let config = ModelConfig::default();
    let metric = PoseMetric { rot_weight: config.rot_weight };
    let device = Device::Cpu;
    let norm = PoseNormalization::from_workspace(&scene.workspace, config.angle_feature_scale);
    let indices: Vec<usize> = (0..1000).map(|i| (i * 7) % data.len()).collect();
    let (batch, targets) =
        PairBatch::from_dataset(&data, &indices, &metric, DType::F32, &device).unwrap();
    let shapes = ShapeInput::new(&data.clouds, DType::F32, &device).unwrap();
    let mut group = c.benchmark_group("train_step");
    group.sample_size(10);
    // The default architecture per variant, and a full-size one (Fourier 256 rows, widths 512)
    // for comparison with the straightforward candle figure of SPEC.md §5.
    let full = ModelConfig {
        fourier_rows: 256,
        encoder_width: 512,
        generator_width: 512,
        ..config.clone()
    };
    for (name, eps, config) in [
        ("pom_netf_b1000", Some(1e-3), &config),
        ("ntfields_b1000", None, &config),
        ("pom_netf_full_size_b1000", Some(1e-3), &full),
    ] {
        let varmap = VarMap::new();
        let net = TimeFieldNet::new(config, norm, &varmap, DType::F32, &device).unwrap();
        let params = varmap
            .data()
            .lock()
            .unwrap()
            .iter()
            .filter(|(k, _)| k.as_str() != FOURIER_B)
            .map(|(_, v)| v.clone())
            .collect();
        let mut opt = AdamW::new(params, ParamsAdamW::default()).unwrap();
        group.bench_function(name, |b| {
            b.iter(|| {
                let codes = net.shape_codes(&shapes).unwrap();
                let out = net.forward(black_box(&batch), &codes).unwrap();
                let l = match eps {
                    Some(eps) => loss::pom_netf(&out, &targets, &metric, eps).unwrap(),
                    None => loss::isotropic(&out, &targets, &metric).unwrap(),
                };
                opt.backward_step(&l).unwrap();
            })
        });
    }
    group.finish();
}
