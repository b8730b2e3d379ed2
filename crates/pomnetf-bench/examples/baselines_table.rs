//! The sampling baselines on the built-in scenes: success rate, median time and median path
//! length of RRT-Connect and JIST over seeded queries (Table I's baseline rows).
//!
//! `cargo run --release -p pomnetf-bench --example baselines_table -- [queries] [time limit s]`
//! (defaults: 50 queries per scene, 10 s). The queries are `cases::random_queries_where` with
//! seed 1, the sugar box, starts and goals stable rests at least 0.2 m apart that the arm holds
//! (`pomnetf_plan::hold_at`; reachability not filtered otherwise); grasps by
//! `sample_grasps_seeded` with seed 0. The failures are counted by kind.

use std::time::Instant;

use pomnetf_bench::Method;
use pomnetf_bench::cases::random_queries_where;
use pomnetf_bench::planners::{PlannerSettings, planner};
use pomnetf_geometry::{AlwaysReachable, Object, Real, Scene};
use pomnetf_kinematics::Robot;
use pomnetf_kinematics::grasp::{GraspConfig, Gripper, sample_grasps_seeded};
use pomnetf_plan::{HoldConfig, Limits, PlanOutcome, Planner, Problem, hold_at};
use rand::SeedableRng;

fn main() -> anyhow::Result<()> {
    let mut args = std::env::args().skip(1);
    let n: usize = args.next().map_or(Ok(50), |a| a.parse())?;
    let time_s: Real = args.next().map_or(Ok(10.0), |a| a.parse())?;
    let objects = vec![Object::builtin("004_sugar_box")?];
    let grasps = sample_grasps_seeded(&objects[0], &Gripper::panda(), &GraspConfig::default(), 0);
    let robot = Robot::panda();
    let defaults = PlannerSettings::default();
    let planners: Vec<Box<dyn Planner>> = vec![
        planner(Method::RrtConnect, None, &defaults)?,
        planner(Method::Jist, None, &defaults)?,
    ];
    println!("{n} queries per scene, time limit {time_s} s, object {}", objects[0].name);
    println!(
        "{:<10} {:<12} {:>6} {:>10} {:>10} {:>12} {:>10}",
        "scene", "planner", "SR %", "median s", "mean s", "median len m", "wall s"
    );
    for scene_name in pomnetf_geometry::scene::BUILTIN_SCENES {
        let scene = Scene::builtin(scene_name)?;
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(1);
        let hold = HoldConfig::default();
        let mut held = |k: usize, p: &pomnetf_geometry::Pose| {
            hold_at(&scene, &objects[k], &robot, &grasps, p, &hold, &mut rng).is_some()
        };
        let queries =
            random_queries_where(&scene, &objects, &AlwaysReachable, n, 1, 0.2, &mut held);
        for planner in &planners {
            let wall = Instant::now();
            let (mut times, mut lengths) = (Vec::new(), Vec::new());
            let mut failures = std::collections::BTreeMap::<String, usize>::new();
            for q in &queries {
                let problem = Problem::new(&scene, &objects[0], &robot, &grasps, q.start, q.goal)?
                    .with_limits(Limits { time_s })?;
                let outcome = planner.plan(&problem)?;
                match &outcome {
                    PlanOutcome::Solved(plan) => {
                        times.push(plan.stats.timings.total_s);
                        lengths.push(plan.stats.object_translation);
                    }
                    PlanOutcome::Failed(f) => {
                        let kind = serde_json::to_value(&f.reason)?["kind"].to_string();
                        *failures.entry(kind).or_default() += 1;
                    }
                }
            }
            let sr = 100.0 * times.len() as Real / queries.len().max(1) as Real;
            let mean = times.iter().sum::<Real>() / times.len().max(1) as Real;
            println!(
                "{:<10} {:<12} {:>6.1} {:>10.3} {:>10.3} {:>12.3} {:>10.1}",
                scene_name,
                planner.name(),
                sr,
                median(&mut times),
                mean,
                median(&mut lengths),
                wall.elapsed().as_secs_f64()
            );
            println!("  failures: {failures:?}");
        }
    }
    Ok(())
}

fn median(values: &mut [Real]) -> Real {
    if values.is_empty() {
        return Real::NAN;
    }
    values.sort_by(Real::total_cmp);
    let mid = values.len() / 2;
    if values.len() % 2 == 1 { values[mid] } else { 0.5 * (values[mid - 1] + values[mid]) }
}
