//! One benchmark case replayed exactly as the table planned it (`pomnetf plan --case`).
//!
//! [`replay`] reads what a run of `cargo xtask reproduce-table1` left in its folder (the cases
//! file, the reachability map, the grasps, the field checkpoint), never recomputing any of it,
//! plans one case with the table's per-case setup ([`crate::case_setup`]) and planner
//! ([`crate::planners`]), and sets the outcome beside the run's record of that case and its
//! stored plan. A case the table solved finished long before its deadline, so its replay gives
//! the same plan; a case cut by the deadline may end otherwise.

use std::path::{Path, PathBuf};

use anyhow::{Context, anyhow, bail};
use pomnetf_geometry::math::Real;
use pomnetf_geometry::{AlwaysReachable, Object, Reachability, Scene};
use pomnetf_kinematics::Robot;
use pomnetf_plan::{Plan, PlanOutcome};
use serde_json::Value;

use crate::case_file::{CaseFile, case_header};
use crate::case_setup::{CaseSetup, case_problem, object_rests};
use crate::cases::Query;
use crate::fixture::stale_field;
use crate::method::Method;
use crate::planners::{PlannerSettings, method_field, planner};
use crate::profile::{Profile, resolve_objects};
use crate::records::{CaseRecord, record};
use crate::run_dir::{field_dir, plan_path, results_path, stored_grasps, stored_reach};
use crate::stored::{StoredResult, stored_result};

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
            Method::names(&profile.methods)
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
    let settings = PlannerSettings::seeded(profile.cases.seed);
    let outcome = planner(method, field.as_ref(), &settings)?.plan(&problem)?;
    let record = record(opts.case, object, cases.objects[query.object].seen, &outcome);
    let key = to_value(&stored_result(profile, &opts.run_dir, &scene, &cases, method)?.stamp.key);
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
        .with_context(|| format!("--method {name}: not a method ({})", Method::names(&Method::ALL)))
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
