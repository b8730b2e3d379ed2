//! `pomnetf fk`, `pomnetf ik` and `pomnetf reach`: the robot side (`pomnetf_kinematics`).

use std::path::PathBuf;
use std::time::Instant;

use anyhow::{Context, bail};
use clap::Args;
use pomnetf_geometry::cache::Status;
use pomnetf_geometry::math::{Isometry3, Real};
use pomnetf_kinematics::fk::fk;
use pomnetf_kinematics::ik::{self, IkOutcome};
use pomnetf_kinematics::reach::{ReachConfig, ReachMap};
use pomnetf_kinematics::urdf::parse_package_path;
use pomnetf_kinematics::{IkConfig, LoadOptions, Robot, tool_pose};
use serde_json::{Value, json};

/// The robot options every command shares.
#[derive(Debug, Args)]
pub(crate) struct RobotArgs {
    /// A built-in robot (`panda`) or a .urdf file.
    #[arg(long, default_value = "panda")]
    urdf: String,
    /// The tool frame (a link name); default: the `*_tcp` / `tool0` link, else the one leaf.
    #[arg(long)]
    tool: Option<String>,
    /// Where `package://NAME/...` mesh URIs point, as NAME=DIR (repeatable); searched before
    /// ROS_PACKAGE_PATH.
    #[arg(long = "package-path", value_name = "NAME=DIR")]
    package_paths: Vec<String>,
}

/// `pomnetf fk`.
#[derive(Debug, Args)]
pub(crate) struct FkArgs {
    #[command(flatten)]
    robot: RobotArgs,
    /// The chain joints' values `q1,...,qn` (radians, meters), from the base to the tool.
    #[arg(long, allow_hyphen_values = true)]
    q: String,
}

/// `pomnetf ik`.
#[derive(Debug, Args)]
pub(crate) struct IkArgs {
    #[command(flatten)]
    robot: RobotArgs,
    /// The tool frame's target in the base frame, `x,y,z,roll,pitch,yaw` (meters, radians).
    #[arg(long, allow_hyphen_values = true)]
    target: String,
    /// The warm start `q1,...,qn` (default: the middle of the joint limits).
    #[arg(long = "seed-q", allow_hyphen_values = true)]
    seed_q: Option<String>,
    /// Seed of the random restarts.
    #[arg(long, default_value_t = 0)]
    seed: u64,
    /// Random restarts after the warm start.
    #[arg(long, default_value_t = IkConfig::default().restarts)]
    restarts: usize,
}

/// The reachability IK_r that the speed S* of a dataset uses (Eq. 11).
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub(crate) enum ReachChoice {
    /// The built-in Panda's reachability map of the scene (the paper's IK_r).
    Panda,
    /// Every pose in the workspace is reachable (no robot).
    None,
}

/// `--reach` and `--reach-cache` of the commands that make datasets.
#[derive(Debug, Clone, Args)]
pub(crate) struct DataReachArgs {
    /// IK_r of the speed S*: the Panda's reachability map of the scene, or none.
    #[arg(long, value_enum, default_value_t = ReachChoice::Panda)]
    pub(crate) reach: ReachChoice,
    /// Folder of the reachability-map cache.
    #[arg(long, default_value = "target/pomnetf/cache")]
    pub(crate) reach_cache: PathBuf,
}

impl DataReachArgs {
    /// The chosen reachability for `scene` (the map loaded from the cache or built there).
    pub(crate) fn load(
        &self,
        scene: &pomnetf_geometry::Scene,
    ) -> anyhow::Result<Box<dyn pomnetf_geometry::Reachability>> {
        Ok(match self.reach {
            ReachChoice::None => Box::new(pomnetf_geometry::AlwaysReachable),
            ReachChoice::Panda => {
                let robot = Robot::panda();
                let (map, _) = ReachMap::load_or_build(
                    &robot,
                    scene,
                    &ReachConfig::default(),
                    &self.reach_cache,
                    &pomnetf_bench::progress::Bars::new(),
                )?;
                Box::new(map)
            }
        })
    }
}

/// `pomnetf reach`.
#[derive(Debug, Args)]
pub(crate) struct ReachArgs {
    #[command(flatten)]
    robot: RobotArgs,
    /// A built-in scene or a scene TOML file.
    #[arg(long)]
    scene: String,
    /// Largest node spacing of the grid, meters.
    #[arg(long, default_value_t = ReachConfig::default().resolution)]
    resolution: Real,
    /// Approach directions: 6, 14, 18 or 26.
    #[arg(long, default_value_t = ReachConfig::default().directions)]
    directions: usize,
    /// A folder for the cached map (`reach-<scene>-<robot>.bin`): reused when robot, scene and
    /// settings match, rebuilt otherwise. Without it the map is built and not kept.
    #[arg(long)]
    cache: Option<PathBuf>,
}

impl RobotArgs {
    fn load(&self) -> anyhow::Result<Robot> {
        let mut package_paths = Vec::with_capacity(self.package_paths.len());
        for text in &self.package_paths {
            let Some(pair) = parse_package_path(text) else {
                bail!("--package-path `{text}`: expected NAME=DIR");
            };
            package_paths.push(pair);
        }
        let opts = LoadOptions { tool: self.tool.clone(), base: None, package_paths };
        Ok(Robot::resolve(&self.urdf, &opts)?)
    }
}

