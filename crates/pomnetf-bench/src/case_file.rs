//! A scene's test cases as a run stores them (`cases/<scene>.json`): drawn once from the
//! profile's settings ([`crate::cases`]), kept while the header (scene, objects, reachability,
//! the hold check, the rest rule, the settings) is the one this build would draw them with,
//! and checked on reuse (every end a stable rest of its object).

use std::path::Path;

use anyhow::Context;
use pomnetf_geometry::math::Real;
use pomnetf_geometry::placement::{RestConfig, Rests};
use pomnetf_geometry::{Object, Pose, Reachability, Scene};
use pomnetf_kinematics::Robot;
use pomnetf_kinematics::grasp::Grasp;
use pomnetf_plan::{HoldConfig, hold_at};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

use crate::cases::{CrossingConfig, Query, crossing_queries, random_queries_where};
use crate::profile::{CaseEnds, CaseSettings};
use crate::run_dir::{cases_path, grasp_key};

/// A scene's test cases as stored in `cases/<scene>.json`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CaseFile {
    /// The scene's name.
    pub scene: String,
    /// `Scene::digest` of the scene.
    pub scene_digest: String,
    /// The reachability the poses were checked with ([`Reachability::identity`]).
    pub reachability: String,
    /// How the arm's hold at both ends was checked ([`CaseSettings::held_ends`]): the robot,
    /// the grasps and the check's settings, or `"not checked"`.
    pub held_ends: String,
    /// The stable-rest rule every end was drawn and checked with (`RestConfig`, debug form).
    #[serde(default)]
    pub rests: String,
    /// Where the ends were drawn: the scene's regions and crossings (debug form) and the
    /// straight carry's lift, or `"anywhere"`.
    #[serde(default)]
    pub ends: String,
    /// Object names (index order of `Query::object`) with their digests and whether seen.
    pub objects: Vec<CaseObject>,
    /// The settings they were drawn with.
    pub settings: CaseSettings,
    /// The cases.
    pub queries: Vec<Query>,
}

/// An object of a case file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CaseObject {
    /// Its name.
    pub name: String,
    /// `Object::digest`.
    pub digest: String,
    /// Whether the fields are trained on it.
    pub seen: bool,
}

/// The scene's cases: the stored ones when drawn from the same inputs, else drawn and stored.
/// `grasps` are those of `seen` then `unseen`, in order.
#[allow(clippy::too_many_arguments, reason = "the pipeline's state, passed down once")]
pub(crate) fn case_file(
    settings: &CaseSettings,
    out_dir: &Path,
    scene: &Scene,
    robot: &Robot,
    seen: &[Object],
    unseen: &[Object],
    grasps: &[Vec<Grasp>],
    reach: &dyn Reachability,
) -> anyhow::Result<CaseFile> {
    let hold = HoldConfig::default();
    let header = case_header(settings, scene, robot, seen, unseen, reach);
    let want = |queries| CaseFile { queries, ..header.clone() };
    let path = cases_path(out_dir, scene);
    if let Some(stored) = std::fs::read(&path)
        .ok()
        .and_then(|bytes| serde_json::from_slice::<CaseFile>(&bytes).ok())
        .filter(|c| *c == want(c.queries.clone()))
    {
        check_case_rests(&path, scene, seen, unseen, &stored)?;
        return Ok(stored);
    }
    let n_unseen = if unseen.is_empty() {
        0
    } else {
        (settings.per_scene as Real * settings.unseen_share).round() as usize
    };
    let n_seen = settings.per_scene - n_unseen;
    let seed = settings.seed;
    let crossing = CrossingConfig {
        turn_share: settings.turn_share,
        min_separation: settings.min_separation,
        ..CrossingConfig::default()
    };
    let draw = |objects: &[Object], grasps: &[Vec<Grasp>], n: usize, seed: u64| {
        let mut held = held_filter(scene, robot, objects, grasps, &hold, settings.held_ends, seed);
        if crossings(scene, settings) {
            crossing_queries(scene, objects, reach, n, seed, &crossing, &mut held)
        } else {
            random_queries_where(scene, objects, reach, n, seed, settings.min_separation, &mut held)
        }
    };
    let mut queries = draw(seen, grasps, n_seen, seed);
    queries.extend(
        draw(unseen, &grasps[seen.len()..], n_unseen, seed ^ 0x5eed)
            .into_iter()
            .map(|q| Query { object: q.object + seen.len(), ..q }),
    );
    let cases = want(queries);
    let text = serde_json::to_string_pretty(&cases).expect("cases serialize");
    std::fs::create_dir_all(path.parent().expect("a folder"))
        .with_context(|| format!("{}", path.display()))?;
    pomnetf_geometry::cache::write_atomic(&path, text.as_bytes())
        .with_context(|| format!("{}", path.display()))?;
    Ok(cases)
}

