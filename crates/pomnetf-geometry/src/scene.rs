//! Scenes: workspace bounds for the object frame, obstacles, the robot's base, support surfaces and
//! the speed constants of Eq. 11.
//!
//! Scenes are read from TOML (see `docs/formats.md`) by [`Scene::from_toml_file`] or taken from the
//! built-ins [`Scene::builtin`] (`tabletop`, `u_tunnel`, `cabinet`, embedded from `data/scenes/`).
//! Distance queries against a scene live in [`crate::distance`].

use std::path::{Path, PathBuf};

use parry3d_f64::bounding_volume::Aabb;
use parry3d_f64::partitioning::{Bvh, BvhBuildStrategy};
use parry3d_f64::shape::SharedShape;

use crate::error::{Error, Result};
use crate::math::{Isometry3, Real, Vector3};
use crate::pose::Pose;
use crate::shape::Primitive;

mod from_file;

/// How far (m) beyond the workspace bounds [`Scene::in_workspace`] still accepts a position.
pub const WORKSPACE_TOLERANCE: Real = 1e-9;

/// How far (m) a support's plane may lie from the top face of the obstacle it rests on, and
/// how far its rectangle's corners may reach past that face ([`obstacle_under`]).
pub const SUPPORT_TOLERANCE: Real = 1e-3;

/// Names of the built-in scenes, in the paper's order.
pub const BUILTIN_SCENES: [&str; 3] = ["tabletop", "u_tunnel", "cabinet"];

/// A manipulation scene. Obstacles are fixed at construction, so the bounding volume hierarchy
/// over them stays valid; read them through [`Scene::obstacles`].
#[derive(Debug, Clone)]
pub struct Scene {
    /// The scene's name.
    pub name: String,
    /// One line on what the scene is.
    pub description: String,
    /// Where the scene came from: a file path or `builtin:<name>`.
    pub source: PathBuf,
    /// Bounds of the object frame's origin, world frame, meters.
    pub workspace: Aabb,
    /// `world_from_base` of the robot.
    pub world_from_base: Isometry3<Real>,
    /// Surfaces an object may rest on (for intermediate placements).
    pub supports: Vec<Support>,
    /// The speed constants of Eq. 11.
    pub speed: SpeedConstants,
    /// Named parts of the supports where a benchmark's pick-and-place cases start and end
    /// (see [`Region`]); not part of [`Scene::digest`], since no distance or speed depends on
    /// them.
    pub regions: Vec<Region>,
    /// Pairs of [`Scene::regions`] (indices) whose rests only the scene's structure joins: an
    /// object carried from the one to the other must go around something (the two sides of a
    /// block, the two bays of a U).
    pub crossings: Vec<[usize; 2]>,
    obstacles: Vec<Obstacle>,
    bvh: Bvh,
    /// Each support at construction, with the obstacle it lies on ([`obstacle_under`]).
    support_obstacles: Vec<(Support, Option<usize>)>,
}

/// One obstacle: a convex shape or a convex decomposition, fixed in the world.
#[derive(Debug, Clone)]
pub struct Obstacle {
    /// The obstacle's name, unique in its scene.
    pub name: String,
    /// What the scene file said it is.
    pub kind: ObstacleKind,
    /// `world_from_obstacle`: the pose given in the scene file.
    pub world_from_obstacle: Isometry3<Real>,
    /// `world_from_shape`: where `shape` sits (differs from `world_from_obstacle` only by the
    /// axis correction of cylinders).
    pub world_from_shape: Isometry3<Real>,
    /// The collision shape, solid.
    pub shape: SharedShape,
}

/// The kind of an obstacle as given in the scene file.
#[derive(Debug, Clone, PartialEq)]
pub enum ObstacleKind {
    /// A primitive with its dimensions.
    Primitive(Primitive),
    /// A triangle mesh from a file, made solid by its convex hull or a convex decomposition.
    Mesh {
        /// The mesh file, resolved against the scene file's folder.
        path: PathBuf,
        /// Uniform scale applied to the file's coordinates.
        scale: Real,
        /// `convex_hull` or `convex_decomposition`.
        collision: String,
        /// Half extents of the mesh's bounding box after scaling, meters.
        half_extents: Vector3<Real>,
    },
}

/// A planar rectangle an object may rest on; its normal is the local +z axis.
#[derive(Debug, Clone, PartialEq)]
pub struct Support {
    /// The support's name.
    pub name: String,
    /// `world_from_support`: origin at the rectangle's center, on the surface.
    pub world_from_support: Isometry3<Real>,
    /// Full side lengths along the local x and y axes, meters.
    pub size: [Real; 2],
}

