//! The pipeline behind Table I and Table II: per scene, the reachability map, the grasps, the
//! test cases, one field per field method, then every method on the same cases with the same
//! validator; the metrics and the training times to one JSON record.
//!
//! Every stage leaves an artefact under the output folder and reuses it while its inputs are
//! unchanged: `cases/<scene>.json`, `fields/<scene>-<method>/` (a checkpoint and its dataset;
//! an unfinished one resumes), `results/<scene>-<method>.json` with every solved case's plan in
//! `plans/<scene>-<method>/<case>.json` (keyed also by the source
//! revision in [`SOURCE_REVISION_VAR`], so a changed planner plans again; the fields are keyed
//! by their data, settings and scene only). An interrupted run loses at most the stage it was
//! in.
//!
//! Metrics as the paper (SPEC.md §8): Time is the wall time of a planner call to a feasible
//! plan (object path, OManip, smoothing; our independent validation is timed apart), Length the
//! object's total translation along the plan, SR the share of cases whose plan passed the
//! shared validator. Success is decided by the planners' work budgets (the time limit is a
//! safety net), so the cases of a method are planned [`planning_threads`] at a time, each call
//! on one thread: the outcomes are those of a sequential run, and each call's time is its own
//! thread's wall time (beside the other cases being planned on the other cores).

use std::path::{Path, PathBuf};
use std::sync::Mutex;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::Instant;

use anyhow::Context;
use indicatif::{ProgressBar, ProgressStyle};
use pomnetf_field::checkpoint;

use pomnetf_geometry::math::Real;
use pomnetf_geometry::placement::{RestConfig, Rests};
use pomnetf_geometry::{Object, Pose, Reachability, Scene};
use pomnetf_kinematics::Robot;
use pomnetf_kinematics::grasp::Grasp;
use pomnetf_kinematics::reach::ReachMap;
use pomnetf_plan::{HoldConfig, PlanOutcome, Planner, hold_at};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

use crate::cases::{CrossingConfig, Query, crossing_queries, random_queries_where};
use crate::check_plans::{PlanCheck, check_dir};
use crate::fixture::trained_field;
use crate::profile::{CaseEnds, CaseSettings, Method, Profile, resolve_objects};
use crate::replay::{
    CaseSetup, case_problem, grasp_key, method_field, method_planner, object_rests, table_grasps,
    table_reach,
};

/// The `schema` of [`Results`] this build writes.
pub const RESULTS_SCHEMA: u32 = 1;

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
    /// Progress bars on stderr.
    pub progress: bool,
}

/// One run's record: what `reproduce-table1` and `reproduce-table2` render.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Results {
    /// [`RESULTS_SCHEMA`].
    pub schema: u32,
    /// The profile's name.
    pub profile: String,
    /// The machine, in words (threads, OS, architecture).
    pub machine: String,
    /// Wall seconds of this run (reused artefacts cost nothing).
    pub wall_seconds: f64,
    /// One entry per scene, in the profile's order.
    pub scenes: Vec<SceneResults>,
}

/// The results of one scene.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SceneResults {
    /// The scene's name.
    pub scene: String,
    /// Test cases (seen and unseen objects).
    pub cases: usize,
    /// Of which for unseen objects.
    pub unseen_cases: usize,
    /// The training of each field method's field.
    pub training: Vec<TrainingRecord>,
    /// The methods' results, in the profile's order (empty with `train_only`).
    pub methods: Vec<MethodResults>,
    /// Mean straight-line distance between the cases' start and goal positions, m.
    #[serde(default)]
    pub straight_distance_mean_m: Real,
    /// Mean over the cases some method solved of the shortest Length among the methods that
    /// solved it, m (`None` when no case was solved).
    #[serde(default)]
    pub shortest_length_mean_m: Option<Real>,
    /// Cases whose object turns by 90 degrees or more between start and goal.
    #[serde(default)]
    pub turned_cases: usize,
}

/// The training of one field.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TrainingRecord {
    /// The field method.
    pub method: Method,
    /// Training wall seconds (all sessions of a resumed training).
    pub seconds: f64,
    /// Optimizer steps.
    pub steps: usize,
    /// Whether the checkpoint was reused rather than trained in this run.
    pub reused: bool,
    /// The checkpoint folder.
    pub checkpoint: PathBuf,
}

