//! Rotation shortcuts of a flow path: the object keeps the flow's positions and turns the short
//! way wherever it can.
//!
//! - [`unwind_rotations`]: replaces the orientations of stretches of a path by the geodesic
//!   between the stretch's end orientations, where the object stays valid.
//!
//! The flow of Eq. 13 moves the roll-pitch-yaw coordinates by the field's gradient, which is
//! far noisier in the angles than in the position (a short training, and a metric in which a
//! radian costs 0.1 m); measured on the quick run's U-tunnel crossings, the flow's paths turned
//! the object 7.7 rad on average where RRT-Connect's turned it 2.6 rad
//! (`docs/field-tuning.md`). Every turn a grasp must follow shortens the stretch one grasp can
//! carry, so the arm fails on paths whose object motion is valid.
//!
//! The shortcut keeps every position of the path (its Length, the object's translation, is the
//! field's) and, on a stretch from waypoint `i` to `j`, puts the orientation at waypoint `k` on
//! the geodesic from `R_i` to `R_j` at the stretch's share of translation travelled up to `k`
//! (of waypoints, where the stretch does not translate). A stretch is kept when the object path
//! check ([`check_object_path`], the validator's resolution) passes on it; otherwise it is split
//! at its middle waypoint, which keeps its orientation, down to a number of levels. The whole
//! path is tried first, so a path that can turn straight from its start to its goal orientation
//! does; the work is at most one path check per level. Deterministic: no randomness.
//!
//! Off by default in the field planner ([`crate::FieldPlannerConfig::unwind`]): on the quick
//! run's 180 crossing cases it solved 8 more with POM-NeTF's fields (20 gained, 12 lost, within
//! the noise of such flips) and one fewer of the 16 of the trained-field test; the measurements
//! are in `docs/field-tuning.md`.

use pomnetf_geometry::{Pose, PoseMetric, Real};

use crate::problem::Problem;
use crate::validate::{ValidationConfig, check_object_path};

/// Replaces orientations of `poses` by geodesic stretches (see the module docs), trying
/// bisection levels down to `depth` (0: the whole path only). The ends and every position stay.
/// Returns the number of stretches replaced.
pub fn unwind_rotations(
    problem: &Problem<'_>,
    poses: &mut [Pose],
    cfg: &ValidationConfig,
    depth: usize,
) -> usize {
    if poses.len() < 3 {
        return 0;
    }
    let last = poses.len() - 1;
    unwind_stretch(problem, poses, cfg, 0, last, depth)
}

fn unwind_stretch(
    problem: &Problem<'_>,
    poses: &mut [Pose],
    cfg: &ValidationConfig,
    i: usize,
    j: usize,
    depth: usize,
) -> usize {
    if j < i + 2 {
        return 0;
    }
    let candidate = geodesic_stretch(&poses[i..=j]);
    let (a, b) = (candidate[0], candidate[candidate.len() - 1]);
    let metric = PoseMetric::default();
    let valid =
        check_object_path(problem.scene(), problem.object(), &candidate, &a, &b, &metric, cfg)
            .is_ok();
    if valid {
        poses[i..=j].copy_from_slice(&candidate);
        return 1;
    }
    if depth == 0 {
        return 0;
    }
    let m = (i + j) / 2;
    unwind_stretch(problem, poses, cfg, i, m, depth - 1)
        + unwind_stretch(problem, poses, cfg, m, j, depth - 1)
}

/// The stretch with its positions and its end orientations, and between them the geodesic
/// orientation at each waypoint's share of the translation (or of the waypoints).
fn geodesic_stretch(stretch: &[Pose]) -> Vec<Pose> {
    let n = stretch.len() - 1;
    let mut travelled = Vec::with_capacity(stretch.len());
    let mut sum = 0.0;
    travelled.push(0.0);
    for w in stretch.windows(2) {
        sum += w[0].translation_distance(&w[1]);
        travelled.push(sum);
    }
    let (q0, q1) = (stretch[0].rotation(), stretch[n].rotation());
    stretch
        .iter()
        .enumerate()
        .map(|(k, p)| {
            if k == 0 || k == n {
                return *p;
            }
            let s: Real = if sum > 1e-9 { travelled[k] / sum } else { k as Real / n as Real };
            let q = q0.try_slerp(&q1, s, 1e-9).unwrap_or_else(|| q0.nlerp(&q1, s));
            let (roll, pitch, yaw) = q.euler_angles();
            Pose::new(p.x, p.y, p.z, roll, pitch, yaw)
        })
        .collect()
}

#[cfg(test)]
mod tests;
