//! A check before parsing: every numeric attribute of the elements the loader reads must be a
//! number (or the right count of them), so that a malformed one is reported with its line
//! rather than as urdf-rs's generic parse error.

/// A malformed number found by [`find_bad_number`].
#[derive(Debug, Clone, PartialEq)]
pub(super) struct BadNumber {
    pub(super) element: String,
    pub(super) message: String,
}

/// Numeric attributes by element: `(element, attribute, count)`.
const NUMERIC: &[(&str, &str, usize)] = &[
    ("origin", "xyz", 3),
    ("origin", "rpy", 3),
    ("axis", "xyz", 3),
    ("box", "size", 3),
    ("mesh", "scale", 3),
    ("cylinder", "radius", 1),
    ("cylinder", "length", 1),
    ("capsule", "radius", 1),
    ("capsule", "length", 1),
    ("sphere", "radius", 1),
    ("limit", "lower", 1),
    ("limit", "upper", 1),
    ("limit", "effort", 1),
    ("limit", "velocity", 1),
    ("mimic", "multiplier", 1),
    ("mimic", "offset", 1),
    ("mass", "value", 1),
    ("inertia", "ixx", 1),
    ("inertia", "ixy", 1),
    ("inertia", "ixz", 1),
    ("inertia", "iyy", 1),
    ("inertia", "iyz", 1),
    ("inertia", "izz", 1),
    ("dynamics", "damping", 1),
    ("dynamics", "friction", 1),
    ("safety_controller", "soft_lower_limit", 1),
    ("safety_controller", "soft_upper_limit", 1),
    ("safety_controller", "k_position", 1),
    ("safety_controller", "k_velocity", 1),
    ("calibration", "rising", 1),
    ("calibration", "falling", 1),
    ("color", "rgba", 4),
];

/// Scans the URDF text for numeric attributes that do not hold the right count of numbers, and
/// names the first one with its line and its enclosing link or joint. urdf-rs reports such
/// values without saying where they are (and skips unparsable entries of a vector), so this
/// runs first.
pub(super) fn find_bad_number(text: &str) -> Option<BadNumber> {
    let bytes = text.as_bytes();
    let mut owner: Option<String> = None;
    let mut pos = 0;
    while let Some(offset) = text[pos..].find('<') {
        let start = pos + offset;
        let rest = &text[start..];
        if rest.starts_with("<!--") {
            pos = start + rest.find("-->").map_or(rest.len(), |e| e + 3);
            continue;
        }
        let end = start + rest.find('>')?;
        pos = end + 1;
        let tag = &text[start + 1..end];
        if tag.starts_with('?') || tag.starts_with('!') {
            continue;
        }
        if let Some(closing) = tag.strip_prefix('/') {
            if matches!(closing.trim(), "link" | "joint") {
                owner = None;
            }
            continue;
        }
        let self_closing = tag.ends_with('/');
        let tag = tag.trim_end_matches('/');
        let name_end = tag.find(|c: char| c.is_whitespace()).unwrap_or(tag.len());
        let element = &tag[..name_end];
        let attributes = parse_attributes(&tag[name_end..]);
        if matches!(element, "link" | "joint") {
            let name = attributes.iter().find(|(k, _)| *k == "name").map_or("?", |(_, v)| v);
            owner = (!self_closing).then(|| format!("{element} `{name}`"));
        }
        for (attribute, value) in &attributes {
            let Some(&(_, _, count)) =
                NUMERIC.iter().find(|(e, a, _)| *e == element && a == attribute)
            else {
                continue;
            };
            let parts: Vec<&str> = value.split_whitespace().collect();
            let bad = parts.iter().find(|p| p.parse::<f64>().is_err());
            if bad.is_none() && parts.len() == count {
                continue;
            }
            let line = bytes[..start].iter().filter(|&&b| b == b'\n').count() + 1;
            let what = match bad {
                Some(b) => format!("`{b}` is not a number"),
                None => format!("expected {count} numbers, found {}", parts.len()),
            };
            return Some(BadNumber {
                element: owner.clone().unwrap_or_else(|| format!("line {line}")),
                message: format!("line {line}: <{element} {attribute}=\"{value}\">: {what}"),
            });
        }
    }
    None
}

/// `name="value"` pairs of a tag's attribute text (either quote).
pub(super) fn parse_attributes(text: &str) -> Vec<(&str, &str)> {
    let mut res = Vec::new();
    let mut rest = text;
    while let Some(eq) = rest.find('=') {
        let name = rest[..eq].trim();
        let after = rest[eq + 1..].trim_start();
        let Some(quote) = after.chars().next().filter(|c| *c == '"' || *c == '\'') else {
            break;
        };
        let Some(close) = after[1..].find(quote) else {
            break;
        };
        res.push((name, &after[1..1 + close]));
        rest = &after[close + 2..];
    }
    res
}
