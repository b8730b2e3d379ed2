use super::*;
use pomnetf_testkit::{scene_toml, sphere_obstacle};
use std::path::Path;

/// A small ball where the ready pose's TCP is.
fn ball_scene() -> Scene {
    let ball = sphere_obstacle("ball", 0.03, [0.307, 0.0, 0.487], "");
    let text = scene_toml("ball", [0.2, -0.3, 0.2], [0.6, 0.3, 0.6], &ball);
    Scene::from_toml_str(&text, Path::new("ball.toml"), Path::new(".")).unwrap()
}

fn ready(q1: Real) -> Vec<Real> {
    vec![q1, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785]
}

#[test]
fn collisions_between_free_waypoints_are_found_at_the_resolution() {
    let robot = Robot::panda();
    let scene = ball_scene();
    let path = [ready(-0.45), ready(0.45)];
    let cfg = PathCheckConfig { max_joint_step: 1.0, ..PathCheckConfig::default() };
    let PathCheck::Invalid(f) = check_joint_path(&robot, &scene, &path, None, &cfg) else {
        panic!("the hand sweeps through the ball");
    };
    let PathFailureKind::Collision { s, contact } = f.kind else { panic!("{f:?}") };
    assert_eq!(f.index, 1);
    // The palm's edge (0.107 m beside the tool frame, the hand's mesh with its 5 mm margin)
    // meets the ball a little before the middle of the sweep.
    assert!(s > 0.2 && s < 0.7, "s = {s}");
    assert!(
        f.describe(&robot, &scene).contains("obstacle `ball`"),
        "{}",
        contact.describe(&robot, &scene)
    );
    // Checked only at the waypoints, the sweep looks free.
    let coarse = PathCheckConfig { resolution: 2.0, ..cfg };
    assert!(check_joint_path(&robot, &scene, &path, None, &coarse).is_valid());
}

#[test]
fn failures_are_described_with_names() {
    let robot = Robot::panda();
    let scene = ball_scene();
    let f = PathFailure { index: 3, kind: PathFailureKind::NotFinite { joint: 6 } };
    assert_eq!(f.describe(&robot, &scene), "waypoint 3: `panda_joint7` is not finite");
    let nan = vec![0.0, -0.785, 0.0, -2.356, 0.0, Real::NAN, 0.785];
    let PathCheck::Invalid(f) =
        check_joint_path(&robot, &scene, &[ready(0.5), nan], None, &PathCheckConfig::default())
    else {
        panic!("NaN")
    };
    assert_eq!(f, PathFailure { index: 1, kind: PathFailureKind::NotFinite { joint: 5 } });
    assert!(check_joint_path(&robot, &scene, &[], None, &PathCheckConfig::default()).is_valid());
}
