//! The error type of `pomnetf-kinematics`: broken inputs (URDF files, joint vectors, targets,
//! caches), each naming the file and the element.

use std::path::PathBuf;

/// Result with this crate's [`Error`].
pub type Result<T, E = Error> = std::result::Result<T, E>;

/// A broken input. Queries on valid inputs (FK, a Jacobian) cannot fail and do not return this;
/// an IK target that cannot be reached is reported as an outcome where the API allows it.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// An error of the geometry layer (an object or scene file, a mesh).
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
    /// A URDF file that cannot make a robot: `element` names the link, joint or line.
    #[error("{}: {element}: {kind}", path.display())]
    Urdf {
        /// The URDF file, or `builtin:<name>` for an embedded robot.
        path: PathBuf,
        /// The element at fault, as `joint `name``, `link `name``, `robot` or `line N`.
        element: String,
        /// What is wrong with it.
        kind: UrdfErrorKind,
    },
    /// A robot name that is neither built in nor a file.
    #[error("unknown robot `{name}`: expected one of {known}, or a path to a .urdf file")]
    UnknownRobot {
        /// The name given.
        name: String,
        /// The built-in names, comma-separated.
        known: String,
    },
    /// A joint vector of the wrong length for the robot.
    #[error("q has {got} values, but the robot `{robot}` has {expected} joints ({joints})")]
    JointCount {
        /// The robot's name.
        robot: String,
        /// The number of movable joints on the chain.
        expected: usize,
        /// The number of values given.
        got: usize,
        /// The joint names in order, comma-separated.
        joints: String,
    },
    /// A joint value, pose or setting that is not a finite number or is out of its range.
    #[error("{what} = {value}: {reason}")]
    InvalidValue {
        /// What holds the value (`q[3] (panda_joint4)`, `target.x`, `resolution`).
        what: String,
        /// The value found.
        value: f64,
        /// Why it is refused.
        reason: String,
    },
    /// A cache file that cannot be used as asked (missing, unreadable, of another schema or
    /// stale), naming the file and why.
    #[error(transparent)]
    Cache(#[from] pomnetf_geometry::cache::CacheError),
}

/// What is wrong with a URDF element.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum UrdfErrorKind {
    /// The XML or a value in it does not parse (a malformed number, a missing attribute).
    #[error("{message}")]
    Parse {
        /// What the parser said.
        message: String,
    },
    /// A joint names a link that the file does not define.
    #[error("its {role} link `{link}` is not defined in the file")]
    MissingLink {
        /// `parent` or `child`.
        role: &'static str,
        /// The link name given.
        link: String,
    },
    /// A link is the child of two joints.
    #[error("the link is the child of two joints, `{first}` and `{second}`")]
    TwoParents {
        /// The first joint.
        first: String,
        /// The second joint.
        second: String,
    },
    /// The joints form a cycle.
    #[error("the joints form a cycle through the links {links}")]
    Cycle {
        /// The links on the cycle, in order, comma-separated.
        links: String,
    },
    /// No link or several links are no joint's child.
    #[error("expected one root link (a link that is no joint's child), found {found}")]
    Roots {
        /// The roots found, comma-separated, or `none`.
        found: String,
    },
    /// A tool or base frame that is not a link of the file.
    #[error("no link `{name}` in the file (links: {known})")]
    UnknownFrame {
        /// The name asked for.
        name: String,
        /// The links of the file, comma-separated.
        known: String,
    },
    /// The tool frame does not descend from the base link.
    #[error("no path from the base link `{base}` to the tool frame `{tool}`")]
    NoPath {
        /// The base link.
        base: String,
        /// The tool frame.
        tool: String,
    },
    /// No tool frame was given and the tree has several leaves.
    #[error(
        "several leaf links could be the tool frame ({leaves}); choose one with the tool option"
    )]
    AmbiguousTool {
        /// The leaves, comma-separated.
        leaves: String,
    },
    /// A joint type this crate does not model on the chain (floating, planar, a mimic joint).
    #[error("{kind} joints are not supported on the chain from the base to the tool")]
    UnsupportedJoint {
        /// The joint type or feature.
        kind: String,
    },
    /// A joint's axis, origin or limits are not usable.
    #[error("{reason}")]
    InvalidJoint {
        /// What is wrong.
        reason: String,
    },
    /// A collision geometry's dimensions are not usable.
    #[error("collision geometry {index}: {reason}")]
    InvalidGeometry {
        /// Index of the `<collision>` element in its link.
        index: usize,
        /// What is wrong.
        reason: String,
    },
    /// A collision mesh that cannot be found or read.
    #[error("collision mesh `{filename}`: {reason}")]
    Mesh {
        /// The filename as written in the URDF.
        filename: String,
        /// What went wrong: the resolved path and the loader's message, or where it was looked for.
        reason: String,
    },
}
