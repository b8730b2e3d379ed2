//! Shortcutting of a tree's object path (both sampling baselines): straight pieces between random pairs of its poses where the object stays clear.

use std::time::Instant;

use pomnetf_geometry::{Pose, Real};
use rand::Rng;

use crate::space::ObjectSpace;

/// [`shortcut`] with its settings given: `attempts` random shortcuts that shorten the path and
/// keep at least the smaller of `safe_clearance` and the smallest clearance of the stretch
/// they replace.
pub fn shortcut_path(
    space: &ObjectSpace<'_, '_>,
    path: &mut Vec<Pose>,
    attempts: usize,
    safe_clearance: Real,
    rng: &mut impl Rng,
    deadline: Instant,
) -> usize {
    let metric = *space.metric();
    // The smallest clearance of each edge (0 for one that does not check: it is never kept
    // for its clearance).
    let mut clearance: Vec<Real> =
        path.windows(2).map(|w| space.motion(&w[0], &w[1]).unwrap_or(0.0)).collect();
    let mut accepted = 0;
    for attempt in 0..attempts {
        if path.len() < 3 || space.spent() || (attempt % 8 == 0 && Instant::now() > deadline) {
            break;
        }
        let i = rng.random_range(0..path.len() - 2);
        let j = rng.random_range(i + 2..path.len());
        let old: Real = path[i..=j].windows(2).map(|w| metric.distance(&w[0], &w[1])).sum();
        if metric.distance(&path[i], &path[j]) >= old - 1e-9 {
            continue;
        }
        let keep =
            clearance[i..j].iter().copied().fold(Real::INFINITY, Real::min).min(safe_clearance);
        if let Some(c) = space.motion(&path[i], &path[j]).filter(|c| *c >= keep) {
            path.drain(i + 1..j);
            clearance.splice(i..j, [c]);
            accepted += 1;
        }
    }
    accepted
}
