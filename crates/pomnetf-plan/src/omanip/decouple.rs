//! Decouple: where the object is set down to change grasps (Alg. 1's in-place rotation, the
//! rests near the path, the rests the grasps choose).

use pomnetf_geometry::math::{Isometry3, Point3, Translation3, UnitQuaternion, Vector3};
use pomnetf_geometry::{Pose, PoseMetric, Real};

use super::ctx::*;

impl Ctx<'_, '_> {
    /// The stable rest nearest to `target` (on a support under it, the face and yaw closest to
    /// its orientation), where the object can be set down; `None` without one.
    pub(super) fn rest_near(&self, target: &Pose) -> Option<Pose> {
        let rests = self.rests.as_deref()?;
        rests.nearest(self.problem.scene(), self.problem.object(), target).map(|p| p.pose)
    }

    /// The set-downs of [`OManipConfig::regrasp_rests`] for the sub-problem from `start` to
    /// `goal` (its dense path `dense`), best first: stable rests over its ends, its midpoint and
    /// its waypoints of most clearance where a grasp that holds the object at `start` and one
    /// that holds it at `goal` ([`Ctx::holds_at`]) both hold it too, by the fewer of the two
    /// counts of such grasps (more first), then in the order drawn. Empty when no grasp holds
    /// the object at an end.
    pub(super) fn regrasp_rests(&mut self, start: &Pose, goal: &Pose, dense: &[Pose]) -> Vec<Pose> {
        // Grasps at each end whose pairs propose orientations.
        const PAIRED: usize = 3;
        let cfg = self.cfg;
        if cfg.regrasp_rests == 0 || cfg.regrasp_faces == 0 || cfg.regrasp_yaws == 0 {
            return Vec::new();
        }
        let bits = |p: &Pose| p.to_array().map(Real::to_bits);
        let key = (bits(start), bits(goal));
        if let Some(known) = self.regrasp_rests.get(&key) {
            return known.clone();
        }
        if self.stats.rest_screens >= cfg.max_rest_screens {
            return Vec::new();
        }
        let n = self.problem.grasps().len();
        let at_start: Vec<usize> = (0..n).filter(|&g| self.holds_at(g, start, false)).collect();
        let at_goal: Vec<usize> = match at_start.is_empty() {
            true => Vec::new(),
            false => (0..n).filter(|&g| self.holds_at(g, goal, false)).collect(),
        };
        let mut scored: Vec<(usize, usize, Pose)> = Vec::new();
        if !at_goal.is_empty() {
            let at = |p: &Pose| Point3::from(p.position());
            let mut over =
                vec![at(start), at(goal), Point3::from((start.position() + goal.position()) / 2.0)];
            over.extend(self.clearance_waypoints(dense).into_iter().map(|i| at(&dense[i])));
            // The ends' orientations and the one halfway between, each put down on its nearest
            // rest over every position: the only candidates of a round object, whose every
            // orientation rests.
            let halfway = start.interpolate(goal, 0.5);
            // And the orientations that turn both grasps of a pair (one holding at the start,
            // one at the goal) halfway to approaching from above: the mean of their approach
            // axes straight down, at two yaws.
            let approach =
                |g: usize| self.problem.grasps()[g].obj_from_grasp.rotation * Vector3::z();
            let mut paired: Vec<UnitQuaternion<Real>> = Vec::new();
            for &g1 in at_start.iter().take(PAIRED) {
                for &g2 in at_goal.iter().take(PAIRED) {
                    let mean = approach(g1) + approach(g2);
                    let Some(down) = mean
                        .try_normalize(1e-6)
                        .and_then(|m| UnitQuaternion::rotation_between(&m, &-Vector3::z()))
                    else {
                        continue;
                    };
                    for yaw in [0.0, std::f64::consts::PI / 2.0] {
                        paired
                            .push(UnitQuaternion::from_axis_angle(&Vector3::z_axis(), yaw) * down);
                    }
                }
            }
            let yaws: Vec<Real> = (0..cfg.regrasp_yaws)
                .map(|k| k as Real * std::f64::consts::TAU / cfg.regrasp_yaws as Real)
                .collect();
            let mut candidates: Vec<Pose> = Vec::new();
            if let Some(rests) = self.rests.as_deref() {
                let (scene, object) = (self.problem.scene(), self.problem.object());
                for p in &over {
                    let kept = [start, goal, &halfway].into_iter().map(|o| o.rotation());
                    let oriented = kept.chain(paired.iter().copied()).filter_map(|rotation| {
                        let iso = Isometry3::from_parts(Translation3::from(p.coords), rotation);
                        rests.nearest(scene, object, &Pose::from_isometry(&iso))
                    });
                    let turned = rests.rests_over(scene, object, p, cfg.regrasp_faces, &yaws);
                    for placement in oriented.chain(turned) {
                        let pose = placement.pose;
                        let new = [start, goal]
                            .into_iter()
                            .chain(candidates.iter())
                            .all(|q| !same_place(q, &pose));
                        if new {
                            candidates.push(pose);
                        }
                    }
                }
            }
            // Counted up to `ENOUGH` grasps at each end: more do not make a rest better.
            const ENOUGH: usize = 4;
            for (index, rest) in candidates.into_iter().enumerate() {
                if self.out_of_budget() || self.stats.rest_screens >= cfg.max_rest_screens {
                    break;
                }
                let mut from = 0;
                for &g in &at_start {
                    if from == ENOUGH {
                        break;
                    }
                    from += usize::from(self.holds_at(g, &rest, false));
                }
                let mut to = 0;
                for &g in &at_goal {
                    if to == ENOUGH {
                        break;
                    }
                    to += usize::from(self.holds_at(g, &rest, false));
                }
                if from > 0 && to > 0 {
                    scored.push((from.min(to), index, rest));
                }
            }
            scored.sort_by(|a, b| b.0.cmp(&a.0).then(a.1.cmp(&b.1)));
        }
        let res: Vec<Pose> = scored.into_iter().take(cfg.regrasp_rests).map(|(.., p)| p).collect();
        self.regrasp_rests.insert(key, res.clone());
        res
    }

