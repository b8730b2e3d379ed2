//! Antipodal grasps of a parallel-jaw hand on an object's surface (SPEC.md §4).
//!
//! The paper takes its grasps from Contact-GraspNet, a pretrained network we cannot ship; this is
//! an analytic sampler in its place, with the same output: grasps sorted by a stability score.
//!
//! Main entry points:
//! - [`sample_grasps`]: antipodal grasps of an [`Object`] for a [`Gripper`], collision-free with
//!   the object, scored and sorted best first; random draws from the caller's RNG.
//! - [`cached_grasps`]: the same for a seed, read from a JSON file per object when its key
//!   (object digest, gripper, config, seed) matches, sampled and written atomically otherwise.
//! - [`world_from_hand`], [`world_from_obj`], [`obj_from_grasp`]: the transforms between the
//!   world, object and hand (tcp) frames.
//!
//! Specific pieces:
//! - [`sample_grasps_seeded`]: [`sample_grasps`] with the RNG [`cached_grasps`] uses.
//! - [`Gripper::panda`], [`Gripper::boxes`], [`Gripper::finger_sweeps`]: the hand's dimensions,
//!   its collision boxes, and what its fingers sweep when they close.
//! - [`center_of_mass`]: the point the score measures closeness to.
//! - [`cache_key`], [`cache_path`]: where and under which key [`cached_grasps`] stores grasps.
//!
//! # Frames
//!
//! A grasp is the pose `obj_from_grasp` of the hand's tool frame (the `panda_hand_tcp` frame of
//! `data/robots/panda/panda.urdf`) in the object frame. In the tool frame, z is the approach
//! direction (out of the palm, toward the object), y is the axis along which the fingers close,
//! and the origin lies between the fingertip pads. The two contacts lie on the tool y axis, at
//! `-span / 2` and `+span / 2` ([`Grasp::span`], their distance); the fingers hold the object
//! at the grasp's `width`, their first touch closing (step 4).
//!
//! # The sampler
//!
//! 1. `n_points` seeded, area-weighted points on the object's surface mesh, each with the outward
//!    normal n of its triangle. On an object built from overlapping parts, points inside another
//!    part are dropped.
//! 2. A ray from each point p along -n through the object. Each place where it leaves the
//!    object within the hand's reach (crossings of the surface mesh; faces inside other parts
//!    are ignored) is an opposite contact q: the first is the far side of the wall at p, later
//!    ones the far sides of what lies beyond a gap (across a cup, not only through its wall).
//!    A pair is kept when its distance (the span) is at most `max_opening - width_margin` and
//!    the grasp axis lies inside the Coulomb friction cone (half-angle atan(mu)) at both contacts.
//! 3. `n_rotations` approach directions about the grasp axis, evenly spaced from a seeded phase.
//!    The hand is placed with its tool frame at the contacts' midpoint, fingers open to
//!    span + `clearance` (at most `max_opening`), and kept when the palm misses both the
//!    object's collision shapes and its surface mesh, and the fingers miss the collision
//!    shapes. Where the fingers meet the collision shapes (convex pieces are often thicker than
//!    a cup's wall), wider openings are tried, in steps of half the clearance, as long as what
//!    each finger sweeps closing back to span + clearance misses the surface mesh: the fingers
//!    close on the contacts, not on something in front of them.
//! 4. The grasp's width, the opening at which the hand holds the object, is the fingers' first
//!    touch closing from that opening: the narrowest opening whose sweep misses both the
//!    collision shapes and the surface mesh, by bisection. Pads flat on the contacts stop at
//!    their distance; a pad whose edge meets a rounded wall first (a bottle's body, within the
//!    friction cone) stops there, as a real gripper closing under force does, and no finger
//!    lies inside the object it carries.
//! 5. Score = (1 - `com_weight`) * antipodality + `com_weight` * centrality, both in [0, 1]:
//!    antipodality is 1 - (the larger contact angle) / atan(mu), centrality is
//!    1 - (distance of the grasp center to [`center_of_mass`]) / (half the bounding-box diagonal).
//! 6. Sorted best first; a grasp within `dedup_distance` and `dedup_angle` of a better one (also
//!    after the hand's 180-degree symmetry about its approach axis) is dropped.
//!
//! Randomness is drawn up front, one record per surface point, and the candidates are evaluated
//! in parallel and collected in order: the same RNG state gives the same grasps whatever the
//! thread count.

