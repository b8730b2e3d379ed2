//! `pomnetf train` and `pomnetf field query`.

use std::path::Path;

use anyhow::{Context, bail};
use pomnetf_field::eval::FieldEvaluator;
use pomnetf_field::train::{TrainConfig, Variant, train};
use pomnetf_geometry::dataset::DatasetConfig;
use pomnetf_geometry::sample::PairSamplerConfig;
use pomnetf_geometry::{Object, Pose, Reachability, Scene, TimeField};
use serde::Deserialize;
use serde_json::{Value, json};

/// A training config file: `[data]` (dataset settings) and `[train]` (trainer and `[train.model]`).
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct TrainFile {
    #[serde(default)]
    data: Option<DatasetConfig>,
    #[serde(default)]
    train: TrainConfig,
}

/// The settings of `pomnetf train`.
pub(crate) struct TrainArgs<'a> {
    pub(crate) scene: &'a Scene,
    pub(crate) objects: &'a [Object],
    pub(crate) reach: &'a dyn Reachability,
    pub(crate) variant: Option<Variant>,
    pub(crate) config: Option<&'a Path>,
    pub(crate) tuples: Option<usize>,
    pub(crate) seed: Option<u64>,
    pub(crate) out: &'a Path,
    pub(crate) resume: bool,
}

/// Trains a field into `out` (generating the dataset there, or reusing it when its inputs are
/// unchanged), then writes the loss curve and a report.
pub(crate) fn run_train(args: &TrainArgs<'_>) -> anyhow::Result<Value> {
    let file = match args.config {
        Some(path) => {
            let text =
                std::fs::read_to_string(path).with_context(|| format!("{}", path.display()))?;
            toml::from_str::<TrainFile>(&text)
                .with_context(|| format!("{}: not a training config", path.display()))?
        }
        None => TrainFile { data: None, train: TrainConfig::default() },
    };
    let mut cfg = file.train;
    if let Some(v) = args.variant {
        cfg.variant = v;
    }
    let mut data_cfg = file.data.unwrap_or(DatasetConfig {
        tuples_per_object: 10_000,
        seed: 0,
        sampler: PairSamplerConfig::default(),
    });
    if let Some(t) = args.tuples {
        data_cfg.tuples_per_object = t;
    }
    if let Some(s) = args.seed {
        data_cfg.seed = s;
    }
    if data_cfg.tuples_per_object == 0 {
        bail!("the dataset needs at least one tuple per object");
    }
    std::fs::create_dir_all(args.out).with_context(|| format!("{}", args.out.display()))?;
    let data_path = args.out.join("data.safetensors");
    let (data, status) = pomnetf_bench::fixture::dataset_for(
        args.scene,
        args.objects,
        args.reach,
        &data_cfg,
        &data_path,
        &pomnetf_bench::progress::Bars::new(),
    )?;
    let reused = status == pomnetf_geometry::cache::Status::Reused;
    let report = train(
        args.scene,
        &data,
        &cfg,
        args.out,
        args.resume,
        &pomnetf_bench::progress::Bars::new(),
    )?;
    let curve = args.out.join("loss.png");
    let title = format!("{} on {}: {:?}", args.scene.name, data.header.objects.len(), cfg.variant);
    crate::plots::loss_curve(&report.log, &title.replace(": ", " objects, "), &curve)?;
    let first = report.log.first().map(|r| r.loss);
    let last = report.log.last().map(|r| r.loss);
    let summary = json!({
        "checkpoint": args.out.display().to_string(),
        "scene": args.scene.name,
        "objects": data.header.objects.iter().map(|o| o.name.clone()).collect::<Vec<_>>(),
        "variant": cfg.variant,
        "dataset": {
            "path": data_path.display().to_string(),
            "tuples": data.len(),
            "reused": reused,
            "reachability": data.header.reachability,
        },
        "steps": report.steps,
        "train_seconds": report.seconds,
        "steps_per_second": report.steps_per_second,
        "skipped_tuples": report.skipped_tuples,
        "rollbacks": report.rollbacks,
        "loss_first": first,
        "loss_last": last,
        "validation": report.validation,
        "loss_curve": curve.display().to_string(),
        "loss_csv": args.out.join("loss.csv").display().to_string(),
    });
    let report_path = args.out.join("report.json");
    let text = serde_json::to_string_pretty(&summary).expect("JSON values serialize");
    pomnetf_geometry::cache::write_atomic(&report_path, text.as_bytes())
        .with_context(|| format!("{}", report_path.display()))?;
    Ok(summary)
}

/// Reads a JSON list of pose pairs `[[x, y, z, roll, pitch, yaw], [..]]`.
fn read_pairs(path: &Path) -> anyhow::Result<(Vec<Pose>, Vec<Pose>)> {
    let text = std::fs::read_to_string(path).with_context(|| format!("{}", path.display()))?;
    let pairs: Vec<[[f64; 6]; 2]> = serde_json::from_str(&text).with_context(|| {
        format!(
            "{}: expected a list of [[x, y, z, roll, pitch, yaw], [x, y, z, roll, pitch, yaw]]",
            path.display()
        )
    })?;
    let starts: Vec<Pose> = pairs.iter().map(|p| Pose::from_array(p[0])).collect();
    let goals: Vec<Pose> = pairs.iter().map(|p| Pose::from_array(p[1])).collect();
    pomnetf_geometry::error::check_poses_finite(&starts)
        .with_context(|| format!("{}: starts", path.display()))?;
    pomnetf_geometry::error::check_poses_finite(&goals)
        .with_context(|| format!("{}: goals", path.display()))?;
    Ok((starts, goals))
}

/// T, the speeds at both ends and both gradients for each pair, by the fast evaluator.
pub(crate) fn run_query(checkpoint: &Path, object: &Object, pairs: &Path) -> anyhow::Result<Value> {
    let evaluator = FieldEvaluator::load(checkpoint)?;
    let field = evaluator.bind(object.cloud())?;
    let (starts, goals) = read_pairs(pairs)?;
    let mut out = vec![pomnetf_geometry::TimeSample::default(); starts.len()];
    field.eval_batch(&starts, &goals, &mut out);
    let metric = field.metric();
    let results: Vec<Value> = out
        .iter()
        .map(|s| {
            json!({
                "time": s.time,
                "speed_start": s.speed_start(&metric),
                "speed_goal": s.speed_goal(&metric),
                "grad_start": s.grad_start,
                "grad_goal": s.grad_goal,
            })
        })
        .collect();
    Ok(
        json!({ "checkpoint": checkpoint.display().to_string(), "object": object.name, "results": results }),
    )
}
