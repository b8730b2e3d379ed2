use pomnetf_geometry::math::Vector3;
use pomnetf_geometry::placement::{RestConfig, Rests};
use pomnetf_geometry::{ConstantSpeedField, Object, PoseMetric, Real, Scene, TimeSample};
use pomnetf_kinematics::grasp::{GraspConfig, Gripper, sample_grasps_seeded};
use pomnetf_kinematics::{Grasp, Robot};

use super::*;
use crate::check_plan;
use crate::omanip::OManipConfig;
use crate::problem::Limits;
use crate::validate::{PlanValidationConfig, ValidationConfig};
use pomnetf_oracle::OracleConfig;

struct Fixture {
    scene: Scene,
    object: Object,
    robot: Robot,
    grasps: Vec<Grasp>,
}

fn fixture() -> Fixture {
    let object = Object::builtin("004_sugar_box").unwrap();
    let grasps = sample_grasps_seeded(&object, &Gripper::panda(), &GraspConfig::default(), 0);
    Fixture { scene: Scene::builtin("tabletop").unwrap(), object, robot: Robot::panda(), grasps }
}

fn constant() -> ConstantSpeedField {
    ConstantSpeedField { metric: PoseMetric::default(), speed: 1.0 }
}

/// A denser validation than the planner's: 1 mm, half-degree object steps, arm collisions
/// every 0.01 rad.
fn dense() -> PlanValidationConfig {
    let mut cfg = PlanValidationConfig {
        object: ValidationConfig {
            max_translation_step: 0.001,
            max_rotation_step: 0.5f64.to_radians(),
            ..ValidationConfig::default()
        },
        ..PlanValidationConfig::default()
    };
    cfg.arm.resolution = 0.01;
    cfg
}

/// Plans `start` to `goal` for the sugar box on tabletop with `field`.
fn plan<F: TimeField>(
    f: &Fixture,
    field: F,
    cfg: FieldPlannerConfig,
    start: Pose,
    goal: Pose,
) -> PlanOutcome {
    let problem = Problem::new(&f.scene, &f.object, &f.robot, &f.grasps, start, goal).unwrap();
    let planner = FieldPlanner::new("test", field, cfg).unwrap();
    let outcome = planner.plan(&problem).unwrap();
    if let PlanOutcome::Solved(p) = &outcome {
        check_plan(&problem, p, &dense()).expect("a solved plan passes a denser validation");
        // FIXME(hand): smoothed plans, the validator's hand bounds (`with_validator_hand_bounds`).
        let cfg = pomnetf_oracle::panda::with_validator_hand_bounds(OracleConfig::default());
        oracle(&format!("{start:?} to {goal:?}"), f, p, &cfg);
    }
    outcome
}

/// The independent oracle (its own FK, shapes and all-pairs tests) on a solved plan.
#[track_caller]
fn oracle(what: &str, f: &Fixture, plan: &crate::Plan, cfg: &OracleConfig) {
    let json = serde_json::to_string(plan).unwrap();
    pomnetf_oracle::panda::check_solved(what, &json, &f.scene, &f.object, cfg);
}

#[test]
fn constant_speed_goes_straight_with_one_grasp() {
    let f = fixture();
    let start = Pose::new(0.35, 0.18, 0.1, 0.0, 0.0, 0.0);
    let goal = Pose::new(0.65, 0.18, 0.1, 0.0, 0.0, 1.0);
    let outcome = plan(&f, constant(), FieldPlannerConfig::default(), start, goal);
    let p = outcome.plan().expect("solved");
    assert_eq!((p.segments.len(), p.regrasps.len()), (1, 0));
    assert_eq!(p.object_path.first(), Some(&start));
    assert_eq!(p.object_path.last(), Some(&goal));
    for pose in &p.object_path {
        let s = (pose.x - start.x) / (goal.x - start.x);
        let on_line = start.interpolate(&goal, s);
        assert!(PoseMetric::default().distance(pose, &on_line) < 1e-9, "{pose:?} is off the line");
    }
    assert!((p.stats.object_translation - 0.3).abs() < 1e-9);
    let t = p.stats.timings;
    assert!(t.flow_s > 0.0 && t.omanip_s > 0.0 && t.total_s >= t.flow_s + t.omanip_s);
    assert!(p.stats.validation.is_some());
}