use std::path::Path;

use nalgebra::{Matrix3, Vector3};
use parry3d_f64::query::intersection_test;
use parry3d_f64::shape::Cuboid;
use pomnetf_geometry::Object;
use pomnetf_geometry::check::{self, SettingError};
use pomnetf_geometry::math::{Isometry3, Point3, Real, Rotation3, Translation3, UnitQuaternion};
use rand::{Rng, SeedableRng};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use crate::error::Result;

mod cache;
mod surface;

pub use cache::{CachedGrasps, cache_key, cache_path};

use surface::Surface;

/// Antipodal grasps of `object` for `gripper`, collision-free with the object, sorted by score,
/// best first, near-duplicates removed (see the [module docs](self) for the steps).
///
/// The random draws (surface points, approach phases) come from `rng`, all before the parallel
/// evaluation, so the result depends on the RNG's state only. An object too wide for the hand
/// everywhere gives an empty list.
pub fn sample_grasps<R: Rng + ?Sized>(
    object: &Object,
    gripper: &Gripper,
    cfg: &GraspConfig,
    rng: &mut R,
) -> Vec<Grasp> {
    let draws: Vec<Draw> = (0..cfg.n_points)
        .map(|_| Draw { area: rng.random(), u: rng.random(), v: rng.random(), phase: rng.random() })
        .collect();
    sample_from_draws(object, gripper, cfg, &draws)
}

/// [`sample_grasps`] with `ChaCha8Rng::seed_from_u64(seed)`, the RNG [`cached_grasps`] uses.
pub fn sample_grasps_seeded(
    object: &Object,
    gripper: &Gripper,
    cfg: &GraspConfig,
    seed: u64,
) -> Vec<Grasp> {
    sample_grasps(object, gripper, cfg, &mut rand_chacha::ChaCha8Rng::seed_from_u64(seed))
}

/// The grasps of `object` for `seed` from the cache file in `cache_dir` when its key matches
/// ([`cache_key`]); otherwise sampled with [`sample_grasps_seeded`] and written to the file
/// ([`cache_path`]) atomically. An unreadable or stale file is replaced; only a failure to write
/// is an error. The format is in `docs/formats.md`.
pub fn cached_grasps(
    cache_dir: &Path,
    object: &Object,
    gripper: &Gripper,
    cfg: &GraspConfig,
    seed: u64,
) -> Result<CachedGrasps> {
    cache::load_or_sample(cache_dir, object, gripper, cfg, seed)
}

/// The grasps of `object` for `seed` from the cache file in `cache_dir`, never sampled: an
/// error naming the file when it is missing or unreadable, or when its key is not
/// [`cache_key`] of these inputs (stale).
pub fn stored_grasps(
    cache_dir: &Path,
    object: &Object,
    gripper: &Gripper,
    cfg: &GraspConfig,
    seed: u64,
) -> Result<CachedGrasps> {
    cache::load(cache_dir, object, gripper, cfg, seed)
}

/// The hand's (tcp) pose in the world when it holds an object at `world_from_obj` with `grasp`.
pub fn world_from_hand(world_from_obj: &Isometry3<Real>, grasp: &Grasp) -> Isometry3<Real> {
    world_from_obj * grasp.obj_from_grasp
}

/// The object's pose in the world when the hand (tcp) at `world_from_hand` holds it with `grasp`.
pub fn world_from_obj(world_from_hand: &Isometry3<Real>, grasp: &Grasp) -> Isometry3<Real> {
    world_from_hand * grasp.obj_from_grasp.inverse()
}

/// The grasp transform `obj_from_grasp` of a hand (tcp) at `world_from_hand` on an object at
/// `world_from_obj`.
pub fn obj_from_grasp(
    world_from_obj: &Isometry3<Real>,
    world_from_hand: &Isometry3<Real>,
) -> Isometry3<Real> {
    world_from_obj.inv_mul(world_from_hand)
}

