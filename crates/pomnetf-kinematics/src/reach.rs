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

use std::io::Write as _;
use std::path::{Path, PathBuf};
use std::time::Instant;

use parry3d_f64::shape::SharedShape;
use pomnetf_geometry::cache::{Artefact, CacheError, Miss, Stamp, Status, file_stem};
use pomnetf_geometry::check::{self, Rule, SettingError};
use pomnetf_geometry::math::{
    Isometry3, Point3, Real, Rotation3, Translation3, UnitQuaternion, Vector3,
};
use pomnetf_geometry::progress::Progress;
use pomnetf_geometry::{Pose, Reachability, Scene};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use crate::collision::{CollisionConfig, CollisionWorkspace, check_q, shape_hits_scene};
use crate::error::{Error, Result};
use crate::fk::fk;
use crate::ik::{IkConfig, IkWorkspace, solve_with};
use crate::robot::{Robot, digest_hex};

/// The first line of a cache file is this word and the file's schema.
const MAGIC: &str = "pomnetf-reach";

/// The schema of the map files (`docs/formats.md`).
const SCHEMA: u32 = 1;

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

#[derive(Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct Header {
    key: CacheKey,
    min: [Real; 3],
    step: [Real; 3],
    dims: [usize; 3],
    reachable_share: Real,
    build_seconds: f64,
}

impl ReachMap {
    /// Builds the map of `robot` in `scene` (see the module docs), reporting one unit of
    /// `progress` per row of the grid.
    pub fn build(
        robot: &Robot,
        scene: &Scene,
        cfg: &ReachConfig,
        progress: &dyn Progress,
    ) -> Result<ReachMap> {
        cfg.check().map_err(|e| e.within("reach"))?;
        let started = Instant::now();
        let ws = &scene.workspace;
        let extent = ws.maxs - ws.mins;
        let mut dims = [0usize; 3];
        let mut step = Vector3::zeros();
        for a in 0..3 {
            dims[a] = ((extent[a] / cfg.resolution - 1e-9).ceil().max(0.0) as usize + 1).max(2);
            // A flat workspace still gets two layers of nodes, one resolution apart.
            step[a] =
                if extent[a] > 0.0 { extent[a] / (dims[a] - 1) as Real } else { cfg.resolution };
        }
        let rotations = approach_rotations(cfg.directions);
        let base_from_world = scene.world_from_base.inverse();
        let rows = dims[1] * dims[2];
        progress.start("reach map rows", rows as u64);
        let (tool_body, wrist) = tool_body_and_wrist(robot);
        let ctx = RowCtx {
            robot,
            scene,
            cfg,
            rotations: &rotations,
            base_from_world,
            min: ws.mins,
            step,
            tool_body,
            wrist,
        };
        let mut values = vec![0u8; dims[0] * rows];
        values.par_chunks_mut(dims[0]).enumerate().for_each(|(row, out)| {
            ctx.row(row, dims[1], out);
            progress.advance(1);
        });
        progress.finish();
        Ok(ReachMap {
            lookup: cfg.lookup,
            min: ws.mins,
            step,
            dims,
            values,
            key: cache_key(robot, scene, cfg),
            build_seconds: started.elapsed().as_secs_f64(),
        })
    }

    /// The map from the cache file for this robot and scene in `cache_dir`, or built (and
    /// written there atomically) when the file is missing, stale or unreadable; the status
    /// says which, and for a replaced file why (`stale: resolution changed`).
    pub fn load_or_build(
        robot: &Robot,
        scene: &Scene,
        cfg: &ReachConfig,
        cache_dir: &Path,
        progress: &dyn Progress,
    ) -> Result<(ReachMap, Status)> {
        cfg.check().map_err(|e| e.within("reach"))?;
        let artefact = ReachMap::artefact(robot, scene, cfg, cache_dir);
        let (mut map, status) = artefact.get_or_make(
            decode,
            || ReachMap::build(robot, scene, cfg, progress),
            |_, map: &ReachMap| map.encode(),
        )?;
        map.lookup = cfg.lookup;
        Ok((map, status))
    }

