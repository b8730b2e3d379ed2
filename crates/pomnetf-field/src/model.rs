//! The time field of Eq. 10: T(p_s, p_g) = D(p_s, p_g) / tau, with
//! tau = sigmoid(0.1 g([f(p_s) (x) f(p_g), k(o)])).
//!
//! - f: pose features (normalized position, scaled sin/cos of the angles), random Fourier
//!   features [sin, cos](2 pi B u), then a residual Softplus MLP, shared by both poses.
//! - (x): [max, min] of the two embeddings, so T(a, b) = T(b, a) exactly.
//! - k: the PointNet++ shape code of the object ([`crate::pointnet`]).
//! - g: a residual Softplus MLP to one output.
//!
//! [`TimeFieldNet::forward`] returns T and both input gradients dT/dp_s, dT/dp_g, the latter as
//! differentiable tensor ops (the reverse pass written by hand, [`crate::mlp`]), so a loss
//! built from them has correct weight gradients under one ordinary `backward()`.

use candle_core::{DType, Device, Result, Tensor};
use candle_nn::{VarBuilder, VarMap};
use pomnetf_geometry::parry::bounding_volume::Aabb;
use pomnetf_geometry::{POSE_DIM, PoseMetric};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

use crate::config::ModelConfig;
use crate::convert::PairBatch;
use crate::mlp::{Jet, MlpCache, ResMlp, Softplus};
use crate::pointnet::{PointNetSsg, ShapeInput};

/// Number of pose features: 3 positions, 3 sines, 3 cosines.
pub const N_FEATURES: usize = 9;

/// The checkpoint name of the Fourier matrix B, which the optimizer leaves alone.
pub const FOURIER_B: &str = "fourier.b";

/// The output slope inside the sigmoid: tau = sigmoid(TAU_SLOPE * y).
pub const TAU_SLOPE: f64 = 0.1;

/// How poses become features: positions centered on the workspace and divided by its largest
/// half extent; angles through sin and cos, times `angle_feature_scale`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PoseNormalization {
    /// The workspace center, meters.
    pub center: [f64; 3],
    /// Meters per unit of normalized position.
    pub scale: f64,
    /// Multiplier of the sin/cos features.
    pub angle_scale: f64,
}

impl PoseNormalization {
    /// The normalization of a scene's workspace.
    pub fn from_workspace(workspace: &Aabb, angle_scale: f64) -> PoseNormalization {
        let c = workspace.center();
        PoseNormalization {
            center: [c.x, c.y, c.z],
            scale: workspace.half_extents().max(),
            angle_scale,
        }
    }
}

/// T and its input gradients for a batch.
#[derive(Debug, Clone)]
pub struct FieldOutput {
    /// T `(batch, 1)`.
    pub time: Tensor,
    /// tau `(batch, 1)`, the speed-like factor in (0, 1).
    pub tau: Tensor,
    /// dT/dp_s `(batch, 6)`.
    pub grad_start: Tensor,
    /// dT/dp_g `(batch, 6)`.
    pub grad_goal: Tensor,
}

/// The Laplacians of tau at both ends, for the P-NTFields viscosity.
///
/// Each is `sum_i w_i^-2 d^2 tau / dp_i^2` over that end's six coordinates, `w_i` 1 for
/// positions and the metric's rotation weight for angles: the Laplacian in the coordinates
/// where the pose metric is Euclidean. `(batch, 1)` each.
#[derive(Debug, Clone)]
pub struct TauLaplacians {
    /// The Laplacian of tau with respect to p_s.
    pub start: Tensor,
    /// The Laplacian of tau with respect to p_g.
    pub goal: Tensor,
}

/// The network. Its parameters live in the `VarMap` it was built on; the names under it
/// (`fourier.b`, `encoder.*`, `shape.*`, `generator.*`) are the checkpoint format.
#[derive(Debug, Clone)]
pub struct TimeFieldNet {
    config: ModelConfig,
    normalization: PoseNormalization,
    /// B `(rows, 9)`, fixed (not trained).
    fourier_b: Tensor,
    encoder: ResMlp,
    shape: PointNetSsg,
    generator: ResMlp,
    dtype: DType,
    device: Device,
}

