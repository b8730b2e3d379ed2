//! Stable rests: the faces an object can lie on, and poses of it lying on a scene's supports.
//!
//! Main entry points:
//! - [`Rests::new`]: the resting faces of an object and its center of mass, computed once.
//! - [`Rests::rest_of`]: is a pose a stable rest in a scene? The support and the face, or
//!   [`NotARest`] saying why not.
//! - [`Rests::sample`] / [`Rests::sample_where`]: seeded random collision-free rests.
//! - [`Rests::nearest`]: the rest nearest to a pose in the air (a regrasp put down).
//! - [`Rests::pose_on`]: the pose resting on a face, on a support, at a position and a yaw.
//! - [`Rests::rests_over`]: the rests under a point, each large face down at a few yaws
//!   (regrasp candidates).
//!
//! # The rule
//!
//! An object rests on the faces of the convex hull of its collision geometry (curved parts
//! tessellated with [`RestConfig::curve_segments`] segments per turn), facets whose normals
//! differ by less than [`RestConfig::coplanar_angle`] merged into one face.
//! A face is *flat* when the collision geometry reaches no farther than [`FLATNESS`] beyond its
//! plane (a box's face, a cylinder's cap, a facet of a polyhedron, a strip tangent to two parallel
//! cylinders); a facet of the tessellation of a curved surface (a cylinder's side, a ball) is
//! *curved*: the object would touch the support along a line or at a point there.
//! A flat face is a resting face when the projection of the center of mass along its normal lies
//! inside its polygon by at least `min(min_com_margin, h * tan(min_tip_angle))`, `h` being the
//! center of mass's height above the face: a low object needs less margin than a tall one to
//! tilt by the same angle before it tips over.
//!
//! What touches the support: a face down, its *contact set* is the points of the geometry
//! within [`RestConfig::contact_band`] of its plane (the vertices of boxes and polyhedra, points
//! around cylinders' rims, the lowest points of balls and capsules' caps: the exact contacts of
//! those shapes). A face is a resting face only when a plane fitted through its contact set is
//! within [`RestConfig::contact_tilt_tolerance`] of it (the object lies on the face, not on a
//! few points rising off it), and when its center of mass also projects inside the contact
//! set's polygon by [`RestConfig::curved_com_margin`] (a flat face: by its own margin where
//! that is more; within `contact_band` of a point or line contact of round parts): a facet of
//! a tessellated curved surface only approximates where the true surface touches, and off the
//! surface's lowest roll the object would roll on; the merged facets of a large face of a
//! finely meshed body may rise off its plane, out of the contact.
//!
//! Round objects: an object with no flat resting face (a ball, a screwdriver of cylinders and
//! capsules) rests on its curved surface instead: its resting faces are then the curved facets of
//! the tessellated hull over which its center of mass lies (margin above zero), each placed at the
//! plane the true geometry touches (so the object rests at [`RestConfig::gap`], never
//! penetrating). A ball centered at its center of mass (or several concentric balls) rests in
//! every orientation: [`Rests::round_radius`] is then `Some`, [`Rests::rest_of`] accepts any
//! orientation at the right height (reporting the face nearest below), [`Rests::sample`] draws
//! uniform orientations and [`Rests::nearest`] keeps the pose's orientation.
//!
//! A face's plane is `{x : normal . x = offset}` with `offset` the farthest reach of the collision
//! geometry along `normal`, so the face down at `gap` above a support puts the object at `gap`.
//!
//! # Layout
//!
//! - `config`: [`RestConfig`] and its checks.
//! - `polygon`: 2-D convex polygons (hull, area, margins) and plane fitting.
//! - `hull`: the points whose hull is the collision geometry, and the hull's merged faces.
//! - `contact`: the contact set of a face down.
//! - `rule`: [`Rests::new`], the rule choosing the resting faces.
//! - `query`: poses on a face, [`Rests::rest_of`], [`Rests::nearest`], [`Rests::rests_over`].
//! - `draw`: the seeded samplers [`Rests::sample`], [`Rests::sample_where`], [`Rests::sample_on`].

mod config;
mod contact;
mod draw;
mod hull;
mod polygon;
mod query;
mod rule;

use parry3d_f64::shape::SharedShape;

use crate::math::{Isometry3, Point3, Real, UnitQuaternion, Vector3};
use crate::pose::Pose;

pub use config::RestConfig;

/// A face is flat when the collision geometry reaches at most this far (m) beyond its plane;
/// the facets of a tessellated curved surface fall short of it by `r (1 - cos(pi / segments))`
/// (0.24 mm for a 5 cm radius at 32 segments), so they are curved.
pub const FLATNESS: Real = 1e-6;