/// The cases file `case_file` stores for these inputs, without its queries: what a stored one
/// must match to be reused (or replayed).
pub(crate) fn case_header(
    settings: &CaseSettings,
    scene: &Scene,
    robot: &Robot,
    seen: &[Object],
    unseen: &[Object],
    reach: &dyn Reachability,
) -> CaseFile {
    let hold = HoldConfig::default();
    let held_ends = if settings.held_ends {
        // The grasps as `run` makes them (the cache's key names their inputs).
        let keys: Vec<String> = seen.iter().chain(unseen).map(grasp_key).collect();
        format!(
            "hold robot={} {} grasps={} ik={:?} collision={:?}",
            robot.name(),
            robot.digest(),
            keys.join(","),
            hold.ik,
            hold.collision
        )
    } else {
        "not checked".to_string()
    };
    let objects: Vec<CaseObject> = seen
        .iter()
        .map(|o| (o, true))
        .chain(unseen.iter().map(|o| (o, false)))
        .map(|(o, seen)| CaseObject { name: o.name.clone(), digest: o.digest(), seen })
        .collect();
    CaseFile {
        scene: scene.name.clone(),
        scene_digest: scene.digest(),
        reachability: reach.identity(),
        held_ends,
        rests: format!("{:?}", RestConfig::default()),
        ends: if crossings(scene, settings) {
            format!(
                "crossings {:?} of regions {:?}, lift {}",
                scene.crossings,
                scene.regions,
                CrossingConfig::default().lift
            )
        } else {
            "anywhere".to_string()
        },
        objects,
        settings: settings.clone(),
        queries: Vec::new(),
    }
}

/// Whether a scene's cases are drawn across its crossings.
fn crossings(scene: &Scene, settings: &CaseSettings) -> bool {
    settings.ends == CaseEnds::Crossings && !scene.crossings.is_empty()
}

/// Every end of `cases` must be a stable rest of its object (a case is a pick-and-place): a
/// clear error naming the file and the query otherwise.
fn check_case_rests(
    path: &Path,
    scene: &Scene,
    seen: &[Object],
    unseen: &[Object],
    cases: &CaseFile,
) -> anyhow::Result<()> {
    let objects: Vec<&Object> = seen.iter().chain(unseen).collect();
    for (i, q) in cases.queries.iter().enumerate() {
        let Some(object) = objects.get(q.object) else {
            anyhow::bail!("{}: queries[{i}].object {} names no object", path.display(), q.object);
        };
        let rests = Rests::new(object, &RestConfig::default())
            .with_context(|| format!("{}: queries[{i}]", path.display()))?;
        for (end, pose) in [("start", &q.start), ("goal", &q.goal)] {
            if let Err(why) = rests.rest_of(scene, object, pose) {
                anyhow::bail!(
                    "{}: queries[{i}].{end} is not a stable rest of `{}`: {why}",
                    path.display(),
                    object.name
                );
            }
        }
    }
    Ok(())
}

/// The case filter of [`CaseSettings::held_ends`] for `objects` (their grasps in `grasps`): true
/// when the check is off or the arm holds the object at the pose. The IK's restarts are seeded,
/// so the cases depend on the seed only.
fn held_filter<'a>(
    scene: &'a Scene,
    robot: &'a Robot,
    objects: &'a [Object],
    grasps: &'a [Vec<Grasp>],
    hold: &'a HoldConfig,
    on: bool,
    seed: u64,
) -> impl FnMut(usize, &Pose) -> bool + 'a {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    move |k, pose| {
        !on || hold_at(scene, &objects[k], robot, &grasps[k], pose, hold, &mut rng).is_some()
    }
}
