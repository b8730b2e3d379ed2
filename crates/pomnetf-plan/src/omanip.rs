//! OManip (paper Alg. 1): the arm's motion along an object path, with decouple and regrasps.
//!
//! - [`omanip`]: for a [`Problem`] and an object path from its start to its goal, the
//!   [`Segment`]s and [`Regrasp`]s that carry the object along it, or a failure with counts.
//!   Reusable by every planner: the field planners pass the flow of Eq. 13 as the path function
//!   for decouple's halves, a baseline with a path of its own passes [`straight_path`].
//! - [`straight_path`]: the object path function of a straight interpolation.
//!
//! # The algorithm
//!
//! An object path that fails the object check of the validator ([`check_object_path`]:
//! collisions, workspace) is not tried with any grasp. Otherwise, for each grasp in score
//! order (the problem's order, best first), the object path is densified (at most [`OManipConfig::waypoint_translation`] and
//! [`OManipConfig::waypoint_rotation`] between waypoints, by `Pose::interpolate`), and the
//! hand's targets `world_from_hand = world_from_obj * obj_from_grasp` are solved by trajectory
//! IK, warm-started from waypoint to waypoint with the continuity bound
//! [`OManipConfig::max_joint_step`]; the joint path must then pass [`check_joint_path`] with the
//! object [`Attached`] (arm and held object collision-free, limits, continuity). The first
//! grasp that passes gives the motion.
//!
//! When no grasp passes, decouple proposes the intermediate pose p_c where the object is set
//! down, let go of and taken again: always a stable rest on a support of the scene
//! ([`pomnetf_geometry::placement::Rests::nearest`]: the face and yaw closest to the proposed
//! orientation, on the support under the proposed position), never a pose in mid-air. Alg. 1's
//! proposal is the start rotated in place about the rotation axis (roll, pitch or yaw) whose
//! angle is farthest from its goal value, that angle set to the goal's (paper Sec. III-E):
//! realised as putting the object down where it is on the resting face (and yaw) nearest to that
//! rotation, and picking it up again with another grasp. OManip then recurses on (p_s, p_c) and
//! (p_c, p_g), each half's object path from the path function between the poses lifted off the
//! rests ([`crate::rest::via_lifts`]: a straight lift off the support, the path function, a
//! straight lowering), down to [`OManipConfig::max_depth`] levels; the halves' motions are
//! joined at p_c. Where the grasp changes at p_c the plan has a [`Regrasp`].
//!
//! Before those in-place rotations (extensions where the paper is silent, on by default), the
//! object is set down near the path itself: [`OManipConfig::split_on_path`] on the rest under
//! the waypoint where the grasp that carried the object farthest along the path stopped (backed
//! off by a few waypoints), then ([`OManipConfig::clearance_splits`]) on the rests under the
//! waypoints of the path's middle where the object is farthest from the obstacles, where the
//! arm has the most room to let go and take it again; each split solves both halves
//! recursively as above. Rests within 5 mm and 0.05 rad of an end or of an earlier candidate
//! are not tried again.
//!
//! After all of these, decouple tries the rests the grasps choose
//! ([`OManipConfig::regrasp_rests`], an extension where the paper is silent, as in classical
//! grasp-placement regrasp planning): the grasps that hold the object at the sub-problem's start
//! and at its goal are screened ([`OManipConfig::max_rest_screens`]: the hand clear of the
//! obstacles and within reach, one IK descent from home to a collision-free arm), then the
//! stable rests over the ends, the midpoint and the waypoints of most clearance (the ends'
//! orientations and the ones that turn a pair of those grasps halfway to approaching from
//! above, each put down on its nearest rest, and every large resting face at a few yaws); the
//! rests where some start grasp and some goal grasp both hold the object come first, those
//! with the most such grasps first. A set-down where no grasp holds the object at both of its
//! ends needs more regrasps than one.
//!
//! A half of a decouple on whose object path no grasp gives a motion, or for which the path
//! function gives none, is tried as a carry in joint space ([`OManipConfig::joint_carry`], an
//! extension): for each grasp that holds the object at both of its ends, the straight lift off
//! the first rest (trajectory IK), a straight line in joint space to the configuration above
//! the second rest, the straight lowering onto it (trajectory IK from the rest up, reversed),
//! the object's poses along the line where the hand takes it (forward kinematics), the whole
//! checked like every grasp's motion (the arm and the held object, then the object path). A
//! regrasp's short moves are what a joint-space motion serves best; the top-level path is
//! always the path function's.

//! # Choices where the paper is silent
//!
//! - Alg. 1 as printed calls decouple inside the grasp loop, after each failing grasp; since
//!   the recursion does not depend on the grasp, that repeats the same work. Here (as SPEC.md
//!   §6 says) every grasp is tried on the whole path first, and decouple runs once after all
//!   have failed.
//! - The recursion deepens one level at a time (iterative deepening): the whole search runs
//!   with no decouple, then with one level, and so on to [`OManipConfig::max_depth`], so the
//!   plan found is one with the fewest decouple levels, and a cheap in-place rotation at the
//!   first level is not passed over for a deep chain of splits down the first candidate. A
//!   (sub-)path on which every grasp failed in one pass is not tried with grasps again.
//! - The second half starts with the grasp the first half ends with (no regrasp when that
//!   grasp can go on), then the others in score order.
//! - When the in-place rotation would reach an end of the sub-problem already (a sub-problem
//!   that is itself one in-place rotation), p_c is the halfway rotation about that axis; a
//!   sub-problem with no rotation to separate (translation only) is not decoupled.
//! - A regrasp: the object rests at p_c (a stable rest, which the validator checks); the hand
//!   opens to the wider of the two grasps' openings and the arm moves in joint space (linearly,
//!   at most [`OManipConfig::transit_step`] per waypoint) from the last configuration of the
//!   first grasp to the first of the next, checked against the scene and itself, and every link,
//!   the open hand and its fingers included, against the object resting at p_c
//!   ([`crate::validate::check_transit`]). When that straight transit collides, one is
//!   searched ([`crate::transit`]: RRT-Connect in joint space, [`OManipConfig::transit`]), but
//!   only after the next grasp's own motion has passed, and at most
//!   [`TransitConfig::max_searches`] times per call (once they are spent, a colliding
//!   straight transit fails the grasp before its motion is followed). Approach and retreat
//!   motions of the hand are not planned.
//! - While the object is carried the fingers are at the grasp's width
//!   ([`pomnetf_kinematics::Robot::with_opening`]), so they are checked against the scene
//!   where they really are.
//! - For each grasp, the hand's own body (the links rigid with the tool frame,
//!   [`ToolBody`]) must be clear of the obstacles at both ends of the path and both ends'
//!   targets within the arm's reach bound, checked without IK; then the hand must reach the
//!   last waypoint collision-free (a cheap filter). That filter first runs with few IK restarts
//!   ([`OManipConfig::screen_restarts`]) over all grasps in score order; only when none of the
//!   grasps that passed gives a motion are the ones it refused screened again with the full
//!   restarts, in score order, so no grasp is lost, and a grasp that fails the full screen at a
//!   pose is not screened there again within the same call (decouple's halves share ends);
//!   then the first waypoint is solved from the held configuration (or the robot's home), and
//!   the trajectory followed from there; when that fails (IK, continuity, collision, transit),
//!   from the last waypoint's solution (the same IK branch), then from random configurations,
//!   [`OManipConfig::first_waypoint_attempts`] tries in all. A grasp that goes on across a
//!   junction goes on from exactly its configuration, once.
//! - The search is bounded by work, not by the clock: before each grasp try and each decouple
//!   it stops when the call has tried [`OManipConfig::max_grasp_tries`] grasps, solved
//!   [`OManipConfig::max_ik_waypoints`] IK waypoints or asked [`OManipConfig::max_replans`]
//!   object paths ([`FailureReason::WorkBudget`]). Every step is seeded, so a call gives the
//!   same outcome on any machine; the deadline is a safety net only.
//! - Smoothing ([`smooth`]) is a separate step after OManip, so that a planner can time it
//!   apart; each smoothed segment is re-validated and falls back to its IK waypoints.

use std::collections::{HashMap, HashSet};
use std::rc::Rc;
use std::time::Instant;

use pomnetf_geometry::math::{Isometry3, Point3, Translation3, UnitQuaternion, Vector3};
use pomnetf_geometry::{Pose, PoseMetric, Real};
use pomnetf_kinematics::collision::{CollisionWorkspace, check_q};
use pomnetf_kinematics::ik::{self, IkWorkspace, TrajectoryFailureKind, TrajectoryOutcome};
use pomnetf_kinematics::{
    Attached, IkConfig, PathCheck, PathCheckConfig, Robot, ToolBody, check_joint_path,
};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::Deserialize;

