//! The sampling baselines on the built-in scenes: success rate, median time and median path
//! length of RRT-Connect and JIST over seeded queries (Table I's baseline rows).
//!
//! `cargo run --release -p pomnetf-bench --example baselines_table -- [queries] [time limit s]`
//! (defaults: 50 queries per scene, 10 s). The queries are `cases::random_queries` with seed 1,
//! the sugar box, every pose valid (reachability not filtered), starts and goals at least
//! 0.2 m apart; grasps by `sample_grasps_seeded` with seed 0.

use std::time::Instant;

use pomnetf_baselines::{Jist, JistConfig, RrtConnect, RrtConnectConfig};
use pomnetf_bench::cases::random_queries;
use pomnetf_geometry::{AlwaysReachable, Object, Real, Scene};
use pomnetf_kinematics::Robot;
use pomnetf_kinematics::grasp::{GraspConfig, Gripper, sample_grasps_seeded};
use pomnetf_plan::{Limits, Planner, Problem};

fn main() -> anyhow::Result<()> {
    let mut args = std::env::args().skip(1);
    let n: usize = args.next().map_or(Ok(50), |a| a.parse())?;
    let time_s: Real = args.next().map_or(Ok(10.0), |a| a.parse())?;
    let objects = vec![Object::builtin("004_sugar_box")?];
    let grasps = sample_grasps_seeded(&objects[0], &Gripper::panda(), &GraspConfig::default(), 0);
    let robot = Robot::panda();
    let planners: Vec<Box<dyn Planner>> = vec![
        Box::new(RrtConnect::new(RrtConnectConfig::default())?),
        Box::new(Jist::new(JistConfig::default())?),
    ];
    println!("{n} queries per scene, time limit {time_s} s, object {}", objects[0].name);
    println!(
        "{:<10} {:<12} {:>6} {:>10} {:>10} {:>12} {:>10}",
        "scene", "planner", "SR %", "median s", "mean s", "median len m", "wall s"
    );
    for scene_name in pomnetf_geometry::scene::BUILTIN_SCENES {
        let scene = Scene::builtin(scene_name)?;
        let queries = random_queries(&scene, &objects, &AlwaysReachable, n, 1, 0.2);
        for planner in &planners {
            let wall = Instant::now();
            let (mut times, mut lengths) = (Vec::new(), Vec::new());
            for q in &queries {
                let problem = Problem::new(&scene, &objects[0], &robot, &grasps, q.start, q.goal)?
                    .with_limits(Limits { time_s })?;
                let outcome = planner.plan(&problem)?;
                if let Some(plan) = outcome.plan() {
                    times.push(plan.stats.timings.total_s);
                    lengths.push(plan.stats.object_translation);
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
