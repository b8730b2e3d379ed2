//! The layout of one shape entry: an obstacle of a scene or a part of a manifest object.

use serde::Deserialize;

use crate::math::Real;

/// One shape entry: its name and pose, and its shape, tagged by `kind`.
///
/// The pose fields are common to every kind (so the struct cannot deny unknown keys itself:
/// serde hands every other key to [`ShapeKind`], whose variants deny the keys that are not
/// theirs).
#[derive(Debug, Deserialize)]
pub(crate) struct ShapeEntry {
    /// An obstacle's name (default `obstacle_<i>`); parts are unnamed.
    #[serde(default)]
    pub(crate) name: Option<String>,
    /// Position, meters.
    #[serde(default)]
    pub(crate) xyz: [Real; 3],
    /// Roll, pitch, yaw, radians.
    #[serde(default)]
    pub(crate) rpy: [Real; 3],
    /// Obstacles only: its upward face is a support (a box's top, a cylinder's top disc's
    /// inscribed square).
    #[serde(default)]
    pub(crate) support: Option<bool>,
    /// The shape and its dimensions.
    #[serde(flatten)]
    pub(crate) shape: ShapeKind,
}

/// A shape with exactly its own dimension fields (meters), tagged by `kind`.
#[derive(Debug, Clone, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub(crate) enum ShapeKind {
    /// A box of full side lengths `size`.
    Box { size: [Real; 3] },
    /// A cylinder along z.
    Cylinder { radius: Real, height: Real },
    /// A capsule along z, `height` tip to tip.
    Capsule { radius: Real, height: Real },
    /// A sphere.
    Sphere { radius: Real },
    /// An open-topped cylindrical shell along z (a mug's or a bowl's wall), with a solid
    /// `bottom` of that thickness (default 0: none), of `segments` boxes (default 16).
    Tube {
        radius: Real,
        inner_radius: Real,
        height: Real,
        #[serde(default)]
        bottom: Real,
        #[serde(default = "default_segments")]
        segments: u32,
    },
    /// A convex ellipsoid with full axis lengths `size`.
    Ellipsoid { size: [Real; 3] },
    /// A triangle mesh file (relative to the TOML file's folder), scaled by `scale`
    /// (default 1), made solid by `collision` (default `convex_hull`).
    Mesh {
        path: String,
        #[serde(default = "default_scale")]
        scale: Real,
        #[serde(default)]
        collision: MeshCollision,
    },
}

impl ShapeKind {
    /// The `kind` as written in TOML.
    pub(crate) fn kind(&self) -> &'static str {
        match self {
            ShapeKind::Box { .. } => "box",
            ShapeKind::Cylinder { .. } => "cylinder",
            ShapeKind::Capsule { .. } => "capsule",
            ShapeKind::Sphere { .. } => "sphere",
            ShapeKind::Tube { .. } => "tube",
            ShapeKind::Ellipsoid { .. } => "ellipsoid",
            ShapeKind::Mesh { .. } => "mesh",
        }
    }
}

/// How a mesh entry becomes solid.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub(crate) enum MeshCollision {
    /// One convex hull of all vertices.
    #[default]
    ConvexHull,
    /// parry's convex decomposition.
    ConvexDecomposition,
}

impl MeshCollision {
    /// The name as written in TOML.
    pub(crate) fn as_str(self) -> &'static str {
        match self {
            MeshCollision::ConvexHull => "convex_hull",
            MeshCollision::ConvexDecomposition => "convex_decomposition",
        }
    }
}

fn default_segments() -> u32 {
    16
}

fn default_scale() -> Real {
    1.0
}