/// T(a, b) = |a - v| + |v - b| in the metric: the flow passes the via pose v.
struct ViaField {
    via: Pose,
}

impl TimeField for ViaField {
    fn metric(&self) -> PoseMetric {
        PoseMetric::default()
    }

    fn eval_batch(&self, starts: &[Pose], goals: &[Pose], out: &mut [TimeSample]) {
        for ((s, g), o) in starts.iter().zip(goals).zip(out.iter_mut()) {
            let (to_s, to_g) = (constant().eval(&self.via, s), constant().eval(&self.via, g));
            *o = TimeSample {
                time: to_s.time + to_g.time,
                grad_start: to_s.grad_goal,
                grad_goal: to_g.grad_goal,
            };
        }
    }
}

#[test]
fn a_detour_field_is_followed() {
    let f = fixture();
    // In front of the center block, lifted through the via pose 20 cm higher.
    let start = Pose::new(0.3, 0.18, 0.2, 0.0, 0.0, 0.0);
    let goal = Pose::new(0.3, -0.18, 0.2, 0.0, 0.0, 0.0);
    let via = Pose::new(0.3, 0.0, 0.4, 0.0, 0.0, 0.0);
    let outcome = plan(&f, ViaField { via }, FieldPlannerConfig::default(), start, goal);
    let p = outcome.plan().unwrap_or_else(|| panic!("not solved: {outcome:#?}"));
    let closest =
        p.object_path.iter().map(|q| q.translation_distance(&via)).fold(Real::INFINITY, Real::min);
    assert!(closest < 0.02, "the path passes {closest} m from the via pose");
    assert!(p.stats.object_translation > 2.0 * 0.25, "two legs of 0.27 m, not 0.36 m straight");
}

#[test]
fn with_unwind_on_a_field_that_spins_the_object_turns_it_the_short_way() {
    let f = fixture();
    // Above the table in front of the block, the via pose rolled by 1.2 rad: the flow rolls the
    // box there and back (2.4 rad) on the way to a goal turned 0.5 rad about z.
    let start = Pose::new(0.3, 0.18, 0.2, 0.0, 0.0, 0.0);
    let goal = Pose::new(0.3, -0.18, 0.2, 0.0, 0.0, 0.5);
    let via = Pose::new(0.3, 0.0, 0.25, 1.2, 0.0, 0.25);
    let spun = plan(&f, ViaField { via }, FieldPlannerConfig::default(), start, goal);
    let cfg = FieldPlannerConfig { unwind: true, ..FieldPlannerConfig::default() };
    let outcome = plan(&f, ViaField { via }, cfg, start, goal);
    // Solved, and validated densely and by the oracle in `plan`.
    let p = outcome.plan().unwrap_or_else(|| panic!("not solved: {outcome:#?}"));
    let rotation = p.stats.object_rotation;
    assert!(rotation < 0.5 + 0.05, "the short way is 0.5 rad: {rotation}");
    // Without the unwind the plan follows the flow's roll there and back.
    let s = spun.plan().unwrap_or_else(|| panic!("not solved: {spun:#?}"));
    assert!(s.stats.object_rotation > 2.0, "{}", s.stats.object_rotation);
    // The unwound path keeps the flow's positions: it passes over the via pose's position.
    let closest =
        p.object_path.iter().map(|q| q.translation_distance(&via)).fold(Real::INFINITY, Real::min);
    assert!(closest < 0.02, "{closest}");
}

/// The sugar box resting on the table (support 0) on the face whose outward normal is
/// closest to `down` (object frame), its origin at `xy` (table frame), turned by `yaw`.
fn on_table(f: &Fixture, down: Vector3<Real>, xy: [Real; 2], yaw: Real) -> Pose {
    let rests = Rests::new(&f.object, &RestConfig::default()).unwrap();
    let face = (0..rests.faces().len())
        .max_by(|&a, &b| {
            rests.faces()[a].normal.dot(&down).total_cmp(&rests.faces()[b].normal.dot(&down))
        })
        .unwrap();
    let pose = rests.pose_on(&f.scene, 0, face, xy, yaw);
    rests.rest_of(&f.scene, &f.object, &pose).expect("a rest");
    pose
}

