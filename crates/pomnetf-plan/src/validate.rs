//! The one validator every planner and the benchmark share (SPEC.md §6).
//!
//! - [`check_object_path`]: the object's path densely interpolated (at most 2 mm and 1 degree
//!   apart, by the project's one interpolation [`Pose::interpolate`]) and each pose checked with
//!   the object's collision geometry against the scene, inside the workspace, and the endpoints
//!   within tolerance of the start and goal.
//!   Not every pose needs a distance query: a pose whose clearance exceeds the required one by
//!   `c` certifies the poses after it that no point of the object's collision geometry is
//!   farther than `c` from (translation plus bounding radius times rotation angle), so the
//!   check computes the clearance only where that bound runs out (conservative advancement).
//!   Every sample is still checked; the result is the same as computing each one.
//!
//! - [`check_plan`]: a whole [`Plan`] of a [`Problem`]: its structure (segments joined at
//!   their ends, one regrasp between consecutive segments, grasps of the problem), the object
//!   path as above, each segment's joint path (limits, continuity, the arm and the held object
//!   collision-free, by [`check_joint_path`] with [`Attached`]), the hand following the object
//!   (the tool frame at each waypoint within a tolerance of `world_from_obj * obj_from_grasp`),
//!   and each regrasp's transit (limits, continuity, the arm collision-free with the hand free,
//!   and the arm's links other than the hand clear of the object resting at the regrasp pose).
//!
//! The checks are independent of how a path was found: a plan is successful only if it passes.

use pomnetf_geometry::distance::signed_distance;
use pomnetf_geometry::math::Isometry3;
use pomnetf_geometry::{Object, Pose, PoseMetric, Real, Scene};
use pomnetf_kinematics::collision::{CollisionWorkspace, check_q};
use pomnetf_kinematics::path::{PathFailure, PathFailureKind};
use pomnetf_kinematics::{Attached, Contact, PathCheck, PathCheckConfig, Robot, check_joint_path};
use serde::{Deserialize, Serialize};
use std::ops::ControlFlow;

use crate::plan::{Plan, Problem, Segment, join_segments};

/// Settings of the validator; every default is documented.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields, default)]
pub struct ValidationConfig {
    /// Largest translation (m) between checked poses. Default: 0.002.
    pub max_translation_step: Real,
    /// Largest rotation (rad, geodesic) between checked poses. Default: 1 degree.
    pub max_rotation_step: Real,
    /// Smallest clearance (m) the object must keep from every obstacle. Default: 0 (touching
    /// is a collision: the signed distance must be positive).
    pub min_clearance: Real,
    /// Largest translation (m) between a path's ends and the start and goal. Default: 0.001.
    pub endpoint_translation: Real,
    /// Largest rotation (rad) between a path's ends and the start and goal. Default: 0.01.
    pub endpoint_rotation: Real,
}

impl Default for ValidationConfig {
    fn default() -> ValidationConfig {
        ValidationConfig {
            max_translation_step: 0.002,
            max_rotation_step: 1f64.to_radians(),
            min_clearance: 0.0,
            endpoint_translation: 0.001,
            endpoint_rotation: 0.01,
        }
    }
}

/// Why an object path is invalid.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "kebab-case")]
pub enum ObjectPathFailure {
    /// The path has no poses.
    Empty,
    /// A pose has a non-finite coordinate.
    NonFinite {
        /// Index of the pose in the path.
        index: usize,
    },
    /// The first pose is not the start, or the last not the goal.
    Endpoint {
        /// `true` for the goal end.
        goal: bool,
        /// Translation error, m.
        translation: Real,
        /// Rotation error, rad.
        rotation: Real,
    },
    /// The object leaves the workspace.
    OutsideWorkspace {
        /// Segment index (between `poses[segment]` and `poses[segment + 1]`).
        segment: usize,
        /// The offending interpolated pose.
        pose: Pose,
    },
    /// The object collides (or comes closer than the minimum clearance).
    Collision {
        /// Segment index.
        segment: usize,
        /// The offending interpolated pose.
        pose: Pose,
        /// Its signed clearance, m (negative: penetration).
        clearance: Real,
    },
}

