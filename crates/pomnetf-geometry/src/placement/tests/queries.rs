//! `rest_of`, `pose_on`, `nearest` and `rests_over`.

use super::*;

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
