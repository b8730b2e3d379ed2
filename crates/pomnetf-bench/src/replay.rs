//! One benchmark case replayed exactly as the table planned it (`pomnetf plan --case`).
//!
//! The per-case setup of the table lives here, and [`crate::reproduce`] plans every case with
//! it, so a replay cannot drift from the table:
//! - [`case_problem`]: the problem of a case (the object's grasps best first, start and goal,
//!   the scene's reachability map, the object's stable rests, the profile's limits);
//! - [`method_field`] and [`method_planner`]: the planner of a method for an object (the field
//!   planner on the run's checkpoint for a field method, the seeded sampling planner
//!   otherwise);
//! - [`table_reach`] and [`table_grasps`]: the run's reachability map and grasps, built or
//!   sampled when missing; [`stored_reach`] and [`stored_grasps`] read them only.
//!
//! [`replay`] reads what a run of `cargo xtask reproduce-table1` left in its folder (the cases
//! file, the reachability map, the grasps, the field checkpoint), never recomputing any of it,
//! plans one case and sets the outcome beside the run's record of that case and its stored
//! plan. A case the table solved finished long before its deadline, so its replay gives the
//! same plan; a case cut by the deadline may end otherwise.

use std::path::{Path, PathBuf};

use anyhow::{Context, anyhow, bail};
use pomnetf_field::eval::{FieldEvaluator, ObjectField};
use pomnetf_geometry::math::Real;
use pomnetf_geometry::placement::{RestConfig, Rests};
use pomnetf_geometry::{AlwaysReachable, Object, Reachability, Scene};
use pomnetf_kinematics::Robot;
use pomnetf_kinematics::grasp::{self, Grasp, GraspConfig, Gripper};
use pomnetf_kinematics::reach::{ReachConfig, ReachMap};
use pomnetf_plan::{FieldPlanner, FieldPlannerConfig, Limits, Plan, PlanOutcome, Planner, Problem};
use serde_json::Value;

use crate::cases::Query;
use crate::fixture::stale_field;
use crate::profile::{Method, Profile, resolve_objects};
use crate::reproduce::{
    CaseFile, CaseRecord, StoredResult, case_header, field_dir, plan_path, record, result_key,
    results_path,
};

/// How far the Lengths (object translations) of a replay and of the table may differ, m.
pub const LENGTH_TOLERANCE_M: Real = 1e-9;

/// What to replay.
#[derive(Debug, Clone)]
pub struct ReplayOptions {
    /// The profile the run was made with.
    pub profile: Profile,
    /// The run's folder, `<out>/<profile name>` (`target/pomnetf/<profile>` for
    /// `cargo xtask reproduce-table1`): its caches, fields, results and plans.
    pub run_dir: PathBuf,
    /// The objects were read from `<dir>/<name>.obj` (the run's `--objects-dir`).
    pub objects_dir: Option<PathBuf>,
    /// The cases file (`<run>/cases/<scene>.json`).
    pub cases_file: PathBuf,
    /// The case's index in it.
    pub case: usize,
    /// The method (default: the profile's first).
    pub method: Option<Method>,
}

/// A replayed case beside the run's record of it.
#[derive(Debug, Clone)]
pub struct Replay {
    /// The scene's name.
    pub scene: String,
    /// The method.
    pub method: Method,
    /// The case.
    pub query: Query,
    /// The replay's outcome.
    pub outcome: PlanOutcome,
    /// Its record, as the table makes it.
    pub record: CaseRecord,
    /// The run's record of the case.
    pub stored: Stored<CaseRecord>,
    /// The run's plan of the case (the table stores the plan of every solved case).
    pub stored_plan: Stored<Plan>,
}

/// Something a run stored, or why there is none.
#[derive(Debug, Clone)]
pub enum Stored<T> {
    /// It was found.
    Found {
        /// The file it is in.
        file: PathBuf,
        /// What it holds.
        value: T,
        /// The inputs the run planned it with that differ from the replay's (the parts of the
        /// stored result's key: `cases`, `method`, `field`, the limits, `generator`, which
        /// names the source revision); empty when they are the same.
        differing_inputs: Vec<String>,
    },
    /// There is none.
    Missing {
        /// Why (no file, an unreadable file, no such record).
        reason: String,
    },
}

impl<T> Stored<T> {
    /// The stored value, if found.
    pub fn value(&self) -> Option<&T> {
        match self {
            Stored::Found { value, .. } => Some(value),
            Stored::Missing { .. } => None,
        }
    }
}