#[test]
fn a_box_turned_over_is_solved_through_decouple_with_a_regrasp_on_the_table() {
    let f = fixture();
    // Standing on its bottom, then on its top at the same place on the table (x 0.35, y 0.18).
    let start = on_table(&f, -Vector3::z(), [-0.15, 0.18], 0.0);
    let goal = on_table(&f, Vector3::z(), [-0.15, 0.18], 0.0);
    // No single grasp turns it over.
    let no_decouple = FieldPlannerConfig {
        omanip: OManipConfig { max_depth: 0, ..OManipConfig::default() },
        ..FieldPlannerConfig::default()
    };
    match plan(&f, constant(), no_decouple, start, goal) {
        PlanOutcome::Failed(failure) => {
            assert_eq!(failure.reason, FailureReason::NoArmMotion { max_depth: 0 })
        }
        PlanOutcome::Solved(_) => panic!("one grasp should not turn the box over"),
    }
    let outcome = plan(&f, constant(), FieldPlannerConfig::default(), start, goal);
    let p = outcome.plan().unwrap_or_else(|| panic!("solved with decouple: {outcome:?}"));
    assert!(p.stats.omanip.decouples >= 1);
    assert!(!p.regrasps.is_empty() && p.stats.regrasps == p.regrasps.len());
    let rests = Rests::new(&f.object, &RestConfig::default()).unwrap();
    for r in &p.regrasps {
        assert_ne!(p.segments[r.before].grasp.index, p.segments[r.after].grasp.index);
        // The object is set down on the table and taken again: a stable rest.
        let rest = rests.rest_of(&f.scene, &f.object, &r.pose);
        assert!(rest.is_ok(), "regrasp at {:?}: {rest:?}", r.pose);
    }
    // The path leaves the start by a straight lift of 6 cm and reaches the goal by a straight
    // lowering: up to 2 cm above each end the object keeps its position and orientation (the
    // smoothed motion may round the corner at the lifted pose).
    assert_eq!((p.object_path[0], *p.object_path.last().unwrap()), (start, goal));
    for (path, end) in
        [(p.object_path.clone(), start), (p.object_path.iter().rev().copied().collect(), goal)]
    {
        let lift = path.iter().take_while(|q| q.z - end.z < 0.02).count();
        assert!(lift >= 2 && lift < path.len(), "{lift}: {:?}", &path[..5]);
        for q in &path[..=lift] {
            let moved = (q.x - end.x).abs().max((q.y - end.y).abs());
            assert!(moved < 1e-12 && q.rotation_angle(&end) < 1e-12, "{q:?}");
        }
    }
}

#[test]
fn a_flow_that_stops_short_is_still_decoupled_at_rests() {
    let f = fixture();
    // The box turned over on the table, with a flow of three steps: it never reaches an end,
    // so every half of the decouple is carried in joint space between rests.
    let start = on_table(&f, -Vector3::z(), [-0.15, 0.18], 0.0);
    let goal = on_table(&f, Vector3::z(), [-0.15, 0.18], 0.0);
    let stalling = |decouple_unmet| FieldPlannerConfig {
        flow: FlowConfig { max_steps: 3, ..FlowConfig::default() },
        decouple_unmet,
        ..FieldPlannerConfig::default()
    };
    let outcome = plan(&f, constant(), stalling(true), start, goal);
    let p = outcome.plan().unwrap_or_else(|| panic!("solved through decouple: {outcome:?}"));
    assert_eq!(p.stats.flow.map(|s| s.stop), Some(crate::FlowStop::StepLimit));
    assert!(p.stats.omanip.carries >= 2 && !p.regrasps.is_empty(), "{:?}", p.stats.omanip);
    match plan(&f, constant(), stalling(false), start, goal) {
        PlanOutcome::Failed(failure) => {
            assert!(matches!(failure.reason, FailureReason::ObjectPath { .. }));
            assert_eq!(failure.stats.omanip, Default::default(), "no OManip when off");
        }
        PlanOutcome::Solved(_) => panic!("off, a flow that stops short fails"),
    }
}

