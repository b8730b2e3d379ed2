use std::f64::consts::PI;

use super::chain::join;
use super::ctx::Chain;
use super::*;
use crate::failure::Budget;
use crate::plan::PlanGrasp;
use crate::transit::transit_path;

#[track_caller]
fn check_decouple(start: Pose, goal: Pose, expect: Option<Pose>) {
    let got = decouple(&start, &goal);
    match (got, expect) {
        (None, None) => {}
        (Some(g), Some(e)) => {
            assert!(PoseMetric::default().distance(&g, &e) < 1e-9, "{g:?} != {e:?}")
        }
        _ => panic!("decouple({start:?}, {goal:?}) = {got:?}, expected {expect:?}"),
    }
}

#[test]
fn decouple_rotates_in_place_about_the_farthest_axis() {
    let start = Pose::new(0.3, 0.1, 0.2, 0.1, 0.2, 0.3);
    // Pitch is farthest from its goal value: set it, keep the position and the other angles.
    let goal = Pose::new(0.6, -0.1, 0.3, 0.5, -1.0, 0.0);
    check_decouple(start, goal, Some(Pose::new(0.3, 0.1, 0.2, 0.1, -1.0, 0.3)));
    // Wrapped differences: yaw 3.0 to -3.0 is 0.28 rad, less than roll's 0.5.
    let start = Pose::new(0.3, 0.1, 0.2, 0.0, 0.0, 3.0);
    let goal = Pose::new(0.6, 0.1, 0.2, 0.5, 0.0, -3.0);
    check_decouple(start, goal, Some(Pose::new(0.3, 0.1, 0.2, 0.5, 0.0, 3.0)));
}

#[test]
fn decouple_halves_a_rotation_in_place_and_refuses_a_translation() {
    let start = Pose::new(0.3, 0.1, 0.2, 0.0, 0.0, 0.0);
    let flipped = Pose::new(0.3, 0.1, 0.2, PI, 0.0, 0.0);
    check_decouple(start, flipped, Some(Pose::new(0.3, 0.1, 0.2, PI / 2.0, 0.0, 0.0)));
    check_decouple(start, Pose::new(0.6, -0.1, 0.3, 0.0, 0.0, 0.0), None);
    check_decouple(start, start, None);
}

#[test]
fn densify_bounds_the_steps_and_keeps_the_poses() {
    let path = [
        Pose::new(0.3, 0.1, 0.2, 0.0, 0.0, 0.0),
        Pose::new(0.35, 0.1, 0.2, 0.0, 0.0, 0.0),
        Pose::new(0.35, 0.1, 0.2, 0.0, 0.0, 1.0),
    ];
    let dense = densify(&path, 0.01, 0.05);
    assert_eq!(dense.len(), 1 + 5 + 20);
    assert_eq!(dense[0], path[0]);
    assert_eq!(dense[5], path[1]);
    assert_eq!(dense[25], path[2]);
    for w in dense.windows(2) {
        assert!(w[0].translation_distance(&w[1]) <= 0.01 + 1e-12);
        assert!(w[0].rotation_angle(&w[1]) <= 0.05 + 1e-12);
    }
    assert_eq!(densify(&path[..1], 0.01, 0.05), vec![path[0]]);
}

#[test]
fn transit_paths_are_straight_and_bounded() {
    let path = transit_path(&[0.0, 1.0], &[1.0, 0.5], 0.25);
    assert_eq!(
        path,
        vec![vec![0.0, 1.0], vec![0.25, 0.875], vec![0.5, 0.75], vec![0.75, 0.625], vec![1.0, 0.5]]
    );
    assert_eq!(transit_path(&[0.5], &[0.5], 0.25), vec![vec![0.5], vec![0.5]]);
}

fn segment(grasp: usize, poses: &[Pose], q: &[Real]) -> Segment {
    Segment {
        grasp: PlanGrasp {
            index: grasp,
            obj_from_grasp: Pose::default(),
            width: 0.05,
            opening: 0.06,
            score: 0.9,
        },
        object_path: poses.to_vec(),
        joint_path: q.iter().map(|v| vec![*v]).collect(),
        smoothed: false,
    }
}