impl TimeFieldNet {
    /// A new network with weights initialized from `config.seed` into `varmap`.
    pub fn new(
        config: &ModelConfig,
        normalization: PoseNormalization,
        varmap: &VarMap,
        dtype: DType,
        device: &Device,
    ) -> Result<TimeFieldNet> {
        let vb = VarBuilder::from_varmap(varmap, dtype, device);
        // B is stored with the weights (so a checkpoint holds it) but is not trained.
        let fourier_b = vb.get_with_hints(
            (config.fourier_rows, N_FEATURES),
            FOURIER_B,
            candle_nn::Init::Const(0.0),
        )?;
        let res = TimeFieldNet::build(config, normalization, fourier_b, vb)?;
        seeded_init(varmap, config)?;
        Ok(res)
    }

    fn build(
        config: &ModelConfig,
        normalization: PoseNormalization,
        fourier_b: Tensor,
        vb: VarBuilder<'_>,
    ) -> Result<TimeFieldNet> {
        let act = Softplus { beta: config.softplus_beta };
        let encoder = ResMlp::new(
            2 * config.fourier_rows,
            config.encoder_width,
            config.encoder_blocks,
            None,
            act,
            vb.pp("encoder"),
        )?;
        let shape = PointNetSsg::new(config.shape_dim, vb.pp("shape"))?;
        let generator = ResMlp::new(
            2 * config.encoder_width + config.shape_dim,
            config.generator_width,
            config.generator_blocks,
            Some(1),
            act,
            vb.pp("generator"),
        )?;
        Ok(TimeFieldNet {
            config: config.clone(),
            normalization,
            dtype: fourier_b.dtype(),
            device: fourier_b.device().clone(),
            fourier_b,
            encoder,
            shape,
            generator,
        })
    }

    /// The configuration it was built with.
    pub fn config(&self) -> &ModelConfig {
        &self.config
    }

    /// Its pose normalization.
    pub fn normalization(&self) -> &PoseNormalization {
        &self.normalization
    }

    /// The tensors' dtype.
    pub fn dtype(&self) -> DType {
        self.dtype
    }

    /// The device.
    pub fn device(&self) -> &Device {
        &self.device
    }

    /// The Fourier matrix B as a constant: it is stored with the weights but not trained, so
    /// no gradient flows into it (the backward skips the features' gradient entirely).
    fn fixed_b(&self) -> Tensor {
        self.fourier_b.detach()
    }

    /// Shape codes `(n_objects, shape_dim)` of grouped objects.
    pub fn shape_codes(&self, shapes: &ShapeInput) -> Result<Tensor> {
        self.shape.forward(shapes)
    }

    /// T and dT/dp at both ends for a batch, given the shape codes of its objects.
    pub fn forward(&self, batch: &PairBatch, codes: &Tensor) -> Result<FieldOutput> {
        let n = batch.starts.dim(0)?;
        let poses = Tensor::cat(&[&batch.starts, &batch.goals], 0)?;
        let (features, angles) = self.pose_features(&poses)?;
        let z = features.matmul(&self.fixed_b().t()?)?.affine(std::f64::consts::TAU, 0.0)?;
        let (sin_z, cos_z) = (z.sin()?, z.cos()?);
        let fourier = Tensor::cat(&[&sin_z, &cos_z], 1)?;
        let (embedding, enc_cache) = self.encoder.forward_cached(&fourier)?;
        let e_s = embedding.narrow(0, 0, n)?;
        let e_g = embedding.narrow(0, n, n)?;
        let hi = e_s.maximum(&e_g)?;
        let lo = e_s.minimum(&e_g)?;
        let code = codes.index_select(&batch.object_index, 0)?;
        let (y, gen_cache) = self.generator.forward_cached(&Tensor::cat(&[&hi, &lo, &code], 1)?)?;
        let tau = candle_nn::ops::sigmoid(&y.affine(TAU_SLOPE, 0.0)?)?;

        // dy/dp by the hand-written reverse pass.
        let grad_y = Tensor::ones((n, 1), self.dtype, &self.device)?;
        let dy_dp =
            self.reverse(&grad_y, &gen_cache, &enc_cache, (&e_s, &e_g), (&sin_z, &cos_z), &angles)?;
        self.time_and_gradients(batch, &tau, &dy_dp.narrow(0, 0, n)?, &dy_dp.narrow(0, n, n)?)
    }

