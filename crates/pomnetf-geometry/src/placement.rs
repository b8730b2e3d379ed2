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

use std::f64::consts::{PI, TAU};

use parry3d_f64::bounding_volume::BoundingVolume;
use parry3d_f64::shape::{Shape, SharedShape, TypedShape};
use rand::Rng;
use serde::Deserialize;

use crate::distance::shapes_signed_distance;
use crate::error::{Error, Result};
use crate::math::{Isometry3, Point3, Real, Translation3, UnitQuaternion, Vector3};
use crate::object::{Object, world_aabb};
use crate::pose::Pose;
use crate::scene::Scene;

/// A face is flat when the collision geometry reaches at most this far (m) beyond its plane;
/// the facets of a tessellated curved surface fall short of it by `r (1 - cos(pi / segments))`
/// (0.24 mm for a 5 cm radius at 32 segments), so they are curved.
pub const FLATNESS: Real = 1e-6;

/// Settings of stable rests; every default documented with its unit.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct RestConfig {
    /// The center of mass's projection lies at least this far inside the contact polygon, meters,
    /// or `h * tan(min_tip_angle)` where that is less (see the module docs). Default: 0.005.
    pub min_com_margin: Real,
    /// The angle a resting object must tilt by before it tips over, radians: bounds the margin
    /// a low face needs (`h * tan(min_tip_angle)`, `h` the center of mass's height above the face).
    /// Default: 0.1.
    pub min_tip_angle: Real,
    /// A placement puts the face this far above the support surface, meters, so a resting
    /// object's clearance to its support is `gap` (positive, not penetrating). Default: 0.001.
    pub gap: Real,
    /// [`Rests::rest_of`] accepts the object's lowest point between 0 and this above the
    /// support's plane, meters; at least `gap`. Default: 0.003.
    pub height_tolerance: Real,
    /// Largest angle between a face's outward normal and the support's downward normal that
    /// [`Rests::rest_of`] accepts, radians. Default: 0.02.
    pub tilt_tolerance: Real,
    /// Hull facets whose normals differ by less than this are merged into one face, radians.
    /// Default: 0.01.
    pub coplanar_angle: Real,
    /// The contact set of a face down is the points of the object's geometry within this of
    /// the face's plane, meters (see the module docs). Default: 0.0005.
    pub contact_band: Real,
    /// Largest angle between a face's plane and the plane fitted through its contact set,
    /// radians. Default: 0.01.
    pub contact_tilt_tolerance: Real,
    /// How far inside its contact polygon the center of mass must project, meters (on a flat
    /// face, by the face's own margin where that is more; on a point or line contact of round
    /// parts, within `contact_band` of it). Default: 0.0015.
    pub curved_com_margin: Real,
    /// The center of mass's projection lies at least this far inside the support's rectangle,
    /// meters. Default: 0.005.
    pub edge_margin: Real,
    /// Deepest overlap with the support's own obstacle that [`Rests::rest_of`] still counts as
    /// touching, meters. Default: 1e-6.
    pub penetration_tolerance: Real,
    /// Segments per full turn of the tessellation of curved parts (cylinders, balls, capsules)
    /// in the hull; at least 8. Default: 32 (a multiple of 4, so a cylinder's points include its
    /// local +-x and +-y generators).
    pub curve_segments: usize,
    /// Draws per wanted rest before [`Rests::sample`] gives up. Default: 200.
    pub sample_attempts: usize,
}

impl Default for RestConfig {
    fn default() -> RestConfig {
        RestConfig {
            min_com_margin: 0.005,
            min_tip_angle: 0.1,
            gap: 0.001,
            height_tolerance: 0.003,
            tilt_tolerance: 0.02,
            coplanar_angle: 0.01,
            contact_band: 0.0005,
            contact_tilt_tolerance: 0.01,
            curved_com_margin: 0.0015,
            edge_margin: 0.005,
            penetration_tolerance: 1e-6,
            curve_segments: 32,
            sample_attempts: 200,
        }
    }
}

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

/// The result of the shared check: the support, the face, the clearance to everything.
struct Checked {
    support: usize,
    face: usize,
    clearance: Real,
}

