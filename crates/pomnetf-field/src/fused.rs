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

/// Elements per parallel chunk; smaller inputs run on the calling thread.
const CHUNK: usize = 1 << 14;

/// An output buffer of `n` elements, filled explicitly: a zeroed allocation (`vec![0.0; n]`)
/// may come from fresh OS pages rather than the memory the allocator retains.
fn output<T: Copy + Default>(n: usize) -> Vec<T> {
    let mut out = Vec::with_capacity(n);
    out.resize(n, T::default());
    out
}

// `kernel` writes one chunk of the output from the same chunk of the inputs: one plain loop,
// which the compiler vectorizes (the f32 exp and log1p below are branch-free for that reason).

/// `kernel` over `a` in chunks, over rayon's threads for large inputs.
fn map1<T: Copy + Send + Sync + Default>(
    a: &[T],
    kernel: impl Fn(&mut [T], &[T]) + Sync,
) -> Vec<T> {
    let mut out = output(a.len());
    if a.len() <= CHUNK {
        kernel(&mut out, a);
    } else {
        out.par_chunks_mut(CHUNK).zip(a.par_chunks(CHUNK)).for_each(|(o, a)| kernel(o, a));
    }
    out
}

/// `kernel` over `a` and `b` (of one length) in chunks.
fn map2<T: Copy + Send + Sync + Default>(
    a: &[T],
    b: &[T],
    kernel: impl Fn(&mut [T], &[T], &[T]) + Sync,
) -> Vec<T> {
    debug_assert_eq!(a.len(), b.len());
    let mut out = output(a.len());
    if a.len() <= CHUNK {
        kernel(&mut out, a, b);
    } else {
        let inputs = a.par_chunks(CHUNK).zip(b.par_chunks(CHUNK));
        out.par_chunks_mut(CHUNK).zip(inputs).for_each(|(o, (a, b))| kernel(o, a, b));
    }
    out
}

/// `kernel` over `a`, `b` and `c` (of one length) in chunks.
fn map3<T: Copy + Send + Sync + Default>(
    a: &[T],
    b: &[T],
    c: &[T],
    kernel: impl Fn(&mut [T], &[T], &[T], &[T]) + Sync,
) -> Vec<T> {
    debug_assert!(a.len() == b.len() && a.len() == c.len());
    let mut out = output(a.len());
    if a.len() <= CHUNK {
        kernel(&mut out, a, b, c);
    } else {
        let inputs = a.par_chunks(CHUNK).zip(b.par_chunks(CHUNK)).zip(c.par_chunks(CHUNK));
        out.par_chunks_mut(CHUNK).zip(inputs).for_each(|(o, ((a, b), c))| kernel(o, a, b, c));
    }
    out
}

/// The contiguous part of a storage slice a layout describes.
fn contiguous<'a, T>(data: &'a [T], layout: &Layout, op: &'static str) -> Result<&'a [T]> {
    match layout.contiguous_offsets() {
        Some((start, end)) => Ok(&data[start..end]),
        None => Err(candle_core::Error::RequiresContiguous { op }),
    }
}

/// `e^x` in f32 without libm's call, so that the loops vectorize: `x = n ln 2 + r` with
/// `|r| <= ln 2 / 2`, `e^r` by its degree-6 Taylor polynomial (relative error under 3e-7,
/// tested), times `2^n` built in the exponent bits. `x` is clamped to [-87, 88], where `e^x`
/// is a normal f32.
#[inline(always)]
fn exp32(x: f32) -> f32 {
    let x = x.clamp(-87.0, 88.0);
    // Round to nearest by adding and removing 1.5 * 2^23 (no libm `roundf` call).
    const SHIFT: f32 = 12_582_912.0;
    let n = (x * std::f32::consts::LOG2_E + SHIFT) - SHIFT;
    // ln 2 in two parts, so that r keeps its low bits.
    let r = (x - n * 0.693_145_75) - n * 1.428_606_8e-6;
    let p = 1.0
        + r * (1.0
            + r * (0.5
                + r * (1.0 / 6.0 + r * (1.0 / 24.0 + r * (1.0 / 120.0 + r * (1.0 / 720.0))))));
    p * f32::from_bits(((n as i32 + 127) as u32) << 23)
}

/// `ln(1 + y)` for `y` in [0, 1] (the softplus' `log1p(exp(-|bz|))`) in f32 without libm:
/// `2 atanh(t)` with `t = y / (2 + y)` in [0, 1/3], by its odd series to `t^13` (relative
/// error under 3e-7, tested; no cancellation for small `y`).
#[inline(always)]
fn ln_1p_unit32(y: f32) -> f32 {
    let t = y / (2.0 + y);
    let t2 = t * t;
    let series = 1.0
        + t2 * (1.0 / 3.0
            + t2 * (1.0 / 5.0
                + t2 * (1.0 / 7.0 + t2 * (1.0 / 9.0 + t2 * (1.0 / 11.0 + t2 * (1.0 / 13.0))))));
    2.0 * t * series
}

#[inline(always)]
fn sigmoid32(x: f32) -> f32 {
    1.0 / (1.0 + exp32(-x))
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
                CpuStorage::F32(map1(v, |o, z| {
                    for (o, &z) in o.iter_mut().zip(z) {
                        let bz = b * z;
                        *o = (bz.max(0.0) + ln_1p_unit32(exp32(-bz.abs()))) * inv;
                    }
                }))
            }
            CpuStorage::F64(v) => {
                let v = contiguous(v, layout, self.name())?;
                CpuStorage::F64(map1(v, |o, z| {
                    for (o, &z) in o.iter_mut().zip(z) {
                        let bz = b * z;
                        *o = (bz.max(0.0) + (-bz.abs()).exp().ln_1p()) / b;
                    }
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
                CpuStorage::F32(map2(g, z, |o, g, z| {
                    for (o, (&g, &z)) in o.iter_mut().zip(g.iter().zip(z)) {
                        *o = g * sigmoid32(b * z);
                    }
                }))
            }
            (CpuStorage::F64(g), CpuStorage::F64(z)) => {
                let (g, z) = (contiguous(g, l1, self.name())?, contiguous(z, l2, self.name())?);
                CpuStorage::F64(map2(g, z, |o, g, z| {
                    for (o, (&g, &z)) in o.iter_mut().zip(g.iter().zip(z)) {
                        *o = g * sigmoid64(b * z);
                    }
                }))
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
                CpuStorage::F32(map3(d, g, z, |o, d, g, z| {
                    for (o, ((&d, &g), &z)) in o.iter_mut().zip(d.iter().zip(g).zip(z)) {
                        let s = sigmoid32(b * z);
                        *o = d * g * b * s * (1.0 - s);
                    }
                }))
            }
            (CpuStorage::F64(d), CpuStorage::F64(g), CpuStorage::F64(z)) => {
                let (d, g, z) =
                    (contiguous(d, l1, name)?, contiguous(g, l2, name)?, contiguous(z, l3, name)?);
                CpuStorage::F64(map3(d, g, z, |o, d, g, z| {
                    for (o, ((&d, &g), &z)) in o.iter_mut().zip(d.iter().zip(g).zip(z)) {
                        let s = sigmoid64(b * z);
                        *o = d * g * b * s * (1.0 - s);
                    }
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
