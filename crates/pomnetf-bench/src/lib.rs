//! `pomnetf-bench`: the experiments behind the paper's tables.
//!
//! - [`cases::random_queries`]: seeded planning queries (start and goal stable rests on the
//!   scene's supports, separated), the same for every planner.
//! - [`fixture::trained_field`]: a field trained once into a folder and reused while its inputs
//!   are unchanged (datasets and checkpoints are cached artefacts).
//!
//! - [`profile::Profile`]: the reproduction profiles of `data/profiles/` (`quick`, `smoke`,
//!   `paper`).
//! - [`reproduce::run`]: the pipeline behind Tables I and II (reachability, grasps, cases,
//!   fields, every method on the same cases and the same validator) to one JSON record, which
//!   the `pomnetf-bench` program writes and `cargo xtask reproduce-table1` renders
//!   (SPEC.md §8).
//! - [`replay::replay`]: one case of a run planned again exactly as the table planned it (the
//!   table and the replay share the per-case setup of [`replay`]), beside the run's record and
//!   plan of it.
//! - [`check_plans::check_dir`]: a run's stored plans through the independent oracle
//!   (`pomnetf_oracle`), with our Panda and the real one's meshes.
//! - [`hotpaths::measure`]: the hot paths timed as ratios to a calibration loop in the same
//!   run, which `cargo xtask bench-check` compares with the committed baseline.
//!
//! It is the one crate that plugs the neural field into the planners.
#![warn(missing_docs)]

pub mod baselines;
pub mod cases;
pub mod check_plans;
pub mod fixture;
pub mod hotpaths;
pub mod profile;
pub mod progress;
pub mod replay;
pub mod reproduce;
