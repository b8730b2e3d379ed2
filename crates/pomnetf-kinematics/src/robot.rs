//! The robot model: a tree of frames from a base link, the chain of movable joints from the base
//! to the tool frame, and the collision shapes of each link.
//!
//! A [`Robot`] is built by the URDF loader ([`crate::urdf`]) and is immutable afterwards: its
//! frames are stored as a flat array in topological order (a frame's parent comes before it),
//! each with its fixed `parent_from_origin` transform and, for frames moved by a chain joint,
//! the joint's axis, so that forward kinematics ([`crate::fk`]) is one pass over the array.
//!
//! Joints off the chain (a gripper's fingers) are *held*: their values are constants of the
//! model (by default 0 clamped into their limits; [`Robot::with_held_joint`] changes them), so
//! the configuration `q` holds the chain joints only, in order from the base to the tool.

use std::path::{Path, PathBuf};

pub(crate) use pomnetf_geometry::cache::digest_hex;
use pomnetf_geometry::math::{Isometry3, Real, Vector3};
use rand::Rng;

use crate::error::{Error, HeldJointErrorKind, Result, UrdfErrorKind, ValueErrorKind};
pub use crate::model::{Frame, HeldJoint, Joint, JointKind, LinkShape, ShapeSource};
use crate::touch::default_self_pairs;

/// A serial robot: frames, chain joints, collision shapes.
#[derive(Debug, Clone)]
pub struct Robot {
    name: String,
    source: PathBuf,
    frames: Vec<Frame>,
    joints: Vec<Joint>,
    held: Vec<HeldJoint>,
    chain: Vec<usize>,
    tool: usize,
    self_pairs: Vec<(usize, usize)>,
    /// Link pairs left out of self-collision checks whatever the rule finds
    /// ([`Robot::with_allowed_pairs`]), `(a, b)` with `a < b`.
    allowed_pairs: Vec<(usize, usize)>,
    reach_bound: Real,
    digest: String,
}

/// The parts the loader hands over; [`Robot::from_parts`] checks and completes them.
#[derive(Debug, Clone)]
pub(crate) struct RobotParts {
    pub(crate) name: String,
    pub(crate) source: PathBuf,
    pub(crate) frames: Vec<Frame>,
    pub(crate) joints: Vec<Joint>,
    pub(crate) held: Vec<HeldJoint>,
    pub(crate) tool: usize,
    pub(crate) digest_text: String,
}

impl Robot {
    /// Checks the parts and computes the derived data (rigid bodies, self-collision pairs,
    /// reach bound, digest).
    pub(crate) fn from_parts(parts: RobotParts) -> Robot {
        let RobotParts { name, source, mut frames, joints, held, tool, digest_text } = parts;
        debug_assert!(frames[0].parent.is_none());
        for k in 0..frames.len() {
            debug_assert!(frames[k].parent.is_none_or(|p| p < k), "frames in topological order");
            frames[k].body = match (frames[k].joint, frames[k].parent) {
                (Some(_), _) | (None, None) => k,
                (None, Some(p)) => frames[p].body,
            };
        }
        let mut chain = vec![tool];
        while let Some(p) = frames[*chain.last().expect("not empty")].parent {
            chain.push(p);
        }
        chain.reverse();
        let reach_bound = reach_bound(&frames, &joints, &chain);
        let digest = digest_hex(digest_text.as_bytes());
        let mut robot = Robot {
            name,
            source,
            frames,
            joints,
            held,
            chain,
            tool,
            self_pairs: Vec::new(),
            allowed_pairs: Vec::new(),
            reach_bound,
            digest,
        };
        robot.self_pairs = default_self_pairs(&robot.frames, &robot.joints, &robot.home());
        robot
    }

    /// The robot's name (the URDF `<robot name>`).
    pub fn name(&self) -> &str {
        &self.name
    }

    /// Where the robot came from: the URDF file, or `builtin:<name>`.
    pub fn source(&self) -> &Path {
        &self.source
    }

