//! Reproduction profiles: the TOML files in `data/profiles/` that size a run of Table I.
//!
//! A profile names the scenes, the methods, the seen objects (the fields are trained on them)
//! and the unseen ones (held out, planned with the same fields), the dataset and training
//! settings of every field, the test cases and the planners' time limit.

use std::path::{Path, PathBuf};

use anyhow::{Context, bail};
use pomnetf_field::train::{TrainConfig, Variant};
use pomnetf_geometry::dataset::DatasetConfig;
use pomnetf_geometry::math::Real;
use pomnetf_geometry::object::builtin_object_names;
use pomnetf_geometry::sample::PairSamplerConfig;
use pomnetf_geometry::{CollisionModel, Object, Split};
use serde::{Deserialize, Serialize};

use crate::method::Method;

/// The dataset of each field.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DataSettings {
    /// Start/goal tuples per seen object.
    pub tuples_per_object: usize,
    /// Dataset seed.
    pub seed: u64,
}

/// The test cases of each scene.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CaseSettings {
    /// Cases per scene.
    pub per_scene: usize,
    /// Share of the cases drawn for unseen objects, in [0, 1] (0 when there are none).
    pub unseen_share: Real,
    /// Smallest translation between start and goal, meters.
    pub min_separation: Real,
    /// Seed of the cases.
    pub seed: u64,
    /// Whether the Panda must hold the object at each start and goal: some grasp with a
    /// collision-free IK solution there ([`pomnetf_plan::hold_at`]), not only its center
    /// within reach (the reachability map). Default: true.
    #[serde(default = "held_ends_default")]
    pub held_ends: bool,
    /// Where the ends lie. Default: `crossings`.
    #[serde(default)]
    pub ends: CaseEnds,
    /// With `ends = "crossings"`: the least share of the cases whose object turns by 90
    /// degrees or more between start and goal, in [0, 1]. Default: 0.5.
    #[serde(default = "turn_share_default")]
    pub turn_share: Real,
}

/// Where a profile's case ends lie.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum CaseEnds {
    /// In the two regions of one of the scene's crossings, the straight carry blocked
    /// ([`crate::cases::crossing_queries`]); a scene that declares no crossings takes
    /// `anywhere`.
    #[default]
    Crossings,
    /// Rests anywhere on the scene's supports ([`crate::cases::random_queries_where`]).
    Anywhere,
}

fn held_ends_default() -> bool {
    true
}

fn turn_share_default() -> Real {
    0.5
}

/// Per-method step counts of a profile (`[train_steps]`); unset ones train `train.steps`.
#[derive(Debug, Clone, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, rename_all = "kebab-case")]
pub struct TrainSteps {
    /// POM-NeTF's steps.
    pub pom_netf: Option<usize>,
    /// P-NTFields' steps.
    pub p_ntfields: Option<usize>,
    /// NTFields' steps.
    pub ntfields: Option<usize>,
}

impl TrainSteps {
    /// The steps of `variant`, if set.
    pub fn of(&self, variant: Variant) -> Option<usize> {
        match variant {
            Variant::PomNetf => self.pom_netf,
            Variant::PNtfields => self.p_ntfields,
            Variant::Ntfields => self.ntfields,
        }
    }
}

/// The planners' settings.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PlanningSettings {
    /// Wall-clock limit of one planner call, seconds.
    pub time_limit_s: Real,
}

/// A reproduction profile (`data/profiles/<name>.toml`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Profile {
    /// Its name (`quick`, `smoke`, `paper`).
    pub name: String,
    /// Built-in scene names or scene TOML files.
    pub scenes: Vec<String>,
    /// The methods to run.
    pub methods: Vec<Method>,
    /// The objects the fields are trained on: built-in names, or `seen` / `unseen` / `all`.
    pub seen_objects: Vec<String>,
    /// Held-out objects, planned with the same fields (same forms).
    #[serde(default)]
    pub unseen_objects: Vec<String>,
    /// The dataset of each field.
    pub data: DataSettings,
    /// The trainer of each field (unset keys take [`TrainConfig::default`]; the variant is the
    /// method's).
    #[serde(default)]
    pub train: TrainConfig,
    /// Per field method, a step count other than `train.steps` (`[train_steps]`, keys
    /// `pom-netf`, `p-ntfields`, `ntfields`): a method whose steps cost more may train fewer
    /// (Table II then derives its hours at the common count). Default: none.
    #[serde(default)]
    pub train_steps: TrainSteps,
    /// The test cases.
    pub cases: CaseSettings,
    /// The planners.
    pub planning: PlanningSettings,
}

impl Profile {
    /// The profile in `path`, checked.
    pub fn load(path: &Path) -> anyhow::Result<Profile> {
        let text = std::fs::read_to_string(path).with_context(|| format!("{}", path.display()))?;
        let profile: Profile = toml::from_str(&text)
            .with_context(|| format!("{}: not a reproduction profile", path.display()))?;
        profile.check().with_context(|| format!("{}", path.display()))?;
        Ok(profile)
    }

    /// The built-in profile `name` (`data/profiles/<name>.toml` of this repository) or a path.
    pub fn resolve(name_or_path: &str) -> anyhow::Result<Profile> {
        let path = Path::new(name_or_path);
        if path.extension().is_some() || path.exists() {
            return Profile::load(path);
        }
        let builtin = profiles_dir().join(format!("{name_or_path}.toml"));
        if !builtin.exists() {
            bail!("--profile {name_or_path}: no such file and no built-in profile of that name");
        }
        Profile::load(&builtin)
    }

