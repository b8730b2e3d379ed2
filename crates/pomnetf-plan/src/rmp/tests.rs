use super::*;
use pomnetf_geometry::math::{Translation3, UnitQuaternion, Vector3};
use pomnetf_kinematics::IkConfig;
use pomnetf_kinematics::ik::{TrajectoryOutcome, solve_trajectory};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// The Panda's ready configuration (tool about 0.3 m in front of the base, 0.5 m up).
fn ready() -> Vec<Real> {
    vec![0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785]
}

/// `n` configurations evenly from `a` to `b`, both included.
fn line(a: &[Real], b: &[Real], n: usize) -> Vec<Vec<Real>> {
    (0..n)
        .map(|i| {
            let s = i as Real / (n - 1) as Real;
            a.iter().zip(b).map(|(x, y)| x + (y - x) * s).collect()
        })
        .collect()
}

/// The sum of squared second differences of `path` resampled at equal joint-space arc length
/// `h` (Euclidean norm over the joints), so that paths with different numbers of configurations
/// compare: a corner of angle theta costs about `(h theta)^2`, a smooth bend `h^4 kappa^2` per
/// sample.
fn roughness(path: &[Vec<Real>], h: Real) -> Real {
    let norm = |a: &[Real], b: &[Real]| -> Real {
        a.iter().zip(b).map(|(x, y)| (x - y).powi(2)).sum::<Real>().sqrt()
    };
    let mut samples: Vec<Vec<Real>> = vec![path[0].clone()];
    let mut carry = 0.0; // arc length since the last sample
    for w in path.windows(2) {
        let len = norm(&w[0], &w[1]);
        let mut at = h - carry;
        while at <= len {
            let s = at / len;
            samples.push(w[0].iter().zip(&w[1]).map(|(x, y)| x + (y - x) * s).collect());
            at += h;
        }
        carry = len - (at - h);
    }
    samples
        .windows(3)
        .map(|w| (0..w[0].len()).map(|j| (w[2][j] - 2.0 * w[1][j] + w[0][j]).powi(2)).sum::<Real>())
        .sum()
}

/// The properties every smoothed report has: it starts at the first waypoint and ends exactly
/// at the last, stays within the limits, moves at most `max_joint_step` per configuration, and
/// its progress runs monotonically from 0 to the last waypoint's index.
#[track_caller]
fn check_shape(robot: &Robot, waypoints: &[Vec<Real>], report: &RmpReport, cfg: &RmpConfig) {
    let traj = &report.trajectory;
    assert!(report.stats.smoothed(), "{:?}", report.stats);
    assert_eq!(traj.first(), waypoints.first());
    assert_eq!(traj.last(), waypoints.last(), "ends exactly at the last waypoint");
    for q in traj {
        assert!(robot.within_limits(q), "{q:?} is outside the limits");
    }
    for w in traj.windows(2) {
        assert!(max_abs_diff(&w[0], &w[1]) <= cfg.max_joint_step + 1e-12);
    }
    assert_eq!(report.progress.len(), traj.len());
    assert_eq!(report.progress.first(), Some(&0.0));
    assert_eq!(report.progress.last(), Some(&((waypoints.len() - 1) as Real)));
    assert!(report.progress.windows(2).all(|p| p[0] <= p[1]), "progress is monotone");
    assert!(report.stats.max_position_deviation <= cfg.max_position_deviation);
    assert!(report.stats.max_rotation_deviation <= cfg.max_rotation_deviation);
}

/// A bound-free configuration, for tests about the shape of the motion alone.
fn unbounded() -> RmpConfig {
    RmpConfig {
        max_position_deviation: Real::INFINITY,
        max_rotation_deviation: Real::INFINITY,
        ..RmpConfig::default()
    }
}

/// A straight joint-space line from `ready` with seeded noise of `amplitude` (rad) on every
/// joint of every waypoint but the ends.
fn jagged(n: usize, amplitude: Real, seed: u64) -> Vec<Vec<Real>> {
    let a = ready();
    let b: Vec<Real> =
        a.iter().zip([0.6, 0.3, -0.4, 0.5, 0.4, -0.3, 0.5]).map(|(x, d)| x + d).collect();
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut res = line(&a, &b, n);
    for q in &mut res[1..n - 1] {
        for v in q.iter_mut() {
            *v += rng.random_range(-amplitude..=amplitude);
        }
    }
    res
}

