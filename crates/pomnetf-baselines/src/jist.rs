//! The JIST-based baseline of Table I (after Kimmel et al., "Fast, anytime motion planning for
//! prehensile manipulation in clutter", the Jacobian Informed Search Tree; paper Sec. V): as
//! the paper states for its sampling baselines, it builds the object's trajectory in the
//! workspace and hands it to OManip (grasps, regrasps on stable rests, smoothing).
//!
//! - [`Jist`]: the [`Planner`] (`jist`).
//! - [`object_path`]: the object path alone, a tree over object poses guided by a
//!   [`NavigationFunction`].
//!
//! # The algorithm
//!
//! 1. A [`NavigationFunction`] over the object's position: Dijkstra on a grid over the
//!    workspace from the goal, with a cost that grows near obstacles.
//! 2. A tree of object poses rooted at the start (lifted off its rest, as RRT-Connect's). Each
//!    extension picks the node of least heuristic (its cell's cost-to-go plus
//!    [`JistConfig::rotation_weight`] times its rotation to the goal, plus one step's worth per
//!    earlier try from it), or for a share [`JistConfig::explore`] of the extensions the node
//!    nearest a random pose; its target is the point [`JistConfig::lookahead`] ahead along the
//!    navigation function's descent (noised more the more often the node was tried) with the
//!    rotation a step along the arc to the goal's; the object moves toward it at most
//!    [`JistConfig::step`] and [`JistConfig::rotation_step`]. A new node is kept when its pose
//!    is valid and the motion from its parent passes the validator's object check
//!    ([`ObjectSpace`]: collisions, workspace, and IK_r when the problem has a map).
//! 3. When a node comes within [`JistConfig::connect_translation`] and
//!    [`JistConfig::connect_rotation`] of the goal and the straight motion to the goal is
//!    valid, the branch and that motion are the object path; shortcuts that keep clearance
//!    shorten it (RRT-Connect's, [`crate::rrt_connect::shortcut_path`]).
//! 4. OManip along it, decouple's halves planned by the same tree (the navigation function
//!    retargeted to each half's goal, the grid's clearances reused); RMP smoothing and the
//!    shared validation.
//!
//! Where Kimmel et al. steer the arm by the tool Jacobian, here the tree is over the object's
//! poses and OManip maps it to the arm; the single-grasp JIST in joint space is
//! [`crate::jist_arm`].
//!
//! Deterministic for a seed; every search stops on its work budgets ([`JistConfig::max_iterations`]
//! per tree, [`JistConfig::max_total_iterations`] per call, OManip's), the time limit is a
//! safety net.

use std::collections::HashMap;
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
use crate::navigation::{NavigationConfig, NavigationFunction};
use crate::nn::PoseTree;
use crate::shortcut::shortcut_path;
use crate::space::ObjectSpace;

/// The JIST-based planner: a guided tree over object poses, then OManip.
#[derive(Debug, Clone)]
pub struct Jist {
    cfg: JistConfig,
}

