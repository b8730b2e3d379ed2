use std::time::{Duration, Instant};

use pomnetf_geometry::{Object, Pose, Scene};
use pomnetf_kinematics::Robot;
use pomnetf_plan::{Limits, ValidationConfig, check_object_path};

use super::*;
use pomnetf_plan::deadline_after;

fn check_path(scene: &str, start: Pose, goal: Pose) -> (RrtPath, Vec<Pose>) {
    let scene = Scene::builtin(scene).unwrap();
    let object = Object::builtin("004_sugar_box").unwrap();
    let robot = Robot::panda();
    let problem = Problem::new(&scene, &object, &robot, &[], start, goal).unwrap();
    let cfg = RrtConnectConfig::default();
    let space = ObjectSpace::new(&problem, &cfg.validation.object);
    let deadline = Instant::now() + Duration::from_secs(10);
    let mut rng = ChaCha8Rng::seed_from_u64(cfg.seed);
    let path = object_path(&space, &start, &goal, &cfg, &mut rng, deadline);
    assert_eq!(path.stop, RrtStop::Connected, "{path:?}");
    let mut smoothed = path.poses.clone();
    shortcut(&space, &mut smoothed, &cfg, &mut rng, deadline);
    let metric = *space.metric();
    for poses in [&path.poses, &smoothed] {
        let checked = check_object_path(
            &scene,
            &object,
            poses,
            &start,
            &goal,
            &metric,
            &ValidationConfig::default(),
        );
        assert!(checked.is_ok(), "{checked:?}");
    }
    let length = |p: &[Pose]| -> f64 { p.windows(2).map(|w| metric.distance(&w[0], &w[1])).sum() };
    assert!(length(&smoothed) <= length(&path.poses) + 1e-12);
    (path, smoothed)
}

/// The narrow passage: from deep in one bay of the U to deep in the other, around the divider's
/// end (at x = 0.45 m) through the 0.15 m passage in front of it.
#[test]
fn the_u_tunnel_object_path_goes_through_the_passage() {
    let start = Pose::new(0.7, 0.3, 0.4, 0.0, 0.0, 0.0);
    let goal = Pose::new(0.7, -0.3, 0.4, 0.0, 0.0, 0.0);
    let (_, smoothed) = check_path("u_tunnel", start, goal);
    let nearest = smoothed.iter().map(|p| p.x).fold(f64::INFINITY, f64::min);
    assert!(nearest < 0.45, "the path goes around the divider's end: {nearest}");
}

#[test]
fn a_seed_fixes_the_path() {
    let start = Pose::new(0.3, 0.2, 0.1, 0.0, 0.0, 0.0);
    let goal = Pose::new(0.7, -0.2, 0.1, 0.0, 0.0, 1.0);
    let (a, sa) = check_path("tabletop", start, goal);
    let (b, sb) = check_path("tabletop", start, goal);
    assert!(a.iterations > 0, "the block is in the way");
    assert_eq!((a, sa), (b, sb));
}

#[test]
fn settings_out_of_range_are_errors() {
    let bad = [
        RrtConnectConfig { range: 0.0, ..RrtConnectConfig::default() },
        RrtConnectConfig { range_rotation: Real::NAN, ..RrtConnectConfig::default() },
        RrtConnectConfig { uniform_rotation: 1.5, ..RrtConnectConfig::default() },
        RrtConnectConfig { safe_clearance: -1.0, ..RrtConnectConfig::default() },
        RrtConnectConfig { max_iterations: 0, ..RrtConnectConfig::default() },
    ];
    for (cfg, what) in bad.into_iter().zip([
        "range",
        "range_rotation",
        "uniform_rotation",
        "safe_clearance",
        "max_iterations",
    ]) {
        let err = RrtConnect::new(cfg).unwrap_err();
        assert!(err.to_string().starts_with(what), "{err}");
    }
    let cfg: RrtConnectConfig = toml::from_str("seed = 3\n[omanip]\nmax_depth = 1\n").unwrap();
    assert_eq!((cfg.seed, cfg.omanip.max_depth), (3, 1));
    let err = toml::from_str::<RrtConnectConfig>("rang = 0.1\n").unwrap_err();
    assert!(err.to_string().contains("rang"), "{err}");
    assert!(Limits { time_s: 1.0 }.time_s > 0.0);
}

#[test]
fn a_deadline_too_large_is_far_away() {
    let now = Instant::now();
    assert!(deadline_after(now, Real::INFINITY) > now + Duration::from_secs(3600));
    assert!(deadline_after(now, 1e300) > now + Duration::from_secs(3600));
}
