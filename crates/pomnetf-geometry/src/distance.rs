//! Clearance d(X_p, X_obs) between a posed object and a scene's obstacles.
//!
//! - [`distance_batch`]: the base case, one clearance per pose into a caller's buffer, rayon over
//!   large batches (feature `parallel`).
//! - [`distance`]: one pose.
//!
//! The clearance is signed: the separation distance when apart, minus the penetration depth when
//! overlapping (parry's contact query), so callers can tell "touching" from "deep inside".
//! A scene without obstacles gives `Real::INFINITY`. Queries allocate nothing: the obstacle
//! hierarchy is traversed best-first on a fixed-size stack and the pair queries are GJK/EPA.

use parry3d_f64::bounding_volume::Aabb;
use parry3d_f64::query;
use parry3d_f64::shape::{Shape, SharedShape};

use crate::math::{Isometry3, Real};
use crate::object::{Object, world_aabb};
use crate::pose::Pose;
use crate::scene::Scene;

/// Batches below this size run on the calling thread.
pub const PAR_MIN: usize = 256;

/// Signed clearance of `object` at each pose of `poses` into `out` (same length), meters.
pub fn distance_batch(scene: &Scene, object: &Object, poses: &[Pose], out: &mut [Real]) {
    assert_eq!(poses.len(), out.len(), "one output per pose");
    #[cfg(feature = "parallel")]
    if poses.len() >= PAR_MIN {
        use rayon::prelude::*;
        const CHUNK: usize = 64;
        poses.par_chunks(CHUNK).zip(out.par_chunks_mut(CHUNK)).for_each(|(p, o)| {
            for (pose, d) in p.iter().zip(o) {
                *d = signed_distance(scene, object, &pose.to_isometry());
            }
        });
        return;
    }
    for (pose, d) in poses.iter().zip(out) {
        *d = signed_distance(scene, object, &pose.to_isometry());
    }
}

/// Signed clearance of `object` at `pose`, meters.
pub fn distance(scene: &Scene, object: &Object, pose: &Pose) -> Real {
    let mut out = [0.0];
    distance_batch(scene, object, std::slice::from_ref(pose), &mut out);
    out[0]
}

/// Signed clearance of `object` placed at `world_from_obj`, meters.
pub fn signed_distance(scene: &Scene, object: &Object, world_from_obj: &Isometry3<Real>) -> Real {
    let obstacles = scene.obstacles();
    if obstacles.is_empty() {
        return Real::INFINITY;
    }
    let object_aabb = world_aabb(object, world_from_obj);
    // Overlapping boxes must be visited even after a penetration was found, since another
    // obstacle may penetrate deeper: their lower bound is minus infinity (as a finite number).
    const OVERLAP: Real = -Real::MAX / 2.0;
    let best = scene.bvh().find_best(
        Real::MAX,
        |node, _| {
            let d = aabb_distance(&node.aabb(), &object_aabb);
            if d > 0.0 { d } else { OVERLAP }
        },
        |leaf, _| {
            let obstacle = &obstacles[leaf as usize];
            Some(shapes_signed_distance(
                world_from_obj,
                object.collision(),
                &obstacle.world_from_shape,
                &obstacle.shape,
            ))
        },
    );
    best.map_or(Real::INFINITY, |(_, d)| d)
}

/// Signed distance between two shapes that are convex or compounds of convex parts: the
/// minimum over part pairs of [`convex_signed_distance`].
pub fn shapes_signed_distance(
    world_from_a: &Isometry3<Real>,
    a: &SharedShape,
    world_from_b: &Isometry3<Real>,
    b: &SharedShape,
) -> Real {
    match (a.as_compound(), b.as_compound()) {
        (Some(ca), _) => ca
            .shapes()
            .iter()
            .map(|(iso, part)| shapes_signed_distance(&(world_from_a * iso), part, world_from_b, b))
            .fold(Real::INFINITY, Real::min),
        (None, Some(cb)) => cb
            .shapes()
            .iter()
            .map(|(iso, part)| shapes_signed_distance(world_from_a, a, &(world_from_b * iso), part))
            .fold(Real::INFINITY, Real::min),
        (None, None) => convex_signed_distance(world_from_a, a.as_ref(), world_from_b, b.as_ref()),
    }
}

/// Signed distance between two convex shapes: GJK separation when apart, minus the EPA/SAT
/// penetration depth when overlapping.
///
/// Separation goes through parry's generic support-map GJK on purpose: parry3d 0.25's
/// specialized cuboid-cuboid distance transforms its second closest point twice and reports
/// wrong distances (0.69 instead of 0.4 for two axis-aligned boxes side by side; see the
/// `box_box_face_edge_and_corner` test).
pub fn convex_signed_distance(
    world_from_a: &Isometry3<Real>,
    a: &dyn Shape,
    world_from_b: &Isometry3<Real>,
    b: &dyn Shape,
) -> Real {
    let separation = match (a.as_support_map(), b.as_support_map()) {
        (Some(sa), Some(sb)) => {
            let a_from_b = world_from_a.inv_mul(world_from_b);
            query::details::distance_support_map_support_map(&a_from_b, sa, sb)
        }
        _ => query::distance(world_from_a, a, world_from_b, b).unwrap_or(Real::INFINITY),
    };
    if separation > 0.0 {
        return separation;
    }
    query::contact(world_from_a, a, world_from_b, b, 0.0)
        .ok()
        .flatten()
        .map_or(0.0, |c| c.dist.min(0.0))
}

/// Euclidean distance between two boxes, 0 when they overlap.
pub fn aabb_distance(a: &Aabb, b: &Aabb) -> Real {
    let mut sq = 0.0;
    for i in 0..3 {
        let gap = (a.mins[i] - b.maxs[i]).max(b.mins[i] - a.maxs[i]).max(0.0);
        sq += gap * gap;
    }
    sq.sqrt()
}

#[cfg(test)]
mod tests;
