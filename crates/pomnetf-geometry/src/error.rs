//! The error type of `pomnetf-geometry`: broken inputs, each naming the file and the field.

use std::path::PathBuf;

use crate::check::SettingError;
use crate::math::Real;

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
    #[error(
        "{}: {}{message}",
        path.display(),
        entry.as_ref().map(|at| format!("in `{at}`: ")).unwrap_or_default()
    )]
    Parse {
        /// The file, or `builtin:<name>` for embedded data.
        path: PathBuf,
        /// The entry of a list of tables the error comes from, as a dotted path, followed by
        /// its field where the parser names one (`obstacles[2].radius`); `None` where the
        /// parser's message points at the key itself.
        entry: Option<String>,
        /// What the parser said.
        message: String,
    },
    /// A field parsed but holds a value that is not allowed.
    #[error("{}: `{field}` = {value}: {kind}", path.display())]
    InvalidField {
        /// The file, or `builtin:<name>` for embedded data.
        path: PathBuf,
        /// The field, as a dotted path (`obstacle[2].size[0]`).
        field: String,
        /// The value found, as written.
        value: String,
        /// Why it is refused.
        kind: FieldErrorKind,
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
    #[error("object `{object}` has no stable rest: {kind}")]
    NoRest {
        /// The object's name.
        object: String,
        /// Why.
        kind: NoRestKind,
    },
    /// A setting of a config given in code is out of range; the path starts with the config's
    /// name as its caller gives it (`RestConfig.gap`).
    #[error("{0}")]
    Setting(#[from] SettingError),
    /// A dataset file is not one this version can read or write.
    #[error("{}: {kind}", path.display())]
    Dataset {
        /// The dataset file.
        path: PathBuf,
        /// What is wrong.
        kind: DatasetErrorKind,
    },
}

/// Why a field of a file is refused ([`Error::InvalidField`]).
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum FieldErrorKind {
    /// A number that must be finite is not.
    #[error("must be finite")]
    NotFinite,
    /// A number that must be above 0 is not.
    #[error("must be positive")]
    NotPositive,
    /// The file's `schema` is not the one this build reads.
    #[error("this build reads schema {reads}")]
    Schema {
        /// The schema this build reads.
        reads: u32,
    },
    /// A bound that must exceed another field does not.
    #[error("must exceed {bound_field} = {bound}")]
    NotAbove {
        /// The other field, as a dotted path.
        bound_field: String,
        /// Its value.
        bound: Real,
    },
    /// A value that must stay below another field does not.
    #[error("must be below {bound_field} = {bound}")]
    NotBelow {
        /// The other field, as a dotted path.
        bound_field: String,
        /// Its value.
        bound: Real,
    },
    /// A capsule shorter than its two caps.
    #[error("a capsule's height is tip to tip and must be at least 2 * radius = {min}")]
    CapsuleTooShort {
        /// Twice its radius, meters.
        min: Real,
    },
    /// A value outside its allowed range.
    #[error("must be in {range}")]
    OutOfRange {
        /// The range, as written (`[0, height)`, `6..=64`).
        range: &'static str,
    },
    /// A name given twice in one list.
    #[error("names must be unique")]
    Duplicate,
    /// A name that refers to no entry of the file.
    #[error("names no {what} of the scene ({what}s: {known})")]
    NoSuch {
        /// What it should name (`support`, `region`).
        what: &'static str,
        /// The names there are, comma-separated.
        known: String,
    },
    /// A support rectangle that lies on no obstacle's top.
    #[error(
        "the rectangle lies on no obstacle's top: its plane must lie within {tolerance} m of the \
         top face of an obstacle that covers it"
    )]
    SupportOnNothing {
        /// [`crate::scene::SUPPORT_TOLERANCE`], meters.
        tolerance: Real,
    },
    /// A region outside its support's rectangle.
    #[error(
        "the region lies off its support `{support}` (world x, y from {:?} to {:?})",
        .rectangle[0],
        .rectangle[1]
    )]
    OffSupport {
        /// The support's name.
        support: String,
        /// The support's rectangle: its lower and its upper world x, y, meters.
        rectangle: Box<[[Real; 2]; 2]>,
    },
    /// A crossing from a region to itself.
    #[error("a crossing joins two different regions")]
    SameRegion,
    /// `support` on a part of an object.
    #[error("only a scene's obstacles can be supports")]
    PartSupport,
    /// `support = true` on an obstacle that is neither a box nor a cylinder.
    #[error("only box and cylinder obstacles can be supports")]
    SupportShape,
    /// `support = true` on an obstacle whose most upward face is tilted.
    #[error("its most upward face is tilted {tilt:.4} rad from +z, more than {max}")]
    SupportTilted {
        /// The face's tilt, radians.
        tilt: Real,
        /// The largest tilt allowed, radians.
        max: Real,
    },
    /// `support = true` on an obstacle named like an existing support.
    #[error("a support named `{name}` exists already")]
    SupportExists {
        /// The name.
        name: String,
    },
    /// An obstacle of a kind only objects may have (a tube, an ellipsoid).
    #[error("obstacles are box, cylinder, capsule, sphere or mesh")]
    NotAnObstacle,
    /// A manifest object without parts.
    #[error("an object needs at least one part")]
    NoParts,
    /// An object built from no convex part.
    #[error("an object needs at least one convex part")]
    NoConvexParts,
    /// A shape entry that gave no convex part.
    #[error("the shape has no convex parts")]
    EmptyShape,
    /// The mesh file an entry names cannot be used.
    #[error("{0}")]
    MeshFile(Box<Error>),
}