/// A valid object path's measures.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ObjectPathStats {
    /// Metric length (m, angles weighted by the metric) along the path.
    pub length: Real,
    /// Translation length, m.
    pub translation_length: Real,
    /// Total rotation, rad.
    pub rotation_length: Real,
    /// Smallest clearance over the poses whose clearance was computed, m (every other pose
    /// is certified to keep more than the required clearance).
    pub min_clearance: Real,
    /// Poses checked.
    pub checked: usize,
    /// Of those, the poses whose clearance was computed (the others were certified by the
    /// clearance of an earlier one).
    #[serde(default)]
    pub computed: usize,
}

/// The measures of a path's polyline (no collision checks).
pub fn path_lengths(poses: &[Pose], metric: &PoseMetric) -> (Real, Real, Real) {
    poses.windows(2).fold((0.0, 0.0, 0.0), |(l, t, r), w| {
        (
            l + metric.distance(&w[0], &w[1]),
            t + w[0].translation_distance(&w[1]),
            r + w[0].rotation_angle(&w[1]),
        )
    })
}

/// Checks an object path from `start` to `goal` (see the module doc).
pub fn check_object_path(
    scene: &Scene,
    object: &Object,
    poses: &[Pose],
    start: &Pose,
    goal: &Pose,
    metric: &PoseMetric,
    cfg: &ValidationConfig,
) -> Result<ObjectPathStats, ObjectPathFailure> {
    let mut computed = 0;
    check_object_path_counted(scene, object, poses, start, goal, metric, cfg, &mut computed)
}

/// [`check_object_path`], adding to `queries` the clearance queries (signed distances) it made,
/// whether the path passes or not: the work a planner's path search spends on it.
#[allow(clippy::too_many_arguments, reason = "check_object_path's inputs and the counter")]
pub fn check_object_path_counted(
    scene: &Scene,
    object: &Object,
    poses: &[Pose],
    start: &Pose,
    goal: &Pose,
    metric: &PoseMetric,
    cfg: &ValidationConfig,
    queries: &mut usize,
) -> Result<ObjectPathStats, ObjectPathFailure> {
    let (Some(first), Some(last)) = (poses.first(), poses.last()) else {
        return Err(ObjectPathFailure::Empty);
    };
    if let Some(index) = poses.iter().position(|p| !p.is_finite()) {
        return Err(ObjectPathFailure::NonFinite { index });
    }
    for (goal_end, end, want) in [(false, first, start), (true, last, goal)] {
        let (translation, rotation) = (end.translation_distance(want), end.rotation_angle(want));
        if translation > cfg.endpoint_translation || rotation > cfg.endpoint_rotation {
            return Err(ObjectPathFailure::Endpoint { goal: goal_end, translation, rotation });
        }
    }
    let mut min_clearance = Real::INFINITY;
    let (mut checked, mut computed) = (0, 0);
    // No point of the collision geometry is farther than this from the object's origin.
    let radius = {
        let local = object.collision().compute_local_aabb();
        local.mins.coords.abs().sup(&local.maxs.coords.abs()).norm()
    };
    // The last pose whose clearance was computed, and what it had to spare.
    let mut anchor: Option<(Pose, Real)> = None;
    let mut check = |segment: usize, pose: Pose| -> Result<(), ObjectPathFailure> {
        checked += 1;
        if !scene.in_workspace(&pose) {
            return Err(ObjectPathFailure::OutsideWorkspace { segment, pose });
        }
        if let Some((a, spare)) = anchor {
            // The farthest any point of the object moved since `a`, with a safety factor.
            let moved = a.translation_distance(&pose) + radius * a.rotation_angle(&pose);
            if moved < CERTIFY_FRACTION * spare {
                return Ok(());
            }
        }
        computed += 1;
        *queries += 1;
        let clearance = signed_distance(scene, object, &pose.to_isometry());
        min_clearance = min_clearance.min(clearance);
        if clearance <= cfg.min_clearance {
            return Err(ObjectPathFailure::Collision { segment, pose, clearance });
        }
        anchor = Some((pose, clearance - cfg.min_clearance));
        Ok(())
    };
    check(0, *first)?;
    for (segment, w) in poses.windows(2).enumerate() {
        let n = PoseMetric::steps_between(
            &w[0],
            &w[1],
            cfg.max_translation_step,
            cfg.max_rotation_step,
        );
        for k in 1..=n {
            let pose = if k == n { w[1] } else { w[0].interpolate(&w[1], k as Real / n as Real) };
            check(segment, pose)?;
        }
    }
    let (length, translation_length, rotation_length) = path_lengths(poses, metric);
    Ok(ObjectPathStats {
        length,
        translation_length,
        rotation_length,
        min_clearance,
        checked,
        computed,
    })
}

