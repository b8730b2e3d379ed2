use super::*;
use pomnetf_geometry::{Object, Scene};
use rand::SeedableRng;

fn evaluator() -> FieldEvaluator {
    let scene = Scene::builtin("cabinet").unwrap();
    let config = ModelConfig::default();
    let varmap = VarMap::new();
    let norm = PoseNormalization::from_workspace(&scene.workspace, config.angle_feature_scale);
    let net = TimeFieldNet::new(&config, norm, &varmap, DType::F32, &Device::Cpu).unwrap();
    FieldEvaluator::new(&net, &varmap).unwrap()
}

#[test]
fn agrees_with_candle() {
    let eval = evaluator();
    let scene = Scene::builtin("cabinet").unwrap();
    let mug = Object::builtin("025_mug").unwrap();
    let field = eval.bind(mug.cloud()).unwrap();
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(1);
    let mut draw = || pomnetf_geometry::sample::uniform_pose(&scene.workspace, &mut rng);
    let starts: Vec<Pose> = (0..64).map(|_| draw()).collect();
    let goals: Vec<Pose> = (0..64).map(|_| draw()).collect();
    let mut fast = vec![TimeSample::default(); 64];
    field.eval_batch(&starts, &goals, &mut fast);
    let reference = candle_reference(&field, &starts, &goals).unwrap();
    let metric = field.metric();
    for (i, (a, b)) in fast.iter().zip(&reference).enumerate() {
        assert!(
            (a.time - b.time).abs() <= 1e-5 * b.time.abs(),
            "pair {i}: T {} vs {}",
            a.time,
            b.time
        );
        for (ga, gb) in [(&a.grad_start, &b.grad_start), (&a.grad_goal, &b.grad_goal)] {
            let scale = metric.dual_norm(gb);
            for k in 0..POSE_DIM {
                assert!(
                    (ga[k] - gb[k]).abs() <= 1e-5 * scale,
                    "pair {i}: grad[{k}] {} vs {}",
                    ga[k],
                    gb[k]
                );
            }
        }
        let single = field.eval(&starts[i], &goals[i]);
        assert_eq!(single, *a, "one pair at a time gives the batch's numbers");
    }
}

#[test]
fn symmetric_like_the_network() {
    let eval = evaluator();
    let field = eval.bind(Object::builtin("004_sugar_box").unwrap().cloud()).unwrap();
    let a = Pose::new(0.5, 0.1, 0.3, 0.2, -0.4, 1.0);
    let b = Pose::new(0.7, -0.2, 0.2, -1.0, 0.3, -2.5);
    let (ab, ba) = (field.eval(&a, &b), field.eval(&b, &a));
    assert_eq!(ab.time, ba.time);
    // The gradients agree up to the rounding of the wrapped angle differences.
    for k in 0..POSE_DIM {
        assert!((ab.grad_start[k] - ba.grad_goal[k]).abs() < 1e-12, "component {k}");
        assert!((ab.grad_goal[k] - ba.grad_start[k]).abs() < 1e-12, "component {k}");
    }
}
