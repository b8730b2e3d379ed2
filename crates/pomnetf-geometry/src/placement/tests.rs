use std::f64::consts::{PI, TAU};
use std::path::PathBuf;

use approx::assert_relative_eq;
use pomnetf_testkit::{box_obstacle, scene_toml};
use proptest::prelude::{ProptestConfig, any, proptest};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use super::*;
use crate::error::Error;
use crate::object::Object;
use crate::object::builtin_objects;
use crate::scene::BUILTIN_SCENES;
use crate::scene::Scene;
use crate::shape::Primitive;

mod faces;
mod queries;
mod sampling;
mod supports;

fn primitive_object(name: &str, primitive: Primitive) -> Object {
    Object::from_parts(name, PathBuf::from("test"), vec![primitive.to_shared()], None).unwrap()
}

fn box_object() -> Object {
    primitive_object("box", Primitive::Box { size: Vector3::new(0.1, 0.2, 0.3) })
}

fn rests(object: &Object) -> Rests {
    Rests::new(object, &RestConfig::default()).unwrap()
}

fn tabletop() -> Scene {
    Scene::builtin("tabletop").unwrap()
}

/// The face index whose normal is `normal`.
#[track_caller]
fn face_with_normal(rests: &Rests, normal: Vector3<Real>) -> usize {
    rests
        .faces()
        .iter()
        .position(|f| (f.normal - normal).norm() < 1e-9)
        .unwrap_or_else(|| panic!("no face with normal {normal:?}"))
}

/// The pose of `object` resting upright (its -z face down) on the table at `(x, y)`, its
/// lowest point `height` above the table, turned by `tilt` radians about the world x axis.
fn box_pose(x: Real, y: Real, height: Real, tilt: Real) -> Pose {
    // The box's lowest point along -z after the tilt: its half extents 0.05, 0.1, 0.15.
    let low = 0.1 * tilt.sin().abs() + 0.15 * tilt.cos();
    Pose::new(x, y, height + low, tilt, 0.0, 0.0)
}

/// An oracle for a sampled rest that shares no code with `rest_of`: the surface mesh's
/// vertices, the scene's distance query, the world polygon under the center of mass.
#[track_caller]
fn check_rest(scene: &Scene, object: &Object, rests: &Rests, placement: &Placement) {
    let cfg = rests.config();
    let pose = &placement.pose;
    let name = &object.name;
    assert_eq!(rests.rest_of(scene, object, pose), Ok(*placement), "{name} {pose:?}");
    assert!(scene.in_workspace(pose), "{name} {pose:?}");
    let support = &scene.supports[placement.support];
    let world_from_obj = pose.to_isometry();
    let support_from_obj = support.world_from_support.inv_mul(&world_from_obj);
    // The surface never dips below the gap; its lowest vertex lies at the gap, or a little above
    // on a tessellated curved surface.
    let low = object
        .surface()
        .vertices
        .iter()
        .map(|v| (support_from_obj * v).z)
        .fold(Real::INFINITY, Real::min);
    let size = object.extents().max();
    // (Poses with pitch +-pi/2, a +-x face down, keep their angles to about 1e-8 rad only.)
    assert!(low >= cfg.gap - 1e-7 && low <= cfg.gap + 0.04 * size, "{name}: lowest vertex {low}");
    let clearance = crate::distance::distance(scene, object, pose);
    // (More than the gap where the lowest point hangs beyond the support's obstacle's edge.)
    assert!(clearance > 0.0, "{name}: clearance {clearance}");
    // The center of mass over the rectangle and over the face's polygon, both seen from above.
    let com = support_from_obj * rests.center_of_mass();
    let [hx, hy] = [support.size[0] / 2.0, support.size[1] / 2.0];
    assert!(
        com.x.abs() <= hx - cfg.edge_margin + 1e-9 && com.y.abs() <= hy - cfg.edge_margin + 1e-9
    );
    let face = &rests.faces()[placement.face];
    if rests.round_radius().is_none() {
        assert_relative_eq!(support_from_obj.rotation * face.normal, -Vector3::z(), epsilon = 1e-7);
        let corners: Vec<[Real; 2]> =
            face.polygon.iter().map(|p| support_from_obj * p).map(|p| [p.x, p.y]).collect();
        // Seen from above, the polygon (counter-clockwise from below) runs clockwise.
        let n = corners.len();
        let inside = (0..n).all(|i| {
            let (a, b) = (corners[i], corners[(i + 1) % n]);
            (b[0] - a[0]) * (com.y - a[1]) - (b[1] - a[1]) * (com.x - a[0]) <= 1e-12
        });
        assert!(inside, "{name}: the center of mass is not over face {}", placement.face);
    }
}
