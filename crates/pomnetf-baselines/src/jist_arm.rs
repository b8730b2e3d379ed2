//! A JIST-like planner (after Kimmel et al., "Fast, anytime motion planning for prehensile
//! manipulation in clutter", the Jacobian Informed Search Tree; paper Sec. V).
//!
//! - [`JistArm`]: the [`Planner`] (`jist`).
//!
//! # The algorithm
//!
//! 1. A [`NavigationFunction`] over the object's position: Dijkstra on a grid over the
//!    workspace from the goal, with a cost that grows near obstacles.
//! 2. For each grasp of the problem in score order (at most [`JistArmConfig::max_grasps`] of those
//!    the hand reaches collision-free at both the start and the goal, by IK), a tree in the
//!    arm's joint space rooted at the start configuration, the object held. Each extension
//!    picks the node of least heuristic (its cell's cost-to-go plus
//!    [`JistArmConfig::rotation_weight`] times its rotation to the goal, plus one step's worth
//!    per earlier try from it), or for a share [`JistArmConfig::explore`] of the extensions the
//!    node nearest a random pose; takes as task-space target the point
//!    [`JistArmConfig::lookahead`] ahead along the navigation function's descent (noised more
//!    the more often the node was tried) and the rotation a step along the arc to the goal's;
//!    and steers the arm toward it by damped least squares on the tool Jacobian, moving the
//!    object at most [`JistArmConfig::step`] and [`JistArmConfig::rotation_step`] and each joint at
//!    most [`JistArmConfig::max_joint_step`]. A new node is kept when its object pose is valid
//!    ([`ObjectSpace`]), the object's motion from its parent passes the validator's object
//!    check, and the arm's motion with the object attached passes the joint path check.
//! 3. When a node comes within [`JistArmConfig::connect_translation`] and
//!    [`JistArmConfig::connect_rotation`] of the goal, the straight object path from it to the
//!    goal is tried by trajectory IK; when that passes the checks, the branch to the node and
//!    that last stretch are the arm's and the object's paths: one segment, no regrasp.
//! 4. RMP smoothing (when on) and the shared validation, as every planner.
//!
//! The object poses recorded along the tree are the ones the arm's configurations put the
//! object at (FK), the first and the last replaced by the problem's start and goal.

use std::time::Instant;

use pomnetf_geometry::Real;
use pomnetf_geometry::check::{self, SettingError};
use pomnetf_kinematics::IkConfig;
use pomnetf_kinematics::collision::CollisionWorkspace;
use pomnetf_kinematics::ik::IkWorkspace;
use pomnetf_plan::{
    FailureReason, PlanOutcome, PlanStats, PlanValidationConfig, Planner, Problem, Result,
    RmpConfig,
};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use serde::Deserialize;

use crate::navigation::{NavigationConfig, NavigationFunction};
use crate::space::ObjectSpace;
use pomnetf_plan::{PlanCall, PlanTail};

/// The JIST-like planner.
#[derive(Debug, Clone)]
pub struct JistArm {
    cfg: JistArmConfig,
}

/// Settings of [`JistArm`]; every default is documented.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct JistArmConfig {
    /// Seed of the exploration and the IK restarts. Default: 0.
    pub seed: u64,
    /// The navigation function. Default: `NavigationConfig::default()`.
    pub navigation: NavigationConfig,
    /// Grasps grown a tree from, in score order, of those reachable at both ends. Default: 6.
    pub max_grasps: usize,
    /// Extensions of one grasp's tree. Default: 1500.
    pub max_iterations: usize,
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
    /// Damping of the least-squares steering, (m or rad) squared. Default: 1e-3.
    pub damping: Real,
    /// Largest change of any joint in one extension, rad or m. Default: 0.1.
    pub max_joint_step: Real,
    /// Damped-least-squares iterations of one extension. Default: 4.
    pub steer_iterations: usize,
    /// IK at the ends and along the last stretch. Default: `IkConfig::default()` with 10
    /// restarts.
    pub ik: IkConfig,
    /// The validation; its object part is also the check of the tree's object motions, its arm
    /// part the check of the tree's arm motions. Default: `PlanValidationConfig::default()`.
    pub validation: PlanValidationConfig,
    /// RMP smoothing of the segment. Default: true.
    pub smoothing: bool,
    /// The smoother. Default: `RmpConfig::default()`.
    pub rmp: RmpConfig,
}

