//! The cost of the arm's collision check: the built-in Panda against another description of
//! it (an earlier `panda.urdf`, or your own shapes for the same arm), side by side in one run,
//! on the same seeded configurations in the tabletop scene.
//!
//! `cargo run --release -p pomnetf-kinematics --example collision_cost -- <other.urdf>
//! [--allowed-pairs]` (the other robot with the built-in Panda's allowed pairs; else with the
//! pair rule alone, as any URDF file loads) prints, per robot, the time of one `check_q` (first contact, links against obstacles, then
//! against links) and the share of configurations found in contact.

use std::hint::black_box;
use std::path::Path;
use std::time::Instant;

use pomnetf_geometry::Scene;
use pomnetf_kinematics::collision::{CollisionWorkspace, check_q};
use pomnetf_kinematics::{CollisionConfig, LoadOptions, Robot};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let other = std::env::args().nth(1).ok_or("usage: collision_cost <other.urdf>")?;
    let ours = Robot::panda();
    let mut other = Robot::from_urdf_file(Path::new(&other), &LoadOptions::default())?;
    if std::env::args().any(|a| a == "--allowed-pairs") {
        other = other.with_allowed_pairs(&pomnetf_kinematics::urdf::PANDA_ALLOWED_PAIRS)?;
    }
    let scene = Scene::builtin("tabletop")?;
    let mut rng = ChaCha8Rng::seed_from_u64(2);
    let qs: Vec<Vec<f64>> = (0..4096).map(|_| ours.random_q(&mut rng)).collect();
    let cfg = CollisionConfig::default();
    let time = |robot: &Robot| {
        let mut ws = CollisionWorkspace::new(robot);
        let mut hits = 0;
        let started = Instant::now();
        for _ in 0..5 {
            for q in &qs {
                hits += usize::from(
                    black_box(check_q(robot, &scene, q, None, &cfg, &mut ws)).is_some(),
                );
            }
        }
        (
            started.elapsed().as_secs_f64() / (5 * qs.len()) as f64,
            hits as f64 / (5 * qs.len()) as f64,
        )
    };
    // Interleaved, three rounds each, so that load on the machine falls on both alike.
    let mut rows = [(f64::INFINITY, 0.0), (f64::INFINITY, 0.0)];
    for _ in 0..3 {
        for (row, robot) in rows.iter_mut().zip([&ours, &other]) {
            let (t, share) = time(robot);
            *row = (row.0.min(t), share);
        }
    }
    for (name, (t, share)) in ["built-in", "other"].iter().zip(rows) {
        println!(
            "{name:9} {:7.2} us per check_q, {:5.1}% of configurations in contact",
            t * 1e6,
            share * 100.0
        );
    }
    println!("ratio built-in / other: {:.2}", rows[0].0 / rows[1].0);
    Ok(())
}
