use super::*;
use crate::fk::fk;
use parry3d_f64::shape::SharedShape;
use pomnetf_geometry::math::{Translation3, UnitQuaternion, Vector3};
use pomnetf_testkit::{box_obstacle, scene_toml};
use std::path::{Path, PathBuf};

/// The Panda's workspace above a table top at z = 0.
fn table_toml() -> String {
    scene_toml(
        "table",
        [0.3, -0.3, 0.0],
        [0.7, 0.3, 0.5],
        &box_obstacle("table", [1.5, 1.5, 0.04], [0.3, 0.0, -0.02], ""),
    )
}

fn table() -> Scene {
    Scene::from_toml_str(&table_toml(), Path::new("table.toml"), Path::new(".")).unwrap()
}

/// A configuration with the TCP at `(0.5, 0, z)` pointing down, by IK.
fn hand_down_at(robot: &Robot, z: Real) -> Vec<Real> {
    let target = Isometry3::from_parts(
        Translation3::new(0.5, 0.0, z),
        UnitQuaternion::from_euler_angles(std::f64::consts::PI, 0.0, 0.0),
    );
    let seed = [0.0, -0.3, 0.0, -2.2, 0.0, 1.9, 0.785];
    crate::ik::solve(robot, &target, Some(&seed), &crate::ik::IkConfig::default())
        .unwrap()
        .solution()
        .expect("reachable")
        .to_vec()
}

#[test]
fn hand_above_the_table_is_free_and_in_it_is_not() {
    let robot = Robot::panda();
    let scene = table();
    let mut ws = CollisionWorkspace::new(&robot);
    let cfg = CollisionConfig::default();
    // The fingertips reach 9 mm past the TCP: free at 2 cm, touching at 5 mm.
    let above = hand_down_at(&robot, 0.02);
    assert_eq!(check_q(&robot, &scene, &above, None, &cfg, &mut ws), None);
    let into = hand_down_at(&robot, 0.005);
    let contact =
        check_q(&robot, &scene, &into, None, &cfg, &mut ws).expect("the fingers touch the table");
    let Contact::LinkObstacle { link, obstacle } = contact else { panic!("{contact:?}") };
    assert!(robot.frames()[link].name.contains("finger"), "{}", contact.describe(&robot, &scene));
    assert_eq!(scene.obstacles()[obstacle].name, "table");
    // With a 2 cm margin the hand at 2 cm is too close.
    let margin = CollisionConfig { margin: 0.02, ..cfg };
    assert!(check_q(&robot, &scene, &above, None, &margin, &mut ws).is_some());
}

#[test]
fn attached_object_moves_with_the_hand() {
    let robot = Robot::panda();
    let scene = table();
    let mut ws = CollisionWorkspace::new(&robot);
    let cfg = CollisionConfig::default();
    let parts = vec![(Isometry3::identity(), SharedShape::cuboid(0.02, 0.02, 0.05))];
    let object = Object::from_parts("bar", PathBuf::from("test:bar"), parts, None).unwrap();
    // Held between the fingers: overlapping them is the grasp, not a collision.
    let held = Attached { object: &object, tool_from_obj: Isometry3::identity() };
    let high = hand_down_at(&robot, 0.2);
    assert_eq!(check_q(&robot, &scene, &high, Some(&held), &cfg, &mut ws), None);
    // 4 cm above the table, the bar's lower end (5 cm below the TCP) is in the table.
    let low = hand_down_at(&robot, 0.04);
    assert_eq!(check_q(&robot, &scene, &low, None, &cfg, &mut ws), None, "the hand alone is free");
    let contact = check_q(&robot, &scene, &low, Some(&held), &cfg, &mut ws);
    assert_eq!(contact, Some(Contact::AttachedObstacle { obstacle: 0 }));
    // A long object reaching back past the wrist hits link6.
    let parts = vec![(Isometry3::identity(), SharedShape::cuboid(0.01, 0.01, 0.2))];
    let pole = Object::from_parts("pole", PathBuf::from("test:pole"), parts, None).unwrap();
    let back = Attached {
        object: &pole,
        tool_from_obj: Isometry3::from_parts(
            Translation3::new(0.0, 0.0, -0.25),
            UnitQuaternion::identity(),
        ),
    };
    let contact = check_q(&robot, &scene, &high, Some(&back), &cfg, &mut ws)
        .expect("the pole hits the wrist");
    let Contact::AttachedLink { link } = contact else { panic!("{contact:?}") };
    let name = &robot.frames()[link].name;
    assert!(name == "panda_link5" || name == "panda_link6", "{}", contact.describe(&robot, &scene));
}

