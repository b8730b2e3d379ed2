//! The layout of a scene file.

use serde::Deserialize;

use super::ShapeEntry;
use crate::math::Real;

/// A scene file: bounds, the robot's base, the speed constants, supports, obstacles, regions.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct SceneFile {
    pub(crate) schema: u32,
    pub(crate) name: String,
    #[serde(default)]
    pub(crate) description: String,
    pub(crate) workspace: WorkspaceFile,
    pub(crate) robot: RobotFile,
    pub(crate) speed: SpeedFile,
    #[serde(default)]
    pub(crate) supports: Vec<SupportFile>,
    #[serde(default)]
    pub(crate) obstacles: Vec<ShapeEntry>,
    #[serde(default)]
    pub(crate) regions: Vec<RegionFile>,
    #[serde(default)]
    pub(crate) crossings: Vec<CrossingFile>,
}

/// A named part of a support; bounds default to the support's rectangle.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RegionFile {
    pub(crate) name: String,
    pub(crate) support: String,
    pub(crate) min: Option<[Real; 2]>,
    pub(crate) max: Option<[Real; 2]>,
}

/// Two regions only the scene's structure joins.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct CrossingFile {
    pub(crate) between: [String; 2],
}

/// Bounds of the object frame's origin, world frame, meters.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct WorkspaceFile {
    pub(crate) min: [Real; 3],
    pub(crate) max: [Real; 3],
}

/// The robot's base pose.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RobotFile {
    pub(crate) base_xyz: [Real; 3],
    #[serde(default)]
    pub(crate) base_rpy: [Real; 3],
}

/// The constants of the speed S* of Eq. 11.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct SpeedFile {
    pub(crate) d_min: Real,
    pub(crate) d_max: Real,
    pub(crate) s_const: Real,
}

/// A support rectangle given by its pose and size.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct SupportFile {
    pub(crate) name: String,
    pub(crate) xyz: [Real; 3],
    #[serde(default)]
    pub(crate) rpy: [Real; 3],
    pub(crate) size: [Real; 2],
}
