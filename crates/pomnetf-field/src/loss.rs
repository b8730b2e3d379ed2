//! The training losses.
//!
//! - [`isotropic`]: Eq. 12, `S*/S + S/S*` at both ends minus 4, with S = 1 / |dT/dp| (the norm
//!   dual to the pose metric). NTFields trains on this alone.
//! - [`dirichlet`]: the Dirichlet energy `|dT/dp_g|^2` of Eq. 14; POM-NeTF adds `eps` times it.
//! - [`viscous`]: the P-NTFields variant, Eq. 12 on the viscous speed
//!   `S_v = 1 / (1/S + gamma lap tau)` at each end (the Laplacian of tau with respect to that
//!   end, as the P-NTFields reference code applies its viscosity).

use candle_core::{Result, Tensor};
use pomnetf_geometry::PoseMetric;

use crate::convert::SpeedTargets;
use crate::model::{FieldOutput, TauLaplacians};

/// Keeps |dT/dp| away from zero inside the square root.
const NORM_EPS: f64 = 1e-12;

/// The smallest `1 / S_v` the viscous loss accepts: a Laplacian term that would make the
/// viscous slowness negative is clipped here (and passes no gradient).
const MIN_VISCOUS_SLOWNESS: f64 = 1e-6;

/// Squared dual norm of gradients `(batch, 6)` under the metric: `(batch, 1)`.
pub fn dual_norm_sqr(grad: &Tensor, metric: &PoseMetric) -> Result<Tensor> {
    let iw2 = 1.0 / (metric.rot_weight * metric.rot_weight);
    let weights = Tensor::from_vec(vec![1.0, 1.0, 1.0, iw2, iw2, iw2], (1, 6), grad.device())?
        .to_dtype(grad.dtype())?;
    grad.sqr()?.broadcast_mul(&weights)?.sum_keepdim(1)
}

/// The field's speed S = 1 / |dT/dp| `(batch, 1)`.
pub fn speed(grad: &Tensor, metric: &PoseMetric) -> Result<Tensor> {
    dual_norm_sqr(grad, metric)?.affine(1.0, NORM_EPS)?.sqrt()?.recip()
}

/// Eq. 12 per pair `(batch, 1)`: `S*|grad T| + 1/(S*|grad T|)` at both ends, minus 4.
pub fn isotropic_per_pair(
    out: &FieldOutput,
    targets: &SpeedTargets,
    metric: &PoseMetric,
) -> Result<Tensor> {
    let end = |grad: &Tensor, target: &Tensor| -> Result<Tensor> {
        let norm = dual_norm_sqr(grad, metric)?.affine(1.0, NORM_EPS)?.sqrt()?;
        let ratio = (norm * target)?;
        ratio.clone() + ratio.recip()?
    };
    (end(&out.grad_start, &targets.start)? + end(&out.grad_goal, &targets.goal)?)?.affine(1.0, -4.0)
}

/// The mean of Eq. 12 over the batch, a scalar.
pub fn isotropic(out: &FieldOutput, targets: &SpeedTargets, metric: &PoseMetric) -> Result<Tensor> {
    isotropic_per_pair(out, targets, metric)?.mean_all()
}

/// The mean Dirichlet energy `|dT/dp_g|^2` over the batch, a scalar.
pub fn dirichlet(out: &FieldOutput, metric: &PoseMetric) -> Result<Tensor> {
    dual_norm_sqr(&out.grad_goal, metric)?.mean_all()
}

/// The POM-NeTF objective: Eq. 12 + `eps` times the Dirichlet energy (Eq. 14).
pub fn pom_netf(
    out: &FieldOutput,
    targets: &SpeedTargets,
    metric: &PoseMetric,
    eps: f64,
) -> Result<Tensor> {
    let res = (isotropic(out, targets, metric)? + dirichlet(out, metric)?.affine(eps, 0.0)?)?;
    Ok(res)
}

/// The P-NTFields objective: Eq. 12 on the viscous speed at both ends, a scalar. With
/// `gamma = 0` it equals [`isotropic`].
pub fn viscous(
    out: &FieldOutput,
    laplacians: &TauLaplacians,
    targets: &SpeedTargets,
    metric: &PoseMetric,
    gamma: f64,
) -> Result<Tensor> {
    let end = |grad: &Tensor, lap: &Tensor, target: &Tensor| -> Result<Tensor> {
        let slowness = dual_norm_sqr(grad, metric)?.affine(1.0, NORM_EPS)?.sqrt()?;
        let viscous = (slowness + lap.affine(gamma, 0.0)?)?.maximum(MIN_VISCOUS_SLOWNESS)?;
        let ratio = (viscous * target)?;
        ratio.clone() + ratio.recip()?
    };
    let per_pair = (end(&out.grad_start, &laplacians.start, &targets.start)?
        + end(&out.grad_goal, &laplacians.goal, &targets.goal)?)?
    .affine(1.0, -4.0)?;
    per_pair.mean_all()
}
