//! The object path by the bidirectional gradient flow of Eq. 13.
//!
//! - [`object_path`]: both ends descend T together, `p_s <- p_s - eta S^2(p_s) grad_ps T` and
//!   `p_g <- p_g - eta S^2(p_g) grad_pg T`, until they meet; the path is the start side followed
//!   by the reversed goal side.
//!
//! Gradients are raised with the pose metric (angles divided by the squared rotation weight), so
//! the flow on `T = D / s` is the straight line in the metric, and one step has metric length
//! `eta S`: it slows where the field is slow, near obstacles. A step is clamped to
//! [`FlowConfig::max_step`], and a flow whose ends stop approaching each other is reported as
//! stalled instead of spinning to the step limit.

use pomnetf_geometry::check::{self, SettingError};
use pomnetf_geometry::math::Point3;
use pomnetf_geometry::parry::bounding_volume::Aabb;
use pomnetf_geometry::{POSE_DIM, Pose, PoseMetric, Real, TimeField};
use serde::Serialize;

/// Settings of the flow; every default is documented.
#[derive(Debug, Clone, Copy, PartialEq, serde::Deserialize, Serialize)]
#[serde(deny_unknown_fields, default)]
pub struct FlowConfig {
    /// eta: metric length (m) of a step per unit of field speed. Default: 0.01.
    pub step: Real,
    /// Largest metric length (m) of one step of either end. Default: 0.02.
    pub max_step: Real,
    /// d_s: the ends have met when their metric distance (m) is under this. Default: 0.02.
    pub stop_distance: Real,
    /// Most steps (each moves both ends). Default: 500.
    pub max_steps: usize,
    /// Steps over which the ends must come closer by `stall_fraction` of their distance at
    /// the window's start. Default: 50.
    pub stall_window: usize,
    /// Default: 0.02.
    pub stall_fraction: Real,
}

impl FlowConfig {
    /// Refuses settings the flow cannot work with.
    pub fn check(&self) -> Result<(), SettingError> {
        check::positive("step", self.step)?;
        check::positive("max_step", self.max_step)?;
        check::positive("stop_distance", self.stop_distance)
    }
}

impl Default for FlowConfig {
    fn default() -> FlowConfig {
        FlowConfig {
            step: 0.01,
            max_step: 0.02,
            stop_distance: 0.02,
            max_steps: 500,
            stall_window: 50,
            stall_fraction: 0.02,
        }
    }
}

/// Why the flow stopped.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum FlowStop {
    /// The ends met: the path is joined.
    Met,
    /// `max_steps` were taken without meeting.
    StepLimit,
    /// The ends stopped approaching each other (a local minimum of T, or a vanishing speed).
    Stalled,
    /// The field returned a non-finite value or gradient.
    NonFinite,
}

/// An object path from the flow.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FlowPath {
    /// Start side then reversed goal side: `poses[0]` is the start, the last is the goal.
    pub poses: Vec<Pose>,
    /// Why it stopped; only [`FlowStop::Met`] gives a usable path.
    pub stop: FlowStop,
    /// Steps taken.
    pub steps: usize,
    /// Metric distance (m) between the two ends where they stopped.
    pub gap: Real,
}

impl FlowPath {
    /// Whether the ends met.
    pub fn met(&self) -> bool {
        self.stop == FlowStop::Met
    }
}

/// The step of one end: `-eta S^2 G^-1 grad`, clamped to `max_step` in the metric.
fn end_step(grad: &[Real; POSE_DIM], metric: &PoseMetric, cfg: &FlowConfig) -> [Real; POSE_DIM] {
    let slowness = metric.dual_norm(grad);
    if slowness <= 0.0 || !slowness.is_finite() {
        return [0.0; POSE_DIM];
    }
    let speed = 1.0 / slowness;
    let length = (cfg.step * speed).min(cfg.max_step);
    // G^-1 grad has metric length |grad|_dual; scale it to `length`.
    let iw2 = 1.0 / (metric.rot_weight * metric.rot_weight);
    let scale = -length / slowness;
    std::array::from_fn(|i| scale * grad[i] * if i < 3 { 1.0 } else { iw2 })
}

/// The object path from `start` to `goal` by the flow of Eq. 13 on `field`, unbounded.
pub fn object_path<F: TimeField + ?Sized>(
    field: &F,
    start: &Pose,
    goal: &Pose,
    cfg: &FlowConfig,
) -> FlowPath {
    let everywhere = Aabb::new(Point3::from([Real::MIN; 3]), Point3::from([Real::MAX; 3]));
    object_path_within(field, start, goal, cfg, &everywhere)
}

/// The object path by the flow of Eq. 13, with every step's position projected into `bounds`
/// (the scene's workspace: the field knows nothing outside it, and the validator refuses paths
/// that leave it).
pub fn object_path_within<F: TimeField + ?Sized>(
    field: &F,
    start: &Pose,
    goal: &Pose,
    cfg: &FlowConfig,
    bounds: &Aabb,
) -> FlowPath {
    let clamp = |p: Pose| -> Pose {
        let c = |v: Real, i: usize| v.clamp(bounds.mins[i], bounds.maxs[i]);
        Pose { x: c(p.x, 0), y: c(p.y, 1), z: c(p.z, 2), ..p }
    };
    let metric = field.metric();
    let mut forward = vec![*start];
    let mut backward = vec![*goal];
    let (mut s, mut g) = (*start, *goal);
    let mut gap = metric.distance(&s, &g);
    let mut window_start_gap = gap;
    let mut stop = FlowStop::StepLimit;
    let mut steps = 0;
    while steps < cfg.max_steps {
        if gap < cfg.stop_distance {
            stop = FlowStop::Met;
            break;
        }
        let t = field.eval(&s, &g);
        let finite =
            t.time.is_finite() && t.grad_start.iter().chain(&t.grad_goal).all(|v| v.is_finite());
        if !finite {
            stop = FlowStop::NonFinite;
            break;
        }
        let (ds, dg) =
            (end_step(&t.grad_start, &metric, cfg), end_step(&t.grad_goal, &metric, cfg));
        // Never step past each other: the two steps together cover at most the gap.
        let total = metric.distance(&s, &s.offset(&ds)) + metric.distance(&g, &g.offset(&dg));
        let shrink = if total > gap { gap / total } else { 1.0 };
        s = clamp(s.offset(&ds.map(|v| v * shrink)));
        g = clamp(g.offset(&dg.map(|v| v * shrink)));
        forward.push(s);
        backward.push(g);
        steps += 1;
        gap = metric.distance(&s, &g);
        if steps % cfg.stall_window.max(1) == 0 {
            if gap > (1.0 - cfg.stall_fraction) * window_start_gap && gap >= cfg.stop_distance {
                stop = FlowStop::Stalled;
                break;
            }
            window_start_gap = gap;
        }
    }
    if steps == cfg.max_steps && gap < cfg.stop_distance {
        stop = FlowStop::Met;
    }
    backward.reverse();
    forward.extend(backward);
    FlowPath { poses: forward, stop, steps, gap }
}

#[cfg(test)]
mod tests;
