use std::f64::consts::{PI, TAU};
use std::path::PathBuf;

use approx::assert_relative_eq;
use pomnetf_testkit::{box_obstacle, scene_toml};
use proptest::prelude::{ProptestConfig, any, proptest};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use super::*;
use crate::error::Error;
use crate::object::Object;
use crate::object::builtin_objects;
use crate::scene::BUILTIN_SCENES;
use crate::scene::Scene;
use crate::shape::Primitive;

fn primitive_object(name: &str, primitive: Primitive) -> Object {
    Object::from_parts(name, PathBuf::from("test"), vec![primitive.to_shared()], None).unwrap()
}

fn box_object() -> Object {
    primitive_object("box", Primitive::Box { size: Vector3::new(0.1, 0.2, 0.3) })
}

fn rests(object: &Object) -> Rests {
    Rests::new(object, &RestConfig::default()).unwrap()
}

fn tabletop() -> Scene {
    Scene::builtin("tabletop").unwrap()
}

/// The face index whose normal is `normal`.
#[track_caller]
fn face_with_normal(rests: &Rests, normal: Vector3<Real>) -> usize {
    rests
        .faces()
        .iter()
        .position(|f| (f.normal - normal).norm() < 1e-9)
        .unwrap_or_else(|| panic!("no face with normal {normal:?}"))
}

/// The pose of `object` resting upright (its -z face down) on the table at `(x, y)`, its
/// lowest point `height` above the table, turned by `tilt` radians about the world x axis.
fn box_pose(x: Real, y: Real, height: Real, tilt: Real) -> Pose {
    // The box's lowest point along -z after the tilt: its half extents 0.05, 0.1, 0.15.
    let low = 0.1 * tilt.sin().abs() + 0.15 * tilt.cos();
    Pose::new(x, y, height + low, tilt, 0.0, 0.0)
}

#[test]
fn a_box_rests_on_its_six_faces() {
    let rests = rests(&box_object());
    let faces = rests.faces();
    assert_eq!(faces.len(), 6);
    // Largest first: the +-x faces (0.2 x 0.3), then +-y (0.1 x 0.3), then +-z (0.1 x 0.2).
    let want = [
        (Vector3::x(), 0.05, 0.06, 0.1),
        (Vector3::y(), 0.1, 0.03, 0.05),
        (Vector3::z(), 0.15, 0.02, 0.05),
    ];
    for (axis, offset, area, margin) in want {
        for normal in [axis, -axis] {
            let f = &faces[face_with_normal(&rests, normal)];
            assert_relative_eq!(f.offset, offset, epsilon = 1e-12);
            assert_relative_eq!(f.area, area, epsilon = 1e-12);
            assert_relative_eq!(f.com_margin, margin, epsilon = 1e-12);
            assert_relative_eq!(f.com_height, offset, epsilon = 1e-12);
            assert_eq!(f.polygon.len(), 4);
            assert!(f.flat);
            for p in &f.polygon {
                assert_relative_eq!(p.coords.dot(&normal), offset, epsilon = 1e-12);
            }
        }
    }
    let areas: Vec<Real> = faces.iter().map(|f| f.area).collect();
    assert!(areas.windows(2).all(|w| w[0] >= w[1] - 1e-12), "{areas:?}");
    assert_relative_eq!(rests.center_of_mass().coords, Vector3::zeros(), epsilon = 1e-12);
    assert_eq!(rests.round_radius(), None);
}

#[test]
fn a_cylinder_rests_on_its_caps_not_its_side() {
    let (radius, height) = (0.05, 0.2);
    let rests = rests(&primitive_object("can", Primitive::Cylinder { radius, height }));
    assert_eq!(rests.faces().len(), 2);
    // The caps as regular 32-gons inscribed in the circle.
    let n = RestConfig::default().curve_segments as Real;
    let area = n / 2.0 * radius * radius * (TAU / n).sin();
    for normal in [Vector3::z(), -Vector3::z()] {
        let f = &rests.faces()[face_with_normal(&rests, normal)];
        assert_relative_eq!(f.offset, height / 2.0, epsilon = 1e-12);
        assert_relative_eq!(f.area, area, epsilon = 1e-12);
        assert_relative_eq!(f.com_margin, radius * (PI / n).cos(), epsilon = 1e-12);
        assert!(f.flat);
    }
}