/// A named part of a support: the rests on `support` whose object origin lies, in world x and
/// y, within `min` and `max` (a side of a block on a table, a bay of a tunnel).
#[derive(Debug, Clone, PartialEq)]
pub struct Region {
    /// The region's name, unique in its scene.
    pub name: String,
    /// Index into [`Scene::supports`].
    pub support: usize,
    /// Lower world x, y bounds of the object's origin, meters.
    pub min: [Real; 2],
    /// Upper world x, y bounds of the object's origin, meters.
    pub max: [Real; 2],
}

impl Region {
    /// Whether a rest on `support` at `pose` lies in the region.
    pub fn contains(&self, support: usize, pose: &Pose) -> bool {
        support == self.support
            && (self.min[0]..=self.max[0]).contains(&pose.x)
            && (self.min[1]..=self.max[1]).contains(&pose.y)
    }
}

/// The constants of the speed S* of Eq. 11.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SpeedConstants {
    /// Clearance below which the speed is minimal, meters. Default in the built-ins: 0.005.
    pub d_min: Real,
    /// Clearance above which the speed is maximal, meters. Default in the built-ins: 0.05.
    pub d_max: Real,
    /// The maximal speed, (normalized units per second). Default in the built-ins: 1.0.
    pub s_const: Real,
}

impl SpeedConstants {
    /// S* for an effective clearance `d * IK_r`: `s_const / d_max * clip(d_eff, d_min, d_max)`.
    #[inline]
    pub fn speed_of_clearance(&self, clearance: Real) -> Real {
        self.s_const / self.d_max * clearance.clamp(self.d_min, self.d_max)
    }

    /// The lowest speed S* can take.
    pub fn min_speed(&self) -> Real {
        self.s_const * self.d_min / self.d_max
    }
}

impl Scene {
    /// A built-in scene by name (one of [`BUILTIN_SCENES`]).
    pub fn builtin(name: &str) -> Result<Scene> {
        let text = match name {
            "tabletop" => include_str!("../../../data/scenes/tabletop.toml"),
            "u_tunnel" => include_str!("../../../data/scenes/u_tunnel.toml"),
            "cabinet" => include_str!("../../../data/scenes/cabinet.toml"),
            _ => {
                return Err(Error::UnknownName {
                    what: "scene",
                    name: name.to_string(),
                    known: BUILTIN_SCENES.join(", "),
                });
            }
        };
        let source = PathBuf::from(format!("builtin:{name}"));
        let data_dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../data/scenes");
        from_file::parse_scene(text, &source, &data_dir)
    }

    /// A scene from a TOML file. Mesh paths in it are relative to the file's folder.
    pub fn from_toml_file(path: &Path) -> Result<Scene> {
        let text = crate::load::read_text(path)?;
        let dir = path.parent().unwrap_or(Path::new("."));
        from_file::parse_scene(&text, path, dir)
    }

    /// A scene from TOML text; `source` names it in errors, `dir` resolves mesh paths.
    pub fn from_toml_str(text: &str, source: &Path, dir: &Path) -> Result<Scene> {
        from_file::parse_scene(text, source, dir)
    }

    /// A built-in name or a path to a `.toml` file.
    pub fn resolve(name_or_path: &str) -> Result<Scene> {
        if BUILTIN_SCENES.contains(&name_or_path) {
            return Scene::builtin(name_or_path);
        }
        let path = Path::new(name_or_path);
        if path.extension().is_some_and(|e| e == "toml") || path.exists() {
            return Scene::from_toml_file(path);
        }
        Err(Error::UnknownName {
            what: "scene",
            name: name_or_path.to_string(),
            known: BUILTIN_SCENES.join(", "),
        })
    }

    /// A scene from parts; builds the hierarchy over the obstacles.
    #[allow(clippy::too_many_arguments, reason = "one argument per public field, all required")]
    pub fn new(
        name: String,
        description: String,
        source: PathBuf,
        workspace: Aabb,
        world_from_base: Isometry3<Real>,
        supports: Vec<Support>,
        speed: SpeedConstants,
        obstacles: Vec<Obstacle>,
    ) -> Scene {
        let aabbs: Vec<Aabb> =
            obstacles.iter().map(|o| o.shape.compute_aabb(&o.world_from_shape)).collect();
        let bvh = Bvh::from_leaves(BvhBuildStrategy::Binned, &aabbs);
        let support_obstacles =
            supports.iter().map(|s| (s.clone(), obstacle_under(s, &obstacles))).collect();
        Scene {
            name,
            description,
            source,
            workspace,
            world_from_base,
            supports,
            speed,
            regions: Vec::new(),
            crossings: Vec::new(),
            obstacles,
            bvh,
            support_obstacles,
        }
    }