/// One method over a scene's cases.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MethodResults {
    /// The method.
    pub method: Method,
    /// Whether the records were reused from an earlier run.
    pub reused: bool,
    /// The summary.
    pub summary: Summary,
    /// One record per case, in case order.
    pub records: Vec<CaseRecord>,
    /// The independent oracle's check of the stored plans ([`RunOptions::check_plans`]).
    #[serde(default)]
    pub plan_check: Option<PlanCheck>,
}

/// Mean, standard deviation and count of Time and Length over the solved cases, and SR.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Summary {
    /// Cases run.
    pub cases: usize,
    /// Cases solved (plan passed the validator).
    pub solved: usize,
    /// SR, percent of `cases`.
    pub success_percent: Real,
    /// SR over the seen objects' cases, percent (`None` without such cases).
    pub seen_success_percent: Option<Real>,
    /// SR over the unseen objects' cases, percent.
    pub unseen_success_percent: Option<Real>,
    /// Mean planning seconds of the solved cases.
    pub time_mean_s: Option<Real>,
    /// Their standard deviation.
    pub time_std_s: Option<Real>,
    /// Mean object translation of the solved plans, m.
    pub length_mean_m: Option<Real>,
    /// Its standard deviation.
    pub length_std_m: Option<Real>,
    /// Median planning seconds of the solved cases.
    pub time_median_s: Option<Real>,
    /// Mean object rotation of the solved plans, rad.
    #[serde(default)]
    pub rotation_mean_rad: Option<Real>,
    /// Mean SE(3) length of the solved plans ([`CaseRecord::se3_length_m`]), m.
    #[serde(default)]
    pub se3_length_mean_m: Option<Real>,
    /// Solved plans with at least one regrasp.
    pub with_regrasp: usize,
}

/// One case's outcome.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CaseRecord {
    /// Index into the scene's cases.
    pub case: usize,
    /// The object's name.
    pub object: String,
    /// Whether the object is one the fields were trained on.
    pub seen: bool,
    /// Whether the plan passed the validator.
    pub solved: bool,
    /// Planning seconds (the planner call without the validation).
    pub time_s: Real,
    /// Validation seconds.
    pub validation_s: Real,
    /// Object translation along the plan, m (0 when unsolved): the paper's Length.
    pub length_m: Real,
    /// Object rotation along the plan, rad (0 when unsolved).
    #[serde(default)]
    pub rotation_rad: Real,
    /// The plan's SE(3) length, m (0 when unsolved): the sum over its steps of
    /// sqrt(translation^2 + (w rotation)^2), w = [`SE3_ROT_WEIGHT`].
    #[serde(default)]
    pub se3_length_m: Real,
    /// Grasp changes.
    pub regrasps: usize,
    /// Why it failed (the failure reason's kind), when it did.
    pub failure: Option<String>,
}

/// A scene's test cases as stored in `cases/<scene>.json`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CaseFile {
    /// The scene's name.
    pub scene: String,
    /// `Scene::digest` of the scene.
    pub scene_digest: String,
    /// The reachability the poses were checked with ([`Reachability::identity`]).
    pub reachability: String,
    /// How the arm's hold at both ends was checked ([`crate::profile::CaseSettings::held_ends`]): the robot,
    /// the grasps and the check's settings, or `"not checked"`.
    pub held_ends: String,
    /// The stable-rest rule every end was drawn and checked with (`RestConfig`, debug form).
    #[serde(default)]
    pub rests: String,
    /// Where the ends were drawn: the scene's regions and crossings (debug form) and the
    /// straight carry's lift, or `"anywhere"`.
    #[serde(default)]
    pub ends: String,
    /// Object names (index order of `Query::object`) with their digests and whether seen.
    pub objects: Vec<CaseObject>,
    /// The settings they were drawn with.
    pub settings: crate::profile::CaseSettings,
    /// The cases.
    pub queries: Vec<Query>,
}

