use super::*;
use pomnetf_geometry::{ConstantSpeedField, TimeSample};

fn metric() -> PoseMetric {
    PoseMetric { rot_weight: 0.1 }
}

/// Distance from `p` to the metric segment `a`-`b` (in pose coordinates, wrapped).
fn off_segment(a: &Pose, b: &Pose, p: &Pose) -> Real {
    let m = metric();
    let ab = a.delta(b);
    let ap = a.delta(p);
    let w2 = m.rot_weight * m.rot_weight;
    let dot = |u: &[Real; 6], v: &[Real; 6]| -> Real {
        (0..6).map(|i| u[i] * v[i] * if i < 3 { 1.0 } else { w2 }).sum()
    };
    let s = (dot(&ap, &ab) / dot(&ab, &ab)).clamp(0.0, 1.0);
    let r: [Real; 6] = std::array::from_fn(|i| ap[i] - s * ab[i]);
    dot(&r, &r).sqrt()
}

#[test]
fn constant_speed_flow_goes_straight() {
    let field = ConstantSpeedField { metric: metric(), speed: 1.0 };
    let a = Pose::new(0.1, -0.2, 0.3, 0.4, -0.5, 3.0);
    let b = Pose::new(0.5, 0.1, 0.1, -0.2, 0.3, -3.0);
    let path = object_path(&field, &a, &b, &FlowConfig::default());
    assert!(path.met(), "{:?}", path.stop);
    assert_eq!(path.poses.first(), Some(&a));
    assert_eq!(path.poses.last(), Some(&b));
    for p in &path.poses {
        assert!(off_segment(&a, &b, p) < 1e-9, "{p:?} is off the straight segment");
    }
    // The yaw crosses +-pi the short way: every step is short.
    for w in path.poses.windows(2) {
        assert!(metric().distance(&w[0], &w[1]) <= FlowConfig::default().max_step + 1e-12);
    }
}

/// T(a, b) = |a - v| + |v - b| in the metric: both ends flow to the via pose v.
struct ViaField {
    via: Pose,
}

impl TimeField for ViaField {
    fn metric(&self) -> PoseMetric {
        metric()
    }

    fn eval_batch(&self, starts: &[Pose], goals: &[Pose], out: &mut [TimeSample]) {
        let inner = ConstantSpeedField { metric: metric(), speed: 1.0 };
        for ((s, g), o) in starts.iter().zip(goals).zip(out.iter_mut()) {
            let to_s = inner.eval(&self.via, s);
            let to_g = inner.eval(&self.via, g);
            *o = TimeSample {
                time: to_s.time + to_g.time,
                grad_start: to_s.grad_goal,
                grad_goal: to_g.grad_goal,
            };
        }
    }
}

#[test]
fn flow_follows_a_known_detour() {
    let via = Pose::new(0.3, 0.4, 0.2, 0.0, 0.0, 1.0);
    let field = ViaField { via };
    let a = Pose::new(0.0, 0.0, 0.2, 0.0, 0.0, 0.0);
    let b = Pose::new(0.6, 0.0, 0.2, 0.0, 0.0, 0.0);
    let path = object_path(&field, &a, &b, &FlowConfig::default());
    assert!(path.met(), "{:?}", path.stop);
    let closest =
        path.poses.iter().map(|p| metric().distance(p, &via)).fold(Real::INFINITY, Real::min);
    assert!(closest < 0.02, "the path passes {closest} m from the via pose");
    // The two legs are straight.
    let (leg_a, leg_b): (Vec<&Pose>, Vec<&Pose>) =
        path.poses.iter().partition(|p| metric().distance(p, &a) < metric().distance(p, &b));
    assert!(leg_a.iter().all(|p| off_segment(&a, &via, p) < 0.02));
    assert!(leg_b.iter().all(|p| off_segment(&via, &b, p) < 0.02));
}

/// A field that is flat (no gradient) everywhere: the ends never move.
struct FlatField;

impl TimeField for FlatField {
    fn metric(&self) -> PoseMetric {
        metric()
    }

    fn eval_batch(&self, _starts: &[Pose], _goals: &[Pose], out: &mut [TimeSample]) {
        out.fill(TimeSample { time: 1.0, ..TimeSample::default() });
    }
}

#[test]
fn a_flat_field_stalls_and_a_nan_field_is_reported() {
    let a = Pose::new(0.0, 0.0, 0.2, 0.0, 0.0, 0.0);
    let b = Pose::new(0.6, 0.0, 0.2, 0.0, 0.0, 0.0);
    let path = object_path(&FlatField, &a, &b, &FlowConfig::default());
    assert_eq!(path.stop, FlowStop::Stalled);
    assert_eq!(path.steps, FlowConfig::default().stall_window);

    struct NanField;
    impl TimeField for NanField {
        fn metric(&self) -> PoseMetric {
            metric()
        }
        fn eval_batch(&self, _s: &[Pose], _g: &[Pose], out: &mut [TimeSample]) {
            out.fill(TimeSample { time: Real::NAN, ..TimeSample::default() });
        }
    }
    let path = object_path(&NanField, &a, &b, &FlowConfig::default());
    assert_eq!(path.stop, FlowStop::NonFinite);
    assert_eq!(path.poses, vec![a, b]);
}

#[test]
fn a_bounded_flow_stays_in_its_box() {
    use pomnetf_geometry::math::Point3;
    use pomnetf_geometry::parry::bounding_volume::Aabb;
    // The detour via pose lies above the box's top: the bounded flow runs along the lid.
    let field = ViaField { via: Pose::new(0.3, 0.0, 0.8, 0.0, 0.0, 0.0) };
    let a = Pose::new(0.0, 0.0, 0.2, 0.0, 0.0, 0.0);
    let b = Pose::new(0.6, 0.0, 0.2, 0.0, 0.0, 0.0);
    let bounds = Aabb::new(Point3::new(-0.1, -0.1, 0.0), Point3::new(0.7, 0.1, 0.5));
    let free = object_path(&field, &a, &b, &FlowConfig::default());
    assert!(free.poses.iter().any(|p| p.z > 0.5), "the unbounded flow leaves the box");
    let path = object_path_within(&field, &a, &b, &FlowConfig::default(), &bounds);
    assert!(path.met(), "{:?}", path.stop);
    assert!(path.poses.iter().all(|p| p.z <= 0.5 && p.z >= 0.0));
    assert!(path.poses.iter().any(|p| (p.z - 0.5).abs() < 1e-12), "it runs along the lid");
}
