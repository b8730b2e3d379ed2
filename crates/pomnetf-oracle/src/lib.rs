#![doc = include_str!("../README.md")]
#![warn(missing_docs)]

mod check;
mod collide;
pub mod error;
pub mod panda;
mod plan_json;
mod rest;
mod robot;

pub use check::{At, Kind, OracleConfig, Place, Report, Violation, check_plan, check_plan_report};
pub use error::{Error, MeshErrorKind, Result};
pub use rest::{center_of_mass, check_rest};
pub use robot::{JointLimits, OracleRobot, srdf_disabled_pairs};

#[cfg(test)]
mod tests;
