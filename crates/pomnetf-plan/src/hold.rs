//! Whether the arm can hold an object at a pose: some grasp of the problem with a
//! collision-free IK solution there, the object attached.
//!
//! The reachability map (IK_r, the paper's Eq. 11) asks whether the object's center is within
//! the arm's reach. A pick-and-place query also needs the hand to get around the object's
//! neighbourhood at both ends: a box pressed into a cabinet's corner is within reach but has no
//! free grasp. [`hold_at`] answers that question for one pose.

use pomnetf_geometry::{Object, Pose, Real, Scene};
use pomnetf_kinematics::collision::{Attached, CollisionConfig, CollisionWorkspace, check_q};
use pomnetf_kinematics::grasp::Grasp;
use pomnetf_kinematics::ik::{self, IkConfig, IkWorkspace};
use pomnetf_kinematics::{Robot, ToolBody};
use rand::Rng;

/// How hard [`hold_at`] looks.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct HoldConfig {
    /// The IK per grasp (its `restarts` random restarts after the seed from home).
    /// Default: [`IkConfig::default`] (30 restarts).
    pub ik: IkConfig,
    /// The collision check of the arm holding the object. Default: [`CollisionConfig`]'s.
    pub collision: CollisionConfig,
}

/// The first of `grasps` (best first) with which `robot` holds `object` at `pose` in `scene`,
/// and the arm's configuration: an IK solution from home (then random restarts) whose arm and
/// attached object are collision-free, the fingers at the grasp's width. `None` when no grasp
/// has one.
pub fn hold_at(
    scene: &Scene,
    object: &Object,
    robot: &Robot,
    grasps: &[Grasp],
    pose: &Pose,
    cfg: &HoldConfig,
    rng: &mut impl Rng,
) -> Option<(usize, Vec<Real>)> {
    let base_from_obj = scene.world_from_base.inverse() * pose.to_isometry();
    let (center, bound) = (robot.reach_center(), robot.reach_bound());
    let home = robot.home();
    let mut ik_ws = IkWorkspace::new(robot);
    let mut collision_ws = CollisionWorkspace::new(robot);
    let mut q = vec![0.0; robot.dof()];
    for (index, grasp) in grasps.iter().enumerate() {
        let target = base_from_obj * grasp.obj_from_grasp;
        if (target.translation.vector - center).norm() > bound {
            continue;
        }
        // The fingers closed on the object, at the grasp's width.
        let holding = robot.with_opening(grasp.width);
        // The hand's own body in an obstacle at the target: no configuration holds the object
        // there (the same shapes and margin as the check below), so no IK is tried. Most
        // grasps of an object resting on a support end here.
        if ToolBody::new(&holding).hits_scene(scene, &target, cfg.collision.margin).is_some() {
            continue;
        }
        let report = ik::solve_with(robot, &target, &home, &cfg.ik, rng, &mut ik_ws, &mut q);
        if !report.solved {
            continue;
        }
        let attached = Attached { object, tool_from_obj: grasp.obj_from_grasp.inverse() };
        if check_q(&holding, scene, &q, Some(&attached), &cfg.collision, &mut collision_ws)
            .is_none()
        {
            return Some((index, q));
        }
    }
    None
}

#[cfg(test)]
mod tests;