    /// T, dT/dp at both ends and the Laplacians of tau at both ends, by forward-mode second
    /// order propagation through the whole network (P-NTFields). The gradients agree with
    /// [`TimeFieldNet::forward`]'s; the cost is about seven forward passes.
    pub fn forward_laplacian(
        &self,
        batch: &PairBatch,
        codes: &Tensor,
        metric: &PoseMetric,
    ) -> Result<(FieldOutput, TauLaplacians)> {
        let n = batch.starts.dim(0)?;
        let poses = Tensor::cat(&[&batch.starts, &batch.goals], 0)?;
        let fourier = self.fourier_jet(&poses, metric.rot_weight)?;
        let e = self.encoder.forward_jet(&fourier)?;
        let w = self.config.encoder_width;
        let half = |t: &Tensor, dim: usize, part: usize| t.narrow(dim, part * n, n);
        let (e_s, e_g) = (half(&e.value, 0, 0)?, half(&e.value, 0, 1)?);
        let (j_s, j_g) = (half(&e.jac, 1, 0)?, half(&e.jac, 1, 1)?);
        let (l_s, l_g) = (half(&e.lap, 1, 0)?, half(&e.lap, 1, 1)?);
        // hi = max(e_s, e_g), lo = min: each coordinate's derivatives come from the pose that
        // supplied it (the kink has measure zero).
        let m = e_s.ge(&e_g)?.to_dtype(self.dtype)?;
        let not_m = m.affine(-1.0, 1.0)?;
        let code = codes.index_select(&batch.object_index, 0)?;
        let zeros_j = Tensor::zeros((POSE_DIM, n, code.dim(1)?), self.dtype, &self.device)?;
        let zeros_l = Tensor::zeros((1, n, code.dim(1)?), self.dtype, &self.device)?;
        let routed = |t: &Tensor, to_hi: &Tensor, to_lo: &Tensor, zeros: &Tensor| {
            Tensor::cat(&[&t.broadcast_mul(to_hi)?, &t.broadcast_mul(to_lo)?, zeros], 2)
        };
        let input = Jet {
            value: Tensor::cat(&[&e_s.maximum(&e_g)?, &e_s.minimum(&e_g)?, &code], 1)?,
            jac: Tensor::cat(
                &[&routed(&j_s, &m, &not_m, &zeros_j)?, &routed(&j_g, &not_m, &m, &zeros_j)?],
                0,
            )?,
            lap: Tensor::cat(
                &[&routed(&l_s, &m, &not_m, &zeros_l)?, &routed(&l_g, &not_m, &m, &zeros_l)?],
                0,
            )?,
            k: POSE_DIM,
        };
        debug_assert_eq!(input.jac.dims3()?, (2 * POSE_DIM, n, 2 * w + code.dim(1)?));
        let y = self.generator.forward_jet(&input)?;
        let tau = candle_nn::ops::sigmoid(&y.value.affine(TAU_SLOPE, 0.0)?)?;
        let one_minus = tau.affine(-1.0, 1.0)?;
        let d1 = (&one_minus * &tau)?.affine(TAU_SLOPE, 0.0)?;
        let d2 = (&d1 * tau.affine(-2.0, 1.0)?)?.affine(TAU_SLOPE, 0.0)?;
        let sq = y.jac.sqr()?.reshape((2, POSE_DIM, n, 1))?.sum(1)?;
        let lap = (sq.broadcast_mul(&d2)? + y.lap.broadcast_mul(&d1)?)?;
        // Back from directions v_i = e_i / w_i to plain partial derivatives dy/dp_i.
        let unscale = self.direction_lengths(metric.rot_weight)?;
        let dy = |group: usize| -> Result<Tensor> {
            y.jac.narrow(0, group * POSE_DIM, POSE_DIM)?.squeeze(2)?.t()?.broadcast_mul(&unscale)
        };
        let out = self.time_and_gradients(batch, &tau, &dy(0)?, &dy(1)?)?;
        let laps = TauLaplacians { start: lap.get(0)?, goal: lap.get(1)? };
        Ok((out, laps))
    }

    /// `(1, 6)`: the metric lengths `w_i` of the coordinate axes (1 for positions, the rotation
    /// weight for angles); the direction `e_i / w_i` has unit length.
    fn direction_lengths(&self, rot_weight: f64) -> Result<Tensor> {
        let w = rot_weight;
        Tensor::from_vec(vec![1.0, 1.0, 1.0, w, w, w], (1, POSE_DIM), &self.device)?
            .to_dtype(self.dtype)
    }

