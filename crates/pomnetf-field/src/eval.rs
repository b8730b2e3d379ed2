//! The fast evaluator for planning: T, both gradients and the speeds at both ends, in plain f32
//! loops over the checkpoint's weights, with no allocation per query.
//!
//! [`FieldEvaluator`] holds the weights; [`FieldEvaluator::bind`] computes an object's shape code
//! once (through candle) and returns an [`ObjectField`], which implements
//! `pomnetf_geometry::TimeField`. Scratch space lives in a per-thread buffer that grows once,
//! so batches may be split across threads.

use std::cell::RefCell;

use candle_core::{DType, Device, Tensor};
use candle_nn::VarMap;
use pomnetf_geometry::math::{Point3, Real};
use pomnetf_geometry::{POSE_DIM, Pose, PoseMetric, TimeField, TimeSample};

use crate::config::ModelConfig;
use crate::convert::distance_and_gradients;
use crate::error::Result;
use crate::model::{FOURIER_B, N_FEATURES, PoseNormalization, TAU_SLOPE, TimeFieldNet};
use crate::pointnet::ShapeInput;

/// One dense layer, row-major `(out, in)`.
#[derive(Debug, Clone)]
struct Dense {
    weight: Vec<f32>,
    bias: Vec<f32>,
    n_in: usize,
    n_out: usize,
}

impl Dense {
    fn from_varmap(
        vars: &std::collections::HashMap<String, candle_core::Var>,
        name: &str,
    ) -> Result<Dense> {
        let w = vars[&format!("{name}.weight")].as_tensor();
        let (n_out, n_in) = w.dims2()?;
        Ok(Dense {
            weight: w.to_dtype(DType::F32)?.flatten_all()?.to_vec1()?,
            bias: vars[&format!("{name}.bias")].as_tensor().to_dtype(DType::F32)?.to_vec1()?,
            n_in,
            n_out,
        })
    }

    /// `out = W x + b`.
    fn forward(&self, x: &[f32], out: &mut [f32]) {
        for (o, (row, b)) in out.iter_mut().zip(self.weight.chunks_exact(self.n_in).zip(&self.bias))
        {
            *o = dot(row, x) + b;
        }
    }

    /// `g_in = W^T g_out`.
    fn reverse(&self, g_out: &[f32], g_in: &mut [f32]) {
        g_in.fill(0.0);
        for (g, row) in g_out.iter().zip(self.weight.chunks_exact(self.n_in)) {
            for (gi, w) in g_in.iter_mut().zip(row) {
                *gi += g * w;
            }
        }
    }
}

/// A dot product with 8 partial sums, so the loop vectorizes.
#[inline]
fn dot(a: &[f32], b: &[f32]) -> f32 {
    let mut acc = [0.0f32; 8];
    let (ca, cb) = (a.chunks_exact(8), b.chunks_exact(8));
    let (ra, rb) = (ca.remainder(), cb.remainder());
    for (x, y) in ca.zip(cb) {
        for k in 0..8 {
            acc[k] += x[k] * y[k];
        }
    }
    let mut res: f32 = acc.iter().sum();
    for (x, y) in ra.iter().zip(rb) {
        res += x * y;
    }
    res
}

/// A residual MLP as in `crate::mlp::ResMlp`.
#[derive(Debug, Clone)]
struct Mlp {
    input: Dense,
    blocks: Vec<(Dense, Dense)>,
    output: Option<Dense>,
    width: usize,
}

impl Mlp {
    fn from_varmap(
        vars: &std::collections::HashMap<String, candle_core::Var>,
        name: &str,
        n_blocks: usize,
        has_output: bool,
    ) -> Result<Mlp> {
        let input = Dense::from_varmap(vars, &format!("{name}.in"))?;
        let blocks = (0..n_blocks)
            .map(|i| {
                Ok((
                    Dense::from_varmap(vars, &format!("{name}.block{i}.a"))?,
                    Dense::from_varmap(vars, &format!("{name}.block{i}.b"))?,
                ))
            })
            .collect::<Result<Vec<_>>>()?;
        let output =
            if has_output { Some(Dense::from_varmap(vars, &format!("{name}.out"))?) } else { None };
        Ok(Mlp { width: input.n_out, input, blocks, output })
    }

    /// Floats of scratch per evaluation: the pre-activations and the hidden state.
    fn cache_len(&self) -> usize {
        self.width * (1 + 2 * self.blocks.len()) + self.width
    }
}

/// Softplus(beta) and its derivative in f32.
#[derive(Debug, Clone, Copy)]
struct Act {
    beta: f32,
}

