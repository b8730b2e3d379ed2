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

mod carry;
mod chain;
mod config;
mod ctx;
mod decouple;
mod grasp;
mod search;

use std::collections::{HashMap, HashSet};
use std::time::Instant;

use pomnetf_geometry::{Pose, PoseMetric, Real};
use pomnetf_kinematics::collision::CollisionWorkspace;
use pomnetf_kinematics::ik::IkWorkspace;
use pomnetf_kinematics::{IkConfig, ToolBody};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

use crate::error::{Error, Result};
use crate::failure::FailureReason;
use crate::plan::{Regrasp, Segment};
use crate::problem::Problem;
use crate::stats::OManipStats;

pub use config::OManipConfig;
use ctx::Ctx;
pub use decouple::{decouple, decouple_candidates};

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
    cfg.check().map_err(|e| e.within("omanip"))?;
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

#[cfg(test)]
mod tests;
