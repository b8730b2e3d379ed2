//! The stored results of a run (`results/<scene>-<method>.json`): a method's records on a
//! scene's cases, a cache artefact (`pomnetf_geometry::cache`) keyed by everything the records
//! depend on: the cases, the method, the field's checkpoint, the time limit and the source
//! revision ([`SOURCE_REVISION_VAR`]), so a changed planner plans again.

use std::path::Path;

use pomnetf_field::checkpoint;
use pomnetf_geometry::Scene;
use pomnetf_geometry::cache::{Artefact, Stamp};
use pomnetf_geometry::math::Real;
use serde::{Deserialize, Serialize};

use crate::case_file::CaseFile;
use crate::method::Method;
use crate::profile::Profile;
use crate::records::CaseRecord;
use crate::run_dir::{field_dir, results_path};

/// The `schema` of a stored result this build writes and reuses (2: the schema itself joined
/// the file; 1 had none).
pub const STORED_RESULT_SCHEMA: u32 = 2;

/// The key of a stored method result: it is reused only when all of this is unchanged.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub(crate) struct ResultKey {
    cases: CaseFile,
    method: Method,
    /// The field's checkpoint (step and training seconds), for field methods.
    field: Option<(usize, f64)>,
    time_limit_s: Real,
    generator: String,
}

/// `results/<scene>-<method>.json`: a method's records on a scene's cases, with the schema
/// and key they were stored with.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub(crate) struct StoredResult {
    pub(crate) schema: u32,
    pub(crate) key: ResultKey,
    pub(crate) records: Vec<CaseRecord>,
}

impl StoredResult {
    /// A stored result's file as the cache reads it: its stamp and its records.
    pub(crate) fn decode(bytes: &[u8]) -> Result<(Stamp<ResultKey>, Vec<CaseRecord>), String> {
        let s: StoredResult = serde_json::from_slice(bytes).map_err(|e| e.to_string())?;
        Ok((Stamp { schema: s.schema, key: s.key }, s.records))
    }

    /// The file of `records` with `stamp`.
    #[allow(clippy::ptr_arg, reason = "the cache's encoder takes the value as made")]
    pub(crate) fn encode(stamp: &Stamp<ResultKey>, records: &Vec<CaseRecord>) -> Vec<u8> {
        let stored =
            StoredResult { schema: stamp.schema, key: stamp.key.clone(), records: records.clone() };
        serde_json::to_vec(&stored).expect("records serialize")
    }
}

/// The environment variable naming the source revision of the planners, which
/// `cargo xtask reproduce-table1` sets (the commit, and a digest of uncommitted changes): a
/// stored method result is reused only by the same revision.
pub const SOURCE_REVISION_VAR: &str = "POMNETF_SOURCE_REVISION";

/// What produced a method result: this crate's version and the source revision.
fn generator() -> String {
    let revision = std::env::var(SOURCE_REVISION_VAR).unwrap_or_else(|_| "unknown".into());
    format!("pomnetf-bench {} ({revision})", env!("CARGO_PKG_VERSION"))
}

/// The stored result of `method` on a scene's `cases` in the run `out_dir`, as this build
/// wants it (for a field method, keyed by the step and the training seconds of its checkpoint
/// there).
pub(crate) fn stored_result(
    profile: &Profile,
    out_dir: &Path,
    scene: &Scene,
    cases: &CaseFile,
    method: Method,
) -> anyhow::Result<Artefact<ResultKey>> {
    let time_limit_s = profile.planning.time_limit_s;
    let dir = field_dir(out_dir, scene, method);
    let field = match method.variant() {
        Some(_) => {
            let meta = checkpoint::read_meta(&dir)?;
            Some((meta.step, meta.train_seconds))
        }
        None => None,
    };
    let key =
        ResultKey { cases: cases.clone(), method, field, time_limit_s, generator: generator() };
    Ok(Artefact::new(results_path(out_dir, scene, method), STORED_RESULT_SCHEMA, key))
}