/// An object of a case file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CaseObject {
    /// Its name.
    pub name: String,
    /// `Object::digest`.
    pub digest: String,
    /// Whether the fields are trained on it.
    pub seen: bool,
}

/// The key of a stored method result: it is reused only when all of this is unchanged.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub(crate) struct ResultKey {
    cases: CaseFile,
    method: Method,
    /// The field's checkpoint (step and training seconds), for field methods.
    field: Option<(usize, f64)>,
    time_limit_s: Real,
    generator: String,
}

/// `results/<scene>-<method>.json`: a method's records on a scene's cases, with their key.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub(crate) struct StoredResult {
    pub(crate) key: ResultKey,
    pub(crate) records: Vec<CaseRecord>,
}

/// The environment variable naming the source revision of the planners, which
/// `cargo xtask reproduce-table1` sets (the commit, and a digest of uncommitted changes): a
/// stored method result is reused only by the same revision.
pub const SOURCE_REVISION_VAR: &str = "POMNETF_SOURCE_REVISION";

/// What produced a method result: this crate's version and the source revision.
fn generator() -> String {
    let revision = std::env::var(SOURCE_REVISION_VAR).unwrap_or_else(|_| "unknown".into());
    format!("pomnetf-bench {} ({revision})", env!("CARGO_PKG_VERSION"))
}

