//! One grasp along a dense object path: the screens at the ends, the first waypoint's IK,
//! the trajectory IK and the joint path check.

use std::rc::Rc;

use pomnetf_geometry::math::Isometry3;
use pomnetf_geometry::{Pose, Real};
use pomnetf_kinematics::collision::check_q;
use pomnetf_kinematics::ik::{self, TrajectoryFailureKind, TrajectoryOutcome};
use pomnetf_kinematics::{Attached, PathCheck, Robot, check_joint_path};

use crate::error::Result;
use crate::plan::Segment;
use crate::transit::straight_transit;

use super::ctx::*;

impl Ctx<'_, '_> {
    /// Whether grasp `grasp` can hold the object at `pose`: the hand's rigid body clear of the
    /// obstacles and within reach there, and an IK solution from the robot's home (with the
    /// IK's restarts when `thorough`, else one descent, the quick screen's) with the arm
    /// collision-free and the object attached. Counted as a grasp try; each grasp, pose and
    /// `thorough` once per call.
    pub(super) fn holds_at(&mut self, grasp: usize, pose: &Pose, thorough: bool) -> bool {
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

    /// One grasp along the dense path, from the arm's state `held`.
    /// One grasp along the dense path, whose object poses in the base frame are
    /// `base_from_obj`.
    pub(super) fn try_grasp(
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
    pub(super) fn keep_partial(&mut self, waypoints: usize) {
        if self.cfg.split_on_path && waypoints > self.partial.as_ref().map_or(1, |p| p.waypoints) {
            self.partial = Some(Partial { waypoints });
        }
    }

    /// The robot with its fingers at grasp `grasp`'s width, as it carries the object.
    pub(super) fn holding(&mut self, grasp: usize) -> Rc<Robot> {
        let width = self.problem.grasps()[grasp].width;
        let robot = self.problem.robot();
        self.holding.entry(grasp).or_insert_with(|| Rc::new(robot.with_opening(width))).clone()
    }

    /// True when no configuration can put the tool at `base_from_tool` collision-free: the
    /// tool's rigid body touches an obstacle there, or the target is beyond the reach bound.
    pub(super) fn end_blocked(&self, base_from_tool: &Isometry3<Real>) -> bool {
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
    pub(super) fn free_ik(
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
    pub(super) fn follow(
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
