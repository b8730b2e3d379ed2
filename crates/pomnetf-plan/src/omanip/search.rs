//! Alg. 1 on a (sub-)path: every grasp, then decouple's set-downs, each half solved
//! recursively.

use pomnetf_geometry::math::Isometry3;
use pomnetf_geometry::{Pose, PoseMetric, Real};

use crate::error::Result;
use crate::rest::via_lifts;
use crate::validate::check_object_path;

use super::chain::{chain_end, join};
use super::ctx::*;
use super::decouple::{decouple_candidates, same_place};
use super::densify;

impl Ctx<'_, '_> {
    /// Alg. 1 on `path` (from its first pose to its last), the arm in state `held` at its start
    /// (`None` at the problem's start).
    pub(super) fn solve(
        &mut self,
        path: &[Pose],
        held: Option<&Held>,
        depth: usize,
    ) -> Result<Option<Chain>> {
        self.stats.max_depth = self.stats.max_depth.max(depth);
        let dense = densify(path, self.cfg.waypoint_translation, self.cfg.waypoint_rotation);
        // An object path that fails the object check fails the plan's validation whatever the
        // grasp: no grasp is tried on it (decouple still is).
        let (first, last) = (dense[0], *dense.last().expect("a path has poses"));
        let object_check = check_object_path(
            self.problem.scene(),
            self.problem.object(),
            &dense,
            &first,
            &last,
            &PoseMetric::default(),
            &self.cfg.object_check,
        );
        if let Err(failure) = object_check {
            self.stats.invalid_paths += 1;
            if depth == 0 {
                self.top_failure = Some(failure);
            }
        }
        let n_grasps = if object_check.is_ok() { self.problem.grasps().len() } else { 0 };
        let order = held
            .map(|h| h.grasp)
            .filter(|_| n_grasps > 0)
            .into_iter()
            .chain((0..n_grasps).filter(|&g| Some(g) != held.map(|h| h.grasp)));
        let key = PathKey::new(&dense, held);
        let known = self.no_grasp.get(&key).cloned();
        let tried_before = known.is_some();
        // A path on which every grasp failed in an earlier pass goes straight to decouple.
        let order = order.filter(|_| !tried_before);
        // The object's poses in the robot's base frame, once for every grasp tried on the path.
        let base_from_world = self.problem.scene().world_from_base.inverse();
        let base_from_obj: Vec<Isometry3<Real>> =
            dense.iter().map(|p| base_from_world * p.to_isometry()).collect();
        let mut deferred = Vec::new();
        // The grasp that carried the object farthest along the path, and how.
        let mut farthest: Option<Partial> = known.flatten();
        let mut note = |partial: Option<Partial>| {
            if let Some(p) = partial
                && p.waypoints > farthest.as_ref().map_or(0, |f| f.waypoints)
            {
                farthest = Some(p);
            }
        };
        for grasp in order {
            if self.out_of_budget() {
                return Ok(None);
            }
            match self.try_grasp(&dense, &base_from_obj, grasp, held, Screen::Quick)? {
                Tried::Solved(chain) => return Ok(Some(chain)),
                Tried::Deferred => deferred.push(grasp),
                Tried::Failed => note(self.partial.take()),
            }
        }
        for grasp in deferred {
            if self.out_of_budget() {
                return Ok(None);
            }
            match self.try_grasp(&dense, &base_from_obj, grasp, held, Screen::Full)? {
                Tried::Solved(chain) => return Ok(Some(chain)),
                _ => note(self.partial.take()),
            }
        }
        if !tried_before {
            self.no_grasp.insert(key, farthest);
        }
        if depth > 0 && self.cfg.joint_carry && !tried_before {
            let (start, goal) = (dense[0], *dense.last().expect("a path has poses"));
            if let Some(chain) = self.carry(&start, &goal, held)? {
                return Ok(Some(chain));
            }
            if self.stopped() {
                return Ok(None);
            }
        }
        if depth >= self.depth_limit {
            return Ok(None);
        }
        // Where the object is set down: stable rests near where the farthest grasp stopped,
        // under the path's waypoints of most clearance, and the in-place rotations of Alg. 1
        // (each put down on its nearest rest), in that order.
        let (start, goal) = (path[0], *path.last().expect("a path has poses"));
        let mut targets: Vec<(Pose, Split)> = Vec::new();
        if let Some(partial) = farthest.filter(|_| self.cfg.split_on_path) {
            let m = partial.waypoints.saturating_sub(1).saturating_sub(self.cfg.split_backoff);
            if m >= 1 && m + 1 < dense.len() {
                targets.push((dense[m], Split::OnPath));
            }
        }
        if n_grasps > 0 {
            targets.extend(
                self.clearance_waypoints(&dense).into_iter().map(|i| (dense[i], Split::Clearance)),
            );
        }
        targets.extend(
            decouple_candidates(&start, &goal)
                .into_iter()
                .take(self.cfg.decouple_candidates)
                .map(|p| (p, Split::InPlace)),
        );
        let screened = self.regrasp_rests(&start, &goal, &dense);
        targets.extend(screened.into_iter().map(|p| (p, Split::Regrasp)));
        let mut tried = vec![start, goal];
        for (target, kind) in targets {
            if self.out_of_budget() {
                return Ok(None);
            }
            let mid = match kind {
                Split::Regrasp => Some(target),
                _ => self.rest_near(&target),
            };
            let Some(mid) = mid else { continue };
            if tried.iter().any(|t| same_place(t, &mid)) {
                continue;
            }
            tried.push(mid);
            match kind {
                Split::OnPath => self.stats.path_splits += 1,
                Split::Clearance => self.stats.clearance_splits += 1,
                Split::Regrasp => self.stats.regrasp_splits += 1,
                Split::InPlace => {}
            }
            if let Some(chain) = self.split_at(&start, &mid, &goal, held, depth)? {
                return Ok(Some(chain));
            }
            if self.stopped() {
                return Ok(None);
            }
        }
        Ok(None)
    }

