//! The baselines against the shared validator: solved plans validate, failures are outcomes
//! with reasons, broken input is an error (never a panic).

use pomnetf_baselines::{Jist, JistArm, JistArmConfig, JistConfig, RrtConnect, RrtConnectConfig};
use pomnetf_geometry::{Object, Pose, Reachability, Real, Scene};
use pomnetf_kinematics::grasp::{GraspConfig, Gripper, sample_grasps_seeded};
use pomnetf_kinematics::{Grasp, Robot};
use pomnetf_plan::{
    End, FailureReason, Limits, PlanOutcome, PlanValidationConfig, Planner, Problem,
    ValidationConfig, check_plan,
};

struct Fixture {
    scene: Scene,
    object: Object,
    robot: Robot,
    grasps: Vec<Grasp>,
}

fn fixture(scene: &str) -> Fixture {
    let object = Object::builtin("004_sugar_box").unwrap();
    let grasps = sample_grasps_seeded(&object, &Gripper::panda(), &GraspConfig::default(), 0);
    Fixture { scene: Scene::builtin(scene).unwrap(), object, robot: Robot::panda(), grasps }
}

fn planners() -> Vec<Box<dyn Planner>> {
    vec![
        Box::new(RrtConnect::new(RrtConnectConfig::default()).unwrap()),
        // Seed 1, the reproduction profiles' (seed 0 runs out of IK waypoints on the first
        // query, whose ends are not rests, since decouple also tries the rests the grasps
        // screen).
        Box::new(Jist::new(JistConfig { seed: 1, ..JistConfig::default() }).unwrap()),
        Box::new(JistArm::new(JistArmConfig::default()).unwrap()),
    ]
}

/// Denser than the planners' own validation: 1 mm and half-degree object steps, arm
/// collisions every 0.0025 rad.
fn dense() -> PlanValidationConfig {
    let mut cfg = PlanValidationConfig {
        object: ValidationConfig {
            max_translation_step: 0.001,
            max_rotation_step: 0.5f64.to_radians(),
            ..ValidationConfig::default()
        },
        ..PlanValidationConfig::default()
    };
    cfg.arm.resolution = 0.0025;
    cfg
}

#[track_caller]
fn check_solved(f: &Fixture, planner: &dyn Planner, start: Pose, goal: Pose) -> PlanOutcome {
    let problem = Problem::new(&f.scene, &f.object, &f.robot, &f.grasps, start, goal)
        .unwrap()
        .with_limits(Limits { time_s: 10.0 })
        .unwrap();
    let outcome = planner.plan(&problem).unwrap();
    let plan = outcome.plan().unwrap_or_else(|| panic!("{}: {outcome:?}", planner.name()));
    assert_eq!(plan.planner, planner.name());
    let checked = check_plan(&problem, plan, &dense());
    assert!(checked.is_ok(), "{}: {checked:?}", planner.name());
    let json = serde_json::to_string(plan).unwrap();
    let what = format!("{} {start:?} to {goal:?}", planner.name());
    // FIXME(hand): smoothed plans (RRT-Connect's holds the box 2.4 mm off its stated pose), the
    // validator's hand bounds (`with_validator_hand_bounds`).
    let cfg = pomnetf_oracle::panda::with_validator_hand_bounds(Default::default());
    pomnetf_oracle::panda::check_solved(&what, &json, &f.scene, &f.object, &cfg);
    assert!(plan.stats.validation.is_some() && plan.stats.timings.total_s > 0.0);
    outcome
}

#[test]
fn solved_plans_pass_an_independent_denser_validation() {
    let f = fixture("tabletop");
    let queries = [
        // Around the center block to the other side, turned.
        (Pose::new(0.35, 0.18, 0.1, 0.0, 0.0, 0.0), Pose::new(0.65, -0.18, 0.1, 0.0, 0.0, 1.0)),
        // In free space beside the block.
        (Pose::new(0.3, 0.18, 0.2, 0.0, 0.0, 0.0), Pose::new(0.3, -0.18, 0.25, 0.0, 0.0, 0.3)),
    ];
    for planner in planners() {
        for (start, goal) in queries {
            check_solved(&f, planner.as_ref(), start, goal);
        }
    }
}

#[test]
fn a_fixed_seed_gives_the_same_plan() {
    let f = fixture("tabletop");
    let (start, goal) =
        (Pose::new(0.35, 0.18, 0.1, 0.0, 0.0, 0.0), Pose::new(0.65, -0.18, 0.1, 0.0, 0.0, 1.0));
    let planner = RrtConnect::new(RrtConnectConfig::default()).unwrap();
    let (a, b) = (check_solved(&f, &planner, start, goal), check_solved(&f, &planner, start, goal));
    let (a, b) = (a.plan().unwrap(), b.plan().unwrap());
    assert_eq!(
        (&a.object_path, &a.segments, &a.regrasps),
        (&b.object_path, &b.segments, &b.regrasps)
    );
}

#[test]
fn broken_input_is_an_error_and_failures_are_outcomes() {
    let f = fixture("tabletop");
    let free = Pose::new(0.35, 0.18, 0.1, 0.0, 0.0, 0.0);
    let new = |start, goal| {
        Problem::new(&f.scene, &f.object, &f.robot, &f.grasps, start, goal)
            .map_err(|e| e.to_string())
    };
    let in_block = Pose::new(0.5, 0.0, 0.15, 0.0, 0.0, 0.0);
    let outside = Pose::new(0.9, 0.18, 0.1, 0.0, 0.0, 0.0);
    let nan = Pose { z: Real::NAN, ..free };
    for (start, goal, words) in [
        (in_block, free, ["the start pose", "collides"]),
        (free, outside, ["the goal pose", "outside the workspace"]),
        (nan, free, ["the start pose", "NaN"]),
    ] {
        let err = new(start, goal).unwrap_err();
        assert!(words.iter().all(|w| err.contains(w)), "{err}");
    }
    let problem = new(free, Pose::new(0.65, -0.18, 0.1, 0.0, 0.0, 1.0)).unwrap();
    for time_s in [0.0, -1.0, Real::NAN] {
        let err = problem.with_limits(Limits { time_s }).unwrap_err().to_string();
        assert!(err.contains("limits.time_s") && err.contains("positive"), "{err}");
    }
    struct Nowhere;
    impl Reachability for Nowhere {
        fn reachability_batch(&self, _: &[Pose], out: &mut [Real]) {
            out.fill(0.0);
        }

        fn identity(&self) -> String {
            "nowhere".into()
        }
    }
    let no_grasps =
        Problem::new(&f.scene, &f.object, &f.robot, &[], free, *problem.goal()).unwrap();
    let hurried = problem.with_limits(Limits { time_s: 1e-9 }).unwrap();
    for planner in planners() {
        let reason = |p: &Problem<'_>| match planner.plan(p).unwrap() {
            PlanOutcome::Failed(failure) => failure.reason,
            PlanOutcome::Solved(_) => panic!("{}: should fail", planner.name()),
        };
        assert_eq!(reason(&no_grasps), FailureReason::NoGrasps);
        assert!(matches!(
            reason(&problem.with_reachability(&Nowhere)),
            FailureReason::Unreachable { end: End::Start, .. }
        ));
        assert!(matches!(reason(&hurried), FailureReason::TimeLimit { .. }), "{}", planner.name());
    }
}
