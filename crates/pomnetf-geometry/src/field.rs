//! The arrival-time field interface the planners use, and an analytic field for tests.
//!
//! A [`TimeField`] is bound to one object (the neural field binds the object's shape code once,
//! so per-query cost is the pose part only). Planners are generic over it, so they build and test
//! without the network.
//!
//! Gradients are in raw pose coordinates; speeds use the field's metric (see
//! [`PoseMetric::dual_norm`]).

use crate::math::Real;
use crate::pose::{POSE_DIM, Pose, PoseMetric};

/// T and its gradients at one (start, goal) pair.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct TimeSample {
    /// Arrival time T(p_s, p_g).
    pub time: Real,
    /// dT/dp_s in pose coordinates (x, y, z, roll, pitch, yaw).
    pub grad_start: [Real; POSE_DIM],
    /// dT/dp_g in pose coordinates.
    pub grad_goal: [Real; POSE_DIM],
}

impl TimeSample {
    /// The field's speed at the start, S = 1 / |dT/dp_s| (Eq. 1), the norm being the dual of the
    /// field's pose metric (so a field T = D / s has speed s everywhere).
    pub fn speed_start(&self, metric: &PoseMetric) -> Real {
        1.0 / metric.dual_norm(&self.grad_start)
    }

    /// The field's speed at the goal, S = 1 / |dT/dp_g|.
    pub fn speed_goal(&self, metric: &PoseMetric) -> Real {
        1.0 / metric.dual_norm(&self.grad_goal)
    }
}

/// An arrival-time field T(p_s, p_g) for one object, symmetric in its arguments.
pub trait TimeField: Sync {
    /// The pose metric the field measures speed in (its D).
    fn metric(&self) -> PoseMetric;

    /// T and both gradients for each pair `(starts[i], goals[i])` into `out[i]`.
    fn eval_batch(&self, starts: &[Pose], goals: &[Pose], out: &mut [TimeSample]);

    /// T and both gradients for one pair.
    fn eval(&self, start: &Pose, goal: &Pose) -> TimeSample {
        let mut out = [TimeSample::default()];
        self.eval_batch(std::slice::from_ref(start), std::slice::from_ref(goal), &mut out);
        out[0]
    }
}

/// A borrowed field is a field (planners take theirs by value).
impl<T: TimeField + ?Sized> TimeField for &T {
    fn metric(&self) -> PoseMetric {
        (**self).metric()
    }

    fn eval_batch(&self, starts: &[Pose], goals: &[Pose], out: &mut [TimeSample]) {
        (**self).eval_batch(starts, goals, out)
    }
}

/// T = D(p_s, p_g) / speed with D the weighted pose distance: the exact solution of the Eikonal
/// equation for a constant speed in free space. The gradient flow on it goes straight.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ConstantSpeedField {
    /// The metric D.
    pub metric: PoseMetric,
    /// The constant speed (pose-distance units per second).
    pub speed: Real,
}

impl TimeField for ConstantSpeedField {
    fn metric(&self) -> PoseMetric {
        self.metric
    }

    fn eval_batch(&self, starts: &[Pose], goals: &[Pose], out: &mut [TimeSample]) {
        assert!(starts.len() == goals.len() && goals.len() == out.len(), "one output per pair");
        let w2 = self.metric.rot_weight * self.metric.rot_weight;
        for ((s, g), o) in starts.iter().zip(goals).zip(out.iter_mut()) {
            let d = s.delta(g);
            let dist = self.metric.distance(s, g);
            o.time = dist / self.speed;
            for (i, di) in d.iter().enumerate() {
                let weight = if i < 3 { 1.0 } else { w2 };
                let dg = if dist > 0.0 { weight * di / (dist * self.speed) } else { 0.0 };
                o.grad_goal[i] = dg;
                o.grad_start[i] = -dg;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn constant_speed_field_gradients_match_finite_differences() {
        let field = ConstantSpeedField { metric: PoseMetric { rot_weight: 0.3 }, speed: 2.0 };
        let s = Pose::new(0.1, -0.2, 0.3, 0.4, -0.5, 3.0);
        let g = Pose::new(0.5, 0.1, 0.0, -0.2, 0.3, -3.0);
        let t = field.eval(&s, &g);
        let h = 1e-6;
        for i in 0..POSE_DIM {
            let mut step = [0.0; POSE_DIM];
            step[i] = h;
            let neg = step.map(|v| -v);
            let fd_goal = (field.eval(&s, &g.offset(&step)).time
                - field.eval(&s, &g.offset(&neg)).time)
                / (2.0 * h);
            let fd_start = (field.eval(&s.offset(&step), &g).time
                - field.eval(&s.offset(&neg), &g).time)
                / (2.0 * h);
            assert!(
                (fd_goal - t.grad_goal[i]).abs() < 1e-6,
                "goal {i}: {fd_goal} vs {}",
                t.grad_goal[i]
            );
            assert!((fd_start - t.grad_start[i]).abs() < 1e-6, "start {i}");
        }
        let metric = field.metric();
        assert!((t.speed_goal(&metric) - 2.0).abs() < 1e-12);
        assert!((t.speed_start(&metric) - 2.0).abs() < 1e-12);
        assert_eq!(t.time, field.eval(&g, &s).time);
    }
}