impl Act {
    #[inline]
    fn value(self, z: f32) -> f32 {
        let bz = self.beta * z;
        (bz.max(0.0) + (-bz.abs()).exp().ln_1p()) / self.beta
    }

    #[inline]
    fn derivative(self, z: f32) -> f32 {
        1.0 / (1.0 + (-self.beta * z).exp())
    }
}

/// The weights of a trained field, ready for fast evaluation.
#[derive(Debug, Clone)]
pub struct FieldEvaluator {
    config: ModelConfig,
    normalization: PoseNormalization,
    fourier_b: Vec<f32>,
    encoder: Mlp,
    generator: Mlp,
    act: Act,
    net: TimeFieldNet,
}

impl FieldEvaluator {
    /// The evaluator of a network (its weights are copied out of `varmap`).
    pub fn new(net: &TimeFieldNet, varmap: &VarMap) -> Result<FieldEvaluator> {
        let vars = varmap.data().lock().expect("the var map's lock is not poisoned");
        let config = net.config().clone();
        Ok(FieldEvaluator {
            fourier_b: vars[FOURIER_B]
                .as_tensor()
                .to_dtype(DType::F32)?
                .flatten_all()?
                .to_vec1()?,
            encoder: Mlp::from_varmap(&vars, "encoder", config.encoder_blocks, false)?,
            generator: Mlp::from_varmap(&vars, "generator", config.generator_blocks, true)?,
            act: Act { beta: config.softplus_beta as f32 },
            normalization: *net.normalization(),
            config,
            net: net.clone(),
        })
    }

    /// The evaluator of a checkpoint folder.
    pub fn load(dir: &std::path::Path) -> Result<FieldEvaluator> {
        let loaded = crate::checkpoint::load(dir, DType::F32, &Device::Cpu)?;
        FieldEvaluator::new(&loaded.net, &loaded.varmap)
    }

    /// The pose metric of the field.
    pub fn metric(&self) -> PoseMetric {
        PoseMetric { rot_weight: self.config.rot_weight }
    }

    /// The field for one object, given its 64-point cloud (object frame): computes the shape code.
    pub fn bind(&self, cloud: &[Point3<Real>]) -> Result<ObjectField<'_>> {
        let shapes = ShapeInput::new(&[cloud.to_vec()], DType::F32, &Device::Cpu)?;
        let code: Vec<f32> =
            self.net.shape_codes(&shapes)?.to_dtype(DType::F32)?.flatten_all()?.to_vec1()?;
        Ok(ObjectField { field: self, code })
    }

    fn scratch_len(&self) -> usize {
        let r = self.config.fourier_rows;
        let we = self.encoder.width;
        let n_in = self.generator.input.n_in;
        // Per pose: features, z and [sin z, cos z], the encoder's cache, the embedding; then the
        // generator's input, cache and input gradient, the embeddings' gradients, and per pose
        // the Fourier and feature gradients.
        2 * (N_FEATURES + 3 * r + self.encoder.cache_len() + we)
            + n_in
            + self.generator.cache_len()
            + n_in
            + 2 * we
            + 2 * (2 * r + N_FEATURES)
    }
}

/// A field bound to one object's shape code; implements `TimeField`.
#[derive(Debug, Clone)]
pub struct ObjectField<'a> {
    field: &'a FieldEvaluator,
    code: Vec<f32>,
}

thread_local! {
    static SCRATCH: RefCell<Vec<f32>> = const { RefCell::new(Vec::new()) };
}

/// Splits `n` floats off the front of `buf`.
fn take<'b>(buf: &mut &'b mut [f32], n: usize) -> &'b mut [f32] {
    let (head, tail) = std::mem::take(buf).split_at_mut(n);
    *buf = tail;
    head
}

impl ObjectField<'_> {
    /// Forward of the encoder for one pose into `emb` (width), keeping `cache`.
    fn encode(
        &self,
        pose: &Pose,
        features: &mut [f32],
        z: &mut [f32],
        cache: &mut [f32],
        emb: &mut [f32],
    ) {
        let f = self.field;
        let norm = &f.normalization;
        let a = norm.angle_scale as f32;
        let p = pose.to_array();
        for i in 0..3 {
            features[i] = ((p[i] - norm.center[i]) / norm.scale) as f32;
            features[3 + i] = a * (p[3 + i] as f32).sin();
            features[6 + i] = a * (p[3 + i] as f32).cos();
        }
        let r = f.config.fourier_rows;
        let tau = std::f32::consts::TAU;
        for (k, zk) in z[..r].iter_mut().enumerate() {
            *zk = tau * dot(&f.fourier_b[k * N_FEATURES..(k + 1) * N_FEATURES], features);
        }
        // z holds the r phases, then the Fourier features [sin z, cos z].
        let (zs, phi) = z.split_at_mut(r);
        for k in 0..r {
            phi[k] = zs[k].sin();
            phi[r + k] = zs[k].cos();
        }
        mlp_forward(&f.encoder, f.act, phi, cache, emb);
    }
}