impl Replay {
    /// Whether the replay agrees with the run's record (solved or the same failure kind, the
    /// same Length within [`LENGTH_TOLERANCE_M`] and the same regrasps).
    pub fn record_agrees(&self) -> Option<bool> {
        self.stored.value().map(|stored| records_agree(&self.record, stored))
    }

    /// Whether the replayed plan agrees with the stored one (the same number of segments, the
    /// same object path length within [`LENGTH_TOLERANCE_M`]); `Some(false)` when the replay
    /// found no plan; `None` without a stored plan.
    pub fn plan_agrees(&self) -> Option<bool> {
        let stored = self.stored_plan.value()?;
        Some(self.outcome.plan().is_some_and(|plan| plans_agree(plan, stored)))
    }

    /// Whether the replay agrees with everything the run stored of the case; `None` when it
    /// stored nothing.
    pub fn agrees(&self) -> Option<bool> {
        match (self.record_agrees(), self.plan_agrees()) {
            (None, None) => None,
            (record, plan) => Some(record.unwrap_or(true) && plan.unwrap_or(true)),
        }
    }
}

/// Replays one case of a run (see the module docs). Errors name the argument at fault
/// (`--case`, `--method`, `--profile`) or the missing artefact, with the command that makes
/// it.
pub fn replay(opts: &ReplayOptions) -> anyhow::Result<Replay> {
    let profile = &opts.profile;
    let cases_arg = format!("--case {}:{}", opts.cases_file.display(), opts.case);
    let hint = format!("run `cargo xtask reproduce-table1 --profile {}` first", profile.name);
    let cases: CaseFile = read_json(&opts.cases_file, "a cases file")
        .with_context(|| format!("{cases_arg}: cannot read the cases file"))?;
    let method = match opts.method {
        Some(m) if !profile.methods.contains(&m) => bail!(
            "--method {}: the profile `{}` does not run it (its methods: {})",
            m.name(),
            profile.name,
            method_names(&profile.methods)
        ),
        Some(m) => m,
        None => *profile.methods.first().context("the profile names no method")?,
    };
    let profile_arg = profile_hint(&opts.cases_file, profile);
    let scene = profile_scene(profile, &cases.scene).with_context(|| {
        format!(
            "--profile {}: {} is not a cases file of this profile{profile_arg}",
            profile.name,
            opts.cases_file.display()
        )
    })?;
    let seen = resolve_objects(&profile.seen_objects, opts.objects_dir.as_deref())?;
    let unseen = resolve_objects(&profile.unseen_objects, opts.objects_dir.as_deref())?;
    let robot = Robot::panda();
    // The file's header as the table would draw it now: first all but the reachability map's
    // identity (a file of another profile is told apart before any artefact is read).
    let mut header = cases.clone();
    header.queries.clear();
    let check_header = |reach: &dyn Reachability, all: bool| {
        let want = case_header(&profile.cases, &scene, &robot, &seen, &unseen, reach);
        let mut differ = differing_keys(&to_value(&header), &to_value(&want));
        differ.retain(|d| all || !d.starts_with("reachability "));
        if differ.is_empty() {
            return Ok(());
        }
        bail!(
            "--profile {}: {} was not drawn by this profile with these inputs ({} differ: \
             the file's, then the profile's){profile_arg}",
            profile.name,
            opts.cases_file.display(),
            differ.join("; ")
        )
    };
    check_header(&AlwaysReachable, false)?;
    let reach =
        stored_reach(&robot, &scene, &opts.run_dir).map_err(|e| anyhow!("{e:#}; {hint}"))?;
    check_header(&reach, true)?;
    let n_cases = cases.queries.len();
    let Some(query) = cases.queries.get(opts.case).copied() else {
        if n_cases == 0 {
            bail!("{cases_arg}: the file holds no cases");
        }
        bail!("{cases_arg}: the file holds {n_cases} cases (indices 0 to {})", n_cases - 1);
    };
    let objects: Vec<&Object> = seen.iter().chain(&unseen).collect();
    let grasps = objects
        .iter()
        .map(|o| stored_grasps(&opts.run_dir, o))
        .collect::<anyhow::Result<Vec<_>>>()
        .map_err(|e| anyhow!("{e:#}; {hint}"))?;
    let rests = object_rests(&objects);
    let setup = CaseSetup {
        scene: &scene,
        robot: &robot,
        reach: &reach,
        objects: &objects,
        grasps: &grasps,
        rests: &rests,
        profile,
    };
    let problem = case_problem(&setup, &query).with_context(|| cases_arg.clone())?;
    if let Some(variant) = method.variant() {
        let dir = field_dir(&opts.run_dir, &scene, method);
        let (data, train) = (profile.data_config(), profile.train_config(variant));
        if let Some(why) = stale_field(&scene, &seen, &reach, &data, &train, &dir) {
            bail!("the {} field the table plans with: {why}; {hint}", method.name());
        }
    }
    let evaluator = method_field(&opts.run_dir, &scene, method)?;
    let object = objects[query.object];
    let field = evaluator.as_ref().map(|e| e.bind(object.cloud())).transpose()?;
    let planner = method_planner(method, field.as_ref(), profile)?;
    let outcome = planner.plan(&problem)?;
    let record = record(opts.case, object, cases.objects[query.object].seen, &outcome);
    let key = to_value(&result_key(profile, &opts.run_dir, &scene, &cases, method)?);
    let results = results_path(&opts.run_dir, &scene, method);
    let (stored, differing_inputs) = match read_json::<StoredResult>(&results, "a results file") {
        Err(e) => (Stored::Missing { reason: format!("{e:#}") }, Vec::new()),
        Ok(stored) => {
            let differing = differing_keys(&to_value(&stored.key), &key);
            let found = stored.records.into_iter().find(|r| r.case == opts.case);
            let stored = match found {
                Some(value) => Stored::Found {
                    file: results.clone(),
                    value,
                    differing_inputs: differing.clone(),
                },
                None => Stored::Missing {
                    reason: format!("{}: no record of case {}", results.display(), opts.case),
                },
            };
            (stored, differing)
        }
    };
    let plan_file = plan_path(&opts.run_dir, &scene, method, opts.case);
    let stored_plan = match read_json::<Plan>(&plan_file, "a plan") {
        Ok(value) => Stored::Found { file: plan_file, value, differing_inputs },
        Err(e) => Stored::Missing { reason: format!("{e:#}") },
    };
    Ok(Replay { scene: scene.name.clone(), method, query, outcome, record, stored, stored_plan })
}

