use super::*;
use crate::config::ModelConfig;
use crate::convert::PairBatch;
use pomnetf_geometry::dataset::{DatasetConfig, generate};
use pomnetf_geometry::math::{Isometry3, Point3};
use pomnetf_geometry::parry::bounding_volume::Aabb;
use pomnetf_geometry::progress::Silent;
use pomnetf_geometry::sample::PairSamplerConfig;
use pomnetf_geometry::{AlwaysReachable, Object, SpeedConstants};

fn empty_scene() -> Scene {
    Scene::new(
        "empty".into(),
        "no obstacles: S* = s_const everywhere".into(),
        "test".into(),
        Aabb::new(Point3::new(0.0, -0.25, 0.0), Point3::new(0.5, 0.25, 0.5)),
        Isometry3::identity(),
        Vec::new(),
        SpeedConstants { d_min: 0.005, d_max: 0.05, s_const: 1.0 },
        Vec::new(),
    )
}

fn small_train(steps: usize) -> TrainConfig {
    TrainConfig {
        steps,
        batch_size: 256,
        checkpoint_every: 100,
        model: ModelConfig {
            encoder_width: 32,
            generator_width: 64,
            fourier_rows: 32,
            shape_dim: 16,
            ..ModelConfig::default()
        },
        ..TrainConfig::default()
    }
}

fn dataset(scene: &Scene, tuples: usize) -> Dataset {
    let objects = vec![Object::builtin("004_sugar_box").unwrap()];
    let cfg =
        DatasetConfig { tuples_per_object: tuples, seed: 1, sampler: PairSamplerConfig::default() };
    generate(scene, &objects, &AlwaysReachable, &cfg, &pomnetf_geometry::progress::Silent)
}

#[test]
fn empty_scene_time_is_the_distance() {
    // The Eikonal equation with a constant speed: T = D / s_const.
    let scene = empty_scene();
    let data = dataset(&scene, 4000);
    let dir = tempfile::tempdir().unwrap();
    let cfg = small_train(600);
    let report = train(&scene, &data, &cfg, dir.path(), false, &Silent).unwrap();
    eprintln!(
        "empty scene: {} steps in {:.1} s, validation {:?}",
        report.steps, report.seconds, report.validation
    );
    let loaded = checkpoint::load(dir.path(), DType::F32, &Device::Cpu).unwrap();
    let metric = PoseMetric { rot_weight: cfg.model.rot_weight };
    let indices: Vec<usize> = (0..500).collect();
    let (batch, _) =
        PairBatch::from_dataset(&data, &indices, &metric, DType::F32, &Device::Cpu).unwrap();
    let shapes = ShapeInput::new(&data.clouds, DType::F32, &Device::Cpu).unwrap();
    let out = loaded.net.forward(&batch, &loaded.net.shape_codes(&shapes).unwrap()).unwrap();
    let t = out.time.flatten_all().unwrap().to_vec1::<f32>().unwrap();
    let d = batch.distance.flatten_all().unwrap().to_vec1::<f32>().unwrap();
    let mut rel: Vec<f32> = t.iter().zip(&d).map(|(t, d)| (t - d).abs() / d).collect();
    rel.sort_by(f32::total_cmp);
    let median = rel[rel.len() / 2];
    assert!(median < 0.05, "median |T - D| / D = {median}");
}

/// Arrival times from `start` over a grid of the workspace with speed `speed(x)`: Dijkstra on
/// a 5x5x5-stencil neighbourhood (directions with coprime steps), edge cost the integral of
/// 1/speed along the edge (trapezoid rule on 4 intervals). Our own oracle for the test.
struct GridSolver {
    n: [usize; 3],
    origin: [f64; 3],
    h: f64,
    inv_speed: Vec<f64>,
}

