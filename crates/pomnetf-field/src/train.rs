//! Training: AdamW over a dataset of (object, start, goal, S*) tuples, with the progressive
//! speed schedule, the rollback guard, validation, atomic checkpoints and resume.

use std::path::Path;
use std::time::Instant;

use candle_core::{DType, Device, Tensor, Var};
use candle_nn::{AdamW, Optimizer, ParamsAdamW, VarMap};
use pomnetf_geometry::dataset::Dataset;
use pomnetf_geometry::progress::Progress;
use pomnetf_geometry::{PoseMetric, Scene};
use rand::seq::SliceRandom;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::Serialize;

use crate::checkpoint::{self, CheckpointMeta};
pub use crate::config::{TrainConfig, Variant};
use crate::convert::{PairBatch, SpeedTargets};
use crate::error::{CheckpointErrorKind, Error, Result, TrainingErrorKind};
use crate::loss;
use crate::model::{FOURIER_B, PoseNormalization, TimeFieldNet};
use crate::pointnet::ShapeInput;

/// The rollback guard halves the learning rate at most down to this share of the schedule's.
const MIN_LR_SCALE: f64 = 0.125;

/// The training loss of `cfg.variant` on one batch, a scalar.
pub fn variant_loss(
    net: &TimeFieldNet,
    cfg: &TrainConfig,
    batch: &PairBatch,
    codes: &Tensor,
    targets: &SpeedTargets,
    metric: &PoseMetric,
) -> Result<Tensor> {
    let loss = match cfg.variant {
        Variant::PomNetf => {
            loss::pom_netf(&net.forward(batch, codes)?, targets, metric, cfg.dirichlet_eps)?
        }
        Variant::Ntfields => loss::isotropic(&net.forward(batch, codes)?, targets, metric)?,
        Variant::PNtfields => {
            let (out, laps) = net.forward_laplacian(batch, codes, metric)?;
            loss::viscous(&out, &laps, targets, metric, cfg.viscosity)?
        }
    };
    Ok(loss)
}

/// Speed errors of a field on held-out tuples.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Validation {
    /// Mean of Eq. 12 (targets without the progressive schedule).
    pub loss: f64,
    /// Median of |S - S*| / S* over both ends.
    pub median_speed_error: f64,
    /// Share of ends with |S - S*| / S* under 0.2.
    pub share_under_20_percent: f64,
}

/// One row of the loss log.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct LogRow {
    /// Step.
    pub step: usize,
    /// Training seconds so far.
    pub seconds: f64,
    /// Training loss of the step.
    pub loss: f64,
    /// Learning rate.
    pub lr: f64,
    /// Progressive-schedule alpha.
    pub alpha: f64,
}

/// What a training run did.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TrainReport {
    /// Steps done in total (including those of a resumed checkpoint).
    pub steps: usize,
    /// Training seconds in total.
    pub seconds: f64,
    /// Steps per second in this run.
    pub steps_per_second: f64,
    /// Tuples skipped for non-finite values.
    pub skipped_tuples: usize,
    /// Times the rollback guard restored an earlier state.
    pub rollbacks: usize,
    /// Validation at the end.
    pub validation: Validation,
    /// The loss log (every 10 steps).
    pub log: Vec<LogRow>,
}

