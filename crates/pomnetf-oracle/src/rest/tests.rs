use std::f64::consts::FRAC_PI_2;
use std::path::PathBuf;

use parry3d_f64::shape::SharedShape;
use pomnetf_geometry::{Object, Pose, Scene};

use super::*;

fn tabletop() -> Scene {
    Scene::builtin("tabletop").unwrap()
}

fn ball(radius: f64) -> Object {
    let parts = vec![(Isometry3::identity(), SharedShape::ball(radius))];
    Object::from_parts("ball", PathBuf::from("test:ball"), parts, None).unwrap()
}

#[track_caller]
fn check(object: &Object, pose: Pose, expect: Result<(), &str>) {
    let got = check_rest(&tabletop(), object, &pose, &OracleConfig::default());
    match (got, expect) {
        (Ok(()), Ok(())) => {}
        (Err(why), Err(part)) => assert!(why.contains(part), "{why:?} does not say {part:?}"),
        (got, expect) => panic!("{pose:?}: got {got:?}, expected {expect:?}"),
    }
}

#[test]
fn a_box_standing_on_the_table_rests_and_one_a_centimeter_up_does_not() {
    let sugar = Object::builtin("004_sugar_box").unwrap();
    let h = sugar.extents().z / 2.0;
    check(&sugar, Pose::new(0.5, 0.18, h, 0.0, 0.0, 0.3), Ok(()));
    check(
        &sugar,
        Pose::new(0.5, 0.18, h + 0.01, 0.0, 0.0, 0.3),
        Err("10.0 mm above support `table`"),
    );
    check(&sugar, Pose::new(0.5, 0.18, h + 0.002, 0.0, 0.0, 0.3), Ok(()));
    check(&sugar, Pose::new(0.5, 0.18, h - 0.0005, 0.0, 0.0, 0.3), Ok(()));
    check(&sugar, Pose::new(0.5, 0.18, h - 0.002, 0.0, 0.0, 0.3), Err("sinks 2.0 mm"));
    // On the block's top (z = 0.3), not on the table below it.
    check(&sugar, Pose::new(0.5, 0.0, 0.3 + h, 0.0, 0.0, 0.0), Ok(()));
    // Beyond the table's support rectangle (x 0.25..0.75).
    check(&sugar, Pose::new(0.2, 0.18, h, 0.0, 0.0, 0.0), Err("over none of the supports"));
}

#[test]
fn a_box_on_its_side_rests_but_tilted_or_on_an_edge_it_does_not() {
    let sugar = Object::builtin("004_sugar_box").unwrap();
    let e = sugar.extents();
    // On its side: roll a quarter turn, the y extent becomes the height.
    check(&sugar, Pose::new(0.5, 0.15, e.y / 2.0, FRAC_PI_2, 0.0, 0.0), Ok(()));
    // Tilted by 0.03 rad about x, its lowest edge on the table: the bottom face's far edge is
    // 2.7 mm up, out of the contact band, so the box stands on its edge. Tilted by 0.004 rad
    // (0.4 mm) the whole face is in the band: it settles onto it.
    let lowest = |roll: f64| (e.z / 2.0) * roll.cos() + (e.y / 2.0) * roll.sin();
    check(&sugar, Pose::new(0.5, 0.15, lowest(0.03), 0.03, 0.0, 0.0), Err("edge or a vertex"));
    check(&sugar, Pose::new(0.5, 0.15, lowest(0.004), 0.004, 0.0, 0.0), Ok(()));
    // A 1 cm cube tilted by 0.04 rad: its bottom face rises 0.4 mm, all of it in the band, at
    // an angle beyond the tolerance.
    let parts = vec![(Isometry3::identity(), SharedShape::cuboid(0.005, 0.005, 0.005))];
    let cube = Object::from_parts("cube", PathBuf::from("test:cube"), parts, None).unwrap();
    let low = 0.005 * 0.04f64.cos() + 0.005 * 0.04f64.sin();
    check(&cube, Pose::new(0.5, 0.15, low, 0.04, 0.0, 0.0), Err("tilted by 0.040 rad"));
    // On an edge: 45 degrees about x.
    let roll = std::f64::consts::FRAC_PI_4;
    check(&sugar, Pose::new(0.5, 0.15, lowest(roll), roll, 0.0, 0.0), Err("edge or a vertex"));
}

#[test]
fn round_objects_rest_on_a_point_or_a_line() {
    check(&ball(0.03), Pose::new(0.5, 0.18, 0.03, 0.4, 0.2, 0.1), Ok(()));
    check(&ball(0.03), Pose::new(0.5, 0.18, 0.04, 0.0, 0.0, 0.0), Err("10.0 mm above"));
    // The coffee can upright and on its side.
    let can = Object::builtin("002_master_chef_can").unwrap();
    let e = can.extents();
    check(&can, Pose::new(0.5, 0.18, e.z / 2.0, 0.0, 0.0, 0.0), Ok(()));
    check(&can, Pose::new(0.5, 0.18, e.x / 2.0, FRAC_PI_2, 0.0, 0.0), Ok(()));
}

#[test]
fn the_center_of_mass_weighs_parts_by_volume() {
    // Two cubes of 1 and 8 unit volumes along x: the centroid is 8/9 of the way.
    let parts = vec![
        (Isometry3::translation(0.0, 0.0, 0.0), SharedShape::cuboid(0.01, 0.01, 0.01)),
        (Isometry3::translation(0.09, 0.0, 0.0), SharedShape::cuboid(0.02, 0.02, 0.02)),
    ];
    let object = Object::from_parts("two", PathBuf::from("test:two"), parts, None).unwrap();
    let com = center_of_mass(&object);
    // The object frame is centered on the parts' box (x from -0.01 to 0.11: center 0.05).
    let want = 0.09 * 8.0 / 9.0 - 0.05;
    assert!((com.x - want).abs() < 1e-12 && com.y.abs() < 1e-12, "{com:?}");
}

#[test]
fn the_2d_hull_drops_inner_and_collinear_points() {
    let points: Vec<Point2<f64>> =
        [(0.0, 0.0), (1.0, 0.0), (0.5, 0.0), (1.0, 1.0), (0.0, 1.0), (0.5, 0.5)]
            .iter()
            .map(|&(x, y)| Point2::new(x, y))
            .collect();
    let hull = convex_hull_2d(&points);
    assert_eq!(hull.len(), 4, "{hull:?}");
    assert!((polygon_area(&hull) - 1.0).abs() < 1e-12);
    assert!((inside_distance(&hull, &Point2::new(0.5, 0.25)) - 0.25).abs() < 1e-12);
    assert!((inside_distance(&hull, &Point2::new(1.5, 0.5)) + 0.5).abs() < 1e-12);
}
