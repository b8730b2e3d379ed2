//! The carry in joint space of a short sub-problem between two rests (OManipConfig::joint_carry).

use pomnetf_geometry::math::Isometry3;
use pomnetf_geometry::{Pose, PoseMetric, Real};
use pomnetf_kinematics::ik::{self, TrajectoryOutcome};
use pomnetf_kinematics::{Attached, PathCheck, check_joint_path};

use crate::error::Result;
use crate::plan::Segment;
use crate::transit::straight_transit;
use crate::validate::check_object_path;

use super::ctx::*;
use super::densify;

impl Ctx<'_, '_> {
    /// The carry of [`OManipConfig::joint_carry`] from `start` to `goal`, the arm in state `held`
    /// at the start; `None` when no grasp gives one.
    pub(super) fn carry(
        &mut self,
        start: &Pose,
        goal: &Pose,
        held: Option<&Held>,
    ) -> Result<Option<Chain>> {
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
    pub(super) fn carry_with(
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
}
