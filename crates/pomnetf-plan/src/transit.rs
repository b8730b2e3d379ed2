//! Regrasp transits: the arm's motion in joint space from the configuration that lets go of the
//! object to the one that takes it again, with the hand free and the object resting where it
//! was set down.
//!
//! [`plan_transit`] tries the straight joint path first (what OManip always did); when that
//! collides, a bidirectional RRT (RRT-Connect) in joint space between the two configurations,
//! every edge checked like the straight path ([`check_transit`]: limits, continuity, the arm
//! against the scene and itself, the links other than the hand against the resting object),
//! then random shortcuts. The search checks its edges at a coarser joint resolution
//! ([`TransitConfig::search_resolution`]) and the transit it finds once more at the path
//! check's own. The result is a polyline with at most `step` of any joint between waypoints,
//! so the validator checks it as it checks a straight transit.

use pomnetf_geometry::check::{self, SettingError};
use pomnetf_geometry::{Object, Pose, Real, Scene};
use pomnetf_kinematics::{PathCheckConfig, Robot};
use rand::Rng;
use serde::Deserialize;

use crate::validate::{check_transit, transit_probe_collides};

/// Settings of [`plan_transit`]'s search when the straight transit collides.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct TransitConfig {
    /// Whether to search at all (false: straight transits only, as Alg. 1 leaves it).
    /// Default: true.
    pub search: bool,
    /// RRT-Connect iterations (random samples) per transit. Default: 200.
    pub max_iterations: usize,
    /// Largest change of any joint in one tree extension, rad or m. Default: 0.5.
    pub extend_step: Real,
    /// Random shortcut attempts on a found transit. Default: 30.
    pub shortcut_attempts: usize,
    /// Searched transits per OManip call at most (each costs up to `max_iterations` edge
    /// checks), so that a hopeless regrasp cannot eat the time limit. Default: 48.
    pub max_searches: usize,
    /// Joint resolution of the collision checks of the search's edges, rad or m (at least the
    /// path check's own): the search checks coarsely, and the transit it finds is checked
    /// again at the path check's resolution before it is returned. Default: 0.02 (4 times the
    /// validator's 0.005).
    pub search_resolution: Real,
}

impl TransitConfig {
    /// Refuses settings the transit search cannot work with.
    pub fn check(&self) -> Result<(), SettingError> {
        check::positive("extend_step", self.extend_step)?;
        check::positive("search_resolution", self.search_resolution)
    }
}

impl Default for TransitConfig {
    fn default() -> TransitConfig {
        TransitConfig {
            search: true,
            max_iterations: 200,
            extend_step: 0.5,
            shortcut_attempts: 30,
            max_searches: 48,
            search_resolution: 0.02,
        }
    }
}

/// What the transit is between, and how it is checked.
#[derive(Debug)]
pub(crate) struct TransitProblem<'a> {
    /// The arm.
    pub robot: &'a Robot,
    /// The obstacles.
    pub scene: &'a Scene,
    /// The object resting at `rest` during the transit.
    pub object: &'a Object,
    /// Where the object rests.
    pub rest: &'a Pose,
    /// Largest change of any joint between the transit's waypoints.
    pub step: Real,
    /// The joint path check.
    pub path_check: &'a PathCheckConfig,
}

impl TransitProblem<'_> {
    fn edge(&self, a: &[Real], b: &[Real]) -> Vec<Vec<Real>> {
        transit_path(a, b, self.step)
    }

    fn edge_free(&self, a: &[Real], b: &[Real]) -> bool {
        self.free(&self.edge(a, b))
    }

    /// Whether `path` passes [`check_transit`]; a strided probe of its configurations first,
    /// which rejects most colliding transits after a fraction of the checks and never one that
    /// passes.
    fn free(&self, path: &[Vec<Real>]) -> bool {
        let (robot, scene, object, rest, cfg) =
            (self.robot, self.scene, self.object, self.rest, self.path_check);
        !transit_probe_collides(robot, scene, object, rest, path, cfg, PROBE_STRIDE)
            && check_transit(robot, scene, object, rest, path, cfg).is_ok()
    }
}

/// Every how many of a transit's checked configurations [`transit_probe_collides`] looks at.
const PROBE_STRIDE: usize = 8;

/// The straight transit from `a` to `b`, when it is collision-free.
pub(crate) fn straight_transit(
    problem: &TransitProblem<'_>,
    a: &[Real],
    b: &[Real],
) -> Option<Vec<Vec<Real>>> {
    let path = problem.edge(a, b);
    problem.free(&path).then_some(path)
}

/// A collision-free transit from `a` to `b` by RRT-Connect and shortcuts (the straight one is
/// not tried here: see [`straight_transit`]); `None` when none was found in
/// `cfg.max_iterations` samples.
pub(crate) fn search_transit(
    problem: &TransitProblem<'_>,
    a: &[Real],
    b: &[Real],
    cfg: &TransitConfig,
    rng: &mut impl Rng,
) -> Option<Vec<Vec<Real>>> {
    let nodes = search_nodes(problem, a, b, cfg, rng)?;
    // The search checked its edges coarsely: the transit is checked as the validator will.
    let path = densified(problem, &nodes);
    problem.free(&path).then_some(path)
}

