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
