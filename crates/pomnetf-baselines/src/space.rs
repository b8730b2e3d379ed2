//! The validity checker both baselines share with the validator: an object pose is valid when
//! its origin is inside the workspace, the object keeps more than the minimum clearance from
//! every obstacle, and (when the problem has a reachability map) IK_r is positive there.
//!
//! - [`ObjectSpace::is_valid`]: one pose.
//! - [`ObjectSpace::motion`]: the straight motion between two poses (the project's one
//!   interpolation, `Pose::interpolate`), checked by the validator's own
//!   [`check_object_path`] at its resolution (at most 2 mm and 1 degree apart by default), and
//!   IK_r at the same poses; its smallest clearance, or `None` when it is invalid.
//!
//! Checking with the validator's function and settings is what makes a path the planner found
//! valid a path the validator accepts, step for step.
//!
//! The space counts its clearance queries (signed distances of the object, the bulk of a
//! sampling planner's work), each once per convex part of the object (a bowl of many parts
//! costs that many times a box's query), and, given a budget ([`ObjectSpace::with_query_budget`]), refuses
//! every pose and motion once it is spent ([`ObjectSpace::spent`]): the planner's search then
//! stops on a count that is the same on every machine.

use std::cell::Cell;

use pomnetf_geometry::distance::signed_distance;
use pomnetf_geometry::{Pose, PoseMetric, Real};
use pomnetf_plan::{Problem, ValidationConfig, check_object_path_counted};

/// The object's pose space of one problem, with counters of the checks made.
#[derive(Debug)]
pub struct ObjectSpace<'p, 'a> {
    problem: &'p Problem<'a>,
    cfg: ValidationConfig,
    metric: PoseMetric,
    motions: Cell<usize>,
    queries: Cell<usize>,
    query_budget: usize,
    /// What one clearance query counts: the object's convex parts.
    query_weight: usize,
}

impl<'p, 'a> ObjectSpace<'p, 'a> {
    /// The space of `problem`, checked with the validator settings `cfg`.
    pub fn new(problem: &'p Problem<'a>, cfg: &ValidationConfig) -> ObjectSpace<'p, 'a> {
        ObjectSpace {
            problem,
            cfg: *cfg,
            metric: PoseMetric::default(),
            motions: Cell::new(0),
            queries: Cell::new(0),
            query_budget: usize::MAX,
            query_weight: problem.object().parts().len().max(1),
        }
    }

    /// The same space, refusing every pose and motion once `budget` clearance queries (per
    /// part: [`ObjectSpace::queries`]) are made.
    pub fn with_query_budget(self, budget: usize) -> ObjectSpace<'p, 'a> {
        ObjectSpace { query_budget: budget, ..self }
    }

    /// Clearance queries made so far, each counted once per convex part of the object.
    pub fn queries(&self) -> usize {
        self.queries.get()
    }

    /// True once the query budget is spent: every pose and motion is refused from then on.
    pub fn spent(&self) -> bool {
        self.queries.get() >= self.query_budget
    }

    /// The problem.
    pub fn problem(&self) -> &'p Problem<'a> {
        self.problem
    }

    /// The metric path lengths are measured in (`PoseMetric::default()`).
    pub fn metric(&self) -> &PoseMetric {
        &self.metric
    }

    /// The object's signed clearance at `pose`, m (one query).
    pub fn clearance(&self, pose: &Pose) -> Real {
        self.queries.set(self.queries.get() + self.query_weight);
        signed_distance(self.problem.scene(), self.problem.object(), &pose.to_isometry())
    }

    /// True when `pose` is valid (see the module docs); false once the budget is spent.
    pub fn is_valid(&self, pose: &Pose) -> bool {
        !self.spent()
            && pose.is_finite()
            && self.problem.scene().in_workspace(pose)
            && self.reachable(pose)
            && self.clearance(pose) > self.cfg.min_clearance
    }

    /// The smallest clearance (m) along the straight motion from `a` to `b`, both ends
    /// included, or `None` when a pose on it is invalid or the budget is spent.
    pub fn motion(&self, a: &Pose, b: &Pose) -> Option<Real> {
        if self.spent() {
            return None;
        }
        self.motions.set(self.motions.get() + 1);
        let (scene, object) = (self.problem.scene(), self.problem.object());
        let mut queries = 0;
        let checked = check_object_path_counted(
            scene,
            object,
            &[*a, *b],
            a,
            b,
            &self.metric,
            &self.cfg,
            &mut queries,
        );
        self.queries.set(self.queries.get() + queries * self.query_weight);
        let stats = checked.ok()?;
        if self.problem.reachability().is_some() {
            let n = PoseMetric::steps_between(
                a,
                b,
                self.cfg.max_translation_step,
                self.cfg.max_rotation_step,
            );
            let all = (0..=n).all(|k| self.reachable(&a.interpolate(b, k as Real / n as Real)));
            if !all {
                return None;
            }
        }
        Some(stats.min_clearance)
    }

    /// Motions checked so far.
    pub fn motions_checked(&self) -> usize {
        self.motions.get()
    }

    fn reachable(&self, pose: &Pose) -> bool {
        self.problem.reachability().is_none_or(|map| map.reachability(pose) > 0.0)
    }
}

#[cfg(test)]
mod tests;
