//! Artefact caches: one rule for every file the workspace computes once and reuses (grasps,
//! reachability maps, datasets, trained fields, benchmark results).
//!
//! A cache file carries a [`Stamp`]: the `schema` of its format (bumped when the format
//! changes) and a `key` naming every input it was computed from (digests of the object, scene,
//! robot, settings, seeds, the code's version where the algorithm changed). An [`Artefact`]
//! is the file's path with the stamp this build wants; [`Artefact::lookup`] reads the file and
//! says whether it can be reused or why not ([`Miss`], naming the key's fields that changed),
//! [`Artefact::get_or_make`] computes and stores it when it cannot, and every write is atomic
//! ([`write_atomic`]): a file holds the old content or the new one, never a partial one.
//!
//! Keys are plain serde structs; what changed between two keys is the list of their top-level
//! fields that differ, so a stale file is reported as `stale: robot, resolution changed`.

use std::io::Write;
use std::path::{Path, PathBuf};

use serde::Serialize;
use serde::de::DeserializeOwned;

/// The schema and key a cache file was written with.
#[derive(Debug, Clone, PartialEq, Serialize, serde::Deserialize)]
pub struct Stamp<K> {
    /// The file format's version.
    pub schema: u32,
    /// The inputs it was computed from.
    pub key: K,
}

/// A cache file and the stamp this build wants of it.
#[derive(Debug, Clone)]
pub struct Artefact<K> {
    /// The file.
    pub path: PathBuf,
    /// What the file must carry to be reused.
    pub stamp: Stamp<K>,
}

/// Why a cache file was not reused.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum Miss {
    /// There is no file.
    #[error("missing")]
    Absent,
    /// The file could not be read or decoded.
    #[error("unreadable: {0}")]
    Unreadable(String),
    /// The file is of another format version.
    #[error("schema {found}, this build reads {expected}")]
    Schema {
        /// The file's schema.
        found: u32,
        /// This build's.
        expected: u32,
    },
    /// The file was computed from other inputs.
    #[error("stale: {} changed", changed.join(", "))]
    Stale {
        /// The key's fields that differ (`["robot", "resolution"]`).
        changed: Vec<String>,
    },
}

/// What [`Artefact::get_or_make`] did.
#[derive(Debug, Clone, PartialEq)]
pub enum Status {
    /// The file was reused: nothing was computed.
    Reused,
    /// The value was computed and written, replacing nothing (no file was there).
    Created,
    /// The value was computed and written over a file that could not be reused.
    Replaced(Miss),
}

/// A cache file that cannot be read as asked ([`Artefact::load`]).
#[derive(Debug, thiserror::Error)]
#[error("{}: {miss}", path.display())]
pub struct CacheError {
    /// The file.
    pub path: PathBuf,
    /// Why it is not usable.
    pub miss: Miss,
}

impl<K: Serialize + DeserializeOwned + PartialEq> Artefact<K> {
    /// The file `path` wanted with `schema` and `key`.
    pub fn new(path: impl Into<PathBuf>, schema: u32, key: K) -> Artefact<K> {
        Artefact { path: path.into(), stamp: Stamp { schema, key } }
    }

    /// Reads the file with `decode` (its stamp and its value, or why it cannot be decoded) and
    /// gives the value when the stamp is the one wanted.
    pub fn lookup<T>(
        &self,
        decode: impl FnOnce(&[u8]) -> Result<(Stamp<K>, T), String>,
    ) -> Result<T, Miss> {
        let bytes = match std::fs::read(&self.path) {
            Ok(b) => b,
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Err(Miss::Absent),
            Err(e) => return Err(Miss::Unreadable(e.to_string())),
        };
        let (stamp, value) = decode(&bytes).map_err(Miss::Unreadable)?;
        self.accepts(&stamp)?;
        Ok(value)
    }

    /// `Ok` when `found` is the stamp wanted, else why not.
    pub fn accepts(&self, found: &Stamp<K>) -> Result<(), Miss> {
        if found.schema != self.stamp.schema {
            return Err(Miss::Schema { found: found.schema, expected: self.stamp.schema });
        }
        if found.key != self.stamp.key {
            return Err(Miss::Stale { changed: changed_fields(&found.key, &self.stamp.key) });
        }
        Ok(())
    }

    /// [`Artefact::lookup`], as an error naming the file when the file cannot be reused (a
    /// caller that must not compute: `pomnetf plan --case` on a run's caches).
    pub fn load<T>(
        &self,
        decode: impl FnOnce(&[u8]) -> Result<(Stamp<K>, T), String>,
    ) -> Result<T, CacheError> {
        self.lookup(decode).map_err(|miss| CacheError { path: self.path.clone(), miss })
    }

    /// The file's value when it can be reused, else `make`'s, written with `encode` (atomically).
    pub fn get_or_make<T, E: From<CacheError>>(
        &self,
        decode: impl FnOnce(&[u8]) -> Result<(Stamp<K>, T), String>,
        make: impl FnOnce() -> Result<T, E>,
        encode: impl FnOnce(&Stamp<K>, &T) -> Vec<u8>,
    ) -> Result<(T, Status), E> {
        let status = match self.lookup(decode) {
            Ok(value) => return Ok((value, Status::Reused)),
            Err(Miss::Absent) => Status::Created,
            Err(miss) => Status::Replaced(miss),
        };
        let value = make()?;
        self.store(&encode(&self.stamp, &value))?;
        Ok((value, status))
    }