impl GridSolver {
    fn new(workspace: &Aabb, h: f64, speed: impl Fn([f64; 3]) -> f64) -> GridSolver {
        let n =
            [0, 1, 2].map(|i| ((workspace.maxs[i] - workspace.mins[i]) / h).round() as usize + 1);
        let origin = [0, 1, 2].map(|i| workspace.mins[i]);
        let mut inv_speed = Vec::with_capacity(n[0] * n[1] * n[2]);
        for i in 0..n[0] {
            for j in 0..n[1] {
                for k in 0..n[2] {
                    let x = [
                        origin[0] + i as f64 * h,
                        origin[1] + j as f64 * h,
                        origin[2] + k as f64 * h,
                    ];
                    inv_speed.push(1.0 / speed(x));
                }
            }
        }
        GridSolver { n, origin, h, inv_speed }
    }

    fn index(&self, c: [usize; 3]) -> usize {
        (c[0] * self.n[1] + c[1]) * self.n[2] + c[2]
    }

    fn nearest(&self, x: [f64; 3]) -> [usize; 3] {
        [0, 1, 2].map(|i| {
            (((x[i] - self.origin[i]) / self.h).round().max(0.0) as usize).min(self.n[i] - 1)
        })
    }

    fn times_from(&self, start: [f64; 3]) -> Vec<f64> {
        use std::cmp::Reverse;
        use std::collections::BinaryHeap;
        fn gcd(a: i64, b: i64) -> i64 {
            if b == 0 { a.abs() } else { gcd(b, a % b) }
        }
        let mut stencil = Vec::new();
        for a in -2i64..=2 {
            for b in -2i64..=2 {
                for c in -2i64..=2 {
                    if (a, b, c) != (0, 0, 0) && gcd(gcd(a, b), c) == 1 {
                        stencil.push([a, b, c]);
                    }
                }
            }
        }
        let mut time = vec![f64::INFINITY; self.inv_speed.len()];
        let s = self.nearest(start);
        time[self.index(s)] = 0.0;
        let mut heap = BinaryHeap::from([(Reverse(0u64), s)]);
        while let Some((Reverse(bits), c)) = heap.pop() {
            let t = f64::from_bits(bits);
            if t > time[self.index(c)] {
                continue;
            }
            for d in &stencil {
                let next = [0, 1, 2].map(|i| c[i] as i64 + d[i]);
                if (0..3).any(|i| next[i] < 0 || next[i] >= self.n[i] as i64) {
                    continue;
                }
                let next = next.map(|v| v as usize);
                let length = self.h * ((d[0] * d[0] + d[1] * d[1] + d[2] * d[2]) as f64).sqrt();
                // Trapezoid rule on the grid values along the edge (the stencil's edges pass
                // through at most one intermediate node, so interpolate between the ends).
                let (a, b) = (self.inv_speed[self.index(c)], self.inv_speed[self.index(next)]);
                let mid = [0, 1, 2].map(|i| ((c[i] + next[i]) as f64 / 2.0).round() as usize);
                let m = self.inv_speed[self.index(mid)];
                let cost = length * (a + 2.0 * m + b) / 4.0;
                let candidate = t + cost;
                let k = self.index(next);
                if candidate < time[k] {
                    time[k] = candidate;
                    heap.push((Reverse(candidate.to_bits()), next));
                }
            }
        }
        time
    }
}

