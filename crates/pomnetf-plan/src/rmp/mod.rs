//! Smoothing of one joint-space segment by Riemannian Motion Policies (Ratliff et al. 2018;
//! Cheng et al., RMPflow), the last step of OManip (paper Alg. 1, line 12; SPEC.md §6).
//!
//! - [`smooth_segment`]: the IK waypoints of one segment (one configuration per object-path
//!   waypoint) in, a smoothed joint path out, with where each configuration is along the
//!   waypoints and an [`RmpStats`] record of what happened.
//! - [`poses_at`]: the object poses the smoothed configurations hold, one per configuration, so
//!   that a plan segment keeps one object pose per configuration:
//!
//! ```
//! use pomnetf_kinematics::Robot;
//! use pomnetf_plan::{RmpConfig, Segment, poses_at, smooth_segment};
//!
//! fn smooth(robot: &Robot, segment: &mut Segment, cfg: &RmpConfig) {
//!     let report = smooth_segment(robot, &segment.joint_path, cfg);
//!     if report.stats.smoothed() {
//!         segment.object_path = poses_at(&segment.object_path, &report.progress);
//!         segment.joint_path = report.trajectory;
//!         segment.smoothed = true;
//!     }
//! }
//! ```
//!
//! A state `(q, dq)` starts at rest at the first waypoint and is integrated at a fixed `dt`
//! (semi-implicit Euler) under three policies, each an acceleration `f_i` with a metric `A_i`:
//!
//! - the attractor: a critically damped spring `k (w - q) - 2 sqrt(k) dq` toward the current
//!   target waypoint `w`, metric `attractor_weight I`; the target advances along the waypoints
//!   while the state is within `advance_radius` of it (largest joint difference), and the last
//!   waypoint is held;
//! - the joint limits, two policies per side of each joint: braking, within `limit_margin` of the
//!   limit, at twice the deceleration `a = v^2 / 2d` that stops the joint's speed `v` toward the
//!   limit within its distance `d`, with the metric `a / max_acceleration` (it grows near the limit
//!   and with the speed toward it, and is 0 at rest or moving away); and a barrier, within
//!   `limit_clearance`, the acceleration `limit_gain (c / d - 1)` away from the limit with the
//!   metric `(c / d)^2 - 1` (`c` the clearance), which holds the state a few milliradians off a
//!   limit that its target touches or passes. So a motion that runs along a waypoint at the limit
//!   keeps to it, and one that rushes at the limit is braked;
//! - damping: `-damping_gain dq`, metric `damping_weight I`.
//!
//! They are combined by the metric-weighted resolve `ddq = (sum A_i)^+ (sum A_i f_i)`. Every
//! metric here is diagonal in joint space, so the pseudo-inverse is taken joint by joint (0 where
//! no policy has weight). The acceleration and the velocity are then scaled down as a whole (so the
//! direction is kept, and a straight segment stays straight) to `max_acceleration` and to
//! `max_velocity` (or the URDF velocity limit, if lower), and `q` is clamped into the limits as a
//! last resort (counted in [`RmpStats::limit_clamps`]).
//!
//! The run ends when the last waypoint is the target and the state has settled on it; the
//! integrated states, then the last waypoint exactly, are resampled so that consecutive
//! configurations differ by at most `max_joint_step` in every joint, so the shared joint-path
//! check (continuity, collisions between configurations) applies to the result as to any path.
//!
//! **Deviation bound.** Smoothing cuts corners, so the result is checked against the tool path of
//! the waypoints: the piecewise-linear interpolation of their tool poses (FK,
//! `pomnetf_kinematics::fk::tool_pose`; linear in position, slerp in rotation). Each output
//! configuration is matched to a point of that path ([`RmpReport::progress`]: the nearest in
//! `|dp|^2 + (0.1 m/rad * angle)^2`, never behind the previous configuration's), and the tool
//! origin's distance (m) and the tool rotation's angle (rad) to that point are measured, and also
//! at the midpoint of every pair of consecutive configurations. When either maximum exceeds its
//! bound, the run is repeated with a stiffer attractor and a smaller advance radius
//! (`tighten_attempts` times); when no run meets the bounds, the waypoints are returned unchanged
//! and the stats say why ([`RmpStatus::Unchanged`]). The defaults (3 mm, 0.03 rad) plus the IK
//! tolerances (1 mm, 0.01 rad) stay under the plan validator's hand tolerances (5 mm, 0.05 rad).
//! For a held object, the object's position deviates by at most `max_position_deviation +
//! max_rotation_deviation * |tool_from_obj translation|`.

