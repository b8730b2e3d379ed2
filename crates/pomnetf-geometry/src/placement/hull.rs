//! The convex hull of an object's collision geometry (curved parts tessellated) and its faces,
//! facets merged, each with its frame.

use std::f64::consts::{PI, TAU};

use parry3d_f64::shape::{Shape, SharedShape, TypedShape};

use super::polygon::{convex_polygon, plane_basis};
use super::{FLATNESS, FaceFrame, RestConfig, RestingFace};
use crate::math::{Isometry3, Point3, Real, UnitQuaternion, Vector3};
use crate::shape::support_value;

/// The faces of the hull, facets merged, each with its frame; unfiltered.
pub(super) fn merged_faces(
    parts: &[(Isometry3<Real>, SharedShape)],
    vertices: &[Point3<Real>],
    triangles: &[[u32; 3]],
    com: &Point3<Real>,
    scale: Real,
    cfg: &RestConfig,
) -> Vec<(RestingFace, FaceFrame)> {
    // Triangle normals and areas, largest first, each seeding a group of the unassigned
    // triangles within the coplanar angle of it.
    let mut tris: Vec<(Vector3<Real>, Real, usize)> = Vec::with_capacity(triangles.len());
    for (k, t) in triangles.iter().enumerate() {
        let [a, b, c] = t.map(|i| vertices[i as usize]);
        let cross = (b - a).cross(&(c - a));
        let area = cross.norm() / 2.0;
        if area > 1e-14 * scale * scale {
            tris.push((cross / (2.0 * area), area, k));
        }
    }
    tris.sort_by(|a, b| b.1.total_cmp(&a.1).then(a.2.cmp(&b.2)));
    let cos_limit = cfg.coplanar_angle.cos();
    let mut assigned = vec![false; tris.len()];
    let mut res = Vec::new();
    for seed in 0..tris.len() {
        if assigned[seed] {
            continue;
        }
        let seed_normal = tris[seed].0;
        let mut normal_sum = Vector3::zeros();
        let mut members = Vec::new();
        for (j, (n, area, k)) in tris.iter().enumerate() {
            if !assigned[j] && n.dot(&seed_normal) >= cos_limit {
                assigned[j] = true;
                normal_sum += n * *area;
                members.push(*k);
            }
        }
        let normal = normal_sum.normalize();
        let offset = support_value(parts, &normal);
        let hull_reach = vertices.iter().map(|v| v.coords.dot(&normal)).fold(Real::MIN, Real::max);
        let flat = offset - hull_reach <= FLATNESS;
        // The in-plane frame and the polygon: the members' vertices on the plane, hulled in 2D.
        let (u, v) = plane_basis(&normal);
        let mut flat_points: Vec<[Real; 2]> = Vec::new();
        for k in &members {
            for &i in &triangles[*k] {
                let p = vertices[i as usize].coords;
                let q = [p.dot(&u), p.dot(&v)];
                if !flat_points.contains(&q) {
                    flat_points.push(q);
                }
            }
        }
        let polygon_2d = convex_polygon(&flat_points);
        if polygon_2d.len() < 3 {
            continue;
        }
        let n_corners = polygon_2d.len();
        let mut area = 0.0;
        let mut edges = Vec::with_capacity(n_corners);
        for i in 0..n_corners {
            let (p, q) = (polygon_2d[i], polygon_2d[(i + 1) % n_corners]);
            area += (p[0] * q[1] - q[0] * p[1]) / 2.0;
            let (dx, dy) = (q[0] - p[0], q[1] - p[1]);
            let len = (dx * dx + dy * dy).sqrt();
            let (a, b) = (-dy / len, dx / len);
            edges.push([a, b, a * p[0] + b * p[1]]);
        }
        let polygon = polygon_2d
            .iter()
            .map(|p| Point3::from(u * p[0] + v * p[1] + normal * offset))
            .collect();
        let (cu, cv) = (com.coords.dot(&u), com.coords.dot(&v));
        let com_margin =
            edges.iter().map(|e| e[0] * cu + e[1] * cv - e[2]).fold(Real::INFINITY, Real::min);
        let down = UnitQuaternion::rotation_between(&normal, &-Vector3::z())
            .unwrap_or_else(|| UnitQuaternion::from_axis_angle(&Vector3::x_axis(), PI));
        res.push((
            RestingFace {
                normal,
                offset,
                polygon,
                area,
                com_margin,
                required_margin: 0.0,
                com_height: offset - normal.dot(&com.coords),
                flat,
            },
            FaceFrame { u, v, edges, down },
        ));
    }
    res
}

