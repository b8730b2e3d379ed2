//! IK along a sequence of targets: each warm-started from the previous solution, with a bound
//! on the joint change between consecutive solutions.

use pomnetf_geometry::check::{Rule, SettingError};
use pomnetf_geometry::math::{Isometry3, Real};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

use super::{IkConfig, IkWorkspace, Residual, check_target, solve_with};
use crate::error::Result;
use crate::robot::Robot;

/// The result of [`solve_trajectory`].
#[derive(Debug, Clone, PartialEq)]
pub enum TrajectoryOutcome {
    /// One configuration per target.
    Solved(Vec<Vec<Real>>),
    /// The first target that failed, and the configurations solved before it.
    Failed(TrajectoryFailure),
}

/// Where and why a trajectory failed.
#[derive(Debug, Clone, PartialEq)]
pub struct TrajectoryFailure {
    /// Index of the first failing target.
    pub index: usize,
    /// Why it failed.
    pub kind: TrajectoryFailureKind,
    /// The configurations of the targets before `index`.
    pub solved: Vec<Vec<Real>>,
}

/// Why a trajectory target failed.
#[derive(Debug, Clone, PartialEq)]
pub enum TrajectoryFailureKind {
    /// IK did not reach the target.
    Unreachable {
        /// The best residual found.
        residual: Residual,
    },
    /// The only solution found moves a joint further than the continuity bound.
    Jump {
        /// Index of the joint in `q`.
        joint: usize,
        /// Its change from the previous configuration, radians or meters.
        delta: Real,
        /// The bound, radians or meters.
        max: Real,
    },
}

/// Solves a sequence of targets (`base_from_target` each): target 0 warm-starts from `seed`,
/// each later one from the previous solution, and consecutive solutions may differ by at most
/// `max_joint_step` (radians or meters) in every joint. Stops at the first target that fails.
pub fn solve_trajectory(
    robot: &Robot,
    targets: &[Isometry3<Real>],
    seed: &[Real],
    cfg: &IkConfig,
    max_joint_step: Real,
) -> Result<TrajectoryOutcome> {
    cfg.check().map_err(|e| e.within("ik"))?;
    robot.check_q(seed)?;
    for (i, t) in targets.iter().enumerate() {
        check_target(t, &format!("targets[{i}]"))?;
    }
    if max_joint_step.is_nan() || max_joint_step <= 0.0 {
        // +inf (no bound) is allowed.
        let rule = Rule::Other("must be positive");
        return Err(SettingError::new("max_joint_step", max_joint_step, rule).into());
    }
    let mut rng = ChaCha8Rng::seed_from_u64(cfg.seed);
    let mut ws = IkWorkspace::new(robot);
    let mut solved: Vec<Vec<Real>> = Vec::with_capacity(targets.len());
    let mut q = vec![0.0; robot.dof()];
    for (index, target) in targets.iter().enumerate() {
        let prev: &[Real] = solved.last().map_or(seed, |v| v.as_slice());
        let report = solve_with(robot, target, prev, cfg, &mut rng, &mut ws, &mut q);
        if !report.solved {
            return Ok(TrajectoryOutcome::Failed(TrajectoryFailure {
                index,
                kind: TrajectoryFailureKind::Unreachable { residual: report.residual },
                solved,
            }));
        }
        if index > 0 {
            let (joint, delta) = q
                .iter()
                .zip(prev)
                .map(|(a, b)| a - b)
                .enumerate()
                .max_by(|a, b| a.1.abs().total_cmp(&b.1.abs()))
                .expect("at least one joint");
            if delta.abs() > max_joint_step {
                return Ok(TrajectoryOutcome::Failed(TrajectoryFailure {
                    index,
                    kind: TrajectoryFailureKind::Jump { joint, delta, max: max_joint_step },
                    solved,
                }));
            }
        }
        solved.push(q.clone());
    }
    Ok(TrajectoryOutcome::Solved(solved))
}
