//! The self-collision pairs an SRDF disables.

/// The link pairs of an SRDF's `<disable_collisions link1=".." link2=".."/>` elements.
pub fn srdf_disabled_pairs(text: &str) -> Vec<(String, String)> {
    let attribute = |element: &str, key: &str| -> Option<String> {
        let at = element.find(&format!("{key}=\""))? + key.len() + 2;
        let len = element[at..].find('"')?;
        Some(element[at..at + len].to_string())
    };
    text.split("<disable_collisions")
        .skip(1)
        .filter_map(|rest| {
            let element = &rest[..rest.find('>')?];
            Some((attribute(element, "link1")?, attribute(element, "link2")?))
        })
        .collect()
}