impl Rests {
    /// The resting faces of `object` (see the module docs for the rule).
    ///
    /// Errors: a setting of `cfg` out of range, or an object whose hull cannot be computed or
    /// over none of whose faces its center of mass lies (a degenerate object; no solid object
    /// gets there).
    pub fn new(object: &Object, cfg: &RestConfig) -> Result<Rests> {
        check_config(cfg)?;
        let no_rest = |reason: &str| Error::NoRest {
            object: object.name.clone(),
            reason: reason.to_string(),
        };
        let parts = object.parts().to_vec();
        let com = object.center_of_mass();
        let mut points = Vec::new();
        for (iso, shape) in &parts {
            push_hull_points(iso, shape.as_ref(), cfg.curve_segments, &mut points);
        }
        if points.iter().any(|p| !p.coords.iter().all(|c| c.is_finite()))
            || !com.coords.iter().all(|c| c.is_finite())
        {
            return Err(no_rest("its geometry or center of mass is not finite"));
        }
        let (vertices, triangles) = parry3d_f64::transformation::try_convex_hull(&points)
            .map_err(|_| no_rest("its collision geometry has no convex hull (flat or a point)"))?;
        let scale = vertices.iter().map(|v| (v - com).norm()).fold(0.0, Real::max);
        if triangles.is_empty() || scale <= 0.0 {
            return Err(no_rest("its collision geometry has no convex hull (flat or a point)"));
        }
        let candidates = merged_faces(&parts, &vertices, &triangles, &com, scale, cfg);
        let required = |face: &RestingFace| {
            cfg.min_com_margin.min(face.com_height.max(0.0) * cfg.min_tip_angle.tan())
        };
        // What touches the support with the face down: flat enough, and on a curved face (where
        // the facet only approximates where the surface touches) the center of mass over it.
        let settled = |face: &RestingFace, frame: &FaceFrame| {
            let contact = contact_set(&parts, face, frame, &com, cfg);
            // A flat face's merged facets may rise off its plane beyond the band (a large face
            // of a finely meshed body): its margin is the contact polygon's too.
            let margin = if face.flat {
                required(face).max(cfg.curved_com_margin)
            } else {
                cfg.curved_com_margin
            };
            contact.tilt <= cfg.contact_tilt_tolerance && contact.holds(margin, cfg.contact_band)
        };
        let mut chosen: Vec<(RestingFace, FaceFrame)> = candidates
            .iter()
            .filter(|(f, frame)| f.flat && f.com_margin >= required(f) && settled(f, frame))
            .map(|(f, frame)| {
                (RestingFace { required_margin: required(f), ..f.clone() }, frame.clone())
            })
            .collect();
        if chosen.is_empty() {
            // Round rests: the curved facets under the center of mass, else any such facet.
            for want_flat in [false, true] {
                chosen = candidates
                    .iter()
                    .filter(|(f, frame)| {
                        f.flat == want_flat && f.com_margin > 0.0 && settled(f, frame)
                    })
                    .map(|(f, frame)| {
                        (RestingFace { required_margin: 0.0, ..f.clone() }, frame.clone())
                    })
                    .collect();
                if !chosen.is_empty() {
                    break;
                }
            }
        }
        if chosen.is_empty() {
            return Err(no_rest("its center of mass lies over none of its hull's faces"));
        }
        chosen.sort_by(|(a, _), (b, _)| {
            b.area
                .total_cmp(&a.area)
                .then(a.normal.z.total_cmp(&b.normal.z))
                .then(a.normal.y.total_cmp(&b.normal.y))
                .then(a.normal.x.total_cmp(&b.normal.x))
        });
        let (faces, frames) = chosen.into_iter().unzip();
        let round = round_radius(&parts, &com, scale);
        Ok(Rests {
            object: object.name.clone(),
            config: cfg.clone(),
            com,
            faces,
            frames,
            parts,
            radius: scale,
            round,
        })
    }

    /// The resting faces, largest first.
    pub fn faces(&self) -> &[RestingFace] {
        &self.faces
    }

    /// The center of mass, object frame, meters ([`Object::center_of_mass`]).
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

