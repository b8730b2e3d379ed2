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

use std::time::{Duration, Instant};

use pomnetf_geometry::{Pose, TimeField};
use serde::Deserialize;

use crate::error::{Error, Result};
use crate::finish::{PlanTail, deadline_after};
use crate::flow::{FlowConfig, object_path_within};
use crate::omanip::{OManipConfig, OManipOutcome, omanip};
use crate::plan::{FailureReason, FlowStats, PlanOutcome, PlanStats, Planner, Problem};
use crate::rest::{lifted_ends, splice};
use crate::rmp::RmpConfig;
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

impl<F: TimeField> FieldPlanner<F> {
    /// A planner named `name` on `field`; refuses settings it cannot work with.
    pub fn new(name: &str, field: F, cfg: FieldPlannerConfig) -> Result<FieldPlanner<F>> {
        let flow = &cfg.flow;
        for (what, value) in [
            ("flow.step", flow.step),
            ("flow.max_step", flow.max_step),
            ("flow.stop_distance", flow.stop_distance),
        ] {
            if !(value.is_finite() && value > 0.0) {
                return Err(Error::InvalidValue {
                    what: what.into(),
                    value,
                    reason: "must be positive",
                });
            }
        }
        cfg.omanip.check()?;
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

impl<F: TimeField> Planner for FieldPlanner<F> {
    fn name(&self) -> &str {
        &self.name
    }

    fn plan(&self, problem: &Problem<'_>) -> Result<PlanOutcome> {
        let started = Instant::now();
        let deadline = deadline_after(started, problem.limits().time_s);
        let tail = PlanTail {
            name: &self.name,
            smoothing: self.cfg.smoothing,
            rmp: &self.cfg.rmp,
            validation: &self.cfg.validation,
            started,
        };
        if let Some(refused) = tail.refuse(problem) {
            return Ok(refused);
        }
        let mut stats = PlanStats::default();
        let fail = |reason: FailureReason, stats: PlanStats| Ok(tail.fail(reason, stats));
        let flow_started = Instant::now();
        let workspace = &problem.scene().workspace;
        // The flow joins the poses lifted off the ends that are rests (see `crate::rest`).
        let (start, goal) = (problem.start(), problem.goal());
        let [lifted_start, lifted_goal] = lifted_ends(problem, self.cfg.omanip.lift_height);
        let path = object_path_within(
            &self.field,
            lifted_start.as_ref().unwrap_or(start),
            lifted_goal.as_ref().unwrap_or(goal),
            &self.cfg.flow,
            workspace,
        );
        let top_flow = flow_started.elapsed();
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
            stats.timings.flow_s = top_flow.as_secs_f64();
            return fail(failure, stats);
        }
        // The halves' flows are timed inside OManip's time and moved to flow_s.
        let omanip_started = Instant::now();
        let mut half_flows = Duration::ZERO;
        let unwind = |poses: &mut Vec<Pose>| {
            if self.cfg.unwind {
                unwind_rotations(
                    problem,
                    poses,
                    &self.cfg.validation.object,
                    self.cfg.unwind_depth,
                );
            }
        };
        let mut replan = |a: &Pose, b: &Pose| {
            let t = Instant::now();
            let half = object_path_within(&self.field, a, b, &self.cfg.flow, workspace);
            let mut poses = half.met().then_some(half.poses);
            if let Some(p) = poses.as_mut() {
                unwind(p);
            }
            half_flows += t.elapsed();
            poses
        };
        let mut mid = match flow_failure {
            None => path.poses,
            Some(_) => vec![lifted_start.unwrap_or(*start), lifted_goal.unwrap_or(*goal)],
        };
        let unwind_started = Instant::now();
        unwind(&mut mid);
        let top_unwind = unwind_started.elapsed();
        let poses = splice(start, lifted_start.is_some(), mid, goal, lifted_goal.is_some());
        let outcome = omanip(problem, &poses, &mut replan, &self.cfg.omanip, deadline)?;
        let omanip_time = omanip_started.elapsed();
        stats.timings.flow_s = (top_flow + top_unwind + half_flows).as_secs_f64();
        stats.timings.omanip_s = omanip_time.saturating_sub(half_flows + top_unwind).as_secs_f64();
        let solution = match outcome {
            OManipOutcome::Solved(s) => s,
            OManipOutcome::Failed(f) => {
                stats.omanip = f.stats;
                return fail(flow_failure.unwrap_or(f.reason), stats);
            }
        };
        stats.omanip = solution.stats;
        Ok(tail.finish(problem, solution.segments, solution.regrasps, stats))
    }
}

#[cfg(test)]
mod tests;
