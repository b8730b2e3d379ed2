//! Cached artefacts: datasets and trained fields, rebuilt only when their inputs change.

use std::path::{Path, PathBuf};

use anyhow::Context;
use pomnetf_field::checkpoint;
use pomnetf_field::train::{TrainConfig, TrainReport, train};
use pomnetf_geometry::dataset::{self, Dataset, DatasetConfig};
use pomnetf_geometry::sample::PairSamplerConfig;
use pomnetf_geometry::{AlwaysReachable, Object, Reachability, Scene};

/// The dataset file of a field folder.
pub const DATA_FILE: &str = "data.safetensors";

/// The dataset at `path` when it was made from these inputs (scene, objects, reachability,
/// settings), else a copy of a sibling field folder's dataset of the same inputs, else a new
/// one written there. Returns it and whether it was reused (or copied).
pub fn dataset_for(
    scene: &Scene,
    objects: &[Object],
    reach: &dyn Reachability,
    cfg: &DatasetConfig,
    path: &Path,
    progress: bool,
) -> anyhow::Result<(Dataset, bool)> {
    let matches = |data: &Dataset| {
        let h = &data.header;
        let same_objects = h.objects.len() == objects.len()
            && h.objects
                .iter()
                .zip(objects)
                .all(|(e, o)| e.name == o.name && e.digest == o.digest());
        h.scene_digest == scene.digest()
            && same_objects
            && h.config == *cfg
            && h.reachability == reach.identity()
    };
    if let Some(data) = path.exists().then(|| dataset::read(path).ok()).flatten()
        && matches(&data)
    {
        return Ok((data, true));
    }
    // The fields of one scene (the three variants) share their data: a sibling folder's
    // dataset of the same inputs is copied, not generated again.
    let siblings = path
        .parent()
        .and_then(Path::parent)
        .and_then(|fields| std::fs::read_dir(fields).ok())
        .into_iter()
        .flatten()
        .filter_map(|e| e.ok().map(|e| e.path().join(DATA_FILE)))
        .filter(|p| p != path && p.exists());
    let mut candidates: Vec<_> = siblings.collect();
    candidates.sort();
    for other in candidates {
        if let Ok(data) = dataset::read(&other)
            && matches(&data)
        {
            let bytes = std::fs::read(&other).with_context(|| format!("{}", other.display()))?;
            pomnetf_geometry::cache::write_atomic(path, &bytes)
                .with_context(|| format!("{}", path.display()))?;
            return Ok((data, true));
        }
    }
    let bars = crate::progress::Bars::new();
    let observer: &dyn pomnetf_geometry::progress::Progress =
        if progress { &bars } else { &pomnetf_geometry::progress::Silent };
    let data = dataset::generate(scene, objects, reach, cfg, observer);
    dataset::write(path, &data)?;
    Ok((data, false))
}

/// A trained field in `dir`.
#[derive(Debug, Clone)]
pub struct TrainedField {
    /// The checkpoint folder.
    pub dir: PathBuf,
    /// The training report, when it was trained now (`None`: reused).
    pub report: Option<TrainReport>,
}

/// The field trained on `scene` and `objects` with these settings in `dir`: the checkpoint
/// there when it was trained from the same scene, objects, reachability and settings (and
/// finished), else trained now, resuming an unfinished training of the same field (its dataset
/// cached beside it as `data.safetensors`).
pub fn trained_field(
    scene: &Scene,
    objects: &[Object],
    reach: &dyn Reachability,
    data_cfg: &DatasetConfig,
    train_cfg: &TrainConfig,
    dir: &Path,
    progress: bool,
) -> anyhow::Result<TrainedField> {
    let mut resume = false;
    if let Some(state) = field_state(scene, objects, reach, data_cfg, train_cfg, dir) {
        if state.reusable() {
            return Ok(TrainedField { dir: dir.to_path_buf(), report: None });
        }
        // An interrupted training of the same field goes on from its last checkpoint.
        resume = state.same_settings && state.same_data;
    }
    std::fs::create_dir_all(dir).with_context(|| format!("{}", dir.display()))?;
    let (data, _) = dataset_for(scene, objects, reach, data_cfg, &dir.join(DATA_FILE), progress)?;
    let bars = crate::progress::Bars::new();
    let observer: &dyn pomnetf_geometry::progress::Progress =
        if progress { &bars } else { &pomnetf_geometry::progress::Silent };
    let report = train(scene, &data, train_cfg, dir, resume, observer)?;
    Ok(TrainedField { dir: dir.to_path_buf(), report: Some(report) })
}

