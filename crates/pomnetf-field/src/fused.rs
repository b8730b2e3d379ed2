//! Fused elementwise ops of the activation, each with its own backward.
//!
//! Candle's CPU backend allocates a fresh buffer per elementwise op, and a training step spends
//! as much time there as in the matrix products. The activation and the reverse pass through it
//! are the most frequent chains: fused, each is one pass over the data.
//!
//! - [`softplus`]: `y = log(1 + exp(beta z)) / beta`; backward `sigmoid(beta z)` (through
//!   [`softplus_reverse`], so it stays differentiable).
//! - [`softplus_reverse`]: `r = g sigmoid(beta z)`, the input gradient through the activation;
//!   backward `dg = grad sigmoid(beta z)` and `dz = grad g beta s (1 - s)`, both fused. The
//!   loss differentiates the reverse pass once, so this backward needs no backward itself.
//!
//! Each runs over rayon's threads in chunks (candle's own elementwise ops run on one thread,
//! and these are the exp/log-heavy ones).

use candle_core::backend::BackendStorage;
use candle_core::{CpuStorage, CustomOp1, CustomOp2, CustomOp3, Layout, Result, Shape, Tensor};
use rayon::prelude::*;

/// Elements per parallel piece; smaller inputs run on the calling thread.
const CHUNK: usize = 1 << 14;

// The outputs are collected from indexed parallel iterators, which write into fresh capacity:
// a zeroed buffer (`vec![0.0; n]`) would come from the allocator's zeroed pages instead of the
// memory it retains, and the kernel clearing those pages cost more than the op itself.

/// `f` of each element of `a`, over rayon's threads for large inputs.
fn map1<T: Copy + Send + Sync>(a: &[T], f: impl Fn(T) -> T + Sync + Send) -> Vec<T> {
    if a.len() <= CHUNK {
        return a.iter().map(|&x| f(x)).collect();
    }
    a.par_iter().with_min_len(CHUNK).map(|&x| f(x)).collect()
}

/// `f` of each pair of elements of `a` and `b` (of one length).
fn map2<T: Copy + Send + Sync>(a: &[T], b: &[T], f: impl Fn(T, T) -> T + Sync + Send) -> Vec<T> {
    debug_assert_eq!(a.len(), b.len());
    if a.len() <= CHUNK {
        return a.iter().zip(b).map(|(&x, &y)| f(x, y)).collect();
    }
    a.par_iter().zip(b).with_min_len(CHUNK).map(|(&x, &y)| f(x, y)).collect()
}

/// `f` of each triple of elements of `a`, `b` and `c` (of one length).
fn map3<T: Copy + Send + Sync>(
    a: &[T],
    b: &[T],
    c: &[T],
    f: impl Fn(T, T, T) -> T + Sync + Send,
) -> Vec<T> {
    debug_assert!(a.len() == b.len() && a.len() == c.len());
    if a.len() <= CHUNK {
        return a.iter().zip(b).zip(c).map(|((&x, &y), &z)| f(x, y, z)).collect();
    }
    a.par_iter().zip(b).zip(c).with_min_len(CHUNK).map(|((&x, &y), &z)| f(x, y, z)).collect()
}

/// The contiguous part of a storage slice a layout describes.
fn contiguous<'a, T>(data: &'a [T], layout: &Layout, op: &'static str) -> Result<&'a [T]> {
    match layout.contiguous_offsets() {
        Some((start, end)) => Ok(&data[start..end]),
        None => Err(candle_core::Error::RequiresContiguous { op }),
    }
}

fn sigmoid32(x: f32) -> f32 {
    1.0 / (1.0 + (-x).exp())
}

fn sigmoid64(x: f64) -> f64 {
    1.0 / (1.0 + (-x).exp())
}

/// `y = softplus_beta(z)`.
#[derive(Debug, Clone, Copy)]
struct Softplus {
    beta: f64,
}

impl CustomOp1 for Softplus {
    fn name(&self) -> &'static str {
        "softplus"
    }

    fn cpu_fwd(&self, storage: &CpuStorage, layout: &Layout) -> Result<(CpuStorage, Shape)> {
        let b = self.beta;
        let out = match storage {
            CpuStorage::F32(v) => {
                let (b, inv) = (b as f32, 1.0 / b as f32);
                let v = contiguous(v, layout, self.name())?;
                CpuStorage::F32(map1(v, |z| {
                    let bz = b * z;
                    (bz.max(0.0) + (-bz.abs()).exp().ln_1p()) * inv
                }))
            }
            CpuStorage::F64(v) => {
                let v = contiguous(v, layout, self.name())?;
                CpuStorage::F64(map1(v, |z| {
                    let bz = b * z;
                    (bz.max(0.0) + (-bz.abs()).exp().ln_1p()) / b
                }))
            }
            other => {
                return Err(candle_core::Error::UnsupportedDTypeForOp(other.dtype(), self.name()));
            }
        };
        Ok((out, layout.shape().clone()))
    }

    fn bwd(&self, arg: &Tensor, _res: &Tensor, grad_res: &Tensor) -> Result<Option<Tensor>> {
        Ok(Some(softplus_reverse(grad_res, arg, self.beta)?))
    }
}

