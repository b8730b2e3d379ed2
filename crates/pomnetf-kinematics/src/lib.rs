#![doc = include_str!("../README.md")]
#![warn(missing_docs)]

pub mod collision;
pub mod error;
pub mod fk;
pub mod grasp;
pub mod ik;
pub mod path;
pub mod reach;
pub mod robot;
pub mod urdf;

pub use collision::{Attached, CollisionConfig, Contact, ToolBody};
pub use error::{Error, Result, UrdfErrorKind};
pub use fk::{fk_into, jacobian_into, tool_pose};
pub use grasp::{Grasp, GraspConfig, Gripper};
pub use ik::{IkConfig, IkOutcome, Residual};
pub use path::{PathCheck, PathCheckConfig, check_joint_path};
pub use reach::{ReachConfig, ReachMap};
pub use robot::{Joint, JointKind, Robot};
pub use urdf::LoadOptions;