#[test]
fn jagged_waypoints_come_out_smooth() {
    let robot = Robot::panda();
    let waypoints = jagged(100, 0.01, 7);
    let cfg = unbounded();
    let report = smooth_segment(&robot, &waypoints, &cfg);
    check_shape(&robot, &waypoints, &report, &cfg);
    let (before, after) = (roughness(&waypoints, 0.005), roughness(&report.trajectory, 0.005));
    assert!(after < 0.05 * before, "roughness {before:.3e} -> {after:.3e}");
    // The smoothed path stays near the noisy line: within the noise, not beyond.
    assert!(report.stats.max_position_deviation < 0.03, "{:?}", report.stats);
}

#[test]
fn a_straight_segment_stays_straight() {
    let robot = Robot::panda();
    let a = ready();
    let b: Vec<Real> =
        a.iter().zip([0.5, 0.2, -0.3, 0.4, 0.3, -0.2, 0.6]).map(|(x, d)| x + d).collect();
    let waypoints = line(&a, &b, 60);
    let cfg = RmpConfig::default();
    let report = smooth_segment(&robot, &waypoints, &cfg);
    check_shape(&robot, &waypoints, &report, &cfg);
    let ab: Vec<Real> = a.iter().zip(&b).map(|(x, y)| y - x).collect();
    let ab2: Real = ab.iter().map(|v| v * v).sum();
    let mut prev_s = 0.0;
    for q in &report.trajectory {
        let s = q.iter().zip(&a).zip(&ab).map(|((q, a), d)| (q - a) * d).sum::<Real>() / ab2;
        let off =
            q.iter().zip(&a).zip(&ab).map(|((q, a), d)| (q - a - s * d).powi(2)).sum::<Real>();
        assert!(off.sqrt() < 1e-9, "{q:?} is {:.2e} off the line", off.sqrt());
        assert!(s >= prev_s - 1e-12 && s <= 1.0 + 1e-12, "moves forward along the line: {s}");
        prev_s = s;
    }
    // The tool follows its own path closely.
    assert!(report.stats.max_position_deviation < 1e-3, "{:?}", report.stats);
}

/// Joint 4 of the Panda (upper limit -0.0698 rad) runs to its limit, along it and back: the
/// waypoints touch the limit; the motion keeps strictly inside without clamping, and close enough
/// to the waypoints to meet the default deviation bounds.
#[test]
fn the_limit_policy_keeps_a_grazing_motion_inside() {
    let robot = Robot::panda();
    let upper = robot.joints()[3].upper;
    let mut a = ready();
    a[3] = upper - 0.4;
    let mut b = a.clone();
    b[3] = upper;
    b[0] += 0.3;
    let mut c = b.clone();
    c[0] += 0.3;
    let mut d = c.clone();
    d[3] = upper - 0.4;
    d[0] += 0.3;
    let mut waypoints = line(&a, &b, 30);
    waypoints.extend(line(&b, &c, 30).into_iter().skip(1));
    waypoints.extend(line(&c, &d, 30).into_iter().skip(1));
    let cfg = RmpConfig::default();
    let report = smooth_segment(&robot, &waypoints, &cfg);
    check_shape(&robot, &waypoints, &report, &cfg);
    assert_eq!(report.stats.limit_clamps, 0);
    let closest = report.trajectory.iter().map(|q| upper - q[3]).fold(Real::INFINITY, Real::min);
    assert!(closest > 1e-3 && closest < cfg.limit_clearance, "closest approach {closest}");

    // Waypoints that reach past the limit (a sloppy upstream): the motion still stays inside,
    // and only the limit policy keeps it from being clamped.
    let cfg = unbounded();
    let mut past = waypoints.clone();
    for q in &mut past[25..65] {
        q[3] = upper + 0.05;
    }
    let report = smooth_segment(&robot, &past, &cfg);
    check_shape(&robot, &past, &report, &cfg);
    assert_eq!(report.stats.limit_clamps, 0);
    let off = RmpConfig { limit_weight: 0.0, ..cfg };
    let report = smooth_segment(&robot, &past, &off);
    assert!(report.stats.limit_clamps > 0, "without the policy the state hits the limit");
}

