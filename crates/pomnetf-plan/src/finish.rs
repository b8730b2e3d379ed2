//! The end of every planner (the field planner here, the baselines elsewhere): the failures
//! before planning, the deadline of a call, and the tail that smooths the segments, builds the
//! plan and runs the shared validation. Only a validated plan is reported solved.

use std::time::{Duration, Instant};

use pomnetf_geometry::Real;

use crate::failure::PlanFailure;
use crate::failure::{Failure, FailureReason};
use crate::plan::{Plan, PlanOutcome, Regrasp, Segment};
use crate::problem::Problem;
use crate::rmp::RmpConfig;
use crate::rmp::smooth_unchecked;
use crate::stats::PlanStats;
use crate::validate::{PlanValidationConfig, check_plan};

/// `started` plus a budget of `time_s` seconds, at most a year (so an infinite or huge budget
/// is a far deadline, not an overflow).
pub fn deadline_after(started: Instant, time_s: Real) -> Instant {
    let far = Duration::from_secs(365 * 24 * 3600);
    started + Duration::try_from_secs_f64(time_s).unwrap_or(far).min(far)
}

/// The end every planner shares: its failures, and smoothing, the plan and the shared validation
/// (each smoothed segment the validation rejects goes back to its IK waypoints, and the plan is
/// checked again: the validation runs once when smoothing is sound).
#[derive(Debug, Clone, Copy)]
pub struct PlanTail<'c> {
    /// The planner's name, as in its records.
    pub name: &'c str,
    /// Whether segments are smoothed (RMP) before validation.
    pub smoothing: bool,
    /// The smoother's settings.
    pub rmp: &'c RmpConfig,
    /// The shared validator's settings.
    pub validation: &'c PlanValidationConfig,
    /// When the planner call began (for `total_s`).
    pub started: Instant,
}

impl<'c> PlanTail<'c> {
    /// The tail of a call that starts now.
    pub fn now(
        name: &'c str,
        smoothing: bool,
        rmp: &'c RmpConfig,
        validation: &'c PlanValidationConfig,
    ) -> PlanTail<'c> {
        PlanTail { name, smoothing, rmp, validation, started: Instant::now() }
    }

    /// The failure every planner reports before planning: no grasps, or an end the
    /// reachability map marks unreachable. `None` when planning can start.
    pub fn refuse(&self, problem: &Problem<'_>) -> Option<PlanOutcome> {
        if problem.grasps().is_empty() {
            return Some(self.fail(FailureReason::NoGrasps, PlanStats::default()));
        }
        let reason = problem.unreachable_end()?;
        Some(self.fail(reason, PlanStats::default()))
    }

    /// A failed outcome with `reason`, the total time filled in.
    pub fn fail(&self, reason: FailureReason, mut stats: PlanStats) -> PlanOutcome {
        stats.timings.total_s = self.started.elapsed().as_secs_f64();
        PlanOutcome::Failed(Failure { planner: self.name.to_string(), reason, stats })
    }

    /// Smoothing (when on), the plan of `segments` and `regrasps`, and its validation.
    pub fn finish(
        &self,
        problem: &Problem<'_>,
        segments: Vec<Segment>,
        regrasps: Vec<Regrasp>,
        mut stats: PlanStats,
    ) -> PlanOutcome {
        let unsmoothed = segments;
        let mut segments = unsmoothed.clone();
        let mut changed = vec![false; segments.len()];
        if self.smoothing {
            let t = Instant::now();
            stats.smoothing = smooth_unchecked(problem, &mut segments, self.rmp, &mut changed);
            stats.timings.smoothing_s = t.elapsed().as_secs_f64();
        }
        // The smoothed segments are checked by the plan's own validation: a segment it rejects
        // goes back to its IK waypoints (and the plan is checked again); any other failure
        // while some segment is smoothed sends them all back.
        let t = Instant::now();
        let (mut plan, mut validated);
        loop {
            plan = Plan::new(self.name, problem, segments.clone(), regrasps.clone());
            validated = check_plan(problem, &plan, self.validation);
            let revert: Vec<usize> = match &validated {
                Ok(_) => break,
                Err(
                    PlanFailure::Arm { segment, .. } | PlanFailure::HandOffPath { segment, .. },
                ) if changed.get(*segment) == Some(&true) => {
                    vec![*segment]
                }
                Err(_) => (0..segments.len()).filter(|&i| changed[i]).collect(),
            };
            if revert.is_empty() {
                break;
            }
            for i in revert {
                segments[i] = unsmoothed[i].clone();
                changed[i] = false;
                stats.smoothing.smoothed -= 1;
                stats.smoothing.fallbacks += 1;
            }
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
