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

/// `../shared/assets/ycb` beside the repository, or `None` (and a loud note) when absent.
fn shared_ycb() -> Option<PathBuf> {
    let dir = repo_root().join("../shared/assets/ycb");
    if dir.join("DETAILS.tsv").exists() {
        Some(dir)
    } else {
        eprintln!(
            "SKIPPED: {} not found; this test needs ../shared beside the repository",
            dir.display()
        );
        None
    }
}
