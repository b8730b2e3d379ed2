//! The Panda for the planners' tests: ours (`data/robots/panda/panda.urdf`, embedded) and the
//! franka_description one of `../shared/assets/robots/panda` (meshes, SRDF) when it is there,
//! and the two calls every plan test makes on a solved plan.

use std::path::PathBuf;

use pomnetf_geometry::{Object, Scene};

use crate::{OracleConfig, OracleRobot, Violation, check_plan_report, srdf_disabled_pairs};

/// Our Panda's URDF text (`data/robots/panda/panda.urdf`).
pub const URDF: &str = include_str!("../../../data/robots/panda/panda.urdf");

/// The base link of the Panda.
pub const BASE: &str = "panda_link0";

/// The tool frame of the Panda: between the fingertip pads.
pub const TOOL: &str = "panda_hand_tcp";

/// The link pairs the Panda's SRDF (franka's MoveIt config) leaves out of self-collision
/// checks, as facts about the arm: pairs that never touch within the joint limits, and pairs
/// that touch by design in the default configuration (`panda_link5` / `panda_link7`, the
/// hand on `panda_link5`, the fingers on each other).
pub const DISABLED_PAIRS: [(&str, &str); 35] = [
    ("panda_hand", "panda_leftfinger"),        // Adjacent
    ("panda_hand", "panda_link3"),             // Never
    ("panda_hand", "panda_link4"),             // Never
    ("panda_hand", "panda_link5"),             // Default
    ("panda_hand", "panda_link6"),             // Never
    ("panda_hand", "panda_link7"),             // Adjacent
    ("panda_hand", "panda_rightfinger"),       // Adjacent
    ("panda_leftfinger", "panda_link3"),       // Never
    ("panda_leftfinger", "panda_link4"),       // Never
    ("panda_leftfinger", "panda_link6"),       // Never
    ("panda_leftfinger", "panda_link7"),       // Never
    ("panda_leftfinger", "panda_rightfinger"), // Default
    ("panda_link0", "panda_link1"),            // Adjacent
    ("panda_link0", "panda_link2"),            // Never
    ("panda_link0", "panda_link3"),            // Never
    ("panda_link0", "panda_link4"),            // Never
    ("panda_link1", "panda_link2"),            // Adjacent
    ("panda_link1", "panda_link3"),            // Never
    ("panda_link1", "panda_link4"),            // Never
    ("panda_link2", "panda_link3"),            // Adjacent
    ("panda_link2", "panda_link4"),            // Never
    ("panda_link3", "panda_link4"),            // Adjacent
    ("panda_link3", "panda_link5"),            // Never
    ("panda_link3", "panda_link6"),            // Never
    ("panda_link3", "panda_link7"),            // Never
    ("panda_link3", "panda_rightfinger"),      // Never
    ("panda_link4", "panda_link5"),            // Adjacent
    ("panda_link4", "panda_link6"),            // Never
    ("panda_link4", "panda_link7"),            // Never
    ("panda_link4", "panda_rightfinger"),      // Never
    ("panda_link5", "panda_link6"),            // Adjacent
    ("panda_link5", "panda_link7"),            // Default
    ("panda_link6", "panda_link7"),            // Adjacent
    ("panda_link6", "panda_rightfinger"),      // Never
    ("panda_link7", "panda_rightfinger"),      // Never
];

/// The folder our Panda's `<mesh>` file names are relative to: `data/robots/panda` (its
/// links' collision polytopes, `meshes/*.stl`).
pub const MESH_DIR: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../../data/robots/panda");

/// Our Panda, self-collision pairs as [`DISABLED_PAIRS`] allows.
pub fn ours() -> OracleRobot {
    OracleRobot::from_urdf_str(URDF, BASE, TOOL, Some(std::path::Path::new(MESH_DIR)))
        .and_then(|r| r.with_allowed_pairs(&DISABLED_PAIRS))
        .expect("our Panda's URDF loads")
}

/// `../shared/assets/robots/panda` beside the repository, if it is there. With
/// `POMNETF_REQUIRE_SHARED=1` (which `.ci/run` sets, as for `pomnetf_testkit::shared`) a missing
/// folder is a panic, so a check with the real Panda is never skipped in CI.
pub fn shared_dir() -> Option<PathBuf> {
    let dir =
        PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/../../../shared/assets/robots/panda"));
    let found = dir.join("panda.urdf").exists();
    let required = std::env::var("POMNETF_REQUIRE_SHARED").is_ok_and(|v| v == "1");
    assert!(
        found || !required,
        "{} not found, and POMNETF_REQUIRE_SHARED=1 requires it (the real Panda's check)",
        dir.display()
    );
    found.then_some(dir)
}