use crate::error::{Error, Result};
use crate::plan::{Budget, FailureReason, OManipStats, Problem, Regrasp, Segment, SmoothingStats};
use crate::rest::{ProblemRests, via_lifts};
use crate::rmp::{RmpConfig, poses_at, smooth_segment};
use crate::transit::{TransitConfig, TransitProblem, search_transit, straight_transit};
use crate::validate::{
    ObjectPathFailure, PlanValidationConfig, ValidationConfig, check_object_path, check_segment,
};

/// Settings of [`omanip`]; every default is documented.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct OManipConfig {
    /// Recursion levels of decouple (0: no decouple, one grasp must carry the object all the
    /// way). Default: 4 (at most 15 grasp changes; the iterative deepening finds the plans with
    /// the fewest levels first).
    pub max_depth: usize,
    /// Intermediate poses tried per decouple, in the order of [`decouple_candidates`]: 1 is
    /// Alg. 1's single in-place rotation at the start; more add the other in-place rotations at
    /// the start and then at the goal, tried when the earlier ones give no motion; 0: none
    /// (decouple sets the object down only where the other settings say). Default: 4.
    pub decouple_candidates: usize,
    /// Whether decouple first sets the object down near the path itself: on the stable rest
    /// nearest to the waypoint where the grasp that carried the object farthest along the path
    /// stopped, backed off by [`OManipConfig::split_backoff`] waypoints; both halves are
    /// replanned to and from that rest. Tried before the in-place rotations, and only when that
    /// grasp carried the object past the path's first waypoint and stopped before its last.
    /// Default: true.
    pub split_on_path: bool,
    /// Waypoints a path split backs off from where the farthest grasp stopped, so that the
    /// regrasp pose is not at the edge of that grasp's reach. Default: 3.
    pub split_backoff: usize,
    /// Further set-downs near the path, after [`OManipConfig::split_on_path`]'s and before the
    /// in-place rotations: on the rests nearest to the waypoints of the path's middle three
    /// fifths where the object is farthest from the obstacles (the arm has the most room to let
    /// go and take it again), at least a fifth of the path apart, each half solved
    /// recursively. 0: none. Default: 3.
    pub clearance_splits: usize,
    /// Set-downs chosen by the grasps, tried at each decouple after the others (an extension
    /// where the paper is silent, see the module doc): of the stable rests over the sub-problem's ends,
    /// its midpoint and its waypoints of most clearance (each of the first
    /// [`OManipConfig::regrasp_faces`] resting faces at [`OManipConfig::regrasp_yaws`] yaws),
    /// the ones where some grasp that holds the object at the start and some grasp that holds
    /// it at the goal also hold it (the hand clear of the obstacles, an IK solution with the
    /// arm collision-free), up to this many, those with the most such grasps first. 0: none.
    /// Default: 6.
    pub regrasp_rests: usize,
    /// Resting faces (largest first) of the rests [`OManipConfig::regrasp_rests`] screens.
    /// Default: 6.
    pub regrasp_faces: usize,
    /// Yaws (evenly spaced about the support's normal) of the rests
    /// [`OManipConfig::regrasp_rests`] screens on each face. Default: 4.
    pub regrasp_yaws: usize,
    /// Whether a sub-problem of decouple (one that starts or ends at a regrasp rest) on
    /// whose object path no grasp gives a motion is tried as a carry in joint space, an
    /// extension where the paper is silent (see the module doc): for each grasp that holds
    /// the object at both of its ends ([`OManipConfig::regrasp_rests`]' screen), the straight
    /// lift off the start's rest, a straight line in joint space to the configuration above the
    /// goal's rest, the straight lowering onto it, the object where the hand takes it. Default:
    /// true.
    pub joint_carry: bool,
    /// Grasps tried per sub-problem by [`OManipConfig::joint_carry`], in score order (the held
    /// one first). Default: 8.
    pub carry_grasps: usize,
    /// The farthest apart the ends of a sub-problem may be for [`OManipConfig::joint_carry`],
    /// m: a carry turns the object over near where it rests (a regrasp's own move); every
    /// longer way the object travels is the path function's. Default: 0.1.
    pub carry_max_translation: Real,
    /// Largest change of any joint between the waypoints of a carry's line in joint space, rad
    /// or m (the object's waypoints follow from them). Default: 0.05.
    pub carry_step: Real,
    /// Work bound of [`OManipConfig::regrasp_rests`]: grasp screens over the call
    /// ([`OManipStats::rest_screens`]); once spent, decouple goes on with the other set-downs
    /// only. Default: 20 000 (about a second on a 2-core laptop).
    pub max_rest_screens: usize,
    /// How far the object is lifted off a stable rest (and lowered onto one) along the
    /// support's normal before the path function takes over, m (see [`crate::rest`]); 0 lets
    /// the path function start at the rest itself. Default: 0.06 (of 0, 0.03, 0.06 and 0.09,
    /// the most cases solved on the quick profile: docs/field-tuning.md).
    pub lift_height: Real,
    /// Largest translation between IK waypoints along the object path, m. Default: 0.01.
    pub waypoint_translation: Real,
    /// Largest rotation between IK waypoints, rad. Default: 0.05 (about 3 degrees).
    pub waypoint_rotation: Real,
    /// Continuity bound of the trajectory IK: the largest change of any joint between
    /// consecutive waypoints, rad or m. Default: 0.3 (below the validator's 0.5).
    pub max_joint_step: Real,
    /// Largest change of any joint between the waypoints of a regrasp transit, rad or m.
    /// Default: 0.25.
    pub transit_step: Real,
    /// The search for a regrasp transit when the straight one collides (see
    /// [`crate::transit`]). Default: `TransitConfig::default()`.
    pub transit: TransitConfig,
    /// IK solutions tried for the first waypoint of a grasp when the previous ones collide.
    /// Default: 4.
    pub first_waypoint_attempts: usize,
    /// Random restarts of the quick first screen of each grasp at the path's last waypoint
    /// (see the module doc); the grasps it refuses are tried again with `ik.restarts` when no
    /// grasp passed. Default: 0 (one descent from the held configuration or home).
    pub screen_restarts: usize,
    /// The IK solver. Default: `IkConfig::default()` with 10 restarts (1 mm, 0.01 rad).
    pub ik: IkConfig,
    /// The joint path check of each grasp's motion. Default: `PathCheckConfig::default()`.
    pub path_check: PathCheckConfig,
    /// The object check each (sub-)path must pass before grasps are tried on it: a path that
    /// fails it would fail the plan's validation whatever the grasp. Default:
    /// `ValidationConfig::default()` (the validator's).
    pub object_check: ValidationConfig,
    /// Work budget: grasps tried along object paths over the call (each [`OManipStats::grasps_tried`],
    /// most refused at the ends without IK); past it the call fails with
    /// [`FailureReason::WorkBudget`]. Default: 250 000 (the quick profile's solved plans under
    /// its former 5 s wall clock took at most 200 124).
    pub max_grasp_tries: usize,
    /// Work budget: IK waypoints solved over the call ([`OManipStats::waypoints`], the bulk of
    /// OManip's work). Default: 250 000 (solved plans of the quick profile under its former 5 s
    /// wall clock: at most 287 886, all but one below 140 000; on a 2-core laptop about 60 000
    /// a second).
    pub max_ik_waypoints: usize,
    /// Work budget: object paths asked of the path function over the call (decouple's
    /// halves, [`OManipStats::replans`]). Default: 1 500 (solved plans of the quick profile: at
    /// most 1 159).
    pub max_replans: usize,
}

/// What [`omanip`] returns.
#[derive(Debug, Clone, PartialEq)]
pub enum OManipOutcome {
    /// The motion.
    Solved(OManipSolution),
    /// No motion, and why.
    Failed(OManipFailure),
}

/// The arm's motion along an object path.
#[derive(Debug, Clone, PartialEq)]
pub struct OManipSolution {
    /// Segments in order, one grasp each.
    pub segments: Vec<Segment>,
    /// The grasp changes between them.
    pub regrasps: Vec<Regrasp>,
    /// Counts.
    pub stats: OManipStats,
}

/// No motion along an object path.
#[derive(Debug, Clone, PartialEq)]
pub struct OManipFailure {
    /// [`FailureReason::NoGrasps`], [`FailureReason::NoArmMotion`],
    /// [`FailureReason::InvalidObjectPath`], [`FailureReason::WorkBudget`] or
    /// [`FailureReason::TimeLimit`].
    pub reason: FailureReason,
    /// Counts.
    pub stats: OManipStats,
}

