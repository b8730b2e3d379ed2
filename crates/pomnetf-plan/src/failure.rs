//! Why a planner call failed, and what the validator found wrong with a plan.
use pomnetf_geometry::{Pose, Real};
use serde::{Deserialize, Serialize};

use crate::error::End;
use crate::flow::FlowStop;
use crate::stats::PlanStats;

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

/// Why an object path is invalid.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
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

/// Why a plan is invalid: the first violation [`check_plan`] found.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "kebab-case")]
pub enum PlanFailure {
    /// The plan has no segment.
    NoSegments,
    /// A segment has no waypoint, or not one configuration per object pose.
    SegmentLength {
        /// The segment.
        segment: usize,
        /// Its object poses.
        poses: usize,
        /// Its configurations.
        configurations: usize,
    },
    /// `object_path` is not the segments' object paths joined.
    ObjectPathMismatch,
    /// A segment's grasp is not the problem's grasp of that index.
    GraspMismatch {
        /// The segment.
        segment: usize,
        /// The grasp index it records.
        index: usize,
    },
    /// Not one regrasp between each two consecutive segments.
    RegraspCount {
        /// Segments minus one.
        expected: usize,
        /// Regrasps in the plan.
        got: usize,
    },
    /// A regrasp does not join its segments: wrong segment indices, a pose that is not where
    /// one segment ends and the next starts, or a transit that does not start and end at the
    /// segments' configurations there.
    RegraspMismatch {
        /// The regrasp.
        regrasp: usize,
    },
    /// The object path is invalid.
    ObjectPath {
        /// The first violation.
        failure: ObjectPathFailure,
    },
    /// A segment's joint path is invalid (the arm or the held object).
    Arm {
        /// The segment.
        segment: usize,
        /// The first failing waypoint (for a collision inside a step: the step's end).
        waypoint: usize,
        /// What is wrong.
        failure: ArmFailure,
    },
    /// The hand leaves the object path: the tool frame is too far from
    /// `world_from_obj * obj_from_grasp`.
    HandOffPath {
        /// The segment.
        segment: usize,
        /// The waypoint.
        waypoint: usize,
        /// Distance of the tool frame's origin, m.
        translation: Real,
        /// Rotation angle, rad.
        rotation: Real,
    },
    /// A regrasp pose is not a stable rest on a support of the scene (the object would be let
    /// go of where nothing holds it).
    RegraspNotAtRest {
        /// The regrasp.
        regrasp: usize,
        /// Its pose.
        pose: Pose,
        /// Why it is not a rest, in words.
        reason: String,
    },
    /// A regrasp's transit is invalid.
    Transit {
        /// The regrasp.
        regrasp: usize,
        /// The first failing waypoint of the transit.
        waypoint: usize,
        /// What is wrong.
        failure: ArmFailure,
    },
}

/// What is wrong with a joint path (the serializable form of the kinematics crate's
/// `PathFailureKind`, joints and links by name).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "kebab-case")]
pub enum ArmFailure {
    /// A configuration without one value per chain joint.
    WrongLength {
        /// The robot's number of chain joints.
        expected: usize,
        /// The configuration's length.
        got: usize,
    },
    /// A value is not finite.
    NonFinite {
        /// The joint.
        joint: String,
    },
    /// A value lies outside its joint's limits.
    Limit {
        /// The joint.
        joint: String,
        /// The value, rad or m.
        value: Real,
        /// The lower limit, rad or m.
        lower: Real,
        /// The upper limit, rad or m.
        upper: Real,
    },
    /// A joint moves more than the continuity bound between consecutive waypoints.
    Jump {
        /// The joint.
        joint: String,
        /// Its change, rad or m.
        delta: Real,
        /// The bound, rad or m.
        max: Real,
    },
    /// A collision.
    Collision {
        /// Where along the step from the previous waypoint, in (0, 1] (0 at waypoint 0).
        s: Real,
        /// What touches what.
        contact: ContactRecord,
    },
}

/// Two things in contact, by name.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "kebab-case")]
pub enum ContactRecord {
    /// A link touches an obstacle.
    LinkObstacle {
        /// The link.
        link: String,
        /// The obstacle.
        obstacle: String,
    },
    /// Two links touch.
    SelfCollision {
        /// One link.
        a: String,
        /// The other.
        b: String,
    },
    /// The object (held, or resting at a regrasp pose) touches an obstacle.
    ObjectObstacle {
        /// The obstacle.
        obstacle: String,
    },
    /// The object (held, or resting at a regrasp pose) touches a link other than the hand's.
    ObjectLink {
        /// The link.
        link: String,
    },
}
