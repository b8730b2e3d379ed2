use super::*;
use crate::convert::SpeedTargets;
use crate::loss;
use candle_core::Var;
use pomnetf_geometry::{Object, POSE_DIM, Pose, PoseMetric, Scene};
use rand::{Rng, SeedableRng};

fn small_config() -> ModelConfig {
    ModelConfig {
        fourier_rows: 8,
        fourier_scale: 0.3,
        encoder_width: 12,
        encoder_blocks: 1,
        generator_width: 16,
        generator_blocks: 1,
        shape_dim: 6,
        ..ModelConfig::default()
    }
}

struct Fixture {
    net: TimeFieldNet,
    varmap: VarMap,
    shapes: ShapeInput,
    metric: PoseMetric,
}

fn fixture(dtype: DType) -> Fixture {
    let scene = Scene::builtin("tabletop").unwrap();
    let config = small_config();
    let varmap = VarMap::new();
    let norm = PoseNormalization::from_workspace(&scene.workspace, config.angle_feature_scale);
    let net = TimeFieldNet::new(&config, norm, &varmap, dtype, &Device::Cpu).unwrap();
    let clouds: Vec<_> = ["004_sugar_box", "025_mug"]
        .iter()
        .map(|n| Object::builtin(n).unwrap().cloud().to_vec())
        .collect();
    let shapes = ShapeInput::new(&clouds, dtype, &Device::Cpu).unwrap();
    Fixture { net, varmap, shapes, metric: PoseMetric { rot_weight: config.rot_weight } }
}

fn random_pairs(n: usize, seed: u64) -> (Vec<Pose>, Vec<Pose>, Vec<u32>) {
    let scene = Scene::builtin("tabletop").unwrap();
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    let mut draw = || pomnetf_geometry::sample::uniform_pose(&scene.workspace, &mut rng);
    let starts: Vec<Pose> = (0..n).map(|_| draw()).collect();
    let goals: Vec<Pose> = (0..n).map(|_| draw()).collect();
    let objects = (0..n as u32).map(|i| i % 2).collect();
    (starts, goals, objects)
}

fn times(f: &Fixture, starts: &[Pose], goals: &[Pose], objects: &[u32]) -> Vec<f64> {
    let batch =
        PairBatch::new(starts, goals, objects, &f.metric, f.net.dtype(), &Device::Cpu).unwrap();
    let codes = f.net.shape_codes(&f.shapes).unwrap();
    let out = f.net.forward(&batch, &codes).unwrap();
    out.time.to_dtype(DType::F64).unwrap().flatten_all().unwrap().to_vec1().unwrap()
}

#[track_caller]
fn check_close(got: f64, want: f64, what: &str) {
    let err = (got - want).abs() / want.abs().max(1e-3);
    assert!(
        err < 1e-5,
        "{what}: analytic {got} vs finite difference {want} (relative error {err:e})"
    );
}

#[test]
fn time_is_exactly_symmetric() {
    for dtype in [DType::F32, DType::F64] {
        let f = fixture(dtype);
        let (s, g, o) = random_pairs(64, 1);
        assert_eq!(times(&f, &s, &g, &o), times(&f, &g, &s, &o));
    }
}

#[test]
fn input_gradients_match_finite_differences() {
    let f = fixture(DType::F64);
    let (starts, goals, objects) = random_pairs(6, 2);
    let batch =
        PairBatch::new(&starts, &goals, &objects, &f.metric, DType::F64, &Device::Cpu).unwrap();
    let codes = f.net.shape_codes(&f.shapes).unwrap();
    let out = f.net.forward(&batch, &codes).unwrap();
    let grad_start = out.grad_start.to_vec2::<f64>().unwrap();
    let grad_goal = out.grad_goal.to_vec2::<f64>().unwrap();
    let h = 1e-6;
    for i in 0..starts.len() {
        for k in 0..POSE_DIM {
            let mut step = [0.0; POSE_DIM];
            step[k] = h;
            let neg = step.map(|v| -v);
            let one = |s: Pose, g: Pose| times(&f, &[s], &[g], &[objects[i]])[0];
            let fd_s = (one(starts[i].offset(&step), goals[i])
                - one(starts[i].offset(&neg), goals[i]))
                / (2.0 * h);
            let fd_g = (one(starts[i], goals[i].offset(&step))
                - one(starts[i], goals[i].offset(&neg)))
                / (2.0 * h);
            check_close(grad_start[i][k], fd_s, &format!("dT/dp_s[{i}][{k}]"));
            check_close(grad_goal[i][k], fd_g, &format!("dT/dp_g[{i}][{k}]"));
        }
    }
}