    /// The frames in topological order; frame 0 is the base link.
    pub fn frames(&self) -> &[Frame] {
        &self.frames
    }

    /// The number of frames (the length of an FK buffer).
    pub fn n_frames(&self) -> usize {
        self.frames.len()
    }

    /// The chain joints, in the order of `q` (from the base to the tool).
    pub fn joints(&self) -> &[Joint] {
        &self.joints
    }

    /// The number of chain joints: the length of `q`.
    pub fn dof(&self) -> usize {
        self.joints.len()
    }

    /// The joints off the chain with their held values.
    pub fn held_joints(&self) -> &[HeldJoint] {
        &self.held
    }

    /// The index of the tool frame.
    pub fn tool(&self) -> usize {
        self.tool
    }

    /// The tool frame's name.
    pub fn tool_name(&self) -> &str {
        &self.frames[self.tool].name
    }

    /// The base link's name.
    pub fn base_name(&self) -> &str {
        &self.frames[0].name
    }

    /// The frame indices from the base (0) to the tool, in order.
    pub fn chain(&self) -> &[usize] {
        &self.chain
    }

    /// The index of the frame named `name`.
    pub fn frame_index(&self, name: &str) -> Option<usize> {
        self.frames.iter().position(|f| f.name == name)
    }

    /// The frame pairs `(a, b)`, `a < b`, checked for self-collision: links of different,
    /// non-adjacent rigid bodies that do not touch at the home configuration, less the pairs
    /// of [`Robot::with_allowed_pairs`].
    pub fn self_collision_pairs(&self) -> &[(usize, usize)] {
        &self.self_pairs
    }

    /// The link pairs left out of self-collision checks by [`Robot::with_allowed_pairs`].
    pub fn allowed_pairs(&self) -> &[(usize, usize)] {
        &self.allowed_pairs
    }

    /// The robot with the links named in `pairs` left out of each other's self-collision
    /// checks (an SRDF's `disable_collisions`: pairs that cannot touch within the joint limits,
    /// or that touch by design). Pairs the rule of [`Robot::self_collision_pairs`] already
    /// leaves out are accepted. The digest records them.
    ///
    /// # Errors
    /// A pair naming a link the robot does not have ([`Error::Urdf`]).
    pub fn with_allowed_pairs(mut self, pairs: &[(&str, &str)]) -> Result<Robot> {
        for &(a, b) in pairs {
            let find = |name: &str| {
                self.frame_index(name).ok_or_else(|| Error::Urdf {
                    path: self.source.clone(),
                    element: format!("allowed collision pair `{a}` / `{b}`"),
                    kind: UrdfErrorKind::UnknownFrame {
                        name: name.to_string(),
                        known: self
                            .frames
                            .iter()
                            .map(|f| f.name.as_str())
                            .collect::<Vec<_>>()
                            .join(", "),
                    },
                })
            };
            let (ia, ib) = (find(a)?, find(b)?);
            let pair = (ia.min(ib), ia.max(ib));
            if !self.allowed_pairs.contains(&pair) {
                self.allowed_pairs.push(pair);
            }
        }
        self.allowed_pairs.sort_unstable();
        let allowed = &self.allowed_pairs;
        self.self_pairs.retain(|p| !allowed.contains(p));
        let names: Vec<_> = allowed
            .iter()
            .map(|&(a, b)| format!("{}/{}", self.frames[a].name, self.frames[b].name))
            .collect();
        self.digest = digest_hex(format!("{}|allowed {names:?}", self.digest).as_bytes());
        Ok(self)
    }

    /// An upper bound on the distance from the first chain joint's frame origin to the tool
    /// frame's origin over all configurations, meters (the sum of the chain's link offsets
    /// and prismatic travels).
    pub fn reach_bound(&self) -> Real {
        self.reach_bound
    }

