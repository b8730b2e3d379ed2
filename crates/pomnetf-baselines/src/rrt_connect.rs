//! RRT-Connect (Kuffner and LaValle 2000) over the object's poses in SE(3), then shortcut
//! smoothing that keeps clearance, then OManip for the arm (paper Sec. V).
//!
//! - [`RrtConnect`]: the [`Planner`] (`rrt-connect`).
//! - [`object_path`]: the object path alone: two trees, from the start and from the goal, each
//!   step extending one toward a random pose and connecting the other to the new node, until
//!   they meet, [`RrtConnectConfig::max_iterations`] are spent, or the deadline passes.
//! - [`shortcut`]: random shortcuts of a path that shorten it (in `PoseMetric`) and keep its
//!   smallest clearance over the stretch they replace, or at least
//!   [`RrtConnectConfig::safe_clearance`]: short paths with a large minimum clearance, the
//!   objective the paper sets its sampling baselines.
//!
//! # Choices
//!
//! - Nearest neighbours by [`PoseTree`] (kiddo) in the embedding of [`crate::nn`]; a step
//!   moves at most [`RrtConnectConfig::range`] and [`RrtConnectConfig::range_rotation`] along
//!   `Pose::interpolate`, the motion checked by [`ObjectSpace::motion`] (the validator's check
//!   at its 2 mm, 1 degree resolution, and IK_r when the problem has a map).
//! - Samples: the position uniform in the workspace; the rotation uniform over SO(3) for a share
//!   [`RrtConnectConfig::uniform_rotation`] of them, otherwise on the shortest arc between the
//!   start's and the goal's rotations. OManip has to carry the object along the path with one
//!   grasp where it can, and random detours in rotation make that harder for nothing.
//! - Deterministic for a seed: the RNG is `ChaCha8Rng::seed_from_u64(seed)`, and a call stops on
//!   its work budgets (each tree's [`RrtConnectConfig::max_iterations`], all trees'
//!   [`RrtConnectConfig::max_total_iterations`], OManip's) before the time limit, which is a
//!   safety net: only a run cut by the deadline depends on the clock.
//! - Decouple's halves (OManip) are planned by RRT-Connect too, with seeds derived from the
//!   planner's.

use std::time::Instant;

use pomnetf_geometry::check::{self, SettingError};
use pomnetf_geometry::sample::uniform_pose;
use pomnetf_geometry::{Pose, Real};
use pomnetf_plan::{
    Budget, FailureReason, FlowStats, FlowStop, OManipConfig, PlanOutcome, PlanStats,
    PlanValidationConfig, Planner, Problem, Result, RmpConfig,
};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::Deserialize;

use crate::halves::check_planner_parts;
use crate::halves::{Half, TreeBudget, TreeHalves, sampling_call};
use crate::nn::PoseTree;
use crate::shortcut::shortcut_path;
use crate::space::ObjectSpace;

/// RRT-Connect over object poses, then OManip, smoothing and the shared validation.
#[derive(Debug, Clone)]
pub struct RrtConnect {
    cfg: RrtConnectConfig,
}

/// Settings of [`RrtConnect`]; every default is documented.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct RrtConnectConfig {
    /// Seed of the sampler and the shortcuts. Default: 0.
    pub seed: u64,
    /// Iterations (one extension and one connection each) of one tree before giving up.
    /// Default: 20 000.
    pub max_iterations: usize,
    /// Work budget: iterations of all the trees of one call (the whole path's and decouple's
    /// halves'); once spent, no further half is planned and a call without a plan fails with
    /// `FailureReason::WorkBudget`. Default: 30 000.
    pub max_total_iterations: usize,
    /// Work budget: clearance queries (signed distances of the object) of all the trees and
    /// shortcuts of one call ([`ObjectSpace::with_query_budget`]); once spent, every pose is
    /// refused and a call without a plan fails with `FailureReason::WorkBudget`.
    /// Default: 10 000 000 (about 10-30 s of queries on a 2-core laptop; docs/field-tuning.md).
    pub max_clearance_queries: usize,
    /// Largest translation of one extension, m. Default: 0.05.
    pub range: Real,
    /// Largest rotation of one extension, rad. Default: 0.25.
    pub range_rotation: Real,
    /// Share of samples whose rotation is uniform over SO(3), in [0, 1]; the others lie on the
    /// shortest arc between the start's and the goal's rotations. Default: 0.25.
    pub uniform_rotation: Real,
    /// Shortcut attempts on the path found. Default: 200.
    pub shortcut_attempts: usize,
    /// A shortcut must keep at least the smaller of this and the smallest clearance of the
    /// stretch it replaces, m. Default: 0.01.
    pub safe_clearance: Real,
    /// OManip. Default: `OManipConfig::default()`.
    pub omanip: OManipConfig,
    /// The validation; its object part is also the motion check of the trees. Default:
    /// `PlanValidationConfig::default()`.
    pub validation: PlanValidationConfig,
    /// RMP smoothing of each segment after OManip. Default: true.
    pub smoothing: bool,
    /// The smoother. Default: `RmpConfig::default()`.
    pub rmp: RmpConfig,
}

