//! The planning problem, its outcome, and the [`Planner`] trait every planner implements (the
//! field planners of this crate, RRT-Connect and JIST in `pomnetf-baselines`).
//!
//! - [`Problem`]: scene, object, robot, grasps (best first), start and goal object poses, an
//!   optional reachability map, and limits; [`Problem::new`] refuses broken input (a pose that is
//!   not finite, outside the workspace, or in collision) with an [`Error`] naming the pose.
//! - [`Planner::plan`]: a [`PlanOutcome`], [`Solved`](PlanOutcome::Solved) with a [`Plan`] that
//!   passed [`check_plan`](crate::check_plan), or [`Failed`](PlanOutcome::Failed) with a
//!   [`Failure`] and its reason; [`PlanStats`] either way.
//!
//! A [`Plan`] is what `plan.json` holds (its format is in `docs/formats.md`): the object path,
//! the segments (one grasp each, the object poses and the arm's configurations at the same
//! waypoints), the regrasps between segments (the pose where the object rests and the arm's
//! transit with the hand free), and the stats. Everything in it is plain data in meters,
//! radians and seconds, in the world frame unless said otherwise.

use pomnetf_geometry::distance::signed_distance;
use pomnetf_geometry::placement::Rests;
use pomnetf_geometry::{Object, Pose, Reachability, Real, Scene};
use pomnetf_kinematics::{Grasp, Robot};
use serde::{Deserialize, Serialize};

use crate::error::{End, Error, PoseErrorKind, Result};
use crate::flow::FlowStop;
use crate::validate::{ObjectPathFailure, PlanFailure, PlanValidationStats};

/// The `schema` of [`Plan`] records this build writes.
pub const PLAN_SCHEMA: u32 = 1;

/// A planner: a problem in, an outcome with stats out. A failure to plan is an outcome; `Err`
/// is for input the planner cannot work with (a robot it was not configured for, ...).
pub trait Planner {
    /// The planner's name as it appears in records (`pom-netf`, `ntfields`, `p-ntfields`,
    /// `rrt-connect`, `jist`).
    fn name(&self) -> &str;

    /// Plans `problem`. A [`PlanOutcome::Solved`] plan has passed
    /// [`check_plan`](crate::check_plan).
    fn plan(&self, problem: &Problem<'_>) -> Result<PlanOutcome>;
}

/// A planning problem: move `object` from `start` to `goal` in `scene` with `robot`, holding it
/// with one of `grasps` at a time. Built by [`Problem::new`], which checks both poses.
#[derive(Clone, Copy)]
pub struct Problem<'a> {
    scene: &'a Scene,
    object: &'a Object,
    robot: &'a Robot,
    grasps: &'a [Grasp],
    start: Pose,
    goal: Pose,
    reachability: Option<&'a dyn Reachability>,
    rests: Option<&'a Rests>,
    limits: Limits,
}

/// Limits of one planner call.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Limits {
    /// Wall-clock budget of one [`Planner::plan`] call, seconds; a planner stops with
    /// [`FailureReason::TimeLimit`] past it. Default: 30.
    pub time_s: Real,
}

/// What a planner returns: a plan that passed validation, or a failure with its reason.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "outcome", rename_all = "kebab-case")]
#[allow(clippy::large_enum_variant, reason = "one outcome per call; boxing buys nothing")]
pub enum PlanOutcome {
    /// A plan that passed [`check_plan`](crate::check_plan).
    Solved(Plan),
    /// No plan, and why.
    Failed(Failure),
}

/// A plan: the object's path and the arm's motion along it (the `plan.json` record).
///
/// The segments follow each other: segment `i + 1` starts at the object pose where segment `i`
/// ends, and between them is `regrasps[k]` with `before == i`, `after == i + 1`. One segment
/// and no regrasp when one grasp carries the object all the way.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Plan {
    /// [`PLAN_SCHEMA`].
    pub schema: u32,
    /// The planner's name ([`Planner::name`]).
    pub planner: String,
    /// The scene's name.
    pub scene: String,
    /// The object's name.
    pub object: String,
    /// The robot's name.
    pub robot: String,
    /// The names of the robot's chain joints, the order of every configuration `q` below.
    pub joint_names: Vec<String>,
    /// `world_from_base` of the robot as `[x, y, z, roll, pitch, yaw]` (m, rad).
    pub world_from_base: Pose,
    /// The start object pose p_s, world frame.
    pub start: Pose,
    /// The goal object pose p_g, world frame.
    pub goal: Pose,
    /// The whole object path from `start` to `goal`: the segments' object paths joined (each
    /// junction pose once).
    pub object_path: Vec<Pose>,
    /// The arm's motion, one segment per grasp held.
    pub segments: Vec<Segment>,
    /// The grasp changes between segments, in order.
    pub regrasps: Vec<Regrasp>,
    /// How the plan was found and what it measures.
    pub stats: PlanStats,
}