#[test]
fn the_mug_rests_on_its_bottom_its_rim_and_two_sides() {
    let object = Object::builtin("025_mug").unwrap();
    let rests = rests(&object);
    let faces = rests.faces();
    // What its hull gives: the bottom, the rim upside down, and two sides, each a strip from
    // the wall's foot to the rim's lip (so tilted 0.06 rad off the axis): one between the body
    // and the handle, one opposite the handle.
    assert_eq!(faces.len(), 4, "{faces:#?}");
    let bottom = &faces[face_with_normal(&rests, -Vector3::z())];
    // The bottom: the 24 wall boxes' feet, a regular 24-gon around the circle of radius 0.0412.
    let (r, n) = (0.0412, 24.0);
    assert_relative_eq!(bottom.area, n * r * r * (PI / n).tan(), max_relative = 1e-9);
    let _rim = &faces[face_with_normal(&rests, Vector3::z())];
    let sides: Vec<&RestingFace> = faces.iter().filter(|f| f.normal.z.abs() < 0.1).collect();
    assert_eq!(sides.len(), 2);
    for side in &sides {
        assert!(side.flat && side.com_margin >= side.required_margin);
        assert_relative_eq!(side.normal.z, -0.0595, epsilon = 1e-3);
    }
    // The handle is at +x: one side faces -x, away from it.
    assert!(sides.iter().any(|f| f.normal.x < -0.99));
    // Standing on its bottom and lying on a side both pass rest_of.
    let scene = tabletop();
    for face in [
        face_with_normal(&rests, -Vector3::z()),
        faces.iter().position(|f| f.normal.x < -0.99).unwrap(),
    ] {
        let pose = rests.pose_on(&scene, 0, face, [-0.15, 0.15], 0.3);
        let placement = rests.rest_of(&scene, &object, &pose).unwrap();
        assert_eq!((placement.support, placement.face), (0, face));
    }
}

#[test]
fn a_ball_rests_in_every_orientation() {
    let radius = 0.03;
    let object = primitive_object("ball", Primitive::Sphere { radius });
    let rests = rests(&object);
    assert_eq!(rests.round_radius(), Some(radius));
    assert!(!rests.faces().is_empty());
    assert!(rests.faces().iter().all(|f| !f.flat && f.com_margin > 0.0));
    // Its faces are placed at the sphere itself, so every one puts the ball at the gap.
    for f in rests.faces() {
        assert_relative_eq!(f.offset, radius, epsilon = 1e-12);
    }
    let scene = tabletop();
    let gap = RestConfig::default().gap;
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    for _ in 0..50 {
        let (roll, pitch, yaw) = crate::sample::uniform_rotation(&mut rng).euler_angles();
        let pose = Pose::new(0.35, 0.15, radius + gap, roll, pitch, yaw);
        let placement = rests.rest_of(&scene, &object, &pose).unwrap();
        assert_eq!(placement.support, 0);
        // The face reported is the one most nearly down.
        let down = pose.rotation().inverse() * -Vector3::z();
        let best = rests.faces().iter().map(|f| f.normal.dot(&down)).fold(Real::MIN, Real::max);
        assert!(rests.faces()[placement.face].normal.dot(&down) >= best - 1e-9);
        let lifted = Pose { z: pose.z + 0.01, ..pose };
        assert!(matches!(
            rests.rest_of(&scene, &object, &lifted),
            Err(NotARest::Above { height }) if (height - gap - 0.01).abs() < 1e-9
        ));
    }
    // nearest keeps a round object's orientation.
    let pose = Pose::new(0.35, 0.15, 0.2, 0.4, -0.3, 1.0);
    let near = rests.nearest(&scene, &object, &pose).unwrap();
    assert!(near.pose.rotation_angle(&pose) < 1e-9);
    assert_relative_eq!(near.pose.z, radius + gap, epsilon = 1e-12);
}

#[test]
fn the_six_builtin_balls_are_round() {
    let balls: Vec<Object> = builtin_objects(None)
        .unwrap()
        .into_iter()
        .filter(|o| o.parts().len() == 1 && o.parts()[0].1.as_ball().is_some())
        .collect();
    assert_eq!(balls.len(), 6);
    for ball in &balls {
        let radius = ball.parts()[0].1.as_ball().unwrap().radius;
        assert_eq!(rests(ball).round_radius(), Some(radius), "{}", ball.name);
    }
}

