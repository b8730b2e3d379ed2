//! The one pair test of the oracle: two convex shapes placed in the world, tested with parry's
//! `intersection_test`, and where they intersect their penetration depth from `contact` with
//! prediction 0. No broad phase: callers loop over all pairs.

use nalgebra::Isometry3;
use parry3d_f64::query;
use parry3d_f64::shape::{Shape, SharedShape};
use pomnetf_geometry::{Object, Scene};

/// A convex shape placed in the world, with the name of what it belongs to.
#[derive(Debug, Clone)]
pub(crate) struct Placed {
    /// `world_from_shape`.
    pub(crate) pose: Isometry3<f64>,
    /// The convex shape.
    pub(crate) shape: SharedShape,
}

/// The penetration depth (m, >= 0) of two shapes that intersect, `None` when they are apart.
/// Touching shapes intersect with a depth of about 0. Where parry finds an intersection but no
/// contact (its EPA can fail on degenerate cases), the depth is infinite: the oracle never
/// passes a pair it could not measure.
pub(crate) fn penetration(
    pose_a: &Isometry3<f64>,
    a: &dyn Shape,
    pose_b: &Isometry3<f64>,
    b: &dyn Shape,
) -> Option<f64> {
    let hit = query::intersection_test(pose_a, a, pose_b, b)
        .expect("parry tests every pair of convex shapes");
    if !hit {
        return None;
    }
    match query::contact(pose_a, a, pose_b, b, 0.0) {
        Ok(Some(c)) => Some((-c.dist).max(0.0)),
        _ => Some(f64::INFINITY),
    }
}

/// Every obstacle of `scene` as convex pieces in the world (a compound split into its parts),
/// each with the obstacle's index.
pub(crate) fn obstacle_pieces(scene: &Scene) -> Vec<(usize, Placed)> {
    let mut res = Vec::new();
    for (i, o) in scene.obstacles().iter().enumerate() {
        flatten(&o.world_from_shape, &o.shape, &mut |pose, shape| {
            res.push((i, Placed { pose, shape }));
        });
    }
    res
}

/// The object's convex parts in the object frame (`obj_from_part`).
pub(crate) fn object_pieces(object: &Object) -> Vec<Placed> {
    let mut res = Vec::new();
    for (iso, shape) in object.parts() {
        flatten(iso, shape, &mut |pose, shape| res.push(Placed { pose, shape }));
    }
    res
}

fn flatten(
    pose: &Isometry3<f64>,
    shape: &SharedShape,
    out: &mut dyn FnMut(Isometry3<f64>, SharedShape),
) {
    if let Some(compound) = shape.as_compound() {
        for (iso, sub) in compound.shapes() {
            flatten(&(pose * iso), sub, out);
        }
    } else {
        out(*pose, shape.clone());
    }
}
