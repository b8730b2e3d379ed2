//! The regrasp transit check: the arm with its hand open, against the scene, itself and the object resting at the regrasp pose.

use pomnetf_geometry::math::Isometry3;
use pomnetf_geometry::{Object, Pose, Real, Scene};
use pomnetf_kinematics::collision::{CollisionWorkspace, check_q};
use pomnetf_kinematics::{Contact, PathCheck, PathCheckConfig, Robot, check_joint_path};
use std::ops::ControlFlow;

use super::report::arm_failure;
use super::report::contact_record;
use crate::failure::ArmFailure;
use crate::plan::Segment;

/// The hand's opening during the transit between segments `before` and `after`: the wider
/// of the two grasps' openings (each the opening at which the sampler found the hand clear of
/// the object), m.
pub(crate) fn transit_opening(before: &Segment, after: &Segment) -> Real {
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
pub(crate) fn transit_probe_collides(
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
