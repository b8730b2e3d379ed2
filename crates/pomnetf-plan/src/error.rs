//! The error type of `pomnetf-plan`: broken inputs only (a start or goal in collision, outside
//! the workspace or not finite; a setting out of its range). A problem that has no solution is
//! not an error: it is a [`PlanOutcome::Failed`](crate::PlanOutcome::Failed) with a reason.

use pomnetf_geometry::Real;
use pomnetf_geometry::check::SettingError;
use serde::{Deserialize, Serialize};

/// Result with this crate's [`Error`].
pub type Result<T, E = Error> = std::result::Result<T, E>;

/// A broken input.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// The start or goal pose of a problem cannot be planned from or to.
    #[error("the {end} pose {pose:?}: {kind}")]
    InvalidPose {
        /// Which end.
        end: End,
        /// The pose as given, `[x, y, z, roll, pitch, yaw]` (m, rad).
        pose: [Real; 6],
        /// What is wrong with it.
        kind: PoseErrorKind,
    },
    /// A setting that is not a finite number or is out of its range.
    #[error("{what} = {value}: {reason}")]
    InvalidValue {
        /// The setting, as a dotted path (`flow.step`, `omanip.max_depth`).
        what: String,
        /// Its value.
        value: Real,
        /// Why it is refused.
        reason: &'static str,
    },
    /// A setting of a planner's config out of its range, named by its dotted path
    /// (`omanip.transit.extend_step`).
    #[error("{0}")]
    Setting(#[from] SettingError),
    /// The robot of the problem does not fit (a joint vector of the wrong length, ...).
    #[error(transparent)]
    Kinematics(#[from] pomnetf_kinematics::Error),
}

/// An end of a problem.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum End {
    /// The start pose p_s.
    Start,
    /// The goal pose p_g.
    Goal,
}

/// Why a start or goal pose is refused.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum PoseErrorKind {
    /// A coordinate is NaN or infinite.
    #[error("`{coordinate}` is {value}, not a finite number")]
    NonFinite {
        /// `x`, `y`, `z`, `roll`, `pitch` or `yaw`.
        coordinate: &'static str,
        /// The value.
        value: Real,
    },
    /// The object frame's origin lies outside the scene's workspace bounds.
    #[error(
        "the object's origin is outside the workspace of scene `{scene}` ([{min:?}, {max:?}] m)"
    )]
    OutsideWorkspace {
        /// The scene's name.
        scene: String,
        /// The workspace's lower corner, m, world frame.
        min: [Real; 3],
        /// The workspace's upper corner, m, world frame.
        max: [Real; 3],
    },
    /// The object at that pose touches or penetrates an obstacle.
    #[error("the object collides with the scene (clearance {clearance:.4} m)")]
    Collision {
        /// The signed clearance, m (negative: penetration depth).
        clearance: Real,
    },
}

impl std::fmt::Display for End {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            End::Start => "start",
            End::Goal => "goal",
        })
    }
}