/// The center of mass the score measures against, object frame, for uniform density:
/// [`Object::center_of_mass`] (the volume centroid of the surface mesh when that is one closed
/// mesh, otherwise of the collision shapes), the one the stable rests of
/// `pomnetf_geometry::placement` use too.
pub fn center_of_mass(object: &Object) -> Point3<Real> {
    object.center_of_mass()
}

/// A parallel-jaw hand: its opening and its collision boxes, stated in the tool (tcp) frame.
///
/// The tool frame (`panda_hand_tcp` in our URDF): z is the approach direction, pointing out of
/// the palm toward the object; y is the fingers' closing axis; the origin lies between the
/// fingertip pads. Plain data without invariants; [`Gripper::panda`] gives the Franka hand.
#[derive(Debug, Clone, PartialEq)]
pub struct Gripper {
    /// The widest finger opening (distance between the fingers' inner faces), meters.
    /// Panda: 0.08.
    pub max_opening: Real,
    /// Half-extents of the palm box along the tool x, y, z axes, meters.
    /// Panda: (0.0367, 0.10725, 0.051).
    pub palm_half_extents: Vector3<Real>,
    /// Center of the palm box, tool frame, meters. Panda: (0, -0.00175, -0.0834) (the palm's
    /// top face at z = -0.0324).
    pub palm_center: Vector3<Real>,
    /// Half-extents of each finger box along the tool x, y, z axes, meters.
    /// Panda: (0.0155, 0.01575, 0.0319).
    pub finger_half_extents: Vector3<Real>,
    /// Tool-frame z of the finger boxes' centers, meters; at opening w their centers are at
    /// y = -(w/2 + `finger_half_extents.y`) and +(w/2 + `finger_half_extents.y`), so that the
    /// inner faces are w apart. Panda: -0.018 (the fingertips reach z = 0.0139).
    pub finger_center_z: Real,
}

/// Settings of the sampler. Every default is physical and stated with its unit; `Default` gives
/// them all.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GraspConfig {
    /// Surface points drawn; each is the first contact of the grasp axis along its inward
    /// normal (with one opposite contact per place the axis leaves the object). Default 512.
    pub n_points: usize,
    /// Approach directions tried about each grasp axis, evenly spaced. Default 8.
    pub n_rotations: usize,
    /// Coulomb friction coefficient mu at the contacts (rubber pads on household objects);
    /// the friction cone's half-angle is atan(mu). Dimensionless, default 0.5 (26.6 degrees).
    pub friction: Real,
    /// How much wider than the grasp the fingers open before closing, meters: the hand is
    /// checked for collisions with the fingers open to the contacts' distance + clearance
    /// (half of it on each side), at most to the gripper's `max_opening`, or wider in steps of
    /// half this where the collision shapes need it (see the [module docs](self)).
    /// Default 0.01.
    pub clearance: Real,
    /// A grasp's contacts are at most the gripper's `max_opening` less this apart, meters.
    /// Default 0.003.
    pub width_margin: Real,
    /// Weight of the centrality term in the score; antipodality gets 1 - this. In [0, 1],
    /// default 0.5.
    pub com_weight: Real,
    /// Grasps whose tool origins are closer than this, meters, and whose orientations differ by
    /// less than `dedup_angle` are duplicates; the better one stays. Default 0.005.
    pub dedup_distance: Real,
    /// See `dedup_distance`; radians, default 0.2 (11.5 degrees).
    pub dedup_angle: Real,
}

impl GraspConfig {
    /// Refuses settings outside their stated ranges: at least one point and one rotation, a
    /// positive friction, lengths and angles at least 0, `com_weight` in [0, 1].
    pub fn check(&self) -> std::result::Result<(), SettingError> {
        check::at_least("n_points", self.n_points, 1)?;
        check::at_least("n_rotations", self.n_rotations, 1)?;
        check::positive("friction", self.friction)?;
        check::non_negative("clearance", self.clearance)?;
        check::non_negative("width_margin", self.width_margin)?;
        check::within("com_weight", self.com_weight, 0.0, 1.0)?;
        check::non_negative("dedup_distance", self.dedup_distance)?;
        check::non_negative("dedup_angle", self.dedup_angle)
    }
}

impl Default for GraspConfig {
    fn default() -> GraspConfig {
        GraspConfig {
            n_points: 512,
            n_rotations: 8,
            friction: 0.5,
            clearance: 0.01,
            width_margin: 0.003,
            com_weight: 0.5,
            dedup_distance: 0.005,
            dedup_angle: 0.2,
        }
    }
}