/// Points whose hull is `shape` at `iso`: the corners of polyhedra, the tessellation of curved
/// shapes (points on the surface, `segments` per turn).
pub(super) fn push_hull_points(
    iso: &Isometry3<Real>,
    shape: &dyn Shape,
    segments: usize,
    out: &mut Vec<Point3<Real>>,
) {
    let n = segments.max(8);
    match shape.as_typed_shape() {
        TypedShape::Cuboid(c) => out.extend(cuboid_corners(&c.half_extents).map(|p| iso * p)),
        TypedShape::ConvexPolyhedron(p) => out.extend(p.points().iter().map(|v| iso * v)),
        TypedShape::Cylinder(c) => {
            out.extend(cylinder_rims(c.radius, c.half_height, n).map(|p| iso * p));
        }
        TypedShape::Ball(b) => {
            push_sphere(iso, &Point3::origin(), &Vector3::z(), b.radius, n, [0.0, PI], out)
        }
        TypedShape::Capsule(c) => {
            let axis = c.segment.b - c.segment.a;
            let axis = if axis.norm() > 0.0 { axis.normalize() } else { Vector3::z() };
            push_sphere(iso, &c.segment.b, &axis, c.radius, n, [0.0, PI / 2.0], out);
            push_sphere(iso, &c.segment.a, &axis, c.radius, n, [PI / 2.0, PI], out);
        }
        TypedShape::Compound(c) => {
            for (sub, part) in c.shapes() {
                push_hull_points(&(iso * sub), part.as_ref(), segments, out);
            }
        }
        _ => {
            let aabb = shape.compute_local_aabb();
            for k in 0..8 {
                let corner =
                    Vector3::from_fn(
                        |i, _| if k >> i & 1 == 1 { aabb.maxs[i] } else { aabb.mins[i] },
                    );
                out.push(iso * Point3::from(corner));
            }
        }
    }
}

/// Points of a sphere of `radius` about `center` on latitude circles between the polar angles
/// `theta` (from `axis`), `n` per circle, the bounds included.
fn push_sphere(
    iso: &Isometry3<Real>,
    center: &Point3<Real>,
    axis: &Vector3<Real>,
    radius: Real,
    n: usize,
    theta: [Real; 2],
    out: &mut Vec<Point3<Real>>,
) {
    let (u, v) = plane_basis(axis);
    let n_lat = ((theta[1] - theta[0]) / PI * (n / 2) as Real).round().max(1.0) as usize;
    for i in 0..=n_lat {
        let t = theta[0] + (theta[1] - theta[0]) * i as Real / n_lat as Real;
        let (s, c) = t.sin_cos();
        if s.abs() < 1e-12 {
            out.push(iso * (center + axis * (radius * c)));
            continue;
        }
        for k in 0..n {
            let a = TAU * k as Real / n as Real;
            let dir = axis * c + (u * a.cos() + v * a.sin()) * s;
            out.push(iso * (center + dir * radius));
        }
    }
}

/// The eight corners of a box of half extents `h`, its own frame.
pub(super) fn cuboid_corners(h: &Vector3<Real>) -> impl Iterator<Item = Point3<Real>> + '_ {
    (0..8).map(move |k: usize| {
        let s = |i: usize| if k >> i & 1 == 1 { 1.0 } else { -1.0 };
        Point3::new(s(0) * h.x, s(1) * h.y, s(2) * h.z)
    })
}

/// `n` points around each rim of a cylinder, its own frame (parry's: axis along y), the two
/// rims' points interleaved.
pub(super) fn cylinder_rims(
    radius: Real,
    half_height: Real,
    n: usize,
) -> impl Iterator<Item = Point3<Real>> {
    (0..n).flat_map(move |k| {
        let a = TAU * k as Real / n as Real;
        let (x, z) = (radius * a.cos(), radius * a.sin());
        [Point3::new(x, -half_height, z), Point3::new(x, half_height, z)]
    })
}

/// The radius when every part is a ball centered at the center of mass.
pub(super) fn round_radius(
    parts: &[(Isometry3<Real>, SharedShape)],
    com: &Point3<Real>,
    scale: Real,
) -> Option<Real> {
    let mut radius: Real = 0.0;
    for (iso, shape) in parts {
        let ball = shape.as_ball()?;
        if (iso.translation.vector - com.coords).norm() > 1e-9 * (1.0 + scale) {
            return None;
        }
        radius = radius.max(ball.radius);
    }
    (radius > 0.0).then_some(radius)
}
