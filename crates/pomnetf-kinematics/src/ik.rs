//! Inverse kinematics: damped least squares (Levenberg-Marquardt) with joint limits, warm start
//! and seeded random restarts.
//!
//! - [`solve`]: one target, an [`IkOutcome`] (solved `q`, or the failure with its residual).
//! - [`solve_trajectory`]: a sequence of targets, each warm-started from the previous solution,
//!   with a bound on the joint change between consecutive solutions; reports the first
//!   failing index.
//! - [`solve_with`]: the allocation-free core, with the caller's RNG and [`IkWorkspace`].
//!
//! Each iteration takes the step `dq = J^T (J J^T + lambda I)^-1 e`, where `e` stacks the
//! position error (m) and the orientation error (the rotation vector of
//! `R_target R^T`, rad) in the base frame, and `lambda = e.e / 2 + damping` (Sugihara's
//! error-damped Levenberg-Marquardt), then clamps `q` into the joint limits. An attempt ends
//! when the residual is within both tolerances, when it stalls (less than 5% progress over 10
//! iterations), or after `max_iterations`; then the next attempt starts from a random
//! configuration drawn within the limits.
//!
//! Files: this one holds the solver; `trajectory.rs` the sequence of targets.

use nalgebra::{Matrix6, Matrix6xX, Vector6};
use pomnetf_geometry::check::{self, SettingError};
use pomnetf_geometry::math::{Isometry3, Real};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::Deserialize;

use crate::error::{Error, Result};
use crate::fk::{chain_fk_into, chain_jacobian_into};
use crate::robot::Robot;

mod trajectory;

pub use trajectory::{
    TrajectoryFailure, TrajectoryFailureKind, TrajectoryOutcome, solve_trajectory,
};

/// Settings of the IK solver.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct IkConfig {
    /// Largest accepted distance between the tool origin and the target's, meters.
    /// Default: 0.001.
    pub position_tolerance: Real,
    /// Largest accepted rotation angle between the tool frame and the target's, radians.
    /// Default: 0.01.
    pub orientation_tolerance: Real,
    /// Iterations per attempt. Default: 100.
    pub max_iterations: usize,
    /// Random restarts after the first attempt (which starts from the seed). Default: 30.
    pub restarts: usize,
    /// Largest change of one joint in one iteration, radians or meters. Default: 0.5.
    pub max_step: Real,
    /// The constant part of the damping `lambda`, (m or rad) squared. Default: 1e-4.
    pub damping: Real,
    /// Seed of the random restarts (used by [`solve`] and [`solve_trajectory`]). Default: 0.
    pub seed: u64,
}

impl IkConfig {
    /// Refuses settings with which no solve can succeed or progress: the tolerances and the
    /// step must be positive, the damping at least 0.
    pub fn check(&self) -> Result<(), SettingError> {
        check::positive("position_tolerance", self.position_tolerance)?;
        check::positive("orientation_tolerance", self.orientation_tolerance)?;
        check::positive("max_step", self.max_step)?;
        check::non_negative("damping", self.damping)
    }
}

impl Default for IkConfig {
    fn default() -> IkConfig {
        IkConfig {
            position_tolerance: 1e-3,
            orientation_tolerance: 0.01,
            max_iterations: 100,
            restarts: 30,
            max_step: 0.5,
            damping: 1e-4,
            seed: 0,
        }
    }
}

/// How far a configuration's tool frame is from a target.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Residual {
    /// Distance between the tool origin and the target origin, meters.
    pub position: Real,
    /// Rotation angle between the tool frame and the target frame, radians, in [0, pi].
    pub orientation: Real,
}

/// What [`solve_with`] did.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct IkReport {
    /// True when the residual is within both tolerances.
    pub solved: bool,
    /// The residual of the configuration written out (the best one found on failure).
    pub residual: Residual,
    /// Iterations over all attempts.
    pub iterations: usize,
    /// Attempts made (1 + the restarts used).
    pub attempts: usize,
}

