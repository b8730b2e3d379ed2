//! Training data for the field: per (scene, object), tuples (o, p_s, p_g, S*(p_s), S*(p_g)).
//!
//! - [`generate`]: draws the tuples in parallel chunks, each with its own seeded RNG, so the
//!   result depends on the seed only, never on the thread count.
//! - [`write()`] / [`read()`]: safetensors with a JSON header in its metadata; writes are atomic
//!   (a temporary file in the same folder, synced, then renamed).

use std::collections::HashMap;
use std::path::Path;

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use safetensors::{Dtype, SafeTensors, tensor::TensorView};
use serde::{Deserialize, Serialize};

use crate::check::{self, SettingError};
use crate::error::{DatasetErrorKind, Error, Result};
use crate::math::{Point3, Real};
use crate::object::{N_CLOUD_POINTS, Object};
use crate::pose::Pose;
use crate::progress::Progress;
use crate::reach::Reachability;
use crate::sample::{PairSamplerConfig, sample_pair};
use crate::scene::Scene;
use crate::speed::{SpeedSample, speed_batch};

/// The metadata key holding the JSON header.
pub const HEADER_KEY: &str = "pomnetf_dataset";

fn always_reachable() -> String {
    crate::reach::ALWAYS_REACHABLE.to_string()
}

/// Tuples drawn per parallel chunk (and per RNG stream).
const CHUNK: usize = 512;

/// What to generate.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct DatasetConfig {
    /// Tuples per object (the paper: 50 000).
    pub tuples_per_object: usize,
    /// The seed; the same seed and inputs give the same file.
    pub seed: u64,
    /// How pairs are drawn.
    #[serde(default)]
    pub sampler: PairSamplerConfig,
}

impl DatasetConfig {
    /// Checks every setting: at least one tuple per object, and the sampler's (under
    /// `sampler`).
    pub fn check(&self) -> Result<(), SettingError> {
        check::at_least("tuples_per_object", self.tuples_per_object, 1)?;
        self.sampler.check().map_err(|e| e.within("sampler"))
    }
}

/// The header stored beside the tensors: everything needed to tell whether a dataset is stale.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
pub struct DatasetHeader {
    /// Format version, 1.
    pub schema: u32,
    /// The scene's name.
    pub scene: String,
    /// Where the scene came from.
    pub scene_source: String,
    /// [`Scene::digest`] of the scene.
    pub scene_digest: String,
    /// Objects in index order.
    pub objects: Vec<ObjectEntry>,
    /// The reachability IK_r of S* ([`Reachability::identity`]; `always` in files written
    /// before it was recorded).
    #[serde(default = "always_reachable")]
    pub reachability: String,
    /// S* constants used: d_min, d_max (meters), s_const.
    pub d_min: Real,
    /// See `d_min`.
    pub d_max: Real,
    /// See `d_min`.
    pub s_const: Real,
    /// The generation settings.
    pub config: DatasetConfig,
    /// Total tuples.
    pub n_tuples: usize,
    /// Share of starts that are valid (free and reachable).
    pub valid_start_fraction: Real,
    /// Share of goals that are valid.
    pub valid_goal_fraction: Real,
    /// The generator, `pomnetf-geometry <version>`.
    pub generator: String,
}

/// One object of a dataset.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
pub struct ObjectEntry {
    /// Its index `o` in the tuples.
    pub index: u32,
    /// Its name.
    pub name: String,
    /// Where it came from.
    pub source: String,
    /// [`Object::digest`] of its geometry.
    pub digest: String,
}

/// A generated dataset in memory: column vectors of equal length, plus one point cloud per
/// object.
#[derive(Debug, Clone, PartialEq)]
pub struct Dataset {
    /// What it is.
    pub header: DatasetHeader,
    /// Object index per tuple.
    pub object_index: Vec<u32>,
    /// Start poses.
    pub starts: Vec<Pose>,
    /// Goal poses.
    pub goals: Vec<Pose>,
    /// S*, clearance and IK_r at each start.
    pub at_start: Vec<SpeedSample>,
    /// S*, clearance and IK_r at each goal.
    pub at_goal: Vec<SpeedSample>,
    /// The 64-point cloud of each object, object frame.
    pub clouds: Vec<Vec<Point3<Real>>>,
}

