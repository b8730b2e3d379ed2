//! The one validator every planner and the benchmark share (SPEC.md §6).
//!
//! - [`check_object_path`]: the object's path densely interpolated (at most 2 mm and 1 degree
//!   apart, by the project's one interpolation [`Pose::interpolate`]) and each pose checked with
//!   the object's collision geometry against the scene, inside the workspace, and the endpoints
//!   within tolerance of the start and goal.
//!   Not every pose needs a distance query: a pose whose clearance exceeds the required one by
//!   `c` certifies the poses after it that no point of the object's collision geometry is
//!   farther than `c` from (translation plus bounding radius times rotation angle), so the
//!   check computes the clearance only where that bound runs out (conservative advancement).
//!   Every sample is still checked; the result is the same as computing each one.
//!
//! - [`check_plan`]: a whole [`Plan`] of a [`Problem`]: its structure (segments joined at
//!   their ends, one regrasp between consecutive segments, grasps of the problem), the object
//!   path as above, each segment's joint path (limits, continuity, the arm and the held object
//!   collision-free, by [`check_joint_path`] with [`Attached`]), the hand following the object
//!   (the tool frame at each waypoint within a tolerance of `world_from_obj * obj_from_grasp`),
//!   and each regrasp's transit (limits, continuity, the arm collision-free with the hand free,
//!   and the arm's links other than the hand clear of the object resting at the regrasp pose).
//!
//! The checks are independent of how a path was found: a plan is successful only if it passes.

use pomnetf_geometry::check::SettingError;
use pomnetf_geometry::math::Isometry3;
use pomnetf_geometry::{Pose, PoseMetric, Real};
use pomnetf_kinematics::{Attached, PathCheck, PathCheckConfig, check_joint_path};
use serde::Deserialize;

use crate::failure::PlanFailure;
use crate::plan::{Plan, Segment, join_segments};
use crate::problem::Problem;
use crate::stats::PlanValidationStats;

mod object_path;
mod report;
mod transit;

pub use object_path::{
    ValidationConfig, check_object_path, check_object_path_counted, path_lengths,
};
pub(crate) use report::arm_failure;
pub use transit::check_transit;
pub(crate) use transit::{transit_opening, transit_probe_collides};

/// Settings of [`check_plan`]; every default is documented.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct PlanValidationConfig {
    /// The object path check. Default: `ValidationConfig::default()` (2 mm, 1 degree steps;
    /// endpoints within 1 mm and 0.01 rad).
    pub object: ValidationConfig,
    /// The joint path checks of segments and transits. Default: `PathCheckConfig::default()`
    /// (continuity bound 0.5 rad per waypoint, collisions every 0.005 rad).
    pub arm: PathCheckConfig,
    /// Largest distance between the tool frame's origin and where the grasp puts it on the
    /// object path, at every waypoint, m. Default: 0.005.
    pub hand_translation: Real,
    /// Largest rotation between the tool frame and where the grasp puts it, rad.
    /// Default: 0.05 (about 3 degrees).
    pub hand_rotation: Real,
    /// Largest difference between a recorded grasp and the problem's grasp of that index, and
    /// between a transit's ends and the segments' configurations (m, rad). Default: 1e-6.
    pub match_tolerance: Real,
}

impl PlanValidationConfig {
    /// Refuses settings the validator cannot work with.
    pub fn check(&self) -> Result<(), SettingError> {
        self.object.check().map_err(|e| e.within("object"))?;
        self.arm.check().map_err(|e| e.within("arm"))
    }
}

impl Default for PlanValidationConfig {
    fn default() -> PlanValidationConfig {
        PlanValidationConfig {
            object: ValidationConfig::default(),
            arm: PathCheckConfig::default(),
            hand_translation: 0.005,
            hand_rotation: 0.05,
            match_tolerance: 1e-6,
        }
    }
}