/// The result of [`solve`]: a failure is a value, not an error.
#[derive(Debug, Clone, PartialEq)]
pub enum IkOutcome {
    /// A configuration within the tolerances and the joint limits.
    Solved(IkSolution),
    /// No attempt reached the tolerances.
    Failed(IkFailure),
}

/// A solved IK problem.
#[derive(Debug, Clone, PartialEq)]
pub struct IkSolution {
    /// The configuration, radians and meters, within the joint limits.
    pub q: Vec<Real>,
    /// Its residual.
    pub residual: Residual,
    /// Iterations over all attempts.
    pub iterations: usize,
    /// Attempts made.
    pub attempts: usize,
}

/// A failed IK problem.
#[derive(Debug, Clone, PartialEq)]
pub struct IkFailure {
    /// The configuration with the smallest residual found, within the joint limits.
    pub best_q: Vec<Real>,
    /// Its residual.
    pub residual: Residual,
    /// Iterations over all attempts.
    pub iterations: usize,
    /// Attempts made.
    pub attempts: usize,
}

/// Scratch space of the solver, reusable across calls for one robot.
#[derive(Debug, Clone)]
pub struct IkWorkspace {
    chain_frames: Vec<Isometry3<Real>>,
    jacobian: Matrix6xX<Real>,
    q: Vec<Real>,
    dq: Vec<Real>,
}

impl IkWorkspace {
    /// A workspace sized for `robot`.
    pub fn new(robot: &Robot) -> IkWorkspace {
        IkWorkspace {
            chain_frames: vec![Isometry3::identity(); robot.chain().len()],
            jacobian: Matrix6xX::zeros(robot.dof()),
            q: vec![0.0; robot.dof()],
            dq: vec![0.0; robot.dof()],
        }
    }
}

impl IkOutcome {
    /// The solved configuration, if any.
    pub fn solution(&self) -> Option<&[Real]> {
        match self {
            IkOutcome::Solved(s) => Some(&s.q),
            IkOutcome::Failed(_) => None,
        }
    }

    /// The residual of the solution, or of the best configuration on failure.
    pub fn residual(&self) -> Residual {
        match self {
            IkOutcome::Solved(s) => s.residual,
            IkOutcome::Failed(f) => f.residual,
        }
    }
}

impl Residual {
    /// The residual of `base_from_tool` with respect to `base_from_target`.
    pub fn between(
        base_from_tool: &Isometry3<Real>,
        base_from_target: &Isometry3<Real>,
    ) -> Residual {
        Residual {
            position: (base_from_target.translation.vector - base_from_tool.translation.vector)
                .norm(),
            orientation: base_from_tool.rotation.angle_to(&base_from_target.rotation),
        }
    }

    /// True when within both tolerances of `cfg`.
    pub fn within(&self, cfg: &IkConfig) -> bool {
        self.position <= cfg.position_tolerance && self.orientation <= cfg.orientation_tolerance
    }

    /// The larger of the two residuals, each divided by its tolerance.
    fn score(&self, cfg: &IkConfig) -> Real {
        (self.position / cfg.position_tolerance).max(self.orientation / cfg.orientation_tolerance)
    }
}

/// Solves IK for `base_from_target` (the tool frame's target pose in the base frame), warm
/// starting from `seed` (default: [`Robot::home`]), restarting from random configurations drawn
/// with `cfg.seed`. Errors only on broken input: a seed of the wrong length or not finite, a
/// target that is not finite.
pub fn solve(
    robot: &Robot,
    base_from_target: &Isometry3<Real>,
    seed: Option<&[Real]>,
    cfg: &IkConfig,
) -> Result<IkOutcome> {
    cfg.check().map_err(|e| e.within("ik"))?;
    check_target(base_from_target, "target")?;
    let seed = match seed {
        Some(s) => {
            robot.check_q(s)?;
            s.to_vec()
        }
        None => robot.home(),
    };
    let mut rng = ChaCha8Rng::seed_from_u64(cfg.seed);
    let mut ws = IkWorkspace::new(robot);
    let mut q = vec![0.0; robot.dof()];
    let report = solve_with(robot, base_from_target, &seed, cfg, &mut rng, &mut ws, &mut q);
    Ok(outcome(q, report))
}

