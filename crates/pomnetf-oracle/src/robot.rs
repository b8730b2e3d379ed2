//! The oracle's own robot: a URDF read with urdf-rs, its own forward-kinematics walk over the
//! link tree, and collision shapes built from the URDF's `<collision>` elements.
//!
//! - [`OracleRobot::from_urdf_str`]: the links below a base link in topological order; the
//!   chain of movable joints from the base to the tool link gives the configuration `q`;
//!   every other movable joint below the *hand* (the link the tool hangs from) is a finger,
//!   held at half the finger width (a mimic joint follows its leader); any other movable joint
//!   off the chain is held at 0 clamped into its limits.
//! - [`OracleRobot::fk`]: `base_from_link` of every link for a `q` and a finger width.
//! - Shapes: `<box>`, `<sphere>`, `<cylinder>` and `<capsule>` (axis along the link frame's
//!   z in URDF; parry's cylinder runs along y, so it is turned; the capsule is built from its
//!   two end points), and `<mesh>` (binary or ASCII STL, scaled, as its convex hull).
//! - Self-collision pairs: links with shapes that are neither rigidly joined (by fixed joints)
//!   nor one movable joint apart, minus the pairs the caller allows
//!   ([`OracleRobot::with_allowed_pairs`], e.g. an SRDF's `disable_collisions` through
//!   [`srdf_disabled_pairs`]).
//!
//! The rotation of an `rpy` triple is R = Rz(yaw) Ry(pitch) Rx(roll).

use std::path::Path;

use nalgebra::{Isometry3, Translation3, Unit, UnitQuaternion, Vector3};

use crate::error::{Error, Result};

mod shapes;
mod srdf;

pub(crate) use shapes::LinkShape;
use shapes::shape_of;
pub use srdf::srdf_disabled_pairs;

/// A robot as the oracle reads it from URDF text.
#[derive(Debug, Clone)]
pub struct OracleRobot {
    name: String,
    links: Vec<Link>,
    /// Link indices whose joint is a chain joint, base to tool: `q[k]` moves `links[chain[k]]`.
    chain: Vec<usize>,
    tool: usize,
    hand: Vec<bool>,
    base_body: Vec<bool>,
    self_pairs: Vec<(usize, usize)>,
}

/// One link with the joint that attaches it to its parent.
#[derive(Debug, Clone)]
struct Link {
    name: String,
    parent: Option<usize>,
    joint: Option<JointModel>,
    shapes: Vec<LinkShape>,
}

#[derive(Debug, Clone)]
struct JointModel {
    name: String,
    motion: Motion,
    /// `parent_from_joint`: the joint's `<origin>`.
    origin: Isometry3<f64>,
    axis: Unit<Vector3<f64>>,
    lower: f64,
    upper: f64,
    role: Role,
    /// `(leader's link index, multiplier, offset)` of a `<mimic>` joint.
    mimic: Option<(usize, f64, f64)>,
}

#[derive(Debug, Clone, Copy, PartialEq)]
enum Motion {
    Revolute,
    Prismatic,
    Fixed,
}

#[derive(Debug, Clone, Copy, PartialEq)]
enum Role {
    /// Coordinate `k` of `q`.
    Chain(usize),
    /// A finger: half the finger width.
    Finger,
    /// Off the chain, not a finger: 0 clamped into the limits.
    Held,
    /// A fixed joint.
    Fixed,
}

/// The limits of a chain joint, rad (m for a prismatic joint).
#[derive(Debug, Clone, PartialEq)]
pub struct JointLimits {
    /// The joint's name.
    pub name: String,
    /// Lower limit (`-inf` for a continuous joint).
    pub lower: f64,
    /// Upper limit (`+inf` for a continuous joint).
    pub upper: f64,
}

