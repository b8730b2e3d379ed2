//! The error type of `pomnetf-kinematics`: broken inputs (URDF files, joint vectors, targets,
//! caches), each naming the file and the element.

use std::path::PathBuf;

use pomnetf_geometry::check::SettingError;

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
    /// A joint value of a configuration `q` that is not finite or outside its joint's limits.
    #[error("q[{index}] ({joint}) = {value}: {kind}")]
    JointValue {
        /// The index in `q`.
        index: usize,
        /// The joint's name.
        joint: String,
        /// The value found.
        value: f64,
        /// What is wrong with it.
        kind: ValueErrorKind,
    },
    /// A value for a held (off-chain) joint that the robot lacks or that is out of its range.
    #[error("held joint `{name}` = {value}: {kind}")]
    HeldJoint {
        /// The joint name given.
        name: String,
        /// The value given.
        value: f64,
        /// What is wrong.
        kind: HeldJointErrorKind,
    },
    /// An IK target with a coordinate that is not finite.
    #[error("{target}.{coordinate} = {value}: every coordinate of an IK target must be finite")]
    Target {
        /// Which target: `target`, or `targets[i]` of a trajectory.
        target: String,
        /// `x`, `y`, `z` (translation) or `qx`, `qy`, `qz`, `qw` (rotation).
        coordinate: &'static str,
        /// The value found.
        value: f64,
    },
    /// A setting refused by a config's `check()`, named by its dotted path
    /// (`reach.ik.max_step`).
    #[error("{0}")]
    Setting(#[from] SettingError),
    /// A cache file that cannot be used as asked (missing, unreadable, of another schema or
    /// stale), naming the file and why.
    #[error(transparent)]
    Cache(#[from] pomnetf_geometry::cache::CacheError),
}

/// What is wrong with a joint value.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum ValueErrorKind {
    /// Not a finite number.
    #[error("every joint value must be finite")]
    NotFinite,
    /// Outside the joint's limits.
    #[error("outside the joint's limits [{lower}, {upper}]")]
    OutsideLimits {
        /// The lower limit, radians or meters.
        lower: f64,
        /// The upper limit.
        upper: f64,
    },
}

/// What is wrong with a held joint's value.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum HeldJointErrorKind {
    /// The robot has no held joint of that name.
    #[error("the robot has no such joint off its chain (held joints: {held})")]
    Unknown {
        /// The held joints' names, comma-separated.
        held: String,
    },
    /// The value is not finite or outside the joint's limits.
    #[error("outside the joint's limits [{lower}, {upper}]")]
    OutsideLimits {
        /// The lower limit, radians or meters.
        lower: f64,
        /// The upper limit.
        upper: f64,
    },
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
    /// A link or joint name used twice.
    #[error("the {what} is defined twice")]
    Duplicate {
        /// `link` or `joint`.
        what: &'static str,
    },
    /// A joint's axis, origin or limits are not usable.
    #[error("{0}")]
    InvalidJoint(JointProblem),
    /// A collision geometry's dimensions are not usable.
    #[error("collision geometry {index}: {problem}")]
    InvalidGeometry {
        /// Index of the `<collision>` element in its link.
        index: usize,
        /// What is wrong.
        problem: GeometryProblem,
    },
    /// A collision mesh that cannot be found or read.
    #[error("collision mesh `{filename}`: {problem}")]
    Mesh {
        /// The filename as written in the URDF.
        filename: String,
        /// What went wrong.
        problem: MeshProblem,
    },
}

/// What is wrong with a URDF joint.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum JointProblem {
    /// The `<origin>` has a coordinate that is not finite.
    #[error("the origin is not finite")]
    NonFiniteOrigin,
    /// The `<axis>` is zero or not finite.
    #[error("the axis {axis:?} is not a direction")]
    NotADirection {
        /// The axis as written.
        axis: [f64; 3],
    },
    /// A revolute or prismatic joint without `<limit>`.
    #[error("a {kind} joint needs <limit lower=.. upper=.. effort=.. velocity=..>")]
    MissingLimits {
        /// The joint's kind (`revolute`, `prismatic`).
        kind: &'static str,
    },
    /// `lower > upper`, or a limit that is not a number.
    #[error("the limits lower = {lower}, upper = {upper} are not an interval")]
    NotAnInterval {
        /// The lower limit.
        lower: f64,
        /// The upper limit.
        upper: f64,
    },
}

/// What is wrong with a URDF `<collision>` geometry.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum GeometryProblem {
    /// The `<origin>` has a coordinate that is not finite.
    #[error("the origin is not finite")]
    NonFiniteOrigin,
    /// A dimension that must be positive is not.
    #[error("{field} = {value}: must be positive")]
    NotPositive {
        /// The dimension (`radius`, `length`, `size[0]`, ...).
        field: &'static str,
        /// The value found.
        value: f64,
    },
    /// A dimension that must be at least 0 is not.
    #[error("{field} = {value}: must be at least 0")]
    Negative {
        /// The dimension (`length` of a capsule).
        field: &'static str,
        /// The value found.
        value: f64,
    },
    /// A mesh scale with a zero or non-finite factor.
    #[error("mesh scale {scale:?}: must be finite and non-zero")]
    BadScale {
        /// The scale as written.
        scale: [f64; 3],
    },
}

/// Why a collision mesh gives no shape.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum MeshProblem {
    /// No file was found for the filename: where it was looked for
    /// ([`resolve_mesh`](crate::urdf::resolve_mesh)'s answer).
    #[error("{0}")]
    NotFound(String),
    /// The file was found but does not read as a mesh: the loader's message.
    #[error("{0}")]
    Unreadable(String),
    /// The mesh is flat or degenerate.
    #[error("{}: the mesh is flat or degenerate, so it has no convex hull", path.display())]
    Flat {
        /// The mesh file.
        path: PathBuf,
    },
}
