//! Primitive shapes shared by obstacles and object parts, and their parry collision shapes.
//!
//! Cylinders and capsules have their axis along the local z axis (parry's own are along y; the
//! correction lives in [`Primitive::to_shared`] only).

use parry3d_f64::shape::{Shape, SharedShape};

use crate::math::{Isometry3, Real, UnitQuaternion, Vector3};

/// A convex primitive in its own frame, centered at the origin.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Primitive {
    /// A box with full side lengths `size` (meters) along x, y, z.
    Box {
        /// Full side lengths, meters.
        size: Vector3<Real>,
    },
    /// A cylinder along z: `radius` and full `height`, meters.
    Cylinder {
        /// Radius, meters.
        radius: Real,
        /// Full height along z, meters.
        height: Real,
    },
    /// A capsule along z: `radius` and full `height` tip to tip (at least 2 radius), meters.
    Capsule {
        /// Radius, meters.
        radius: Real,
        /// Full length along z including both caps, meters.
        height: Real,
    },
    /// A sphere of `radius` meters.
    Sphere {
        /// Radius, meters.
        radius: Real,
    },
}

impl Primitive {
    /// The kind's name as written in TOML.
    pub fn kind(&self) -> &'static str {
        match self {
            Primitive::Box { .. } => "box",
            Primitive::Cylinder { .. } => "cylinder",
            Primitive::Capsule { .. } => "capsule",
            Primitive::Sphere { .. } => "sphere",
        }
    }

    /// Half extents of the primitive's own bounding box, meters.
    pub fn half_extents(&self) -> Vector3<Real> {
        match *self {
            Primitive::Box { size } => size / 2.0,
            Primitive::Cylinder { radius, height } | Primitive::Capsule { radius, height } => {
                Vector3::new(radius, radius, height / 2.0)
            }
            Primitive::Sphere { radius } => Vector3::repeat(radius),
        }
    }

    /// The parry shape and the transform `frame_from_parry` that puts parry's axis convention
    /// onto ours (identity except for cylinders).
    pub fn to_shared(&self) -> (Isometry3<Real>, SharedShape) {
        match *self {
            Primitive::Box { size } => (
                Isometry3::identity(),
                SharedShape::cuboid(size.x / 2.0, size.y / 2.0, size.z / 2.0),
            ),
            Primitive::Cylinder { radius, height } => {
                let y_to_z = UnitQuaternion::from_axis_angle(
                    &Vector3::x_axis(),
                    std::f64::consts::FRAC_PI_2,
                );
                (
                    Isometry3::from_parts(Default::default(), y_to_z),
                    SharedShape::cylinder(height / 2.0, radius),
                )
            }
            Primitive::Capsule { radius, height } => (
                Isometry3::identity(),
                SharedShape::capsule_z((height / 2.0 - radius).max(0.0), radius),
            ),
            Primitive::Sphere { radius } => (Isometry3::identity(), SharedShape::ball(radius)),
        }
    }

    /// The dimensions as `(name, value)` pairs, meters, for reports.
    pub fn dimensions(&self) -> Vec<(&'static str, Vec<Real>)> {
        match *self {
            Primitive::Box { size } => vec![("size", vec![size.x, size.y, size.z])],
            Primitive::Cylinder { radius, height } | Primitive::Capsule { radius, height } => {
                vec![("radius", vec![radius]), ("height", vec![height])]
            }
            Primitive::Sphere { radius } => vec![("radius", vec![radius])],
        }
    }
}

/// The farthest reach of one shape at `iso` along `dir` (unit), meters: its exact support
/// function for convex shapes and compounds of them, its bounding box's otherwise.
pub(crate) fn shape_support(iso: &Isometry3<Real>, shape: &dyn Shape, dir: &Vector3<Real>) -> Real {
    if let Some(map) = shape.as_support_map() {
        let local = iso.inverse_transform_vector(dir);
        return dir.dot(&(iso * map.local_support_point(&local)).coords);
    }
    if let Some(compound) = shape.as_compound() {
        return compound
            .shapes()
            .iter()
            .map(|(sub, part)| shape_support(&(iso * sub), part.as_ref(), dir))
            .fold(Real::MIN, Real::max);
    }
    let aabb = shape.compute_aabb(iso);
    (0..8)
        .map(|k| {
            let corner =
                Vector3::from_fn(|i, _| if k >> i & 1 == 1 { aabb.maxs[i] } else { aabb.mins[i] });
            dir.dot(&corner)
        })
        .fold(Real::MIN, Real::max)
}

/// The farthest reach of convex parts `(frame_from_part, shape)` along `dir` (unit), meters:
/// the exact support function of their union.
pub(crate) fn support_value(parts: &[(Isometry3<Real>, SharedShape)], dir: &Vector3<Real>) -> Real {
    parts
        .iter()
        .map(|(iso, shape)| shape_support(iso, shape.as_ref(), dir))
        .fold(Real::MIN, Real::max)
}
