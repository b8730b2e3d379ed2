//! `pomnetf placements`: seeded stable rests of an object on a scene's supports
//! (`pomnetf_geometry::placement`), and the rests `pomnetf render scene --placements` draws.

use std::path::PathBuf;

use anyhow::{Context, bail};
use clap::Args;
use pomnetf_geometry::{Object, Placement, Pose, RestConfig, Rests, Scene};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use serde_json::{Value, json};

use crate::{Collision, load_object, load_scene};

/// `pomnetf placements`.
#[derive(Debug, Args)]
pub(crate) struct PlacementsArgs {
    /// A built-in scene (tabletop, u_tunnel, cabinet) or a scene TOML file.
    #[arg(long)]
    scene: String,
    /// A built-in object name or an .obj/.stl mesh file.
    #[arg(long)]
    object: String,
    /// How many rests to draw (fewer when the sampler's draws run out).
    #[arg(long, default_value_t = 10)]
    n: usize,
    /// Seed of the sampler.
    #[arg(long, default_value_t = 0)]
    seed: u64,
    /// Only rests on the support of this name.
    #[arg(long)]
    support: Option<String>,
    /// A TOML file with the rest settings (`RestConfig`, see docs/formats.md); defaults without.
    #[arg(long)]
    config: Option<PathBuf>,
    /// Collision geometry of mesh objects.
    #[arg(long, value_enum, default_value_t = Collision::Hull)]
    collision: Collision,
}

pub(crate) fn run_placements(args: &PlacementsArgs) -> anyhow::Result<Value> {
    let scene = load_scene(&args.scene)?;
    let object = load_object(&args.object, args.collision)?;
    let cfg = match &args.config {
        Some(path) => {
            let text =
                std::fs::read_to_string(path).with_context(|| format!("{}", path.display()))?;
            toml::from_str::<RestConfig>(&text)
                .with_context(|| format!("{}: not a rest config", path.display()))?
        }
        None => RestConfig::default(),
    };
    let rests = Rests::new(&object, &cfg)?;
    let support = match &args.support {
        Some(name) => {
            Some(scene.supports.iter().position(|s| &s.name == name).with_context(|| {
                let known: Vec<&str> = scene.supports.iter().map(|s| s.name.as_str()).collect();
                format!(
                    "--support {name}: scene `{}` has no such support (it has: {})",
                    scene.name,
                    if known.is_empty() { "none".to_string() } else { known.join(", ") }
                )
            })?)
        }
        None => None,
    };
    let mut rng = ChaCha8Rng::seed_from_u64(args.seed);
    let placements = rests.sample_where(&scene, &object, args.n, &mut rng, &mut |p| {
        support.is_none_or(|s| p.support == s)
    });
    let faces: Vec<Value> = rests
        .faces()
        .iter()
        .enumerate()
        .map(|(i, f)| {
            json!({
                "index": i,
                "normal": f.normal.as_slice(),
                "offset": f.offset,
                "area": f.area,
                "com_margin": f.com_margin,
                "required_margin": f.required_margin,
                "flat": f.flat,
            })
        })
        .collect();
    Ok(json!({
        "scene": scene.name,
        "object": object.name,
        "seed": args.seed,
        "requested": args.n,
        "center_of_mass": rests.center_of_mass().coords.as_slice(),
        "round_radius": rests.round_radius(),
        "supports": scene.supports.iter().map(|s| s.name.clone()).collect::<Vec<_>>(),
        "faces": faces,
        "placements": placements.iter().map(|p| placement_json(&scene, &rests, p)).collect::<Vec<_>>(),
    }))
}

fn placement_json(scene: &Scene, rests: &Rests, p: &Placement) -> Value {
    json!({
        "pose": p.pose.to_array(),
        "support": scene.supports[p.support].name,
        "support_index": p.support,
        "face": p.face,
        "normal": rests.faces()[p.face].normal.as_slice(),
    })
}

/// `n` seeded stable rests of `object` in `scene` (default settings), as poses.
pub(crate) fn sampled_poses(
    scene: &Scene,
    object: &Object,
    n: usize,
    seed: u64,
) -> anyhow::Result<Vec<Pose>> {
    if scene.supports.is_empty() {
        bail!("scene `{}` has no supports to draw rests on", scene.name);
    }
    let rests = Rests::new(object, &RestConfig::default())?;
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    Ok(rests.sample(scene, object, n, &mut rng).into_iter().map(|p| p.pose).collect())
}
