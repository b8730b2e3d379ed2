//! Seeded planning queries: pick-and-place cases whose start and goal are stable rests.
//!
//! Every end is a stable rest of the object on a support of the scene
//! ([`pomnetf_geometry::placement::Rests::sample`]: a resting face down on a support
//! rectangle, collision-free, inside the workspace) that the reachability map marks
//! reachable, so each case is a real pick-and-place: the object lies somewhere and must end
//! up lying somewhere else.

use pomnetf_geometry::placement::{Placement, RestConfig, Rests};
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
    /// What the start rests on.
    pub start_rest: RestAt,
    /// What the goal rests on.
    pub goal_rest: RestAt,
}

/// Where a case end rests: a support of the scene and a resting face of the object.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct RestAt {
    /// Index into the scene's supports.
    pub support: usize,
    /// Index into the object's resting faces ([`Rests::faces`]).
    pub face: usize,
}

impl From<&Placement> for RestAt {
    fn from(p: &Placement) -> RestAt {
        RestAt { support: p.support, face: p.face }
    }
}

/// Rests drawn per end before an object is given up for one query.
const REST_ATTEMPTS: usize = 200;

/// `n` queries, objects taken in turn, each with a start and goal that are stable rests
/// reachable by `reach`, whose positions are at least `min_separation` meters apart. The same
/// seed gives the same queries. An object without rests, or for which no such pair is found
/// in 1000 tries, is skipped for that query.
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
/// about poses that are otherwise valid, the start before its goal is drawn. The objects'
/// rests are computed with `RestConfig::default()`.
pub fn random_queries_where(
    scene: &Scene,
    objects: &[Object],
    reach: &(impl Reachability + ?Sized),
    n: usize,
    seed: u64,
    min_separation: Real,
    accept: &mut dyn FnMut(usize, &Pose) -> bool,
) -> Vec<Query> {
    let rests: Vec<Option<Rests>> =
        objects.iter().map(|o| Rests::new(o, &RestConfig::default()).ok()).collect();
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut res = Vec::with_capacity(n);
    if objects.is_empty() {
        return res;
    }
    for i in 0..n {
        let k = i % objects.len();
        let (object, Some(rests)) = (&objects[k], &rests[k]) else { continue };
        let draw = |rng: &mut ChaCha8Rng| {
            (0..REST_ATTEMPTS).find_map(|_| {
                let p = rests.sample(scene, object, 1, rng).into_iter().next()?;
                (reach.reachability(&p.pose) > 0.0).then_some(p)
            })
        };
        for _ in 0..1000 {
            let Some(start) = draw(&mut rng) else { break };
            if !accept(k, &start.pose) {
                continue;
            }
            let Some(goal) = draw(&mut rng) else { break };
            if start.pose.translation_distance(&goal.pose) >= min_separation
                && accept(k, &goal.pose)
            {
                res.push(Query {
                    object: k,
                    start: start.pose,
                    goal: goal.pose,
                    start_rest: RestAt::from(&start),
                    goal_rest: RestAt::from(&goal),
                });
                break;
            }
        }
    }
    res
}

#[cfg(test)]
mod tests;
