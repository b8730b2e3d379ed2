//! OBJ and STL loading: groups, both STL encodings, re-centering, collision models.

use pomnetf_geometry::math::Vector3;
use pomnetf_geometry::{CollisionModel, Object};

/// An axis-aligned box from (0, 0, 0) to `size` as 12 triangles, for writing test files.
fn box_triangles(size: [f32; 3]) -> Vec<[[f32; 3]; 3]> {
    let [x, y, z] = size;
    let v = |i: usize| {
        [
            if i & 1 != 0 { x } else { 0.0 },
            if i & 2 != 0 { y } else { 0.0 },
            if i & 4 != 0 { z } else { 0.0 },
        ]
    };
    let quads =
        [[0, 2, 3, 1], [4, 5, 7, 6], [0, 1, 5, 4], [2, 6, 7, 3], [0, 4, 6, 2], [1, 3, 7, 5]];
    quads.iter().flat_map(|q| [[v(q[0]), v(q[1]), v(q[2])], [v(q[0]), v(q[2]), v(q[3])]]).collect()
}

#[test]
fn ascii_and_binary_stl_load_and_recenter() {
    let dir = tempfile::tempdir().unwrap();
    let triangles = box_triangles([0.1, 0.2, 0.3]);
    let mut ascii = String::from("solid box\n");
    for t in &triangles {
        ascii.push_str("facet normal 0 0 0\nouter loop\n");
        for p in t {
            ascii.push_str(&format!("vertex {} {} {}\n", p[0] + 1.0, p[1], p[2]));
        }
        ascii.push_str("endloop\nendfacet\n");
    }
    ascii.push_str("endsolid box\n");
    let ascii_path = dir.path().join("box_ascii.stl");
    std::fs::write(&ascii_path, ascii).unwrap();
    let binary_path = dir.path().join("box_binary.stl");
    let mesh: Vec<stl_io::Triangle> = triangles
        .iter()
        .map(|t| stl_io::Triangle {
            normal: stl_io::Normal::new([0.0, 0.0, 0.0]),
            vertices: t.map(|p| stl_io::Vertex::new([p[0] + 1.0, p[1], p[2]])),
        })
        .collect();
    stl_io::write_stl(&mut std::fs::File::create(&binary_path).unwrap(), mesh.iter()).unwrap();
    for path in [ascii_path, binary_path] {
        let object = Object::from_mesh_file(&path, &CollisionModel::ConvexHull).unwrap();
        let e = object.extents();
        assert!((e - Vector3::new(0.1, 0.2, 0.3)).norm() < 1e-6, "{}: {e:?}", path.display());
        let offset = object.obj_from_file.translation.vector;
        assert!((offset + Vector3::new(1.05, 0.1, 0.15)).norm() < 1e-6, "{offset:?}");
    }
}

#[test]
fn obj_groups_are_convex_pieces() {
    // Two unit-ish boxes side by side, one `o` group each: as pieces they leave the notch free.
    let dir = tempfile::tempdir().unwrap();
    let mut text = String::new();
    let mut base = 1;
    for (name, offset) in [("left", 0.0f32), ("right", 0.3)] {
        text.push_str(&format!("o {name}\n"));
        let height = if name == "left" { 0.1 } else { 0.3 };
        let triangles = box_triangles([0.1, 0.1, height]);
        for t in &triangles {
            for p in t {
                text.push_str(&format!("v {} {} {}\n", p[0] + offset, p[1], p[2]));
            }
            text.push_str(&format!("f {} {} {}\n", base, base + 1, base + 2));
            base += 3;
        }
    }
    let path = dir.path().join("two.obj");
    std::fs::write(&path, &text).unwrap();
    let hull = Object::from_mesh_file(&path, &CollisionModel::ConvexHull).unwrap();
    let pieces =
        Object::from_mesh_file(&path, &CollisionModel::ConvexPieces(path.clone())).unwrap();
    assert_eq!(hull.parts().len(), 1);
    assert_eq!(pieces.parts().len(), 2);
    assert_eq!(hull.obj_from_file, pieces.obj_from_file, "one object frame per file");
    assert!((hull.extents() - Vector3::new(0.4, 0.1, 0.3)).norm() < 1e-6);
}

#[test]
fn panda_stl_meshes_load() {
    // Needs ../shared (the Panda's collision STLs).
    let Some(dir) =
        pomnetf_testkit::shared("assets/robots/panda/meshes/collision", "panda_stl_meshes_load")
    else {
        return;
    };
    for name in ["link0", "link3", "hand", "finger"] {
        let object =
            Object::from_mesh_file(&dir.join(format!("{name}.stl")), &CollisionModel::ConvexHull)
                .unwrap_or_else(|e| panic!("{e}"));
        let e = object.extents();
        assert!(e.min() > 0.005 && e.max() < 0.5, "{name}: extents {e:?}");
    }
}