#[test]
fn failures_are_outcomes_with_reasons() {
    let f = fixture();
    let start = Pose::new(0.35, 0.18, 0.1, 0.0, 0.0, 0.0);
    let goal = Pose::new(0.65, 0.18, 0.1, 0.0, 0.0, 1.0);
    let planner = FieldPlanner::new("test", constant(), FieldPlannerConfig::default()).unwrap();
    let reason = |problem: &Problem<'_>| match planner.plan(problem).unwrap() {
        PlanOutcome::Failed(failure) => failure.reason,
        PlanOutcome::Solved(_) => panic!("should fail"),
    };
    struct Nowhere;
    impl pomnetf_geometry::Reachability for Nowhere {
        fn identity(&self) -> String {
            "nowhere".into()
        }

        fn reachability_batch(&self, _: &[Pose], out: &mut [Real]) {
            out.fill(0.0);
        }
    }
    let problem = Problem::new(&f.scene, &f.object, &f.robot, &f.grasps, start, goal).unwrap();
    assert!(matches!(
        reason(&problem.with_reachability(&Nowhere)),
        FailureReason::Unreachable { end: crate::End::Start, .. }
    ));
    let no_grasps = Problem::new(&f.scene, &f.object, &f.robot, &[], start, goal).unwrap();
    assert_eq!(reason(&no_grasps), FailureReason::NoGrasps);
    let problem = Problem::new(&f.scene, &f.object, &f.robot, &f.grasps, start, goal).unwrap();
    let hurried = problem.with_limits(Limits { time_s: 1e-9 }).unwrap();
    assert!(matches!(reason(&hurried), FailureReason::TimeLimit { .. }));
    let stalling = FieldPlanner::new(
        "test",
        constant(),
        FieldPlannerConfig {
            flow: FlowConfig { max_steps: 3, ..FlowConfig::default() },
            decouple_unmet: false,
            ..FieldPlannerConfig::default()
        },
    )
    .unwrap();
    match stalling.plan(&problem).unwrap() {
        PlanOutcome::Failed(failure) => {
            assert!(matches!(failure.reason, FailureReason::ObjectPath { .. }));
            assert_eq!(failure.stats.flow.map(|s| s.steps), Some(3));
        }
        PlanOutcome::Solved(_) => panic!("three steps do not join the ends"),
    }
}

#[test]
fn settings_out_of_range_are_errors() {
    let cfg = FieldPlannerConfig {
        flow: FlowConfig { step: -1.0, ..FlowConfig::default() },
        ..FieldPlannerConfig::default()
    };
    let err = FieldPlanner::new("test", constant(), cfg).unwrap_err();
    assert!(err.to_string().contains("flow.step"), "{err}");
}

#[test]
fn the_documented_config_parses_to_the_defaults() {
    // docs/formats.md, "Planner configs", with its defaults spelled out.
    let text = r#"
smoothing = true
[flow]
step = 0.01
max_step = 0.02
stop_distance = 0.02
max_steps = 500
stall_window = 50
stall_fraction = 0.02
[omanip]
max_depth = 4
clearance_splits = 3
waypoint_translation = 0.01
waypoint_rotation = 0.05
max_joint_step = 0.3
transit_step = 0.25
first_waypoint_attempts = 4
[omanip.ik]
restarts = 10
[validation]
hand_translation = 0.005
hand_rotation = 0.05
match_tolerance = 1e-6
[validation.arm]
resolution = 0.005
[rmp]
dt = 0.01
"#;
    let cfg: FieldPlannerConfig = toml::from_str(text).unwrap();
    assert_eq!(cfg, FieldPlannerConfig::default());
    let err = toml::from_str::<FieldPlannerConfig>("[omanip]\nmax_dept = 1\n").unwrap_err();
    assert!(err.to_string().contains("max_dept"), "{err}");
}

