//! RMP smoothing of a plan's segments (Alg. 1, line 12), each smoothed segment checked again.

use crate::plan::Segment;
use crate::problem::Problem;
use crate::stats::SmoothingStats;
use crate::validate::{PlanValidationConfig, check_segment};

use super::{RmpConfig, poses_at, smooth_segment};

/// RMP smoothing of each segment of `solution` (Alg. 1, line 12; [`smooth_segment`]), each
/// smoothed segment re-validated alone by [`check_segment`]: its object poses are the original
/// ones at the smoothed configurations' progress ([`poses_at`]), so the object path keeps its
/// geometry. A segment whose smoothed motion fails the check keeps its IK waypoints (counted in
/// [`SmoothingStats::fallbacks`]), as does one the smoother returned unchanged
/// ([`SmoothingStats::unchanged`]). The ends of every segment stay where they were, so the
/// regrasp transits still join them.
pub fn smooth(
    problem: &Problem<'_>,
    segments: &mut [Segment],
    rmp: &RmpConfig,
    validation: &PlanValidationConfig,
) -> SmoothingStats {
    let mut stats = SmoothingStats { enabled: true, ..SmoothingStats::default() };
    for (index, segment) in segments.iter_mut().enumerate() {
        let Some(candidate) = smoothed(problem, segment, rmp) else {
            stats.unchanged += 1;
            continue;
        };
        if check_segment(problem, index, &candidate, validation).is_ok() {
            *segment = candidate;
            stats.smoothed += 1;
        } else {
            stats.fallbacks += 1;
        }
    }
    stats
}

/// [`smooth`] without the per-segment check, for a caller that validates the whole plan next
/// and reverts the segments it rejects (the planners' tail): `true` in `changed[i]` for each
/// segment replaced by its smoothed motion.
pub(crate) fn smooth_unchecked(
    problem: &Problem<'_>,
    segments: &mut [Segment],
    rmp: &RmpConfig,
    changed: &mut [bool],
) -> SmoothingStats {
    let mut stats = SmoothingStats { enabled: true, ..SmoothingStats::default() };
    for (segment, changed) in segments.iter_mut().zip(changed.iter_mut()) {
        match smoothed(problem, segment, rmp) {
            Some(candidate) => {
                *segment = candidate;
                *changed = true;
                stats.smoothed += 1;
            }
            None => stats.unchanged += 1,
        }
    }
    stats
}

/// The smoothed motion of one segment, or `None` when the smoother left it as it was.
fn smoothed(problem: &Problem<'_>, segment: &Segment, rmp: &RmpConfig) -> Option<Segment> {
    let report = smooth_segment(problem.robot(), &segment.joint_path, rmp);
    report.stats.smoothed().then(|| Segment {
        grasp: segment.grasp,
        object_path: poses_at(&segment.object_path, &report.progress),
        joint_path: report.trajectory,
        smoothed: true,
    })
}