/// One stretch of the plan with one grasp: the object poses and the arm's configurations at
/// the same waypoints (`object_path[i]` is held at `joint_path[i]`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Segment {
    /// The grasp held.
    pub grasp: PlanGrasp,
    /// The object poses, world frame.
    pub object_path: Vec<Pose>,
    /// The arm's configuration at each object pose, rad (m for prismatic joints), in the
    /// order of [`Plan::joint_names`]. After smoothing these are the smoothed waypoints.
    pub joint_path: Vec<Vec<Real>>,
    /// Whether `joint_path` is the RMP-smoothed motion (false: the IK waypoints).
    pub smoothed: bool,
}

/// A grasp as the plan records it.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct PlanGrasp {
    /// Its index in the problem's grasp list (best first).
    pub index: usize,
    /// `obj_from_grasp`: the tool (tcp) frame in the object frame, `[x, y, z, roll, pitch,
    /// yaw]` (m, rad). The hand is at `world_from_obj * obj_from_grasp`.
    pub obj_from_grasp: Pose,
    /// Distance between the two contacts, m.
    pub width: Real,
    /// The finger opening the grasp was checked at, m.
    pub opening: Real,
    /// The sampler's stability score in [0, 1].
    pub score: Real,
}

/// A grasp change: the object rests at `pose` while the hand lets go (end of segment
/// `before`), moves with the arm along `transit`, and grasps again (start of segment `after`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Regrasp {
    /// The object pose p_c where the grasp changes, world frame (decouple's intermediate pose):
    /// a stable rest on a support of the scene.
    pub pose: Pose,
    /// The segment that ends here.
    pub before: usize,
    /// The segment that starts here.
    pub after: usize,
    /// The arm's motion with the hand free, from the last configuration of `before` to the
    /// first of `after` (both included), rad, with the hand open to `opening`;
    /// collision-checked against the scene and itself, and every link, the hand and its fingers
    /// included, against the object resting at `pose`.
    pub transit: Vec<Vec<Real>>,
    /// The hand's opening during the transit, m: the wider of the two grasps' openings.
    #[serde(default)]
    pub opening: Real,
}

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

/// A planner call without a plan.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Failure {
    /// The planner's name.
    pub planner: String,
    /// Why there is no plan.
    pub reason: FailureReason,
    /// Timings and counts up to the failure.
    pub stats: PlanStats,
}

/// Why a planner has no plan.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "kebab-case")]
pub enum FailureReason {
    /// The problem has no grasps (the object is too wide for the hand everywhere).
    NoGrasps,
    /// The reachability map marks the start or goal as out of the hand's reach.
    Unreachable {
        /// Which end.
        end: End,
        /// IK_r there, in [0, 1].
        reachability: Real,
    },
    /// The object path did not join start and goal (the flow stalled, hit its step limit or
    /// met a non-finite field value).
    ObjectPath {
        /// Why the flow stopped.
        stop: FlowStop,
        /// Metric distance between its ends where it stopped, m.
        gap: Real,
    },
    /// The object path collides or leaves the workspace (found before any grasp is tried), and
    /// decouple did not run.
    InvalidObjectPath {
        /// The first violation.
        failure: ObjectPathFailure,
    },
    /// No grasp carries the object along the path, and decouple found no split into halves
    /// that do, down to the depth limit (the counts are in [`PlanStats::omanip`]).
    NoArmMotion {
        /// The depth limit of decouple.
        max_depth: usize,
    },
    /// The planner's result failed [`check_plan`](crate::check_plan).
    Validation {
        /// The first violation.
        failure: PlanFailure,
    },
    /// The call ran past [`Limits::time_s`] (a safety net: the work budgets below decide
    /// success the same way on every machine, and should stop a search long before it).
    TimeLimit {
        /// Seconds spent.
        elapsed_s: Real,
    },
    /// The call spent one of its planner's work budgets (OManip's grasp tries, IK waypoints or
    /// path requests; a tree's iterations) without a plan: the failure a slower machine
    /// reaches at the same point as a faster one.
    WorkBudget {
        /// Which budget: `grasp-tries`, `ik-waypoints`, `replans` or `tree-iterations`.
        budget: Budget,
        /// Its size.
        limit: usize,
    },
}