#[test]
fn join_merges_a_continued_grasp_and_records_a_regrasp_otherwise() {
    let p = |x: Real| Pose::new(x, 0.0, 0.2, 0.0, 0.0, 0.0);
    let first = || Chain {
        segments: vec![segment(0, &[p(0.0), p(0.1)], &[0.0, 0.1])],
        regrasps: Vec::new(),
        lead_transit: None,
    };
    // The same grasp goes on from the same configuration: one segment, junction once.
    let second = Chain {
        segments: vec![segment(0, &[p(0.1), p(0.2)], &[0.1, 0.2])],
        regrasps: Vec::new(),
        lead_transit: None,
    };
    let joined = join(first(), second, &p(0.1));
    assert_eq!(joined.segments.len(), 1);
    assert_eq!(joined.segments[0].object_path, vec![p(0.0), p(0.1), p(0.2)]);
    assert_eq!(joined.segments[0].joint_path, vec![vec![0.0], vec![0.1], vec![0.2]]);
    assert!(joined.regrasps.is_empty());
    // Another grasp, then a regrasp inside the second half: indices shift past the first.
    let inner = Regrasp {
        pose: p(0.2),
        before: 0,
        after: 1,
        transit: vec![vec![0.2], vec![0.3]],
        opening: 0.06,
    };
    let second = Chain {
        segments: vec![
            segment(1, &[p(0.1), p(0.2)], &[0.5, 0.2]),
            segment(2, &[p(0.2), p(0.3)], &[0.3, 0.4]),
        ],
        regrasps: vec![inner],
        lead_transit: Some(vec![vec![0.1], vec![0.5]]),
    };
    let joined = join(first(), second, &p(0.1));
    assert_eq!(joined.segments.iter().map(|s| s.grasp.index).collect::<Vec<_>>(), [0, 1, 2]);
    let pairs: Vec<(usize, usize)> = joined.regrasps.iter().map(|r| (r.before, r.after)).collect();
    assert_eq!(pairs, [(0, 1), (1, 2)]);
    assert_eq!(joined.regrasps[0].pose, p(0.1));
    assert_eq!(joined.regrasps[0].transit, vec![vec![0.1], vec![0.5]]);
    assert_eq!(joined.regrasps[0].opening, 0.06, "the wider of the two grasps' openings");
}

#[test]
fn settings_out_of_range_are_refused() {
    let cfg = OManipConfig { waypoint_translation: 0.0, ..OManipConfig::default() };
    let err = cfg.check().unwrap_err().within("omanip").to_string();
    assert!(err.contains("omanip.waypoint_translation"), "{err}");
    let cfg = OManipConfig { first_waypoint_attempts: 0, ..OManipConfig::default() };
    assert!(cfg.check().is_err());
    let cfg = OManipConfig { carry_step: 0.0, ..OManipConfig::default() };
    assert_eq!(cfg.check().unwrap_err().path(), "carry_step");
    let cfg = OManipConfig { carry_max_translation: Real::NAN, ..OManipConfig::default() };
    assert!(cfg.check().unwrap_err().path() == "carry_max_translation");
    let transit = crate::TransitConfig { extend_step: -0.1, ..Default::default() };
    let cfg = OManipConfig { transit, ..OManipConfig::default() };
    assert!(cfg.check().unwrap_err().path() == "transit.extend_step");
    let transit = crate::TransitConfig { search_resolution: 0.0, ..Default::default() };
    let cfg = OManipConfig { transit, ..OManipConfig::default() };
    assert!(cfg.check().unwrap_err().path() == "transit.search_resolution");
    OManipConfig::default().check().unwrap();
}

