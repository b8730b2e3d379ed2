//! The parts of a `pomnetf-bench` `results.json` (its `Results`, SPEC.md §8, docs/formats.md)
//! that xtask reads, typed: [`Results::parse`] refuses a schema this xtask does not know.
//! Fields the tables check themselves (to name the one at fault) are `Option`s (`None` when
//! missing).

use anyhow::{Context, bail};
use serde::{Deserialize, Serialize};
use serde_json::Value;

/// The `schema` of pomnetf-bench's results this xtask reads.
pub(crate) const RESULTS_SCHEMA: u32 = 1;

/// A run's results (its `schema`, [`RESULTS_SCHEMA`], checked by [`Results::parse`]).
#[derive(Debug, Clone, Deserialize)]
pub(crate) struct Results {
    /// The profile's name.
    pub(crate) profile: String,
    /// The machine, in words.
    pub(crate) machine: String,
    /// Wall seconds of the run.
    pub(crate) wall_seconds: f64,
    /// One entry per scene.
    pub(crate) scenes: Vec<SceneResults>,
}

/// One scene's results.
#[derive(Debug, Clone, Deserialize)]
pub(crate) struct SceneResults {
    /// The scene's name.
    pub(crate) scene: String,
    /// Its cases.
    #[serde(default)]
    pub(crate) cases: u64,
    /// The training of each field method's field.
    pub(crate) training: Option<Vec<TrainingRecord>>,
    /// The methods' results.
    pub(crate) methods: Vec<MethodResults>,
    /// Mean straight-line distance between the cases' ends, m.
    pub(crate) straight_distance_mean_m: Option<f64>,
    /// Mean shortest solved Length, m.
    pub(crate) shortest_length_mean_m: Option<f64>,
    /// Cases turning the object 90 degrees or more.
    pub(crate) turned_cases: Option<u64>,
}

/// The training of one field.
#[derive(Debug, Clone, Deserialize)]
pub(crate) struct TrainingRecord {
    /// The field method.
    pub(crate) method: Option<String>,
    /// Training wall seconds.
    pub(crate) seconds: Option<f64>,
    /// Optimizer steps.
    pub(crate) steps: Option<u64>,
}

/// One method over a scene's cases.
#[derive(Debug, Clone, Deserialize)]
pub(crate) struct MethodResults {
    /// The method's name (pomnetf-bench's `Method::name`).
    pub(crate) method: String,
    /// The summary.
    pub(crate) summary: Summary,
    /// One record per case.
    pub(crate) records: Option<Vec<CaseRecord>>,
    /// The oracle's check of the stored plans.
    pub(crate) plan_check: Option<PlanCheck>,
}

/// A method's summary on a scene, every field of pomnetf-bench's `Summary` (Table I's JSON
/// gives it whole).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub(crate) struct Summary {
    /// Cases run.
    pub(crate) cases: Option<u64>,
    /// Cases solved.
    #[serde(default)]
    pub(crate) solved: u64,
    /// SR, percent.
    pub(crate) success_percent: Option<f64>,
    /// SR over the seen objects' cases.
    pub(crate) seen_success_percent: Option<f64>,
    /// SR over the unseen objects' cases.
    pub(crate) unseen_success_percent: Option<f64>,
    /// Mean planning seconds of the solved cases.
    pub(crate) time_mean_s: Option<f64>,
    /// Their standard deviation.
    pub(crate) time_std_s: Option<f64>,
    /// Mean Length of the solved plans, m.
    pub(crate) length_mean_m: Option<f64>,
    /// Its standard deviation.
    pub(crate) length_std_m: Option<f64>,
    /// Median planning seconds.
    pub(crate) time_median_s: Option<f64>,
    /// Mean object rotation, rad.
    pub(crate) rotation_mean_rad: Option<f64>,
    /// Mean SE(3) length, m.
    pub(crate) se3_length_mean_m: Option<f64>,
    /// Solved plans with a regrasp.
    pub(crate) with_regrasp: Option<u64>,
}

/// One case's outcome.
#[derive(Debug, Clone, Deserialize)]
pub(crate) struct CaseRecord {
    /// Whether its object is a seen one.
    pub(crate) seen: Option<bool>,
    /// Whether its plan passed the validator.
    pub(crate) solved: Option<bool>,
    /// The failure's kind.
    pub(crate) failure: Option<String>,
}

/// The oracle's check of a method's stored plans.
#[derive(Debug, Clone, Deserialize)]
pub(crate) struct PlanCheck {
    /// Plans checked.
    pub(crate) plans: Option<u64>,
    /// Of which with a regrasp.
    pub(crate) with_regrasp: Option<u64>,
    /// Configurations checked.
    pub(crate) samples: Option<u64>,
    /// Seconds.
    pub(crate) seconds: Option<f64>,
    /// Violations with our Panda.
    pub(crate) ours: Option<Vec<String>>,
    /// Violations with the real Panda's meshes (`None`: not checked with them).
    pub(crate) real: Option<Vec<String>>,
}

impl Results {
    /// The results in `value`, refused unless of [`RESULTS_SCHEMA`].
    pub(crate) fn parse(value: &Value) -> anyhow::Result<Results> {
        let schema = value.get("schema").and_then(Value::as_u64);
        if schema != Some(u64::from(RESULTS_SCHEMA)) {
            bail!(
                "`schema` is {}, this xtask reads {RESULTS_SCHEMA} (not a pomnetf-bench \
                 results.json of this version)",
                schema.map_or("missing".to_string(), |s| s.to_string())
            );
        }
        Results::deserialize(value).context("not a pomnetf-bench results.json")
    }
}
