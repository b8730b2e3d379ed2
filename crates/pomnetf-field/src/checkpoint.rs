//! Checkpoints: the weights as safetensors (`field.safetensors`) and their metadata as TOML
//! (`field.toml`), both written atomically, the weights first.
//!
//! Loading builds the network the metadata describes and requires every tensor to be present
//! with its shape, so a checkpoint of another architecture is refused with the tensor named.

use std::path::{Path, PathBuf};

use candle_core::{DType, Device, Tensor};
use candle_nn::VarMap;
use safetensors::{Dtype, SafeTensors, tensor::TensorView};
use serde::{Deserialize, Serialize};

use crate::config::{ModelConfig, TrainConfig, Variant};
use crate::error::{CheckpointErrorKind, Error, Result};
use crate::model::{PoseNormalization, TimeFieldNet};

/// Weights file name inside a checkpoint folder.
pub const WEIGHTS_FILE: &str = "field.safetensors";
/// Metadata file name inside a checkpoint folder.
pub const META_FILE: &str = "field.toml";

/// What a checkpoint is: enough to rebuild the network and to tell whether it fits a use.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct CheckpointMeta {
    /// Format version, 1.
    pub schema: u32,
    /// The loss variant it was trained with.
    pub variant: Variant,
    /// The architecture.
    pub model: ModelConfig,
    /// Workspace center (meters) of the pose normalization.
    pub normalization_center: [f64; 3],
    /// Meters per normalized unit.
    pub normalization_scale: f64,
    /// The scene it was trained on.
    pub scene: String,
    /// `Scene::digest` of that scene.
    pub scene_digest: String,
    /// Object names in index order, as in the dataset.
    pub objects: Vec<String>,
    /// Training steps done.
    pub step: usize,
    /// Seconds of training so far.
    pub train_seconds: f64,
    /// The training settings.
    pub train: TrainConfig,
}

impl CheckpointMeta {
    /// The pose normalization it describes.
    pub fn normalization(&self) -> PoseNormalization {
        PoseNormalization {
            center: self.normalization_center,
            scale: self.normalization_scale,
            angle_scale: self.model.angle_feature_scale,
        }
    }
}

/// Writes the weights of `varmap` and `meta` into the folder `dir` (created if needed).
pub fn save(dir: &Path, varmap: &VarMap, meta: &CheckpointMeta) -> Result<()> {
    let weights_path = dir.join(WEIGHTS_FILE);
    let io = |path: &Path| {
        let path = path.to_path_buf();
        move |source: std::io::Error| Error::Io { path, source }
    };
    std::fs::create_dir_all(dir).map_err(io(dir))?;
    let vars = varmap.data().lock().expect("the var map's lock is not poisoned");
    let mut names: Vec<&String> = vars.keys().collect();
    names.sort();
    let mut buffers = Vec::with_capacity(names.len());
    for name in &names {
        let t = vars[*name].as_tensor();
        let values = t.flatten_all()?.to_dtype(DType::F32)?.to_vec1::<f32>()?;
        let bytes: Vec<u8> = values.iter().flat_map(|v| v.to_le_bytes()).collect();
        buffers.push((name.to_string(), t.dims().to_vec(), bytes));
    }
    drop(names);
    drop(vars);
    let views = buffers
        .iter()
        .map(|(name, shape, bytes)| {
            TensorView::new(Dtype::F32, shape.clone(), bytes).map(|v| (name.as_str(), v)).map_err(
                |e| Error::Checkpoint {
                    path: weights_path.clone(),
                    kind: CheckpointErrorKind::Safetensors(e.to_string()),
                },
            )
        })
        .collect::<Result<Vec<_>>>()?;
    let bytes = safetensors::serialize(views, None).map_err(|e| Error::Checkpoint {
        path: weights_path.clone(),
        kind: CheckpointErrorKind::Safetensors(e.to_string()),
    })?;
    pomnetf_geometry::cache::write_atomic(&weights_path, &bytes).map_err(io(&weights_path))?;
    let meta_path = dir.join(META_FILE);
    let text = toml::to_string(meta).expect("checkpoint metadata serializes");
    pomnetf_geometry::cache::write_atomic(&meta_path, text.as_bytes()).map_err(io(&meta_path))?;
    Ok(())
}

