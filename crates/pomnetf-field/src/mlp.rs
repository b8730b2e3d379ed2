//! Residual MLPs with an explicit reverse pass for input gradients.
//!
//! The loss of the field is built from dT/dp, so its weight gradients need the derivative of an
//! input gradient. Candle's `backward()` detaches the gradients it returns, so a loss built from
//! them gets wrong weight gradients (SPEC.md §5). Here the input gradient is written as ordinary
//! tensor ops (the reverse pass of each layer by hand), and one ordinary `backward()` of the loss
//! then differentiates through it correctly.

use candle_core::{Result, Tensor};
use candle_nn::{Linear, Module, VarBuilder};

/// Softplus(beta) and its derivative, the activation of the pose encoder and the generator.
#[derive(Debug, Clone, Copy)]
pub struct Softplus {
    /// Sharpness.
    pub beta: f64,
}

impl Softplus {
    /// `log(1 + exp(beta z)) / beta`, computed stably as `(max(bz, 0) + log1p(exp(-|bz|))) / b`
    /// in one fused pass, whose backward is `sigmoid(beta z)` (itself differentiable, so the
    /// loss can differentiate through the input gradients).
    pub fn forward(&self, z: &Tensor) -> Result<Tensor> {
        crate::fused::softplus(z, self.beta)
    }

    /// `g * sigmoid(beta z)`, the reverse pass through the activation, fused (one pass forward,
    /// two fused passes in the backward). `g` and `z` have the same shape.
    pub fn reverse(&self, g: &Tensor, z: &Tensor) -> Result<Tensor> {
        crate::fused::softplus_reverse(g, z, self.beta)
    }

    /// The derivative `sigmoid(beta z)`.
    pub fn derivative(&self, z: &Tensor) -> Result<Tensor> {
        candle_nn::ops::sigmoid(&z.affine(self.beta, 0.0)?)
    }

    /// The first and second derivatives, `sigmoid(beta z)` and `beta s (1 - s)`.
    pub fn derivatives(&self, z: &Tensor) -> Result<(Tensor, Tensor)> {
        let s = self.derivative(z)?;
        let second = (s.affine(-1.0, 1.0)? * &s)?.affine(self.beta, 0.0)?;
        Ok((s, second))
    }
}

/// A value with its derivatives along `k` directions in each of `groups` groups, propagated
/// forward (forward-mode second order, as the P-NTFields viscosity needs).
///
/// - `value` `(rows, d)`;
/// - `jac` `(groups * k, rows, d)`: the directional derivatives, group-major;
/// - `lap` `(groups, rows, d)`: per group, the sum of the second derivatives along its `k`
///   directions (the Laplacian when the directions are orthonormal in the metric).
#[derive(Debug, Clone)]
pub struct Jet {
    /// The value `(rows, d)`.
    pub value: Tensor,
    /// First directional derivatives `(groups * k, rows, d)`.
    pub jac: Tensor,
    /// Sums of second directional derivatives per group `(groups, rows, d)`.
    pub lap: Tensor,
    /// Directions per group.
    pub k: usize,
}

impl Jet {
    /// Number of direction groups.
    pub fn groups(&self) -> Result<usize> {
        self.lap.dim(0)
    }

    /// Through `y = x W^T + b`.
    fn linear(&self, layer: &Linear) -> Result<Jet> {
        let w_t = layer.weight().t()?;
        let through = |t: &Tensor| -> Result<Tensor> {
            let (a, rows, d) = t.dims3()?;
            t.reshape((a * rows, d))?.matmul(&w_t)?.reshape((a, rows, ()))
        };
        Ok(Jet {
            value: layer.forward(&self.value)?,
            jac: through(&self.jac)?,
            lap: through(&self.lap)?,
            k: self.k,
        })
    }

    /// Through an elementwise `h = act(z)`: `dh = act'(z) dz`,
    /// `lap h = act''(z) |dz|^2 + act'(z) lap z`, with `|dz|^2` summed per group.
    fn activate(&self, act: Softplus) -> Result<Jet> {
        let (d1, d2) = act.derivatives(&self.value)?;
        let (gk, rows, d) = self.jac.dims3()?;
        let groups = gk / self.k;
        let sq = self.jac.sqr()?.reshape((groups, self.k, rows, d))?.sum(1)?;
        let lap = (sq.broadcast_mul(&d2)? + self.lap.broadcast_mul(&d1)?)?;
        Ok(Jet {
            value: act.forward(&self.value)?,
            jac: self.jac.broadcast_mul(&d1)?,
            lap,
            k: self.k,
        })
    }

    /// The sum of two jets of the same directions.
    fn add(&self, other: &Jet) -> Result<Jet> {
        Ok(Jet {
            value: (&self.value + &other.value)?,
            jac: (&self.jac + &other.jac)?,
            lap: (&self.lap + &other.lap)?,
            k: self.k,
        })
    }
}

/// What the forward pass keeps for the reverse pass: each layer's pre-activation.
#[derive(Debug)]
pub struct MlpCache {
    pre: Vec<Tensor>,
}

