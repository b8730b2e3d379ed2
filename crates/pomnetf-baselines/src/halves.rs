//! What the baselines share: the check of the settings they have in common with the field
//! planner ([`check_planner_parts`]), and decouple's halves of both sampling baselines: each half planned by the same tree as the
//! whole path, within the call's budgets of tree iterations and clearance queries
//! ([`TreeHalves`], the baselines' [`HalfPaths`] for [`pomnetf_plan::PlanCall::carry`]).

use pomnetf_geometry::Pose;
use pomnetf_geometry::check::SettingError;
use pomnetf_plan::{
    Budget, FailureReason, HalfPaths, OManipConfig, PlanCall, PlanStats, PlanTail,
    PlanValidationConfig, Problem, RmpConfig,
};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

use crate::space::ObjectSpace;

/// The trees' budgets of one call.
pub(crate) struct TreeBudget {
    /// The seed the halves' seeds derive from ([`derived_seed`]).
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

/// Decouple's halves by `half(a, b, max_iterations, rng)` (its path when the tree joined `a`
/// and `b`, and the iterations it made) while the call's budget lasts, each half's tree seeded
/// from the call's seed and its index. A call without an arm motion after the budget ran out
/// fails with [`FailureReason::WorkBudget`]: the budget decided it.
pub(crate) struct TreeHalves<F> {
    budget: TreeBudget,
    half: F,
    /// Halves planned so far.
    halves: u64,
    /// The budget that ran out first, once one has.
    spent: Option<(Budget, usize)>,
    /// The call's clearance queries so far.
    queries: usize,
}

impl<F: FnMut(&Pose, &Pose, usize, &mut ChaCha8Rng) -> Half> TreeHalves<F> {
    /// The halves of a call whose whole path used `budget.used` iterations and `queries`
    /// clearance queries.
    pub(crate) fn new(budget: TreeBudget, queries: usize, half: F) -> TreeHalves<F> {
        TreeHalves { budget, half, halves: 0, spent: None, queries }
    }
}

impl<F: FnMut(&Pose, &Pose, usize, &mut ChaCha8Rng) -> Half> HalfPaths for TreeHalves<F> {
    fn half(&mut self, a: &Pose, b: &Pose) -> Option<Vec<Pose>> {
        let budget = &mut self.budget;
        let left = budget.total.saturating_sub(budget.used);
        if left == 0 {
            self.spent.get_or_insert((Budget::TreeIterations, budget.total));
        }
        if self.spent.is_some() {
            return None;
        }
        self.halves += 1;
        let mut rng = ChaCha8Rng::seed_from_u64(derived_seed(budget.seed, self.halves));
        let h = (self.half)(a, b, budget.per_tree.min(left), &mut rng);
        budget.used += h.iterations;
        self.queries = h.queries;
        if h.spent {
            self.spent = Some((Budget::ClearanceQueries, budget.queries));
        }
        h.path
    }

    fn count(&self, stats: &mut PlanStats) {
        stats.clearance_queries = self.queries;
    }

    fn failure(&self, reason: FailureReason) -> FailureReason {
        match (self.spent, reason) {
            (Some((budget, limit)), FailureReason::NoArmMotion { .. }) => {
                FailureReason::WorkBudget { budget, limit }
            }
            (_, reason) => reason,
        }
    }
}

/// The seed of the `k`-th tree of a call seeded `seed` (the first tree uses `seed` itself).
pub(crate) fn derived_seed(seed: u64, k: u64) -> u64 {
    seed ^ k.wrapping_mul(0x9E37_79B9_7F4A_7C15)
}

/// The parts every baseline's config shares with the field planner's: OManip, the validator,
/// the smoother.
pub(crate) fn check_planner_parts(
    omanip: &OManipConfig,
    validation: &PlanValidationConfig,
    rmp: &RmpConfig,
) -> Result<(), SettingError> {
    omanip.check().map_err(|e| e.within("omanip"))?;
    validation.check().map_err(|e| e.within("validation"))?;
    rmp.check().map_err(|e| e.within("rmp"))
}

/// The start of a sampling baseline's call: the skeleton of a call named `name` (its tail
/// smoothing with `rmp` when `smoothing`, validating with `validation`), and the object space
/// its trees search, with the call's budget of `queries` clearance queries.
pub(crate) fn sampling_call<'c, 'p, 'a>(
    problem: &'p Problem<'a>,
    name: &'c str,
    (smoothing, rmp): (bool, &'c RmpConfig),
    validation: &'c PlanValidationConfig,
    queries: usize,
) -> (PlanCall<'c, 'p, 'a>, ObjectSpace<'p, 'a>) {
    let tail = PlanTail::now(name, smoothing, rmp, validation);
    let space = ObjectSpace::new(problem, &validation.object).with_query_budget(queries);
    (PlanCall::new(problem, tail), space)
}