/// Trains a field on `data` (generated for `scene`) into the checkpoint folder `out_dir`.
/// With `resume`, continues from the checkpoint there, which must have the same architecture
/// and variant. Each step advances `progress` by one (of `cfg.steps`); every 10 steps it notes
/// the loss.
pub fn train(
    scene: &Scene,
    data: &Dataset,
    cfg: &TrainConfig,
    out_dir: &Path,
    resume: bool,
    progress: &dyn Progress,
) -> Result<TrainReport> {
    cfg.check().map_err(|e| e.within("train"))?;
    if data.is_empty() {
        return Err(Error::Training(TrainingErrorKind::EmptyDataset));
    }
    if data.header.scene_digest != scene.digest() {
        return Err(Error::Training(TrainingErrorKind::OtherScene {
            data_scene: data.header.scene.clone(),
            data_digest: data.header.scene_digest.clone(),
            scene: scene.name.clone(),
            digest: scene.digest(),
        }));
    }
    let device = Device::Cpu;
    let dtype = DType::F32;
    let metric = PoseMetric { rot_weight: cfg.model.rot_weight };
    let normalization =
        PoseNormalization::from_workspace(&scene.workspace, cfg.model.angle_feature_scale);

    let usable: Vec<usize> = (0..data.len()).filter(|&i| finite_tuple(data, i)).collect();
    let skipped = data.len() - usable.len();
    if usable.len() < 2 {
        return Err(Error::Training(TrainingErrorKind::NoUsableTuples { skipped }));
    }
    let mut rng = ChaCha8Rng::seed_from_u64(cfg.seed);
    let mut shuffled = usable;
    shuffled.shuffle(&mut rng);
    let n_val = ((shuffled.len() as f64 * cfg.validation_fraction).round() as usize)
        .clamp(1, shuffled.len() - 1);
    let (val_idx, train_idx) = shuffled.split_at(n_val);

    let (net, varmap, start_step, seconds_before, mut log) =
        if resume && out_dir.join(checkpoint::META_FILE).exists() {
            let loaded = checkpoint::load(out_dir, dtype, &device)?;
            let meta = &loaded.meta;
            if meta.variant != cfg.variant || meta.model != cfg.model {
                return Err(Error::Checkpoint {
                    path: out_dir.join(checkpoint::META_FILE),
                    kind: CheckpointErrorKind::OtherTraining {
                        found_variant: meta.variant,
                        found_model: Box::new(meta.model.clone()),
                        variant: cfg.variant,
                        model: Box::new(cfg.model.clone()),
                    },
                });
            }
            if meta.scene_digest != scene.digest() {
                return Err(Error::Checkpoint {
                    path: out_dir.join(checkpoint::META_FILE),
                    kind: CheckpointErrorKind::OtherScene {
                        found: meta.scene.clone(),
                        scene: scene.name.clone(),
                    },
                });
            }
            let log = read_log(&out_dir.join("loss.csv"));
            (loaded.net, loaded.varmap, meta.step, meta.train_seconds, log)
        } else {
            let varmap = VarMap::new();
            let net = TimeFieldNet::new(&cfg.model, normalization, &varmap, dtype, &device)?;
            (net, varmap, 0, 0.0, Vec::new())
        };
    let params: Vec<Var> = {
        let vars = varmap.data().lock().expect("the var map's lock is not poisoned");
        let mut named: Vec<(&String, &Var)> =
            vars.iter().filter(|(k, _)| k.as_str() != FOURIER_B).collect();
        named.sort_by(|a, b| a.0.cmp(b.0));
        named.into_iter().map(|(_, v)| v.clone()).collect()
    };
    let mut opt = AdamW::new(
        params.clone(),
        ParamsAdamW { lr: cfg.lr, weight_decay: cfg.weight_decay, ..ParamsAdamW::default() },
    )?;
    let shapes = ShapeInput::new(&data.clouds, dtype, &device)?;
    let s_const = data.header.s_const;
    let floor = 0.5 * data.header.s_const * data.header.d_min / data.header.d_max;

    progress.start("train", cfg.steps as u64);
    progress.advance(start_step as u64);
    let started = Instant::now();
    let mut lr_scale = 1.0;
    let mut snapshot = snapshot_of(&params)?;
    let (mut window_sum, mut window_n, mut last_window) = (0.0, 0, f64::INFINITY);
    let mut rollbacks = 0;
    let mut batch_rng =
        ChaCha8Rng::seed_from_u64(cfg.seed ^ (start_step as u64).wrapping_mul(0x9E37_79B9));
    let mut step = start_step;
    let mut indices = vec![0usize; cfg.batch_size];
    while step < cfg.steps && seconds_before + started.elapsed().as_secs_f64() < cfg.max_seconds {
        let progress_share = run_share(
            step,
            seconds_before + started.elapsed().as_secs_f64(),
            cfg.steps,
            cfg.max_seconds,
        );
        let lr = lr_scale
            * (cfg.lr_final
                + 0.5
                    * (cfg.lr - cfg.lr_final)
                    * (1.0 + (std::f64::consts::PI * progress_share).cos()));
        opt.set_learning_rate(lr);
        let alpha = if cfg.variant.is_progressive() {
            let ramp = (progress_share / cfg.alpha_ramp.max(1e-9)).min(1.0);
            cfg.alpha_start + (1.0 - cfg.alpha_start) * ramp
        } else {
            1.0
        };
        for slot in indices.iter_mut() {
            *slot = train_idx[batch_rng.random_range(0..train_idx.len())];
        }
        let (batch, targets) = PairBatch::from_dataset(data, &indices, &metric, dtype, &device)?;
        let targets = progressive(&targets, alpha, s_const, floor)?;
        let codes = net.shape_codes(&shapes)?;
        let loss = variant_loss(&net, cfg, &batch, &codes, &targets, &metric)?;
        let value = loss.to_dtype(DType::F64)?.to_scalar::<f64>()?;
        if !value.is_finite() {
            restore(&params, &snapshot)?;
            lr_scale = (lr_scale * 0.5).max(MIN_LR_SCALE);
            rollbacks += 1;
            continue;
        }
        opt.backward_step(&loss)?;
        step += 1;
        progress.advance(1);
        window_sum += value;
        window_n += 1;
        if window_n == cfg.guard_window {
            let mean = window_sum / window_n as f64;
            // While alpha rises the targets sharpen and the loss rises with them by design:
            // the guard compares windows only once alpha is fixed.
            let ramping = alpha < 1.0;
            if !ramping && mean > cfg.rollback_factor * last_window {
                restore(&params, &snapshot)?;
                lr_scale = (lr_scale * 0.5).max(MIN_LR_SCALE);
                rollbacks += 1;
            } else {
                snapshot = snapshot_of(&params)?;
                last_window = if ramping { f64::INFINITY } else { mean };
            }
            (window_sum, window_n) = (0.0, 0);
        }
        let seconds = seconds_before + started.elapsed().as_secs_f64();
        if step % 10 == 0 {
            log.push(LogRow { step, seconds, loss: value, lr, alpha });
            progress.note(&format!(
                "loss {value:.4}, {:.1} steps/s",
                (step - start_step) as f64 / started.elapsed().as_secs_f64()
            ));
        }
        if step % cfg.checkpoint_every == 0 {
            save_all(out_dir, &varmap, &meta_of(cfg, &net, scene, data, step, seconds), &log)?;
        }
    }
    progress.finish();
    let seconds = seconds_before + started.elapsed().as_secs_f64();
    save_all(out_dir, &varmap, &meta_of(cfg, &net, scene, data, step, seconds), &log)?;
    let validation = validate(&net, &shapes, data, val_idx, &metric)?;
    let run_seconds = started.elapsed().as_secs_f64();
    Ok(TrainReport {
        steps: step,
        seconds,
        steps_per_second: (step - start_step) as f64 / run_seconds.max(1e-9),
        skipped_tuples: skipped,
        rollbacks,
        validation,
        log,
    })
}

