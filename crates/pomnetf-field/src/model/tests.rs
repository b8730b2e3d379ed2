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

/// The three training objectives, as the trainer computes them.
#[derive(Debug, Clone, Copy)]
enum Objective {
    /// Eq. 12 + eps Dirichlet (eps = 0: NTFields).
    Dirichlet(f64),
    /// Eq. 12 on the viscous speed with this gamma (P-NTFields).
    Viscous(f64),
}

/// The loss as a function of the weights, for finite differences.
fn loss_tensor(f: &Fixture, batch: &PairBatch, targets: &SpeedTargets, obj: Objective) -> Tensor {
    let codes = f.net.shape_codes(&f.shapes).unwrap();
    match obj {
        Objective::Dirichlet(eps) => {
            let out = f.net.forward(batch, &codes).unwrap();
            loss::pom_netf(&out, targets, &f.metric, eps).unwrap()
        }
        Objective::Viscous(gamma) => {
            let (out, laps) = f.net.forward_laplacian(batch, &codes, &f.metric).unwrap();
            loss::viscous(&out, &laps, targets, &f.metric, gamma).unwrap()
        }
    }
}

fn random_targets(n: usize, seed: u64) -> SpeedTargets {
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    let speeds: Vec<f64> = (0..2 * n).map(|_| rng.random_range(0.1..1.0)).collect();
    SpeedTargets {
        start: Tensor::from_vec(speeds[..n].to_vec(), (n, 1), &Device::Cpu).unwrap(),
        goal: Tensor::from_vec(speeds[n..].to_vec(), (n, 1), &Device::Cpu).unwrap(),
    }
}

#[test]
fn loss_weight_gradients_match_finite_differences() {
    let f = fixture(DType::F64);
    let (starts, goals, objects) = random_pairs(8, 3);
    let batch =
        PairBatch::new(&starts, &goals, &objects, &f.metric, DType::F64, &Device::Cpu).unwrap();
    let targets = random_targets(8, 4);
    // NTFields, POM-NeTF with a visible Dirichlet term, P-NTFields with a visible viscosity.
    for obj in [Objective::Dirichlet(0.0), Objective::Dirichlet(0.1), Objective::Viscous(0.05)] {
        let grads = loss_tensor(&f, &batch, &targets, obj).backward().unwrap();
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
                let value = || loss_tensor(&f, &batch, &targets, obj).to_scalar::<f64>().unwrap();
                set(h);
                let plus = value();
                set(-h);
                let minus = value();
                set(0.0);
                let fd = (plus - minus) / (2.0 * h);
                let err = (grad[j] - fd).abs() / fd.abs().max(1e-4);
                assert!(
                    err < 1e-5,
                    "{obj:?}: d loss / d {name}[{j}]: {} vs {fd} ({err:e})",
                    grad[j]
                );
                checked += 1;
            }
        }
        assert!(checked >= 20, "checked {checked} weights");
    }
}

#[test]
fn forward_mode_gradients_equal_the_reverse_pass() {
    let f = fixture(DType::F64);
    let (starts, goals, objects) = random_pairs(16, 6);
    let batch =
        PairBatch::new(&starts, &goals, &objects, &f.metric, DType::F64, &Device::Cpu).unwrap();
    let codes = f.net.shape_codes(&f.shapes).unwrap();
    let reverse = f.net.forward(&batch, &codes).unwrap();
    let (forward, _) = f.net.forward_laplacian(&batch, &codes, &f.metric).unwrap();
    let flat = |t: &Tensor| t.flatten_all().unwrap().to_vec1::<f64>().unwrap();
    for (what, a, b) in [
        ("T", &reverse.time, &forward.time),
        ("dT/dp_s", &reverse.grad_start, &forward.grad_start),
        ("dT/dp_g", &reverse.grad_goal, &forward.grad_goal),
    ] {
        for (x, y) in flat(a).iter().zip(flat(b)) {
            assert!((x - y).abs() <= 1e-10 * x.abs().max(1.0), "{what}: {x} vs {y}");
        }
    }
}

