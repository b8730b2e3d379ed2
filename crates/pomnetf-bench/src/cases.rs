//! Seeded planning queries: pick-and-place cases whose start and goal are stable rests.
//!
//! Every end is a stable rest of the object on a support of the scene
//! ([`pomnetf_geometry::placement::Rests::sample`]: a resting face down on a support
//! rectangle, collision-free, inside the workspace) that the reachability map marks
//! reachable, so each case is a real pick-and-place: the object lies somewhere and must end
//! up lying somewhere else.
//!
//! - [`crossing_queries`]: the benchmark's cases. Start and goal lie in the two regions of one
//!   of the scene's crossings ([`Scene::crossings`]: the two sides of the tabletop's block,
//!   the U-tunnel's bays, the cabinet's floor and shelf), a share of them turned by 90 degrees
//!   or more, and none solved by carrying the object straight ([`straight_carry_is_free`]).
//! - [`random_queries`], [`random_queries_where`]: rests anywhere on the supports, at least a
//!   distance apart (tests, benches, scenes without crossings).

use std::f64::consts::FRAC_PI_2;

use pomnetf_geometry::distance::signed_distance;
use pomnetf_geometry::math::{Isometry3, Translation3, Vector3};
use pomnetf_geometry::placement::{Placement, RestConfig, Rests};
use pomnetf_geometry::{Object, Pose, Reachability, Real, Scene};
use rand::{Rng, SeedableRng};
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
    /// The scene's regions ([`Scene::regions`]) the start and the goal lie in, for the cases
    /// of [`crossing_queries`].
    #[serde(default)]
    pub regions: Option<[usize; 2]>,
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
                    regions: None,
                });
                break;
            }
        }
    }
    res
}

/// How [`crossing_queries`] draws its cases.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CrossingConfig {
    /// The least share of the cases whose object turns by `turn` or more between start and
    /// goal (another resting face down, or a large yaw), in [0, 1]. Default 0.5.
    pub turn_share: Real,
    /// The turn those cases make at least, radians. Default pi / 2.
    pub turn: Real,
    /// How high the straight carry of [`straight_carry_is_free`] lifts the object off its
    /// supports, meters. Default: OManip's lift off a rest
    /// (`pomnetf_plan::OManipConfig::default().lift_height`, 0.06).
    pub lift: Real,
    /// Smallest translation between start and goal, meters. Default 0.2.
    pub min_separation: Real,
}

impl Default for CrossingConfig {
    fn default() -> CrossingConfig {
        CrossingConfig {
            turn_share: 0.5,
            turn: FRAC_PI_2,
            lift: pomnetf_plan::OManipConfig::default().lift_height,
            min_separation: 0.2,
        }
    }
}

/// Tries per case before its object is given up for that case.
const CROSSING_TRIES: usize = 2000;

