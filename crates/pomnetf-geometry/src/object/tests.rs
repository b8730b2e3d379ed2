use super::*;
use crate::shape::Primitive;
use approx::assert_relative_eq;

#[test]
fn parts_are_recentered_on_their_box() {
    let (iso, cube) = Primitive::Box { size: Vector3::new(0.1, 0.2, 0.3) }.to_shared();
    let shifted = Isometry3::from_parts(Translation3::new(1.0, 2.0, 3.0), Default::default()) * iso;
    let object =
        Object::from_parts("box", PathBuf::from("test"), vec![(shifted, cube)], None).unwrap();
    assert_relative_eq!(object.aabb().center().coords, Vector3::zeros(), epsilon = 1e-12);
    assert_relative_eq!(object.extents(), Vector3::new(0.1, 0.2, 0.3), epsilon = 1e-12);
    assert_relative_eq!(
        object.obj_from_file.translation.vector,
        Vector3::new(-1.0, -2.0, -3.0),
        epsilon = 1e-12
    );
}

#[test]
fn cloud_is_64_points_on_the_surface_and_deterministic() {
    let (iso, cube) = Primitive::Box { size: Vector3::new(0.1, 0.2, 0.3) }.to_shared();
    let object = Object::from_parts("box", PathBuf::from("test"), vec![(iso, cube)], None).unwrap();
    let cloud = object.cloud();
    assert_eq!(cloud.len(), N_CLOUD_POINTS);
    for p in cloud {
        // On the surface of the box: one coordinate at its half extent.
        let h = Vector3::new(0.05, 0.1, 0.15);
        let on_face = (0..3).any(|i| (p[i].abs() - h[i]).abs() < 1e-9);
        let inside = (0..3).all(|i| p[i].abs() <= h[i] + 1e-9);
        assert!(on_face && inside, "{p:?} is not on the box's surface");
    }
    assert_eq!(cloud, object.sample_cloud(N_CLOUD_POINTS).as_slice());
    // Farthest point sampling spreads the points: the 8 corners are near some of them.
    let spread = cloud.iter().map(|p| p.coords.norm()).fold(0.0, Real::max);
    assert!(spread > 0.17, "farthest sample {spread} should be near a corner (0.187)");
}

#[test]
fn samples_inside_other_parts_are_dropped() {
    // Two overlapping boxes: no cloud point may lie strictly inside the other box.
    let (i0, a) = Primitive::Box { size: Vector3::new(0.2, 0.1, 0.1) }.to_shared();
    let (i1, b) = Primitive::Box { size: Vector3::new(0.1, 0.2, 0.1) }.to_shared();
    let object =
        Object::from_parts("cross", PathBuf::from("test"), vec![(i0, a), (i1, b)], None).unwrap();
    for p in object.cloud() {
        let in_a = p.x.abs() < 0.1 - 1e-6 && p.y.abs() < 0.05 - 1e-6 && p.z.abs() < 0.05 - 1e-6;
        let in_b = p.x.abs() < 0.05 - 1e-6 && p.y.abs() < 0.1 - 1e-6 && p.z.abs() < 0.05 - 1e-6;
        assert!(!(in_a || in_b), "{p:?} is inside the object");
    }
}

#[test]
fn farthest_point_sampling_picks_extremes() {
    let samples: Vec<Point3<Real>> = (0..=10).map(|i| Point3::new(i as Real, 0.0, 0.0)).collect();
    let chosen = farthest_point_sampling(&samples, 3);
    let mut xs: Vec<Real> = chosen.iter().map(|p| p.x).collect();
    xs.sort_by(Real::total_cmp);
    assert_eq!(xs, vec![0.0, 5.0, 10.0]);
}

#[test]
fn embedded_set_loads_with_its_split() {
    let names = builtin_object_names().unwrap();
    assert!(!names.is_empty());
    let all = builtin_objects(None).unwrap();
    assert_eq!(all.len(), names.len());
    let unseen = builtin_objects(Some(Split::Unseen)).unwrap();
    assert!(unseen.iter().all(|o| o.split == Some(Split::Unseen)));
    let sugar = Object::builtin("004_sugar_box").unwrap();
    assert_eq!(sugar.cloud().len(), N_CLOUD_POINTS);
    assert!(matches!(Object::builtin("no_such_object"), Err(Error::UnknownName { .. })));
}
