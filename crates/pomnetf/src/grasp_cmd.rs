//! `pomnetf grasps` and `pomnetf render grasps`: antipodal grasps of the Panda hand on an object
//! (`pomnetf_kinematics::grasp`), as JSON or drawn in three views.

use std::path::PathBuf;

use clap::Args;
use clap::builder::RangedU64ValueParser;
use pomnetf_geometry::cache::Status;
use pomnetf_geometry::math::Real;
use pomnetf_geometry::{Object, Pose};
use pomnetf_kinematics::grasp::{
    self, Grasp, GraspConfig, Gripper, cached_grasps, sample_grasps_seeded,
};
use serde_json::{Value, json};

use crate::{Collision, load_object};

/// What both commands share: the object and the sampler's inputs.
#[derive(Debug, Args)]
pub(crate) struct GraspInput {
    /// A built-in object name or an .obj/.stl mesh file.
    #[arg(long)]
    object: String,
    /// Seed of the sampler.
    #[arg(long, default_value_t = 0)]
    seed: u64,
    /// Collision geometry of mesh objects (what the hand must miss).
    #[arg(long, value_enum, default_value_t = Collision::Hull)]
    collision: Collision,
    /// Surface points the sampler draws (more points, more grasps, more time).
    #[arg(long, default_value_t = GraspConfig::default().n_points,
          value_parser = RangedU64ValueParser::<usize>::new().range(1..))]
    points: usize,
    /// A folder holding one cache file per object (`<name>.grasps.json`): reused when the
    /// object, sampler settings and seed match, rewritten otherwise. Without it nothing is
    /// cached.
    #[arg(long)]
    cache: Option<PathBuf>,
}

/// `pomnetf grasps`.
#[derive(Debug, Args)]
pub(crate) struct GraspsArgs {
    #[command(flatten)]
    input: GraspInput,
    /// How many grasps to print, best first.
    #[arg(long, default_value_t = 32,
          value_parser = RangedU64ValueParser::<usize>::new().range(1..))]
    n: usize,
}

/// `pomnetf render grasps`.
#[derive(Debug, Args)]
pub(crate) struct RenderGraspsArgs {
    #[command(flatten)]
    input: GraspInput,
    /// How many grasps to draw, best first.
    #[arg(long, default_value_t = 8,
          value_parser = RangedU64ValueParser::<usize>::new().range(1..))]
    n: usize,
    /// The picture: .png or .svg.
    #[arg(long)]
    out: PathBuf,
}

/// The object, its grasps (all of them, best first) and the cache's report.
struct Sampled {
    object: Object,
    cfg: GraspConfig,
    grasps: Vec<Grasp>,
    cache: Value,
}

fn sample(input: &GraspInput) -> anyhow::Result<Sampled> {
    let object = load_object(&input.object, input.collision)?;
    let gripper = Gripper::panda();
    let cfg = GraspConfig { n_points: input.points, ..GraspConfig::default() };
    let (grasps, cache) = match &input.cache {
        Some(dir) => {
            let cached = cached_grasps(dir, &object, &gripper, &cfg, input.seed)?;
            let status = match cached.status {
                Status::Reused => "reused",
                Status::Created => "created",
                Status::Replaced(_) => "replaced",
            };
            let report = json!({ "path": cached.path.display().to_string(), "status": status });
            (cached.grasps, report)
        }
        None => (sample_grasps_seeded(&object, &gripper, &cfg, input.seed), Value::Null),
    };
    Ok(Sampled { object, cfg, grasps, cache })
}

/// `pomnetf grasps`: the best `n` grasps as JSON, poses of the tcp in the object frame.
pub(crate) fn run_grasps(args: &GraspsArgs) -> anyhow::Result<Value> {
    let Sampled { object, cfg, grasps, cache } = sample(&args.input)?;
    let shown: Vec<Value> = grasps.iter().take(args.n).enumerate().map(grasp_json).collect();
    let offset = object.obj_from_file.translation.vector;
    Ok(json!({
        "object": object.name,
        "source": object.source.display().to_string(),
        "obj_from_file_xyz": [offset.x, offset.y, offset.z],
        "frame": "tcp in the object frame: z approach, y closing axis, origin between the pads",
        "gripper": "panda",
        "seed": args.input.seed,
        "config": serde_json::to_value(&cfg)?,
        "center_of_mass": grasp::center_of_mass(&object).coords.as_slice(),
        "cache": cache,
        "n_found": grasps.len(),
        "grasps": shown,
    }))
}

/// `pomnetf render grasps`: the object with its best `n` grasps in three views.
pub(crate) fn run_render(args: &RenderGraspsArgs) -> anyhow::Result<Value> {
    let Sampled { object, grasps, cache, .. } = sample(&args.input)?;
    let shown = &grasps[..grasps.len().min(args.n)];
    crate::grasp_render::render_grasps(&object, &Gripper::panda(), shown, grasps.len(), &args.out)?;
    Ok(json!({
        "out": args.out.display().to_string(),
        "object": object.name,
        "cache": cache,
        "n_found": grasps.len(),
        "drawn": shown.len(),
        "best_score": shown.first().map(|g| g.score),
    }))
}

fn grasp_json((rank, grasp): (usize, &Grasp)) -> Value {
    let iso = &grasp.obj_from_grasp;
    let pose = Pose::from_isometry(iso);
    let q = iso.rotation;
    let point = |p: &pomnetf_geometry::math::Point3<Real>| [p.x, p.y, p.z];
    json!({
        "rank": rank,
        "position": [pose.x, pose.y, pose.z],
        "quaternion_wxyz": [q.w, q.i, q.j, q.k],
        "rpy": [pose.roll, pose.pitch, pose.yaw],
        "width": grasp.width,
        "span": grasp.span(),
        "opening": grasp.opening,
        "score": grasp.score,
        "contacts": [point(&grasp.contacts[0]), point(&grasp.contacts[1])],
        "contact_angles": grasp.contact_angles,
        "com_distance": grasp.com_distance,
    })
}