#[test]
fn decouple_candidates_start_with_algorithm_1_and_rotate_in_place_at_either_end() {
    let start = Pose::new(0.3, 0.1, 0.2, 0.1, 0.2, 0.3);
    let goal = Pose::new(0.6, -0.1, 0.3, 0.5, -1.0, 0.0);
    let c = decouple_candidates(&start, &goal);
    let metric = PoseMetric::default();
    assert!(metric.distance(&c[0], &decouple(&start, &goal).unwrap()) < 1e-12);
    // Three axes differ: three in-place rotations at the start, three at the goal.
    assert_eq!(c.len(), 6);
    for (i, p) in c.iter().enumerate() {
        let d_start = p.delta(&start);
        let d_goal = p.delta(&goal);
        let at_start = d_start[..3].iter().all(|v| v.abs() < 1e-12);
        let at_goal = d_goal[..3].iter().all(|v| v.abs() < 1e-12);
        assert_eq!((at_start, at_goal), (i < 3, i >= 3), "candidate {i}: {p:?}");
        // Exactly one angle differs from the end it sits at.
        let d = if at_start { d_start } else { d_goal };
        assert_eq!(d[3..].iter().filter(|v| v.abs() > 1e-9).count(), 1, "candidate {i}");
    }
    // The farthest axis (pitch, 1.2 rad) first at the start, then roll (0.4), then yaw (0.3).
    assert!((c[1].roll - 0.5).abs() < 1e-12 && (c[2].yaw - 0.0).abs() < 1e-12);
    // A pure translation has no in-place rotation to offer.
    assert!(decouple_candidates(&start, &Pose::new(0.6, 0.1, 0.2, 0.1, 0.2, 0.3)).is_empty());
}

#[test]
fn omanip_carries_a_given_path_as_a_baseline_would() {
    use pomnetf_geometry::{Object, Scene};
    use pomnetf_kinematics::Robot;
    use pomnetf_kinematics::grasp::{GraspConfig, Gripper, sample_grasps_seeded};

    let scene = Scene::builtin("tabletop").unwrap();
    let object = Object::builtin("004_sugar_box").unwrap();
    let robot = Robot::panda();
    let grasps = sample_grasps_seeded(&object, &Gripper::panda(), &GraspConfig::default(), 0);
    let start = Pose::new(0.35, 0.18, 0.1, 0.0, 0.0, 0.0);
    let goal = Pose::new(0.35, 0.18, 0.1, PI, 0.0, 0.0);
    let problem = Problem::new(&scene, &object, &robot, &grasps, start, goal).unwrap();
    let deadline = Instant::now() + std::time::Duration::from_secs(10);
    let cfg = OManipConfig::default();
    let outcome = omanip(&problem, &[start, goal], &mut straight_path, &cfg, deadline).unwrap();
    let OManipOutcome::Solved(solution) = outcome else { panic!("{outcome:?}") };
    assert!(!solution.regrasps.is_empty() && solution.stats.decouples >= 1);
    assert_eq!(solution.segments.len(), solution.regrasps.len() + 1);
    // Each segment's object path is densified: waypoints at most 1 cm and 0.05 rad apart.
    for s in &solution.segments {
        assert_eq!(s.object_path.len(), s.joint_path.len());
        for w in s.object_path.windows(2) {
            assert!(w[0].rotation_angle(&w[1]) <= cfg.waypoint_rotation + 1e-9);
        }
    }
    // A NaN pose in a given path is broken input.
    let nan = Pose { x: Real::NAN, ..start };
    assert!(omanip(&problem, &[start, nan, goal], &mut straight_path, &cfg, deadline).is_err());
}