fn finite_tuple(data: &Dataset, i: usize) -> bool {
    data.starts[i].is_finite()
        && data.goals[i].is_finite()
        && data.at_start[i].speed.is_finite()
        && data.at_goal[i].speed.is_finite()
        && data.at_start[i].speed > 0.0
        && data.at_goal[i].speed > 0.0
}

/// How far a run is through its budget, in [0, 1]: the larger of the steps' share and the
/// seconds' share, so that the schedules (learning rate, progressive alpha) run their course
/// whichever budget ends the run. A profile that caps a run by time with a large step count
/// (the quick profile: 100 000 steps, 290 s) would otherwise end with its schedules barely
/// begun.
pub fn run_share(step: usize, seconds: f64, steps: usize, max_seconds: f64) -> f64 {
    let by_steps = step as f64 / steps.max(1) as f64;
    let by_time =
        if max_seconds.is_finite() && max_seconds > 0.0 { seconds / max_seconds } else { 0.0 };
    by_steps.max(by_time).clamp(0.0, 1.0)
}

/// The progressive target `alpha S* + (1 - alpha) s_const`, at least `floor`.
fn progressive(
    targets: &SpeedTargets,
    alpha: f64,
    s_const: f64,
    floor: f64,
) -> Result<SpeedTargets> {
    let map = |t: &Tensor| -> candle_core::Result<Tensor> {
        t.affine(alpha, (1.0 - alpha) * s_const)?.clamp(floor, f64::MAX)
    };
    Ok(SpeedTargets { start: map(&targets.start)?, goal: map(&targets.goal)? })
}

