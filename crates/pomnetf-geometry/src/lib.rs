#![doc = include_str!("../README.md")]
#![warn(missing_docs)]

pub mod cache;
pub mod check;
pub mod dataset;
pub mod distance;
pub mod error;
mod field;
mod format;
pub mod load;
pub mod math;
pub mod object;
mod parts;
pub mod placement;
mod pose;
pub mod progress;
mod reach;
pub mod sample;
pub mod scene;
mod shape;
pub mod speed;

/// parry3d (f64), whose shapes and boxes appear in this crate's API.
pub use parry3d_f64 as parry;

pub use error::{DatasetErrorKind, Error, FieldErrorKind, MeshErrorKind, NoRestKind, Result};
pub use field::{ConstantSpeedField, TimeField, TimeSample};
pub use math::Real;
pub use object::{CollisionModel, Object, Split};
pub use placement::{NotARest, Placement, RestConfig, RestingFace, Rests};
pub use pose::{POSE_DIM, Pose, PoseMetric};
pub use reach::{ALWAYS_REACHABLE, AlwaysReachable, Reachability};
pub use scene::{Obstacle, ObstacleKind, Region, Scene, SpeedConstants, Support};
pub use shape::Primitive;
pub use speed::SpeedSample;