#[test]
fn refused_poses_say_why() {
    let object = box_object();
    let rests = rests(&object);
    let scene = tabletop();
    let gap = RestConfig::default().gap;
    let check = |pose: Pose| rests.rest_of(&scene, &object, &pose);
    let upright = face_with_normal(&rests, -Vector3::z());

    // Upright at the gap: a rest on the table, on the -z face.
    let placement = check(box_pose(0.35, 0.15, gap, 0.0)).unwrap();
    assert_eq!((placement.support, placement.face), (0, upright));
    // Tilted by 0.05 rad, lowest point at the gap.
    match check(box_pose(0.35, 0.15, gap, 0.05)) {
        Err(NotARest::Tilted { angle }) => assert_relative_eq!(angle, 0.05, epsilon = 1e-9),
        other => panic!("{other:?}"),
    }
    // Tilted within the tolerance is a rest.
    check(box_pose(0.35, 0.15, gap, 0.015)).unwrap();
    // One centimeter above the table.
    match check(box_pose(0.35, 0.15, 0.01, 0.0)) {
        Err(NotARest::Above { height }) => assert_relative_eq!(height, 0.01, epsilon = 1e-9),
        other => panic!("{other:?}"),
    }
    // Half a centimeter into the table.
    match check(box_pose(0.35, 0.15, -0.005, 0.0)) {
        Err(NotARest::Penetrating { depth }) => assert_relative_eq!(depth, 0.005, epsilon = 1e-9),
        other => panic!("{other:?}"),
    }
    // Touching the table is a rest; a micrometer in is not.
    check(box_pose(0.35, 0.15, 0.0, 0.0)).unwrap();
    assert!(matches!(check(box_pose(0.35, 0.15, -2e-6, 0.0)), Err(NotARest::Penetrating { .. })));
    // The table's rectangle ends at x = 0.75: the center of mass 1 cm beyond, then 2 mm inside.
    match check(box_pose(0.76, 0.15, gap, 0.0)) {
        Err(NotARest::Overhangs { margin }) => assert_relative_eq!(margin, -0.01, epsilon = 1e-9),
        other => panic!("{other:?}"),
    }
    match check(box_pose(0.748, 0.15, gap, 0.0)) {
        Err(NotARest::Overhangs { margin }) => assert_relative_eq!(margin, 0.002, epsilon = 1e-9),
        other => panic!("{other:?}"),
    }
    // Into the center block (x in [0.4, 0.6]): the box's +x face at x = 0.41.
    match check(box_pose(0.36, 0.0, gap, 0.0)) {
        Err(NotARest::Collides { clearance }) => assert!(clearance < 0.0),
        other => panic!("{other:?}"),
    }
    // Far from every support.
    assert_eq!(check(Pose::new(2.0, 2.0, 0.15, 0.0, 0.0, 0.0)), Err(NotARest::NoSupportBelow));
    // On the block: its top is a support too.
    let on_block = check(box_pose(0.5, 0.0, 0.3 + gap, 0.0)).unwrap();
    assert_eq!(on_block.support, 1);
}

#[test]
fn a_center_of_mass_beyond_the_face_is_unstable() {
    // A tall box (0.1 x 0.1 x 0.3) tilted 0.3 rad on its 0.1 x 0.1 end, with a tilt tolerance
    // that lets it through: the center of mass (0.15 above the face) moves 0.15 tan 0.3 = 0.046
    // toward the edge, leaving 0.004 of the 0.005 the face needs.
    let object = primitive_object("post", Primitive::Box { size: Vector3::new(0.1, 0.1, 0.3) });
    let cfg = RestConfig { tilt_tolerance: 0.5, ..RestConfig::default() };
    let rests = Rests::new(&object, &cfg).unwrap();
    let scene = tabletop();
    let tilt: Real = 0.3;
    let low = 0.05 * tilt.sin() + 0.15 * tilt.cos();
    let pose = Pose::new(0.35, 0.15, cfg.gap + low, tilt, 0.0, 0.0);
    match rests.rest_of(&scene, &object, &pose) {
        Err(NotARest::Unstable { com_margin }) => {
            assert_relative_eq!(com_margin, 0.05 - 0.15 * tilt.tan(), epsilon = 1e-9)
        }
        other => panic!("{other:?}"),
    }
}