/// The franka_description Panda of [`shared_dir`] (its collision meshes as convex hulls), its
/// self-collision pairs as its SRDF allows; `None` when the folder is not there.
pub fn real() -> Option<OracleRobot> {
    let dir = shared_dir()?;
    let text = std::fs::read_to_string(dir.join("panda.urdf")).expect("panda.urdf reads");
    let robot = OracleRobot::from_urdf_str(&text, BASE, TOOL, Some(&dir)).expect("it loads");
    let srdf = std::fs::read_to_string(dir.join("panda.srdf")).expect("panda.srdf reads");
    Some(robot.with_allowed_pairs(&srdf_disabled_pairs(&srdf)).expect("its SRDF names its links"))
}

/// Checks `plan_json` with our Panda and panics listing the violations, if any, but those
/// `known` accepts (known planner bugs, each named by a FIXME where the test passes them),
/// which it prints; `what` names the plan in the messages. Returns the seconds the check took.
#[track_caller]
pub fn assert_valid(
    what: &str,
    plan_json: &str,
    scene: &Scene,
    object: &Object,
    cfg: &OracleConfig,
    known: &dyn Fn(&Violation) -> bool,
) -> f64 {
    let robot = ours();
    let t = std::time::Instant::now();
    let report = check_plan_report(plan_json, &robot, scene, object, cfg);
    let seconds = t.elapsed().as_secs_f64();
    let (known, new): (Vec<Violation>, Vec<Violation>) =
        report.violations.into_iter().partition(|v| known(v));
    if !known.is_empty() {
        eprintln!(
            "{what}: the oracle finds {} known violations with our Panda:\n{}",
            known.len(),
            list(&known)
        );
    }
    assert!(
        new.is_empty(),
        "{what}: the oracle finds {} violations with our Panda:\n{}",
        new.len(),
        list(&new)
    );
    eprintln!(
        "oracle: {what}: {} samples, {} pair tests, {seconds:.3} s with our Panda",
        report.samples, report.pair_tests
    );
    seconds
}

/// Checks `plan_json` with the real Panda of [`real`] (when `../shared` is there) and prints
/// its violations on stderr; returns them (empty without `../shared`).
pub fn report_real(
    what: &str,
    plan_json: &str,
    scene: &Scene,
    object: &Object,
    cfg: &OracleConfig,
) -> Vec<Violation> {
    let Some(robot) = real() else {
        eprintln!("SKIP the real Panda's check of {what}: ../shared/assets/robots/panda not found");
        return Vec::new();
    };
    let t = std::time::Instant::now();
    let report = check_plan_report(plan_json, &robot, scene, object, cfg);
    let seconds = t.elapsed().as_secs_f64();
    eprintln!(
        "oracle: {what}: {} samples, {} pair tests, {seconds:.3} s with the real Panda",
        report.samples, report.pair_tests
    );
    if !report.violations.is_empty() {
        eprintln!(
            "{what}: the oracle finds {} violations with the real Panda's meshes:\n{}",
            report.violations.len(),
            list(&report.violations)
        );
    }
    report.violations
}

/// What the planners' tests call on each solved plan: [`assert_valid`] with our Panda (no
/// violation known), then [`report_real`] with the real one, asserting its violations but the
/// penetrations of its links (which the arm model decides: printed only). Returns the seconds
/// of our Panda's check.
#[track_caller]
pub fn check_solved(
    what: &str,
    plan_json: &str,
    scene: &Scene,
    object: &Object,
    cfg: &OracleConfig,
) -> f64 {
    check_solved_allowing(what, plan_json, scene, object, cfg, &|_| false)
}

/// [`check_solved`] with the violations `known` accepts let through (and printed) on both
/// robots.
#[track_caller]
pub fn check_solved_allowing(
    what: &str,
    plan_json: &str,
    scene: &Scene,
    object: &Object,
    cfg: &OracleConfig,
    known: &dyn Fn(&Violation) -> bool,
) -> f64 {
    let seconds = assert_valid(what, plan_json, scene, object, cfg, known);
    // The real Panda's meshes, its links' penetrations included: our shapes hold them by 5 mm.
    let real: Vec<Violation> = report_real(what, plan_json, scene, object, cfg)
        .into_iter()
        .filter(|v| !known(v))
        .collect();
    assert!(
        real.is_empty(),
        "{what}: the oracle finds {} violations with the real Panda:\n{}",
        real.len(),
        list(&real)
    );
    seconds
}

/// FIXME(hand): `cfg` with the validator's bounds on the hand following the object (5 mm,
/// 0.05 rad: `PlanValidationConfig::hand_translation`, `hand_rotation`) for the tests of
/// smoothed plans. The oracle's own (2 mm, 0.02 rad) are tighter than what RMP smoothing allows
/// itself (3 mm plus 0.03 rad at the grasp's lever): smoothed segments hold the object up to
/// about 3 mm / 0.03 rad off their stated poses. Until the smoother's and the oracle's bounds
/// agree.
pub fn with_validator_hand_bounds(cfg: OracleConfig) -> OracleConfig {
    OracleConfig { hand_translation: 0.005, hand_rotation: 0.05, ..cfg }
}

fn list(violations: &[Violation]) -> String {
    violations.iter().map(|v| format!("  {v}")).collect::<Vec<_>>().join("\n")
}
