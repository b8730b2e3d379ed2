#![doc = include_str!("../README.md")]
#![warn(missing_docs)]

pub mod flow;
pub mod validate;

pub use flow::{FlowConfig, FlowPath, FlowStop, object_path};
pub use validate::{ObjectPathFailure, ObjectPathStats, ValidationConfig, check_object_path};
