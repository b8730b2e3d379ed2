//! Project automation, run as `cargo xtask <command>` (STYLE.md §9).
//!
//! - `reproduce-table1`: the paper's Table I from our code (lands with the reproduction issue).
//! - `reproduce-table2`: training hours per variant and scene (same).
//! - `bench-check`: hot-path benchmarks against a committed baseline (same).
//!
//! The tidy checks are `#[test]`s in `tidy.rs`, so `cargo test` runs them.

use std::path::PathBuf;
use std::process::ExitCode;

#[cfg(test)]
mod tidy;

const USAGE: &str = "usage: cargo xtask <reproduce-table1 | reproduce-table2 | bench-check>";

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let Some(command) = args.first() else {
        eprintln!("{USAGE}");
        return ExitCode::from(2);
    };
    match command.as_str() {
        "reproduce-table1" | "reproduce-table2" | "bench-check" => {
            eprintln!(
                "`cargo xtask {command}`: not yet available. It lands with the reproduction issue \
                 (pomnetf-bench); today the project provides the geometry and field crates and the `pomnetf` \
                 program (see README.md)."
            );
            ExitCode::FAILURE
        }
        "-h" | "--help" | "help" => {
            println!("{USAGE}");
            ExitCode::SUCCESS
        }
        other => {
            eprintln!("unknown command `{other}`\n{USAGE}");
            ExitCode::from(2)
        }
    }
}

/// The repository root, from this crate's manifest folder (never the current directory).
#[allow(dead_code, reason = "used by the tidy tests now and by the reproduction commands later")]
fn project_root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .expect("xtask sits in the root")
        .to_path_buf()
}
