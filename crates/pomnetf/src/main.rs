//! `pomnetf`: the command-line program. Each command prints JSON on stdout and, on failure, one
//! clear error on stderr with a non-zero exit code.

use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::Context;
use clap::{Parser, Subcommand};
use serde_json::{Value, json};

/// mimalloc: candle allocates fresh buffers per op; this cut a full-size training step by 14%.
#[global_allocator]
static GLOBAL: mimalloc::MiMalloc = mimalloc::MiMalloc;

mod data_cmd;
mod field_cmd;
mod field_eval;
mod field_render;
mod grasp_cmd;
mod grasp_render;
mod inputs;
mod kin_cmd;
mod object_cmd;
mod plan_cmd;
mod plan_render;
mod plots;
mod render;
mod replay_cmd;
mod report;
mod rest_cmd;

pub(crate) use inputs::{Collision, load_object, load_objects, load_scene, parse_pose, read_poses};

#[derive(Debug, Parser)]
#[command(
    name = "pomnetf",
    version,
    about = "Prehensile object manipulation with neural time fields"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Clearance d and speed S* (Eq. 11) of an object at each pose of a list.
    Speed {
        /// A built-in scene (tabletop, u_tunnel, cabinet) or a scene TOML file.
        #[arg(long)]
        scene: String,
        /// A built-in object name or an .obj/.stl mesh file.
        #[arg(long)]
        object: String,
        /// A JSON file holding a list of [x, y, z, roll, pitch, yaw] (meters, radians).
        #[arg(long)]
        poses: PathBuf,
        /// Collision geometry of mesh objects.
        #[arg(long, value_enum, default_value_t = Collision::Hull)]
        collision: Collision,
    },
    /// Generates a training dataset (safetensors) of start/goal pairs with their speeds.
    GenData {
        /// A built-in scene or a scene TOML file.
        #[arg(long)]
        scene: String,
        /// `seen`, `unseen`, `all`, comma-separated built-in names, or a folder of meshes.
        #[arg(long)]
        objects: String,
        /// Tuples per object.
        #[arg(long)]
        tuples: usize,
        /// Seed of the sampler.
        #[arg(long, default_value_t = 0)]
        seed: u64,
        /// A TOML file with the pair sampler's settings (see docs/formats.md).
        #[arg(long)]
        sampler: Option<PathBuf>,
        /// The output file (.safetensors).
        #[arg(long)]
        out: PathBuf,
        /// Collision geometry of mesh objects.
        #[arg(long, value_enum, default_value_t = Collision::Hull)]
        collision: Collision,
        #[command(flatten)]
        reach: kin_cmd::DataReachArgs,
    },
    /// Trains a time field (generating its dataset in --out, or reusing it).
    Train {
        /// A built-in scene or a scene TOML file.
        #[arg(long)]
        scene: String,
        /// `seen`, `unseen`, `all`, comma-separated built-in names, or a folder of meshes.
        #[arg(long)]
        objects: String,
        /// The loss variant (overrides the config's).
        #[arg(long, value_enum)]
        variant: Option<VariantArg>,
        /// A TOML file with `[data]` and `[train]` tables (see docs/formats.md).
        #[arg(long)]
        config: Option<PathBuf>,
        /// Tuples per object (overrides the config's).
        #[arg(long)]
        tuples: Option<usize>,
        /// Dataset seed (overrides the config's).
        #[arg(long)]
        seed: Option<u64>,
        /// The checkpoint folder.
        #[arg(long)]
        out: PathBuf,
        /// Continue from the checkpoint in --out.
        #[arg(long)]
        resume: bool,
        /// Collision geometry of mesh objects.
        #[arg(long, value_enum, default_value_t = Collision::Hull)]
        collision: Collision,
        #[command(flatten)]
        reach: kin_cmd::DataReachArgs,
    },
    /// Queries a trained field.
    Field {
        #[command(subcommand)]
        command: FieldCommand,
    },
    /// Forward kinematics: the pose of every link frame of a robot at a configuration.
    Fk(kin_cmd::FkArgs),
    /// Inverse kinematics: a configuration putting the tool frame at a target pose.
    Ik(kin_cmd::IkArgs),
    /// The reachability map of a robot in a scene (IK_r of Eq. 11): its share and build time.
    Reach(kin_cmd::ReachArgs),
    /// Scene inspection.
    Scene {
        #[command(subcommand)]
        command: SceneCommand,
    },
    /// Pictures.
    Render {
        #[command(subcommand)]
        command: RenderCommand,
    },
    /// Scored antipodal grasps of the Panda hand on an object (tcp poses in the object frame).
    Grasps(grasp_cmd::GraspsArgs),
    /// Plans one query with a trained field: object path (Eq. 13), OManip with regrasps (Alg. 1),
    /// RMP smoothing and validation; the plan JSON to --out, a summary on stdout. With --case,
    /// replays a case of a reproduce run as the table planned it, beside the run's record.
    Plan(plan_cmd::PlanArgs),
    /// Seeded stable rests of an object on the scene's supports: poses, supports, faces.
    Placements(rest_cmd::PlacementsArgs),
    /// Object geometry.
    Object {
        #[command(subcommand)]
        command: object_cmd::ObjectCommand,
    },
}

