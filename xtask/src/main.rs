//! Project automation, run as `cargo xtask <command>` (STYLE.md §9).
//!
//! - `reproduce-table1 [--profile quick|smoke|paper|FILE] [--scenes a,b] [--methods a,b]
//!   [--objects-dir DIR] [--check-plans]`: builds and runs `pomnetf-bench` (release; the smoke
//!   profile in the dev profile, which CI has built already), then renders the paper's Table I
//!   with the paper's figures beside ours into `target/pomnetf/table1.{md,json}` and prints
//!   it. `--check-plans` (always on for the smoke profile) has every stored plan checked by the
//!   independent oracle, and the run fails when it refuses one. `--record PATH` (e.g.
//!   `data/results/table1-quick.json`, from the project root) then writes the run's record
//!   (`record.rs`: commit, date, machine, command and the whole `results.json`); it refuses a
//!   tree with uncommitted changes to tracked files unless `--allow-dirty`; `--note TEXT` adds
//!   a note to it.
//!   `--max-steps N` and `--max-cases N` cap every field's steps and the cases per scene (a smoke
//!   of a profile's stages, e.g. `--profile paper --scenes tabletop --max-steps 20 --max-cases
//!   5`), into `target/pomnetf/<profile>-capped`.
//! - `reproduce-table2 [same flags]`: trains (or reuses) the field methods' fields and renders
//!   the training hours beside the paper's into `target/pomnetf/table2.{md,json}`.
//! - `readme [--check]`: renders README.md's results (between `<!-- results:begin -->` and
//!   `<!-- results:end -->`) from the records in `data/results/*.json` (`readme.rs`);
//!   `--check` fails when README.md differs.
//! - `record --from RESULTS --commit C --command CMD --date D --out PATH [--note TEXT]`: a
//!   record of a run made before `--record` existed, its provenance given by hand.
//! - `bench-check [--update] [--tolerance 1.5] [--only a,b] [--rounds N]`: times the hot paths
//!   as ratios to a calibration loop (`pomnetf-hotpaths`, dev profile) and fails when one is
//!   more than the tolerance slower than `data/bench/baseline.json` (see `bench_check.rs`).
//!
//! The tidy checks are `#[test]`s in `tidy.rs`, so `cargo test` runs them.

use std::path::{Path, PathBuf};
use std::process::{Command, ExitCode, Stdio};

use anyhow::{Context, bail};

mod bench_check;
mod outcomes;
mod paper;
mod readme;
mod record;
mod results;
mod tables;
#[cfg(test)]
mod tidy;

const USAGE: &str = "usage: cargo xtask <reproduce-table1 | reproduce-table2> \
                     [--profile quick|smoke|paper|FILE] [--scenes a,b] [--methods a,b] \
                     [--objects-dir DIR] [--check-plans] [--max-steps N] [--max-cases N] \
                     [--record PATH [--allow-dirty] \
                     [--note TEXT]]\n       cargo xtask readme [--check]\n       cargo xtask \
                     record --from RESULTS --commit C --command CMD --date D --out PATH \
                     [--note TEXT]\n       cargo xtask bench-check [--update] \
                     [--tolerance 1.5] [--only a,b] [--rounds N] [--baseline FILE]";

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let Some(command) = args.first() else {
        eprintln!("{USAGE}");
        return ExitCode::from(2);
    };
    let res = match command.as_str() {
        "reproduce-table1" => reproduce(&args, Table::One),
        "reproduce-table2" => reproduce(&args, Table::Two),
        "bench-check" => bench_check::bench_check(&args[1..], &project_root()),
        "readme" => readme::readme(&args[1..], &project_root()),
        "record" => record::record_after_the_fact(&args[1..], &project_root()),
        "-h" | "--help" | "help" => {
            println!("{USAGE}");
            return ExitCode::SUCCESS;
        }
        other => {
            eprintln!("unknown command `{other}`\n{USAGE}");
            return ExitCode::from(2);
        }
    };
    match res {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e:#}");
            ExitCode::FAILURE
        }
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Table {
    One,
    Two,
}

/// The flags of the reproduce commands.
#[derive(Debug, Default, PartialEq)]
struct Flags {
    profile: Option<String>,
    scenes: Option<String>,
    methods: Option<String>,
    objects_dir: Option<String>,
    check_plans: bool,
    /// Where to write the run's record (from the project root), if anywhere.
    record: Option<String>,
    /// Record a run of a tree with uncommitted changes (`dirty: true`).
    allow_dirty: bool,
    /// The record's note.
    note: Option<String>,
    /// Caps of a smoke of a profile's stages (`pomnetf-bench --max-steps / --max-cases`).
    max_steps: Option<String>,
    max_cases: Option<String>,
}

