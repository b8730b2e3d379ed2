//! The one place where f64 geometry becomes tensors (STYLE.md §2).
//!
//! Pose-only quantities that no weight depends on (the pose distance D and its gradient, the
//! target speeds) are computed here on the host in f64 and enter the graph as data.

use candle_core::{DType, Device, Result, Tensor};
use pomnetf_geometry::dataset::Dataset;
use pomnetf_geometry::{POSE_DIM, Pose, PoseMetric};

/// Keeps D away from zero where start and goal coincide (meters).
pub const DISTANCE_EPS: f64 = 1e-6;

/// A batch of (object, start, goal) pairs as tensors.
#[derive(Debug, Clone)]
pub struct PairBatch {
    /// Start poses `(batch, 6)`.
    pub starts: Tensor,
    /// Goal poses `(batch, 6)`.
    pub goals: Tensor,
    /// Object index per pair `(batch,)`, u32.
    pub object_index: Tensor,
    /// D(p_s, p_g) `(batch, 1)`.
    pub distance: Tensor,
    /// dD/dp_s `(batch, 6)`.
    pub distance_grad_start: Tensor,
    /// dD/dp_g `(batch, 6)`.
    pub distance_grad_goal: Tensor,
}

/// Target speeds S* at both ends, `(batch, 1)` each.
#[derive(Debug, Clone)]
pub struct SpeedTargets {
    /// S*(p_s).
    pub start: Tensor,
    /// S*(p_g).
    pub goal: Tensor,
}

impl PairBatch {
    /// A batch from poses and object indices.
    pub fn new(
        starts: &[Pose],
        goals: &[Pose],
        object_index: &[u32],
        metric: &PoseMetric,
        dtype: DType,
        device: &Device,
    ) -> Result<PairBatch> {
        let n = starts.len();
        assert!(goals.len() == n && object_index.len() == n, "one goal and object per start");
        let mut distance = Vec::with_capacity(n);
        let mut grad_goal = Vec::with_capacity(n * POSE_DIM);
        let mut grad_start = Vec::with_capacity(n * POSE_DIM);
        for (s, g) in starts.iter().zip(goals) {
            let (d, d_start, d_goal) = distance_and_gradients(s, g, metric);
            distance.push(d);
            grad_start.extend(d_start);
            grad_goal.extend(d_goal);
        }
        let poses = |v: &[Pose]| -> Result<Tensor> {
            let flat: Vec<f64> = v.iter().flat_map(|p| p.to_array()).collect();
            Tensor::from_vec(flat, (n, POSE_DIM), device)?.to_dtype(dtype)
        };
        Ok(PairBatch {
            starts: poses(starts)?,
            goals: poses(goals)?,
            object_index: Tensor::from_slice(object_index, n, device)?,
            distance: Tensor::from_vec(distance, (n, 1), device)?.to_dtype(dtype)?,
            distance_grad_start: Tensor::from_vec(grad_start, (n, POSE_DIM), device)?
                .to_dtype(dtype)?,
            distance_grad_goal: Tensor::from_vec(grad_goal, (n, POSE_DIM), device)?
                .to_dtype(dtype)?,
        })
    }

    /// The tuples `indices` of a dataset, with their target speeds.
    pub fn from_dataset(
        data: &Dataset,
        indices: &[usize],
        metric: &PoseMetric,
        dtype: DType,
        device: &Device,
    ) -> Result<(PairBatch, SpeedTargets)> {
        let starts: Vec<Pose> = indices.iter().map(|&i| data.starts[i]).collect();
        let goals: Vec<Pose> = indices.iter().map(|&i| data.goals[i]).collect();
        let objects: Vec<u32> = indices.iter().map(|&i| data.object_index[i]).collect();
        let batch = PairBatch::new(&starts, &goals, &objects, metric, dtype, device)?;
        let column = |f: &dyn Fn(usize) -> f64| -> Result<Tensor> {
            let v: Vec<f64> = indices.iter().map(|&i| f(i)).collect();
            Tensor::from_vec(v, (indices.len(), 1), device)?.to_dtype(dtype)
        };
        let targets = SpeedTargets {
            start: column(&|i| data.at_start[i].speed)?,
            goal: column(&|i| data.at_goal[i].speed)?,
        };
        Ok((batch, targets))
    }
}

/// D(p_s, p_g) (kept above [`DISTANCE_EPS`]) and its gradients dD/dp_s, dD/dp_g.
pub fn distance_and_gradients(
    start: &Pose,
    goal: &Pose,
    metric: &PoseMetric,
) -> (f64, [f64; POSE_DIM], [f64; POSE_DIM]) {
    let w2 = metric.rot_weight * metric.rot_weight;
    let d = metric.distance(start, goal);
    let d_eps = (d * d + DISTANCE_EPS * DISTANCE_EPS).sqrt();
    let delta = start.delta(goal);
    let grad_goal: [f64; POSE_DIM] =
        std::array::from_fn(|i| if i < 3 { 1.0 } else { w2 } * delta[i] / d_eps);
    (d_eps, grad_goal.map(|v| -v), grad_goal)
}

/// A tensor `(rows, cols)` of f32/f64 back to f64 rows.
pub fn to_rows(t: &Tensor) -> Result<Vec<Vec<f64>>> {
    t.to_dtype(DType::F64)?.to_vec2::<f64>()
}
