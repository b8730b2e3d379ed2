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

use pomnetf_geometry::{Pose, Real};
use serde::{Deserialize, Serialize};

use crate::failure::Failure;
use crate::problem::Problem;
use crate::stats::PlanStats;

/// The `schema` of [`Plan`] records this build writes.
pub const PLAN_SCHEMA: u32 = 1;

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
