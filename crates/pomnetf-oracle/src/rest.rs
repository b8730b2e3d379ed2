//! The rest rule, computed from the object's convex parts, its surface mesh (for the center of
//! mass) and the scene's supports alone.
//!
//! An object rests at a pose when, over some support of the scene (a rectangle whose frame's
//! z axis is its normal):
//!
//! 1. its center of mass ([`center_of_mass`]: the volume centroid of its closed surface mesh,
//!    else of its convex parts) projects into the support's rectangle;
//! 2. its lowest point lies within `[-contact_tolerance, rest_height_tolerance]` of the
//!    support's plane;
//! 3. its *contact set*, the points of its parts within `rest_contact_band` of its lowest
//!    point (the vertices of polyhedra and boxes, points around the rims of cylinders, the
//!    lowest points of balls and of capsules' end caps): what touches the support once the
//!    object has settled onto it, not what merely lies near the plane (a curved surface near
//!    its lowest point, a knife's handle rising off the blade's face). A plane fit through
//!    them is within `rest_tilt_tolerance` of the support's plane. A face tilted off the
//!    plane by more than the band over its width leaves only its lowest edge or vertex in the
//!    set, refused by rule 4;
//! 4. the center of mass projects inside the 2-D convex hull of the contact set by at least
//!    `rest_com_margin`. Where the contact set is a point or a segment, it must come from round
//!    parts (balls, capsules: a point contact, a capsule on its side) and the center of mass
//!    must project within `rest_com_margin` of it; a polyhedron on an edge or a vertex is
//!    refused.

use nalgebra::{Isometry3, Point2, Point3, Vector3};
use parry3d_f64::shape::Shape;
use pomnetf_geometry::{Object, Pose, Scene};

use crate::OracleConfig;
use crate::collide::{Placed, object_pieces};
use crate::plan_json::isometry;

/// Points on each rim of a cylinder in the contact set.
const RIM_POINTS: usize = 64;

/// Smallest area (m^2) of a contact polygon; below it the contact set is a point or a segment.
const MIN_POLYGON_AREA: f64 = 1e-8;

/// Checks that `object` rests at `pose` on one of `scene.supports` (the rule of the module
/// docs). `Err` says why not, for the support that comes closest.
pub fn check_rest(
    scene: &Scene,
    object: &Object,
    pose: &Pose,
    cfg: &OracleConfig,
) -> Result<(), String> {
    let p = [pose.x, pose.y, pose.z, pose.roll, pose.pitch, pose.yaw];
    let com = center_of_mass(object);
    rest_error(scene, &object_pieces(object), &com, &isometry(&p), cfg).map_or(Ok(()), Err)
}

/// The center of mass for uniform density, object frame: the volume centroid of the object's
/// surface mesh where that is one closed surface (an object read from a mesh file, or of one
/// part: the real body, not its convex hull), else the volume-weighted centroid of its convex
/// parts (an object built of overlapping parts), the rule `pomnetf_geometry` documents.
pub fn center_of_mass(object: &Object) -> Point3<f64> {
    let surface = object.surface();
    let part_built = object.parts().len() > 1 && surface.group_starts.len() == object.parts().len();
    if !part_built && let Some(c) = mesh_centroid(&surface.vertices, &surface.indices) {
        return c;
    }
    center_of(&object_pieces(object))
}

/// The volume centroid of a closed triangle mesh (the divergence theorem over the tetrahedra
/// the triangles span with the bounding box's center), `None` when it encloses no volume.
fn mesh_centroid(vertices: &[Point3<f64>], triangles: &[[u32; 3]]) -> Option<Point3<f64>> {
    let (mut lo, mut hi) = (Vector3::repeat(f64::INFINITY), Vector3::repeat(f64::NEG_INFINITY));
    for v in vertices {
        lo = lo.inf(&v.coords);
        hi = hi.sup(&v.coords);
    }
    let center = (lo + hi) / 2.0;
    let (mut volume, mut moment) = (0.0, Vector3::zeros());
    for t in triangles {
        let [a, b, c] = t.map(|i| vertices[i as usize].coords - center);
        let v = a.cross(&b).dot(&c) / 6.0;
        volume += v;
        moment += (a + b + c) * v / 4.0;
    }
    let size = (hi - lo).max();
    (size.is_finite() && volume.abs() > 1e-9 * size.powi(3))
        .then(|| Point3::from(center + moment / volume))
}

fn center_of(parts: &[Placed]) -> Point3<f64> {
    let mut volume = 0.0;
    let mut sum = Vector3::zeros();
    for part in parts {
        let mp = part.shape.mass_properties(1.0);
        let v = mp.mass();
        volume += v;
        sum += (part.pose * mp.local_com).coords * v;
    }
    Point3::from(sum / volume)
}

/// A point of the object that can touch a support, and whether it lies on a round surface.
#[derive(Debug, Clone, Copy)]
struct Candidate {
    point: Point3<f64>,
    round: bool,
}

