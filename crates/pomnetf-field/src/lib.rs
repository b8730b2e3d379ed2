//! `pomnetf-field`: the neural time field T(p_s, p_g) of Eq. 10.
//!
//! It will hold the candle model (random Fourier features, pose encoder, symmetric max/min
//! operator, PointNet++ shape encoder, ResNet-style generator), the three losses (POM-NeTF's
//! isotropic speed loss with Dirichlet energy, NTFields, P-NTFields with viscosity), the trainer
//! with atomic checkpoints, and an allocation-free f32 evaluator implementing
//! `pomnetf_geometry::TimeField` (SPEC.md §5).
//! This crate is empty until the field issue lands.
