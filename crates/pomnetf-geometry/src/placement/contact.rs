//! The contact set of a face down: what of the geometry touches the support.

use parry3d_f64::shape::{Shape, SharedShape, TypedShape};

use super::hull::{cuboid_corners, cylinder_rims};
use super::polygon::{
    convex_polygon, distance_to_points, fitted_tilt, inside_distance, polygon_area,
};
use super::{FaceFrame, RestConfig, RestingFace};
use crate::math::{Isometry3, Point3, Real, Vector3};

/// Points per rim of a cylinder in a contact set.
const CONTACT_RIM_POINTS: usize = 128;

/// Smallest area of a contact polygon, square meters; below it the contact is a point or a
/// segment.
const MIN_CONTACT_AREA: Real = 1e-8;

/// What touches a support with a face down: the points of the geometry within
/// `contact_band` of the face's plane, as seen in the face's frame.
pub(super) struct Contact {
    /// Angle between the face's plane and the plane fitted through the points, radians (0 when
    /// they span no plane).
    pub(super) tilt: Real,
    /// How far inside the points' 2-D hull the center of mass projects, meters (negative:
    /// outside), when the hull has an area.
    inside: Option<Real>,
    /// Distance from the center of mass's projection to the hull, meters.
    distance: Real,
    /// True when every point comes from a round surface (a ball, a capsule's cap).
    round: bool,
}

impl Contact {
    /// Whether the contact holds the center of mass: inside a contact polygon by `margin`, or
    /// within `reach` of a point or line contact of round parts.
    pub(super) fn holds(&self, margin: Real, reach: Real) -> bool {
        match self.inside {
            Some(inside) => inside >= margin,
            None => self.round && self.distance <= reach,
        }
    }
}

/// The contact set of `face` down: vertices of boxes and polyhedra, points around the rims of
/// cylinders and the lowest points of balls and capsule caps (the exact contacts of those),
/// within `cfg.contact_band` of the face's plane.
pub(super) fn contact_set(
    parts: &[(Isometry3<Real>, SharedShape)],
    face: &RestingFace,
    frame: &FaceFrame,
    com: &Point3<Real>,
    cfg: &RestConfig,
) -> Contact {
    let n = face.normal;
    let mut points: Vec<(Point3<Real>, bool)> = Vec::new();
    for (iso, shape) in parts {
        push_contact_points(iso, shape.as_ref(), &n, &mut points);
    }
    // (u, v, depth below the plane) of the points in the band.
    let near: Vec<([Real; 3], bool)> = points
        .iter()
        .filter_map(|(p, round)| {
            let depth = face.offset - n.dot(&p.coords);
            (depth <= cfg.contact_band)
                .then(|| ([frame.u.dot(&p.coords), frame.v.dot(&p.coords), depth], *round))
        })
        .collect();
    let flat: Vec<[Real; 2]> = near.iter().map(|(p, _)| [p[0], p[1]]).collect();
    let hull = convex_polygon(&flat);
    let c = [com.coords.dot(&frame.u), com.coords.dot(&frame.v)];
    let round = near.iter().all(|(_, r)| *r);
    let area = polygon_area(&hull);
    let inside = (hull.len() >= 3 && area >= MIN_CONTACT_AREA).then(|| inside_distance(&hull, &c));
    Contact { tilt: fitted_tilt(&near), inside, distance: distance_to_points(&hull, &c), round }
}

/// The points of one shape that can touch a plane below it, `down` being the plane's outward
/// normal in the object frame (the face's normal), each flagged round or not.
fn push_contact_points(
    iso: &Isometry3<Real>,
    shape: &dyn Shape,
    down: &Vector3<Real>,
    out: &mut Vec<(Point3<Real>, bool)>,
) {
    let local_down = iso.inverse_transform_vector(down);
    match shape.as_typed_shape() {
        TypedShape::Cuboid(c) => {
            out.extend(cuboid_corners(&c.half_extents).map(|p| (iso * p, false)));
        }
        TypedShape::ConvexPolyhedron(p) => out.extend(p.points().iter().map(|v| (iso * v, false))),
        TypedShape::Cylinder(c) => {
            let rims = cylinder_rims(c.radius, c.half_height, CONTACT_RIM_POINTS);
            out.extend(rims.map(|p| (iso * p, false)));
        }
        TypedShape::Ball(b) => out.push((iso * Point3::from(local_down * b.radius), true)),
        TypedShape::Capsule(c) => {
            out.push((iso * (c.segment.a + local_down * c.radius), true));
            out.push((iso * (c.segment.b + local_down * c.radius), true));
        }
        TypedShape::Compound(c) => {
            for (sub, part) in c.shapes() {
                push_contact_points(&(iso * sub), part.as_ref(), down, out);
            }
        }
        _ => {
            if let Some(map) = shape.as_support_map() {
                out.push((iso * map.local_support_point(&local_down), true));
            }
        }
    }
}
