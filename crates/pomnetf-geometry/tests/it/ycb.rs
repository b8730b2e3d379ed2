//! Real YCB meshes from `../shared/assets/ycb` (this test needs ../shared; it skips loudly
//! without it): re-centered boxes against DETAILS.tsv, distances against brute force.

use std::collections::HashMap;

use parry3d_f64::bounding_volume::Aabb;
use pomnetf_geometry::distance::distance;
use pomnetf_geometry::math::{Isometry3, Point3, Real, Translation3, UnitQuaternion, Vector3};
use pomnetf_geometry::sample::uniform_rotation;
use pomnetf_geometry::{CollisionModel, Object, Obstacle, Pose, Primitive, Scene, SpeedConstants};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

const MESHES: [&str; 12] = [
    "002_master_chef_can",
    "003_cracker_box",
    "004_sugar_box",
    "005_tomato_soup_can",
    "006_mustard_bottle",
    "010_potted_meat_can",
    "013_apple",
    "021_bleach_cleanser",
    "024_bowl",
    "025_mug",
    "055_baseball",
    "077_rubiks_cube",
];

/// DETAILS.tsv rows: name -> (min, max) of the original mesh.
fn details(dir: &std::path::Path) -> HashMap<String, ([Real; 3], [Real; 3])> {
    let text = std::fs::read_to_string(dir.join("DETAILS.tsv")).unwrap();
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split('\t').collect();
    let col = |name: &str| header.iter().position(|h| *h == name).unwrap();
    let (mins, maxs) = (["min_x", "min_y", "min_z"].map(col), ["max_x", "max_y", "max_z"].map(col));
    lines
        .map(|line| {
            let cells: Vec<&str> = line.split('\t').collect();
            let num = |i: usize| cells[i].parse::<Real>().unwrap();
            (cells[0].to_string(), (mins.map(num), maxs.map(num)))
        })
        .collect()
}

#[test]
fn recentered_boxes_match_details() {
    let Some(dir) = crate::shared_ycb("recentered_boxes_match_details") else { return };
    let details = details(&dir);
    for name in MESHES {
        let object =
            Object::from_mesh_file(&dir.join(format!("{name}.obj")), &CollisionModel::ConvexHull)
                .unwrap();
        let (min, max) = details[name];
        let want_extent = Vector3::from(max) - Vector3::from(min);
        let want_center = (Vector3::from(max) + Vector3::from(min)) / 2.0;
        let aabb = object.aabb();
        for i in 0..3 {
            assert!((aabb.maxs[i] - want_extent[i] / 2.0).abs() < 1e-3, "{name}: max[{i}]");
            assert!((aabb.mins[i] + want_extent[i] / 2.0).abs() < 1e-3, "{name}: min[{i}]");
        }
        let offset = object.obj_from_file.translation.vector;
        assert!((offset + want_center).norm() < 1e-3, "{name}: re-centering offset {offset:?}");
        assert_eq!(object.cloud().len(), 64);
    }
}

/// The distance from a point to a box of half extents `h` at `world_from_box`.
fn point_box_distance(
    world_from_box: &Isometry3<Real>,
    h: &Vector3<Real>,
    p: &Point3<Real>,
) -> Real {
    let q = world_from_box.inverse_transform_point(p);
    let outside = Vector3::from_fn(|i, _| (q[i].abs() - h[i]).max(0.0));
    outside.norm()
}

/// Many points on a posed triangle surface: its vertices and about one sample per 2 mm^2.
fn surface_points(
    vertices: &[Point3<Real>],
    indices: &[[u32; 3]],
    world_from_obj: &Isometry3<Real>,
    rng: &mut impl Rng,
) -> Vec<Point3<Real>> {
    let mut res: Vec<Point3<Real>> = vertices.iter().map(|v| world_from_obj * v).collect();
    for t in indices {
        let [a, b, c] = t.map(|i| vertices[i as usize]);
        let area = (b - a).cross(&(c - a)).norm() / 2.0;
        for _ in 0..(area / 2e-6).ceil() as usize {
            let (mut u, mut v): (Real, Real) = (rng.random(), rng.random());
            if u + v > 1.0 {
                (u, v) = (1.0 - u, 1.0 - v);
            }
            res.push(world_from_obj * (a + (b - a) * u + (c - a) * v));
        }
    }
    res
}

fn brute_force(
    points: &[Point3<Real>],
    world_from_box: &Isometry3<Real>,
    half: &Vector3<Real>,
) -> Real {
    points
        .iter()
        .map(|p| point_box_distance(world_from_box, half, p))
        .fold(Real::INFINITY, Real::min)
}

