//! The pipeline behind Table I and Table II: per scene, the reachability map, the grasps, the
//! test cases, one field per field method, then every method on the same cases with the same
//! validator; the metrics and the training times to one JSON record.
//!
//! Every stage leaves an artefact under the output folder and reuses it while its inputs are
//! unchanged: `cases/<scene>.json`, `fields/<scene>-<method>/` (a checkpoint and its dataset;
//! an unfinished one resumes), `results/<scene>-<method>.json` with every solved case's plan in
//! `plans/<scene>-<method>/<case>.json` (keyed also by the source
//! revision in [`crate::stored::SOURCE_REVISION_VAR`], so a changed planner plans again; the fields are keyed
//! by their data, settings and scene only). An interrupted run loses at most the stage it was
//! in.
//!
//! Metrics as the paper (SPEC.md §8): Time is the wall time of a planner call to a feasible
//! plan (object path, OManip, smoothing; our independent validation is timed apart), Length the
//! object's total translation along the plan, SR the share of cases whose plan passed the
//! shared validator. Success is decided by the planners' work budgets (the time limit is a
//! safety net), so the cases of a method are planned [`crate::parallel::planning_threads`] at a time, each call
//! on one thread: the outcomes are those of a sequential run, and each call's time is its own
//! thread's wall time (beside the other cases being planned on the other cores).

use std::path::PathBuf;
use std::time::Instant;

use anyhow::Context;
use pomnetf_field::checkpoint;
use pomnetf_geometry::cache::Status;
use pomnetf_geometry::progress::Progress;
use pomnetf_geometry::{Object, Scene};
use pomnetf_kinematics::Robot;
use pomnetf_kinematics::grasp::Grasp;
use pomnetf_kinematics::reach::ReachMap;
use pomnetf_plan::Planner;

use crate::case_file::{CaseFile, case_file};
use crate::case_setup::{CaseSetup, case_problem, object_rests};
use crate::check_plans::check_dir;
use crate::fixture::trained_field;
use crate::method::Method;
use crate::parallel::{in_parallel, planning_threads};
use crate::planners::{PlannerSettings, method_field, planner};
use crate::profile::{Profile, resolve_objects};
use crate::records::{
    CaseRecord, MethodResults, RESULTS_SCHEMA, Results, SceneResults, TrainingRecord, mean_std,
    record, shortest_length_mean, summarize,
};
use crate::run_dir::{field_dir, plan_path, plans_dir, table_grasps, table_reach};
use crate::stored::{StoredResult, stored_result};

/// What to run.
#[derive(Debug, Clone)]
pub struct RunOptions {
    /// The profile.
    pub profile: Profile,
    /// Only these scenes (default: the profile's).
    pub scenes: Option<Vec<String>>,
    /// Only these methods (default: the profile's).
    pub methods: Option<Vec<Method>>,
    /// The output folder (artefacts and `results.json`).
    pub out_dir: PathBuf,
    /// Read the objects from `<dir>/<name>.obj` instead of the embedded models.
    pub objects_dir: Option<PathBuf>,
    /// Train the fields only (Table II), plan nothing.
    pub train_only: bool,
    /// Check every stored plan with the independent oracle ([`crate::check_plans`]) and fail
    /// the run, after writing its record, when it finds a violation.
    pub check_plans: bool,
}