use pomnetf_geometry::Pose;
use pomnetf_geometry::check::{self, Rule, SettingError};
use pomnetf_geometry::math::{Isometry3, Real};
use pomnetf_kinematics::{Joint, Robot, tool_pose};
use serde::{Deserialize, Serialize};

mod segments;

pub use segments::smooth;
pub(crate) use segments::smooth_unchecked;

/// Settings of [`smooth_segment`]; every default is documented. Joint quantities are radians for
/// revolute joints and meters for prismatic ones.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields, default)]
pub struct RmpConfig {
    /// Integration step, seconds. Default: 0.01.
    pub dt: Real,
    /// Stiffness `k` of the attractor, 1/s^2; its damping is critical, `2 sqrt(k)`.
    /// Default: 100.
    pub attractor_gain: Real,
    /// Weight of the attractor's metric, unitless. Default: 1.
    pub attractor_weight: Real,
    /// The target advances to the next waypoint while every joint of the state is within this of
    /// it, rad. Smoothing averages over about this much motion, and cuts a bend of radius `R`
    /// by about `advance_radius^2 / 2R`. Default: 0.03.
    pub advance_radius: Real,
    /// Gain of the damping policy, 1/s. Default: 1.
    pub damping_gain: Real,
    /// Weight of the damping policy's metric, unitless. Default: 0.05.
    pub damping_weight: Real,
    /// Distance from a joint limit inside which motion toward it is braked, rad. Default: 0.1.
    pub limit_margin: Real,
    /// Distance from a joint limit inside which its barrier pushes away, rad. Default: 0.005.
    pub limit_clearance: Real,
    /// Scale of the barrier acceleration, `limit_gain (limit_clearance / d - 1)` at distance
    /// `d`, rad/s^2. Default: 10.
    pub limit_gain: Real,
    /// Weight of the limit policies' metrics, unitless; 0 turns them off. Default: 1.
    pub limit_weight: Real,
    /// Largest joint speed, rad/s (a positive URDF velocity limit applies too, if lower).
    /// Default: 1.
    pub max_velocity: Real,
    /// Largest joint acceleration, rad/s^2. Default: 20.
    pub max_acceleration: Real,
    /// Most integration steps per run. Default: 20000 (200 s of motion at the default `dt`).
    pub max_steps: usize,
    /// The state has settled on the last waypoint within this of it (every joint), rad.
    /// Default: 0.001.
    pub settle_tolerance: Real,
    /// Or once every joint is slower than this within `advance_radius` of the last waypoint
    /// (an equilibrium next to a limit), rad/s. Default: 0.01.
    pub settle_velocity: Real,
    /// Largest change of any joint between consecutive output configurations, rad; keep it at
    /// most the validator's continuity bound. Default: 0.01.
    pub max_joint_step: Real,
    /// Largest accepted distance of the tool origin from the waypoints' tool path, m.
    /// Default: 0.003.
    pub max_position_deviation: Real,
    /// Largest accepted angle of the tool rotation from the waypoints' tool path, rad.
    /// Default: 0.03.
    pub max_rotation_deviation: Real,
    /// Reruns when a run exceeds a deviation bound or does not settle, each with the attractor
    /// gain times 4 and the advance radius halved. Default: 2.
    pub tighten_attempts: usize,
}

impl Default for RmpConfig {
    fn default() -> RmpConfig {
        RmpConfig {
            dt: 0.01,
            attractor_gain: 100.0,
            attractor_weight: 1.0,
            advance_radius: 0.03,
            damping_gain: 1.0,
            damping_weight: 0.05,
            limit_margin: 0.1,
            limit_clearance: 0.005,
            limit_gain: 10.0,
            limit_weight: 1.0,
            max_velocity: 1.0,
            max_acceleration: 20.0,
            max_steps: 20_000,
            settle_tolerance: 1e-3,
            settle_velocity: 0.01,
            max_joint_step: 0.01,
            max_position_deviation: 0.003,
            max_rotation_deviation: 0.03,
            tighten_attempts: 2,
        }
    }
}

