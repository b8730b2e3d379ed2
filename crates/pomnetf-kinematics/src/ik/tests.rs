use super::*;
use crate::fk::tool_pose;
use pomnetf_geometry::math::{Translation3, UnitQuaternion};

fn ready() -> Vec<Real> {
    vec![0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785]
}

#[test]
fn warm_start_converges_in_a_few_iterations() {
    let robot = Robot::panda();
    let q = ready();
    let mut target = tool_pose(&robot, &q);
    target.translation.vector += nalgebra::Vector3::new(0.03, -0.02, 0.01);
    let cfg = IkConfig { restarts: 0, ..IkConfig::default() };
    let IkOutcome::Solved(s) = solve(&robot, &target, Some(&q), &cfg).unwrap() else {
        panic!("a 4 cm step from the ready pose is reachable");
    };
    assert_eq!(s.attempts, 1);
    assert!(s.iterations <= 10, "{} iterations", s.iterations);
    let r = Residual::between(&tool_pose(&robot, &s.q), &target);
    assert!(r.within(&cfg), "{r:?}");
    assert!((r.position - s.residual.position).abs() < 1e-12, "{r:?} vs {:?}", s.residual);
    assert!((r.orientation - s.residual.orientation).abs() < 1e-9, "{r:?} vs {:?}", s.residual);
}

#[test]
fn solutions_respect_the_joint_limits() {
    let robot = Robot::panda();
    let mut rng = ChaCha8Rng::seed_from_u64(3);
    let mut solved = 0;
    for case in 0..50 {
        let target = tool_pose(&robot, &robot.random_q(&mut rng));
        let cfg = IkConfig { seed: case, ..IkConfig::default() };
        match solve(&robot, &target, None, &cfg).unwrap() {
            IkOutcome::Solved(s) => {
                assert!(robot.within_limits(&s.q));
                solved += 1;
            }
            IkOutcome::Failed(f) => assert!(robot.within_limits(&f.best_q)),
        }
    }
    // The targets are reachable (FK of configurations within the limits): the limits are
    // checked on solutions, not only on failures.
    assert_eq!(solved, 50, "every reachable target is solved with these seeds");
}

#[test]
fn same_seed_same_answer() {
    let robot = Robot::panda();
    let target = Isometry3::from_parts(
        Translation3::new(0.4, 0.3, 0.3),
        UnitQuaternion::from_euler_angles(std::f64::consts::PI, 0.0, 0.5),
    );
    let cfg = IkConfig { seed: 11, ..IkConfig::default() };
    let a = solve(&robot, &target, None, &cfg).unwrap();
    let b = solve(&robot, &target, None, &cfg).unwrap();
    assert_eq!(a, b);
    assert!(a.solution().is_some());
}

#[test]
fn non_finite_target_is_an_error() {
    let robot = Robot::panda();
    let target =
        Isometry3::from_parts(Translation3::new(Real::NAN, 0.0, 0.5), UnitQuaternion::identity());
    let err = solve(&robot, &target, None, &IkConfig::default()).unwrap_err().to_string();
    assert!(err.contains("target.x"), "{err}");
    let err = solve_trajectory(
        &robot,
        &[Isometry3::identity(), target],
        &ready(),
        &IkConfig::default(),
        0.1,
    )
    .unwrap_err()
    .to_string();
    assert!(err.contains("targets[1].x"), "{err}");
}

#[test]
fn residual_is_distance_and_angle() {
    let a = Isometry3::identity();
    let b = Isometry3::from_parts(
        Translation3::new(0.003, 0.004, 0.0),
        UnitQuaternion::from_axis_angle(&nalgebra::Vector3::z_axis(), 0.02),
    );
    let r = Residual::between(&a, &b);
    assert!((r.position - 0.005).abs() < 1e-15);
    assert!((r.orientation - 0.02).abs() < 1e-12);
    assert!(!r.within(&IkConfig::default()));
}

/// The round trip at scale (`cargo test -p pomnetf-kinematics -- --ignored`): 5000 random
/// configurations, each solved from a random seed; prints the rate and the mean cost.
#[test]
#[ignore = "slow: 5000 IK solves with restarts"]
fn slow_round_trip_5000() {
    let robot = Robot::panda();
    let n = 5000;
    let mut rng = ChaCha8Rng::seed_from_u64(2024);
    let (mut fails, mut attempts, mut iterations) = (0, 0, 0);
    let started = std::time::Instant::now();
    for case in 0..n {
        let target = tool_pose(&robot, &robot.random_q(&mut rng));
        let seed = robot.random_q(&mut rng);
        let cfg = IkConfig { seed: case, ..IkConfig::default() };
        match solve(&robot, &target, Some(&seed), &cfg).unwrap() {
            IkOutcome::Solved(s) => {
                attempts += s.attempts;
                iterations += s.iterations;
            }
            IkOutcome::Failed(_) => fails += 1,
        }
    }
    let per = started.elapsed().as_secs_f64() * 1e6 / n as f64;
    eprintln!(
        "IK round trip: {} of {n} solved, {:.2} attempts and {:.1} iterations on average, {per:.1} us per solve",
        n - fails,
        attempts as f64 / n as f64,
        iterations as f64 / n as f64
    );
    assert!(fails * 100 <= n, "{fails} failures");
}

#[test]
fn unusable_settings_are_errors() {
    let robot = Robot::panda();
    let target = tool_pose(&robot, &ready());
    for (cfg, what) in [
        (IkConfig { position_tolerance: 0.0, ..IkConfig::default() }, "ik.position_tolerance"),
        (IkConfig { max_step: Real::NAN, ..IkConfig::default() }, "ik.max_step"),
        (IkConfig { damping: -1.0, ..IkConfig::default() }, "ik.damping"),
    ] {
        let err = solve(&robot, &target, None, &cfg).unwrap_err().to_string();
        assert!(err.contains(what), "{err}");
    }
}

#[test]
fn the_unrolled_spd_solve_matches_nalgebras_cholesky() {
    use nalgebra::{Matrix6, Vector6};
    use rand::{Rng, SeedableRng};
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(9);
    for _ in 0..100 {
        let m = Matrix6::<Real>::from_fn(|_, _| rng.random_range(-1.0..1.0));
        let a = m * m.transpose() + Matrix6::identity() * 1e-3;
        let e = Vector6::<Real>::from_fn(|_, _| rng.random_range(-1.0..1.0));
        let ours = super::solve_spd6(&a, &e).unwrap();
        let theirs = a.cholesky().unwrap().solve(&e);
        assert!((ours - theirs).norm() <= 1e-9 * theirs.norm().max(1.0), "{ours} vs {theirs}");
        assert!((a * ours - e).norm() < 1e-8);
    }
    // Not positive definite: refused.
    let mut a = Matrix6::<Real>::identity();
    a[(3, 3)] = -1.0;
    assert!(super::solve_spd6(&a, &Vector6::zeros()).is_none());
}