#[test]
fn pose_on_puts_the_face_down_at_the_gap() {
    let object = box_object();
    let rests = rests(&object);
    let scene = tabletop();
    let gap = rests.config().gap;
    for face in 0..rests.faces().len() {
        let pose = rests.pose_on(&scene, 1, face, [0.02, -0.03], 0.7);
        let f = &rests.faces()[face];
        let world_normal = pose.rotation() * f.normal;
        // Poses at pitch +-pi/2 (a +-x face down) keep their angles to about 1e-8 rad.
        assert_relative_eq!(world_normal, -Vector3::z(), epsilon = 1e-7);
        assert_relative_eq!(pose.x, 0.52, epsilon = 1e-12);
        assert_relative_eq!(pose.y, -0.03, epsilon = 1e-12);
        assert_relative_eq!(pose.z, 0.3 + gap + f.offset, epsilon = 1e-12);
        let placement = rests.rest_of(&scene, &object, &pose).unwrap();
        assert_eq!((placement.support, placement.face), (1, face));
    }
}

/// An oracle for a sampled rest that shares no code with `rest_of`: the surface mesh's
/// vertices, the scene's distance query, the world polygon under the center of mass.
#[track_caller]
fn check_rest(scene: &Scene, object: &Object, rests: &Rests, placement: &Placement) {
    let cfg = rests.config();
    let pose = &placement.pose;
    let name = &object.name;
    assert_eq!(rests.rest_of(scene, object, pose), Ok(*placement), "{name} {pose:?}");
    assert!(scene.in_workspace(pose), "{name} {pose:?}");
    let support = &scene.supports[placement.support];
    let world_from_obj = pose.to_isometry();
    let support_from_obj = support.world_from_support.inv_mul(&world_from_obj);
    // The surface never dips below the gap; its lowest vertex lies at the gap, or a little above
    // on a tessellated curved surface.
    let low = object
        .surface()
        .vertices
        .iter()
        .map(|v| (support_from_obj * v).z)
        .fold(Real::INFINITY, Real::min);
    let size = object.extents().max();
    // (Poses with pitch +-pi/2, a +-x face down, keep their angles to about 1e-8 rad only.)
    assert!(low >= cfg.gap - 1e-7 && low <= cfg.gap + 0.04 * size, "{name}: lowest vertex {low}");
    let clearance = crate::distance::distance(scene, object, pose);
    // (More than the gap where the lowest point hangs beyond the support's obstacle's edge.)
    assert!(clearance > 0.0, "{name}: clearance {clearance}");
    // The center of mass over the rectangle and over the face's polygon, both seen from above.
    let com = support_from_obj * rests.center_of_mass();
    let [hx, hy] = [support.size[0] / 2.0, support.size[1] / 2.0];
    assert!(
        com.x.abs() <= hx - cfg.edge_margin + 1e-9 && com.y.abs() <= hy - cfg.edge_margin + 1e-9
    );
    let face = &rests.faces()[placement.face];
    if rests.round_radius().is_none() {
        assert_relative_eq!(support_from_obj.rotation * face.normal, -Vector3::z(), epsilon = 1e-7);
        let corners: Vec<[Real; 2]> =
            face.polygon.iter().map(|p| support_from_obj * p).map(|p| [p.x, p.y]).collect();
        // Seen from above, the polygon (counter-clockwise from below) runs clockwise.
        let n = corners.len();
        let inside = (0..n).all(|i| {
            let (a, b) = (corners[i], corners[(i + 1) % n]);
            (b[0] - a[0]) * (com.y - a[1]) - (b[1] - a[1]) * (com.x - a[0]) <= 1e-12
        });
        assert!(inside, "{name}: the center of mass is not over face {}", placement.face);
    }
}

#[test]
fn every_builtin_object_rests_on_the_tabletop_table() {
    let scene = tabletop();
    let mut counts = Vec::new();
    for object in builtin_objects(None).unwrap() {
        let rests = rests(&object);
        let mut rng = ChaCha8Rng::seed_from_u64(1);
        let on_table =
            rests.sample_where(&scene, &object, 20, &mut rng, &mut |p: &Placement| p.support == 0);
        for placement in &on_table {
            assert_eq!(placement.support, 0);
            check_rest(&scene, &object, &rests, placement);
        }
        counts.push((object.name.clone(), on_table.len()));
    }
    eprintln!("rests from 20 samples on the tabletop's table: {counts:?}");
    assert_eq!(counts.len(), 50);
    for (name, count) in &counts {
        assert_eq!(*count, 20, "{name}");
    }
}

