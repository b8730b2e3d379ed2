//! Diagnostic: for each case of a reproduce run's scene, whether the arm can hold the object at
//! its start and at its goal ([`pomnetf_plan::hold_at`]), crossed with each method's outcome.
//!
//! `cargo run --release -p pomnetf-bench --example hold_ends -- <run dir> <scene name or file> [methods...]`

use std::path::PathBuf;

use anyhow::Context;
use pomnetf_bench::case_file::CaseFile;
use pomnetf_geometry::{Object, Scene};
use pomnetf_kinematics::Robot;
use pomnetf_kinematics::grasp::{GraspConfig, Gripper, sample_grasps_seeded};
use pomnetf_plan::{HoldConfig, hold_at};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

fn main() -> anyhow::Result<()> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    anyhow::ensure!(args.len() >= 2, "usage: hold_ends <run dir> <scene> [methods...]");
    let dir = PathBuf::from(&args[0]);
    let scene = Scene::resolve(&args[1])?;
    let scene_name = &scene.name;
    let cases_path = dir.join("cases").join(format!("{scene_name}.json"));
    let cases: CaseFile = serde_json::from_slice(
        &std::fs::read(&cases_path).with_context(|| format!("{}", cases_path.display()))?,
    )?;
    let robot = Robot::panda();
    let objects: Vec<Object> =
        cases.objects.iter().map(|o| Object::builtin(&o.name)).collect::<Result<_, _>>()?;
    let grasps: Vec<_> = objects
        .iter()
        .map(|o| sample_grasps_seeded(o, &Gripper::panda(), &GraspConfig::default(), 0))
        .collect();
    let mut rng = ChaCha8Rng::seed_from_u64(0);
    let cfg = HoldConfig::default();
    let held: Vec<(bool, bool)> = cases
        .queries
        .iter()
        .map(|q| {
            let (o, g) = (&objects[q.object], &grasps[q.object]);
            let s = hold_at(&scene, o, &robot, g, &q.start, &cfg, &mut rng).is_some();
            let e = hold_at(&scene, o, &robot, g, &q.goal, &cfg, &mut rng).is_some();
            (s, e)
        })
        .collect();
    let both = held.iter().filter(|(s, e)| *s && *e).count();
    println!("{scene_name}: {} cases, both ends held {both}", held.len());
    for m in &args[2..] {
        let path = dir.join("results").join(format!("{scene_name}-{m}.json"));
        let v: serde_json::Value = serde_json::from_slice(&std::fs::read(&path)?)?;
        let recs = v["records"].as_array().context("records")?;
        let (mut ok_held, mut ok_not, mut fail_held, mut fail_not) = (0, 0, 0, 0);
        for (r, (s, e)) in recs.iter().zip(&held) {
            let solved = r["solved"].as_bool().unwrap_or(false);
            match (solved, *s && *e) {
                (true, true) => ok_held += 1,
                (true, false) => ok_not += 1,
                (false, true) => fail_held += 1,
                (false, false) => fail_not += 1,
            }
        }
        println!(
            "  {m}: solved {ok_held} held + {ok_not} not held; failed {fail_held} held + \
             {fail_not} not held; SR over held {:.1}%",
            100.0 * ok_held as f64 / both.max(1) as f64
        );
    }
    Ok(())
}
