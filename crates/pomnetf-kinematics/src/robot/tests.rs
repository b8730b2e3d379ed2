use super::*;
use crate::LoadOptions;
use crate::fk::fk;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

#[test]
fn panda_model_shape() {
    let robot = Robot::panda();
    assert_eq!(robot.name(), "panda");
    assert_eq!(robot.dof(), 7);
    assert_eq!(robot.n_frames(), 13);
    assert_eq!(robot.base_name(), "panda_link0");
    assert_eq!(robot.tool_name(), "panda_hand_tcp");
    let names: Vec<&str> = robot.joints().iter().map(|j| j.name.as_str()).collect();
    assert_eq!(names, (1..=7).map(|i| format!("panda_joint{i}")).collect::<Vec<_>>());
    let held: Vec<&str> = robot.held_joints().iter().map(|h| h.name.as_str()).collect();
    assert_eq!(held, ["panda_finger_joint1", "panda_finger_joint2"]);
    assert_eq!(robot.held_joints()[1].mimic.map(|m| m.0), Some(0));
    // The hand, its TCP, the flange and the fingers are one rigid body with link7.
    let link7 = robot.frame_index("panda_link7").unwrap();
    for name in
        ["panda_link8", "panda_hand", "panda_hand_tcp", "panda_leftfinger", "panda_rightfinger"]
    {
        assert_eq!(robot.frames()[robot.frame_index(name).unwrap()].body, link7, "{name}");
    }
    assert_eq!(robot.chain().len(), 11);
    assert_eq!(robot.digest().len(), 16);
}

#[test]
fn home_random_and_limits() {
    let robot = Robot::panda();
    let home = robot.home();
    assert!(robot.within_limits(&home));
    assert!((home[3] - (-3.0718 - 0.0698) / 2.0).abs() < 1e-12);
    let mut rng = ChaCha8Rng::seed_from_u64(1);
    for _ in 0..100 {
        assert!(robot.within_limits(&robot.random_q(&mut rng)));
    }
    let mut q = vec![10.0; 7];
    robot.clamp(&mut q);
    assert!(robot.within_limits(&q));
    assert_eq!(q[3], -0.0698);
    let err = robot.check_q_within_limits(&[0.0; 7]).unwrap_err().to_string();
    assert!(err.contains("q[3] (panda_joint4)") && err.contains("-3.0718"), "{err}");
}

#[test]
fn reach_bound_holds() {
    let robot = Robot::panda();
    let center = robot.reach_center();
    assert!((center - Vector3::new(0.0, 0.0, 0.333)).norm() < 1e-12);
    let mut rng = ChaCha8Rng::seed_from_u64(2);
    let mut farthest: Real = 0.0;
    for _ in 0..2000 {
        let q = robot.random_q(&mut rng);
        let tool = fk(&robot, &q)[robot.tool()].translation.vector;
        farthest = farthest.max((tool - center).norm());
    }
    assert!(farthest <= robot.reach_bound(), "{farthest} > {}", robot.reach_bound());
    assert!(robot.reach_bound() < 1.1, "a useful bound: {}", robot.reach_bound());
}

#[test]
fn held_joints_open_the_hand_and_change_the_digest() {
    let closed = Robot::panda();
    let open = Robot::panda().with_held_joint("panda_finger_joint1", 0.04).unwrap();
    assert_ne!(closed.digest(), open.digest());
    assert_eq!(open.held_joints()[1].value, 0.04, "the mimic joint follows");
    let q = closed.home();
    let (a, b) = (fk(&closed, &q), fk(&open, &q));
    let left = closed.frame_index("panda_leftfinger").unwrap();
    let right = closed.frame_index("panda_rightfinger").unwrap();
    let gap =
        |f: &[Isometry3<Real>]| (f[left].translation.vector - f[right].translation.vector).norm();
    assert!(gap(&a) < 1e-12);
    assert!((gap(&b) - 0.08).abs() < 1e-12);
    let err = Robot::panda().with_held_joint("panda_finger_joint1", 0.05).unwrap_err().to_string();
    assert!(err.contains("[0, 0.04]"), "{err}");
    let err = Robot::panda().with_held_joint("panda_joint1", 0.1).unwrap_err().to_string();
    assert!(err.contains("panda_finger_joint1, panda_finger_joint2"), "{err}");
}

#[test]
fn self_collision_pairs_skip_adjacent_bodies() {
    let robot = Robot::panda();
    let pairs = robot.self_collision_pairs();
    assert!(!pairs.is_empty());
    let body = |k: usize| robot.frames()[k].body;
    let parent_body = |k: usize| robot.frames()[body(k)].parent.map(|p| robot.frames()[p].body);
    for &(a, b) in pairs {
        assert_ne!(body(a), body(b));
        assert_ne!(parent_body(a), Some(body(b)));
        assert_ne!(parent_body(b), Some(body(a)));
    }
    let names: Vec<(String, String)> = pairs
        .iter()
        .map(|&(a, b)| (robot.frames()[a].name.clone(), robot.frames()[b].name.clone()))
        .collect();
    // The hand against the base and the shoulder is checked.
    assert!(names.contains(&("panda_link0".into(), "panda_hand".into())), "{names:?}");
}

#[test]
fn digest_is_stable() {
    assert_eq!(Robot::panda().digest(), Robot::panda().digest());
    assert_eq!(digest_hex(b""), "cbf29ce484222325");
}

#[test]
fn the_digest_does_not_depend_on_where_the_files_are() {
    // The Panda's URDF and meshes copied to two folders: the same robot, the same digest (the
    // caches keyed by it are reused by a checkout elsewhere).
    let src = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../data/robots/panda");
    let copy = |dir: &std::path::Path| {
        std::fs::create_dir_all(dir.join("meshes")).unwrap();
        std::fs::copy(src.join("panda.urdf"), dir.join("panda.urdf")).unwrap();
        for e in std::fs::read_dir(src.join("meshes")).unwrap() {
            let e = e.unwrap();
            std::fs::copy(e.path(), dir.join("meshes").join(e.file_name())).unwrap();
        }
        Robot::from_urdf_file(&dir.join("panda.urdf"), &LoadOptions::default()).unwrap()
    };
    let tmp = tempfile::tempdir().unwrap();
    let (a, b) = (copy(&tmp.path().join("a")), copy(&tmp.path().join("b/deeper")));
    assert_eq!(a.digest(), b.digest());
    // A mesh of other content is another robot.
    let mesh = tmp.path().join("b/deeper/meshes/panda_link3.stl");
    std::fs::copy(src.join("meshes/panda_link4.stl"), &mesh).unwrap();
    let c = Robot::from_urdf_file(&tmp.path().join("b/deeper/panda.urdf"), &LoadOptions::default())
        .unwrap();
    assert_ne!(a.digest(), c.digest());
}
