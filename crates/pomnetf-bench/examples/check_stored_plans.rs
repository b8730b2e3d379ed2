//! The oracle again on a reproduce run's stored plans, without planning them again: every
//! `plans/<scene>-<method>/<case>.json` of the run, checked with our Panda and (where
//! `../shared/assets/robots/panda` is there) the real one's meshes, as `--check-plans` does.
//!
//! `cargo run --release -p pomnetf-bench --example check_stored_plans -- <run dir>` (for
//! example `target/pomnetf/quick`); prints per scene and method the plans checked and the
//! violations, and exits non-zero when there is one.

use std::path::PathBuf;

use anyhow::Context;
use pomnetf_bench::case_file::CaseFile;
use pomnetf_bench::check_plans::check_dir;
use pomnetf_geometry::{Object, Scene};

fn main() -> anyhow::Result<()> {
    let dir =
        PathBuf::from(std::env::args().nth(1).context("usage: check_stored_plans <run dir>")?);
    let real = pomnetf_oracle::panda::real();
    let mut failed = 0;
    let mut folders: Vec<PathBuf> = std::fs::read_dir(dir.join("plans"))
        .with_context(|| format!("{}", dir.join("plans").display()))?
        .filter_map(|e| Some(e.ok()?.path()))
        .filter(|p| p.is_dir())
        .collect();
    folders.sort();
    for folder in folders {
        let name = folder.file_name().and_then(|n| n.to_str()).unwrap_or_default().to_string();
        let Some(scene_name) = pomnetf_geometry::scene::BUILTIN_SCENES
            .into_iter()
            .find(|s| name.starts_with(&format!("{s}-")))
        else {
            continue;
        };
        let scene = Scene::resolve(scene_name)?;
        let cases_path = dir.join("cases").join(format!("{scene_name}.json"));
        let cases: CaseFile = serde_json::from_slice(
            &std::fs::read(&cases_path).with_context(|| format!("{}", cases_path.display()))?,
        )?;
        let objects: Vec<Object> =
            cases.objects.iter().map(|o| Object::builtin(&o.name)).collect::<Result<_, _>>()?;
        let refs: Vec<&Object> = objects.iter().collect();
        let check = check_dir(&folder, &scene, &refs, &cases.queries, real.as_ref())?;
        let real_found = check.real.as_ref().map_or(0, Vec::len);
        println!(
            "{name}: {} plans ({} with a regrasp), {} samples: {} violations with our Panda, {} \
             with the real one's meshes",
            check.plans,
            check.with_regrasp,
            check.samples,
            check.ours.len(),
            real_found
        );
        for v in check.ours.iter().chain(check.real.iter().flatten()) {
            println!("  {v}");
        }
        failed += check.ours.len() + real_found;
    }
    anyhow::ensure!(failed == 0, "{failed} violations");
    Ok(())
}