/// Runs the pipeline and writes `<out>/results.json`; returns the results. Each stage and
/// the cases planned are reported to `progress`.
pub fn run(opts: &RunOptions, progress: &dyn Progress) -> anyhow::Result<Results> {
    let started = Instant::now();
    let profile = &opts.profile;
    let scenes = opts.scenes.clone().unwrap_or_else(|| profile.scenes.clone());
    let methods = opts.methods.clone().unwrap_or_else(|| profile.methods.clone());
    let seen = resolve_objects(&profile.seen_objects, opts.objects_dir.as_deref())?;
    let unseen = resolve_objects(&profile.unseen_objects, opts.objects_dir.as_deref())?;
    let robot = Robot::panda();
    let objects: Vec<&Object> = seen.iter().chain(&unseen).collect();
    let grasps: Vec<Vec<Grasp>> =
        objects.iter().map(|o| table_grasps(&opts.out_dir, o)).collect::<anyhow::Result<_>>()?;
    // The real Panda's meshes for the oracle, when `../shared` is there.
    let real = if opts.check_plans { pomnetf_oracle::panda::real() } else { None };
    let mut failed_checks: Vec<String> = Vec::new();
    let mut res = Results {
        schema: RESULTS_SCHEMA,
        profile: profile.name.clone(),
        machine: machine(),
        wall_seconds: 0.0,
        scenes: Vec::new(),
    };
    for scene_name in &scenes {
        let scene = Scene::resolve(scene_name).with_context(|| format!("scene `{scene_name}`"))?;
        stage(opts, progress, &format!("{}: reachability map", scene.name));
        let reach = table_reach(&robot, &scene, &opts.out_dir, progress)?;
        let cases = case_file(
            &profile.cases,
            &opts.out_dir,
            &scene,
            &robot,
            &seen,
            &unseen,
            &grasps,
            &reach,
        )?;
        let mut scene_res = SceneResults {
            scene: scene.name.clone(),
            cases: cases.queries.len(),
            unseen_cases: cases.queries.iter().filter(|q| !cases.objects[q.object].seen).count(),
            training: Vec::new(),
            methods: Vec::new(),
            straight_distance_mean_m: mean_std(
                &cases
                    .queries
                    .iter()
                    .map(|q| q.start.translation_distance(&q.goal))
                    .collect::<Vec<_>>(),
            )
            .0
            .unwrap_or(0.0),
            shortest_length_mean_m: None,
            turned_cases: cases
                .queries
                .iter()
                .filter(|q| {
                    crate::cases::turn_angle(&q.start, &q.goal) >= std::f64::consts::FRAC_PI_2
                })
                .count(),
        };
        let data_cfg = profile.data_config();
        for &method in &methods {
            let Some(variant) = method.variant() else { continue };
            stage(opts, progress, &format!("{}: training the {} field", scene.name, method.name()));
            let dir = field_dir(&opts.out_dir, &scene, method);
            let trained = trained_field(
                &scene,
                &seen,
                &reach,
                &data_cfg,
                &profile.train_config(variant),
                &dir,
                progress,
            )?;
            let meta = checkpoint::read_meta(&dir)?;
            scene_res.training.push(TrainingRecord {
                method,
                seconds: meta.train_seconds,
                steps: meta.step,
                reused: trained.report.is_none(),
                checkpoint: dir,
            });
        }
        if !opts.train_only {
            for &method in &methods {
                stage(opts, progress, &format!("{}: planning with {}", scene.name, method.name()));
                let mut m = run_method(
                    opts, progress, &scene, &robot, &reach, &objects, &grasps, &cases, method,
                )?;
                if opts.check_plans {
                    stage(
                        opts,
                        progress,
                        &format!("{}: the oracle on {}'s plans", scene.name, method.name()),
                    );
                    let dir = plans_dir(&opts.out_dir, &scene, method);
                    let check = check_dir(&dir, &scene, &objects, &cases.queries, real.as_ref())?;
                    if !check.passed() {
                        failed_checks.push(format!("{} {}", scene.name, method.name()));
                    }
                    m.plan_check = Some(check);
                }
                scene_res.methods.push(m);
            }
            scene_res.shortest_length_mean_m = shortest_length_mean(&scene_res.methods);
        }
        res.scenes.push(scene_res);
    }
    res.wall_seconds = started.elapsed().as_secs_f64();
    let path = opts.out_dir.join(if opts.train_only { "training.json" } else { "results.json" });
    let text = serde_json::to_string_pretty(&res).expect("results serialize");
    pomnetf_geometry::cache::write_atomic(&path, text.as_bytes())
        .with_context(|| format!("{}", path.display()))?;
    if !failed_checks.is_empty() {
        let mut lines = Vec::new();
        for m in res.scenes.iter().flat_map(|s| s.methods.iter().map(move |m| (s, m))) {
            if let (scene, MethodResults { plan_check: Some(c), method, .. }) = m {
                let ours = c.ours.iter().map(|v| ("our Panda", v));
                let real = c.real.iter().flatten().map(|v| ("the real Panda's meshes", v));
                for (robot, v) in ours.chain(real).take(20) {
                    lines.push(format!("  {} {} ({robot}): {v}", scene.scene, method.name()));
                }
            }
        }
        return Err(
            OracleRefused { results: path, methods: failed_checks, violations: lines }.into()
        );
    }
    Ok(res)
}

