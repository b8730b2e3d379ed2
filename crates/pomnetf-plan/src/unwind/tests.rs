use super::*;
use pomnetf_geometry::distance::signed_distance;
use pomnetf_geometry::{Object, Scene};
use pomnetf_kinematics::Robot;
use std::f64::consts::FRAC_PI_2;
use std::path::Path;

/// A slot 0.12 m high (z 0.04 to 0.16) and 0.3 m long (x -0.15 to 0.15) between two slabs,
/// open on both sides.
fn slot_scene() -> Scene {
    let text = r#"
schema = 1
name = "slot"
description = "a low slot between two slabs"
[workspace]
min = [-0.6, -0.3, 0.0]
max = [0.6, 0.3, 0.4]
[robot]
base_xyz = [0.0, -1.0, 0.0]
base_rpy = [0.0, 0.0, 0.0]
[speed]
d_min = 0.005
d_max = 0.05
s_const = 1.0
[[obstacles]]
name = "floor_slab"
kind = "box"
size = [0.3, 0.6, 0.04]
xyz = [0.0, 0.0, 0.02]
[[obstacles]]
name = "ceiling_slab"
kind = "box"
size = [0.3, 0.6, 0.04]
xyz = [0.0, 0.0, 0.18]
"#;
    Scene::from_toml_str(text, Path::new("slot.toml"), Path::new(".")).unwrap()
}

/// Independent of the checker under test: the signed distance every 1 mm and 0.25 degree.
fn dense_clear(scene: &Scene, object: &Object, poses: &[Pose]) -> bool {
    poses.windows(2).all(|w| {
        let n = PoseMetric::steps_between(&w[0], &w[1], 0.001, 0.25f64.to_radians());
        (0..=n).all(|k| {
            let p = w[0].interpolate(&w[1], k as Real / n as Real);
            signed_distance(scene, object, &p.to_isometry()) > 0.0
        })
    })
}

fn rotation(poses: &[Pose]) -> Real {
    poses.windows(2).map(|w| w[0].rotation_angle(&w[1])).sum()
}

#[test]
fn a_spinning_path_turns_the_short_way_except_where_the_slot_forbids_it() {
    let scene = slot_scene();
    // 0.0717 x 0.1635 x 0.213 m: lying on its widest face (pitch pi/2) it is 0.0717 m high and
    // passes the slot; standing (pitch 0) it is 0.213 m high and does not.
    let object = Object::builtin("003_cracker_box").unwrap();
    let robot = Robot::panda();
    // The flow-like path: x from -0.45 to 0.45 at z = 0.1; lying through the slot; a yaw
    // wobble of 0.6 rad before it (free space); standing up only once past the slot.
    let poses: Vec<Pose> = (0..=45)
        .map(|k| {
            let x = -0.45 + 0.02 * k as Real;
            let wobble = if x < -0.28 { 0.6 * (k as Real * 1.3).sin() } else { 0.0 };
            let stand = ((x - 0.3) / 0.15).clamp(0.0, 1.0);
            let q = pomnetf_geometry::math::UnitQuaternion::from_euler_angles(0.0, FRAC_PI_2, 0.0)
                .slerp(&pomnetf_geometry::math::UnitQuaternion::identity(), stand)
                * pomnetf_geometry::math::UnitQuaternion::from_euler_angles(wobble, 0.0, 0.0);
            let (r, p, y) = q.euler_angles();
            Pose::new(x, 0.0, 0.1, r, p, y)
        })
        .collect();
    let (start, goal) = (poses[0], poses[poses.len() - 1]);
    assert!(dense_clear(&scene, &object, &poses), "the test's path itself must be clear");
    let problem = Problem::new(&scene, &object, &robot, &[], start, goal).unwrap();
    let cfg = ValidationConfig::default();
    // The whole geodesic stands the box up inside the slot: it must be refused.
    assert!(!dense_clear(&scene, &object, &geodesic_stretch(&poses)));

    let mut unwound = poses.clone();
    let replaced = unwind_rotations(&problem, &mut unwound, &cfg, 4);
    assert!(replaced >= 2, "{replaced}");
    assert_eq!((unwound[0], unwound[unwound.len() - 1]), (start, goal));
    for (a, b) in poses.iter().zip(&unwound) {
        assert_eq!((a.x, a.y, a.z), (b.x, b.y, b.z), "positions stay");
    }
    assert!(dense_clear(&scene, &object, &unwound), "the result is checked clear, densely");
    // The wobble is gone (its 0.6 rad swings add up to several radians), the stand-up stays.
    let (before, after) = (rotation(&poses), rotation(&unwound));
    assert!(before > 4.0, "{before}");
    assert!((FRAC_PI_2 - 1e-6..FRAC_PI_2 + 0.1).contains(&after), "{before} -> {after}");
}

#[test]
fn a_free_path_becomes_one_geodesic_and_short_paths_stay() {
    let scene = slot_scene();
    let object = Object::builtin("061_foam_brick").unwrap();
    let robot = Robot::panda();
    // Above the slabs, in free space: yaw and roll wander and come back.
    let poses: Vec<Pose> = (0..=30)
        .map(|k| {
            let s = k as Real / 30.0;
            Pose::new(-0.4 + 0.8 * s, 0.1 * s, 0.3, 1.5 * (6.0 * s).sin(), 0.2, 2.0 * s)
        })
        .collect();
    let (start, goal) = (poses[0], poses[poses.len() - 1]);
    let problem = Problem::new(&scene, &object, &robot, &[], start, goal).unwrap();
    let mut unwound = poses.clone();
    assert_eq!(unwind_rotations(&problem, &mut unwound, &ValidationConfig::default(), 0), 1);
    assert!((rotation(&unwound) - start.rotation_angle(&goal)).abs() < 1e-6);
    assert!(dense_clear(&scene, &object, &unwound));
    // Two poses: nothing between them to change.
    let mut two = vec![start, goal];
    assert_eq!(unwind_rotations(&problem, &mut two, &ValidationConfig::default(), 4), 0);
    assert_eq!(two, vec![start, goal]);
}
