//! The tail every baseline shares with the field planner: smoothing of the segments, the plan,
//! and the shared validation, falling back to the unsmoothed segments when the smoothed plan
//! fails it. Only a validated plan is reported solved.

use std::time::Instant;

use pomnetf_plan::omanip::smooth;
use pomnetf_plan::{
    Failure, FailureReason, Plan, PlanOutcome, PlanStats, PlanValidationConfig, Problem, Regrasp,
    RmpConfig, Segment, check_plan,
};

/// What the tail needs of a planner's settings.
pub(crate) struct Tail<'c> {
    pub(crate) name: &'c str,
    pub(crate) smoothing: bool,
    pub(crate) rmp: &'c RmpConfig,
    pub(crate) validation: &'c PlanValidationConfig,
    pub(crate) started: Instant,
}

impl Tail<'_> {
    /// A failed outcome with `reason`, the total time filled in.
    pub(crate) fn fail(&self, reason: FailureReason, mut stats: PlanStats) -> PlanOutcome {
        stats.timings.total_s = self.started.elapsed().as_secs_f64();
        PlanOutcome::Failed(Failure { planner: self.name.to_string(), reason, stats })
    }

    /// Smoothing (when on), the plan of `segments` and `regrasps`, and its validation.
    pub(crate) fn finish(
        &self,
        problem: &Problem<'_>,
        segments: Vec<Segment>,
        regrasps: Vec<Regrasp>,
        mut stats: PlanStats,
    ) -> PlanOutcome {
        let unsmoothed = segments;
        let mut segments = unsmoothed.clone();
        if self.smoothing {
            let t = Instant::now();
            stats.smoothing = smooth(problem, &mut segments, self.rmp, self.validation);
            stats.timings.smoothing_s = t.elapsed().as_secs_f64();
        }
        let t = Instant::now();
        let mut plan = Plan::new(self.name, problem, segments, regrasps.clone());
        let mut validated = check_plan(problem, &plan, self.validation);
        if validated.is_err() && stats.smoothing.smoothed > 0 {
            stats.smoothing.fallbacks += stats.smoothing.smoothed;
            stats.smoothing.smoothed = 0;
            plan = Plan::new(self.name, problem, unsmoothed, regrasps);
            validated = check_plan(problem, &plan, self.validation);
        }
        stats.timings.validation_s = t.elapsed().as_secs_f64();
        stats.object_translation = plan.stats.object_translation;
        stats.object_rotation = plan.stats.object_rotation;
        stats.regrasps = plan.stats.regrasps;
        match validated {
            Ok(v) => {
                stats.validation = Some(v);
                stats.timings.total_s = self.started.elapsed().as_secs_f64();
                plan.stats = stats;
                PlanOutcome::Solved(plan)
            }
            Err(failure) => self.fail(FailureReason::Validation { failure }, stats),
        }
    }
}