/// Why the object at `world_from_obj` does not rest on any support, or `None` when it does.
pub(crate) fn rest_error(
    scene: &Scene,
    parts: &[Placed],
    com: &Point3<f64>,
    world_from_obj: &Isometry3<f64>,
    cfg: &OracleConfig,
) -> Option<String> {
    if scene.supports.is_empty() {
        return Some(format!("scene `{}` has no supports", scene.name));
    }
    let com = world_from_obj * com;
    // (|height| of the lowest point, reason) of the supports under the center of mass.
    let mut reasons: Vec<(f64, String)> = Vec::new();
    for support in &scene.supports {
        let support_from_world = support.world_from_support.inverse();
        let normal = support.world_from_support.rotation * Vector3::z();
        let c = support_from_world * com;
        let (hx, hy) = (support.size[0] / 2.0, support.size[1] / 2.0);
        if c.x.abs() > hx || c.y.abs() > hy {
            continue;
        }
        let points: Vec<Candidate> = candidates(parts, world_from_obj, &normal)
            .into_iter()
            .map(|k| Candidate { point: support_from_world * k.point, round: k.round })
            .collect();
        let lowest = points.iter().map(|k| k.point.z).fold(f64::INFINITY, f64::min);
        let name = &support.name;
        let reason = if lowest < -cfg.contact_tolerance {
            Some(format!("it sinks {:.1} mm into support `{name}`", -lowest * 1e3))
        } else if lowest > cfg.rest_height_tolerance {
            Some(format!("its lowest point is {:.1} mm above support `{name}`", lowest * 1e3))
        } else {
            let contact: Vec<Candidate> = points
                .into_iter()
                .filter(|k| k.point.z <= lowest + cfg.rest_contact_band)
                .collect();
            contact_error(&contact, &Point2::new(c.x, c.y), cfg).map(|r| format!("{r} on `{name}`"))
        };
        match reason {
            None => return None,
            Some(r) => reasons.push((lowest.abs(), r)),
        }
    }
    let best = reasons.into_iter().min_by(|a, b| a.0.total_cmp(&b.0));
    Some(best.map(|(_, r)| r).unwrap_or_else(|| {
        let names: Vec<&str> = scene.supports.iter().map(|s| s.name.as_str()).collect();
        format!(
            "its center of mass ({:.3}, {:.3}, {:.3}) is over none of the supports {}",
            com.x,
            com.y,
            com.z,
            names.join(", ")
        )
    }))
}

/// The points of the parts that can touch a plane of normal `normal` (world frame).
fn candidates(
    parts: &[Placed],
    world_from_obj: &Isometry3<f64>,
    normal: &Vector3<f64>,
) -> Vec<Candidate> {
    let mut res = Vec::new();
    for part in parts {
        let world_from_part = world_from_obj * part.pose;
        let shape: &dyn Shape = part.shape.as_ref();
        let mut push = |p: Point3<f64>, round: bool| {
            res.push(Candidate { point: world_from_part * p, round });
        };
        if let Some(c) = shape.as_cuboid() {
            let h = c.half_extents;
            for k in 0..8 {
                let s = |bit: usize| if k & bit == 0 { -1.0 } else { 1.0 };
                push(Point3::new(s(1) * h.x, s(2) * h.y, s(4) * h.z), false);
            }
        } else if let Some(p) = shape.as_convex_polyhedron() {
            for v in p.points() {
                push(*v, false);
            }
        } else if let Some(b) = shape.as_ball() {
            let down = world_from_part.rotation.inverse() * -normal;
            push(Point3::from(down * b.radius), true);
        } else if let Some(c) = shape.as_capsule() {
            let down = world_from_part.rotation.inverse() * -normal;
            push(c.segment.a + down * c.radius, true);
            push(c.segment.b + down * c.radius, true);
        } else if let Some(c) = shape.as_cylinder() {
            // parry's cylinder: axis y, rims at y = +-half_height.
            for k in 0..RIM_POINTS {
                let t = std::f64::consts::TAU * k as f64 / RIM_POINTS as f64;
                let (x, z) = (c.radius * t.cos(), c.radius * t.sin());
                push(Point3::new(x, c.half_height, z), false);
                push(Point3::new(x, -c.half_height, z), false);
            }
        } else if let Some(s) = shape.as_support_map() {
            // Any other convex shape: its support points around the downward direction.
            let down = world_from_part.rotation.inverse() * -normal;
            let side = down.cross(&Vector3::x()).try_normalize(1e-9).unwrap_or(Vector3::y());
            let other = down.cross(&side);
            push(s.local_support_point(&down), true);
            for k in 0..RIM_POINTS {
                let t = std::f64::consts::TAU * k as f64 / RIM_POINTS as f64;
                let dir = down + 0.5 * (side * t.cos() + other * t.sin());
                push(s.local_support_point(&dir), true);
            }
        }
    }
    res
}

