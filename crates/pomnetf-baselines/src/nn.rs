//! Nearest neighbours over object poses: a k-d tree ([kiddo]) over an embedding of SE(3) in R^7.
//!
//! - [`embed`]: a pose as `[x, y, z, s qw, s qx, s qy, s qz]`, the unit quaternion of its
//!   rotation scaled by `s = 2 rot_weight` and its sign made canonical (`qw >= 0`).
//! - [`PoseTree`]: an insert-only k-d tree of embedded poses; [`PoseTree::nearest`] queries
//!   both signs of the quaternion, so it finds the nearest pose in [`embedding_distance`].
//!
//! # Why this embedding
//!
//! A rotation is `q` or `-q`; the chord `min(|qa - qb|, |qa + qb|)` is `2 sin(theta / 4)` for
//! the geodesic angle `theta` between them, monotone in `theta` on `[0, pi]`, so the nearest
//! rotation by chord is the nearest by angle. Scaled by `2 rot_weight` the chord is
//! `rot_weight * theta` to first order (and 10% short of it at `theta = pi`), the weight of
//! `PoseMetric`. Storing `q` with `qw >= 0` and querying with `q` and `-q` gives the minimum
//! over both signs exactly, with Euclidean distance inside the tree. Roll-pitch-yaw
//! coordinates would not do: they wrap, and near pitch = +-pi/2 far-apart triples are one
//! rotation.
//!
//! # Why kiddo
//!
//! Measured on this machine (release, 7-D points grown like an RRT, one query and one insert
//! per step): kiddo's mutable tree took 0.7 / 1.4 / 2.3 / 4.6 us per step at 500 / 2k / 10k /
//! 50k points, a linear scan 0.5 / 2.2 / 11 / 67 us, and a hand-written bucketed k-d tree 1.3
//! / 3.4 / 6.1 / 15 us. The trees of a query stay under a few thousand nodes, where all of
//! these are small beside the collision checks; kiddo keeps that true for long runs.

use kiddo::SquaredEuclidean;
use kiddo::float::kdtree::KdTree;
use pomnetf_geometry::{Pose, Real};

/// Dimension of the embedding of [`embed`].
pub(crate) const EMBED_DIM: usize = 7;

/// Points per leaf of the k-d tree.
const BUCKET: usize = 32;

/// The embedding of `pose` (see the module docs): position in meters, then the canonical unit
/// quaternion (`qw >= 0`) times `2 rot_weight` (m/rad).
pub(crate) fn embed(pose: &Pose, rot_weight: Real) -> [Real; EMBED_DIM] {
    let q = pose.rotation().into_inner();
    let sign = if q.w < 0.0 { -1.0 } else { 1.0 };
    let s = 2.0 * rot_weight * sign;
    [pose.x, pose.y, pose.z, s * q.w, s * q.i, s * q.j, s * q.k]
}

/// Distance between two poses in the embedding, minimized over the sign of the quaternion,
/// meters: `sqrt(|dp|^2 + (2 rot_weight)^2 min(|qa - qb|^2, |qa + qb|^2))`.
pub(crate) fn embedding_distance(a: &Pose, b: &Pose, rot_weight: Real) -> Real {
    let (ea, eb) = (embed(a, rot_weight), embed(b, rot_weight));
    squared(&ea, &eb, 1.0).min(squared(&ea, &eb, -1.0)).sqrt()
}

/// An insert-only set of poses with nearest-neighbour queries in [`embedding_distance`].
/// Items are the insertion indices `0, 1, 2, ...`.
#[derive(Debug)]
pub struct PoseTree {
    tree: KdTree<Real, u64, EMBED_DIM, BUCKET, u32>,
    rot_weight: Real,
    len: usize,
}

impl PoseTree {
    /// An empty tree with rotations weighted by `rot_weight` (m/rad, as in `PoseMetric`).
    pub fn new(rot_weight: Real) -> PoseTree {
        PoseTree { tree: KdTree::new(), rot_weight, len: 0 }
    }

    /// Number of poses added.
    pub fn len(&self) -> usize {
        self.len
    }

    /// True when no pose was added.
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// Adds `pose` as item [`PoseTree::len`] and returns that index. A pose equal to one added
    /// before is counted but not stored again (the k-d tree holds at most a bucket of equal
    /// points): queries then return the earlier, equally near item.
    pub fn add(&mut self, pose: &Pose) -> usize {
        let index = self.len;
        self.len += 1;
        let e = embed(pose, self.rot_weight);
        let duplicate = index > 0 && self.nearest_embedded(&e).1 == 0.0;
        if !duplicate {
            self.tree.add(&e, index as u64);
        }
        index
    }

    /// The item nearest to `pose` and its [`embedding_distance`], meters; `None` when empty.
    pub fn nearest(&self, pose: &Pose) -> Option<(usize, Real)> {
        if self.len == 0 {
            return None;
        }
        let (item, squared) = self.nearest_embedded(&embed(pose, self.rot_weight));
        Some((item, squared.sqrt()))
    }

    /// Nearest item and squared distance over both signs of the query's quaternion.
    fn nearest_embedded(&self, e: &[Real; EMBED_DIM]) -> (usize, Real) {
        let flipped = std::array::from_fn(|i| if i < 3 { e[i] } else { -e[i] });
        let a = self.tree.nearest_one::<SquaredEuclidean>(e);
        let b = self.tree.nearest_one::<SquaredEuclidean>(&flipped);
        // Ties go to the lower index, so the result does not depend on the tree's layout.
        let pick = if (b.distance, b.item) < (a.distance, a.item) { b } else { a };
        (pick.item as usize, pick.distance)
    }
}

fn squared(a: &[Real; EMBED_DIM], b: &[Real; EMBED_DIM], sign: Real) -> Real {
    let mut res = 0.0;
    for i in 0..EMBED_DIM {
        let bi = if i < 3 { b[i] } else { sign * b[i] };
        res += (a[i] - bi) * (a[i] - bi);
    }
    res
}

#[cfg(test)]
mod tests;