fn parse_flags(args: &[String]) -> anyhow::Result<Flags> {
    let mut flags = Flags::default();
    let mut it = args.iter();
    while let Some(flag) = it.next() {
        if flag == "--check-plans" {
            flags.check_plans = true;
            continue;
        }
        if flag == "--allow-dirty" {
            flags.allow_dirty = true;
            continue;
        }
        let (name, inline) = match flag.split_once('=') {
            Some((n, v)) => (n, Some(v.to_string())),
            None => (flag.as_str(), None),
        };
        let slot = match name {
            "--profile" => &mut flags.profile,
            "--scenes" => &mut flags.scenes,
            "--methods" => &mut flags.methods,
            "--objects-dir" => &mut flags.objects_dir,
            "--record" => &mut flags.record,
            "--note" => &mut flags.note,
            "--max-steps" => &mut flags.max_steps,
            "--max-cases" => &mut flags.max_cases,
            _ => bail!("unknown flag `{flag}`\n{USAGE}"),
        };
        let value = match inline {
            Some(v) => v,
            None => it.next().with_context(|| format!("{name} needs a value"))?.clone(),
        };
        *slot = Some(value);
    }
    if flags.record.is_none() && (flags.allow_dirty || flags.note.is_some()) {
        bail!("--allow-dirty and --note go with --record\n{USAGE}");
    }
    Ok(flags)
}

/// `args`: the words after `cargo xtask`, the command first.
fn reproduce(args: &[String], table: Table) -> anyhow::Result<()> {
    let flags = parse_flags(&args[1..])?;
    let root = project_root();
    // The state of the checkout the run is built from, taken before it starts.
    let provenance = match &flags.record {
        Some(_) if table == Table::Two => bail!(
            "--record is for reproduce-table1 (its record holds the training Table II renders)"
        ),
        Some(out) if !out.ends_with(".json") => {
            bail!("--record {out}: a record is a `.json` file (`cargo xtask readme` reads those)")
        }
        Some(_) => Some(record::Provenance::of_checkout(
            &root,
            args,
            flags.allow_dirty,
            flags.note.clone(),
        )?),
        None => None,
    };
    let profile = flags.profile.clone().unwrap_or_else(|| "quick".into());
    // CI's smoke run reuses the dev-profile dependencies its tests built; every other profile
    // measures, so it runs optimized.
    let release = profile != "smoke";
    let mut build = Command::new(std::env::var("CARGO").unwrap_or_else(|_| "cargo".into()));
    build.current_dir(&root).args(["build", "-p", "pomnetf-bench", "--bin", "pomnetf-bench"]);
    if release {
        build.arg("--release");
    }
    eprintln!("[xtask] building pomnetf-bench ({})", if release { "release" } else { "dev" });
    let status = build.status().context("running cargo build")?;
    if !status.success() {
        bail!("cargo build -p pomnetf-bench failed");
    }
    let bin =
        root.join("target").join(if release { "release" } else { "debug" }).join("pomnetf-bench");
    let mut run = Command::new(&bin);
    run.current_dir(&root).args(["--profile", &profile]);
    // Stored planner results are reused only by the same sources (fields are keyed by their
    // own inputs: data, settings, scene).
    if let Some(revision) = source_revision(&root) {
        run.env("POMNETF_SOURCE_REVISION", revision);
    }
    for (flag, value) in [
        ("--scenes", &flags.scenes),
        ("--methods", &flags.methods),
        ("--objects-dir", &flags.objects_dir),
        ("--max-steps", &flags.max_steps),
        ("--max-cases", &flags.max_cases),
    ] {
        if let Some(v) = value {
            run.args([flag, v]);
        }
    }
    // CI's smoke run has every stored plan checked by the independent oracle.
    if table == Table::One && (flags.check_plans || profile == "smoke") {
        run.arg("--check-plans");
    }
    if table == Table::Two {
        run.arg("--train-only");
        if flags.methods.is_none() {
            run.args(["--methods", "pom-netf,p-ntfields,ntfields"]);
        }
    }
    eprintln!("[xtask] running {}", bin.display());
    let out = run
        .stderr(Stdio::inherit())
        .output()
        .with_context(|| format!("running {}", bin.display()))?;
    // Exit code 3: the run is complete and its results written, but the oracle refused some
    // of its plans; the tables and the record are still written (the refusals are in the
    // record), and the command fails at the end.
    let refused = out.status.code() == Some(ORACLE_REFUSED);
    if !out.status.success() && !refused {
        bail!("{} failed ({})", bin.display(), out.status);
    }
    let results_path = PathBuf::from(String::from_utf8_lossy(&out.stdout).trim().to_string());
    let text = std::fs::read_to_string(&results_path)
        .with_context(|| format!("{}", results_path.display()))?;
    let results: serde_json::Value = serde_json::from_str(&text)
        .with_context(|| format!("{}: not a pomnetf-bench record", results_path.display()))?;
    let typed =
        results::Results::parse(&results).with_context(|| format!("{}", results_path.display()))?;
    let (md, json, stem) = match table {
        Table::One => {
            let (md, json) =
                tables::table1(&typed).with_context(|| format!("{}", results_path.display()))?;
            (md, json, "table1")
        }
        Table::Two => {
            let (md, json) =
                tables::table2(&typed).with_context(|| format!("{}", results_path.display()))?;
            (md, json, "table2")
        }
    };
    let json = serde_json::to_string_pretty(&json).context("rendering JSON")?;
    let dir = root.join("target/pomnetf");
    for base in [dir.clone(), results_path.parent().map(Path::to_path_buf).unwrap_or(dir.clone())] {
        write(&base.join(format!("{stem}.md")), &md)?;
        write(&base.join(format!("{stem}.json")), &json)?;
    }
    println!("{md}");
    eprintln!("[xtask] wrote {}", dir.join(format!("{stem}.{{md,json}}")).display());
    if let (Some(out), Some(prov)) = (&flags.record, provenance) {
        let rec =
            record::build(results, prov).with_context(|| format!("{}", results_path.display()))?;
        record::write(&root.join(out), &rec)?;
        eprintln!(
            "[xtask] wrote the record {out}; `cargo xtask readme` renders it into README.md \
             (commit both)"
        );
    }
    if refused {
        bail!(
            "the oracle refused stored plans of this run (above; the tables and any record \
             were written with the refusals)"
        );
    }
    Ok(())
}

