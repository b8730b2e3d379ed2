//! `pomnetf-bench`: the experiments behind the paper's tables.
//!
//! - [`cases::random_queries`]: seeded planning queries (valid, separated start and goal
//!   poses), the same for every planner.
//! - [`fixture::trained_field`]: a field trained once into a folder and reused while its inputs
//!   are unchanged (datasets and checkpoints are cached artefacts).
//!
//! Still to come with the reproduction issue: the runner that puts every planner on the same
//! cases and the same validator, the metrics (Time, Length, SR, training hours) and their JSON
//! records, which `cargo xtask reproduce-table1` turns into Table I (SPEC.md §8).
//! It is the one crate that plugs the neural field into the planners.
#![warn(missing_docs)]

pub mod cases;
pub mod fixture;