impl Default for JistArmConfig {
    fn default() -> JistArmConfig {
        JistArmConfig {
            seed: 0,
            navigation: NavigationConfig::default(),
            max_grasps: 6,
            max_iterations: 1500,
            step: 0.02,
            rotation_step: 0.1,
            lookahead: 0.05,
            explore: 0.1,
            rotation_weight: 0.1,
            connect_translation: 0.06,
            connect_rotation: 0.3,
            damping: 1e-3,
            max_joint_step: 0.1,
            steer_iterations: 4,
            ik: IkConfig { restarts: 10, ..IkConfig::default() },
            validation: PlanValidationConfig::default(),
            smoothing: true,
            rmp: RmpConfig::default(),
        }
    }
}

impl JistArmConfig {
    /// Refuses settings the planner cannot work with, each named by its dotted path.
    pub fn check(&self) -> Result<(), SettingError> {
        self.navigation.check().map_err(|e| e.within("navigation"))?;
        for (field, value) in [
            ("step", self.step),
            ("rotation_step", self.rotation_step),
            ("lookahead", self.lookahead),
            ("connect_translation", self.connect_translation),
            ("connect_rotation", self.connect_rotation),
            ("damping", self.damping),
            ("max_joint_step", self.max_joint_step),
        ] {
            check::positive(field, value)?;
        }
        check::within("explore", self.explore, 0.0, 1.0)?;
        check::non_negative("rotation_weight", self.rotation_weight)?;
        check::at_least("max_grasps", self.max_grasps, 1)?;
        check::at_least("max_iterations", self.max_iterations, 1)?;
        check::at_least("steer_iterations", self.steer_iterations, 1)?;
        self.validation.check().map_err(|e| e.within("validation"))?;
        self.rmp.check().map_err(|e| e.within("rmp"))
    }
}

impl JistArm {
    /// The planner; refuses settings it cannot work with ([`JistArmConfig::check`]).
    pub fn new(cfg: JistArmConfig) -> Result<JistArm> {
        cfg.check()?;
        Ok(JistArm { cfg })
    }

    /// The settings.
    pub fn config(&self) -> &JistArmConfig {
        &self.cfg
    }
}

impl Planner for JistArm {
    fn name(&self) -> &str {
        "jist-arm"
    }

    fn plan(&self, problem: &Problem<'_>) -> Result<PlanOutcome> {
        let cfg = &self.cfg;
        let tail = PlanTail::now(self.name(), cfg.smoothing, &cfg.rmp, &cfg.validation);
        let call = PlanCall::new(problem, tail);
        if let Some(refused) = call.refuse() {
            return Ok(refused);
        }
        let deadline = call.deadline();
        let mut stats = PlanStats::default();
        let (scene, object) = (problem.scene(), problem.object());
        let nav_started = Instant::now();
        let (start, goal) = (problem.start(), problem.goal());
        let nav = NavigationFunction::new(
            scene,
            object,
            &start.position().into(),
            &goal.position().into(),
            &cfg.navigation,
        );
        stats.timings.flow_s = nav_started.elapsed().as_secs_f64();
        let tree_started = Instant::now();
        let mut ctx = Ctx {
            problem,
            cfg,
            space: ObjectSpace::new(problem, &cfg.validation.object),
            nav,
            rng: ChaCha8Rng::seed_from_u64(cfg.seed),
            ik_ws: IkWorkspace::new(problem.robot()),
            collision_ws: CollisionWorkspace::new(problem.robot()),
            base_from_world: scene.world_from_base.inverse(),
            deadline,
            timed_out: false,
        };
        let mut grown = 0;
        let mut found = None;
        for grasp in 0..problem.grasps().len() {
            if grown >= cfg.max_grasps || Instant::now() > deadline {
                ctx.timed_out |= Instant::now() > deadline;
                break;
            }
            let Some((q_start, _q_goal)) = ctx.ends(grasp) else {
                stats.omanip.unreachable += 1;
                continue;
            };
            grown += 1;
            stats.omanip.grasps_tried += 1;
            let (segment, nodes) = ctx.grow(grasp, q_start);
            stats.omanip.waypoints += nodes;
            if let Some(segment) = segment {
                found = Some(segment);
                break;
            }
            stats.omanip.collisions += 1;
        }
        stats.timings.omanip_s = tree_started.elapsed().as_secs_f64();
        match found {
            Some(segment) => Ok(call.tail().finish(problem, vec![segment], Vec::new(), stats)),
            None if ctx.timed_out => {
                let elapsed_s = call.tail().started.elapsed().as_secs_f64();
                Ok(call.fail(FailureReason::TimeLimit { elapsed_s }, stats))
            }
            None => Ok(call.fail(FailureReason::NoArmMotion { max_depth: 0 }, stats)),
        }
    }
}

mod search;

use search::Ctx;

#[cfg(test)]
mod tests;
