//! What the oracle reports: violations, where they are, and the counts of a check.

use serde::{Deserialize, Serialize};

/// Where in a plan a violation is.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Serialize, Deserialize)]
pub enum Place {
    /// The plan as a whole (its structure, its ends).
    Plan,
    /// Segment `i` (the object carried).
    Segment(usize),
    /// Regrasp `k`: the object resting at its pose.
    Regrasp(usize),
    /// The transit of regrasp `k` (the hand free).
    Transit(usize),
}

/// Where along a segment's or a transit's joint path: between `waypoint` and `waypoint + 1`,
/// at the interpolation parameter `s` in [0, 1).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct At {
    /// The waypoint before the sample.
    pub waypoint: usize,
    /// The interpolation parameter from it to the next waypoint.
    pub s: f64,
}

/// A rule the plan breaks.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Violation {
    /// Where.
    pub place: Place,
    /// Where along the path, for a sample or a waypoint.
    pub at: Option<At>,
    /// Which rule.
    pub kind: Kind,
    /// What, in words (e.g. "panda_link5 penetrates center_block by 3.2 mm").
    pub what: String,
}

/// The rule a [`Violation`] breaks.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub enum Kind {
    /// The plan's layout: JSON, joint names, the base, counts, joins, its ends.
    Structure,
    /// A joint beyond its limits at a waypoint.
    JointLimit,
    /// The object where the hand holds it is not the segment's stated object pose.
    HandOffObject,
    /// The object does not rest at a regrasp pose.
    NotAtRest,
    /// Two shapes penetrate more than allowed, at the deepest of `samples` samples.
    Penetration {
        /// A link's name, `the carried object` or `the resting object`.
        a: String,
        /// An obstacle's name, a link's name, or the object.
        b: String,
        /// The deepest penetration, m (infinite where parry found no contact to measure).
        depth: f64,
        /// The penetration allowed for the pair, m.
        allowed: f64,
        /// How many samples the pair penetrates at.
        samples: usize,
        /// Whether a link of the robot is one of the pair (the robot model decides it).
        robot: bool,
        /// Whether a link of the hand (the palm, a finger) is one of the pair.
        hand: bool,
    },
}

impl Violation {
    /// True for a penetration with a link of the robot in it: one the robot's collision model
    /// decides.
    pub fn is_robot_penetration(&self) -> bool {
        matches!(self.kind, Kind::Penetration { robot: true, .. })
    }

    /// True for a penetration with a link of the hand (the palm, a finger) in it.
    pub fn is_hand_penetration(&self) -> bool {
        matches!(self.kind, Kind::Penetration { hand: true, .. })
    }
}

impl std::fmt::Display for Violation {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self.place {
            Place::Plan => write!(f, "plan")?,
            Place::Segment(i) => write!(f, "segment {i}")?,
            Place::Regrasp(k) => write!(f, "regrasp {k}")?,
            Place::Transit(k) => write!(f, "transit {k}")?,
        }
        if let Some(at) = self.at {
            write!(f, " at waypoint {} + {:.3}", at.waypoint, at.s)?;
        }
        write!(f, ": {}", self.what)
    }
}

/// What one check of a plan found and how much it tested.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Report {
    /// The violations, in plan order; empty for a valid plan.
    pub violations: Vec<Violation>,
    /// Robot configurations checked (waypoints and interpolated samples).
    pub samples: usize,
    /// Shape pairs tested.
    pub pair_tests: usize,
}
