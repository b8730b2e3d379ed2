//! `pomnetf-field`: the neural time field T(p_s, p_g) of POM-NeTF (Eq. 10) in candle.
//!
//! - [`model::TimeFieldNet`]: the network; its `forward` gives T and both input gradients as
//!   differentiable tensors.
//! - [`loss`]: Eq. 12 (isotropic speed loss) and the Dirichlet energy of Eq. 14.
//! - [`convert`]: the one place where f64 geometry becomes tensors.
//! - [`config::ModelConfig`]: the architecture, from TOML.
//!
//! - [`train::train`]: AdamW training with the progressive schedule, rollback guard,
//!   validation, atomic checkpoints ([`checkpoint`]) and resume.
//!
//! Still to come with the field issue: the P-NTFields Laplacian and the allocation-free
//! evaluator implementing `pomnetf_geometry::TimeField`.
#![warn(missing_docs)]

pub mod checkpoint;
pub mod config;
pub mod convert;
pub mod error;
pub mod eval;
pub mod loss;
pub mod mlp;
pub mod model;
pub mod pointnet;
pub mod train;

pub use error::{Error, Result};