/// `n` cases across the scene's crossings: objects in turn, crossings in turn (each case from
/// one region of its crossing to the other, the direction drawn), start and goal stable rests
/// reachable by `reach` and accepted by `accept(object index, pose)` (asked about a start
/// before its goal is drawn), at least `min_separation` apart, and whose straight carry
/// ([`straight_carry_is_free`]) meets an obstacle. While fewer than `turn_share` of the cases
/// so far turn by `turn`, the next one must. The same seed gives the same cases. An object
/// without rests, or for which no pair is found in 2000 tries (the Panda holds a softball or a
/// fork lying flat nowhere), is given up for the scene and the turn goes on to the next
/// object, so there are `n` cases while any object has one; fewer only when every object is
/// given up. Empty when the scene declares no crossings.
pub fn crossing_queries(
    scene: &Scene,
    objects: &[Object],
    reach: &(impl Reachability + ?Sized),
    n: usize,
    seed: u64,
    cfg: &CrossingConfig,
    accept: &mut dyn FnMut(usize, &Pose) -> bool,
) -> Vec<Query> {
    let mut res = Vec::with_capacity(n);
    if objects.is_empty() || scene.crossings.is_empty() {
        return res;
    }
    let rests: Vec<Option<Rests>> =
        objects.iter().map(|o| Rests::new(o, &RestConfig::default()).ok()).collect();
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut turned = 0usize;
    let mut given_up = vec![false; objects.len()];
    let mut turn_of = 0usize;
    while res.len() < n {
        let Some(k) =
            (0..objects.len()).map(|j| (turn_of + j) % objects.len()).find(|&k| !given_up[k])
        else {
            break;
        };
        turn_of = k + 1;
        let (object, Some(rests)) = (&objects[k], &rests[k]) else {
            given_up[k] = true;
            continue;
        };
        let crossing = scene.crossings[res.len() % scene.crossings.len()];
        let before = res.len();
        let must_turn = (turned as Real) < cfg.turn_share * (res.len() + 1) as Real;
        let draw = |rng: &mut ChaCha8Rng, region: usize| {
            let r = &scene.regions[region];
            let mut keep = |p: &Placement| r.contains(p.support, &p.pose);
            let p = rests.sample_on(scene, object, r.support, 1, rng, &mut keep).pop()?;
            (reach.reachability(&p.pose) > 0.0).then_some(p)
        };
        for _ in 0..CROSSING_TRIES {
            let [a, b] = if rng.random::<bool>() { crossing } else { [crossing[1], crossing[0]] };
            let Some(start) = draw(&mut rng, a) else { continue };
            if !accept(k, &start.pose) {
                continue;
            }
            let Some(goal) = draw(&mut rng, b) else { continue };
            let turn = turn_angle(&start.pose, &goal.pose);
            if start.pose.translation_distance(&goal.pose) < cfg.min_separation
                || (must_turn && turn < cfg.turn)
                || straight_carry_is_free(scene, object, &start.pose, &goal.pose, cfg.lift)
                || !accept(k, &goal.pose)
            {
                continue;
            }
            turned += usize::from(turn >= cfg.turn);
            res.push(Query {
                object: k,
                start: start.pose,
                goal: goal.pose,
                start_rest: RestAt::from(&start),
                goal_rest: RestAt::from(&goal),
                regions: Some([a, b]),
            });
            break;
        }
        if res.len() == before {
            given_up[k] = true;
        }
    }
    res
}

/// The rotation between the orientations of two poses, radians in [0, pi].
pub fn turn_angle(a: &Pose, b: &Pose) -> Real {
    a.to_isometry().rotation.angle_to(&b.to_isometry().rotation)
}

/// Whether carrying the object straight solves the case: lifted `lift` meters straight up from
/// its start, moved along the straight line (and the shortest rotation) to `lift` above its
/// goal, and lowered straight down, it keeps a positive clearance from every obstacle, checked
/// every 5 mm and 0.02 rad (the ends, resting on their supports, excepted).
pub fn straight_carry_is_free(
    scene: &Scene,
    object: &Object,
    start: &Pose,
    goal: &Pose,
    lift: Real,
) -> bool {
    let up = Vector3::z() * lift;
    let (a, b) = (start.to_isometry(), goal.to_isometry());
    let raised = |p: &Isometry3<Real>| {
        Isometry3::from_parts(Translation3::from(p.translation.vector + up), p.rotation)
    };
    let (a_up, b_up) = (raised(&a), raised(&b));
    let legs = [(a, a_up), (a_up, b_up), (b_up, b)];
    legs.iter().enumerate().all(|(leg, (from, to))| {
        let dt = (to.translation.vector - from.translation.vector).norm();
        let dr = from.rotation.angle_to(&to.rotation);
        let steps = ((dt / 0.005).max(dr / 0.02).ceil() as usize).max(1);
        (0..=steps).all(|j| {
            // The resting ends touch their supports by design.
            if (leg == 0 && j == 0) || (leg == 2 && j == steps) {
                return true;
            }
            let s = j as Real / steps as Real;
            let at = from.lerp_slerp(to, s);
            signed_distance(scene, object, &at) > 0.0
        })
    })
}

#[cfg(test)]
mod tests;