/// One face an object can rest on, in the object frame.
#[derive(Debug, Clone, PartialEq)]
pub struct RestingFace {
    /// Outward unit normal; the object rests with it pointing down the support's normal.
    pub normal: Vector3<Real>,
    /// The face's plane is `{x : normal . x = offset}`, meters: the farthest the collision
    /// geometry reaches along `normal`.
    pub offset: Real,
    /// The convex contact polygon on the plane, counter-clockwise seen from outside, meters.
    /// For a curved face, the facet of the tessellated hull moved onto the plane.
    pub polygon: Vec<Point3<Real>>,
    /// The polygon's area, square meters.
    pub area: Real,
    /// How far inside the polygon the center of mass projects along `normal`, meters.
    pub com_margin: Real,
    /// The margin this face needed to be a resting face, meters (0 for round rests).
    pub required_margin: Real,
    /// The center of mass's height above the face's plane, meters.
    pub com_height: Real,
    /// True for a flat face, false for a facet over a curved surface (a round rest).
    pub flat: bool,
}

/// A stable rest: which support, which face.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Placement {
    /// The object's pose, world frame.
    pub pose: Pose,
    /// Index into `scene.supports`.
    pub support: usize,
    /// Index into [`Rests::faces`].
    pub face: usize,
}

/// Why a pose is not a stable rest; each variant holds its measure.
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub enum NotARest {
    /// No support's rectangle lies under the center of mass with the center of mass above it.
    NoSupportBelow,
    /// The object's lowest point is `height` meters above the support's plane, more than the
    /// height tolerance.
    Above {
        /// Meters above the support's plane.
        height: Real,
    },
    /// The object reaches `depth` meters below the support's plane or into its obstacle.
    Penetrating {
        /// Meters.
        depth: Real,
    },
    /// The nearest resting face is `angle` radians off the support's downward normal.
    Tilted {
        /// Radians.
        angle: Real,
    },
    /// The center of mass projects `com_margin` meters inside the resting face's polygon
    /// (negative: outside), less than the face needs.
    Unstable {
        /// Meters.
        com_margin: Real,
    },
    /// The center of mass projects `margin` meters inside the support's rectangle (negative:
    /// outside), less than the edge margin.
    Overhangs {
        /// Meters.
        margin: Real,
    },
    /// The object's clearance to an obstacle other than its support is `clearance` meters, not
    /// positive.
    Collides {
        /// Meters (negative: penetration).
        clearance: Real,
    },
}

impl std::fmt::Display for NotARest {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match *self {
            NotARest::NoSupportBelow => write!(f, "no support below the center of mass"),
            NotARest::Above { height } => {
                write!(f, "{height:.4} m above the support, farther than the height tolerance")
            }
            NotARest::Penetrating { depth } => {
                write!(f, "{depth:.2e} m into the support")
            }
            NotARest::Tilted { angle } => {
                write!(f, "tilted {angle:.4} rad off its nearest resting face")
            }
            NotARest::Unstable { com_margin } => write!(
                f,
                "the center of mass projects {com_margin:.4} m inside the contact polygon, too \
                 little to be stable"
            ),
            NotARest::Overhangs { margin } => write!(
                f,
                "the center of mass projects {margin:.4} m inside the support's rectangle, less \
                 than the edge margin"
            ),
            NotARest::Collides { clearance } => {
                write!(f, "clearance {clearance:.2e} m to an obstacle other than the support")
            }
        }
    }
}

impl std::error::Error for NotARest {}

/// The resting faces of one object and its center of mass, computed once.
#[derive(Debug, Clone)]
pub struct Rests {
    object: String,
    config: RestConfig,
    com: Point3<Real>,
    faces: Vec<RestingFace>,
    frames: Vec<FaceFrame>,
    parts: Vec<(Isometry3<Real>, SharedShape)>,
    /// Farthest point of the hull from the center of mass, meters.
    radius: Real,
    round: Option<Real>,
}

/// What a query needs of a face beyond [`RestingFace`]: the polygon in 2D and the rotation that
/// puts the face down.
#[derive(Debug, Clone)]
struct FaceFrame {
    /// In-plane axes, `u x v = normal`.
    u: Vector3<Real>,
    v: Vector3<Real>,
    /// The polygon's edges as inward lines `(a, b, c)`: a point `(p, q)` is `a p + b q - c`
    /// inside the edge.
    edges: Vec<[Real; 3]>,
    /// `support_from_obj` at yaw 0: the normal onto -z.
    down: UnitQuaternion<Real>,
}

impl Rests {
    /// The resting faces, largest first.
    pub fn faces(&self) -> &[RestingFace] {
        &self.faces
    }

    /// The center of mass, object frame, meters ([`Object::center_of_mass`](crate::Object::center_of_mass)).
    pub fn center_of_mass(&self) -> Point3<Real> {
        self.com
    }

    /// The settings these rests were computed with.
    pub fn config(&self) -> &RestConfig {
        &self.config
    }

    /// The name of the object these rests belong to.
    pub fn object_name(&self) -> &str {
        &self.object
    }

    /// `Some(radius)` (meters) when the object is a ball centered at its center of mass and so
    /// rests in every orientation; `None` otherwise.
    pub fn round_radius(&self) -> Option<Real> {
        self.round
    }
}

#[cfg(test)]
mod tests;
