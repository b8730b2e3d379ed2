//! The reachability map: IK_r of Eq. 11 as a voxel grid over a scene's workspace.
//!
//! - [`ReachMap::build`]: marks each node of a grid over `Scene::workspace` (spacing at most
//!   `resolution`, nodes on the workspace's faces) where the tool frame, placed at the node
//!   with one of a fixed set of approach directions, has an IK solution whose arm is
//!   collision-free in the scene. Rows of the grid run in parallel (rayon); each row
//!   warm-starts every direction's IK from the previous node, so the map is the same whatever
//!   the thread count.
//! - [`ReachMap::load_or_build`]: the same through an on-disk cache keyed by the robot's
//!   digest, the scene's digest, the resolution and the other settings; a stale or unreadable
//!   cache is rebuilt and replaced atomically; [`ReachMap::load_cached`] reads the cache only.
//! - [`ReachMap`] implements [`Reachability`]: the nearest node's value or the trilinear
//!   interpolation of the eight around a position ([`Lookup`]), 0 outside the grid. The object's
//!   orientation is not looked at: the map holds positions of the object's center.

//!
//! Files: this one holds the settings, the map and its lookups; `build.rs` how a map is
//! built; `file.rs` its cache file.

use pomnetf_geometry::check::{self, Rule, SettingError};
use pomnetf_geometry::math::{Point3, Real, Vector3};
use pomnetf_geometry::{Pose, Reachability, Scene};
use serde::{Deserialize, Serialize};

use crate::collision::CollisionConfig;
use crate::ik::IkConfig;
use crate::robot::{Robot, digest_hex};

mod build;
mod file;

pub use build::approach_rotations;

/// Settings of a reachability map.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ReachConfig {
    /// Largest spacing of the grid's nodes, meters. Default: 0.02.
    pub resolution: Real,
    /// Number of approach directions: 6 (faces of a cube), 14 (faces and corners), 18 (faces
    /// and edges) or 26 (all three). Default: 26.
    pub directions: usize,
    /// Random restarts per direction when the warm starts fail. Default: 2.
    pub restarts: usize,
    /// IK tolerances and iterations (its `restarts` is not used; its `seed` seeds each row).
    /// Default: `IkConfig::default()` with 60 iterations per attempt.
    pub ik: IkConfig,
    /// The arm's collision checks against the scene. Default: `CollisionConfig::default()`.
    pub collision: CollisionConfig,
    /// How positions between nodes are looked up. Default: trilinear.
    pub lookup: Lookup,
}

impl ReachConfig {
    /// Refuses settings that cannot make a map: the IK's and collision checks' own, a
    /// resolution that is not a positive length, a number of directions other than 6, 14, 18
    /// or 26.
    pub fn check(&self) -> std::result::Result<(), SettingError> {
        self.ik.check().map_err(|e| e.within("ik"))?;
        self.collision.check().map_err(|e| e.within("collision"))?;
        check::positive("resolution", self.resolution)?;
        if ![6, 14, 18, 26].contains(&self.directions) {
            let rule = Rule::OneOf("6, 14, 18, 26".into());
            return Err(SettingError::new("directions", self.directions, rule));
        }
        Ok(())
    }
}

impl Default for ReachConfig {
    fn default() -> ReachConfig {
        ReachConfig {
            resolution: 0.02,
            directions: 26,
            restarts: 2,
            ik: IkConfig { max_iterations: 60, ..IkConfig::default() },
            collision: CollisionConfig::default(),
            lookup: Lookup::Trilinear,
        }
    }
}

/// How a [`ReachMap`] answers between nodes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Lookup {
    /// The value of the nearest node (0 or 1).
    Nearest,
    /// The trilinear interpolation of the eight nodes around the position, in [0, 1].
    Trilinear,
}

/// IK_r over a scene's workspace: one value (0 or 1) per node of a regular grid.
#[derive(Debug, Clone)]
pub struct ReachMap {
    /// How lookups between nodes are answered.
    pub lookup: Lookup,
    min: Point3<Real>,
    step: Vector3<Real>,
    dims: [usize; 3],
    values: Vec<u8>,
    key: CacheKey,
    build_seconds: f64,
}

/// What a map was built from; a cache is valid when its key equals the wanted one.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CacheKey {
    /// The robot's name.
    pub robot: String,
    /// [`Robot::digest`].
    pub robot_digest: String,
    /// The scene's name.
    pub scene: String,
    /// `Scene::digest`.
    pub scene_digest: String,
    /// [`ReachConfig::resolution`], meters.
    pub resolution: Real,
    /// A digest of the other settings that change the values.
    pub config_digest: String,
}

