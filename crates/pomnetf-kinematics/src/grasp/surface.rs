//! The object's surface as the sampler sees it: area-weighted points with outward normals, and
//! rays that leave the object.

use nalgebra::Vector3;
use parry3d_f64::query::{Ray, RayCast};
use parry3d_f64::shape::{FeatureId, TriMesh};
use pomnetf_geometry::Object;
use pomnetf_geometry::load::TriangleMesh;
use pomnetf_geometry::math::{Point3, Real};

/// How far rays start past a contact, and step past a face inside another part, meters.
const RAY_EPS: Real = 1e-5;

/// Surface crossings followed along one ray.
const MAX_CROSSINGS: usize = 32;

/// The surface mesh with outward unit normals, cumulative areas and a ray-cast structure.
#[derive(Debug)]
pub(super) struct Surface<'a> {
    object: &'a Object,
    mesh: TriMesh,
    /// Outward unit normal per triangle (zero for a degenerate one).
    normals: Vec<Vector3<Real>>,
    /// Running sum of triangle areas, m^2.
    cumulative: Vec<Real>,
    /// For a surface made of several overlapping parts' meshes (one group each): the part of
    /// each triangle, so that faces inside other parts can be skipped. Empty otherwise.
    part_of_triangle: Vec<usize>,
}

impl<'a> Surface<'a> {
    /// The surface of `object`, or `None` when it has no area.
    pub(super) fn new(object: &'a Object) -> Option<Surface<'a>> {
        let surface = object.surface();
        let mesh = TriMesh::new(surface.vertices.clone(), surface.indices.clone()).ok()?;
        let n_groups = surface.group_starts.len().max(1);
        let group_of =
            |t: usize| surface.group_starts.partition_point(|&s| s <= t).saturating_sub(1);
        // Each group faces outward on its own: a group whose signed volume is negative is wound
        // inward and has its normals flipped.
        let mut signs = vec![1.0; n_groups];
        for (g, sign) in signs.iter_mut().enumerate() {
            if signed_volume(surface, surface.group_triangles(g)) < 0.0 {
                *sign = -1.0;
            }
        }
        let mut normals = Vec::with_capacity(surface.indices.len());
        let mut cumulative = Vec::with_capacity(surface.indices.len());
        let mut total = 0.0;
        for (t, tri) in surface.indices.iter().enumerate() {
            let [a, b, c] = tri.map(|i| surface.vertices[i as usize]);
            let cross = (b - a).cross(&(c - a));
            let norm = cross.norm();
            total += norm / 2.0;
            cumulative.push(total);
            let sign = if surface.group_starts.is_empty() { signs[0] } else { signs[group_of(t)] };
            normals.push(if norm > 0.0 { cross * (sign / norm) } else { Vector3::zeros() });
        }
        if total.is_nan() || total <= 0.0 {
            return None;
        }
        let part_of_triangle = if is_part_built(object) {
            (0..surface.indices.len()).map(group_of).collect()
        } else {
            Vec::new()
        };
        Some(Surface { object, mesh, normals, cumulative, part_of_triangle })
    }

    /// The ray-cast mesh.
    pub(super) fn mesh(&self) -> &TriMesh {
        &self.mesh
    }

    /// The outward unit normal of a triangle.
    pub(super) fn normal(&self, triangle: usize) -> Vector3<Real> {
        self.normals[triangle]
    }

    /// The surface point of three uniform numbers in [0, 1) (area-weighted), with its triangle;
    /// `None` on a degenerate triangle or inside another part.
    pub(super) fn point(&self, area: Real, u: Real, v: Real) -> Option<(Point3<Real>, usize)> {
        let total = *self.cumulative.last()?;
        let r = area * total;
        let t = self.cumulative.partition_point(|&c| c <= r).min(self.cumulative.len() - 1);
        if self.normals[t] == Vector3::zeros() {
            return None;
        }
        let (u, v) = if u + v > 1.0 { (1.0 - u, 1.0 - v) } else { (u, v) };
        let surface = self.object.surface();
        let [a, b, c] = surface.indices[t].map(|i| surface.vertices[i as usize]);
        let p = a + (b - a) * u + (c - a) * v;
        if self.inside_other_part(&p, t) {
            return None;
        }
        Some((p, t))
    }

    /// Where a ray from surface point `start` into the object along the unit `dir` leaves it
    /// within `max_distance`, with the triangle there, nearest first, into `out` (cleared
    /// first): the first exit is the far side of the wall at `start`, later ones the far sides
    /// of what lies beyond a gap (the far wall of a cup). Faces inside other parts are passed
    /// through.
    pub(super) fn exits(
        &self,
        start: &Point3<Real>,
        dir: &Vector3<Real>,
        max_distance: Real,
        out: &mut Vec<(Point3<Real>, usize)>,
    ) {
        out.clear();
        let n_triangles = self.normals.len();
        let mut origin = start + dir * RAY_EPS;
        let mut travelled = RAY_EPS;
        for _ in 0..MAX_CROSSINGS {
            let ray = Ray::new(origin, *dir);
            let Some(hit) =
                self.mesh.cast_local_ray_and_get_normal(&ray, max_distance - travelled, false)
            else {
                return;
            };
            let FeatureId::Face(face) = hit.feature else { return };
            let t = face as usize % n_triangles;
            let q = ray.point_at(hit.time_of_impact);
            if !self.inside_other_part(&q, t) && self.normals[t].dot(dir) > 0.0 {
                out.push((q, t));
            }
            travelled += hit.time_of_impact + RAY_EPS;
            origin = q + dir * RAY_EPS;
        }
    }

    /// Whether `p`, on triangle `t`, lies strictly inside a part other than the triangle's own
    /// (only on surfaces made of several parts' meshes).
    fn inside_other_part(&self, p: &Point3<Real>, t: usize) -> bool {
        let Some(&own) = self.part_of_triangle.get(t) else { return false };
        self.object.parts().iter().enumerate().any(|(j, (obj_from_part, shape))| {
            j != own && {
                let local = obj_from_part.inverse_transform_point(p);
                let proj = shape.project_local_point(&local, false);
                proj.is_inside && (proj.point - local).norm() > 1e-6
            }
        })
    }
}

/// Whether the object's surface is the union of its parts' own meshes, one group per part
/// (objects built from primitives), rather than one mesh of its own.
pub(super) fn is_part_built(object: &Object) -> bool {
    object.parts().len() > 1 && object.surface().group_starts.len() == object.parts().len()
}

/// Signed volume enclosed by some triangles of `mesh` (positive when wound outward), m^3.
fn signed_volume(mesh: &TriangleMesh, triangles: &[[u32; 3]]) -> Real {
    let Some(first) = triangles.first() else { return 0.0 };
    let origin = mesh.vertices[first[0] as usize].coords;
    triangles
        .iter()
        .map(|tri| {
            let [a, b, c] = tri.map(|i| mesh.vertices[i as usize].coords - origin);
            a.dot(&b.cross(&c)) / 6.0
        })
        .sum()
}
