//! Object poses in R^6 and the one definition of pose difference, interpolation and distance.
//!
//! A [`Pose`] is (x, y, z, roll, pitch, yaw) of the object frame in the world frame, with
//! R = Rz(yaw) Ry(pitch) Rx(roll) (the URDF/ROS rpy convention).
//! Every difference between poses uses the shortest angular difference ([`Pose::delta`]);
//! every interpolation is [`Pose::interpolate`] (slerp of the rotation, linear in position).

use crate::math::{Isometry3, Real, Rotation3, Translation3, UnitQuaternion, Vector3, wrap_angle};

/// Number of pose coordinates.
pub const POSE_DIM: usize = 6;

/// Pose of an object frame in the world frame: position in meters, roll-pitch-yaw in radians.
///
/// Fields are plain coordinates without an invariant; [`Pose::new`] and [`Pose::wrapped`] wrap the
/// angles to (-pi, pi].
///
/// In JSON and TOML a pose is the array `[x, y, z, roll, pitch, yaw]`; reading wraps the angles.
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize, serde::Deserialize)]
#[serde(from = "[Real; POSE_DIM]", into = "[Real; POSE_DIM]")]
pub struct Pose {
    /// Position x of the object frame, meters, world frame.
    pub x: Real,
    /// Position y, meters, world frame.
    pub y: Real,
    /// Position z, meters, world frame.
    pub z: Real,
    /// Rotation about the world x axis applied first, radians.
    pub roll: Real,
    /// Rotation about the world y axis applied second, radians.
    pub pitch: Real,
    /// Rotation about the world z axis applied last, radians.
    pub yaw: Real,
}

impl Pose {
    /// A pose with its angles wrapped to (-pi, pi].
    pub fn new(x: Real, y: Real, z: Real, roll: Real, pitch: Real, yaw: Real) -> Pose {
        Pose { x, y, z, roll, pitch, yaw }.wrapped()
    }

    /// A pose from `[x, y, z, roll, pitch, yaw]`, angles wrapped.
    pub fn from_array(a: [Real; POSE_DIM]) -> Pose {
        Pose::new(a[0], a[1], a[2], a[3], a[4], a[5])
    }

    /// `[x, y, z, roll, pitch, yaw]`.
    pub fn to_array(&self) -> [Real; POSE_DIM] {
        [self.x, self.y, self.z, self.roll, self.pitch, self.yaw]
    }

    /// The same pose with its angles wrapped to (-pi, pi].
    pub fn wrapped(self) -> Pose {
        Pose {
            roll: wrap_angle(self.roll),
            pitch: wrap_angle(self.pitch),
            yaw: wrap_angle(self.yaw),
            ..self
        }
    }

    /// True when every coordinate is finite.
    pub fn is_finite(&self) -> bool {
        self.to_array().iter().all(|v| v.is_finite())
    }

    /// The position as a vector, meters.
    pub fn position(&self) -> Vector3<Real> {
        Vector3::new(self.x, self.y, self.z)
    }

    /// The rotation R = Rz(yaw) Ry(pitch) Rx(roll).
    pub fn rotation(&self) -> UnitQuaternion<Real> {
        UnitQuaternion::from_euler_angles(self.roll, self.pitch, self.yaw)
    }

    /// `world_from_obj` as an isometry.
    pub fn to_isometry(&self) -> Isometry3<Real> {
        Isometry3::from_parts(Translation3::from(self.position()), self.rotation())
    }

    /// The pose of an isometry; angles in (-pi, pi], pitch in [-pi/2, pi/2].
    pub fn from_isometry(iso: &Isometry3<Real>) -> Pose {
        let t = iso.translation.vector;
        let (roll, pitch, yaw) = iso.rotation.euler_angles();
        Pose::new(t.x, t.y, t.z, roll, pitch, yaw)
    }

    /// The pose of a position and a rotation matrix.
    pub fn from_parts(position: Vector3<Real>, rotation: &Rotation3<Real>) -> Pose {
        let (roll, pitch, yaw) = rotation.euler_angles();
        Pose::new(position.x, position.y, position.z, roll, pitch, yaw)
    }

