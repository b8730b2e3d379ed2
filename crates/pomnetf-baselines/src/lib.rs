//! `pomnetf-baselines`: the sampling-based planners of Table I.
//!
//! It will hold RRT-Connect over object poses in SE(3) and a JIST-like planner (a task-space
//! navigation function guiding a Jacobian-steered tree in joint space), each implementing the
//! planning crate's `Planner` trait (SPEC.md §7).
//! This crate is empty until the baselines issue lands.