/// Why the contact set does not hold the center of mass (`com`, support frame), if it does not.
fn contact_error(contact: &[Candidate], com: &Point2<f64>, cfg: &OracleConfig) -> Option<String> {
    let flat: Vec<Point2<f64>> =
        contact.iter().map(|k| Point2::new(k.point.x, k.point.y)).collect();
    let hull = convex_hull_2d(&flat);
    let area = polygon_area(&hull);
    if area < MIN_POLYGON_AREA {
        if contact.iter().all(|k| k.round) {
            let d = distance_to_hull(&hull, com);
            return (d > cfg.rest_com_margin).then(|| {
                format!(
                    "its center of mass projects {:.1} mm from its point or line contact",
                    d * 1e3
                )
            });
        }
        return Some(format!(
            "it stands on an edge or a vertex ({} contact points span {:.1} mm^2)",
            contact.len(),
            area * 1e6
        ));
    }
    let tilt = fitted_tilt(contact);
    if tilt > cfg.rest_tilt_tolerance {
        return Some(format!("its contact face is tilted by {tilt:.3} rad"));
    }
    let inside = inside_distance(&hull, com);
    (inside < cfg.rest_com_margin).then(|| {
        if inside < 0.0 {
            format!(
                "its center of mass projects {:.1} mm outside its contact polygon",
                -inside * 1e3
            )
        } else {
            format!(
                "its center of mass projects only {:.1} mm inside its contact polygon",
                inside * 1e3
            )
        }
    })
}

/// The angle (rad) between the support plane and a least-squares plane z = a x + b y + c
/// through the points (support frame).
fn fitted_tilt(points: &[Candidate]) -> f64 {
    let n = points.len() as f64;
    let mean = points.iter().fold(Vector3::zeros(), |s, k| s + k.point.coords) / n;
    let (mut sxx, mut sxy, mut syy, mut sxz, mut syz) = (0.0, 0.0, 0.0, 0.0, 0.0);
    for k in points {
        let d = k.point.coords - mean;
        sxx += d.x * d.x;
        sxy += d.x * d.y;
        syy += d.y * d.y;
        sxz += d.x * d.z;
        syz += d.y * d.z;
    }
    let det = sxx * syy - sxy * sxy;
    if det.abs() < 1e-18 {
        return 0.0;
    }
    let a = (sxz * syy - syz * sxy) / det;
    let b = (syz * sxx - sxz * sxy) / det;
    a.hypot(b).atan()
}

/// The convex hull of 2-D points, counter-clockwise, without collinear points (Andrew's
/// monotone chain).
pub(crate) fn convex_hull_2d(points: &[Point2<f64>]) -> Vec<Point2<f64>> {
    let mut p: Vec<Point2<f64>> = points.to_vec();
    p.sort_by(|a, b| a.x.total_cmp(&b.x).then(a.y.total_cmp(&b.y)));
    p.dedup_by(|a, b| (a.x - b.x).abs() < 1e-12 && (a.y - b.y).abs() < 1e-12);
    if p.len() < 3 {
        return p;
    }
    let cross = |o: &Point2<f64>, a: &Point2<f64>, b: &Point2<f64>| {
        (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x)
    };
    let mut hull: Vec<Point2<f64>> = Vec::with_capacity(2 * p.len());
    for pass in 0..2 {
        let start = hull.len();
        let iter: Box<dyn Iterator<Item = &Point2<f64>>> =
            if pass == 0 { Box::new(p.iter()) } else { Box::new(p.iter().rev()) };
        for q in iter {
            while hull.len() >= start + 2
                && cross(&hull[hull.len() - 2], &hull[hull.len() - 1], q) <= 0.0
            {
                hull.pop();
            }
            hull.push(*q);
        }
        hull.pop();
    }
    hull
}

fn polygon_area(hull: &[Point2<f64>]) -> f64 {
    if hull.len() < 3 {
        return 0.0;
    }
    let mut twice = 0.0;
    for i in 0..hull.len() {
        let (a, b) = (hull[i], hull[(i + 1) % hull.len()]);
        twice += a.x * b.y - b.x * a.y;
    }
    twice / 2.0
}

/// The smallest signed distance from `p` to the edge lines of a counter-clockwise convex
/// polygon: positive inside (the distance to the boundary), negative outside.
fn inside_distance(hull: &[Point2<f64>], p: &Point2<f64>) -> f64 {
    let mut res = f64::INFINITY;
    for i in 0..hull.len() {
        let (a, b) = (hull[i], hull[(i + 1) % hull.len()]);
        let e = b - a;
        let len = e.norm();
        if len < 1e-15 {
            continue;
        }
        let d = (e.x * (p.y - a.y) - e.y * (p.x - a.x)) / len;
        res = res.min(d);
    }
    res
}

/// The distance from `p` to a hull of at most a segment's extent (a point, a segment, or a
/// sliver polygon): the distance to its nearest edge or point.
fn distance_to_hull(hull: &[Point2<f64>], p: &Point2<f64>) -> f64 {
    match hull.len() {
        0 => f64::INFINITY,
        1 => (hull[0] - p).norm(),
        n => (0..n)
            .map(|i| {
                let (a, b) = (hull[i], hull[(i + 1) % n]);
                let e = b - a;
                let t = ((p - a).dot(&e) / e.norm_squared().max(1e-30)).clamp(0.0, 1.0);
                (a + e * t - p).norm()
            })
            .fold(f64::INFINITY, f64::min),
    }
}

#[cfg(test)]
mod tests;
