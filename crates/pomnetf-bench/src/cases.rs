//! Seeded planning queries.

use pomnetf_geometry::sample::valid_pose;
use pomnetf_geometry::{Object, Pose, Reachability, Real, Scene};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

/// One planning query: an object (by index into the caller's list) from `start` to `goal`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Query {
    /// Index of the object in the list the queries were drawn for.
    pub object: usize,
    /// Start pose of the object.
    pub start: Pose,
    /// Goal pose of the object.
    pub goal: Pose,
}

/// Draws up to 10 000 poses for a valid one (in the workspace, collision-free, reachable).
const POSE_ATTEMPTS: usize = 10_000;

/// `n` queries, objects taken in turn, each with a valid start and goal (collision-free, inside
/// the workspace, reachable by `reach`) whose positions are at least `min_separation` meters
/// apart. The same seed gives the same queries. An object for which no such pair is found in
/// 1000 tries is skipped for that query.
pub fn random_queries(
    scene: &Scene,
    objects: &[Object],
    reach: &(impl Reachability + ?Sized),
    n: usize,
    seed: u64,
    min_separation: Real,
) -> Vec<Query> {
    random_queries_where(scene, objects, reach, n, seed, min_separation, &mut |_, _| true)
}

/// [`random_queries`] whose start and goal also pass `accept(object index, pose)`: for example
/// that the arm can hold the object there ([`pomnetf_plan::hold_at`]). `accept` is asked only
/// about poses that are otherwise valid, the start before its goal is drawn.
pub fn random_queries_where(
    scene: &Scene,
    objects: &[Object],
    reach: &(impl Reachability + ?Sized),
    n: usize,
    seed: u64,
    min_separation: Real,
    accept: &mut dyn FnMut(usize, &Pose) -> bool,
) -> Vec<Query> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut res = Vec::with_capacity(n);
    if objects.is_empty() {
        return res;
    }
    for i in 0..n {
        let k = i % objects.len();
        let object = &objects[k];
        for _ in 0..1000 {
            let Some((start, _)) = valid_pose(scene, object, reach, POSE_ATTEMPTS, &mut rng) else {
                break;
            };
            if !accept(k, &start) {
                continue;
            }
            let Some((goal, _)) = valid_pose(scene, object, reach, POSE_ATTEMPTS, &mut rng) else {
                break;
            };
            if start.translation_distance(&goal) >= min_separation && accept(k, &goal) {
                res.push(Query { object: k, start, goal });
                break;
            }
        }
    }
    res
}

#[cfg(test)]
mod tests;