    /// The Fourier features of poses `(rows, 6)` as a jet along the six metric-orthonormal
    /// directions of each pose.
    fn fourier_jet(&self, poses: &Tensor, rot_weight: f64) -> Result<Jet> {
        let (features, angles) = self.pose_features(poses)?;
        let tau2 = std::f64::consts::TAU;
        let z = features.matmul(&self.fixed_b().t()?)?.affine(tau2, 0.0)?;
        let norm = &self.normalization;
        let a = norm.angle_scale;
        let b = &self.fixed_b();
        // Position directions: dz/dx_i = 2 pi B[:, i] / scale, the same for every row.
        let rows = poses.dim(0)?;
        let j_pos = b
            .narrow(1, 0, 3)?
            .t()?
            .affine(tau2 / norm.scale, 0.0)?
            .unsqueeze(1)?
            .broadcast_as((3, rows, self.config.fourier_rows))?;
        // Angle direction j (length w): dz = 2 pi a / w (cos a_j B[:, 3 + j] - sin a_j B[:, 6 + j]).
        let (sin_a, cos_a) = (angles.sin()?, angles.cos()?);
        let b_sin = b.narrow(1, 3, 3)?.t()?.unsqueeze(1)?;
        let b_cos = b.narrow(1, 6, 3)?.t()?.unsqueeze(1)?;
        let j_ang = (cos_a.t()?.unsqueeze(2)?.broadcast_mul(&b_sin)?
            - sin_a.t()?.unsqueeze(2)?.broadcast_mul(&b_cos)?)?
        .affine(tau2 * a / rot_weight, 0.0)?;
        let j_z = Tensor::cat(&[&j_pos, &j_ang], 0)?;
        // Second derivatives: positions none; angles -(2 pi a / w^2)(sin a_j B_sin + cos a_j B_cos).
        let l_z = (sin_a.matmul(&b.narrow(1, 3, 3)?.t()?)?
            + cos_a.matmul(&b.narrow(1, 6, 3)?.t()?)?)?
        .affine(-tau2 * a / (rot_weight * rot_weight), 0.0)?;
        let (sin_z, cos_z) = (z.sin()?, z.cos()?);
        let sq = j_z.sqr()?.sum_keepdim(0)?;
        let lap_sin =
            ((sq.broadcast_mul(&sin_z)?.neg()?) + l_z.broadcast_mul(&cos_z)?.unsqueeze(0)?)?;
        let lap_cos =
            ((sq.broadcast_mul(&cos_z)?.neg()?) - l_z.broadcast_mul(&sin_z)?.unsqueeze(0)?)?;
        Ok(Jet {
            value: Tensor::cat(&[&sin_z, &cos_z], 1)?,
            jac: Tensor::cat(
                &[&j_z.broadcast_mul(&cos_z)?, &j_z.broadcast_mul(&sin_z)?.neg()?],
                2,
            )?,
            lap: Tensor::cat(&[&lap_sin, &lap_cos], 2)?,
            k: POSE_DIM,
        })
    }

    /// T = D / tau and its gradients from dy/dp at both ends `(batch, 6)`.
    fn time_and_gradients(
        &self,
        batch: &PairBatch,
        tau: &Tensor,
        dy_ds: &Tensor,
        dy_dg: &Tensor,
    ) -> Result<FieldOutput> {
        let time = batch.distance.div(tau)?;
        // T = D / tau: dT/dp = dD/dp / tau - D / tau^2 * tau' * dy/dp, tau' = 0.1 tau (1 - tau).
        let dtau_dy = (tau.affine(-1.0, 1.0)? * tau)?.affine(TAU_SLOPE, 0.0)?;
        let coef = (batch.distance.div(&tau.sqr()?)? * dtau_dy)?;
        let grad_start =
            (batch.distance_grad_start.broadcast_div(tau)? - dy_ds.broadcast_mul(&coef)?)?;
        let grad_goal =
            (batch.distance_grad_goal.broadcast_div(tau)? - dy_dg.broadcast_mul(&coef)?)?;
        Ok(FieldOutput { time, tau: tau.clone(), grad_start, grad_goal })
    }

    /// Features `(rows, 9)` of poses `(rows, 6)`, and the angles `(rows, 3)` for the reverse pass.
    fn pose_features(&self, poses: &Tensor) -> Result<(Tensor, Tensor)> {
        let norm = &self.normalization;
        let center =
            Tensor::from_vec(norm.center.to_vec(), (1, 3), &self.device)?.to_dtype(self.dtype)?;
        let position =
            poses.narrow(1, 0, 3)?.broadcast_sub(&center)?.affine(1.0 / norm.scale, 0.0)?;
        let angles = poses.narrow(1, 3, 3)?;
        let a = norm.angle_scale;
        let features = Tensor::cat(
            &[&position, &angles.sin()?.affine(a, 0.0)?, &angles.cos()?.affine(a, 0.0)?],
            1,
        )?;
        Ok((features, angles))
    }

