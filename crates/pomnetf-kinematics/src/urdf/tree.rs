//! Building the robot from a parsed URDF: the link tree checked (missing links, two parents,
//! cycles, one root), the base and tool picked, the frames ordered from the base.

use std::collections::HashMap;
use std::fmt::Write as _;

use nalgebra::Unit;
use pomnetf_geometry::math::{Isometry3, Real, Vector3};

use super::geometry::link_shapes;
use super::{Ctx, joint_element, link_element, pose_of};
use crate::error::{JointProblem, Result, UrdfErrorKind};
use crate::robot::{Frame, HeldJoint, Joint, JointKind, Robot, RobotParts, ShapeSource};

/// Builds the robot from a parsed URDF: checks the tree, picks base and tool, orders frames.
pub(super) fn build(ctx: &Ctx<'_>, urdf: &urdf_rs::Robot) -> Result<Robot> {
    let mut link_index: HashMap<&str, usize> = HashMap::new();
    for (i, link) in urdf.links.iter().enumerate() {
        if link_index.insert(link.name.as_str(), i).is_some() {
            return Err(
                ctx.err(link_element(&link.name), UrdfErrorKind::Duplicate { what: "link" })
            );
        }
    }
    // parent_joint[link] = the joint whose child it is.
    let mut parent_joint: Vec<Option<usize>> = vec![None; urdf.links.len()];
    let mut children: Vec<Vec<usize>> = vec![Vec::new(); urdf.links.len()];
    let mut joint_names: HashMap<&str, usize> = HashMap::new();
    for (j, joint) in urdf.joints.iter().enumerate() {
        if joint_names.insert(joint.name.as_str(), j).is_some() {
            return Err(
                ctx.err(joint_element(&joint.name), UrdfErrorKind::Duplicate { what: "joint" })
            );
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
            ctx.err(&element, UrdfErrorKind::InvalidJoint(JointProblem::NonFiniteOrigin))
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
                    UrdfErrorKind::InvalidJoint(JointProblem::NotADirection {
                        axis: uj.axis.xyz.0,
                    }),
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
                    UrdfErrorKind::InvalidJoint(JointProblem::MissingLimits {
                        kind: kind.as_str(),
                    }),
                ));
            }
            if lower.is_nan() || upper.is_nan() || lower > upper {
                return Err(ctx.err(
                    &element,
                    UrdfErrorKind::InvalidJoint(JointProblem::NotAnInterval { lower, upper }),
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
