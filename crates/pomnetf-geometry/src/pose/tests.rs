use super::*;
use approx::assert_relative_eq;
use proptest::prelude::*;
use std::f64::consts::PI;

fn pose_strategy() -> impl Strategy<Value = Pose> {
    (-1.0..1.0f64, -1.0..1.0f64, -1.0..1.0f64, -PI..PI, -1.5..1.5f64, -PI..PI)
        .prop_map(|(x, y, z, r, p, yw)| Pose::new(x, y, z, r, p, yw))
}

#[test]
fn rpy_convention_is_rz_ry_rx() {
    let p = Pose::new(0.0, 0.0, 0.0, 0.3, -0.4, 1.1);
    let want = Rotation3::from_axis_angle(&Vector3::z_axis(), 1.1)
        * Rotation3::from_axis_angle(&Vector3::y_axis(), -0.4)
        * Rotation3::from_axis_angle(&Vector3::x_axis(), 0.3);
    let got = p.rotation().to_rotation_matrix();
    assert_relative_eq!(got.matrix(), want.matrix(), epsilon = 1e-12);
}

#[test]
fn delta_takes_the_short_way_round() {
    let a = Pose::new(0.0, 0.0, 0.0, 0.0, 0.0, PI - 0.1);
    let b = Pose::new(0.0, 0.0, 0.0, 0.0, 0.0, -PI + 0.1);
    assert_relative_eq!(a.delta(&b)[5], 0.2, epsilon = 1e-12);
    assert_relative_eq!(b.delta(&a)[5], -0.2, epsilon = 1e-12);
}

#[test]
fn interpolate_ends_and_midpoint() {
    let a = Pose::new(0.0, 0.0, 0.0, 0.0, 0.0, PI - 0.1);
    let b = Pose::new(1.0, 2.0, 3.0, 0.0, 0.0, -PI + 0.1);
    let mid = a.interpolate(&b, 0.5);
    assert_relative_eq!(mid.x, 0.5, epsilon = 1e-12);
    assert_relative_eq!(mid.z, 1.5, epsilon = 1e-12);
    // The short way round passes through yaw = pi, not through 0.
    assert_relative_eq!(
        mid.rotation_angle(&Pose::new(0.5, 1.0, 1.5, 0.0, 0.0, PI)),
        0.0,
        epsilon = 1e-9
    );
}

#[test]
fn metric_weights_angles() {
    let m = PoseMetric { rot_weight: 0.5 };
    let a = Pose::default();
    let b = Pose::new(0.3, 0.0, 0.4, 0.0, 0.0, 1.0);
    assert_relative_eq!(m.distance(&a, &b), (0.25f64 + 0.25).sqrt(), epsilon = 1e-12);
}

proptest! {
    #[test]
    fn isometry_round_trip(p in pose_strategy()) {
        let q = Pose::from_isometry(&p.to_isometry());
        prop_assert!(p.translation_distance(&q) < 1e-12);
        prop_assert!(p.rotation_angle(&q) < 1e-9);
    }

    #[test]
    fn interpolation_stays_on_the_geodesic(a in pose_strategy(), b in pose_strategy(), s in 0.0..1.0f64) {
        let m = a.interpolate(&b, s);
        let total = a.rotation_angle(&b);
        prop_assert!((a.rotation_angle(&m) - s * total).abs() < 1e-6);
        prop_assert!((m.rotation_angle(&b) - (1.0 - s) * total).abs() < 1e-6);
        prop_assert!(a.interpolate(&b, 0.0).rotation_angle(&a) < 1e-9);
        prop_assert!(a.interpolate(&b, 1.0).rotation_angle(&b) < 1e-9);
    }

    #[test]
    fn metric_is_symmetric(a in pose_strategy(), b in pose_strategy()) {
        let m = PoseMetric::default();
        prop_assert!((m.distance(&a, &b) - m.distance(&b, &a)).abs() < 1e-12);
    }
}

#[test]
fn poses_serialize_as_coordinate_arrays() {
    let p = Pose::new(0.1, -0.2, 0.3, 0.4, -0.5, 3.0);
    let text = serde_json::to_string(&p).unwrap();
    assert_eq!(text, "[0.1,-0.2,0.3,0.4,-0.5,3.0]");
    assert_eq!(serde_json::from_str::<Pose>(&text).unwrap(), p);
    // Reading wraps: 4 rad of yaw is 4 - 2 pi.
    let read: Pose = serde_json::from_str("[0, 0, 0, 0, 0, 4.0]").unwrap();
    assert!((read.yaw - (4.0 - std::f64::consts::TAU)).abs() < 1e-12);
}