/// What every case of a scene is planned with, as the table holds it.
#[derive(Debug, Clone, Copy)]
pub struct CaseSetup<'a> {
    /// The scene.
    pub scene: &'a Scene,
    /// The robot (the Panda).
    pub robot: &'a Robot,
    /// The scene's reachability map.
    pub reach: &'a ReachMap,
    /// The objects of the cases file, in its order (seen, then unseen).
    pub objects: &'a [&'a Object],
    /// Their grasps, best first ([`table_grasps`]).
    pub grasps: &'a [Vec<Grasp>],
    /// Their stable rests ([`object_rests`]).
    pub rests: &'a [Option<Rests>],
    /// The profile (its planning limits).
    pub profile: &'a Profile,
}

/// The problem of one case as the table plans it: the case's object with its grasps, start
/// and goal, the scene's reachability map, the profile's limits and the object's stable rests
/// when it has them. An error when the case names no object of `setup`.
pub fn case_problem<'a>(setup: &CaseSetup<'a>, query: &Query) -> anyhow::Result<Problem<'a>> {
    let k = query.object;
    let (Some(object), Some(grasps), Some(rests)) =
        (setup.objects.get(k), setup.grasps.get(k), setup.rests.get(k))
    else {
        bail!("object {k}: the case names none of the {} objects", setup.objects.len());
    };
    let limits = Limits { time_s: setup.profile.planning.time_limit_s };
    let mut problem =
        Problem::new(setup.scene, object, setup.robot, grasps, query.start, query.goal)?
            .with_reachability(setup.reach)
            .with_limits(limits)?;
    if let Some(r) = rests {
        problem = problem.with_rests(r);
    }
    Ok(problem)
}

/// The stable rests of each object (`None` for an object without any: its problems have no
/// rests, and its planners compute none).
pub fn object_rests(objects: &[&Object]) -> Vec<Option<Rests>> {
    objects.iter().map(|o| Rests::new(o, &RestConfig::default()).ok()).collect()
}

/// The field a method plans with: the checkpoint in the run's `fields/<scene>-<method>/` for
/// a field method, `None` for a sampling-based one.
pub fn method_field(
    run_dir: &Path,
    scene: &Scene,
    method: Method,
) -> anyhow::Result<Option<FieldEvaluator>> {
    if method.variant().is_none() {
        return Ok(None);
    }
    let dir = field_dir(run_dir, scene, method);
    let evaluator = FieldEvaluator::load(&dir)
        .with_context(|| format!("the {} field of {}", method.name(), scene.name))?;
    Ok(Some(evaluator))
}

