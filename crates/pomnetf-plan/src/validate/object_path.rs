//! The object path check: the object densely interpolated along its path, each pose checked against the scene and the workspace (conservative advancement between distance queries).

use pomnetf_geometry::check::{self, SettingError};
use pomnetf_geometry::distance::signed_distance;
use pomnetf_geometry::{Object, Pose, PoseMetric, Real, Scene};
use serde::{Deserialize, Serialize};

use crate::failure::ObjectPathFailure;
use crate::stats::ObjectPathStats;

/// Settings of the validator; every default is documented.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields, default)]
pub struct ValidationConfig {
    /// Largest translation (m) between checked poses. Default: 0.002.
    pub max_translation_step: Real,
    /// Largest rotation (rad, geodesic) between checked poses. Default: 1 degree.
    pub max_rotation_step: Real,
    /// Smallest clearance (m) the object must keep from every obstacle. Default: 0 (touching
    /// is a collision: the signed distance must be positive).
    pub min_clearance: Real,
    /// Largest translation (m) between a path's ends and the start and goal. Default: 0.001.
    pub endpoint_translation: Real,
    /// Largest rotation (rad) between a path's ends and the start and goal. Default: 0.01.
    pub endpoint_rotation: Real,
}

impl ValidationConfig {
    /// Refuses settings the object check cannot work with.
    pub fn check(&self) -> Result<(), SettingError> {
        check::positive("max_translation_step", self.max_translation_step)?;
        check::positive("max_rotation_step", self.max_rotation_step)
    }
}

impl Default for ValidationConfig {
    fn default() -> ValidationConfig {
        ValidationConfig {
            max_translation_step: 0.002,
            max_rotation_step: 1f64.to_radians(),
            min_clearance: 0.0,
            endpoint_translation: 0.001,
            endpoint_rotation: 0.01,
        }
    }
}

/// The measures of a path's polyline (no collision checks).
pub fn path_lengths(poses: &[Pose], metric: &PoseMetric) -> (Real, Real, Real) {
    poses.windows(2).fold((0.0, 0.0, 0.0), |(l, t, r), w| {
        (
            l + metric.distance(&w[0], &w[1]),
            t + w[0].translation_distance(&w[1]),
            r + w[0].rotation_angle(&w[1]),
        )
    })
}

/// Checks an object path from `start` to `goal` (see the module doc).
pub fn check_object_path(
    scene: &Scene,
    object: &Object,
    poses: &[Pose],
    start: &Pose,
    goal: &Pose,
    metric: &PoseMetric,
    cfg: &ValidationConfig,
) -> Result<ObjectPathStats, ObjectPathFailure> {
    let mut computed = 0;
    check_object_path_counted(scene, object, poses, start, goal, metric, cfg, &mut computed)
}

/// [`check_object_path`], adding to `queries` the clearance queries (signed distances) it made,
/// whether the path passes or not: the work a planner's path search spends on it.
#[allow(clippy::too_many_arguments, reason = "check_object_path's inputs and the counter")]
pub fn check_object_path_counted(
    scene: &Scene,
    object: &Object,
    poses: &[Pose],
    start: &Pose,
    goal: &Pose,
    metric: &PoseMetric,
    cfg: &ValidationConfig,
    queries: &mut usize,
) -> Result<ObjectPathStats, ObjectPathFailure> {
    let (Some(first), Some(last)) = (poses.first(), poses.last()) else {
        return Err(ObjectPathFailure::Empty);
    };
    if let Some(index) = poses.iter().position(|p| !p.is_finite()) {
        return Err(ObjectPathFailure::NonFinite { index });
    }
    for (goal_end, end, want) in [(false, first, start), (true, last, goal)] {
        let (translation, rotation) = (end.translation_distance(want), end.rotation_angle(want));
        if translation > cfg.endpoint_translation || rotation > cfg.endpoint_rotation {
            return Err(ObjectPathFailure::Endpoint { goal: goal_end, translation, rotation });
        }
    }
    let mut min_clearance = Real::INFINITY;
    let (mut checked, mut computed) = (0, 0);
    // No point of the collision geometry is farther than this from the object's origin.
    let radius = {
        let local = object.collision().compute_local_aabb();
        local.mins.coords.abs().sup(&local.maxs.coords.abs()).norm()
    };
    // The last pose whose clearance was computed, and what it had to spare.
    let mut anchor: Option<(Pose, Real)> = None;
    let mut check = |segment: usize, pose: Pose| -> Result<(), ObjectPathFailure> {
        checked += 1;
        if !scene.in_workspace(&pose) {
            return Err(ObjectPathFailure::OutsideWorkspace { segment, pose });
        }
        if let Some((a, spare)) = anchor {
            // The farthest any point of the object moved since `a`, with a safety factor.
            let moved = a.translation_distance(&pose) + radius * a.rotation_angle(&pose);
            if moved < CERTIFY_FRACTION * spare {
                return Ok(());
            }
        }
        computed += 1;
        *queries += 1;
        let clearance = signed_distance(scene, object, &pose.to_isometry());
        min_clearance = min_clearance.min(clearance);
        if clearance <= cfg.min_clearance {
            return Err(ObjectPathFailure::Collision { segment, pose, clearance });
        }
        anchor = Some((pose, clearance - cfg.min_clearance));
        Ok(())
    };
    check(0, *first)?;
    for (segment, w) in poses.windows(2).enumerate() {
        let n = PoseMetric::steps_between(
            &w[0],
            &w[1],
            cfg.max_translation_step,
            cfg.max_rotation_step,
        );
        for k in 1..=n {
            let pose = if k == n { w[1] } else { w[0].interpolate(&w[1], k as Real / n as Real) };
            check(segment, pose)?;
        }
    }
    let (length, translation_length, rotation_length) = path_lengths(poses, metric);
    Ok(ObjectPathStats {
        length,
        translation_length,
        rotation_length,
        min_clearance,
        checked,
        computed,
    })
}

/// The part of a pose's spare clearance that certifies the poses after it (the rest absorbs
/// the distance queries' own tolerance).
const CERTIFY_FRACTION: Real = 0.9;