/// Why the checkpoint in `dir` is not the field [`trained_field`] would reuse for these inputs
/// (`None`: it is), without training anything: a missing checkpoint, other settings (scene,
/// objects, trainer), an unfinished training, or a dataset of other inputs.
pub fn stale_field(
    scene: &Scene,
    objects: &[Object],
    reach: &dyn Reachability,
    data_cfg: &DatasetConfig,
    train_cfg: &TrainConfig,
    dir: &Path,
) -> Option<String> {
    let Some(state) = field_state(scene, objects, reach, data_cfg, train_cfg, dir) else {
        let meta = dir.join(checkpoint::META_FILE);
        return Some(format!("{}: no checkpoint (missing or unreadable)", meta.display()));
    };
    let mut why = Vec::new();
    if !state.same_settings {
        why.push("trained on another scene, other objects or other trainer settings");
    }
    if !state.finished {
        why.push("its training is unfinished");
    }
    if !state.same_data {
        why.push("its dataset (data.safetensors) is missing or of other inputs");
    }
    (!why.is_empty()).then(|| format!("{}: {}", dir.display(), why.join("; ")))
}

/// What [`trained_field`] compares of a checkpoint folder with its inputs.
struct FieldState {
    /// The scene, the objects and the trainer's settings are the same.
    same_settings: bool,
    /// The training reached its steps or its time budget.
    finished: bool,
    /// The cached dataset was made from the same inputs.
    same_data: bool,
}

impl FieldState {
    fn reusable(&self) -> bool {
        self.same_settings && self.finished && self.same_data
    }
}

/// The state of the checkpoint in `dir` (`None`: there is none).
fn field_state(
    scene: &Scene,
    objects: &[Object],
    reach: &dyn Reachability,
    data_cfg: &DatasetConfig,
    train_cfg: &TrainConfig,
    dir: &Path,
) -> Option<FieldState> {
    let meta = checkpoint::read_meta(dir).ok()?;
    let names: Vec<&str> = objects.iter().map(|o| o.name.as_str()).collect();
    Some(FieldState {
        same_settings: meta.scene_digest == scene.digest()
            && meta.objects.iter().map(String::as_str).eq(names.iter().copied())
            && meta.train == *train_cfg,
        finished: meta.step >= train_cfg.steps || meta.train_seconds >= train_cfg.max_seconds,
        same_data: dataset_for_matches(scene, objects, reach, data_cfg, &dir.join(DATA_FILE)),
    })
}

/// Whether the dataset at `path` was made from these inputs (its header only).
fn dataset_for_matches(
    scene: &Scene,
    objects: &[Object],
    reach: &dyn Reachability,
    cfg: &DatasetConfig,
    path: &Path,
) -> bool {
    let Ok(data) = dataset::read(path) else {
        return false;
    };
    let h = &data.header;
    h.scene_digest == scene.digest()
        && h.config == *cfg
        && h.reachability == reach.identity()
        && h.objects.len() == objects.len()
        && h.objects.iter().zip(objects).all(|(e, o)| e.name == o.name && e.digest == o.digest())
}

/// The environment variable that points the planning benches at another checkpoint folder.
pub const BENCH_FIELD_VAR: &str = "POMNETF_BENCH_FIELD";

/// The field the planning benches (`object_path`, `omanip_plan`) and the `plan_timing`
/// example plan with: the folder in [`BENCH_FIELD_VAR`] when set, else a field of `objects`
/// on `scene` trained once (1500 steps or 120 s, 10 000 tuples per object) into
/// `target/pomnetf/bench/<scene>-field` and reused.
pub fn bench_field(scene: &Scene, objects: &[Object]) -> anyhow::Result<PathBuf> {
    if let Some(dir) = std::env::var_os(BENCH_FIELD_VAR) {
        return Ok(PathBuf::from(dir));
    }
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../target/pomnetf/bench")
        .join(format!("{}-field", scene.name));
    let data =
        DatasetConfig { tuples_per_object: 10_000, seed: 0, sampler: PairSamplerConfig::default() };
    let train = TrainConfig { steps: 1500, max_seconds: 120.0, ..TrainConfig::default() };
    trained_field(scene, objects, &AlwaysReachable, &data, &train, &dir, true)?;
    Ok(dir)
}

#[cfg(test)]
mod tests;