/// The planner of `method` for one object, as the table plans its cases: the field planner
/// with its default settings on `field` (the method's field, [`method_field`], bound to the
/// object) for a field method; the sampling planner seeded with the profile's case seed
/// ([`crate::baselines::planner`]) otherwise.
pub fn method_planner<'f>(
    method: Method,
    field: Option<&'f ObjectField<'f>>,
    profile: &Profile,
) -> anyhow::Result<Box<dyn Planner + 'f>> {
    Ok(match (method.variant(), field) {
        (Some(_), Some(field)) => {
            Box::new(FieldPlanner::new(method.name(), field, FieldPlannerConfig::default())?)
        }
        (None, None) => crate::baselines::planner(method, profile.cases.seed)?,
        (Some(_), None) => bail!("{} is a field method: it needs its field", method.name()),
        (None, Some(_)) => bail!("{} plans without a field", method.name()),
    })
}

/// The run's reachability map of `scene`, built and cached in `<run>/cache/reach` when missing
/// or stale.
pub fn table_reach(
    robot: &Robot,
    scene: &Scene,
    run_dir: &Path,
    progress: bool,
) -> anyhow::Result<ReachMap> {
    let cfg = ReachConfig::default();
    let bars = crate::progress::Bars::new();
    let progress: &dyn pomnetf_geometry::progress::Progress =
        if progress { &bars } else { &pomnetf_geometry::progress::Silent };
    let (map, _) = ReachMap::load_or_build(robot, scene, &cfg, &reach_dir(run_dir), progress)?;
    Ok(map)
}

/// The run's reachability map of `scene` from its cache, never built: an error naming the
/// file when it is missing or stale.
pub fn stored_reach(robot: &Robot, scene: &Scene, run_dir: &Path) -> anyhow::Result<ReachMap> {
    // The error's message holds its source (the file and why), so it is not chained again.
    ReachMap::load_cached(robot, scene, &ReachConfig::default(), &reach_dir(run_dir))
        .map_err(|e| anyhow!("the reachability map of {}: {e}", scene.name))
}

/// The seed of the table's grasp sampler (the Panda's hand, the default sampler settings).
const GRASP_SEED: u64 = 0;

/// The grasps of `object` the table plans with (best first): the run's cache in
/// `<run>/cache/grasps`, sampled and cached when missing or stale, and always as the file
/// holds them.
pub fn table_grasps(run_dir: &Path, object: &Object) -> anyhow::Result<Vec<Grasp>> {
    let cfg = GraspConfig::default();
    let dir = grasps_dir(run_dir);
    grasp::cached_grasps(&dir, object, &Gripper::panda(), &cfg, GRASP_SEED)
        .with_context(|| format!("grasps of `{}`", object.name))?;
    // Read back even when just sampled: reading renormalizes the quaternions, so a fifth of
    // the grasps differ from the sampler's in their last bits, and a run that sampled them
    // would plan otherwise than every later run and every replay.
    stored_grasps(run_dir, object)
}

/// The grasps of `object` from the run's cache, never sampled: an error naming the file when
/// it is missing or stale.
pub fn stored_grasps(run_dir: &Path, object: &Object) -> anyhow::Result<Vec<Grasp>> {
    let cfg = GraspConfig::default();
    let dir = grasps_dir(run_dir);
    let stored = grasp::stored_grasps(&dir, object, &Gripper::panda(), &cfg, GRASP_SEED)
        .map_err(|e| anyhow!("grasps of `{}`: {e}", object.name))?;
    Ok(stored.grasps)
}

/// The cache key of the grasps [`table_grasps`] gives `object`.
pub fn grasp_key(object: &Object) -> String {
    grasp::cache_key(object, &Gripper::panda(), &GraspConfig::default(), GRASP_SEED)
}

/// `<cases file>:<index>` of `--case`: the file and the index.
pub fn parse_case(arg: &str) -> anyhow::Result<(PathBuf, usize)> {
    let example = "e.g. target/pomnetf/quick/cases/tabletop.json:3";
    let Some((file, index)) = arg.rsplit_once(':') else {
        bail!("--case {arg}: expected <cases file>:<index> ({example})");
    };
    if file.is_empty() {
        bail!("--case {arg}: no cases file before the `:` ({example})");
    }
    let index = index.trim().parse::<usize>().map_err(|_| {
        anyhow::anyhow!("--case {arg}: `{index}` is not a case index (0, 1, 2, ...; {example})")
    })?;
    Ok((PathBuf::from(file), index))
}

