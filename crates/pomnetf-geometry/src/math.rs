//! The scalar type and the linear-algebra types used across geometry and kinematics.
//!
//! Everything in `pomnetf-geometry` and `pomnetf-kinematics` is `f64`; the field converts to `f32`
//! tensors in one place of its own.

pub use nalgebra::{Isometry3, Point3, Rotation3, Translation3, UnitQuaternion, Vector3};

/// The scalar of geometry and kinematics: meters, radians, seconds.
pub type Real = f64;

/// Wraps an angle to (-pi, pi].
#[inline]
pub fn wrap_angle(angle: Real) -> Real {
    use std::f64::consts::{PI, TAU};
    let mut res = angle.rem_euclid(TAU);
    if res > PI {
        res -= TAU;
    }
    // rem_euclid can round to TAU exactly for tiny negative inputs.
    if res <= -PI {
        res += TAU;
    }
    res
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    #[test]
    fn wrap_angle_range() {
        for &(a, want) in &[
            (0.0, 0.0),
            (PI, PI),
            (-PI, PI),
            (3.0 * PI, PI),
            (PI + 0.1, -PI + 0.1),
            (-PI - 0.1, PI - 0.1),
            (1e-18, 1e-18),
            (-1e-18, -1e-18),
        ] {
            let got = wrap_angle(a);
            assert!((got - want).abs() < 1e-12, "wrap({a}) = {got}, want {want}");
            assert!(got > -PI && got <= PI);
        }
    }
}