/// One grasp of an object. All poses and points are in the object frame.
#[derive(Debug, Clone, PartialEq)]
pub struct Grasp {
    /// The hand's tool (tcp) pose in the object frame; its origin is the contacts' midpoint.
    pub obj_from_grasp: Isometry3<Real>,
    /// Finger opening at which the hand holds the object, meters: where the fingers, closing
    /// from `opening`, first touch the object's collision shapes or surface mesh (within
    /// [`TOUCH_RESOLUTION`] above it). The contacts' distance where the pads lie flat on the
    /// surface there; wider where a pad's edge meets a rounded or sloped wall first, so that
    /// no finger lies inside the object it holds. Never below the contacts' distance
    /// ([`Grasp::span`]), never above `opening`.
    pub width: Real,
    /// Finger opening at which the hand was checked collision-free, meters: the contacts'
    /// distance + clearance (at most the gripper's `max_opening`), or wider where the
    /// collision shapes needed it.
    pub opening: Real,
    /// Stability score in [0, 1], higher is better (see the [module docs](self)).
    pub score: Real,
    /// The contacts: `contacts[0]` under the finger on the tool's -y side, `contacts[1]` on +y.
    pub contacts: [Point3<Real>; 2],
    /// Angle between each finger's closing direction and the inward surface normal at its
    /// contact, radians; at most atan(mu).
    pub contact_angles: [Real; 2],
    /// Distance from the grasp center to [`center_of_mass`], meters.
    pub com_distance: Real,
}

impl Grasp {
    /// Distance between the two contacts, meters: the object's extent along the closing axis
    /// between the rays' surface points (at most `width`).
    pub fn span(&self) -> Real {
        (self.contacts[1] - self.contacts[0]).norm()
    }
}

impl Gripper {
    /// The Franka Emika Panda hand: 0.08 m opening, and the boxes of the field docs, which are
    /// the hand's and fingers' collision boxes of `data/robots/panda/panda.urdf` (the official
    /// hand and finger meshes inside them with a 5 mm margin, but for the fingers' inner faces,
    /// which are the pads; a test keeps the two the same).
    pub fn panda() -> Gripper {
        Gripper {
            max_opening: 0.08,
            palm_half_extents: Vector3::new(0.0367, 0.10725, 0.051),
            palm_center: Vector3::new(0.0, -0.00175, -0.0834),
            finger_half_extents: Vector3::new(0.0155, 0.01575, 0.0319),
            finger_center_z: -0.018,
        }
    }

    /// The hand's collision boxes with the fingers open to `opening` meters, as
    /// `(tcp_from_box, box)`: the palm, the finger on the -y side, the finger on the +y side.
    pub fn boxes(&self, opening: Real) -> [(Isometry3<Real>, Cuboid); 3] {
        let finger_y = opening / 2.0 + self.finger_half_extents.y;
        let at = |x: Real, y: Real, z: Real| Isometry3::translation(x, y, z);
        let p = self.palm_center;
        [
            (at(p.x, p.y, p.z), Cuboid::new(self.palm_half_extents)),
            (at(0.0, -finger_y, self.finger_center_z), Cuboid::new(self.finger_half_extents)),
            (at(0.0, finger_y, self.finger_center_z), Cuboid::new(self.finger_half_extents)),
        ]
    }

    /// The regions the fingers sweep closing from opening `from` to opening `to` (meters,
    /// `to <= from`), as `(tcp_from_box, box)`: the finger on the -y side, then the one on +y.
    pub fn finger_sweeps(&self, from: Real, to: Real) -> [(Isometry3<Real>, Cuboid); 2] {
        let h = self.finger_half_extents;
        // A finger at opening u covers |y| in [u/2, u/2 + 2 h.y]; the sweep covers the union.
        let half_y = (from - to) / 4.0 + h.y;
        let center_y = (to / 2.0 + from / 2.0 + 2.0 * h.y) / 2.0;
        let sweep = Cuboid::new(Vector3::new(h.x, half_y, h.z));
        [
            (Isometry3::translation(0.0, -center_y, self.finger_center_z), sweep),
            (Isometry3::translation(0.0, center_y, self.finger_center_z), sweep),
        ]
    }