/// Runs the pipeline and writes `<out>/results.json`; returns the results.
pub fn run(opts: &RunOptions) -> anyhow::Result<Results> {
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
        stage(opts, &format!("{}: reachability map", scene.name));
        let reach = table_reach(&robot, &scene, &opts.out_dir, opts.progress)?;
        let cases = case_file(opts, &scene, &robot, &seen, &unseen, &grasps, &reach)?;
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
            stage(opts, &format!("{}: training the {} field", scene.name, method.name()));
            let dir = field_dir(&opts.out_dir, &scene, method);
            let trained = trained_field(
                &scene,
                &seen,
                &reach,
                &data_cfg,
                &profile.train_config(variant),
                &dir,
                opts.progress,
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
                stage(opts, &format!("{}: planning with {}", scene.name, method.name()));
                let mut m =
                    run_method(opts, &scene, &robot, &reach, &objects, &grasps, &cases, method)?;
                if opts.check_plans {
                    stage(
                        opts,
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

fn stage(opts: &RunOptions, what: &str) {
    if opts.progress {
        eprintln!("[{}] {what}", opts.profile.name);
    }
}

/// The checkpoint folder of a field method's field on a scene.
pub fn field_dir(out: &Path, scene: &Scene, method: Method) -> PathBuf {
    out.join("fields").join(format!("{}-{}", scene.name, method.name()))
}

/// The machine, in words.
pub fn machine() -> String {
    let threads = std::thread::available_parallelism().map_or(1, usize::from);
    format!("{threads} threads, {} {}", std::env::consts::OS, std::env::consts::ARCH)
}

/// The scene's cases: the stored ones when drawn from the same inputs, else drawn and stored.
/// `grasps` are those of `seen` then `unseen`, in order.
fn case_file(
    opts: &RunOptions,
    scene: &Scene,
    robot: &Robot,
    seen: &[Object],
    unseen: &[Object],
    grasps: &[Vec<Grasp>],
    reach: &dyn Reachability,
) -> anyhow::Result<CaseFile> {
    let settings = opts.profile.cases.clone();
    let hold = HoldConfig::default();
    let header = case_header(&settings, scene, robot, seen, unseen, reach);
    let want = |queries| CaseFile { queries, ..header.clone() };
    let path = opts.out_dir.join("cases").join(format!("{}.json", scene.name));
    if let Some(stored) = std::fs::read(&path)
        .ok()
        .and_then(|bytes| serde_json::from_slice::<CaseFile>(&bytes).ok())
        .filter(|c| *c == want(c.queries.clone()))
    {
        check_case_rests(&path, scene, seen, unseen, &stored)?;
        return Ok(stored);
    }
    let n_unseen = if unseen.is_empty() {
        0
    } else {
        (settings.per_scene as Real * settings.unseen_share).round() as usize
    };
    let n_seen = settings.per_scene - n_unseen;
    let seed = settings.seed;
    let crossing = CrossingConfig {
        turn_share: settings.turn_share,
        min_separation: settings.min_separation,
        ..CrossingConfig::default()
    };
    let draw = |objects: &[Object], grasps: &[Vec<Grasp>], n: usize, seed: u64| {
        let mut held = held_filter(scene, robot, objects, grasps, &hold, settings.held_ends, seed);
        if crossings(scene, &settings) {
            crossing_queries(scene, objects, reach, n, seed, &crossing, &mut held)
        } else {
            random_queries_where(scene, objects, reach, n, seed, settings.min_separation, &mut held)
        }
    };
    let mut queries = draw(seen, grasps, n_seen, seed);
    queries.extend(
        draw(unseen, &grasps[seen.len()..], n_unseen, seed ^ 0x5eed)
            .into_iter()
            .map(|q| Query { object: q.object + seen.len(), ..q }),
    );
    let cases = want(queries);
    let text = serde_json::to_string_pretty(&cases).expect("cases serialize");
    std::fs::create_dir_all(path.parent().expect("a folder"))
        .with_context(|| format!("{}", path.display()))?;
    pomnetf_geometry::cache::write_atomic(&path, text.as_bytes())
        .with_context(|| format!("{}", path.display()))?;
    Ok(cases)
}

/// The cases file `case_file` stores for these inputs, without its queries: what a stored one
/// must match to be reused (or replayed).
pub(crate) fn case_header(
    settings: &CaseSettings,
    scene: &Scene,
    robot: &Robot,
    seen: &[Object],
    unseen: &[Object],
    reach: &dyn Reachability,
) -> CaseFile {
    let hold = HoldConfig::default();
    let held_ends = if settings.held_ends {
        // The grasps as `run` makes them (the cache's key names their inputs).
        let keys: Vec<String> = seen.iter().chain(unseen).map(grasp_key).collect();
        format!(
            "hold robot={} {} grasps={} ik={:?} collision={:?}",
            robot.name(),
            robot.digest(),
            keys.join(","),
            hold.ik,
            hold.collision
        )
    } else {
        "not checked".to_string()
    };
    let objects: Vec<CaseObject> = seen
        .iter()
        .map(|o| (o, true))
        .chain(unseen.iter().map(|o| (o, false)))
        .map(|(o, seen)| CaseObject { name: o.name.clone(), digest: o.digest(), seen })
        .collect();
    CaseFile {
        scene: scene.name.clone(),
        scene_digest: scene.digest(),
        reachability: reach.identity(),
        held_ends,
        rests: format!("{:?}", RestConfig::default()),
        ends: if crossings(scene, settings) {
            format!(
                "crossings {:?} of regions {:?}, lift {}",
                scene.crossings,
                scene.regions,
                CrossingConfig::default().lift
            )
        } else {
            "anywhere".to_string()
        },
        objects,
        settings: settings.clone(),
        queries: Vec::new(),
    }
}

/// Whether a scene's cases are drawn across its crossings.
fn crossings(scene: &Scene, settings: &crate::profile::CaseSettings) -> bool {
    settings.ends == CaseEnds::Crossings && !scene.crossings.is_empty()
}

/// Every end of `cases` must be a stable rest of its object (a case is a pick-and-place): a
/// clear error naming the file and the query otherwise.
fn check_case_rests(
    path: &Path,
    scene: &Scene,
    seen: &[Object],
    unseen: &[Object],
    cases: &CaseFile,
) -> anyhow::Result<()> {
    let objects: Vec<&Object> = seen.iter().chain(unseen).collect();
    for (i, q) in cases.queries.iter().enumerate() {
        let Some(object) = objects.get(q.object) else {
            anyhow::bail!("{}: queries[{i}].object {} names no object", path.display(), q.object);
        };
        let rests = Rests::new(object, &RestConfig::default())
            .with_context(|| format!("{}: queries[{i}]", path.display()))?;
        for (end, pose) in [("start", &q.start), ("goal", &q.goal)] {
            if let Err(why) = rests.rest_of(scene, object, pose) {
                anyhow::bail!(
                    "{}: queries[{i}].{end} is not a stable rest of `{}`: {why}",
                    path.display(),
                    object.name
                );
            }
        }
    }
    Ok(())
}

/// The case filter of [`crate::profile::CaseSettings::held_ends`] for `objects` (their grasps in `grasps`): true
/// when the check is off or the arm holds the object at the pose. The IK's restarts are seeded,
/// so the cases depend on the seed only.
fn held_filter<'a>(
    scene: &'a Scene,
    robot: &'a Robot,
    objects: &'a [Object],
    grasps: &'a [Vec<Grasp>],
    hold: &'a HoldConfig,
    on: bool,
    seed: u64,
) -> impl FnMut(usize, &Pose) -> bool + 'a {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    move |k, pose| {
        !on || hold_at(scene, &objects[k], robot, &grasps[k], pose, hold, &mut rng).is_some()
    }
}

/// One method on every case of a scene (the stored records when their inputs are unchanged).
#[allow(clippy::too_many_arguments, reason = "the pipeline's state, passed down once")]
fn run_method(
    opts: &RunOptions,
    scene: &Scene,
    robot: &Robot,
    reach: &ReachMap,
    objects: &[&Object],
    grasps: &[Vec<Grasp>],
    cases: &CaseFile,
    method: Method,
) -> anyhow::Result<MethodResults> {
    let key = result_key(&opts.profile, &opts.out_dir, scene, cases, method)?;
    let path = results_path(&opts.out_dir, scene, method);
    if let Some(stored) = std::fs::read(&path)
        .ok()
        .and_then(|bytes| serde_json::from_slice::<StoredResult>(&bytes).ok())
        .filter(|s| s.key == key)
    {
        let summary = summarize(&stored.records);
        return Ok(MethodResults {
            method,
            reused: true,
            summary,
            records: stored.records,
            plan_check: None,
        });
    }
    let evaluator = method_field(&opts.out_dir, scene, method)?;
    let fields = match &evaluator {
        Some(e) => objects.iter().map(|o| e.bind(o.cloud())).collect::<Result<Vec<_>, _>>()?,
        None => Vec::new(),
    };
    // The planners are built per worker thread (a planner need not be shared); each case is
    // one call with its own seeded state and work budgets, so which thread plans it, and in
    // which order, changes nothing but the clock.
    let planners_of = || -> anyhow::Result<Vec<Box<dyn Planner + '_>>> {
        (0..objects.len()).map(|k| method_planner(method, fields.get(k), &opts.profile)).collect()
    };
    let bar = if opts.progress {
        ProgressBar::new(cases.queries.len() as u64)
    } else {
        ProgressBar::hidden()
    };
    bar.set_style(
        ProgressStyle::with_template("{msg} [{elapsed_precise}] {wide_bar} {pos}/{len} cases")
            .unwrap_or_else(|_| ProgressStyle::default_bar()),
    );
    bar.set_message(format!("{} {}", scene.name, method.name()));
    let rests = object_rests(objects);
    let setup =
        CaseSetup { scene, robot, reach, objects, grasps, rests: &rests, profile: &opts.profile };
    // Every solved case's plan, as `plans/<scene>-<method>/<case>.json` (a fresh folder).
    let plans_dir = plans_dir(&opts.out_dir, scene, method);
    if plans_dir.exists() {
        std::fs::remove_dir_all(&plans_dir).with_context(|| format!("{}", plans_dir.display()))?;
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
            bar.inc(1);
            Ok(record(i, object, cases.objects[q.object].seen, &outcome))
        };
    let records = in_parallel(cases.queries.len(), planning_threads(), planners_of, plan_one)?;
    bar.finish_and_clear();
    let stored = StoredResult { key, records };
    std::fs::create_dir_all(path.parent().expect("a folder"))
        .with_context(|| format!("{}", path.display()))?;
    let text = serde_json::to_string(&stored).expect("records serialize");
    pomnetf_geometry::cache::write_atomic(&path, text.as_bytes())
        .with_context(|| format!("{}", path.display()))?;
    let summary = summarize(&stored.records);
    Ok(MethodResults { method, reused: false, summary, records: stored.records, plan_check: None })
}