/// The result of [`smooth_segment`].
#[derive(Debug, Clone, PartialEq)]
pub struct RmpReport {
    /// The joint path: it starts at the first waypoint and ends exactly at the last one, and
    /// consecutive configurations differ by at most `max_joint_step`; or the waypoints unchanged
    /// (see [`RmpStats::status`]).
    pub trajectory: Vec<Vec<Real>>,
    /// For each configuration of `trajectory`, where it is along the waypoints: `i + s` is the
    /// point at `s` in [0, 1) between waypoints `i` and `i + 1` of the tool path nearest to its
    /// tool pose (position, and rotation at 0.1 m/rad). Non-decreasing, from exactly 0 to exactly
    /// `waypoints.len() - 1`; `0, 1, 2, ..` when unchanged. [`poses_at`] turns it into the object
    /// poses the configurations hold, one per configuration.
    pub progress: Vec<Real>,
    /// What happened.
    pub stats: RmpStats,
}

/// What [`smooth_segment`] did: a small record for a plan's JSON.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RmpStats {
    /// Smoothed, or the waypoints returned unchanged and why.
    pub status: RmpStatus,
    /// Integration steps of the last run (0 when none ran).
    pub steps: usize,
    /// Runs made (at most `1 + tighten_attempts`).
    pub attempts: usize,
    /// Motion time of the last run, `steps * dt`, seconds.
    pub duration: Real,
    /// Largest distance of the returned trajectory's tool origin from its point of the
    /// waypoints' tool path (at [`RmpReport::progress`], and at the midpoints between consecutive
    /// configurations), m. NaN for invalid waypoints.
    pub max_position_deviation: Real,
    /// Largest angle of the returned trajectory's tool rotation from its point of the waypoints'
    /// tool path, rad. NaN for invalid waypoints.
    pub max_rotation_deviation: Real,
    /// Steps of the last run at which a joint was clamped into its limits (0 when the limit
    /// policy kept the state inside).
    pub limit_clamps: usize,
}

/// Whether the trajectory was smoothed.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "status", rename_all = "kebab-case")]
pub enum RmpStatus {
    /// The trajectory is the smoothed one, within the deviation bounds.
    Smoothed,
    /// The trajectory is the waypoints unchanged.
    Unchanged {
        /// Why.
        reason: Fallback,
    },
}

/// Why the waypoints were returned unchanged.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "kebab-case")]
pub enum Fallback {
    /// A waypoint has the wrong number of values or a non-finite one.
    InvalidWaypoint {
        /// Its index.
        index: usize,
    },
    /// A setting is out of range (not finite, or not positive where it must be).
    InvalidConfig {
        /// The field of [`RmpConfig`].
        field: String,
    },
    /// The last run did not settle on the last waypoint within `max_steps`.
    NotSettled {
        /// The largest joint difference from the last waypoint where it stopped, rad.
        distance: Real,
    },
    /// The last run exceeded a deviation bound.
    Deviation {
        /// Its largest tool position deviation, m.
        position: Real,
        /// Its largest tool rotation deviation, rad.
        rotation: Real,
    },
}

impl RmpStats {
    /// True when the trajectory is the smoothed one.
    pub fn smoothed(&self) -> bool {
        self.status == RmpStatus::Smoothed
    }
}

