//! `pomnetf plan`: one planning query with a trained field (the flow of Eq. 13, then OManip,
//! RMP smoothing and the shared validation of `pomnetf_plan`) or with a baseline of
//! `pomnetf_baselines` (RRT-Connect, JIST); the full plan JSON to `--out` and a summary on
//! stdout. With `--case`, a case of a reproduce run instead (`replay_cmd`).

use std::path::{Path, PathBuf};

use anyhow::{Context, bail};
use clap::Args;
use pomnetf_bench::Method;
use pomnetf_bench::planners::{FieldCheckpoint, PlannerSettings, planner};
use pomnetf_kinematics::Robot;
use pomnetf_kinematics::grasp::{GraspConfig, Gripper, sample_grasps_seeded};
use pomnetf_plan::{Limits, PlanOutcome, Problem};
use serde_json::{Value, json};

use crate::{Collision, load_object, load_scene, parse_pose, replay_cmd};

/// `pomnetf plan`.
#[derive(Debug, Args)]
pub(crate) struct PlanArgs {
    #[command(flatten)]
    replay: replay_cmd::CaseArgs,
    /// A built-in scene (tabletop, u_tunnel, cabinet) or a scene TOML file; it must be the
    /// scene the checkpoint was trained on.
    #[arg(long, required_unless_present = "case", conflicts_with = "case")]
    scene: Option<String>,
    /// A built-in object name or an .obj/.stl mesh file.
    #[arg(long, required_unless_present = "case", conflicts_with = "case")]
    object: Option<String>,
    /// The start object pose `x,y,z,roll,pitch,yaw` (meters, radians).
    #[arg(long, allow_hyphen_values = true, required_unless_present = "case")]
    #[arg(conflicts_with = "case")]
    start: Option<String>,
    /// The goal object pose `x,y,z,roll,pitch,yaw`.
    #[arg(long, allow_hyphen_values = true, required_unless_present = "case")]
    #[arg(conflicts_with = "case")]
    goal: Option<String>,
    /// A checkpoint folder written by `pomnetf train` (the field planners need one).
    #[arg(long, conflicts_with = "case")]
    checkpoint: Option<PathBuf>,
    /// The planner; a field planner's name must match the checkpoint's variant.
    #[arg(long, value_enum, default_value_t = Method::PomNetf, conflicts_with = "case")]
    planner: Method,
    /// A TOML file of planner settings: for the field planners `[flow]`, `[omanip]`,
    /// `[validation]`, `smoothing`, `[rmp]` (see docs/formats.md); for the baselines the fields
    /// of `RrtConnectConfig`, `JistConfig` or `JistArmConfig` (pomnetf-baselines).
    #[arg(long, conflicts_with = "case")]
    config: Option<PathBuf>,
    /// Seed of the grasp sampler.
    #[arg(long, default_value_t = 0, conflicts_with = "case")]
    grasp_seed: u64,
    /// Seed of a baseline's sampling (RRT-Connect, JIST); it overrides the config's `seed`.
    #[arg(long, conflicts_with = "case")]
    seed: Option<u64>,
    /// Wall-clock budget of the planner, seconds (positive).
    #[arg(long, allow_hyphen_values = true, default_value_t = Limits::default().time_s)]
    #[arg(conflicts_with = "case")]
    time_limit: f64,
    /// Collision geometry of mesh objects.
    #[arg(long, value_enum, default_value_t = Collision::Hull, conflicts_with = "case")]
    collision: Collision,
    /// Where the plan JSON goes (written only when a plan is found; with --case, default
    /// plan.json).
    #[arg(long, visible_alias = "output", required_unless_present = "case")]
    out: Option<PathBuf>,
}

/// Runs `pomnetf plan`; the summary JSON.
pub(crate) fn run_plan(args: &PlanArgs) -> anyhow::Result<Value> {
    if args.replay.case.is_some() {
        return replay_cmd::run_case(&args.replay, args.out.as_deref());
    }
    let method = args.planner;
    let name = method.name();
    if !(args.time_limit.is_finite() && args.time_limit > 0.0) {
        bail!("--time-limit {}: must be a positive number of seconds", args.time_limit);
    }
    match (method.variant(), &args.checkpoint) {
        (Some(_), None) => {
            bail!("--planner {name} needs --checkpoint, a folder written by `pomnetf train`")
        }
        (None, Some(checkpoint)) => bail!(
            "--planner {name} plans without a field; drop --checkpoint {}",
            checkpoint.display()
        ),
        _ => {}
    }
    let scene = load_scene(given(&args.scene, "--scene")?)?;
    let checkpoint = args
        .checkpoint
        .as_deref()
        .map(|dir| FieldCheckpoint::open(dir, &scene, Some(method)))
        .transpose()?;
    let object = load_object(given(&args.object, "--object")?, args.collision)?;
    let start = parse_pose(given(&args.start, "--start")?).context("--start")?;
    let goal = parse_pose(given(&args.goal, "--goal")?).context("--goal")?;
    let field = checkpoint.as_ref().map(|c| c.evaluator.bind(object.cloud())).transpose()?;
    let settings = PlannerSettings { config: args.config.as_deref(), seed: args.seed };
    let planner = planner(method, field.as_ref(), &settings)?;
    let robot = Robot::panda();
    let grasps =
        sample_grasps_seeded(&object, &Gripper::panda(), &GraspConfig::default(), args.grasp_seed);
    let problem = Problem::new(&scene, &object, &robot, &grasps, start, goal)?
        .with_limits(Limits { time_s: args.time_limit })?;
    let outcome = planner.plan(&problem)?;
    let mut summary = match &checkpoint {
        Some(c) => json!({
            "planner": name,
            "checkpoint": c.dir.display().to_string(),
            "scene": scene.name,
            "object": object.name,
            "object_seen_in_training": c.meta.objects.contains(&object.name),
        }),
        None => json!({ "planner": name, "scene": scene.name, "object": object.name }),
    };
    let out = args.out.as_deref().context("--out is required")?;
    finish_summary(&mut summary, &problem, grasps.len(), &outcome, out)?;
    Ok(summary)
}

/// The summary fields every planner shares; the plan JSON written to `out` when solved.
fn finish_summary(
    summary: &mut Value,
    problem: &Problem<'_>,
    grasps: usize,
    outcome: &PlanOutcome,
    out: &Path,
) -> anyhow::Result<()> {
    summary["start"] = json!(problem.start());
    summary["goal"] = json!(problem.goal());
    summary["grasps"] = json!(grasps);
    summary["solved"] = json!(outcome.is_solved());
    summary["stats"] = json!(outcome.stats());
    match outcome {
        PlanOutcome::Solved(plan) => {
            let text = serde_json::to_string_pretty(plan).expect("plans serialize");
            std::fs::write(out, text).with_context(|| format!("{}", out.display()))?;
            summary["out"] = json!(out.display().to_string());
            summary["segments"] = json!(plan.segments.len());
            summary["regrasp_poses"] =
                json!(plan.regrasps.iter().map(|r| r.pose).collect::<Vec<_>>());
            summary["waypoints"] =
                json!(plan.segments.iter().map(|s| s.joint_path.len()).sum::<usize>());
        }
        PlanOutcome::Failed(failure) => {
            summary["out"] = Value::Null;
            summary["reason"] = json!(failure.reason);
        }
    }
    Ok(())
}

/// The value of a flag that clap requires without `--case`.
fn given<'a>(value: &'a Option<String>, flag: &str) -> anyhow::Result<&'a str> {
    value.as_deref().with_context(|| format!("{flag} is required (or --case)"))
}