#[test]
fn self_collision_is_found() {
    let robot = Robot::panda();
    let scene = table();
    let mut ws = CollisionWorkspace::new(&robot);
    let cfg = CollisionConfig::default();
    // The elbow folded fully and the wrist turned back brings the hand onto the upper arm.
    let folded = [0.0, 0.0, 0.0, -3.0718, 0.0, 0.0, 0.0];
    let contact = check_q(&robot, &scene, &folded, None, &cfg, &mut ws);
    assert!(matches!(contact, Some(Contact::SelfCollision { .. })), "{contact:?}");
    let off = CollisionConfig { self_collision: false, ..cfg };
    assert_eq!(check_q(&robot, &scene, &folded, None, &off, &mut ws), None);
    // Ready is free.
    let ready = [0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785];
    assert_eq!(check_q(&robot, &scene, &ready, None, &cfg, &mut ws), None);
}

#[test]
fn random_configurations_are_mostly_free_of_self_collision() {
    use rand::SeedableRng;
    let robot = Robot::panda();
    let empty = Scene::new(
        "empty".into(),
        String::new(),
        PathBuf::from("test:empty"),
        Aabb::new(Point3::origin(), Point3::new(1.0, 1.0, 1.0)),
        Isometry3::identity(),
        Vec::new(),
        pomnetf_geometry::SpeedConstants { d_min: 0.005, d_max: 0.05, s_const: 1.0 },
        Vec::new(),
    );
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(9);
    let n = 1000;
    let colliding = (0..n)
        .filter(|_| {
            let q = robot.random_q(&mut rng);
            let frames = fk(&robot, &q);
            check_frames(&robot, &empty, &frames, None, &CollisionConfig::default()).is_some()
        })
        .count();
    // The Panda folds onto itself in a part of its joint space, not in most of it.
    assert!(colliding > 0 && colliding * 2 < n, "{colliding} of {n}");
    let aabb = robot_aabb(&robot, &empty, &fk(&robot, &robot.home()));
    assert!(aabb.maxs.z > 0.8 && aabb.mins.z > 0.0, "{aabb:?}");
    let _ = Vector3::<Real>::zeros();
}

use pomnetf_geometry::math::Point3;

#[test]
fn the_tool_body_alone_finds_the_hand_in_the_table() {
    let robot = Robot::panda();
    let scene = table();
    let body = ToolBody::new(&robot);
    // link7, the flange, the hand and both fingers.
    assert!(body.len() >= 4, "{} shapes", body.len());
    for (z, hits) in [(0.02, false), (0.005, true)] {
        let q = hand_down_at(&robot, z);
        let tool = crate::fk::tool_pose(&robot, &q);
        assert_eq!(body.hits_scene(&scene, &tool, 0.0).is_some(), hits, "z = {z}");
    }
    assert!(
        body.hits_scene(&scene, &crate::fk::tool_pose(&robot, &hand_down_at(&robot, 0.02)), 0.02)
            .is_some()
    );
}

