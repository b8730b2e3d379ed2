//! The object manifest (`data/objects/manifest.toml` and files of its layout): objects built
//! of shape entries, checked entry by entry.

use std::path::{Path, PathBuf};

use super::{Object, Split};
use crate::error::{Error, FieldErrorKind, Result};
use crate::format::{self, ManifestFile, ManifestObject, SplitFile, pose_of};
use crate::parts::ShapeSpec;

const MANIFEST: &str = include_str!("../../../../data/objects/manifest.toml");
const MANIFEST_SOURCE: &str = "builtin:data/objects/manifest.toml";

/// Names of the embedded objects, in manifest order, with their split.
pub fn builtin_object_names() -> Result<Vec<(String, Split)>> {
    Ok(manifest()?.objects.iter().map(|o| (o.name.clone(), split_of(o.split))).collect())
}

/// All embedded objects of a split (or all of them with `None`), in manifest order.
pub fn builtin_objects(split: Option<Split>) -> Result<Vec<Object>> {
    let manifest = manifest()?;
    manifest
        .objects
        .iter()
        .enumerate()
        .filter(|(_, o)| split.is_none_or(|s| split_of(o.split) == s))
        .map(|(i, o)| object_of_entry(o, i))
        .collect()
}

/// The embedded manifest, parsed once.
pub(super) fn manifest() -> Result<&'static ManifestFile> {
    static PARSED: std::sync::OnceLock<std::result::Result<ManifestFile, String>> =
        std::sync::OnceLock::new();
    PARSED
        .get_or_init(|| {
            parse_manifest(MANIFEST, Path::new(MANIFEST_SOURCE)).map_err(|e| e.to_string())
        })
        .as_ref()
        .map_err(|message| Error::Parse {
            entry: None,
            path: PathBuf::from(MANIFEST_SOURCE),
            message: message.clone(),
        })
}

/// Parses an object manifest (the format of `data/objects/manifest.toml`) and builds every
/// object in it, so that a broken entry is found at once. Mesh parts resolve against the folder
/// of `source`.
pub fn objects_from_manifest_str(text: &str, source: &Path) -> Result<Vec<Object>> {
    let manifest = parse_manifest(text, source)?;
    let dir = source.parent().unwrap_or(Path::new("."));
    manifest
        .objects
        .iter()
        .enumerate()
        .map(|(i, o)| object_of_entry_at(o, i, source, dir))
        .collect()
}

fn parse_manifest(text: &str, source: &Path) -> Result<ManifestFile> {
    let file: ManifestFile = format::parse(text, source)?;
    format::check_schema(source, file.schema)?;
    for (i, o) in file.objects.iter().enumerate() {
        if file.objects[..i].iter().any(|other| other.name == o.name) {
            return Err(Error::invalid(
                source,
                format!("objects[{i}].name"),
                format!("\"{}\"", o.name),
                FieldErrorKind::Duplicate,
            ));
        }
        if o.parts.is_empty() {
            return Err(Error::invalid(
                source,
                format!("objects[{i}].parts"),
                "[]",
                FieldErrorKind::NoParts,
            ));
        }
    }
    Ok(file)
}

pub(super) fn object_of_entry(entry: &ManifestObject, index: usize) -> Result<Object> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../data/objects");
    object_of_entry_at(entry, index, Path::new(MANIFEST_SOURCE), &dir)
}

/// Builds one manifest entry; mesh parts resolve against `dir`.
fn object_of_entry_at(
    entry: &ManifestObject,
    index: usize,
    source: &Path,
    dir: &Path,
) -> Result<Object> {
    let mut parts = Vec::new();
    for (j, part) in entry.parts.iter().enumerate() {
        let at = format!("objects[{index}].parts[{j}]");
        if part.support.is_some() {
            return Err(Error::invalid(
                source,
                format!("{at}.support"),
                "(set)",
                FieldErrorKind::PartSupport,
            ));
        }
        let spec = ShapeSpec::of_entry(part, source, &at, dir)?;
        let frame = pose_of(&part.xyz, &part.rpy);
        for (iso, shape) in spec.convex_parts(source, &at)? {
            parts.push((frame * iso, shape));
        }
    }
    let mut object = Object::from_parts(&entry.name, source.to_path_buf(), parts, None)?;
    object.description = entry.description.clone();
    object.split = Some(split_of(entry.split));
    Ok(object)
}

fn split_of(split: SplitFile) -> Split {
    match split {
        SplitFile::Seen => Split::Seen,
        SplitFile::Unseen => Split::Unseen,
    }
}
