use std::hint::black_box;

use candle_core::{DType, Device};
use candle_nn::{AdamW, Optimizer, ParamsAdamW, VarMap};
use criterion::Criterion;
use pomnetf_field::config::ModelConfig;
use pomnetf_field::convert::PairBatch;
use pomnetf_field::model::{FOURIER_B, PoseNormalization, TimeFieldNet};
use pomnetf_field::pointnet::ShapeInput;
use pomnetf_field::train::{TrainConfig, Variant, variant_loss};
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
    let data = generate(
        &scene,
        &objects,
        &AlwaysReachable,
        &data_cfg,
        &pomnetf_geometry::progress::Silent,
    );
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
    // P-NTFields-size net (the PyTorch reference: 83 ms per step at batch 1000).
    let pnt_size = ModelConfig {
        fourier_rows: 128,
        encoder_width: 128,
        generator_width: 256,
        ..config.clone()
    };
    for (name, variant, config) in [
        ("pom_netf_b1000", Variant::PomNetf, &config),
        ("ntfields_b1000", Variant::Ntfields, &config),
        ("p_ntfields_b1000", Variant::PNtfields, &config),
        ("pom_netf_pnt_size_b1000", Variant::PomNetf, &pnt_size),
        ("pom_netf_full_size_b1000", Variant::PomNetf, &full),
        // The same after `retain_freed_memory` (it stays set for what follows).
        ("pom_netf_full_size_b1000_retained", Variant::PomNetf, &full),
    ] {
        if name.ends_with("_retained") {
            #[cfg(feature = "mimalloc")]
            assert!(pomnetf_field::alloc::retain_freed_memory(), "mimalloc's purge delay is set");
            #[cfg(not(feature = "mimalloc"))]
            continue;
        }
        let cfg = TrainConfig { variant, model: config.clone(), ..TrainConfig::default() };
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
                let l =
                    variant_loss(&net, &cfg, black_box(&batch), &codes, &targets, &metric).unwrap();
                opt.backward_step(&l).unwrap();
            })
        });
    }
    group.finish();
}
