//! The configurations of a field, read from TOML: the architecture ([`ModelConfig`], the
//! `[model]` table of a training config) and the training settings ([`TrainConfig`], `[train]`,
//! with the loss [`Variant`]). Both are re-exported where they are used ([`crate::train`]).

use pomnetf_geometry::check::{self, Rule, SettingError};
use serde::{Deserialize, Serialize};

/// Architecture of the time field (Eq. 10). Every field has a default chosen for 2 CPU cores
/// (SPEC.md §5: the feature scale matters first, then steps per second).
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields, default)]
pub struct ModelConfig {
    /// Rows of the random Fourier matrix B. Default: 64.
    pub fourier_rows: usize,
    /// Standard deviation of B's entries (features are [sin, cos] of 2 pi B u). Default: 0.15.
    pub fourier_scale: f64,
    /// Width of the pose encoder f. Default: 64.
    pub encoder_width: usize,
    /// Residual blocks of the pose encoder. Default: 1.
    pub encoder_blocks: usize,
    /// Width of the generator g. Default: 128.
    pub generator_width: usize,
    /// Residual blocks of the generator. Default: 2.
    pub generator_blocks: usize,
    /// Size of the shape code k(o). Default: 32.
    pub shape_dim: usize,
    /// Sharpness beta of Softplus(beta) = log(1 + exp(beta x)) / beta. Default: 10.
    pub softplus_beta: f64,
    /// Meters per radian in the pose metric D (and in the speed's norm). Default: 0.1.
    pub rot_weight: f64,
    /// Multiplier of the sin/cos angle features relative to the normalized positions, so that
    /// one metric unit of rotation moves the features as much as one of translation. Default: 1.
    pub angle_feature_scale: f64,
    /// Seed of B and of the initial weights. Default: 0.
    pub seed: u64,
}

impl ModelConfig {
    /// Refuses an architecture that cannot be built or trained: every size at least 1, the
    /// Softplus sharpness, the metric's meters per radian and the angle features' scale
    /// positive, the Fourier scale at least 0.
    pub fn check(&self) -> Result<(), SettingError> {
        check::at_least("fourier_rows", self.fourier_rows, 1)?;
        check::non_negative("fourier_scale", self.fourier_scale)?;
        check::at_least("encoder_width", self.encoder_width, 1)?;
        check::at_least("generator_width", self.generator_width, 1)?;
        check::at_least("shape_dim", self.shape_dim, 1)?;
        check::positive("softplus_beta", self.softplus_beta)?;
        check::positive("rot_weight", self.rot_weight)?;
        check::positive("angle_feature_scale", self.angle_feature_scale)
    }
}

impl Default for ModelConfig {
    fn default() -> ModelConfig {
        ModelConfig {
            fourier_rows: 64,
            fourier_scale: 0.15,
            encoder_width: 64,
            encoder_blocks: 1,
            generator_width: 128,
            generator_blocks: 2,
            shape_dim: 32,
            softplus_beta: 10.0,
            rot_weight: 0.1,
            angle_feature_scale: 1.0,
            seed: 0,
        }
    }
}

/// The loss a field is trained with.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Variant {
    /// Eq. 12 plus `dirichlet_eps` times the Dirichlet energy (Eq. 14), progressive schedule.
    PomNetf,
    /// Eq. 12 alone (NTFields).
    Ntfields,
    /// Eq. 12 on the viscous speed (the Laplacian of tau, weight `viscosity`), progressive
    /// schedule (P-NTFields).
    PNtfields,
}

impl Variant {
    /// Whether the progressive speed schedule applies (POM-NeTF and P-NTFields).
    pub fn is_progressive(self) -> bool {
        matches!(self, Variant::PomNetf | Variant::PNtfields)
    }
}

/// Training settings, from the `[train]` table of a config; every default is documented.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields, default)]
pub struct TrainConfig {
    /// The loss. Default: pom-netf.
    pub variant: Variant,
    /// The architecture.
    pub model: ModelConfig,
    /// Optimizer steps. Default: 4000.
    pub steps: usize,
    /// Wall-clock budget in seconds; training stops at whichever of `steps` and this comes
    /// first. Default: 290 (so that data, training and validation of the quick default fit in 5 minutes).
    pub max_seconds: f64,
    /// Pairs per step. Default: 1000.
    pub batch_size: usize,
    /// Initial learning rate. Default: 1e-3.
    pub lr: f64,
    /// Learning rate at the end of the run (cosine decay over the run's share, see
    /// [`run_share`](crate::train::run_share)). Default: 1e-4.
    pub lr_final: f64,
    /// AdamW weight decay. Default: 0.0.
    pub weight_decay: f64,
    /// Weight eps of the Dirichlet energy (pom-netf only). Default: 1e-3.
    pub dirichlet_eps: f64,
    /// Weight gamma of the Laplacian of tau in the viscous speed (p-ntfields only), in the
    /// metric's units (m^2). Default: 1e-3 (P-NTFields).
    pub viscosity: f64,
    /// Progressive schedule: the target is `alpha S* + (1 - alpha) s_const`, alpha rising
    /// linearly from `alpha_start` to 1 over the first `alpha_ramp` share of the run (of its
    /// steps or its seconds, whichever is further along: [`run_share`](crate::train::run_share)).
    /// Default: 0.5 (ntfields ignores it and uses 1).
    pub alpha_start: f64,
    /// Share of the run over which alpha rises. Default: 0.5.
    pub alpha_ramp: f64,
    /// Share of the tuples held out for validation. Default: 0.05.
    pub validation_fraction: f64,
    /// Steps between checkpoints (and validations). Default: 500.
    pub checkpoint_every: usize,
    /// Rollback guard: once alpha has reached 1, the mean loss over `guard_window` steps may
    /// grow at most by this factor over the previous window, or the previous state is restored
    /// and the learning rate halved (down to 1/8 of the schedule's). Non-finite losses always
    /// roll back. Default: 1.2 (P-NTFields).
    pub rollback_factor: f64,
    /// Steps per rollback window. Default: 100.
    pub guard_window: usize,
    /// Seed of batching and validation split. Default: 0.
    pub seed: u64,
}

impl TrainConfig {
    /// Refuses settings a run cannot use: the architecture's own ([`ModelConfig::check`]), no
    /// pairs per step, a learning rate that is not positive, a validation share outside
    /// [0, 1), no steps between checkpoints or per rollback window.
    pub fn check(&self) -> Result<(), SettingError> {
        self.model.check().map_err(|e| e.within("model"))?;
        check::at_least("batch_size", self.batch_size, 1)?;
        check::positive("lr", self.lr)?;
        if !(0.0..1.0).contains(&self.validation_fraction) {
            let rule = Rule::Other("must lie in [0, 1)");
            return Err(SettingError::new("validation_fraction", self.validation_fraction, rule));
        }
        check::at_least("checkpoint_every", self.checkpoint_every, 1)?;
        check::at_least("guard_window", self.guard_window, 1)
    }
}

impl Default for TrainConfig {
    fn default() -> TrainConfig {
        TrainConfig {
            variant: Variant::PomNetf,
            model: ModelConfig::default(),
            steps: 4000,
            max_seconds: 290.0,
            batch_size: 1000,
            lr: 1e-3,
            lr_final: 1e-4,
            weight_decay: 0.0,
            dirichlet_eps: 1e-3,
            viscosity: 1e-3,
            alpha_start: 0.5,
            alpha_ramp: 0.5,
            validation_fraction: 0.05,
            checkpoint_every: 500,
            rollback_factor: 1.2,
            guard_window: 100,
            seed: 0,
        }
    }
}
