use std::f64::consts::PI;

use pomnetf_geometry::sample::uniform_pose;
use pomnetf_geometry::{Pose, Real};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

use super::*;

#[test]
fn the_embedding_is_sign_free_and_close_to_the_weighted_angle() {
    let w = 0.1;
    let a = Pose::new(0.1, 0.2, 0.3, 0.0, 0.0, 0.0);
    for angle in [0.01, 0.5, 1.0, 2.0, PI - 1e-6] {
        let b = Pose::new(0.1, 0.2, 0.3, 0.0, 0.0, angle);
        let d = embedding_distance(&a, &b, w);
        assert!((d - 4.0 * w * (angle / 4.0).sin()).abs() < 1e-12, "{angle}: {d}");
        assert!(d <= w * angle + 1e-12 && d >= 0.9 * w * angle, "{angle}: {d}");
    }
    // Yaw pi and yaw -pi are one rotation; so are (pi, 0, pi) and (0, pi, 0) in rpy.
    let c = Pose::new(0.0, 0.0, 0.0, 0.0, 0.0, PI);
    let d = Pose::new(0.0, 0.0, 0.0, 0.0, 0.0, -PI + 1e-12);
    assert!(embedding_distance(&c, &d, w) < 1e-9);
    let e = Pose::new(0.0, 0.0, 0.0, PI, 0.0, PI);
    let f = Pose::new(0.0, 0.0, 0.0, 0.0, PI, 0.0);
    assert!(embedding_distance(&e, &f, w) < 1e-9);
}

#[test]
fn nearest_agrees_with_a_linear_scan() {
    let mut rng = ChaCha8Rng::seed_from_u64(3);
    let bounds = pomnetf_geometry::parry::bounding_volume::Aabb::new(
        [0.0, 0.0, 0.0].into(),
        [0.5, 0.5, 0.5].into(),
    );
    let poses: Vec<Pose> = (0..600).map(|_| uniform_pose(&bounds, &mut rng)).collect();
    let mut tree = PoseTree::new(0.1);
    assert_eq!(tree.nearest(&poses[0]), None);
    for (i, p) in poses.iter().enumerate() {
        assert_eq!(tree.add(p), i);
    }
    for _ in 0..200 {
        let q = uniform_pose(&bounds, &mut rng);
        let (item, d) = tree.nearest(&q).unwrap();
        let best =
            poses.iter().map(|p| embedding_distance(p, &q, 0.1)).fold(Real::INFINITY, Real::min);
        assert!(
            (d - best).abs() < 1e-12
                && (embedding_distance(&poses[item], &q, 0.1) - best).abs() < 1e-12
        );
    }
}

#[test]
fn many_equal_poses_do_not_overflow_a_leaf() {
    let mut tree = PoseTree::new(0.1);
    let p = Pose::new(0.3, 0.0, 0.1, 0.0, 0.0, 0.0);
    for _ in 0..100 {
        tree.add(&p);
    }
    // Poses sharing most coordinates exactly (a straight line at identity rotation).
    for k in 0..200 {
        tree.add(&Pose::new(0.3 + k as Real * 1e-3, 0.0, 0.1, 0.0, 0.0, 0.0));
    }
    assert_eq!(tree.len(), 300);
    assert_eq!(tree.nearest(&p), Some((0, 0.0)));
}
