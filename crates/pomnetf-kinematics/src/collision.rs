//! Robot collision checks against a scene (parry3d).
//!
//! - [`check_frames`]: the robot at given FK frames against the scene's obstacles (through the
//!   scene's BVH), against itself (the pairs of [`Robot::self_collision_pairs`]), and an
//!   optional [`Attached`] object (a grasped object moving with the tool) against the obstacles
//!   and the arm. Returns the first [`Contact`] found, or `None`.
//! - [`check_q`]: the same at a configuration, with a [`CollisionWorkspace`].
//! - [`object_contact`]: every link, the hand's included, against an object the hand does not
//!   hold (resting at a regrasp pose).
//! - [`ToolBody`]: the links rigid with the tool frame, checked against a scene at a tool pose
//!   alone, before any IK: where they touch an obstacle no configuration reaching that tool
//!   pose is collision-free.
//!
//! The hand-object contact is never a collision: the attached object is not checked against
//! the links rigid with the tool frame (the hand and its fingers), its *touch links*.

use std::cell::RefCell;

use parry3d_f64::bounding_volume::{Aabb, BoundingVolume};
use parry3d_f64::shape::SharedShape;
use pomnetf_geometry::check::{self, SettingError};
use pomnetf_geometry::math::{Isometry3, Real};
use pomnetf_geometry::{Object, Scene};
use serde::Deserialize;

use crate::fk::fk_into;
use crate::robot::{LinkShape, Robot};
use crate::touch::touches;

/// Settings of the collision checks.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct CollisionConfig {
    /// Shapes closer than this count as colliding, meters (0: only overlaps). Default: 0.
    pub margin: Real,
    /// Check the robot against itself. Default: true.
    pub self_collision: bool,
}

impl CollisionConfig {
    /// Refuses a margin that is not a finite length at least 0.
    pub fn check(&self) -> Result<(), SettingError> {
        check::non_negative("margin", self.margin)
    }
}

impl Default for CollisionConfig {
    fn default() -> CollisionConfig {
        CollisionConfig { margin: 0.0, self_collision: true }
    }
}

/// An object held by the tool: it moves with the tool frame.
#[derive(Debug, Clone, Copy)]
pub struct Attached<'a> {
    /// The object.
    pub object: &'a Object,
    /// `tool_from_obj`: the object's frame in the tool frame (the inverse of a grasp's
    /// `obj_from_grasp` when the grasp frame is the tool frame).
    pub tool_from_obj: Isometry3<Real>,
}

/// A collision found, by indices (frames of the robot, obstacles of the scene).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Contact {
    /// A link touches an obstacle.
    LinkObstacle {
        /// Frame index of the link.
        link: usize,
        /// Index of the obstacle in `Scene::obstacles`.
        obstacle: usize,
    },
    /// Two links touch.
    SelfCollision {
        /// Frame index of one link.
        a: usize,
        /// Frame index of the other.
        b: usize,
    },
    /// The attached object touches an obstacle.
    AttachedObstacle {
        /// Index of the obstacle.
        obstacle: usize,
    },
    /// The attached object touches a link other than its touch links.
    AttachedLink {
        /// Frame index of the link.
        link: usize,
    },
}

/// Scratch space of [`check_q`]: one FK buffer.
#[derive(Debug, Clone)]
pub struct CollisionWorkspace {
    frames: Vec<Isometry3<Real>>,
}

impl CollisionWorkspace {
    /// A workspace sized for `robot`.
    pub fn new(robot: &Robot) -> CollisionWorkspace {
        CollisionWorkspace { frames: vec![Isometry3::identity(); robot.n_frames()] }
    }

    /// The frames of the last [`check_q`], `base_from_frame`.
    pub fn frames(&self) -> &[Isometry3<Real>] {
        &self.frames
    }
}