/// An object path of [`object_path`].
#[derive(Debug, Clone, PartialEq)]
pub struct RrtPath {
    /// From the start to the goal when [`RrtStop::Connected`]; empty otherwise.
    pub poses: Vec<Pose>,
    /// Why the search stopped.
    pub stop: RrtStop,
    /// Iterations made.
    pub iterations: usize,
    /// Nodes in both trees.
    pub nodes: usize,
    /// The smallest embedding distance (m) seen between a new node and the other tree (0 when
    /// connected).
    pub gap: Real,
}

/// Why [`object_path`] stopped.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum RrtStop {
    /// The trees met.
    Connected,
    /// [`RrtConnectConfig::max_iterations`] were made, or the space's query budget is spent
    /// ([`ObjectSpace::spent`]).
    IterationLimit,
    /// The deadline passed.
    TimeLimit,
}

impl Default for RrtConnectConfig {
    fn default() -> RrtConnectConfig {
        RrtConnectConfig {
            seed: 0,
            max_iterations: 20_000,
            max_total_iterations: 30_000,
            max_clearance_queries: 10_000_000,
            range: 0.05,
            range_rotation: 0.25,
            uniform_rotation: 0.25,
            shortcut_attempts: 200,
            safe_clearance: 0.01,
            omanip: OManipConfig::default(),
            validation: PlanValidationConfig::default(),
            smoothing: true,
            rmp: RmpConfig::default(),
        }
    }
}

impl RrtConnectConfig {
    /// Refuses settings the planner cannot work with, each named by its dotted path.
    pub fn check(&self) -> Result<(), SettingError> {
        check::positive("range", self.range)?;
        check::positive("range_rotation", self.range_rotation)?;
        check::within("uniform_rotation", self.uniform_rotation, 0.0, 1.0)?;
        check::non_negative("safe_clearance", self.safe_clearance)?;
        check::at_least("max_iterations", self.max_iterations, 1)?;
        check::at_least("max_total_iterations", self.max_total_iterations, 1)?;
        check::at_least("max_clearance_queries", self.max_clearance_queries, 1)?;
        check_planner_parts(&self.omanip, &self.validation, &self.rmp)
    }
}

impl RrtConnect {
    /// The planner; refuses settings it cannot work with ([`RrtConnectConfig::check`]).
    pub fn new(cfg: RrtConnectConfig) -> Result<RrtConnect> {
        cfg.check()?;
        Ok(RrtConnect { cfg })
    }

    /// The settings.
    pub fn config(&self) -> &RrtConnectConfig {
        &self.cfg
    }
}

impl Planner for RrtConnect {
    fn name(&self) -> &str {
        "rrt-connect"
    }