#[test]
fn smoothing_is_deterministic() {
    let robot = Robot::panda();
    let waypoints = jagged(80, 0.01, 3);
    let cfg = unbounded();
    let a = smooth_segment(&robot, &waypoints, &cfg);
    let b = smooth_segment(&robot, &waypoints, &cfg);
    assert_eq!(a, b);
}

/// The tool's path: a quarter circle of radius 0.15 m in a horizontal plane from the ready
/// pose's tool frame, the tool turning 0.6 rad about the vertical as it goes; one IK waypoint
/// per 2.4 mm of arc (100 waypoints), as OManip solves a dense object path.
fn arc_waypoints(robot: &Robot) -> Vec<Vec<Real>> {
    let start = tool_pose(robot, &ready());
    let center = start.translation.vector - Vector3::new(0.15, 0.0, 0.0);
    let targets: Vec<Isometry3<Real>> = (0..100)
        .map(|i| {
            let t = i as Real / 99.0 * std::f64::consts::FRAC_PI_2;
            let p = center + 0.15 * Vector3::new(t.cos(), t.sin(), 0.0);
            let turn = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), 0.6 * t / 1.57);
            Isometry3::from_parts(Translation3::from(p), turn * start.rotation)
        })
        .collect();
    match solve_trajectory(robot, &targets, &ready(), &IkConfig::default(), 0.3).unwrap() {
        TrajectoryOutcome::Solved(path) => path,
        TrajectoryOutcome::Failed(f) => panic!("the arc is reachable: {f:?}"),
    }
}

#[test]
fn a_realistic_segment_stays_within_the_deviation_bounds() {
    let robot = Robot::panda();
    let waypoints = arc_waypoints(&robot);
    let cfg = RmpConfig::default();
    let report = smooth_segment(&robot, &waypoints, &cfg);
    check_shape(&robot, &waypoints, &report, &cfg);
    assert_eq!(report.stats.limit_clamps, 0);
    // The object poses at the trajectory's progress put the hand within the validator's
    // tolerance (5 mm, 0.05 rad) of where the grasp wants it; here the "object" is the tool.
    let poses: Vec<Pose> =
        waypoints.iter().map(|q| Pose::from_isometry(&tool_pose(&robot, q))).collect();
    let held = poses_at(&poses, &report.progress);
    assert_eq!(held.first(), poses.first());
    assert_eq!(held.last(), poses.last());
    for (q, want) in report.trajectory.iter().zip(&held) {
        let got = tool_pose(&robot, q);
        let want = want.to_isometry();
        let (position, rotation) = pose_gap(&got, &want);
        assert!(position <= cfg.max_position_deviation + 1e-6, "{position}");
        assert!(rotation <= cfg.max_rotation_deviation + 1e-6, "{rotation}");
    }
}

#[test]
fn a_bound_that_cannot_be_met_returns_the_waypoints() {
    let robot = Robot::panda();
    let waypoints = jagged(50, 0.01, 1);
    let cfg = RmpConfig { max_position_deviation: 1e-6, ..RmpConfig::default() };
    let report = smooth_segment(&robot, &waypoints, &cfg);
    assert_eq!(report.trajectory, waypoints);
    assert_eq!(report.progress, (0..50).map(|i| i as Real).collect::<Vec<_>>());
    assert_eq!(report.stats.attempts, 1 + cfg.tighten_attempts);
    let RmpStatus::Unchanged { reason: Fallback::Deviation { position, .. } } = report.stats.status
    else {
        panic!("{:?}", report.stats);
    };
    assert!(position > 1e-6);
}

