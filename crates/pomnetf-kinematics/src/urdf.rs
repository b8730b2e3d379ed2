//! URDF loading: the only module of the crate that reads robot files (the caches of
//! [`crate::reach`] and [`crate::grasp`] are the other file IO).
//!
//! - [`Robot::from_urdf_file`]: a URDF file; collision meshes are resolved against the file's
//!   folder, `file://` URIs, and `package://NAME/...` URIs (through [`LoadOptions::package_paths`],
//!   then `ROS_PACKAGE_PATH`, then `AMENT_PREFIX_PATH`).
//! - [`Robot::panda`]: our own Franka Panda (`data/robots/panda/panda.urdf`), embedded.
//! - [`Robot::resolve`]: a built-in name or a path.
//!
//! What is read: links with their `<collision>` geometry (box, cylinder, sphere, capsule, mesh),
//! and joints (revolute, continuous, prismatic, fixed; floating and planar only off the chain,
//! held at identity) with origins, axes, limits and `<mimic>`. Everything else (visuals,
//! inertials, materials, transmissions, gazebo tags) is ignored.
//!
//! Files: this one holds the entry points and the built-in robots; `numbers.rs` the check of
//! numeric attributes before parsing; `tree.rs` the link tree, base, tool and frames;
//! `geometry.rs` the collision shapes and where mesh files are found.

use std::path::{Path, PathBuf};

use pomnetf_geometry::math::{Isometry3, Real, Translation3, UnitQuaternion};

use crate::error::{Error, Result, UrdfErrorKind};
use crate::robot::Robot;

mod geometry;
mod numbers;
mod tree;

pub use geometry::resolve_mesh;
use numbers::find_bad_number;
#[cfg(test)]
use numbers::parse_attributes;
use tree::build;

/// Names of the built-in robots.
pub const BUILTIN_ROBOTS: [&str; 1] = ["panda"];

/// The embedded default robot's URDF text.
pub const PANDA_URDF: &str = include_str!("../../../data/robots/panda/panda.urdf");

/// The link pairs of the built-in Panda left out of self-collision checks: those Franka's
/// MoveIt configuration (its SRDF) disables, as facts about the arm. Most never touch within the
/// joint limits (found by sampling the real meshes); three touch by design where the official
/// meshes overlap at the default configuration: `panda_link5` / `panda_link7`, the hand /
/// `panda_link5`, and the two fingers. Our shapes hold those meshes with a 5 mm margin, so
/// these pairs would otherwise report contacts the real arm cannot make (link 5 and link 7
/// overlapped in about a quarter of random configurations).
pub const PANDA_ALLOWED_PAIRS: [(&str, &str); 35] = [
    ("panda_link0", "panda_link1"),
    ("panda_link0", "panda_link2"),
    ("panda_link0", "panda_link3"),
    ("panda_link0", "panda_link4"),
    ("panda_link1", "panda_link2"),
    ("panda_link1", "panda_link3"),
    ("panda_link1", "panda_link4"),
    ("panda_link2", "panda_link3"),
    ("panda_link2", "panda_link4"),
    ("panda_link3", "panda_link4"),
    ("panda_link3", "panda_link5"),
    ("panda_link3", "panda_link6"),
    ("panda_link3", "panda_link7"),
    ("panda_link3", "panda_rightfinger"),
    ("panda_link4", "panda_link5"),
    ("panda_link4", "panda_link6"),
    ("panda_link4", "panda_link7"),
    ("panda_link4", "panda_rightfinger"),
    ("panda_link5", "panda_link6"),
    ("panda_link5", "panda_link7"),
    ("panda_link6", "panda_link7"),
    ("panda_link6", "panda_rightfinger"),
    ("panda_link7", "panda_rightfinger"),
    ("panda_hand", "panda_link3"),
    ("panda_hand", "panda_link4"),
    ("panda_hand", "panda_link5"),
    ("panda_hand", "panda_link6"),
    ("panda_hand", "panda_link7"),
    ("panda_hand", "panda_leftfinger"),
    ("panda_hand", "panda_rightfinger"),
    ("panda_leftfinger", "panda_link3"),
    ("panda_leftfinger", "panda_link4"),
    ("panda_leftfinger", "panda_link6"),
    ("panda_leftfinger", "panda_link7"),
    ("panda_leftfinger", "panda_rightfinger"),
];

/// How a URDF becomes a [`Robot`].
#[derive(Debug, Clone, Default, PartialEq)]
pub struct LoadOptions {
    /// The tool frame (a link name). Default: the one link named `tool0`, `tcp` or `*_tcp`
    /// (for the Panda, `panda_hand_tcp`), else the one leaf link of the tree.
    pub tool: Option<String>,
    /// The base link. Default: the URDF's root link.
    pub base: Option<String>,
    /// Folders of ROS packages, `(NAME, DIR)`, for `package://NAME/...` mesh URIs; searched
    /// before `ROS_PACKAGE_PATH` and `AMENT_PREFIX_PATH`.
    pub package_paths: Vec<(String, PathBuf)>,
}

