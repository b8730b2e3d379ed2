//! 2-D geometry of faces: in-plane bases, convex polygons, margins, and the tilt of a plane
//! fitted through points.

use crate::math::{Real, Vector3};

/// Two unit vectors spanning the plane normal to `n` (unit), with `u x v = n`.
pub(super) fn plane_basis(n: &Vector3<Real>) -> (Vector3<Real>, Vector3<Real>) {
    let axis = if n.x.abs() <= n.y.abs() && n.x.abs() <= n.z.abs() {
        Vector3::x()
    } else if n.y.abs() <= n.z.abs() {
        Vector3::y()
    } else {
        Vector3::z()
    };
    let u = axis.cross(n).normalize();
    (u, n.cross(&u))
}

/// The convex hull of 2D points, counter-clockwise (Andrew's monotone chain); collinear points
/// dropped.
pub(super) fn convex_polygon(points: &[[Real; 2]]) -> Vec<[Real; 2]> {
    let mut sorted = points.to_vec();
    sorted.sort_by(|a, b| a[0].total_cmp(&b[0]).then(a[1].total_cmp(&b[1])));
    sorted.dedup();
    if sorted.len() < 3 {
        return sorted;
    }
    let cross = |o: &[Real; 2], a: &[Real; 2], b: &[Real; 2]| {
        (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])
    };
    let mut hull: Vec<[Real; 2]> = Vec::with_capacity(2 * sorted.len());
    for pass in 0..2 {
        let start = hull.len();
        let iter: Box<dyn Iterator<Item = &[Real; 2]>> =
            if pass == 0 { Box::new(sorted.iter()) } else { Box::new(sorted.iter().rev()) };
        for p in iter {
            while hull.len() >= start + 2
                && cross(&hull[hull.len() - 2], &hull[hull.len() - 1], p) <= 0.0
            {
                hull.pop();
            }
            hull.push(*p);
        }
        hull.pop();
    }
    hull
}

/// The area of a polygon, square meters.
pub(super) fn polygon_area(hull: &[[Real; 2]]) -> Real {
    let n = hull.len();
    (0..n)
        .map(|i| {
            let (p, q) = (hull[i], hull[(i + 1) % n]);
            (p[0] * q[1] - q[0] * p[1]) / 2.0
        })
        .sum::<Real>()
        .abs()
}

/// How far inside the counter-clockwise convex polygon `hull` the point lies (negative outside).
pub(super) fn inside_distance(hull: &[[Real; 2]], c: &[Real; 2]) -> Real {
    let n = hull.len();
    (0..n)
        .map(|i| {
            let (p, q) = (hull[i], hull[(i + 1) % n]);
            let (dx, dy) = (q[0] - p[0], q[1] - p[1]);
            let len = dx.hypot(dy);
            (-dy * (c[0] - p[0]) + dx * (c[1] - p[1])) / len
        })
        .fold(Real::INFINITY, Real::min)
}

/// Distance from `c` to the nearest point or edge of `hull` (0 inside a polygon).
pub(super) fn distance_to_points(hull: &[[Real; 2]], c: &[Real; 2]) -> Real {
    if hull.len() >= 3 && inside_distance(hull, c) >= 0.0 {
        return 0.0;
    }
    let n = hull.len();
    let seg = |p: [Real; 2], q: [Real; 2]| {
        let (dx, dy) = (q[0] - p[0], q[1] - p[1]);
        let len2 = dx * dx + dy * dy;
        let t = if len2 > 0.0 {
            (((c[0] - p[0]) * dx + (c[1] - p[1]) * dy) / len2).clamp(0.0, 1.0)
        } else {
            0.0
        };
        (c[0] - p[0] - t * dx).hypot(c[1] - p[1] - t * dy)
    };
    match n {
        0 => Real::INFINITY,
        1 => seg(hull[0], hull[0]),
        _ => (0..n).map(|i| seg(hull[i], hull[(i + 1) % n])).fold(Real::INFINITY, Real::min),
    }
}

/// The angle between the plane depth = 0 and the least-squares plane depth = a u + b v + c
/// through the points; 0 when they span no plane.
pub(super) fn fitted_tilt(points: &[([Real; 3], bool)]) -> Real {
    if points.len() < 3 {
        return 0.0;
    }
    let n = points.len() as Real;
    let mean = points.iter().fold([0.0; 3], |s, (p, _)| [s[0] + p[0], s[1] + p[1], s[2] + p[2]]);
    let mean = mean.map(|m| m / n);
    let (mut sxx, mut sxy, mut syy, mut sxz, mut syz) = (0.0, 0.0, 0.0, 0.0, 0.0);
    for (p, _) in points {
        let d = [p[0] - mean[0], p[1] - mean[1], p[2] - mean[2]];
        sxx += d[0] * d[0];
        sxy += d[0] * d[1];
        syy += d[1] * d[1];
        sxz += d[0] * d[2];
        syz += d[1] * d[2];
    }
    let det = sxx * syy - sxy * sxy;
    if det <= 1e-12 * (sxx + syy).powi(2) {
        return 0.0;
    }
    let a = (sxz * syy - syz * sxy) / det;
    let b = (syz * sxx - sxz * sxy) / det;
    a.hypot(b).atan()
}
