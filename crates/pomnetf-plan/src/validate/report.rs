//! Records of what the validator found: the kinematics' path failures and contacts as the plan's failure types name them.

use pomnetf_geometry::Scene;
use pomnetf_kinematics::path::{PathFailure, PathFailureKind};
use pomnetf_kinematics::{Contact, Robot};

use crate::failure::ArmFailure;
use crate::failure::ContactRecord;

/// The serializable form of a joint path failure: its waypoint and what is wrong.
pub(crate) fn arm_failure(robot: &Robot, scene: &Scene, f: &PathFailure) -> (usize, ArmFailure) {
    let joint =
        |j: usize| robot.joints().get(j).map_or_else(|| format!("#{j}"), |j| j.name.clone());
    let failure = match &f.kind {
        PathFailureKind::WrongLength { expected, got } => {
            ArmFailure::WrongLength { expected: *expected, got: *got }
        }
        PathFailureKind::NotFinite { joint: j } => ArmFailure::NonFinite { joint: joint(*j) },
        PathFailureKind::Limit { joint: j, value, lower, upper } => {
            ArmFailure::Limit { joint: joint(*j), value: *value, lower: *lower, upper: *upper }
        }
        PathFailureKind::Jump { joint: j, delta, max } => {
            ArmFailure::Jump { joint: joint(*j), delta: *delta, max: *max }
        }
        PathFailureKind::Collision { s, contact } => {
            ArmFailure::Collision { s: *s, contact: contact_record(robot, scene, contact) }
        }
    };
    (f.index, failure)
}

/// A contact by names.
pub(crate) fn contact_record(robot: &Robot, scene: &Scene, contact: &Contact) -> ContactRecord {
    let link = |k: usize| robot.frames().get(k).map_or_else(|| format!("#{k}"), |f| f.name.clone());
    let obstacle =
        |o: usize| scene.obstacles().get(o).map_or_else(|| format!("#{o}"), |o| o.name.clone());
    match *contact {
        Contact::LinkObstacle { link: l, obstacle: o } => {
            ContactRecord::LinkObstacle { link: link(l), obstacle: obstacle(o) }
        }
        Contact::SelfCollision { a, b } => ContactRecord::SelfCollision { a: link(a), b: link(b) },
        Contact::AttachedObstacle { obstacle: o } => {
            ContactRecord::ObjectObstacle { obstacle: obstacle(o) }
        }
        Contact::AttachedLink { link: l } => ContactRecord::ObjectLink { link: link(l) },
    }
}
