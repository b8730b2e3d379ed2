//! Forward kinematics and the geometric Jacobian.
//!
//! - [`fk_into`]: `base_from_frame` of every frame into a caller's buffer (no allocation).
//! - [`tool_pose`]: `base_from_tool` alone.
//! - [`jacobian_into`]: the 6 x n geometric Jacobian of the tool frame, from FK's frames.
//!
//! Poses are in the robot's base frame; a scene places the base with `world_from_base`.
//! Each frame is `base_from_parent * parent_from_origin * motion(q_j)`, where the motion is a
//! rotation about (revolute, continuous) or a translation along (prismatic) the joint's axis.

use nalgebra::Matrix6xX;
use pomnetf_geometry::math::{Isometry3, Real};

use crate::model::place_frames;
use crate::robot::{Joint, JointKind, Robot};

/// `base_from_frame` of every frame of `robot` at configuration `q`, into `out`.
///
/// `q` has [`Robot::dof`] values (radians, meters) and `out` [`Robot::n_frames`] entries;
/// check untrusted input with [`Robot::check_q`] first (this function asserts the lengths).
#[inline]
pub fn fk_into(robot: &Robot, q: &[Real], out: &mut [Isometry3<Real>]) {
    assert_eq!(q.len(), robot.dof(), "q has one value per chain joint");
    assert_eq!(out.len(), robot.n_frames(), "one output pose per frame");
    place_frames(robot.frames(), robot.joints(), q, out);
}

/// `base_from_frame` of every frame at `q`, as a new vector (see [`fk_into`]).
pub fn fk(robot: &Robot, q: &[Real]) -> Vec<Isometry3<Real>> {
    let mut out = vec![Isometry3::identity(); robot.n_frames()];
    fk_into(robot, q, &mut out);
    out
}

/// `base_from_tool` at `q`: FK along the chain only, no allocation.
#[inline]
pub fn tool_pose(robot: &Robot, q: &[Real]) -> Isometry3<Real> {
    assert_eq!(q.len(), robot.dof(), "q has one value per chain joint");
    let frames = robot.frames();
    let joints = robot.joints();
    let mut res = Isometry3::identity();
    for &k in &robot.chain()[1..] {
        res *= frames[k].parent_from_origin;
        if let Some(j) = frames[k].joint {
            res *= joints[j].kind.motion(&joints[j].axis, q[j]);
        }
    }
    res
}

/// `base_from_frame` of the chain frames only (indexed like [`Robot::chain`]), into `out`.
#[inline]
pub(crate) fn chain_fk_into(robot: &Robot, q: &[Real], out: &mut [Isometry3<Real>]) {
    let frames = robot.frames();
    let joints = robot.joints();
    let chain = robot.chain();
    debug_assert_eq!(out.len(), chain.len());
    out[0] = Isometry3::identity();
    for i in 1..chain.len() {
        let frame = &frames[chain[i]];
        let mut local = frame.parent_from_origin;
        if let Some(j) = frame.joint {
            local *= joints[j].kind.motion(&joints[j].axis, q[j]);
        }
        out[i] = out[i - 1] * local;
    }
}

/// The geometric Jacobian of the tool frame in the base frame, into `out` (6 x [`Robot::dof`]):
/// rows 0..3 map joint rates to the tool origin's linear velocity (m/s), rows 3..6 to its
/// angular velocity (rad/s). `frames` is the output of [`fk_into`] at the same `q`.
pub fn jacobian_into(robot: &Robot, frames: &[Isometry3<Real>], out: &mut Matrix6xX<Real>) {
    assert_eq!(frames.len(), robot.n_frames(), "frames from fk_into");
    assert_eq!(out.ncols(), robot.dof(), "one column per chain joint");
    let tool = frames[robot.tool()].translation.vector;
    for (j, joint) in robot.joints().iter().enumerate() {
        write_column(joint, &frames[joint.frame], &tool, out, j);
    }
}

/// The Jacobian from chain frames (see [`chain_fk_into`]).
#[inline]
pub(crate) fn chain_jacobian_into(
    robot: &Robot,
    chain_frames: &[Isometry3<Real>],
    out: &mut Matrix6xX<Real>,
) {
    let tool = chain_frames[chain_frames.len() - 1].translation.vector;
    let mut j = 0;
    for (i, &k) in robot.chain().iter().enumerate() {
        if robot.frames()[k].joint.is_some() {
            write_column(&robot.joints()[j], &chain_frames[i], &tool, out, j);
            j += 1;
        }
    }
    debug_assert_eq!(j, robot.dof());
}

#[inline]
fn write_column(
    joint: &Joint,
    base_from_frame: &Isometry3<Real>,
    tool: &nalgebra::Vector3<Real>,
    out: &mut Matrix6xX<Real>,
    column: usize,
) {
    let axis = base_from_frame.rotation * joint.axis.into_inner();
    let (linear, angular) = match joint.kind {
        JointKind::Revolute | JointKind::Continuous => {
            (axis.cross(&(tool - base_from_frame.translation.vector)), axis)
        }
        JointKind::Prismatic => (axis, nalgebra::Vector3::zeros()),
    };
    let mut col = out.column_mut(column);
    col[0] = linear.x;
    col[1] = linear.y;
    col[2] = linear.z;
    col[3] = angular.x;
    col[4] = angular.y;
    col[5] = angular.z;
}

#[cfg(test)]
mod tests;
