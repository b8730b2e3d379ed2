//! The collision shapes of a link: URDF primitives, and meshes made solid by their convex hull
//! (the mesh file found from its filename: a path, `file://` or `package://`).

use std::path::{Path, PathBuf};

use parry3d_f64::shape::SharedShape;
use pomnetf_geometry::Primitive;
use pomnetf_geometry::math::{Point3, Real, Vector3};

use super::{Ctx, link_element, pose_of};
use crate::error::{GeometryProblem, MeshProblem, Result, UrdfErrorKind};
use crate::robot::{LinkShape, ShapeSource};

/// The collision shapes of a link.
pub(super) fn link_shapes(ctx: &Ctx<'_>, link: &urdf_rs::Link) -> Result<Vec<LinkShape>> {
    let mut res = Vec::with_capacity(link.collision.len());
    for (index, collision) in link.collision.iter().enumerate() {
        let element = link_element(&link.name);
        let invalid = |problem: GeometryProblem| {
            ctx.err(&element, UrdfErrorKind::InvalidGeometry { index, problem })
        };
        let origin =
            pose_of(&collision.origin).ok_or_else(|| invalid(GeometryProblem::NonFiniteOrigin))?;
        let positive = |field: &'static str, value: Real| -> Result<Real> {
            if value.is_finite() && value > 0.0 {
                Ok(value)
            } else {
                Err(invalid(GeometryProblem::NotPositive { field, value }))
            }
        };
        let primitive = match &collision.geometry {
            urdf_rs::Geometry::Box { size } => {
                let [sx, sy, sz] = size.0;
                Some(Primitive::Box {
                    size: Vector3::new(
                        positive("size[0]", sx)?,
                        positive("size[1]", sy)?,
                        positive("size[2]", sz)?,
                    ),
                })
            }
            urdf_rs::Geometry::Cylinder { radius, length } => Some(Primitive::Cylinder {
                radius: positive("radius", *radius)?,
                height: positive("length", *length)?,
            }),
            urdf_rs::Geometry::Capsule { radius, length } => {
                // `length` is the cylindrical part between the caps' centers (as in SDF).
                let radius = positive("radius", *radius)?;
                if !(length.is_finite() && *length >= 0.0) {
                    let problem = GeometryProblem::Negative { field: "length", value: *length };
                    return Err(invalid(problem));
                }
                Some(Primitive::Capsule { radius, height: length + 2.0 * radius })
            }
            urdf_rs::Geometry::Sphere { radius } => {
                Some(Primitive::Sphere { radius: positive("radius", *radius)? })
            }
            urdf_rs::Geometry::Mesh { .. } => None,
        };
        if let Some(primitive) = primitive {
            let (frame_from_parry, shape) = primitive.to_shared();
            res.push(LinkShape {
                link_from_shape: origin * frame_from_parry,
                shape,
                source: ShapeSource::Primitive(primitive),
            });
            continue;
        }
        let urdf_rs::Geometry::Mesh { filename, scale } = &collision.geometry else {
            unreachable!("every other geometry is a primitive");
        };
        let scale = scale.map_or([1.0; 3], |s| s.0);
        if !scale.iter().all(|s| s.is_finite() && *s != 0.0) {
            return Err(invalid(GeometryProblem::BadScale { scale }));
        }
        let mesh_err = |problem: MeshProblem| {
            ctx.err(&element, UrdfErrorKind::Mesh { filename: filename.clone(), problem })
        };
        let path = resolve_mesh(filename, ctx.dir, &ctx.opts.package_paths)
            .map_err(|e| mesh_err(MeshProblem::NotFound(e)))?;
        let mesh = pomnetf_geometry::load::mesh(&path)
            .map_err(|e| mesh_err(MeshProblem::Unreadable(e.to_string())))?;
        let points: Vec<Point3<Real>> = mesh
            .vertices
            .iter()
            .map(|v| Point3::new(v.x * scale[0], v.y * scale[1], v.z * scale[2]))
            .collect();
        let shape = SharedShape::convex_hull(&points)
            .ok_or_else(|| mesh_err(MeshProblem::Flat { path: path.clone() }))?;
        let hull_vertices = shape.as_convex_polyhedron().map_or(0, |p| p.points().len());
        res.push(LinkShape {
            link_from_shape: origin,
            shape,
            source: ShapeSource::MeshHull { path, scale, hull_vertices },
        });
    }
    Ok(res)
}

/// The file a URDF mesh filename points to, or why none was found.
pub fn resolve_mesh(
    filename: &str,
    urdf_dir: &Path,
    package_paths: &[(String, PathBuf)],
) -> std::result::Result<PathBuf, String> {
    let existing = |p: PathBuf| -> std::result::Result<PathBuf, String> {
        if p.is_file() { Ok(p) } else { Err(format!("{}: file not found", p.display())) }
    };
    if let Some(rest) = filename.strip_prefix("package://") {
        let (package, relative) = rest.split_once('/').unwrap_or((rest, ""));
        let mut tried = Vec::new();
        for dir in package_dirs(package, package_paths) {
            let candidate = dir.join(relative);
            if candidate.is_file() {
                return Ok(candidate);
            }
            tried.push(candidate.display().to_string());
        }
        return Err(if tried.is_empty() {
            format!(
                "package `{package}` not found: give its folder with --package-path {package}=DIR \
                 (or LoadOptions::package_paths), or list its parent in ROS_PACKAGE_PATH"
            )
        } else {
            format!("file not found in package `{package}` (tried {})", tried.join(", "))
        });
    }
    if let Some(rest) = filename.strip_prefix("file://") {
        let path = Path::new(rest);
        return existing(if path.is_absolute() { path.to_path_buf() } else { urdf_dir.join(path) });
    }
    if filename.contains("://") {
        return Err("unsupported URI scheme: expected a path, file:// or package://".into());
    }
    let path = Path::new(filename);
    existing(if path.is_absolute() { path.to_path_buf() } else { urdf_dir.join(path) })
}

/// Candidate folders of a ROS package, in search order: the explicit paths, then
/// `ROS_PACKAGE_PATH` (each entry that is the package, holds it, or holds a folder holding it),
/// then `AMENT_PREFIX_PATH` (`PREFIX/share/NAME`).
fn package_dirs(package: &str, package_paths: &[(String, PathBuf)]) -> Vec<PathBuf> {
    let mut res: Vec<PathBuf> =
        package_paths.iter().filter(|(n, _)| n == package).map(|(_, d)| d.clone()).collect();
    if let Some(ros) = std::env::var_os("ROS_PACKAGE_PATH") {
        for entry in std::env::split_paths(&ros) {
            if entry.file_name().is_some_and(|n| n == package) && entry.is_dir() {
                res.push(entry.clone());
            }
            let direct = entry.join(package);
            if direct.is_dir() {
                res.push(direct);
            }
            if let Ok(read) = std::fs::read_dir(&entry) {
                let mut nested: Vec<PathBuf> = read
                    .filter_map(|e| e.ok().map(|e| e.path().join(package)))
                    .filter(|p| p.is_dir())
                    .collect();
                nested.sort();
                res.extend(nested);
            }
        }
    }
    if let Some(ament) = std::env::var_os("AMENT_PREFIX_PATH") {
        for prefix in std::env::split_paths(&ament) {
            let share = prefix.join("share").join(package);
            if share.is_dir() {
                res.push(share);
            }
        }
    }
    res
}
