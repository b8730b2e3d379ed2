//! Planner outcomes against the shared validator, over random queries.

use std::cell::Cell;

use pomnetf_geometry::distance::signed_distance;
use pomnetf_geometry::{ConstantSpeedField, Object, Pose, PoseMetric, Scene};
use pomnetf_kinematics::Robot;
use pomnetf_kinematics::grasp::{GraspConfig, Gripper, sample_grasps_seeded};
use pomnetf_plan::{
    FieldPlanner, FieldPlannerConfig, Limits, OManipConfig, PlanOutcome, PlanValidationConfig,
    Planner, Problem, ValidationConfig, check_plan,
};
use proptest::prelude::*;
use proptest::test_runner::TestRunner;

/// Denser than the planner's own validation: 1 mm and half-degree object steps, arm
/// collisions every 0.01 rad.
fn dense() -> PlanValidationConfig {
    let mut cfg = PlanValidationConfig {
        object: ValidationConfig {
            max_translation_step: 0.001,
            max_rotation_step: 0.5f64.to_radians(),
            ..ValidationConfig::default()
        },
        ..PlanValidationConfig::default()
    };
    cfg.arm.resolution = 0.002;
    cfg
}

/// A pose in the tabletop workspace, off the table, upright or turned about one axis; in the
/// lane beside the center block on the side `lane` (-1 or 1), or anywhere for lane 0.
fn pose(lane: f64) -> impl Strategy<Value = Pose> {
    let y = if lane == 0.0 { -0.25..0.25f64 } else { 0.15..0.25f64 };
    (0.25..0.75f64, y, 0.1..0.45f64, 0usize..3, -3.1..3.1f64).prop_map(
        move |(x, y, z, axis, angle)| {
            let mut a = [x, if lane < 0.0 { -y } else { y }, z, 0.0, 0.0, 0.0];
            a[3 + axis] = angle;
            Pose::from_array(a)
        },
    )
}

/// Random queries (a third anywhere, the rest in the lanes beside the block): no plan reported
/// solved fails an independent, denser validation.
#[test]
fn no_solved_plan_fails_validation() {
    let scene = Scene::builtin("tabletop").unwrap();
    let object = Object::builtin("004_sugar_box").unwrap();
    let robot = Robot::panda();
    let mut grasps = sample_grasps_seeded(&object, &Gripper::panda(), &GraspConfig::default(), 0);
    grasps.truncate(48);
    let cfg = FieldPlannerConfig {
        omanip: OManipConfig { max_depth: 1, ..OManipConfig::default() },
        ..FieldPlannerConfig::default()
    };
    let field = ConstantSpeedField { metric: PoseMetric::default(), speed: 1.0 };
    let planner = FieldPlanner::new("constant", field, cfg).unwrap();
    let queries =
        prop_oneof![(pose(0.0), pose(0.0)), (pose(-1.0), pose(-1.0)), (pose(1.0), pose(1.0)),];
    let (tried, solved, regrasps) = (Cell::new(0), Cell::new(0), Cell::new(0));
    let mut runner = TestRunner::new(ProptestConfig {
        cases: 30,
        failure_persistence: None,
        rng_algorithm: proptest::test_runner::RngAlgorithm::ChaCha,
        // The same 30 queries every run (proptest draws a random seed by default).
        rng_seed: proptest::test_runner::RngSeed::Fixed(7),
        ..ProptestConfig::default()
    });
    let free = |p: &Pose| signed_distance(&scene, &object, &p.to_isometry()) > 0.0;
    runner
        .run(&queries, |(start, goal)| {
            prop_assume!(free(&start) && free(&goal));
            let problem = Problem::new(&scene, &object, &robot, &grasps, start, goal)
                .unwrap()
                // The work budgets decide, not the clock: the same outcome on any machine.
                .with_limits(Limits { time_s: 120.0 })
                .unwrap();
            tried.set(tried.get() + 1);
            if let PlanOutcome::Solved(plan) = planner.plan(&problem).unwrap() {
                solved.set(solved.get() + 1);
                regrasps.set(regrasps.get() + plan.regrasps.len());
                let checked = check_plan(&problem, &plan, &dense());
                prop_assert!(checked.is_ok(), "{start:?} to {goal:?}: {checked:?}");
                let json = serde_json::to_string(&plan).unwrap();
                // FIXME(hand): smoothed plans, the validator's hand bounds
                // (`with_validator_hand_bounds`).
                let cfg = pomnetf_oracle::OracleConfig::default();
                let cfg = pomnetf_oracle::panda::with_validator_hand_bounds(cfg);
                let what = format!("{start:?} to {goal:?}");
                pomnetf_oracle::panda::check_solved(&what, &json, &scene, &object, &cfg);
            }
            Ok(())
        })
        .unwrap();
    let (tried, solved, regrasps) = (tried.get(), solved.get(), regrasps.get());
    eprintln!("{solved} of {tried} random queries solved, {regrasps} regrasps");
    // 16 of the 30 seeded queries are solved (measured); fewer means the planner got weaker, and
    // the property checked only a few plans.
    assert!(solved >= 16, "{solved} of {tried} solved: the property checks too few plans");
}