/// Forward of a residual MLP: `cache` receives the pre-activations then the final hidden state;
/// the output goes to `out` (width, or out_dim with an output layer).
fn mlp_forward(mlp: &Mlp, act: Act, x: &[f32], cache: &mut [f32], out: &mut [f32]) {
    let w = mlp.width;
    let (pre, hidden) = cache.split_at_mut(w * (1 + 2 * mlp.blocks.len()));
    let hidden = &mut hidden[..w];
    mlp.input.forward(x, &mut pre[..w]);
    for (h, z) in hidden.iter_mut().zip(&pre[..w]) {
        *h = act.value(*z);
    }
    let mut tmp = [0.0f32; 1024];
    for (i, (a, b)) in mlp.blocks.iter().enumerate() {
        let (za, rest) = pre[w * (1 + 2 * i)..].split_at_mut(w);
        let zb = &mut rest[..w];
        a.forward(hidden, za);
        for (t, z) in tmp[..w].iter_mut().zip(za.iter()) {
            *t = act.value(*z);
        }
        b.forward(&tmp[..w], zb);
        for (h, z) in hidden.iter_mut().zip(zb.iter()) {
            *h += act.value(*z);
        }
    }
    match &mlp.output {
        Some(o) => o.forward(hidden, out),
        None => out[..w].copy_from_slice(hidden),
    }
}

/// Reverse of [`mlp_forward`]: `g_out -> g_in` using the cache.
fn mlp_reverse(mlp: &Mlp, act: Act, cache: &[f32], g_out: &[f32], g_in: &mut [f32]) {
    let w = mlp.width;
    let mut g = [0.0f32; 1024];
    let mut t1 = [0.0f32; 1024];
    let mut t2 = [0.0f32; 1024];
    match &mlp.output {
        Some(o) => o.reverse(g_out, &mut g[..w]),
        None => g[..w].copy_from_slice(&g_out[..w]),
    }
    for (i, (a, b)) in mlp.blocks.iter().enumerate().rev() {
        let za = &cache[w * (1 + 2 * i)..w * (2 + 2 * i)];
        let zb = &cache[w * (2 + 2 * i)..w * (3 + 2 * i)];
        for k in 0..w {
            t1[k] = g[k] * act.derivative(zb[k]);
        }
        b.reverse(&t1[..w], &mut t2[..w]);
        for k in 0..w {
            t2[k] *= act.derivative(za[k]);
        }
        a.reverse(&t2[..w], &mut t1[..w]);
        for k in 0..w {
            g[k] += t1[k];
        }
    }
    for k in 0..w {
        g[k] *= act.derivative(cache[k]);
    }
    mlp.input.reverse(&g[..w], g_in);
}

impl TimeField for ObjectField<'_> {
    fn metric(&self) -> PoseMetric {
        self.field.metric()
    }

    fn eval_batch(&self, starts: &[Pose], goals: &[Pose], out: &mut [TimeSample]) {
        assert!(starts.len() == goals.len() && goals.len() == out.len(), "one output per pair");
        let f = self.field;
        assert!(f.encoder.width <= 1024 && f.generator.width <= 1024, "widths up to 1024");
        SCRATCH.with(|cell| {
            let mut scratch = cell.borrow_mut();
            let len = f.scratch_len();
            if scratch.len() < len {
                scratch.resize(len, 0.0);
            }
            for ((s, g), o) in starts.iter().zip(goals).zip(out.iter_mut()) {
                *o = self.eval_one(s, g, &mut scratch[..len]);
            }
        });
    }
}

