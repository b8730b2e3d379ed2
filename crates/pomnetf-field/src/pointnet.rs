//! The shape encoder k(o): PointNet++ with single-scale grouping over an object's 64 points
//! (Sec. III-C).
//!
//! One set-abstraction level groups the 8 nearest points around each of 16 centroids (chosen by
//! farthest point sampling), runs a shared MLP on their offsets and max-pools each group; a
//! global level runs an MLP on [group feature, centroid] and max-pools over the groups.
//! Grouping depends on the points only, so it is precomputed per object ([`ShapeInput`]).

use candle_core::{D, DType, Device, Result, Tensor};
use candle_nn::{Module, VarBuilder};
use pomnetf_geometry::math::{Point3, Real};

use crate::mlp::ReluMlp;

/// Centroids per object.
pub const N_CENTROIDS: usize = 16;
/// Points per group.
pub const N_NEIGHBORS: usize = 8;
/// Point coordinates are divided by this before encoding (meters): objects are 2-30 cm.
pub const CLOUD_SCALE: Real = 0.1;

/// The grouped points of a set of objects.
#[derive(Debug, Clone)]
pub struct ShapeInput {
    /// Offsets of each group's points from their centroid, scaled: `(n_objects, 16, 8, 3)`.
    pub grouped: Tensor,
    /// The centroids, scaled: `(n_objects, 16, 3)`.
    pub centroids: Tensor,
}

impl ShapeInput {
    /// Groups the clouds (each of at least 16 points) of a set of objects.
    pub fn new(clouds: &[Vec<Point3<Real>>], dtype: DType, device: &Device) -> Result<ShapeInput> {
        let n = clouds.len();
        let mut grouped = Vec::with_capacity(n * N_CENTROIDS * N_NEIGHBORS * 3);
        let mut centroids = Vec::with_capacity(n * N_CENTROIDS * 3);
        for cloud in clouds {
            for &c in &farthest_indices(cloud, N_CENTROIDS) {
                let center = cloud[c];
                centroids.extend(center.coords.iter().map(|v| v / CLOUD_SCALE));
                let mut by_distance: Vec<usize> = (0..cloud.len()).collect();
                by_distance.sort_by(|&a, &b| {
                    (cloud[a] - center)
                        .norm_squared()
                        .total_cmp(&(cloud[b] - center).norm_squared())
                });
                for &j in by_distance.iter().take(N_NEIGHBORS) {
                    grouped.extend((cloud[j] - center).iter().map(|v| v / CLOUD_SCALE));
                }
            }
        }
        Ok(ShapeInput {
            grouped: Tensor::from_vec(grouped, (n, N_CENTROIDS, N_NEIGHBORS, 3), device)?
                .to_dtype(dtype)?,
            centroids: Tensor::from_vec(centroids, (n, N_CENTROIDS, 3), device)?.to_dtype(dtype)?,
        })
    }
}

/// Farthest point sampling by index, starting from point 0.
fn farthest_indices(points: &[Point3<Real>], n: usize) -> Vec<usize> {
    let mut res = Vec::with_capacity(n);
    let mut nearest = vec![Real::INFINITY; points.len()];
    let mut current = 0;
    for _ in 0..n.min(points.len()) {
        res.push(current);
        let mut best = (0, -1.0);
        for (i, p) in points.iter().enumerate() {
            nearest[i] = nearest[i].min((p - points[current]).norm_squared());
            if nearest[i] > best.1 {
                best = (i, nearest[i]);
            }
        }
        current = best.0;
    }
    res
}

/// The encoder. Output `(n_objects, shape_dim)`.
#[derive(Debug, Clone)]
pub struct PointNetSsg {
    local: ReluMlp,
    global: ReluMlp,
}

impl PointNetSsg {
    /// Weights under `vb`: `local.l*`, `global.l*`.
    pub fn new(shape_dim: usize, vb: VarBuilder<'_>) -> Result<PointNetSsg> {
        Ok(PointNetSsg {
            local: ReluMlp::new(&[3, 32, 64], vb.pp("local"))?,
            global: ReluMlp::new(&[64 + 3, 64, shape_dim], vb.pp("global"))?,
        })
    }

    /// Shape codes of the grouped objects.
    pub fn forward(&self, input: &ShapeInput) -> Result<Tensor> {
        let (n, c, k, _) = input.grouped.dims4()?;
        let local = self.local.forward(&input.grouped.reshape((n * c * k, 3))?)?;
        let width = local.dim(D::Minus1)?;
        let pooled = local.reshape((n, c, k, width))?.max(2)?;
        let with_centroids = Tensor::cat(&[&pooled, &input.centroids], 2)?;
        let global = self.global.forward(&with_centroids.reshape((n * c, width + 3))?)?;
        let dim = global.dim(D::Minus1)?;
        global.reshape((n, c, dim))?.max(1)
    }
}