    /// The waypoints of [`OManipConfig::clearance_splits`]: interior waypoints of `dense` in
    /// its middle three fifths, by decreasing clearance of the object, at least a fifth of the
    /// path apart.
    pub(super) fn clearance_waypoints(&self, dense: &[Pose]) -> Vec<usize> {
        let n = dense.len();
        let want = self.cfg.clearance_splits;
        if want == 0 || n < 10 {
            return Vec::new();
        }
        let (lo, hi, gap) = (n / 5, n - n / 5, (n / 5).max(1));
        let (scene, object) = (self.problem.scene(), self.problem.object());
        let mut scored: Vec<(Real, usize)> = (lo..hi)
            .map(|i| {
                let d = pomnetf_geometry::distance::signed_distance(
                    scene,
                    object,
                    &dense[i].to_isometry(),
                );
                (d, i)
            })
            .collect();
        scored.sort_by(|a, b| b.0.total_cmp(&a.0).then(a.1.cmp(&b.1)));
        let mut picked: Vec<usize> = Vec::with_capacity(want);
        for (_, i) in scored {
            if picked.len() == want {
                break;
            }
            if picked.iter().all(|&j| i.abs_diff(j) >= gap) {
                picked.push(i);
            }
        }
        picked
    }
}

/// Decouple's intermediate pose for the sub-problem `start` to `goal`: `start` rotated in place
/// about the axis whose angle is farthest from its goal value, that angle set to the goal's
/// (to half the way when that already is the goal). `None` when no angle differs.
pub fn decouple(start: &Pose, goal: &Pose) -> Option<Pose> {
    const SAME: Real = 1e-6;
    let d = start.delta(goal);
    let (axis, diff) = (3..6).map(|i| (i, d[i])).max_by(|a, b| a.1.abs().total_cmp(&b.1.abs()))?;
    if diff.abs() < SAME {
        return None;
    }
    let mut a = start.to_array();
    a[axis] += diff;
    let mid = Pose::from_array(a);
    let at_goal = PoseMetric::default().distance(&mid, goal) < SAME;
    if !at_goal {
        return Some(mid);
    }
    let mut half = start.to_array();
    half[axis] += diff / 2.0;
    Some(Pose::from_array(half))
}

/// The intermediate poses decouple may try for `start` to `goal`, best first: [`decouple`]'s
/// (Alg. 1), then `start` rotated in place about each other axis whose angle differs from the
/// goal's, that angle set to the goal's (farthest first), then the same at the goal's end (the
/// goal with one angle set back to the start's, so the last half is the in-place rotation).
/// Poses equal to an end or to an earlier candidate are left out.
pub fn decouple_candidates(start: &Pose, goal: &Pose) -> Vec<Pose> {
    const SAME: Real = 1e-6;
    let metric = PoseMetric::default();
    let mut res: Vec<Pose> = decouple(start, goal).into_iter().collect();
    let d = start.delta(goal);
    let mut axes: Vec<usize> = (3..6).filter(|&i| d[i].abs() >= SAME).collect();
    axes.sort_by(|&a, &b| d[b].abs().total_cmp(&d[a].abs()));
    let at_start = axes.iter().map(|&i| {
        let mut a = start.to_array();
        a[i] += d[i];
        Pose::from_array(a)
    });
    let at_goal = axes.iter().map(|&i| {
        let mut a = goal.to_array();
        a[i] -= d[i];
        Pose::from_array(a)
    });
    for p in at_start.chain(at_goal) {
        let new =
            [start, goal].into_iter().chain(res.iter()).all(|q| metric.distance(&p, q) >= SAME);
        if new {
            res.push(p);
        }
    }
    res
}

/// True when two rests are the same place for decouple: within 5 mm and 0.05 rad.
pub(super) fn same_place(a: &Pose, b: &Pose) -> bool {
    a.translation_distance(b) < 0.005 && a.rotation_angle(b) < 0.05
}
