//! The error type of `pomnetf-oracle`: a robot description or a plan it cannot read.
//!
//! A plan that reads but breaks a rule is not an error: it is a list of
//! [`Violation`](crate::Violation)s.

use std::path::PathBuf;

/// Result with this crate's [`Error`].
pub type Result<T, E = Error> = std::result::Result<T, E>;

/// Input the oracle cannot work with.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// The URDF text does not parse.
    #[error("urdf: {0}")]
    Urdf(#[from] urdf_rs::UrdfError),
    /// The URDF names no such link (the base or the tool asked for, or a link of an allowed
    /// pair).
    #[error("urdf: no link `{name}` ({what})")]
    NoLink {
        /// The name asked for.
        name: String,
        /// What it was asked for as.
        what: &'static str,
    },
    /// The tool link does not hang below the base link.
    #[error("urdf: `{tool}` is not below `{base}`")]
    NotBelow {
        /// The base link.
        base: String,
        /// The tool link.
        tool: String,
    },
    /// A joint of a kind the oracle does not walk (floating, planar, spherical).
    #[error(
        "urdf: joint `{joint}` is {kind}; the oracle walks revolute, continuous, prismatic and fixed joints"
    )]
    JointKind {
        /// The joint.
        joint: String,
        /// Its kind as urdf-rs names it.
        kind: String,
    },
    /// A `<mesh>` collision geometry without a mesh folder, or a mesh file that cannot be read
    /// or has no hull.
    #[error("urdf: link `{link}`: mesh {}: {kind}", path.display())]
    Mesh {
        /// The link.
        link: String,
        /// The mesh file (as written when no folder was given).
        path: PathBuf,
        /// What went wrong.
        kind: MeshErrorKind,
    },
    /// The plan JSON does not parse into the `plan.json` layout.
    #[error("plan json: {0}")]
    PlanJson(#[from] serde_json::Error),
}

/// What is wrong with a link's collision mesh ([`Error::Mesh`]).
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum MeshErrorKind {
    /// A `<mesh>` geometry while no mesh folder was given.
    #[error("a mesh needs a mesh folder")]
    NoFolder,
    /// The file cannot be opened.
    #[error("{0}")]
    Open(#[source] std::io::Error),
    /// The file is not STL.
    #[error("{0}")]
    Stl(#[source] std::io::Error),
    /// The vertices span no volume.
    #[error("no convex hull (degenerate vertices)")]
    NoHull,
}
