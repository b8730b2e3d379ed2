//! `pomnetf-bench`: runs the reproduction pipeline of a profile and writes its JSON record
//! (`cargo xtask reproduce-table1` builds and drives it, then renders the tables).

use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::bail;
use clap::Parser;
use pomnetf_bench::Method;
use pomnetf_bench::profile::Profile;
use pomnetf_bench::progress::Bars;
use pomnetf_bench::reproduce::{RunOptions, run};

/// mimalloc, as the `pomnetf` program: candle allocates fresh buffers per op.
#[global_allocator]
static GLOBAL: mimalloc::MiMalloc = mimalloc::MiMalloc;

/// Runs the experiments behind the paper's Tables I and II.
#[derive(Debug, Parser)]
#[command(name = "pomnetf-bench", version)]
struct Cli {
    /// A profile of `data/profiles` (`quick`, `smoke`, `paper`) or a profile TOML file.
    #[arg(long, default_value = "quick")]
    profile: String,
    /// Only these scenes, comma-separated (default: the profile's).
    #[arg(long, value_delimiter = ',')]
    scenes: Option<Vec<String>>,
    /// Only these methods, comma-separated: pom-netf, p-ntfields, ntfields, rrt-connect, jist.
    #[arg(long, value_delimiter = ',')]
    methods: Option<Vec<String>>,
    /// Read the objects from `<DIR>/<name>.obj` (e.g. `../shared/assets/ycb`), not the
    /// embedded models; the run goes to `target/pomnetf/<profile>-<DIR's name>`.
    #[arg(long)]
    objects_dir: Option<PathBuf>,
    /// Train the field methods' fields only (Table II).
    #[arg(long)]
    train_only: bool,
    /// Check every stored plan with the independent oracle (our Panda, and the real one's
    /// meshes when `../shared` is there); fail when it finds a violation.
    #[arg(long)]
    check_plans: bool,
    /// Caps every field method's training steps (a smoke of a profile's stages); the run then
    /// goes to `target/pomnetf/<profile>-capped`, apart from the profile's own artefacts.
    #[arg(long)]
    max_steps: Option<usize>,
    /// Caps the cases per scene (as `--max-steps`, into `<profile>-capped`).
    #[arg(long)]
    max_cases: Option<usize>,
    /// The output folder (default: `target/pomnetf/<profile>`).
    #[arg(long)]
    out: Option<PathBuf>,
}

/// The exit code of a complete run whose stored plans the oracle refused (results written).
const ORACLE_REFUSED: u8 = 3;

fn main() -> ExitCode {
    let cli = Cli::parse();
    match run_cli(&cli) {
        Ok(path) => {
            println!("{}", path.display());
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("error: {e:#}");
            // The oracle refused plans of a run that is complete: its results path still goes
            // to stdout, and the exit code (3; clap uses 2) tells a caller it may record them.
            match e.downcast_ref::<pomnetf_bench::reproduce::OracleRefused>() {
                Some(refused) => {
                    println!("{}", refused.results.display());
                    ExitCode::from(ORACLE_REFUSED)
                }
                None => ExitCode::FAILURE,
            }
        }
    }
}

fn run_cli(cli: &Cli) -> anyhow::Result<PathBuf> {
    let mut profile = Profile::resolve(&cli.profile)?;
    if cli.max_steps.is_some() || cli.max_cases.is_some() {
        profile = profile
            .capped(cli.max_steps, cli.max_cases)
            .map_err(|e| anyhow::anyhow!("--max-steps / --max-cases: {e:#}"))?;
    }
    let methods = match &cli.methods {
        Some(names) => {
            let mut res = Vec::with_capacity(names.len());
            for name in names {
                let Some(m) = Method::parse(name.trim()) else {
                    bail!("--methods {name}: not a method ({})", Method::names(&Method::ALL));
                };
                res.push(m);
            }
            Some(res)
        }
        None => None,
    };
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..");
    let run_name = pomnetf_bench::profile::run_name(&profile, cli.objects_dir.as_deref());
    let out = cli.out.clone().unwrap_or_else(|| root.join("target/pomnetf").join(&run_name));
    let opts = RunOptions {
        profile,
        scenes: cli.scenes.clone(),
        methods,
        out_dir: out.clone(),
        objects_dir: cli.objects_dir.clone(),
        train_only: cli.train_only,
        check_plans: cli.check_plans,
    };
    run(&opts, &Bars::with_stage_lines())?;
    Ok(out.join(if cli.train_only { "training.json" } else { "results.json" }))
}
