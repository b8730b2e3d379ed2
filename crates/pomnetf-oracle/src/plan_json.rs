//! The oracle's reading of `plan.json` (docs/formats.md): only the fields it checks, in its
//! own structs; every other field is ignored.

use nalgebra::{Isometry3, Translation3};
use serde::Deserialize;

use crate::robot::rpy_rotation;

/// A pose as `plan.json` writes it: `[x, y, z, roll, pitch, yaw]` (m, rad).
pub(crate) type PoseArray = [f64; 6];

#[derive(Debug, Clone, Deserialize)]
pub(crate) struct PlanJson {
    pub(crate) joint_names: Vec<String>,
    pub(crate) world_from_base: PoseArray,
    pub(crate) start: PoseArray,
    pub(crate) goal: PoseArray,
    pub(crate) segments: Vec<SegmentJson>,
    #[serde(default)]
    pub(crate) regrasps: Vec<RegraspJson>,
}

#[derive(Debug, Clone, Deserialize)]
pub(crate) struct SegmentJson {
    pub(crate) grasp: GraspJson,
    pub(crate) object_path: Vec<PoseArray>,
    pub(crate) joint_path: Vec<Vec<f64>>,
}

#[derive(Debug, Clone, Deserialize)]
pub(crate) struct GraspJson {
    pub(crate) obj_from_grasp: PoseArray,
    pub(crate) width: f64,
    pub(crate) opening: f64,
}

#[derive(Debug, Clone, Deserialize)]
pub(crate) struct RegraspJson {
    pub(crate) pose: PoseArray,
    pub(crate) before: usize,
    pub(crate) after: usize,
    pub(crate) transit: Vec<Vec<f64>>,
    /// The hand's opening along the transit, m, where the plan states one.
    #[serde(default)]
    pub(crate) opening: Option<f64>,
}

/// The isometry of a pose array, R = Rz(yaw) Ry(pitch) Rx(roll).
pub(crate) fn isometry(p: &PoseArray) -> Isometry3<f64> {
    Isometry3::from_parts(Translation3::new(p[0], p[1], p[2]), rpy_rotation(p[3], p[4], p[5]))
}