/// The part of a pose's spare clearance that certifies the poses after it (the rest absorbs
/// the distance queries' own tolerance).
const CERTIFY_FRACTION: Real = 0.9;

/// Settings of [`check_plan`]; every default is documented.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct PlanValidationConfig {
    /// The object path check. Default: `ValidationConfig::default()` (2 mm, 1 degree steps;
    /// endpoints within 1 mm and 0.01 rad).
    pub object: ValidationConfig,
    /// The joint path checks of segments and transits. Default: `PathCheckConfig::default()`
    /// (continuity bound 0.5 rad per waypoint, collisions every 0.005 rad).
    pub arm: PathCheckConfig,
    /// Largest distance between the tool frame's origin and where the grasp puts it on the
    /// object path, at every waypoint, m. Default: 0.005.
    pub hand_translation: Real,
    /// Largest rotation between the tool frame and where the grasp puts it, rad.
    /// Default: 0.05 (about 3 degrees).
    pub hand_rotation: Real,
    /// Largest difference between a recorded grasp and the problem's grasp of that index, and
    /// between a transit's ends and the segments' configurations (m, rad). Default: 1e-6.
    pub match_tolerance: Real,
}

impl Default for PlanValidationConfig {
    fn default() -> PlanValidationConfig {
        PlanValidationConfig {
            object: ValidationConfig::default(),
            arm: PathCheckConfig::default(),
            hand_translation: 0.005,
            hand_rotation: 0.05,
            match_tolerance: 1e-6,
        }
    }
}

/// Why a plan is invalid: the first violation [`check_plan`] found.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "kebab-case")]
pub enum PlanFailure {
    /// The plan has no segment.
    NoSegments,
    /// A segment has no waypoint, or not one configuration per object pose.
    SegmentLength {
        /// The segment.
        segment: usize,
        /// Its object poses.
        poses: usize,
        /// Its configurations.
        configurations: usize,
    },
    /// `object_path` is not the segments' object paths joined.
    ObjectPathMismatch,
    /// A segment's grasp is not the problem's grasp of that index.
    GraspMismatch {
        /// The segment.
        segment: usize,
        /// The grasp index it records.
        index: usize,
    },
    /// Not one regrasp between each two consecutive segments.
    RegraspCount {
        /// Segments minus one.
        expected: usize,
        /// Regrasps in the plan.
        got: usize,
    },
    /// A regrasp does not join its segments: wrong segment indices, a pose that is not where
    /// one segment ends and the next starts, or a transit that does not start and end at the
    /// segments' configurations there.
    RegraspMismatch {
        /// The regrasp.
        regrasp: usize,
    },
    /// The object path is invalid.
    ObjectPath {
        /// The first violation.
        failure: ObjectPathFailure,
    },
    /// A segment's joint path is invalid (the arm or the held object).
    Arm {
        /// The segment.
        segment: usize,
        /// The first failing waypoint (for a collision inside a step: the step's end).
        waypoint: usize,
        /// What is wrong.
        failure: ArmFailure,
    },
    /// The hand leaves the object path: the tool frame is too far from
    /// `world_from_obj * obj_from_grasp`.
    HandOffPath {
        /// The segment.
        segment: usize,
        /// The waypoint.
        waypoint: usize,
        /// Distance of the tool frame's origin, m.
        translation: Real,
        /// Rotation angle, rad.
        rotation: Real,
    },
    /// A regrasp pose is not a stable rest on a support of the scene (the object would be let
    /// go of where nothing holds it).
    RegraspNotAtRest {
        /// The regrasp.
        regrasp: usize,
        /// Its pose.
        pose: Pose,
        /// Why it is not a rest, in words.
        reason: String,
    },
    /// A regrasp's transit is invalid.
    Transit {
        /// The regrasp.
        regrasp: usize,
        /// The first failing waypoint of the transit.
        waypoint: usize,
        /// What is wrong.
        failure: ArmFailure,
    },
}