#[test]
fn sampled_rests_cover_every_support_of_the_builtin_scenes() {
    // Objects standing tall enough for the U-tunnel's workspace (its origins 5 cm up at least).
    let names =
        ["003_cracker_box", "025_mug", "013_apple", "055_baseball", "043_phillips_screwdriver"];
    for scene_name in BUILTIN_SCENES {
        let scene = Scene::builtin(scene_name).unwrap();
        let mut per_support = vec![0; scene.supports.len()];
        for name in names {
            let object = Object::builtin(name).unwrap();
            let rests = rests(&object);
            let mut rng = ChaCha8Rng::seed_from_u64(2);
            for placement in rests.sample(&scene, &object, 30, &mut rng) {
                check_rest(&scene, &object, &rests, &placement);
                per_support[placement.support] += 1;
            }
        }
        assert!(per_support.iter().all(|&c| c > 0), "{scene_name}: {per_support:?}");
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 12, ..ProptestConfig::default() })]

    #[test]
    fn sampled_rests_pass_rest_of_and_the_oracle(seed in any::<u64>(), pick in 0usize..50, scene_pick in 0usize..3) {
        let objects = builtin_objects(None).unwrap();
        let object = &objects[pick];
        let scene = Scene::builtin(BUILTIN_SCENES[scene_pick]).unwrap();
        let rests = rests(object);
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        for placement in rests.sample(&scene, object, 5, &mut rng) {
            check_rest(&scene, object, &rests, &placement);
        }
    }
}

#[test]
fn sampling_is_seeded() {
    let object = Object::builtin("025_mug").unwrap();
    let rests = rests(&object);
    let scene = Scene::builtin("cabinet").unwrap();
    let draw = |seed| rests.sample(&scene, &object, 10, &mut ChaCha8Rng::seed_from_u64(seed));
    assert_eq!(draw(3), draw(3));
    assert_ne!(draw(3), draw(4));
    assert!(rests.sample(&scene, &object, 0, &mut ChaCha8Rng::seed_from_u64(3)).is_empty());
}

#[test]
fn nearest_puts_a_pose_in_the_air_down_under_it() {
    let object = box_object();
    let rests = rests(&object);
    let scene = tabletop();
    let gap = rests.config().gap;
    // 10 cm above the table, tilted 0.1 rad about x and turned 0.5 rad about z: upright, the
    // same yaw, at the same x and y.
    let pose = Pose::new(0.3, 0.17, 0.25, 0.1, 0.0, 0.5);
    let near = rests.nearest(&scene, &object, &pose).unwrap();
    assert_eq!(near.support, 0);
    assert_eq!(near.face, face_with_normal(&rests, -Vector3::z()));
    assert_relative_eq!(near.pose.x, 0.3, epsilon = 1e-12);
    assert_relative_eq!(near.pose.y, 0.17, epsilon = 1e-12);
    assert_relative_eq!(near.pose.z, 0.15 + gap, epsilon = 1e-12);
    assert_relative_eq!(near.pose.rotation_angle(&pose), 0.1, epsilon = 1e-9);
    assert_relative_eq!(near.pose.yaw, 0.5, epsilon = 1e-9);
    assert_eq!(rests.rest_of(&scene, &object, &near.pose), Ok(near));
    // Lying nearly on its side, above the block: on the block, on its side.
    let pose = Pose::new(0.5, 0.0, 0.5, 1.5, 0.0, 0.0);
    let near = rests.nearest(&scene, &object, &pose).unwrap();
    assert_eq!(near.support, 1);
    assert_eq!(near.face, face_with_normal(&rests, -Vector3::y()));
    assert_relative_eq!(near.pose.z, 0.3 + gap + 0.1, epsilon = 1e-12);
    // Beside the table's rectangle, or where the rest would meet the block: none.
    assert_eq!(rests.nearest(&scene, &object, &Pose::new(0.9, 0.0, 0.2, 0.0, 0.0, 0.0)), None);
    assert_eq!(rests.nearest(&scene, &object, &Pose::new(0.38, 0.0, 0.2, 0.0, 0.0, 0.0)), None);
}

