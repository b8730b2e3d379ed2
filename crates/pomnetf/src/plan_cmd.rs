//! `pomnetf plan`: one planning query with a trained field (the flow of Eq. 13, then OManip,
//! RMP smoothing and the shared validation of `pomnetf_plan`) or with a baseline of
//! `pomnetf_baselines` (RRT-Connect, JIST); the full plan JSON to `--out` and a summary on
//! stdout. With `--case`, a case of a reproduce run instead (`replay_cmd`).

use std::path::{Path, PathBuf};

use anyhow::{Context, bail};
use clap::Args;
use pomnetf_baselines::{Jist, JistArm, JistArmConfig, JistConfig, RrtConnect, RrtConnectConfig};
use pomnetf_field::eval::FieldEvaluator;
use pomnetf_field::train::Variant;
use pomnetf_kinematics::Robot;
use pomnetf_kinematics::grasp::{GraspConfig, Gripper, sample_grasps_seeded};
use pomnetf_plan::{FieldPlanner, FieldPlannerConfig, Limits, PlanOutcome, Planner, Problem};
use serde::de::DeserializeOwned;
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
    #[arg(long, value_enum, default_value_t = PlannerArg::PomNetf, conflicts_with = "case")]
    planner: PlannerArg,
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

/// The planners of Table I.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
enum PlannerArg {
    /// The field planner on a POM-NeTF checkpoint.
    PomNetf,
    /// The field planner on an NTFields checkpoint.
    Ntfields,
    /// The field planner on a P-NTFields checkpoint.
    PNtfields,
    /// RRT-Connect in SE(3), then OManip.
    RrtConnect,
    /// The JIST-based planner of Table I (a navigation function guiding a tree of object
    /// poses, then OManip).
    Jist,
    /// The single-grasp JIST (a Jacobian-steered tree in joint space, one grasp, no regrasp).
    JistArm,
}

impl PlannerArg {
    fn name(self) -> &'static str {
        match self {
            PlannerArg::PomNetf => "pom-netf",
            PlannerArg::Ntfields => "ntfields",
            PlannerArg::PNtfields => "p-ntfields",
            PlannerArg::RrtConnect => "rrt-connect",
            PlannerArg::Jist => "jist",
            PlannerArg::JistArm => "jist-arm",
        }
    }

    /// The checkpoint variant of a field planner.
    fn variant(self) -> Option<Variant> {
        match self {
            PlannerArg::PomNetf => Some(Variant::PomNetf),
            PlannerArg::Ntfields => Some(Variant::Ntfields),
            PlannerArg::PNtfields => Some(Variant::PNtfields),
            PlannerArg::RrtConnect | PlannerArg::Jist | PlannerArg::JistArm => None,
        }
    }
}

