//! `pomnetf-hotpaths`: times the hot paths as ratios to a calibration loop and writes the
//! figures as JSON (`cargo xtask bench-check` builds and drives it; see
//! `pomnetf_bench::hotpaths`).

use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::Context;
use clap::Parser;
use pomnetf_bench::hotpaths::{Fixtures, MeasureConfig, measure, workloads};

/// The same allocator as the `pomnetf` and `pomnetf-bench` programs.
#[global_allocator]
static GLOBAL: mimalloc::MiMalloc = mimalloc::MiMalloc;

/// Times the hot paths beside a calibration loop; prints the path of the JSON report.
#[derive(Debug, Parser)]
#[command(name = "pomnetf-hotpaths", version)]
struct Cli {
    /// Where to write the report (JSON).
    #[arg(long)]
    out: PathBuf,
    /// Only these paths, comma-separated (default: all).
    #[arg(long, value_delimiter = ',')]
    only: Option<Vec<String>>,
    /// Rounds per path; the figure is their median.
    #[arg(long, default_value_t = MeasureConfig::default().rounds)]
    rounds: usize,
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    match run(&cli) {
        Ok(()) => {
            println!("{}", cli.out.display());
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("error: {e:#}");
            ExitCode::FAILURE
        }
    }
}

fn run(cli: &Cli) -> anyhow::Result<()> {
    pomnetf_field::alloc::retain_freed_memory();
    eprintln!("[hotpaths] setting up the workloads");
    let fixtures = Fixtures::new()?;
    let mut work = workloads(&fixtures, cli.only.as_deref())?;
    let cfg = MeasureConfig { rounds: cli.rounds, ..MeasureConfig::default() };
    let bar = indicatif::ProgressBar::new(work.len() as u64).with_style(
        indicatif::ProgressStyle::with_template("[hotpaths] {bar:30} {pos}/{len} {msg}")
            .context("the progress template")?,
    );
    let report = measure(&mut work, &cfg, |name| {
        bar.set_message(name.to_string());
        bar.inc(1);
    })?;
    bar.finish_and_clear();
    let text = serde_json::to_string_pretty(&report)?;
    let dir = cli.out.parent().filter(|d| !d.as_os_str().is_empty());
    if let Some(dir) = dir {
        std::fs::create_dir_all(dir).with_context(|| format!("{}", dir.display()))?;
    }
    let tmp = cli.out.with_extension("json.tmp");
    std::fs::write(&tmp, text).with_context(|| format!("{}", tmp.display()))?;
    std::fs::rename(&tmp, &cli.out).with_context(|| format!("{}", cli.out.display()))?;
    Ok(())
}