    fn plan(&self, problem: &Problem<'_>) -> Result<PlanOutcome> {
        let cfg = &self.cfg;
        let smoothing = (cfg.smoothing, &cfg.rmp);
        let queries = cfg.max_clearance_queries;
        let (call, space) =
            sampling_call(problem, self.name(), smoothing, &cfg.validation, queries);
        if let Some(refused) = call.refuse() {
            return Ok(refused);
        }
        let deadline = call.deadline();
        let mut stats = PlanStats::default();
        let path_started = Instant::now();
        let mut rng = ChaCha8Rng::seed_from_u64(cfg.seed);
        // The tree joins the poses lifted off the ends that are rests (`pomnetf_plan::rest`).
        let [from, to] = call.ends(cfg.omanip.lift_height);
        let mut path = object_path_within(
            &space,
            &from,
            &to,
            cfg,
            cfg.max_iterations.min(cfg.max_total_iterations),
            &mut rng,
            deadline,
        );
        let stop = match path.stop {
            RrtStop::Connected => FlowStop::Met,
            RrtStop::IterationLimit | RrtStop::TimeLimit => FlowStop::StepLimit,
        };
        stats.flow = Some(FlowStats {
            stop,
            steps: path.iterations,
            poses: path.poses.len(),
            gap: path.gap,
        });
        match path.stop {
            RrtStop::Connected => {}
            RrtStop::TimeLimit => {
                stats.timings.flow_s = path_started.elapsed().as_secs_f64();
                stats.clearance_queries = space.queries();
                let elapsed_s = call.tail().started.elapsed().as_secs_f64();
                return Ok(call.fail(FailureReason::TimeLimit { elapsed_s }, stats));
            }
            RrtStop::IterationLimit => {
                stats.timings.flow_s = path_started.elapsed().as_secs_f64();
                stats.clearance_queries = space.queries();
                let reason = if space.spent() {
                    FailureReason::WorkBudget {
                        budget: Budget::ClearanceQueries,
                        limit: cfg.max_clearance_queries,
                    }
                } else if path.iterations >= cfg.max_total_iterations {
                    FailureReason::WorkBudget {
                        budget: Budget::TreeIterations,
                        limit: cfg.max_total_iterations,
                    }
                } else {
                    FailureReason::ObjectPath { stop, gap: path.gap }
                };
                return Ok(call.fail(reason, stats));
            }
        }
        shortcut(&space, &mut path.poses, cfg, &mut rng, deadline);
        if let Some(flow) = &mut stats.flow {
            flow.poses = path.poses.len();
        }
        let top_path = path_started.elapsed();
        // Decouple's halves by RRT-Connect as well, timed into flow_s.
        let budget = TreeBudget {
            seed: cfg.seed,
            per_tree: cfg.max_iterations,
            total: cfg.max_total_iterations,
            used: path.iterations,
            queries: cfg.max_clearance_queries,
        };
        stats.clearance_queries = space.queries();
        let mut halves = TreeHalves::new(budget, stats.clearance_queries, |a, b, max, rng| {
            let mut half = object_path_within(&space, a, b, cfg, max, rng, deadline);
            let path = (half.stop == RrtStop::Connected).then(|| {
                shortcut(&space, &mut half.poses, cfg, rng, deadline);
                half.poses
            });
            Half::new(path, half.iterations, &space)
        });
        call.carry(path.poses, stats, top_path, &cfg.omanip, &mut halves)
    }
}

/// RRT-Connect from `start` to `goal` in `space` (see the module docs), drawing from `rng`,
/// until the trees meet, `cfg.max_iterations` are made or `deadline` passes. Both ends must be
/// valid poses (a `Problem`'s are); an invalid end gives an unconnected path.
pub fn object_path(
    space: &ObjectSpace<'_, '_>,
    start: &Pose,
    goal: &Pose,
    cfg: &RrtConnectConfig,
    rng: &mut impl Rng,
    deadline: Instant,
) -> RrtPath {
    object_path_within(space, start, goal, cfg, cfg.max_iterations, rng, deadline)
}

/// [`object_path`] with at most `max_iterations` iterations instead of `cfg.max_iterations`.
pub fn object_path_within(
    space: &ObjectSpace<'_, '_>,
    start: &Pose,
    goal: &Pose,
    cfg: &RrtConnectConfig,
    max_iterations: usize,
    rng: &mut impl Rng,
    deadline: Instant,
) -> RrtPath {
    let w = space.metric().rot_weight;
    let mut trees = [Tree::new(*start, w), Tree::new(*goal, w)];
    let mut gap = crate::nn::embedding_distance(start, goal, w);
    let unconnected = |stop, iterations, trees: &[Tree; 2], gap| RrtPath {
        poses: Vec::new(),
        stop,
        iterations,
        nodes: trees[0].len() + trees[1].len(),
        gap,
    };
    if !space.is_valid(start) || !space.is_valid(goal) {
        return unconnected(RrtStop::IterationLimit, 0, &trees, gap);
    }
    // The ends see each other: the straight motion.
    if space.motion(start, goal).is_some() {
        return RrtPath {
            poses: vec![*start, *goal],
            stop: RrtStop::Connected,
            iterations: 0,
            nodes: 2,
            gap: 0.0,
        };
    }
    // `a` is the tree extended this iteration: 0 (start) on even iterations.
    for iteration in 0..max_iterations {
        if iteration % 8 == 0 && Instant::now() > deadline {
            return unconnected(RrtStop::TimeLimit, iteration, &trees, gap);
        }
        if space.spent() {
            return unconnected(RrtStop::IterationLimit, iteration, &trees, gap);
        }
        let a = iteration % 2;
        let target = sample(space, start, goal, cfg, rng);
        let new = match extend(space, &mut trees[a], &target, cfg) {
            Extend::Trapped => continue,
            Extend::Advanced(i) | Extend::Reached(i) => i,
        };
        let new_pose = trees[a].poses[new];
        let b = 1 - a;
        if let Some((_, d)) = trees[b].nn.nearest(&new_pose) {
            gap = gap.min(d);
        }
        let met = connect(space, &mut trees[b], &new_pose, cfg, deadline);
        if let Some(j) = met {
            let mut poses = trees[a].branch(new);
            let mut rest = trees[b].branch(j);
            rest.reverse();
            poses.extend_from_slice(&rest[1..]);
            if a == 1 {
                poses.reverse();
            }
            // The ends are the problem's exactly.
            poses[0] = *start;
            *poses.last_mut().expect("a path has two ends") = *goal;
            let nodes = trees[0].len() + trees[1].len();
            return RrtPath {
                poses,
                stop: RrtStop::Connected,
                iterations: iteration + 1,
                nodes,
                gap: 0.0,
            };
        }
    }
    unconnected(RrtStop::IterationLimit, max_iterations, &trees, gap)
}