impl OracleRobot {
    /// The robot of `text` (a URDF) from link `base` down, with the chain from `base` to
    /// `tool`. `mesh_dir` resolves `<mesh>` file names (`package://<pkg>/` and `file://`
    /// prefixes dropped, relative names joined to it); without it a mesh is an error.
    pub fn from_urdf_str(
        text: &str,
        base: &str,
        tool: &str,
        mesh_dir: Option<&Path>,
    ) -> Result<OracleRobot> {
        let urdf = urdf_rs::read_from_string(text)?;
        let link_of = |name: &str| urdf.links.iter().position(|l| l.name == name);
        let Some(base_index) = link_of(base) else {
            return Err(Error::NoLink { name: base.into(), what: "base" });
        };
        if link_of(tool).is_none() {
            return Err(Error::NoLink { name: tool.into(), what: "tool" });
        }
        // Breadth-first from the base: a parent always comes before its children.
        let mut order: Vec<(usize, Option<usize>, Option<usize>)> = vec![(base_index, None, None)];
        let mut head = 0;
        while head < order.len() {
            let (urdf_link, _, _) = order[head];
            let name = &urdf.links[urdf_link].name;
            for (j, joint) in urdf.joints.iter().enumerate() {
                if &joint.parent.link == name
                    && let Some(child) = link_of(&joint.child.link)
                {
                    order.push((child, Some(head), Some(j)));
                }
            }
            head += 1;
        }
        let Some(tool_index) = order.iter().position(|(l, _, _)| urdf.links[*l].name == tool)
        else {
            return Err(Error::NotBelow { base: base.into(), tool: tool.into() });
        };
        // The chain: the links from the tool up to the base whose joint moves.
        let mut on_chain = vec![false; order.len()];
        let mut k = tool_index;
        while let Some(parent) = order[k].1 {
            on_chain[k] = true;
            k = parent;
        }
        // The hand: the tool's parent link and everything below it.
        let hand_root = order[tool_index].1.unwrap_or(tool_index);
        let hand: Vec<bool> = (0..order.len())
            .map(|i| {
                let mut k = Some(i);
                while let Some(at) = k {
                    if at == hand_root {
                        return true;
                    }
                    k = order[at].1;
                }
                false
            })
            .collect();

        let mut links = Vec::with_capacity(order.len());
        for (i, &(urdf_link, parent, joint)) in order.iter().enumerate() {
            let link = &urdf.links[urdf_link];
            let joint = match joint {
                None => None,
                Some(j) => {
                    let joint = &urdf.joints[j];
                    let motion = match joint.joint_type {
                        urdf_rs::JointType::Revolute | urdf_rs::JointType::Continuous => {
                            Motion::Revolute
                        }
                        urdf_rs::JointType::Prismatic => Motion::Prismatic,
                        urdf_rs::JointType::Fixed => Motion::Fixed,
                        ref other => {
                            return Err(Error::JointKind {
                                joint: joint.name.clone(),
                                kind: format!("{other:?}").to_lowercase(),
                            });
                        }
                    };
                    let (lower, upper) = if joint.joint_type == urdf_rs::JointType::Continuous {
                        (f64::NEG_INFINITY, f64::INFINITY)
                    } else {
                        (joint.limit.lower, joint.limit.upper)
                    };
                    let role = match motion {
                        Motion::Fixed => Role::Fixed,
                        _ if on_chain[i] => Role::Chain(0),
                        _ if hand[i] => Role::Finger,
                        _ => Role::Held,
                    };
                    let axis = Unit::try_new(Vector3::from(joint.axis.xyz.0), 1e-12)
                        .unwrap_or_else(Vector3::x_axis);
                    Some(JointModel {
                        name: joint.name.clone(),
                        motion,
                        origin: pose_of(&joint.origin),
                        axis,
                        lower,
                        upper,
                        role,
                        mimic: None,
                    })
                }
            };
            let mut shapes = Vec::new();
            for c in &link.collision {
                shapes.push(shape_of(&link.name, &c.origin, &c.geometry, mesh_dir)?);
            }
            links.push(Link { name: link.name.clone(), parent, joint, shapes });
        }
        // Chain coordinates in base-to-tool order (breadth-first order is that order along
        // one path), and mimic leaders by joint name.
        let mut chain = Vec::new();
        for (i, link) in links.iter_mut().enumerate() {
            if let Some(j) = &mut link.joint
                && j.role == Role::Chain(0)
            {
                j.role = Role::Chain(chain.len());
                chain.push(i);
            }
        }
        for (i, &(_, _, joint)) in order.iter().enumerate() {
            let Some(j) = joint else { continue };
            let Some(m) = &urdf.joints[j].mimic else { continue };
            let leader = links
                .iter()
                .position(|l| l.joint.as_ref().is_some_and(|lj| lj.name == m.joint))
                .ok_or_else(|| Error::NoLink { name: m.joint.clone(), what: "mimic leader" })?;
            let mimic = (leader, m.multiplier.unwrap_or(1.0), m.offset.unwrap_or(0.0));
            if let Some(jm) = &mut links[i].joint
                && !matches!(jm.role, Role::Chain(_))
            {
                jm.mimic = Some(mimic);
            }
        }
        // The base's rigid body: the links joined to the base by fixed joints only.
        let mut base_body = vec![false; links.len()];
        for i in 0..links.len() {
            base_body[i] = match (&links[i].joint, links[i].parent) {
                (None, _) => true,
                (Some(j), Some(p)) => j.motion == Motion::Fixed && base_body[p],
                (Some(_), None) => false,
            };
        }
        let mut robot = OracleRobot {
            name: urdf.name.clone(),
            links,
            chain,
            tool: tool_index,
            hand,
            base_body,
            self_pairs: Vec::new(),
        };
        robot.self_pairs = robot.candidate_self_pairs(&[]);
        Ok(robot)
    }