/// A work budget of a planner call ([`FailureReason::WorkBudget`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Budget {
    /// Grasps tried along object paths ([`crate::OManipConfig::max_grasp_tries`]).
    GraspTries,
    /// IK waypoints solved ([`crate::OManipConfig::max_ik_waypoints`]).
    IkWaypoints,
    /// Object paths asked of the path function ([`crate::OManipConfig::max_replans`]).
    Replans,
    /// Iterations of a planner's own search trees, over the call.
    TreeIterations,
    /// Clearance queries (signed distances of the object) of a planner's own object path
    /// search and shortcuts, over the call.
    ClearanceQueries,
}

impl Default for Limits {
    fn default() -> Limits {
        Limits { time_s: 30.0 }
    }
}

impl<'a> Problem<'a> {
    /// A problem; `grasps` best first (as the sampler returns them). Refuses a start or goal
    /// pose that has a non-finite coordinate, lies outside `scene.workspace`, or puts `object`
    /// in collision with the scene (clearance at most 0), naming the pose and the reason.
    /// Angles are wrapped. An empty grasp list is allowed: planners report
    /// [`FailureReason::NoGrasps`].
    pub fn new(
        scene: &'a Scene,
        object: &'a Object,
        robot: &'a Robot,
        grasps: &'a [Grasp],
        start: Pose,
        goal: Pose,
    ) -> Result<Problem<'a>> {
        let start = check_end(scene, object, End::Start, &start)?;
        let goal = check_end(scene, object, End::Goal, &goal)?;
        Ok(Problem {
            scene,
            object,
            robot,
            grasps,
            start,
            goal,
            reachability: None,
            rests: None,
            limits: Limits::default(),
        })
    }

    /// The same problem with a reachability map (IK_r): planners report
    /// [`FailureReason::Unreachable`] for an end where it is 0.
    pub fn with_reachability(self, reachability: &'a dyn Reachability) -> Problem<'a> {
        Problem { reachability: Some(reachability), ..self }
    }

    /// The same problem with the object's stable rests computed once by the caller (regrasp
    /// poses must be rests; without them every planner and the validator compute the object's
    /// rests with `RestConfig::default()` for each call).
    pub fn with_rests(self, rests: &'a Rests) -> Problem<'a> {
        Problem { rests: Some(rests), ..self }
    }

    /// The same problem with other limits; refuses a time budget that is not positive.
    pub fn with_limits(self, limits: Limits) -> Result<Problem<'a>> {
        if limits.time_s.is_nan() || limits.time_s <= 0.0 {
            return Err(Error::InvalidValue {
                what: "limits.time_s".into(),
                value: limits.time_s,
                reason: "must be positive",
            });
        }
        Ok(Problem { limits, ..self })
    }

    /// The scene.
    pub fn scene(&self) -> &'a Scene {
        self.scene
    }

    /// The object.
    pub fn object(&self) -> &'a Object {
        self.object
    }

    /// The robot.
    pub fn robot(&self) -> &'a Robot {
        self.robot
    }

    /// The grasps, best first.
    pub fn grasps(&self) -> &'a [Grasp] {
        self.grasps
    }

    /// The start object pose p_s (angles wrapped).
    pub fn start(&self) -> &Pose {
        &self.start
    }

    /// The goal object pose p_g (angles wrapped).
    pub fn goal(&self) -> &Pose {
        &self.goal
    }

    /// The reachability map, if any.
    pub fn reachability(&self) -> Option<&'a dyn Reachability> {
        self.reachability
    }

    /// The object's stable rests, when given by [`Problem::with_rests`].
    pub fn rests(&self) -> Option<&'a Rests> {
        self.rests
    }

    /// The limits.
    pub fn limits(&self) -> &Limits {
        &self.limits
    }

    /// The failure reason when the reachability map marks an end unreachable (IK_r = 0).
    pub fn unreachable_end(&self) -> Option<FailureReason> {
        let map = self.reachability?;
        [(End::Start, &self.start), (End::Goal, &self.goal)].into_iter().find_map(|(end, p)| {
            let reachability = map.reachability(p);
            (reachability <= 0.0).then_some(FailureReason::Unreachable { end, reachability })
        })
    }

    /// The plan record of grasp `index` of the problem.
    pub fn plan_grasp(&self, index: usize) -> PlanGrasp {
        let g = &self.grasps[index];
        PlanGrasp {
            index,
            obj_from_grasp: Pose::from_isometry(&g.obj_from_grasp),
            width: g.width,
            opening: g.opening,
            score: g.score,
        }
    }
}

