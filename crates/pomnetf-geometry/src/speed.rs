//! The ground-truth speed S*(p) of Eq. 11:
//! `S*(p) = s_const / d_max * clip(d(X_p, X_obs) * IK_r(p), d_min, d_max)`.
//!
//! - [`speed_batch`]: the base case, clearance, reachability and speed per pose.
//! - [`speed`]: one pose.
//!
//! A pose whose object origin lies outside the scene's workspace bounds counts as unreachable
//! (IK_r = 0), since the reachability map is defined over the workspace only.

use crate::distance::distance_batch;
use crate::math::Real;
use crate::object::Object;
use crate::pose::Pose;
use crate::reach::Reachability;
use crate::scene::Scene;

/// Clearance, reachability and speed at one pose.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct SpeedSample {
    /// Signed clearance d(X_p, X_obs), meters (negative when penetrating).
    pub distance: Real,
    /// IK_r(p) in [0, 1].
    pub reach: Real,
    /// S*(p).
    pub speed: Real,
}

impl SpeedSample {
    /// True when the pose is free of obstacles and reachable.
    pub fn is_valid(&self) -> bool {
        self.distance > 0.0 && self.reach > 0.0
    }
}

/// S* at each pose of `poses` into `out` (same length). `scratch` holds one value per pose and
/// is overwritten; pass the same buffer across calls to avoid allocation.
pub fn speed_batch(
    scene: &Scene,
    object: &Object,
    reach: &(impl Reachability + ?Sized),
    poses: &[Pose],
    out: &mut [SpeedSample],
    scratch: &mut Vec<Real>,
) {
    assert_eq!(poses.len(), out.len(), "one output per pose");
    scratch.resize(poses.len(), 0.0);
    distance_batch(scene, object, poses, scratch);
    for (o, d) in out.iter_mut().zip(scratch.iter()) {
        o.distance = *d;
    }
    reach.reachability_batch(poses, scratch);
    let constants = scene.speed;
    for ((o, r), pose) in out.iter_mut().zip(scratch.iter()).zip(poses) {
        o.reach = if scene.in_workspace(pose) { *r } else { 0.0 };
        // An unreachable pose has no clearance (and infinity times zero must not make NaN).
        let clearance = if o.reach > 0.0 { o.distance * o.reach } else { 0.0 };
        o.speed = constants.speed_of_clearance(clearance);
    }
}

/// S* at one pose.
pub fn speed(
    scene: &Scene,
    object: &Object,
    reach: &(impl Reachability + ?Sized),
    pose: &Pose,
) -> SpeedSample {
    let mut out = [SpeedSample::default()];
    let mut scratch = Vec::with_capacity(1);
    speed_batch(scene, object, reach, std::slice::from_ref(pose), &mut out, &mut scratch);
    out[0]
}