#[test]
fn posed_mesh_distances_match_brute_force() {
    let Some(dir) = crate::shared_ycb("posed_mesh_distances_match_brute_force") else { return };
    let world_from_box = Isometry3::from_parts(
        Translation3::new(0.0, 0.0, 0.0),
        UnitQuaternion::from_euler_angles(0.1, -0.2, 0.3),
    );
    let half = Vector3::new(0.2, 0.15, 0.1);
    let scene = Scene::new(
        "box".into(),
        String::new(),
        "test".into(),
        Aabb::new(Point3::new(-1.0, -1.0, -1.0), Point3::new(1.0, 1.0, 1.0)),
        Isometry3::identity(),
        Vec::new(),
        SpeedConstants { d_min: 0.005, d_max: 0.05, s_const: 1.0 },
        vec![Obstacle::primitive("box", Primitive::Box { size: half * 2.0 }, world_from_box)],
    );
    let mut rng = ChaCha8Rng::seed_from_u64(42);
    let mut checked = 0;
    for name in MESHES {
        let path = dir.join(format!("{name}.obj"));
        let hull = Object::from_mesh_file(&path, &CollisionModel::ConvexHull).unwrap();
        let pieces_path = dir.join("convex").join(format!("{name}.obj"));
        let pieces =
            Object::from_mesh_file(&path, &CollisionModel::ConvexPieces(pieces_path)).unwrap();
        for _ in 0..4 {
            // A random orientation, the center 5-20 cm outside the box in a random direction.
            let rotation = uniform_rotation(&mut rng);
            let dir3 = pomnetf_geometry::sample::uniform_direction(&mut rng);
            let radius = hull.extents().norm() / 2.0;
            let reach = half.norm() + radius + rng.random_range(0.0..0.1);
            let world_from_obj = Isometry3::from_parts(Translation3::from(dir3 * reach), rotation);
            let pose = Pose::from_isometry(&world_from_obj);
            let mesh = hull.surface();
            let mesh_points =
                surface_points(&mesh.vertices, &mesh.indices, &world_from_obj, &mut rng);
            let brute_mesh = brute_force(&mesh_points, &world_from_box, &half);
            if brute_mesh <= 0.002 {
                continue;
            }
            let (obj_from_hull, hull_shape) = &hull.parts()[0];
            let (hull_vertices, hull_indices) =
                hull_shape.as_convex_polyhedron().expect("a convex hull").to_trimesh();
            let world_from_hull = world_from_obj * obj_from_hull;
            let hull_points =
                surface_points(&hull_vertices, &hull_indices, &world_from_hull, &mut rng);
            let brute_hull = brute_force(&hull_points, &world_from_box, &half);
            let d_hull = distance(&scene, &hull, &pose);
            let d_pieces = distance(&scene, &pieces, &pose);
            // Our query on the hull against brute force on the hull's own surface.
            assert!(
                d_hull <= brute_hull + 1e-9,
                "{name}: hull {d_hull} > brute force {brute_hull}"
            );
            assert!(
                brute_hull - d_hull < 1e-3,
                "{name}: hull {d_hull} vs brute force {brute_hull}"
            );
            // The hull contains the mesh, so it is never farther than the mesh's points.
            assert!(d_hull <= brute_mesh + 1e-9, "{name}: hull {d_hull} > mesh {brute_mesh}");
            // The convex pieces follow the mesh up to the decomposition's error.
            assert!(
                (d_pieces - brute_mesh).abs() < 0.005,
                "{name}: pieces {d_pieces} vs mesh {brute_mesh}"
            );
            checked += 1;
        }
    }
    assert!(checked >= 30, "only {checked} poses were separated from the box");
}

#[test]
fn real_meshes_rest_on_the_table() {
    let Some(dir) = crate::shared_ycb("real_meshes_rest_on_the_table") else { return };
    let scene = Scene::builtin("tabletop").unwrap();
    let cfg = pomnetf_geometry::RestConfig::default();
    for name in MESHES {
        let pieces = dir.join("convex").join(format!("{name}.obj"));
        for collision in [CollisionModel::ConvexHull, CollisionModel::ConvexPieces(pieces)] {
            let object =
                Object::from_mesh_file(&dir.join(format!("{name}.obj")), &collision).unwrap();
            let rests = pomnetf_geometry::Rests::new(&object, &cfg).unwrap();
            let mut rng = ChaCha8Rng::seed_from_u64(0);
            let placements = rests.sample(&scene, &object, 10, &mut rng);
            assert!(!placements.is_empty(), "{name}: {} faces", rests.faces().len());
            for p in &placements {
                assert_eq!(rests.rest_of(&scene, &object, &p.pose), Ok(*p), "{name}");
                assert!(distance(&scene, &object, &p.pose) > 0.0, "{name}");
            }
        }
    }
}
