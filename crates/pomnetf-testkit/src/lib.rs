//! Test support shared by the workspace's test suites (a dev-dependency of the crates, never a
//! dependency): the one way a test finds `../shared`, and the scene files tests write.
//!
//! # Tests that need `../shared`
//! Some tests read data that lives beside the repository (`../shared/assets`: the real Panda's
//! meshes, the YCB objects). [`shared`] returns the folder when it is there. When it is not, the
//! test is skipped with a line `SKIP <test>: ...` on stderr, which `cargo test` hides: so with
//! `POMNETF_REQUIRE_SHARED=1` (set by `.ci/run`) a missing folder fails the test instead, and CI
//! can never pass a skipped check for a checked one.

#![warn(missing_docs)]

use std::path::PathBuf;

/// The environment variable that turns a missing `../shared` from a skip into a failure.
pub const REQUIRE_SHARED: &str = "POMNETF_REQUIRE_SHARED";

/// The folder beside the repository that holds the external data (`<repo>/../shared`).
pub fn shared_root() -> PathBuf {
    PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/../../../shared"))
}

/// `../shared/<relative>` when it exists. When it does not: `None` and a `SKIP <test>` line on
/// stderr, or a panic naming the folder when `POMNETF_REQUIRE_SHARED=1`.
#[track_caller]
pub fn shared(relative: &str, test: &str) -> Option<PathBuf> {
    let path = shared_root().join(relative);
    if path.exists() {
        return Some(path);
    }
    let required = std::env::var(REQUIRE_SHARED).is_ok_and(|v| v == "1");
    assert!(
        !required,
        "{test}: {} not found, and {REQUIRE_SHARED}=1 requires it (check out ../shared beside \
         the repository)",
        path.display()
    );
    eprintln!(
        "SKIP {test}: {} not found; this test needs ../shared beside the repository \
         (set {REQUIRE_SHARED}=1 to make that a failure)",
        path.display()
    );
    None
}

/// A scene file's text for tests: the header every test scene repeats (schema, name, workspace
/// box, robot base at the origin, the speed constants of the built-in scenes), followed by
/// `obstacles` (`[[obstacles]]` tables, as written).
pub fn scene_toml(name: &str, min: [f64; 3], max: [f64; 3], obstacles: &str) -> String {
    format!(
        "schema = 1\nname = \"{name}\"\n[workspace]\nmin = {min:?}\nmax = {max:?}\n[robot]\n\
         base_xyz = [0.0, 0.0, 0.0]\n[speed]\nd_min = 0.005\nd_max = 0.05\ns_const = 1.0\n\
         {obstacles}"
    )
}

/// One `[[obstacles]]` box table: `name`, full `size` and center `xyz` (m), and more lines
/// (`rpy = [...]`, `support = true`) as written in `extra`.
pub fn box_obstacle(name: &str, size: [f64; 3], xyz: [f64; 3], extra: &str) -> String {
    format!(
        "[[obstacles]]\nname = \"{name}\"\nkind = \"box\"\nsize = {size:?}\nxyz = {xyz:?}\n{extra}"
    )
}

/// One `[[obstacles]]` sphere table: `name`, `radius` and center `xyz` (m), and more lines as
/// written in `extra`.
pub fn sphere_obstacle(name: &str, radius: f64, xyz: [f64; 3], extra: &str) -> String {
    format!(
        "[[obstacles]]\nname = \"{name}\"\nkind = \"sphere\"\nradius = {radius:?}\nxyz = {xyz:?}\n{extra}"
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_scene_file_reads_as_written() {
        let text = scene_toml(
            "one_box",
            [0.0, 0.0, 0.0],
            [1.0, 1.0, 1.0],
            &box_obstacle("block", [0.1, 0.2, 0.3], [0.5, 0.5, 0.5], ""),
        );
        assert!(text.contains("min = [0.0, 0.0, 0.0]\n"), "{text}");
        assert!(text.contains("[[obstacles]]\nname = \"block\"\nkind = \"box\"\n"), "{text}");
        assert!(text.contains("size = [0.1, 0.2, 0.3]\n"), "{text}");
    }

    #[test]
    fn a_missing_folder_is_a_skip_or_a_failure() {
        // Only the skip branch is safe to run in-process when the variable is unset.
        if std::env::var(REQUIRE_SHARED).is_err() {
            assert_eq!(shared("no/such/folder/here", "testkit"), None);
        }
    }
}
