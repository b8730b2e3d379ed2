//! The error type of `pomnetf-geometry`: broken inputs, each naming the file and the field.

use std::path::PathBuf;

/// Result with this crate's [`Error`].
pub type Result<T, E = Error> = std::result::Result<T, E>;

/// A broken input: a file that cannot be read or parsed, a field with an invalid value, an
/// unknown name. Queries on valid inputs cannot fail and do not return this.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// A file could not be read or written.
    #[error("{}: {source}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// The operating system's error.
        #[source]
        source: std::io::Error,
    },
    /// A file is not well-formed for its format (TOML syntax, unknown keys, wrong types, OBJ/STL
    /// syntax). The message names the line and the key where the format gives them.
    #[error("{}: {message}", path.display())]
    Parse {
        /// The file, or `builtin:<name>` for embedded data.
        path: PathBuf,
        /// What the parser said.
        message: String,
    },
    /// A field parsed but holds a value that is not allowed.
    #[error("{}: `{field}` = {value}: {reason}", path.display())]
    InvalidField {
        /// The file, or `builtin:<name>` for embedded data.
        path: PathBuf,
        /// The field, as a dotted path (`obstacle[2].size[0]`).
        field: String,
        /// The value found, as written.
        value: String,
        /// Why it is refused.
        reason: String,
    },
    /// A mesh file holds no usable geometry.
    #[error("{}: {kind}", path.display())]
    Mesh {
        /// The mesh file.
        path: PathBuf,
        /// What is wrong with it.
        kind: MeshErrorKind,
    },
    /// A scene or object name that is neither built in nor a file.
    #[error("unknown {what} `{name}`: expected one of {known}, or a path to a file")]
    UnknownName {
        /// `scene` or `object`.
        what: &'static str,
        /// The name given.
        name: String,
        /// The built-in names, comma-separated.
        known: String,
    },
    /// A pose given as input has a non-finite coordinate.
    #[error("pose {index}: `{coordinate}` = {value}: every coordinate must be finite")]
    NonFinitePose {
        /// Index of the pose in its list.
        index: usize,
        /// The coordinate's name (`x`, ..., `yaw`).
        coordinate: &'static str,
        /// The value found.
        value: f64,
    },
    /// An object has no stable rest (see [`crate::placement`]); no solid object gets here.
    #[error("object `{object}` has no stable rest: {reason}")]
    NoRest {
        /// The object's name.
        object: String,
        /// Why.
        reason: String,
    },
    /// A setting of a config given in code is out of range.
    #[error("{config}.{field} = {value}: {reason}")]
    InvalidConfig {
        /// The config's type (`RestConfig`).
        config: &'static str,
        /// The field.
        field: &'static str,
        /// The value found.
        value: String,
        /// Why it is refused.
        reason: &'static str,
    },
    /// A dataset file is not one this version can read.
    #[error("{}: {reason}", path.display())]
    Dataset {
        /// The dataset file.
        path: PathBuf,
        /// What is wrong.
        reason: String,
    },
}

/// What is wrong with a mesh file.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[non_exhaustive]
pub enum MeshErrorKind {
    /// The file has no triangles.
    #[error("the mesh has no triangles")]
    NoTriangles,
    /// The file's extension is not a supported mesh format.
    #[error("unsupported mesh format `{extension}`: expected .obj or .stl")]
    UnsupportedFormat {
        /// The extension found.
        extension: String,
    },
    /// The triangles span no volume, so no convex hull exists.
    #[error("the mesh is degenerate (flat or a single point): no convex hull")]
    Degenerate,
    /// A vertex index points past the vertex list, or a coordinate is not finite.
    #[error("the mesh is malformed: {detail}")]
    Malformed {
        /// Which index or coordinate.
        detail: String,
    },
}

impl Error {
    pub(crate) fn invalid(
        path: impl Into<PathBuf>,
        field: impl Into<String>,
        value: impl std::fmt::Display,
        reason: impl Into<String>,
    ) -> Error {
        Error::InvalidField {
            path: path.into(),
            field: field.into(),
            value: value.to_string(),
            reason: reason.into(),
        }
    }
}

/// Checks that every pose of a list is finite, naming the first bad coordinate.
pub fn check_poses_finite(poses: &[crate::Pose]) -> Result<()> {
    const NAMES: [&str; 6] = ["x", "y", "z", "roll", "pitch", "yaw"];
    for (index, pose) in poses.iter().enumerate() {
        for (coordinate, value) in NAMES.iter().zip(pose.to_array()) {
            if !value.is_finite() {
                return Err(Error::NonFinitePose { index, coordinate, value });
            }
        }
    }
    Ok(())
}