/// Runs `pomnetf plan`; the summary JSON.
pub(crate) fn run_plan(args: &PlanArgs) -> anyhow::Result<Value> {
    if args.replay.case.is_some() {
        return replay_cmd::run_case(&args.replay, args.out.as_deref());
    }
    let name = args.planner.name();
    if !(args.time_limit.is_finite() && args.time_limit > 0.0) {
        bail!("--time-limit {}: must be a positive number of seconds", args.time_limit);
    }
    let Some(variant) = args.planner.variant() else {
        return run_baseline(args);
    };
    let Some(checkpoint) = args.checkpoint.as_deref() else {
        bail!("--planner {name} needs --checkpoint, a folder written by `pomnetf train`");
    };
    let meta = pomnetf_field::checkpoint::read_meta(checkpoint)?;
    if meta.variant != variant {
        bail!(
            "--planner {name}: the checkpoint {} holds a `{}` field (field.toml variant); use \
             --planner {} or another checkpoint",
            checkpoint.display(),
            variant_name(meta.variant),
            variant_name(meta.variant)
        );
    }
    let scene = load_scene(given(&args.scene, "--scene")?)?;
    if scene.digest() != meta.scene_digest {
        bail!(
            "{}: trained on scene `{}`, which differs from the scene given (`{}`)",
            checkpoint.display(),
            meta.scene,
            scene.name
        );
    }
    let object = load_object(given(&args.object, "--object")?, args.collision)?;
    let start = parse_pose(given(&args.start, "--start")?).context("--start")?;
    let goal = parse_pose(given(&args.goal, "--goal")?).context("--goal")?;
    let cfg: FieldPlannerConfig = read_config(args.config.as_deref())?;
    let robot = Robot::panda();
    let grasps =
        sample_grasps_seeded(&object, &Gripper::panda(), &GraspConfig::default(), args.grasp_seed);
    let problem = Problem::new(&scene, &object, &robot, &grasps, start, goal)?
        .with_limits(Limits { time_s: args.time_limit })?;
    let evaluator = FieldEvaluator::load(checkpoint)?;
    let field = evaluator.bind(object.cloud())?;
    let planner = FieldPlanner::new(name, field, cfg)?;
    let outcome = planner.plan(&problem)?;
    let mut summary = json!({
        "planner": name,
        "checkpoint": checkpoint.display().to_string(),
        "scene": scene.name,
        "object": object.name,
        "object_seen_in_training": meta.objects.contains(&object.name),
    });
    let out = args.out.as_deref().context("--out is required")?;
    finish_summary(&mut summary, &problem, grasps.len(), &outcome, out)?;
    Ok(summary)
}

/// `pomnetf plan --planner rrt-connect | jist | jist-arm`: no checkpoint.
fn run_baseline(args: &PlanArgs) -> anyhow::Result<Value> {
    let name = args.planner.name();
    if let Some(checkpoint) = &args.checkpoint {
        bail!("--planner {name} plans without a field; drop --checkpoint {}", checkpoint.display());
    }
    let scene = load_scene(given(&args.scene, "--scene")?)?;
    let object = load_object(given(&args.object, "--object")?, args.collision)?;
    let start = parse_pose(given(&args.start, "--start")?).context("--start")?;
    let goal = parse_pose(given(&args.goal, "--goal")?).context("--goal")?;
    let planner: Box<dyn Planner> = match args.planner {
        PlannerArg::RrtConnect => {
            let mut cfg: RrtConnectConfig = read_config(args.config.as_deref())?;
            cfg.seed = args.seed.unwrap_or(cfg.seed);
            Box::new(RrtConnect::new(cfg)?)
        }
        PlannerArg::JistArm => {
            let mut cfg: JistArmConfig = read_config(args.config.as_deref())?;
            cfg.seed = args.seed.unwrap_or(cfg.seed);
            Box::new(JistArm::new(cfg)?)
        }
        _ => {
            let mut cfg: JistConfig = read_config(args.config.as_deref())?;
            cfg.seed = args.seed.unwrap_or(cfg.seed);
            Box::new(Jist::new(cfg)?)
        }
    };
    let robot = Robot::panda();
    let grasps =
        sample_grasps_seeded(&object, &Gripper::panda(), &GraspConfig::default(), args.grasp_seed);
    let problem = Problem::new(&scene, &object, &robot, &grasps, start, goal)?
        .with_limits(Limits { time_s: args.time_limit })?;
    let outcome = planner.plan(&problem)?;
    let mut summary = json!({ "planner": name, "scene": scene.name, "object": object.name });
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

fn variant_name(variant: Variant) -> String {
    serde_json::to_value(variant)
        .ok()
        .and_then(|v| v.as_str().map(str::to_string))
        .unwrap_or_else(|| format!("{variant:?}"))
}

/// The planner settings of `--config`, or the defaults.
fn read_config<C: DeserializeOwned + Default>(path: Option<&Path>) -> anyhow::Result<C> {
    let Some(path) = path else { return Ok(C::default()) };
    let text = std::fs::read_to_string(path).with_context(|| format!("{}", path.display()))?;
    toml::from_str(&text).with_context(|| format!("{}: not a planner config", path.display()))
}