    /// The pose resting on `face` on `support`, with the object frame's origin at `xy` (meters,
    /// in the support's rectangle frame) and turned by `yaw` (radians, about the support's
    /// normal): the face down on the support's plane, `gap` above it.
    ///
    /// Panics when `support` or `face` is out of range.
    pub fn pose_on(
        &self,
        scene: &Scene,
        support: usize,
        face: usize,
        xy: [Real; 2],
        yaw: Real,
    ) -> Pose {
        let world_from_support = scene.supports[support].world_from_support;
        let rotation =
            UnitQuaternion::from_axis_angle(&Vector3::z_axis(), yaw) * self.frames[face].down;
        let z = self.config.gap + self.faces[face].offset;
        let support_from_obj = Isometry3::from_parts(Translation3::new(xy[0], xy[1], z), rotation);
        Pose::from_isometry(&(world_from_support * support_from_obj))
    }

    /// Is `pose` of `object` a stable rest in `scene`? The support and the face, or why not.
    ///
    /// Checks, in order: a support under the center of mass (its rectangle, grown by the
    /// object's size, holds the center of mass's projection, which lies above its plane; of
    /// several, the one nearest the object's lowest point); the lowest point between
    /// `-penetration_tolerance` and `height_tolerance` above the plane; the face nearest the
    /// support's downward normal within `tilt_tolerance`; the center of mass over that face's
    /// polygon (along the support's normal) by the face's margin; the center of mass over the
    /// support's rectangle by `edge_margin`; no overlap with the support's obstacle deeper than
    /// `penetration_tolerance`, and positive clearance to every other obstacle.
    /// The workspace bounds are not checked. Allocates nothing.
    pub fn rest_of(
        &self,
        scene: &Scene,
        object: &Object,
        pose: &Pose,
    ) -> std::result::Result<Placement, NotARest> {
        let checked = self.check(scene, object, &pose.to_isometry())?;
        Ok(Placement { pose: *pose, support: checked.support, face: checked.face })
    }

    /// Up to `n` seeded random stable rests in `scene`, each collision-free (positive clearance:
    /// it rests at `gap`), with its origin in the workspace and accepted by [`Rests::rest_of`].
    /// Each draw takes a support (by area), a face (uniformly; a uniform orientation for a round
    /// object), a position uniform in the rectangle and a uniform yaw; at most
    /// `n * sample_attempts` draws.
    pub fn sample<R: Rng + ?Sized>(
        &self,
        scene: &Scene,
        object: &Object,
        n: usize,
        rng: &mut R,
    ) -> Vec<Placement> {
        self.sample_where(scene, object, n, rng, &mut |_| true)
    }

    /// [`Rests::sample`] keeping only the rests for which `keep` is true (a support, a region).
    pub fn sample_where<R: Rng + ?Sized>(
        &self,
        scene: &Scene,
        object: &Object,
        n: usize,
        rng: &mut R,
        keep: &mut dyn FnMut(&Placement) -> bool,
    ) -> Vec<Placement> {
        let areas: Vec<Real> = scene.supports.iter().map(|s| s.size[0] * s.size[1]).collect();
        let total: Real = areas.iter().sum();
        if areas.is_empty() || total.is_nan() || total <= 0.0 {
            return Vec::new();
        }
        let mut pick = |rng: &mut R| {
            let mut r = rng.random::<Real>() * total;
            for (i, a) in areas.iter().enumerate() {
                if r < *a {
                    return i;
                }
                r -= a;
            }
            areas.len() - 1
        };
        self.draw(scene, object, n, rng, &mut pick, keep)
    }

    /// [`Rests::sample_where`] on one support: every draw on `support` (index into the
    /// scene's supports), at most `n * sample_attempts` draws. Empty when there is no such
    /// support.
    pub fn sample_on<R: Rng + ?Sized>(
        &self,
        scene: &Scene,
        object: &Object,
        support: usize,
        n: usize,
        rng: &mut R,
        keep: &mut dyn FnMut(&Placement) -> bool,
    ) -> Vec<Placement> {
        if support >= scene.supports.len() {
            return Vec::new();
        }
        // A rest on another support (one the object overhangs onto) is not on this one.
        let keep = &mut |p: &Placement| p.support == support && keep(p);
        self.draw(scene, object, n, rng, &mut |_| support, keep)
    }

