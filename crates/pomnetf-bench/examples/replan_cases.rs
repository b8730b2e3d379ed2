//! Diagnostic: a field method of a reproduce run replanned on that run's cases of one scene,
//! with planner settings from a file: how a planner change moves the success rate, without
//! retraining and without touching the stored results.
//!
//! `cargo run --release -p pomnetf-bench --example replan_cases -- <run dir> <scene name or
//! file> <method> [<FieldPlannerConfig TOML>]` (a sampling baseline, `rrt-connect` or `jist`,
//! plans with its default settings and the profiles' seed, as the table, or with its own
//! config TOML in place of the planner config); `REPLAN_CASES=3,8` plans only those cases,
//! `REPLAN_TIME_LIMIT=20` gives each plan 20 s instead of the profiles' 5 s.
//! Prints one line per case (solved, time, OManip's counts, a digest of the plan's motion) and
//! the totals.

use std::path::{Path, PathBuf};

use anyhow::Context;
use pomnetf_bench::Method;
use pomnetf_bench::case_file::CaseFile;
use pomnetf_bench::planners::{PlannerSettings, planner};
use pomnetf_field::eval::FieldEvaluator;
use pomnetf_geometry::placement::{RestConfig, Rests};
use pomnetf_geometry::{Object, Scene};
use pomnetf_kinematics::Robot;
use pomnetf_kinematics::grasp::{GraspConfig, Gripper, sample_grasps_seeded};
use pomnetf_kinematics::reach::{ReachConfig, ReachMap};
use pomnetf_plan::{Limits, Planner, Problem};

#[global_allocator]
static GLOBAL: mimalloc::MiMalloc = mimalloc::MiMalloc;

fn main() -> anyhow::Result<()> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    anyhow::ensure!(args.len() >= 3, "usage: replan_cases <run dir> <scene> <method> [config]");
    let dir = PathBuf::from(&args[0]);
    let scene = Scene::resolve(&args[1])?;
    let method = Method::parse(&args[2])
        .with_context(|| format!("{}: not a method ({})", args[2], Method::names(&Method::ALL)))?;
    // A field method plans with the planner config given; a sampling baseline with its own
    // config TOML when given, else with its default settings and the profiles' seed (1), as
    // the table does.
    let config = args.get(3).map(Path::new);
    let settings = match (method.variant(), config) {
        (None, None) => PlannerSettings::seeded(1),
        _ => PlannerSettings { config, seed: None },
    };
    let cases_path = dir.join("cases").join(format!("{}.json", scene.name));
    let cases: CaseFile = serde_json::from_slice(
        &std::fs::read(&cases_path).with_context(|| format!("{}", cases_path.display()))?,
    )?;
    let robot = Robot::panda();
    let (reach, _) = ReachMap::load_or_build(
        &robot,
        &scene,
        &ReachConfig::default(),
        &dir.join("cache").join("reach"),
        &pomnetf_geometry::progress::Silent,
    )?;
    let objects: Vec<Object> =
        cases.objects.iter().map(|o| Object::builtin(&o.name)).collect::<Result<_, _>>()?;
    let grasps: Vec<_> = objects
        .iter()
        .map(|o| sample_grasps_seeded(o, &Gripper::panda(), &GraspConfig::default(), 0))
        .collect();
    let field_dir: PathBuf = dir.join("fields").join(format!("{}-{method}", scene.name));
    let evaluator = match method.variant() {
        None => None,
        Some(_) => Some(FieldEvaluator::load(Path::new(&field_dir))?),
    };
    let fields = match &evaluator {
        Some(e) => objects.iter().map(|o| e.bind(o.cloud())).collect::<Result<Vec<_>, _>>()?,
        None => Vec::new(),
    };
    let mut planners: Vec<Box<dyn Planner + '_>> = Vec::with_capacity(objects.len());
    for k in 0..objects.len() {
        planners.push(planner(method, fields.get(k), &settings)?);
    }
    let only: Option<Vec<usize>> = std::env::var("REPLAN_CASES")
        .ok()
        .map(|v| v.split(',').map(|i| i.trim().parse()).collect::<Result<_, _>>())
        .transpose()?;
    let time_s: f64 = match std::env::var("REPLAN_TIME_LIMIT") {
        Ok(v) => v.trim().parse().with_context(|| format!("REPLAN_TIME_LIMIT={v}: not seconds"))?,
        Err(_) => 5.0,
    };
    // The objects' stable rests computed once, as the reproduce run gives them its problems.
    let rests: Vec<Option<Rests>> =
        objects.iter().map(|o| Rests::new(o, &RestConfig::default()).ok()).collect();
    let (mut n, mut solved, mut total_s) = (0, 0, 0.0);
    for (i, q) in cases.queries.iter().enumerate() {
        if only.as_ref().is_some_and(|o| !o.contains(&i)) {
            continue;
        }
        let mut problem =
            Problem::new(&scene, &objects[q.object], &robot, &grasps[q.object], q.start, q.goal)?
                .with_reachability(&reach)
                .with_limits(Limits { time_s })?;
        if let Some(r) = &rests[q.object] {
            problem = problem.with_rests(r);
        }
        let outcome = planners[q.object].plan(&problem)?;
        let stats = outcome.stats();
        let o = &stats.omanip;
        let t = stats.timings.total_s - stats.timings.validation_s;
        n += 1;
        solved += usize::from(outcome.is_solved());
        total_s += t;
        let failure = match &outcome {
            pomnetf_plan::PlanOutcome::Failed(f) => {
                serde_json::to_value(&f.reason)?["kind"].as_str().unwrap_or("failed").to_string()
            }
            _ => "-".into(),
        };
        // A fingerprint of the plan's motion (not its timings): the same digest before and after
        // a change that should not move behaviour means the same plan.
        let digest = match outcome.plan() {
            Some(p) => {
                let motion = serde_json::to_string(&(&p.object_path, &p.segments, &p.regrasps))?;
                let mut h = std::hash::DefaultHasher::new();
                std::hash::Hash::hash(&motion, &mut h);
                format!("{:016x}", std::hash::Hasher::finish(&h))
            }
            None => "-".repeat(16),
        };
        println!(
            "case {i:2} {:20} solved {:5} {t:6.3} s {failure:14} grasps {:4} decouples {:3} \
             splits {:2} regrasp {:2} screens {:5} carries {}/{} depth {} transits {}/{} path {:.3} s omanip {:.3} s queries {} plan {digest}",
            objects[q.object].name,
            outcome.is_solved(),
            o.grasps_tried,
            o.decouples,
            o.path_splits,
            o.regrasp_splits,
            o.rest_screens,
            o.carries,
            o.carries_tried,
            o.max_depth,
            o.found_transits,
            o.searched_transits,
            stats.timings.flow_s,
            stats.timings.omanip_s,
            stats.clearance_queries,
        );
    }
    println!("solved {solved}/{n}, planning time {total_s:.2} s in all");
    Ok(())
}
