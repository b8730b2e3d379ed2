//! JIST-arm's search: the tree in joint space grown towards the navigation function's goal for one grasp.

use std::time::Instant;

use nalgebra::{Matrix6, Matrix6xX, Vector6};
use pomnetf_geometry::math::Isometry3;
use pomnetf_geometry::sample::uniform_pose;
use pomnetf_geometry::{Pose, Real};
use pomnetf_kinematics::collision::{CollisionWorkspace, check_q};
use pomnetf_kinematics::ik::{self, IkWorkspace, TrajectoryOutcome};
use pomnetf_kinematics::{Attached, PathCheck, check_joint_path, fk_into, jacobian_into};
use pomnetf_plan::densify;
use pomnetf_plan::{Problem, Segment};
use rand::Rng;
use rand_chacha::ChaCha8Rng;

use crate::navigation::NavigationFunction;
use crate::nn::PoseTree;
use crate::space::ObjectSpace;

use super::JistArmConfig;

/// A node of the joint-space tree.
#[derive(Debug, Clone)]
pub(super) struct Node {
    pub(super) q: Vec<Real>,
    /// The object pose the arm holds it at (FK).
    pub(super) pose: Pose,
    pub(super) parent: usize,
    /// The heuristic: cost-to-go plus the weighted rotation to the goal.
    pub(super) h: Real,
    pub(super) tries: u32,
}

pub(super) struct Ctx<'c, 'a> {
    pub(super) problem: &'c Problem<'a>,
    pub(super) cfg: &'c JistArmConfig,
    pub(super) space: ObjectSpace<'c, 'a>,
    pub(super) nav: NavigationFunction,
    pub(super) rng: ChaCha8Rng,
    pub(super) ik_ws: IkWorkspace,
    pub(super) collision_ws: CollisionWorkspace,
    pub(super) base_from_world: Isometry3<Real>,
    pub(super) deadline: Instant,
    pub(super) timed_out: bool,
}

impl Ctx<'_, '_> {
    /// Collision-free configurations holding the object with `grasp` at the start and goal.
    pub(super) fn ends(&mut self, grasp: usize) -> Option<(Vec<Real>, Vec<Real>)> {
        let (start, goal) = (*self.problem.start(), *self.problem.goal());
        let home = self.problem.robot().home();
        let q_goal = self.free_ik(grasp, &goal, &home)?;
        let q_start =
            self.free_ik(grasp, &start, &home).or_else(|| self.free_ik(grasp, &start, &q_goal))?;
        Some((q_start, q_goal))
    }

    /// `base_from_tool` that holds the object at `pose` with `grasp`.
    pub(super) fn tool_target(&self, grasp: usize, pose: &Pose) -> Isometry3<Real> {
        self.base_from_world * pose.to_isometry() * self.problem.grasps()[grasp].obj_from_grasp
    }

    /// The object pose the tool at `base_from_tool` holds it at with `grasp`.
    pub(super) fn object_pose(&self, grasp: usize, base_from_tool: &Isometry3<Real>) -> Pose {
        let world_from_obj = self.problem.scene().world_from_base
            * base_from_tool
            * self.problem.grasps()[grasp].obj_from_grasp.inverse();
        Pose::from_isometry(&world_from_obj)
    }

    pub(super) fn free_ik(
        &mut self,
        grasp: usize,
        pose: &Pose,
        seed: &[Real],
    ) -> Option<Vec<Real>> {
        let robot = self.problem.robot();
        let target = self.tool_target(grasp, pose);
        let mut q = vec![0.0; robot.dof()];
        let report = ik::solve_with(
            robot,
            &target,
            seed,
            &self.cfg.ik,
            &mut self.rng,
            &mut self.ik_ws,
            &mut q,
        );
        let attached = attached(self.problem, grasp);
        let free = report.solved
            && check_q(
                robot,
                self.problem.scene(),
                &q,
                Some(&attached),
                &self.cfg.validation.arm.collision,
                &mut self.collision_ws,
            )
            .is_none();
        free.then_some(q)
    }

    pub(super) fn heuristic(&self, pose: &Pose) -> Real {
        let goal = self.problem.goal();
        let position = self.nav.value(&pose.position().into());
        let position = if position.is_finite() {
            position
        } else {
            // Off the grid's reach: the straight distance, at the highest cell cost.
            (1.0 + self.cfg.navigation.clearance_weight) * pose.translation_distance(goal) + 1.0
        };
        position + self.cfg.rotation_weight * pose.rotation_angle(goal)
    }