    /// The draws of [`Rests::sample_where`], each on the support `pick` gives.
    fn draw<R: Rng + ?Sized>(
        &self,
        scene: &Scene,
        object: &Object,
        n: usize,
        rng: &mut R,
        pick: &mut dyn FnMut(&mut R) -> usize,
        keep: &mut dyn FnMut(&Placement) -> bool,
    ) -> Vec<Placement> {
        let mut res = Vec::with_capacity(n);
        let attempts = n.saturating_mul(self.config.sample_attempts.max(1));
        for _ in 0..attempts {
            if res.len() == n {
                break;
            }
            let support = pick(rng);
            let size = scene.supports[support].size;
            let xy =
                [(rng.random::<Real>() - 0.5) * size[0], (rng.random::<Real>() - 0.5) * size[1]];
            let pose = match self.round {
                Some(_) => {
                    let rotation = crate::sample::uniform_rotation(rng);
                    self.round_pose(scene, support, xy, &rotation)
                }
                None => {
                    let face = rng.random_range(0..self.faces.len());
                    let yaw = rng.random_range(-PI..PI);
                    self.pose_on(scene, support, face, xy, yaw)
                }
            };
            if let Some(placement) = self.accept(scene, object, &pose)
                && keep(&placement)
            {
                res.push(placement);
            }
        }
        res
    }

    /// The stable rest nearest to `pose`: on the support under the pose's origin (the nearest
    /// support plane below it whose rectangle holds the origin's projection), on the face that
    /// needs the least rotation from the pose's orientation, turned by the smallest rotation
    /// that puts that face down (a round object keeps its orientation), with the origin's
    /// position on the support kept. `None` when no support lies under the origin or that rest
    /// collides, leaves the workspace or is not stable.
    pub fn nearest(&self, scene: &Scene, object: &Object, pose: &Pose) -> Option<Placement> {
        let world_from_obj = pose.to_isometry();
        let (support, local) =
            support_under(scene, &Point3::from(world_from_obj.translation.vector))?;
        let world_from_support = scene.supports[support].world_from_support;
        let support_from_obj_rotation =
            world_from_support.rotation.inverse() * world_from_obj.rotation;
        let xy = [local.x, local.y];
        let candidate = match self.round {
            Some(_) => self.round_pose(scene, support, xy, &support_from_obj_rotation),
            None => {
                // The face most nearly down, and the smallest rotation putting it down.
                let down = support_from_obj_rotation.inverse() * -Vector3::z();
                let face = self.nearest_face(&down).0;
                let normal_now = support_from_obj_rotation * self.faces[face].normal;
                let align = UnitQuaternion::rotation_between(&normal_now, &-Vector3::z())
                    .unwrap_or_else(|| UnitQuaternion::from_axis_angle(&Vector3::x_axis(), PI));
                let rotation = align * support_from_obj_rotation;
                let z = self.config.gap + self.faces[face].offset;
                let support_from_obj =
                    Isometry3::from_parts(Translation3::new(xy[0], xy[1], z), rotation);
                Pose::from_isometry(&(world_from_support * support_from_obj))
            }
        };
        self.accept(scene, object, &candidate)
    }

    /// The stable rests with the object's origin over `position`, on the support under it (as
    /// [`Rests::nearest`] finds it): each of the first `max_faces` resting faces (largest
    /// first) down at each of `yaws` (radians about the support's normal, from the face's own
    /// frame), face by face; those that collide, leave the workspace or are not stable left
    /// out. Empty for a round object (its rests are every orientation: [`Rests::nearest`]
    /// keeps one) and where no support lies under `position`.
    pub fn rests_over(
        &self,
        scene: &Scene,
        object: &Object,
        position: &Point3<Real>,
        max_faces: usize,
        yaws: &[Real],
    ) -> Vec<Placement> {
        if self.round.is_some() {
            return Vec::new();
        }
        let Some((support, local)) = support_under(scene, position) else { return Vec::new() };
        let xy = [local.x, local.y];
        let mut res = Vec::new();
        for face in 0..self.faces.len().min(max_faces) {
            for &yaw in yaws {
                let pose = self.pose_on(scene, support, face, xy, yaw);
                res.extend(self.accept(scene, object, &pose));
            }
        }
        res
    }

