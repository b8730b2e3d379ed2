//! Shape entries made solid: an entry of a file checked into a [`ShapeSpec`], and its convex
//! parts (parry shapes), for obstacles ([`crate::scene`]) and object parts ([`crate::object`]).

use std::path::{Path, PathBuf};

use parry3d_f64::bounding_volume::{Aabb, BoundingVolume};
use parry3d_f64::shape::SharedShape;

use crate::error::{Error, FieldErrorKind, MeshErrorKind, Result};
use crate::format::{MeshCollision, ShapeEntry, ShapeKind, check_finite, check_positive};
use crate::math::{Isometry3, Point3, Real, Translation3, UnitQuaternion, Vector3};
use crate::shape::Primitive;

/// A checked shape entry.
#[derive(Debug, Clone)]
pub(crate) enum ShapeSpec {
    Primitive(Primitive),
    /// An open-topped cylindrical shell along z (a mug's or a bowl's wall) with an optional bottom.
    Tube {
        radius: Real,
        inner_radius: Real,
        height: Real,
        bottom: Real,
        segments: u32,
    },
    /// A convex ellipsoid with full axis lengths `size`.
    Ellipsoid {
        size: Vector3<Real>,
    },
    Mesh {
        path: PathBuf,
        scale: Real,
        collision: MeshCollision,
    },
}

impl ShapeSpec {
    /// Checks `entry`'s values; `at` is its dotted path (`obstacles[2]`), `dir` resolves mesh
    /// paths, `source` names the file in errors.
    pub(crate) fn of_entry(
        entry: &ShapeEntry,
        source: &Path,
        at: &str,
        dir: &Path,
    ) -> Result<ShapeSpec> {
        check_finite(source, &format!("{at}.xyz"), &entry.xyz)?;
        check_finite(source, &format!("{at}.rpy"), &entry.rpy)?;
        let positive = |key: &str, v: Real| -> Result<Real> {
            check_positive(source, &format!("{at}.{key}"), &[v])?;
            Ok(v)
        };
        let positive_size = |size: &[Real; 3]| -> Result<Vector3<Real>> {
            check_positive(source, &format!("{at}.size"), size)?;
            Ok(Vector3::from(*size))
        };
        let res = match &entry.shape {
            ShapeKind::Box { size } => {
                ShapeSpec::Primitive(Primitive::Box { size: positive_size(size)? })
            }
            ShapeKind::Cylinder { radius, height } => ShapeSpec::Primitive(Primitive::Cylinder {
                radius: positive("radius", *radius)?,
                height: positive("height", *height)?,
            }),
            ShapeKind::Capsule { radius, height } => {
                let radius = positive("radius", *radius)?;
                let height = positive("height", *height)?;
                if height < 2.0 * radius {
                    return Err(Error::invalid(
                        source,
                        format!("{at}.height"),
                        height,
                        FieldErrorKind::CapsuleTooShort { min: 2.0 * radius },
                    ));
                }
                ShapeSpec::Primitive(Primitive::Capsule { radius, height })
            }
            ShapeKind::Sphere { radius } => {
                ShapeSpec::Primitive(Primitive::Sphere { radius: positive("radius", *radius)? })
            }
            ShapeKind::Ellipsoid { size } => ShapeSpec::Ellipsoid { size: positive_size(size)? },
            ShapeKind::Tube { radius, inner_radius, height, bottom, segments } => {
                let radius = positive("radius", *radius)?;
                let inner_radius = positive("inner_radius", *inner_radius)?;
                let height = positive("height", *height)?;
                let bottom = *bottom;
                check_finite(source, &format!("{at}.bottom"), &[bottom])?;
                if !(0.0..height).contains(&bottom) {
                    return Err(Error::invalid(
                        source,
                        format!("{at}.bottom"),
                        bottom,
                        FieldErrorKind::OutOfRange { range: "[0, height)" },
                    ));
                }
                if inner_radius >= radius {
                    return Err(Error::invalid(
                        source,
                        format!("{at}.inner_radius"),
                        inner_radius,
                        FieldErrorKind::NotBelow {
                            bound_field: "radius".to_string(),
                            bound: radius,
                        },
                    ));
                }
                if !(6..=64).contains(segments) {
                    return Err(Error::invalid(
                        source,
                        format!("{at}.segments"),
                        segments,
                        FieldErrorKind::OutOfRange { range: "6..=64" },
                    ));
                }
                ShapeSpec::Tube { radius, inner_radius, height, bottom, segments: *segments }
            }
            ShapeKind::Mesh { path, scale, collision } => {
                let scale = positive("scale", *scale)?;
                ShapeSpec::Mesh { path: dir.join(path), scale, collision: *collision }
            }
        };
        Ok(res)
    }