fn snapshot_of(params: &[Var]) -> Result<Vec<Tensor>> {
    Ok(params.iter().map(|v| v.as_tensor().copy()).collect::<candle_core::Result<Vec<_>>>()?)
}

fn restore(params: &[Var], snapshot: &[Tensor]) -> Result<()> {
    for (v, t) in params.iter().zip(snapshot) {
        v.set(t)?;
    }
    Ok(())
}

fn meta_of(
    cfg: &TrainConfig,
    net: &TimeFieldNet,
    scene: &Scene,
    data: &Dataset,
    step: usize,
    seconds: f64,
) -> CheckpointMeta {
    let norm = net.normalization();
    CheckpointMeta {
        schema: 1,
        variant: cfg.variant,
        model: cfg.model.clone(),
        normalization_center: norm.center,
        normalization_scale: norm.scale,
        scene: scene.name.clone(),
        scene_digest: scene.digest(),
        objects: data.header.objects.iter().map(|o| o.name.clone()).collect(),
        step,
        train_seconds: seconds,
        train: cfg.clone(),
    }
}

fn save_all(dir: &Path, varmap: &VarMap, meta: &CheckpointMeta, log: &[LogRow]) -> Result<()> {
    checkpoint::save(dir, varmap, meta)?;
    let mut csv = String::from("step,seconds,loss,lr,alpha\n");
    for r in log {
        csv.push_str(&format!(
            "{},{:.3},{:.6},{:.6e},{:.4}\n",
            r.step, r.seconds, r.loss, r.lr, r.alpha
        ));
    }
    let path = dir.join("loss.csv");
    pomnetf_geometry::cache::write_atomic(&path, csv.as_bytes())
        .map_err(|source| Error::Io { path, source })
}

fn read_log(path: &Path) -> Vec<LogRow> {
    let Ok(text) = std::fs::read_to_string(path) else { return Vec::new() };
    text.lines()
        .skip(1)
        .filter_map(|line| {
            let c: Vec<f64> = line.split(',').filter_map(|v| v.parse().ok()).collect();
            (c.len() == 5).then(|| LogRow {
                step: c[0] as usize,
                seconds: c[1],
                loss: c[2],
                lr: c[3],
                alpha: c[4],
            })
        })
        .collect()
}

/// Speed errors on the tuples `indices` (targets without the progressive schedule).
pub fn validate(
    net: &TimeFieldNet,
    shapes: &ShapeInput,
    data: &Dataset,
    indices: &[usize],
    metric: &PoseMetric,
) -> Result<Validation> {
    let codes = net.shape_codes(shapes)?;
    let mut errors = Vec::with_capacity(2 * indices.len());
    let mut loss_sum = 0.0;
    for chunk in indices.chunks(1000) {
        let (batch, targets) =
            PairBatch::from_dataset(data, chunk, metric, net.dtype(), net.device())?;
        let out = net.forward(&batch, &codes)?;
        let l = loss::isotropic_per_pair(&out, &targets, metric)?
            .to_dtype(DType::F64)?
            .sum_all()?
            .to_scalar::<f64>()?;
        loss_sum += l;
        for (grad, target) in [(&out.grad_start, &targets.start), (&out.grad_goal, &targets.goal)] {
            let s =
                loss::speed(grad, metric)?.to_dtype(DType::F64)?.flatten_all()?.to_vec1::<f64>()?;
            let t = target.to_dtype(DType::F64)?.flatten_all()?.to_vec1::<f64>()?;
            errors.extend(s.iter().zip(&t).map(|(s, t)| (s - t).abs() / t));
        }
    }
    errors.sort_by(f64::total_cmp);
    let median = errors.get(errors.len() / 2).copied().unwrap_or(f64::NAN);
    let under = errors.iter().filter(|e| **e < 0.2).count() as f64 / errors.len().max(1) as f64;
    Ok(Validation {
        loss: loss_sum / indices.len().max(1) as f64,
        median_speed_error: median,
        share_under_20_percent: under,
    })
}

#[cfg(test)]
mod tests;
