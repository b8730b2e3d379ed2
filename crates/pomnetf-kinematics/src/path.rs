//! Joint-path validity, for planners and validators alike.
//!
//! [`check_joint_path`] walks a path of configurations and stops at the first waypoint that
//! breaks a rule, in this order per waypoint: its length, finite values, the joint limits, the
//! continuity bound against the previous waypoint, then collisions at the configurations
//! interpolated linearly from the previous waypoint (at most `resolution` apart in every joint,
//! the waypoint itself included; waypoint 0 is checked alone).

use pomnetf_geometry::Scene;
use pomnetf_geometry::check::{self, SettingError};
use pomnetf_geometry::math::Real;
use serde::Deserialize;

use crate::collision::{Attached, CollisionConfig, CollisionWorkspace, Contact, check_q};
use crate::robot::Robot;

/// Settings of [`check_joint_path`].
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct PathCheckConfig {
    /// Largest change of any joint between consecutive waypoints, radians or meters.
    /// Default: 0.5.
    pub max_joint_step: Real,
    /// Largest change of any joint between the configurations checked for collision along a
    /// segment, radians or meters. Default: 0.005 (at most 5 mm of hand motion per joint at 1 m reach, close to the 2 mm of the object check).
    pub resolution: Real,
    /// Tolerance on the joint limits, radians or meters. Default: 1e-9.
    pub limit_tolerance: Real,
    /// The collision checks. Default: `CollisionConfig::default()` (no margin, self-collision
    /// on).
    pub collision: CollisionConfig,
}

impl PathCheckConfig {
    /// Refuses settings that cannot check a path: the steps must be positive, the limit
    /// tolerance at least 0, and the collision checks' own.
    pub fn check(&self) -> Result<(), SettingError> {
        check::positive("max_joint_step", self.max_joint_step)?;
        check::positive("resolution", self.resolution)?;
        check::non_negative("limit_tolerance", self.limit_tolerance)?;
        self.collision.check().map_err(|e| e.within("collision"))
    }
}

impl Default for PathCheckConfig {
    fn default() -> PathCheckConfig {
        PathCheckConfig {
            max_joint_step: 0.5,
            resolution: 0.005,
            limit_tolerance: 1e-9,
            collision: CollisionConfig::default(),
        }
    }
}

/// The verdict of [`check_joint_path`].
#[derive(Debug, Clone, PartialEq)]
pub enum PathCheck {
    /// Every rule holds along the whole path.
    Valid,
    /// The first waypoint that breaks a rule.
    Invalid(PathFailure),
}

/// Where and why a path is invalid.
#[derive(Debug, Clone, PartialEq)]
pub struct PathFailure {
    /// Index of the waypoint (for a collision inside a segment: the segment's end).
    pub index: usize,
    /// What is wrong.
    pub kind: PathFailureKind,
}

/// The rule a waypoint breaks.
#[derive(Debug, Clone, PartialEq)]
pub enum PathFailureKind {
    /// The waypoint does not have one value per chain joint.
    WrongLength {
        /// The robot's number of chain joints.
        expected: usize,
        /// The waypoint's length.
        got: usize,
    },
    /// A value is not finite.
    NotFinite {
        /// Index of the joint in `q`.
        joint: usize,
    },
    /// A value lies outside its joint's limits.
    Limit {
        /// Index of the joint in `q`.
        joint: usize,
        /// The value, radians or meters.
        value: Real,
        /// The joint's lower limit, radians or meters.
        lower: Real,
        /// The joint's upper limit, radians or meters.
        upper: Real,
    },
    /// A joint moves more than the continuity bound since the previous waypoint.
    Jump {
        /// Index of the joint in `q`.
        joint: usize,
        /// Its change, radians or meters.
        delta: Real,
        /// The bound, radians or meters.
        max: Real,
    },
    /// The robot collides.
    Collision {
        /// Where along the segment from the previous waypoint, in (0, 1] (0 for waypoint 0).
        s: Real,
        /// What touches what.
        contact: Contact,
    },
}