#[test]
fn nearest_rests_pass_rest_of_for_every_builtin_object() {
    let scene = tabletop();
    let mut rng = ChaCha8Rng::seed_from_u64(5);
    for object in builtin_objects(None).unwrap() {
        let rests = rests(&object);
        let mut found = 0;
        for _ in 0..10 {
            // Near the table's corners, clear of the block for the widest object (the plate).
            let side = |rng: &mut ChaCha8Rng| if rng.random::<bool>() { 1.0 } else { -1.0 };
            let x = 0.5 + side(&mut rng) * rng.random_range(0.2..0.24);
            let y = side(&mut rng) * rng.random_range(0.2..0.24);
            let (roll, pitch, yaw) = crate::sample::uniform_rotation(&mut rng).euler_angles();
            let pose = Pose::new(x, y, 0.3, roll, pitch, yaw);
            if let Some(near) = rests.nearest(&scene, &object, &pose) {
                found += 1;
                check_rest(&scene, &object, &rests, &near);
            }
        }
        assert!(found > 0, "{}", object.name);
    }
}

#[test]
fn a_segment_has_no_rest_and_says_so() {
    let segment =
        parry3d_f64::shape::SharedShape::segment(Point3::origin(), Point3::new(0.1, 0.0, 0.0));
    let object = Object::from_parts(
        "stick",
        PathBuf::from("test"),
        vec![(Isometry3::identity(), segment)],
        None,
    )
    .unwrap();
    let err = Rests::new(&object, &RestConfig::default()).unwrap_err();
    assert!(matches!(err, Error::NoRest { .. }), "{err}");
    assert!(err.to_string().contains("`stick`"), "{err}");
}

#[test]
fn bad_settings_are_refused() {
    let object = box_object();
    for (cfg, field) in [
        (RestConfig { gap: 0.0, ..RestConfig::default() }, "gap"),
        (RestConfig { height_tolerance: 0.0005, ..RestConfig::default() }, "height_tolerance"),
        (RestConfig { tilt_tolerance: Real::NAN, ..RestConfig::default() }, "tilt_tolerance"),
        (RestConfig { curve_segments: 3, ..RestConfig::default() }, "curve_segments"),
    ] {
        let err = Rests::new(&object, &cfg).unwrap_err().to_string();
        assert!(err.contains(&format!("RestConfig.{field}")), "{err}");
    }
}

#[test]
fn the_config_reads_from_toml_with_defaults() {
    let cfg: RestConfig = toml::from_str("gap = 0.002\nedge_margin = 0.0").unwrap();
    assert_eq!(cfg, RestConfig { gap: 0.002, edge_margin: 0.0, ..RestConfig::default() });
    assert!(toml::from_str::<RestConfig>("gapp = 0.002").is_err());
}

#[test]
fn builtin_supports_lie_on_obstacles() {
    let want: [&[(&str, &str)]; 3] = [
        &[("table", "table"), ("block_top", "center_block")],
        &[("floor_left", "floor"), ("floor_right", "floor"), ("floor_front", "floor")],
        &[("cabinet_floor", "bottom"), ("shelf", "shelf")],
    ];
    for (scene_name, want) in BUILTIN_SCENES.iter().zip(want) {
        let scene = Scene::builtin(scene_name).unwrap();
        let got: Vec<(&str, &str)> = (0..scene.supports.len())
            .map(|i| {
                let obstacle = scene.support_obstacle(i).expect("a support on an obstacle");
                (scene.supports[i].name.as_str(), scene.obstacles()[obstacle].name.as_str())
            })
            .collect();
        assert_eq!(got, want);
    }
}