    /// The convex parts of this shape in its own frame, as `(frame_from_part, shape)`; `at`
    /// names the entry in errors.
    pub(crate) fn convex_parts(
        &self,
        source: &Path,
        at: &str,
    ) -> Result<Vec<(Isometry3<Real>, SharedShape)>> {
        let res = match self {
            ShapeSpec::Primitive(p) => vec![p.to_shared()],
            ShapeSpec::Ellipsoid { size } => vec![(Isometry3::identity(), ellipsoid_hull(size))],
            ShapeSpec::Tube { radius, inner_radius, height, bottom, segments } => {
                tube_parts(*radius, *inner_radius, *height, *bottom, *segments)
            }
            ShapeSpec::Mesh { path, scale, collision } => {
                let in_file = |err: Error| {
                    Error::invalid(
                        source,
                        format!("{at}.path"),
                        format!("\"{}\"", path.display()),
                        FieldErrorKind::MeshFile(Box::new(err)),
                    )
                };
                let mesh = crate::load::mesh(path).map_err(in_file)?.scaled(*scale);
                match collision {
                    MeshCollision::ConvexDecomposition => {
                        let compound =
                            SharedShape::convex_decomposition(&mesh.vertices, &mesh.indices);
                        compound.as_compound().map(|c| c.shapes().to_vec()).unwrap_or_default()
                    }
                    MeshCollision::ConvexHull => {
                        let hull = convex_hull_of(&mesh.vertices).ok_or_else(|| {
                            in_file(Error::Mesh {
                                path: path.clone(),
                                kind: MeshErrorKind::Degenerate,
                            })
                        })?;
                        vec![(Isometry3::identity(), hull)]
                    }
                }
            }
        };
        if res.is_empty() {
            return Err(Error::invalid(source, at, "(empty)", FieldErrorKind::EmptyShape));
        }
        Ok(res)
    }
}

/// The hull of 10 x 20 latitude-longitude points of the ellipsoid of full axis lengths `size`.
fn ellipsoid_hull(size: &Vector3<Real>) -> SharedShape {
    let half = size / 2.0;
    let mut points = Vec::new();
    let (n_lat, n_lon) = (10, 20);
    for i in 0..=n_lat {
        let theta = std::f64::consts::PI * i as Real / n_lat as Real;
        for j in 0..n_lon {
            let phi = std::f64::consts::TAU * j as Real / n_lon as Real;
            points.push(Point3::new(
                half.x * theta.sin() * phi.cos(),
                half.y * theta.sin() * phi.sin(),
                half.z * theta.cos(),
            ));
        }
    }
    SharedShape::convex_hull(&points).expect("an ellipsoid with positive axes has a hull")
}

/// A tube's wall as `segments` boxes around the axis, each spanning its arc's chord at the
/// outer radius so that neighbours overlap and leave no gap, and its bottom (a cylinder) when
/// `bottom > 0`.
fn tube_parts(
    radius: Real,
    inner_radius: Real,
    height: Real,
    bottom: Real,
    segments: u32,
) -> Vec<(Isometry3<Real>, SharedShape)> {
    let n = segments as Real;
    let half_angle = std::f64::consts::PI / n;
    let thickness = radius - inner_radius;
    let mid_r = (radius + inner_radius) / 2.0;
    let chord = 2.0 * radius * half_angle.tan();
    let mut parts = Vec::new();
    for k in 0..segments {
        let angle = 2.0 * half_angle * k as Real;
        let rot = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), angle);
        let center = rot * Vector3::new(mid_r, 0.0, 0.0);
        parts.push((
            Isometry3::from_parts(Translation3::from(center), rot),
            SharedShape::cuboid(thickness / 2.0, chord / 2.0, height / 2.0),
        ));
    }
    if bottom > 0.0 {
        let (iso, cyl) = Primitive::Cylinder { radius, height: bottom }.to_shared();
        let lift = Translation3::new(0.0, 0.0, -height / 2.0 + bottom / 2.0);
        parts.push((Isometry3::from_parts(lift, Default::default()) * iso, cyl));
    }
    parts
}

/// The convex hull of `points`, or `None` when they span no volume (flat, a line, a point).
pub(crate) fn convex_hull_of(points: &[Point3<Real>]) -> Option<SharedShape> {
    let aabb = Aabb::from_points(points.iter().copied());
    let scale = aabb.extents().max();
    if scale.is_nan() || scale <= 0.0 {
        return None;
    }
    let hull = SharedShape::convex_hull(points)?;
    let volume = hull.mass_properties(1.0).mass();
    (volume > 1e-9 * scale * scale * scale).then_some(hull)
}

/// The merged bounding box of convex parts.
pub(crate) fn compound_aabb(parts: &[(Isometry3<Real>, SharedShape)]) -> Aabb {
    let mut res = Aabb::new_invalid();
    for (iso, shape) in parts {
        res.merge(&shape.compute_aabb(iso));
    }
    res
}
