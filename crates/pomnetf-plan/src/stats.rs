//! What a planner call measures: timings and counts by stage, on success and on failure.
use pomnetf_geometry::Real;
use serde::{Deserialize, Serialize};

use crate::flow::FlowStop;

/// How a planner call went: timings and counts, on success and on failure.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(default)]
pub struct PlanStats {
    /// Wall-clock seconds by stage.
    pub timings: Timings,
    /// The top-level object path: why it stopped, steps, poses. `None` for a planner without
    /// one (or when it was not reached).
    pub flow: Option<FlowStats>,
    /// What OManip did (all zero for a planner that does not use it).
    pub omanip: OManipStats,
    /// Whether and how segments were smoothed.
    pub smoothing: SmoothingStats,
    /// The validation of the plan, when it ran and passed.
    pub validation: Option<PlanValidationStats>,
    /// Total translation of the object along its path, m (the paper's Length).
    pub object_translation: Real,
    /// Total rotation of the object along its path, rad.
    pub object_rotation: Real,
    /// Number of grasp changes.
    pub regrasps: usize,
    /// Clearance queries (signed distances of the object) of the planner's own object path
    /// search and shortcuts, over the call (the sampling baselines count them against
    /// [`Budget::ClearanceQueries`]; 0 for a planner that does not count them).
    pub clearance_queries: usize,
}

/// Wall-clock seconds by stage of a planner call.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(default)]
pub struct Timings {
    /// The object paths: the top-level flow (Eq. 13) and the re-planned halves of decouple, s.
    pub flow_s: Real,
    /// OManip without the object paths it asked for (IK, collision checks, transits), s.
    pub omanip_s: Real,
    /// RMP smoothing of the segments and their re-validation, s.
    pub smoothing_s: Real,
    /// The final validation ([`check_plan`](crate::check_plan)), s.
    pub validation_s: Real,
    /// The whole call, s. The paper's Time is `flow_s + omanip_s` (+ `smoothing_s`).
    pub total_s: Real,
}

/// The top-level object path of a flow planner.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct FlowStats {
    /// Why the flow stopped.
    pub stop: FlowStop,
    /// Steps taken (each moves both ends).
    pub steps: usize,
    /// Poses in the path.
    pub poses: usize,
    /// Metric distance between the ends where they stopped, m.
    pub gap: Real,
}

/// Counts of one OManip run (Alg. 1), over all recursion levels.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(default)]
pub struct OManipStats {
    /// Trajectory IK attempts (one per grasp tried per object path).
    pub grasps_tried: usize,
    /// Object paths (the whole one, decouple's halves) that failed the object check, so that
    /// no grasp was tried on them.
    pub invalid_paths: usize,
    /// Attempts that failed because IK did not reach a waypoint.
    pub unreachable: usize,
    /// Of those, the ones refused before any IK: at an end of the path the hand would be in
    /// an obstacle, or the hand's target is beyond the arm's reach.
    pub blocked_ends: usize,
    /// Attempts that failed on the joint continuity bound.
    pub jumps: usize,
    /// Attempts whose joint path collided (arm or held object).
    pub collisions: usize,
    /// Attempts refused because the transit from the previous grasp's configuration failed.
    pub transit_failures: usize,
    /// Regrasp transits searched (RRT-Connect in joint space) because the straight one
    /// collided.
    pub searched_transits: usize,
    /// Of those, the ones found.
    pub found_transits: usize,
    /// Calls of decouple (each splits one sub-problem at an intermediate pose).
    pub decouples: usize,
    /// Of those, the splits on the object path itself, where the grasp that carried the
    /// object farthest along it stopped (`OManipConfig::split_on_path`).
    pub path_splits: usize,
    /// Of the decouples, the splits at the path's waypoints of most clearance
    /// ([`crate::OManipConfig::clearance_splits`]).
    pub clearance_splits: usize,
    /// Of the decouples, the splits at rests screened by the grasps that reach them
    /// ([`crate::OManipConfig::regrasp_rests`]).
    pub regrasp_splits: usize,
    /// Grasp screens at candidate regrasp rests and at the ends of the sub-problems they join
    /// (one IK descent each, most refused without IK; counted in `grasps_tried` too).
    pub rest_screens: usize,
    /// Carries in joint space tried on decouple's sub-problems
    /// ([`crate::OManipConfig::joint_carry`]), one per grasp.
    pub carries_tried: usize,
    /// Of those, the ones that gave the sub-problem's motion.
    pub carries: usize,
    /// Deepest recursion level reached (0: the whole path).
    pub max_depth: usize,
    /// Object paths asked of the path function (the halves of decouple).
    pub replans: usize,
    /// Object paths the path function could not give.
    pub replan_failures: usize,
    /// IK waypoints solved, over all attempts.
    pub waypoints: usize,
}

/// What smoothing did.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(default)]
pub struct SmoothingStats {
    /// Whether smoothing was on.
    pub enabled: bool,
    /// Segments smoothed and kept.
    pub smoothed: usize,
    /// Segments the smoother returned unchanged (it could not meet its deviation bounds).
    pub unchanged: usize,
    /// Segments whose smoothed motion failed validation: the IK waypoints were kept.
    pub fallbacks: usize,
}

/// A valid object path's measures.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ObjectPathStats {
    /// Metric length (m, angles weighted by the metric) along the path.
    pub length: Real,
    /// Translation length, m.
    pub translation_length: Real,
    /// Total rotation, rad.
    pub rotation_length: Real,
    /// Smallest clearance over the poses whose clearance was computed, m (every other pose
    /// is certified to keep more than the required clearance).
    pub min_clearance: Real,
    /// Poses checked.
    pub checked: usize,
    /// Of those, the poses whose clearance was computed (the others were certified by the
    /// clearance of an earlier one).
    #[serde(default)]
    pub computed: usize,
}

/// A valid plan's measures.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct PlanValidationStats {
    /// The object path's.
    pub object: ObjectPathStats,
    /// Segment waypoints checked.
    pub arm_waypoints: usize,
    /// Transit waypoints checked.
    pub transit_waypoints: usize,
    /// Largest distance of the tool frame from where the grasp puts it, m.
    pub max_hand_translation: Real,
    /// Largest rotation of the tool frame from where the grasp puts it, rad.
    pub max_hand_rotation: Real,
}