/// Smooths the joint path `waypoints` (one configuration per waypoint, [`Robot::dof`] values
/// each) of `robot`; see the module docs. Never panics: bad input gives the waypoints back with
/// the reason in [`RmpStats::status`].
pub fn smooth_segment(robot: &Robot, waypoints: &[Vec<Real>], cfg: &RmpConfig) -> RmpReport {
    let n_joints = robot.dof();
    let n_waypoints = waypoints.len();
    let unchanged = |reason: Fallback, steps: usize, attempts: usize, clamps: usize| {
        let (position, rotation) = match &reason {
            Fallback::InvalidWaypoint { .. } => (Real::NAN, Real::NAN),
            _ => {
                let windows: Vec<usize> = (0..n_waypoints).collect();
                let track = track(robot, &tool_path(robot, waypoints), waypoints, &windows);
                (track.position, track.rotation)
            }
        };
        RmpReport {
            trajectory: waypoints.to_vec(),
            progress: (0..n_waypoints).map(|i| i as Real).collect(),
            stats: RmpStats {
                status: RmpStatus::Unchanged { reason },
                steps,
                attempts,
                duration: steps as Real * cfg.dt,
                max_position_deviation: position,
                max_rotation_deviation: rotation,
                limit_clamps: clamps,
            },
        }
    };
    for (index, w) in waypoints.iter().enumerate() {
        if w.len() != n_joints || !w.iter().all(|v| v.is_finite()) {
            return unchanged(Fallback::InvalidWaypoint { index }, 0, 0, 0);
        }
    }
    if let Err(e) = cfg.check() {
        return unchanged(Fallback::InvalidConfig { field: e.path().to_string() }, 0, 0, 0);
    }
    if n_waypoints < 2 {
        return RmpReport {
            trajectory: waypoints.to_vec(),
            progress: vec![0.0; n_waypoints],
            stats: RmpStats {
                status: RmpStatus::Smoothed,
                steps: 0,
                attempts: 0,
                duration: 0.0,
                max_position_deviation: 0.0,
                max_rotation_deviation: 0.0,
                limit_clamps: 0,
            },
        };
    }
    let tool_path = tool_path(robot, waypoints);
    let last = waypoints.last().expect("at least two waypoints");
    let mut run_cfg = *cfg;
    let mut reason = Fallback::NotSettled { distance: Real::INFINITY };
    let mut run = Run::default();
    for attempt in 1..=cfg.tighten_attempts + 1 {
        run = integrate(robot, waypoints, &run_cfg);
        if run.settled {
            let (trajectory, windows) =
                resample(&run.dense, &run.targets, n_joints, last, cfg.max_joint_step);
            let track = track(robot, &tool_path, &trajectory, &windows);
            if track.position <= cfg.max_position_deviation
                && track.rotation <= cfg.max_rotation_deviation
            {
                return RmpReport {
                    trajectory,
                    progress: track.progress,
                    stats: RmpStats {
                        status: RmpStatus::Smoothed,
                        steps: run.steps,
                        attempts: attempt,
                        duration: run.steps as Real * run_cfg.dt,
                        max_position_deviation: track.position,
                        max_rotation_deviation: track.rotation,
                        limit_clamps: run.clamps,
                    },
                };
            }
            reason = Fallback::Deviation { position: track.position, rotation: track.rotation };
        } else {
            reason = Fallback::NotSettled { distance: run.gap };
        }
        run_cfg.attractor_gain *= 4.0;
        run_cfg.advance_radius *= 0.5;
    }
    unchanged(reason, run.steps, cfg.tighten_attempts + 1, run.clamps)
}

/// The object poses held along a smoothed trajectory: `poses` (one per waypoint, as given to
/// [`smooth_segment`]) interpolated by `Pose::interpolate` at each [`RmpReport::progress`]
/// value. The first and the last pose are `poses`' own.
pub fn poses_at(poses: &[Pose], progress: &[Real]) -> Vec<Pose> {
    let Some(last) = poses.len().checked_sub(1) else {
        return Vec::new();
    };
    progress
        .iter()
        .map(|&p| {
            let p = if p.is_nan() { 0.0 } else { p.clamp(0.0, last as Real) };
            let i = (p.floor() as usize).min(last);
            let s = p - i as Real;
            if s <= 0.0 || i == last { poses[i] } else { poses[i].interpolate(&poses[i + 1], s) }
        })
        .collect()
}

impl RmpConfig {
    /// The first field with which no run can work, if any.
    /// Refuses settings the smoother cannot work with.
    pub fn check(&self) -> Result<(), SettingError> {
        for (field, value) in [
            ("dt", self.dt),
            ("attractor_gain", self.attractor_gain),
            ("attractor_weight", self.attractor_weight),
            ("advance_radius", self.advance_radius),
            ("max_velocity", self.max_velocity),
            ("max_acceleration", self.max_acceleration),
            ("settle_tolerance", self.settle_tolerance),
            ("max_joint_step", self.max_joint_step),
            ("limit_clearance", self.limit_clearance),
        ] {
            check::positive(field, value)?;
        }
        for (field, value) in [
            ("damping_gain", self.damping_gain),
            ("damping_weight", self.damping_weight),
            ("limit_margin", self.limit_margin),
            ("limit_gain", self.limit_gain),
            ("limit_weight", self.limit_weight),
            ("settle_velocity", self.settle_velocity),
        ] {
            check::non_negative(field, value)?;
        }
        // A deviation bound may be infinite (no bound), not NaN or negative.
        for (field, value) in [
            ("max_position_deviation", self.max_position_deviation),
            ("max_rotation_deviation", self.max_rotation_deviation),
        ] {
            if value.is_nan() || value < 0.0 {
                let rule = Rule::Other("must be at least 0 (infinite: no bound)");
                return Err(SettingError::new(field, value, rule));
            }
        }
        Ok(())
    }
}