impl Dataset {
    /// Number of tuples.
    pub fn len(&self) -> usize {
        self.starts.len()
    }

    /// True when there are no tuples.
    pub fn is_empty(&self) -> bool {
        self.starts.is_empty()
    }
}

/// Generates `cfg.tuples_per_object` tuples for each object, reporting to `progress` one stage
/// `gen-data <scene>` of as many units as tuples, advanced chunk by chunk.
pub fn generate(
    scene: &Scene,
    objects: &[Object],
    reach: &(impl Reachability + ?Sized),
    cfg: &DatasetConfig,
    progress: &dyn Progress,
) -> Dataset {
    let n_per = cfg.tuples_per_object;
    let n_chunks_per = n_per.div_ceil(CHUNK);
    let total = n_per * objects.len();
    progress.start(&format!("gen-data {}", scene.name), total as u64);

    let jobs: Vec<(usize, usize)> =
        (0..objects.len()).flat_map(|o| (0..n_chunks_per).map(move |c| (o, c))).collect();
    let run = |&(o, c): &(usize, usize)| {
        let n = CHUNK.min(n_per - c * CHUNK);
        let mut rng = ChaCha8Rng::seed_from_u64(stream_seed(cfg.seed, o as u64, c as u64));
        let object = &objects[o];
        let (starts, goals): (Vec<Pose>, Vec<Pose>) =
            (0..n).map(|_| sample_pair(scene, object, &cfg.sampler, &mut rng)).unzip();
        let mut at_start = vec![SpeedSample::default(); n];
        let mut at_goal = vec![SpeedSample::default(); n];
        let mut scratch = Vec::with_capacity(n);
        speed_batch(scene, object, reach, &starts, &mut at_start, &mut scratch);
        speed_batch(scene, object, reach, &goals, &mut at_goal, &mut scratch);
        progress.advance(n as u64);
        (o as u32, starts, goals, at_start, at_goal)
    };
    #[cfg(feature = "parallel")]
    let chunks: Vec<_> = {
        use rayon::prelude::*;
        jobs.par_iter().map(run).collect()
    };
    #[cfg(not(feature = "parallel"))]
    let chunks: Vec<_> = jobs.iter().map(run).collect();
    progress.finish();

    let mut res = Dataset {
        header: DatasetHeader {
            schema: 1,
            scene: scene.name.clone(),
            scene_source: scene.source.display().to_string(),
            scene_digest: scene.digest(),
            objects: objects
                .iter()
                .enumerate()
                .map(|(i, o)| ObjectEntry {
                    index: i as u32,
                    name: o.name.clone(),
                    source: o.source.display().to_string(),
                    digest: o.digest(),
                })
                .collect(),
            reachability: reach.identity(),
            d_min: scene.speed.d_min,
            d_max: scene.speed.d_max,
            s_const: scene.speed.s_const,
            config: cfg.clone(),
            n_tuples: total,
            valid_start_fraction: 0.0,
            valid_goal_fraction: 0.0,
            generator: format!("pomnetf-geometry {}", env!("CARGO_PKG_VERSION")),
        },
        object_index: Vec::with_capacity(total),
        starts: Vec::with_capacity(total),
        goals: Vec::with_capacity(total),
        at_start: Vec::with_capacity(total),
        at_goal: Vec::with_capacity(total),
        clouds: objects.iter().map(|o| o.cloud().to_vec()).collect(),
    };
    for (o, starts, goals, at_start, at_goal) in chunks {
        res.object_index.extend(std::iter::repeat_n(o, starts.len()));
        res.starts.extend(starts);
        res.goals.extend(goals);
        res.at_start.extend(at_start);
        res.at_goal.extend(at_goal);
    }
    let share = |v: &[SpeedSample]| {
        v.iter().filter(|s| s.is_valid()).count() as Real / v.len().max(1) as Real
    };
    res.header.valid_start_fraction = share(&res.at_start);
    res.header.valid_goal_fraction = share(&res.at_goal);
    res
}