/// Reads a checkpoint's metadata.
pub fn read_meta(dir: &Path) -> Result<CheckpointMeta> {
    let path = dir.join(META_FILE);
    let text = std::fs::read_to_string(&path)
        .map_err(|source| Error::Io { path: path.clone(), source })?;
    let meta: CheckpointMeta = toml::from_str(&text).map_err(|e| Error::Checkpoint {
        path: path.clone(),
        kind: CheckpointErrorKind::Metadata(e.to_string().trim_end().to_string()),
    })?;
    if meta.schema != 1 {
        let kind = CheckpointErrorKind::Schema { found: meta.schema, expected: 1 };
        return Err(Error::Checkpoint { path, kind });
    }
    Ok(meta)
}

/// A loaded checkpoint: the network, its variables and its metadata.
pub struct Loaded {
    /// The network.
    pub net: TimeFieldNet,
    /// Its variables (for further training).
    pub varmap: VarMap,
    /// Its metadata.
    pub meta: CheckpointMeta,
}

impl std::fmt::Debug for Loaded {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Loaded")
            .field("net", &self.net)
            .field("meta", &self.meta)
            .finish_non_exhaustive()
    }
}

/// Loads a checkpoint folder in `dtype`.
pub fn load(dir: &Path, dtype: DType, device: &Device) -> Result<Loaded> {
    let meta = read_meta(dir)?;
    let varmap = VarMap::new();
    let net = TimeFieldNet::new(&meta.model, meta.normalization(), &varmap, dtype, device)?;
    load_weights_into(&dir.join(WEIGHTS_FILE), &varmap)?;
    Ok(Loaded { net, varmap, meta })
}

/// Sets every variable of `varmap` from a weights file, which must hold each one with its shape.
pub fn load_weights_into(path: &Path, varmap: &VarMap) -> Result<()> {
    let bad = |kind: CheckpointErrorKind| Error::Checkpoint { path: PathBuf::from(path), kind };
    let bytes =
        std::fs::read(path).map_err(|source| Error::Io { path: path.to_path_buf(), source })?;
    let tensors = SafeTensors::deserialize(&bytes)
        .map_err(|e| bad(CheckpointErrorKind::NotSafetensors(e.to_string())))?;
    let vars = varmap.data().lock().expect("the var map's lock is not poisoned");
    for (name, var) in vars.iter() {
        let view = tensors
            .tensor(name)
            .map_err(|_| bad(CheckpointErrorKind::MissingTensor { name: name.clone() }))?;
        if view.shape() != var.dims() || view.dtype() != Dtype::F32 {
            return Err(bad(CheckpointErrorKind::TensorShape {
                name: name.as_str().into(),
                found_dtype: format!("{:?}", view.dtype()).into(),
                found_shape: view.shape().into(),
                expected_shape: var.dims().into(),
            }));
        }
        let values: Vec<f32> = view
            .data()
            .chunks_exact(4)
            .map(|c| f32::from_le_bytes(c.try_into().expect("4 bytes")))
            .collect();
        if values.iter().any(|v| !v.is_finite()) {
            return Err(bad(CheckpointErrorKind::NonFinite { name: name.clone() }));
        }
        let t = Tensor::from_vec(values, var.dims(), var.device())?.to_dtype(var.dtype())?;
        var.set(&t)?;
    }
    let expected = vars.len();
    if tensors.len() != expected {
        return Err(bad(CheckpointErrorKind::TensorCount { found: tensors.len(), expected }));
    }
    Ok(())
}