/// Below this share of the clearance, the limit policies take the distance as this share (their
/// metrics and accelerations stay finite at the limit itself).
const LIMIT_FLOOR: Real = 1e-3;
/// The braking policy decelerates this many times harder than needed to stop at the limit.
const BRAKE_FACTOR: Real = 2.0;

/// One integration run.
#[derive(Debug, Clone, Default)]
struct Run {
    /// The states' configurations, `n_joints` values each, the start included.
    dense: Vec<Real>,
    /// The attractor's target waypoint at each state (the last one after the last step).
    targets: Vec<usize>,
    steps: usize,
    settled: bool,
    /// Largest joint difference from the last waypoint at the end, rad.
    gap: Real,
    clamps: usize,
}

/// Integrates the policies from rest at `waypoints[0]` until the state settles on the last
/// waypoint or `max_steps` pass.
fn integrate(robot: &Robot, waypoints: &[Vec<Real>], cfg: &RmpConfig) -> Run {
    let joints = robot.joints();
    let n_joints = robot.dof();
    // A URDF velocity limit of 0 (or none) means "not given", not "never move".
    let max_speed: Vec<Real> = joints
        .iter()
        .map(|j| if j.velocity > 0.0 { cfg.max_velocity.min(j.velocity) } else { cfg.max_velocity })
        .collect();
    let last = waypoints.len() - 1;
    let mut q = waypoints[0].clone();
    let mut dq = vec![0.0; n_joints];
    let mut ddq = vec![0.0; n_joints];
    let mut sum_metric = vec![0.0; n_joints];
    let mut sum_force = vec![0.0; n_joints];
    let mut res = Run { dense: Vec::with_capacity(64 * n_joints), ..Run::default() };
    res.dense.extend_from_slice(&q);
    res.targets.push(0);
    let mut target = 0;
    let damping = 2.0 * cfg.attractor_gain.sqrt();
    loop {
        while target < last && reach_gap(joints, &q, &waypoints[target], cfg) < cfg.advance_radius {
            target += 1;
        }
        res.gap = max_abs_diff(&q, &waypoints[last]);
        if target == last
            && (res.gap <= cfg.settle_tolerance
                || (reach_gap(joints, &q, &waypoints[last], cfg) < cfg.advance_radius
                    && max_abs(&dq) <= cfg.settle_velocity))
        {
            res.settled = true;
            return res;
        }
        if res.steps == cfg.max_steps {
            return res;
        }
        sum_metric.fill(0.0);
        sum_force.fill(0.0);
        let w = &waypoints[target];
        for j in 0..n_joints {
            // The attractor.
            let f = cfg.attractor_gain * (w[j] - q[j]) - damping * dq[j];
            sum_metric[j] += cfg.attractor_weight;
            sum_force[j] += cfg.attractor_weight * f;
            // Damping.
            sum_metric[j] += cfg.damping_weight;
            sum_force[j] -= cfg.damping_weight * cfg.damping_gain * dq[j];
            // The joint limits, one policy per side.
            let joint = &joints[j];
            if cfg.limit_weight > 0.0 && joint.lower.is_finite() && joint.upper.is_finite() {
                for (distance, away) in [(q[j] - joint.lower, 1.0), (joint.upper - q[j], -1.0)] {
                    for (metric, f) in limit_policies(distance, away * dq[j], cfg) {
                        sum_metric[j] += metric;
                        sum_force[j] += metric * away * f;
                    }
                }
            }
        }
        // The resolve: the metrics are diagonal, so (sum A)^+ is taken joint by joint.
        for j in 0..n_joints {
            ddq[j] = if sum_metric[j] > 0.0 { sum_force[j] / sum_metric[j] } else { 0.0 };
        }
        let accel_scale = scale_within(&ddq, |_| cfg.max_acceleration);
        for j in 0..n_joints {
            dq[j] += cfg.dt * accel_scale * ddq[j];
        }
        let speed_scale = scale_within(&dq, |j| max_speed[j]);
        let mut clamped = false;
        for j in 0..n_joints {
            dq[j] *= speed_scale;
            q[j] += cfg.dt * dq[j];
            let joint = &joints[j];
            if q[j] < joint.lower || q[j] > joint.upper {
                q[j] = q[j].clamp(joint.lower, joint.upper);
                dq[j] = 0.0;
                clamped = true;
            }
        }
        res.clamps += usize::from(clamped);
        res.steps += 1;
        res.dense.extend_from_slice(&q);
        res.targets.push(target);
    }
}

