//! Integration tests of pomnetf-geometry (one binary, see STYLE.md §7).

mod bad_input;
mod data_files;
mod meshes;
mod ycb;

use std::path::PathBuf;

/// The repository root.
fn repo_root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// `../shared/assets/ycb` beside the repository, or `None` when absent (a skip, or a failure
/// with `POMNETF_REQUIRE_SHARED=1`: see `pomnetf_testkit::shared`); `test` names the caller.
#[track_caller]
fn shared_ycb(test: &str) -> Option<PathBuf> {
    pomnetf_testkit::shared("assets/ycb/DETAILS.tsv", test)?;
    pomnetf_testkit::shared("assets/ycb", test)
}
