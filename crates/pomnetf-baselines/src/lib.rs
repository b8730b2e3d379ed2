#![doc = include_str!("../README.md")]
#![warn(missing_docs)]
#![allow(
    clippy::result_large_err,
    reason = "the Planner trait returns pomnetf_plan::Error unboxed; its constructors do the same"
)]

mod halves;
pub mod jist;
mod jist_arm;
mod navigation;
mod nn;
pub mod rrt_connect;
mod shortcut;
mod space;

pub use jist::{Jist, JistConfig, JistPath};
pub use jist_arm::{JistArm, JistArmConfig};
pub use navigation::{NavigationConfig, NavigationFunction};
pub use nn::PoseTree;
pub use rrt_connect::{RrtConnect, RrtConnectConfig, RrtPath, RrtStop};
pub use shortcut::shortcut_path;
pub use space::ObjectSpace;