/// `f(state, i)` for every `i` in `0..n` on `threads` scoped threads, each with its own
/// `state` from `init` (built on that thread), the results in the order of `i`; the first
/// error (naming its index) stops the workers.
pub fn in_parallel<S, T: Send>(
    n: usize,
    threads: usize,
    init: impl Fn() -> anyhow::Result<S> + Sync,
    f: impl Fn(&S, usize) -> anyhow::Result<T> + Sync,
) -> anyhow::Result<Vec<T>> {
    let next = AtomicUsize::new(0);
    let failed = std::sync::atomic::AtomicBool::new(false);
    let slots: Mutex<Vec<Option<T>>> = Mutex::new((0..n).map(|_| None).collect());
    let worker = || -> anyhow::Result<()> {
        let state = init()?;
        loop {
            let i = next.fetch_add(1, Ordering::Relaxed);
            if i >= n || failed.load(Ordering::Relaxed) {
                return Ok(());
            }
            match f(&state, i).with_context(|| format!("case {i}")) {
                Ok(v) => slots.lock().expect("no worker panics holding the lock")[i] = Some(v),
                Err(e) => {
                    failed.store(true, Ordering::Relaxed);
                    return Err(e);
                }
            }
        }
    };
    std::thread::scope(|scope| -> anyhow::Result<()> {
        let handles: Vec<_> =
            (0..threads.clamp(1, n.max(1))).map(|_| scope.spawn(worker)).collect();
        let mut first = Ok(());
        for h in handles {
            let res = h.join().map_err(|_| anyhow::anyhow!("a worker thread panicked"))?;
            if first.is_ok() {
                first = res;
            }
        }
        first
    })?;
    Ok(slots
        .into_inner()
        .expect("the workers are done")
        .into_iter()
        .map(|v| v.expect("every index done"))
        .collect())
}