/// Settings of [`Jist`]; every default is documented.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct JistConfig {
    /// Seed of the exploration and the shortcuts. Default: 0.
    pub seed: u64,
    /// The navigation function. Default: `NavigationConfig::default()`.
    pub navigation: NavigationConfig,
    /// Extensions of one tree before giving up. Default: 4000.
    pub max_iterations: usize,
    /// Work budget: extensions of all the trees of one call (the whole path's and decouple's
    /// halves'); once spent, no further half is planned and a call without a plan fails with
    /// `FailureReason::WorkBudget`. Default: 20 000.
    pub max_total_iterations: usize,
    /// Work budget: clearance queries (signed distances of the object) of all the trees and
    /// shortcuts of one call (`ObjectSpace::with_query_budget`); once spent, every pose is
    /// refused and a call without a plan fails with `FailureReason::WorkBudget`.
    /// Default: 10 000 000 (about 10-30 s of queries on a 2-core laptop; docs/field-tuning.md).
    pub max_clearance_queries: usize,
    /// Largest translation of the object in one extension, m. Default: 0.02.
    pub step: Real,
    /// Largest rotation of the object in one extension, rad. Default: 0.1.
    pub rotation_step: Real,
    /// How far ahead along the navigation function's descent the target lies, m.
    /// Default: 0.05.
    pub lookahead: Real,
    /// Share of extensions toward a random pose, in [0, 1]. Default: 0.1.
    pub explore: Real,
    /// Weight of the rotation to the goal in the node heuristic, m/rad. Default: 0.1.
    pub rotation_weight: Real,
    /// A node this near the goal (m) tries the straight last stretch. Default: 0.06.
    pub connect_translation: Real,
    /// A node this near the goal in rotation (rad) tries the last stretch. Default: 0.3.
    pub connect_rotation: Real,
    /// Shortcut attempts on the path found. Default: 200.
    pub shortcut_attempts: usize,
    /// A shortcut must keep at least the smaller of this and the smallest clearance of the
    /// stretch it replaces, m. Default: 0.01.
    pub safe_clearance: Real,
    /// OManip. Default: `OManipConfig::default()`.
    pub omanip: OManipConfig,
    /// The validation; its object part is also the tree's motion check. Default:
    /// `PlanValidationConfig::default()`.
    pub validation: PlanValidationConfig,
    /// RMP smoothing of each segment after OManip. Default: true.
    pub smoothing: bool,
    /// The smoother. Default: `RmpConfig::default()`.
    pub rmp: RmpConfig,
}

impl Default for JistConfig {
    fn default() -> JistConfig {
        JistConfig {
            seed: 0,
            navigation: NavigationConfig::default(),
            max_iterations: 4000,
            max_total_iterations: 20_000,
            max_clearance_queries: 10_000_000,
            step: 0.02,
            rotation_step: 0.1,
            lookahead: 0.05,
            explore: 0.1,
            rotation_weight: 0.1,
            connect_translation: 0.06,
            connect_rotation: 0.3,
            shortcut_attempts: 200,
            safe_clearance: 0.01,
            omanip: OManipConfig::default(),
            validation: PlanValidationConfig::default(),
            smoothing: true,
            rmp: RmpConfig::default(),
        }
    }
}

impl JistConfig {
    /// Refuses settings the planner cannot work with, each named by its dotted path.
    pub fn check(&self) -> Result<(), SettingError> {
        self.navigation.check().map_err(|e| e.within("navigation"))?;
        for (field, value) in [
            ("step", self.step),
            ("rotation_step", self.rotation_step),
            ("lookahead", self.lookahead),
            ("connect_translation", self.connect_translation),
            ("connect_rotation", self.connect_rotation),
        ] {
            check::positive(field, value)?;
        }
        check::within("explore", self.explore, 0.0, 1.0)?;
        check::non_negative("rotation_weight", self.rotation_weight)?;
        check::non_negative("safe_clearance", self.safe_clearance)?;
        check::at_least("max_iterations", self.max_iterations, 1)?;
        check::at_least("max_total_iterations", self.max_total_iterations, 1)?;
        check::at_least("max_clearance_queries", self.max_clearance_queries, 1)?;
        check_planner_parts(&self.omanip, &self.validation, &self.rmp)
    }
}

impl Jist {
    /// The planner; refuses settings it cannot work with ([`JistConfig::check`]).
    pub fn new(cfg: JistConfig) -> Result<Jist> {
        cfg.check()?;
        Ok(Jist { cfg })
    }

    /// The settings.
    pub fn config(&self) -> &JistConfig {
        &self.cfg
    }
}

/// An object path of [`object_path`].
#[derive(Debug, Clone, PartialEq)]
pub struct JistPath {
    /// From the start to the goal; empty when the tree did not reach the goal.
    pub poses: Vec<Pose>,
    /// Extensions made.
    pub iterations: usize,
    /// Nodes of the tree.
    pub nodes: usize,
    /// The smallest distance (m) from a node to the goal's position.
    pub gap: Real,
}

