//! The state of one OManip call, shared by the files of the search: the context [`Ctx`]
//! (problem, settings, work counts, caches), what is held at a sub-problem's start and the
//! motion of a sub-problem, and the work budgets.

use std::collections::{HashMap, HashSet};
use std::rc::Rc;
use std::time::Instant;

use pomnetf_geometry::math::Vector3;
use pomnetf_geometry::{Pose, Real};
use pomnetf_kinematics::collision::CollisionWorkspace;
use pomnetf_kinematics::ik::IkWorkspace;
use pomnetf_kinematics::{IkConfig, Robot, ToolBody};
use rand_chacha::ChaCha8Rng;

use super::config::OManipConfig;
use crate::failure::Budget;
use crate::failure::ObjectPathFailure;
use crate::plan::{Regrasp, Segment};
use crate::problem::Problem;
use crate::rest::ProblemRests;
use crate::stats::OManipStats;

/// The arm holding the object at the start of a sub-problem: with which grasp, in which
/// configuration.
#[derive(Debug, Clone)]
pub(super) struct Held {
    pub(super) grasp: usize,
    pub(super) q: Vec<Real>,
}
/// The motion of a sub-problem. `lead_transit` is set when it starts with another grasp than
/// the held one: the arm's transit to its first configuration.
#[derive(Debug)]
pub(super) struct Chain {
    pub(super) segments: Vec<Segment>,
    pub(super) regrasps: Vec<Regrasp>,
    pub(super) lead_transit: Option<Vec<Vec<Real>>>,
}
pub(super) struct Ctx<'c, 'a> {
    pub(super) problem: &'c Problem<'a>,
    pub(super) cfg: &'c OManipConfig,
    pub(super) replan: &'c mut dyn FnMut(&Pose, &Pose) -> Option<Vec<Pose>>,
    pub(super) deadline: Instant,
    pub(super) started: Instant,
    pub(super) timed_out: bool,
    /// The work budget spent (and its size), if one is.
    pub(super) spent: Option<(Budget, usize)>,
    /// Why the whole path failed the object check, if it did.
    pub(super) top_failure: Option<ObjectPathFailure>,
    pub(super) stats: OManipStats,
    pub(super) ik_ws: IkWorkspace,
    pub(super) collision_ws: CollisionWorkspace,
    pub(super) tool_body: ToolBody,
    /// `Robot::reach_center`, for the reach filter.
    pub(super) reach_center: Vector3<Real>,
    /// The IK of the quick grasp screen: `ik` with `screen_restarts`.
    pub(super) screen_ik: IkConfig,
    /// `(grasp, last pose's bits)` that failed the full screen from home in this call.
    pub(super) screened_out: HashSet<(usize, [u64; 6])>,
    /// The longest motion the last [`Ctx::try_grasp`] found along a leading part of the dense
    /// path, over its attempts, when it failed further on.
    pub(super) partial: Option<Partial>,
    /// Transits searched in this call ([`TransitConfig::max_searches`]).
    pub(super) searched_transits: usize,
    pub(super) rng: ChaCha8Rng,
    /// The decouple depth of this pass of the iterative deepening (at most `cfg.max_depth`).
    pub(super) depth_limit: usize,
    /// The (sub-)paths, by [`PathKey`], on which every grasp failed in an earlier pass, with
    /// the farthest partial motion found on them.
    pub(super) no_grasp: HashMap<PathKey, Option<Partial>>,
    /// The object's stable rests (regrasp poses are rests), if it has any.
    pub(super) rests: Option<ProblemRests<'a>>,
    /// The robot with its fingers at each grasp's width (carrying), by grasp index.
    pub(super) holding: HashMap<usize, Rc<Robot>>,
    /// The robot with its hand open to a transit's opening, by the opening's bits.
    pub(super) open_hands: HashMap<u64, Rc<Robot>>,
    /// Whether a grasp holds the object at a pose ([`Ctx::holds_at`]), by grasp and pose bits.
    pub(super) holds: HashMap<(usize, [u64; 6], bool), bool>,
    /// The sub-problems (ends and held state, as a two-pose [`PathKey`]) on which no carry
    /// passed ([`Ctx::carry`]).
    pub(super) failed_carries: HashSet<PathKey>,
    /// The rests of [`Ctx::regrasp_rests`], by the sub-problem's ends' bits.
    pub(super) regrasp_rests: HashMap<([u64; 6], [u64; 6]), Vec<Pose>>,
}
/// A dense (sub-)path and the arm's state at its start, as [`Ctx::no_grasp`] knows them: its
/// first and last pose, its length, the held grasp and configuration (bit patterns).
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
pub(super) struct PathKey {
    pub(super) first: [u64; 6],
    pub(super) last: [u64; 6],
    pub(super) len: usize,
    pub(super) held: Option<(usize, Vec<u64>)>,
}
impl PathKey {
    pub(super) fn new(dense: &[Pose], held: Option<&Held>) -> PathKey {
        let bits = |p: &Pose| p.to_array().map(Real::to_bits);
        PathKey {
            first: bits(&dense[0]),
            last: bits(dense.last().expect("a path has poses")),
            len: dense.len(),
            held: held.map(|h| (h.grasp, h.q.iter().map(|v| v.to_bits()).collect())),
        }
    }
}
/// Which decouple proposed a rest (for the counts).
#[derive(Debug, Clone, Copy)]
pub(super) enum Split {
    /// Near where the farthest grasp stopped on the path.
    OnPath,
    /// Under a waypoint of most clearance.
    Clearance,
    /// An in-place rotation of Alg. 1.
    InPlace,
    /// A rest chosen by the grasps that hold the object there ([`Ctx::regrasp_rests`]).
    Regrasp,
}
/// How far a grasp carried the object along a dense path before it failed: the
/// waypoints of its motion (see the module doc's path splits).
#[derive(Debug, Clone, Copy)]
pub(super) struct Partial {
    pub(super) waypoints: usize,
}
/// How hard the last-waypoint screen of a grasp tries (see the module doc).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum Screen {
    /// `screen_restarts` random restarts; a refusal is deferred to the full screen.
    Quick,
    /// The IK's full restarts; a refusal is final.
    Full,
}
/// What one grasp gave.
#[derive(Debug)]
pub(super) enum Tried {
    /// A motion.
    Solved(Chain),
    /// Refused by the quick screen only: to be tried again with the full one.
    Deferred,
    /// No motion (counted in the stats).
    Failed,
}
/// Why one try of a grasp failed (the last try's reason is counted).
#[derive(Debug, Clone, Copy)]
pub(super) enum Attempt {
    Unreachable,
    Jump,
    Collision,
    Transit,
}

impl Ctx<'_, '_> {
    /// Whether the search must stop: a work budget is spent or the deadline has passed (and
    /// notes which).
    pub(super) fn out_of_budget(&mut self) -> bool {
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
    pub(super) fn stopped(&self) -> bool {
        self.timed_out || self.spent.is_some()
    }
}
