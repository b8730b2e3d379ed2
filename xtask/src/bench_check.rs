//! `cargo xtask bench-check`: the hot paths against the committed baseline.
//!
//! `pomnetf-hotpaths` (in `pomnetf-bench`) times each hot path as a ratio to a calibration loop
//! run beside it (see `pomnetf_bench::hotpaths`), so a slower or busier machine moves both sides
//! and not the figure. This module compares those ratios with `data/bench/baseline.json`:
//!
//! - a path whose ratio grew by more than the tolerance (default 1.5x) is measured once more,
//!   with twice the rounds, and fails only if the second run confirms it (the smaller slowdown
//!   of the two counts): a real 2x regression fails both, a burst of noise rarely does;
//! - a path in the baseline but not in the run fails; a path not in the baseline is reported;
//! - a path faster by more than the tolerance passes, with a hint to refresh the baseline.
//!
//! `--update` writes the per-path median of three runs as the new baseline instead (after a
//! deliberate speed change; commit it with the change). The figures come from the dev profile,
//! the one CI builds for its tests; a baseline of another build profile is refused.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};

use anyhow::{Context, bail};
use serde::{Deserialize, Serialize};

/// The tolerance when none is given: a path fails when it is more than this many times slower.
pub(crate) const DEFAULT_TOLERANCE: f64 = 1.5;

/// The figure of one path in a `pomnetf-hotpaths` report (the fields bench-check reads).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub(crate) struct PathFigure {
    pub(crate) name: String,
    pub(crate) unit: String,
    pub(crate) ratio: f64,
    pub(crate) ratio_min: f64,
    pub(crate) ratio_max: f64,
    pub(crate) unit_ns: f64,
}

/// A `pomnetf-hotpaths` report, and the baseline file (a report with where it was recorded).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub(crate) struct Report {
    pub(crate) schema: u32,
    pub(crate) build: String,
    pub(crate) rounds: usize,
    pub(crate) calibration_ns: f64,
    pub(crate) paths: Vec<PathFigure>,
    /// Only in the baseline: the machine and commit it was recorded on, in words.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub(crate) recorded: Option<String>,
}

/// Runs of `--update`, whose per-path median becomes the baseline.
const UPDATE_RUNS: usize = 3;

/// The first report with each path's figures replaced by those of the run with the median
/// ratio for that path.
fn median_report(mut runs: Vec<Report>) -> Report {
    let mut base = runs.swap_remove(0);
    for p in &mut base.paths {
        let mut figures: Vec<PathFigure> = std::iter::once(p.clone())
            .chain(runs.iter().flat_map(|r| r.paths.iter().find(|q| q.name == p.name).cloned()))
            .collect();
        figures.sort_by(|a, b| a.ratio.total_cmp(&b.ratio));
        *p = figures[figures.len() / 2].clone();
    }
    base
}

/// The flags of `bench-check`.
#[derive(Debug, Default, PartialEq)]
pub(crate) struct Flags {
    pub(crate) update: bool,
    pub(crate) tolerance: Option<f64>,
    pub(crate) only: Option<String>,
    pub(crate) rounds: Option<usize>,
    pub(crate) baseline: Option<PathBuf>,
}

const USAGE: &str = "usage: cargo xtask bench-check [--update] [--tolerance 1.5] \
                                [--only a,b] [--rounds N] [--baseline FILE]";

pub(crate) fn parse_flags(args: &[String]) -> anyhow::Result<Flags> {
    let mut flags = Flags::default();
    let mut it = args.iter();
    while let Some(flag) = it.next() {
        let (name, inline) = match flag.split_once('=') {
            Some((n, v)) => (n, Some(v.to_string())),
            None => (flag.as_str(), None),
        };
        if name == "--update" {
            flags.update = true;
            continue;
        }
        let mut value = || -> anyhow::Result<String> {
            match &inline {
                Some(v) => Ok(v.clone()),
                None => it.next().cloned().with_context(|| format!("{name} needs a value")),
            }
        };
        match name {
            "--tolerance" => {
                let v = value()?;
                let t: f64 = v.parse().with_context(|| format!("--tolerance {v}: not a number"))?;
                if !(t > 1.0 && t.is_finite()) {
                    bail!("--tolerance {v}: must be a finite number above 1");
                }
                flags.tolerance = Some(t);
            }
            "--rounds" => {
                let v = value()?;
                let r: usize = v.parse().with_context(|| format!("--rounds {v}: not a count"))?;
                if r == 0 {
                    bail!("--rounds 0: at least one round");
                }
                flags.rounds = Some(r);
            }
            "--only" => flags.only = Some(value()?),
            "--baseline" => flags.baseline = Some(PathBuf::from(value()?)),
            _ => bail!("unknown flag `{flag}`\n{USAGE}"),
        }
    }
    Ok(flags)
}