impl Default for OManipConfig {
    fn default() -> OManipConfig {
        OManipConfig {
            max_depth: 4,
            decouple_candidates: 4,
            split_on_path: true,
            split_backoff: 3,
            clearance_splits: 3,
            regrasp_rests: 6,
            regrasp_faces: 6,
            regrasp_yaws: 4,
            max_rest_screens: 30_000,
            joint_carry: true,
            carry_grasps: 8,
            carry_max_translation: 0.1,
            carry_step: 0.05,
            lift_height: 0.06,
            waypoint_translation: 0.01,
            waypoint_rotation: 0.05,
            max_joint_step: 0.3,
            transit_step: 0.25,
            transit: TransitConfig::default(),
            first_waypoint_attempts: 4,
            screen_restarts: 0,
            ik: IkConfig { restarts: 10, ..IkConfig::default() },
            path_check: PathCheckConfig::default(),
            object_check: ValidationConfig::default(),
            max_grasp_tries: 250_000,
            max_ik_waypoints: 250_000,
            max_replans: 1_500,
        }
    }
}

impl OManipConfig {
    /// Refuses settings with which OManip cannot work.
    pub fn check(&self) -> Result<()> {
        for (what, value) in [
            ("omanip.waypoint_translation", self.waypoint_translation),
            ("omanip.waypoint_rotation", self.waypoint_rotation),
            ("omanip.max_joint_step", self.max_joint_step),
            ("omanip.transit_step", self.transit_step),
            ("omanip.carry_step", self.carry_step),
            ("omanip.transit.extend_step", self.transit.extend_step),
            ("omanip.transit.search_resolution", self.transit.search_resolution),
            ("omanip.path_check.resolution", self.path_check.resolution),
            ("omanip.path_check.max_joint_step", self.path_check.max_joint_step),
        ] {
            if !(value.is_finite() && value > 0.0) {
                return Err(Error::InvalidValue {
                    what: what.into(),
                    value,
                    reason: "must be positive",
                });
            }
        }
        if !(self.carry_max_translation.is_finite() && self.carry_max_translation >= 0.0) {
            return Err(Error::InvalidValue {
                what: "omanip.carry_max_translation".into(),
                value: self.carry_max_translation,
                reason: "must be finite and at least 0",
            });
        }
        if !(self.lift_height.is_finite() && self.lift_height >= 0.0) {
            return Err(Error::InvalidValue {
                what: "omanip.lift_height".into(),
                value: self.lift_height,
                reason: "must be finite and at least 0",
            });
        }
        for (what, value) in [
            ("omanip.first_waypoint_attempts", self.first_waypoint_attempts),
            ("omanip.max_grasp_tries", self.max_grasp_tries),
            ("omanip.max_ik_waypoints", self.max_ik_waypoints),
            ("omanip.max_replans", self.max_replans),
        ] {
            if value == 0 {
                return Err(Error::InvalidValue {
                    what: what.into(),
                    value: 0.0,
                    reason: "must be at least 1",
                });
            }
        }
        Ok(())
    }
}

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

/// The straight object path from `start` to `goal` (OManip densifies it): the path function
/// of decouple's halves for a planner whose path is not from a field.
pub fn straight_path(start: &Pose, goal: &Pose) -> Option<Vec<Pose>> {
    Some(vec![*start, *goal])
}

/// OManip (see the module docs) along `path`, which runs from the problem's start to its goal;
/// `replan(a, b)` gives the object path of a half from `a` to `b`, or `None` when it has none.
/// Gives up with [`FailureReason::WorkBudget`] when one of the config's work budgets is spent,
/// and with [`FailureReason::TimeLimit`] after `deadline` (a safety net: the budgets make the
/// outcome the same on every machine). Errors only on broken input (a path pose that is not
/// finite, a robot that does not fit its IK).
pub fn omanip(
    problem: &Problem<'_>,
    path: &[Pose],
    replan: &mut dyn FnMut(&Pose, &Pose) -> Option<Vec<Pose>>,
    cfg: &OManipConfig,
    deadline: Instant,
) -> Result<OManipOutcome> {
    cfg.check()?;
    if let Some(index) = path.iter().position(|p| !p.is_finite()) {
        return Err(Error::InvalidValue {
            what: format!("object path pose {index}"),
            value: Real::NAN,
            reason: "every object pose must be finite",
        });
    }
    if problem.grasps().is_empty() {
        let stats = OManipStats::default();
        return Ok(OManipOutcome::Failed(OManipFailure { reason: FailureReason::NoGrasps, stats }));
    }
    let mut ctx = Ctx {
        problem,
        cfg,
        replan,
        deadline,
        started: Instant::now(),
        timed_out: false,
        spent: None,
        top_failure: None,
        stats: OManipStats::default(),
        ik_ws: IkWorkspace::new(problem.robot()),
        collision_ws: CollisionWorkspace::new(problem.robot()),
        tool_body: ToolBody::new(problem.robot()),
        reach_center: problem.robot().reach_center(),
        screen_ik: IkConfig { restarts: cfg.screen_restarts, ..cfg.ik.clone() },
        screened_out: HashSet::new(),
        partial: None,
        searched_transits: 0,
        rng: ChaCha8Rng::seed_from_u64(cfg.ik.seed),
        depth_limit: 0,
        no_grasp: HashMap::new(),
        rests: crate::rest::problem_rests(problem),
        holding: HashMap::new(),
        open_hands: HashMap::new(),
        holds: HashMap::new(),
        failed_carries: HashSet::new(),
        regrasp_rests: HashMap::new(),
    };
    // Iterative deepening: the plans with the fewest decouple levels are found first (a cheap
    // in-place rotation before a deep chain of path splits), and the paths on which no grasp
    // passed are not tried with grasps again at the next level.
    let mut res = None;
    for limit in 0..=cfg.max_depth {
        ctx.depth_limit = limit;
        res = ctx.solve(path, None, 0)?;
        if res.is_some() || ctx.stopped() {
            break;
        }
    }
    let stats = ctx.stats;
    Ok(match res {
        Some(chain) => OManipOutcome::Solved(OManipSolution {
            segments: chain.segments,
            regrasps: chain.regrasps,
            stats,
        }),
        None if ctx.timed_out => OManipOutcome::Failed(OManipFailure {
            reason: FailureReason::TimeLimit { elapsed_s: ctx.started.elapsed().as_secs_f64() },
            stats,
        }),
        None if ctx.spent.is_some() => {
            let (budget, limit) = ctx.spent.expect("checked");
            OManipOutcome::Failed(OManipFailure {
                reason: FailureReason::WorkBudget { budget, limit },
                stats,
            })
        }
        None if ctx.top_failure.is_some() && stats.decouples == 0 => {
            let failure = ctx.top_failure.expect("checked");
            OManipOutcome::Failed(OManipFailure {
                reason: FailureReason::InvalidObjectPath { failure },
                stats,
            })
        }
        None => OManipOutcome::Failed(OManipFailure {
            reason: FailureReason::NoArmMotion { max_depth: cfg.max_depth },
            stats,
        }),
    })
}

/// The arm holding the object at the start of a sub-problem: with which grasp, in which
/// configuration.
#[derive(Debug, Clone)]
struct Held {
    grasp: usize,
    q: Vec<Real>,
}

/// The motion of a sub-problem. `lead_transit` is set when it starts with another grasp than
/// the held one: the arm's transit to its first configuration.
#[derive(Debug)]
struct Chain {
    segments: Vec<Segment>,
    regrasps: Vec<Regrasp>,
    lead_transit: Option<Vec<Vec<Real>>>,
}