#[test]
fn where_the_tool_body_hits_the_scene_the_whole_arm_does() {
    // The filter's promise: a tool pose where the body touches an obstacle has no free
    // configuration. Random configurations, some with the hand in the table.
    use rand::SeedableRng;
    let robot = Robot::panda();
    let scene = table();
    let body = ToolBody::new(&robot);
    let cfg = CollisionConfig { self_collision: false, ..CollisionConfig::default() };
    let mut ws = CollisionWorkspace::new(&robot);
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(3);
    let mut hits = 0;
    for _ in 0..500 {
        let q = robot.random_q(&mut rng);
        let tool = crate::fk::tool_pose(&robot, &q);
        if body.hits_scene(&scene, &tool, 0.0).is_some() {
            hits += 1;
            let contact = check_q(&robot, &scene, &q, None, &cfg, &mut ws);
            assert!(
                matches!(contact, Some(Contact::LinkObstacle { .. })),
                "the tool body hits the table at {q:?}, check_q says {contact:?}"
            );
        }
    }
    assert!(hits > 10, "only {hits} of 500 random configurations put the hand in the table");
}

#[test]
fn the_closed_form_cylinder_box_is_parrys() {
    use rand::{Rng, SeedableRng};
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(5);
    let cylinder = SharedShape::cylinder(0.092, 0.06);
    let cuboid = SharedShape::cuboid(0.1, 0.02, 0.3);
    for _ in 0..200 {
        let pose = Isometry3::from_parts(
            Translation3::new(rng.random(), rng.random(), rng.random()),
            UnitQuaternion::from_euler_angles(
                rng.random_range(-3.0..3.0),
                rng.random_range(-1.5..1.5),
                rng.random_range(-3.0..3.0),
            ),
        );
        for shape in [&cylinder, &cuboid] {
            let (ours, parry) = (shape_aabb(&pose, shape), shape.compute_aabb(&pose));
            assert!((ours.mins - parry.mins).norm() < 1e-9, "{ours:?} vs {parry:?}");
            assert!((ours.maxs - parry.maxs).norm() < 1e-9, "{ours:?} vs {parry:?}");
        }
    }
}

#[test]
fn the_hand_opens_and_an_object_it_does_not_hold_is_checked_against_every_link() {
    // The Panda's fingers: closed at 0, each at `w / 2` when the hand opens to `w`.
    let robot = Robot::panda();
    let q = robot.home();
    let finger_y = |r: &Robot, name: &str| {
        let frames = fk(r, &q);
        let k = r.frame_index(name).unwrap();
        (frames[r.tool()].inverse() * frames[k]).translation.vector.y
    };
    let open = robot.with_opening(0.06);
    assert!((finger_y(&open, "panda_leftfinger") - 0.03).abs() < 1e-12);
    assert!((finger_y(&open, "panda_rightfinger") + 0.03).abs() < 1e-12);
    assert!(finger_y(&robot, "panda_leftfinger").abs() < 1e-12, "closed by default");
    // Clamped into the joints' limits; the same model otherwise (no new self-collision pairs).
    let wide = robot.with_opening(0.5);
    assert!((finger_y(&wide, "panda_leftfinger") - 0.04).abs() < 1e-12);
    assert_eq!(open.self_collision_pairs(), robot.self_collision_pairs());
    assert_ne!(open.digest(), robot.digest());
    // A ball of 1 cm radius at the TCP: inside the closed fingers, clear of the open ones.
    let ball = Object::from_parts(
        "ball",
        PathBuf::from("test:ball"),
        vec![(Isometry3::identity(), SharedShape::ball(0.01))],
        None,
    )
    .unwrap();
    let scene = table();
    for (r, touches) in [(&robot, true), (&open, false)] {
        let frames = fk(r, &q);
        let world_from_obj = scene.world_from_base * frames[r.tool()];
        let contact =
            object_contact(r, &scene.world_from_base, &frames, &ball, &world_from_obj, 0.0);
        assert_eq!(contact.is_some(), touches, "{contact:?}");
        if let Some(link) = contact {
            assert!(r.frames()[link].name.contains("finger"), "{}", r.frames()[link].name);
        }
    }
}
