//! `pomnetf-bench`: the composition layer of the workspace, and the experiments behind the
//! paper's tables.
//!
//! The layer is this crate: the one place that plugs the neural field into the planners, so
//! the `pomnetf` program, the `pomnetf-bench` program, `cargo xtask` (through the records it
//! writes) and the examples are thin adapters over it. What it composes, once each:
//! - [`Method`]: the one list of methods (Table I's rows and the single-grasp JIST), their
//!   names in profiles, records and on command lines (`clap::ValueEnum`).
//! - [`planners::planner`]: the one planner factory (field methods on a checkpoint bound to an
//!   object, RRT-Connect, JIST, the single-grasp JIST), with default settings or a file of
//!   them; [`planners::FieldCheckpoint`] opens a checkpoint after the one check that it fits
//!   the scene and the method ([`planners::check_checkpoint`]).
//! - The caches of its artefacts, all through `pomnetf_geometry::cache`: datasets and trained
//!   fields ([`fixture::dataset_for`], [`fixture::trained_field`]), a run's cases
//!   ([`case_file`]), reachability maps and grasps ([`run_dir`]), stored results
//!   ([`stored`]).
//! - [`cases::random_queries`]: seeded planning queries (start and goal stable rests on the
//!   scene's supports, separated), the same for every planner.
//! - [`progress::Bars`]: the observer the programs pass where the libraries report progress.
//!
//! The experiments:
//! - [`profile::Profile`]: the reproduction profiles of `data/profiles/` (`quick`, `smoke`,
//!   `paper`).
//! - [`reproduce::run`]: the pipeline behind Tables I and II (reachability, grasps, cases,
//!   fields, every method on the same cases and the same validator) to one JSON record
//!   ([`records::Results`]), which the `pomnetf-bench` program writes and `cargo xtask
//!   reproduce-table1` renders (SPEC.md §8).
//! - [`replay::replay`]: one case of a run planned again exactly as the table planned it (the
//!   table and the replay share the per-case setup of [`case_setup`]), beside the run's record
//!   and plan of it.
//! - [`check_plans::check_dir`]: a run's stored plans through the independent oracle
//!   (`pomnetf_oracle`), with our Panda and the real one's meshes.
//! - [`hotpaths::measure`]: the hot paths timed as ratios to a calibration loop in the same
//!   run, which `cargo xtask bench-check` compares with the committed baseline.
#![warn(missing_docs)]

pub mod case_file;
pub mod case_setup;
pub mod cases;
pub mod check_plans;
pub mod fixture;
pub mod hotpaths;
mod method;
pub mod parallel;
pub mod planners;
pub mod profile;
pub mod progress;
pub mod records;
pub mod replay;
pub mod reproduce;
pub mod run_dir;
pub mod stored;

pub use method::Method;