/// What is wrong with a joint path (the serializable form of the kinematics crate's
/// `PathFailureKind`, joints and links by name).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "kebab-case")]
pub enum ArmFailure {
    /// A configuration without one value per chain joint.
    WrongLength {
        /// The robot's number of chain joints.
        expected: usize,
        /// The configuration's length.
        got: usize,
    },
    /// A value is not finite.
    NonFinite {
        /// The joint.
        joint: String,
    },
    /// A value lies outside its joint's limits.
    Limit {
        /// The joint.
        joint: String,
        /// The value, rad or m.
        value: Real,
        /// The lower limit, rad or m.
        lower: Real,
        /// The upper limit, rad or m.
        upper: Real,
    },
    /// A joint moves more than the continuity bound between consecutive waypoints.
    Jump {
        /// The joint.
        joint: String,
        /// Its change, rad or m.
        delta: Real,
        /// The bound, rad or m.
        max: Real,
    },
    /// A collision.
    Collision {
        /// Where along the step from the previous waypoint, in (0, 1] (0 at waypoint 0).
        s: Real,
        /// What touches what.
        contact: ContactRecord,
    },
}

/// Two things in contact, by name.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "kebab-case")]
pub enum ContactRecord {
    /// A link touches an obstacle.
    LinkObstacle {
        /// The link.
        link: String,
        /// The obstacle.
        obstacle: String,
    },
    /// Two links touch.
    SelfCollision {
        /// One link.
        a: String,
        /// The other.
        b: String,
    },
    /// The object (held, or resting at a regrasp pose) touches an obstacle.
    ObjectObstacle {
        /// The obstacle.
        obstacle: String,
    },
    /// The object (held, or resting at a regrasp pose) touches a link other than the hand's.
    ObjectLink {
        /// The link.
        link: String,
    },
}

/// A valid plan's measures.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct PlanValidationStats {
    /// The object path's.
    pub object: ObjectPathStats,
    /// Segment waypoints checked.
    pub arm_waypoints: usize,
    /// Transit waypoints checked.
    pub transit_waypoints: usize,
    /// Largest distance of the tool frame from where the grasp puts it, m.
    pub max_hand_translation: Real,
    /// Largest rotation of the tool frame from where the grasp puts it, rad.
    pub max_hand_rotation: Real,
}