    /// Grows the tree of `grasp` from `q_start`: the segment when it reaches the goal, and the
    /// number of nodes.
    pub(super) fn grow(&mut self, grasp: usize, q_start: Vec<Real>) -> (Option<Segment>, usize) {
        let robot = self.problem.robot();
        let goal = *self.problem.goal();
        let w = self.space.metric().rot_weight;
        let root_pose = self.object_pose(grasp, &pomnetf_kinematics::tool_pose(robot, &q_start));
        let mut nodes = vec![Node {
            q: q_start,
            pose: root_pose,
            parent: 0,
            h: self.heuristic(&root_pose),
            tries: 0,
        }];
        let mut nn = PoseTree::new(w);
        nn.add(&root_pose);
        if let Some(segment) = self.connect(grasp, &nodes, 0) {
            return (Some(segment), 1);
        }
        let mut frames = vec![Isometry3::identity(); robot.n_frames()];
        let mut jacobian = Matrix6xX::zeros(robot.dof());
        for iteration in 0..self.cfg.max_iterations {
            if iteration % 8 == 0 && Instant::now() > self.deadline {
                self.timed_out = true;
                return (None, nodes.len());
            }
            let (from, target) = if self.rng.random::<Real>() < self.cfg.explore {
                let random = uniform_pose(&self.problem.scene().workspace, &mut self.rng);
                let (near, _) = nn.nearest(&random).expect("the tree has its root");
                let on_arc = nodes[near].pose.interpolate(&goal, self.rng.random());
                (near, Pose { x: random.x, y: random.y, z: random.z, ..on_arc })
            } else {
                let penalty = self.cfg.step;
                let best = (0..nodes.len())
                    .min_by(|&a, &b| {
                        let (na, nb) = (&nodes[a], &nodes[b]);
                        (na.h + penalty * na.tries as Real)
                            .total_cmp(&(nb.h + penalty * nb.tries as Real))
                    })
                    .expect("the tree has its root");
                (best, self.guided_target(&nodes[best]))
            };
            nodes[from].tries += 1;
            let pose_from = nodes[from].pose;
            let Some(q_new) =
                self.steer(grasp, &nodes[from].q, &pose_from, &target, &mut frames, &mut jacobian)
            else {
                continue;
            };
            let pose_new = self.object_pose(grasp, &pomnetf_kinematics::tool_pose(robot, &q_new));
            if !self.space.is_valid(&pose_new) || self.space.motion(&pose_from, &pose_new).is_none()
            {
                continue;
            }
            let attached = attached(self.problem, grasp);
            let edge = [nodes[from].q.clone(), q_new.clone()];
            if !check_joint_path(
                robot,
                self.problem.scene(),
                &edge,
                Some(&attached),
                &self.cfg.validation.arm,
            )
            .is_valid()
            {
                continue;
            }
            let h = self.heuristic(&pose_new);
            nodes.push(Node { q: q_new, pose: pose_new, parent: from, h, tries: 0 });
            nn.add(&pose_new);
            let new = nodes.len() - 1;
            let near_goal = pose_new.translation_distance(&goal) <= self.cfg.connect_translation
                && pose_new.rotation_angle(&goal) <= self.cfg.connect_rotation;
            if near_goal && let Some(segment) = self.connect(grasp, &nodes, new) {
                return (Some(segment), nodes.len());
            }
        }
        (None, nodes.len())
    }

    /// The guided target of an extension from `node`: a lookahead point on the navigation
    /// function's descent, noised by the node's tries, and a rotation step toward the goal's.
    pub(super) fn guided_target(&mut self, node: &Node) -> Pose {
        let goal = *self.problem.goal();
        let p = node.pose.position();
        let ahead = self
            .nav
            .lookahead(&p.into(), self.cfg.lookahead)
            .map_or_else(|| goal.position(), |a| a.coords);
        let noise = self.cfg.step * (node.tries.min(8) as Real) * 0.5;
        let ahead = ahead
            + nalgebra::Vector3::from_fn(|_, _| noise * (2.0 * self.rng.random::<Real>() - 1.0));
        let angle = node.pose.rotation_angle(&goal);
        let s = if angle > 0.0 { (self.cfg.rotation_step / angle).min(1.0) } else { 1.0 };
        let rotated = node.pose.interpolate(&goal, s);
        Pose { x: ahead.x, y: ahead.y, z: ahead.z, ..rotated }
    }

