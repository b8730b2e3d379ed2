//! Where a run of the table keeps its artefacts (`<run>/cases`, `fields`, `results`, `plans`,
//! `cache/reach`, `cache/grasps`), and the run's reachability maps and grasps: built or
//! sampled when missing ([`table_reach`], [`table_grasps`]) or read only ([`stored_reach`],
//! [`stored_grasps`], for a replay that must not recompute anything).

use std::path::{Path, PathBuf};

use anyhow::{Context, anyhow};
use pomnetf_geometry::progress::Progress;
use pomnetf_geometry::{Object, Scene};
use pomnetf_kinematics::Robot;
use pomnetf_kinematics::grasp::{self, Grasp, GraspConfig, Gripper};
use pomnetf_kinematics::reach::{ReachConfig, ReachMap};

use crate::method::Method;

/// The cases file of a scene.
pub fn cases_path(out_dir: &Path, scene: &Scene) -> PathBuf {
    out_dir.join("cases").join(format!("{}.json", scene.name))
}

/// The checkpoint folder of a field method's field on a scene.
pub fn field_dir(out: &Path, scene: &Scene, method: Method) -> PathBuf {
    out.join("fields").join(format!("{}-{}", scene.name, method.name()))
}

/// The file of a method's records on a scene's cases.
pub fn results_path(out_dir: &Path, scene: &Scene, method: Method) -> PathBuf {
    out_dir.join("results").join(format!("{}-{}.json", scene.name, method.name()))
}

/// The folder of a method's stored plans on a scene's cases.
pub fn plans_dir(out_dir: &Path, scene: &Scene, method: Method) -> PathBuf {
    out_dir.join("plans").join(format!("{}-{}", scene.name, method.name()))
}

/// The stored plan of a method on case `case` of a scene (when it solved it).
pub fn plan_path(out_dir: &Path, scene: &Scene, method: Method, case: usize) -> PathBuf {
    plans_dir(out_dir, scene, method).join(format!("{case}.json"))
}

/// The run's reachability map of `scene`, built and cached in `<run>/cache/reach` when missing
/// or stale.
pub fn table_reach(
    robot: &Robot,
    scene: &Scene,
    run_dir: &Path,
    progress: &dyn Progress,
) -> anyhow::Result<ReachMap> {
    let cfg = ReachConfig::default();
    let (map, _) = ReachMap::load_or_build(robot, scene, &cfg, &reach_dir(run_dir), progress)?;
    Ok(map)
}

/// The run's reachability map of `scene` from its cache, never built: an error naming the
/// file when it is missing or stale.
pub fn stored_reach(robot: &Robot, scene: &Scene, run_dir: &Path) -> anyhow::Result<ReachMap> {
    // The error's message holds its source (the file and why), so it is not chained again.
    ReachMap::load_cached(robot, scene, &ReachConfig::default(), &reach_dir(run_dir))
        .map_err(|e| anyhow!("the reachability map of {}: {e}", scene.name))
}

/// The seed of the table's grasp sampler (the Panda's hand, the default sampler settings).
const GRASP_SEED: u64 = 0;

/// The grasps of `object` the table plans with (best first): the run's cache in
/// `<run>/cache/grasps`, sampled and cached when missing or stale, and always as the file
/// holds them.
pub fn table_grasps(run_dir: &Path, object: &Object) -> anyhow::Result<Vec<Grasp>> {
    let cfg = GraspConfig::default();
    let dir = grasps_dir(run_dir);
    grasp::cached_grasps(&dir, object, &Gripper::panda(), &cfg, GRASP_SEED)
        .with_context(|| format!("grasps of `{}`", object.name))?;
    // Read back even when just sampled: reading renormalizes the quaternions, so a fifth of
    // the grasps differ from the sampler's in their last bits, and a run that sampled them
    // would plan otherwise than every later run and every replay.
    stored_grasps(run_dir, object)
}

/// The grasps of `object` from the run's cache, never sampled: an error naming the file when
/// it is missing or stale.
pub fn stored_grasps(run_dir: &Path, object: &Object) -> anyhow::Result<Vec<Grasp>> {
    let cfg = GraspConfig::default();
    let dir = grasps_dir(run_dir);
    let stored = grasp::stored_grasps(&dir, object, &Gripper::panda(), &cfg, GRASP_SEED)
        .map_err(|e| anyhow!("grasps of `{}`: {e}", object.name))?;
    Ok(stored.grasps)
}

/// The cache key of the grasps [`table_grasps`] gives `object`.
pub fn grasp_key(object: &Object) -> String {
    grasp::cache_key(object, &Gripper::panda(), &GraspConfig::default(), GRASP_SEED)
}

fn reach_dir(run_dir: &Path) -> PathBuf {
    run_dir.join("cache").join("reach")
}

fn grasps_dir(run_dir: &Path) -> PathBuf {
    run_dir.join("cache").join("grasps")
}

#[cfg(test)]
mod tests;