/// The loss as a function of the weights, for finite differences.
fn loss_value(f: &Fixture, batch: &PairBatch, targets: &SpeedTargets, eps: f64) -> f64 {
    let codes = f.net.shape_codes(&f.shapes).unwrap();
    let out = f.net.forward(batch, &codes).unwrap();
    loss::pom_netf(&out, targets, &f.metric, eps).unwrap().to_scalar::<f64>().unwrap()
}

#[test]
fn loss_weight_gradients_match_finite_differences() {
    let f = fixture(DType::F64);
    let (starts, goals, objects) = random_pairs(8, 3);
    let batch =
        PairBatch::new(&starts, &goals, &objects, &f.metric, DType::F64, &Device::Cpu).unwrap();
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(4);
    let speeds: Vec<f64> = (0..16).map(|_| rng.random_range(0.1..1.0)).collect();
    let targets = SpeedTargets {
        start: Tensor::from_vec(speeds[..8].to_vec(), (8, 1), &Device::Cpu).unwrap(),
        goal: Tensor::from_vec(speeds[8..].to_vec(), (8, 1), &Device::Cpu).unwrap(),
    };
    // eps = 0: Eq. 12 alone (NTFields); eps = 0.1: POM-NeTF with a visible Dirichlet term.
    for eps in [0.0, 0.1] {
        let codes = f.net.shape_codes(&f.shapes).unwrap();
        let out = f.net.forward(&batch, &codes).unwrap();
        let grads = loss::pom_netf(&out, &targets, &f.metric, eps).unwrap().backward().unwrap();
        let vars: Vec<(String, Var)> = {
            let data = f.varmap.data().lock().unwrap();
            let mut v: Vec<_> = data.iter().map(|(k, v)| (k.clone(), v.clone())).collect();
            v.sort_by(|a, b| a.0.cmp(&b.0));
            v
        };
        let mut checked = 0;
        for (name, var) in &vars {
            if name == FOURIER_B {
                continue;
            }
            let grad =
                grads.get(var.as_tensor()).unwrap_or_else(|| panic!("no gradient for {name}"));
            let grad = grad.flatten_all().unwrap().to_vec1::<f64>().unwrap();
            let original = var.as_tensor().flatten_all().unwrap().to_vec1::<f64>().unwrap();
            // Two entries per variable: the first and one in the middle.
            for &j in &[0, original.len() / 2] {
                let h = 1e-6;
                let set = |delta: f64| {
                    let mut v = original.clone();
                    v[j] += delta;
                    var.set(&Tensor::from_vec(v, var.dims(), &Device::Cpu).unwrap()).unwrap();
                };
                set(h);
                let plus = loss_value(&f, &batch, &targets, eps);
                set(-h);
                let minus = loss_value(&f, &batch, &targets, eps);
                set(0.0);
                let fd = (plus - minus) / (2.0 * h);
                let err = (grad[j] - fd).abs() / fd.abs().max(1e-4);
                assert!(
                    err < 1e-5,
                    "eps {eps}: d loss / d {name}[{j}]: {} vs {fd} ({err:e})",
                    grad[j]
                );
                checked += 1;
            }
        }
        assert!(checked >= 20, "checked {checked} weights");
    }
}

#[test]
fn same_seed_same_weights() {
    let a = fixture(DType::F32);
    let b = fixture(DType::F32);
    let (s, g, o) = random_pairs(8, 5);
    assert_eq!(times(&a, &s, &g, &o), times(&b, &s, &g, &o));
}
