//! An object's surface and its point cloud: the surface of convex parts as one mesh, seeded
//! area-weighted surface samples and farthest point sampling (Sec. IV-F).

use parry3d_f64::shape::{SharedShape, TypedShape};
use rand::Rng;

use crate::load::TriangleMesh;
use crate::math::{Isometry3, Point3, Real, Vector3};

/// The surface of a set of convex parts as one mesh (overlapping parts keep their inner faces;
/// [`sample_surface`] discards samples inside other parts).
pub(super) fn parts_surface(parts: &[(Isometry3<Real>, SharedShape)]) -> TriangleMesh {
    let mut res = TriangleMesh::default();
    for (iso, shape) in parts {
        let (vertices, indices) = shape_trimesh(shape);
        let base = res.vertices.len() as u32;
        res.group_starts.push(res.indices.len());
        res.vertices.extend(vertices.into_iter().map(|v| iso * v));
        res.indices.extend(indices.into_iter().map(|t| [t[0] + base, t[1] + base, t[2] + base]));
    }
    res
}

/// A triangle mesh of a convex parry shape in its own frame.
fn shape_trimesh(shape: &SharedShape) -> (Vec<Point3<Real>>, Vec<[u32; 3]>) {
    match shape.as_typed_shape() {
        TypedShape::Cuboid(c) => c.to_trimesh(),
        TypedShape::Cylinder(c) => c.to_trimesh(24),
        TypedShape::Ball(b) => b.to_trimesh(12, 24),
        TypedShape::Capsule(c) => c.to_trimesh(12, 24),
        TypedShape::ConvexPolyhedron(c) => c.to_trimesh(),
        TypedShape::Compound(c) => {
            let mut vertices = Vec::new();
            let mut indices = Vec::new();
            for (iso, part) in c.shapes() {
                let (v, i) = shape_trimesh(part);
                let base = vertices.len() as u32;
                vertices.extend(v.into_iter().map(|p| iso * p));
                indices.extend(i.into_iter().map(|t| [t[0] + base, t[1] + base, t[2] + base]));
            }
            (vertices, indices)
        }
        _ => {
            // Any other shape: its bounding box.
            let aabb = shape.compute_local_aabb();
            let (vertices, indices) =
                parry3d_f64::shape::Cuboid::new(aabb.half_extents()).to_trimesh();
            (vertices.into_iter().map(|p| p + aabb.center().coords).collect(), indices)
        }
    }
}

/// `n` area-weighted random points on the triangles of `surface`; when `surface` came from
/// several overlapping parts, samples strictly inside another part are redrawn.
pub(super) fn sample_surface(
    surface: &TriangleMesh,
    parts: &[(Isometry3<Real>, SharedShape)],
    n: usize,
    rng: &mut impl Rng,
) -> Vec<Point3<Real>> {
    let tri = |t: &[u32; 3]| {
        (
            surface.vertices[t[0] as usize],
            surface.vertices[t[1] as usize],
            surface.vertices[t[2] as usize],
        )
    };
    let mut cumulative = Vec::with_capacity(surface.indices.len());
    let mut total = 0.0;
    for t in &surface.indices {
        let (a, b, c) = tri(t);
        total += (b - a).cross(&(c - a)).norm() / 2.0;
        cumulative.push(total);
    }
    let group_of = |triangle: usize| -> usize {
        surface.group_starts.partition_point(|&s| s <= triangle).saturating_sub(1)
    };
    let check_inside = parts.len() > 1 && surface.group_starts.len() == parts.len();
    let mut res = Vec::with_capacity(n);
    let mut attempts = 0;
    while res.len() < n && total > 0.0 {
        attempts += 1;
        let r = rng.random::<Real>() * total;
        let k = cumulative.partition_point(|&c| c < r).min(surface.indices.len() - 1);
        let (a, b, c) = tri(&surface.indices[k]);
        let (mut u, mut v) = (rng.random::<Real>(), rng.random::<Real>());
        if u + v > 1.0 {
            u = 1.0 - u;
            v = 1.0 - v;
        }
        let p = a + (b - a) * u + (c - a) * v;
        if check_inside && attempts < 100 * n {
            let own = group_of(k);
            let inside_other = parts.iter().enumerate().any(|(j, (iso, shape))| {
                j != own && {
                    let local = iso.inverse_transform_point(&p);
                    let proj = shape.project_local_point(&local, false);
                    proj.is_inside && (proj.point - local).norm() > 1e-6
                }
            });
            if inside_other {
                continue;
            }
        }
        res.push(p);
    }
    res
}

/// Farthest point sampling: starts at the sample farthest from the centroid (deterministic), then
/// repeatedly takes the sample farthest from those chosen.
pub fn farthest_point_sampling(samples: &[Point3<Real>], n: usize) -> Vec<Point3<Real>> {
    if samples.is_empty() || n == 0 {
        return Vec::new();
    }
    let centroid =
        samples.iter().fold(Vector3::zeros(), |acc, p| acc + p.coords) / samples.len() as Real;
    let first = (0..samples.len())
        .max_by(|&i, &j| {
            (samples[i].coords - centroid)
                .norm_squared()
                .total_cmp(&(samples[j].coords - centroid).norm_squared())
        })
        .unwrap_or(0);
    let mut res = Vec::with_capacity(n);
    let mut nearest = vec![Real::INFINITY; samples.len()];
    let mut current = first;
    for _ in 0..n {
        res.push(samples[current]);
        let mut best = (0, -1.0);
        for (i, s) in samples.iter().enumerate() {
            let d = (s - samples[current]).norm_squared();
            if d < nearest[i] {
                nearest[i] = d;
            }
            if nearest[i] > best.1 {
                best = (i, nearest[i]);
            }
        }
        current = best.0;
    }
    res
}
