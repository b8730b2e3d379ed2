//! The grasp cache: one JSON file per object, keyed by the object's geometry, the gripper, the
//! sampler config and the seed (format in `docs/formats.md`), through the workspace's one cache
//! rule ([`pomnetf_geometry::cache`]).

use std::path::{Path, PathBuf};

use nalgebra::{Quaternion, Vector3};
use pomnetf_geometry::Object;
use pomnetf_geometry::cache::{Artefact, Stamp, Status, file_stem};
use pomnetf_geometry::math::{Isometry3, Point3, Real, Translation3, UnitQuaternion};
use serde::{Deserialize, Serialize};

use super::{Grasp, GraspConfig, Gripper, sample_grasps_seeded};
use crate::error::{Error, Result};

/// The cache file's `schema`.
const SCHEMA: u32 = 1;

/// Bumped whenever the sampler's algorithm changes what it returns, so that old files go stale.
const SAMPLER_VERSION: u32 = 2;

/// Grasps from [`cached_grasps`](super::cached_grasps), and what happened to the cache file.
#[derive(Debug, Clone)]
pub struct CachedGrasps {
    /// The grasps, best first.
    pub grasps: Vec<Grasp>,
    /// The cache file.
    pub path: PathBuf,
    /// Whether the file was reused, created or replaced (and why: what changed).
    pub status: Status,
}

/// The key of a cache file: the object's `digest()` and a digest of the gripper, the config,
/// the seed and the sampler's version, as `<16 hex digits>-<16 hex digits>`.
pub fn cache_key(object: &Object, gripper: &Gripper, cfg: &GraspConfig, seed: u64) -> String {
    let settings = format!("sampler {SAMPLER_VERSION}|{gripper:?}|{cfg:?}|seed {seed}");
    format!("{}-{}", object.digest(), pomnetf_geometry::cache::digest_hex(settings.as_bytes()))
}

/// The cache file of `object` in `cache_dir`: `<name>.grasps.json`, with the characters of the
/// object's name other than ASCII letters, digits, `-`, `_` and `.` replaced by `_`.
pub fn cache_path(cache_dir: &Path, object: &Object) -> PathBuf {
    cache_dir.join(format!("{}.grasps.json", file_stem(&object.name)))
}

/// What a cache file was sampled from, as the file states it: its `key` ([`cache_key`],
/// which decides) and the inputs the key digests, so that a stale file says which changed.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
struct GraspKey {
    key: String,
    object_digest: String,
    seed: u64,
    gripper: GripperRecord,
    config: GraspConfig,
}

/// The cache file (`key`, `object_digest`, `seed`, `gripper` and `config` make the
/// [`GraspKey`]).
#[derive(Debug, Serialize, Deserialize)]
struct CacheFile {
    schema: u32,
    key: String,
    object: String,
    object_digest: String,
    seed: u64,
    gripper: GripperRecord,
    config: GraspConfig,
    grasps: Vec<GraspRecord>,
}

/// The gripper's numbers, for the reader of a cache file (the key holds their digest).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
struct GripperRecord {
    max_opening: Real,
    palm_half_extents: [Real; 3],
    palm_center: [Real; 3],
    finger_half_extents: [Real; 3],
    finger_center_z: Real,
}

/// One grasp, object frame.
#[derive(Debug, Serialize, Deserialize)]
struct GraspRecord {
    position: [Real; 3],
    quaternion_wxyz: [Real; 4],
    width: Real,
    opening: Real,
    score: Real,
    contacts: [[Real; 3]; 2],
    contact_angles: [Real; 2],
    com_distance: Real,
}

/// The cache file of `object` and the stamp it must carry for these inputs.
fn artefact(
    cache_dir: &Path,
    object: &Object,
    gripper: &Gripper,
    cfg: &GraspConfig,
    seed: u64,
) -> Artefact<GraspKey> {
    let key = GraspKey {
        key: cache_key(object, gripper, cfg, seed),
        object_digest: object.digest(),
        seed,
        gripper: GripperRecord::of(gripper),
        config: cfg.clone(),
    };
    Artefact::new(cache_path(cache_dir, object), SCHEMA, key)
}