    /// Damped-least-squares steering of the arm from `q` (holding the object at `from`) toward
    /// the object at `target`, clamped to one step; `None` when it does not move.
    pub(super) fn steer(
        &self,
        grasp: usize,
        q: &[Real],
        from: &Pose,
        target: &Pose,
        frames: &mut [Isometry3<Real>],
        jacobian: &mut Matrix6xX<Real>,
    ) -> Option<Vec<Real>> {
        let robot = self.problem.robot();
        let cfg = self.cfg;
        let (t, r) = (from.translation_distance(target), from.rotation_angle(target));
        let s = (cfg.step / t.max(1e-12)).min(cfg.rotation_step / r.max(1e-12)).min(1.0);
        let clamped = from.interpolate(target, s);
        let want = self.tool_target(grasp, &clamped);
        let mut q = q.to_vec();
        let per_iteration = cfg.max_joint_step / cfg.steer_iterations as Real;
        let mut moved = 0.0;
        for _ in 0..cfg.steer_iterations {
            fk_into(robot, &q, frames);
            let tool = frames[robot.tool()];
            let e_p = want.translation.vector - tool.translation.vector;
            let e_r = (want.rotation * tool.rotation.inverse()).scaled_axis();
            if e_p.norm() < 1e-4 && e_r.norm() < 1e-3 {
                break;
            }
            jacobian_into(robot, frames, jacobian);
            let e = Vector6::new(e_p.x, e_p.y, e_p.z, e_r.x, e_r.y, e_r.z);
            let a: Matrix6<Real> =
                &*jacobian * jacobian.transpose() + Matrix6::identity() * cfg.damping;
            let x = a.cholesky()?.solve(&e);
            let mut dq = jacobian.transpose() * x;
            let largest = dq.amax();
            if largest > per_iteration {
                dq *= per_iteration / largest;
            }
            for (v, d) in q.iter_mut().zip(dq.iter()) {
                *v += d;
            }
            robot.clamp(&mut q);
            moved += dq.amax();
        }
        (moved > 1e-9).then_some(q)
    }

    /// The straight last stretch from node `i` to the goal by trajectory IK: the whole segment
    /// when it passes the checks.
    pub(super) fn connect(&mut self, grasp: usize, nodes: &[Node], i: usize) -> Option<Segment> {
        let problem = self.problem;
        let (robot, scene) = (problem.robot(), problem.scene());
        let (goal, start) = (*problem.goal(), *problem.start());
        let from = nodes[i].pose;
        self.space.motion(&from, &goal)?;
        let dense = densify(&[from, goal], 0.01, 0.05);
        let targets: Vec<Isometry3<Real>> =
            dense.iter().map(|p| self.tool_target(grasp, p)).collect();
        let trajectory =
            ik::solve_trajectory(robot, &targets, &nodes[i].q, &self.cfg.ik, 0.3).ok()?;
        let TrajectoryOutcome::Solved(last) = trajectory else { return None };
        let attached = attached(self.problem, grasp);
        if let PathCheck::Invalid(_) =
            check_joint_path(robot, scene, &last, Some(&attached), &self.cfg.validation.arm)
        {
            return None;
        }
        // The branch from the root to node i, then the last stretch after its first waypoint
        // (node i's configuration, which trajectory IK starts from and may have refined).
        let mut branch = vec![i];
        while *branch.last().expect("non-empty") != 0 {
            branch.push(nodes[*branch.last().expect("non-empty")].parent);
        }
        branch.reverse();
        let mut object_path: Vec<Pose> = branch.iter().map(|&k| nodes[k].pose).collect();
        let mut joint_path: Vec<Vec<Real>> = branch.iter().map(|&k| nodes[k].q.clone()).collect();
        let join = check_joint_path(
            robot,
            scene,
            &[nodes[i].q.clone(), last[0].clone()],
            Some(&attached),
            &self.cfg.validation.arm,
        );
        if !join.is_valid() {
            return None;
        }
        object_path.extend_from_slice(&dense);
        joint_path.extend_from_slice(&last);
        object_path[0] = start;
        *object_path.last_mut().expect("non-empty") = goal;
        Some(Segment { grasp: problem.plan_grasp(grasp), object_path, joint_path, smoothed: false })
    }
}

/// The object held by the tool with `grasp`.
pub(super) fn attached<'a>(problem: &Problem<'a>, grasp: usize) -> Attached<'a> {
    let obj_from_grasp = problem.grasps()[grasp].obj_from_grasp;
    Attached { object: problem.object(), tool_from_obj: obj_from_grasp.inverse() }
}
