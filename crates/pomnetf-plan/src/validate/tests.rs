use pomnetf_geometry::distance::signed_distance;
use pomnetf_geometry::{Object, Scene};

use super::*;
use crate::failure::ArmFailure;
use crate::failure::ContactRecord;
use crate::failure::ObjectPathFailure;
use crate::failure::PlanFailure;
use crate::problem::Problem;
use crate::stats::ObjectPathStats;
use crate::stats::PlanValidationStats;

fn fixture() -> (Scene, Object, PoseMetric) {
    (
        Scene::builtin("tabletop").unwrap(),
        Object::builtin("004_sugar_box").unwrap(),
        PoseMetric::default(),
    )
}

fn check(poses: &[Pose]) -> Result<ObjectPathStats, ObjectPathFailure> {
    let (scene, object, metric) = fixture();
    let (start, goal) = (poses[0], *poses.last().unwrap());
    check_object_path(&scene, &object, poses, &start, &goal, &metric, &ValidationConfig::default())
}

// Either side of the center block (x 0.4..0.6, y -0.1..0.1, z 0..0.3), upright, off the table.
const LEFT: Pose = Pose { x: 0.5, y: -0.2, z: 0.15, roll: 0.0, pitch: 0.0, yaw: 0.0 };
const RIGHT: Pose = Pose { x: 0.5, y: 0.2, z: 0.15, roll: 0.0, pitch: 0.0, yaw: 0.0 };
const ABOVE_LEFT: Pose = Pose { x: 0.5, y: -0.2, z: 0.42, roll: 0.0, pitch: 0.0, yaw: 0.0 };
const ABOVE_RIGHT: Pose = Pose { x: 0.5, y: 0.2, z: 0.42, roll: 0.0, pitch: 0.0, yaw: 0.0 };

#[test]
fn a_path_through_an_obstacle_between_valid_samples_is_rejected() {
    let (scene, object, _) = fixture();
    for p in [LEFT, RIGHT] {
        assert!(signed_distance(&scene, &object, &p.to_isometry()) > 0.0, "{p:?} is free");
    }
    match check(&[LEFT, RIGHT]) {
        Err(ObjectPathFailure::Collision { segment: 0, clearance, pose }) => {
            assert!(clearance <= 0.0);
            assert!(pose.y > -0.2 && pose.y < 0.0, "first collision on the way in: {pose:?}");
        }
        other => panic!("expected a collision, got {other:?}"),
    }
    // Over the block: valid, and measured.
    let stats = check(&[LEFT, ABOVE_LEFT, ABOVE_RIGHT, RIGHT]).unwrap();
    assert!((stats.translation_length - (0.27 + 0.4 + 0.27)).abs() < 1e-9);
    assert!(stats.min_clearance > 0.0);
    assert!(stats.checked >= 470, "2 mm steps over 0.94 m: {}", stats.checked);
}

#[test]
fn a_fast_rotation_is_checked_densely() {
    // A half turn in place between two valid poses is 180 checks at 1 degree.
    let turned = Pose { yaw: std::f64::consts::PI, ..ABOVE_LEFT };
    let stats = check(&[ABOVE_LEFT, turned]).unwrap();
    assert_eq!(stats.checked, 181);
    assert!((stats.rotation_length - std::f64::consts::PI).abs() < 1e-9);
}

#[test]
fn endpoints_empty_paths_nan_and_the_workspace_are_checked() {
    let (scene, object, metric) = fixture();
    let cfg = ValidationConfig::default();
    let missed = Pose { x: RIGHT.x + 0.01, ..RIGHT };
    let err = check_object_path(&scene, &object, &[LEFT, missed], &LEFT, &RIGHT, &metric, &cfg);
    assert!(matches!(err, Err(ObjectPathFailure::Endpoint { goal: true, .. })), "{err:?}");
    let err = check_object_path(&scene, &object, &[], &LEFT, &RIGHT, &metric, &cfg);
    assert_eq!(err, Err(ObjectPathFailure::Empty));
    let nan = Pose { z: f64::NAN, ..ABOVE_LEFT };
    let err = check(&[ABOVE_LEFT, nan, ABOVE_RIGHT]);
    assert_eq!(err, Err(ObjectPathFailure::NonFinite { index: 1 }));
    let outside = Pose { z: 0.6, ..ABOVE_LEFT };
    let err = check(&[ABOVE_LEFT, outside, ABOVE_RIGHT]);
    assert!(matches!(err, Err(ObjectPathFailure::OutsideWorkspace { segment: 0, .. })), "{err:?}");
}