    /// The same robot with the link pairs in `pairs` left out of the self-collision check
    /// (in either order). A name that is no link of the robot is an error.
    pub fn with_allowed_pairs<S: AsRef<str>>(mut self, pairs: &[(S, S)]) -> Result<OracleRobot> {
        let mut allowed = Vec::new();
        for (a, b) in pairs {
            let (a, b) = (a.as_ref(), b.as_ref());
            let ia = self.link_index(a).ok_or_else(|| Error::NoLink {
                name: a.into(),
                what: "allowed self-collision pair",
            })?;
            let ib = self.link_index(b).ok_or_else(|| Error::NoLink {
                name: b.into(),
                what: "allowed self-collision pair",
            })?;
            allowed.push((ia.min(ib), ia.max(ib)));
        }
        self.self_pairs = self.candidate_self_pairs(&allowed);
        Ok(self)
    }

    /// The pairs of links with shapes that are not rigidly joined, not one movable joint
    /// apart, and not in `allowed` (each pair as `(min, max)`).
    fn candidate_self_pairs(&self, allowed: &[(usize, usize)]) -> Vec<(usize, usize)> {
        // The rigid body of a link: the nearest link at or above it whose joint moves.
        let body: Vec<usize> = {
            let mut body = vec![0; self.links.len()];
            for (i, l) in self.links.iter().enumerate() {
                body[i] = match (&l.joint, l.parent) {
                    (Some(j), Some(p)) if j.motion == Motion::Fixed => body[p],
                    _ => i,
                };
            }
            body
        };
        let parent_body = |b: usize| self.links[b].parent.map(|p| body[p]);
        let mut res = Vec::new();
        for a in 0..self.links.len() {
            for b in a + 1..self.links.len() {
                if self.links[a].shapes.is_empty() || self.links[b].shapes.is_empty() {
                    continue;
                }
                let (ba, bb) = (body[a], body[b]);
                if ba == bb || parent_body(ba) == Some(bb) || parent_body(bb) == Some(ba) {
                    continue;
                }
                if allowed.contains(&(a, b)) {
                    continue;
                }
                res.push((a, b));
            }
        }
        res
    }

    /// The robot's name in the URDF.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// The chain joints' names, base to tool: the order of `q`.
    pub fn joint_names(&self) -> Vec<String> {
        self.chain.iter().map(|&i| self.joint(i).name.clone()).collect()
    }

    /// The chain joints' limits, base to tool.
    pub fn joint_limits(&self) -> Vec<JointLimits> {
        self.chain
            .iter()
            .map(|&i| {
                let j = self.joint(i);
                JointLimits { name: j.name.clone(), lower: j.lower, upper: j.upper }
            })
            .collect()
    }

    /// Number of chain joints.
    pub fn dof(&self) -> usize {
        self.chain.len()
    }

    /// The links' names, in the order of [`OracleRobot::fk`].
    pub fn link_names(&self) -> Vec<&str> {
        self.links.iter().map(|l| l.name.as_str()).collect()
    }

    /// The index of link `name` in the order of [`OracleRobot::fk`].
    pub fn link_index(&self, name: &str) -> Option<usize> {
        self.links.iter().position(|l| l.name == name)
    }

    /// The tool link's index.
    pub fn tool(&self) -> usize {
        self.tool
    }

    /// The link pairs checked for self-collision, by name.
    pub fn self_collision_pairs(&self) -> Vec<(&str, &str)> {
        self.self_pairs
            .iter()
            .map(|&(a, b)| (self.links[a].name.as_str(), self.links[b].name.as_str()))
            .collect()
    }

