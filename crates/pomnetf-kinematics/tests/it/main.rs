//! Integration tests of pomnetf-kinematics.

mod bad_input;
mod grasps;
mod ik_round_trip;
mod panda;
mod path_check;
mod reach_map;

/// `../shared/assets/robots/panda` beside the repository (the folder of its `panda.urdf`), or
/// `None` after a SKIP line naming `test` when it is absent (a failure with
/// `POMNETF_REQUIRE_SHARED=1`: [`pomnetf_testkit::shared`]).
#[track_caller]
fn shared_panda(test: &str) -> Option<std::path::PathBuf> {
    let urdf = pomnetf_testkit::shared("assets/robots/panda/panda.urdf", test)?;
    Some(urdf.parent().expect("a file in a folder").to_path_buf())
}
