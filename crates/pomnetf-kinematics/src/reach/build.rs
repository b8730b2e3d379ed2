//! Building a map: the grid's rows in parallel, each node tried with every approach direction
//! (warm starts from the row's previous solutions, then cold starts), the directions whose
//! hand would be in an obstacle or whose wrist is out of reach skipped without IK.

use std::time::Instant;

use parry3d_f64::shape::SharedShape;
use pomnetf_geometry::Scene;
use pomnetf_geometry::math::{
    Isometry3, Point3, Real, Rotation3, Translation3, UnitQuaternion, Vector3,
};
use pomnetf_geometry::progress::Progress;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;

use super::{ReachConfig, ReachMap, cache_key};
use crate::collision::{CollisionWorkspace, check_q, shape_hits_scene};
use crate::error::Result;
use crate::fk::fk;
use crate::ik::{IkConfig, IkWorkspace, solve_with};
use crate::robot::Robot;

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
