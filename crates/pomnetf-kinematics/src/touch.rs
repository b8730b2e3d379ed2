//! Whether two shapes touch, and the rule that picks a robot's self-collision pairs from it.
//!
//! [`touches`] is the one shape-against-shape test of the crate (overlap, or closer than a
//! margin); [`crate::collision`] uses it for every check and [`default_self_pairs`] for the
//! robot model's self-collision pairs, which [`crate::robot::Robot`] computes when it is built.

use parry3d_f64::bounding_volume::BoundingVolume;
use parry3d_f64::query;
use parry3d_f64::shape::{Shape, SharedShape};
use pomnetf_geometry::math::{Isometry3, Real};

use crate::model::{Frame, Joint, place_frames};

/// True when some shape of frame `a` touches some shape of frame `b` (`poses` in a common
/// frame).
fn links_touch(
    frames: &[Frame],
    poses: &[Isometry3<Real>],
    a: usize,
    b: usize,
    margin: Real,
) -> bool {
    let fa = &frames[a];
    let fb = &frames[b];
    for sa in &fa.shapes {
        let pa = poses[a] * sa.link_from_shape;
        let aabb_a = sa.shape.compute_aabb(&pa).loosened(margin);
        for sb in &fb.shapes {
            let pb = poses[b] * sb.link_from_shape;
            if !aabb_a.intersects(&sb.shape.compute_aabb(&pb)) {
                continue;
            }
            if touches(&pa, &sa.shape, &pb, &sb.shape, margin) {
                return true;
            }
        }
    }
    false
}

/// True when the shapes overlap (margin 0) or are closer than `margin`. A pair parry cannot
/// test counts as touching (conservative); no such pair arises from convex shapes and
/// compounds of them.
pub(crate) fn touches(
    pose_a: &Isometry3<Real>,
    a: &SharedShape,
    pose_b: &Isometry3<Real>,
    b: &SharedShape,
    margin: Real,
) -> bool {
    if margin <= 0.0 {
        let res = query::intersection_test(pose_a, a.as_ref() as &dyn Shape, pose_b, b.as_ref());
        debug_assert!(res.is_ok(), "parry tests every pair of convex shapes");
        return res.unwrap_or(true);
    }
    pomnetf_geometry::distance::shapes_signed_distance(pose_a, a, pose_b, b) < margin
}

/// The self-collision pairs of a robot with `frames` and chain `joints`: links with shapes, of
/// different rigid bodies that are not adjacent (one joint apart), and that do not touch at
/// the configuration `home`.
pub(crate) fn default_self_pairs(
    frames: &[Frame],
    joints: &[Joint],
    home: &[Real],
) -> Vec<(usize, usize)> {
    let mut poses = vec![Isometry3::identity(); frames.len()];
    place_frames(frames, joints, home, &mut poses);
    let body_parent = |body: usize| frames[body].parent.map(|p| frames[p].body);
    let mut res = Vec::new();
    for a in 0..frames.len() {
        for b in a + 1..frames.len() {
            if frames[a].shapes.is_empty() || frames[b].shapes.is_empty() {
                continue;
            }
            let (ba, bb) = (frames[a].body, frames[b].body);
            if ba == bb || body_parent(ba) == Some(bb) || body_parent(bb) == Some(ba) {
                continue;
            }
            if links_touch(frames, &poses, a, b, 0.0) {
                continue;
            }
            res.push((a, b));
        }
    }
    res
}