impl Planner for Jist {
    fn name(&self) -> &str {
        "jist"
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
        let [from, to] = call.ends(cfg.omanip.lift_height);
        let (from, to) = (&from, &to);
        let (scene, object) = (problem.scene(), problem.object());
        let grid = NavigationFunction::new(
            scene,
            object,
            &from.position().into(),
            &to.position().into(),
            &cfg.navigation,
        );
        let mut rng = ChaCha8Rng::seed_from_u64(cfg.seed);
        let top_max = cfg.max_iterations.min(cfg.max_total_iterations);
        let mut path = object_path(&space, &grid, from, to, cfg, top_max, &mut rng, deadline);
        let met = !path.poses.is_empty();
        stats.flow = Some(FlowStats {
            stop: if met { FlowStop::Met } else { FlowStop::StepLimit },
            steps: path.iterations,
            poses: path.poses.len(),
            gap: path.gap,
        });
        if !met {
            stats.timings.flow_s = path_started.elapsed().as_secs_f64();
            stats.clearance_queries = space.queries();
            let reason = if space.spent() {
                FailureReason::WorkBudget {
                    budget: Budget::ClearanceQueries,
                    limit: cfg.max_clearance_queries,
                }
            } else if Instant::now() > deadline {
                FailureReason::TimeLimit { elapsed_s: call.tail().started.elapsed().as_secs_f64() }
            } else if path.iterations >= cfg.max_total_iterations {
                FailureReason::WorkBudget {
                    budget: Budget::TreeIterations,
                    limit: cfg.max_total_iterations,
                }
            } else {
                FailureReason::ObjectPath { stop: FlowStop::StepLimit, gap: path.gap }
            };
            return Ok(call.fail(reason, stats));
        }
        shortcut_path(
            &space,
            &mut path.poses,
            cfg.shortcut_attempts,
            cfg.safe_clearance,
            &mut rng,
            deadline,
        );
        if let Some(flow) = &mut stats.flow {
            flow.poses = path.poses.len();
        }
        let top_path = path_started.elapsed();
        // Decouple's halves by the same tree, the grid retargeted to each half's goal (cached
        // by the goal's position: halves share their ends).
        let mut navs: HashMap<[u64; 3], NavigationFunction> = HashMap::new();
        let budget = TreeBudget {
            seed: cfg.seed,
            per_tree: cfg.max_iterations,
            total: cfg.max_total_iterations,
            used: path.iterations,
            queries: cfg.max_clearance_queries,
        };
        stats.clearance_queries = space.queries();
        let mut halves = TreeHalves::new(budget, stats.clearance_queries, |a, b, max, rng| {
            let key = [b.x, b.y, b.z].map(Real::to_bits);
            let nav = navs.entry(key).or_insert_with(|| {
                grid.retarget(&a.position().into(), &b.position().into(), &cfg.navigation)
            });
            let mut half = object_path(&space, nav, a, b, cfg, max, rng, deadline);
            let path = (!half.poses.is_empty()).then(|| {
                let (attempts, safe) = (cfg.shortcut_attempts, cfg.safe_clearance);
                shortcut_path(&space, &mut half.poses, attempts, safe, rng, deadline);
                half.poses
            });
            Half::new(path, half.iterations, &space)
        });
        call.carry(path.poses, stats, top_path, &cfg.omanip, &mut halves)
    }
}

/// A node of the tree.
#[derive(Debug, Clone)]
struct Node {
    pose: Pose,
    parent: usize,
    /// The heuristic: cost-to-go plus the weighted rotation to the goal.
    h: Real,
    tries: u32,
}