impl PathCheck {
    /// True for [`PathCheck::Valid`].
    pub fn is_valid(&self) -> bool {
        matches!(self, PathCheck::Valid)
    }
}

impl PathFailure {
    /// The failure in words, with joint, link and obstacle names.
    pub fn describe(&self, robot: &Robot, scene: &Scene) -> String {
        let joint = |j: usize| robot.joints().get(j).map_or("?", |j| j.name.as_str());
        let what = match &self.kind {
            PathFailureKind::WrongLength { expected, got } => {
                format!("{got} values, expected {expected}")
            }
            PathFailureKind::NotFinite { joint: j } => format!("`{}` is not finite", joint(*j)),
            PathFailureKind::Limit { joint: j, value, lower, upper } => {
                format!("`{}` = {value} is outside [{lower}, {upper}]", joint(*j))
            }
            PathFailureKind::Jump { joint: j, delta, max } => {
                format!("`{}` jumps by {delta:.4}, more than {max}", joint(*j))
            }
            PathFailureKind::Collision { s, contact } => {
                format!("at s = {s:.3} of the segment: {}", contact.describe(robot, scene))
            }
        };
        format!("waypoint {}: {what}", self.index)
    }
}

/// Checks a joint path (one configuration per waypoint, radians and meters) in `scene`, with
/// an optional held object; see the module docs for the rules and their order.
pub fn check_joint_path(
    robot: &Robot,
    scene: &Scene,
    path: &[Vec<Real>],
    attached: Option<&Attached<'_>>,
    cfg: &PathCheckConfig,
) -> PathCheck {
    let mut ws = CollisionWorkspace::new(robot);
    let mut q = vec![0.0; robot.dof()];
    let fail =
        |index: usize, kind: PathFailureKind| PathCheck::Invalid(PathFailure { index, kind });
    for (index, waypoint) in path.iter().enumerate() {
        if waypoint.len() != robot.dof() {
            return fail(
                index,
                PathFailureKind::WrongLength { expected: robot.dof(), got: waypoint.len() },
            );
        }
        for (j, (value, joint)) in waypoint.iter().zip(robot.joints()).enumerate() {
            if !value.is_finite() {
                return fail(index, PathFailureKind::NotFinite { joint: j });
            }
            let tol = cfg.limit_tolerance;
            if *value < joint.lower - tol || *value > joint.upper + tol {
                return fail(
                    index,
                    PathFailureKind::Limit {
                        joint: j,
                        value: *value,
                        lower: joint.lower,
                        upper: joint.upper,
                    },
                );
            }
        }
        if index == 0 {
            if let Some(contact) =
                check_q(robot, scene, waypoint, attached, &cfg.collision, &mut ws)
            {
                return fail(0, PathFailureKind::Collision { s: 0.0, contact });
            }
            continue;
        }
        let prev = &path[index - 1];
        let mut largest: Real = 0.0;
        for (j, (a, b)) in waypoint.iter().zip(prev).enumerate() {
            let delta = a - b;
            if delta.abs() > cfg.max_joint_step {
                return fail(
                    index,
                    PathFailureKind::Jump { joint: j, delta, max: cfg.max_joint_step },
                );
            }
            largest = largest.max(delta.abs());
        }
        let steps = ((largest / cfg.resolution).ceil() as usize).max(1);
        for step in 1..=steps {
            let s = step as Real / steps as Real;
            for (v, (a, b)) in q.iter_mut().zip(prev.iter().zip(waypoint)) {
                *v = a + (b - a) * s;
            }
            if let Some(contact) = check_q(robot, scene, &q, attached, &cfg.collision, &mut ws) {
                return fail(index, PathFailureKind::Collision { s, contact });
            }
        }
    }
    PathCheck::Valid
}

#[cfg(test)]
mod tests;
