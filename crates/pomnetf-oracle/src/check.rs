//! [`check_plan`]: a `plan.json` checked against a scene, an object and an [`OracleRobot`].
//!
//! The checks, each a [`Violation`] when broken:
//!
//! 1. Structure: the plan's joint names are the robot's chain, its `world_from_base` is the
//!    scene's, every configuration has one finite value per joint, each segment has as many
//!    object poses as configurations, one regrasp joins each pair of consecutive segments
//!    (`before == k`, `after == k + 1`) at the pose where the one ends and the other starts,
//!    the first segment starts at the plan's start and the last ends at its goal.
//! 2. Joint limits at every waypoint of every segment and transit.
//! 3. Segments (the object carried, the fingers at the grasp's width): every pair of
//!    consecutive configurations interpolated linearly, at most `max_joint_step` per joint
//!    between samples; at every sample every link shape against every obstacle piece, the
//!    object (at `world_from_tool * inverse(obj_from_grasp)`) against every obstacle piece
//!    and every link (the hand, palm and fingers, may press `contact_tolerance` into it; the
//!    grasp's width is the fingers' first touch), and the self-collision pairs of the robot.
//!    At every waypoint the object where the hand holds it is within `hand_translation` /
//!    `hand_rotation` of the segment's stated object pose.
//!    Where a segment starts (ends) with the object at rest (the rest rule at its first (last)
//!    stated pose), the object may press `contact_tolerance` into the obstacles between its
//!    first two (last two) waypoints, where it is picked up (set down).
//! 4. Regrasps: the object rests at the regrasp pose (the rest rule of [`crate::check_rest`],
//!    unless `rest_rule` is off) and is not pressed more than `contact_tolerance` into any
//!    obstacle there; the transit starts at the last configuration of the segment before
//!    and ends at the first of the segment after (within `join_tolerance`). The transit is
//!    checked like a segment without a carried object: the fingers open from the grasp's
//!    width to the transit's opening where the hand lets go, keep it along the transit, and
//!    close to the next grasp's width where it grasps again (the transit's opening: the
//!    regrasp's `opening` where the plan states one, else a straight line from the one grasp's
//!    opening to the other's); at every sample the robot against the obstacles and itself,
//!    and against the object resting at the regrasp pose (the hand may press
//!    `contact_tolerance` into it, the other links not at all).
//!
//! Penetration below `touch_tolerance` counts as touching, not as a collision, everywhere;
//! the links no joint moves (the base) stand on an obstacle and may press `contact_tolerance`
//! into it.
//! One violation is reported per place and pair: the deepest sample, with the number of
//! samples where the pair collides.

use std::collections::BTreeMap;

use nalgebra::{Isometry3, Point3};
use pomnetf_geometry::{Object, Scene};

use crate::collide::{Placed, object_pieces, obstacle_pieces, penetration};
use crate::plan_json::{PlanJson, PoseArray, SegmentJson, isometry};
use crate::rest::{center_of_mass, rest_error};
use crate::robot::OracleRobot;

mod config;
mod structure;
mod violation;

pub use config::OracleConfig;
pub use violation::{At, Kind, Place, Report, Violation};

/// The name of the resting object in violations.
const RESTING: &str = "the resting object";

/// The name of the carried object in violations.
const CARRIED: &str = "the carried object";

/// Checks `plan_json` (the `plan.json` text) in `scene` with `object` and `robot`; empty
/// means valid. See the module docs for the rules.
pub fn check_plan(
    plan_json: &str,
    robot: &OracleRobot,
    scene: &Scene,
    object: &Object,
    cfg: &OracleConfig,
) -> Vec<Violation> {
    check_plan_report(plan_json, robot, scene, object, cfg).violations
}