/// The guided tree (see the module docs) from `start` to `goal` in `space`, guided by `nav`
/// (a navigation function with its goal at `goal`'s position), at most `max_iterations`
/// extensions or until `deadline`. Both ends must be valid poses; an invalid end gives an
/// empty path.
#[allow(clippy::too_many_arguments, reason = "the search's inputs, each used")]
pub fn object_path(
    space: &ObjectSpace<'_, '_>,
    nav: &NavigationFunction,
    start: &Pose,
    goal: &Pose,
    cfg: &JistConfig,
    max_iterations: usize,
    rng: &mut impl Rng,
    deadline: Instant,
) -> JistPath {
    let heuristic = |pose: &Pose| {
        let position = nav.value(&pose.position().into());
        let position = if position.is_finite() {
            position
        } else {
            // Off the grid's reach: the straight distance, at the highest cell cost.
            (1.0 + cfg.navigation.clearance_weight) * pose.translation_distance(goal) + 1.0
        };
        position + cfg.rotation_weight * pose.rotation_angle(goal)
    };
    let mut gap = start.translation_distance(goal);
    if !space.is_valid(start) || !space.is_valid(goal) {
        return JistPath { poses: Vec::new(), iterations: 0, nodes: 1, gap };
    }
    if space.motion(start, goal).is_some() {
        return JistPath { poses: vec![*start, *goal], iterations: 0, nodes: 1, gap: 0.0 };
    }
    let w = space.metric().rot_weight;
    let mut nodes = vec![Node { pose: *start, parent: 0, h: heuristic(start), tries: 0 }];
    let mut nn = PoseTree::new(w);
    nn.add(start);
    for iteration in 0..max_iterations {
        if space.spent() || (iteration % 8 == 0 && Instant::now() > deadline) {
            return JistPath { poses: Vec::new(), iterations: iteration, nodes: nodes.len(), gap };
        }
        let (from, target) = if rng.random::<Real>() < cfg.explore {
            let random = uniform_pose(&space.problem().scene().workspace, rng);
            let (near, _) = nn.nearest(&random).expect("the tree has its root");
            let on_arc = nodes[near].pose.interpolate(goal, rng.random());
            (near, Pose { x: random.x, y: random.y, z: random.z, ..on_arc })
        } else {
            let penalty = cfg.step;
            let score = |n: &Node| n.h + penalty * n.tries as Real;
            let best = (0..nodes.len())
                .min_by(|&a, &b| score(&nodes[a]).total_cmp(&score(&nodes[b])))
                .expect("the tree has its root");
            (best, guided_target(nav, &nodes[best], goal, cfg, rng))
        };
        nodes[from].tries += 1;
        let pose_from = nodes[from].pose;
        let (t, r) = (pose_from.translation_distance(&target), pose_from.rotation_angle(&target));
        if t == 0.0 && r == 0.0 {
            continue;
        }
        let s = (cfg.step / t.max(1e-12)).min(cfg.rotation_step / r.max(1e-12)).min(1.0);
        let pose_new = pose_from.interpolate(&target, s);
        if !space.is_valid(&pose_new) || space.motion(&pose_from, &pose_new).is_none() {
            continue;
        }
        nodes.push(Node { pose: pose_new, parent: from, h: heuristic(&pose_new), tries: 0 });
        nn.add(&pose_new);
        gap = gap.min(pose_new.translation_distance(goal));
        let near_goal = pose_new.translation_distance(goal) <= cfg.connect_translation
            && pose_new.rotation_angle(goal) <= cfg.connect_rotation;
        if near_goal && space.motion(&pose_new, goal).is_some() {
            let mut branch = vec![nodes.len() - 1];
            while *branch.last().expect("non-empty") != 0 {
                branch.push(nodes[*branch.last().expect("non-empty")].parent);
            }
            let mut poses: Vec<Pose> = branch.iter().rev().map(|&k| nodes[k].pose).collect();
            poses.push(*goal);
            poses[0] = *start;
            return JistPath { poses, iterations: iteration + 1, nodes: nodes.len(), gap: 0.0 };
        }
    }
    JistPath { poses: Vec::new(), iterations: max_iterations, nodes: nodes.len(), gap }
}

/// The guided target of an extension from `node`: a lookahead point on the navigation
/// function's descent, noised by the node's tries, and a rotation step toward the goal's.
fn guided_target(
    nav: &NavigationFunction,
    node: &Node,
    goal: &Pose,
    cfg: &JistConfig,
    rng: &mut impl Rng,
) -> Pose {
    let p = node.pose.position();
    let ahead =
        nav.lookahead(&p.into(), cfg.lookahead).map_or_else(|| goal.position(), |a| a.coords);
    let noise = cfg.step * (node.tries.min(8) as Real) * 0.5;
    let ahead =
        ahead + nalgebra::Vector3::from_fn(|_, _| noise * (2.0 * rng.random::<Real>() - 1.0));
    let angle = node.pose.rotation_angle(goal);
    let s = if angle > 0.0 { (cfg.rotation_step / angle).min(1.0) } else { 1.0 };
    let rotated = node.pose.interpolate(goal, s);
    Pose { x: ahead.x, y: ahead.y, z: ahead.z, ..rotated }
}

#[cfg(test)]
mod tests;