/// Checks `plan` as a solution of `problem` (see the module doc); the first violation, or the
/// plan's measures.
pub fn check_plan(
    problem: &Problem<'_>,
    plan: &Plan,
    cfg: &PlanValidationConfig,
) -> Result<PlanValidationStats, PlanFailure> {
    let (scene, object, robot) = (problem.scene(), problem.object(), problem.robot());
    if plan.segments.is_empty() {
        return Err(PlanFailure::NoSegments);
    }
    for (segment, s) in plan.segments.iter().enumerate() {
        let (poses, configurations) = (s.object_path.len(), s.joint_path.len());
        if poses == 0 || poses != configurations {
            return Err(PlanFailure::SegmentLength { segment, poses, configurations });
        }
        let index = s.grasp.index;
        let matches = problem.grasps().get(index).is_some_and(|g| {
            let want = Pose::from_isometry(&g.obj_from_grasp);
            want.translation_distance(&s.grasp.obj_from_grasp) <= cfg.match_tolerance
                && want.rotation_angle(&s.grasp.obj_from_grasp) <= cfg.match_tolerance
        });
        if !matches {
            return Err(PlanFailure::GraspMismatch { segment, index });
        }
    }
    let joined = join_segments(&plan.segments);
    let same_pose = |a: &Pose, b: &Pose| {
        a.translation_distance(b) <= cfg.match_tolerance
            && a.rotation_angle(b) <= cfg.match_tolerance
    };
    if joined.len() != plan.object_path.len()
        || joined.iter().zip(&plan.object_path).any(|(a, b)| !same_pose(a, b))
    {
        return Err(PlanFailure::ObjectPathMismatch);
    }
    let expected = plan.segments.len() - 1;
    if plan.regrasps.len() != expected {
        return Err(PlanFailure::RegraspCount { expected, got: plan.regrasps.len() });
    }
    let same_q = |a: &[Real], b: &[Real]| {
        a.len() == b.len() && a.iter().zip(b).all(|(x, y)| (x - y).abs() <= cfg.match_tolerance)
    };
    for (regrasp, r) in plan.regrasps.iter().enumerate() {
        let (before, after) = (&plan.segments[regrasp], &plan.segments[regrasp + 1]);
        let (end_pose, start_pose) = (before.object_path.last(), after.object_path.first());
        let ok = r.before == regrasp
            && r.after == regrasp + 1
            && end_pose.is_some_and(|p| same_pose(p, &r.pose))
            && start_pose.is_some_and(|p| same_pose(p, &r.pose))
            && r.transit.len() >= 2
            && same_q(&r.transit[0], before.joint_path.last().expect("checked non-empty"))
            && same_q(r.transit.last().expect("checked"), &after.joint_path[0]);
        if !ok {
            return Err(PlanFailure::RegraspMismatch { regrasp });
        }
    }
    let object_stats = check_object_path(
        scene,
        object,
        &plan.object_path,
        problem.start(),
        problem.goal(),
        &PoseMetric::default(),
        &cfg.object,
    )
    .map_err(|failure| PlanFailure::ObjectPath { failure })?;
    let (mut max_hand_translation, mut max_hand_rotation): (Real, Real) = (0.0, 0.0);
    let mut arm_waypoints = 0;
    for (segment, s) in plan.segments.iter().enumerate() {
        let (translation, rotation) = check_segment(problem, segment, s, cfg)?;
        max_hand_translation = max_hand_translation.max(translation);
        max_hand_rotation = max_hand_rotation.max(rotation);
        arm_waypoints += s.joint_path.len();
    }
    let rests = crate::rest::problem_rests(problem);
    for (regrasp, r) in plan.regrasps.iter().enumerate() {
        if let Err(reason) = crate::rest::check_rest(problem, rests.as_deref(), &r.pose) {
            return Err(PlanFailure::RegraspNotAtRest { regrasp, pose: r.pose, reason });
        }
    }
    let mut transit_waypoints = 0;
    for (regrasp, r) in plan.regrasps.iter().enumerate() {
        let opening = transit_opening(&plan.segments[regrasp], &plan.segments[regrasp + 1]);
        let open_hand = robot.with_opening(opening);
        check_transit(&open_hand, scene, object, &r.pose, &r.transit, &cfg.arm)
            .map_err(|(waypoint, failure)| PlanFailure::Transit { regrasp, waypoint, failure })?;
        transit_waypoints += r.transit.len();
    }
    Ok(PlanValidationStats {
        object: object_stats,
        arm_waypoints,
        transit_waypoints,
        max_hand_translation,
        max_hand_rotation,
    })
}

