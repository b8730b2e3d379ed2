//! Chaining the motions of sub-problems: the regrasp at their junction and its transit.

use std::rc::Rc;

use pomnetf_geometry::{Pose, Real};
use pomnetf_kinematics::Robot;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use crate::plan::Regrasp;
use crate::transit::{TransitProblem, search_transit};

use super::ctx::*;

impl Ctx<'_, '_> {
    /// The robot with its hand open for the transit from grasp `before` to grasp `after`: the
    /// wider of their openings.
    pub(super) fn open_hand(&mut self, before: usize, after: usize) -> Rc<Robot> {
        let grasps = self.problem.grasps();
        let opening = grasps[before].opening.max(grasps[after].opening);
        let robot = self.problem.robot();
        self.open_hands
            .entry(opening.to_bits())
            .or_insert_with(|| Rc::new(robot.with_opening(opening)))
            .clone()
    }

    /// How a regrasp transit with the object resting at `rest` is checked, the hand open as in
    /// `open_hand`.
    pub(super) fn transit_problem<'t>(
        &'t self,
        rest: &'t Pose,
        open_hand: &'t Robot,
    ) -> TransitProblem<'t> {
        TransitProblem {
            robot: open_hand,
            scene: self.problem.scene(),
            object: self.problem.object(),
            rest,
            step: self.cfg.transit_step,
            path_check: &self.cfg.path_check,
        }
    }

    /// A searched transit from `a` to `b` (the object resting at `rest`), within this call's
    /// budget of searches.
    pub(super) fn search_transit(
        &mut self,
        rest: &Pose,
        open_hand: &Robot,
        a: &[Real],
        b: &[Real],
    ) -> Option<Vec<Vec<Real>>> {
        if self.searched_transits >= self.cfg.transit.max_searches {
            return None;
        }
        self.searched_transits += 1;
        self.stats.searched_transits += 1;
        let cfg = self.cfg.transit.clone();
        let mut rng = ChaCha8Rng::seed_from_u64(self.rng.random());
        let found = search_transit(&self.transit_problem(rest, open_hand), a, b, &cfg, &mut rng);
        if found.is_some() {
            self.stats.found_transits += 1;
        }
        found
    }
}

/// The arm at the end of a chain: its last segment's grasp and configuration.
pub(super) fn chain_end(chain: &Chain) -> Held {
    let last = chain.segments.last().expect("a chain has segments");
    Held {
        grasp: last.grasp.index,
        q: last.joint_path.last().expect("a segment has waypoints").clone(),
    }
}

/// The two halves' motions joined at `mid`: merged into one segment where the second goes on
/// with the first's grasp from the same configuration, a regrasp otherwise.
pub(super) fn join(mut first: Chain, second: Chain, mid: &Pose) -> Chain {
    let offset = first.segments.len();
    let mut second_segments = second.segments.into_iter();
    let head = second_segments.next().expect("a chain has segments");
    let mut shift = offset;
    match second.lead_transit {
        None => {
            // Same grasp, same configuration at mid: one segment.
            let last = first.segments.last_mut().expect("a chain has segments");
            last.object_path.extend_from_slice(&head.object_path[1..]);
            last.joint_path.extend_from_slice(&head.joint_path[1..]);
            shift = offset - 1;
        }
        Some(transit) => {
            let before = first.segments.last().expect("a chain has segments");
            let opening = crate::validate::transit_opening(before, &head);
            first.regrasps.push(Regrasp {
                pose: *mid,
                before: offset - 1,
                after: offset,
                transit,
                opening,
            });
            first.segments.push(head);
        }
    }
    first.segments.extend(second_segments);
    first.regrasps.extend(second.regrasps.into_iter().map(|r| Regrasp {
        before: r.before + shift,
        after: r.after + shift,
        ..r
    }));
    first
}