/// `pomnetf-bench`'s exit code for a complete run whose plans the oracle refused.
const ORACLE_REFUSED: i32 = 3;

/// The commit of the checkout, with a digest of its uncommitted changes to tracked files when
/// there are any (`<commit>+<digest>`); `None` outside a git checkout.
fn source_revision(root: &Path) -> Option<String> {
    use std::hash::{Hash, Hasher};
    let git = |args: &[&str]| {
        Command::new("git")
            .current_dir(root)
            .args(args)
            .output()
            .ok()
            .filter(|o| o.status.success())
            .map(|o| o.stdout)
    };
    let commit = String::from_utf8(git(&["rev-parse", "HEAD"])?).ok()?.trim().to_string();
    let diff = git(&["diff", "HEAD", "--", "crates", "data", "Cargo.lock"])?;
    if diff.is_empty() {
        return Some(commit);
    }
    let mut h = std::collections::hash_map::DefaultHasher::new();
    diff.hash(&mut h);
    Some(format!("{commit}+{:016x}", h.finish()))
}

/// Writes through a temporary file in the same folder, so a reader never sees half a table.
pub(crate) fn write(path: &Path, text: &str) -> anyhow::Result<()> {
    let dir = path.parent().context("a file in a folder")?;
    std::fs::create_dir_all(dir).with_context(|| format!("{}", dir.display()))?;
    let tmp = path.with_extension("tmp");
    std::fs::write(&tmp, text).with_context(|| format!("{}", tmp.display()))?;
    std::fs::rename(&tmp, path).with_context(|| format!("{}", path.display()))
}

/// The repository root, from this crate's manifest folder (never the current directory).
fn project_root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .expect("xtask sits in the root")
        .to_path_buf()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn flags_parse_with_spaces_or_equals_and_refuse_unknown_ones() {
        let args: Vec<String> =
            ["--profile", "smoke", "--scenes=tabletop,cabinet"].map(String::from).to_vec();
        let f = parse_flags(&args).unwrap();
        assert_eq!(f.profile.as_deref(), Some("smoke"));
        assert_eq!(f.scenes.as_deref(), Some("tabletop,cabinet"));
        assert!(!f.check_plans);
        assert!(parse_flags(&["--check-plans".into()]).unwrap().check_plans);
        assert!(parse_flags(&["--fast".into()]).is_err());
        assert!(parse_flags(&["--profile".into()]).is_err());
        let args: Vec<String> =
            ["--record", "data/results/x.json", "--allow-dirty"].map(String::from).to_vec();
        let f = parse_flags(&args).unwrap();
        assert_eq!(f.record.as_deref(), Some("data/results/x.json"));
        assert!(f.allow_dirty);
        assert!(parse_flags(&["--allow-dirty".into()]).is_err(), "--allow-dirty without --record");
    }
}
