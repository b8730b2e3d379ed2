//! The layout of the object manifest.

use serde::Deserialize;

use super::ShapeEntry;

/// An object manifest: objects built of shape entries.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct ManifestFile {
    pub(crate) schema: u32,
    pub(crate) objects: Vec<ManifestObject>,
}

/// One object of a manifest.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct ManifestObject {
    pub(crate) name: String,
    pub(crate) split: SplitFile,
    #[serde(default)]
    pub(crate) description: String,
    pub(crate) parts: Vec<ShapeEntry>,
}

/// Whether an object is in the training set (`seen`) or held out (`unseen`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "lowercase")]
pub(crate) enum SplitFile {
    Seen,
    Unseen,
}