/// How far `q` is from reaching the waypoint `w`: the largest joint difference, where a joint
/// whose target lies within the limit clearance counts as there anywhere between the target and
/// the clearance's inner edge (the barrier may hold it off the target itself), rad.
#[inline]
fn reach_gap(joints: &[Joint], q: &[Real], w: &[Real], cfg: &RmpConfig) -> Real {
    let mut res: Real = 0.0;
    for ((joint, &v), &target) in joints.iter().zip(q).zip(w) {
        let (mut lo, mut hi) = (target, target);
        if cfg.limit_weight > 0.0 && joint.lower.is_finite() && joint.upper.is_finite() {
            let (inner_lo, inner_hi) =
                (joint.lower + cfg.limit_clearance, joint.upper - cfg.limit_clearance);
            if inner_lo <= inner_hi {
                lo = lo.min(target.clamp(inner_lo, inner_hi));
                hi = hi.max(target.clamp(inner_lo, inner_hi));
            }
        }
        res = res.max(lo - v).max(v - hi);
    }
    res
}

/// The limit policies of one side of one joint at `distance` from the limit (rad, positive
/// inside) with velocity `speed_away` (rad/s, positive away from the limit): braking and the
/// barrier, each as (metric, acceleration away from the limit); a metric of 0 where a policy
/// does not act.
#[inline]
fn limit_policies(distance: Real, speed_away: Real, cfg: &RmpConfig) -> [(Real, Real); 2] {
    let mut res = [(0.0, 0.0); 2];
    if distance >= cfg.limit_margin {
        return res;
    }
    let d = distance.max(LIMIT_FLOOR * cfg.limit_clearance);
    let toward = (-speed_away).max(0.0);
    let stop = toward * toward / (2.0 * d);
    res[0] = (cfg.limit_weight * stop / cfg.max_acceleration, BRAKE_FACTOR * stop);
    if d < cfg.limit_clearance {
        let ratio = cfg.limit_clearance / d;
        res[1] = (cfg.limit_weight * (ratio * ratio - 1.0), cfg.limit_gain * (ratio - 1.0));
    }
    res
}

/// The factor in (0, 1] that brings every `|v[j]|` within `bound(j)`.
#[inline]
fn scale_within(v: &[Real], bound: impl Fn(usize) -> Real) -> Real {
    v.iter().enumerate().fold(1.0, |s: Real, (j, x)| {
        let b = bound(j);
        if x.abs() * s > b { b / x.abs() } else { s }
    })
}

#[inline]
fn max_abs_diff(a: &[Real], b: &[Real]) -> Real {
    a.iter().zip(b).fold(0.0, |m: Real, (x, y)| m.max((x - y).abs()))
}

#[inline]
fn max_abs(a: &[Real]) -> Real {
    a.iter().fold(0.0, |m: Real, x| m.max(x.abs()))
}

