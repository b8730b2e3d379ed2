//! Cached artefacts: datasets and trained fields, rebuilt only when their inputs change
//! (through the one cache rule, `pomnetf_geometry::cache`: a dataset's key is its header's
//! inputs, a field's its `field.toml`'s).

use std::path::{Path, PathBuf};

use anyhow::Context;
use pomnetf_field::checkpoint;
use pomnetf_field::train::{TrainConfig, TrainReport, train};
use pomnetf_geometry::cache::{Artefact, Miss, Stamp, Status};
use pomnetf_geometry::dataset::{self, Dataset, DatasetConfig};
use pomnetf_geometry::progress::Progress;
use pomnetf_geometry::sample::PairSamplerConfig;
use pomnetf_geometry::{AlwaysReachable, Object, Reachability, Scene};
use serde::{Deserialize, Serialize};

/// The dataset file of a field folder.
pub const DATA_FILE: &str = "data.safetensors";

/// The dataset header's schema ([`dataset::read`] refuses any other).
const DATASET_SCHEMA: u32 = 1;

/// The inputs a dataset was made from, as its header names them: the cache key of a dataset
/// file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
struct DatasetKey {
    scene_digest: String,
    /// Each object's name and digest.
    objects: Vec<(String, String)>,
    reachability: String,
    config: DatasetConfig,
}

/// The dataset file at `path` wanted for these inputs.
fn dataset_artefact(
    scene: &Scene,
    objects: &[Object],
    reach: &dyn Reachability,
    cfg: &DatasetConfig,
    path: &Path,
) -> Artefact<DatasetKey> {
    let key = DatasetKey {
        scene_digest: scene.digest(),
        objects: objects.iter().map(|o| (o.name.clone(), o.digest())).collect(),
        reachability: reach.identity(),
        config: cfg.clone(),
    };
    Artefact::new(path, DATASET_SCHEMA, key)
}

/// The dataset of `artefact` when its file holds one of the wanted inputs, else why not.
fn lookup_dataset(artefact: &Artefact<DatasetKey>) -> Result<Dataset, Miss> {
    if !artefact.path.exists() {
        return Err(Miss::Absent);
    }
    let data = dataset::read(&artefact.path).map_err(|e| Miss::Unreadable(e.to_string()))?;
    let h = &data.header;
    let found = Stamp {
        schema: h.schema,
        key: DatasetKey {
            scene_digest: h.scene_digest.clone(),
            objects: h.objects.iter().map(|e| (e.name.clone(), e.digest.clone())).collect(),
            reachability: h.reachability.clone(),
            config: h.config.clone(),
        },
    };
    artefact.accepts(&found)?;
    Ok(data)
}

/// The dataset at `path` when it was made from these inputs (scene, objects, reachability,
/// settings), else a copy of a sibling field folder's dataset of the same inputs, else a new
/// one written there. Returns it and what the cache did ([`Status::Reused`] for a copy too).
pub fn dataset_for(
    scene: &Scene,
    objects: &[Object],
    reach: &dyn Reachability,
    cfg: &DatasetConfig,
    path: &Path,
    progress: &dyn Progress,
) -> anyhow::Result<(Dataset, Status)> {
    let artefact = dataset_artefact(scene, objects, reach, cfg, path);
    let miss = match lookup_dataset(&artefact) {
        Ok(data) => return Ok((data, Status::Reused)),
        Err(miss) => miss,
    };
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
        let sibling = Artefact { path: other.clone(), stamp: artefact.stamp.clone() };
        if let Ok(data) = lookup_dataset(&sibling) {
            let bytes = std::fs::read(&other).with_context(|| format!("{}", other.display()))?;
            artefact.store(&bytes)?;
            return Ok((data, Status::Reused));
        }
    }
    let data = dataset::generate(scene, objects, reach, cfg, progress);
    dataset::write(path, &data)?;
    let status = if miss == Miss::Absent { Status::Created } else { Status::Replaced(miss) };
    Ok((data, status))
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
    progress: &dyn Progress,
) -> anyhow::Result<TrainedField> {
    let mut resume = false;
    if let Some(state) = field_state(scene, objects, reach, data_cfg, train_cfg, dir) {
        if state.reusable() {
            return Ok(TrainedField { dir: dir.to_path_buf(), report: None });
        }
        // An interrupted training of the same field goes on from its last checkpoint.
        resume = state.inputs.is_ok() && state.data.is_ok();
    }
    std::fs::create_dir_all(dir).with_context(|| format!("{}", dir.display()))?;
    let (data, _) = dataset_for(scene, objects, reach, data_cfg, &dir.join(DATA_FILE), progress)?;
    let report = train(scene, &data, train_cfg, dir, resume, progress)?;
    Ok(TrainedField { dir: dir.to_path_buf(), report: Some(report) })
}