impl ObjectField<'_> {
    fn eval_one(&self, start: &Pose, goal: &Pose, scratch: &mut [f32]) -> TimeSample {
        let f = self.field;
        let r = f.config.fourier_rows;
        let we = f.encoder.width;
        let mut buf = scratch;
        let cache_len = f.encoder.cache_len();
        let (feat_s, z_s, cache_s, emb_s) = (
            take(&mut buf, N_FEATURES),
            take(&mut buf, 3 * r),
            take(&mut buf, cache_len),
            take(&mut buf, we),
        );
        let (feat_g, z_g, cache_g, emb_g) = (
            take(&mut buf, N_FEATURES),
            take(&mut buf, 3 * r),
            take(&mut buf, cache_len),
            take(&mut buf, we),
        );
        self.encode(start, feat_s, z_s, cache_s, emb_s);
        self.encode(goal, feat_g, z_g, cache_g, emb_g);
        let n_in = f.generator.input.n_in;
        let x = take(&mut buf, n_in);
        for k in 0..we {
            x[k] = emb_s[k].max(emb_g[k]);
            x[we + k] = emb_s[k].min(emb_g[k]);
        }
        x[2 * we..].copy_from_slice(&self.code);
        let gen_cache = take(&mut buf, f.generator.cache_len());
        let mut y = [0.0f32];
        mlp_forward(&f.generator, f.act, x, gen_cache, &mut y);
        let tau = 1.0 / (1.0 + (-(TAU_SLOPE as f32) * y[0]).exp());

        // dy/dp through the generator, the max/min routing, the encoder and the features.
        let g_x = take(&mut buf, n_in);
        mlp_reverse(&f.generator, f.act, gen_cache, &[1.0], g_x);
        let dy = |pose: &Pose, z: &[f32], cache: &[f32], g_emb: &[f32], buf: &mut &mut [f32]| {
            let g_phi = take(buf, 2 * r);
            mlp_reverse(&f.encoder, f.act, cache, g_emb, g_phi);
            let g_feat = take(buf, N_FEATURES);
            g_feat.fill(0.0);
            let tau2 = std::f32::consts::TAU;
            for k in 0..r {
                let (sin_z, cos_z) = (z[r + k], z[2 * r + k]);
                let gz = (g_phi[k] * cos_z - g_phi[r + k] * sin_z) * tau2;
                for (gf, b) in
                    g_feat.iter_mut().zip(&f.fourier_b[k * N_FEATURES..(k + 1) * N_FEATURES])
                {
                    *gf += gz * b;
                }
            }
            let norm = &f.normalization;
            let a = norm.angle_scale as f32;
            let p = pose.to_array();
            let mut res = [0.0f64; POSE_DIM];
            for i in 0..3 {
                res[i] = (g_feat[i] / norm.scale as f32) as f64;
                let angle = p[3 + i] as f32;
                res[3 + i] =
                    (a * (g_feat[3 + i] * angle.cos() - g_feat[6 + i] * angle.sin())) as f64;
            }
            res
        };
        let g_emb_s = take(&mut buf, we);
        let g_emb_g = take(&mut buf, we);
        for k in 0..we {
            let (g_hi, g_lo) = (g_x[k], g_x[we + k]);
            if emb_s[k] >= emb_g[k] {
                (g_emb_s[k], g_emb_g[k]) = (g_hi, g_lo);
            } else {
                (g_emb_s[k], g_emb_g[k]) = (g_lo, g_hi);
            }
        }
        let dy_ds = dy(start, z_s, cache_s, g_emb_s, &mut buf);
        let dy_dg = dy(goal, z_g, cache_g, g_emb_g, &mut buf);

        let (d, dd_ds, dd_dg) = distance_and_gradients(start, goal, &f.metric());
        let tau = tau as f64;
        let coef = d / (tau * tau) * TAU_SLOPE * tau * (1.0 - tau);
        TimeSample {
            time: d / tau,
            grad_start: std::array::from_fn(|i| dd_ds[i] / tau - coef * dy_ds[i]),
            grad_goal: std::array::from_fn(|i| dd_dg[i] / tau - coef * dy_dg[i]),
        }
    }
}

/// Candle's T and gradients for the same pairs, for agreement checks.
pub fn candle_reference(
    field: &ObjectField<'_>,
    starts: &[Pose],
    goals: &[Pose],
) -> Result<Vec<TimeSample>> {
    let f = field.field;
    let net = &f.net;
    let batch = crate::convert::PairBatch::new(
        starts,
        goals,
        &vec![0; starts.len()],
        &f.metric(),
        DType::F32,
        &Device::Cpu,
    )?;
    let code = Tensor::from_vec(field.code.clone(), (1, field.code.len()), &Device::Cpu)?;
    let out = net.forward(&batch, &code)?;
    let t = out.time.to_dtype(DType::F64)?.flatten_all()?.to_vec1::<f64>()?;
    let gs = out.grad_start.to_dtype(DType::F64)?.to_vec2::<f64>()?;
    let gg = out.grad_goal.to_dtype(DType::F64)?.to_vec2::<f64>()?;
    Ok((0..t.len())
        .map(|i| TimeSample {
            time: t[i],
            grad_start: std::array::from_fn(|k| gs[i][k]),
            grad_goal: std::array::from_fn(|k| gg[i][k]),
        })
        .collect())
}

#[cfg(test)]
mod tests;