/// The work budgets decide a failure, not the clock: the flip of the box needs a regrasp, so
/// with too few grasp tries, IK waypoints or path requests the call stops on that budget, with
/// an hour on the clock; and the same budget stops it at the same point every time.
#[test]
fn a_spent_work_budget_stops_omanip_with_its_name() {
    use pomnetf_geometry::{Object, Scene};
    use pomnetf_kinematics::Robot;
    use pomnetf_kinematics::grasp::{GraspConfig, Gripper, sample_grasps_seeded};

    let scene = Scene::builtin("tabletop").unwrap();
    let object = Object::builtin("004_sugar_box").unwrap();
    let robot = Robot::panda();
    let grasps = sample_grasps_seeded(&object, &Gripper::panda(), &GraspConfig::default(), 0);
    let start = Pose::new(0.35, 0.18, 0.1, 0.0, 0.0, 0.0);
    let goal = Pose::new(0.35, 0.18, 0.1, PI, 0.0, 0.0);
    let problem = Problem::new(&scene, &object, &robot, &grasps, start, goal).unwrap();
    let deadline = Instant::now() + std::time::Duration::from_secs(3600);
    let solved =
        omanip(&problem, &[start, goal], &mut straight_path, &OManipConfig::default(), deadline)
            .unwrap();
    let OManipOutcome::Solved(solution) = solved else { panic!("{solved:?}") };
    let used = solution.stats;
    assert!(used.replans >= 2 && used.grasps_tried >= 2 && used.waypoints >= 2, "{used:?}");
    for (cfg, budget, limit) in [
        (OManipConfig { max_replans: 1, ..OManipConfig::default() }, Budget::Replans, 1),
        (
            OManipConfig { max_grasp_tries: used.grasps_tried / 2, ..OManipConfig::default() },
            Budget::GraspTries,
            used.grasps_tried / 2,
        ),
        // One waypoint: spent by the first motion followed (a budget is looked at before each
        // grasp try and decouple, so the last piece of work of a plan may overshoot it).
        (OManipConfig { max_ik_waypoints: 1, ..OManipConfig::default() }, Budget::IkWaypoints, 1),
    ] {
        let run = || omanip(&problem, &[start, goal], &mut straight_path, &cfg, deadline).unwrap();
        let OManipOutcome::Failed(failure) = run() else { panic!("{budget:?}: solved") };
        assert_eq!(failure.reason, FailureReason::WorkBudget { budget, limit });
        let OManipOutcome::Failed(again) = run() else { panic!("{budget:?}: solved") };
        assert_eq!(again.stats, failure.stats, "{budget:?}: the same work both times");
    }
    // omanip() itself refuses it, naming the setting by its path from the planner's config.
    let cfg = OManipConfig { max_ik_waypoints: 0, ..OManipConfig::default() };
    let err = omanip(&problem, &[start, goal], &mut straight_path, &cfg, deadline).unwrap_err();
    assert!(err.to_string().contains("omanip.max_ik_waypoints = 0"), "{err}");
}

#[test]
fn grasps_with_the_hand_in_the_table_are_refused_before_ik_and_screening_loses_no_plan() {
    use pomnetf_geometry::{Object, Scene};
    use pomnetf_kinematics::Robot;
    use pomnetf_kinematics::grasp::{GraspConfig, Gripper, sample_grasps_seeded};

    let scene = Scene::builtin("tabletop").unwrap();
    let object = Object::builtin("004_sugar_box").unwrap();
    let robot = Robot::panda();
    let grasps = sample_grasps_seeded(&object, &Gripper::panda(), &GraspConfig::default(), 0);
    // Just above the table (1 cm of clearance), moved across it: grasps from below put the hand
    // in the table at both ends.
    let clear_at = |z: Real, yaw: Real| {
        let p = Pose::new(0.45, 0.0, z, 0.0, 0.0, yaw);
        pomnetf_geometry::distance::signed_distance(&scene, &object, &p.to_isometry())
    };
    let z = (0..400).map(|k| k as Real * 0.001).find(|&z| clear_at(z, 0.0) > 0.01).unwrap();
    assert!(clear_at(z, 0.5) > 0.0);
    let start = Pose::new(0.45, 0.2, z, 0.0, 0.0, 0.0);
    let goal = Pose::new(0.45, -0.2, z, 0.0, 0.0, 0.5);
    // The grasps whose hand is in the table at the start first.
    let body = ToolBody::new(&robot);
    let base_from_world = scene.world_from_base.inverse();
    let blocked = |g: &pomnetf_kinematics::Grasp, end: &Pose| {
        let target = base_from_world * end.to_isometry() * g.obj_from_grasp;
        body.hits_scene(&scene, &target, 0.0).is_some()
    };
    let (mut grasps, free): (Vec<_>, Vec<_>) = grasps.into_iter().partition(|g| blocked(g, &start));
    let n_blocked = grasps.len();
    assert!(n_blocked > 10, "{n_blocked} grasps from below");
    grasps.extend(free);
    let problem = Problem::new(&scene, &object, &robot, &grasps, start, goal).unwrap();
    let deadline = Instant::now() + std::time::Duration::from_secs(20);
    let quick = OManipConfig::default();
    // A screen with the full restarts is the unscreened algorithm: one pass, nothing deferred.
    let full = OManipConfig { screen_restarts: quick.ik.restarts, ..OManipConfig::default() };
    let mut solved = Vec::new();
    for cfg in [&quick, &full] {
        let outcome = omanip(&problem, &[start, goal], &mut straight_path, cfg, deadline).unwrap();
        let OManipOutcome::Solved(solution) = outcome else { panic!("{outcome:?}") };
        assert!(solution.stats.blocked_ends >= n_blocked, "{:?}", solution.stats);
        assert!(solution.stats.blocked_ends <= solution.stats.unreachable);
        solved.push(solution);
    }
    // The motions use grasps whose hand is clear of the table at both ends.
    for s in solved.iter().flat_map(|s| &s.segments) {
        let g = &grasps[s.grasp.index];
        assert!(s.grasp.index >= n_blocked);
        assert!(!blocked(g, &s.object_path[0]) && !blocked(g, s.object_path.last().unwrap()));
    }
}