/// Why the checkpoint in `dir` is not the field [`trained_field`] would reuse for these inputs
/// (`None`: it is), without training anything: a missing checkpoint, other inputs (scene,
/// objects, trainer: the key's fields that changed), an unfinished training, or a dataset of
/// other inputs.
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
    if let Err(miss) = &state.inputs {
        why.push(format!("trained from other inputs ({miss})"));
    }
    if !state.finished {
        why.push("its training is unfinished".to_string());
    }
    if let Err(miss) = &state.data {
        why.push(format!("its dataset (data.safetensors) is not of these inputs ({miss})"));
    }
    (!why.is_empty()).then(|| format!("{}: {}", dir.display(), why.join("; ")))
}

/// The checkpoint's schema this build reads ([`checkpoint::read_meta`] refuses any other).
const CHECKPOINT_SCHEMA: u32 = 1;

/// The inputs a field was trained from, as its `field.toml` names them: the cache key of a
/// checkpoint folder.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
struct FieldKey {
    scene_digest: String,
    objects: Vec<String>,
    train: TrainConfig,
}

/// What [`trained_field`] compares of a checkpoint folder with its inputs.
struct FieldState {
    /// The scene, the objects and the trainer's settings are the same (else what changed).
    inputs: Result<(), Miss>,
    /// The training reached its steps or its time budget.
    finished: bool,
    /// The cached dataset was made from the same inputs (else why not).
    data: Result<(), Miss>,
}

impl FieldState {
    fn reusable(&self) -> bool {
        self.inputs.is_ok() && self.finished && self.data.is_ok()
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
    let key = |scene_digest: &str, objects: Vec<String>, train: &TrainConfig| FieldKey {
        scene_digest: scene_digest.to_string(),
        objects,
        train: train.clone(),
    };
    let wanted = Artefact::new(
        dir.join(checkpoint::META_FILE),
        CHECKPOINT_SCHEMA,
        key(&scene.digest(), objects.iter().map(|o| o.name.clone()).collect(), train_cfg),
    );
    let found =
        Stamp { schema: meta.schema, key: key(&meta.scene_digest, meta.objects, &meta.train) };
    let data = dataset_artefact(scene, objects, reach, data_cfg, &dir.join(DATA_FILE));
    Some(FieldState {
        inputs: wanted.accepts(&found),
        finished: meta.step >= train_cfg.steps || meta.train_seconds >= train_cfg.max_seconds,
        data: lookup_dataset(&data).map(drop),
    })
}

/// The environment variable that points the planning benches at another checkpoint folder.
pub const BENCH_FIELD_VAR: &str = "POMNETF_BENCH_FIELD";

/// The field the planning benches (`object_path`, `omanip_plan`) and the `plan_timing`
/// example plan with: the folder in [`BENCH_FIELD_VAR`] when set, else a field of `objects`
/// on `scene` trained once (1500 steps or 120 s, 10 000 tuples per object) into
/// `target/pomnetf/bench/<scene>-field` and reused.
pub fn bench_field(
    scene: &Scene,
    objects: &[Object],
    progress: &dyn Progress,
) -> anyhow::Result<PathBuf> {
    if let Some(dir) = std::env::var_os(BENCH_FIELD_VAR) {
        return Ok(PathBuf::from(dir));
    }
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../target/pomnetf/bench")
        .join(format!("{}-field", scene.name));
    let data =
        DatasetConfig { tuples_per_object: 10_000, seed: 0, sampler: PairSamplerConfig::default() };
    let train = TrainConfig { steps: 1500, max_seconds: 120.0, ..TrainConfig::default() };
    trained_field(scene, objects, &AlwaysReachable, &data, &train, &dir, progress)?;
    Ok(dir)
}

#[cfg(test)]
mod tests;
