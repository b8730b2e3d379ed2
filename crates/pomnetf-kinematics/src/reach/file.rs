//! The map's cache file (`reach-<scene>-<robot>.bin`, `docs/formats.md`) through the
//! workspace's one cache rule ([`pomnetf_geometry::cache`]): the line `pomnetf-reach <schema>`,
//! a JSON header with the [`CacheKey`], then one byte per node.

use std::io::Write as _;
use std::path::{Path, PathBuf};

use pomnetf_geometry::Scene;
use pomnetf_geometry::cache::{Artefact, CacheError, Miss, Stamp, Status, file_stem};
use pomnetf_geometry::math::{Point3, Real, Vector3};
use pomnetf_geometry::progress::Progress;
use serde::{Deserialize, Serialize};

use super::{CacheKey, Lookup, ReachConfig, ReachMap, cache_key};
use crate::error::{Error, Result};
use crate::robot::Robot;

/// The first line of a cache file is this word and the file's schema.
const MAGIC: &str = "pomnetf-reach";

/// The schema of the map files (`docs/formats.md`).
const SCHEMA: u32 = 1;

#[derive(Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct Header {
    key: CacheKey,
    min: [Real; 3],
    step: [Real; 3],
    dims: [usize; 3],
    reachable_share: Real,
    build_seconds: f64,
}

impl ReachMap {
    /// The map from the cache file for this robot and scene in `cache_dir`, or built (and
    /// written there atomically) when the file is missing, stale or unreadable; the status
    /// says which, and for a replaced file why (`stale: resolution changed`).
    pub fn load_or_build(
        robot: &Robot,
        scene: &Scene,
        cfg: &ReachConfig,
        cache_dir: &Path,
        progress: &dyn Progress,
    ) -> Result<(ReachMap, Status)> {
        cfg.check().map_err(|e| e.within("reach"))?;
        let artefact = ReachMap::artefact(robot, scene, cfg, cache_dir);
        let (mut map, status) = artefact.get_or_make(
            decode,
            || ReachMap::build(robot, scene, cfg, progress),
            |_, map: &ReachMap| map.encode(),
        )?;
        map.lookup = cfg.lookup;
        Ok((map, status))
    }

    /// The map from the cache file for this robot and scene in `cache_dir`, never built: an
    /// error naming the file when it is missing or unreadable, or stale (saying what changed).
    pub fn load_cached(
        robot: &Robot,
        scene: &Scene,
        cfg: &ReachConfig,
        cache_dir: &Path,
    ) -> Result<ReachMap> {
        cfg.check().map_err(|e| e.within("reach"))?;
        let mut map = ReachMap::artefact(robot, scene, cfg, cache_dir).load(decode)?;
        map.lookup = cfg.lookup;
        Ok(map)
    }

    /// The cache file of a robot and scene in `cache_dir`: `reach-<scene>-<robot>.bin`, the
    /// names made safe by [`file_stem`].
    pub fn cache_path(robot: &Robot, scene: &Scene, cache_dir: &Path) -> PathBuf {
        cache_dir.join(format!("reach-{}-{}.bin", file_stem(&scene.name), file_stem(robot.name())))
    }

    /// The cache file and the stamp it must carry for these inputs.
    fn artefact(
        robot: &Robot,
        scene: &Scene,
        cfg: &ReachConfig,
        cache_dir: &Path,
    ) -> Artefact<CacheKey> {
        let path = ReachMap::cache_path(robot, scene, cache_dir);
        Artefact::new(path, SCHEMA, cache_key(robot, scene, cfg))
    }

    /// Writes the map (atomically: a temporary file in the same folder, renamed).
    pub fn write(&self, path: &Path) -> Result<()> {
        pomnetf_geometry::cache::write_atomic(path, &self.encode())
            .map_err(|source| Error::Io { path: path.to_path_buf(), source })
    }

    /// Reads a map written by [`ReachMap::write`], whatever its key.
    pub fn read(path: &Path) -> Result<ReachMap> {
        let bytes =
            std::fs::read(path).map_err(|source| Error::Io { path: path.to_path_buf(), source })?;
        let (_, map) = decode(&bytes).map_err(|reason| CacheError {
            path: path.to_path_buf(),
            miss: Miss::Unreadable(reason),
        })?;
        Ok(map)
    }

    /// The file's bytes: the line `pomnetf-reach <schema>`, the JSON header, the values.
    fn encode(&self) -> Vec<u8> {
        let header = Header {
            key: self.key.clone(),
            min: self.min.coords.into(),
            step: self.step.into(),
            dims: self.dims,
            reachable_share: self.reachable_share(),
            build_seconds: self.build_seconds,
        };
        let mut bytes = Vec::with_capacity(self.values.len() + 512);
        writeln!(bytes, "{MAGIC} {SCHEMA}").expect("writing to memory");
        serde_json::to_writer(&mut bytes, &header).expect("the header serializes");
        bytes.push(b'\n');
        bytes.extend_from_slice(&self.values);
        bytes
    }
}

/// A map file's stamp (its schema from the first line, its key from the header) and the map.
fn decode(bytes: &[u8]) -> std::result::Result<(Stamp<CacheKey>, ReachMap), String> {
    let mut lines = bytes.splitn(3, |&b| b == b'\n');
    let schema = lines
        .next()
        .and_then(|line| std::str::from_utf8(line).ok())
        .and_then(|line| line.strip_prefix(MAGIC)?.strip_prefix(' ')?.parse::<u32>().ok())
        .ok_or_else(|| format!("not a reachability map (expected the line `{MAGIC} {SCHEMA}`)"))?;
    let header: Header = serde_json::from_slice(lines.next().unwrap_or_default())
        .map_err(|e| format!("bad header: {e}"))?;
    let values = lines.next().unwrap_or_default().to_vec();
    let n = header.dims.iter().product::<usize>();
    if values.len() != n || header.dims.iter().any(|&d| d < 2) {
        return Err(format!("{} values for a {:?} grid", values.len(), header.dims));
    }
    if values.iter().any(|&v| v > 1) {
        return Err("values other than 0 and 1".into());
    }
    let stamp = Stamp { schema, key: header.key.clone() };
    let map = ReachMap {
        lookup: Lookup::Trilinear,
        min: Point3::from(header.min),
        step: Vector3::from(header.step),
        dims: header.dims,
        values,
        key: header.key,
        build_seconds: header.build_seconds,
    };
    Ok((stamp, map))
}