impl Contact {
    /// The contact in words, with the names of the links and obstacles.
    pub fn describe(&self, robot: &Robot, scene: &Scene) -> String {
        let link = |k: usize| robot.frames()[k].name.as_str();
        let obstacle = |o: usize| scene.obstacles().get(o).map_or("?", |o| o.name.as_str());
        match *self {
            Contact::LinkObstacle { link: l, obstacle: o } => {
                format!("link `{}` touches obstacle `{}`", link(l), obstacle(o))
            }
            Contact::SelfCollision { a, b } => {
                format!("link `{}` touches link `{}`", link(a), link(b))
            }
            Contact::AttachedObstacle { obstacle: o } => {
                format!("the held object touches obstacle `{}`", obstacle(o))
            }
            Contact::AttachedLink { link: l } => {
                format!("the held object touches link `{}`", link(l))
            }
        }
    }
}

/// The first collision of the robot at configuration `q` (see [`check_frames`]).
pub fn check_q(
    robot: &Robot,
    scene: &Scene,
    q: &[Real],
    attached: Option<&Attached<'_>>,
    cfg: &CollisionConfig,
    ws: &mut CollisionWorkspace,
) -> Option<Contact> {
    fk_into(robot, q, &mut ws.frames);
    check_frames(robot, scene, &ws.frames, attached, cfg)
}

/// The first collision of the robot with its links at `frames` (`base_from_frame`, from
/// [`fk_into`]) in `scene` (which places the base at `world_from_base`): links against
/// obstacles, then links against links, then the attached object. `None` when free.
pub fn check_frames(
    robot: &Robot,
    scene: &Scene,
    frames: &[Isometry3<Real>],
    attached: Option<&Attached<'_>>,
    cfg: &CollisionConfig,
) -> Option<Contact> {
    assert_eq!(frames.len(), robot.n_frames(), "frames from fk_into");
    PLACED.with(|cell| {
        let mut placed = cell.borrow_mut();
        placed.place(robot, &scene.world_from_base, frames);
        placed.first_contact(robot, scene, frames, attached, cfg)
    })
}

/// The first link of the robot at `frames` (`base_from_frame`, from [`fk_into`]; the base at
/// `world_from_base`) whose shapes touch `object` at `world_from_obj` (closer than `margin`),
/// every link checked, the hand and fingers included: the check of an object the hand does
/// not hold (one resting where the hand let it go). `None` when free.
pub fn object_contact(
    robot: &Robot,
    world_from_base: &Isometry3<Real>,
    frames: &[Isometry3<Real>],
    object: &Object,
    world_from_obj: &Isometry3<Real>,
    margin: Real,
) -> Option<usize> {
    assert_eq!(frames.len(), robot.n_frames(), "frames from fk_into");
    let shape = object.collision();
    let obj_aabb = shape.compute_aabb(world_from_obj).loosened(margin.max(0.0));
    for (link, frame) in robot.frames().iter().enumerate() {
        if frame.shapes.is_empty() {
            continue;
        }
        let world_from_link = world_from_base * frames[link];
        for s in &frame.shapes {
            let pose = world_from_link * s.link_from_shape;
            if shape_aabb(&pose, &s.shape).intersects(&obj_aabb)
                && touches(&pose, &s.shape, world_from_obj, shape, margin)
            {
                return Some(link);
            }
        }
    }
    None
}

thread_local! {
    /// The robot's shapes placed by the last [`check_frames`] on this thread (reused buffers).
    static PLACED: RefCell<Placed> = RefCell::new(Placed::default());
}

/// Every shape of the robot in the world at one configuration: its pose and its bounding box,
/// computed once per check (the self-collision pairs share links).
#[derive(Debug, Default)]
struct Placed {
    /// `(world_from_shape, world AABB)` of every shape, frame by frame.
    shapes: Vec<(Isometry3<Real>, Aabb)>,
    /// `first[k]..first[k + 1]`: the shapes of frame `k`.
    first: Vec<usize>,
}