    /// The widest grasp the hand takes with `margin` meters to spare, meters.
    pub fn max_grasp_width(&self, margin: Real) -> Real {
        self.max_opening - margin
    }
}

/// The random numbers of one surface point, all in [0, 1).
#[derive(Debug, Clone, Copy)]
struct Draw {
    /// Picks the triangle, by area.
    area: Real,
    /// Barycentric coordinates in the triangle (folded into it when u + v > 1).
    u: Real,
    v: Real,
    /// Phase of the approach directions, in units of their spacing.
    phase: Real,
}

/// Contacts closer than this are no grasp (a fold of the surface, not a wall), meters.
const MIN_WIDTH: Real = 5e-4;

/// The clearance the hand's boxes keep from the object's collision shapes and its surface at
/// a grasp's opening (and what the fingers sweep closing), meters: a finger flush with another
/// part's face (a clamp's thicker pivot beside the jaw it closes on) is refused.
pub const SHAPE_CLEARANCE: Real = 5e-4;

/// How close above the first touch a grasp's `width` is, meters: the bisection's resolution.
pub const TOUCH_RESOLUTION: Real = 5e-5;

/// Below this many surface points the candidates are evaluated on the calling thread.
const PAR_MIN_POINTS: usize = 32;

/// The sampler's steps 2-6 on pre-drawn random numbers.
fn sample_from_draws(
    object: &Object,
    gripper: &Gripper,
    cfg: &GraspConfig,
    draws: &[Draw],
) -> Vec<Grasp> {
    let Some(surface) = Surface::new(object) else { return Vec::new() };
    let ctx = Context {
        object,
        surface: &surface,
        cfg,
        max_width: gripper.max_grasp_width(cfg.width_margin),
        cone: cfg.friction.max(0.0).atan(),
        com: center_of_mass(object),
        half_diagonal: object.aabb().half_extents().norm().max(1e-9),
        gripper,
    };
    let per_point: Vec<Vec<Grasp>> = if draws.len() >= PAR_MIN_POINTS {
        draws.par_iter().map(|draw| ctx.grasps_at(draw)).collect()
    } else {
        draws.iter().map(|draw| ctx.grasps_at(draw)).collect()
    };
    let mut res: Vec<Grasp> = per_point.into_iter().flatten().collect();
    // A stable sort: equal scores keep the order of their draws.
    res.sort_by(|a, b| b.score.total_cmp(&a.score));
    let mut res = dedup_sorted(res, cfg);
    // The width (step 4) of the grasps kept only: it takes a bisection, and neither the
    // score nor the dedup depends on it.
    let width = |g: &mut Grasp| g.width = ctx.first_touch(&g.obj_from_grasp, g.span(), g.opening);
    if res.len() >= PAR_MIN_POINTS {
        res.par_iter_mut().for_each(width);
    } else {
        res.iter_mut().for_each(width);
    }
    res
}

/// What the evaluation of one surface point needs.
#[derive(Debug)]
struct Context<'a> {
    object: &'a Object,
    surface: &'a Surface<'a>,
    gripper: &'a Gripper,
    cfg: &'a GraspConfig,
    max_width: Real,
    /// Half-angle of the friction cone, radians.
    cone: Real,
    com: Point3<Real>,
    half_diagonal: Real,
}