    /// The placement of `pose` when it passes [`Rests::rest_of`], has positive clearance and its
    /// origin lies in the workspace.
    fn accept(&self, scene: &Scene, object: &Object, pose: &Pose) -> Option<Placement> {
        if !scene.in_workspace(pose) {
            return None;
        }
        let checked = self.check(scene, object, &pose.to_isometry()).ok()?;
        (checked.clearance > 0.0).then_some(Placement {
            pose: *pose,
            support: checked.support,
            face: checked.face,
        })
    }

    /// A round object at `support_from_obj_rotation`, its lowest point `gap` above the support.
    fn round_pose(
        &self,
        scene: &Scene,
        support: usize,
        xy: [Real; 2],
        support_from_obj_rotation: &UnitQuaternion<Real>,
    ) -> Pose {
        let down = support_from_obj_rotation.inverse() * -Vector3::z();
        let z = self.config.gap + support_value(&self.parts, &down);
        let support_from_obj =
            Isometry3::from_parts(Translation3::new(xy[0], xy[1], z), *support_from_obj_rotation);
        Pose::from_isometry(&(scene.supports[support].world_from_support * support_from_obj))
    }

    /// The face whose normal is nearest `down` (object frame, unit), and the angle between them.
    fn nearest_face(&self, down: &Vector3<Real>) -> (usize, Real) {
        let mut best = (0, Real::NEG_INFINITY);
        for (i, f) in self.faces.iter().enumerate() {
            let c = f.normal.dot(down);
            if c > best.1 {
                best = (i, c);
            }
        }
        (best.0, best.1.clamp(-1.0, 1.0).acos())
    }

    /// The checks of [`Rests::rest_of`], with the clearance to every obstacle.
    fn check(
        &self,
        scene: &Scene,
        object: &Object,
        world_from_obj: &Isometry3<Real>,
    ) -> std::result::Result<Checked, NotARest> {
        let cfg = &self.config;
        let com_world = world_from_obj * self.com;
        // The support: its rectangle, grown by the object's size, under the center of mass.
        let mut chosen: Option<(usize, Real, Point3<Real>, Vector3<Real>)> = None;
        for (i, s) in scene.supports.iter().enumerate() {
            let com_local = s.world_from_support.inverse_transform_point(&com_world);
            let reach = self.radius;
            if com_local.z <= 0.0
                || com_local.x.abs() > s.size[0] / 2.0 + reach
                || com_local.y.abs() > s.size[1] / 2.0 + reach
            {
                continue;
            }
            let support_from_obj = s.world_from_support.inv_mul(world_from_obj);
            let down = support_from_obj.rotation.inverse() * -Vector3::z();
            let height = support_from_obj.translation.vector.z - support_value(&self.parts, &down);
            if chosen.is_none_or(|(_, h, _, _)| height.abs() < h.abs()) {
                chosen = Some((i, height, com_local, down));
            }
        }
        let Some((support, height, com_local, down)) = chosen else {
            return Err(NotARest::NoSupportBelow);
        };
        if height > cfg.height_tolerance {
            return Err(NotARest::Above { height });
        }
        if height < -cfg.penetration_tolerance {
            return Err(NotARest::Penetrating { depth: -height });
        }
        let (face, angle) = self.nearest_face(&down);
        if self.round.is_none() {
            if angle > cfg.tilt_tolerance {
                return Err(NotARest::Tilted { angle });
            }
            let f = &self.faces[face];
            let frame = &self.frames[face];
            // The center of mass projected along the support's normal onto the face's plane.
            let t = (f.offset - f.normal.dot(&self.com.coords)) / f.normal.dot(&down);
            let p = self.com.coords + down * t;
            let (pu, pv) = (p.dot(&frame.u), p.dot(&frame.v));
            let margin = frame
                .edges
                .iter()
                .map(|e| e[0] * pu + e[1] * pv - e[2])
                .fold(Real::INFINITY, Real::min);
            if margin < f.required_margin - 1e-9 {
                return Err(NotARest::Unstable { com_margin: margin });
            }
        }
        let size = scene.supports[support].size;
        let margin = (size[0] / 2.0 - com_local.x.abs()).min(size[1] / 2.0 - com_local.y.abs());
        if margin < cfg.edge_margin - 1e-12 {
            return Err(NotARest::Overhangs { margin });
        }
        // Obstacles whose boxes meet the object's: the support's may be touched, no other.
        let support_obstacle = scene.support_obstacle(support);
        let aabb = world_aabb(object, world_from_obj);
        let obstacles = scene.obstacles();
        let mut clearance = Real::INFINITY;
        for leaf in scene.bvh().leaves(|node| node.aabb().intersects(&aabb)) {
            let obstacle = &obstacles[leaf as usize];
            let d = shapes_signed_distance(
                world_from_obj,
                object.collision(),
                &obstacle.world_from_shape,
                &obstacle.shape,
            );
            clearance = clearance.min(d);
            let is_support = support_obstacle.is_none_or(|j| j == leaf as usize);
            if is_support {
                if d < -cfg.penetration_tolerance {
                    return Err(NotARest::Penetrating { depth: -d });
                }
            } else if d <= 0.0 {
                return Err(NotARest::Collides { clearance: d });
            }
        }
        Ok(Checked { support, face, clearance })
    }
}

