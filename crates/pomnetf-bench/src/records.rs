//! A run's record (`results.json`, what `cargo xtask reproduce-table1` renders) and the
//! metrics of the paper (SPEC.md §8): one [`CaseRecord`] per case from its outcome
//! ([`record`]), a [`Summary`] per method and scene ([`summarize`]).

use std::path::PathBuf;

use pomnetf_geometry::Object;
use pomnetf_geometry::math::Real;
use pomnetf_plan::PlanOutcome;
use serde::{Deserialize, Serialize};

use crate::check_plans::PlanCheck;
use crate::method::Method;

/// The `schema` of [`Results`] this build writes.
pub const RESULTS_SCHEMA: u32 = 1;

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
    /// The independent oracle's check of the stored plans ([`crate::reproduce::RunOptions::check_plans`]).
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
pub(crate) fn shortest_length_mean(methods: &[MethodResults]) -> Option<Real> {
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

pub(crate) fn mean_std(v: &[Real]) -> (Option<Real>, Option<Real>) {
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