/// Cases planned at once: one per core (`std::thread::available_parallelism`), or
/// `POMNETF_PLANNING_THREADS`. Outcomes do not depend on it (every call is seeded and stops on
/// work budgets); the measured times do a little (cores share caches and memory bandwidth).
pub fn planning_threads() -> usize {
    std::env::var("POMNETF_PLANNING_THREADS")
        .ok()
        .and_then(|v| v.parse::<usize>().ok())
        .filter(|&t| t > 0)
        .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()))
}

/// The key of `method`'s stored result on a scene's `cases` (for a field method, the step and
/// the training seconds of its checkpoint in `out_dir`).
pub(crate) fn result_key(
    profile: &Profile,
    out_dir: &Path,
    scene: &Scene,
    cases: &CaseFile,
    method: Method,
) -> anyhow::Result<ResultKey> {
    let time_limit_s = profile.planning.time_limit_s;
    let dir = field_dir(out_dir, scene, method);
    let field = match method.variant() {
        Some(_) => {
            let meta = checkpoint::read_meta(&dir)?;
            Some((meta.step, meta.train_seconds))
        }
        None => None,
    };
    Ok(ResultKey { cases: cases.clone(), method, field, time_limit_s, generator: generator() })
}

/// The file of a method's records on a scene's cases.
pub fn results_path(out_dir: &Path, scene: &Scene, method: Method) -> PathBuf {
    out_dir.join("results").join(format!("{}-{}.json", scene.name, method.name()))
}

/// The folder of a method's stored plans on a scene's cases.
pub fn plans_dir(out_dir: &Path, scene: &Scene, method: Method) -> PathBuf {
    out_dir.join("plans").join(format!("{}-{}", scene.name, method.name()))
}

/// The stored plan of a method on case `case` of a scene (when it solved it).
pub fn plan_path(out_dir: &Path, scene: &Scene, method: Method, case: usize) -> PathBuf {
    plans_dir(out_dir, scene, method).join(format!("{case}.json"))
}