/// The method named `name` by `--method`.
pub fn parse_method(name: &str) -> anyhow::Result<Method> {
    Method::parse(name.trim())
        .with_context(|| format!("--method {name}: not a method ({})", method_names(&Method::ALL)))
}

/// Whether two records of a case agree: solved alike, the same failure kind, the same Length
/// within [`LENGTH_TOLERANCE_M`] and the same regrasps (times aside).
pub fn records_agree(a: &CaseRecord, b: &CaseRecord) -> bool {
    a.solved == b.solved
        && a.failure == b.failure
        && a.regrasps == b.regrasps
        && (a.length_m - b.length_m).abs() <= LENGTH_TOLERANCE_M
}

/// Whether two plans agree: the same number of segments and the same object path length
/// ([`object_path_length`]) within [`LENGTH_TOLERANCE_M`].
pub fn plans_agree(a: &Plan, b: &Plan) -> bool {
    a.segments.len() == b.segments.len()
        && (object_path_length(a) - object_path_length(b)).abs() <= LENGTH_TOLERANCE_M
}

/// The translation of the object along the plan's object path, m.
pub fn object_path_length(plan: &Plan) -> Real {
    plan.object_path.windows(2).map(|w| w[0].translation_distance(&w[1])).sum()
}

fn reach_dir(run_dir: &Path) -> PathBuf {
    run_dir.join("cache").join("reach")
}

fn grasps_dir(run_dir: &Path) -> PathBuf {
    run_dir.join("cache").join("grasps")
}

/// The scene of the profile named `name` (the profile names built-in scenes or files).
fn profile_scene(profile: &Profile, name: &str) -> anyhow::Result<Scene> {
    for entry in &profile.scenes {
        let scene = Scene::resolve(entry).with_context(|| format!("scene `{entry}`"))?;
        if scene.name == name {
            return Ok(scene);
        }
    }
    bail!("its scene `{name}` is none of the profile's ({})", profile.scenes.join(", "))
}

/// A hint at the profile a cases file under `<dir>/<profile>/cases/` was drawn with, when it
/// is not `profile`.
fn profile_hint(cases_file: &Path, profile: &Profile) -> String {
    let run = cases_file.parent().filter(|p| p.ends_with("cases")).and_then(Path::parent);
    match run.and_then(Path::file_name).and_then(|n| n.to_str()) {
        Some(name) if name != profile.name => {
            format!(" (the file lies in the run folder of `{name}`: --profile {name}?)")
        }
        _ => String::new(),
    }
}

fn method_names(methods: &[Method]) -> String {
    methods.iter().map(|m| m.name()).collect::<Vec<_>>().join(", ")
}

fn read_json<T: serde::de::DeserializeOwned>(path: &Path, what: &str) -> anyhow::Result<T> {
    let bytes = std::fs::read(path).with_context(|| format!("{}", path.display()))?;
    serde_json::from_slice(&bytes).with_context(|| format!("{}: not {what}", path.display()))
}

fn to_value<T: serde::Serialize>(value: &T) -> Value {
    serde_json::to_value(value).expect("records serialize")
}

/// The keys where `a` and `b` differ, recursing into objects (`settings.seed (1, 2)`); arrays
/// and other values are compared whole.
fn differing_keys(a: &Value, b: &Value) -> Vec<String> {
    let mut res = Vec::new();
    differing_into(&mut res, "", a, b);
    res
}

fn differing_into(res: &mut Vec<String>, prefix: &str, a: &Value, b: &Value) {
    match (a, b) {
        (Value::Object(a), Value::Object(b)) => {
            let mut keys: Vec<&String> = a.keys().chain(b.keys()).collect();
            keys.sort();
            keys.dedup();
            for key in keys {
                let name = if prefix.is_empty() { key.clone() } else { format!("{prefix}.{key}") };
                let (x, y) =
                    (a.get(key).unwrap_or(&Value::Null), b.get(key).unwrap_or(&Value::Null));
                differing_into(res, &name, x, y);
            }
        }
        _ if a == b => {}
        _ => res.push(format!("{prefix} ({}, {})", short(a), short(b))),
    }
}

/// A value in at most 60 characters.
fn short(value: &Value) -> String {
    let text = value.to_string();
    match text.char_indices().nth(60) {
        Some((end, _)) => format!("{}...", &text[..end]),
        None => text,
    }
}

#[cfg(test)]
mod tests;