/// Checks `plan` as a solution of `problem` (see the module doc); the first violation, or the
/// plan's measures.
pub fn check_plan(
    problem: &Problem<'_>,
    plan: &Plan,
    cfg: &PlanValidationConfig,
) -> Result<PlanValidationStats, PlanFailure> {
    let (scene, object, robot) = (problem.scene(), problem.object(), problem.robot());
    if plan.segments.is_empty() {
        return Err(PlanFailure::NoSegments);
    }
    for (segment, s) in plan.segments.iter().enumerate() {
        let (poses, configurations) = (s.object_path.len(), s.joint_path.len());
        if poses == 0 || poses != configurations {
            return Err(PlanFailure::SegmentLength { segment, poses, configurations });
        }
        let index = s.grasp.index;
        let matches = problem.grasps().get(index).is_some_and(|g| {
            let want = Pose::from_isometry(&g.obj_from_grasp);
            want.translation_distance(&s.grasp.obj_from_grasp) <= cfg.match_tolerance
                && want.rotation_angle(&s.grasp.obj_from_grasp) <= cfg.match_tolerance
        });
        if !matches {
            return Err(PlanFailure::GraspMismatch { segment, index });
        }
    }
    let joined = join_segments(&plan.segments);
    let same_pose = |a: &Pose, b: &Pose| {
        a.translation_distance(b) <= cfg.match_tolerance
            && a.rotation_angle(b) <= cfg.match_tolerance
    };
    if joined.len() != plan.object_path.len()
        || joined.iter().zip(&plan.object_path).any(|(a, b)| !same_pose(a, b))
    {
        return Err(PlanFailure::ObjectPathMismatch);
    }
    let expected = plan.segments.len() - 1;
    if plan.regrasps.len() != expected {
        return Err(PlanFailure::RegraspCount { expected, got: plan.regrasps.len() });
    }
    let same_q = |a: &[Real], b: &[Real]| {
        a.len() == b.len() && a.iter().zip(b).all(|(x, y)| (x - y).abs() <= cfg.match_tolerance)
    };
    for (regrasp, r) in plan.regrasps.iter().enumerate() {
        let (before, after) = (&plan.segments[regrasp], &plan.segments[regrasp + 1]);
        let (end_pose, start_pose) = (before.object_path.last(), after.object_path.first());
        let ok = r.before == regrasp
            && r.after == regrasp + 1
            && end_pose.is_some_and(|p| same_pose(p, &r.pose))
            && start_pose.is_some_and(|p| same_pose(p, &r.pose))
            && r.transit.len() >= 2
            && same_q(&r.transit[0], before.joint_path.last().expect("checked non-empty"))
            && same_q(r.transit.last().expect("checked"), &after.joint_path[0]);
        if !ok {
            return Err(PlanFailure::RegraspMismatch { regrasp });
        }
    }
    let object_stats = check_object_path(
        scene,
        object,
        &plan.object_path,
        problem.start(),
        problem.goal(),
        &PoseMetric::default(),
        &cfg.object,
    )
    .map_err(|failure| PlanFailure::ObjectPath { failure })?;
    let (mut max_hand_translation, mut max_hand_rotation): (Real, Real) = (0.0, 0.0);
    let mut arm_waypoints = 0;
    for (segment, s) in plan.segments.iter().enumerate() {
        let (translation, rotation) = check_segment(problem, segment, s, cfg)?;
        max_hand_translation = max_hand_translation.max(translation);
        max_hand_rotation = max_hand_rotation.max(rotation);
        arm_waypoints += s.joint_path.len();
    }
    let rests = crate::rest::problem_rests(problem);
    for (regrasp, r) in plan.regrasps.iter().enumerate() {
        if let Err(reason) = crate::rest::check_rest(problem, rests.as_deref(), &r.pose) {
            return Err(PlanFailure::RegraspNotAtRest { regrasp, pose: r.pose, reason });
        }
    }
    let mut transit_waypoints = 0;
    for (regrasp, r) in plan.regrasps.iter().enumerate() {
        let opening = transit_opening(&plan.segments[regrasp], &plan.segments[regrasp + 1]);
        let open_hand = robot.with_opening(opening);
        check_transit(&open_hand, scene, object, &r.pose, &r.transit, &cfg.arm)
            .map_err(|(waypoint, failure)| PlanFailure::Transit { regrasp, waypoint, failure })?;
        transit_waypoints += r.transit.len();
    }
    Ok(PlanValidationStats {
        object: object_stats,
        arm_waypoints,
        transit_waypoints,
        max_hand_translation,
        max_hand_rotation,
    })
}

/// Checks segment number `index` of a plan alone: as many configurations as object poses, its
/// joint path with the object attached by its grasp ([`check_joint_path`]: limits,
/// continuity, arm and held object collision-free), and the hand following the object (the
/// tool frame within `hand_translation` and `hand_rotation` of `world_from_obj *
/// obj_from_grasp` at every waypoint). Returns the largest hand deviation (m, rad). The object
/// path itself and the grasp's origin are checked by [`check_plan`].
pub fn check_segment(
    problem: &Problem<'_>,
    index: usize,
    segment: &Segment,
    cfg: &PlanValidationConfig,
) -> Result<(Real, Real), PlanFailure> {
    let (scene, object, robot) = (problem.scene(), problem.object(), problem.robot());
    let (poses, configurations) = (segment.object_path.len(), segment.joint_path.len());
    if poses == 0 || poses != configurations {
        return Err(PlanFailure::SegmentLength { segment: index, poses, configurations });
    }
    let obj_from_grasp = segment.grasp.obj_from_grasp.to_isometry();
    let attached = Attached { object, tool_from_obj: obj_from_grasp.inverse() };
    // The fingers closed on the object: at the grasp's width.
    let holding = robot.with_opening(segment.grasp.width);
    if let PathCheck::Invalid(f) =
        check_joint_path(&holding, scene, &segment.joint_path, Some(&attached), &cfg.arm)
    {
        let (waypoint, failure) = arm_failure(robot, scene, &f);
        return Err(PlanFailure::Arm { segment: index, waypoint, failure });
    }
    let mut frames = vec![Isometry3::identity(); robot.n_frames()];
    let (mut max_translation, mut max_rotation): (Real, Real) = (0.0, 0.0);
    for (waypoint, (pose, q)) in segment.object_path.iter().zip(&segment.joint_path).enumerate() {
        pomnetf_kinematics::fk_into(robot, q, &mut frames);
        let world_from_tool = scene.world_from_base * frames[robot.tool()];
        let want = pose.to_isometry() * obj_from_grasp;
        let translation = (world_from_tool.translation.vector - want.translation.vector).norm();
        let rotation = world_from_tool.rotation.angle_to(&want.rotation);
        max_translation = max_translation.max(translation);
        max_rotation = max_rotation.max(rotation);
        if translation > cfg.hand_translation || rotation > cfg.hand_rotation {
            return Err(PlanFailure::HandOffPath {
                segment: index,
                waypoint,
                translation,
                rotation,
            });
        }
    }
    Ok((max_translation, max_rotation))
}

#[cfg(test)]
mod tests;
