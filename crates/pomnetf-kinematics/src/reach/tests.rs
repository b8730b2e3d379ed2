use super::*;
use parry3d_f64::shape::SharedShape;
use pomnetf_geometry::math::Isometry3;

#[test]
fn approach_rotations_are_frames_along_the_directions() {
    for n in [6, 14, 18, 26] {
        let rotations = approach_rotations(n);
        assert_eq!(rotations.len(), n);
        let mut zs: Vec<Vector3<Real>> = Vec::new();
        for r in &rotations {
            let (x, y, z) = (r * Vector3::x(), r * Vector3::y(), r * Vector3::z());
            assert!((x.cross(&y) - z).norm() < 1e-12, "right-handed");
            assert!(y.z.abs() < 1e-12, "the closing axis is horizontal");
            assert!(zs.iter().all(|other| (other - z).norm() > 0.1), "distinct directions");
            zs.push(z);
        }
    }
    // From above first, fingers closing along -y as in the Panda's ready pose.
    let top = approach_rotations(26)[0];
    assert!((top * Vector3::z() + Vector3::z()).norm() < 1e-12);
    assert!((top * Vector3::y() + Vector3::y()).norm() < 1e-12);
}

/// A 3 x 2 x 2 map with one reachable node, built by hand.
fn handmade() -> ReachMap {
    let mut values = vec![0u8; 12];
    values[1] = 1; // node (1, 0, 0)
    ReachMap {
        lookup: Lookup::Trilinear,
        min: Point3::new(0.0, 0.0, 0.0),
        step: Vector3::new(0.1, 0.2, 0.2),
        dims: [3, 2, 2],
        values,
        key: CacheKey {
            robot: "r".into(),
            robot_digest: "0".into(),
            scene: "s".into(),
            scene_digest: "0".into(),
            resolution: 0.2,
            config_digest: "0".into(),
        },
        build_seconds: 0.0,
    }
}

#[test]
fn lookups() {
    let mut map = handmade();
    assert_eq!(map.value_at(&Point3::new(0.1, 0.0, 0.0)), 1.0);
    assert!((map.value_at(&Point3::new(0.05, 0.0, 0.0)) - 0.5).abs() < 1e-12);
    assert!((map.value_at(&Point3::new(0.1, 0.1, 0.1)) - 0.25).abs() < 1e-12);
    assert_eq!(map.value_at(&Point3::new(0.2, 0.2, 0.2)), 0.0, "the far corner node");
    assert_eq!(map.value_at(&Point3::new(0.21, 0.0, 0.0)), 0.0, "outside the grid");
    assert_eq!(map.value_at(&Point3::new(-0.01, 0.0, 0.0)), 0.0, "outside the grid");
    map.lookup = Lookup::Nearest;
    assert_eq!(map.value_at(&Point3::new(0.13, 0.09, 0.0)), 1.0);
    assert_eq!(map.value_at(&Point3::new(0.16, 0.0, 0.0)), 0.0);
    assert!((map.reachable_share() - 1.0 / 12.0).abs() < 1e-12);
    let mut out = [0.0; 2];
    map.reachability_batch(
        &[Pose::new(0.1, 0.0, 0.0, 0.0, 0.0, 0.0), Pose::new(5.0, 0.0, 0.0, 0.0, 0.0, 0.0)],
        &mut out,
    );
    assert_eq!(out, [1.0, 0.0]);
}

#[test]
fn write_and_read_round_trip() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("sub/map.bin");
    let map = handmade();
    map.write(&path).unwrap();
    let back = ReachMap::read(&path).unwrap();
    assert_eq!(back.values, map.values);
    assert_eq!(back.key, map.key);
    assert_eq!(back.dims, map.dims);
    let mut bytes = std::fs::read(&path).unwrap();
    bytes.pop();
    std::fs::write(&path, &bytes).unwrap();
    let err = ReachMap::read(&path).unwrap_err().to_string();
    assert!(err.contains("11 values for a [3, 2, 2] grid"), "{err}");
}

/// The 2 cm maps of the built-in scenes (`cargo test -p pomnetf-kinematics -- --ignored`):
/// most of each workspace is reachable, nearly all of it away from obstacles. Prints the shares
/// and build times.
#[test]
#[ignore = "slow: the 2 cm maps of every built-in scene"]
fn slow_builtin_scenes_are_mostly_reachable() {
    let robot = Robot::panda();
    // A ball of 5 cm radius: nodes where it is free are 5 cm from every obstacle.
    let ball = pomnetf_geometry::Object::from_parts(
        "ball",
        "test:ball".into(),
        vec![(Isometry3::identity(), SharedShape::ball(0.05))],
        None,
    )
    .unwrap();
    for name in pomnetf_geometry::scene::BUILTIN_SCENES {
        let scene = Scene::builtin(name).unwrap();
        let map = ReachMap::build(
            &robot,
            &scene,
            &ReachConfig::default(),
            &pomnetf_geometry::progress::Silent,
        )
        .unwrap();
        let [nx, ny, nz] = map.dims();
        let (mut clear, mut clear_reachable) = (0, 0);
        for k in 0..nz {
            for j in 0..ny {
                for i in 0..nx {
                    let p = map.node_position(i, j, k);
                    let at = Isometry3::translation(p.x, p.y, p.z);
                    if pomnetf_geometry::distance::signed_distance(&scene, &ball, &at) > 0.0 {
                        clear += 1;
                        clear_reachable += usize::from(map.node(i, j, k));
                    }
                }
            }
        }
        let clear_share = clear_reachable as Real / clear as Real;
        eprintln!(
            "{name}: {:?} nodes, {:.1}% reachable, {:.1}% of the {clear} nodes 5 cm from obstacles, built in {:.1} s",
            map.dims(),
            100.0 * map.reachable_share(),
            100.0 * clear_share,
            map.build_seconds()
        );
        assert!(map.reachable_share() > 0.7, "{name}");
        assert!(clear_share > 0.9, "{name}");
    }
}
