//! The error type of `pomnetf-field`.

use std::path::PathBuf;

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
    #[error("{}: {reason}", path.display())]
    Checkpoint {
        /// The checkpoint file.
        path: PathBuf,
        /// What is wrong.
        reason: String,
    },
    /// A training input that cannot be used (an empty dataset, one of another scene, ...).
    #[error("{reason}")]
    Training {
        /// What is wrong.
        reason: String,
    },
}
