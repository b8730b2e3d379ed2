//! Hand-made plans of a 4 cm cube held by our Panda, hand pointing down at the ready
//! configuration, over a shelf whose top the cube's bottom can rest on.

use std::path::PathBuf;

use nalgebra::{Isometry3, Vector3};
use parry3d_f64::bounding_volume::Aabb;
use parry3d_f64::shape::SharedShape;
use pomnetf_geometry::{Object, Obstacle, Pose, Primitive, Scene, SpeedConstants, Support};
use serde_json::{Value, json};

use crate::{OracleConfig, OracleRobot, Place, Violation, check_plan, panda};

/// The Panda's ready configuration: the tool points straight down at (0.307, 0, 0.487).
const READY: [f64; 7] = [0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785];

/// Half the cube's side, m.
const HALF: f64 = 0.02;

/// READY with joint 1 turned by `dq1`.
fn ready(dq1: f64) -> Vec<f64> {
    let mut q = READY.to_vec();
    q[0] += dq1;
    q
}

fn cube() -> Object {
    let parts = vec![(Isometry3::identity(), SharedShape::cuboid(HALF, HALF, HALF))];
    Object::from_parts("cube", PathBuf::from("test:cube"), parts, None).unwrap()
}

/// The tool frame at `q` (world = base frame).
fn tool(robot: &OracleRobot, q: &[f64]) -> Isometry3<f64> {
    robot.fk(q, 0.0)[robot.tool()]
}

fn pose_json(iso: &Isometry3<f64>) -> Value {
    json!(Pose::from_isometry(iso).to_array())
}

/// A scene with a floor, a shelf whose top lies `gap` below the cube held at READY (a support
/// over it), and `extra` obstacles.
fn scene(gap: f64, extra: Vec<Obstacle>) -> Scene {
    let robot = panda::ours();
    let bottom = tool(&robot, &READY).translation.vector.z - HALF - gap;
    let shelf = Primitive::Box { size: Vector3::new(0.2, 0.2, 0.05) };
    let mut obstacles = vec![
        Obstacle::primitive(
            "floor",
            Primitive::Box { size: Vector3::new(2.0, 2.0, 0.04) },
            Isometry3::translation(0.0, 0.0, -0.02),
        ),
        Obstacle::primitive("shelf", shelf, Isometry3::translation(0.307, 0.0, bottom - 0.025)),
    ];
    obstacles.extend(extra);
    let support = Support {
        name: "shelf_top".into(),
        world_from_support: Isometry3::translation(0.307, 0.0, bottom),
        size: [0.2, 0.2],
    };
    Scene::new(
        "test".into(),
        "a shelf under the ready hand".into(),
        PathBuf::from("test:shelf"),
        Aabb::new([-1.0, -1.0, 0.0].into(), [1.0, 1.0, 1.0].into()),
        Isometry3::identity(),
        vec![support],
        SpeedConstants { d_min: 0.005, d_max: 0.05, s_const: 1.0 },
        obstacles,
    )
}

/// A segment through the configurations `qs` with the grasp `obj_from_grasp`, its object poses
/// where the hand holds the cube.
fn segment(robot: &OracleRobot, qs: &[Vec<f64>], obj_from_grasp: &Isometry3<f64>) -> Value {
    let poses: Vec<Value> =
        qs.iter().map(|q| pose_json(&(tool(robot, q) * obj_from_grasp.inverse()))).collect();
    json!({
        "grasp": {
            "index": 0,
            "obj_from_grasp": pose_json(obj_from_grasp),
            "width": 2.0 * HALF,
            "opening": 2.0 * HALF + 0.01,
            "score": 1.0,
        },
        "object_path": poses,
        "joint_path": qs,
        "smoothed": false,
    })
}