    /// The map from the cache file for this robot and scene in `cache_dir`, never built: an
    /// error naming the file when it is missing or unreadable, or stale (saying what changed).
    pub fn load_cached(
        robot: &Robot,
        scene: &Scene,
        cfg: &ReachConfig,
        cache_dir: &Path,
    ) -> Result<ReachMap> {
        cfg.check().map_err(|e| e.within("reach"))?;
        let mut map = ReachMap::artefact(robot, scene, cfg, cache_dir).load(decode)?;
        map.lookup = cfg.lookup;
        Ok(map)
    }

    /// The cache file of a robot and scene in `cache_dir`: `reach-<scene>-<robot>.bin`, the
    /// names made safe by [`file_stem`].
    pub fn cache_path(robot: &Robot, scene: &Scene, cache_dir: &Path) -> PathBuf {
        cache_dir.join(format!("reach-{}-{}.bin", file_stem(&scene.name), file_stem(robot.name())))
    }

    /// The cache file and the stamp it must carry for these inputs.
    fn artefact(
        robot: &Robot,
        scene: &Scene,
        cfg: &ReachConfig,
        cache_dir: &Path,
    ) -> Artefact<CacheKey> {
        let path = ReachMap::cache_path(robot, scene, cache_dir);
        Artefact::new(path, SCHEMA, cache_key(robot, scene, cfg))
    }

    /// Writes the map (atomically: a temporary file in the same folder, renamed).
    pub fn write(&self, path: &Path) -> Result<()> {
        pomnetf_geometry::cache::write_atomic(path, &self.encode())
            .map_err(|source| Error::Io { path: path.to_path_buf(), source })
    }

    /// Reads a map written by [`ReachMap::write`], whatever its key.
    pub fn read(path: &Path) -> Result<ReachMap> {
        let bytes =
            std::fs::read(path).map_err(|source| Error::Io { path: path.to_path_buf(), source })?;
        let (_, map) = decode(&bytes).map_err(|reason| CacheError {
            path: path.to_path_buf(),
            miss: Miss::Unreadable(reason),
        })?;
        Ok(map)
    }