/// The sugar box from standing on the table's left to lying on its narrow side on the right,
/// turned: both ends stable rests, on either side of the block.
struct TurnedBox {
    scene: pomnetf_geometry::Scene,
    object: pomnetf_geometry::Object,
    robot: pomnetf_kinematics::Robot,
    grasps: Vec<pomnetf_kinematics::Grasp>,
    rests: pomnetf_geometry::placement::Rests,
    start: Pose,
    goal: Pose,
}

fn turned_box() -> TurnedBox {
    use pomnetf_geometry::math::Vector3;
    use pomnetf_geometry::placement::{RestConfig, Rests};
    use pomnetf_geometry::{Object, Scene};
    use pomnetf_kinematics::Robot;
    use pomnetf_kinematics::grasp::{GraspConfig, Gripper, sample_grasps_seeded};

    let scene = Scene::builtin("tabletop").unwrap();
    let object = Object::builtin("004_sugar_box").unwrap();
    let robot = Robot::panda();
    let grasps = sample_grasps_seeded(&object, &Gripper::panda(), &GraspConfig::default(), 0);
    let rests = Rests::new(&object, &RestConfig::default()).unwrap();
    let face_down = |down: Vector3<Real>| {
        (0..rests.faces().len())
            .max_by(|&a, &b| {
                rests.faces()[a].normal.dot(&down).total_cmp(&rests.faces()[b].normal.dot(&down))
            })
            .unwrap()
    };
    let start = rests.pose_on(&scene, 0, face_down(-Vector3::z()), [-0.17, 0.2], 0.3);
    let goal = rests.pose_on(&scene, 0, face_down(Vector3::y()), [0.17, 0.2], 1.4);
    for end in [&start, &goal] {
        rests.rest_of(&scene, &object, end).expect("the ends rest on the table");
    }
    TurnedBox { scene, object, robot, grasps, rests, start, goal }
}

impl TurnedBox {
    fn problem(&self) -> Problem<'_> {
        Problem::new(&self.scene, &self.object, &self.robot, &self.grasps, self.start, self.goal)
            .unwrap()
            .with_rests(&self.rests)
    }

    /// Every regrasp of a solved outcome is on a stable rest, and the plan passes the
    /// validator and the independent oracle (its own rest rule included).
    #[track_caller]
    fn check(&self, name: &str, solution: &OManipSolution) {
        use crate::plan::Plan;
        use crate::validate::{PlanValidationConfig, check_plan};
        let problem = self.problem();
        for r in &solution.regrasps {
            let rest = self.rests.rest_of(&self.scene, &self.object, &r.pose);
            assert!(rest.is_ok(), "{name}: regrasp at {:?}: {rest:?}", r.pose);
        }
        let plan =
            Plan::new("test", &problem, solution.segments.clone(), solution.regrasps.clone());
        let checked = check_plan(&problem, &plan, &PlanValidationConfig::default());
        assert!(checked.is_ok(), "{name}: {checked:?}");
        let json = serde_json::to_string(&plan).unwrap();
        let cfg = pomnetf_oracle::OracleConfig::default();
        pomnetf_oracle::panda::check_solved(name, &json, &self.scene, &self.object, &cfg);
    }
}