mod plans {
    use pomnetf_geometry::ConstantSpeedField;
    use pomnetf_kinematics::grasp::{GraspConfig, Gripper, sample_grasps_seeded};
    use pomnetf_kinematics::{Grasp, Robot};

    use super::*;
    use crate::field_planner::{FieldPlanner, FieldPlannerConfig};
    use crate::problem::Planner;

    struct Fixture {
        scene: Scene,
        object: Object,
        robot: Robot,
        grasps: Vec<Grasp>,
    }

    fn fixture() -> Fixture {
        let object = Object::builtin("004_sugar_box").unwrap();
        let grasps = sample_grasps_seeded(&object, &Gripper::panda(), &GraspConfig::default(), 0);
        Fixture {
            scene: Scene::builtin("tabletop").unwrap(),
            object,
            robot: Robot::panda(),
            grasps,
        }
    }

    const START: Pose = Pose { x: 0.35, y: 0.18, z: 0.1, roll: 0.0, pitch: 0.0, yaw: 0.0 };
    const GOAL: Pose = Pose { x: 0.65, y: 0.18, z: 0.1, roll: 0.0, pitch: 0.0, yaw: 1.0 };

    /// A valid unsmoothed one-segment plan of START to GOAL, and its problem.
    fn valid_plan(f: &Fixture) -> (Problem<'_>, Plan) {
        let problem = Problem::new(&f.scene, &f.object, &f.robot, &f.grasps, START, GOAL).unwrap();
        let field = ConstantSpeedField { metric: PoseMetric::default(), speed: 1.0 };
        let cfg = FieldPlannerConfig { smoothing: false, ..FieldPlannerConfig::default() };
        let planner = FieldPlanner::new("constant", field, cfg).unwrap();
        let plan = planner.plan(&problem).unwrap().plan().expect("solved").clone();
        (problem, plan)
    }

    #[track_caller]
    fn check(problem: &Problem<'_>, plan: &Plan) -> Result<PlanValidationStats, PlanFailure> {
        check_plan(problem, plan, &PlanValidationConfig::default())
    }

    /// The independent oracle's violations of `plan` with our Panda.
    fn oracle(f: &Fixture, plan: &Plan) -> Vec<pomnetf_oracle::Violation> {
        let json = serde_json::to_string(plan).unwrap();
        let robot = pomnetf_oracle::panda::ours();
        let cfg = pomnetf_oracle::OracleConfig::default();
        pomnetf_oracle::check_plan(&json, &robot, &f.scene, &f.object, &cfg)
    }

    #[test]
    fn a_valid_plan_passes_and_is_measured() {
        let f = fixture();
        let (problem, plan) = valid_plan(&f);
        let stats = check(&problem, &plan).unwrap();
        let json = serde_json::to_string(&plan).unwrap();
        let cfg = pomnetf_oracle::OracleConfig::default();
        pomnetf_oracle::panda::check_solved("the valid plan", &json, &f.scene, &f.object, &cfg);
        assert_eq!(stats.arm_waypoints, plan.segments[0].joint_path.len());
        assert!(stats.max_hand_translation <= 0.001 + 1e-9, "IK's tolerance");
        assert!((stats.object.translation_length - 0.3).abs() < 1e-9);
    }

    #[test]
    fn an_arm_path_with_a_joint_jump_is_rejected() {
        let f = fixture();
        let (problem, mut plan) = valid_plan(&f);
        let k = plan.segments[0].joint_path.len() / 2;
        plan.segments[0].joint_path[k][3] += 0.8;
        let found = oracle(&f, &plan);
        assert!(found.iter().any(|v| v.what.contains("the hand holds the object")), "{found:?}");
        match check(&problem, &plan) {
            Err(PlanFailure::Arm {
                segment: 0,
                waypoint,
                failure: ArmFailure::Jump { joint, .. },
            }) => {
                assert_eq!((waypoint, joint.as_str()), (k, "panda_joint4"));
            }
            other => panic!("expected a jump, got {other:?}"),
        }
    }

