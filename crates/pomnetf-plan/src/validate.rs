//! The one validator every planner and the benchmark share (SPEC.md §6).
//!
//! - [`check_object_path`]: the object's path densely interpolated (at most 2 mm and 1 degree
//!   apart, by the project's one interpolation [`Pose::interpolate`]) and each pose checked with
//!   the object's collision geometry against the scene, inside the workspace, and the endpoints
//!   within tolerance of the start and goal.
//!
//! The checks are independent of how a path was found: a plan is successful only if it passes.

use pomnetf_geometry::distance::signed_distance;
use pomnetf_geometry::{Object, Pose, PoseMetric, Real, Scene};
use serde::Serialize;

/// Settings of the validator; every default is documented.
#[derive(Debug, Clone, Copy, PartialEq, serde::Deserialize, Serialize)]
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

/// Why an object path is invalid.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(tag = "kind", rename_all = "kebab-case")]
pub enum ObjectPathFailure {
    /// The path has no poses.
    Empty,
    /// A pose has a non-finite coordinate.
    NonFinite {
        /// Index of the pose in the path.
        index: usize,
    },
    /// The first pose is not the start, or the last not the goal.
    Endpoint {
        /// `true` for the goal end.
        goal: bool,
        /// Translation error, m.
        translation: Real,
        /// Rotation error, rad.
        rotation: Real,
    },
    /// The object leaves the workspace.
    OutsideWorkspace {
        /// Segment index (between `poses[segment]` and `poses[segment + 1]`).
        segment: usize,
        /// The offending interpolated pose.
        pose: Pose,
    },
    /// The object collides (or comes closer than the minimum clearance).
    Collision {
        /// Segment index.
        segment: usize,
        /// The offending interpolated pose.
        pose: Pose,
        /// Its signed clearance, m (negative: penetration).
        clearance: Real,
    },
}

/// A valid object path's measures.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ObjectPathStats {
    /// Metric length (m, angles weighted by the metric) along the path.
    pub length: Real,
    /// Translation length, m.
    pub translation_length: Real,
    /// Total rotation, rad.
    pub rotation_length: Real,
    /// Smallest clearance over the checked poses, m.
    pub min_clearance: Real,
    /// Poses checked.
    pub checked: usize,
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
    let mut checked = 0;
    let mut check = |segment: usize, pose: Pose| -> Result<(), ObjectPathFailure> {
        checked += 1;
        if !scene.in_workspace(&pose) {
            return Err(ObjectPathFailure::OutsideWorkspace { segment, pose });
        }
        let clearance = signed_distance(scene, object, &pose.to_isometry());
        min_clearance = min_clearance.min(clearance);
        if clearance <= cfg.min_clearance {
            return Err(ObjectPathFailure::Collision { segment, pose, clearance });
        }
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
    Ok(ObjectPathStats { length, translation_length, rotation_length, min_clearance, checked })
}

#[cfg(test)]
mod tests;
