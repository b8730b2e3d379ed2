//! Integration tests of pomnetf-kinematics.

mod bad_input;
mod grasps;
mod ik_round_trip;
mod panda;
mod path_check;
mod reach_map;

/// `../shared/assets/robots/panda` beside the repository, or `None` after a loud SKIP line
/// naming `test` when it is absent.
fn shared_panda(test: &str) -> Option<std::path::PathBuf> {
    let dir = std::path::PathBuf::from(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../../shared/assets/robots/panda"
    ));
    if dir.join("panda.urdf").exists() {
        Some(dir)
    } else {
        eprintln!(
            "SKIP {test}: {} not found; it needs ../shared beside the repository",
            dir.display()
        );
        None
    }
}
