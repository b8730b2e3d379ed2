//! The sampler's steps (see the [module docs](super)): random draws up front, one record per
//! surface point, then the candidates of each point evaluated in parallel (contacts along the
//! inward normal, friction cones, approach directions, the hand's collisions), scored, sorted,
//! deduplicated, and the width of each grasp kept found by bisection.

use nalgebra::{Matrix3, Vector3};
use parry3d_f64::query::intersection_test;
use parry3d_f64::shape::Cuboid;
use pomnetf_geometry::Object;
use pomnetf_geometry::math::{Isometry3, Point3, Real, Rotation3, Translation3, UnitQuaternion};
use rand::Rng;
use rayon::prelude::*;

use super::surface::Surface;
use super::{Grasp, GraspConfig, Gripper, center_of_mass};

/// Antipodal grasps of `object` for `gripper`, collision-free with the object, sorted by score,
/// best first, near-duplicates removed (see the [module docs](crate::grasp) for the steps).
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
pub(super) fn dedup_sorted(sorted: Vec<Grasp>, cfg: &GraspConfig) -> Vec<Grasp> {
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
pub(super) fn perpendicular_basis(axis: &Vector3<Real>) -> (Vector3<Real>, Vector3<Real>) {
    // Start from the coordinate axis least aligned with `axis`.
    let k = axis.iamin();
    let mut helper = Vector3::zeros();
    helper[k] = 1.0;
    let e1 = (helper - axis * axis.dot(&helper)).normalize();
    let e2 = axis.cross(&e1);
    (e1, e2)
}