/// Checks segment number `index` of a plan alone: as many configurations as object poses, its
/// joint path with the object attached by its grasp ([`check_joint_path`]: limits,
/// continuity, arm and held object collision-free), and the hand following the object (the
/// tool frame within `hand_translation` and `hand_rotation` of `world_from_obj *
/// obj_from_grasp` at every waypoint). Returns the largest hand deviation (m, rad). The object
/// path itself and the grasp's origin are checked by [`check_plan`].
pub fn check_segment(
    problem: &Problem<'_>,
    index: usize,
    segment: &Segment,
    cfg: &PlanValidationConfig,
) -> Result<(Real, Real), PlanFailure> {
    let (scene, object, robot) = (problem.scene(), problem.object(), problem.robot());
    let (poses, configurations) = (segment.object_path.len(), segment.joint_path.len());
    if poses == 0 || poses != configurations {
        return Err(PlanFailure::SegmentLength { segment: index, poses, configurations });
    }
    let obj_from_grasp = segment.grasp.obj_from_grasp.to_isometry();
    let attached = Attached { object, tool_from_obj: obj_from_grasp.inverse() };
    // The fingers closed on the object: at the grasp's width.
    let holding = robot.with_opening(segment.grasp.width);
    if let PathCheck::Invalid(f) =
        check_joint_path(&holding, scene, &segment.joint_path, Some(&attached), &cfg.arm)
    {
        let (waypoint, failure) = arm_failure(robot, scene, &f);
        return Err(PlanFailure::Arm { segment: index, waypoint, failure });
    }
    let mut frames = vec![Isometry3::identity(); robot.n_frames()];
    let (mut max_translation, mut max_rotation): (Real, Real) = (0.0, 0.0);
    for (waypoint, (pose, q)) in segment.object_path.iter().zip(&segment.joint_path).enumerate() {
        pomnetf_kinematics::fk_into(robot, q, &mut frames);
        let world_from_tool = scene.world_from_base * frames[robot.tool()];
        let want = pose.to_isometry() * obj_from_grasp;
        let translation = (world_from_tool.translation.vector - want.translation.vector).norm();
        let rotation = world_from_tool.rotation.angle_to(&want.rotation);
        max_translation = max_translation.max(translation);
        max_rotation = max_rotation.max(rotation);
        if translation > cfg.hand_translation || rotation > cfg.hand_rotation {
            return Err(PlanFailure::HandOffPath {
                segment: index,
                waypoint,
                translation,
                rotation,
            });
        }
    }
    Ok((max_translation, max_rotation))
}

/// The hand's opening during the transit between segments `before` and `after`: the wider
/// of the two grasps' openings (each the opening at which the sampler found the hand clear of
/// the object), m.
pub fn transit_opening(before: &Segment, after: &Segment) -> Real {
    before.grasp.opening.max(after.grasp.opening)
}

/// Checks a transit: the arm with the hand free along `path` (limits, continuity, collisions
/// with the scene and itself, by [`check_joint_path`]), then the arm's links other than the
/// hand against the object resting at `rest` at every configuration checked (the hand's
/// own links touch the object at both ends and are not checked against it).
pub fn check_transit(
    robot: &Robot,
    scene: &Scene,
    object: &Object,
    rest: &Pose,
    path: &[Vec<Real>],
    cfg: &PathCheckConfig,
) -> Result<(), (usize, ArmFailure)> {
    if let PathCheck::Invalid(f) = check_joint_path(robot, scene, path, None, cfg) {
        return Err(arm_failure(robot, scene, &f));
    }
    let mut resting = RestingObject::new(robot, scene, object, rest, cfg);
    // The open hand passes within millimetres of the object it lets go of and takes again,
    // and of the support under it: that pass is checked at a finer resolution than the arm's,
    // the hand against the scene too (a graze of a finger between two configurations 0.005
    // rad apart was found by a denser check, and of the hand on the block an object rested on).
    let fine = cfg.resolution / RESTING_REFINE;
    let failed = checked_configurations(path, fine, |index, s, q| match resting.contact(q) {
        Some(contact) => ControlFlow::Break((index, s, contact)),
        None => ControlFlow::Continue(()),
    });
    match failed {
        ControlFlow::Break((index, s, contact)) => {
            let contact = contact_record(robot, scene, &contact);
            Err((index, ArmFailure::Collision { s, contact }))
        }
        ControlFlow::Continue(()) => Ok(()),
    }
}