/// A run whose stored plans the oracle refused ([`RunOptions::check_plans`]): its results are
/// written all the same (`results`), with the refusals in each method's `plan_check`, so a
/// caller can still record them.
#[derive(Debug)]
pub struct OracleRefused {
    /// The run's `results.json`.
    pub results: PathBuf,
    /// The refused `scene method` pairs.
    pub methods: Vec<String>,
    /// The first violations, one line each.
    pub violations: Vec<String>,
}

impl std::fmt::Display for OracleRefused {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "the oracle refuses stored plans of {} (record in {}):\n{}",
            self.methods.join(", "),
            self.results.display(),
            self.violations.join("\n")
        )
    }
}

impl std::error::Error for OracleRefused {}

/// A stage of the run, reported as `[<profile>] <what>`.
fn stage(opts: &RunOptions, progress: &dyn Progress, what: &str) {
    progress.start(&format!("[{}] {what}", opts.profile.name), 0);
}

/// The machine, in words.
pub fn machine() -> String {
    let threads = std::thread::available_parallelism().map_or(1, usize::from);
    format!("{threads} threads, {} {}", std::env::consts::OS, std::env::consts::ARCH)
}

/// One method on every case of a scene (the stored records when their inputs are unchanged).
#[allow(clippy::too_many_arguments, reason = "the pipeline's state, passed down once")]
fn run_method(
    opts: &RunOptions,
    progress: &dyn Progress,
    scene: &Scene,
    robot: &Robot,
    reach: &ReachMap,
    objects: &[&Object],
    grasps: &[Vec<Grasp>],
    cases: &CaseFile,
    method: Method,
) -> anyhow::Result<MethodResults> {
    let stored = stored_result(&opts.profile, &opts.out_dir, scene, cases, method)?;
    let plan_all = || -> anyhow::Result<Vec<CaseRecord>> {
        let evaluator = method_field(&opts.out_dir, scene, method)?;
        let fields = match &evaluator {
            Some(e) => objects.iter().map(|o| e.bind(o.cloud())).collect::<Result<Vec<_>, _>>()?,
            None => Vec::new(),
        };
        // The planners are built per worker thread (a planner need not be shared); each case
        // is one call with its own seeded state and work budgets, so which thread plans it,
        // and in which order, changes nothing but the clock.
        let settings = PlannerSettings::seeded(opts.profile.cases.seed);
        let planners_of = || -> anyhow::Result<Vec<Box<dyn Planner + '_>>> {
            (0..objects.len()).map(|k| planner(method, fields.get(k), &settings)).collect()
        };
        progress.start(&format!("{} {}", scene.name, method.name()), cases.queries.len() as u64);
        let rests = object_rests(objects);
        let setup = CaseSetup {
            scene,
            robot,
            reach,
            objects,
            grasps,
            rests: &rests,
            profile: &opts.profile,
        };
        // Every solved case's plan, as `plans/<scene>-<method>/<case>.json` (a fresh folder).
        let plans_dir = plans_dir(&opts.out_dir, scene, method);
        if plans_dir.exists() {
            std::fs::remove_dir_all(&plans_dir)
                .with_context(|| format!("{}", plans_dir.display()))?;
        }
        std::fs::create_dir_all(&plans_dir).with_context(|| format!("{}", plans_dir.display()))?;
        let plan_one =
            |planners: &Vec<Box<dyn Planner + '_>>, i: usize| -> anyhow::Result<CaseRecord> {
                let q = &cases.queries[i];
                let object = objects[q.object];
                let problem = case_problem(&setup, q)?;
                let outcome = planners[q.object].plan(&problem)?;
                if let Some(plan) = outcome.plan() {
                    let file = plan_path(&opts.out_dir, scene, method, i);
                    let text = serde_json::to_string(plan).expect("plans serialize");
                    pomnetf_geometry::cache::write_atomic(&file, text.as_bytes())
                        .with_context(|| format!("{}", file.display()))?;
                }
                progress.advance(1);
                Ok(record(i, object, cases.objects[q.object].seen, &outcome))
            };
        let records = in_parallel(cases.queries.len(), planning_threads(), planners_of, plan_one)?;
        progress.finish();
        Ok(records)
    };
    let (records, status) =
        stored.get_or_make(StoredResult::decode, plan_all, StoredResult::encode)?;
    let summary = summarize(&records);
    let reused = status == Status::Reused;
    Ok(MethodResults { method, reused, summary, records, plan_check: None })
}