impl Context<'_> {
    /// The collision-free grasps whose first contact is the point of `draw`.
    fn grasps_at(&self, draw: &Draw) -> Vec<Grasp> {
        let mut res = Vec::new();
        let Some((p, triangle)) = self.surface.point(draw.area, draw.u, draw.v) else {
            return res;
        };
        let n1 = self.surface.normal(triangle);
        let mut exits = Vec::new();
        self.surface.exits(&p, &-n1, self.max_width, &mut exits);
        for (q, opposite) in exits {
            self.grasps_across(&p, &n1, &q, &self.surface.normal(opposite), draw.phase, &mut res);
        }
        res
    }

    /// The collision-free grasps with contacts `p` and `q`, outward normals `n1` and `n2`, and
    /// approach directions starting at `phase` (in units of their spacing), into `out`.
    fn grasps_across(
        &self,
        p: &Point3<Real>,
        n1: &Vector3<Real>,
        q: &Point3<Real>,
        n2: &Vector3<Real>,
        phase: Real,
        out: &mut Vec<Grasp>,
    ) {
        let span = (q - p).norm();
        if !(MIN_WIDTH..=self.max_width).contains(&span) {
            return;
        }
        // The finger at p pushes along +axis, the one at q along -axis; each force must lie in
        // the friction cone about the inward normal there.
        let axis = (q - p) / span;
        let contact_angles = [angle_between(&axis, &-n1), angle_between(&-axis, &-n2)];
        if contact_angles.iter().any(|&a| a.is_nan() || a > self.cone) {
            return;
        }
        let center = p + (q - p) / 2.0;
        let com_distance = (center - self.com).norm();
        let antipodality = if self.cone > 0.0 {
            (1.0 - contact_angles[0].max(contact_angles[1]) / self.cone).clamp(0.0, 1.0)
        } else {
            1.0
        };
        let centrality = (1.0 - com_distance / self.half_diagonal).clamp(0.0, 1.0);
        let w = self.cfg.com_weight;
        let score = (1.0 - w) * antipodality + w * centrality;

        // Openings to try, narrowest first: span + clearance, then wider in steps of half the
        // clearance up to the gripper's opening, so that fingers closing on a thin wall can clear
        // collision shapes that are thicker than the surface (convex pieces around a cup's wall).
        // What a finger sweeps closing to span + clearance must miss the surface mesh: the
        // fingers close on the contacts, not on something in front of them.
        let min_opening = (span + self.cfg.clearance).min(self.gripper.max_opening);
        let step = (self.cfg.clearance / 2.0).max(1e-3);
        let n_openings = 1 + ((self.gripper.max_opening - min_opening) / step).ceil() as usize;
        let openings =
            (0..n_openings).map(|k| (min_opening + k as Real * step).min(self.gripper.max_opening));
        let palm = &self.gripper.boxes(min_opening)[0];
        let (e1, e2) = perpendicular_basis(&axis);
        let n_rotations = self.cfg.n_rotations;
        for k in 0..n_rotations {
            let phi = std::f64::consts::TAU * (k as Real + phase) / n_rotations as Real;
            let approach = e1 * phi.cos() + e2 * phi.sin();
            let x = axis.cross(&approach);
            let rotation =
                Rotation3::from_matrix_unchecked(Matrix3::from_columns(&[x, axis, approach]));
            let obj_from_grasp = Isometry3::from_parts(
                Translation3::from(center.coords),
                UnitQuaternion::from_rotation_matrix(&rotation),
            );
            if self.meets_shapes(&obj_from_grasp, palm) || self.meets_mesh(&obj_from_grasp, palm) {
                continue;
            }
            let mut found = None;
            for opening in openings.clone() {
                let sweeps = self.gripper.finger_sweeps(opening, min_opening);
                if sweeps.iter().any(|sweep| self.meets_mesh(&obj_from_grasp, sweep)) {
                    // A wider opening only sweeps more.
                    break;
                }
                let [_, left, right] = self.gripper.boxes(opening);
                if !self.meets_shapes(&obj_from_grasp, &left)
                    && !self.meets_shapes(&obj_from_grasp, &right)
                {
                    found = Some(opening);
                    break;
                }
            }
            let Some(opening) = found else { continue };
            out.push(Grasp {
                obj_from_grasp,
                // The first touch, computed for the grasps kept (`sample_from_draws`).
                width: span,
                opening,
                score,
                contacts: [*p, *q],
                contact_angles,
                com_distance,
            });
        }
    }

    /// The opening at which the fingers, closing from `opening` with the tool frame at
    /// `obj_from_grasp`, first touch the object (its collision shapes or its surface mesh):
    /// the narrowest opening whose sweep from `opening` misses both, found by bisection to
    /// [`TOUCH_RESOLUTION`] from the side that misses; `span` (the contacts' distance) where
    /// the pads meet nothing before the contacts. A pad flat on the contacts stops there; one
    /// over a rounded or sloped wall stops where its edge meets the wall, not inside it.
    fn first_touch(&self, obj_from_grasp: &Isometry3<Real>, span: Real, opening: Real) -> Real {
        let touches = |to: Real| {
            self.gripper.finger_sweeps(opening, to).iter().any(|sweep| {
                let at = obj_from_grasp * sweep.0;
                let meets = |shape: &dyn parry3d_f64::shape::Shape| {
                    intersection_test(&at, &sweep.1, &Isometry3::identity(), shape).unwrap_or(true)
                };
                meets(self.object.collision().as_ref()) || meets(self.surface.mesh())
            })
        };
        if !touches(span) {
            return span;
        }
        // touches(lo), !touches(hi): the fingers at `opening` miss the grown checks above.
        let (mut lo, mut hi) = (span, opening);
        while hi - lo > TOUCH_RESOLUTION {
            let mid = (lo + hi) / 2.0;
            if touches(mid) {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        hi
    }

    /// Whether a box of the hand, `(tcp_from_box, box)`, with the tool frame at
    /// `obj_from_grasp` comes within [`SHAPE_CLEARANCE`] of the object's collision shapes (the
    /// box is grown by it, so a finger flush with a face of another part is a contact, not a
    /// miss decided by rounding). A pair of shapes parry cannot test counts as an intersection.
    fn meets_shapes(
        &self,
        obj_from_grasp: &Isometry3<Real>,
        (tcp_from_box, cuboid): &(Isometry3<Real>, Cuboid),
    ) -> bool {
        let collision = self.object.collision().as_ref();
        let grown = Cuboid::new(cuboid.half_extents.add_scalar(SHAPE_CLEARANCE));
        intersection_test(
            &(obj_from_grasp * tcp_from_box),
            &grown,
            &Isometry3::identity(),
            collision,
        )
        .unwrap_or(true)
    }

    /// Whether a box of the hand, as in [`Context::meets_shapes`] (grown by the same
    /// clearance), meets the surface mesh.
    fn meets_mesh(
        &self,
        obj_from_grasp: &Isometry3<Real>,
        (tcp_from_box, cuboid): &(Isometry3<Real>, Cuboid),
    ) -> bool {
        let mesh = self.surface.mesh();
        let grown = Cuboid::new(cuboid.half_extents.add_scalar(SHAPE_CLEARANCE));
        intersection_test(&(obj_from_grasp * tcp_from_box), &grown, &Isometry3::identity(), mesh)
            .unwrap_or(true)
    }
}

/// Removes the grasps (sorted best first) within the dedup thresholds of a better one.
fn dedup_sorted(sorted: Vec<Grasp>, cfg: &GraspConfig) -> Vec<Grasp> {
    // |q1 . q2| > cos(angle / 2) means the rotations differ by less than `angle`.
    let min_dot = (cfg.dedup_angle / 2.0).cos();
    let flip = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), std::f64::consts::PI);
    let mut kept: Vec<(Point3<Real>, UnitQuaternion<Real>, UnitQuaternion<Real>)> = Vec::new();
    let mut res = Vec::new();
    for grasp in sorted {
        let origin = Point3::from(grasp.obj_from_grasp.translation.vector);
        let rotation = grasp.obj_from_grasp.rotation;
        let duplicate = kept.iter().any(|(o, r, r_flipped)| {
            (o - origin).norm() < cfg.dedup_distance
                && (r.coords.dot(&rotation.coords).abs() > min_dot
                    || r_flipped.coords.dot(&rotation.coords).abs() > min_dot)
        });
        if !duplicate {
            kept.push((origin, rotation, rotation * flip));
            res.push(grasp);
        }
    }
    res
}

/// The angle between two unit vectors, radians.
fn angle_between(a: &Vector3<Real>, b: &Vector3<Real>) -> Real {
    a.dot(b).clamp(-1.0, 1.0).acos()
}

/// Two unit vectors that make (e1, e2, axis) a right-handed orthonormal basis, for a unit `axis`.
fn perpendicular_basis(axis: &Vector3<Real>) -> (Vector3<Real>, Vector3<Real>) {
    // Start from the coordinate axis least aligned with `axis`.
    let k = axis.iamin();
    let mut helper = Vector3::zeros();
    helper[k] = 1.0;
    let e1 = (helper - axis * axis.dot(&helper)).normalize();
    let e2 = axis.cross(&e1);
    (e1, e2)
}

#[cfg(test)]
mod tests;
