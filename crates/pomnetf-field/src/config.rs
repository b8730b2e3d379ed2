//! The model's configuration, read from TOML (`[model]` of a training config).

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
