//! The reachability indicator IK_r of Eq. 11, as a trait so that geometry does not depend on
//! kinematics (which implements it with a voxel map over the workspace).

use crate::math::Real;
use crate::pose::Pose;

/// IK_r(p): 1 where the robot's hand can hold the object's center at pose p, 0 where it cannot.
/// Values in between are allowed for smooth maps.
pub trait Reachability: Sync {
    /// IK_r of each pose into `out` (same length).
    fn reachability_batch(&self, poses: &[Pose], out: &mut [Real]);

    /// A short text naming this map and everything its values depend on (robot, scene,
    /// settings). Datasets record it, so a cached dataset made with another map is rebuilt.
    fn identity(&self) -> String;

    /// IK_r of one pose.
    fn reachability(&self, pose: &Pose) -> Real {
        let mut out = [0.0];
        self.reachability_batch(std::slice::from_ref(pose), &mut out);
        out[0]
    }
}

/// Every pose is reachable: IK_r = 1 (for scenes without a robot, and for tests).
#[derive(Debug, Clone, Copy, Default)]
pub struct AlwaysReachable;

impl Reachability for AlwaysReachable {
    fn reachability_batch(&self, poses: &[Pose], out: &mut [Real]) {
        assert_eq!(poses.len(), out.len(), "one output per pose");
        out.fill(1.0);
    }

    fn identity(&self) -> String {
        ALWAYS_REACHABLE.to_string()
    }
}

/// [`AlwaysReachable::identity`]; also what datasets written before reachability was recorded
/// were made with.
pub const ALWAYS_REACHABLE: &str = "always";