/// `pomnetf fk`: the pose of every frame in the base frame.
pub(crate) fn run_fk(args: &FkArgs) -> anyhow::Result<Value> {
    let robot = args.robot.load()?;
    let q = parse_q(&args.q).context("--q")?;
    robot.check_q(&q).context("--q")?;
    let frames = fk(&robot, &q);
    let listed: Vec<Value> = robot
        .frames()
        .iter()
        .zip(&frames)
        .map(|(frame, pose)| {
            let mut value = pose_json(pose);
            value["name"] = json!(frame.name);
            value["parent"] = json!(frame.parent.map(|p| robot.frames()[p].name.clone()));
            value
        })
        .collect();
    Ok(json!({
        "robot": robot.name(),
        "source": robot.source().display().to_string(),
        "base": robot.base_name(),
        "tool": robot.tool_name(),
        "joints": robot.joints().iter().map(|j| j.name.clone()).collect::<Vec<_>>(),
        "q": q,
        "frame": "every pose is base_from_frame: xyz in meters, quaternion (w, x, y, z) with w >= 0, rpy = (roll, pitch, yaw) with R = Rz(yaw) Ry(pitch) Rx(roll)",
        "tool_pose": pose_json(&frames[robot.tool()]),
        "frames": listed,
    }))
}

/// `pomnetf ik`: a configuration reaching the target, or an error with the best residual.
pub(crate) fn run_ik(args: &IkArgs) -> anyhow::Result<Value> {
    let robot = args.robot.load()?;
    let target = crate::parse_pose(&args.target).context("--target")?.to_isometry();
    let seed = match &args.seed_q {
        Some(text) => {
            let q = parse_q(text).context("--seed-q")?;
            robot.check_q(&q).context("--seed-q")?;
            Some(q)
        }
        None => None,
    };
    let cfg = IkConfig { seed: args.seed, restarts: args.restarts, ..IkConfig::default() };
    match ik::solve(&robot, &target, seed.as_deref(), &cfg)? {
        IkOutcome::Solved(s) => Ok(json!({
            "robot": robot.name(),
            "tool": robot.tool_name(),
            "solved": true,
            "joints": robot.joints().iter().map(|j| j.name.clone()).collect::<Vec<_>>(),
            "q": s.q,
            "residual": { "position": s.residual.position, "orientation": s.residual.orientation },
            "tolerance": { "position": cfg.position_tolerance, "orientation": cfg.orientation_tolerance },
            "iterations": s.iterations,
            "attempts": s.attempts,
            "tool_pose": pose_json(&tool_pose(&robot, &s.q)),
        })),
        IkOutcome::Failed(f) => bail!(
            "--target {}: not reached by `{}` (tool `{}`): best residual {:.6} m, {:.6} rad \
             (tolerances {} m, {} rad) after {} attempts, at q = {:?}",
            args.target,
            robot.name(),
            robot.tool_name(),
            f.residual.position,
            f.residual.orientation,
            cfg.position_tolerance,
            cfg.orientation_tolerance,
            f.attempts,
            f.best_q
        ),
    }
}

/// `pomnetf reach`: builds (or reads) the reachability map of a scene and reports its share.
pub(crate) fn run_reach(args: &ReachArgs) -> anyhow::Result<Value> {
    let robot = args.robot.load()?;
    let scene = crate::load_scene(&args.scene)?;
    let cfg = ReachConfig {
        resolution: args.resolution,
        directions: args.directions,
        ..ReachConfig::default()
    };
    let started = Instant::now();
    let (map, cache) = match &args.cache {
        Some(dir) => {
            let (map, status) = ReachMap::load_or_build(
                &robot,
                &scene,
                &cfg,
                dir,
                &pomnetf_bench::progress::Bars::new(),
            )?;
            let status = match status {
                Status::Reused => "hit".to_string(),
                Status::Created => "built".to_string(),
                Status::Replaced(miss) => format!("rebuilt: {miss}"),
            };
            let path = ReachMap::cache_path(&robot, &scene, dir);
            (map, json!({ "path": path.display().to_string(), "status": status }))
        }
        None => (
            ReachMap::build(&robot, &scene, &cfg, &pomnetf_bench::progress::Bars::new())?,
            Value::Null,
        ),
    };
    let seconds = started.elapsed().as_secs_f64();
    let [nx, ny, nz] = map.dims();
    let step = map.step();
    Ok(json!({
        "scene": scene.name,
        "robot": robot.name(),
        "robot_digest": robot.digest(),
        "scene_digest": scene.digest(),
        "resolution": cfg.resolution,
        "directions": cfg.directions,
        "dims": [nx, ny, nz],
        "nodes": nx * ny * nz,
        "step": [step.x, step.y, step.z],
        "reachable_share": map.reachable_share(),
        "build_seconds": map.build_seconds(),
        "seconds": seconds,
        "threads": available_threads(),
        "cache": cache,
    }))
}

/// Joint values written `q1,...,qn`.
fn parse_q(text: &str) -> anyhow::Result<Vec<Real>> {
    text.split(',')
        .enumerate()
        .map(|(i, v)| {
            let v = v.trim();
            v.parse::<Real>()
                .ok()
                .filter(|x| x.is_finite())
                .with_context(|| format!("`{text}`: value {i} (`{v}`) is not a finite number"))
        })
        .collect()
}

/// A pose as `xyz`, `quaternion_wxyz` (w >= 0) and `rpy`.
fn pose_json(pose: &Isometry3<Real>) -> Value {
    let t = pose.translation.vector;
    let q = pose.rotation.coords;
    let sign = if q.w < 0.0 { -1.0 } else { 1.0 };
    let (roll, pitch, yaw) = pose.rotation.euler_angles();
    json!({
        "xyz": [t.x, t.y, t.z],
        "quaternion_wxyz": [sign * q.w, sign * q.x, sign * q.y, sign * q.z],
        "rpy": [roll, pitch, yaw],
    })
}

fn available_threads() -> usize {
    std::thread::available_parallelism().map_or(1, |n| n.get())
}