/// The allocation-free core of [`solve`]: the result configuration goes to `q_out` (the best
/// one found on failure). `seed` and `q_out` have [`Robot::dof`] values; `seed` is clamped
/// into the limits before the first attempt.
pub fn solve_with(
    robot: &Robot,
    base_from_target: &Isometry3<Real>,
    seed: &[Real],
    cfg: &IkConfig,
    rng: &mut impl Rng,
    ws: &mut IkWorkspace,
    q_out: &mut [Real],
) -> IkReport {
    assert_eq!(seed.len(), robot.dof(), "the seed has one value per chain joint");
    assert_eq!(q_out.len(), robot.dof(), "q_out has one value per chain joint");
    assert_eq!(ws.chain_frames.len(), robot.chain().len(), "a workspace made for this robot");
    assert_eq!(ws.q.len(), robot.dof(), "a workspace made for this robot");
    let mut best = Residual { position: Real::INFINITY, orientation: Real::INFINITY };
    let mut iterations = 0;
    for attempt in 0..=cfg.restarts {
        if attempt == 0 {
            ws.q.copy_from_slice(seed);
            robot.clamp(&mut ws.q);
        } else {
            robot.random_q_into(rng, &mut ws.q);
        }
        let (residual, iters) = descend(robot, base_from_target, cfg, ws);
        iterations += iters;
        if residual.score(cfg) < best.score(cfg) {
            best = residual;
            q_out.copy_from_slice(&ws.q);
        }
        if residual.within(cfg) {
            return IkReport { solved: true, residual, iterations, attempts: attempt + 1 };
        }
    }
    IkReport { solved: false, residual: best, iterations, attempts: cfg.restarts + 1 }
}

/// One attempt from `ws.q`; leaves the final configuration in `ws.q`.
fn descend(
    robot: &Robot,
    target: &Isometry3<Real>,
    cfg: &IkConfig,
    ws: &mut IkWorkspace,
) -> (Residual, usize) {
    const STALL_WINDOW: usize = 10;
    const STALL_RATIO: Real = 0.95;
    let n = robot.dof();
    let mut window_start = Real::INFINITY;
    for it in 0..=cfg.max_iterations {
        chain_fk_into(robot, &ws.q, &mut ws.chain_frames);
        let tool = ws.chain_frames[ws.chain_frames.len() - 1];
        let e_p = target.translation.vector - tool.translation.vector;
        let e_o = (target.rotation * tool.rotation.inverse()).scaled_axis();
        let residual = Residual { position: e_p.norm(), orientation: e_o.norm() };
        if residual.within(cfg) || it == cfg.max_iterations {
            return (residual, it);
        }
        let e = Vector6::new(e_p.x, e_p.y, e_p.z, e_o.x, e_o.y, e_o.z);
        let norm = e.norm();
        if it % STALL_WINDOW == 0 {
            if norm > STALL_RATIO * window_start {
                return (residual, it);
            }
            window_start = norm;
        }
        chain_jacobian_into(robot, &ws.chain_frames, &mut ws.jacobian);
        let lambda = 0.5 * norm * norm + cfg.damping;
        // The step, then again without the joints it would push past a limit they sit at
        // (their columns dropped), so that the free joints take up the motion.
        let mut largest = 0.0;
        let mut locked = 0u64;
        for pass in 0..2 {
            let Some(l) = dls_step(&ws.jacobian, &e, lambda, locked, &mut ws.dq) else {
                return (residual, it);
            };
            largest = l;
            if pass == 1 {
                break;
            }
            for (j, joint) in robot.joints().iter().enumerate() {
                let at_lower = ws.q[j] <= joint.lower && ws.dq[j] < 0.0;
                let at_upper = ws.q[j] >= joint.upper && ws.dq[j] > 0.0;
                if (at_lower || at_upper) && j < 64 {
                    locked |= 1 << j;
                }
            }
            if locked == 0 {
                break;
            }
        }
        let scale = if largest > cfg.max_step { cfg.max_step / largest } else { 1.0 };
        for c in 0..n {
            ws.q[c] += scale * ws.dq[c];
        }
        robot.clamp(&mut ws.q);
    }
    unreachable!("the loop returns at its last iteration")
}