    /// True for the links of the hand: the link the tool frame hangs from and every link
    /// below it (the palm, the fingers).
    pub fn is_hand(&self, link: usize) -> bool {
        self.hand[link]
    }

    /// True for a finger: a link moved by a finger joint (or fixed below one).
    pub fn is_finger(&self, link: usize) -> bool {
        let mut at = Some(link);
        while let Some(l) = at {
            match &self.links[l].joint {
                Some(j) if j.motion != Motion::Fixed => return j.role == Role::Finger,
                _ => at = self.links[l].parent,
            }
        }
        false
    }

    /// True for the links no joint moves (the base and what is fixed to it).
    pub fn is_base(&self, link: usize) -> bool {
        self.base_body[link]
    }

    /// Number of collision shapes of link `link`.
    pub fn n_shapes(&self, link: usize) -> usize {
        self.links[link].shapes.len()
    }

    fn joint(&self, link: usize) -> &JointModel {
        self.links[link].joint.as_ref().expect("chain links have joints")
    }

    pub(crate) fn shapes(&self, link: usize) -> &[LinkShape] {
        &self.links[link].shapes
    }

    pub(crate) fn self_pairs(&self) -> &[(usize, usize)] {
        &self.self_pairs
    }

    pub(crate) fn link_name(&self, link: usize) -> &str {
        &self.links[link].name
    }

    /// `base_from_link` of every link at the chain configuration `q` (length
    /// [`OracleRobot::dof`]) with the fingers `finger_width` apart (each finger joint at
    /// half of it, clamped into its limits).
    pub fn fk(&self, q: &[f64], finger_width: f64) -> Vec<Isometry3<f64>> {
        let mut out = Vec::new();
        self.fk_into(q, finger_width, &mut out);
        out
    }

    /// [`OracleRobot::fk`] into a caller's buffer.
    pub fn fk_into(&self, q: &[f64], finger_width: f64, out: &mut Vec<Isometry3<f64>>) {
        assert_eq!(q.len(), self.dof(), "q has one value per chain joint");
        out.clear();
        for (i, link) in self.links.iter().enumerate() {
            let Some(parent) = link.parent else {
                out.push(Isometry3::identity());
                continue;
            };
            let j = link.joint.as_ref().expect("every link but the base has a joint");
            let value = self.joint_value(i, q, finger_width, 0);
            let motion = match j.motion {
                Motion::Fixed => Isometry3::identity(),
                Motion::Revolute => Isometry3::from_parts(
                    Translation3::identity(),
                    UnitQuaternion::from_axis_angle(&j.axis, value),
                ),
                Motion::Prismatic => Isometry3::from_parts(
                    Translation3::from(j.axis.into_inner() * value),
                    UnitQuaternion::identity(),
                ),
            };
            let pose = out[parent] * j.origin * motion;
            out.push(pose);
        }
    }

    /// The value of the joint of link `link`.
    fn joint_value(&self, link: usize, q: &[f64], finger_width: f64, depth: usize) -> f64 {
        let j = self.links[link].joint.as_ref().expect("a joint");
        if let Role::Chain(k) = j.role {
            return q[k];
        }
        if let Some((leader, multiplier, offset)) = j.mimic
            && depth < 8
        {
            return multiplier * self.joint_value(leader, q, finger_width, depth + 1) + offset;
        }
        match j.role {
            Role::Finger => (finger_width / 2.0).clamp(j.lower.min(j.upper), j.upper.max(j.lower)),
            Role::Held => 0.0f64.clamp(j.lower.min(j.upper), j.upper.max(j.lower)),
            _ => 0.0,
        }
    }
}

/// R = Rz(yaw) Ry(pitch) Rx(roll).
pub(crate) fn rpy_rotation(roll: f64, pitch: f64, yaw: f64) -> UnitQuaternion<f64> {
    UnitQuaternion::from_axis_angle(&Vector3::z_axis(), yaw)
        * UnitQuaternion::from_axis_angle(&Vector3::y_axis(), pitch)
        * UnitQuaternion::from_axis_angle(&Vector3::x_axis(), roll)
}

fn pose_of(p: &urdf_rs::Pose) -> Isometry3<f64> {
    let [x, y, z] = p.xyz.0;
    let [r, pi, ya] = p.rpy.0;
    Isometry3::from_parts(Translation3::new(x, y, z), rpy_rotation(r, pi, ya))
}

#[cfg(test)]
mod tests;