    /// Writes `bytes` to the file atomically.
    pub fn store(&self, bytes: &[u8]) -> Result<(), CacheError> {
        write_atomic(&self.path, bytes).map_err(|e| CacheError {
            path: self.path.clone(),
            miss: Miss::Unreadable(format!("cannot write: {e}")),
        })
    }
}

/// The top-level fields of two keys that differ (`["key"]` for keys that are not structs).
pub fn changed_fields<K: Serialize>(found: &K, wanted: &K) -> Vec<String> {
    let (a, b) = (serde_json::to_value(found), serde_json::to_value(wanted));
    match (a, b) {
        (Ok(serde_json::Value::Object(a)), Ok(serde_json::Value::Object(b))) => {
            let mut names: Vec<String> =
                b.iter().filter(|(k, v)| a.get(*k) != Some(v)).map(|(k, _)| k.clone()).collect();
            names.extend(a.keys().filter(|k| !b.contains_key(*k)).cloned());
            if names.is_empty() { vec!["key".into()] } else { names }
        }
        _ => vec!["key".into()],
    }
}

/// `name` made safe as part of a file name: characters other than ASCII letters, digits, `-`,
/// `_` and `.` become `_`.
pub fn file_stem(name: &str) -> String {
    name.chars()
        .map(|c| if c.is_ascii_alphanumeric() || "-_.".contains(c) { c } else { '_' })
        .collect()
}

/// Writes `bytes` to `path` through a temporary file in the same folder, synced and renamed, so
/// that `path` holds either the old or the new content, never a partial one.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> std::io::Result<()> {
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => Path::new("."),
    };
    std::fs::create_dir_all(dir)?;
    let mut tmp = tempfile::NamedTempFile::new_in(dir)?;
    tmp.write_all(bytes)?;
    // The temporary file is private (0600); the result is an ordinary data file.
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        tmp.as_file().set_permissions(std::fs::Permissions::from_mode(0o644))?;
    }
    tmp.as_file().sync_all()?;
    tmp.persist(path).map_err(|e| e.error)?;
    // Sync the folder too, so that the rename itself survives a crash.
    if let Ok(folder) = std::fs::File::open(dir) {
        let _ = folder.sync_all();
    }
    Ok(())
}

/// FNV-1a 64 of `bytes` as 16 hex digits: a stable digest for cache keys (not cryptographic);
/// [`crate::Scene::digest`], [`crate::Object::digest`] and the kinematics' cache keys use it.
pub fn digest_hex(bytes: &[u8]) -> String {
    let mut hash: u64 = 0xcbf2_9ce4_8422_2325;
    for b in bytes {
        hash ^= u64::from(*b);
        hash = hash.wrapping_mul(0x0100_0000_01b3);
    }
    format!("{hash:016x}")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[derive(Debug, Clone, PartialEq, Serialize, serde::Deserialize)]
    struct Key {
        robot: String,
        resolution: f64,
    }

    fn json(stamp: &Stamp<Key>, value: &u32) -> Vec<u8> {
        serde_json::to_vec(&(stamp, value)).unwrap()
    }

    fn decode(bytes: &[u8]) -> Result<(Stamp<Key>, u32), String> {
        serde_json::from_slice(bytes).map_err(|e| e.to_string())
    }

    #[test]
    fn a_file_is_made_reused_and_replaced_when_its_inputs_change() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("sub").join("a.json");
        let key = Key { robot: "panda".into(), resolution: 0.05 };
        let a = Artefact::new(&path, 1, key.clone());
        let made = a.get_or_make::<_, CacheError>(decode, || Ok(7), json).unwrap();
        assert_eq!(made, (7, Status::Created));
        let again = a.get_or_make::<_, CacheError>(decode, || panic!("reused"), json).unwrap();
        assert_eq!(again, (7, Status::Reused));
        let b = Artefact::new(&path, 1, Key { robot: "ur5".into(), ..key.clone() });
        let (_, status) = b.get_or_make::<_, CacheError>(decode, || Ok(8), json).unwrap();
        assert_eq!(status, Status::Replaced(Miss::Stale { changed: vec!["robot".into()] }));
        let c = Artefact::new(&path, 2, Key { robot: "ur5".into(), ..key });
        let e = c.load(decode).unwrap_err();
        assert_eq!(e.miss, Miss::Schema { found: 1, expected: 2 });
        assert!(e.to_string().ends_with("a.json: schema 1, this build reads 2"), "{e}");
        std::fs::write(&path, b"{").unwrap();
        assert!(matches!(c.lookup(decode), Err(Miss::Unreadable(_))));
        std::fs::remove_file(&path).unwrap();
        assert_eq!(c.lookup(decode), Err(Miss::Absent));
    }

    #[test]
    fn file_stems_keep_only_safe_characters() {
        assert_eq!(file_stem("006_mustard bottle/x"), "006_mustard_bottle_x");
    }
}
