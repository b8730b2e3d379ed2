//! The reachability map: lookups, determinism, and its cache (rebuilt when the robot, the scene
//! or the resolution changes). Coarse grids keep these fast.

use std::path::Path;

use pomnetf_geometry::cache::{Miss, Status};
use pomnetf_geometry::math::Point3;
use pomnetf_geometry::progress::Silent;
use pomnetf_geometry::{Pose, Reachability, Scene};
use pomnetf_kinematics::Robot;
use pomnetf_kinematics::reach::{Lookup, ReachConfig, ReachMap};
use pomnetf_testkit::{box_obstacle, scene_toml};

fn scene(block_x: f64) -> Scene {
    let block = box_obstacle("block", [0.1, 0.1, 0.1], [block_x, 0.1, 0.1], "");
    let text = scene_toml("small", [0.35, -0.1, 0.1], [0.55, 0.1, 0.3], &block);
    Scene::from_toml_str(&text, Path::new("small.toml"), Path::new(".")).unwrap()
}

fn coarse() -> ReachConfig {
    ReachConfig { resolution: 0.1, directions: 14, ..ReachConfig::default() }
}

#[test]
fn map_marks_reachable_nodes_and_is_zero_outside() {
    let robot = Robot::panda();
    let scene = scene(0.55);
    let map = ReachMap::build(&robot, &scene, &coarse(), &Silent).unwrap();
    assert_eq!(map.dims(), [3, 3, 3]);
    // The node inside the block is unreachable (the hand would be in it); most others are.
    assert_eq!(map.node(2, 2, 0), 0, "inside the block");
    let share = map.reachable_share();
    assert!(share > 0.7, "share {share}");
    // The node at the workspace center, (0.45, 0, 0.2), is an easy reach for a Panda.
    assert_eq!(map.node(1, 1, 1), 1);
    assert_eq!(map.value_at(&Point3::new(0.45, 0.0, 0.2)), 1.0);
    assert_eq!(map.value_at(&Point3::new(0.9, 0.0, 0.2)), 0.0, "outside the grid");
    assert_eq!(
        map.reachability(&Pose::new(0.45, 0.0, 0.2, 0.3, 0.2, 0.1)),
        1.0,
        "orientation ignored"
    );
    // Trilinear between a reachable and an unreachable node, nearest snaps.
    let a = map.node_position(1, 2, 0);
    let b = map.node_position(2, 2, 0);
    let mid = Point3::from((a.coords * 0.75) + (b.coords * 0.25));
    let expect = 0.75 * f64::from(map.node(1, 2, 0)) + 0.25 * f64::from(map.node(2, 2, 0));
    assert!((map.value_at(&mid) - expect).abs() < 1e-12);
    let mut nearest = map.clone();
    nearest.lookup = Lookup::Nearest;
    assert_eq!(nearest.value_at(&mid), f64::from(map.node(1, 2, 0)));
}

#[test]
fn map_is_the_same_whatever_the_thread_count() {
    let robot = Robot::panda();
    let scene = scene(0.55);
    let build = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
        pool.install(|| ReachMap::build(&robot, &scene, &coarse(), &Silent).unwrap())
    };
    let (one, two) = (build(1), build(2));
    let nodes = |m: &ReachMap| {
        let [nx, ny, nz] = m.dims();
        (0..nx * ny * nz).map(|n| m.node(n % nx, (n / nx) % ny, n / (nx * ny))).collect::<Vec<_>>()
    };
    assert_eq!(nodes(&one), nodes(&two));
}