impl ReachMap {
    /// IK_r at a world position: 0 outside the grid.
    pub fn value_at(&self, p: &Point3<Real>) -> Real {
        let t = (p - self.min).component_div(&self.step);
        let eps = 1e-9;
        for a in 0..3 {
            if !(t[a] >= -eps && t[a] <= (self.dims[a] - 1) as Real + eps) {
                return 0.0;
            }
        }
        match self.lookup {
            Lookup::Nearest => {
                let i = |a: usize| (t[a].round().max(0.0) as usize).min(self.dims[a] - 1);
                Real::from(self.values[self.index(i(0), i(1), i(2))])
            }
            Lookup::Trilinear => {
                let mut base = [0usize; 3];
                let mut frac = [0.0; 3];
                for a in 0..3 {
                    let i0 = (t[a].floor().max(0.0) as usize).min(self.dims[a] - 2);
                    base[a] = i0;
                    frac[a] = (t[a] - i0 as Real).clamp(0.0, 1.0);
                }
                let mut res = 0.0;
                for corner in 0..8 {
                    let (di, dj, dk) = (corner & 1, (corner >> 1) & 1, (corner >> 2) & 1);
                    let w = [di, dj, dk]
                        .iter()
                        .zip(&frac)
                        .map(|(&d, &f)| if d == 1 { f } else { 1.0 - f })
                        .product::<Real>();
                    if w > 0.0 {
                        res += w * Real::from(
                            self.values[self.index(base[0] + di, base[1] + dj, base[2] + dk)],
                        );
                    }
                }
                res
            }
        }
    }

    /// The share of nodes marked reachable, in [0, 1].
    pub fn reachable_share(&self) -> Real {
        self.values.iter().filter(|&&v| v == 1).count() as Real / self.values.len() as Real
    }

    /// Nodes per axis.
    pub fn dims(&self) -> [usize; 3] {
        self.dims
    }

    /// The node spacing per axis, meters (at most the resolution).
    pub fn step(&self) -> Vector3<Real> {
        self.step
    }

    /// The world position of node (0, 0, 0): the workspace's minimum corner.
    pub fn min(&self) -> Point3<Real> {
        self.min
    }

    /// The value of node `(i, j, k)` (0 or 1).
    pub fn node(&self, i: usize, j: usize, k: usize) -> u8 {
        self.values[self.index(i, j, k)]
    }

    /// The world position of node `(i, j, k)`.
    pub fn node_position(&self, i: usize, j: usize, k: usize) -> Point3<Real> {
        self.min + Vector3::new(i as Real, j as Real, k as Real).component_mul(&self.step)
    }

    /// What the map was built from.
    pub fn key(&self) -> &CacheKey {
        &self.key
    }

    /// How long the build took, seconds (as recorded when built).
    pub fn build_seconds(&self) -> f64 {
        self.build_seconds
    }

    fn index(&self, i: usize, j: usize, k: usize) -> usize {
        i + self.dims[0] * (j + self.dims[1] * k)
    }
}

impl Reachability for ReachMap {
    fn reachability_batch(&self, poses: &[Pose], out: &mut [Real]) {
        assert_eq!(poses.len(), out.len(), "one output per pose");
        for (pose, r) in poses.iter().zip(out) {
            *r = self.value_at(&Point3::new(pose.x, pose.y, pose.z));
        }
    }

    fn identity(&self) -> String {
        let k = &self.key;
        format!(
            "reach-map robot={} {} scene={} {} resolution={} settings={} lookup={:?}",
            k.robot,
            k.robot_digest,
            k.scene,
            k.scene_digest,
            k.resolution,
            k.config_digest,
            self.lookup
        )
    }
}

fn cache_key(robot: &Robot, scene: &Scene, cfg: &ReachConfig) -> CacheKey {
    let settings = format!("{}|{}|{:?}|{:?}", cfg.directions, cfg.restarts, cfg.ik, cfg.collision);
    CacheKey {
        robot: robot.name().to_string(),
        robot_digest: robot.digest().to_string(),
        scene: scene.name.clone(),
        scene_digest: scene.digest(),
        resolution: cfg.resolution,
        config_digest: digest_hex(settings.as_bytes()),
    }
}

#[cfg(test)]
mod tests;