#[test]
fn every_decouple_sets_the_object_down_on_a_stable_rest() {
    // Along the straight path a baseline would give (beside the block).
    let case = turned_box();
    let problem = case.problem();
    let path = crate::rest::via_lifts(
        &problem,
        Some(&case.rests),
        0.03,
        &case.start,
        &case.goal,
        &mut straight_path,
    )
    .unwrap();
    let run = |cfg: &OManipConfig| {
        let deadline = Instant::now() + std::time::Duration::from_secs(30);
        omanip(&problem, &path, &mut straight_path, cfg, deadline).unwrap()
    };
    // The geometric set-downs alone (no rests screened by the grasps, no carries).
    let geometric =
        OManipConfig { regrasp_rests: 0, joint_carry: false, ..OManipConfig::default() };
    for (name, cfg) in [
        ("default", OManipConfig::default()),
        (
            "path splits only",
            OManipConfig { clearance_splits: 0, decouple_candidates: 1, ..geometric.clone() },
        ),
        (
            "in-place only",
            OManipConfig { split_on_path: false, clearance_splits: 0, ..geometric.clone() },
        ),
        (
            "screened rests first",
            OManipConfig {
                split_on_path: false,
                clearance_splits: 0,
                decouple_candidates: 1,
                joint_carry: false,
                ..OManipConfig::default()
            },
        ),
    ] {
        let outcome = run(&cfg);
        eprintln!(
            "{name}: {:?}",
            match &outcome {
                OManipOutcome::Solved(s) => (true, s.stats, s.regrasps.len()),
                OManipOutcome::Failed(f) => (false, f.stats, 0),
            }
        );
        // Each kind of set-down alone solves this case (checked: none is vacuous).
        let OManipOutcome::Solved(solution) = outcome else { panic!("{name}: no motion") };
        case.check(name, &solution);
    }
}

#[test]
fn the_rests_screened_by_the_grasps_alone_solve_the_turned_box() {
    let case = turned_box();
    let problem = case.problem();
    let path = [case.start, case.goal];
    // No other set-down, no carry.
    let cfg = OManipConfig {
        split_on_path: false,
        clearance_splits: 0,
        decouple_candidates: 0,
        joint_carry: false,
        ..OManipConfig::default()
    };
    let deadline = Instant::now() + std::time::Duration::from_secs(30);
    let outcome = omanip(&problem, &path, &mut straight_path, &cfg, deadline).unwrap();
    let OManipOutcome::Solved(solution) = outcome else { panic!("not solved: {outcome:?}") };
    let stats = solution.stats;
    assert!(stats.regrasp_splits >= 1 && stats.rest_screens > 0, "{stats:?}");
    assert!(!solution.regrasps.is_empty());
    case.check("screened rests", &solution);
    // Off, nothing is set down, and the screen does no work.
    let off = OManipConfig { regrasp_rests: 0, ..cfg };
    let deadline = Instant::now() + std::time::Duration::from_secs(30);
    let OManipOutcome::Failed(failure) =
        omanip(&problem, &path, &mut straight_path, &off, deadline).unwrap()
    else {
        panic!("one grasp does not turn the box");
    };
    let stats = failure.stats;
    assert_eq!((stats.decouples, stats.rest_screens), (0, 0), "{stats:?}");
}

