use pomnetf_geometry::{Object, Pose, Scene};
use pomnetf_kinematics::Robot;
use pomnetf_kinematics::grasp::{GraspConfig, Gripper, sample_grasps_seeded};
use pomnetf_plan::{PlanValidationConfig, ValidationConfig, check_plan};

use super::*;

/// The independent oracle (its own FK, shapes and all-pairs tests) on a solved plan.
#[track_caller]
fn oracle(what: &str, scene: &Scene, object: &Object, plan: &pomnetf_plan::Plan) {
    let json = serde_json::to_string(plan).unwrap();
    // OManip's IK holds the hand within the validator's bounds (5 mm / 0.05 rad), as for
    // every planner's plans (`with_validator_hand_bounds`).
    let cfg =
        pomnetf_oracle::panda::with_validator_hand_bounds(pomnetf_oracle::OracleConfig::default());
    pomnetf_oracle::panda::check_solved(what, &json, scene, object, &cfg);
}

/// A validation denser than the planner's own (1 mm, half a degree, 2.5 mm of arm motion).
fn dense() -> PlanValidationConfig {
    let mut dense = PlanValidationConfig {
        object: ValidationConfig {
            max_translation_step: 0.001,
            max_rotation_step: 0.5f64.to_radians(),
            ..ValidationConfig::default()
        },
        ..PlanValidationConfig::default()
    };
    dense.arm.resolution = 0.0025;
    dense
}

#[test]
fn the_tree_gives_omanip_a_path_around_the_block_and_the_plan_validates() {
    let scene = Scene::builtin("tabletop").unwrap();
    let object = Object::builtin("004_sugar_box").unwrap();
    let robot = Robot::panda();
    let grasps = sample_grasps_seeded(&object, &Gripper::panda(), &GraspConfig::default(), 0);
    // Beside the block, low, to the other side, turned.
    let start = Pose::new(0.35, 0.18, 0.1, 0.0, 0.0, 0.0);
    let goal = Pose::new(0.65, -0.18, 0.1, 0.0, 0.0, 1.0);
    let problem = Problem::new(&scene, &object, &robot, &grasps, start, goal).unwrap();
    // Seed 1, the reproduction profiles' (seed 0 runs out of IK waypoints on this case, whose
    // ends are not rests, since decouple also tries the rests the grasps screen).
    let planner = Jist::new(JistConfig { seed: 1, ..JistConfig::default() }).unwrap();
    let outcome = planner.plan(&problem).unwrap();
    let plan = outcome.plan().unwrap_or_else(|| panic!("{:?}", outcome.stats()));
    assert_eq!(plan.planner, "jist");
    // OManip mapped it: it tried grasps on the tree's path, and the flow stats are the tree's.
    assert!(plan.stats.omanip.grasps_tried >= 1, "{:?}", plan.stats.omanip);
    assert_eq!(plan.stats.flow.as_ref().map(|f| f.stop), Some(FlowStop::Met));
    check_plan(&problem, plan, &dense()).expect("a denser validation passes");
    oracle("jist around the block", &scene, &object, plan);
    // The object goes around the block, not through it.
    let block = scene.obstacles().iter().find(|o| o.name == "center_block").unwrap();
    let aabb = block.shape.compute_aabb(&block.world_from_shape);
    assert!(plan.object_path.iter().all(|p| !aabb.contains_local_point(&p.position().into())));
    // The same seed, the same plan.
    let again = planner.plan(&problem).unwrap();
    assert_eq!(again.plan().map(|p| &p.object_path), Some(&plan.object_path));
    assert_eq!(again.plan().map(|p| &p.segments), Some(&plan.segments));
}

/// The U-tunnel's two bays: the object must travel the U, around the divider's end.
#[test]
fn the_tree_takes_the_cube_from_bay_to_bay_through_omanip() {
    let scene = Scene::builtin("u_tunnel").unwrap();
    let object = Object::builtin("077_rubiks_cube").unwrap();
    let robot = Robot::panda();
    let grasps = sample_grasps_seeded(&object, &Gripper::panda(), &GraspConfig::default(), 0);
    let start = Pose::new(0.634583, -0.20201, 0.066367, -2.808462, 0.594914, 1.639722);
    let goal = Pose::new(0.63, 0.253813, 0.761319, -0.482145, 0.174163, -1.12463);
    let divider = scene.obstacles().iter().find(|o| o.name == "divider").unwrap();
    let divider_box = divider.shape.compute_aabb(&divider.world_from_shape);
    assert!(start.y < divider_box.mins.y && goal.y > divider_box.maxs.y);
    let problem = Problem::new(&scene, &object, &robot, &grasps, start, goal).unwrap();
    let planner = Jist::new(JistConfig { seed: 1, ..JistConfig::default() }).unwrap();
    let outcome = planner.plan(&problem).unwrap();
    let plan = outcome.plan().unwrap_or_else(|| panic!("{:?}", outcome.stats()));
    check_plan(&problem, plan, &dense()).expect("a denser validation passes");
    oracle("jist bay to bay", &scene, &object, plan);
    let nearest = plan.object_path.iter().map(|p| p.x).fold(f64::INFINITY, f64::min);
    assert!(nearest < divider_box.mins.x, "around the divider's end: {nearest}");
}

#[test]
fn a_spent_tree_or_query_budget_is_a_work_budget_failure() {
    let scene = Scene::builtin("u_tunnel").unwrap();
    let object = Object::builtin("077_rubiks_cube").unwrap();
    let robot = Robot::panda();
    let grasps = sample_grasps_seeded(&object, &Gripper::panda(), &GraspConfig::default(), 0);
    let start = Pose::new(0.634583, -0.20201, 0.066367, -2.808462, 0.594914, 1.639722);
    let goal = Pose::new(0.63, 0.253813, 0.761319, -0.482145, 0.174163, -1.12463);
    let problem = Problem::new(&scene, &object, &robot, &grasps, start, goal).unwrap();
    let tree = FailureReason::WorkBudget { budget: Budget::TreeIterations, limit: 5 };
    let queries = FailureReason::WorkBudget { budget: Budget::ClearanceQueries, limit: 300 };
    let planners: [(Box<dyn Planner>, FailureReason); 3] = [
        (
            Box::new(
                Jist::new(JistConfig { max_total_iterations: 5, ..Default::default() }).unwrap(),
            ),
            tree,
        ),
        (
            Box::new(
                Jist::new(JistConfig { max_clearance_queries: 300, ..Default::default() }).unwrap(),
            ),
            queries.clone(),
        ),
        (
            Box::new(
                crate::RrtConnect::new(crate::RrtConnectConfig {
                    max_clearance_queries: 300,
                    ..Default::default()
                })
                .unwrap(),
            ),
            queries.clone(),
        ),
    ];
    for (planner, want) in planners {
        let outcome = planner.plan(&problem).unwrap();
        let PlanOutcome::Failed(f) = outcome else { panic!("the budget cannot travel the U") };
        assert_eq!(f.reason, want, "{}: {:?}", planner.name(), f.stats);
        if want == queries {
            // The count stops where the budget does (a motion check in flight may finish it).
            let made = f.stats.clearance_queries;
            assert!((300..300 + 1000).contains(&made), "{}: {made}", planner.name());
        }
    }
}

#[test]
fn settings_out_of_range_are_errors() {
    for (cfg, what) in [
        (JistConfig { step: 0.0, ..JistConfig::default() }, "step"),
        (JistConfig { explore: 2.0, ..JistConfig::default() }, "explore"),
        (JistConfig { max_total_iterations: 0, ..JistConfig::default() }, "max_total_iterations"),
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
