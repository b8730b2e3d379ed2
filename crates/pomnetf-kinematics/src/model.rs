//! The parts of the robot model: frames (URDF links) placed relative to their parents, the
//! chain joints that move them, the joints held off the chain, and the links' collision
//! shapes; and [`place_frames`], the one pass over the frames that forward kinematics is.
//!
//! These are plain data: [`crate::robot::Robot`] holds them (and re-exports them), everything
//! else reads them through it.

use std::path::PathBuf;

use nalgebra::Unit;
use parry3d_f64::shape::SharedShape;
use pomnetf_geometry::Primitive;
use pomnetf_geometry::math::{Isometry3, Real, Translation3, UnitQuaternion, Vector3};

/// One frame of the model: a URDF link, placed relative to its parent frame.
#[derive(Debug, Clone)]
pub struct Frame {
    /// The link's name.
    pub name: String,
    /// Index of the parent frame; `None` for the base (frame 0).
    pub parent: Option<usize>,
    /// The URDF joint that connects the frame to its parent; `None` for the base.
    pub joint_name: Option<String>,
    /// `parent_from_origin`: the joint's origin, and for a held joint its held motion too.
    pub parent_from_origin: Isometry3<Real>,
    /// Index into [`Robot::joints`](crate::robot::Robot::joints) of the chain joint that moves this frame, if any.
    pub joint: Option<usize>,
    /// Index of the rigid body the frame belongs to: the nearest frame at or above it that a
    /// chain joint moves, or 0 (the base). Frames of one body never move relative to each other.
    pub body: usize,
    /// The link's collision shapes, in the link frame.
    pub shapes: Vec<LinkShape>,
}

/// A movable joint on the chain from the base to the tool: one coordinate of `q`.
#[derive(Debug, Clone, PartialEq)]
pub struct Joint {
    /// The joint's name in the URDF.
    pub name: String,
    /// Revolute, continuous or prismatic.
    pub kind: JointKind,
    /// The motion axis, unit, in the frame the joint moves (= the URDF joint frame).
    pub axis: Unit<Vector3<Real>>,
    /// Lower limit, radians (revolute) or meters (prismatic); `-inf` for a continuous joint.
    pub lower: Real,
    /// Upper limit, radians or meters; `+inf` for a continuous joint.
    pub upper: Real,
    /// Velocity limit from the URDF, rad/s or m/s; `+inf` when the file gives none.
    pub velocity: Real,
    /// Index of the frame the joint moves.
    pub frame: usize,
}

/// The kinds of chain joints.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum JointKind {
    /// Rotation about the axis between two limits.
    Revolute,
    /// Rotation about the axis without limits.
    Continuous,
    /// Translation along the axis between two limits.
    Prismatic,
}

/// A collision shape of a link.
#[derive(Debug, Clone)]
pub struct LinkShape {
    /// `link_from_shape`: where `shape` sits in the link frame (parry's axis convention
    /// already applied, so this differs from the URDF origin for cylinders).
    pub link_from_shape: Isometry3<Real>,
    /// The solid, convex collision shape.
    pub shape: SharedShape,
    /// What the URDF gave.
    pub source: ShapeSource,
}

/// Where a link shape came from.
#[derive(Debug, Clone, PartialEq)]
pub enum ShapeSource {
    /// A URDF primitive: box, cylinder, sphere or capsule (`Primitive` axes along local z).
    Primitive(Primitive),
    /// The convex hull of a mesh file's vertices.
    MeshHull {
        /// The resolved mesh file.
        path: PathBuf,
        /// The scale applied to the file's coordinates along x, y, z (unitless; default 1).
        scale: [Real; 3],
        /// Number of vertices of the hull.
        hull_vertices: usize,
    },
}

/// A joint off the chain, held at a fixed value.
#[derive(Debug, Clone, PartialEq)]
pub struct HeldJoint {
    /// The joint's name in the URDF.
    pub name: String,
    /// Revolute, continuous or prismatic.
    pub kind: JointKind,
    /// The motion axis, unit, in the frame the joint moves.
    pub axis: Unit<Vector3<Real>>,
    /// Lower limit, radians or meters.
    pub lower: Real,
    /// Upper limit, radians or meters.
    pub upper: Real,
    /// The held value, radians or meters. Default: 0 clamped into the limits.
    pub value: Real,
    /// For a URDF `<mimic>`: the index of the mimicked held joint in [`Robot::held_joints`](crate::robot::Robot::held_joints),
    /// the multiplier (unitless) and the offset (radians or meters): `value = multiplier *
    /// mimicked + offset`. `None` without `<mimic>`.
    pub mimic: Option<(usize, Real, Real)>,
    /// The joint's origin in its parent frame.
    pub parent_from_origin: Isometry3<Real>,
    /// Index of the frame the joint moves.
    pub frame: usize,
}

impl JointKind {
    /// The URDF name of the kind.
    pub fn as_str(&self) -> &'static str {
        match self {
            JointKind::Revolute => "revolute",
            JointKind::Continuous => "continuous",
            JointKind::Prismatic => "prismatic",
        }
    }

    /// The motion of a joint of this kind by `value` about or along `axis`.
    #[inline]
    pub fn motion(&self, axis: &Unit<Vector3<Real>>, value: Real) -> Isometry3<Real> {
        match self {
            JointKind::Revolute | JointKind::Continuous => Isometry3::from_parts(
                Translation3::identity(),
                UnitQuaternion::from_axis_angle(axis, value),
            ),
            JointKind::Prismatic => Isometry3::from_parts(
                Translation3::from(axis.into_inner() * value),
                UnitQuaternion::identity(),
            ),
        }
    }
}

/// `base_from_frame` of every frame at configuration `q` into `out` (`frames` in topological
/// order, `q` indexed like `joints`): each frame is its parent's pose times its
/// `parent_from_origin` times its joint's motion.
#[inline]
pub(crate) fn place_frames(
    frames: &[Frame],
    joints: &[Joint],
    q: &[Real],
    out: &mut [Isometry3<Real>],
) {
    out[0] = Isometry3::identity();
    for k in 1..frames.len() {
        let frame = &frames[k];
        let parent = frame.parent.expect("only the base has no parent");
        let mut local = frame.parent_from_origin;
        if let Some(j) = frame.joint {
            local *= joints[j].kind.motion(&joints[j].axis, q[j]);
        }
        out[k] = out[parent] * local;
    }
}