/// The record of one case's outcome.
pub(crate) fn record(
    case: usize,
    object: &Object,
    seen: bool,
    outcome: &PlanOutcome,
) -> CaseRecord {
    let stats = outcome.stats();
    let t = stats.timings;
    let time_s = (t.total_s - t.validation_s).max(0.0);
    let (mut rotation_rad, mut se3_length_m) = (0.0, 0.0);
    let (solved, length_m, regrasps, failure) = match outcome {
        PlanOutcome::Solved(plan) => {
            rotation_rad = plan.stats.object_rotation;
            se3_length_m = plan
                .object_path
                .windows(2)
                .map(|w| {
                    let (t, r) = (w[0].translation_distance(&w[1]), w[0].rotation_angle(&w[1]));
                    (t * t + (SE3_ROT_WEIGHT * r).powi(2)).sqrt()
                })
                .sum();
            (true, plan.stats.object_translation, plan.regrasps.len(), None)
        }
        PlanOutcome::Failed(f) => {
            let kind = serde_json::to_value(&f.reason)
                .ok()
                .and_then(|v| v.get("kind").and_then(|k| k.as_str().map(String::from)))
                .unwrap_or_else(|| "failed".into());
            (false, 0.0, 0, Some(kind))
        }
    };
    CaseRecord {
        case,
        object: object.name.clone(),
        seen,
        solved,
        time_s,
        validation_s: t.validation_s,
        length_m,
        rotation_rad,
        se3_length_m,
        regrasps,
        failure,
    }
}

/// Meters per radian in the SE(3) length of [`CaseRecord::se3_length_m`]: the pose metric's
/// (`pomnetf_geometry::PoseMetric::default`, 0.1 m/rad: a 20 cm object's rim sweeps about
/// that much per radian).
pub const SE3_ROT_WEIGHT: Real = 0.1;

/// The summary of a method's records.
pub fn summarize(records: &[CaseRecord]) -> Summary {
    let solved: Vec<&CaseRecord> = records.iter().filter(|r| r.solved).collect();
    let pct = |n: usize, d: usize| (d > 0).then(|| 100.0 * n as Real / d as Real);
    let share = |seen: bool| {
        let of: Vec<_> = records.iter().filter(|r| r.seen == seen).collect();
        pct(of.iter().filter(|r| r.solved).count(), of.len())
    };
    let times: Vec<Real> = solved.iter().map(|r| r.time_s).collect();
    let lengths: Vec<Real> = solved.iter().map(|r| r.length_m).collect();
    let (time_mean_s, time_std_s) = mean_std(&times);
    let (length_mean_m, length_std_m) = mean_std(&lengths);
    let rotations: Vec<Real> = solved.iter().map(|r| r.rotation_rad).collect();
    let se3: Vec<Real> = solved.iter().map(|r| r.se3_length_m).collect();
    Summary {
        cases: records.len(),
        solved: solved.len(),
        success_percent: pct(solved.len(), records.len()).unwrap_or(0.0),
        seen_success_percent: share(true),
        unseen_success_percent: share(false),
        time_mean_s,
        time_std_s,
        length_mean_m,
        length_std_m,
        time_median_s: median(&times),
        rotation_mean_rad: mean_std(&rotations).0,
        se3_length_mean_m: mean_std(&se3).0,
        with_regrasp: solved.iter().filter(|r| r.regrasps > 0).count(),
    }
}

/// The mean over the cases some method solved of the shortest Length of a solved plan.
fn shortest_length_mean(methods: &[MethodResults]) -> Option<Real> {
    let n = methods.iter().map(|m| m.records.len()).max().unwrap_or(0);
    let shortest: Vec<Real> = (0..n)
        .filter_map(|case| {
            methods
                .iter()
                .filter_map(|m| m.records.get(case).filter(|r| r.solved).map(|r| r.length_m))
                .min_by(Real::total_cmp)
        })
        .collect();
    mean_std(&shortest).0
}

fn mean_std(v: &[Real]) -> (Option<Real>, Option<Real>) {
    if v.is_empty() {
        return (None, None);
    }
    let n = v.len() as Real;
    let mean = v.iter().sum::<Real>() / n;
    let var = v.iter().map(|x| (x - mean).powi(2)).sum::<Real>() / n;
    (Some(mean), Some(var.sqrt()))
}

fn median(v: &[Real]) -> Option<Real> {
    let mut s = v.to_vec();
    s.sort_by(Real::total_cmp);
    s.get(s.len() / 2).copied()
}

#[cfg(test)]
mod tests;