/// `h0 = act(L_in x)`, then blocks `h <- h + act(L2 act(L1 h))`, then an optional linear output.
/// Input `(batch, in_dim)`, output `(batch, width)` or `(batch, out_dim)`.
#[derive(Debug, Clone)]
pub struct ResMlp {
    input: Linear,
    blocks: Vec<(Linear, Linear)>,
    output: Option<Linear>,
    act: Softplus,
}

fn forward_linear(layer: &Linear, x: &Tensor) -> Result<Tensor> {
    layer.forward(x)
}

/// `g_out (batch, out) -> g_in (batch, in)` through `y = x W^T + b`.
fn reverse_linear(layer: &Linear, g: &Tensor) -> Result<Tensor> {
    g.matmul(layer.weight())
}

impl ResMlp {
    /// A residual MLP; names under `vb`: `in`, `block{i}.a`, `block{i}.b`, `out`.
    pub fn new(
        in_dim: usize,
        width: usize,
        n_blocks: usize,
        out_dim: Option<usize>,
        act: Softplus,
        vb: VarBuilder<'_>,
    ) -> Result<ResMlp> {
        let input = candle_nn::linear(in_dim, width, vb.pp("in"))?;
        let blocks = (0..n_blocks)
            .map(|i| {
                let b = vb.pp(format!("block{i}"));
                Ok((
                    candle_nn::linear(width, width, b.pp("a"))?,
                    candle_nn::linear(width, width, b.pp("b"))?,
                ))
            })
            .collect::<Result<Vec<_>>>()?;
        let output = out_dim.map(|d| candle_nn::linear(width, d, vb.pp("out"))).transpose()?;
        Ok(ResMlp { input, blocks, output, act })
    }

    /// The forward pass, keeping what the reverse pass needs.
    pub fn forward_cached(&self, x: &Tensor) -> Result<(Tensor, MlpCache)> {
        let mut pre = Vec::with_capacity(1 + 2 * self.blocks.len());
        let z = forward_linear(&self.input, x)?;
        let mut h = self.act.forward(&z)?;
        pre.push(z);
        for (a, b) in &self.blocks {
            let za = forward_linear(a, &h)?;
            let ha = self.act.forward(&za)?;
            let zb = forward_linear(b, &ha)?;
            h = (h + self.act.forward(&zb)?)?;
            pre.push(za);
            pre.push(zb);
        }
        if let Some(out) = &self.output {
            h = forward_linear(out, &h)?;
        }
        Ok((h, MlpCache { pre }))
    }

    /// The forward pass alone.
    pub fn forward(&self, x: &Tensor) -> Result<Tensor> {
        Ok(self.forward_cached(x)?.0)
    }

    /// The forward pass in forward mode: value, directional derivatives and Laplacians of the
    /// output, given those of the input ([`Jet`]).
    pub fn forward_jet(&self, x: &Jet) -> Result<Jet> {
        let mut h = x.linear(&self.input)?.activate(self.act)?;
        for (a, b) in &self.blocks {
            let hb = h.linear(a)?.activate(self.act)?.linear(b)?.activate(self.act)?;
            h = h.add(&hb)?;
        }
        match &self.output {
            Some(out) => h.linear(out),
            None => Ok(h),
        }
    }

    /// The gradient of `sum(g_out * y)` with respect to the input `x`, as differentiable tensor
    /// ops: `g_out (batch, out) -> (batch, in_dim)`.
    pub fn input_gradient(&self, cache: &MlpCache, g_out: &Tensor) -> Result<Tensor> {
        let mut g = match &self.output {
            Some(out) => reverse_linear(out, g_out)?,
            None => g_out.clone(),
        };
        for (i, (a, b)) in self.blocks.iter().enumerate().rev() {
            let za = &cache.pre[1 + 2 * i];
            let zb = &cache.pre[2 + 2 * i];
            let g_zb = self.act.reverse(&g, zb)?;
            let g_ha = reverse_linear(b, &g_zb)?;
            let g_za = self.act.reverse(&g_ha, za)?;
            g = (g + reverse_linear(a, &g_za)?)?;
        }
        let g_z = self.act.reverse(&g, &cache.pre[0])?;
        reverse_linear(&self.input, &g_z)
    }
}

/// A plain ReLU MLP for the shape encoder (no input gradients needed there).
/// Input `(rows, dims[0])`, output `(rows, dims.last())`; ReLU after every layer.
#[derive(Debug, Clone)]
pub struct ReluMlp {
    layers: Vec<Linear>,
}

impl ReluMlp {
    /// Layers `l0`, `l1`, ... under `vb`.
    pub fn new(dims: &[usize], vb: VarBuilder<'_>) -> Result<ReluMlp> {
        let layers = dims
            .windows(2)
            .enumerate()
            .map(|(i, w)| candle_nn::linear(w[0], w[1], vb.pp(format!("l{i}"))))
            .collect::<Result<Vec<_>>>()?;
        Ok(ReluMlp { layers })
    }
}

impl Module for ReluMlp {
    fn forward(&self, x: &Tensor) -> Result<Tensor> {
        let mut h = x.clone();
        for layer in &self.layers {
            h = layer.forward(&h)?.relu()?;
        }
        Ok(h)
    }
}
