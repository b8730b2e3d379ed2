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
//!
//! Files: this one holds the types (hand, settings, grasp) and the frames of a held object;
//! `sampler.rs` the steps above; `surface.rs` the surface mesh's points and ray casts;
//! `cache.rs` the cache file.

use std::path::Path;

use nalgebra::Vector3;
use parry3d_f64::shape::Cuboid;
use pomnetf_geometry::Object;
use pomnetf_geometry::check::{self, SettingError};
use pomnetf_geometry::math::{Isometry3, Point3, Real};
use rand::SeedableRng;
use serde::{Deserialize, Serialize};

use crate::error::Result;

mod cache;
mod sampler;
mod surface;

pub use cache::{CachedGrasps, cache_key, cache_path};
pub use sampler::{SHAPE_CLEARANCE, TOUCH_RESOLUTION, sample_grasps};

#[cfg(test)]
use sampler::{dedup_sorted, perpendicular_basis};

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

#[cfg(test)]
mod tests;