#[test]
fn sphere_around_a_box_matches_a_grid_solution() {
    use pomnetf_geometry::{Obstacle, Pose, Primitive};
    // A wall across the middle of the workspace: the fastest way from one side to the other is
    // around it, far slower than the straight line through it.
    let workspace = Aabb::new(Point3::new(0.0, -0.25, 0.0), Point3::new(0.5, 0.25, 0.5));
    let wall = Obstacle::primitive(
        "wall",
        Primitive::Box { size: pomnetf_geometry::math::Vector3::new(0.06, 0.3, 0.5) },
        Isometry3::translation(0.25, -0.1, 0.25),
    );
    let scene = Scene::new(
        "wall".into(),
        String::new(),
        "test".into(),
        workspace,
        Isometry3::identity(),
        Vec::new(),
        SpeedConstants { d_min: 0.005, d_max: 0.05, s_const: 1.0 },
        vec![wall],
    );
    let (iso, ball) = Primitive::Sphere { radius: 0.02 }.to_shared();
    let sphere = Object::from_parts("sphere", "test".into(), vec![(iso, ball)], None).unwrap();
    let sampler = PairSamplerConfig { translation_only: true, ..PairSamplerConfig::default() };
    let cfg = DatasetConfig { tuples_per_object: 20_000, seed: 2, sampler };
    let data = generate(
        &scene,
        std::slice::from_ref(&sphere),
        &AlwaysReachable,
        &cfg,
        &pomnetf_geometry::progress::Silent,
    );
    let dir = tempfile::tempdir().unwrap();
    let train_cfg = TrainConfig { batch_size: 500, ..small_train(2000) };
    let report = train(&scene, &data, &train_cfg, dir.path(), false, &Silent).unwrap();
    eprintln!(
        "wall: {} steps in {:.1} s, validation {:?}",
        report.steps, report.seconds, report.validation
    );

    let speed = |x: [f64; 3]| {
        pomnetf_geometry::speed::speed(
            &scene,
            &sphere,
            &AlwaysReachable,
            &Pose::new(x[0], x[1], x[2], 0.0, 0.0, 0.0),
        )
        .speed
    };
    let grid = GridSolver::new(&workspace, 0.0125, speed);
    let loaded = checkpoint::load(dir.path(), DType::F32, &Device::Cpu).unwrap();
    let metric = PoseMetric { rot_weight: train_cfg.model.rot_weight };
    let shapes = ShapeInput::new(&data.clouds, DType::F32, &Device::Cpu).unwrap();
    let codes = loaded.net.shape_codes(&shapes).unwrap();
    let mut rng = ChaCha8Rng::seed_from_u64(9);
    let mut errors = Vec::new();
    let mut detour_errors = Vec::new();
    let mut straight_errors = Vec::new();
    let free = |rng: &mut ChaCha8Rng| loop {
        let x =
            [0, 1, 2].map(|i| rng.random_range(workspace.mins[i] + 0.03..workspace.maxs[i] - 0.03));
        if speed(x) >= 1.0 {
            break x;
        }
    };
    let node = |c: [usize; 3]| [0, 1, 2].map(|i| grid.origin[i] + c[i] as f64 * grid.h);
    let pose = |x: [f64; 3]| Pose::new(x[0], x[1], x[2], 0.0, 0.0, 0.0);
    // 20 starts with 10 goals each; the grid's ends sit on nodes, so the field is asked there.
    while errors.len() < 200 {
        let na = node(grid.nearest(free(&mut rng)));
        let times = grid.times_from(na);
        let mut goals = 0;
        while goals < 10 {
            let nb = node(grid.nearest(free(&mut rng)));
            let straight = ((0..3).map(|i| (na[i] - nb[i]).powi(2)).sum::<f64>()).sqrt();
            if straight < 0.05 {
                continue;
            }
            goals += 1;
            let want = times[grid.index(grid.nearest(nb))];
            let batch =
                PairBatch::new(&[pose(na)], &[pose(nb)], &[0], &metric, DType::F32, &Device::Cpu)
                    .unwrap();
            let out = loaded.net.forward(&batch, &codes).unwrap();
            let got = out.time.flatten_all().unwrap().to_vec1::<f32>().unwrap()[0] as f64;
            let err = (got - want).abs() / want;
            errors.push(err);
            if want > 1.2 * straight {
                detour_errors.push(err);
                // A field that ignores the wall (T = D) on the same pair.
                straight_errors.push((straight - want).abs() / want);
            }
        }
    }
    let detours = detour_errors.len();
    detour_errors.sort_by(f64::total_cmp);
    straight_errors.sort_by(f64::total_cmp);
    let detour_median = detour_errors.get(detours / 2).copied().unwrap_or(f64::NAN);
    let straight_median = straight_errors.get(detours / 2).copied().unwrap_or(f64::NAN);
    eprintln!(
        "wall: {detours} of 200 pairs detour; their median relative error {detour_median:.3} \
         (T = D would give {straight_median:.3})"
    );
    assert!(detours >= 20, "the test needs pairs whose best path goes around the wall ({detours})");
    assert!(
        detour_median < 0.8 * straight_median,
        "pairs that must go around: median error {detour_median}, no better than ignoring the wall"
    );
    errors.sort_by(f64::total_cmp);
    let median = errors[errors.len() / 2];
    eprintln!("wall: median relative error {median:.3}, {detours} of 200 pairs detour");
    assert!(detours >= 20, "the test needs pairs whose best path goes around the wall ({detours})");
    assert!(median < 0.10, "median |T - T_grid| / T_grid = {median}");
}

