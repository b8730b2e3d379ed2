use super::*;
use pomnetf_geometry::{ConstantSpeedField, PoseMetric};
use pomnetf_kinematics::grasp::{GraspConfig, Gripper, sample_grasps_seeded};

use crate::failure::FailureReason;
use crate::field_planner::{FieldPlanner, FieldPlannerConfig};
use crate::plan::Plan;
use crate::problem::Planner;

fn fixture() -> (Scene, Object, Robot, Vec<Grasp>) {
    let object = Object::builtin("004_sugar_box").unwrap();
    let grasps = sample_grasps_seeded(&object, &Gripper::panda(), &GraspConfig::default(), 0);
    (Scene::builtin("tabletop").unwrap(), object, Robot::panda(), grasps)
}

const FREE: Pose = Pose { x: 0.35, y: 0.18, z: 0.1, roll: 0.0, pitch: 0.0, yaw: 0.0 };

/// The error of a problem from `start` to `goal`, as text.
#[track_caller]
fn check_refused(start: Pose, goal: Pose, want: &[&str]) {
    let (scene, object, robot, grasps) = fixture();
    let err = Problem::new(&scene, &object, &robot, &grasps, start, goal).unwrap_err();
    let text = err.to_string();
    for w in want {
        assert!(text.contains(w), "`{text}` should contain `{w}`");
    }
}

#[test]
fn broken_ends_are_errors_naming_the_pose_and_why() {
    let in_block = Pose { x: 0.5, y: 0.0, z: 0.15, ..FREE };
    check_refused(in_block, FREE, &["the start pose", "collides", "clearance -"]);
    let under_table = Pose { z: 0.01, ..FREE };
    check_refused(FREE, under_table, &["the goal pose", "collides"]);
    let outside = Pose { x: 0.9, ..FREE };
    check_refused(FREE, outside, &["the goal pose", "outside the workspace", "tabletop"]);
    let nan = Pose { pitch: f64::NAN, ..FREE };
    check_refused(nan, FREE, &["the start pose", "`pitch` is NaN"]);
    let inf = Pose { y: f64::INFINITY, ..FREE };
    check_refused(FREE, inf, &["the goal pose", "`y` is inf"]);
    let (scene, object, robot, grasps) = fixture();
    let problem = Problem::new(&scene, &object, &robot, &grasps, FREE, FREE).unwrap();
    let err = problem.with_limits(Limits { time_s: 0.0 }).unwrap_err();
    assert!(err.to_string().contains("limits.time_s"), "{err}");
}

#[test]
fn angles_are_wrapped_and_reachability_is_consulted() {
    let (scene, object, robot, grasps) = fixture();
    let turned = Pose { yaw: 3.0 * std::f64::consts::PI, ..FREE };
    let problem = Problem::new(&scene, &object, &robot, &grasps, FREE, turned).unwrap();
    assert!((problem.goal().yaw - std::f64::consts::PI).abs() < 1e-12);
    assert_eq!(problem.unreachable_end(), None);
    struct Nowhere;
    impl Reachability for Nowhere {
        fn identity(&self) -> String {
            "nowhere".into()
        }

        fn reachability_batch(&self, poses: &[Pose], out: &mut [Real]) {
            assert_eq!(poses.len(), out.len());
            out.fill(0.0);
        }
    }
    let problem = problem.with_reachability(&Nowhere);
    assert_eq!(
        problem.unreachable_end(),
        Some(FailureReason::Unreachable { end: End::Start, reachability: 0.0 })
    );
}

#[test]
fn a_plan_round_trips_through_json() {
    let (scene, object, robot, grasps) = fixture();
    let goal = Pose { x: 0.65, yaw: 1.0, ..FREE };
    let problem = Problem::new(&scene, &object, &robot, &grasps, FREE, goal).unwrap();
    let field = ConstantSpeedField { metric: PoseMetric::default(), speed: 1.0 };
    let planner = FieldPlanner::new("constant", field, FieldPlannerConfig::default()).unwrap();
    let outcome = planner.plan(&problem).unwrap();
    let plan = outcome.plan().expect("solved");
    let text = serde_json::to_string(plan).unwrap();
    let back: Plan = serde_json::from_str(&text).unwrap();
    assert_eq!(back.segments.len(), plan.segments.len());
    assert_eq!(back.object_path.len(), plan.object_path.len());
    // serde_json reads floats to within an ulp or so (no `float_roundtrip` feature).
    let q = |p: &Plan| p.segments.iter().flat_map(|s| s.joint_path.concat()).collect::<Vec<_>>();
    for (a, b) in q(&back).iter().zip(q(plan)) {
        assert!((a - b).abs() <= 1e-12 * b.abs().max(1.0), "{a} vs {b}");
    }
    assert_eq!(back.start, plan.start);
    // The layout the renderer reads.
    let value: serde_json::Value = serde_json::from_str(&text).unwrap();
    assert_eq!(value["schema"], 1);
    assert_eq!(value["start"].as_array().unwrap().len(), 6);
    assert_eq!(value["joint_names"].as_array().unwrap().len(), 7);
    let segment = &value["segments"][0];
    assert_eq!(segment["grasp"]["obj_from_grasp"].as_array().unwrap().len(), 6);
    assert_eq!(segment["joint_path"][0].as_array().unwrap().len(), 7);
    assert!(value["regrasps"].as_array().unwrap().is_empty());
    assert!(value["stats"]["timings"]["total_s"].as_f64().unwrap() > 0.0);
    // An outcome says which it is.
    let outcome_json = serde_json::to_value(&outcome).unwrap();
    assert_eq!(outcome_json["outcome"], "solved");
}