    /// The origin of the first frame moved by a chain joint, in the base frame (the point
    /// [`Robot::reach_bound`] is measured from). The base origin when the chain has no joint.
    pub fn reach_center(&self) -> Vector3<Real> {
        let mut pose = Isometry3::identity();
        for &k in &self.chain[1..] {
            pose *= self.frames[k].parent_from_origin;
            if self.frames[k].joint.is_some() {
                break;
            }
        }
        pose.translation.vector
    }

    /// A digest of the kinematic and collision model (frames, origins, axes, limits, held
    /// values, shapes), as 16 hex digits. Caches compare it to tell a stale artefact.
    pub fn digest(&self) -> &str {
        &self.digest
    }

    /// The home configuration: each joint at the middle of its limits (0 for a continuous
    /// joint or one with an infinite limit).
    pub fn home(&self) -> Vec<Real> {
        self.joints
            .iter()
            .map(|j| {
                if j.lower.is_finite() && j.upper.is_finite() {
                    (j.lower + j.upper) / 2.0
                } else {
                    0.0
                }
            })
            .collect()
    }

    /// Checks that `q` has one finite value per chain joint (the limits are not checked; see
    /// [`Robot::check_q_within_limits`]).
    pub fn check_q(&self, q: &[Real]) -> Result<()> {
        if q.len() != self.dof() {
            return Err(Error::JointCount {
                robot: self.name.clone(),
                expected: self.dof(),
                got: q.len(),
                joints: self.joints.iter().map(|j| j.name.as_str()).collect::<Vec<_>>().join(", "),
            });
        }
        for (i, (value, joint)) in q.iter().zip(&self.joints).enumerate() {
            if !value.is_finite() {
                return Err(Error::JointValue {
                    index: i,
                    joint: joint.name.clone(),
                    value: *value,
                    kind: ValueErrorKind::NotFinite,
                });
            }
        }
        Ok(())
    }

    /// Like [`Robot::check_q`], and every value within its joint's limits.
    pub fn check_q_within_limits(&self, q: &[Real]) -> Result<()> {
        self.check_q(q)?;
        for (i, (value, joint)) in q.iter().zip(&self.joints).enumerate() {
            if *value < joint.lower || *value > joint.upper {
                return Err(Error::JointValue {
                    index: i,
                    joint: joint.name.clone(),
                    value: *value,
                    kind: ValueErrorKind::OutsideLimits { lower: joint.lower, upper: joint.upper },
                });
            }
        }
        Ok(())
    }

    /// True when every value of `q` (of the right length) lies within its joint's limits.
    pub fn within_limits(&self, q: &[Real]) -> bool {
        q.len() == self.dof()
            && q.iter().zip(&self.joints).all(|(v, j)| *v >= j.lower && *v <= j.upper)
    }

    /// Clamps every value of `q` into its joint's limits.
    #[inline]
    pub fn clamp(&self, q: &mut [Real]) {
        debug_assert_eq!(q.len(), self.dof());
        for (v, j) in q.iter_mut().zip(&self.joints) {
            *v = v.clamp(j.lower, j.upper);
        }
    }

    /// Fills `q` with a configuration drawn uniformly within the limits; a continuous joint
    /// draws from [-pi, pi], a prismatic joint without limits from [-1, 1] m.
    pub fn random_q_into(&self, rng: &mut impl Rng, q: &mut [Real]) {
        debug_assert_eq!(q.len(), self.dof());
        for (v, j) in q.iter_mut().zip(&self.joints) {
            let (lo, hi) = sampling_range(j);
            *v = if hi > lo { rng.random_range(lo..=hi) } else { lo };
        }
    }

    /// A configuration drawn uniformly within the limits (see [`Robot::random_q_into`]).
    pub fn random_q(&self, rng: &mut impl Rng) -> Vec<Real> {
        let mut q = vec![0.0; self.dof()];
        self.random_q_into(rng, &mut q);
        q
    }