#[test]
fn halves_with_no_object_path_are_carried_in_joint_space() {
    // A path function that never gives a path: every half of a decouple is a carry, lifted
    // off one rest and lowered onto the next, checked as every segment.
    let case = turned_box();
    let problem = case.problem();
    let path = [case.start, case.goal];
    let mut nothing = |_: &Pose, _: &Pose| None;
    let deadline = Instant::now() + std::time::Duration::from_secs(30);
    // Carries as far as the ends are apart (34 cm; by default only 10 cm: longer ways are the
    // path function's, and this one has none).
    let cfg = OManipConfig { carry_max_translation: 1.0, ..OManipConfig::default() };
    let short = OManipConfig::default();
    let outcome = omanip(&problem, &path, &mut nothing, &short, deadline).unwrap();
    assert!(matches!(outcome, OManipOutcome::Failed(_)), "{outcome:?}");
    let outcome = omanip(&problem, &path, &mut nothing, &cfg, deadline).unwrap();
    let OManipOutcome::Solved(solution) = outcome else { panic!("not solved: {outcome:?}") };
    let stats = solution.stats;
    // (A carry that goes on with the held grasp joins the one before it into one segment.)
    assert!(stats.carries >= solution.segments.len(), "{stats:?}");
    assert!(stats.carries >= 2 && stats.carries <= stats.carries_tried, "{stats:?}");
    for s in &solution.segments {
        // Each carry starts and ends with the straight lift and lowering along the normal.
        let (first, second) = (s.object_path[0], s.object_path[1]);
        assert!(second.z > first.z && (second.x - first.x).abs() < 1e-9, "{first:?} {second:?}");
        for w in s.joint_path.windows(2) {
            let step = w[0].iter().zip(&w[1]).map(|(a, b)| (a - b).abs()).fold(0.0, Real::max);
            assert!(step <= cfg.max_joint_step + 1e-9, "joint step {step}");
        }
    }
    case.check("carries", &solution);
    // Off, the same problem has no motion.
    let off = OManipConfig { joint_carry: false, ..cfg };
    let deadline = Instant::now() + std::time::Duration::from_secs(30);
    let outcome = omanip(&problem, &path, &mut nothing, &off, deadline).unwrap();
    assert!(matches!(outcome, OManipOutcome::Failed(_)), "{outcome:?}");
}

#[test]
fn with_no_transit_searches_left_a_colliding_straight_transit_is_final() {
    use pomnetf_geometry::{Object, Scene};
    use pomnetf_kinematics::Robot;
    use pomnetf_kinematics::grasp::{GraspConfig, Gripper, sample_grasps_seeded};

    // The cabinet case of the path-split test, decoupled by in-place rotations only, whose
    // straight transits collide: a search budget of 0 does the work of no search at all (no
    // grasp motion is followed that only a search could join to the held configuration).
    let scene = Scene::builtin("cabinet").unwrap();
    let object = Object::builtin("003_cracker_box").unwrap();
    let robot = Robot::panda();
    let grasps = sample_grasps_seeded(&object, &Gripper::panda(), &GraspConfig::default(), 0);
    let start = Pose::new(0.549, -0.3335, 0.5599, 0.6851, 1.0078, 1.3586);
    let goal = Pose::new(0.3537, -0.2266, 0.3239, -2.2798, 0.8297, -2.6294);
    let problem = Problem::new(&scene, &object, &robot, &grasps, start, goal).unwrap();
    let run = |transit: crate::TransitConfig| {
        let cfg = OManipConfig {
            transit,
            split_on_path: false,
            clearance_splits: 0,
            ..OManipConfig::default()
        };
        let deadline = Instant::now() + std::time::Duration::from_secs(30);
        omanip(&problem, &[start, goal], &mut straight_path, &cfg, deadline).unwrap()
    };
    let stats = |o: &OManipOutcome| match o {
        OManipOutcome::Solved(s) => s.stats,
        OManipOutcome::Failed(f) => f.stats,
    };
    let off = run(crate::TransitConfig { search: false, ..Default::default() });
    let spent = run(crate::TransitConfig { max_searches: 0, ..Default::default() });
    let (a, b) = (stats(&off), stats(&spent));
    assert_eq!((b.searched_transits, b.found_transits), (0, 0));
    assert!(a.transit_failures > 0, "straight transits collide here: {a:?}");
    assert_eq!(a, b);
    assert_eq!(off, spent);
}
