//! The field planner: the object path by the flow of Eq. 13 on a [`TimeField`], then OManip
//! (Alg. 1) for the arm (with the flow's orientations shortened first when
//! [`FieldPlannerConfig::unwind`] is on, [`unwind_rotations`]), then (when on) smoothing of
//! each segment, then [`check_plan`].
//!
//! - [`FieldPlanner`]: implements [`Planner`] for any `F: TimeField`; the name says which field
//!   it is (`pom-netf`, `ntfields`, `p-ntfields` for the trained variants).
//!
//! Decouple's halves are re-planned with the same flow, and a flow that stops short of the goal
//! is decoupled as a path that fails the object check ([`FieldPlannerConfig::decouple_unmet`]); a plan is reported solved only when
//! [`check_plan`] passes (a smoothed segment it rejects goes back to its IK waypoints and the
//! plan is checked again). Each stage is timed with `std::time::Instant` into [`Timings`](crate::Timings):
//! the flows (top level and halves, with their rotation shortcuts) in `flow_s`, the rest of
//! OManip in `omanip_s`.

use std::time::Instant;

use pomnetf_geometry::check::SettingError;
use pomnetf_geometry::{Pose, TimeField};
use serde::Deserialize;

use crate::call::{HalfPaths, PlanCall};
use crate::error::Result;
use crate::failure::FailureReason;
use crate::finish::PlanTail;
use crate::flow::{FlowConfig, object_path_within};
use crate::omanip::OManipConfig;
use crate::plan::PlanOutcome;
use crate::problem::{Planner, Problem};
use crate::rmp::RmpConfig;
use crate::stats::{FlowStats, PlanStats};
use crate::unwind::unwind_rotations;
use crate::validate::PlanValidationConfig;

/// A planner following a time field's gradient flow, then OManip.
#[derive(Debug, Clone)]
pub struct FieldPlanner<F> {
    name: String,
    field: F,
    cfg: FieldPlannerConfig,
}

/// Settings of [`FieldPlanner`]; every default is documented.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct FieldPlannerConfig {
    /// The flow of Eq. 13. Default: `FlowConfig::default()`.
    pub flow: FlowConfig,
    /// OManip. Default: `OManipConfig::default()` (decouple depth 4).
    pub omanip: OManipConfig,
    /// The validation a plan must pass. Default: `PlanValidationConfig::default()`.
    pub validation: PlanValidationConfig,
    /// RMP smoothing of each segment after OManip ([`smooth`]). Default: true.
    pub smoothing: bool,
    /// The smoother. Default: `RmpConfig::default()`.
    pub rmp: RmpConfig,
    /// Rotation shortcuts of every flow path before OManip ([`unwind_rotations`]); false keeps
    /// the flow's orientations. Default: false (no measured gain yet: see the module docs of
    /// [`crate::unwind`]).
    pub unwind: bool,
    /// Bisection levels of those shortcuts (0: the whole path only). Default: 4.
    pub unwind_depth: usize,
    /// When the flow from the start stops short of the goal (a local minimum of the learned
    /// field), whether OManip still gets the straight path between the ends, which it decouples
    /// where that path is invalid, each half from the flow again (an extension where the
    /// paper is silent: it counts such a flow as a failure); when OManip finds no motion the
    /// call fails as the flow did. Default: true.
    pub decouple_unmet: bool,
}

impl Default for FieldPlannerConfig {
    fn default() -> FieldPlannerConfig {
        FieldPlannerConfig {
            flow: FlowConfig::default(),
            omanip: OManipConfig::default(),
            validation: PlanValidationConfig::default(),
            smoothing: true,
            rmp: RmpConfig::default(),
            unwind: false,
            unwind_depth: 4,
            decouple_unmet: true,
        }
    }
}

impl FieldPlannerConfig {
    /// Refuses settings the planner cannot work with, each named by its dotted path.
    pub fn check(&self) -> Result<(), SettingError> {
        self.flow.check().map_err(|e| e.within("flow"))?;
        self.omanip.check().map_err(|e| e.within("omanip"))?;
        self.validation.check().map_err(|e| e.within("validation"))?;
        self.rmp.check().map_err(|e| e.within("rmp"))
    }
}

