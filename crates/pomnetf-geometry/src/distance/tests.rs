use super::*;
use crate::math::{Isometry3, Point3, Translation3, UnitQuaternion, Vector3};
use crate::object::Object;
use crate::pose::Pose;
use crate::scene::{Obstacle, Scene, SpeedConstants};
use crate::shape::Primitive;
use approx::assert_relative_eq;
use std::path::PathBuf;

fn scene_of(obstacles: Vec<Obstacle>) -> Scene {
    Scene::new(
        "test".into(),
        String::new(),
        PathBuf::from("test"),
        Aabb::new(Point3::new(-2.0, -2.0, -2.0), Point3::new(2.0, 2.0, 2.0)),
        Isometry3::identity(),
        Vec::new(),
        SpeedConstants { d_min: 0.005, d_max: 0.05, s_const: 1.0 },
        obstacles,
    )
}

fn unit_cube_scene() -> Scene {
    scene_of(vec![Obstacle::primitive(
        "cube",
        Primitive::Box { size: Vector3::repeat(1.0) },
        Isometry3::identity(),
    )])
}

fn object_of(p: Primitive) -> Object {
    Object::from_parts("test", PathBuf::from("test"), vec![p.to_shared()], None).unwrap()
}

#[track_caller]
fn check(scene: &Scene, object: &Object, pose: Pose, want: Real) {
    let got = distance(scene, object, &pose);
    assert_relative_eq!(got, want, epsilon = 1e-6);
}

#[test]
fn box_box_face_edge_and_corner() {
    let scene = unit_cube_scene();
    let cube = object_of(Primitive::Box { size: Vector3::repeat(0.2) });
    check(&scene, &cube, Pose::new(1.0, 0.0, 0.0, 0.0, 0.0, 0.0), 0.4);
    check(&scene, &cube, Pose::new(1.0, 1.0, 0.0, 0.0, 0.0, 0.0), (2.0 * 0.4f64 * 0.4).sqrt());
    check(&scene, &cube, Pose::new(1.0, 1.0, 1.0, 0.0, 0.0, 0.0), (3.0 * 0.4f64 * 0.4).sqrt());
    // Turned 45 degrees about z, the object's edge points at the face.
    let yaw = std::f64::consts::FRAC_PI_4;
    check(&scene, &cube, Pose::new(1.0, 0.0, 0.0, 0.0, 0.0, yaw), 0.5 - 0.1 * 2f64.sqrt());
}

#[test]
fn sphere_box() {
    let scene = unit_cube_scene();
    let ball = object_of(Primitive::Sphere { radius: 0.1 });
    check(&scene, &ball, Pose::new(0.0, 0.0, 0.9, 0.0, 0.0, 0.0), 0.3);
    check(&scene, &ball, Pose::new(0.8, 0.8, 0.8, 0.0, 0.0, 0.0), 3f64.sqrt() * 0.3 - 0.1);
}

#[test]
fn penetration_is_negative_depth() {
    let scene = unit_cube_scene();
    let cube = object_of(Primitive::Box { size: Vector3::repeat(0.2) });
    // Spans x in [0.35, 0.55]: leaving through +x takes 0.15.
    check(&scene, &cube, Pose::new(0.45, 0.0, 0.0, 0.0, 0.0, 0.0), -0.15);
    // The deepest of two penetrations counts.
    let two = scene_of(vec![
        Obstacle::primitive(
            "a",
            Primitive::Box { size: Vector3::repeat(1.0) },
            Isometry3::identity(),
        ),
        Obstacle::primitive(
            "b",
            Primitive::Box { size: Vector3::new(0.1, 1.0, 1.0) },
            Isometry3::from_parts(Translation3::new(0.55, 0.0, 0.0), UnitQuaternion::identity()),
        ),
    ]);
    check(&two, &cube, Pose::new(0.45, 0.0, 0.0, 0.0, 0.0, 0.0), -0.15);
}

#[test]
fn cylinder_axis_is_z() {
    let scene = scene_of(vec![Obstacle::primitive(
        "post",
        Primitive::Cylinder { radius: 0.1, height: 1.0 },
        Isometry3::identity(),
    )]);
    let ball = object_of(Primitive::Sphere { radius: 0.05 });
    check(&scene, &ball, Pose::new(0.0, 0.0, 0.7, 0.0, 0.0, 0.0), 0.15);
    check(&scene, &ball, Pose::new(0.3, 0.0, 0.0, 0.0, 0.0, 0.0), 0.15);
    check(&scene, &ball, Pose::new(0.0, 0.3, 0.0, 0.0, 0.0, 0.0), 0.15);
}

#[test]
fn nearest_of_many_and_empty_scene() {
    let far = Isometry3::from_parts(Translation3::new(3.0, 0.0, 0.0), UnitQuaternion::identity());
    let near = Isometry3::from_parts(Translation3::new(0.0, 0.0, 1.0), UnitQuaternion::identity());
    let obstacles = (0..20)
        .map(|i| {
            let shift = Translation3::new(0.0, 0.5 * i as Real, 0.0);
            Obstacle::primitive(&format!("far{i}"), Primitive::Sphere { radius: 0.1 }, shift * far)
        })
        .chain(std::iter::once(Obstacle::primitive(
            "near",
            Primitive::Sphere { radius: 0.2 },
            near,
        )))
        .collect();
    let scene = scene_of(obstacles);
    let ball = object_of(Primitive::Sphere { radius: 0.1 });
    check(&scene, &ball, Pose::default(), 0.7);
    assert_eq!(distance(&scene_of(Vec::new()), &ball, &Pose::default()), Real::INFINITY);
}

#[test]
fn batch_agrees_with_single_queries() {
    use rand::{Rng, SeedableRng};
    let scene = Scene::builtin("cabinet").unwrap();
    let cube = object_of(Primitive::Box { size: Vector3::new(0.05, 0.1, 0.18) });
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
    let poses: Vec<Pose> =
        (0..PAR_MIN * 3).map(|_| crate::sample::uniform_pose(&scene.workspace, &mut rng)).collect();
    let mut batch = vec![0.0; poses.len()];
    distance_batch(&scene, &cube, &poses, &mut batch);
    for (pose, d) in poses.iter().zip(&batch) {
        assert_eq!(*d, signed_distance(&scene, &cube, &pose.to_isometry()));
    }
    // Some poses are free and some collide, so the test exercises both branches.
    assert!(batch.iter().any(|d| *d > 0.0) && batch.iter().any(|d| *d < 0.0));
    let _ = rng.random::<u8>();
}
