//! Queries on rests: the pose on a face, whether a pose is a rest, the nearest rest, the rests
//! over a point.

use std::f64::consts::PI;

use parry3d_f64::bounding_volume::BoundingVolume;

use super::{NotARest, Placement, Rests};
use crate::distance::shapes_signed_distance;
use crate::math::{Isometry3, Point3, Real, Translation3, UnitQuaternion, Vector3};
use crate::object::{Object, world_aabb};
use crate::pose::Pose;
use crate::scene::Scene;
use crate::shape::support_value;

/// The result of the shared check: the support, the face, the clearance to everything.
pub(super) struct Checked {
    support: usize,
    face: usize,
    clearance: Real,
}

impl Rests {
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
    pub(super) fn accept(&self, scene: &Scene, object: &Object, pose: &Pose) -> Option<Placement> {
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
    pub(super) fn round_pose(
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