impl Placed {
    fn place(
        &mut self,
        robot: &Robot,
        world_from_base: &Isometry3<Real>,
        frames: &[Isometry3<Real>],
    ) {
        self.shapes.clear();
        self.first.clear();
        for (link, frame) in robot.frames().iter().enumerate() {
            self.first.push(self.shapes.len());
            if frame.shapes.is_empty() {
                continue;
            }
            let world_from_link = world_from_base * frames[link];
            for s in &frame.shapes {
                let pose = world_from_link * s.link_from_shape;
                self.shapes.push((pose, shape_aabb(&pose, &s.shape)));
            }
        }
        self.first.push(self.shapes.len());
    }

    /// The shapes of frame `k`, with the frame's own shape list.
    fn of<'r>(
        &self,
        robot: &'r Robot,
        k: usize,
    ) -> impl Iterator<Item = (&(Isometry3<Real>, Aabb), &'r LinkShape)> {
        self.shapes[self.first[k]..self.first[k + 1]].iter().zip(&robot.frames()[k].shapes)
    }

    fn first_contact(
        &self,
        robot: &Robot,
        scene: &Scene,
        frames: &[Isometry3<Real>],
        attached: Option<&Attached<'_>>,
        cfg: &CollisionConfig,
    ) -> Option<Contact> {
        let world_from_base = scene.world_from_base;
        let obstacles = scene.obstacles();
        let margin = cfg.margin;
        if !obstacles.is_empty() {
            for link in 0..robot.n_frames() {
                for ((pose, aabb), s) in self.of(robot, link) {
                    for leaf in scene.bvh().intersect_aabb(&aabb.loosened(margin)) {
                        let o = &obstacles[leaf as usize];
                        if touches(pose, &s.shape, &o.world_from_shape, &o.shape, margin) {
                            return Some(Contact::LinkObstacle { link, obstacle: leaf as usize });
                        }
                    }
                }
            }
        }
        if cfg.self_collision {
            for &(a, b) in robot.self_collision_pairs() {
                for ((pa, aabb_a), sa) in self.of(robot, a) {
                    let aabb_a = aabb_a.loosened(margin);
                    for ((pb, aabb_b), sb) in self.of(robot, b) {
                        if aabb_a.intersects(aabb_b)
                            && touches(pa, &sa.shape, pb, &sb.shape, margin)
                        {
                            return Some(Contact::SelfCollision { a, b });
                        }
                    }
                }
            }
        }
        if let Some(att) = attached {
            let tool = robot.tool();
            let world_from_obj = world_from_base * frames[tool] * att.tool_from_obj;
            let shape = att.object.collision();
            let obj_aabb = shape.compute_aabb(&world_from_obj).loosened(margin);
            for leaf in scene.bvh().intersect_aabb(&obj_aabb) {
                let o = &obstacles[leaf as usize];
                if touches(&world_from_obj, shape, &o.world_from_shape, &o.shape, margin) {
                    return Some(Contact::AttachedObstacle { obstacle: leaf as usize });
                }
            }
            let tool_body = robot.frames()[tool].body;
            for (link, frame) in robot.frames().iter().enumerate() {
                if frame.body == tool_body {
                    continue;
                }
                for ((pose, aabb), s) in self.of(robot, link) {
                    if aabb.intersects(&obj_aabb)
                        && touches(pose, &s.shape, &world_from_obj, shape, margin)
                    {
                        return Some(Contact::AttachedLink { link });
                    }
                }
            }
        }
        None
    }
}

