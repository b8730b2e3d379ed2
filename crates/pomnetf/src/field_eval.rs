//! `pomnetf field eval`: how well a field plans object paths on its own (no arm): seeded random
//! queries, the Eq. 13 flow, the shared dense object-path validator, and the straight line
//! checked the same way as a baseline.

use std::path::PathBuf;
use std::time::Instant;

use anyhow::Context;
use pomnetf_bench::cases::random_queries_where;
use pomnetf_field::checkpoint;
use pomnetf_field::eval::FieldEvaluator;
use pomnetf_geometry::{
    AlwaysReachable, ConstantSpeedField, Object, Pose, Reachability, Real, Scene,
};
use pomnetf_kinematics::Robot;
use pomnetf_kinematics::grasp::{GraspConfig, Gripper, sample_grasps_seeded};
use pomnetf_kinematics::reach::{ReachConfig, ReachMap};
use pomnetf_plan::{
    FieldPlanner, FieldPlannerConfig, FlowConfig, HoldConfig, ObjectPathFailure, PlanOutcome,
    Planner, Problem, ValidationConfig, check_object_path, hold_at,
};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use serde_json::{Value, json};

/// The settings of `pomnetf field eval`.
#[derive(Debug, clap::Args)]
pub(crate) struct EvalArgs {
    /// A checkpoint folder written by `pomnetf train`.
    #[arg(long)]
    checkpoint: PathBuf,
    /// The scene (default: the checkpoint's, which must be built in).
    #[arg(long)]
    scene: Option<String>,
    /// Comma-separated built-in object names (default: the checkpoint's objects).
    #[arg(long)]
    objects: Option<String>,
    /// Number of queries (objects taken in turn).
    #[arg(long, default_value_t = 120)]
    queries: usize,
    /// Seed of the queries.
    #[arg(long, default_value_t = 0)]
    seed: u64,
    /// Smallest translation between start and goal, meters.
    #[arg(long, default_value_t = 0.2)]
    min_separation: Real,
    /// The flow's step eta (metric meters per unit speed).
    #[arg(long)]
    step: Option<Real>,
    /// The flow's stop distance d_s, metric meters.
    #[arg(long)]
    stop: Option<Real>,
    /// Also run the full planner (flow, OManip with the Panda and regrasps, smoothing, the
    /// shared plan validator) on each query; the queries' poses are then also reachable (the
    /// Panda's reachability map of the scene, cached in `--cache`) and held (some grasp with a
    /// collision-free IK solution at both ends). As a control, the same
    /// planner on the straight line (T = distance) runs on the queries whose straight object
    /// path is valid: it bounds what the arm side can do on easy queries.
    #[arg(long)]
    arm: bool,
    /// Folder of the reachability-map cache.
    #[arg(long, default_value = "target/pomnetf/cache")]
    cache: PathBuf,
}

fn median(mut v: Vec<Real>) -> Option<Real> {
    if v.is_empty() {
        return None;
    }
    v.sort_by(Real::total_cmp);
    Some(v[v.len() / 2])
}

fn failure_kind(f: &ObjectPathFailure) -> &'static str {
    match f {
        ObjectPathFailure::Collision { .. } => "collision",
        ObjectPathFailure::OutsideWorkspace { .. } => "outside-workspace",
        ObjectPathFailure::Endpoint { .. } => "endpoint",
        ObjectPathFailure::NonFinite { .. } => "non-finite",
        ObjectPathFailure::Empty => "empty",
    }
}