/// `r = g sigmoid(beta z)`.
#[derive(Debug, Clone, Copy)]
struct Reverse {
    beta: f64,
}

impl CustomOp2 for Reverse {
    fn name(&self) -> &'static str {
        "softplus-reverse"
    }

    fn cpu_fwd(
        &self,
        s1: &CpuStorage,
        l1: &Layout,
        s2: &CpuStorage,
        l2: &Layout,
    ) -> Result<(CpuStorage, Shape)> {
        let b = self.beta;
        let out = match (s1, s2) {
            (CpuStorage::F32(g), CpuStorage::F32(z)) => {
                let (g, z) = (contiguous(g, l1, self.name())?, contiguous(z, l2, self.name())?);
                let b = b as f32;
                CpuStorage::F32(map2(g, z, |g, z| g * sigmoid32(b * z)))
            }
            (CpuStorage::F64(g), CpuStorage::F64(z)) => {
                let (g, z) = (contiguous(g, l1, self.name())?, contiguous(z, l2, self.name())?);
                CpuStorage::F64(map2(g, z, |g, z| g * sigmoid64(b * z)))
            }
            (a, _) => {
                return Err(candle_core::Error::UnsupportedDTypeForOp(a.dtype(), self.name()));
            }
        };
        Ok((out, l1.shape().clone()))
    }

    fn bwd(
        &self,
        g: &Tensor,
        z: &Tensor,
        _res: &Tensor,
        grad_res: &Tensor,
    ) -> Result<(Option<Tensor>, Option<Tensor>)> {
        let grad = grad_res.contiguous()?;
        let d_g = grad.apply_op2_no_bwd(z, self)?;
        let d_z = grad.apply_op3_no_bwd(g, z, &ReverseGradZ { beta: self.beta })?;
        Ok((Some(d_g), Some(d_z)))
    }
}

/// `dz = grad g beta s (1 - s)`, `s = sigmoid(beta z)`: the z-gradient of [`Reverse`].
#[derive(Debug, Clone, Copy)]
struct ReverseGradZ {
    beta: f64,
}

impl CustomOp3 for ReverseGradZ {
    fn name(&self) -> &'static str {
        "softplus-reverse-grad-z"
    }

    fn cpu_fwd(
        &self,
        s1: &CpuStorage,
        l1: &Layout,
        s2: &CpuStorage,
        l2: &Layout,
        s3: &CpuStorage,
        l3: &Layout,
    ) -> Result<(CpuStorage, Shape)> {
        let b = self.beta;
        let name = self.name();
        let out = match (s1, s2, s3) {
            (CpuStorage::F32(d), CpuStorage::F32(g), CpuStorage::F32(z)) => {
                let (d, g, z) =
                    (contiguous(d, l1, name)?, contiguous(g, l2, name)?, contiguous(z, l3, name)?);
                let b = b as f32;
                CpuStorage::F32(map3(d, g, z, |d, g, z| {
                    let s = sigmoid32(b * z);
                    d * g * b * s * (1.0 - s)
                }))
            }
            (CpuStorage::F64(d), CpuStorage::F64(g), CpuStorage::F64(z)) => {
                let (d, g, z) =
                    (contiguous(d, l1, name)?, contiguous(g, l2, name)?, contiguous(z, l3, name)?);
                CpuStorage::F64(map3(d, g, z, |d, g, z| {
                    let s = sigmoid64(b * z);
                    d * g * b * s * (1.0 - s)
                }))
            }
            (a, _, _) => return Err(candle_core::Error::UnsupportedDTypeForOp(a.dtype(), name)),
        };
        Ok((out, l1.shape().clone()))
    }
}

/// `log(1 + exp(beta z)) / beta`, computed stably as `(max(bz, 0) + log1p(exp(-|bz|))) / beta`.
pub(crate) fn softplus(z: &Tensor, beta: f64) -> Result<Tensor> {
    z.contiguous()?.apply_op1(Softplus { beta })
}

/// `g * sigmoid(beta z)` for `g` and `z` of one shape.
pub(crate) fn softplus_reverse(g: &Tensor, z: &Tensor, beta: f64) -> Result<Tensor> {
    if g.dims() != z.dims() {
        return Err(candle_core::Error::ShapeMismatchBinaryOp {
            lhs: g.shape().clone(),
            rhs: z.shape().clone(),
            op: "softplus-reverse",
        });
    }
    g.contiguous()?.apply_op2(&z.contiguous()?, Reverse { beta })
}

#[cfg(test)]
mod tests;