struct Ctx<'c, 'a> {
    problem: &'c Problem<'a>,
    cfg: &'c OManipConfig,
    replan: &'c mut dyn FnMut(&Pose, &Pose) -> Option<Vec<Pose>>,
    deadline: Instant,
    started: Instant,
    timed_out: bool,
    /// The work budget spent (and its size), if one is.
    spent: Option<(Budget, usize)>,
    /// Why the whole path failed the object check, if it did.
    top_failure: Option<ObjectPathFailure>,
    stats: OManipStats,
    ik_ws: IkWorkspace,
    collision_ws: CollisionWorkspace,
    tool_body: ToolBody,
    /// `Robot::reach_center`, for the reach filter.
    reach_center: Vector3<Real>,
    /// The IK of the quick grasp screen: `ik` with `screen_restarts`.
    screen_ik: IkConfig,
    /// `(grasp, last pose's bits)` that failed the full screen from home in this call.
    screened_out: HashSet<(usize, [u64; 6])>,
    /// The longest motion the last [`Ctx::try_grasp`] found along a leading part of the dense
    /// path, over its attempts, when it failed further on.
    partial: Option<Partial>,
    /// Transits searched in this call ([`TransitConfig::max_searches`]).
    searched_transits: usize,
    rng: ChaCha8Rng,
    /// The decouple depth of this pass of the iterative deepening (at most `cfg.max_depth`).
    depth_limit: usize,
    /// The (sub-)paths, by [`PathKey`], on which every grasp failed in an earlier pass, with
    /// the farthest partial motion found on them.
    no_grasp: HashMap<PathKey, Option<Partial>>,
    /// The object's stable rests (regrasp poses are rests), if it has any.
    rests: Option<ProblemRests<'a>>,
    /// The robot with its fingers at each grasp's width (carrying), by grasp index.
    holding: HashMap<usize, Rc<Robot>>,
    /// The robot with its hand open to a transit's opening, by the opening's bits.
    open_hands: HashMap<u64, Rc<Robot>>,
    /// Whether a grasp holds the object at a pose ([`Ctx::holds_at`]), by grasp and pose bits.
    holds: HashMap<(usize, [u64; 6], bool), bool>,
    /// The sub-problems (ends and held state, as a two-pose [`PathKey`]) on which no carry
    /// passed ([`Ctx::carry`]).
    failed_carries: HashSet<PathKey>,
    /// The rests of [`Ctx::regrasp_rests`], by the sub-problem's ends' bits.
    regrasp_rests: HashMap<([u64; 6], [u64; 6]), Vec<Pose>>,
}

/// A dense (sub-)path and the arm's state at its start, as [`Ctx::no_grasp`] knows them: its
/// first and last pose, its length, the held grasp and configuration (bit patterns).
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
struct PathKey {
    first: [u64; 6],
    last: [u64; 6],
    len: usize,
    held: Option<(usize, Vec<u64>)>,
}

impl PathKey {
    fn new(dense: &[Pose], held: Option<&Held>) -> PathKey {
        let bits = |p: &Pose| p.to_array().map(Real::to_bits);
        PathKey {
            first: bits(&dense[0]),
            last: bits(dense.last().expect("a path has poses")),
            len: dense.len(),
            held: held.map(|h| (h.grasp, h.q.iter().map(|v| v.to_bits()).collect())),
        }
    }
}

impl Ctx<'_, '_> {
    /// Whether the search must stop: a work budget is spent or the deadline has passed (and
    /// notes which).
    fn out_of_budget(&mut self) -> bool {
        if self.stopped() {
            return true;
        }
        let (cfg, stats) = (self.cfg, &self.stats);
        for (budget, used, limit) in [
            (Budget::GraspTries, stats.grasps_tried, cfg.max_grasp_tries),
            (Budget::IkWaypoints, stats.waypoints, cfg.max_ik_waypoints),
            (Budget::Replans, stats.replans, cfg.max_replans),
        ] {
            if used >= limit {
                self.spent = Some((budget, limit));
                return true;
            }
        }
        if Instant::now() > self.deadline {
            self.timed_out = true;
        }
        self.timed_out
    }

    /// Whether [`Ctx::out_of_budget`] has stopped the search.
    fn stopped(&self) -> bool {
        self.timed_out || self.spent.is_some()
    }

    /// Alg. 1 on `path` (from its first pose to its last), the arm in state `held` at its start
    /// (`None` at the problem's start).
    fn solve(&mut self, path: &[Pose], held: Option<&Held>, depth: usize) -> Result<Option<Chain>> {
        self.stats.max_depth = self.stats.max_depth.max(depth);
        let dense = densify(path, self.cfg.waypoint_translation, self.cfg.waypoint_rotation);
        // An object path that fails the object check fails the plan's validation whatever the
        // grasp: no grasp is tried on it (decouple still is).
        let (first, last) = (dense[0], *dense.last().expect("a path has poses"));
        let object_check = check_object_path(
            self.problem.scene(),
            self.problem.object(),
            &dense,
            &first,
            &last,
            &PoseMetric::default(),
            &self.cfg.object_check,
        );
        if let Err(failure) = object_check {
            self.stats.invalid_paths += 1;
            if depth == 0 {
                self.top_failure = Some(failure);
            }
        }
        let n_grasps = if object_check.is_ok() { self.problem.grasps().len() } else { 0 };
        let order = held
            .map(|h| h.grasp)
            .filter(|_| n_grasps > 0)
            .into_iter()
            .chain((0..n_grasps).filter(|&g| Some(g) != held.map(|h| h.grasp)));
        let key = PathKey::new(&dense, held);
        let known = self.no_grasp.get(&key).cloned();
        let tried_before = known.is_some();
        // A path on which every grasp failed in an earlier pass goes straight to decouple.
        let order = order.filter(|_| !tried_before);
        // The object's poses in the robot's base frame, once for every grasp tried on the path.
        let base_from_world = self.problem.scene().world_from_base.inverse();
        let base_from_obj: Vec<Isometry3<Real>> =
            dense.iter().map(|p| base_from_world * p.to_isometry()).collect();
        let mut deferred = Vec::new();
        // The grasp that carried the object farthest along the path, and how.
        let mut farthest: Option<Partial> = known.flatten();
        let mut note = |partial: Option<Partial>| {
            if let Some(p) = partial
                && p.waypoints > farthest.as_ref().map_or(0, |f| f.waypoints)
            {
                farthest = Some(p);
            }
        };
        for grasp in order {
            if self.out_of_budget() {
                return Ok(None);
            }
            match self.try_grasp(&dense, &base_from_obj, grasp, held, Screen::Quick)? {
                Tried::Solved(chain) => return Ok(Some(chain)),
                Tried::Deferred => deferred.push(grasp),
                Tried::Failed => note(self.partial.take()),
            }
        }
        for grasp in deferred {
            if self.out_of_budget() {
                return Ok(None);
            }
            match self.try_grasp(&dense, &base_from_obj, grasp, held, Screen::Full)? {
                Tried::Solved(chain) => return Ok(Some(chain)),
                _ => note(self.partial.take()),
            }
        }
        if !tried_before {
            self.no_grasp.insert(key, farthest);
        }
        if depth > 0 && self.cfg.joint_carry && !tried_before {
            let (start, goal) = (dense[0], *dense.last().expect("a path has poses"));
            if let Some(chain) = self.carry(&start, &goal, held)? {
                return Ok(Some(chain));
            }
            if self.stopped() {
                return Ok(None);
            }
        }
        if depth >= self.depth_limit {
            return Ok(None);
        }
        // Where the object is set down: stable rests near where the farthest grasp stopped,
        // under the path's waypoints of most clearance, and the in-place rotations of Alg. 1
        // (each put down on its nearest rest), in that order.
        let (start, goal) = (path[0], *path.last().expect("a path has poses"));
        let mut targets: Vec<(Pose, Split)> = Vec::new();
        if let Some(partial) = farthest.filter(|_| self.cfg.split_on_path) {
            let m = partial.waypoints.saturating_sub(1).saturating_sub(self.cfg.split_backoff);
            if m >= 1 && m + 1 < dense.len() {
                targets.push((dense[m], Split::OnPath));
            }
        }
        if n_grasps > 0 {
            targets.extend(
                self.clearance_waypoints(&dense).into_iter().map(|i| (dense[i], Split::Clearance)),
            );
        }
        targets.extend(
            decouple_candidates(&start, &goal)
                .into_iter()
                .take(self.cfg.decouple_candidates)
                .map(|p| (p, Split::InPlace)),
        );
        let screened = self.regrasp_rests(&start, &goal, &dense);
        targets.extend(screened.into_iter().map(|p| (p, Split::Regrasp)));
        let mut tried = vec![start, goal];
        for (target, kind) in targets {
            if self.out_of_budget() {
                return Ok(None);
            }
            let mid = match kind {
                Split::Regrasp => Some(target),
                _ => self.rest_near(&target),
            };
            let Some(mid) = mid else { continue };
            if tried.iter().any(|t| same_place(t, &mid)) {
                continue;
            }
            tried.push(mid);
            match kind {
                Split::OnPath => self.stats.path_splits += 1,
                Split::Clearance => self.stats.clearance_splits += 1,
                Split::Regrasp => self.stats.regrasp_splits += 1,
                Split::InPlace => {}
            }
            if let Some(chain) = self.split_at(&start, &mid, &goal, held, depth)? {
                return Ok(Some(chain));
            }
            if self.stopped() {
                return Ok(None);
            }
        }
        Ok(None)
    }