/// Why an object has no stable rest ([`Error::NoRest`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, thiserror::Error)]
#[non_exhaustive]
pub enum NoRestKind {
    /// A point of its geometry or its center of mass is not finite.
    #[error("its geometry or center of mass is not finite")]
    NotFinite,
    /// Its collision geometry is flat or a point.
    #[error("its collision geometry has no convex hull (flat or a point)")]
    NoHull,
    /// Its center of mass lies over no face of its hull.
    #[error("its center of mass lies over none of its hull's faces")]
    NoFaceUnder,
}

/// What is wrong with a dataset file ([`Error::Dataset`]).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum DatasetErrorKind {
    /// The file is not safetensors.
    #[error("not a safetensors file: {0}")]
    NotSafetensors(String),
    /// The safetensors metadata has no dataset header.
    #[error("no `{key}` header: not a pomnetf dataset")]
    NoHeader {
        /// The metadata key looked for.
        key: &'static str,
    },
    /// The header does not parse.
    #[error("header: {0}")]
    Header(String),
    /// The header's schema is not the one this build reads.
    #[error("header schema {found} (this build reads {reads})")]
    Schema {
        /// The file's schema.
        found: u32,
        /// This build's.
        reads: u32,
    },
    /// The tensors do not decode (safetensors' message).
    #[error("{0}")]
    Tensors(String),
    /// A tensor is missing, or cannot be made (safetensors' message).
    #[error("tensor `{name}`: {message}")]
    Tensor {
        /// The tensor's name.
        name: &'static str,
        /// What safetensors said.
        message: String,
    },
    /// A tensor of another type or shape than the layout's.
    #[error("tensor `{name}` is {found}, expected {expected}")]
    TensorShape {
        /// The tensor's name.
        name: &'static str,
        /// Its type and shape, as found.
        found: String,
        /// The layout's type and shape.
        expected: String,
    },
    /// An object index past the header's objects.
    #[error("object index {index} out of range ({n_objects} objects)")]
    ObjectIndex {
        /// The index found.
        index: u32,
        /// The header's number of objects.
        n_objects: usize,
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
        kind: FieldErrorKind,
    ) -> Error {
        Error::InvalidField {
            path: path.into(),
            field: field.into(),
            value: value.to_string(),
            kind,
        }
    }
}

/// Checks that every pose of a list is finite, naming the first bad coordinate.
pub fn check_poses_finite(poses: &[crate::pose::Pose]) -> Result<()> {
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