#[test]
fn an_obstacle_marked_support_gives_its_top() {
    let crate_box = box_obstacle(
        "crate",
        [0.3, 0.2, 0.1],
        [0.5, 0.0, 0.05],
        "rpy = [1.5707963267948966, 0.0, 0.4]\nsupport = true\n",
    );
    let drum = "[[obstacles]]\nname = \"drum\"\nkind = \"cylinder\"\nradius = 0.1\nheight = 0.4\n\
                xyz = [0.5, 0.3, 0.2]\nsupport = true\n";
    let text = scene_toml("boxes", [0.0, -0.5, 0.0], [1.0, 0.5, 1.0], &(crate_box + drum));
    let scene =
        Scene::from_toml_str(&text, std::path::Path::new("boxes.toml"), std::path::Path::new("."))
            .unwrap();
    assert_eq!(scene.supports.len(), 2);
    // The crate is rolled onto its side: its 0.3 x 0.1 face looks up, 0.1 above its center.
    let crate_top = &scene.supports[0];
    assert_eq!(crate_top.name, "crate");
    assert_relative_eq!(
        crate_top.world_from_support.translation.vector,
        Vector3::new(0.5, 0.0, 0.15),
        epsilon = 1e-12
    );
    assert_relative_eq!(
        crate_top.world_from_support.rotation * Vector3::z(),
        Vector3::z(),
        epsilon = 1e-12
    );
    let mut size = crate_top.size;
    size.sort_by(Real::total_cmp);
    assert_relative_eq!(size[0], 0.1, epsilon = 1e-12);
    assert_relative_eq!(size[1], 0.3, epsilon = 1e-12);
    let drum_top = &scene.supports[1];
    assert_relative_eq!(drum_top.world_from_support.translation.vector.z, 0.4, epsilon = 1e-12);
    assert_relative_eq!(drum_top.size[0], 0.1 * std::f64::consts::SQRT_2, epsilon = 1e-12);
    assert_eq!(scene.support_obstacle(0), Some(0));
    assert_eq!(scene.support_obstacle(1), Some(1));
    // Rests land on both.
    let object = Object::builtin("055_baseball").unwrap();
    let rests = rests(&object);
    let placements = rests.sample(&scene, &object, 20, &mut ChaCha8Rng::seed_from_u64(0));
    for support in 0..2 {
        assert!(placements.iter().any(|p| p.support == support));
    }
    for p in &placements {
        check_rest(&scene, &object, &rests, p);
    }
    // Sanity of the oracle's distance: the drum's top center is inside the drum, just under.
    let drum = &scene.obstacles()[1];
    let below = Point3::new(0.5, 0.3, 0.399);
    assert!(drum.shape.contains_point(&drum.world_from_shape, &below));
}

#[test]
fn rests_over_a_point_put_each_face_down_under_it_at_each_yaw() {
    let object = box_object();
    let rests = rests(&object);
    let scene = tabletop();
    let yaws = [0.0, PI / 2.0, PI, 1.5 * PI];
    // 25 cm above the table, in its corner away from the block.
    let point = Point3::new(0.3, 0.22, 0.25);
    let over = rests.rests_over(&scene, &object, &point, 6, &yaws);
    let mut faces: Vec<usize> = over.iter().map(|p| p.face).collect();
    faces.dedup();
    assert!(faces.len() >= 3, "faces {faces:?}");
    assert!(over.len() <= 6 * yaws.len());
    for p in &over {
        assert_eq!(p.support, 0);
        assert_relative_eq!(p.pose.x, 0.3, epsilon = 1e-12);
        assert_relative_eq!(p.pose.y, 0.22, epsilon = 1e-12);
        check_rest(&scene, &object, &rests, p);
        let down = p.pose.rotation() * rests.faces()[p.face].normal;
        assert_relative_eq!(down.z, -1.0, epsilon = 1e-9);
    }
    // Of one face, the yaws turn the rest about the table's normal by quarters.
    let upright: Vec<&Placement> = over.iter().filter(|p| p.face == faces[0]).collect();
    assert!(upright.len() >= 2);
    for w in upright.windows(2) {
        let turn = w[1].pose.rotation() * w[0].pose.rotation().inverse();
        let (axis, angle) = turn.axis_angle().unwrap();
        assert_relative_eq!(axis.z.abs(), 1.0, epsilon = 1e-9);
        let quarters = angle / (PI / 2.0);
        assert_relative_eq!(quarters, quarters.round(), epsilon = 1e-9);
    }
    // One face only; none beside the table; none for a ball (every orientation rests).
    let first = rests.rests_over(&scene, &object, &point, 1, &yaws);
    assert!(!first.is_empty() && first.iter().all(|p| p.face == 0));
    assert!(rests.rests_over(&scene, &object, &Point3::new(0.9, 0.0, 0.2), 6, &yaws).is_empty());
    let ball = primitive_object("ball", Primitive::Sphere { radius: 0.03 });
    assert!(
        Rests::new(&ball, &RestConfig::default())
            .unwrap()
            .rests_over(&scene, &ball, &point, 6, &yaws)
            .is_empty()
    );
}