    #[test]
    fn a_path_whose_end_misses_the_goal_is_rejected() {
        let f = fixture();
        let (problem, mut plan) = valid_plan(&f);
        let missed = Pose { x: GOAL.x - 0.01, ..GOAL };
        *plan.segments[0].object_path.last_mut().unwrap() = missed;
        *plan.object_path.last_mut().unwrap() = missed;
        let found = oracle(&f, &plan);
        assert!(found.iter().any(|v| v.what.contains("from the goal")), "{found:?}");
        match check(&problem, &plan) {
            Err(PlanFailure::ObjectPath {
                failure: ObjectPathFailure::Endpoint { goal: true, translation, .. },
            }) => assert!((translation - 0.01).abs() < 1e-9),
            other => panic!("expected a missed goal, got {other:?}"),
        }
        // Dropping the last waypoint altogether misses it too.
        let (_, mut plan) = valid_plan(&f);
        plan.segments[0].object_path.pop();
        plan.segments[0].joint_path.pop();
        plan.object_path.pop();
        assert!(matches!(
            check(&problem, &plan),
            Err(PlanFailure::ObjectPath {
                failure: ObjectPathFailure::Endpoint { goal: true, .. }
            })
        ));
    }

    #[test]
    fn a_hand_that_leaves_the_object_path_is_rejected() {
        let f = fixture();
        let (problem, mut plan) = valid_plan(&f);
        let k = plan.segments[0].object_path.len() / 2;
        plan.segments[0].object_path[k].y += 0.008;
        plan.object_path[k].y += 0.008;
        let found = oracle(&f, &plan);
        assert!(found.iter().any(|v| v.what.contains("the hand holds the object")), "{found:?}");
        match check(&problem, &plan) {
            Err(PlanFailure::HandOffPath { segment: 0, waypoint, translation, .. }) => {
                assert_eq!(waypoint, k);
                assert!(translation > 0.005 && translation < 0.011, "{translation}");
            }
            other => panic!("expected the hand off the path, got {other:?}"),
        }
    }

    #[test]
    fn broken_structure_is_rejected() {
        let f = fixture();
        let (problem, plan) = valid_plan(&f);
        let mut p = plan.clone();
        p.segments.clear();
        assert_eq!(check(&problem, &p), Err(PlanFailure::NoSegments));
        let mut p = plan.clone();
        p.segments[0].joint_path.pop();
        assert!(matches!(check(&problem, &p), Err(PlanFailure::SegmentLength { segment: 0, .. })));
        let mut p = plan.clone();
        p.segments[0].grasp.index += 1;
        assert!(matches!(check(&problem, &p), Err(PlanFailure::GraspMismatch { segment: 0, .. })));
        let mut p = plan.clone();
        p.object_path.remove(3);
        assert_eq!(check(&problem, &p), Err(PlanFailure::ObjectPathMismatch));
        // Two segments need a regrasp between them.
        let mut p = plan.clone();
        let mut second = p.segments[0].clone();
        let k = second.object_path.len() / 2;
        second.object_path.drain(..k);
        second.joint_path.drain(..k);
        p.segments[0].object_path.truncate(k + 1);
        p.segments[0].joint_path.truncate(k + 1);
        p.segments.push(second);
        assert_eq!(check(&problem, &p), Err(PlanFailure::RegraspCount { expected: 1, got: 0 }));
        let q = p.segments[0].joint_path[k].clone();
        let pose = p.segments[0].object_path[k];
        p.regrasps.push(crate::plan::Regrasp {
            pose,
            before: 0,
            after: 1,
            transit: vec![q.clone(), q],
            opening: p.segments[0].grasp.opening,
        });
        // Structurally sound, but the object would be let go of in mid-air there: refused
        // (the OManip tests plan regrasps that set the object down on the table).
        match check(&problem, &p) {
            Err(PlanFailure::RegraspNotAtRest { regrasp: 0, reason, .. }) => {
                assert!(!reason.is_empty());
            }
            other => panic!("expected a regrasp in the air refused, got {other:?}"),
        }
        p.regrasps[0].pose.z += 0.01;
        assert_eq!(check(&problem, &p), Err(PlanFailure::RegraspMismatch { regrasp: 0 }));
    }