/// [`check_plan`] with the counts of what it tested.
pub fn check_plan_report(
    plan_json: &str,
    robot: &OracleRobot,
    scene: &Scene,
    object: &Object,
    cfg: &OracleConfig,
) -> Report {
    let mut checker = Checker {
        robot,
        obstacles: obstacle_pieces(scene),
        obstacle_names: scene.obstacles().iter().map(|o| o.name.clone()).collect(),
        parts: object_pieces(object),
        com: center_of_mass(object),
        scene,
        cfg,
        report: Report::default(),
        frames: Vec::new(),
    };
    match serde_json::from_str::<PlanJson>(plan_json) {
        Ok(plan) => checker.plan(&plan),
        Err(e) => checker.violation(Place::Plan, None, Kind::Structure, format!("plan json: {e}")),
    }
    checker.report
}

/// What the object is doing at a sample.
#[derive(Debug, Clone, Copy)]
enum ObjectState<'a> {
    /// Held at `tool_from_obj`; it may press into an obstacle while it is picked up from a
    /// rest at the segment's start (before waypoint `lift`) or set down on one at its end
    /// (from waypoint `set_down` on).
    Carried { tool_from_obj: &'a Isometry3<f64>, lift: usize, set_down: usize },
    /// Resting at `world_from_obj`.
    Resting(&'a Isometry3<f64>),
}

/// One robot configuration to check.
#[derive(Debug, Clone)]
struct Sample {
    q: Vec<f64>,
    width: f64,
    at: At,
}

/// The deepest penetration of one pair over a place's samples.
#[derive(Debug, Clone)]
struct Finding {
    order: usize,
    depth: f64,
    allowed: f64,
    at: At,
    count: usize,
}

struct Checker<'a> {
    robot: &'a OracleRobot,
    obstacles: Vec<(usize, Placed)>,
    obstacle_names: Vec<String>,
    parts: Vec<Placed>,
    /// The object's center of mass, object frame.
    com: Point3<f64>,
    scene: &'a Scene,
    cfg: &'a OracleConfig,
    report: Report,
    frames: Vec<Isometry3<f64>>,
}