/// The loss variants of `pomnetf train`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
enum VariantArg {
    /// Eq. 12 with Dirichlet energy and the progressive schedule (the paper's method).
    PomNetf,
    /// Eq. 12 alone.
    Ntfields,
    /// Eq. 12 on the viscous speed (Laplacian of tau) with the progressive schedule.
    PNtfields,
}

#[derive(Debug, Subcommand)]
enum FieldCommand {
    /// T, the speeds at both ends and both gradients for pose pairs.
    Query {
        /// A checkpoint folder written by `pomnetf train`.
        #[arg(long)]
        checkpoint: PathBuf,
        /// A built-in object name or an .obj/.stl mesh file.
        #[arg(long)]
        object: String,
        /// A JSON list of [[x, y, z, roll, pitch, yaw], [x, y, z, roll, pitch, yaw]] pairs.
        #[arg(long)]
        pairs: PathBuf,
    },
    /// Object paths by the flow (Eq. 13) on seeded random queries, checked by the shared
    /// validator, beside the straight line: success rate, lengths, flow time.
    Eval(field_eval::EvalArgs),
}

#[derive(Debug, Subcommand)]
enum SceneCommand {
    /// The resolved scene as JSON: bounds, robot base, speed constants, every obstacle.
    Show {
        /// A built-in scene or a scene TOML file.
        #[arg(long)]
        scene: String,
    },
}

#[derive(Debug, Subcommand)]
enum RenderCommand {
    /// Three orthographic views of an object with its best grasps (palm and finger boxes).
    Grasps(grasp_cmd::RenderGraspsArgs),
    /// Three orthographic views of a plan: the object's path and outlines, the regrasp poses,
    /// the arm at a few configurations, in its scene.
    Plan(plan_render::RenderPlanArgs),
    /// Three orthographic views of a scene, with an object drawn at the given poses or at
    /// sampled stable rests.
    Scene {
        /// A built-in scene or a scene TOML file.
        #[arg(long)]
        scene: String,
        /// A built-in object name or an .obj/.stl mesh file.
        #[arg(long, requires = "drawn")]
        object: Option<String>,
        /// A JSON file holding a list of [x, y, z, roll, pitch, yaw].
        #[arg(long, requires = "object", group = "drawn")]
        poses: Option<PathBuf>,
        /// Draws this many seeded stable rests of the object (see `pomnetf placements`).
        #[arg(long, requires = "object", group = "drawn")]
        placements: Option<usize>,
        /// Seed of the rests drawn with --placements.
        #[arg(long, default_value_t = 0, requires = "placements")]
        seed: u64,
        /// The picture: .png or .svg.
        #[arg(long)]
        out: PathBuf,
        /// Collision geometry of mesh objects (what is drawn).
        #[arg(long, value_enum, default_value_t = Collision::Hull)]
        collision: Collision,
    },
    /// A heat map of a trained field's T over a plane for a fixed goal, beside S* there.
    Field {
        /// A checkpoint folder written by `pomnetf train`.
        #[arg(long)]
        checkpoint: PathBuf,
        /// A built-in object name or an .obj/.stl mesh file.
        #[arg(long)]
        object: String,
        /// The scene (default: the checkpoint's, when built in).
        #[arg(long)]
        scene: Option<String>,
        /// The goal pose `x,y,z,roll,pitch,yaw`; the plane's poses take its orientation.
        #[arg(long, allow_hyphen_values = true)]
        goal: String,
        /// The plane: `x=..`, `y=..` or `z=..` (meters).
        #[arg(long)]
        slice: field_render::Slice,
        /// Cells per side of the heat map.
        #[arg(long, default_value_t = 80)]
        cells: usize,
        /// The picture (.png).
        #[arg(long)]
        out: PathBuf,
    },
}