#[test]
fn cache_is_reused_and_rebuilt_when_robot_scene_or_resolution_change() {
    let dir = tempfile::tempdir().unwrap();
    let robot = Robot::panda();
    let cfg = coarse();
    let (first, status) =
        ReachMap::load_or_build(&robot, &scene(0.55), &cfg, dir.path(), &Silent).unwrap();
    assert_eq!(status, Status::Created);
    let path = ReachMap::cache_path(&robot, &scene(0.55), dir.path());
    assert!(path.exists());

    let (again, status) =
        ReachMap::load_or_build(&robot, &scene(0.55), &cfg, dir.path(), &Silent).unwrap();
    assert_eq!(status, Status::Reused);
    assert_eq!(again.key(), first.key());
    assert_eq!(again.reachable_share(), first.reachable_share());

    let finer = ReachConfig { resolution: 0.07, ..cfg.clone() };
    let (_, status) =
        ReachMap::load_or_build(&robot, &scene(0.55), &finer, dir.path(), &Silent).unwrap();
    assert!(
        matches!(&status, Status::Replaced(Miss::Stale { changed }) if changed == &["resolution"]),
        "{status:?}"
    );

    let (_, status) =
        ReachMap::load_or_build(&robot, &scene(0.45), &finer, dir.path(), &Silent).unwrap();
    assert!(
        matches!(&status, Status::Replaced(Miss::Stale { changed }) if changed == &["scene_digest"]),
        "{status:?}"
    );

    let open = Robot::panda().with_held_joint("panda_finger_joint1", 0.04).unwrap();
    let (_, status) =
        ReachMap::load_or_build(&open, &scene(0.45), &finer, dir.path(), &Silent).unwrap();
    assert!(
        matches!(&status, Status::Replaced(Miss::Stale { changed }) if changed == &["robot_digest"]),
        "{status:?}"
    );

    let (_, status) =
        ReachMap::load_or_build(&open, &scene(0.45), &finer, dir.path(), &Silent).unwrap();
    assert_eq!(status, Status::Reused);

    std::fs::write(&path, b"garbage").unwrap();
    let (_, status) =
        ReachMap::load_or_build(&open, &scene(0.45), &finer, dir.path(), &Silent).unwrap();
    assert!(matches!(&status, Status::Replaced(Miss::Unreadable(_))), "{status:?}");
    let err = ReachMap::read(&dir.path().join("nothing.bin")).unwrap_err().to_string();
    assert!(err.contains("nothing.bin"), "{err}");

    // The read-only load: the cached map, or an error naming the file; it never builds.
    let (built, _) =
        ReachMap::load_or_build(&open, &scene(0.45), &finer, dir.path(), &Silent).unwrap();
    let cached = ReachMap::load_cached(&open, &scene(0.45), &finer, dir.path()).unwrap();
    assert_eq!(cached.key(), built.key());
    assert_eq!(cached.reachable_share(), built.reachable_share());
    let written = std::fs::metadata(&path).unwrap().modified().unwrap();
    let err = ReachMap::load_cached(&robot, &scene(0.45), &finer, dir.path()).unwrap_err();
    let err = err.to_string();
    assert!(
        err.contains("reach-small-panda.bin") && err.contains("stale: robot_digest changed"),
        "{err}"
    );
    assert_eq!(std::fs::metadata(&path).unwrap().modified().unwrap(), written, "not rebuilt");
    let empty = tempfile::tempdir().unwrap();
    let err = ReachMap::load_cached(&open, &scene(0.45), &finer, empty.path()).unwrap_err();
    assert!(err.to_string().contains("reach-small-panda.bin"), "{err}");
    assert!(!ReachMap::cache_path(&open, &scene(0.45), empty.path()).exists(), "nothing built");
}

#[test]
fn bad_reach_settings_are_errors() {
    let robot = Robot::panda();
    let err = ReachMap::build(
        &robot,
        &scene(0.55),
        &ReachConfig { resolution: 0.0, ..coarse() },
        &Silent,
    )
    .unwrap_err()
    .to_string();
    assert!(err.contains("reach.resolution"), "{err}");
    let err =
        ReachMap::build(&robot, &scene(0.55), &ReachConfig { directions: 7, ..coarse() }, &Silent)
            .unwrap_err()
            .to_string();
    assert!(err.contains("reach.directions"), "{err}");
}
