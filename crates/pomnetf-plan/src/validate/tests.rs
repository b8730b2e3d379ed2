use super::*;

fn fixture() -> (Scene, Object, PoseMetric) {
    (
        Scene::builtin("tabletop").unwrap(),
        Object::builtin("004_sugar_box").unwrap(),
        PoseMetric::default(),
    )
}

fn check(poses: &[Pose]) -> Result<ObjectPathStats, ObjectPathFailure> {
    let (scene, object, metric) = fixture();
    let (start, goal) = (poses[0], *poses.last().unwrap());
    check_object_path(&scene, &object, poses, &start, &goal, &metric, &ValidationConfig::default())
}

// Either side of the center block (x 0.4..0.6, y -0.1..0.1, z 0..0.3), upright, off the table.
const LEFT: Pose = Pose { x: 0.5, y: -0.2, z: 0.15, roll: 0.0, pitch: 0.0, yaw: 0.0 };
const RIGHT: Pose = Pose { x: 0.5, y: 0.2, z: 0.15, roll: 0.0, pitch: 0.0, yaw: 0.0 };
const ABOVE_LEFT: Pose = Pose { x: 0.5, y: -0.2, z: 0.42, roll: 0.0, pitch: 0.0, yaw: 0.0 };
const ABOVE_RIGHT: Pose = Pose { x: 0.5, y: 0.2, z: 0.42, roll: 0.0, pitch: 0.0, yaw: 0.0 };

#[test]
fn a_path_through_an_obstacle_between_valid_samples_is_rejected() {
    let (scene, object, _) = fixture();
    for p in [LEFT, RIGHT] {
        assert!(signed_distance(&scene, &object, &p.to_isometry()) > 0.0, "{p:?} is free");
    }
    match check(&[LEFT, RIGHT]) {
        Err(ObjectPathFailure::Collision { segment: 0, clearance, pose }) => {
            assert!(clearance <= 0.0);
            assert!(pose.y > -0.2 && pose.y < 0.0, "first collision on the way in: {pose:?}");
        }
        other => panic!("expected a collision, got {other:?}"),
    }
    // Over the block: valid, and measured.
    let stats = check(&[LEFT, ABOVE_LEFT, ABOVE_RIGHT, RIGHT]).unwrap();
    assert!((stats.translation_length - (0.27 + 0.4 + 0.27)).abs() < 1e-9);
    assert!(stats.min_clearance > 0.0);
    assert!(stats.checked >= 470, "2 mm steps over 0.94 m: {}", stats.checked);
}

#[test]
fn a_fast_rotation_is_checked_densely() {
    // A half turn in place between two valid poses is 180 checks at 1 degree.
    let turned = Pose { yaw: std::f64::consts::PI, ..ABOVE_LEFT };
    let stats = check(&[ABOVE_LEFT, turned]).unwrap();
    assert_eq!(stats.checked, 181);
    assert!((stats.rotation_length - std::f64::consts::PI).abs() < 1e-9);
}

#[test]
fn endpoints_empty_paths_nan_and_the_workspace_are_checked() {
    let (scene, object, metric) = fixture();
    let cfg = ValidationConfig::default();
    let missed = Pose { x: RIGHT.x + 0.01, ..RIGHT };
    let err = check_object_path(&scene, &object, &[LEFT, missed], &LEFT, &RIGHT, &metric, &cfg);
    assert!(matches!(err, Err(ObjectPathFailure::Endpoint { goal: true, .. })), "{err:?}");
    let err = check_object_path(&scene, &object, &[], &LEFT, &RIGHT, &metric, &cfg);
    assert_eq!(err, Err(ObjectPathFailure::Empty));
    let nan = Pose { z: f64::NAN, ..ABOVE_LEFT };
    let err = check(&[ABOVE_LEFT, nan, ABOVE_RIGHT]);
    assert_eq!(err, Err(ObjectPathFailure::NonFinite { index: 1 }));
    let outside = Pose { z: 0.6, ..ABOVE_LEFT };
    let err = check(&[ABOVE_LEFT, outside, ABOVE_RIGHT]);
    assert!(matches!(err, Err(ObjectPathFailure::OutsideWorkspace { segment: 0, .. })), "{err:?}");
}