/// A plan of the segments and regrasps (a regrasp: its pose and its transit).
fn plan(segments: Vec<Value>, regrasps: Vec<(Value, Vec<Vec<f64>>)>) -> String {
    let first = segments[0]["object_path"][0].clone();
    let last = segments.last().unwrap()["object_path"].as_array().unwrap().last().unwrap().clone();
    let regrasps: Vec<Value> = regrasps
        .into_iter()
        .enumerate()
        .map(|(k, (pose, transit))| {
            json!({"pose": pose, "before": k, "after": k + 1, "transit": transit})
        })
        .collect();
    json!({
        "schema": 1,
        "planner": "hand-made",
        "scene": "test",
        "object": "cube",
        "robot": "panda",
        "joint_names": (1..=7).map(|i| format!("panda_joint{i}")).collect::<Vec<_>>(),
        "world_from_base": [0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
        "start": first,
        "goal": last,
        "object_path": [],
        "segments": segments,
        "regrasps": regrasps,
        "stats": {},
    })
    .to_string()
}

#[track_caller]
fn check(plan: &str, scene: &Scene) -> Vec<Violation> {
    check_plan(plan, &panda::ours(), scene, &cube(), &OracleConfig::default())
}

#[track_caller]
fn assert_only(violations: &[Violation], place: Place, what: &[&str]) {
    let text: Vec<String> = violations.iter().map(|v| v.to_string()).collect();
    assert_eq!(violations.len(), what.len(), "{text:#?}");
    for (v, w) in violations.iter().zip(what) {
        assert_eq!(v.place, place, "{text:#?}");
        assert!(v.what.contains(w), "{v} does not say {w:?}");
    }
}

#[test]
fn a_plan_that_holds_still_on_the_shelf_is_valid() {
    let robot = panda::ours();
    let scene = scene(0.0005, Vec::new());
    let grasp = Isometry3::identity();
    let seg = segment(&robot, &[ready(0.0), ready(0.0)], &grasp);
    let pose = seg["object_path"][0].clone();
    let two = plan(vec![seg.clone(), seg], vec![(pose, vec![ready(0.0), ready(0.0)])]);
    assert_eq!(check(&two, &scene), []);
}

#[test]
fn a_link_driven_through_a_box_is_caught() {
    let robot = panda::ours();
    // A 5 cm box on the elbow (panda_link4's origin) at READY; the segment swings joint 1 by
    // +-0.5 rad through it.
    let elbow = robot.fk(&READY, 0.0)[robot.link_index("panda_link4").unwrap()];
    let e = elbow.translation.vector;
    let block = Obstacle::primitive(
        "block",
        Primitive::Box { size: Vector3::repeat(0.05) },
        Isometry3::translation(e.x, e.y, e.z),
    );
    let scene = scene(0.05, vec![block]);
    let seg = segment(&robot, &[ready(-0.5), ready(0.5)], &Isometry3::identity());
    let violations = check(&plan(vec![seg], Vec::new()), &scene);
    let text: Vec<String> = violations.iter().map(|v| v.to_string()).collect();
    assert!(!violations.is_empty());
    assert!(
        violations.iter().all(|v| v.place == Place::Segment(0)
            && v.what.contains("penetrates block")
            && (v.what.starts_with("panda_link3") || v.what.starts_with("panda_link4"))),
        "{text:#?}"
    );
    // Deepest half way, between the two (valid) waypoints.
    for v in &violations {
        let at = v.at.unwrap();
        assert!(at.waypoint == 0 && at.s > 0.2 && at.s < 0.8, "{text:#?}");
    }
}

#[test]
fn a_carried_object_through_a_curb_between_valid_waypoints_is_caught() {
    let robot = panda::ours();
    // A curb across the cube's arc (joint 1 from -0.3 to 0.3 swings it 0.18 m along y), its top
    // 5 mm above the cube's bottom and 6 mm below the fingertips.
    let z_bottom = tool(&robot, &READY).translation.vector.z - HALF;
    let curb = Obstacle::primitive(
        "curb",
        Primitive::Box { size: Vector3::new(0.11, 0.01, 0.05) },
        Isometry3::translation(0.307, 0.0, z_bottom + 0.005 - 0.025),
    );
    let scene = scene(0.05, vec![curb]);
    let seg = segment(&robot, &[ready(-0.3), ready(0.3)], &Isometry3::identity());
    let violations = check(&plan(vec![seg], Vec::new()), &scene);
    assert_only(&violations, Place::Segment(0), &["the carried object penetrates curb by 5.0"]);
    let at = violations[0].at.unwrap();
    assert!(at.waypoint == 0 && at.s > 0.2 && at.s < 0.8, "{}", violations[0]);
}

#[test]
fn a_transit_whose_finger_passes_through_the_resting_cube_is_caught() {
    let robot = panda::ours();
    let scene = scene(0.0005, Vec::new());
    let grasp = Isometry3::identity();
    let before = segment(&robot, &[ready(0.0)], &grasp);
    let pose = before["object_path"][0].clone();
    // The hand lets go and moves 9 cm along its finger axis (joint 1 +0.3) at the cube's
    // height; it takes the cube again from there (a grasp 9 cm off, but the hand is where the
    // grasp says).
    let world_from_obj = tool(&robot, &READY);
    let far = world_from_obj.inverse() * tool(&robot, &ready(0.3));
    let after = segment(&robot, &[ready(0.3)], &far);
    let transit = vec![ready(0.0), ready(0.15), ready(0.3)];
    let violations = check(&plan(vec![before, after], vec![(pose, transit)]), &scene);
    assert_only(&violations, Place::Transit(0), &["finger penetrates the resting object by"]);
    assert!(violations[0].what.contains("1.00 mm allowed"), "{}", violations[0]);
}

#[test]
fn a_regrasp_a_centimeter_in_the_air_is_refused() {
    let robot = panda::ours();
    let seg = segment(&robot, &[ready(0.0), ready(0.0)], &Isometry3::identity());
    let pose = seg["object_path"][0].clone();
    let two = plan(vec![seg.clone(), seg], vec![(pose, vec![ready(0.0), ready(0.0)])]);
    let violations = check(&two, &scene(0.01, Vec::new()));
    assert_only(
        &violations,
        Place::Regrasp(0),
        &["does not rest: its lowest point is 10.0 mm above support `shelf_top`"],
    );
    // Without the rest rule the same plan passes.
    let cfg = OracleConfig::without_rest_rule();
    let scene = scene(0.01, Vec::new());
    assert_eq!(check_plan(&two, &panda::ours(), &scene, &cube(), &cfg), []);
}

#[test]
fn limits_joins_ends_and_the_hand_are_checked() {
    let robot = panda::ours();
    let scene = scene(0.05, Vec::new());
    let mut q = ready(0.0);
    q[3] = -0.05; // panda_joint4's upper limit is -0.0698.
    let seg = segment(&robot, &[ready(0.0), q], &Isometry3::identity());
    let violations = check(&plan(vec![seg], Vec::new()), &scene);
    assert!(violations.iter().any(|v| v.what.contains("panda_joint4 = -0.050000 is outside")));
    // A stated object pose 5 mm off the hand, a goal that is not the path's end, a transit that
    // does not start where the segment before ends.
    let mut seg = segment(&robot, &[ready(0.0), ready(0.1)], &Isometry3::identity());
    seg["object_path"][1][2] = json!(seg["object_path"][1][2].as_f64().unwrap() + 0.005);
    let mut text: Value = serde_json::from_str(&plan(
        vec![seg.clone(), seg],
        vec![(json!([0.0, 0.0, 0.0, 0.0, 0.0, 0.0]), vec![ready(0.05), ready(0.0)])],
    ))
    .unwrap();
    text["goal"][0] = json!(0.0);
    let violations = check(&text.to_string(), &scene);
    let said = |part: &str| violations.iter().any(|v| v.what.contains(part));
    let text: Vec<String> = violations.iter().map(|v| v.to_string()).collect();
    assert!(said("the hand holds the object 5.00 mm"), "{text:#?}");
    assert!(said("the last object pose is"), "{text:#?}");
    assert!(said("its first configuration is 5.00e-2 rad from the last"), "{text:#?}");
    assert!(said("the segment after's first pose is"), "{text:#?}");
    // Broken JSON.
    let violations = check("{}", &scene);
    assert!(violations[0].what.starts_with("plan json:"), "{violations:?}");
}

#[test]
fn the_carried_object_may_press_into_its_support_only_where_it_is_picked_up_or_set_down() {
    let robot = panda::ours();
    // The shelf 0.5 mm into the cube held at READY: the cube rests there (within the contact
    // tolerance), so a segment may start and end there; in between it may not be that deep.
    let scene = scene(-0.0005, Vec::new());
    let still = |n: usize| segment(&robot, &vec![ready(0.0); n], &Isometry3::identity());
    assert_eq!(check(&plan(vec![still(3)], Vec::new()), &scene), []);
    let violations = check(&plan(vec![still(4)], Vec::new()), &scene);
    assert_only(&violations, Place::Segment(0), &["the carried object penetrates shelf by 0.50"]);
    assert_eq!(violations[0].at.unwrap().waypoint, 1);
    // 2 mm in, the ends do not rest: every sample collides.
    let violations = check(&plan(vec![still(3)], Vec::new()), &scene_sunk(0.002));
    assert_only(&violations, Place::Segment(0), &["the carried object penetrates shelf by 2.00"]);
    assert!(violations[0].what.contains("3 samples"), "{}", violations[0]);
}

fn scene_sunk(depth: f64) -> Scene {
    scene(-depth, Vec::new())
}

#[test]
fn the_real_panda_holds_still_on_the_shelf_without_touching_itself() {
    let test = "the_real_panda_holds_still_on_the_shelf_without_touching_itself";
    if pomnetf_testkit::shared("assets/robots/panda/panda.urdf", test).is_none() {
        return;
    }
    let robot = panda::real().expect("the real Panda is there");
    let scene = scene(0.0005, Vec::new());
    let seg = segment(&robot, &[ready(0.0), ready(0.0)], &Isometry3::identity());
    let pose = seg["object_path"][0].clone();
    let two = plan(vec![seg.clone(), seg], vec![(pose, vec![ready(0.0), ready(0.0)])]);
    let violations = check_plan(&two, &robot, &scene, &cube(), &OracleConfig::default());
    assert_eq!(violations, []);
}

#[test]
fn the_config_checks_its_settings() {
    assert_eq!(OracleConfig::default().check(), Ok(()));
    let bad = OracleConfig { max_joint_step: 0.0, ..OracleConfig::default() };
    assert_eq!(
        bad.check().map_err(|e| e.within("oracle")).unwrap_err().path(),
        "oracle.max_joint_step"
    );
    let bad = OracleConfig { rest_com_margin: f64::NAN, ..OracleConfig::default() };
    assert_eq!(bad.check().unwrap_err().path(), "rest_com_margin");
}