    /// The stable rest nearest to `target` (on a support under it, the face and yaw closest to
    /// its orientation), where the object can be set down; `None` without one.
    fn rest_near(&self, target: &Pose) -> Option<Pose> {
        let rests = self.rests.as_deref()?;
        rests.nearest(self.problem.scene(), self.problem.object(), target).map(|p| p.pose)
    }

    /// The set-downs of [`OManipConfig::regrasp_rests`] for the sub-problem from `start` to
    /// `goal` (its dense path `dense`), best first: stable rests over its ends, its midpoint and
    /// its waypoints of most clearance where a grasp that holds the object at `start` and one
    /// that holds it at `goal` ([`Ctx::holds_at`]) both hold it too, by the fewer of the two
    /// counts of such grasps (more first), then in the order drawn. Empty when no grasp holds
    /// the object at an end.
    fn regrasp_rests(&mut self, start: &Pose, goal: &Pose, dense: &[Pose]) -> Vec<Pose> {
        // Grasps at each end whose pairs propose orientations.
        const PAIRED: usize = 3;
        let cfg = self.cfg;
        if cfg.regrasp_rests == 0 || cfg.regrasp_faces == 0 || cfg.regrasp_yaws == 0 {
            return Vec::new();
        }
        let bits = |p: &Pose| p.to_array().map(Real::to_bits);
        let key = (bits(start), bits(goal));
        if let Some(known) = self.regrasp_rests.get(&key) {
            return known.clone();
        }
        if self.stats.rest_screens >= cfg.max_rest_screens {
            return Vec::new();
        }
        let n = self.problem.grasps().len();
        let at_start: Vec<usize> = (0..n).filter(|&g| self.holds_at(g, start, false)).collect();
        let at_goal: Vec<usize> = match at_start.is_empty() {
            true => Vec::new(),
            false => (0..n).filter(|&g| self.holds_at(g, goal, false)).collect(),
        };
        let mut scored: Vec<(usize, usize, Pose)> = Vec::new();
        if !at_goal.is_empty() {
            let at = |p: &Pose| Point3::from(p.position());
            let mut over =
                vec![at(start), at(goal), Point3::from((start.position() + goal.position()) / 2.0)];
            over.extend(self.clearance_waypoints(dense).into_iter().map(|i| at(&dense[i])));
            // The ends' orientations and the one halfway between, each put down on its nearest
            // rest over every position: the only candidates of a round object, whose every
            // orientation rests.
            let halfway = start.interpolate(goal, 0.5);
            // And the orientations that turn both grasps of a pair (one holding at the start,
            // one at the goal) halfway to approaching from above: the mean of their approach
            // axes straight down, at two yaws.
            let approach =
                |g: usize| self.problem.grasps()[g].obj_from_grasp.rotation * Vector3::z();
            let mut paired: Vec<UnitQuaternion<Real>> = Vec::new();
            for &g1 in at_start.iter().take(PAIRED) {
                for &g2 in at_goal.iter().take(PAIRED) {
                    let mean = approach(g1) + approach(g2);
                    let Some(down) = mean
                        .try_normalize(1e-6)
                        .and_then(|m| UnitQuaternion::rotation_between(&m, &-Vector3::z()))
                    else {
                        continue;
                    };
                    for yaw in [0.0, std::f64::consts::PI / 2.0] {
                        paired
                            .push(UnitQuaternion::from_axis_angle(&Vector3::z_axis(), yaw) * down);
                    }
                }
            }
            let yaws: Vec<Real> = (0..cfg.regrasp_yaws)
                .map(|k| k as Real * std::f64::consts::TAU / cfg.regrasp_yaws as Real)
                .collect();
            let mut candidates: Vec<Pose> = Vec::new();
            if let Some(rests) = self.rests.as_deref() {
                let (scene, object) = (self.problem.scene(), self.problem.object());
                for p in &over {
                    let kept = [start, goal, &halfway].into_iter().map(|o| o.rotation());
                    let oriented = kept.chain(paired.iter().copied()).filter_map(|rotation| {
                        let iso = Isometry3::from_parts(Translation3::from(p.coords), rotation);
                        rests.nearest(scene, object, &Pose::from_isometry(&iso))
                    });
                    let turned = rests.rests_over(scene, object, p, cfg.regrasp_faces, &yaws);
                    for placement in oriented.chain(turned) {
                        let pose = placement.pose;
                        let new = [start, goal]
                            .into_iter()
                            .chain(candidates.iter())
                            .all(|q| !same_place(q, &pose));
                        if new {
                            candidates.push(pose);
                        }
                    }
                }
            }
            // Counted up to `ENOUGH` grasps at each end: more do not make a rest better.
            const ENOUGH: usize = 4;
            for (index, rest) in candidates.into_iter().enumerate() {
                if self.out_of_budget() || self.stats.rest_screens >= cfg.max_rest_screens {
                    break;
                }
                let mut from = 0;
                for &g in &at_start {
                    if from == ENOUGH {
                        break;
                    }
                    from += usize::from(self.holds_at(g, &rest, false));
                }
                let mut to = 0;
                for &g in &at_goal {
                    if to == ENOUGH {
                        break;
                    }
                    to += usize::from(self.holds_at(g, &rest, false));
                }
                if from > 0 && to > 0 {
                    scored.push((from.min(to), index, rest));
                }
            }
            scored.sort_by(|a, b| b.0.cmp(&a.0).then(a.1.cmp(&b.1)));
        }
        let res: Vec<Pose> = scored.into_iter().take(cfg.regrasp_rests).map(|(.., p)| p).collect();
        self.regrasp_rests.insert(key, res.clone());
        res
    }

    /// Whether grasp `grasp` can hold the object at `pose`: the hand's rigid body clear of the
    /// obstacles and within reach there, and an IK solution from the robot's home (with the
    /// IK's restarts when `thorough`, else one descent, the quick screen's) with the arm
    /// collision-free and the object attached. Counted as a grasp try; each grasp, pose and
    /// `thorough` once per call.
    fn holds_at(&mut self, grasp: usize, pose: &Pose, thorough: bool) -> bool {
        let key = (grasp, pose.to_array().map(Real::to_bits), thorough);
        if let Some(&known) = self.holds.get(&key) {
            return known;
        }
        if self.stats.rest_screens >= self.cfg.max_rest_screens {
            return false;
        }
        self.stats.rest_screens += 1;
        let problem = self.problem;
        let obj_from_grasp = problem.grasps()[grasp].obj_from_grasp;
        let target =
            problem.scene().world_from_base.inverse() * pose.to_isometry() * obj_from_grasp;
        let holds = !self.end_blocked(&target) && {
            let attached =
                Attached { object: problem.object(), tool_from_obj: obj_from_grasp.inverse() };
            let home = problem.robot().home();
            self.free_ik(&target, &home, grasp, &attached, !thorough).is_some()
        };
        self.holds.insert(key, holds);
        holds
    }

    /// The carry of [`OManipConfig::joint_carry`] from `start` to `goal`, the arm in state `held`
    /// at the start; `None` when no grasp gives one.
    fn carry(&mut self, start: &Pose, goal: &Pose, held: Option<&Held>) -> Result<Option<Chain>> {
        let key = PathKey::new(&[*start, *goal], held);
        let far = start.translation_distance(goal) > self.cfg.carry_max_translation;
        if far || self.failed_carries.contains(&key) {
            return Ok(None);
        }
        let n = self.problem.grasps().len();
        let order: Vec<usize> = held
            .map(|h| h.grasp)
            .into_iter()
            .chain((0..n).filter(|&g| Some(g) != held.map(|h| h.grasp)))
            .collect();
        let mut tried = 0;
        for grasp in order {
            if tried == self.cfg.carry_grasps || self.out_of_budget() {
                break;
            }
            if !(self.holds_at(grasp, start, false) && self.holds_at(grasp, goal, false)) {
                continue;
            }
            tried += 1;
            self.stats.carries_tried += 1;
            if let Some(chain) = self.carry_with(start, goal, grasp, held)? {
                self.stats.carries += 1;
                return Ok(Some(chain));
            }
        }
        if !self.stopped() {
            self.failed_carries.insert(key);
        }
        Ok(None)
    }