/// The polyline of the `dense` states (`n_joints` values each) followed by `last`, resampled so
/// that consecutive configurations differ by at most `max_step` in every joint: a state is kept
/// when the next one would be too far from the last kept one, and an edge longer than `max_step`
/// is subdivided. The result starts at the first state and ends exactly at `last`; with each
/// configuration comes the attractor target that drove it (the later end's for a subdivision).
fn resample(
    dense: &[Real],
    targets: &[usize],
    n_joints: usize,
    last: &[Real],
    max_step: Real,
) -> (Vec<Vec<Real>>, Vec<usize>) {
    let last_target = targets.last().copied().unwrap_or(0);
    let mut points = dense
        .chunks_exact(n_joints)
        .zip(targets.iter().copied())
        .chain(std::iter::once((last, last_target)));
    let (first, first_target) = points.next().expect("at least one state");
    let mut res = vec![first.to_vec()];
    let mut windows = vec![first_target];
    let (mut prev, mut prev_target) = (first, first_target);
    // Whether `prev` is the last configuration of `res`.
    let mut prev_kept = true;
    for (p, target) in points {
        let kept = res.last().expect("not empty");
        if max_abs_diff(kept, p) > max_step {
            if !prev_kept {
                res.push(prev.to_vec());
                windows.push(prev_target);
            }
            let pieces = (max_abs_diff(prev, p) / max_step).ceil() as usize;
            for i in 1..pieces {
                let s = i as Real / pieces as Real;
                res.push(prev.iter().zip(p).map(|(a, b)| a + (b - a) * s).collect());
                windows.push(target);
            }
        }
        (prev, prev_target) = (p, target);
        prev_kept = false;
    }
    if res.last().map(Vec::as_slice) != Some(last) {
        res.push(last.to_vec());
        windows.push(last_target);
    }
    (res, windows)
}

/// The tool poses of the waypoints (`base_from_tool`).
fn tool_path(robot: &Robot, waypoints: &[Vec<Real>]) -> Vec<Isometry3<Real>> {
    waypoints.iter().map(|q| tool_pose(robot, q)).collect()
}

/// Meters per radian when the nearest point of the tool path is chosen (the pose metric's
/// default weight).
const ROT_WEIGHT: Real = 0.1;

/// Where a trajectory runs along a tool path, and how far from it.
#[derive(Debug, Clone)]
struct Track {
    /// One value per configuration (see [`RmpReport::progress`]).
    progress: Vec<Real>,
    /// Largest position deviation, m.
    position: Real,
    /// Largest rotation deviation, rad.
    rotation: Real,
}

/// Follows `trajectory` along the piecewise-linear `tool_path` (linear in position, slerp in
/// rotation): each configuration's point is the nearest one (in `|dp|^2 + (ROT_WEIGHT
/// angle)^2`) that is not behind the previous configuration's, on the path's pieces up to the
/// one after its `windows` entry (the attractor target that drove it). The midpoint between
/// consecutive configurations is measured against the pieces between theirs.
fn track(
    robot: &Robot,
    tool_path: &[Isometry3<Real>],
    trajectory: &[Vec<Real>],
    windows: &[usize],
) -> Track {
    debug_assert_eq!(trajectory.len(), windows.len());
    let n_pieces = tool_path.len().saturating_sub(1);
    let mut res =
        Track { progress: Vec::with_capacity(trajectory.len()), position: 0.0, rotation: 0.0 };
    if n_pieces == 0 {
        for q in trajectory {
            let pose = tool_pose(robot, q);
            let (position, rotation) = pose_gap(&tool_path[0], &pose);
            res.position = res.position.max(position);
            res.rotation = res.rotation.max(rotation);
            res.progress.push(0.0);
        }
        return res;
    }
    let mut mid = vec![0.0; robot.dof()];
    let mut from = 0.0;
    for (k, q) in trajectory.iter().enumerate() {
        let upto = (windows[k] + 1).min(n_pieces);
        let near = nearest(tool_path, &tool_pose(robot, q), from, upto);
        if k > 0 {
            // The midpoint, against the pieces from the previous point to this one's window.
            for (m, (a, b)) in mid.iter_mut().zip(trajectory[k - 1].iter().zip(q)) {
                *m = 0.5 * (a + b);
            }
            let half = nearest(tool_path, &tool_pose(robot, &mid), from, upto);
            res.position = res.position.max(half.position);
            res.rotation = res.rotation.max(half.rotation);
        }
        res.position = res.position.max(near.position);
        res.rotation = res.rotation.max(near.rotation);
        res.progress.push(near.progress);
        from = near.progress;
    }
    // The ends are the waypoints' own.
    if let Some(first) = res.progress.first_mut() {
        *first = 0.0;
    }
    if let Some(last) = res.progress.last_mut() {
        *last = n_pieces as Real;
    }
    res
}

