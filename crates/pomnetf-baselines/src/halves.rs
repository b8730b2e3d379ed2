//! The end both sampling baselines share once their tree has an object path: OManip along it,
//! decouple's halves planned by the same tree within the call's budgets of tree iterations and
//! clearance queries, then the planner's tail (smoothing, validation).

use std::time::{Duration, Instant};

use pomnetf_geometry::Pose;
use pomnetf_plan::{
    Budget, FailureReason, OManipConfig, OManipOutcome, PlanOutcome, PlanStats, PlanTail, Problem,
    Result, omanip,
};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

use crate::space::ObjectSpace;

/// The trees' budgets of one call.
pub(crate) struct TreeBudget {
    /// The seed the halves' seeds derive from ([`crate::rrt_connect::derived_seed`]).
    pub seed: u64,
    /// Iterations of one tree.
    pub per_tree: usize,
    /// Iterations of all the call's trees.
    pub total: usize,
    /// Iterations the call's trees made so far (the whole path's).
    pub used: usize,
    /// The clearance queries of the call's trees and shortcuts (the space's budget).
    pub queries: usize,
}

/// A half planned by a tree: its path when the tree joined the ends, the iterations made, and
/// the state of the space it searched after it.
pub(crate) struct Half {
    pub(crate) path: Option<Vec<Pose>>,
    pub(crate) iterations: usize,
    /// The call's clearance queries so far ([`ObjectSpace::queries`]).
    pub(crate) queries: usize,
    /// Whether the query budget is spent ([`ObjectSpace::spent`]).
    pub(crate) spent: bool,
}

impl Half {
    /// The half of `path` and `iterations` searched in `space`.
    pub(crate) fn new(
        path: Option<Vec<Pose>>,
        iterations: usize,
        space: &ObjectSpace<'_, '_>,
    ) -> Half {
        Half { path, iterations, queries: space.queries(), spent: space.spent() }
    }
}

/// OManip along `poses` (from the problem's start to its goal), each half of a decouple planned
/// by `half(a, b, max_iterations, rng)` (its path when the tree joined `a` and `b`, and the
/// iterations it made) while `budget` lasts; the halves' time is counted into `flow_s` beside
/// `top_path`. A call without an arm motion after the budget ran out fails with
/// [`FailureReason::WorkBudget`]: the budget decided it.
#[allow(clippy::too_many_arguments, reason = "the planner's state at that point, each used")]
pub(crate) fn omanip_with_tree_halves(
    problem: &Problem<'_>,
    tail: &PlanTail<'_>,
    mut stats: PlanStats,
    poses: &[Pose],
    cfg: &OManipConfig,
    deadline: Instant,
    mut budget: TreeBudget,
    top_path: Duration,
    mut half: impl FnMut(&Pose, &Pose, usize, &mut ChaCha8Rng) -> Half,
) -> Result<PlanOutcome> {
    let omanip_started = Instant::now();
    let mut half_paths = Duration::ZERO;
    let mut halves = 0u64;
    // The budget that ran out first, once one has.
    let mut spent: Option<(Budget, usize)> = None;
    let mut queries = stats.clearance_queries;
    let mut replan = |a: &Pose, b: &Pose| {
        let left = budget.total.saturating_sub(budget.used);
        if left == 0 {
            spent.get_or_insert((Budget::TreeIterations, budget.total));
        }
        if spent.is_some() {
            return None;
        }
        let t = Instant::now();
        halves += 1;
        let mut rng =
            ChaCha8Rng::seed_from_u64(crate::rrt_connect::derived_seed(budget.seed, halves));
        let h = half(a, b, budget.per_tree.min(left), &mut rng);
        budget.used += h.iterations;
        queries = h.queries;
        if h.spent {
            spent = Some((Budget::ClearanceQueries, budget.queries));
        }
        half_paths += t.elapsed();
        h.path
    };
    let outcome = omanip(problem, poses, &mut replan, cfg, deadline)?;
    stats.clearance_queries = queries;
    stats.timings.flow_s = (top_path + half_paths).as_secs_f64();
    stats.timings.omanip_s = omanip_started.elapsed().saturating_sub(half_paths).as_secs_f64();
    match outcome {
        OManipOutcome::Solved(solution) => {
            stats.omanip = solution.stats;
            Ok(tail.finish(problem, solution.segments, solution.regrasps, stats))
        }
        OManipOutcome::Failed(mut f) => {
            stats.omanip = f.stats;
            if let Some((budget, limit)) = spent
                && matches!(f.reason, FailureReason::NoArmMotion { .. })
            {
                f.reason = FailureReason::WorkBudget { budget, limit };
            }
            Ok(tail.fail(f.reason, stats))
        }
    }
}