#[test]
fn a_smoothed_segment_the_validation_rejects_goes_back_to_its_ik_waypoints() {
    let f = fixture();
    // The detour of `a_detour_field_is_followed`, smoothed over twice the default joint motion:
    // the smoother cuts the bend at the via pose, the hand leaves the object path there by
    // more than a validation that holds it within 1.5 mm allows (the IK waypoints keep 1 mm).
    let start = Pose::new(0.3, 0.18, 0.2, 0.0, 0.0, 0.0);
    let goal = Pose::new(0.3, -0.18, 0.2, 0.0, 0.0, 0.0);
    let via = Pose::new(0.3, 0.0, 0.4, 0.0, 0.0, 0.0);
    let mut cfg = FieldPlannerConfig::default();
    cfg.rmp.advance_radius = 0.06;
    cfg.validation.hand_translation = 0.0015;
    let problem = Problem::new(&f.scene, &f.object, &f.robot, &f.grasps, start, goal).unwrap();
    let outcome =
        FieldPlanner::new("test", ViaField { via }, cfg.clone()).unwrap().plan(&problem).unwrap();
    let p = outcome.plan().unwrap_or_else(|| panic!("not solved: {outcome:#?}"));
    let s = p.stats.smoothing;
    assert_eq!((s.smoothed, s.fallbacks), (0, p.segments.len()), "{s:?}");
    assert!(p.segments.iter().all(|seg| !seg.smoothed));
    check_plan(&problem, p, &cfg.validation).expect("the reported plan is the validated one");
    oracle("the detour with its IK waypoints", &f, p, &OracleConfig::default());
    // The same smoothing checked segment by segment (`smooth`) rejects it too.
    let mut segments = p.segments.clone();
    let alone = crate::rmp::smooth(&problem, &mut segments, &cfg.rmp, &cfg.validation);
    assert_eq!((alone.smoothed, alone.fallbacks), (0, p.segments.len()), "{alone:?}");
}

#[test]
fn deeper_decouple_levels_are_tried_only_after_the_shallower_ones() {
    // The sugar box from standing on the table to standing on its top, turned, beside the block:
    // no grasp carries it along the flow's path, one level of decouple does, and a depth-first
    // search down the first split goes deeper.
    let f = fixture();
    let start = on_table(&f, -Vector3::z(), [-0.17, 0.22], 0.3);
    let goal = on_table(&f, Vector3::z(), [0.17, 0.22], 1.4);
    let problem = Problem::new(&f.scene, &f.object, &f.robot, &f.grasps, start, goal).unwrap();
    let field = ConstantSpeedField { metric: PoseMetric { rot_weight: 0.1 }, speed: 1.0 };
    let run = |max_depth: usize| {
        let omanip = OManipConfig { max_depth, ..OManipConfig::default() };
        let cfg = FieldPlannerConfig { omanip, ..FieldPlannerConfig::default() };
        let planner = FieldPlanner::new("constant", field, cfg).unwrap();
        let outcome = planner.plan(&problem).unwrap();
        let PlanOutcome::Solved(plan) = outcome else { panic!("{outcome:?}") };
        plan
    };
    let shallow = run(1);
    assert!(!shallow.regrasps.is_empty(), "a decouple is needed: {:?}", shallow.stats.omanip);
    // FIXME(hand): a smoothed plan, the validator's hand bounds (`with_validator_hand_bounds`).
    let cfg = pomnetf_oracle::panda::with_validator_hand_bounds(OracleConfig::default());
    oracle("the block query at depth 1", &f, &shallow, &cfg);
    let deep = run(3);
    // The deeper limit finds the shallow plan: the same motion, no level beyond the first.
    let counts = |p: &crate::Plan| (p.segments.len(), p.regrasps.len());
    assert!(
        deep.segments == shallow.segments && deep.regrasps == shallow.regrasps,
        "another motion: (segments, regrasps) {:?} against {:?}",
        counts(&deep),
        counts(&shallow)
    );
    assert!(deep.stats.omanip.max_depth <= 1, "{:?}", deep.stats.omanip);
}