impl std::fmt::Debug for Problem<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Problem")
            .field("scene", &self.scene.name)
            .field("object", &self.object.name)
            .field("robot", &self.robot.name())
            .field("grasps", &self.grasps.len())
            .field("start", &self.start)
            .field("goal", &self.goal)
            .field("reachability", &self.reachability.is_some())
            .field("rests", &self.rests.is_some())
            .field("limits", &self.limits)
            .finish()
    }
}

impl PlanOutcome {
    /// The plan, if solved.
    pub fn plan(&self) -> Option<&Plan> {
        match self {
            PlanOutcome::Solved(plan) => Some(plan),
            PlanOutcome::Failed(_) => None,
        }
    }

    /// The stats, either way.
    pub fn stats(&self) -> &PlanStats {
        match self {
            PlanOutcome::Solved(plan) => &plan.stats,
            PlanOutcome::Failed(failure) => &failure.stats,
        }
    }

    /// True for [`PlanOutcome::Solved`].
    pub fn is_solved(&self) -> bool {
        matches!(self, PlanOutcome::Solved(_))
    }
}

impl Plan {
    /// A plan of `problem` from its segments and regrasps (stats empty but for the object's
    /// lengths and the regrasp count; `object_path` joined from the segments).
    pub fn new(
        planner: &str,
        problem: &Problem<'_>,
        segments: Vec<Segment>,
        regrasps: Vec<Regrasp>,
    ) -> Plan {
        let object_path = join_segments(&segments);
        let (object_translation, object_rotation) =
            object_path.windows(2).fold((0.0, 0.0), |(t, r), w| {
                (t + w[0].translation_distance(&w[1]), r + w[0].rotation_angle(&w[1]))
            });
        let robot = problem.robot();
        Plan {
            schema: PLAN_SCHEMA,
            planner: planner.to_string(),
            scene: problem.scene().name.clone(),
            object: problem.object().name.clone(),
            robot: robot.name().to_string(),
            joint_names: robot.joints().iter().map(|j| j.name.clone()).collect(),
            world_from_base: Pose::from_isometry(&problem.scene().world_from_base),
            start: *problem.start(),
            goal: *problem.goal(),
            object_path,
            segments,
            stats: PlanStats {
                object_translation,
                object_rotation,
                regrasps: regrasps.len(),
                ..PlanStats::default()
            },
            regrasps,
        }
    }
}

/// The segments' object paths joined, each junction pose once.
pub(crate) fn join_segments(segments: &[Segment]) -> Vec<Pose> {
    let mut res: Vec<Pose> = Vec::new();
    for (i, segment) in segments.iter().enumerate() {
        let skip = usize::from(i > 0 && !segment.object_path.is_empty());
        res.extend_from_slice(&segment.object_path[skip.min(segment.object_path.len())..]);
    }
    res
}

fn check_end(scene: &Scene, object: &Object, end: End, pose: &Pose) -> Result<Pose> {
    let invalid = |kind| Error::InvalidPose { end, pose: pose.to_array(), kind };
    let names = ["x", "y", "z", "roll", "pitch", "yaw"];
    if let Some((coordinate, value)) =
        names.into_iter().zip(pose.to_array()).find(|(_, v)| !v.is_finite())
    {
        return Err(invalid(PoseErrorKind::NonFinite { coordinate, value }));
    }
    let pose = pose.wrapped();
    if !scene.in_workspace(&pose) {
        let (min, max) = (scene.workspace.mins, scene.workspace.maxs);
        return Err(invalid(PoseErrorKind::OutsideWorkspace {
            scene: scene.name.clone(),
            min: [min.x, min.y, min.z],
            max: [max.x, max.y, max.z],
        }));
    }
    let clearance = signed_distance(scene, object, &pose.to_isometry());
    if clearance <= 0.0 {
        return Err(invalid(PoseErrorKind::Collision { clearance }));
    }
    Ok(pose)
}

#[cfg(test)]
mod tests;
