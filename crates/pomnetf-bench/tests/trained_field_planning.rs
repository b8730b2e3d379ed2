//! The field planner on a trained tabletop field: a POM-NeTF field trained here (a fixed number
//! of steps, about a minute in the test profile) for the sugar box and the mug, then the full
//! planner (flow of Eq. 13, OManip with the Panda, smoothing, validation) on seeded tabletop
//! pick-and-place cases (stable rests at both ends, held by the arm there, as the benchmark's).
//!
//! - Every plan reported solved passes a denser validation than the planner's own (1 mm and
//!   half-degree object steps, arm collisions every 0.0025 rad), run here independently.
//! - The trained field plans most queries, and its flow joins the two ends on most of them;
//!   an untrained network of the same architecture (the control) plans far fewer (its flow
//!   meets as well, through the obstacles).

use candle_core::{DType, Device};
use candle_nn::VarMap;
use pomnetf_bench::cases::random_queries_where;
use pomnetf_bench::fixture::trained_field;
use pomnetf_field::config::ModelConfig;
use pomnetf_field::eval::FieldEvaluator;
use pomnetf_field::model::{PoseNormalization, TimeFieldNet};
use pomnetf_field::train::TrainConfig;
use pomnetf_geometry::dataset::DatasetConfig;
use pomnetf_geometry::sample::PairSamplerConfig;
use pomnetf_geometry::{AlwaysReachable, Object, Pose, Scene};
use pomnetf_kinematics::grasp::{GraspConfig, Gripper, sample_grasps_seeded};
use pomnetf_kinematics::{Grasp, Robot};
use pomnetf_plan::{
    FieldPlanner, FieldPlannerConfig, FlowStop, HoldConfig, PlanOutcome, PlanValidationConfig,
    Planner, Problem, ValidationConfig, check_plan, hold_at,
};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

/// Queries planned.
const QUERIES: usize = 16;

#[test]
fn a_trained_tabletop_field_plans_most_queries_and_every_plan_validates() {
    let scene = Scene::builtin("tabletop").unwrap();
    let objects =
        vec![Object::builtin("004_sugar_box").unwrap(), Object::builtin("025_mug").unwrap()];
    let dir = tempfile::tempdir().unwrap();
    let data =
        DatasetConfig { tuples_per_object: 4000, seed: 0, sampler: PairSamplerConfig::default() };
    // A step budget (the same field on any machine: no time cap, which a loaded machine hit).
    let train = TrainConfig { steps: 500, max_seconds: 3600.0, ..TrainConfig::default() };
    let trained = trained_field(
        &scene,
        &objects,
        &AlwaysReachable,
        &data,
        &train,
        dir.path(),
        &pomnetf_geometry::progress::Silent,
    )
    .unwrap();
    let report = trained.report.expect("trained now");
    eprintln!("trained {} steps in {:.0} s", report.steps, report.seconds);
    let evaluator = FieldEvaluator::load(dir.path()).unwrap();
    let (solved, met) = plan_all(&scene, &objects, &evaluator);
    eprintln!("trained: {solved} of {QUERIES} queries solved, the flow met on {met}");
    assert!(solved >= QUERIES * 3 / 4, "{solved} of {QUERIES} queries solved");
    assert!(met >= QUERIES * 3 / 4, "the flow met on {met} of {QUERIES} queries");
    // The control: the same architecture, untrained.
    let config = ModelConfig::default();
    let norm = PoseNormalization::from_workspace(&scene.workspace, config.angle_feature_scale);
    let varmap = VarMap::new();
    let net = TimeFieldNet::new(&config, norm, &varmap, DType::F32, &Device::Cpu).unwrap();
    let untrained = FieldEvaluator::new(&net, &varmap).unwrap();
    let (solved_control, met_control) = plan_all(&scene, &objects, &untrained);
    eprintln!("untrained: {solved_control} solved, the flow met on {met_control}");
    // Its flow meets too, but through the obstacles: few of its paths carry a plan.
    assert!(
        solved_control + QUERIES / 4 <= solved,
        "untrained {solved_control} solved, trained {solved}"
    );
}

/// Plans the seeded queries with `evaluator`'s field: (solved, flows that met), every solved
/// plan checked by the denser validation.
fn plan_all(scene: &Scene, objects: &[Object], evaluator: &FieldEvaluator) -> (usize, usize) {
    let robot = Robot::panda();
    let mut dense = PlanValidationConfig {
        object: ValidationConfig {
            max_translation_step: 0.001,
            max_rotation_step: 0.5f64.to_radians(),
            ..ValidationConfig::default()
        },
        ..PlanValidationConfig::default()
    };
    dense.arm.resolution = 0.0025;
    let (mut solved, mut met) = (0, 0);
    let grasps: Vec<Vec<Grasp>> = objects
        .iter()
        .map(|o| sample_grasps_seeded(o, &Gripper::panda(), &GraspConfig::default(), 0))
        .collect();
    // Pick-and-place cases as the benchmark draws them: rest to rest, the arm holding the
    // object at both ends.
    let mut rng = ChaCha8Rng::seed_from_u64(3);
    let hold = HoldConfig::default();
    let mut held = |k: usize, p: &Pose| {
        hold_at(scene, &objects[k], &robot, &grasps[k], p, &hold, &mut rng).is_some()
    };
    let mut failures = Vec::new();
    for q in random_queries_where(scene, objects, &AlwaysReachable, QUERIES, 3, 0.2, &mut held) {
        let object = &objects[q.object];
        let grasps = &grasps[q.object];
        let field = evaluator.bind(object.cloud()).unwrap();
        let planner = FieldPlanner::new("pom-netf", &field, FieldPlannerConfig::default()).unwrap();
        let problem = Problem::new(scene, object, &robot, grasps, q.start, q.goal).unwrap();
        let outcome = planner.plan(&problem).unwrap();
        let stats = match &outcome {
            PlanOutcome::Solved(p) => &p.stats,
            PlanOutcome::Failed(f) => &f.stats,
        };
        met += usize::from(stats.flow.as_ref().is_some_and(|f| f.stop == FlowStop::Met));
        if let PlanOutcome::Failed(f) = &outcome {
            failures.push(serde_json::to_value(&f.reason).unwrap()["kind"].to_string());
        }
        if let PlanOutcome::Solved(plan) = &outcome {
            solved += 1;
            if let Err(e) = check_plan(&problem, plan, &dense) {
                panic!("a solved plan fails the denser validation: {e:?}\n{q:?}");
            }
            // The independent oracle at its default tolerances (the fingers hold the object
            // where they first touch its convex pieces or its mesh). FIXME(hand): smoothed
            // plans, the validator's hand bounds (`with_validator_hand_bounds`).
            let json = serde_json::to_string(plan).unwrap();
            let cfg = pomnetf_oracle::OracleConfig::default();
            let cfg = pomnetf_oracle::panda::with_validator_hand_bounds(cfg);
            let what = format!("{q:?}");
            pomnetf_oracle::panda::check_solved(&what, &json, scene, object, &cfg);
        }
    }
    eprintln!("failures: {failures:?}");
    (solved, met)
}