#[test]
fn bad_inputs_are_clear_errors() {
    let scene = empty_scene();
    let mut data = dataset(&scene, 300);
    let dir = tempfile::tempdir().unwrap();
    let cfg = TrainConfig { steps: 20, checkpoint_every: 10, ..small_train(20) };

    // An empty dataset.
    let mut empty = data.clone();
    empty.object_index.clear();
    empty.starts.clear();
    empty.goals.clear();
    empty.at_start.clear();
    empty.at_goal.clear();
    let err = train(&scene, &empty, &cfg, dir.path(), false, &Silent).unwrap_err().to_string();
    assert!(err.contains("empty"), "{err}");

    // A dataset of another scene.
    let other = Scene::builtin("tabletop").unwrap();
    let err = train(&other, &data, &cfg, dir.path(), false, &Silent).unwrap_err().to_string();
    assert!(err.contains("generated for scene `empty`") && err.contains("tabletop"), "{err}");

    // NaN in the data: skipped and counted.
    data.starts[3].roll = f64::NAN;
    data.at_goal[5].speed = f64::NAN;
    let report = train(&scene, &data, &cfg, dir.path(), false, &Silent).unwrap();
    assert_eq!(report.skipped_tuples, 2);
    assert_eq!(report.steps, 20);

    // Resume continues the step count; another architecture is refused.
    let more = TrainConfig { steps: 30, ..cfg.clone() };
    assert_eq!(train(&scene, &data, &more, dir.path(), true, &Silent).unwrap().steps, 30);
    let wider = TrainConfig {
        model: ModelConfig { generator_width: 48, ..cfg.model.clone() },
        ..more.clone()
    };
    let err = train(&scene, &data, &wider, dir.path(), true, &Silent).unwrap_err().to_string();
    assert!(err.contains("field.toml") && err.contains("same variant and architecture"), "{err}");
    let viscous = TrainConfig { variant: Variant::PNtfields, ..more.clone() };
    let err = train(&scene, &data, &viscous, dir.path(), true, &Silent).unwrap_err().to_string();
    assert!(err.contains("PNtfields") && err.contains("same variant"), "{err}");

    // A checkpoint of another architecture, loaded directly.
    let meta_path = dir.path().join(checkpoint::META_FILE);
    let text = std::fs::read_to_string(&meta_path).unwrap();
    std::fs::write(&meta_path, text.replace("generator_width = 64", "generator_width = 40"))
        .unwrap();
    let err = checkpoint::load(dir.path(), DType::F32, &Device::Cpu).unwrap_err().to_string();
    assert!(err.contains("field.safetensors") && err.contains("another architecture"), "{err}");
    std::fs::write(&meta_path, text).unwrap();

    // A corrupted weights file.
    let weights = dir.path().join(checkpoint::WEIGHTS_FILE);
    let mut bytes = std::fs::read(&weights).unwrap();
    bytes.truncate(bytes.len() / 2);
    std::fs::write(&weights, &bytes).unwrap();
    let err = checkpoint::load(dir.path(), DType::F32, &Device::Cpu).unwrap_err().to_string();
    assert!(err.contains("field.safetensors"), "{err}");
    // Nothing but the checkpoint, its metadata and the loss log is left in the folder.
    let mut names: Vec<String> = std::fs::read_dir(dir.path())
        .unwrap()
        .map(|e| e.unwrap().file_name().into_string().unwrap())
        .collect();
    names.sort();
    assert_eq!(names, ["field.safetensors", "field.toml", "loss.csv"]);
}