#[test]
fn bad_input_returns_the_waypoints_with_the_reason() {
    let robot = Robot::panda();
    let mut waypoints = jagged(10, 0.0, 0);
    let cfg = RmpConfig::default();
    let check = |waypoints: &[Vec<Real>], cfg: &RmpConfig, want: Fallback| {
        let report = smooth_segment(&robot, waypoints, cfg);
        // Debug text, so that NaN compares equal to NaN.
        assert_eq!(format!("{:?}", report.trajectory), format!("{waypoints:?}"));
        assert_eq!(report.stats.status, RmpStatus::Unchanged { reason: want });
    };
    check(
        &waypoints,
        &RmpConfig { dt: 0.0, ..cfg },
        Fallback::InvalidConfig { field: "dt".into() },
    );
    check(
        &waypoints,
        &RmpConfig { max_position_deviation: Real::NAN, ..cfg },
        Fallback::InvalidConfig { field: "max_position_deviation".into() },
    );
    let steps = RmpConfig { max_steps: 3, tighten_attempts: 0, ..cfg };
    let report = smooth_segment(&robot, &waypoints, &steps);
    assert!(matches!(
        report.stats.status,
        RmpStatus::Unchanged { reason: Fallback::NotSettled { .. } }
    ));
    waypoints[4][2] = Real::NAN;
    check(&waypoints, &cfg, Fallback::InvalidWaypoint { index: 4 });
    waypoints[4] = vec![0.0; 3];
    check(&waypoints, &cfg, Fallback::InvalidWaypoint { index: 4 });
    // Zero or one waypoint: nothing to smooth.
    for n in 0..2 {
        let report = smooth_segment(&robot, &waypoints[..n], &cfg);
        assert!(report.stats.smoothed());
        assert_eq!(report.trajectory, &waypoints[..n]);
    }
}

/// Figures for the notes: `cargo test -p pomnetf-plan rmp::tests::figures -- --nocapture`.
/// The smoother on a smooth arc and on a jagged path: it keeps the smooth one smooth and within
/// its deviation bounds, and takes the jagged one's roughness down by two orders of magnitude
/// (measured: 3.6e-3 to 2.0e-5), ends kept.
#[test]
fn the_smoother_keeps_an_arc_smooth_and_smooths_a_jagged_path() {
    let robot = Robot::panda();
    let waypoints = arc_waypoints(&robot);
    let cfg = RmpConfig::default();
    let report = smooth_segment(&robot, &waypoints, &cfg);
    let stats = &report.stats;
    assert_eq!(stats.status, RmpStatus::Smoothed, "{stats:?}");
    assert!(stats.max_position_deviation <= cfg.max_position_deviation, "{stats:?}");
    assert!(stats.max_rotation_deviation <= cfg.max_rotation_deviation, "{stats:?}");
    assert_eq!(report.trajectory.first(), waypoints.first());
    assert_eq!(report.trajectory.last(), waypoints.last());
    let (before, after) = (roughness(&waypoints, 0.005), roughness(&report.trajectory, 0.005));
    // 3.4e-7 before, 5.4e-7 after (measured): resampled, still smooth.
    assert!(after < 2e-6, "arc roughness {before:.3e} -> {after:.3e}");

    let jag = jagged(100, 0.01, 7);
    let report = smooth_segment(&robot, &jag, &unbounded());
    assert_eq!(report.stats.status, RmpStatus::Smoothed, "{:?}", report.stats);
    assert_eq!(report.trajectory.first(), jag.first());
    assert_eq!(report.trajectory.last(), jag.last());
    let (before, after) = (roughness(&jag, 0.005), roughness(&report.trajectory, 0.005));
    assert!(after < before / 100.0, "jagged roughness {before:.3e} -> {after:.3e}");
}

#[test]
fn poses_at_interpolates_the_object_path() {
    let poses = [
        Pose::new(0.0, 0.0, 0.0, 0.0, 0.0, 0.0),
        Pose::new(0.1, 0.0, 0.0, 0.0, 0.0, 1.0),
        Pose::new(0.1, 0.2, 0.0, 0.0, 0.0, 1.0),
    ];
    let got = poses_at(&poses, &[0.0, 0.5, 1.0, 1.25, 2.0, 7.0, Real::NAN]);
    let want = [
        poses[0],
        poses[0].interpolate(&poses[1], 0.5),
        poses[1],
        poses[1].interpolate(&poses[2], 0.25),
        poses[2],
        poses[2],
        poses[0],
    ];
    assert_eq!(got, want);
    assert_eq!(got[1].x, 0.05);
    assert!(poses_at(&[], &[0.0]).is_empty());
}