/// The world bounding box of `shape` at `pose`: exact and closed-form for a cylinder (parry
/// goes through six support points), parry's own for every other shape.
fn shape_aabb(pose: &Isometry3<Real>, shape: &SharedShape) -> Aabb {
    if let Some(c) = shape.as_cylinder() {
        // parry's cylinder runs along its local y axis.
        let axis = pose.rotation * nalgebra::Vector3::y();
        let center = pose.translation.vector;
        let half = nalgebra::Vector3::from_fn(|i, _| {
            let u = axis[i];
            c.half_height * u.abs() + c.radius * (1.0 - u * u).max(0.0).sqrt()
        });
        return Aabb::new((center - half).into(), (center + half).into());
    }
    shape.compute_aabb(pose)
}

/// The shapes of the rigid body that carries the tool frame (the last link a chain joint moves
/// and every frame fixed to it: flange, hand, held fingers), in the tool frame.
///
/// The tool pose alone places this body, so [`ToolBody::hits_scene`] tells, without IK, that
/// a tool target has no collision-free solution: [`check_frames`] at any configuration whose
/// tool frame is at that pose finds the same contact (same shapes, same margin).
#[derive(Debug, Clone)]
pub struct ToolBody {
    /// `(tool_from_shape, shape)` for every shape of the body.
    shapes: Vec<(Isometry3<Real>, SharedShape)>,
}

impl ToolBody {
    /// The tool body of `robot` (its frames at the home configuration; the body is rigid, so
    /// any configuration gives the same shapes).
    pub fn new(robot: &Robot) -> ToolBody {
        let mut frames = vec![Isometry3::identity(); robot.n_frames()];
        fk_into(robot, &robot.home(), &mut frames);
        let tool = robot.tool();
        let tool_from_base = frames[tool].inverse();
        let body = robot.frames()[tool].body;
        let mut shapes = Vec::new();
        for (k, frame) in robot.frames().iter().enumerate() {
            if frame.body != body {
                continue;
            }
            for s in &frame.shapes {
                shapes.push((tool_from_base * frames[k] * s.link_from_shape, s.shape.clone()));
            }
        }
        ToolBody { shapes }
    }

    /// The number of shapes in the body.
    pub fn len(&self) -> usize {
        self.shapes.len()
    }

    /// True when the tool's body has no collision shape (nothing to check).
    pub fn is_empty(&self) -> bool {
        self.shapes.is_empty()
    }

    /// The first obstacle of `scene` the body touches (closer than `margin`) with the tool
    /// frame at `base_from_tool`, or `None`.
    pub fn hits_scene(
        &self,
        scene: &Scene,
        base_from_tool: &Isometry3<Real>,
        margin: Real,
    ) -> Option<usize> {
        if scene.obstacles().is_empty() {
            return None;
        }
        let world_from_tool = scene.world_from_base * base_from_tool;
        self.shapes.iter().find_map(|(tool_from_shape, shape)| {
            shape_hits_scene(scene, &(world_from_tool * tool_from_shape), shape, margin)
        })
    }
}

/// The first obstacle of `scene` that `shape` at `world_from_shape` touches.
pub(crate) fn shape_hits_scene(
    scene: &Scene,
    world_from_shape: &Isometry3<Real>,
    shape: &SharedShape,
    margin: Real,
) -> Option<usize> {
    let obstacles = scene.obstacles();
    let aabb = shape.compute_aabb(world_from_shape).loosened(margin);
    scene.bvh().intersect_aabb(&aabb).map(|leaf| leaf as usize).find(|&leaf| {
        let o = &obstacles[leaf];
        touches(world_from_shape, shape, &o.world_from_shape, &o.shape, margin)
    })
}

/// The world bounding box of the robot's shapes at `frames` in `scene`.
pub fn robot_aabb(robot: &Robot, scene: &Scene, frames: &[Isometry3<Real>]) -> Aabb {
    let mut res = Aabb::new_invalid();
    for (link, frame) in robot.frames().iter().enumerate() {
        for s in &frame.shapes {
            res.merge(
                &s.shape.compute_aabb(&(scene.world_from_base * frames[link] * s.link_from_shape)),
            );
        }
    }
    res
}

#[cfg(test)]
mod tests;