impl Checker<'_> {
    fn violation(&mut self, place: Place, at: Option<At>, kind: Kind, what: String) {
        self.report.violations.push(Violation { place, at, kind, what });
    }

    fn plan(&mut self, plan: &PlanJson) {
        if !self.structure(plan) {
            return;
        }
        let world_from_base = isometry(&plan.world_from_base);
        for (i, segment) in plan.segments.iter().enumerate() {
            self.segment(i, segment, &world_from_base);
            if let Some(r) = plan.regrasps.get(i)
                && i + 1 < plan.segments.len()
            {
                self.regrasp(i, r, segment, &plan.segments[i + 1], &world_from_base);
            }
        }
    }

    fn segment(&mut self, i: usize, segment: &SegmentJson, world_from_base: &Isometry3<f64>) {
        let place = Place::Segment(i);
        self.limits(place, &segment.joint_path);
        let tool_from_obj = isometry(&segment.grasp.obj_from_grasp).inverse();
        let width = segment.grasp.width;
        // The hand follows the object at the waypoints: one violation per segment, at its
        // farthest waypoint.
        let tool = self.robot.tool();
        let mut off: Option<(usize, f64, f64)> = None;
        let mut count = 0;
        for (w, (q, pose)) in segment.joint_path.iter().zip(&segment.object_path).enumerate() {
            let frames = self.robot.fk(q, width);
            let held = world_from_base * frames[tool] * tool_from_obj;
            let (dt, dr) = pose_error(&held, &isometry(pose));
            if dt > self.cfg.hand_translation || dr > self.cfg.hand_rotation {
                count += 1;
                let worse = off.is_none_or(|(_, t, r)| {
                    dt / self.cfg.hand_translation + dr / self.cfg.hand_rotation
                        > t / self.cfg.hand_translation + r / self.cfg.hand_rotation
                });
                if worse {
                    off = Some((w, dt, dr));
                }
            }
        }
        if let Some((w, dt, dr)) = off {
            let what = format!(
                "the hand holds the object {:.2} mm / {dr:.4} rad from the stated pose (the \
                 farthest of {count} waypoints beyond {:.1} mm / {} rad)",
                dt * 1e3,
                self.cfg.hand_translation * 1e3,
                self.cfg.hand_rotation
            );
            self.violation(place, Some(At { waypoint: w, s: 0.0 }), Kind::HandOffObject, what);
        }
        // Where the segment starts or ends at a rest, the object leaves or meets its support
        // along the first or the last pair of waypoints.
        let n = segment.joint_path.len();
        let rests = |pose: &PoseArray| {
            rest_error(self.scene, &self.parts, &self.com, &isometry(pose), self.cfg).is_none()
        };
        let lift = if rests(&segment.object_path[0]) { 1 } else { 0 };
        let set_down = if rests(&segment.object_path[n - 1]) { n.saturating_sub(2) } else { n };
        let samples = self.interpolate(&segment.joint_path, &|_| width);
        let object = ObjectState::Carried { tool_from_obj: &tool_from_obj, lift, set_down };
        self.samples(place, &samples, world_from_base, object);
    }

    fn regrasp(
        &mut self,
        k: usize,
        r: &crate::plan_json::RegraspJson,
        before: &SegmentJson,
        after: &SegmentJson,
        world_from_base: &Isometry3<f64>,
    ) {
        let world_from_obj = isometry(&r.pose);
        if self.cfg.rest_rule
            && let Some(why) =
                rest_error(self.scene, &self.parts, &self.com, &world_from_obj, self.cfg)
        {
            self.violation(
                Place::Regrasp(k),
                None,
                Kind::NotAtRest,
                format!("the object does not rest: {why}"),
            );
        }
        // The resting object against the obstacles.
        let mut findings = BTreeMap::new();
        for part in &self.parts {
            let pose = world_from_obj * part.pose;
            for (o, piece) in &self.obstacles {
                self.report.pair_tests += 1;
                if let Some(d) =
                    penetration(&pose, part.shape.as_ref(), &piece.pose, piece.shape.as_ref())
                {
                    let key = (RESTING.to_string(), self.obstacle_names[*o].clone());
                    record(
                        &mut findings,
                        key,
                        d,
                        self.cfg.contact_tolerance,
                        At { waypoint: 0, s: 0.0 },
                    );
                }
            }
        }
        self.emit(Place::Regrasp(k), findings, false);

        let place = Place::Transit(k);
        self.limits(place, &r.transit);
        let (w0, o0) = (before.grasp.width, before.grasp.opening);
        let (o1, w1) = (after.grasp.opening, after.grasp.width);
        // The transit's own opening where the plan states one, else a straight line from
        // the one grasp's opening to the other's.
        let stated = r.opening.filter(|o| o.is_finite() && *o > 0.0);
        let (o0, o1) = stated.map_or((o0, o1), |o| (o, o));
        let n = r.transit.len();
        let mut samples = Vec::new();
        // Letting go: the fingers open at the first configuration.
        for width in finger_steps(w0, o0, self.cfg.max_finger_step) {
            samples.push(Sample { q: r.transit[0].clone(), width, at: At { waypoint: 0, s: 0.0 } });
        }
        let opening = |t: f64| {
            let u = if n > 1 { t / (n - 1) as f64 } else { 0.0 };
            o0 + (o1 - o0) * u
        };
        samples.extend(self.interpolate(&r.transit, &opening));
        // Grasping again: the fingers close at the last configuration.
        for width in finger_steps(o1, w1, self.cfg.max_finger_step) {
            let at = At { waypoint: n - 1, s: 0.0 };
            samples.push(Sample { q: r.transit[n - 1].clone(), width, at });
        }
        self.samples(place, &samples, world_from_base, ObjectState::Resting(&world_from_obj));
    }

    /// The samples along `path`: each pair of waypoints split so that no joint moves more
    /// than `max_joint_step` between samples, then the last waypoint; `width(t)` is the
    /// finger width at the path parameter `t` (waypoint index plus fraction).
    fn interpolate(&self, path: &[Vec<f64>], width: &dyn Fn(f64) -> f64) -> Vec<Sample> {
        let mut res = Vec::new();
        for (w, pair) in path.windows(2).enumerate() {
            let (a, b) = (&pair[0], &pair[1]);
            let steps = (max_abs_diff(a, b) / self.cfg.max_joint_step).ceil().max(1.0) as usize;
            for t in 0..steps {
                let s = t as f64 / steps as f64;
                let q = a.iter().zip(b).map(|(x, y)| x + (y - x) * s).collect();
                res.push(Sample { q, width: width(w as f64 + s), at: At { waypoint: w, s } });
            }
        }
        let last = path.len() - 1;
        res.push(Sample {
            q: path[last].clone(),
            width: width(last as f64),
            at: At { waypoint: last, s: 0.0 },
        });
        res
    }

    /// Every pair test at every sample; one violation per pair, its deepest sample.
    fn samples(
        &mut self,
        place: Place,
        samples: &[Sample],
        world_from_base: &Isometry3<f64>,
        object: ObjectState<'_>,
    ) {
        let robot = self.robot;
        let cfg = *self.cfg;
        let mut findings: BTreeMap<(String, String), Finding> = BTreeMap::new();
        let mut frames = std::mem::take(&mut self.frames);
        let mut links: Vec<(usize, Placed)> = Vec::new();
        let mut obj: Vec<Placed> = Vec::new();
        let obj_name = match object {
            ObjectState::Carried { .. } => CARRIED,
            ObjectState::Resting(_) => RESTING,
        };
        for sample in samples {
            self.report.samples += 1;
            robot.fk_into(&sample.q, sample.width, &mut frames);
            links.clear();
            for (l, frame) in frames.iter().enumerate() {
                for s in robot.shapes(l) {
                    let pose = world_from_base * frame * s.link_from_shape;
                    links.push((l, Placed { pose, shape: s.shape.clone() }));
                }
            }
            let world_from_obj = match object {
                ObjectState::Carried { tool_from_obj, .. } => {
                    world_from_base * frames[robot.tool()] * tool_from_obj
                }
                ObjectState::Resting(world_from_obj) => *world_from_obj,
            };
            obj.clear();
            obj.extend(
                self.parts
                    .iter()
                    .map(|p| Placed { pose: world_from_obj * p.pose, shape: p.shape.clone() }),
            );
            let mut tests = 0;
            // The robot against the obstacles; the base stands on one.
            for (l, a) in &links {
                let allowed =
                    if robot.is_base(*l) { cfg.contact_tolerance } else { cfg.touch_tolerance };
                for (o, b) in &self.obstacles {
                    tests += 1;
                    if let Some(d) =
                        penetration(&a.pose, a.shape.as_ref(), &b.pose, b.shape.as_ref())
                    {
                        let key =
                            (robot.link_name(*l).to_string(), self.obstacle_names[*o].clone());
                        record(&mut findings, key, d, allowed, sample.at);
                    }
                }
            }
            // The carried object against the obstacles (a resting one was checked once).
            if let ObjectState::Carried { lift, set_down, .. } = object {
                let w = sample.at.waypoint;
                let obj_tolerance = if w < lift || w >= set_down {
                    cfg.contact_tolerance
                } else {
                    cfg.touch_tolerance
                };
                for a in &obj {
                    for (o, b) in &self.obstacles {
                        tests += 1;
                        if let Some(d) =
                            penetration(&a.pose, a.shape.as_ref(), &b.pose, b.shape.as_ref())
                        {
                            let key = (obj_name.to_string(), self.obstacle_names[*o].clone());
                            record(&mut findings, key, d, obj_tolerance, sample.at);
                        }
                    }
                }
            }
            // The robot against the object: the hand may press into it, no other link.
            for (l, a) in &links {
                let allowed =
                    if robot.is_hand(*l) { cfg.contact_tolerance } else { cfg.touch_tolerance };
                for b in &obj {
                    tests += 1;
                    if let Some(d) =
                        penetration(&a.pose, a.shape.as_ref(), &b.pose, b.shape.as_ref())
                    {
                        let key = (robot.link_name(*l).to_string(), obj_name.to_string());
                        record(&mut findings, key, d, allowed, sample.at);
                    }
                }
            }
            // The robot against itself (`links` is in link order).
            for &(la, lb) in robot.self_pairs() {
                for (_, a) in links.iter().filter(|(l, _)| *l == la) {
                    for (_, b) in links.iter().filter(|(l, _)| *l == lb) {
                        tests += 1;
                        if let Some(d) =
                            penetration(&a.pose, a.shape.as_ref(), &b.pose, b.shape.as_ref())
                        {
                            let key =
                                (robot.link_name(la).to_string(), robot.link_name(lb).to_string());
                            record(&mut findings, key, d, cfg.touch_tolerance, sample.at);
                        }
                    }
                }
            }
            self.report.pair_tests += tests;
        }
        self.frames = frames;
        self.emit(place, findings, true);
    }

    fn emit(&mut self, place: Place, findings: BTreeMap<(String, String), Finding>, with_at: bool) {
        let hand_links: Vec<&str> = (0..self.robot.link_names().len())
            .filter(|&l| self.robot.is_hand(l))
            .map(|l| self.robot.link_name(l))
            .collect();
        let mut list: Vec<_> = findings.into_iter().collect();
        list.sort_by_key(|(_, f)| f.order);
        for ((a, b), f) in list {
            let depth = if f.depth.is_finite() {
                format!("{:.2} mm", f.depth * 1e3)
            } else {
                "an unmeasured depth (parry found no contact)".to_string()
            };
            let allowed = if f.allowed > self.cfg.touch_tolerance {
                format!(", {:.2} mm allowed", f.allowed * 1e3)
            } else {
                String::new()
            };
            let samples =
                if f.count == 1 { "1 sample".to_string() } else { format!("{} samples", f.count) };
            let what = format!("{a} penetrates {b} by {depth}{allowed} (deepest of {samples})");
            let robot = ![CARRIED, RESTING].contains(&a.as_str());
            let hand = hand_links.contains(&a.as_str()) || hand_links.contains(&b.as_str());
            let kind = Kind::Penetration {
                a,
                b,
                depth: f.depth,
                allowed: f.allowed,
                samples: f.count,
                robot,
                hand,
            };
            self.violation(place, with_at.then_some(f.at), kind, what);
        }
    }
}

/// Records a penetration of `depth` of pair `key` where `allowed` is allowed.
fn record(
    findings: &mut BTreeMap<(String, String), Finding>,
    key: (String, String),
    depth: f64,
    allowed: f64,
    at: At,
) {
    if depth <= allowed {
        return;
    }
    let order = findings.len();
    let f = findings.entry(key).or_insert(Finding { order, depth, allowed, at, count: 0 });
    f.count += 1;
    if depth > f.depth {
        f.depth = depth;
        f.at = at;
    }
}

/// Finger widths from `from` to `to` (both included) at most `step` apart.
fn finger_steps(from: f64, to: f64, step: f64) -> Vec<f64> {
    let n = ((to - from).abs() / step).ceil().max(1.0) as usize;
    (0..=n).map(|t| from + (to - from) * t as f64 / n as f64).collect()
}

fn max_abs_diff(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| (x - y).abs()).fold(0.0, f64::max)
}

/// Translation distance (m) and rotation angle (rad) between two poses.
fn pose_error(a: &Isometry3<f64>, b: &Isometry3<f64>) -> (f64, f64) {
    let dt = (a.translation.vector - b.translation.vector).norm();
    let dr = a.rotation.angle_to(&b.rotation);
    (dt, dr)
}
