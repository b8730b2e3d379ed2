//! The skeleton every planner shares (the field planners here, RRT-Connect and JIST in
//! `pomnetf-baselines`): a planner supplies its object paths, the skeleton does the rest.
//!
//! 1. [`PlanCall::new`] starts the clock and the deadline; [`PlanCall::refuse`] gives the
//!    failures before planning (no grasps, an unreachable end); [`PlanCall::ends`] the problem's
//!    ends lifted off their rests, which the planner's object path joins.
//! 2. The planner's own object path between those ends (the flow of Eq. 13, a tree).
//! 3. [`PlanCall::carry`]: OManip along the path spliced onto the rests, decouple's halves
//!    asked of the planner's [`HalfPaths`] (and timed into `flow_s`), then the tail
//!    ([`PlanTail`]: smoothing, the plan, the shared validation) or the failure.

use std::cell::OnceCell;
use std::time::{Duration, Instant};

use pomnetf_geometry::{Pose, Real};

use crate::error::Result;
use crate::failure::FailureReason;
use crate::finish::{PlanTail, deadline_after};
use crate::omanip::{OManipConfig, OManipOutcome, omanip};
use crate::plan::PlanOutcome;
use crate::problem::Problem;
use crate::rest::{lifted_ends, splice};
use crate::stats::PlanStats;

/// Where a planner's paths for decouple's halves come from, and what it adds to the call's
/// outcome.
pub trait HalfPaths {
    /// The object path from `a` to `b`, or `None` when the planner has none.
    fn half(&mut self, a: &Pose, b: &Pose) -> Option<Vec<Pose>>;

    /// The planner's own counts, written into the call's stats after OManip (solved or not).
    fn count(&self, stats: &mut PlanStats) {
        let _ = stats;
    }

    /// The reason the call reports when OManip failed with `reason` (a budget of the planner's
    /// that ran out, a failed flow that OManip could not make up for). Default: `reason`.
    fn failure(&self, reason: FailureReason) -> FailureReason {
        reason
    }
}

/// One call of a planner on a problem: its clock, deadline and tail.
#[derive(Debug)]
pub struct PlanCall<'c, 'p, 'a> {
    problem: &'p Problem<'a>,
    tail: PlanTail<'c>,
    deadline: Instant,
    /// The lifted ends of [`PlanCall::ends`] and the height they were lifted by.
    lifted: OnceCell<(Real, [Option<Pose>; 2])>,
}

impl<'c, 'p, 'a> PlanCall<'c, 'p, 'a> {
    /// The call of `problem` ending with `tail` (whose `started` is the call's start); the
    /// deadline is `tail.started` plus the problem's time limit.
    pub fn new(problem: &'p Problem<'a>, tail: PlanTail<'c>) -> PlanCall<'c, 'p, 'a> {
        let deadline = deadline_after(tail.started, problem.limits().time_s);
        PlanCall { problem, tail, deadline, lifted: OnceCell::new() }
    }

    /// The failure before planning ([`PlanTail::refuse`]), or `None` when planning can start.
    pub fn refuse(&self) -> Option<PlanOutcome> {
        self.tail.refuse(self.problem)
    }

    /// The call's deadline.
    pub fn deadline(&self) -> Instant {
        self.deadline
    }

    /// The call's tail.
    pub fn tail(&self) -> &PlanTail<'c> {
        &self.tail
    }

    /// The problem's start and goal, each lifted `lift_height` off its rest when it is one
    /// ([`lifted_ends`]): the ends the planner's object path joins.
    pub fn ends(&self, lift_height: Real) -> [Pose; 2] {
        let [s, g] = self.lifted(lift_height);
        [s.unwrap_or(*self.problem.start()), g.unwrap_or(*self.problem.goal())]
    }

    /// [`lifted_ends`] once per call (the height is the planner's one `lift_height`).
    fn lifted(&self, lift_height: Real) -> [Option<Pose>; 2] {
        let (height, ends) =
            *self.lifted.get_or_init(|| (lift_height, lifted_ends(self.problem, lift_height)));
        if height == lift_height { ends } else { lifted_ends(self.problem, lift_height) }
    }

    /// A failed outcome with `reason` ([`PlanTail::fail`]).
    pub fn fail(&self, reason: FailureReason, stats: PlanStats) -> PlanOutcome {
        self.tail.fail(reason, stats)
    }

    /// OManip along `mid` (the planner's object path between [`PlanCall::ends`]) spliced onto
    /// the rests, the halves from `halves`, then the tail; `top_path` is the time the planner
    /// spent on `mid` (reported with the halves' time as `flow_s`).
    pub fn carry(
        &self,
        mid: Vec<Pose>,
        mut stats: PlanStats,
        top_path: Duration,
        cfg: &OManipConfig,
        halves: &mut dyn HalfPaths,
    ) -> Result<PlanOutcome> {
        let problem = self.problem;
        let [lifted_start, lifted_goal] = self.lifted(cfg.lift_height);
        let (start, goal) = (problem.start(), problem.goal());
        let poses = splice(start, lifted_start.is_some(), mid, goal, lifted_goal.is_some());
        let omanip_started = Instant::now();
        let mut half_paths = Duration::ZERO;
        let mut replan = |a: &Pose, b: &Pose| {
            let t = Instant::now();
            let path = halves.half(a, b);
            half_paths += t.elapsed();
            path
        };
        let outcome = omanip(problem, &poses, &mut replan, cfg, self.deadline)?;
        stats.timings.flow_s = (top_path + half_paths).as_secs_f64();
        stats.timings.omanip_s = omanip_started.elapsed().saturating_sub(half_paths).as_secs_f64();
        halves.count(&mut stats);
        Ok(match outcome {
            OManipOutcome::Solved(solution) => {
                stats.omanip = solution.stats;
                self.tail.finish(problem, solution.segments, solution.regrasps, stats)
            }
            OManipOutcome::Failed(f) => {
                stats.omanip = f.stats;
                self.tail.fail(halves.failure(f.reason), stats)
            }
        })
    }
}