    /// One grasp's carry (see [`Ctx::carry`]).
    fn carry_with(
        &mut self,
        start: &Pose,
        goal: &Pose,
        grasp: usize,
        held: Option<&Held>,
    ) -> Result<Option<Chain>> {
        let problem = self.problem;
        let (robot, scene) = (problem.robot(), problem.scene());
        let obj_from_grasp = problem.grasps()[grasp].obj_from_grasp;
        let attached =
            Attached { object: problem.object(), tool_from_obj: obj_from_grasp.inverse() };
        let base_from_world = scene.world_from_base.inverse();
        let target = |p: &Pose| base_from_world * p.to_isometry() * obj_from_grasp;
        let (dt, dr) = (self.cfg.waypoint_translation, self.cfg.waypoint_rotation);
        // The straight lift and lowering (the ends themselves where they cannot be lifted).
        let lifted = |p: &Pose| {
            self.rests
                .as_deref()
                .and_then(|r| crate::rest::lift_off(problem, r, p, self.cfg.lift_height))
        };
        let lift = densify(&[*start, lifted(start).unwrap_or(*start)], dt, dr);
        let lower = densify(&[lifted(goal).unwrap_or(*goal), *goal], dt, dr);
        let continuing = held.filter(|h| h.grasp == grasp);
        let home = robot.home();
        let q_start = match continuing {
            Some(h) => h.q.clone(),
            None => {
                let seed = held.map_or(home.as_slice(), |h| h.q.as_slice());
                let Some(q) = self.free_ik(&target(start), seed, grasp, &attached, false) else {
                    return Ok(None);
                };
                q
            }
        };
        let lift_targets: Vec<Isometry3<Real>> = lift.iter().map(target).collect();
        let up = match ik::solve_trajectory(
            robot,
            &lift_targets,
            &q_start,
            &self.cfg.ik,
            self.cfg.max_joint_step,
        )? {
            TrajectoryOutcome::Solved(path) => path,
            TrajectoryOutcome::Failed(_) => return Ok(None),
        };
        self.stats.waypoints += up.len();
        // The lowering solved from the goal up (its first configuration from the lift's
        // branch, then from home), reversed.
        let lower_targets: Vec<Isometry3<Real>> = lower.iter().rev().map(target).collect();
        let mut down = None;
        for seed in [up.last().expect("a trajectory has waypoints").clone(), home.clone()] {
            let Some(q_goal) = self.free_ik(&lower_targets[0], &seed, grasp, &attached, false)
            else {
                continue;
            };
            if let TrajectoryOutcome::Solved(mut path) = ik::solve_trajectory(
                robot,
                &lower_targets,
                &q_goal,
                &self.cfg.ik,
                self.cfg.max_joint_step,
            )? {
                self.stats.waypoints += path.len();
                path.reverse();
                down = Some(path);
                break;
            }
        }
        let Some(down) = down else { return Ok(None) };
        // The line in joint space between the lifted configurations, the object where the
        // hand takes it.
        let a = up.last().expect("a trajectory has waypoints").clone();
        let b = down[0].clone();
        let widest = a.iter().zip(&b).map(|(x, y)| (y - x).abs()).fold(0.0, Real::max);
        let steps = ((widest / self.cfg.carry_step).ceil() as usize).max(1);
        let mut frames = vec![Isometry3::identity(); robot.n_frames()];
        let grasp_from_obj = obj_from_grasp.inverse();
        let mut joint_path = up;
        let mut object_path = lift;
        for k in 1..steps {
            let s = k as Real / steps as Real;
            let q: Vec<Real> = a.iter().zip(&b).map(|(x, y)| x + (y - x) * s).collect();
            pomnetf_kinematics::fk_into(robot, &q, &mut frames);
            let world_from_obj = scene.world_from_base * frames[robot.tool()] * grasp_from_obj;
            object_path.push(Pose::from_isometry(&world_from_obj));
            joint_path.push(q);
        }
        joint_path.extend(down);
        object_path.extend(lower);
        let holding = self.holding(grasp);
        if let PathCheck::Invalid(_) =
            check_joint_path(&holding, scene, &joint_path, Some(&attached), &self.cfg.path_check)
        {
            return Ok(None);
        }
        let object_check = check_object_path(
            scene,
            problem.object(),
            &object_path,
            start,
            goal,
            &PoseMetric::default(),
            &self.cfg.object_check,
        );
        if object_check.is_err() {
            return Ok(None);
        }
        let lead_transit = match held.filter(|h| h.grasp != grasp) {
            None => None,
            Some(h) => {
                let hand = self.open_hand(h.grasp, grasp);
                let straight =
                    straight_transit(&self.transit_problem(start, &hand), &h.q, &joint_path[0]);
                let found = match straight {
                    Some(t) => Some(t),
                    None if self.cfg.transit.search => {
                        self.search_transit(start, &hand, &h.q, &joint_path[0])
                    }
                    None => None,
                };
                match found {
                    Some(t) => Some(t),
                    None => {
                        self.stats.transit_failures += 1;
                        return Ok(None);
                    }
                }
            }
        };
        let segment =
            Segment { grasp: problem.plan_grasp(grasp), object_path, joint_path, smoothed: false };
        Ok(Some(Chain { segments: vec![segment], regrasps: Vec::new(), lead_transit }))
    }

    /// Both halves of a decouple at `mid`, each solved recursively, joined.
    fn split_at(
        &mut self,
        start: &Pose,
        mid: &Pose,
        goal: &Pose,
        held: Option<&Held>,
        depth: usize,
    ) -> Result<Option<Chain>> {
        self.stats.decouples += 1;
        let Some(first) = self.half(start, mid, held, depth + 1)? else { return Ok(None) };
        let held_mid = chain_end(&first);
        let Some(second) = self.half(mid, goal, Some(&held_mid), depth + 1)? else {
            return Ok(None);
        };
        Ok(Some(join(first, second, mid)))
    }

    /// One half of a decouple from `a` to `b`: solved on the path function's object path,
    /// or, when the path function gives none, by a carry in joint space
    /// ([`OManipConfig::joint_carry`]).
    fn half(
        &mut self,
        a: &Pose,
        b: &Pose,
        held: Option<&Held>,
        depth: usize,
    ) -> Result<Option<Chain>> {
        match self.replan_half(a, b) {
            Some(path) => self.solve(&path, held, depth),
            None if self.cfg.joint_carry => self.carry(a, b, held),
            None => Ok(None),
        }
    }

    /// The waypoints of [`OManipConfig::clearance_splits`]: interior waypoints of `dense` in
    /// its middle three fifths, by decreasing clearance of the object, at least a fifth of the
    /// path apart.
    fn clearance_waypoints(&self, dense: &[Pose]) -> Vec<usize> {
        let n = dense.len();
        let want = self.cfg.clearance_splits;
        if want == 0 || n < 10 {
            return Vec::new();
        }
        let (lo, hi, gap) = (n / 5, n - n / 5, (n / 5).max(1));
        let (scene, object) = (self.problem.scene(), self.problem.object());
        let mut scored: Vec<(Real, usize)> = (lo..hi)
            .map(|i| {
                let d = pomnetf_geometry::distance::signed_distance(
                    scene,
                    object,
                    &dense[i].to_isometry(),
                );
                (d, i)
            })
            .collect();
        scored.sort_by(|a, b| b.0.total_cmp(&a.0).then(a.1.cmp(&b.1)));
        let mut picked: Vec<usize> = Vec::with_capacity(want);
        for (_, i) in scored {
            if picked.len() == want {
                break;
            }
            if picked.iter().all(|&j| i.abs_diff(j) >= gap) {
                picked.push(i);
            }
        }
        picked
    }

    /// The object path of a half from `a` to `b`: the path function between the poses lifted
    /// off the ends that are rests, with the lift and the lowering around it ([`via_lifts`]).
    fn replan_half(&mut self, a: &Pose, b: &Pose) -> Option<Vec<Pose>> {
        self.stats.replans += 1;
        let rests = self.rests.as_deref();
        let res = via_lifts(self.problem, rests, self.cfg.lift_height, a, b, &mut *self.replan)
            .filter(|p| {
                let metric = PoseMetric::default();
                p.len() >= 2
                    && p.iter().all(Pose::is_finite)
                    && metric.distance(&p[0], a) < 1e-6
                    && metric.distance(p.last().expect("len >= 2"), b) < 1e-6
            });
        if res.is_none() {
            self.stats.replan_failures += 1;
        }
        res
    }

