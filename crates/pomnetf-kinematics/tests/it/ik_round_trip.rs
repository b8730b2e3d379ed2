//! IK round trip: for random configurations q within the limits, IK(FK(q)) from a random seed
//! reaches the pose within tolerance (at least 99% of cases), and failures are values.

use pomnetf_kinematics::ik::{self, IkOutcome, TrajectoryOutcome};
use pomnetf_kinematics::{IkConfig, Residual, Robot, tool_pose};
use proptest::prelude::*;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

#[test]
fn ik_of_fk_round_trip_from_random_seeds() {
    let robot = Robot::panda();
    let cfg = IkConfig::default();
    let mut rng = ChaCha8Rng::seed_from_u64(2024);
    let n = 500;
    let mut solved = 0;
    let mut failures = Vec::new();
    for case in 0..n {
        let q = robot.random_q(&mut rng);
        let seed = robot.random_q(&mut rng);
        let target = tool_pose(&robot, &q);
        let cfg = IkConfig { seed: case, ..cfg.clone() };
        match ik::solve(&robot, &target, Some(&seed), &cfg).unwrap() {
            IkOutcome::Solved(s) => {
                let r = Residual::between(&tool_pose(&robot, &s.q), &target);
                assert!(r.within(&cfg), "case {case}: a solution outside the tolerances: {r:?}");
                assert!(robot.within_limits(&s.q), "case {case}: a solution outside the limits");
                solved += 1;
            }
            IkOutcome::Failed(f) => failures.push((case, f.residual)),
        }
    }
    let rate = solved as f64 / n as f64;
    eprintln!("IK round trip: {solved}/{n} solved ({:.1}%), failures {failures:?}", 100.0 * rate);
    assert!(rate >= 0.99, "IK round trip rate {rate}: failures {failures:?}");
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 64, ..ProptestConfig::default() })]

    /// The property form, over proptest's own inputs: a warm start near the answer converges
    /// without restarts.
    #[test]
    fn warm_ik_from_a_nearby_seed_converges(
        u in proptest::collection::vec(0.05f64..0.95, 7),
        du in proptest::collection::vec(-0.05f64..0.05, 7),
    ) {
        let robot = Robot::panda();
        let q: Vec<f64> = robot.joints().iter().zip(&u).map(|(j, u)| j.lower + u * (j.upper - j.lower)).collect();
        let seed: Vec<f64> = q.iter().zip(&du).map(|(a, d)| a + d).collect();
        let target = tool_pose(&robot, &q);
        let cfg = IkConfig { restarts: 0, ..IkConfig::default() };
        let outcome = ik::solve(&robot, &target, Some(&seed), &cfg).unwrap();
        prop_assert!(matches!(outcome, IkOutcome::Solved(_)), "{outcome:?}");
    }
}

#[test]
fn trajectory_ik_follows_a_line_and_reports_the_first_unreachable_target() {
    let robot = Robot::panda();
    let start = vec![0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785];
    let home = tool_pose(&robot, &start);
    // 20 cm along y in 1 cm steps, then a jump 2 m away.
    let mut targets: Vec<_> = (0..=20)
        .map(|i| {
            let mut t = home;
            t.translation.vector.y += 0.01 * i as f64;
            t
        })
        .collect();
    let cfg = IkConfig::default();
    match ik::solve_trajectory(&robot, &targets, &start, &cfg, 0.2).unwrap() {
        TrajectoryOutcome::Solved(qs) => {
            assert_eq!(qs.len(), targets.len());
            for w in qs.windows(2) {
                let step = w[0].iter().zip(&w[1]).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
                assert!(step <= 0.2, "continuity: {step}");
            }
        }
        TrajectoryOutcome::Failed(f) => panic!("{f:?}"),
    }
    match ik::solve_trajectory(&robot, &targets, &start, &cfg, 0.001).unwrap() {
        TrajectoryOutcome::Failed(f) => {
            assert_eq!(f.index, 1, "1 cm needs more than 0.001 rad somewhere");
            assert!(matches!(f.kind, ik::TrajectoryFailureKind::Jump { max: 0.001, .. }), "{f:?}");
        }
        TrajectoryOutcome::Solved(_) => panic!("the continuity bound was not enforced"),
    }
    let mut far = home;
    far.translation.vector.x += 2.0;
    targets.insert(12, far);
    match ik::solve_trajectory(&robot, &targets, &start, &IkConfig { restarts: 3, ..cfg }, 0.2)
        .unwrap()
    {
        TrajectoryOutcome::Failed(f) => {
            assert_eq!(f.index, 12);
            assert_eq!(f.solved.len(), 12);
        }
        TrajectoryOutcome::Solved(_) => panic!("a target 2 m away was reached"),
    }
}