    /// The robot with its parallel-jaw hand open to `opening` meters: every held prismatic
    /// joint that mimics no other (for the Panda, `panda_finger_joint1`) at `opening / 2`,
    /// clamped into its limits, and the joints that mimic it updated (the Panda's second
    /// finger). Used to check the hand as it is at a grasp (fingers at the grasp's width while
    /// carrying, at its opening when letting go). The self-collision pairs are kept: the
    /// fingers are rigid with the tool frame, so their pairs do not change with the opening.
    pub fn with_opening(&self, opening: Real) -> Robot {
        let mut res = self.clone();
        let mut changed = false;
        for k in 0..res.held.len() {
            let h = &res.held[k];
            if h.kind == JointKind::Prismatic && h.mimic.is_none() {
                let value = (opening / 2.0).clamp(h.lower, h.upper);
                changed |= value != h.value;
                res.held[k].value = value;
            }
        }
        if !changed {
            return res;
        }
        for k in 0..res.held.len() {
            if let Some((of, multiplier, offset)) = res.held[k].mimic {
                res.held[k].value = multiplier * res.held[of].value + offset;
            }
        }
        res.place_held();
        res
    }

    /// The robot with the held (off-chain) joint `name` at `value` (radians or meters), and
    /// the held joints that mimic it updated. For the Panda, `panda_finger_joint1` at `w / 2`
    /// opens the hand to width `w`.
    pub fn with_held_joint(mut self, name: &str, value: Real) -> Result<Robot> {
        let index =
            self.held.iter().position(|h| h.name == name).ok_or_else(|| Error::HeldJoint {
                name: name.to_string(),
                value,
                kind: HeldJointErrorKind::Unknown {
                    held: self.held.iter().map(|h| h.name.as_str()).collect::<Vec<_>>().join(", "),
                },
            })?;
        let h = &self.held[index];
        if !value.is_finite() || value < h.lower || value > h.upper {
            return Err(Error::HeldJoint {
                name: name.to_string(),
                value,
                kind: HeldJointErrorKind::OutsideLimits { lower: h.lower, upper: h.upper },
            });
        }
        self.held[index].value = value;
        for k in 0..self.held.len() {
            if let Some((of, multiplier, offset)) = self.held[k].mimic
                && of == index
            {
                self.held[k].value = multiplier * value + offset;
            }
        }
        self.place_held();
        self.self_pairs = default_self_pairs(&self.frames, &self.joints, &self.home());
        let allowed = &self.allowed_pairs;
        self.self_pairs.retain(|p| !allowed.contains(p));
        Ok(self)
    }

    /// The held joints' frames moved to their values, and the digest extended by them.
    fn place_held(&mut self) {
        for h in &self.held {
            self.frames[h.frame].parent_from_origin =
                h.parent_from_origin * h.kind.motion(&h.axis, h.value);
        }
        self.digest = digest_hex(
            format!(
                "{}|{:?}",
                self.digest,
                self.held.iter().map(|h| (&h.name, h.value)).collect::<Vec<_>>()
            )
            .as_bytes(),
        );
    }
}

/// The range random configurations are drawn from for one joint.
fn sampling_range(j: &Joint) -> (Real, Real) {
    let default = match j.kind {
        JointKind::Prismatic => 1.0,
        _ => std::f64::consts::PI,
    };
    let lo = if j.lower.is_finite() { j.lower } else { -default };
    let hi = if j.upper.is_finite() { j.upper } else { default };
    (lo, hi.max(lo))
}

/// The sum of the chain's offsets after the first joint frame, plus prismatic travel.
fn reach_bound(frames: &[Frame], joints: &[Joint], chain: &[usize]) -> Real {
    let Some(first) = chain.iter().position(|&k| frames[k].joint.is_some()) else {
        return 0.0;
    };
    let mut res = 0.0;
    for &k in &chain[first..] {
        if k != chain[first] {
            res += frames[k].parent_from_origin.translation.vector.norm();
        }
        if let Some(j) = frames[k].joint {
            let joint = &joints[j];
            if joint.kind == JointKind::Prismatic {
                res += joint.lower.abs().max(joint.upper.abs());
            }
        }
    }
    res
}

#[cfg(test)]
mod tests;
