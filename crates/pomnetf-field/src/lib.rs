//! `pomnetf-field`: the neural time field T(p_s, p_g) of POM-NeTF (Eq. 10) in candle.
//!
//! - [`model::TimeFieldNet`]: the network; its `forward` gives T and both input gradients as
//!   differentiable tensors, `forward_laplacian` also the Laplacians of tau (forward mode).
//! - [`loss`]: Eq. 12 (isotropic speed loss), the Dirichlet energy of Eq. 14, and the
//!   P-NTFields viscous loss.
//! - [`convert`]: the one place where f64 geometry becomes tensors.
//! - [`config::ModelConfig`]: the architecture, from TOML.
//!
//! - [`train::train`]: AdamW training with the progressive schedule, rollback guard,
//!   validation, atomic checkpoints ([`checkpoint`]) and resume.
//! - [`eval::FieldEvaluator`]: the allocation-free f32 evaluator of T and both gradients, bound
//!   to an object as an `ObjectField` that implements `pomnetf_geometry::TimeField`.
//!
//! Cargo feature `mimalloc`: [`alloc::retain_freed_memory`] for programs (and benches) that use
//! mimalloc as their global allocator.
//!
//! # Layout
//!
//! The files build on each other bottom-up; a file uses only the ones above it:
//!
//! 1. [`config`]: the architecture and training settings (serde structs with their checks);
//!    [`error`].
//! 2. `fused` (private): the hand-written elementwise kernels; [`mlp`]: the MLPs and their
//!    reverse passes; [`pointnet`]: the shape encoder; [`convert`]: geometry into tensors.
//! 3. [`model`]: the network T(p_s, p_g); [`loss`]: the losses on its output.
//! 4. [`checkpoint`]: a trained network on disk.
//! 5. [`train`]: the training loop (writes checkpoints); [`eval`]: the f32 evaluator (reads
//!    them).
#![warn(missing_docs)]

#[cfg(feature = "mimalloc")]
pub mod alloc;
pub mod checkpoint;
pub mod config;
pub mod convert;
pub mod error;
pub mod eval;
mod fused;
pub mod loss;
pub mod mlp;
pub mod model;
pub mod pointnet;
pub mod train;

pub use error::{Error, Result};