/// A tree of poses with parents.
#[derive(Debug)]
struct Tree {
    poses: Vec<Pose>,
    parents: Vec<usize>,
    nn: PoseTree,
}

enum Extend {
    Trapped,
    Advanced(usize),
    Reached(usize),
}

impl Tree {
    fn new(root: Pose, rot_weight: Real) -> Tree {
        let mut nn = PoseTree::new(rot_weight);
        nn.add(&root);
        Tree { poses: vec![root], parents: vec![0], nn }
    }

    fn len(&self) -> usize {
        self.poses.len()
    }

    fn add(&mut self, pose: Pose, parent: usize) -> usize {
        self.poses.push(pose);
        self.parents.push(parent);
        self.nn.add(&pose)
    }

    /// The poses from the root to node `i`.
    fn branch(&self, mut i: usize) -> Vec<Pose> {
        let mut res = vec![self.poses[i]];
        while i != 0 {
            i = self.parents[i];
            res.push(self.poses[i]);
        }
        res.reverse();
        res
    }
}

/// `tree` extended toward `target` until it reaches it (its node) or is trapped (`None`).
/// Also trapped when a step brings the tree no nearer to `target` (embedding distance) or the
/// deadline has passed, so that the loop ends whatever the input: a cabinet case of the quick
/// profile grew the tree without end here, 1.2 GB in 20 minutes, when this loop only stopped
/// at `Reached` or `Trapped`.
fn connect(
    space: &ObjectSpace<'_, '_>,
    tree: &mut Tree,
    target: &Pose,
    cfg: &RrtConnectConfig,
    deadline: Instant,
) -> Option<usize> {
    let w = space.metric().rot_weight;
    let mut nearest = Real::INFINITY;
    for step in 0usize.. {
        match extend(space, tree, target, cfg) {
            Extend::Reached(j) => return Some(j),
            Extend::Trapped => return None,
            Extend::Advanced(i) => {
                let d = crate::nn::embedding_distance(&tree.poses[i], target, w);
                let late = step % 8 == 7 && Instant::now() > deadline;
                if d >= nearest || late {
                    return None;
                }
                nearest = d;
            }
        }
    }
    None
}

/// One step of `tree` toward `target`.
fn extend(
    space: &ObjectSpace<'_, '_>,
    tree: &mut Tree,
    target: &Pose,
    cfg: &RrtConnectConfig,
) -> Extend {
    let (near, _) = tree.nn.nearest(target).expect("a tree has its root");
    let from = tree.poses[near];
    let (t, r) = (from.translation_distance(target), from.rotation_angle(target));
    if t == 0.0 && r == 0.0 {
        return Extend::Reached(near);
    }
    let s = (cfg.range / t).min(cfg.range_rotation / r);
    let reached = s >= 1.0;
    let new = if reached { *target } else { from.interpolate(target, s) };
    if !space.is_valid(&new) || space.motion(&from, &new).is_none() {
        return Extend::Trapped;
    }
    let i = tree.add(new, near);
    if reached { Extend::Reached(i) } else { Extend::Advanced(i) }
}

/// A random pose: the position uniform in the workspace, the rotation as the module docs say.
fn sample(
    space: &ObjectSpace<'_, '_>,
    start: &Pose,
    goal: &Pose,
    cfg: &RrtConnectConfig,
    rng: &mut impl Rng,
) -> Pose {
    let uniform = uniform_pose(&space.problem().scene().workspace, rng);
    if rng.random::<Real>() < cfg.uniform_rotation {
        return uniform;
    }
    let on_arc = start.interpolate(goal, rng.random());
    Pose { x: uniform.x, y: uniform.y, z: uniform.z, ..on_arc }
}

/// Random shortcuts of `path` (see the module docs), `cfg.shortcut_attempts` of them or until
/// `deadline`; the ends stay. Returns the number accepted.
pub fn shortcut(
    space: &ObjectSpace<'_, '_>,
    path: &mut Vec<Pose>,
    cfg: &RrtConnectConfig,
    rng: &mut impl Rng,
    deadline: Instant,
) -> usize {
    shortcut_path(space, path, cfg.shortcut_attempts, cfg.safe_clearance, rng, deadline)
}

#[cfg(test)]
mod tests;