/// The nearest point of a tool path to a pose.
#[derive(Debug, Clone, Copy)]
struct Near {
    progress: Real,
    position: Real,
    rotation: Real,
}

/// The nearest point to `pose` of the tool path from progress `from` to the end of piece
/// `upto - 1` (at least the piece `from` lies on).
fn nearest(tool_path: &[Isometry3<Real>], pose: &Isometry3<Real>, from: Real, upto: usize) -> Near {
    let first = (from.floor() as usize).min(tool_path.len() - 2);
    let mut best = Near { progress: from, position: Real::INFINITY, rotation: Real::INFINITY };
    let mut best_cost = Real::INFINITY;
    for piece in first..upto.max(first + 1) {
        let s_min = if piece == first { from - first as Real } else { 0.0 };
        let (s, position, rotation) =
            nearest_on_piece(&tool_path[piece], &tool_path[piece + 1], pose, s_min);
        let cost = position * position + (ROT_WEIGHT * rotation).powi(2);
        if cost < best_cost {
            best_cost = cost;
            best = Near { progress: piece as Real + s, position, rotation };
        }
    }
    best
}

/// The parameter `s` in [`s_min`, 1] of the point of the piece from `a` to `b` (position linear,
/// rotation slerp) nearest to `pose`, and its position distance (m) and rotation angle (rad).
///
/// The cost `|dp(s)|^2 + (ROT_WEIGHT angle(s))^2` is minimized with the angle to first order
/// along the arc (exact at its minimum), then both distances are evaluated exactly at `s`.
fn nearest_on_piece(
    a: &Isometry3<Real>,
    b: &Isometry3<Real>,
    pose: &Isometry3<Real>,
    s_min: Real,
) -> (Real, Real, Real) {
    let (pa, pb, p) = (a.translation.vector, b.translation.vector, pose.translation.vector);
    let ab = pb - pa;
    let qa = a.rotation.coords;
    let mut qb = b.rotation.coords;
    if qa.dot(&qb) < 0.0 {
        qb = -qb;
    }
    let cos_arc = qa.dot(&qb).min(1.0);
    let normal = qb - qa * cos_arc;
    let sin_arc = normal.norm();
    let q = pose.rotation.coords;
    // The rotation along the piece: at angle phi in the plane (qa, e2), 0 <= phi <= arc.
    let (arc, e2, phi_q) = if sin_arc > 1e-12 {
        let e2 = normal / sin_arc;
        let arc = sin_arc.atan2(cos_arc);
        let (c1, c2) = (q.dot(&qa), q.dot(&e2));
        // q and -q are the same rotation: take the sign nearer the arc's middle.
        let (mc, ms) = ((0.5 * arc).cos(), (0.5 * arc).sin());
        let (c1, c2) = if c1 * mc + c2 * ms < 0.0 { (-c1, -c2) } else { (c1, c2) };
        (arc, e2, c2.atan2(c1))
    } else {
        (0.0, qa * 0.0, 0.0)
    };
    // The rotation angle is twice the quaternion angle: d angle / d s = 2 arc.
    let w2 = ROT_WEIGHT * ROT_WEIGHT;
    let num = (p - pa).dot(&ab) + w2 * 4.0 * arc * phi_q;
    let den = ab.norm_squared() + w2 * 4.0 * arc * arc;
    let s = if den > 0.0 { num / den } else { 0.0 };
    let s = s.clamp(s_min.clamp(0.0, 1.0), 1.0);
    let position = (p - (pa + ab * s)).norm();
    let rotation = if arc > 0.0 {
        let phi = s * arc;
        let qs = qa * phi.cos() + e2 * phi.sin();
        2.0 * q.dot(&qs).abs().min(1.0).acos()
    } else {
        2.0 * q.dot(&qa).abs().min(1.0).acos()
    };
    (s, position, rotation)
}

/// The position distance (m) and rotation angle (rad) between two poses.
fn pose_gap(a: &Isometry3<Real>, b: &Isometry3<Real>) -> (Real, Real) {
    ((a.translation.vector - b.translation.vector).norm(), a.rotation.angle_to(&b.rotation))
}

#[cfg(test)]
mod tests;
