//! `pomnetf-plan`: object paths and arm motions from a time field.
//!
//! It will hold the bidirectional gradient flow of Eq. 13, OManip (Alg. 1) with decouple and
//! regrasp, RMP smoothing, the one plan validator every planner shares, and the `Planner` trait.
//! It is generic over `pomnetf_geometry::TimeField`, so candle never enters its build graph
//! (SPEC.md §6).
//! This crate is empty until the planning issue lands.