    /// One grasp along the dense path, from the arm's state `held`.
    /// One grasp along the dense path, whose object poses in the base frame are
    /// `base_from_obj`.
    fn try_grasp(
        &mut self,
        dense: &[Pose],
        base_from_obj: &[Isometry3<Real>],
        grasp: usize,
        held: Option<&Held>,
        screen: Screen,
    ) -> Result<Tried> {
        let problem = self.problem;
        let robot = problem.robot();
        self.stats.grasps_tried += 1;
        let obj_from_grasp = problem.grasps()[grasp].obj_from_grasp;
        let attached =
            Attached { object: problem.object(), tool_from_obj: obj_from_grasp.inverse() };
        let continuing = held.is_some_and(|h| h.grasp == grasp);
        self.partial = None;
        let last = base_from_obj.len() - 1;
        // The hand's targets at the ends; the rest only for a grasp whose ends pass the screens
        // (most grasps fail there).
        let (first_target, last_target) =
            (base_from_obj[0] * obj_from_grasp, base_from_obj[last] * obj_from_grasp);
        // No IK where the hand itself is in an obstacle or out of reach at an end.
        if !continuing && self.end_blocked(&first_target) || self.end_blocked(&last_target) {
            self.stats.unreachable += 1;
            self.stats.blocked_ends += 1;
            return Ok(Tried::Failed);
        }
        // A grasp that failed the full screen at this last pose (from home) fails it again.
        let key = (grasp, dense[last].to_array().map(Real::to_bits));
        if !continuing && self.screened_out.contains(&key) {
            self.stats.unreachable += 1;
            return Ok(Tried::Failed);
        }
        let home = robot.home();
        // The hand must reach the last waypoint collision-free at all: a cheap filter, and its
        // configuration seeds the second try at the first waypoint (the same IK branch).
        let seed_last: &[Real] = if continuing { &held.expect("continuing").q } else { &home };
        let quick = screen == Screen::Quick && !continuing;
        let Some(q_last) = self.free_ik(&last_target, seed_last, grasp, &attached, quick) else {
            if quick && self.cfg.screen_restarts < self.cfg.ik.restarts {
                return Ok(Tried::Deferred);
            }
            if !continuing {
                self.screened_out.insert(key);
            }
            self.stats.unreachable += 1;
            return Ok(Tried::Failed);
        };
        let targets: Vec<Isometry3<Real>> =
            base_from_obj.iter().map(|b| b * obj_from_grasp).collect();
        // The first waypoint from the held configuration (or home), then from the last
        // waypoint's solution, then from random configurations. A held grasp goes on from
        // exactly its configuration, once.
        let attempts = if continuing { 1 } else { self.cfg.first_waypoint_attempts };
        let mut failure = Attempt::Unreachable;
        for attempt in 0..attempts {
            let seed = match attempt {
                0 => held.map_or_else(|| home.clone(), |h| h.q.clone()),
                1 => q_last.clone(),
                _ => robot.random_q(&mut self.rng),
            };
            let Some(q0) = self.free_ik(&targets[0], &seed, grasp, &attached, false) else {
                continue;
            };
            if continuing && held.is_some_and(|h| h.q != q0) {
                // IK moved off the held configuration: not a continuation.
                break;
            }
            match self.follow(dense, &targets, grasp, &q0, held, &attached)? {
                Ok(chain) => return Ok(Tried::Solved(chain)),
                Err(f) => failure = f,
            }
        }
        match failure {
            Attempt::Unreachable => self.stats.unreachable += 1,
            Attempt::Jump => self.stats.jumps += 1,
            Attempt::Collision => self.stats.collisions += 1,
            Attempt::Transit => self.stats.transit_failures += 1,
        }
        Ok(Tried::Failed)
    }

    /// Keeps a motion of `waypoints` along the path as the grasp's partial motion when longer
    /// than the one kept.
    fn keep_partial(&mut self, waypoints: usize) {
        if self.cfg.split_on_path && waypoints > self.partial.as_ref().map_or(1, |p| p.waypoints) {
            self.partial = Some(Partial { waypoints });
        }
    }

    /// The robot with its fingers at grasp `grasp`'s width, as it carries the object.
    fn holding(&mut self, grasp: usize) -> Rc<Robot> {
        let width = self.problem.grasps()[grasp].width;
        let robot = self.problem.robot();
        self.holding.entry(grasp).or_insert_with(|| Rc::new(robot.with_opening(width))).clone()
    }

    /// The robot with its hand open for the transit from grasp `before` to grasp `after`: the
    /// wider of their openings.
    fn open_hand(&mut self, before: usize, after: usize) -> Rc<Robot> {
        let grasps = self.problem.grasps();
        let opening = grasps[before].opening.max(grasps[after].opening);
        let robot = self.problem.robot();
        self.open_hands
            .entry(opening.to_bits())
            .or_insert_with(|| Rc::new(robot.with_opening(opening)))
            .clone()
    }

    /// How a regrasp transit with the object resting at `rest` is checked, the hand open as in
    /// `open_hand`.
    fn transit_problem<'t>(&'t self, rest: &'t Pose, open_hand: &'t Robot) -> TransitProblem<'t> {
        TransitProblem {
            robot: open_hand,
            scene: self.problem.scene(),
            object: self.problem.object(),
            rest,
            step: self.cfg.transit_step,
            path_check: &self.cfg.path_check,
        }
    }

    /// A searched transit from `a` to `b` (the object resting at `rest`), within this call's
    /// budget of searches.
    fn search_transit(
        &mut self,
        rest: &Pose,
        open_hand: &Robot,
        a: &[Real],
        b: &[Real],
    ) -> Option<Vec<Vec<Real>>> {
        if self.searched_transits >= self.cfg.transit.max_searches {
            return None;
        }
        self.searched_transits += 1;
        self.stats.searched_transits += 1;
        let cfg = self.cfg.transit.clone();
        let mut rng = ChaCha8Rng::seed_from_u64(self.rng.random());
        let found = search_transit(&self.transit_problem(rest, open_hand), a, b, &cfg, &mut rng);
        if found.is_some() {
            self.stats.found_transits += 1;
        }
        found
    }

    /// True when no configuration can put the tool at `base_from_tool` collision-free: the
    /// tool's rigid body touches an obstacle there, or the target is beyond the reach bound.
    fn end_blocked(&self, base_from_tool: &Isometry3<Real>) -> bool {
        let robot = self.problem.robot();
        let reach = (base_from_tool.translation.vector - self.reach_center).norm();
        reach > robot.reach_bound()
            || self
                .tool_body
                .hits_scene(
                    self.problem.scene(),
                    base_from_tool,
                    self.cfg.path_check.collision.margin,
                )
                .is_some()
    }

    /// A collision-free IK solution (with the object attached) for one target from `seed`, with
    /// the quick screen's IK when `screen`, the full one otherwise.
    fn free_ik(
        &mut self,
        target: &Isometry3<Real>,
        seed: &[Real],
        grasp: usize,
        attached: &Attached<'_>,
        screen: bool,
    ) -> Option<Vec<Real>> {
        let holding = self.holding(grasp);
        let ik_cfg = if screen { &self.screen_ik } else { &self.cfg.ik };
        let problem = self.problem;
        let robot = problem.robot();
        let mut q = vec![0.0; robot.dof()];
        let report =
            ik::solve_with(robot, target, seed, ik_cfg, &mut self.rng, &mut self.ik_ws, &mut q);
        let free = report.solved
            && check_q(
                &holding,
                problem.scene(),
                &q,
                Some(attached),
                &self.cfg.path_check.collision,
                &mut self.collision_ws,
            )
            .is_none();
        free.then_some(q)
    }

    /// The motion of one grasp from the first configuration `q0`: the transit from the held
    /// configuration when the grasp changes, the trajectory IK, the joint path check.
    fn follow(
        &mut self,
        dense: &[Pose],
        targets: &[Isometry3<Real>],
        grasp: usize,
        q0: &[Real],
        held: Option<&Held>,
        attached: &Attached<'_>,
    ) -> Result<std::result::Result<Chain, Attempt>> {
        let problem = self.problem;
        let (robot, scene) = (problem.robot(), problem.scene());
        // The straight transit from the held configuration when the grasp changes; when it
        // collides, a searched one, but only once the grasp's own motion has passed (or
        // carried the object part of the way, for a split), since searching costs more than
        // the motion.
        let mut lead_transit = None;
        let mut transit_pending = false;
        let open_hand = held.filter(|h| h.grasp != grasp).map(|h| self.open_hand(h.grasp, grasp));
        if let (Some(h), Some(hand)) = (held, &open_hand) {
            match straight_transit(&self.transit_problem(&dense[0], hand), &h.q, q0) {
                Some(t) => lead_transit = Some(t),
                // With the budget of searches spent, the straight transit's collision is final
                // (no motion is followed that no search could join).
                None if self.cfg.transit.search
                    && self.searched_transits < self.cfg.transit.max_searches =>
                {
                    transit_pending = true
                }
                None => return Ok(Err(Attempt::Transit)),
            }
        }
        let trajectory =
            ik::solve_trajectory(robot, targets, q0, &self.cfg.ik, self.cfg.max_joint_step)?;
        let joint_path = match trajectory {
            TrajectoryOutcome::Solved(path) => path,
            TrajectoryOutcome::Failed(f) => {
                self.stats.waypoints += f.index;
                self.keep_partial(f.solved.len());
                return Ok(Err(match f.kind {
                    TrajectoryFailureKind::Unreachable { .. } => Attempt::Unreachable,
                    TrajectoryFailureKind::Jump { .. } => Attempt::Jump,
                }));
            }
        };
        self.stats.waypoints += joint_path.len();
        let holding = self.holding(grasp);
        if let PathCheck::Invalid(failure) =
            check_joint_path(&holding, scene, &joint_path, Some(attached), &self.cfg.path_check)
        {
            // Waypoints before the failing one (a segment's failure is at its end) are valid.
            self.keep_partial(failure.index);
            return Ok(Err(Attempt::Collision));
        }
        if transit_pending {
            let h = held.expect("a pending transit has a held configuration");
            let hand = open_hand.expect("a pending transit has an open hand");
            match self.search_transit(&dense[0], &hand, &h.q, q0) {
                Some(t) => lead_transit = Some(t),
                None => return Ok(Err(Attempt::Transit)),
            }
        }
        let segment = Segment {
            grasp: problem.plan_grasp(grasp),
            object_path: dense.to_vec(),
            joint_path,
            smoothed: false,
        };
        Ok(Ok(Chain { segments: vec![segment], regrasps: Vec::new(), lead_transit }))
    }
}