fn main() -> ExitCode {
    // Training allocates and frees megabytes per op; keep them rather than re-faulting pages.
    pomnetf_field::alloc::retain_freed_memory();
    let cli = Cli::parse();
    match run(cli.command) {
        Ok(value) => {
            println!("{}", serde_json::to_string_pretty(&value).expect("JSON values serialize"));
            ExitCode::SUCCESS
        }
        Err(err) => {
            eprintln!("error: {err:#}");
            ExitCode::FAILURE
        }
    }
}

fn run(command: Command) -> anyhow::Result<Value> {
    match command {
        Command::Grasps(args) => grasp_cmd::run_grasps(&args),
        Command::Plan(args) => plan_cmd::run_plan(&args),
        Command::Render { command: RenderCommand::Grasps(args) } => grasp_cmd::run_render(&args),
        Command::Render { command: RenderCommand::Plan(args) } => {
            plan_render::run_render_plan(&args)
        }
        Command::Speed { scene, object, poses, collision } => {
            data_cmd::speed(&scene, &object, &poses, collision)
        }
        Command::GenData { scene, objects, tuples, seed, sampler, out, collision, reach } => {
            data_cmd::gen_data(
                &scene,
                &objects,
                tuples,
                seed,
                sampler.as_deref(),
                &out,
                collision,
                &reach,
            )
        }
        Command::Render {
            command: RenderCommand::Field { checkpoint, object, scene, goal, slice, cells, out },
        } => {
            let meta = pomnetf_field::checkpoint::read_meta(&checkpoint)?;
            let scene = load_scene(scene.as_deref().unwrap_or(&meta.scene))?;
            pomnetf_bench::planners::check_checkpoint(&checkpoint, &meta, &scene, None)?;
            let object = load_object(&object, Collision::Hull)?;
            let goal = parse_pose(&goal).context("--goal")?;
            field_render::render_field(&checkpoint, &scene, &object, &goal, slice, cells, &out)?;
            Ok(
                json!({ "out": out.display().to_string(), "scene": scene.name, "object": object.name }),
            )
        }
        Command::Train {
            scene,
            objects,
            variant,
            config,
            tuples,
            seed,
            out,
            resume,
            collision,
            reach,
        } => {
            let scene = load_scene(&scene)?;
            let objects = load_objects(&objects, collision)?;
            let reach = reach.load(&scene)?;
            field_cmd::run_train(&field_cmd::TrainArgs {
                scene: &scene,
                objects: &objects,
                reach: reach.as_ref(),
                variant: variant.map(|v| match v {
                    VariantArg::PomNetf => pomnetf_field::train::Variant::PomNetf,
                    VariantArg::Ntfields => pomnetf_field::train::Variant::Ntfields,
                    VariantArg::PNtfields => pomnetf_field::train::Variant::PNtfields,
                }),
                config: config.as_deref(),
                tuples,
                seed,
                out: &out,
                resume,
            })
        }
        Command::Field { command: FieldCommand::Query { checkpoint, object, pairs } } => {
            field_cmd::run_query(&checkpoint, &load_object(&object, Collision::Hull)?, &pairs)
        }
        Command::Field { command: FieldCommand::Eval(args) } => field_eval::run_eval(&args),
        Command::Fk(args) => kin_cmd::run_fk(&args),
        Command::Ik(args) => kin_cmd::run_ik(&args),
        Command::Reach(args) => kin_cmd::run_reach(&args),
        Command::Scene { command: SceneCommand::Show { scene } } => {
            Ok(report::scene_json(&load_scene(&scene)?))
        }
        Command::Placements(args) => rest_cmd::run_placements(&args),
        Command::Object { command } => object_cmd::run(&command),
        Command::Render {
            command: RenderCommand::Scene { scene, object, poses, placements, seed, out, collision },
        } => {
            let scene = load_scene(&scene)?;
            let placed_object = object.as_deref().map(|o| load_object(o, collision)).transpose()?;
            let pose_list = match (&placed_object, placements) {
                (Some(object), Some(n)) => rest_cmd::sampled_poses(&scene, object, n, seed)?,
                _ => poses.as_deref().map(read_poses).transpose()?.unwrap_or_default(),
            };
            let path = placements.is_none();
            let placed: Vec<render::Placed<'_>> = placed_object
                .iter()
                .map(|object| render::Placed { object, poses: &pose_list, path })
                .collect();
            render::render_scene(&scene, &placed, &out)?;
            Ok(
                json!({ "out": out.display().to_string(), "scene": scene.name, "poses": pose_list.len() }),
            )
        }
    }
}