/// Runs the queries and reports success rates, lengths and timings.
pub(crate) fn run_eval(args: &EvalArgs) -> anyhow::Result<Value> {
    let meta = checkpoint::read_meta(&args.checkpoint)?;
    let scene = Scene::resolve(args.scene.as_deref().unwrap_or(&meta.scene))
        .with_context(|| format!("the scene of {}", args.checkpoint.display()))?;
    let names: Vec<String> = match &args.objects {
        Some(list) => list.split(',').map(|s| s.trim().to_string()).collect(),
        None => meta.objects.clone(),
    };
    let objects =
        names.iter().map(String::as_str).map(Object::resolve).collect::<Result<Vec<_>, _>>()?;
    anyhow::ensure!(!objects.is_empty(), "no objects to evaluate");
    let evaluator = FieldEvaluator::load(&args.checkpoint)?;
    let fields =
        objects.iter().map(|o| evaluator.bind(o.cloud())).collect::<Result<Vec<_>, _>>()?;
    let mut flow_cfg = FlowConfig::default();
    if let Some(step) = args.step {
        flow_cfg.step = step;
    }
    if let Some(stop) = args.stop {
        flow_cfg.stop_distance = stop;
    }
    let check_cfg = ValidationConfig::default();
    let metric = evaluator.metric();
    let robot = Robot::panda();
    let reach = if args.arm {
        let (map, _) = ReachMap::load_or_build(
            &robot,
            &scene,
            &ReachConfig::default(),
            &args.cache,
            &pomnetf_bench::progress::Bars::new(),
        )?;
        Some(map)
    } else {
        None
    };
    let reach_ref: &dyn Reachability = match &reach {
        Some(map) => map,
        None => &AlwaysReachable,
    };
    let grasps: Vec<_> = if args.arm {
        objects
            .iter()
            .map(|o| sample_grasps_seeded(o, &Gripper::panda(), &GraspConfig::default(), 0))
            .collect()
    } else {
        Vec::new()
    };
    // With the arm, as in the reproduction's cases: the Panda holds the object at both ends.
    let mut rng = ChaCha8Rng::seed_from_u64(args.seed);
    let hold = HoldConfig::default();
    let mut held = |k: usize, p: &Pose| {
        !args.arm || hold_at(&scene, &objects[k], &robot, &grasps[k], p, &hold, &mut rng).is_some()
    };
    let queries = random_queries_where(
        &scene,
        &objects,
        reach_ref,
        args.queries,
        args.seed,
        args.min_separation,
        &mut held,
    );
    let (mut solved, mut straight_ok, mut met) = (0usize, 0usize, 0usize);
    let (mut ratios, mut lengths, mut millis) = (Vec::new(), Vec::new(), Vec::new());
    let mut kinds = std::collections::BTreeMap::<String, usize>::new();
    let planner_cfg = FieldPlannerConfig { flow: flow_cfg, ..FieldPlannerConfig::default() };
    // The planner is named after the checkpoint's variant (pom-netf, ntfields, p-ntfields).
    let name = serde_json::to_value(meta.variant)?.as_str().unwrap_or("field").to_string();
    let planners = fields
        .iter()
        .map(|f| FieldPlanner::new(&name, f, planner_cfg.clone()).map_err(anyhow::Error::from))
        .collect::<anyhow::Result<Vec<_>>>()?;
    // The control: the same planner on a field whose flow is the straight line (T = distance),
    // run where the straight object path is valid; it bounds what OManip can do on easy queries.
    let straight_field = ConstantSpeedField { metric, speed: 1.0 };
    let straight_planner = FieldPlanner::new("straight", &straight_field, planner_cfg.clone())?;
    let (mut straight_tried, mut straight_arm_solved) = (0usize, 0usize);
    let (mut arm_solved, mut arm_regrasp, mut arm_ms) = (0usize, 0usize, Vec::new());
    let mut arm_reasons = std::collections::BTreeMap::<String, usize>::new();
    let mut failures = Vec::new();
    let mut n = 0;
    for (i, q) in queries.iter().enumerate() {
        let (k, start, goal) = (q.object, q.start, q.goal);
        n += 1;
        let straight = check_object_path(
            &scene,
            &objects[k],
            &[start, goal],
            &start,
            &goal,
            &metric,
            &check_cfg,
        );
        straight_ok += usize::from(straight.is_ok());
        let t0 = Instant::now();
        let path = pomnetf_plan::object_path_within(
            &fields[k],
            &start,
            &goal,
            &flow_cfg,
            &scene.workspace,
        );
        millis.push(t0.elapsed().as_secs_f64() * 1e3);
        let kind = if path.met() {
            met += 1;
            match check_object_path(
                &scene,
                &objects[k],
                &path.poses,
                &start,
                &goal,
                &metric,
                &check_cfg,
            ) {
                Ok(stats) => {
                    solved += 1;
                    lengths.push(stats.length);
                    ratios.push(stats.length / metric.distance(&start, &goal));
                    "solved".to_string()
                }
                Err(f) => {
                    if failures.len() < 8 {
                        failures.push(json!({
                            "query": i, "object": names[k], "start": start, "goal": goal,
                            "failure": f,
                        }));
                    }
                    failure_kind(&f).to_string()
                }
            }
        } else {
            format!("flow-{}", serde_json::to_value(path.stop)?.as_str().unwrap_or("stop"))
        };
        *kinds.entry(kind).or_default() += 1;
        if args.arm {
            let problem = Problem::new(&scene, &objects[k], &robot, &grasps[k], start, goal)?
                .with_reachability(reach_ref);
            let t0 = Instant::now();
            let outcome = planners[k].plan(&problem)?;
            arm_ms.push(t0.elapsed().as_secs_f64() * 1e3);
            let reason = match &outcome {
                PlanOutcome::Solved(plan) => {
                    arm_solved += 1;
                    arm_regrasp += usize::from(!plan.regrasps.is_empty());
                    "solved".to_string()
                }
                PlanOutcome::Failed(f) => serde_json::to_value(&f.reason)?
                    .get("kind")
                    .and_then(Value::as_str)
                    .unwrap_or("failed")
                    .to_string(),
            };
            *arm_reasons.entry(reason).or_default() += 1;
            if straight.is_ok() {
                straight_tried += 1;
                let out = straight_planner.plan(&problem)?;
                let ok = out.is_solved();
                if !ok && std::env::var_os("POMNETF_DIAG").is_some() {
                    eprintln!(
                        "DIAG q{i} {} {}",
                        names[k],
                        serde_json::to_string(&out.stats().omanip)?
                    );
                }
                straight_arm_solved += usize::from(ok);
            }
        }
    }
    let pct = |x: usize| if n == 0 { 0.0 } else { 100.0 * x as Real / n as Real };
    Ok(json!({
        "checkpoint": args.checkpoint.display().to_string(),
        "scene": scene.name,
        "objects": names,
        "queries": n,
        "reachable_queries": args.arm,
        "success_rate_percent": pct(solved),
        "flow_met_percent": pct(met),
        "straight_line_success_percent": pct(straight_ok),
        "median_length_m": median(lengths),
        "median_length_over_distance": median(ratios),
        "median_flow_ms": median(millis),
        "outcomes": kinds,
        "failure_examples": failures,
        "flow": flow_cfg,
        "arm": args.arm.then(|| json!({
            "success_rate_percent": pct(arm_solved),
            "with_regrasp": arm_regrasp,
            "median_plan_ms": median(arm_ms.clone()),
            "outcomes": arm_reasons,
            "straight_line_control": {
                "queries_with_valid_straight_path": straight_tried,
                "solved": straight_arm_solved,
            },
        })),
    }))
}