/// The verdict on one path.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Verdict {
    /// Within the tolerance.
    Ok,
    /// Faster than the baseline by more than the tolerance (passes).
    Faster,
    /// Slower by more than the tolerance.
    Slower,
    /// In the baseline, not in the run.
    Missing,
    /// In the run, not in the baseline (passes).
    New,
}

/// One row of the comparison.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Row {
    pub(crate) name: String,
    pub(crate) baseline: Option<f64>,
    pub(crate) current: Option<f64>,
    /// current / baseline.
    pub(crate) slowdown: Option<f64>,
    pub(crate) verdict: Verdict,
}

/// Compares a run with the baseline, path by path (baseline order, then new paths).
pub(crate) fn compare(baseline: &Report, current: &Report, tolerance: f64) -> Vec<Row> {
    let now: BTreeMap<&str, f64> =
        current.paths.iter().map(|p| (p.name.as_str(), p.ratio)).collect();
    let mut rows = Vec::new();
    for b in &baseline.paths {
        let Some(&c) = now.get(b.name.as_str()) else {
            rows.push(Row {
                name: b.name.clone(),
                baseline: Some(b.ratio),
                current: None,
                slowdown: None,
                verdict: Verdict::Missing,
            });
            continue;
        };
        let slowdown = c / b.ratio;
        let verdict = if !slowdown.is_finite() || slowdown > tolerance {
            Verdict::Slower
        } else if slowdown < 1.0 / tolerance {
            Verdict::Faster
        } else {
            Verdict::Ok
        };
        rows.push(Row {
            name: b.name.clone(),
            baseline: Some(b.ratio),
            current: Some(c),
            slowdown: Some(slowdown),
            verdict,
        });
    }
    for p in &current.paths {
        if !baseline.paths.iter().any(|b| b.name == p.name) {
            rows.push(Row {
                name: p.name.clone(),
                baseline: None,
                current: Some(p.ratio),
                slowdown: None,
                verdict: Verdict::New,
            });
        }
    }
    rows
}

/// The comparison as a Markdown table.
pub(crate) fn render(rows: &[Row], tolerance: f64) -> String {
    let f = |v: Option<f64>| v.map_or("-".to_string(), |v| format!("{v:.3}"));
    let mut md = format!(
        "| hot path | baseline ratio | current ratio | current / baseline | verdict (tolerance \
         {tolerance}x) |\n|---|---:|---:|---:|---|\n"
    );
    for r in rows {
        let verdict = match r.verdict {
            Verdict::Ok => "ok",
            Verdict::Faster => "faster (refresh the baseline with --update)",
            Verdict::Slower => "SLOWER",
            Verdict::Missing => "MISSING from the run",
            Verdict::New => "new (not in the baseline)",
        };
        md.push_str(&format!(
            "| {} | {} | {} | {} | {} |\n",
            r.name,
            f(r.baseline),
            f(r.current),
            r.slowdown.map_or("-".to_string(), |s| format!("{s:.2}x")),
            verdict
        ));
    }
    md
}

fn read_report(path: &Path) -> anyhow::Result<Report> {
    let text = std::fs::read_to_string(path).with_context(|| format!("{}", path.display()))?;
    let report: Report = serde_json::from_str(&text)
        .with_context(|| format!("{}: not a pomnetf-hotpaths report", path.display()))?;
    if report.schema != 1 {
        bail!("{}: schema {} (this xtask reads schema 1)", path.display(), report.schema);
    }
    Ok(report)
}

