//! The TOML file layouts (scenes, the object manifest) as plain serde data.
//!
//! This is the one module that knows the file layout; `docs/formats.md` documents it.
//! It knows no domain type: [`crate::scene`] and [`crate::object`] build themselves from these
//! structs (checking every value, an error naming the file, the field as a dotted path and the
//! value), through [`crate::parts`] for shape entries.
//!
//! - [`SceneFile`]: a scene file (`data/scenes/*.toml`).
//! - [`ManifestFile`]: the object manifest (`data/objects/manifest.toml`).
//! - [`ShapeEntry`]: one obstacle of a scene or one part of an object: a pose and a
//!   [`ShapeKind`], tagged by `kind`, each variant with exactly its own dimension fields.
//!
//! Every struct rejects unknown keys; [`parse`] names the entry of a list (`obstacles[2]`,
//! `objects[0].parts[1]`) a serde error comes from.

mod manifest_file;
mod scene_file;
mod shape_entry;

use std::path::Path;

use serde::de::DeserializeOwned;
use toml::de::{DeTable, DeValue};

use crate::error::{Error, FieldErrorKind, Result};
use crate::math::{Isometry3, Real, Translation3, UnitQuaternion};

pub(crate) use manifest_file::{ManifestFile, ManifestObject, SplitFile};
pub(crate) use scene_file::SceneFile;
pub(crate) use shape_entry::{MeshCollision, ShapeEntry, ShapeKind};

/// The schema version this build reads and writes.
pub(crate) const SCHEMA: u32 = 1;

/// Parses `text` as the layout `T`. An error names `source`, the line, and when it comes from
/// an entry of a list of tables (a shape entry), that entry as a dotted path.
pub(crate) fn parse<T: DeserializeOwned>(text: &str, source: &Path) -> Result<T> {
    toml::from_str(text).map_err(|e| {
        let entry = e.span().and_then(|span| entry_at(text, span.start, e.message()));
        let message = e.to_string().trim_end().to_string();
        Error::Parse { path: source.to_path_buf(), entry, message }
    })
}

/// `Ok` unless the file's `schema` is another than [`SCHEMA`].
pub(crate) fn check_schema(source: &Path, schema: u32) -> Result<()> {
    if schema == SCHEMA {
        Ok(())
    } else {
        Err(Error::invalid(source, "schema", schema, FieldErrorKind::Schema { reads: SCHEMA }))
    }
}

/// `Ok` when every value is finite; the error names `field[i]` (or `field` for one value).
pub(crate) fn check_finite(source: &Path, field: &str, values: &[Real]) -> Result<()> {
    for (i, v) in values.iter().enumerate() {
        if !v.is_finite() {
            let field = if values.len() > 1 { format!("{field}[{i}]") } else { field.to_string() };
            return Err(Error::invalid(source, field, v, FieldErrorKind::NotFinite));
        }
    }
    Ok(())
}

/// `Ok` when every value is finite and above 0.
pub(crate) fn check_positive(source: &Path, field: &str, values: &[Real]) -> Result<()> {
    check_finite(source, field, values)?;
    for (i, v) in values.iter().enumerate() {
        if *v <= 0.0 {
            let field = if values.len() > 1 { format!("{field}[{i}]") } else { field.to_string() };
            return Err(Error::invalid(source, field, v, FieldErrorKind::NotPositive));
        }
    }
    Ok(())
}

/// The pose of an entry's `xyz` (meters) and `rpy` (radians, roll-pitch-yaw).
pub(crate) fn pose_of(xyz: &[Real; 3], rpy: &[Real; 3]) -> Isometry3<Real> {
    Isometry3::from_parts(
        Translation3::new(xyz[0], xyz[1], xyz[2]),
        UnitQuaternion::from_euler_angles(rpy[0], rpy[1], rpy[2]),
    )
}

/// The dotted path of the table in a list of tables (`obstacles[2]`, `objects[0].parts[1]`)
/// that starts at byte `offset` of `text`, where the parser reports errors inside a shape entry,
/// followed by the field `message` is about when it names one (a missing or unknown field, an
/// unknown variant of a field of the entry).
fn entry_at(text: &str, offset: usize, message: &str) -> Option<String> {
    let root = DeTable::parse(text).ok()?;
    let mut path = String::new();
    let entry = find_entry(root.get_ref(), offset, &mut path)?;
    let quoted = |prefix: &str| {
        let rest = message.strip_prefix(prefix)?;
        Some(rest[..rest.find('`')?].to_string())
    };
    let field = quoted("missing field `").or_else(|| quoted("unknown field `")).or_else(|| {
        let variant = quoted("unknown variant `")?;
        entry.iter().find_map(|(key, value)| match value.get_ref() {
            DeValue::String(s) if *s == variant => Some(key.get_ref().to_string()),
            _ => None,
        })
    });
    if let Some(field) = field {
        path.push('.');
        path.push_str(&field);
    }
    Some(path)
}

/// Depth-first search of `table` for an element of a list of tables starting at `offset`;
/// on success `path` holds its dotted path and the element is returned.
fn find_entry<'a, 'i>(
    table: &'a DeTable<'i>,
    offset: usize,
    path: &mut String,
) -> Option<&'a DeTable<'i>> {
    for (key, value) in table {
        let start = path.len();
        if !path.is_empty() {
            path.push('.');
        }
        path.push_str(key.get_ref());
        let found = match value.get_ref() {
            DeValue::Table(inner) => find_entry(inner, offset, path),
            DeValue::Array(items) => items.into_iter().enumerate().find_map(|(i, item)| {
                let DeValue::Table(inner) = item.get_ref() else { return None };
                let at = path.len();
                path.push_str(&format!("[{i}]"));
                let found = find_entry(inner, offset, path)
                    .or_else(|| (item.span().start == offset).then_some(inner));
                if found.is_none() {
                    path.truncate(at);
                }
                found
            }),
            _ => None,
        };
        if found.is_some() {
            return found;
        }
        path.truncate(start);
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_error_in_an_entry_names_it() {
        let text = "schema = 1\n[[objects]]\nname = \"a\"\nsplit = \"seen\"\n\
                    parts = [{ kind = \"box\", size = [1.0, 1.0, 1.0] }, { kind = \"box\", radius = 1.0 }]\n";
        let err = parse::<ManifestFile>(text, Path::new("m.toml")).unwrap_err();
        assert!(
            matches!(&err, Error::Parse { entry: Some(at), .. } if at == "objects[0].parts[1].radius"),
            "{err:?}"
        );
        let err = err.to_string();
        assert!(err.starts_with("m.toml: in `objects[0].parts[1].radius`: "), "{err}");
        let text = "schema = 1\n[[objects]]\nname = \"a\"\nsplit = \"seen\"\nparts = []\n\
                    [[objects]]\nname = \"b\"\nsplit = \"nowhere\"\nparts = []\n";
        let err = parse::<ManifestFile>(text, Path::new("m.toml")).unwrap_err().to_string();
        assert!(err.contains("nowhere"), "{err}");
    }
}
