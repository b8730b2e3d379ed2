#![doc = include_str!("../README.md")]
#![warn(missing_docs)]
//! # Layout
//!
//! The files build on each other bottom-up; a file uses only the ones above it:
//!
//! 1. `error`: the crate's [`Error`].
//! 2. `model` (private; its types are re-exported by [`robot`]): frames, joints, link shapes,
//!    and the one pass over the frames that forward kinematics is.
//! 3. `touch` (private): the shape-against-shape test and the self-collision pair rule.
//! 4. [`robot`]: the [`Robot`] (the model with its chain, digest and self-collision pairs).
//! 5. [`urdf`]: building a robot from a URDF file.
//! 6. [`fk`]: forward kinematics and the Jacobian.
//! 7. [`collision`]: the robot against a scene and itself; [`ik`]: inverse kinematics.
//! 8. [`path`]: checking a joint path; [`reach`]: the reachability map and its cache file.
//! 9. [`grasp`]: grasp sampling and the grasp cache (on the geometry layer alone).

pub mod collision;
pub mod error;
pub mod fk;
pub mod grasp;
pub mod ik;
mod model;
pub mod path;
pub mod reach;
pub mod robot;
mod touch;
pub mod urdf;

pub use collision::{Attached, CollisionConfig, Contact, ToolBody};
pub use error::{
    Error, GeometryProblem, HeldJointErrorKind, JointProblem, MeshProblem, Result, UrdfErrorKind,
    ValueErrorKind,
};
pub use fk::{fk_into, jacobian_into, tool_pose};
pub use grasp::{Grasp, GraspConfig, Gripper};
pub use ik::{IkConfig, IkOutcome, Residual};
pub use path::{PathCheck, PathCheckConfig, check_joint_path};
pub use reach::{ReachConfig, ReachMap};
pub use robot::{Joint, JointKind, Robot};
pub use urdf::LoadOptions;