#[test]
fn tau_laplacians_match_finite_differences() {
    let f = fixture(DType::F64);
    let (starts, goals, objects) = random_pairs(12, 7);
    let batch =
        PairBatch::new(&starts, &goals, &objects, &f.metric, DType::F64, &Device::Cpu).unwrap();
    let codes = f.net.shape_codes(&f.shapes).unwrap();
    let (_, laps) = f.net.forward_laplacian(&batch, &codes, &f.metric).unwrap();
    let lap_start = laps.start.flatten_all().unwrap().to_vec1::<f64>().unwrap();
    let lap_goal = laps.goal.flatten_all().unwrap().to_vec1::<f64>().unwrap();
    let tau = |s: Pose, g: Pose, o: u32| {
        let b = PairBatch::new(&[s], &[g], &[o], &f.metric, DType::F64, &Device::Cpu).unwrap();
        f.net.forward(&b, &codes).unwrap().tau.flatten_all().unwrap().to_vec1::<f64>().unwrap()[0]
    };
    // Second differences along each metric-orthonormal axis e_i / w_i, Richardson-extrapolated
    // from steps h and 2h so the O(h^2) truncation cancels.
    let w = f.metric.rot_weight;
    let second_differences = |s: Pose, g: Pose, o: u32, h: f64| {
        let (mut fd_s, mut fd_g) = (0.0, 0.0);
        let mid = tau(s, g, o);
        for k in 0..POSE_DIM {
            let mut step = [0.0; POSE_DIM];
            step[k] = if k < 3 { h } else { h / w };
            let neg = step.map(|v| -v);
            fd_s += (tau(s.offset(&step), g, o) - 2.0 * mid + tau(s.offset(&neg), g, o)) / (h * h);
            fd_g += (tau(s, g.offset(&step), o) - 2.0 * mid + tau(s, g.offset(&neg), o)) / (h * h);
        }
        (fd_s, fd_g)
    };
    let h = 2e-4;
    let mut checked = 0;
    for i in 0..starts.len() {
        let (s, g, o) = (starts[i], goals[i], objects[i]);
        let (s1, g1) = second_differences(s, g, o, h);
        let (s2, g2) = second_differences(s, g, o, 2.0 * h);
        // tau is smooth except where max/min of the embeddings switch; a stencil straddling
        // such a kink shows as disagreeing step sizes, and the pair is not a fair test.
        let scale = s1.abs().max(g1.abs()).max(1e-2);
        if (s1 - s2).abs().max((g1 - g2).abs()) > 1e-3 * scale {
            continue;
        }
        let (fd_s, fd_g) = ((4.0 * s1 - s2) / 3.0, (4.0 * g1 - g2) / 3.0);
        // Second differences lose about 1e-16 / h^2 absolutely; compare on the Laplacians' scale.
        for (what, got, want) in [("start", lap_start[i], fd_s), ("goal", lap_goal[i], fd_g)] {
            let err = (got - want).abs() / scale;
            assert!(err < 1e-5, "lap tau wrt p_{what}[{i}]: {got} vs {want} ({err:e})");
        }
        checked += 1;
    }
    assert!(checked >= 9, "only {checked} of {} pairs away from max/min kinks", starts.len());
}

#[test]
fn viscous_loss_without_viscosity_is_eq_12() {
    let f = fixture(DType::F64);
    let (starts, goals, objects) = random_pairs(8, 8);
    let batch =
        PairBatch::new(&starts, &goals, &objects, &f.metric, DType::F64, &Device::Cpu).unwrap();
    let targets = random_targets(8, 9);
    let plain = loss_tensor(&f, &batch, &targets, Objective::Dirichlet(0.0));
    let viscous0 = loss_tensor(&f, &batch, &targets, Objective::Viscous(0.0));
    let viscous = loss_tensor(&f, &batch, &targets, Objective::Viscous(0.05));
    let v = |t: &Tensor| t.to_scalar::<f64>().unwrap();
    assert!((v(&plain) - v(&viscous0)).abs() < 1e-12, "{} vs {}", v(&plain), v(&viscous0));
    assert!((v(&plain) - v(&viscous)).abs() > 1e-6, "gamma 0.05 must change the loss");
}

#[test]
fn same_seed_same_weights() {
    let a = fixture(DType::F32);
    let b = fixture(DType::F32);
    let (s, g, o) = random_pairs(8, 5);
    assert_eq!(times(&a, &s, &g, &o), times(&b, &s, &g, &o));
}
