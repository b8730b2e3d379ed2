use super::*;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

#[test]
fn uniform_rotation_is_uniform() {
    // The mean of R e_z over uniform rotations is zero; each component's variance is 1/3.
    let mut rng = ChaCha8Rng::seed_from_u64(1);
    let n = 20_000;
    let mut mean = Vector3::zeros();
    let mut sq = Vector3::zeros();
    for _ in 0..n {
        let v = uniform_rotation(&mut rng) * Vector3::z();
        mean += v;
        sq += v.component_mul(&v);
    }
    mean /= n as Real;
    sq /= n as Real;
    assert!(mean.norm() < 0.02, "mean {mean:?}");
    for i in 0..3 {
        assert!((sq[i] - 1.0 / 3.0).abs() < 0.02, "second moment {sq:?}");
    }
}

#[test]
fn pairs_lie_in_the_workspace_and_starts_near_obstacles() {
    let scene = Scene::builtin("tabletop").unwrap();
    let object = Object::builtin("004_sugar_box").unwrap();
    let cfg = PairSamplerConfig { near_fraction: 1.0, ..PairSamplerConfig::default() };
    let mut rng = ChaCha8Rng::seed_from_u64(3);
    for _ in 0..200 {
        let (s, g) = sample_pair(&scene, &object, &cfg, &mut rng);
        assert!(scene.in_workspace(&s) && scene.in_workspace(&g));
        assert!(distance(&scene, &object, &s).abs() <= cfg.near_band);
        assert!(s.translation_distance(&g) <= cfg.goal_max_translation + 1e-12);
        assert!(s.rotation_angle(&g) <= cfg.goal_max_rotation + 1e-9);
    }
}

#[test]
fn same_seed_same_pairs() {
    let scene = Scene::builtin("cabinet").unwrap();
    let object = Object::builtin("004_sugar_box").unwrap();
    let cfg = PairSamplerConfig::default();
    let draw = |seed| {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        (0..50).map(|_| sample_pair(&scene, &object, &cfg, &mut rng)).collect::<Vec<_>>()
    };
    assert_eq!(draw(11), draw(11));
    assert_ne!(draw(11), draw(12));
}

#[test]
fn valid_pose_is_valid() {
    let scene = Scene::builtin("u_tunnel").unwrap();
    let object = Object::builtin("004_sugar_box").unwrap();
    let mut rng = ChaCha8Rng::seed_from_u64(5);
    let (pose, s) = valid_pose(&scene, &object, &crate::AlwaysReachable, 10_000, &mut rng).unwrap();
    assert!(s.is_valid() && scene.in_workspace(&pose));
    assert!(distance(&scene, &object, &pose) > 0.0);
}