/// How far a grasp carried the object along a dense path before it failed: the
/// waypoints of its motion (see the module doc's path splits).
#[derive(Debug, Clone, Copy)]
struct Partial {
    waypoints: usize,
}

/// How hard the last-waypoint screen of a grasp tries (see the module doc).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Screen {
    /// `screen_restarts` random restarts; a refusal is deferred to the full screen.
    Quick,
    /// The IK's full restarts; a refusal is final.
    Full,
}

/// What one grasp gave.
#[derive(Debug)]
enum Tried {
    /// A motion.
    Solved(Chain),
    /// Refused by the quick screen only: to be tried again with the full one.
    Deferred,
    /// No motion (counted in the stats).
    Failed,
}

/// Why one try of a grasp failed (the last try's reason is counted).
#[derive(Debug, Clone, Copy)]
enum Attempt {
    Unreachable,
    Jump,
    Collision,
    Transit,
}

/// Which decouple proposed a rest (for the counts).
#[derive(Debug, Clone, Copy)]
enum Split {
    /// Near where the farthest grasp stopped on the path.
    OnPath,
    /// Under a waypoint of most clearance.
    Clearance,
    /// An in-place rotation of Alg. 1.
    InPlace,
    /// A rest chosen by the grasps that hold the object there ([`Ctx::regrasp_rests`]).
    Regrasp,
}

/// True when two rests are the same place for decouple: within 5 mm and 0.05 rad.
fn same_place(a: &Pose, b: &Pose) -> bool {
    a.translation_distance(b) < 0.005 && a.rotation_angle(b) < 0.05
}

/// The arm at the end of a chain: its last segment's grasp and configuration.
fn chain_end(chain: &Chain) -> Held {
    let last = chain.segments.last().expect("a chain has segments");
    Held {
        grasp: last.grasp.index,
        q: last.joint_path.last().expect("a segment has waypoints").clone(),
    }
}

/// The two halves' motions joined at `mid`: merged into one segment where the second goes on
/// with the first's grasp from the same configuration, a regrasp otherwise.
fn join(mut first: Chain, second: Chain, mid: &Pose) -> Chain {
    let offset = first.segments.len();
    let mut second_segments = second.segments.into_iter();
    let head = second_segments.next().expect("a chain has segments");
    let mut shift = offset;
    match second.lead_transit {
        None => {
            // Same grasp, same configuration at mid: one segment.
            let last = first.segments.last_mut().expect("a chain has segments");
            last.object_path.extend_from_slice(&head.object_path[1..]);
            last.joint_path.extend_from_slice(&head.joint_path[1..]);
            shift = offset - 1;
        }
        Some(transit) => {
            let before = first.segments.last().expect("a chain has segments");
            let opening = crate::validate::transit_opening(before, &head);
            first.regrasps.push(Regrasp {
                pose: *mid,
                before: offset - 1,
                after: offset,
                transit,
                opening,
            });
            first.segments.push(head);
        }
    }
    first.segments.extend(second_segments);
    first.regrasps.extend(second.regrasps.into_iter().map(|r| Regrasp {
        before: r.before + shift,
        after: r.after + shift,
        ..r
    }));
    first
}

/// Decouple's intermediate pose for the sub-problem `start` to `goal`: `start` rotated in place
/// about the axis whose angle is farthest from its goal value, that angle set to the goal's
/// (to half the way when that already is the goal). `None` when no angle differs.
pub fn decouple(start: &Pose, goal: &Pose) -> Option<Pose> {
    const SAME: Real = 1e-6;
    let d = start.delta(goal);
    let (axis, diff) = (3..6).map(|i| (i, d[i])).max_by(|a, b| a.1.abs().total_cmp(&b.1.abs()))?;
    if diff.abs() < SAME {
        return None;
    }
    let mut a = start.to_array();
    a[axis] += diff;
    let mid = Pose::from_array(a);
    let at_goal = PoseMetric::default().distance(&mid, goal) < SAME;
    if !at_goal {
        return Some(mid);
    }
    let mut half = start.to_array();
    half[axis] += diff / 2.0;
    Some(Pose::from_array(half))
}

/// The intermediate poses decouple may try for `start` to `goal`, best first: [`decouple`]'s
/// (Alg. 1), then `start` rotated in place about each other axis whose angle differs from the
/// goal's, that angle set to the goal's (farthest first), then the same at the goal's end (the
/// goal with one angle set back to the start's, so the last half is the in-place rotation).
/// Poses equal to an end or to an earlier candidate are left out.
pub fn decouple_candidates(start: &Pose, goal: &Pose) -> Vec<Pose> {
    const SAME: Real = 1e-6;
    let metric = PoseMetric::default();
    let mut res: Vec<Pose> = decouple(start, goal).into_iter().collect();
    let d = start.delta(goal);
    let mut axes: Vec<usize> = (3..6).filter(|&i| d[i].abs() >= SAME).collect();
    axes.sort_by(|&a, &b| d[b].abs().total_cmp(&d[a].abs()));
    let at_start = axes.iter().map(|&i| {
        let mut a = start.to_array();
        a[i] += d[i];
        Pose::from_array(a)
    });
    let at_goal = axes.iter().map(|&i| {
        let mut a = goal.to_array();
        a[i] -= d[i];
        Pose::from_array(a)
    });
    for p in at_start.chain(at_goal) {
        let new =
            [start, goal].into_iter().chain(res.iter()).all(|q| metric.distance(&p, q) >= SAME);
        if new {
            res.push(p);
        }
    }
    res
}

/// `path` with poses interpolated in between so that consecutive poses are at most
/// `max_translation` (m) and `max_rotation` (rad) apart.
pub fn densify(path: &[Pose], max_translation: Real, max_rotation: Real) -> Vec<Pose> {
    let mut res = Vec::with_capacity(path.len());
    res.extend(path.first().copied());
    for w in path.windows(2) {
        let n = PoseMetric::steps_between(&w[0], &w[1], max_translation, max_rotation);
        for k in 1..n {
            res.push(w[0].interpolate(&w[1], k as Real / n as Real));
        }
        res.push(w[1]);
    }
    res
}

/// The straight joint-space path from `a` to `b` (both included), at most `step` per joint
/// between waypoints.
pub fn transit_path(a: &[Real], b: &[Real], step: Real) -> Vec<Vec<Real>> {
    let largest = a.iter().zip(b).map(|(x, y)| (x - y).abs()).fold(0.0, Real::max);
    let n = ((largest / step).ceil() as usize).max(1);
    (0..=n)
        .map(|k| {
            let s = k as Real / n as Real;
            a.iter().zip(b).map(|(x, y)| x + (y - x) * s).collect()
        })
        .collect()
}

#[cfg(test)]
mod tests;
