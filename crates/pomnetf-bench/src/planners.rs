//! The one planner factory: every method's planner, built the same way for the table
//! ([`crate::reproduce`]), its replay ([`crate::replay`]), `pomnetf plan` and the examples.
//!
//! - [`planner`]: the planner of a [`Method`] for one object: the field planner on the
//!   object's bound field for a field method, the seeded sampling planner (RRT-Connect, JIST,
//!   the single-grasp JIST) otherwise; each with its default settings or a TOML file of them
//!   ([`PlannerSettings`]).
//! - [`FieldCheckpoint`]: a checkpoint folder opened for planning, after the one check that it
//!   fits the scene (and the method) it is asked to plan in ([`check_checkpoint`]).
//! - [`method_field`]: the field a run of the table plans a field method with.

use std::path::{Path, PathBuf};

use anyhow::{Context, bail};
use pomnetf_baselines::{Jist, JistArm, JistArmConfig, JistConfig, RrtConnect, RrtConnectConfig};
use pomnetf_field::checkpoint::{self, CheckpointMeta};
use pomnetf_field::eval::{FieldEvaluator, ObjectField};
use pomnetf_geometry::Scene;
use pomnetf_plan::{FieldPlanner, FieldPlannerConfig, Planner};
use serde::de::DeserializeOwned;

use crate::method::Method;
use crate::run_dir::field_dir;

/// A planner's settings: its defaults or a TOML file, and for a sampling planner its seed.
#[derive(Debug, Clone, Copy, Default)]
pub struct PlannerSettings<'a> {
    /// A TOML file of the method's settings (`FieldPlannerConfig` for a field method,
    /// `RrtConnectConfig`, `JistConfig` or `JistArmConfig` otherwise); `None`: the defaults.
    pub config: Option<&'a Path>,
    /// The seed of a sampling planner, over the config's (a field planner draws nothing).
    pub seed: Option<u64>,
}

impl PlannerSettings<'_> {
    /// The defaults with `seed`: how the table plans (the profile's case seed).
    pub fn seeded(seed: u64) -> PlannerSettings<'static> {
        PlannerSettings { config: None, seed: Some(seed) }
    }
}

/// The planner of `method` for one object: the field planner on `field` (the method's field
/// bound to the object) for a field method, the sampling planner otherwise, with `settings`.
/// An error when a field method has no field or a sampling one is given one, or when the
/// settings file cannot be read.
pub fn planner<'f>(
    method: Method,
    field: Option<&'f ObjectField<'f>>,
    settings: &PlannerSettings<'_>,
) -> anyhow::Result<Box<dyn Planner + 'f>> {
    let seeded = |seed: &mut u64| *seed = settings.seed.unwrap_or(*seed);
    Ok(match (method, field) {
        (Method::PomNetf | Method::PNtfields | Method::Ntfields, Some(field)) => {
            let cfg: FieldPlannerConfig = read_config(settings.config)?;
            Box::new(FieldPlanner::new(method.name(), field, cfg)?)
        }
        (Method::PomNetf | Method::PNtfields | Method::Ntfields, None) => {
            bail!("{} is a field method: it plans with a trained field", method.name())
        }
        (_, Some(_)) => bail!("{} plans without a field", method.name()),
        (Method::RrtConnect, None) => {
            let mut cfg: RrtConnectConfig = read_config(settings.config)?;
            seeded(&mut cfg.seed);
            Box::new(RrtConnect::new(cfg)?)
        }
        (Method::Jist, None) => {
            let mut cfg: JistConfig = read_config(settings.config)?;
            seeded(&mut cfg.seed);
            Box::new(Jist::new(cfg)?)
        }
        (Method::JistArm, None) => {
            let mut cfg: JistArmConfig = read_config(settings.config)?;
            seeded(&mut cfg.seed);
            Box::new(JistArm::new(cfg)?)
        }
    })
}

/// The settings in `path`, or the defaults.
fn read_config<C: DeserializeOwned + Default>(path: Option<&Path>) -> anyhow::Result<C> {
    let Some(path) = path else { return Ok(C::default()) };
    let text = std::fs::read_to_string(path).with_context(|| format!("{}", path.display()))?;
    toml::from_str(&text).with_context(|| format!("{}: not a planner config", path.display()))
}

/// A field checkpoint folder opened for planning in a scene.
#[derive(Debug)]
pub struct FieldCheckpoint {
    /// The folder.
    pub dir: PathBuf,
    /// Its `field.toml`.
    pub meta: CheckpointMeta,
    /// Its field.
    pub evaluator: FieldEvaluator,
}

impl FieldCheckpoint {
    /// The checkpoint in `dir`, refused unless it was trained on `scene` (and, given a method,
    /// with that method's variant): [`check_checkpoint`].
    pub fn open(dir: &Path, scene: &Scene, method: Option<Method>) -> anyhow::Result<Self> {
        let meta = checkpoint::read_meta(dir)?;
        check_checkpoint(dir, &meta, scene, method)?;
        let evaluator = FieldEvaluator::load(dir)?;
        Ok(FieldCheckpoint { dir: dir.to_path_buf(), meta, evaluator })
    }
}

/// Whether the checkpoint `meta` of `dir` can plan in `scene` (it was trained on a scene of the
/// same digest) and, given a method, with that method (its variant is the method's): an error
/// naming the folder, the field and what to use instead otherwise.
pub fn check_checkpoint(
    dir: &Path,
    meta: &CheckpointMeta,
    scene: &Scene,
    method: Option<Method>,
) -> anyhow::Result<()> {
    if let Some(method) = method
        && method.variant() != Some(meta.variant)
    {
        let holds = Method::of_variant(meta.variant).name();
        bail!(
            "--planner {}: the checkpoint {} holds a `{holds}` field (field.toml variant); use \
             --planner {holds} or another checkpoint",
            method.name(),
            dir.display(),
        );
    }
    if scene.digest() != meta.scene_digest {
        bail!(
            "{}: trained on scene `{}`, which differs from the scene given (`{}`)",
            dir.display(),
            meta.scene,
            scene.name
        );
    }
    Ok(())
}

/// The field a method plans with in a run of the table: the checkpoint in the run's
/// `fields/<scene>-<method>/` for a field method, `None` for a sampling-based one.
pub fn method_field(
    run_dir: &Path,
    scene: &Scene,
    method: Method,
) -> anyhow::Result<Option<FieldEvaluator>> {
    if method.variant().is_none() {
        return Ok(None);
    }
    let dir = field_dir(run_dir, scene, method);
    let evaluator = FieldEvaluator::load(&dir)
        .with_context(|| format!("the {} field of {}", method.name(), scene.name))?;
    Ok(Some(evaluator))
}
