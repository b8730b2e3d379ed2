//! `pomnetf speed` and `pomnetf gen-data`: the speed S* of Eq. 11 at given poses, and a
//! training dataset of start/goal pairs.

use std::path::Path;
use std::time::Instant;

use anyhow::{Context, bail};
use pomnetf_geometry::dataset::{self, DatasetConfig};
use pomnetf_geometry::sample::PairSamplerConfig;
use pomnetf_geometry::speed::speed_batch;
use pomnetf_geometry::{AlwaysReachable, SpeedSample};
use serde_json::{Value, json};

use crate::inputs::{Collision, load_object, load_objects, load_scene, read_poses};
use crate::{kin_cmd, report};

pub(crate) fn speed(
    scene: &str,
    object: &str,
    poses_path: &Path,
    collision: Collision,
) -> anyhow::Result<Value> {
    let scene = load_scene(scene)?;
    let object = load_object(object, collision)?;
    let poses = read_poses(poses_path)?;
    let mut out = vec![SpeedSample::default(); poses.len()];
    let mut scratch = Vec::new();
    speed_batch(&scene, &object, &AlwaysReachable, &poses, &mut out, &mut scratch);
    let results: Vec<Value> = poses
        .iter()
        .zip(&out)
        .map(|(p, s)| {
            json!({
                "pose": p.to_array(),
                "distance": report::finite_or_null(s.distance),
                "reach": s.reach,
                "speed": s.speed,
                "valid": s.is_valid(),
            })
        })
        .collect();
    Ok(json!({
        "scene": scene.name,
        "object": object.name,
        "reachability": "always",
        "speed_constants": { "d_min": scene.speed.d_min, "d_max": scene.speed.d_max, "s_const": scene.speed.s_const },
        "results": results,
    }))
}

#[allow(clippy::too_many_arguments, reason = "one argument per flag of `pomnetf gen-data`")]
pub(crate) fn gen_data(
    scene: &str,
    objects: &str,
    tuples: usize,
    seed: u64,
    sampler: Option<&Path>,
    out: &Path,
    collision: Collision,
    reach: &kin_cmd::DataReachArgs,
) -> anyhow::Result<Value> {
    if tuples == 0 {
        bail!("--tuples must be at least 1");
    }
    let scene = load_scene(scene)?;
    let objects = load_objects(objects, collision)?;
    let sampler = match sampler {
        Some(path) => {
            let text =
                std::fs::read_to_string(path).with_context(|| format!("{}", path.display()))?;
            toml::from_str::<PairSamplerConfig>(&text)
                .with_context(|| format!("{}: not a pair sampler config", path.display()))?
        }
        None => PairSamplerConfig::default(),
    };
    let cfg = DatasetConfig { tuples_per_object: tuples, seed, sampler };
    let reach = reach.load(&scene)?;
    let started = Instant::now();
    let data = dataset::generate(
        &scene,
        &objects,
        reach.as_ref(),
        &cfg,
        &pomnetf_bench::progress::Bars::new(),
    );
    let generate_s = started.elapsed().as_secs_f64();
    dataset::write(out, &data)?;
    Ok(json!({
        "out": out.display().to_string(),
        "scene": scene.name,
        "objects": objects.iter().map(|o| o.name.clone()).collect::<Vec<_>>(),
        "tuples": data.len(),
        "reachability": data.header.reachability,
        "valid_start_fraction": data.header.valid_start_fraction,
        "valid_goal_fraction": data.header.valid_goal_fraction,
        "generate_seconds": generate_s,
        "tuples_per_second": data.len() as f64 / generate_s.max(1e-9),
    }))
}