    /// The file's bytes: the line `pomnetf-reach <schema>`, the JSON header, the values.
    fn encode(&self) -> Vec<u8> {
        let header = Header {
            key: self.key.clone(),
            min: self.min.coords.into(),
            step: self.step.into(),
            dims: self.dims,
            reachable_share: self.reachable_share(),
            build_seconds: self.build_seconds,
        };
        let mut bytes = Vec::with_capacity(self.values.len() + 512);
        writeln!(bytes, "{MAGIC} {SCHEMA}").expect("writing to memory");
        serde_json::to_writer(&mut bytes, &header).expect("the header serializes");
        bytes.push(b'\n');
        bytes.extend_from_slice(&self.values);
        bytes
    }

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

/// A map file's stamp (its schema from the first line, its key from the header) and the map.
fn decode(bytes: &[u8]) -> std::result::Result<(Stamp<CacheKey>, ReachMap), String> {
    let mut lines = bytes.splitn(3, |&b| b == b'\n');
    let schema = lines
        .next()
        .and_then(|line| std::str::from_utf8(line).ok())
        .and_then(|line| line.strip_prefix(MAGIC)?.strip_prefix(' ')?.parse::<u32>().ok())
        .ok_or_else(|| format!("not a reachability map (expected the line `{MAGIC} {SCHEMA}`)"))?;
    let header: Header = serde_json::from_slice(lines.next().unwrap_or_default())
        .map_err(|e| format!("bad header: {e}"))?;
    let values = lines.next().unwrap_or_default().to_vec();
    let n = header.dims.iter().product::<usize>();
    if values.len() != n || header.dims.iter().any(|&d| d < 2) {
        return Err(format!("{} values for a {:?} grid", values.len(), header.dims));
    }
    if values.iter().any(|&v| v > 1) {
        return Err("values other than 0 and 1".into());
    }
    let stamp = Stamp { schema, key: header.key.clone() };
    let map = ReachMap {
        lookup: Lookup::Trilinear,
        min: Point3::from(header.min),
        step: Vector3::from(header.step),
        dims: header.dims,
        values,
        key: header.key,
        build_seconds: header.build_seconds,
    };
    Ok((stamp, map))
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

/// The tool orientations (`world_from_tool` rotations) of the approach directions: the tool's
/// z axis (approach, out of the palm) along each direction, its y axis (the fingers' closing
/// axis) horizontal. Faces of a cube first (from above first), then edges, then corners.
pub fn approach_rotations(n: usize) -> Vec<UnitQuaternion<Real>> {
    let faces = [[0, 0, -1], [1, 0, 0], [0, 1, 0], [0, -1, 0], [-1, 0, 0], [0, 0, 1]];
    let mut edges = Vec::new();
    let mut corners = Vec::new();
    for x in -1i32..=1 {
        for y in -1i32..=1 {
            for z in -1i32..=1 {
                match x.abs() + y.abs() + z.abs() {
                    2 => edges.push([x, y, z]),
                    3 => corners.push([x, y, z]),
                    _ => {}
                }
            }
        }
    }
    // Downward-pointing ones first: approaching from above is the common grasp.
    edges.sort_by_key(|d| d[2]);
    corners.sort_by_key(|d| d[2]);
    let mut dirs: Vec<[i32; 3]> = faces.to_vec();
    match n {
        6 => {}
        14 => dirs.extend(corners),
        18 => dirs.extend(edges),
        _ => {
            dirs.extend(edges);
            dirs.extend(corners);
        }
    }
    dirs.iter()
        .map(|d| {
            let z = Vector3::new(d[0] as Real, d[1] as Real, d[2] as Real).normalize();
            let up = Vector3::z();
            let y = if z.cross(&up).norm() > 1e-9 {
                z.cross(&up).normalize()
            } else if z.z < 0.0 {
                -Vector3::y()
            } else {
                Vector3::y()
            };
            let x = y.cross(&z);
            UnitQuaternion::from_rotation_matrix(&Rotation3::from_basis_unchecked(&[x, y, z]))
        })
        .collect()
}

/// What every row of a build shares.
struct RowCtx<'a> {
    robot: &'a Robot,
    scene: &'a Scene,
    cfg: &'a ReachConfig,
    rotations: &'a [UnitQuaternion<Real>],
    base_from_world: Isometry3<Real>,
    min: Point3<Real>,
    step: Vector3<Real>,
    /// The shapes rigid with the tool, `(tool_from_shape, shape)`: where one of them collides
    /// for a direction, no configuration can place the tool there.
    tool_body: PosedShapes,
    /// The last chain joint's frame origin in the tool frame, and a bound on its distance from
    /// [`Robot::reach_center`].
    wrist: (Point3<Real>, Real),
}

impl RowCtx<'_> {
    /// Fills the values of row `row` (fixed j, k; i from 0 to nx - 1).
    fn row(&self, row: usize, ny: usize, out: &mut [u8]) {
        let robot = self.robot;
        let n = robot.dof();
        let n_dirs = self.rotations.len();
        let (j, k) = (row % ny, row / ny);
        let mut rng = ChaCha8Rng::seed_from_u64(
            self.cfg.ik.seed ^ (row as u64).wrapping_mul(0x9e37_79b9_7f4a_7c15),
        );
        let mut ik_ws = IkWorkspace::new(robot);
        let mut col_ws = CollisionWorkspace::new(robot);
        let ik_cfg = IkConfig { restarts: 0, ..self.cfg.ik.clone() };
        let home = robot.home();
        let center = robot.reach_center();
        let mut prev: Vec<Option<Vec<Real>>> = vec![None; n_dirs];
        let mut last: Option<Vec<Real>> = None;
        let mut first_dir = 0;
        let mut q = vec![0.0; n];
        let mut seed = vec![0.0; n];
        let mut possible = vec![false; n_dirs];
        for (i, value) in out.iter_mut().enumerate() {
            *value = 0;
            let p =
                self.min + Vector3::new(i as Real, j as Real, k as Real).component_mul(&self.step);
            let p_base = self.base_from_world * p;
            if (p_base.coords - center).norm() > robot.reach_bound() {
                continue;
            }
            // Directions whose hand would be in an obstacle, or whose wrist is out of reach,
            // need no IK.
            for (d, ok) in possible.iter_mut().enumerate() {
                let world_from_tool =
                    Isometry3::from_parts(Translation3::from(p.coords), self.rotations[d]);
                let wrist = self.base_from_world * (world_from_tool * self.wrist.0);
                *ok = (wrist.coords - center).norm() <= self.wrist.1
                    && self.tool_body.iter().all(|(tool_from_shape, shape)| {
                        let pose = world_from_tool * tool_from_shape;
                        shape_hits_scene(self.scene, &pose, shape, self.cfg.collision.margin)
                            .is_none()
                    });
            }
            let order: Vec<usize> = std::iter::once(first_dir)
                .chain((0..n_dirs).filter(|&d| d != first_dir))
                .filter(|&d| possible[d])
                .collect();
            let mut attempt = |d: usize, seed: &[Real], q: &mut [Real], rng: &mut ChaCha8Rng| {
                let target = Isometry3::from_parts(
                    Translation3::from(p_base.coords),
                    self.base_from_world.rotation * self.rotations[d],
                );
                solve_with(robot, &target, seed, &ik_cfg, rng, &mut ik_ws, q).solved
                    && check_q(robot, self.scene, q, None, &self.cfg.collision, &mut col_ws)
                        .is_none()
            };
            // Warm starts first: each direction from its own previous solution; then cold
            // starts: the row's last solution, home, then random configurations.
            let mut found = order
                .iter()
                .copied()
                .find(|&d| prev[d].as_ref().is_some_and(|w| attempt(d, w, &mut q, &mut rng)));
            if found.is_none() {
                'dirs: for &d in &order {
                    for k in 0..self.cfg.restarts + 2 {
                        match (k, &last) {
                            (0, Some(l)) => seed.copy_from_slice(l),
                            (0, None) => continue,
                            (1, _) => seed.copy_from_slice(&home),
                            _ => robot.random_q_into(&mut rng, &mut seed),
                        }
                        if attempt(d, &seed, &mut q, &mut rng) {
                            found = Some(d);
                            break 'dirs;
                        }
                    }
                }
            }
            if let Some(d) = found {
                *value = 1;
                first_dir = d;
                prev[d] = Some(q.clone());
                last = Some(q.clone());
            }
        }
    }
}