    /// Both halves of a decouple at `mid`, each solved recursively, joined.
    pub(super) fn split_at(
        &mut self,
        start: &Pose,
        mid: &Pose,
        goal: &Pose,
        held: Option<&Held>,
        depth: usize,
    ) -> Result<Option<Chain>> {
        self.stats.decouples += 1;
        let Some(first) = self.half(start, mid, held, depth + 1)? else { return Ok(None) };
        let held_mid = chain_end(&first);
        let Some(second) = self.half(mid, goal, Some(&held_mid), depth + 1)? else {
            return Ok(None);
        };
        Ok(Some(join(first, second, mid)))
    }

    /// One half of a decouple from `a` to `b`: solved on the path function's object path,
    /// or, when the path function gives none, by a carry in joint space
    /// ([`OManipConfig::joint_carry`]).
    pub(super) fn half(
        &mut self,
        a: &Pose,
        b: &Pose,
        held: Option<&Held>,
        depth: usize,
    ) -> Result<Option<Chain>> {
        match self.replan_half(a, b) {
            Some(path) => self.solve(&path, held, depth),
            None if self.cfg.joint_carry => self.carry(a, b, held),
            None => Ok(None),
        }
    }

    /// The object path of a half from `a` to `b`: the path function between the poses lifted
    /// off the ends that are rests, with the lift and the lowering around it ([`via_lifts`]).
    pub(super) fn replan_half(&mut self, a: &Pose, b: &Pose) -> Option<Vec<Pose>> {
        self.stats.replans += 1;
        let rests = self.rests.as_deref();
        let res = via_lifts(self.problem, rests, self.cfg.lift_height, a, b, &mut *self.replan)
            .filter(|p| {
                let metric = PoseMetric::default();
                p.len() >= 2
                    && p.iter().all(Pose::is_finite)
                    && metric.distance(&p[0], a) < 1e-6
                    && metric.distance(p.last().expect("len >= 2"), b) < 1e-6
            });
        if res.is_none() {
            self.stats.replan_failures += 1;
        }
        res
    }
}