/// The nodes of a transit from `a` to `b` found by RRT-Connect and shortcut, its edges checked
/// at `cfg.search_resolution`.
fn search_nodes(
    problem: &TransitProblem<'_>,
    a: &[Real],
    b: &[Real],
    cfg: &TransitConfig,
    rng: &mut impl Rng,
) -> Option<Vec<Vec<Real>>> {
    let coarse_check = PathCheckConfig {
        resolution: cfg.search_resolution.max(problem.path_check.resolution),
        ..*problem.path_check
    };
    let problem = &TransitProblem { path_check: &coarse_check, ..*problem };
    let mut trees = [Tree::new(a), Tree::new(b)];
    // trees[0] grows from `a` when `flipped` is false.
    let mut flipped = false;
    for _ in 0..cfg.max_iterations {
        let target = problem.robot.random_q(rng);
        let (grow, other) = if flipped {
            let [t0, t1] = &mut trees;
            (t1, t0)
        } else {
            let [t0, t1] = &mut trees;
            (t0, t1)
        };
        if let Some(new) = grow.extend(problem, &target, cfg.extend_step) {
            let q_new = grow.nodes[new].q.clone();
            if let Some(reached) = other.connect(problem, &q_new, cfg.extend_step) {
                let (from_a, from_b) = if flipped { (reached, new) } else { (new, reached) };
                let mut nodes = trees[0].path_to(from_a);
                let mut back = trees[1].path_to(from_b);
                back.reverse();
                // The meeting configuration is in both halves.
                nodes.extend(back.into_iter().skip(1));
                shortcut(problem, &mut nodes, cfg.shortcut_attempts, rng);
                return Some(nodes);
            }
        }
        flipped = !flipped;
    }
    None
}

/// The largest change of any joint between `a` and `b`.
fn max_abs_diff(a: &[Real], b: &[Real]) -> Real {
    a.iter().zip(b).map(|(x, y)| (x - y).abs()).fold(0.0, Real::max)
}

struct Node {
    q: Vec<Real>,
    parent: Option<usize>,
}

struct Tree {
    nodes: Vec<Node>,
}

impl Tree {
    fn new(root: &[Real]) -> Tree {
        Tree { nodes: vec![Node { q: root.to_vec(), parent: None }] }
    }

    fn nearest(&self, q: &[Real]) -> usize {
        let d = |n: &Node| n.q.iter().zip(q).map(|(a, b)| (a - b) * (a - b)).sum::<Real>();
        (0..self.nodes.len())
            .min_by(|&i, &j| d(&self.nodes[i]).total_cmp(&d(&self.nodes[j])))
            .expect("a tree has its root")
    }

    /// One step from the nearest node toward `target`; the new node's index when its edge is
    /// free.
    fn extend(
        &mut self,
        problem: &TransitProblem<'_>,
        target: &[Real],
        step: Real,
    ) -> Option<usize> {
        let near = self.nearest(target);
        let from = &self.nodes[near].q;
        let largest = max_abs_diff(from, target);
        if largest < 1e-12 {
            return None;
        }
        let s = (step / largest).min(1.0);
        let q: Vec<Real> = from.iter().zip(target).map(|(a, b)| a + (b - a) * s).collect();
        if !problem.edge_free(from, &q) {
            return None;
        }
        self.nodes.push(Node { q, parent: Some(near) });
        Some(self.nodes.len() - 1)
    }

    /// Steps toward `target` until it is reached (its node's index) or an edge collides.
    fn connect(
        &mut self,
        problem: &TransitProblem<'_>,
        target: &[Real],
        step: Real,
    ) -> Option<usize> {
        loop {
            let new = self.extend(problem, target, step)?;
            let q = &self.nodes[new].q;
            if max_abs_diff(q, target) < 1e-12 {
                // Exactly the target: the extension's last step has s = 1.
                self.nodes[new].q = target.to_vec();
                return Some(new);
            }
        }
    }

    /// The configurations from the root to node `i`.
    fn path_to(&self, mut i: usize) -> Vec<Vec<Real>> {
        let mut res = vec![self.nodes[i].q.clone()];
        while let Some(p) = self.nodes[i].parent {
            res.push(self.nodes[p].q.clone());
            i = p;
        }
        res.reverse();
        res
    }
}

/// Random shortcuts: a free straight edge between two nodes replaces the nodes between.
fn shortcut(
    problem: &TransitProblem<'_>,
    nodes: &mut Vec<Vec<Real>>,
    attempts: usize,
    rng: &mut impl Rng,
) {
    for _ in 0..attempts {
        if nodes.len() < 3 {
            return;
        }
        let i = rng.random_range(0..nodes.len() - 2);
        let j = rng.random_range(i + 2..nodes.len());
        if problem.edge_free(&nodes[i], &nodes[j]) {
            nodes.drain(i + 1..j);
        }
    }
}

/// The polyline through `nodes` with at most `step` of any joint between waypoints; its ends
/// are exactly the first and last node.
fn densified(problem: &TransitProblem<'_>, nodes: &[Vec<Real>]) -> Vec<Vec<Real>> {
    let mut res: Vec<Vec<Real>> = vec![nodes[0].clone()];
    for w in nodes.windows(2) {
        let mut edge = problem.edge(&w[0], &w[1]);
        *edge.last_mut().expect("an edge has two ends") = w[1].clone();
        res.extend(edge.into_iter().skip(1));
    }
    res
}

/// The straight joint-space path from `a` to `b` (both included), at most `step` per joint
/// between waypoints.
pub fn transit_path(a: &[Real], b: &[Real], step: Real) -> Vec<Vec<Real>> {
    let largest = a.iter().zip(b).map(|(x, y)| (x - y).abs()).fold(0.0, Real::max);
    let n = ((largest / step).ceil() as usize).max(1);
    (0..=n)
        .map(|k| {
            let s = k as Real / n as Real;
            a.iter().zip(b).map(|(x, y)| x + (y - x) * s).collect()
        })
        .collect()
}

#[cfg(test)]
mod tests;