impl Robot {
    /// Our Franka Panda, embedded from `data/robots/panda/panda.urdf`, tool `panda_hand_tcp`.
    pub fn panda() -> Robot {
        Robot::builtin("panda", &LoadOptions::default()).expect("the embedded Panda URDF is valid")
    }

    /// A built-in robot by name (one of [`BUILTIN_ROBOTS`]).
    pub fn builtin(name: &str, opts: &LoadOptions) -> Result<Robot> {
        let text = match name {
            "panda" => PANDA_URDF,
            _ => {
                return Err(Error::UnknownRobot {
                    name: name.to_string(),
                    known: BUILTIN_ROBOTS.join(", "),
                });
            }
        };
        let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../data/robots").join(name);
        let robot = Robot::from_urdf_str(text, Path::new(&format!("builtin:{name}")), &dir, opts)?;
        match name {
            "panda" => robot.with_allowed_pairs(&PANDA_ALLOWED_PAIRS),
            _ => Ok(robot),
        }
    }

    /// A robot from a URDF file; relative mesh paths are resolved against its folder.
    pub fn from_urdf_file(path: &Path, opts: &LoadOptions) -> Result<Robot> {
        let text = std::fs::read_to_string(path)
            .map_err(|source| Error::Io { path: path.to_path_buf(), source })?;
        let dir = path.parent().unwrap_or(Path::new("."));
        let dir = if dir.as_os_str().is_empty() { Path::new(".") } else { dir };
        Robot::from_urdf_str(&text, path, dir, opts)
    }

    /// A robot from URDF text; `source` names it in errors, `dir` resolves relative meshes.
    pub fn from_urdf_str(
        text: &str,
        source: &Path,
        dir: &Path,
        opts: &LoadOptions,
    ) -> Result<Robot> {
        let ctx = Ctx { path: source, dir, opts };
        if let Some(err) = find_bad_number(text) {
            return Err(ctx.err(err.element, UrdfErrorKind::Parse { message: err.message }));
        }
        let urdf = urdf_rs::read_from_string(text).map_err(|e| {
            ctx.err("robot", UrdfErrorKind::Parse { message: format!("not a readable URDF: {e}") })
        })?;
        build(&ctx, &urdf)
    }

    /// A built-in name or a path to a `.urdf` file.
    pub fn resolve(name_or_path: &str, opts: &LoadOptions) -> Result<Robot> {
        if BUILTIN_ROBOTS.contains(&name_or_path) {
            return Robot::builtin(name_or_path, opts);
        }
        let path = Path::new(name_or_path);
        if path.extension().is_some_and(|e| e.eq_ignore_ascii_case("urdf")) || path.exists() {
            return Robot::from_urdf_file(path, opts);
        }
        Err(Error::UnknownRobot {
            name: name_or_path.to_string(),
            known: BUILTIN_ROBOTS.join(", "),
        })
    }
}

/// Parses `NAME=DIR` (the `--package-path` option).
pub fn parse_package_path(text: &str) -> Option<(String, PathBuf)> {
    let (name, dir) = text.split_once('=')?;
    let name = name.trim();
    if name.is_empty() || dir.is_empty() {
        return None;
    }
    Some((name.to_string(), PathBuf::from(dir)))
}

/// The loader's context: the file, its folder, the options.
struct Ctx<'a> {
    path: &'a Path,
    dir: &'a Path,
    opts: &'a LoadOptions,
}

impl Ctx<'_> {
    fn err(&self, element: impl Into<String>, kind: UrdfErrorKind) -> Error {
        Error::Urdf { path: self.path.to_path_buf(), element: element.into(), kind }
    }
}

fn joint_element(name: &str) -> String {
    format!("joint `{name}`")
}

fn link_element(name: &str) -> String {
    format!("link `{name}`")
}

/// A URDF `<origin>` as an isometry (R = Rz(yaw) Ry(pitch) Rx(roll)); `None` when not finite.
fn pose_of(origin: &urdf_rs::Pose) -> Option<Isometry3<Real>> {
    let [x, y, z] = origin.xyz.0;
    let [roll, pitch, yaw] = origin.rpy.0;
    if ![x, y, z, roll, pitch, yaw].iter().all(|v| v.is_finite()) {
        return None;
    }
    Some(Isometry3::from_parts(
        Translation3::new(x, y, z),
        UnitQuaternion::from_euler_angles(roll, pitch, yaw),
    ))
}

#[cfg(test)]
mod tests;