    #[test]
    fn a_transit_through_the_resting_object_is_rejected() {
        // The arm's links other than the hand must clear the object left at the regrasp pose:
        // the object placed on the forearm of a free configuration is a collision.
        let f = fixture();
        let q = f.robot.home();
        let frames = pomnetf_kinematics::fk::fk(&f.robot, &q);
        let link = f.robot.frame_index("panda_link4").unwrap();
        let on_link = Pose::from_isometry(&(f.scene.world_from_base * frames[link]));
        let path = vec![q.clone(), q.clone()];
        let cfg = PathCheckConfig::default();
        assert!(
            check_transit(&f.robot, &f.scene, &f.object, &Pose { z: 2.0, ..on_link }, &path, &cfg)
                .is_ok()
        );
        match check_transit(&f.robot, &f.scene, &f.object, &on_link, &path, &cfg) {
            Err((0, ArmFailure::Collision { contact: ContactRecord::ObjectLink { .. }, .. })) => {}
            other => panic!("expected the object against a link, got {other:?}"),
        }
        // The hand itself is checked too: a ball left between the open fingers is clear, one in
        // the palm is not (the hand was not checked against the resting object before).
        let open = f.robot.with_opening(0.08);
        let ball = Object::builtin("058_golf_ball").unwrap();
        let palm = frames[f.robot.frame_index("panda_hand").unwrap()]
            * pomnetf_geometry::math::Isometry3::translation(0.0, 0.0, 0.06);
        let in_palm = Pose::from_isometry(&(f.scene.world_from_base * palm));
        let between_fingers =
            Pose::from_isometry(&(f.scene.world_from_base * frames[f.robot.tool()]));
        check_transit(&open, &f.scene, &ball, &between_fingers, &path, &cfg)
            .expect("a small ball between the open fingers touches nothing");
        match check_transit(&open, &f.scene, &ball, &in_palm, &path, &cfg) {
            Err((0, ArmFailure::Collision { contact: ContactRecord::ObjectLink { link }, .. })) => {
                assert!(link.starts_with("panda_hand") || link.contains("finger"), "{link}");
            }
            other => panic!("expected the object against the hand, got {other:?}"),
        }
    }
}

/// Every sample of the path (as `check_object_path` takes them) checked by a distance query:
/// the first that collides, or `None`.
fn first_collision_by_brute_force(
    scene: &Scene,
    object: &Object,
    poses: &[Pose],
    cfg: &ValidationConfig,
) -> Option<Pose> {
    let mut samples = vec![poses[0]];
    for w in poses.windows(2) {
        let n = PoseMetric::steps_between(
            &w[0],
            &w[1],
            cfg.max_translation_step,
            cfg.max_rotation_step,
        );
        for k in 1..=n {
            samples.push(if k == n {
                w[1]
            } else {
                w[0].interpolate(&w[1], k as Real / n as Real)
            });
        }
    }
    samples.into_iter().find(|p| {
        scene.in_workspace(p)
            && signed_distance(scene, object, &p.to_isometry()) <= cfg.min_clearance
    })
}

#[test]
fn certified_poses_agree_with_a_distance_query_at_every_sample() {
    use rand::{Rng, SeedableRng};
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(17);
    let metric = PoseMetric::default();
    let (mut valid, mut invalid, mut saved) = (0, 0, 0);
    for scene_name in ["tabletop", "cabinet"] {
        let scene = Scene::builtin(scene_name).unwrap();
        for object_name in ["025_mug", "004_sugar_box"] {
            let object = Object::builtin(object_name).unwrap();
            for clearance in [0.0, 0.01] {
                let cfg =
                    ValidationConfig { min_clearance: clearance, ..ValidationConfig::default() };
                let mut draw = || {
                    let p = pomnetf_geometry::sample::uniform_pose(&scene.workspace, &mut rng);
                    // Short, rotating paths, often grazing obstacles.
                    (p, rng.random_range(0.02..0.25))
                };
                for _ in 0..40 {
                    let ((a, len), (b, _)) = (draw(), draw());
                    let dir = (b.position() - a.position()).normalize() * len;
                    let b = Pose { x: a.x + dir.x, y: a.y + dir.y, z: a.z + dir.z, ..b };
                    if !scene.in_workspace(&b) {
                        continue;
                    }
                    let fast = check_object_path(&scene, &object, &[a, b], &a, &b, &metric, &cfg);
                    let brute = first_collision_by_brute_force(&scene, &object, &[a, b], &cfg);
                    match (&fast, brute) {
                        (Ok(stats), None) => {
                            valid += 1;
                            saved += stats.checked - stats.computed;
                        }
                        (Err(ObjectPathFailure::Collision { pose, .. }), Some(first)) => {
                            invalid += 1;
                            assert!(metric.distance(pose, &first) < 1e-12, "{pose:?} vs {first:?}");
                        }
                        (Err(ObjectPathFailure::OutsideWorkspace { .. }), _) => {}
                        (fast, brute) => panic!("fast {fast:?}, brute force {brute:?}"),
                    }
                }
            }
        }
    }
    assert!(valid > 20 && invalid > 20, "{valid} valid, {invalid} invalid paths");
    assert!(saved > 0, "certification saved no distance query");
}
