//! `pomnetf plan --case <cases file>:<index>`: one case of a `cargo xtask reproduce-table1` run
//! planned again exactly as the table planned it (`pomnetf_bench::replay`), from the run's
//! artefacts (never retrained or recomputed); the plan JSON to `--out`, and on stdout the
//! outcome beside the run's record and plan of the case, and whether they agree.

use std::path::{Path, PathBuf};

use anyhow::Context;
use clap::Args;
use pomnetf_bench::profile::Profile;
use pomnetf_bench::records::CaseRecord;
use pomnetf_bench::replay::{
    ReplayOptions, Stored, object_path_length, parse_case, parse_method, replay,
};
use pomnetf_plan::PlanOutcome;
use serde_json::{Value, json};

/// The replay arguments of `pomnetf plan`.
#[derive(Debug, Args)]
pub(crate) struct CaseArgs {
    /// Replays a case of a reproduce run instead of an ad-hoc query: `<cases file>:<index>`,
    /// e.g. `target/pomnetf/quick/cases/tabletop.json:3`.
    #[arg(long)]
    pub(crate) case: Option<String>,
    /// The method to replay it with: pom-netf, p-ntfields, ntfields, rrt-connect, jist
    /// (default: the profile's first).
    #[arg(long, requires = "case")]
    method: Option<String>,
    /// The profile of the run: `quick`, `smoke`, `paper` (data/profiles) or a profile TOML file
    /// (default: quick).
    #[arg(long, requires = "case")]
    profile: Option<String>,
    /// The folder of the runs; the run's artefacts are in `<DIR>/<profile name>` (default:
    /// target/pomnetf).
    #[arg(long, requires = "case")]
    out_dir: Option<PathBuf>,
    /// The run read its objects from `<DIR>/<name>.obj` (its `--objects-dir`).
    #[arg(long, requires = "case")]
    objects_dir: Option<PathBuf>,
}

/// Where the replayed plan goes without `--out`.
const DEFAULT_OUT: &str = "plan.json";

/// Runs `pomnetf plan --case`; the summary JSON. `out`: `--out` (default `plan.json`).
pub(crate) fn run_case(args: &CaseArgs, out: Option<&Path>) -> anyhow::Result<Value> {
    let case = args.case.as_deref().context("--case is required")?;
    let (cases_file, index) = parse_case(case)?;
    let method = args.method.as_deref().map(parse_method).transpose()?;
    let profile = Profile::resolve(args.profile.as_deref().unwrap_or("quick"))?;
    let out_dir = args.out_dir.clone().unwrap_or_else(|| PathBuf::from("target/pomnetf"));
    let run_dir =
        out_dir.join(pomnetf_bench::profile::run_name(&profile, args.objects_dir.as_deref()));
    let opts = ReplayOptions {
        profile,
        run_dir: run_dir.clone(),
        objects_dir: args.objects_dir.clone(),
        cases_file: cases_file.clone(),
        case: index,
        method,
    };
    let res = replay(&opts)?;
    let out = out.unwrap_or(Path::new(DEFAULT_OUT));
    let mut summary = json!({
        "case": index,
        "cases": cases_file.display().to_string(),
        "profile": opts.profile.name,
        "run": run_dir.display().to_string(),
        "scene": res.scene,
        "method": res.method.name(),
        "object": res.record.object,
        "seen": res.record.seen,
        "start": res.query.start,
        "goal": res.query.goal,
        "replayed": outcome_json(&res.record),
        "stored": match &res.stored {
            Stored::Found { file, value, differing_inputs } => {
                let mut v = outcome_json(value);
                v["file"] = json!(file.display().to_string());
                v["differing_inputs"] = json!(differing_inputs);
                v
            }
            Stored::Missing { reason } => json!({ "missing": reason }),
        },
        "agree": res.agrees(),
        "record_agrees": res.record_agrees(),
        "plan": match &res.stored_plan {
            Stored::Found { file, value, .. } => {
                let replayed = res.outcome.plan();
                json!({
                    "file": file.display().to_string(),
                    "segments": {
                        "replayed": replayed.map(|p| p.segments.len()),
                        "stored": value.segments.len(),
                    },
                    "object_path_length_m": {
                        "replayed": replayed.map(object_path_length),
                        "stored": object_path_length(value),
                    },
                    "agree": res.plan_agrees(),
                })
            }
            Stored::Missing { reason } => json!({ "missing": reason }),
        },
        "stats": res.outcome.stats(),
    });
    match &res.outcome {
        PlanOutcome::Solved(plan) => {
            let text = serde_json::to_string_pretty(plan).expect("plans serialize");
            std::fs::write(out, text).with_context(|| format!("--out {}", out.display()))?;
            summary["out"] = json!(out.display().to_string());
        }
        PlanOutcome::Failed(failure) => {
            summary["out"] = Value::Null;
            summary["reason"] = json!(failure.reason);
        }
    }
    Ok(summary)
}

/// The parts of a record a replay compares (and its planning time, which it does not).
fn outcome_json(record: &CaseRecord) -> Value {
    json!({
        "solved": record.solved,
        "failure": record.failure,
        "length_m": record.length_m,
        "regrasps": record.regrasps,
        "time_s": record.time_s,
    })
}
