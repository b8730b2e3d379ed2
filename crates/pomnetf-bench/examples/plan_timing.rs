//! Per-query timing of the field planner on the bench's trained tabletop field (the field of
//! the `omanip_plan` criterion bench): for each of the first solved seeded queries the planner
//! call's time, its stages and OManip's counts, then the median; where the time of a full plan
//! goes, query by query.
//!
//! `cargo run --release -p pomnetf-bench --example plan_timing [-- <queries> [<checkpoint>]]`
//! (default 32 solved queries of 96, the field of `target/pomnetf/bench/tabletop-field`, trained
//! there first when missing, as the bench does). `PLAN_TIMING_QUERIES=3,8` plans only those
//! queries (by index), each `PLAN_TIMING_REPEAT` times (default 1), for profiling.

use std::path::PathBuf;
use std::time::Instant;

use pomnetf_bench::Method;
use pomnetf_bench::cases::random_queries;
use pomnetf_bench::fixture::bench_field;
use pomnetf_bench::planners::{PlannerSettings, planner};
use pomnetf_bench::progress::Bars;
use pomnetf_field::eval::FieldEvaluator;
use pomnetf_geometry::{AlwaysReachable, Object, Scene};
use pomnetf_kinematics::Robot;
use pomnetf_kinematics::grasp::{GraspConfig, Gripper, sample_grasps_seeded};
use pomnetf_plan::{PlanOutcome, Problem};

#[global_allocator]
static GLOBAL: mimalloc::MiMalloc = mimalloc::MiMalloc;

fn main() -> anyhow::Result<()> {
    pomnetf_field::alloc::retain_freed_memory();
    let mut args = std::env::args().skip(1);
    let want: usize = args.next().map_or(Ok(32), |a| a.parse())?;
    let scene = Scene::builtin("tabletop")?;
    let objects = vec![Object::builtin("004_sugar_box")?, Object::builtin("025_mug")?];
    let dir = match args.next() {
        Some(d) => PathBuf::from(d),
        None => bench_field(&scene, &objects, &Bars::new())?,
    };
    let evaluator = FieldEvaluator::load(&dir)?;
    let robot = Robot::panda();
    let grasps: Vec<_> = objects
        .iter()
        .map(|o| sample_grasps_seeded(o, &Gripper::panda(), &GraspConfig::default(), 0))
        .collect();
    let fields: Vec<_> =
        objects.iter().map(|o| evaluator.bind(o.cloud())).collect::<Result<_, _>>()?;
    let mut planners = Vec::with_capacity(fields.len());
    for f in &fields {
        planners.push(planner(Method::PomNetf, Some(f), &PlannerSettings::default())?);
    }
    let only: Option<Vec<usize>> = std::env::var("PLAN_TIMING_QUERIES")
        .ok()
        .map(|v| v.split(',').map(|i| i.trim().parse()).collect::<Result<_, _>>())
        .transpose()?;
    let repeat: usize = std::env::var("PLAN_TIMING_REPEAT").map_or(Ok(1), |v| v.parse())?;
    let mut solved_times = Vec::new();
    println!(
        "query object   total_ms flow_ms omanip_ms smooth_ms valid_ms  grasps unreach blocked \
         jumps coll decouples regrasps"
    );
    for (i, q) in random_queries(&scene, &objects, &AlwaysReachable, 96, 7, 0.2).iter().enumerate()
    {
        if solved_times.len() == want {
            break;
        }
        if only.as_ref().is_some_and(|o| !o.contains(&i)) {
            continue;
        }
        for _ in 1..repeat {
            let problem = Problem::new(
                &scene,
                &objects[q.object],
                &robot,
                &grasps[q.object],
                q.start,
                q.goal,
            )?;
            std::hint::black_box(planners[q.object].plan(&problem)?);
        }
        let problem =
            Problem::new(&scene, &objects[q.object], &robot, &grasps[q.object], q.start, q.goal)?;
        let t = Instant::now();
        let outcome = planners[q.object].plan(&problem)?;
        let wall = t.elapsed().as_secs_f64() * 1e3;
        let (stats, solved) = match &outcome {
            PlanOutcome::Solved(p) => (&p.stats, true),
            PlanOutcome::Failed(f) => (&f.stats, false),
        };
        if solved {
            solved_times.push(wall);
        }
        let (tm, om) = (&stats.timings, &stats.omanip);
        println!(
            "{i:5} {:8} {wall:8.1} {:7.1} {:9.1} {:9.1} {:8.1} {:7} {:7} {:7} {:5} {:4} {:9} {:8} {}",
            objects[q.object].name.get(..8).unwrap_or(&objects[q.object].name),
            tm.flow_s * 1e3,
            tm.omanip_s * 1e3,
            tm.smoothing_s * 1e3,
            tm.validation_s * 1e3,
            om.grasps_tried,
            om.unreachable,
            om.blocked_ends,
            om.jumps,
            om.collisions,
            om.decouples,
            stats.regrasps,
            if solved { "solved" } else { "failed" },
        );
    }
    solved_times.sort_by(f64::total_cmp);
    if let Some(m) = solved_times.get(solved_times.len() / 2) {
        println!("median over {} solved queries: {m:.1} ms", solved_times.len());
    }
    Ok(())
}