    /// The scene with these regions and crossings (a [`Region::support`] indexes
    /// [`Scene::supports`], a crossing indexes `regions`; the scene file's reader checks both).
    pub fn with_regions(mut self, regions: Vec<Region>, crossings: Vec<[usize; 2]>) -> Scene {
        self.regions = regions;
        self.crossings = crossings;
        self
    }

    /// The obstacle support `i` lies on (index into [`Scene::obstacles`]), or `None` when it lies
    /// on none or there is no support `i`: see [`obstacle_under`]. Computed at construction
    /// (again here if `supports[i]` was moved since).
    pub fn support_obstacle(&self, i: usize) -> Option<usize> {
        let support = self.supports.get(i)?;
        match self.support_obstacles.get(i) {
            Some((at_new, res))
                if at_new.world_from_support == support.world_from_support
                    && at_new.size == support.size =>
            {
                *res
            }
            _ => obstacle_under(support, &self.obstacles),
        }
    }

    /// The obstacles, in file order.
    pub fn obstacles(&self) -> &[Obstacle] {
        &self.obstacles
    }

    /// The bounding volume hierarchy over the obstacles' world AABBs; leaf `i` is obstacle `i`.
    pub fn bvh(&self) -> &Bvh {
        &self.bvh
    }

    /// A digest of everything that determines queries against the scene (bounds, base, speed
    /// constants, supports, obstacles with their kinds, dimensions and poses), as 16 hex digits.
    /// Caches compare it to tell a stale artefact.
    pub fn digest(&self) -> String {
        let mut text = format!(
            "{}|{:?}|{:?}|{:?}|{:?}|{:?}",
            self.name,
            self.workspace.mins,
            self.workspace.maxs,
            self.world_from_base,
            self.speed,
            self.supports
        );
        for o in &self.obstacles {
            text.push_str(&format!("|{}:{:?}:{:?}", o.name, o.kind, o.world_from_obstacle));
        }
        crate::cache::digest_hex(text.as_bytes())
    }

    /// True when the object frame's origin of `pose` lies inside the workspace bounds, up to
    /// [`WORKSPACE_TOLERANCE`] (so that a pose interpolated between two poses on a bound, which
    /// rounding can put 1e-16 m beyond it, still counts as inside).
    pub fn in_workspace(&self, pose: &Pose) -> bool {
        let p = [pose.x, pose.y, pose.z];
        (0..3).all(|i| {
            p[i] >= self.workspace.mins[i] - WORKSPACE_TOLERANCE
                && p[i] <= self.workspace.maxs[i] + WORKSPACE_TOLERANCE
        })
    }
}

impl Obstacle {
    /// An obstacle of a primitive at `world_from_obstacle`.
    pub fn primitive(
        name: &str,
        primitive: Primitive,
        world_from_obstacle: Isometry3<Real>,
    ) -> Obstacle {
        let (frame_from_parry, shape) = primitive.to_shared();
        Obstacle {
            name: name.to_string(),
            kind: ObstacleKind::Primitive(primitive),
            world_from_obstacle,
            world_from_shape: world_from_obstacle * frame_from_parry,
            shape,
        }
    }
}

/// The obstacle whose top face `support` lies on: the first obstacle whose farthest reach along
/// the support's normal lies within [`SUPPORT_TOLERANCE`] of the support's plane and that holds,
/// within [`SUPPORT_TOLERANCE`], the point [`SUPPORT_TOLERANCE`] below its top under each corner
/// of the rectangle (so its top covers the rectangle). `None` when no obstacle does.
pub fn obstacle_under(support: &Support, obstacles: &[Obstacle]) -> Option<usize> {
    let normal = support.world_from_support.rotation * Vector3::z();
    let plane = normal.dot(&support.world_from_support.translation.vector);
    let [hx, hy] = [support.size[0] / 2.0, support.size[1] / 2.0];
    obstacles.iter().position(|o| {
        let top = crate::shape::shape_support(&o.world_from_shape, o.shape.as_ref(), &normal);
        if (top - plane).abs() > SUPPORT_TOLERANCE {
            return false;
        }
        [[-hx, -hy], [hx, -hy], [hx, hy], [-hx, hy]].iter().all(|[x, y]| {
            let corner = support.world_from_support * nalgebra::Point3::new(*x, *y, 0.0);
            let below = corner + normal * (top - normal.dot(&corner.coords) - SUPPORT_TOLERANCE);
            o.shape.distance_to_point(&o.world_from_shape, &below, true) <= SUPPORT_TOLERANCE
        })
    })
}