    /// Refuses a profile that cannot run.
    pub fn check(&self) -> anyhow::Result<()> {
        if self.scenes.is_empty() {
            bail!("scenes: at least one scene");
        }
        if self.methods.is_empty() {
            bail!("methods: at least one method");
        }
        if self.seen_objects.is_empty() {
            bail!("seen_objects: at least one object");
        }
        if self.data.tuples_per_object == 0 {
            bail!("data.tuples_per_object: at least 1");
        }
        if self.cases.per_scene == 0 {
            bail!("cases.per_scene: at least 1");
        }
        let share = self.cases.unseen_share;
        if !(0.0..=1.0).contains(&share) {
            bail!("cases.unseen_share = {share}: must lie in [0, 1]");
        }
        let turn = self.cases.turn_share;
        if !(0.0..=1.0).contains(&turn) {
            bail!("cases.turn_share = {turn}: must lie in [0, 1]");
        }
        let sep = self.cases.min_separation;
        if !(sep.is_finite() && sep >= 0.0) {
            bail!("cases.min_separation = {sep}: must be finite and at least 0");
        }
        let limit = self.planning.time_limit_s;
        if !(limit.is_finite() && limit > 0.0) {
            bail!("planning.time_limit_s = {limit}: must be positive");
        }
        if self.train.max_seconds.is_nan() || self.train.max_seconds <= 0.0 || self.train.steps == 0
        {
            bail!("train: steps and max_seconds must be positive");
        }
        for (what, steps) in [
            ("pom-netf", self.train_steps.pom_netf),
            ("p-ntfields", self.train_steps.p_ntfields),
            ("ntfields", self.train_steps.ntfields),
        ] {
            if steps == Some(0) {
                bail!("train_steps.{what}: at least 1");
            }
        }
        Ok(())
    }

    /// This profile with every field method's steps at most `max_steps` and at most
    /// `max_cases` cases per scene, named `<name>-capped` (its artefacts apart from the
    /// profile's own): a smoke of the profile's stages at its other sizes.
    pub fn capped(
        &self,
        max_steps: Option<usize>,
        max_cases: Option<usize>,
    ) -> anyhow::Result<Profile> {
        let mut p = self.clone();
        p.name = format!("{}-capped", self.name);
        if let Some(cap) = max_steps {
            p.train.steps = p.train.steps.min(cap);
            for steps in [
                &mut p.train_steps.pom_netf,
                &mut p.train_steps.p_ntfields,
                &mut p.train_steps.ntfields,
            ] {
                *steps = steps.map(|s| s.min(cap));
            }
        }
        if let Some(cap) = max_cases {
            p.cases.per_scene = p.cases.per_scene.min(cap);
        }
        p.check()?;
        Ok(p)
    }

    /// The trainer of `variant`'s fields.
    pub fn train_config(&self, variant: Variant) -> TrainConfig {
        let steps = self.train_steps.of(variant).unwrap_or(self.train.steps);
        TrainConfig { variant, steps, ..self.train.clone() }
    }

    /// The dataset of every field (the default pair sampler).
    pub fn data_config(&self) -> DatasetConfig {
        DatasetConfig {
            tuples_per_object: self.data.tuples_per_object,
            seed: self.data.seed,
            sampler: PairSamplerConfig::default(),
        }
    }
}

/// The folder name of a run of `profile` under `target/pomnetf/`: the profile's name, and for a
/// run on other meshes (`--objects-dir DIR`) `<name>-<DIR's last component>` (e.g.
/// `quick-ycb`), so that it keeps its artefacts apart from the profile's own run.
pub fn run_name(profile: &Profile, objects_dir: Option<&Path>) -> String {
    match objects_dir.and_then(|d| d.file_name()) {
        Some(dir) => format!("{}-{}", profile.name, dir.to_string_lossy()),
        None => profile.name.clone(),
    }
}

/// `data/profiles` of this repository.
pub fn profiles_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../data/profiles")
}

/// The objects a profile names: built-in names, or `seen` / `unseen` / `all`; with `mesh_dir`,
/// each name is read from `<mesh_dir>/<name>.obj` (the real YCB meshes, convex hull) instead
/// of its embedded model.
pub fn resolve_objects(names: &[String], mesh_dir: Option<&Path>) -> anyhow::Result<Vec<Object>> {
    let mut expanded = Vec::new();
    for name in names {
        let split = match name.as_str() {
            "seen" => Some(Some(Split::Seen)),
            "unseen" => Some(Some(Split::Unseen)),
            "all" => Some(None),
            _ => None,
        };
        match split {
            Some(split) => expanded.extend(
                builtin_object_names()?
                    .into_iter()
                    .filter(|(_, s)| split.is_none_or(|want| *s == want))
                    .map(|(n, _)| n),
            ),
            None => expanded.push(name.clone()),
        }
    }
    expanded
        .iter()
        .map(|name| match mesh_dir {
            Some(dir) => {
                let path = dir.join(format!("{name}.obj"));
                Object::from_mesh_file(&path, &CollisionModel::ConvexHull)
                    .with_context(|| format!("object `{name}` from {}", dir.display()))
            }
            None => Object::builtin(name).with_context(|| format!("object `{name}`")),
        })
        .collect()
}

#[cfg(test)]
mod tests;