/// A seed per (object, chunk) stream, mixed by SplitMix64 so that nearby inputs give unrelated
/// streams.
fn stream_seed(seed: u64, object: u64, chunk: u64) -> u64 {
    let mut z = seed
        ^ object.wrapping_mul(0x9E37_79B9_7F4A_7C15)
        ^ chunk.wrapping_mul(0xD1B5_4A32_D192_ED03);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

fn f64_bytes(values: impl Iterator<Item = Real>) -> Vec<u8> {
    values.flat_map(|v| v.to_le_bytes()).collect()
}

/// Writes `dataset` to `path` atomically as safetensors.
pub fn write(path: &Path, dataset: &Dataset) -> Result<()> {
    let n = dataset.len();
    let io = |source: std::io::Error| Error::Io { path: path.to_path_buf(), source };
    let poses = |v: &[Pose]| f64_bytes(v.iter().flat_map(|p| p.to_array()));
    let column = |v: &[SpeedSample], f: fn(&SpeedSample) -> Real| f64_bytes(v.iter().map(f));
    let buffers: Vec<(&'static str, Dtype, Vec<usize>, Vec<u8>)> = vec![
        (
            "object_index",
            Dtype::U32,
            vec![n],
            dataset.object_index.iter().flat_map(|v| v.to_le_bytes()).collect(),
        ),
        ("start", Dtype::F64, vec![n, 6], poses(&dataset.starts)),
        ("goal", Dtype::F64, vec![n, 6], poses(&dataset.goals)),
        ("speed_start", Dtype::F64, vec![n], column(&dataset.at_start, |s| s.speed)),
        ("speed_goal", Dtype::F64, vec![n], column(&dataset.at_goal, |s| s.speed)),
        ("distance_start", Dtype::F64, vec![n], column(&dataset.at_start, |s| s.distance)),
        ("distance_goal", Dtype::F64, vec![n], column(&dataset.at_goal, |s| s.distance)),
        ("reach_start", Dtype::F64, vec![n], column(&dataset.at_start, |s| s.reach)),
        ("reach_goal", Dtype::F64, vec![n], column(&dataset.at_goal, |s| s.reach)),
        (
            "clouds",
            Dtype::F64,
            vec![dataset.clouds.len(), N_CLOUD_POINTS, 3],
            f64_bytes(dataset.clouds.iter().flatten().flat_map(|p| [p.x, p.y, p.z])),
        ),
    ];
    let mut views = Vec::with_capacity(buffers.len());
    for (name, dtype, shape, bytes) in &buffers {
        let view = TensorView::new(*dtype, shape.clone(), bytes).map_err(|e| Error::Dataset {
            path: path.to_path_buf(),
            kind: DatasetErrorKind::Tensor { name, message: e.to_string() },
        })?;
        views.push((*name, view));
    }
    let header = serde_json::to_string(&dataset.header).expect("the header serializes");
    let metadata = HashMap::from([(HEADER_KEY.to_string(), header)]);
    let bytes = safetensors::serialize(views, Some(metadata)).map_err(|e| Error::Dataset {
        path: path.to_path_buf(),
        kind: DatasetErrorKind::Tensors(e.to_string()),
    })?;
    crate::cache::write_atomic(path, &bytes).map_err(io)
}

/// Reads a dataset written by [`write()`].
pub fn read(path: &Path) -> Result<Dataset> {
    let bytes =
        std::fs::read(path).map_err(|source| Error::Io { path: path.to_path_buf(), source })?;
    let bad = |kind: DatasetErrorKind| Error::Dataset { path: path.to_path_buf(), kind };
    let (_, metadata) = SafeTensors::read_metadata(&bytes)
        .map_err(|e| bad(DatasetErrorKind::NotSafetensors(e.to_string())))?;
    let header_json = metadata
        .metadata()
        .as_ref()
        .and_then(|m| m.get(HEADER_KEY))
        .ok_or_else(|| bad(DatasetErrorKind::NoHeader { key: HEADER_KEY }))?;
    let header: DatasetHeader = serde_json::from_str(header_json)
        .map_err(|e| bad(DatasetErrorKind::Header(e.to_string())))?;
    if header.schema != 1 {
        return Err(bad(DatasetErrorKind::Schema { found: header.schema, reads: 1 }));
    }
    let tensors = SafeTensors::deserialize(&bytes)
        .map_err(|e| bad(DatasetErrorKind::Tensors(e.to_string())))?;
    let n = header.n_tuples;
    let get = |name: &'static str, dtype: Dtype, shape: &[usize]| -> Result<Vec<u8>> {
        let t = tensors
            .tensor(name)
            .map_err(|e| bad(DatasetErrorKind::Tensor { name, message: e.to_string() }))?;
        if t.dtype() != dtype || t.shape() != shape {
            return Err(bad(DatasetErrorKind::TensorShape {
                name,
                found: format!("{:?} {:?}", t.dtype(), t.shape()),
                expected: format!("{dtype:?} {shape:?}"),
            }));
        }
        Ok(t.data().to_vec())
    };
    let f64s = |b: Vec<u8>| -> Vec<Real> {
        b.chunks_exact(8).map(|c| Real::from_le_bytes(c.try_into().expect("8 bytes"))).collect()
    };
    let poses = |v: Vec<Real>| -> Vec<Pose> {
        v.chunks_exact(6)
            .map(|c| Pose { x: c[0], y: c[1], z: c[2], roll: c[3], pitch: c[4], yaw: c[5] })
            .collect()
    };
    let samples = |speed: Vec<Real>, distance: Vec<Real>, reach: Vec<Real>| -> Vec<SpeedSample> {
        speed
            .into_iter()
            .zip(distance)
            .zip(reach)
            .map(|((speed, distance), reach)| SpeedSample { distance, reach, speed })
            .collect()
    };
    let object_index: Vec<u32> = get("object_index", Dtype::U32, &[n])?
        .chunks_exact(4)
        .map(|c| u32::from_le_bytes(c.try_into().expect("4 bytes")))
        .collect();
    let n_objects = header.objects.len();
    if let Some(bad_index) = object_index.iter().find(|&&o| o as usize >= n_objects) {
        return Err(bad(DatasetErrorKind::ObjectIndex { index: *bad_index, n_objects }));
    }
    let clouds = f64s(get("clouds", Dtype::F64, &[n_objects, N_CLOUD_POINTS, 3])?)
        .chunks_exact(N_CLOUD_POINTS * 3)
        .map(|c| c.chunks_exact(3).map(|p| Point3::new(p[0], p[1], p[2])).collect())
        .collect();
    Ok(Dataset {
        object_index,
        starts: poses(f64s(get("start", Dtype::F64, &[n, 6])?)),
        goals: poses(f64s(get("goal", Dtype::F64, &[n, 6])?)),
        at_start: samples(
            f64s(get("speed_start", Dtype::F64, &[n])?),
            f64s(get("distance_start", Dtype::F64, &[n])?),
            f64s(get("reach_start", Dtype::F64, &[n])?),
        ),
        at_goal: samples(
            f64s(get("speed_goal", Dtype::F64, &[n])?),
            f64s(get("distance_goal", Dtype::F64, &[n])?),
            f64s(get("reach_goal", Dtype::F64, &[n])?),
        ),
        clouds,
        header,
    })
}

#[cfg(test)]
mod tests;