    /// The gradient of y with respect to both poses, `(2 batch, 6)` (starts, then goals).
    fn reverse(
        &self,
        grad_y: &Tensor,
        gen_cache: &MlpCache,
        enc_cache: &MlpCache,
        (e_s, e_g): (&Tensor, &Tensor),
        (sin_z, cos_z): (&Tensor, &Tensor),
        angles: &Tensor,
    ) -> Result<Tensor> {
        let width = self.config.encoder_width;
        let g_in = self.generator.input_gradient(gen_cache, grad_y)?;
        let g_hi = g_in.narrow(1, 0, width)?;
        let g_lo = g_in.narrow(1, width, width)?;
        // max/min route each coordinate's gradient to the pose that supplied it.
        let start_is_hi = e_s.ge(e_g)?.to_dtype(self.dtype)?;
        let start_is_lo = start_is_hi.affine(-1.0, 1.0)?;
        let g_es = ((&g_hi * &start_is_hi)? + (&g_lo * &start_is_lo)?)?;
        let g_eg = ((&g_hi * &start_is_lo)? + (&g_lo * &start_is_hi)?)?;
        let g_embedding = Tensor::cat(&[&g_es, &g_eg], 0)?;
        let g_fourier = self.encoder.input_gradient(enc_cache, &g_embedding)?;
        let rows = self.config.fourier_rows;
        let g_sin = g_fourier.narrow(1, 0, rows)?;
        let g_cos = g_fourier.narrow(1, rows, rows)?;
        let g_z = ((g_sin * cos_z)? - (g_cos * sin_z)?)?;
        let g_features = g_z.matmul(&self.fixed_b())?.affine(std::f64::consts::TAU, 0.0)?;
        let norm = &self.normalization;
        let g_position = g_features.narrow(1, 0, 3)?.affine(1.0 / norm.scale, 0.0)?;
        let g_sin_a = g_features.narrow(1, 3, 3)?;
        let g_cos_a = g_features.narrow(1, 6, 3)?;
        let g_angles = ((g_sin_a * angles.cos()?)? - (g_cos_a * angles.sin()?)?)?
            .affine(norm.angle_scale, 0.0)?;
        Tensor::cat(&[&g_position, &g_angles], 1)
    }
}

/// Sets every variable from `config.seed`: B ~ N(0, fourier_scale^2); each layer's weight and
/// bias uniform in +-1/sqrt(fan_in) (candle's own initializer draws from an unseeded RNG).
fn seeded_init(varmap: &VarMap, config: &ModelConfig) -> Result<()> {
    use rand::Rng;
    let vars = varmap.data().lock().expect("the var map's lock is not poisoned");
    let mut names: Vec<&String> = vars.keys().collect();
    names.sort();
    let mut rng = ChaCha8Rng::seed_from_u64(config.seed);
    for name in names {
        let var = &vars[name];
        let dims = var.dims().to_vec();
        let n: usize = dims.iter().product();
        let values: Vec<f64> = if name == FOURIER_B {
            gaussian(n, config.fourier_scale, config.seed)
        } else {
            let fan_in = if let Some(layer) = name.strip_suffix(".bias") {
                vars[&format!("{layer}.weight")].dims()[1]
            } else {
                dims[dims.len() - 1]
            };
            let bound = 1.0 / (fan_in as f64).sqrt();
            (0..n).map(|_| rng.random_range(-bound..bound)).collect()
        };
        let tensor =
            Tensor::from_vec(values, dims.as_slice(), var.device())?.to_dtype(var.dtype())?;
        var.set(&tensor)?;
    }
    Ok(())
}

/// `n` seeded normal samples of standard deviation `std` (Box-Muller).
fn gaussian(n: usize, std: f64, seed: u64) -> Vec<f64> {
    use rand::Rng;
    let mut rng = ChaCha8Rng::seed_from_u64(seed ^ 0xf0f0_5eed);
    (0..n)
        .map(|_| {
            let u1: f64 = rng.random::<f64>().max(f64::MIN_POSITIVE);
            let u2: f64 = rng.random();
            std * (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
        })
        .collect()
}

#[cfg(test)]
mod tests;
