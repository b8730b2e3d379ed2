//! A link's collision shapes from its URDF `<collision>` elements: primitives, and STL meshes
//! as their convex hulls.

use std::path::{Path, PathBuf};

use nalgebra::{Isometry3, Point3, Translation3, UnitQuaternion, Vector3};
use parry3d_f64::shape::{Capsule, SharedShape};

use super::pose_of;
use crate::error::{Error, MeshErrorKind, Result};

/// A collision shape of a link, in the link frame.
#[derive(Debug, Clone)]
pub(crate) struct LinkShape {
    /// `link_from_shape`.
    pub(crate) link_from_shape: Isometry3<f64>,
    /// The convex shape.
    pub(crate) shape: SharedShape,
}

pub(super) fn shape_of(
    link: &str,
    origin: &urdf_rs::Pose,
    geometry: &urdf_rs::Geometry,
    mesh_dir: Option<&Path>,
) -> Result<LinkShape> {
    let origin = pose_of(origin);
    let (link_from_shape, shape) = match geometry {
        urdf_rs::Geometry::Box { size } => {
            (origin, SharedShape::cuboid(size[0] / 2.0, size[1] / 2.0, size[2] / 2.0))
        }
        urdf_rs::Geometry::Sphere { radius } => (origin, SharedShape::ball(*radius)),
        urdf_rs::Geometry::Cylinder { radius, length } => {
            // parry's cylinder is along its y axis: turn y onto the link's z (Rx(+90 deg)).
            let y_to_z =
                UnitQuaternion::from_axis_angle(&Vector3::x_axis(), std::f64::consts::FRAC_PI_2);
            (
                origin * Isometry3::from_parts(Translation3::identity(), y_to_z),
                SharedShape::cylinder(length / 2.0, *radius),
            )
        }
        urdf_rs::Geometry::Capsule { radius, length } => {
            // `length` is the cylindrical part between the caps' centers, along z.
            let h = length / 2.0;
            let capsule =
                Capsule::new(Point3::new(0.0, 0.0, -h), Point3::new(0.0, 0.0, h), *radius);
            (origin, SharedShape::new(capsule))
        }
        urdf_rs::Geometry::Mesh { filename, scale } => {
            let scale = scale.map(|s| s.0).unwrap_or([1.0; 3]);
            let points = read_mesh(link, filename, mesh_dir)?;
            let points: Vec<Point3<f64>> = points
                .iter()
                .map(|p| Point3::new(p[0] * scale[0], p[1] * scale[1], p[2] * scale[2]))
                .collect();
            let hull = SharedShape::convex_hull(&points).ok_or_else(|| Error::Mesh {
                link: link.into(),
                path: filename.into(),
                kind: MeshErrorKind::NoHull,
            })?;
            (origin, hull)
        }
    };
    Ok(LinkShape { link_from_shape, shape })
}

/// The vertices of the STL file `filename` under `mesh_dir`.
fn read_mesh(link: &str, filename: &str, mesh_dir: Option<&Path>) -> Result<Vec<[f64; 3]>> {
    let mesh_error =
        |path: PathBuf, kind: MeshErrorKind| Error::Mesh { link: link.into(), path, kind };
    let Some(dir) = mesh_dir else {
        return Err(mesh_error(filename.into(), MeshErrorKind::NoFolder));
    };
    let path = if let Some(rest) = filename.strip_prefix("package://") {
        // Drop the package name: the folder stands for the package.
        dir.join(rest.split_once('/').map_or(rest, |(_, tail)| tail))
    } else if let Some(rest) = filename.strip_prefix("file://") {
        let p = PathBuf::from(rest);
        if p.is_absolute() { p } else { dir.join(p) }
    } else {
        dir.join(filename)
    };
    let mut file =
        std::fs::File::open(&path).map_err(|e| mesh_error(path.clone(), MeshErrorKind::Open(e)))?;
    let mesh =
        stl_io::read_stl(&mut file).map_err(|e| mesh_error(path.clone(), MeshErrorKind::Stl(e)))?;
    Ok(mesh.vertices.iter().map(|v| [f64::from(v[0]), f64::from(v[1]), f64::from(v[2])]).collect())
}
