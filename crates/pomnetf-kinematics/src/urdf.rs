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

use std::collections::HashMap;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use nalgebra::Unit;
use parry3d_f64::shape::SharedShape;
use pomnetf_geometry::Primitive;
use pomnetf_geometry::math::{Isometry3, Point3, Real, Translation3, UnitQuaternion, Vector3};

use crate::error::{Error, Result, UrdfErrorKind};
use crate::robot::{Frame, HeldJoint, Joint, JointKind, LinkShape, Robot, RobotParts, ShapeSource};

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

/// Builds the robot from a parsed URDF: checks the tree, picks base and tool, orders frames.
fn build(ctx: &Ctx<'_>, urdf: &urdf_rs::Robot) -> Result<Robot> {
    let mut link_index: HashMap<&str, usize> = HashMap::new();
    for (i, link) in urdf.links.iter().enumerate() {
        if link_index.insert(link.name.as_str(), i).is_some() {
            return Err(ctx.err(
                link_element(&link.name),
                UrdfErrorKind::Parse { message: "the link is defined twice".into() },
            ));
        }
    }
    // parent_joint[link] = the joint whose child it is.
    let mut parent_joint: Vec<Option<usize>> = vec![None; urdf.links.len()];
    let mut children: Vec<Vec<usize>> = vec![Vec::new(); urdf.links.len()];
    let mut joint_names: HashMap<&str, usize> = HashMap::new();
    for (j, joint) in urdf.joints.iter().enumerate() {
        if joint_names.insert(joint.name.as_str(), j).is_some() {
            return Err(ctx.err(
                joint_element(&joint.name),
                UrdfErrorKind::Parse { message: "the joint is defined twice".into() },
            ));
        }
        let find = |role: &'static str, link: &str| {
            link_index.get(link).copied().ok_or_else(|| {
                ctx.err(
                    joint_element(&joint.name),
                    UrdfErrorKind::MissingLink { role, link: link.to_string() },
                )
            })
        };
        let parent = find("parent", &joint.parent.link)?;
        let child = find("child", &joint.child.link)?;
        if let Some(first) = parent_joint[child] {
            return Err(ctx.err(
                link_element(&joint.child.link),
                UrdfErrorKind::TwoParents {
                    first: urdf.joints[first].name.clone(),
                    second: joint.name.clone(),
                },
            ));
        }
        parent_joint[child] = Some(j);
        children[parent].push(j);
    }
    let parent_link =
        |link: usize| parent_joint[link].map(|j| link_index[urdf.joints[j].parent.link.as_str()]);
    // Cycles: walking up from any link must end at a root.
    for start in 0..urdf.links.len() {
        let mut seen = vec![start];
        let mut at = start;
        while let Some(p) = parent_link(at) {
            if let Some(pos) = seen.iter().position(|&s| s == p) {
                let mut cycle: Vec<&str> =
                    seen[pos..].iter().rev().map(|&l| urdf.links[l].name.as_str()).collect();
                cycle.push(urdf.links[p].name.as_str());
                return Err(ctx.err(
                    joint_element(&urdf.joints[parent_joint[at].expect("has a parent")].name),
                    UrdfErrorKind::Cycle { links: cycle.join(" -> ") },
                ));
            }
            seen.push(p);
            at = p;
        }
    }
    let names = || urdf.links.iter().map(|l| l.name.as_str()).collect::<Vec<_>>().join(", ");
    let base = match &ctx.opts.base {
        Some(name) => *link_index.get(name.as_str()).ok_or_else(|| {
            ctx.err("base", UrdfErrorKind::UnknownFrame { name: name.clone(), known: names() })
        })?,
        None => {
            let roots: Vec<usize> =
                (0..urdf.links.len()).filter(|&l| parent_joint[l].is_none()).collect();
            if roots.len() != 1 {
                let found = if roots.is_empty() {
                    "none".to_string()
                } else {
                    roots
                        .iter()
                        .map(|&l| urdf.links[l].name.as_str())
                        .collect::<Vec<_>>()
                        .join(", ")
                };
                return Err(ctx.err("robot", UrdfErrorKind::Roots { found }));
            }
            roots[0]
        }
    };
    // The links under the base, depth first in file order.
    let mut order = Vec::new();
    let mut stack = vec![base];
    while let Some(link) = stack.pop() {
        order.push(link);
        for &j in children[link].iter().rev() {
            stack.push(link_index[urdf.joints[j].child.link.as_str()]);
        }
    }
    let tool = match &ctx.opts.tool {
        Some(name) => {
            let tool = *link_index.get(name.as_str()).ok_or_else(|| {
                ctx.err("tool", UrdfErrorKind::UnknownFrame { name: name.clone(), known: names() })
            })?;
            if !order.contains(&tool) {
                return Err(ctx.err(
                    link_element(name),
                    UrdfErrorKind::NoPath {
                        base: urdf.links[base].name.clone(),
                        tool: name.clone(),
                    },
                ));
            }
            tool
        }
        None => default_tool(ctx, urdf, &order, &children)?,
    };
    let mut on_chain = vec![false; urdf.links.len()];
    let mut at = Some(tool);
    while let Some(link) = at {
        on_chain[link] = true;
        if link == base {
            break;
        }
        at = parent_link(link);
    }

    let mut frame_of_link = vec![usize::MAX; urdf.links.len()];
    let mut frames = Vec::with_capacity(order.len());
    let mut joints = Vec::new();
    let mut held: Vec<HeldJoint> = Vec::new();
    let mut digest = String::new();
    let _ = write!(
        digest,
        "robot {}|base {}|tool {}",
        urdf.name, urdf.links[base].name, urdf.links[tool].name
    );
    for &link in &order {
        let k = frames.len();
        frame_of_link[link] = k;
        let link_data = &urdf.links[link];
        let shapes = link_shapes(ctx, link_data)?;
        for s in &shapes {
            // A mesh hull by its file's name and its points, not the file's full path: the
            // same robot in another checkout has the same digest (and reuses its caches).
            let source = match &s.source {
                ShapeSource::Primitive(p) => format!("{p:?}"),
                ShapeSource::MeshHull { path, scale, hull_vertices } => format!(
                    "MeshHull {:?} {scale:?} {hull_vertices}",
                    path.file_name().unwrap_or_default()
                ),
            };
            let _ = write!(digest, "|shape {}:{:?}:{source}", link_data.name, s.link_from_shape);
            if let (ShapeSource::MeshHull { .. }, Some(poly)) =
                (&s.source, s.shape.as_convex_polyhedron())
            {
                let _ = write!(digest, ":{:?}", poly.points());
            }
        }
        if link == base {
            frames.push(Frame {
                name: link_data.name.clone(),
                parent: None,
                joint_name: None,
                parent_from_origin: Isometry3::identity(),
                joint: None,
                body: 0,
                shapes,
            });
            continue;
        }
        let j = parent_joint[link].expect("every link below the base has a parent joint");
        let uj = &urdf.joints[j];
        let element = joint_element(&uj.name);
        let origin = pose_of(&uj.origin).ok_or_else(|| {
            ctx.err(
                &element,
                UrdfErrorKind::InvalidJoint { reason: "the origin is not finite".into() },
            )
        })?;
        let parent = frame_of_link[link_index[uj.parent.link.as_str()]];
        debug_assert!(parent < k);
        let kind = match uj.joint_type {
            urdf_rs::JointType::Revolute => Some(JointKind::Revolute),
            urdf_rs::JointType::Continuous => Some(JointKind::Continuous),
            urdf_rs::JointType::Prismatic => Some(JointKind::Prismatic),
            urdf_rs::JointType::Fixed => None,
            ref other => {
                if on_chain[link] {
                    return Err(ctx.err(
                        &element,
                        UrdfErrorKind::UnsupportedJoint {
                            kind: format!("{other:?}").to_lowercase(),
                        },
                    ));
                }
                None
            }
        };
        let _ = write!(
            digest,
            "|frame {} <- {} by {} {:?} {:?}",
            link_data.name, uj.parent.link, uj.name, uj.joint_type, origin
        );
        let mut frame = Frame {
            name: link_data.name.clone(),
            parent: Some(parent),
            joint_name: Some(uj.name.clone()),
            parent_from_origin: origin,
            joint: None,
            body: 0,
            shapes,
        };
        if let Some(kind) = kind {
            let axis = Vector3::from(uj.axis.xyz.0);
            if !axis.iter().all(|c| c.is_finite()) || axis.norm() < 1e-12 {
                return Err(ctx.err(
                    &element,
                    UrdfErrorKind::InvalidJoint {
                        reason: format!("the axis {:?} is not a direction", uj.axis.xyz.0),
                    },
                ));
            }
            let axis = Unit::new_normalize(axis);
            let (lower, upper) = match kind {
                JointKind::Continuous => (Real::NEG_INFINITY, Real::INFINITY),
                _ => (uj.limit.lower, uj.limit.upper),
            };
            // urdf-rs fills an absent <limit> of a URDF 1.0 file with zeros.
            let no_limit = uj.limit == urdf_rs::JointLimit::default();
            if kind != JointKind::Continuous && no_limit {
                return Err(ctx.err(
                    &element,
                    UrdfErrorKind::InvalidJoint {
                        reason: format!(
                            "a {} joint needs <limit lower=.. upper=.. effort=.. velocity=..>",
                            kind.as_str()
                        ),
                    },
                ));
            }
            if lower.is_nan() || upper.is_nan() || lower > upper {
                return Err(ctx.err(
                    &element,
                    UrdfErrorKind::InvalidJoint {
                        reason: format!(
                            "the limits lower = {lower}, upper = {upper} are not an interval"
                        ),
                    },
                ));
            }
            let _ = write!(digest, " {:?} axis {:?} [{lower}, {upper}]", kind, axis);
            if on_chain[link] {
                if let Some(mimic) = &uj.mimic {
                    return Err(ctx.err(
                        &element,
                        UrdfErrorKind::UnsupportedJoint {
                            kind: format!("mimic (of `{}`)", mimic.joint),
                        },
                    ));
                }
                frame.joint = Some(joints.len());
                joints.push(Joint {
                    name: uj.name.clone(),
                    kind,
                    axis,
                    lower,
                    upper,
                    velocity: if uj.limit.velocity > 0.0 {
                        uj.limit.velocity
                    } else {
                        Real::INFINITY
                    },
                    frame: k,
                });
            } else {
                let value = 0.0_f64.clamp(lower, upper);
                frame.parent_from_origin = origin * kind.motion(&axis, value);
                held.push(HeldJoint {
                    name: uj.name.clone(),
                    kind,
                    axis,
                    lower,
                    upper,
                    value,
                    mimic: None,
                    parent_from_origin: origin,
                    frame: k,
                });
            }
        }
        frames.push(frame);
    }
    // Mimic relations among held joints.
    for k in 0..held.len() {
        let uj = &urdf.joints[joint_names[held[k].name.as_str()]];
        if let Some(mimic) = &uj.mimic
            && let Some(of) = held.iter().position(|h| h.name == mimic.joint)
        {
            held[k].mimic =
                Some((of, mimic.multiplier.unwrap_or(1.0), mimic.offset.unwrap_or(0.0)));
        }
    }
    Ok(Robot::from_parts(RobotParts {
        name: urdf.name.clone(),
        source: ctx.path.to_path_buf(),
        frames,
        joints,
        held,
        tool: frame_of_link[tool],
        digest_text: digest,
    }))
}