/// Builds `pomnetf-hotpaths` (dev profile) and runs it; its report.
fn run_hotpaths(
    root: &Path,
    out: &Path,
    only: Option<&str>,
    rounds: Option<usize>,
) -> anyhow::Result<Report> {
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
    let status = Command::new(&cargo)
        .current_dir(root)
        .args(["build", "-p", "pomnetf-bench", "--bin", "pomnetf-hotpaths"])
        .status()
        .context("running cargo build")?;
    if !status.success() {
        bail!("cargo build -p pomnetf-bench --bin pomnetf-hotpaths failed");
    }
    let bin = root.join("target/debug/pomnetf-hotpaths");
    let mut cmd = Command::new(&bin);
    cmd.current_dir(root).arg("--out").arg(out);
    if let Some(only) = only {
        cmd.args(["--only", only]);
    }
    if let Some(r) = rounds {
        cmd.args(["--rounds", &r.to_string()]);
    }
    eprintln!("[xtask] running {}", bin.display());
    // Its stdout is the report's path, which is `out`.
    let status =
        cmd.stdout(Stdio::null()).status().with_context(|| format!("running {}", bin.display()))?;
    if !status.success() {
        bail!("{} failed ({status})", bin.display());
    }
    read_report(out)
}

/// A line naming this machine and commit, for the baseline's `recorded`.
fn recorded(root: &Path) -> String {
    let cpu = std::fs::read_to_string("/proc/cpuinfo")
        .ok()
        .and_then(|t| {
            t.lines()
                .find(|l| l.starts_with("model name"))
                .and_then(|l| l.split_once(':'))
                .map(|(_, v)| v.trim().to_string())
        })
        .unwrap_or_else(|| "an unknown CPU".into());
    let cores = std::thread::available_parallelism().map_or(0, |n| n.get());
    let commit = Command::new("git")
        .current_dir(root)
        .args(["rev-parse", "--short", "HEAD"])
        .output()
        .ok()
        .filter(|o| o.status.success())
        .map(|o| String::from_utf8_lossy(&o.stdout).trim().to_string())
        .unwrap_or_else(|| "an unknown commit".into());
    format!("{cpu}, {cores} cores, parent commit {commit}")
}

