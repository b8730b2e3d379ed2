//! The independent check of a run's stored plans: every `plans/<scene>-<method>/<case>.json`
//! through `pomnetf_oracle` (its own URDF parsing and FK walk, its own interpolation of the
//! joint paths, all-pairs parry tests, the carried object where the hand holds it, the open
//! hand against the resting object in transits, and its own stable-rest rule at every
//! regrasp), with our Panda and, when `../shared/assets/robots/panda` is there, with the real
//! Panda's collision meshes.
//!
//! `pomnetf-bench --check-plans` runs it after the planning (CI does on the smoke profile, so
//! a plan the validator passes and the oracle refuses fails CI); `cargo xtask
//! reproduce-table1 --check-plans` on any profile.

use std::path::Path;

use anyhow::Context;
use pomnetf_geometry::{Object, Scene};
use pomnetf_oracle::{OracleConfig, OracleRobot, check_plan_report};
use serde::{Deserialize, Serialize};

use crate::cases::Query;

/// What the oracle found on one method's stored plans of a scene.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PlanCheck {
    /// Plans checked.
    pub plans: usize,
    /// Of those, plans with at least one regrasp (each regrasp pose checked to be a rest).
    pub with_regrasp: usize,
    /// Configurations the oracle checked with our Panda, over all plans.
    pub samples: usize,
    /// Violations with our Panda (`data/robots/panda/panda.urdf`), as `<case>: <violation>`.
    pub ours: Vec<String>,
    /// Violations with the real Panda's meshes (its links penetrating obstacles, the objects
    /// or each other included), as `<case>: <violation>`; `None` when
    /// `../shared/assets/robots/panda` is not there.
    pub real: Option<Vec<String>>,
    /// Seconds the checks took.
    pub seconds: f64,
}

impl PlanCheck {
    /// True when neither robot found a violation.
    pub fn passed(&self) -> bool {
        self.ours.is_empty() && self.real.as_ref().is_none_or(Vec::is_empty)
    }
}

/// Checks every plan in `dir` (`<case>.json`, the case's object from `queries` into
/// `objects`) with our Panda and, when given, `real`.
pub fn check_dir(
    dir: &Path,
    scene: &Scene,
    objects: &[&Object],
    queries: &[Query],
    real: Option<&OracleRobot>,
) -> anyhow::Result<PlanCheck> {
    let started = std::time::Instant::now();
    let ours = pomnetf_oracle::panda::ours();
    // The hand follows the stated object path within the validator's bounds (5 mm, 0.05 rad:
    // the smoothed motion may leave the IK waypoints' 1 mm by the smoother's allowance); the
    // object where the hand really carries it is checked against everything either way.
    let cfg = pomnetf_oracle::panda::with_validator_hand_bounds(OracleConfig::default());
    let mut res = PlanCheck {
        plans: 0,
        with_regrasp: 0,
        samples: 0,
        ours: Vec::new(),
        real: real.map(|_| Vec::new()),
        seconds: 0.0,
    };
    let mut files: Vec<(usize, std::path::PathBuf)> = std::fs::read_dir(dir)
        .with_context(|| format!("{}", dir.display()))?
        .filter_map(|e| {
            let path = e.ok()?.path();
            let case = path.file_stem()?.to_str()?.parse().ok()?;
            (path.extension()? == "json").then_some((case, path))
        })
        .collect();
    files.sort();
    for (case, path) in files {
        let text = std::fs::read_to_string(&path).with_context(|| format!("{}", path.display()))?;
        let query = queries
            .get(case)
            .with_context(|| format!("{}: no case {case} in the case file", path.display()))?;
        let object = objects[query.object];
        let report = check_plan_report(&text, &ours, scene, object, &cfg);
        res.plans += 1;
        res.samples += report.samples;
        let regrasps = serde_json::from_str::<serde_json::Value>(&text)
            .ok()
            .and_then(|v| v.get("regrasps").and_then(|r| r.as_array().map(Vec::len)))
            .unwrap_or(0);
        res.with_regrasp += usize::from(regrasps > 0);
        res.ours.extend(report.violations.iter().map(|v| format!("case {case}: {v}")));
        if let (Some(robot), Some(found)) = (real, res.real.as_mut()) {
            let report = check_plan_report(&text, robot, scene, object, &cfg);
            found.extend(report.violations.iter().map(|v| format!("case {case}: {v}")));
        }
    }
    res.seconds = started.elapsed().as_secs_f64();
    Ok(res)
}
