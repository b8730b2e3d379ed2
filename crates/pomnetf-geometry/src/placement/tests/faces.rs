//! The resting faces of primitives, built-in objects and degenerate ones, and the settings.

use super::*;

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