impl<F: TimeField> FieldPlanner<F> {
    /// A planner named `name` on `field`; refuses settings it cannot work with.
    pub fn new(name: &str, field: F, cfg: FieldPlannerConfig) -> Result<FieldPlanner<F>> {
        cfg.check()?;
        Ok(FieldPlanner { name: name.to_string(), field, cfg })
    }

    /// The field.
    pub fn field(&self) -> &F {
        &self.field
    }

    /// The settings.
    pub fn config(&self) -> &FieldPlannerConfig {
        &self.cfg
    }
}

impl<F: TimeField> FieldPlanner<F> {
    /// Rotation shortcuts of `poses` when [`FieldPlannerConfig::unwind`] is on.
    fn unwind(&self, problem: &Problem<'_>, poses: &mut [Pose]) {
        if self.cfg.unwind {
            unwind_rotations(problem, poses, &self.cfg.validation.object, self.cfg.unwind_depth);
        }
    }
}

impl<F: TimeField> Planner for FieldPlanner<F> {
    fn name(&self) -> &str {
        &self.name
    }

    fn plan(&self, problem: &Problem<'_>) -> Result<PlanOutcome> {
        let cfg = &self.cfg;
        let call = PlanCall::new(
            problem,
            PlanTail::now(&self.name, cfg.smoothing, &cfg.rmp, &cfg.validation),
        );
        if let Some(refused) = call.refuse() {
            return Ok(refused);
        }
        let mut stats = PlanStats::default();
        let flow_started = Instant::now();
        let workspace = &problem.scene().workspace;
        // The flow joins the poses lifted off the ends that are rests (see `crate::rest`).
        let [from, to] = call.ends(self.cfg.omanip.lift_height);
        let path = object_path_within(&self.field, &from, &to, &self.cfg.flow, workspace);
        stats.flow = Some(FlowStats {
            stop: path.stop,
            steps: path.steps,
            poses: path.poses.len(),
            gap: path.gap,
        });
        // A flow that does not reach the goal leaves OManip the straight path between the
        // (lifted) ends, tried as any path: where it fails the object check (the benchmark's
        // cases are drawn so), decouple splits the problem at rests, each half from the flow
        // again (see the module doc).
        let flow_failure =
            (!path.met()).then_some(FailureReason::ObjectPath { stop: path.stop, gap: path.gap });
        if let Some(failure) = flow_failure.clone().filter(|_| !self.cfg.decouple_unmet) {
            stats.timings.flow_s = flow_started.elapsed().as_secs_f64();
            return Ok(call.fail(failure, stats));
        }
        let mut mid = match flow_failure {
            None => path.poses,
            Some(_) => vec![from, to],
        };
        self.unwind(problem, &mut mid);
        let top_path = flow_started.elapsed();
        let mut halves = FlowHalves { planner: self, problem, flow_failure };
        call.carry(mid, stats, top_path, &self.cfg.omanip, &mut halves)
    }
}

/// Decouple's halves of a [`FieldPlanner`]: the flow again between the halves' ends.
struct FlowHalves<'f, 'p, 'a, F> {
    planner: &'f FieldPlanner<F>,
    problem: &'p Problem<'a>,
    /// Why the top flow failed, when it did: the call's failure if OManip finds no motion.
    flow_failure: Option<FailureReason>,
}

impl<F: TimeField> HalfPaths for FlowHalves<'_, '_, '_, F> {
    fn half(&mut self, a: &Pose, b: &Pose) -> Option<Vec<Pose>> {
        let (planner, workspace) = (self.planner, &self.problem.scene().workspace);
        let half = object_path_within(&planner.field, a, b, &planner.cfg.flow, workspace);
        let mut poses = half.met().then_some(half.poses);
        if let Some(p) = poses.as_mut() {
            planner.unwind(self.problem, p);
        }
        poses
    }

    fn failure(&self, reason: FailureReason) -> FailureReason {
        self.flow_failure.clone().unwrap_or(reason)
    }
}

#[cfg(test)]
mod tests;