/// How much finer than the arm's resolution [`check_transit`] checks the links against the
/// resting object and the hand against the scene.
const RESTING_REFINE: Real = 4.0;

/// A quick rejection before [`check_transit`]: every `stride`-th of the configurations
/// [`check_transit`] checks (the same ones, by [`checked_configurations`]), each checked for
/// each of its passes (the arm against the scene and itself at the arm's resolution, then
/// every link against the object resting at `rest` at its finer one). True when one collides,
/// and then
/// [`check_transit`] fails on the same path; false says nothing. A transit that collides far
/// from its start is found after a `stride`-th of the checks, where [`check_transit`] checks
/// every configuration before it, and all of them once more for the resting object.
pub fn transit_probe_collides(
    robot: &Robot,
    scene: &Scene,
    object: &Object,
    rest: &Pose,
    path: &[Vec<Real>],
    cfg: &PathCheckConfig,
    stride: usize,
) -> bool {
    // Malformed waypoints are check_transit's to report.
    if path.iter().any(|w| w.len() != robot.dof() || w.iter().any(|v| !v.is_finite())) {
        return false;
    }
    let stride = stride.max(1);
    let mut resting = RestingObject::new(robot, scene, object, rest, cfg);
    let mut ws = CollisionWorkspace::new(robot);
    // Each pass on its own configurations (the resting object's are finer): the first
    // waypoint always, then every stride-th interpolated configuration.
    let probe = |resolution: Real, collides: &mut dyn FnMut(&[Real]) -> bool| {
        let mut counter = 0usize;
        checked_configurations(path, resolution, |index, _, q| {
            let probed = index == 0 || {
                counter += 1;
                counter.is_multiple_of(stride)
            };
            if probed && collides(q) { ControlFlow::Break(()) } else { ControlFlow::Continue(()) }
        })
        .is_break()
    };
    probe(cfg.resolution, &mut |q| {
        check_q(robot, scene, q, None, &cfg.collision, &mut ws).is_some()
    }) || probe(cfg.resolution / RESTING_REFINE, &mut |q| resting.contact(q).is_some())
}

/// Calls `visit(waypoint index, s, q)` for every configuration the transit checks look at
/// along `path`, in order, until it breaks: the first waypoint (s = 0), then each segment
/// interpolated at `resolution` of its largest joint change (s in (0, 1], ending on the
/// waypoint), as [`check_joint_path`] interpolates.
fn checked_configurations<B>(
    path: &[Vec<Real>],
    resolution: Real,
    mut visit: impl FnMut(usize, Real, &[Real]) -> ControlFlow<B>,
) -> ControlFlow<B> {
    let Some(first) = path.first() else { return ControlFlow::Continue(()) };
    visit(0, 0.0, first)?;
    let mut q = first.clone();
    for (index, pair) in path.windows(2).enumerate() {
        let (prev, waypoint) = (&pair[0], &pair[1]);
        let largest = waypoint.iter().zip(prev).map(|(a, b)| (a - b).abs()).fold(0.0, Real::max);
        let steps = ((largest / resolution).ceil() as usize).max(1);
        for step in 1..=steps {
            let s = step as Real / steps as Real;
            for (v, (a, b)) in q.iter_mut().zip(prev.iter().zip(waypoint)) {
                *v = a + (b - a) * s;
            }
            visit(index + 1, s, &q)?;
        }
    }
    ControlFlow::Continue(())
}

