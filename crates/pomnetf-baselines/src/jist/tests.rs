use pomnetf_geometry::{Object, Pose, Scene};
use pomnetf_kinematics::Robot;
use pomnetf_kinematics::grasp::{GraspConfig, Gripper, sample_grasps_seeded};
use pomnetf_plan::{PlanValidationConfig, ValidationConfig, check_plan};

use super::*;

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
    let planner = Jist::new(JistConfig::default()).unwrap();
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
    assert_eq!((plan.segments.len(), plan.regrasps.len()), (1, 0));
    assert_eq!(plan.planner, "jist");
    // The same seed, the same plan.
    let again = planner.plan(&problem).unwrap();
    assert_eq!(again.plan().map(|p| &p.object_path), Some(&plan.object_path));
    assert_eq!(again.plan().map(|p| &p.segments), Some(&plan.segments));
}

/// A narrow-passage case of the U-tunnel (case 13 of the quick profile's cases): the Rubik's
/// cube from the low passage under the left tunnel roof, beside the divider, out and up to the
/// left side's far upper corner, within the profile's 5 s time limit.
#[test]
fn the_cube_leaves_the_u_tunnels_low_passage_within_the_time_limit() {
    let scene = Scene::builtin("u_tunnel").unwrap();
    let object = Object::builtin("077_rubiks_cube").unwrap();
    let robot = Robot::panda();
    let grasps = sample_grasps_seeded(&object, &Gripper::panda(), &GraspConfig::default(), 0);
    let start = Pose::new(0.344389, 0.062433, 0.137825, -2.670208, 0.359765, -1.178216);
    let goal = Pose::new(0.789987, 0.309871, 0.648925, -2.203012, -0.624902, -1.307349);
    // The start is in the passage: under the roof (its underside at z = 0.25 m, from x = 0.25 m
    // and y = 0.04 m on), the cube's top below it.
    let roof = scene.obstacles().iter().find(|o| o.name == "tunnel_roof_left").unwrap();
    let roof_box = roof.shape.compute_aabb(&roof.world_from_shape);
    assert!(roof_box.mins.z > start.z + 0.03 && roof_box.mins.x < start.x);
    assert!(roof_box.mins.y < start.y && start.y < roof_box.maxs.y);
    let time_s = 5.0;
    let problem = Problem::new(&scene, &object, &robot, &grasps, start, goal)
        .unwrap()
        .with_limits(pomnetf_plan::Limits { time_s })
        .unwrap();
    let planner = Jist::new(JistConfig { seed: 1, ..JistConfig::default() }).unwrap();
    let outcome = planner.plan(&problem).unwrap();
    // Solved means within the limit: past it the planner stops with a time-limit failure.
    let plan = outcome.plan().unwrap_or_else(|| panic!("{:?}", outcome.stats()));
    check_plan(&problem, plan, &PlanValidationConfig::default()).expect("the plan validates");
    // The same seed, the same plan.
    let again = planner.plan(&problem).unwrap();
    assert_eq!(again.plan().map(|p| &p.segments), Some(&plan.segments));
}

#[test]
fn settings_out_of_range_are_errors() {
    for (cfg, what) in [
        (JistConfig { step: 0.0, ..JistConfig::default() }, "step"),
        (JistConfig { explore: 2.0, ..JistConfig::default() }, "explore"),
        (JistConfig { max_grasps: 0, ..JistConfig::default() }, "max_grasps"),
        (
            JistConfig {
                navigation: NavigationConfig { cell: Real::NAN, ..NavigationConfig::default() },
                ..JistConfig::default()
            },
            "navigation.cell",
        ),
    ] {
        let err = Jist::new(cfg).unwrap_err();
        assert!(err.to_string().starts_with(what), "{err}");
    }
    let err = toml::from_str::<JistConfig>("[navigation]\ncel = 0.1\n").unwrap_err();
    assert!(err.to_string().contains("cel"), "{err}");
}
