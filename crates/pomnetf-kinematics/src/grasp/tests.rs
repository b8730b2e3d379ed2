use std::path::PathBuf;

use parry3d_f64::shape::SharedShape;
use pomnetf_geometry::load::TriangleMesh;

use super::*;
use crate::grasp::surface::Surface;

/// A box object of full side lengths `size`, its surface wound inward when `inward`.
fn box_object(size: [Real; 3], inward: bool) -> Object {
    let half = Vector3::from(size) / 2.0;
    let (vertices, mut indices) = Cuboid::new(half).to_trimesh();
    if inward {
        for t in &mut indices {
            t.swap(1, 2);
        }
    }
    let surface = TriangleMesh { vertices, indices, group_starts: Vec::new() };
    let parts = vec![(Isometry3::identity(), SharedShape::cuboid(half.x, half.y, half.z))];
    Object::from_parts("box", PathBuf::from("test:box"), parts, Some(surface)).unwrap()
}

#[test]
fn perpendicular_basis_is_right_handed() {
    for axis in [Vector3::x(), -Vector3::y(), Vector3::new(0.3, -0.5, 0.8).normalize()] {
        let (e1, e2) = perpendicular_basis(&axis);
        assert!((e1.norm() - 1.0).abs() < 1e-12 && (e2.norm() - 1.0).abs() < 1e-12);
        assert!(e1.dot(&axis).abs() < 1e-12 && e2.dot(&axis).abs() < 1e-12);
        assert!((e1.cross(&e2) - axis).norm() < 1e-12);
    }
}

#[test]
fn normals_face_outward_whatever_the_winding() {
    for inward in [false, true] {
        let object = box_object([0.04, 0.06, 0.1], inward);
        let surface = Surface::new(&object).unwrap();
        for (t, tri) in object.surface().indices.iter().enumerate() {
            let centroid = tri.iter().fold(Vector3::zeros(), |acc, &i| {
                acc + object.surface().vertices[i as usize].coords
            }) / 3.0;
            assert!(surface.normal(t).dot(&centroid) > 0.0, "inward {inward}, triangle {t}");
        }
    }
}

#[test]
fn a_ray_into_a_box_leaves_through_the_opposite_face() {
    let object = box_object([0.04, 0.06, 0.1], false);
    let surface = Surface::new(&object).unwrap();
    let start = Point3::new(-0.02, 0.01, 0.02);
    let mut exits = Vec::new();
    surface.exits(&start, &Vector3::x(), 0.1, &mut exits);
    assert_eq!(exits.len(), 1);
    let (q, t) = exits[0];
    assert!((q - Point3::new(0.02, 0.01, 0.02)).norm() < 1e-9, "{q}");
    assert!((surface.normal(t) - Vector3::x()).norm() < 1e-12);
    surface.exits(&start, &Vector3::x(), 0.03, &mut exits);
    assert!(exits.is_empty(), "too far");
}

#[test]
fn a_ray_through_a_cup_leaves_its_near_and_far_walls() {
    // A square "cup": four 2 mm walls around a 0.04 m cavity, and a bottom.
    let wall = |x: Real, y: Real, hx: Real, hy: Real| {
        (Isometry3::translation(x, y, 0.0), SharedShape::cuboid(hx, hy, 0.03))
    };
    let parts = vec![
        wall(-0.021, 0.0, 0.001, 0.022),
        wall(0.021, 0.0, 0.001, 0.022),
        wall(0.0, -0.021, 0.022, 0.001),
        wall(0.0, 0.021, 0.022, 0.001),
        (Isometry3::translation(0.0, 0.0, -0.029), SharedShape::cuboid(0.022, 0.022, 0.001)),
    ];
    let object = Object::from_parts("cup", PathBuf::from("test:cup"), parts, None).unwrap();
    let surface = Surface::new(&object).unwrap();
    let mut exits = Vec::new();
    // The object is re-centered: its walls span x in [-0.022, 0.022].
    let start = Point3::new(-0.022, 0.0, 0.01);
    surface.exits(&start, &Vector3::x(), 0.075, &mut exits);
    let xs: Vec<Real> = exits.iter().map(|(q, _)| q.x).collect();
    assert_eq!(xs.len(), 2, "{xs:?}");
    assert!((xs[0] + 0.020).abs() < 1e-9 && (xs[1] - 0.022).abs() < 1e-9, "{xs:?}");
}

#[test]
fn the_center_of_mass_of_a_mesh_is_its_volume_centroid() {
    // An L of two boxes as one closed mesh would need a mesher; a box off the origin will do.
    let object = box_object([0.04, 0.06, 0.1], true);
    let com = center_of_mass(&object);
    assert!(com.coords.norm() < 1e-12, "{com}");
    let mesh = TriangleMesh {
        vertices: object
            .surface()
            .vertices
            .iter()
            .map(|v| v + Vector3::new(1.0, 2.0, 3.0))
            .collect(),
        ..object.surface().clone()
    };
    let centroid = mesh.volume_centroid().unwrap();
    assert!((centroid - Point3::new(1.0, 2.0, 3.0)).norm() < 1e-12, "{centroid}");
}

#[test]
fn dedup_knows_the_hands_symmetry() {
    let grasp = |yaw: Real, x: Real, score: Real| Grasp {
        obj_from_grasp: Isometry3::new(Vector3::new(x, 0.0, 0.0), Vector3::z() * yaw),
        width: 0.03,
        opening: 0.035,
        score,
        contacts: [Point3::origin(); 2],
        contact_angles: [0.0; 2],
        com_distance: 0.0,
    };
    let cfg = GraspConfig::default();
    let sorted = vec![
        grasp(0.0, 0.0, 0.9),
        grasp(std::f64::consts::PI, 0.001, 0.8),
        grasp(0.1, 0.002, 0.7),
        grasp(0.5, 0.0, 0.6),
        grasp(0.0, 0.01, 0.5),
    ];
    let kept: Vec<Real> = dedup_sorted(sorted, &cfg).iter().map(|g| g.score).collect();
    assert_eq!(kept, vec![0.9, 0.6, 0.5]);
}