pub(crate) fn bench_check(args: &[String], root: &Path) -> anyhow::Result<()> {
    let flags = parse_flags(args)?;
    let tolerance = flags.tolerance.unwrap_or(DEFAULT_TOLERANCE);
    let baseline_path =
        flags.baseline.clone().unwrap_or_else(|| root.join("data/bench/baseline.json"));
    let out_dir = root.join("target/pomnetf/bench-check");
    let current =
        run_hotpaths(root, &out_dir.join("run.json"), flags.only.as_deref(), flags.rounds)?;
    if flags.update {
        // The baseline is the per-path median of three runs, so that one noisy run does not
        // set it.
        let mut runs = vec![current];
        for k in 1..UPDATE_RUNS {
            let out = out_dir.join(format!("run{k}.json"));
            runs.push(run_hotpaths(root, &out, flags.only.as_deref(), flags.rounds)?);
        }
        let mut base = median_report(runs);
        base.recorded = Some(recorded(root));
        let text = serde_json::to_string_pretty(&base).context("rendering JSON")? + "\n";
        crate::write(&baseline_path, &text)?;
        eprintln!("[xtask] wrote the baseline {}", baseline_path.display());
        return Ok(());
    }
    let baseline = read_report(&baseline_path)?;
    if baseline.build != current.build {
        bail!(
            "{}: a baseline of the {} build, and this run is the {} build",
            baseline_path.display(),
            baseline.build,
            current.build
        );
    }
    let mut base = baseline.clone();
    if let Some(only) = &flags.only {
        let names: Vec<&str> = only.split(',').map(str::trim).collect();
        base.paths.retain(|p| names.contains(&p.name.as_str()));
    }
    let mut rows = compare(&base, &current, tolerance);
    let slow: Vec<String> =
        rows.iter().filter(|r| r.verdict == Verdict::Slower).map(|r| r.name.clone()).collect();
    if !slow.is_empty() {
        // A second opinion on the slow ones, with twice the rounds: the smaller slowdown counts.
        eprintln!(
            "[xtask] {} above the tolerance; measuring again: {}",
            slow.len(),
            slow.join(", ")
        );
        let rounds = 2 * flags.rounds.unwrap_or(current.rounds);
        let again =
            run_hotpaths(root, &out_dir.join("rerun.json"), Some(&slow.join(",")), Some(rounds))?;
        let second = compare(&base, &again, tolerance);
        for row in rows.iter_mut().filter(|r| r.verdict == Verdict::Slower) {
            if let Some(s) = second.iter().find(|s| s.name == row.name && s.slowdown.is_some())
                && s.slowdown < row.slowdown
            {
                *row = s.clone();
            }
        }
    }
    let md = render(&rows, tolerance);
    crate::write(&out_dir.join("bench-check.md"), &md)?;
    println!("{md}");
    if let Some(r) = &baseline.recorded {
        println!("baseline recorded on {r}");
    }
    let failed: Vec<&Row> =
        rows.iter().filter(|r| matches!(r.verdict, Verdict::Slower | Verdict::Missing)).collect();
    if !failed.is_empty() {
        let names: Vec<&str> = failed.iter().map(|r| r.name.as_str()).collect();
        bail!(
            "{} hot path(s) regressed beyond {tolerance}x or went missing: {} (see {}; after a \
             deliberate change, `cargo xtask bench-check --update` and commit the baseline)",
            failed.len(),
            names.join(", "),
            out_dir.join("bench-check.md").display()
        );
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn report(paths: &[(&str, f64)]) -> Report {
        Report {
            schema: 1,
            build: "debug".into(),
            rounds: 7,
            calibration_ns: 1.0,
            paths: paths
                .iter()
                .map(|&(n, r)| PathFigure {
                    name: n.into(),
                    unit: "one".into(),
                    ratio: r,
                    ratio_min: r,
                    ratio_max: r,
                    unit_ns: r,
                })
                .collect(),
            recorded: None,
        }
    }

    #[test]
    fn a_2x_slowdown_fails_and_noise_within_the_tolerance_passes() {
        let base = report(&[("a", 10.0), ("b", 2.0), ("c", 1.0)]);
        let now = report(&[("a", 20.0), ("b", 2.4), ("c", 0.5), ("d", 3.0)]);
        let rows = compare(&base, &now, DEFAULT_TOLERANCE);
        let verdicts: Vec<_> = rows.iter().map(|r| (r.name.as_str(), r.verdict)).collect();
        assert_eq!(
            verdicts,
            [
                ("a", Verdict::Slower),
                ("b", Verdict::Ok),
                ("c", Verdict::Faster),
                ("d", Verdict::New)
            ]
        );
        assert!((rows[0].slowdown.unwrap() - 2.0).abs() < 1e-12);
    }

    #[test]
    fn a_path_missing_from_the_run_or_not_finite_fails() {
        let base = report(&[("a", 10.0), ("b", 2.0)]);
        let rows = compare(&base, &report(&[("a", f64::NAN)]), DEFAULT_TOLERANCE);
        assert_eq!(rows[0].verdict, Verdict::Slower);
        assert_eq!(rows[1].verdict, Verdict::Missing);
        assert!(render(&rows, 1.5).contains("MISSING"));
    }

    #[test]
    fn the_baseline_takes_each_paths_median_run() {
        let runs = vec![
            report(&[("a", 10.0), ("b", 1.0)]),
            report(&[("a", 30.0), ("b", 3.0)]),
            report(&[("a", 20.0), ("b", 2.0)]),
        ];
        let base = median_report(runs);
        let ratios: Vec<f64> = base.paths.iter().map(|p| p.ratio).collect();
        assert_eq!(ratios, [20.0, 2.0]);
    }

    #[test]
    fn flags_are_checked() {
        let f = parse_flags(&["--tolerance=2".into(), "--update".into()]).unwrap();
        assert_eq!(f.tolerance, Some(2.0));
        assert!(f.update);
        assert!(parse_flags(&["--tolerance".into(), "0.9".into()]).is_err());
        assert!(parse_flags(&["--tolerance".into(), "fast".into()]).is_err());
        assert!(parse_flags(&["--rounds".into(), "0".into()]).is_err());
        assert!(parse_flags(&["--only".into()]).is_err());
        assert!(parse_flags(&["--slow".into()]).is_err());
    }

    #[test]
    fn the_committed_baseline_parses_and_names_only_hot_paths() {
        let root = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("..");
        let base = read_report(&root.join("data/bench/baseline.json")).unwrap();
        assert_eq!(base.build, "debug", "CI builds the dev profile");
        let src = std::fs::read_to_string(root.join("crates/pomnetf-bench/src/hotpaths/suite.rs"))
            .unwrap();
        for p in &base.paths {
            assert!(p.ratio.is_finite() && p.ratio > 0.0, "{}: ratio {}", p.name, p.ratio);
            assert!(src.contains(&format!("\"{}\"", p.name)), "{} is not a hot path", p.name);
        }
        assert!(base.recorded.is_some(), "the baseline says where it was recorded");
    }
}
