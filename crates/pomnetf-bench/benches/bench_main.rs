//! Criterion benches of planning with a trained field (STYLE.md §7).
//!
//! The field is trained once (about two minutes) into `target/pomnetf/bench/tabletop-field` and
//! reused (`pomnetf_bench::fixture::bench_field`); set `POMNETF_BENCH_FIELD=<checkpoint folder>`
//! to bench another one.

use std::hint::black_box;
use std::path::PathBuf;

use criterion::{Criterion, criterion_group, criterion_main};
use pomnetf_bench::cases::random_queries;
use pomnetf_bench::fixture::bench_field;
use pomnetf_field::eval::FieldEvaluator;
use pomnetf_geometry::{AlwaysReachable, Object, Scene};
use pomnetf_kinematics::Robot;
use pomnetf_kinematics::grasp::{GraspConfig, Gripper, sample_grasps_seeded};
use pomnetf_plan::{
    FieldPlanner, FieldPlannerConfig, FlowConfig, PlanOutcome, Planner, Problem, object_path_within,
};

#[global_allocator]
static GLOBAL: mimalloc::MiMalloc = mimalloc::MiMalloc;

/// The bench field's checkpoint folder ([`bench_field`]).
fn field_dir(scene: &Scene, objects: &[Object]) -> PathBuf {
    bench_field(scene, objects, &pomnetf_bench::progress::Bars::new())
        .expect("the bench field trains")
}

/// One object path by the flow of Eq. 13 on a trained tabletop field, over 32 seeded queries.
fn object_path(c: &mut Criterion) {
    pomnetf_field::alloc::retain_freed_memory();
    let scene = Scene::builtin("tabletop").unwrap();
    let objects =
        vec![Object::builtin("004_sugar_box").unwrap(), Object::builtin("025_mug").unwrap()];
    let dir = field_dir(&scene, &objects);
    let evaluator = FieldEvaluator::load(&dir).unwrap();
    let fields: Vec<_> = objects.iter().map(|o| evaluator.bind(o.cloud()).unwrap()).collect();
    let queries = random_queries(&scene, &objects, &AlwaysReachable, 32, 7, 0.2);
    let cfg = FlowConfig::default();
    let mut i = 0;
    c.bench_function("object_path", |b| {
        b.iter(|| {
            let q = &queries[i % queries.len()];
            i += 1;
            black_box(object_path_within(
                &fields[q.object],
                &q.start,
                &q.goal,
                &cfg,
                &scene.workspace,
            ))
        })
    });
}

/// One full plan (flow, OManip with the Panda and regrasps, RMP smoothing, validation) on the
/// trained tabletop field, over the first 32 seeded queries that it solves.
fn omanip_plan(c: &mut Criterion) {
    pomnetf_field::alloc::retain_freed_memory();
    let scene = Scene::builtin("tabletop").unwrap();
    let objects =
        vec![Object::builtin("004_sugar_box").unwrap(), Object::builtin("025_mug").unwrap()];
    let dir = field_dir(&scene, &objects);
    let evaluator = FieldEvaluator::load(&dir).unwrap();
    let fields: Vec<_> = objects.iter().map(|o| evaluator.bind(o.cloud()).unwrap()).collect();
    let robot = Robot::panda();
    let grasps: Vec<_> = objects
        .iter()
        .map(|o| sample_grasps_seeded(o, &Gripper::panda(), &GraspConfig::default(), 0))
        .collect();
    let planners: Vec<_> = fields
        .iter()
        .map(|f| FieldPlanner::new("pom-netf", f, FieldPlannerConfig::default()).unwrap())
        .collect();
    let solved: Vec<_> = random_queries(&scene, &objects, &AlwaysReachable, 96, 7, 0.2)
        .into_iter()
        .filter(|q| {
            let problem = Problem::new(
                &scene,
                &objects[q.object],
                &robot,
                &grasps[q.object],
                q.start,
                q.goal,
            )
            .unwrap();
            matches!(planners[q.object].plan(&problem).unwrap(), PlanOutcome::Solved(_))
        })
        .take(32)
        .collect();
    assert!(!solved.is_empty(), "the bench field solves some queries");
    let mut i = 0;
    c.bench_function("omanip_plan", |b| {
        b.iter(|| {
            let q = &solved[i % solved.len()];
            i += 1;
            let problem = Problem::new(
                &scene,
                &objects[q.object],
                &robot,
                &grasps[q.object],
                q.start,
                q.goal,
            )
            .unwrap();
            black_box(planners[q.object].plan(&problem).unwrap())
        })
    });
}

criterion_group!(benches, object_path, omanip_plan);
criterion_main!(benches);
