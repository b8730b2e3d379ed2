use pomnetf_geometry::{Object, Pose, Scene};
use pomnetf_kinematics::Robot;
use pomnetf_kinematics::grasp::{GraspConfig, Gripper, sample_grasps_seeded};
use pomnetf_plan::{PlanValidationConfig, ValidationConfig, check_plan};

use super::*;

/// The independent oracle (its own FK, shapes and all-pairs tests) on a solved plan.
#[track_caller]
fn oracle(what: &str, scene: &Scene, object: &Object, plan: &pomnetf_plan::Plan) {
    let json = serde_json::to_string(plan).unwrap();
    // JIST's tree steps hold the hand within the validator's bounds (5 mm / 0.05 rad), not
    // within the oracle's default 2 mm (2.12 mm seen on the block query).
    let cfg =
        pomnetf_oracle::panda::with_validator_hand_bounds(pomnetf_oracle::OracleConfig::default());
    pomnetf_oracle::panda::check_solved(what, &json, scene, object, &cfg);
}

#[test]
fn a_tree_carries_the_box_around_the_block_and_the_plan_validates() {
    let scene = Scene::builtin("tabletop").unwrap();
    let object = Object::builtin("004_sugar_box").unwrap();
    let robot = Robot::panda();
    let grasps = sample_grasps_seeded(&object, &Gripper::panda(), &GraspConfig::default(), 0);
    // Beside the block, low, to the other side, turned.
    let start = Pose::new(0.35, 0.18, 0.1, 0.0, 0.0, 0.0);
    let goal = Pose::new(0.65, -0.18, 0.1, 0.0, 0.0, 1.0);
    let problem = Problem::new(&scene, &object, &robot, &grasps, start, goal).unwrap();
    let planner = JistArm::new(JistArmConfig::default()).unwrap();
    let outcome = planner.plan(&problem).unwrap();
    let plan = outcome.plan().unwrap_or_else(|| panic!("{:?}", outcome.stats()));
    let mut dense = PlanValidationConfig {
        object: ValidationConfig {
            max_translation_step: 0.001,
            max_rotation_step: 0.5f64.to_radians(),
            ..ValidationConfig::default()
        },
        ..PlanValidationConfig::default()
    };
    dense.arm.resolution = 0.0025;
    check_plan(&problem, plan, &dense).expect("a denser validation passes");
    oracle("jist around the block", &scene, &object, plan);
    assert_eq!((plan.segments.len(), plan.regrasps.len()), (1, 0));
    assert_eq!(plan.planner, "jist-arm");
    // The same seed, the same plan.
    let again = planner.plan(&problem).unwrap();
    assert_eq!(again.plan().map(|p| &p.object_path), Some(&plan.object_path));
    assert_eq!(again.plan().map(|p| &p.segments), Some(&plan.segments));
}

/// A narrow-passage case of the U-tunnel (case 13 of the quick profile's cases): the Rubik's
/// cube from low in the right bay to high in the left one, both behind the divider's end, so
/// around it through the passage in front, within the profile's 5 s time limit.
#[test]
fn the_cube_goes_around_the_u_tunnels_divider_within_the_time_limit() {
    let scene = Scene::builtin("u_tunnel").unwrap();
    let object = Object::builtin("077_rubiks_cube").unwrap();
    let robot = Robot::panda();
    let grasps = sample_grasps_seeded(&object, &Gripper::panda(), &GraspConfig::default(), 0);
    let start = Pose::new(0.634583, -0.20201, 0.066367, -2.808462, 0.594914, 1.639722);
    let goal = Pose::new(0.63, 0.253813, 0.761319, -0.482145, 0.174163, -1.12463);
    // Both ends lie behind the divider's end (its front face at x = 0.45 m), one on each side.
    let divider = scene.obstacles().iter().find(|o| o.name == "divider").unwrap();
    let divider_box = divider.shape.compute_aabb(&divider.world_from_shape);
    assert!(divider_box.mins.x < start.x - 0.1 && divider_box.mins.x < goal.x - 0.1);
    assert!(start.y < divider_box.mins.y && goal.y > divider_box.maxs.y);
    let time_s = 5.0;
    let problem = Problem::new(&scene, &object, &robot, &grasps, start, goal)
        .unwrap()
        .with_limits(pomnetf_plan::Limits { time_s })
        .unwrap();
    let planner = JistArm::new(JistArmConfig { seed: 1, ..JistArmConfig::default() }).unwrap();
    let outcome = planner.plan(&problem).unwrap();
    // Solved means within the limit: past it the planner stops with a time-limit failure.
    let plan = outcome.plan().unwrap_or_else(|| panic!("{:?}", outcome.stats()));
    check_plan(&problem, plan, &PlanValidationConfig::default()).expect("the plan validates");
    oracle("jist around the divider", &scene, &object, plan);
    let nearest = plan.object_path.iter().map(|p| p.x).fold(f64::INFINITY, f64::min);
    assert!(nearest < divider_box.mins.x, "around the divider's end: {nearest}");
    // The same seed, the same plan.
    let again = planner.plan(&problem).unwrap();
    assert_eq!(again.plan().map(|p| &p.segments), Some(&plan.segments));
}

#[test]
fn settings_out_of_range_are_errors() {
    for (cfg, what) in [
        (JistArmConfig { step: 0.0, ..JistArmConfig::default() }, "step"),
        (JistArmConfig { explore: 2.0, ..JistArmConfig::default() }, "explore"),
        (JistArmConfig { max_grasps: 0, ..JistArmConfig::default() }, "max_grasps"),
        (
            JistArmConfig {
                navigation: NavigationConfig { cell: Real::NAN, ..NavigationConfig::default() },
                ..JistArmConfig::default()
            },
            "navigation.cell",
        ),
    ] {
        let err = JistArm::new(cfg).unwrap_err();
        assert!(err.to_string().starts_with(what), "{err}");
    }
    let err = toml::from_str::<JistArmConfig>("[navigation]\ncel = 0.1\n").unwrap_err();
    assert!(err.to_string().contains("cel"), "{err}");
}