/// The schedules follow whichever budget ends the run: a time-capped run with a large step
/// count still decays its learning rate and completes its progressive ramp.
#[test]
fn the_run_share_is_the_further_of_steps_and_seconds() {
    assert_eq!(run_share(0, 0.0, 4000, 290.0), 0.0);
    assert!((run_share(2000, 10.0, 4000, 290.0) - 0.5).abs() < 1e-12);
    assert!((run_share(2700, 145.0, 100_000, 290.0) - 0.5).abs() < 1e-12);
    assert_eq!(run_share(5000, 1.0, 4000, 290.0), 1.0);
    assert_eq!(run_share(10, 400.0, 100_000, 290.0), 1.0);
    // No time budget: steps alone.
    assert!((run_share(1000, 1e9, 4000, f64::INFINITY) - 0.25).abs() < 1e-12);
}

/// Issue 17: a field trained to a step budget (no time cap: the schedules follow the steps)
/// is the same field on a slower machine: two runs of the same data, seed and steps write the
/// same weights, byte for byte, whatever their wall time.
#[test]
fn a_step_budget_gives_the_same_weights_twice() {
    let scene = empty_scene();
    let data = dataset(&scene, 600);
    let cfg = TrainConfig { max_seconds: f64::INFINITY, checkpoint_every: 20, ..small_train(40) };
    let weights = |dir: &std::path::Path| {
        let report = train(&scene, &data, &cfg, dir, false, &Silent).unwrap();
        assert_eq!(report.steps, 40);
        std::fs::read(dir.join(checkpoint::WEIGHTS_FILE)).unwrap()
    };
    let (a, b) = (tempfile::tempdir().unwrap(), tempfile::tempdir().unwrap());
    let first = weights(a.path());
    // The second run is slowed down by a busy thread beside it: the wall time differs, the
    // field must not.
    let stop = std::sync::atomic::AtomicBool::new(false);
    let second = std::thread::scope(|s| {
        s.spawn(|| {
            let mut x = 0u64;
            while !stop.load(std::sync::atomic::Ordering::Relaxed) {
                x = std::hint::black_box(x.wrapping_mul(6364136223846793005).wrapping_add(1));
            }
        });
        let w = weights(b.path());
        stop.store(true, std::sync::atomic::Ordering::Relaxed);
        w
    });
    assert!(first == second, "two runs of the same step budget gave different weights");
}

/// The same at the default model's sizes (the benchmark's fields), whose matrix products are
/// large enough to run on several threads: three runs, the same bytes.
#[test]
fn the_default_model_trains_to_the_same_weights_every_time() {
    let scene = empty_scene();
    let data = dataset(&scene, 2000);
    let cfg = TrainConfig {
        steps: 20,
        max_seconds: f64::INFINITY,
        checkpoint_every: 100,
        ..TrainConfig::default()
    };
    let weights = || {
        let dir = tempfile::tempdir().unwrap();
        train(&scene, &data, &cfg, dir.path(), false, &Silent).unwrap();
        std::fs::read(dir.path().join(checkpoint::WEIGHTS_FILE)).unwrap()
    };
    let first = weights();
    for _ in 0..2 {
        assert!(weights() == first, "the default model trained to other weights");
    }
}

/// Settings are refused by their dotted path, built by the configs that hold them.
#[test]
fn bad_settings_are_named_by_their_path() {
    let scene = empty_scene();
    let data = dataset(&scene, 50);
    let dir = tempfile::tempdir().unwrap();
    let cases = [
        (
            TrainConfig { batch_size: 0, ..small_train(10) },
            "train.batch_size = 0: must be at least 1",
        ),
        (TrainConfig { lr: f64::NAN, ..small_train(10) }, "train.lr = NaN"),
        (
            TrainConfig { validation_fraction: 1.0, ..small_train(10) },
            "train.validation_fraction = 1: must lie in [0, 1)",
        ),
        (TrainConfig { guard_window: 0, ..small_train(10) }, "train.guard_window = 0"),
        (
            TrainConfig {
                model: ModelConfig { shape_dim: 0, ..ModelConfig::default() },
                ..small_train(10)
            },
            "train.model.shape_dim = 0: must be at least 1",
        ),
    ];
    for (cfg, want) in cases {
        let err = train(&scene, &data, &cfg, dir.path(), false, &Silent).unwrap_err();
        assert!(matches!(err, Error::Setting(_)), "{err:?}");
        assert!(err.to_string().starts_with(want), "{err}");
    }
}
