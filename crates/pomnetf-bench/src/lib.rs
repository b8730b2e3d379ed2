//! `pomnetf-bench`: the experiments behind the paper's tables.
//!
//! It will hold seeded test-case generation, the runner that puts every planner on the same
//! cases and the same validator, the metrics (Time, Length, SR, training hours) and their JSON
//! records, which `cargo xtask reproduce-table1` turns into Table I (SPEC.md §8).
//! It is the one crate that plugs the neural field into the planners.
//! This crate is empty until the reproduction issue lands.