/// The faces of the hull, facets merged, each with its frame; unfiltered.
fn merged_faces(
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

/// Two unit vectors spanning the plane normal to `n` (unit), with `u x v = n`.
fn plane_basis(n: &Vector3<Real>) -> (Vector3<Real>, Vector3<Real>) {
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
fn convex_polygon(points: &[[Real; 2]]) -> Vec<[Real; 2]> {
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

/// The farthest reach of the parts along `dir` (unit), object frame, meters: the exact support
/// function of the collision geometry.
pub(crate) fn support_value(parts: &[(Isometry3<Real>, SharedShape)], dir: &Vector3<Real>) -> Real {
    parts
        .iter()
        .map(|(iso, shape)| shape_support(iso, shape.as_ref(), dir))
        .fold(Real::MIN, Real::max)
}

/// The farthest reach of one shape at `iso` along `dir`.
pub(crate) fn shape_support(iso: &Isometry3<Real>, shape: &dyn Shape, dir: &Vector3<Real>) -> Real {
    if let Some(map) = shape.as_support_map() {
        let local = iso.inverse_transform_vector(dir);
        return dir.dot(&(iso * map.local_support_point(&local)).coords);
    }
    if let Some(compound) = shape.as_compound() {
        return compound
            .shapes()
            .iter()
            .map(|(sub, part)| shape_support(&(iso * sub), part.as_ref(), dir))
            .fold(Real::MIN, Real::max);
    }
    let aabb = shape.compute_aabb(iso);
    (0..8)
        .map(|k| {
            let corner =
                Vector3::from_fn(|i, _| if k >> i & 1 == 1 { aabb.maxs[i] } else { aabb.mins[i] });
            dir.dot(&corner)
        })
        .fold(Real::MIN, Real::max)
}

/// Points whose hull is `shape` at `iso`: the corners of polyhedra, the tessellation of curved
/// shapes (points on the surface, `segments` per turn).
fn push_hull_points(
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

/// Points per rim of a cylinder in a contact set.
const CONTACT_RIM_POINTS: usize = 128;

/// Smallest area of a contact polygon, square meters; below it the contact is a point or a
/// segment.
const MIN_CONTACT_AREA: Real = 1e-8;

/// What touches a support with a face down: the points of the geometry within
/// `contact_band` of the face's plane, as seen in the face's frame.
struct Contact {
    /// Angle between the face's plane and the plane fitted through the points, radians (0 when
    /// they span no plane).
    tilt: Real,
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
    fn holds(&self, margin: Real, reach: Real) -> bool {
        match self.inside {
            Some(inside) => inside >= margin,
            None => self.round && self.distance <= reach,
        }
    }
}

/// The contact set of `face` down: vertices of boxes and polyhedra, points around the rims of
/// cylinders and the lowest points of balls and capsule caps (the exact contacts of those),
/// within `cfg.contact_band` of the face's plane.
fn contact_set(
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

/// The eight corners of a box of half extents `h`, its own frame.
fn cuboid_corners(h: &Vector3<Real>) -> impl Iterator<Item = Point3<Real>> + '_ {
    (0..8).map(move |k: usize| {
        let s = |i: usize| if k >> i & 1 == 1 { 1.0 } else { -1.0 };
        Point3::new(s(0) * h.x, s(1) * h.y, s(2) * h.z)
    })
}

/// `n` points around each rim of a cylinder, its own frame (parry's: axis along y), the two
/// rims' points interleaved.
fn cylinder_rims(radius: Real, half_height: Real, n: usize) -> impl Iterator<Item = Point3<Real>> {
    (0..n).flat_map(move |k| {
        let a = TAU * k as Real / n as Real;
        let (x, z) = (radius * a.cos(), radius * a.sin());
        [Point3::new(x, -half_height, z), Point3::new(x, half_height, z)]
    })
}

fn polygon_area(hull: &[[Real; 2]]) -> Real {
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
fn inside_distance(hull: &[[Real; 2]], c: &[Real; 2]) -> Real {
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
fn distance_to_points(hull: &[[Real; 2]], c: &[Real; 2]) -> Real {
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
fn fitted_tilt(points: &[([Real; 3], bool)]) -> Real {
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

/// The radius when every part is a ball centered at the center of mass.
fn round_radius(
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

fn check_config(cfg: &RestConfig) -> Result<()> {
    let bad = |field: &'static str, value: String, reason: &'static str| {
        Err(Error::InvalidConfig { config: "RestConfig", field, value, reason })
    };
    let non_negative = [
        ("min_com_margin", cfg.min_com_margin),
        ("min_tip_angle", cfg.min_tip_angle),
        ("tilt_tolerance", cfg.tilt_tolerance),
        ("coplanar_angle", cfg.coplanar_angle),
        ("contact_band", cfg.contact_band),
        ("contact_tilt_tolerance", cfg.contact_tilt_tolerance),
        ("curved_com_margin", cfg.curved_com_margin),
        ("edge_margin", cfg.edge_margin),
        ("penetration_tolerance", cfg.penetration_tolerance),
    ];
    for (field, value) in non_negative {
        if !value.is_finite() || value < 0.0 {
            return bad(field, value.to_string(), "must be finite and at least 0");
        }
    }
    if !cfg.gap.is_finite() || cfg.gap <= 0.0 {
        return bad("gap", cfg.gap.to_string(), "must be positive");
    }
    if !cfg.height_tolerance.is_finite() || cfg.height_tolerance < cfg.gap {
        return bad("height_tolerance", cfg.height_tolerance.to_string(), "must be at least gap");
    }
    if cfg.min_tip_angle >= PI / 2.0 {
        return bad("min_tip_angle", cfg.min_tip_angle.to_string(), "must be below pi / 2");
    }
    if cfg.coplanar_angle >= PI / 2.0 {
        return bad("coplanar_angle", cfg.coplanar_angle.to_string(), "must be below pi / 2");
    }
    if cfg.curve_segments < 8 {
        return bad("curve_segments", cfg.curve_segments.to_string(), "must be at least 8");
    }
    Ok(())
}

/// The support under `point`: the nearest support plane below it whose rectangle holds its
/// projection, and the point in that support's frame.
fn support_under(scene: &Scene, point: &Point3<Real>) -> Option<(usize, Vector3<Real>)> {
    let mut best: Option<(usize, Vector3<Real>)> = None;
    for (i, s) in scene.supports.iter().enumerate() {
        let local = s.world_from_support.inverse_transform_point(point);
        let inside =
            local.x.abs() <= s.size[0] / 2.0 && local.y.abs() <= s.size[1] / 2.0 && local.z > 0.0;
        if inside && best.is_none_or(|(_, b)| local.z < b.z) {
            best = Some((i, local.coords));
        }
    }
    best
}

#[cfg(test)]
mod tests;
