#![doc = include_str!("../README.md")]
#![warn(missing_docs)]
#![allow(
    clippy::result_large_err,
    reason = "the Planner trait returns pomnetf_plan::Error unboxed; its constructors do the same"
)]

mod halves;
pub mod jist;
pub mod jist_arm;
pub mod navigation;

pub mod nn;
pub mod rrt_connect;
pub mod space;

pub use jist::{Jist, JistConfig, JistPath};
pub use jist_arm::{JistArm, JistArmConfig};
pub use navigation::{NavigationConfig, NavigationFunction};
pub use nn::PoseTree;
pub use rrt_connect::{RrtConnect, RrtConnectConfig, RrtPath, RrtStop};
pub use space::ObjectSpace;