/// Shapes posed in a frame: `(frame_from_shape, shape)`.
type PosedShapes = Vec<(Isometry3<Real>, SharedShape)>;

/// The shapes rigid with the tool, in the tool frame, and the wrist (the last chain joint's
/// frame origin) in the tool frame with the bound on its distance from the reach center.
fn tool_body_and_wrist(robot: &Robot) -> (PosedShapes, (Point3<Real>, Real)) {
    let frames = fk(robot, &robot.home());
    let tool = robot.tool();
    let tool_from_base = frames[tool].inverse();
    let tool_body = robot.frames()[tool].body;
    let mut shapes = Vec::new();
    for (k, frame) in robot.frames().iter().enumerate() {
        if frame.body == tool_body {
            for s in &frame.shapes {
                shapes.push((tool_from_base * frames[k] * s.link_from_shape, s.shape.clone()));
            }
        }
    }
    let Some(last) = robot.joints().last() else {
        return (shapes, (Point3::origin(), Real::INFINITY));
    };
    // The offsets from the wrist to the tool are rigid: the wrist's bound is the tool's less them.
    let chain = robot.chain();
    let at = chain.iter().position(|&k| k == last.frame).expect("joint frames are on the chain");
    let beyond: Real = chain[at + 1..]
        .iter()
        .map(|&k| robot.frames()[k].parent_from_origin.translation.vector.norm())
        .sum();
    let wrist = Point3::from((tool_from_base * frames[last.frame]).translation.vector);
    (shapes, (wrist, robot.reach_bound() - beyond + 1e-9))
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