    /// Coordinate difference `to - self` with each angle difference wrapped to (-pi, pi].
    pub fn delta(&self, to: &Pose) -> [Real; POSE_DIM] {
        [
            to.x - self.x,
            to.y - self.y,
            to.z - self.z,
            wrap_angle(to.roll - self.roll),
            wrap_angle(to.pitch - self.pitch),
            wrap_angle(to.yaw - self.yaw),
        ]
    }

    /// This pose moved by a coordinate step, angles wrapped.
    pub fn offset(&self, step: &[Real; POSE_DIM]) -> Pose {
        let a = self.to_array();
        Pose::from_array(std::array::from_fn(|i| a[i] + step[i]))
    }

    /// Geodesic rotation angle between the two orientations, radians in [0, pi].
    pub fn rotation_angle(&self, to: &Pose) -> Real {
        self.rotation().angle_to(&to.rotation())
    }

    /// Translation distance between the two positions, meters.
    pub fn translation_distance(&self, to: &Pose) -> Real {
        (to.position() - self.position()).norm()
    }

    /// The pose at `s` in [0, 1] between `self` (s = 0) and `to` (s = 1): position linear,
    /// rotation by slerp along the shortest arc. This is the one interpolation of the project.
    pub fn interpolate(&self, to: &Pose, s: Real) -> Pose {
        let position = self.position().lerp(&to.position(), s);
        let q0 = self.rotation();
        let q1 = to.rotation();
        // Slerp is undefined for antipodal rotations (angle pi); fall back to nlerp there.
        let q = q0.try_slerp(&q1, s, 1e-9).unwrap_or_else(|| q0.nlerp(&q1, s));
        let (roll, pitch, yaw) = q.euler_angles();
        Pose::new(position.x, position.y, position.z, roll, pitch, yaw)
    }
}

impl From<[Real; POSE_DIM]> for Pose {
    fn from(a: [Real; POSE_DIM]) -> Pose {
        Pose::from_array(a)
    }
}

impl From<Pose> for [Real; POSE_DIM] {
    fn from(p: Pose) -> [Real; POSE_DIM] {
        p.to_array()
    }
}

/// A weighted distance over poses: `sqrt(|dxyz|^2 + w^2 |d_rpy|^2)` on the wrapped coordinate
/// difference, so it is the Euclidean norm in the coordinates the field and the flow use.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PoseMetric {
    /// Meters per radian of angle difference. Default: 0.1 m/rad (a full turn of a
    /// 20 cm object sweeps about that much per radian at its rim).
    pub rot_weight: Real,
}

impl Default for PoseMetric {
    fn default() -> PoseMetric {
        PoseMetric { rot_weight: 0.1 }
    }
}

impl PoseMetric {
    /// The weighted distance between two poses, meters.
    pub fn distance(&self, a: &Pose, b: &Pose) -> Real {
        // Measured from the lexicographically smaller pose, so that the rounding of the wrapped
        // differences is the same both ways and the distance is exactly symmetric.
        let (a, b) = if a.to_array() <= b.to_array() { (a, b) } else { (b, a) };
        let d = a.delta(b);
        let w2 = self.rot_weight * self.rot_weight;
        (d[0] * d[0] + d[1] * d[1] + d[2] * d[2] + w2 * (d[3] * d[3] + d[4] * d[4] + d[5] * d[5]))
            .sqrt()
    }

    /// The norm dual to this metric of a gradient in pose coordinates:
    /// `sqrt(|g_xyz|^2 + |g_rpy|^2 / w^2)`. For T = D / s it is 1 / s.
    pub fn dual_norm(&self, grad: &[Real; POSE_DIM]) -> Real {
        let iw2 = 1.0 / (self.rot_weight * self.rot_weight);
        (grad[0] * grad[0]
            + grad[1] * grad[1]
            + grad[2] * grad[2]
            + iw2 * (grad[3] * grad[3] + grad[4] * grad[4] + grad[5] * grad[5]))
            .sqrt()
    }

    /// Number of interpolation steps needed so that consecutive poses between `a` and `b` are at
    /// most `max_translation` meters and `max_angle` radians (geodesic) apart.
    pub fn steps_between(a: &Pose, b: &Pose, max_translation: Real, max_angle: Real) -> usize {
        let n_t = (a.translation_distance(b) / max_translation).ceil();
        let n_r = (a.rotation_angle(b) / max_angle).ceil();
        (n_t.max(n_r) as usize).max(1)
    }
}

#[cfg(test)]
mod tests;