fn decode(bytes: &[u8]) -> std::result::Result<(Stamp<GraspKey>, Vec<Grasp>), String> {
    let file: CacheFile =
        serde_json::from_slice(bytes).map_err(|e| format!("not a grasp cache: {e}"))?;
    let grasps = file.grasps.iter().map(GraspRecord::to_grasp).collect();
    let key = GraspKey {
        key: file.key,
        object_digest: file.object_digest,
        seed: file.seed,
        gripper: file.gripper,
        config: file.config,
    };
    Ok((Stamp { schema: file.schema, key }, grasps))
}

fn encode(object: &Object, stamp: &Stamp<GraspKey>, grasps: &[Grasp]) -> Vec<u8> {
    let key = &stamp.key;
    let file = CacheFile {
        schema: stamp.schema,
        key: key.key.clone(),
        object: object.name.clone(),
        object_digest: key.object_digest.clone(),
        seed: key.seed,
        gripper: key.gripper.clone(),
        config: key.config.clone(),
        grasps: grasps.iter().map(GraspRecord::of).collect(),
    };
    serde_json::to_vec(&file).expect("finite numbers serialize")
}

pub(super) fn load_or_sample(
    cache_dir: &Path,
    object: &Object,
    gripper: &Gripper,
    cfg: &GraspConfig,
    seed: u64,
) -> Result<CachedGrasps> {
    let artefact = artefact(cache_dir, object, gripper, cfg, seed);
    let (grasps, status) = artefact.get_or_make::<_, Error>(
        decode,
        || Ok(sample_grasps_seeded(object, gripper, cfg, seed)),
        |stamp, grasps| encode(object, stamp, grasps),
    )?;
    Ok(CachedGrasps { grasps, path: artefact.path, status })
}

pub(super) fn load(
    cache_dir: &Path,
    object: &Object,
    gripper: &Gripper,
    cfg: &GraspConfig,
    seed: u64,
) -> Result<CachedGrasps> {
    let artefact = artefact(cache_dir, object, gripper, cfg, seed);
    let grasps = artefact.load(decode)?;
    Ok(CachedGrasps { grasps, path: artefact.path, status: Status::Reused })
}

impl GripperRecord {
    fn of(gripper: &Gripper) -> GripperRecord {
        let array = |v: &Vector3<Real>| [v.x, v.y, v.z];
        GripperRecord {
            max_opening: gripper.max_opening,
            palm_half_extents: array(&gripper.palm_half_extents),
            palm_center: array(&gripper.palm_center),
            finger_half_extents: array(&gripper.finger_half_extents),
            finger_center_z: gripper.finger_center_z,
        }
    }
}

impl GraspRecord {
    fn of(grasp: &Grasp) -> GraspRecord {
        let t = grasp.obj_from_grasp.translation.vector;
        let q = grasp.obj_from_grasp.rotation;
        let point = |p: &Point3<Real>| [p.x, p.y, p.z];
        GraspRecord {
            position: [t.x, t.y, t.z],
            quaternion_wxyz: [q.w, q.i, q.j, q.k],
            width: grasp.width,
            opening: grasp.opening,
            score: grasp.score,
            contacts: [point(&grasp.contacts[0]), point(&grasp.contacts[1])],
            contact_angles: grasp.contact_angles,
            com_distance: grasp.com_distance,
        }
    }

    fn to_grasp(&self) -> Grasp {
        let [w, i, j, k] = self.quaternion_wxyz;
        let [x, y, z] = self.position;
        // The stored quaternion was a unit one; renormalizing guards against edited files.
        let rotation = UnitQuaternion::from_quaternion(Quaternion::new(w, i, j, k));
        Grasp {
            obj_from_grasp: Isometry3::from_parts(Translation3::new(x, y, z), rotation),
            width: self.width,
            opening: self.opening,
            score: self.score,
            contacts: self.contacts.map(Point3::from),
            contact_angles: self.contact_angles,
            com_distance: self.com_distance,
        }
    }
}