/// The check of every link of the arm, the hand and its fingers included, against an object
/// resting at a pose, configuration by configuration (the hand is open: the robot given is
/// the one with its fingers at the transit's opening).
struct RestingObject<'a> {
    robot: &'a Robot,
    scene: &'a Scene,
    tool_body: pomnetf_kinematics::ToolBody,
    world_from_base: Isometry3<Real>,
    object: &'a Object,
    world_from_obj: Isometry3<Real>,
    margin: Real,
    frames: Vec<Isometry3<Real>>,
}

impl<'a> RestingObject<'a> {
    fn new(
        robot: &'a Robot,
        scene: &'a Scene,
        object: &'a Object,
        rest: &Pose,
        cfg: &PathCheckConfig,
    ) -> RestingObject<'a> {
        RestingObject {
            robot,
            scene,
            tool_body: pomnetf_kinematics::ToolBody::new(robot),
            world_from_base: scene.world_from_base,
            object,
            world_from_obj: rest.to_isometry(),
            margin: cfg.collision.margin,
            frames: vec![Isometry3::identity(); robot.n_frames()],
        }
    }

    /// The first contact at `q`, if any: of a link with the resting object, then of the
    /// hand's rigid body (reported as the tool frame's link) with the scene.
    fn contact(&mut self, q: &[Real]) -> Option<Contact> {
        pomnetf_kinematics::fk_into(self.robot, q, &mut self.frames);
        let with_object = pomnetf_kinematics::collision::object_contact(
            self.robot,
            &self.world_from_base,
            &self.frames,
            self.object,
            &self.world_from_obj,
            self.margin,
        );
        if let Some(link) = with_object {
            return Some(Contact::AttachedLink { link });
        }
        let tool = self.robot.tool();
        self.tool_body
            .hits_scene(self.scene, &self.frames[tool], self.margin)
            .map(|obstacle| Contact::LinkObstacle { link: tool, obstacle })
    }
}

/// The serializable form of a joint path failure: its waypoint and what is wrong.
pub fn arm_failure(robot: &Robot, scene: &Scene, f: &PathFailure) -> (usize, ArmFailure) {
    let joint =
        |j: usize| robot.joints().get(j).map_or_else(|| format!("#{j}"), |j| j.name.clone());
    let failure = match &f.kind {
        PathFailureKind::WrongLength { expected, got } => {
            ArmFailure::WrongLength { expected: *expected, got: *got }
        }
        PathFailureKind::NotFinite { joint: j } => ArmFailure::NonFinite { joint: joint(*j) },
        PathFailureKind::Limit { joint: j, value, lower, upper } => {
            ArmFailure::Limit { joint: joint(*j), value: *value, lower: *lower, upper: *upper }
        }
        PathFailureKind::Jump { joint: j, delta, max } => {
            ArmFailure::Jump { joint: joint(*j), delta: *delta, max: *max }
        }
        PathFailureKind::Collision { s, contact } => {
            ArmFailure::Collision { s: *s, contact: contact_record(robot, scene, contact) }
        }
    };
    (f.index, failure)
}

/// A contact by names.
pub fn contact_record(robot: &Robot, scene: &Scene, contact: &Contact) -> ContactRecord {
    let link = |k: usize| robot.frames().get(k).map_or_else(|| format!("#{k}"), |f| f.name.clone());
    let obstacle =
        |o: usize| scene.obstacles().get(o).map_or_else(|| format!("#{o}"), |o| o.name.clone());
    match *contact {
        Contact::LinkObstacle { link: l, obstacle: o } => {
            ContactRecord::LinkObstacle { link: link(l), obstacle: obstacle(o) }
        }
        Contact::SelfCollision { a, b } => ContactRecord::SelfCollision { a: link(a), b: link(b) },
        Contact::AttachedObstacle { obstacle: o } => {
            ContactRecord::ObjectObstacle { obstacle: obstacle(o) }
        }
        Contact::AttachedLink { link: l } => ContactRecord::ObjectLink { link: link(l) },
    }
}

#[cfg(test)]
mod tests;
