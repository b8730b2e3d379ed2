//! The joint-path validity check rejects a joint jump, a limit violation and a configuration in
//! collision, naming the first failing waypoint.

use std::path::Path;

use pomnetf_geometry::Scene;
use pomnetf_kinematics::collision::Contact;
use pomnetf_kinematics::path::{PathFailureKind, check_joint_path};
use pomnetf_kinematics::{PathCheck, PathCheckConfig, Robot};
use pomnetf_testkit::{box_obstacle, scene_toml};

/// The Panda on a table with a block in front of it.
fn scene_text() -> String {
    let obstacles = box_obstacle("table", [1.5, 1.5, 0.04], [0.3, 0.0, -0.02], "")
        + &box_obstacle("block", [0.2, 0.2, 0.2], [0.55, 0.0, 0.3], "");
    scene_toml("block", [0.3, -0.3, 0.0], [0.7, 0.3, 0.5], &obstacles)
}

fn ready() -> Vec<f64> {
    vec![0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785]
}

#[track_caller]
fn check(path: &[Vec<f64>], want: Option<(usize, &str)>) {
    let scene =
        Scene::from_toml_str(&scene_text(), Path::new("block.toml"), Path::new(".")).unwrap();
    let robot = Robot::panda();
    let res = check_joint_path(&robot, &scene, path, None, &PathCheckConfig::default());
    match (res, want) {
        (PathCheck::Valid, None) => {}
        (PathCheck::Invalid(f), Some((index, what))) => {
            let text = f.describe(&robot, &scene);
            assert_eq!(f.index, index, "{text}");
            assert!(text.contains(what), "`{what}` in `{text}`");
        }
        (res, want) => panic!("got {res:?}, want {want:?}"),
    }
}

#[test]
fn a_smooth_free_path_is_valid() {
    let a = ready();
    let mut b = ready();
    b[0] = -0.4;
    let mut c = b.clone();
    c[0] = -0.8;
    check(&[a, b, c], None);
}

#[test]
fn a_joint_jump_is_refused() {
    let a = ready();
    let mut b = ready();
    b[0] = 0.3;
    let mut c = b.clone();
    c[0] = 1.2;
    check(&[a, b, c], Some((2, "`panda_joint1` jumps by 0.9000")));
}

#[test]
fn a_limit_violation_is_refused() {
    let a = ready();
    let mut b = ready();
    b[3] = -0.01;
    check(&[a, b], Some((1, "`panda_joint4` = -0.01 is outside [-3.0718, -0.0698]")));
}

#[test]
fn a_configuration_in_collision_is_refused() {
    // Joint 2 tipping the arm forward into the block, in steps within the continuity bound.
    let mut path = vec![ready()];
    for i in 1..=6 {
        let mut q = ready();
        q[1] = -0.785 + 0.25 * i as f64;
        q[3] = -2.356 + 0.2 * i as f64;
        path.push(q);
    }
    let scene =
        Scene::from_toml_str(&scene_text(), Path::new("block.toml"), Path::new(".")).unwrap();
    let robot = Robot::panda();
    let PathCheck::Invalid(f) =
        check_joint_path(&robot, &scene, &path, None, &PathCheckConfig::default())
    else {
        panic!("the arm goes through the block");
    };
    let PathFailureKind::Collision { s, contact } = f.kind else { panic!("{f:?}") };
    assert!(s > 0.0 && s <= 1.0);
    assert!(matches!(contact, Contact::LinkObstacle { .. }), "{}", f.describe(&robot, &scene));
    assert!(f.describe(&robot, &scene).contains("obstacle `"), "{}", f.describe(&robot, &scene));
    // The waypoint before the failing one is free.
    let PathCheck::Valid =
        check_joint_path(&robot, &scene, &path[..f.index], None, &PathCheckConfig::default())
    else {
        panic!("the prefix is valid");
    };
}

#[test]
fn a_waypoint_of_the_wrong_length_is_refused() {
    check(&[ready(), vec![0.0; 6]], Some((1, "6 values, expected 7")));
}