/// The default tool: the one `tool0` / `tcp` / `*_tcp` link, else the one leaf.
fn default_tool(
    ctx: &Ctx<'_>,
    urdf: &urdf_rs::Robot,
    order: &[usize],
    children: &[Vec<usize>],
) -> Result<usize> {
    let named: Vec<usize> = order
        .iter()
        .copied()
        .filter(|&l| {
            let n = urdf.links[l].name.as_str();
            n == "tool0" || n == "tcp" || n.ends_with("_tcp")
        })
        .collect();
    if named.len() == 1 {
        return Ok(named[0]);
    }
    let leaves: Vec<usize> = order.iter().copied().filter(|&l| children[l].is_empty()).collect();
    if leaves.len() == 1 {
        return Ok(leaves[0]);
    }
    let candidates = if named.len() > 1 { named } else { leaves };
    Err(ctx.err(
        "tool",
        UrdfErrorKind::AmbiguousTool {
            leaves: candidates
                .iter()
                .map(|&l| urdf.links[l].name.as_str())
                .collect::<Vec<_>>()
                .join(", "),
        },
    ))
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

/// The collision shapes of a link.
fn link_shapes(ctx: &Ctx<'_>, link: &urdf_rs::Link) -> Result<Vec<LinkShape>> {
    let mut res = Vec::with_capacity(link.collision.len());
    for (index, collision) in link.collision.iter().enumerate() {
        let element = link_element(&link.name);
        let invalid =
            |reason: String| ctx.err(&element, UrdfErrorKind::InvalidGeometry { index, reason });
        let origin =
            pose_of(&collision.origin).ok_or_else(|| invalid("the origin is not finite".into()))?;
        let positive = |what: &str, v: Real| -> Result<Real> {
            if v.is_finite() && v > 0.0 {
                Ok(v)
            } else {
                Err(invalid(format!("{what} = {v}: must be positive")))
            }
        };
        let primitive = match &collision.geometry {
            urdf_rs::Geometry::Box { size } => {
                let [sx, sy, sz] = size.0;
                Some(Primitive::Box {
                    size: Vector3::new(
                        positive("size[0]", sx)?,
                        positive("size[1]", sy)?,
                        positive("size[2]", sz)?,
                    ),
                })
            }
            urdf_rs::Geometry::Cylinder { radius, length } => Some(Primitive::Cylinder {
                radius: positive("radius", *radius)?,
                height: positive("length", *length)?,
            }),
            urdf_rs::Geometry::Capsule { radius, length } => {
                // `length` is the cylindrical part between the caps' centers (as in SDF).
                let radius = positive("radius", *radius)?;
                if !(length.is_finite() && *length >= 0.0) {
                    return Err(invalid(format!("length = {length}: must be at least 0")));
                }
                Some(Primitive::Capsule { radius, height: length + 2.0 * radius })
            }
            urdf_rs::Geometry::Sphere { radius } => {
                Some(Primitive::Sphere { radius: positive("radius", *radius)? })
            }
            urdf_rs::Geometry::Mesh { .. } => None,
        };
        if let Some(primitive) = primitive {
            let (frame_from_parry, shape) = primitive.to_shared();
            res.push(LinkShape {
                link_from_shape: origin * frame_from_parry,
                shape,
                source: ShapeSource::Primitive(primitive),
            });
            continue;
        }
        let urdf_rs::Geometry::Mesh { filename, scale } = &collision.geometry else {
            unreachable!("every other geometry is a primitive");
        };
        let scale = scale.map_or([1.0; 3], |s| s.0);
        if !scale.iter().all(|s| s.is_finite() && *s != 0.0) {
            return Err(invalid(format!("mesh scale {scale:?}: must be finite and non-zero")));
        }
        let mesh_err = |reason: String| {
            ctx.err(&element, UrdfErrorKind::Mesh { filename: filename.clone(), reason })
        };
        let path = resolve_mesh(filename, ctx.dir, &ctx.opts.package_paths).map_err(mesh_err)?;
        let mesh = pomnetf_geometry::load::mesh(&path).map_err(|e| mesh_err(e.to_string()))?;
        let points: Vec<Point3<Real>> = mesh
            .vertices
            .iter()
            .map(|v| Point3::new(v.x * scale[0], v.y * scale[1], v.z * scale[2]))
            .collect();
        let shape = SharedShape::convex_hull(&points).ok_or_else(|| {
            mesh_err(format!(
                "{}: the mesh is flat or degenerate, so it has no convex hull",
                path.display()
            ))
        })?;
        let hull_vertices = shape.as_convex_polyhedron().map_or(0, |p| p.points().len());
        res.push(LinkShape {
            link_from_shape: origin,
            shape,
            source: ShapeSource::MeshHull { path, scale, hull_vertices },
        });
    }
    Ok(res)
}

/// The file a URDF mesh filename points to, or why none was found.
pub fn resolve_mesh(
    filename: &str,
    urdf_dir: &Path,
    package_paths: &[(String, PathBuf)],
) -> std::result::Result<PathBuf, String> {
    let existing = |p: PathBuf| -> std::result::Result<PathBuf, String> {
        if p.is_file() { Ok(p) } else { Err(format!("{}: file not found", p.display())) }
    };
    if let Some(rest) = filename.strip_prefix("package://") {
        let (package, relative) = rest.split_once('/').unwrap_or((rest, ""));
        let mut tried = Vec::new();
        for dir in package_dirs(package, package_paths) {
            let candidate = dir.join(relative);
            if candidate.is_file() {
                return Ok(candidate);
            }
            tried.push(candidate.display().to_string());
        }
        return Err(if tried.is_empty() {
            format!(
                "package `{package}` not found: give its folder with --package-path {package}=DIR \
                 (or LoadOptions::package_paths), or list its parent in ROS_PACKAGE_PATH"
            )
        } else {
            format!("file not found in package `{package}` (tried {})", tried.join(", "))
        });
    }
    if let Some(rest) = filename.strip_prefix("file://") {
        let path = Path::new(rest);
        return existing(if path.is_absolute() { path.to_path_buf() } else { urdf_dir.join(path) });
    }
    if filename.contains("://") {
        return Err("unsupported URI scheme: expected a path, file:// or package://".into());
    }
    let path = Path::new(filename);
    existing(if path.is_absolute() { path.to_path_buf() } else { urdf_dir.join(path) })
}

/// Candidate folders of a ROS package, in search order: the explicit paths, then
/// `ROS_PACKAGE_PATH` (each entry that is the package, holds it, or holds a folder holding it),
/// then `AMENT_PREFIX_PATH` (`PREFIX/share/NAME`).
fn package_dirs(package: &str, package_paths: &[(String, PathBuf)]) -> Vec<PathBuf> {
    let mut res: Vec<PathBuf> =
        package_paths.iter().filter(|(n, _)| n == package).map(|(_, d)| d.clone()).collect();
    if let Some(ros) = std::env::var_os("ROS_PACKAGE_PATH") {
        for entry in std::env::split_paths(&ros) {
            if entry.file_name().is_some_and(|n| n == package) && entry.is_dir() {
                res.push(entry.clone());
            }
            let direct = entry.join(package);
            if direct.is_dir() {
                res.push(direct);
            }
            if let Ok(read) = std::fs::read_dir(&entry) {
                let mut nested: Vec<PathBuf> = read
                    .filter_map(|e| e.ok().map(|e| e.path().join(package)))
                    .filter(|p| p.is_dir())
                    .collect();
                nested.sort();
                res.extend(nested);
            }
        }
    }
    if let Some(ament) = std::env::var_os("AMENT_PREFIX_PATH") {
        for prefix in std::env::split_paths(&ament) {
            let share = prefix.join("share").join(package);
            if share.is_dir() {
                res.push(share);
            }
        }
    }
    res
}

/// A malformed number found by [`find_bad_number`].
#[derive(Debug, Clone, PartialEq)]
struct BadNumber {
    element: String,
    message: String,
}

/// Numeric attributes by element: `(element, attribute, count)`.
const NUMERIC: &[(&str, &str, usize)] = &[
    ("origin", "xyz", 3),
    ("origin", "rpy", 3),
    ("axis", "xyz", 3),
    ("box", "size", 3),
    ("mesh", "scale", 3),
    ("cylinder", "radius", 1),
    ("cylinder", "length", 1),
    ("capsule", "radius", 1),
    ("capsule", "length", 1),
    ("sphere", "radius", 1),
    ("limit", "lower", 1),
    ("limit", "upper", 1),
    ("limit", "effort", 1),
    ("limit", "velocity", 1),
    ("mimic", "multiplier", 1),
    ("mimic", "offset", 1),
    ("mass", "value", 1),
    ("inertia", "ixx", 1),
    ("inertia", "ixy", 1),
    ("inertia", "ixz", 1),
    ("inertia", "iyy", 1),
    ("inertia", "iyz", 1),
    ("inertia", "izz", 1),
    ("dynamics", "damping", 1),
    ("dynamics", "friction", 1),
    ("safety_controller", "soft_lower_limit", 1),
    ("safety_controller", "soft_upper_limit", 1),
    ("safety_controller", "k_position", 1),
    ("safety_controller", "k_velocity", 1),
    ("calibration", "rising", 1),
    ("calibration", "falling", 1),
    ("color", "rgba", 4),
];

/// Scans the URDF text for numeric attributes that do not hold the right count of numbers, and
/// names the first one with its line and its enclosing link or joint. urdf-rs reports such
/// values without saying where they are (and skips unparsable entries of a vector), so this
/// runs first.
fn find_bad_number(text: &str) -> Option<BadNumber> {
    let bytes = text.as_bytes();
    let mut owner: Option<String> = None;
    let mut pos = 0;
    while let Some(offset) = text[pos..].find('<') {
        let start = pos + offset;
        let rest = &text[start..];
        if rest.starts_with("<!--") {
            pos = start + rest.find("-->").map_or(rest.len(), |e| e + 3);
            continue;
        }
        let end = start + rest.find('>')?;
        pos = end + 1;
        let tag = &text[start + 1..end];
        if tag.starts_with('?') || tag.starts_with('!') {
            continue;
        }
        if let Some(closing) = tag.strip_prefix('/') {
            if matches!(closing.trim(), "link" | "joint") {
                owner = None;
            }
            continue;
        }
        let self_closing = tag.ends_with('/');
        let tag = tag.trim_end_matches('/');
        let name_end = tag.find(|c: char| c.is_whitespace()).unwrap_or(tag.len());
        let element = &tag[..name_end];
        let attributes = parse_attributes(&tag[name_end..]);
        if matches!(element, "link" | "joint") {
            let name = attributes.iter().find(|(k, _)| *k == "name").map_or("?", |(_, v)| v);
            owner = (!self_closing).then(|| format!("{element} `{name}`"));
        }
        for (attribute, value) in &attributes {
            let Some(&(_, _, count)) =
                NUMERIC.iter().find(|(e, a, _)| *e == element && a == attribute)
            else {
                continue;
            };
            let parts: Vec<&str> = value.split_whitespace().collect();
            let bad = parts.iter().find(|p| p.parse::<f64>().is_err());
            if bad.is_none() && parts.len() == count {
                continue;
            }
            let line = bytes[..start].iter().filter(|&&b| b == b'\n').count() + 1;
            let what = match bad {
                Some(b) => format!("`{b}` is not a number"),
                None => format!("expected {count} numbers, found {}", parts.len()),
            };
            return Some(BadNumber {
                element: owner.clone().unwrap_or_else(|| format!("line {line}")),
                message: format!("line {line}: <{element} {attribute}=\"{value}\">: {what}"),
            });
        }
    }
    None
}

/// `name="value"` pairs of a tag's attribute text (either quote).
fn parse_attributes(text: &str) -> Vec<(&str, &str)> {
    let mut res = Vec::new();
    let mut rest = text;
    while let Some(eq) = rest.find('=') {
        let name = rest[..eq].trim();
        let after = rest[eq + 1..].trim_start();
        let Some(quote) = after.chars().next().filter(|c| *c == '"' || *c == '\'') else {
            break;
        };
        let Some(close) = after[1..].find(quote) else {
            break;
        };
        res.push((name, &after[1..1 + close]));
        rest = &after[close + 2..];
    }
    res
}

#[cfg(test)]
mod tests;
