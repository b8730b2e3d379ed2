//! The error type of `pomnetf-field`.

use std::path::PathBuf;

use pomnetf_geometry::check::SettingError;

use crate::config::{ModelConfig, Variant};

/// Result with this crate's [`Error`].
pub type Result<T, E = Error> = std::result::Result<T, E>;

/// A broken input or a failed tensor operation.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// A tensor operation failed (a shape mismatch is a bug; an allocation failure is not).
    #[error(transparent)]
    Candle(#[from] candle_core::Error),
    /// Geometry refused an input.
    #[error(transparent)]
    Geometry(#[from] pomnetf_geometry::Error),
    /// A file could not be read or written.
    #[error("{}: {source}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// The operating system's error.
        #[source]
        source: std::io::Error,
    },
    /// A checkpoint that this build cannot use: corrupted, of another architecture or variant.
    #[error("{}: {kind}", path.display())]
    Checkpoint {
        /// The checkpoint file.
        path: PathBuf,
        /// What is wrong.
        kind: CheckpointErrorKind,
    },
    /// A training input that cannot be used (an empty dataset, one of another scene, ...).
    #[error("{0}")]
    Training(TrainingErrorKind),
    /// A training setting refused by [`TrainConfig::check`](crate::config::TrainConfig::check),
    /// named by its dotted path (`train.model.shape_dim`).
    #[error("{0}")]
    Setting(#[from] SettingError),
}

/// What is wrong with a checkpoint file.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum CheckpointErrorKind {
    /// The metadata (`field.toml`) does not parse.
    #[error("{0}")]
    Metadata(String),
    /// The metadata is of another format version.
    #[error("schema {found} (this build reads {expected})")]
    Schema {
        /// The file's schema.
        found: u32,
        /// This build's.
        expected: u32,
    },
    /// The weights cannot be written or read as safetensors.
    #[error("{0}")]
    Safetensors(String),
    /// The weights file is not a safetensors file.
    #[error("not a safetensors file: {0}")]
    NotSafetensors(String),
    /// A tensor the architecture needs is missing.
    #[error("no tensor `{name}`: a checkpoint of another architecture")]
    MissingTensor {
        /// The tensor's name.
        name: String,
    },
    /// A tensor has another shape or type than the architecture needs.
    #[error(
        "tensor `{name}` is {found_dtype} {found_shape:?} where this architecture needs F32 \
         {expected_shape:?}: a checkpoint of another architecture"
    )]
    TensorShape {
        /// The tensor's name.
        name: Box<str>,
        /// Its type in the file.
        found_dtype: Box<str>,
        /// Its shape in the file.
        found_shape: Box<[usize]>,
        /// The shape the architecture needs.
        expected_shape: Box<[usize]>,
    },
    /// A tensor holds NaN or infinite values.
    #[error("tensor `{name}` holds non-finite values")]
    NonFinite {
        /// The tensor's name.
        name: String,
    },
    /// The file holds more tensors than the architecture has.
    #[error(
        "{found} tensors where this architecture has {expected}: a checkpoint of another architecture"
    )]
    TensorCount {
        /// Tensors in the file.
        found: usize,
        /// Variables of the architecture.
        expected: usize,
    },
    /// Resuming a checkpoint trained with another variant or architecture.
    #[error(
        "trained as {found_variant:?} with {found_model:?}; resuming needs the same variant and \
         architecture ({variant:?}, {model:?})"
    )]
    OtherTraining {
        /// The checkpoint's variant.
        found_variant: Variant,
        /// The checkpoint's architecture.
        found_model: Box<ModelConfig>,
        /// The variant asked for.
        variant: Variant,
        /// The architecture asked for.
        model: Box<ModelConfig>,
    },
    /// Resuming a checkpoint trained on another scene.
    #[error("trained on scene `{found}`, not on `{scene}`")]
    OtherScene {
        /// The checkpoint's scene.
        found: String,
        /// The scene asked for.
        scene: String,
    },
}

/// What is wrong with a training input.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum TrainingErrorKind {
    /// The dataset holds no tuple.
    #[error("the dataset is empty")]
    EmptyDataset,
    /// The dataset was generated for another scene.
    #[error(
        "the dataset was generated for scene `{data_scene}` ({data_digest}), not for `{scene}` \
         as given ({digest})"
    )]
    OtherScene {
        /// The dataset's scene.
        data_scene: String,
        /// Its digest.
        data_digest: String,
        /// The scene given.
        scene: String,
        /// Its digest.
        digest: String,
    },
    /// Fewer than two tuples are finite.
    #[error("no usable tuples ({skipped} skipped as non-finite)")]
    NoUsableTuples {
        /// Tuples skipped for non-finite values.
        skipped: usize,
    },
}