/// `dq = J^T (J J^T + lambda I)^-1 e` over the columns not in the `locked` bit set (their
/// entries of `dq` are 0); returns the largest `|dq_j|`, or `None` if the system is singular.
#[inline]
fn dls_step(
    jac: &Matrix6xX<Real>,
    e: &Vector6<Real>,
    lambda: Real,
    locked: u64,
    dq: &mut [Real],
) -> Option<Real> {
    let n = jac.ncols();
    let free = |c: usize| c >= 64 || locked & (1 << c) == 0;
    let mut a = Matrix6::<Real>::zeros();
    for c in (0..n).filter(|&c| free(c)) {
        let col = jac.column(c);
        for r in 0..6 {
            for s in r..6 {
                a[(r, s)] += col[r] * col[s];
            }
        }
    }
    for r in 0..6 {
        a[(r, r)] += lambda;
        for s in 0..r {
            a[(r, s)] = a[(s, r)];
        }
    }
    let y = solve_spd6(&a, e)?;
    let mut largest: Real = 0.0;
    for (c, d) in dq.iter_mut().enumerate().take(n) {
        *d = if free(c) { jac.column(c).dot(&y) } else { 0.0 };
        largest = largest.max(d.abs());
    }
    Some(largest)
}

/// `a^-1 e` for a symmetric positive definite 6 x 6 `a`, by Cholesky (`a = L L^T`) and two
/// triangular solves, unrolled for the fixed size (nalgebra's generic decomposition costs a
/// tenth of an IK iteration). `None` when `a` is not positive definite.
#[inline]
#[allow(clippy::needless_range_loop)] // Triangular algebra reads best with its indices.
fn solve_spd6(a: &Matrix6<Real>, e: &Vector6<Real>) -> Option<Vector6<Real>> {
    let mut l = [[0.0 as Real; 6]; 6];
    for j in 0..6 {
        let mut d = a[(j, j)];
        for k in 0..j {
            d -= l[j][k] * l[j][k];
        }
        if d.is_nan() || d <= 0.0 {
            return None;
        }
        let djj = d.sqrt();
        l[j][j] = djj;
        for i in j + 1..6 {
            let mut v = a[(i, j)];
            for k in 0..j {
                v -= l[i][k] * l[j][k];
            }
            l[i][j] = v / djj;
        }
    }
    let mut z = [0.0 as Real; 6];
    for i in 0..6 {
        let mut v = e[i];
        for k in 0..i {
            v -= l[i][k] * z[k];
        }
        z[i] = v / l[i][i];
    }
    let mut y = Vector6::zeros();
    for i in (0..6).rev() {
        let mut v = z[i];
        for k in i + 1..6 {
            v -= l[k][i] * y[k];
        }
        y[i] = v / l[i][i];
    }
    Some(y)
}

fn outcome(q: Vec<Real>, report: IkReport) -> IkOutcome {
    let IkReport { solved, residual, iterations, attempts } = report;
    if solved {
        IkOutcome::Solved(IkSolution { q, residual, iterations, attempts })
    } else {
        IkOutcome::Failed(IkFailure { best_q: q, residual, iterations, attempts })
    }
}

fn check_target(target: &Isometry3<Real>, what: &str) -> Result<()> {
    let t = target.translation.vector;
    let r = target.rotation.coords;
    for (coordinate, value) in
        [("x", t.x), ("y", t.y), ("z", t.z), ("qx", r.x), ("qy", r.y), ("qz", r.z), ("qw", r.w)]
    {
        if !value.is_finite() {
            return Err(Error::Target { target: what.to_string(), coordinate, value });
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests;
