//! Broken inputs give errors that name the file, the field and the value, never a panic.

use std::path::Path;

use pomnetf_geometry::{CollisionModel, Error, MeshErrorKind, Object, Pose, Scene};

const GOOD: &str = r#"
schema = 1
name = "one_box"
[workspace]
min = [0.0, 0.0, 0.0]
max = [1.0, 1.0, 1.0]
[robot]
base_xyz = [0.0, 0.0, 0.0]
[speed]
d_min = 0.005
d_max = 0.05
s_const = 1.0
[[obstacles]]
name = "block"
kind = "box"
size = [0.1, 0.2, 0.3]
xyz = [0.5, 0.5, 0.5]
"#;

#[track_caller]
fn check_scene_error(text: &str, want: &[&str]) {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("scene.toml");
    std::fs::write(&path, text).unwrap();
    let err = Scene::from_toml_file(&path).unwrap_err().to_string();
    assert!(err.contains("scene.toml"), "the error names the file: {err}");
    for w in want {
        assert!(err.contains(w), "the error should contain `{w}`: {err}");
    }
}

#[test]
fn good_scene_parses() {
    let scene = Scene::from_toml_str(GOOD, Path::new("good.toml"), Path::new(".")).unwrap();
    assert_eq!(scene.obstacles().len(), 1);
}

#[test]
fn unknown_key() {
    check_scene_error(&GOOD.replace("size = [0.1", "colour = \"red\"\nsize = [0.1"), &["colour"]);
    check_scene_error(&GOOD.replace("d_min = 0.005", "dmin = 0.005"), &["dmin"]);
}

#[test]
fn negative_box_size() {
    check_scene_error(
        &GOOD.replace("size = [0.1, 0.2, 0.3]", "size = [0.1, -0.2, 0.3]"),
        &["obstacles[0].size[1]", "-0.2", "positive"],
    );
}

#[test]
fn misplaced_and_missing_fields() {
    check_scene_error(
        &GOOD.replace("size = [0.1, 0.2, 0.3]", "radius = 0.1"),
        &["obstacles[0]", "radius"],
    );
    check_scene_error(
        &GOOD
            .replace("kind = \"box\"", "kind = \"cylinder\"")
            .replace("size = [0.1, 0.2, 0.3]", "radius = 0.1"),
        &["obstacles[0].height", "missing"],
    );
    check_scene_error(
        &GOOD.replace("kind = \"box\"", "kind = \"pyramid\""),
        &["obstacles[0].kind", "pyramid"],
    );
    check_scene_error(
        &GOOD.replace("max = [1.0, 1.0, 1.0]", "max = [1.0, 0.0, 1.0]"),
        &["workspace.max[1]"],
    );
    check_scene_error(&GOOD.replace("schema = 1", "schema = 2"), &["schema", "2"]);
    check_scene_error(&GOOD.replace("d_max = 0.05", "d_max = 0.001"), &["speed.d_max", "0.001"]);
    check_scene_error(
        &GOOD.replace("xyz = [0.5, 0.5, 0.5]", "xyz = [0.5, nan, 0.5]"),
        &["obstacles[0].xyz[1]", "NaN"],
    );
}

#[test]
fn missing_mesh_file() {
    let text = GOOD.replace(
        "kind = \"box\"\nsize = [0.1, 0.2, 0.3]",
        "kind = \"mesh\"\npath = \"meshes/vase.obj\"",
    );
    check_scene_error(&text, &["vase.obj", "not found"]);
    let err =
        Object::from_mesh_file(Path::new("/nonexistent/cup.stl"), &CollisionModel::ConvexHull)
            .unwrap_err();
    assert!(matches!(err, Error::Io { .. }) && err.to_string().contains("cup.stl"), "{err}");
}

#[test]
fn mesh_without_triangles() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("empty.obj");
    std::fs::write(&path, "# vertices but no faces\nv 0 0 0\nv 1 0 0\nv 0 1 0\n").unwrap();
    let err = Object::from_mesh_file(&path, &CollisionModel::ConvexHull).unwrap_err();
    assert!(matches!(err, Error::Mesh { kind: MeshErrorKind::NoTriangles, .. }), "{err}");
    assert!(err.to_string().contains("empty.obj") && err.to_string().contains("no triangles"));
    let flat = dir.path().join("flat.obj");
    std::fs::write(&flat, "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n").unwrap();
    let err = Object::from_mesh_file(&flat, &CollisionModel::ConvexHull).unwrap_err();
    assert!(matches!(err, Error::Mesh { kind: MeshErrorKind::Degenerate, .. }), "{err}");
    let bad = dir.path().join("bad.stl");
    std::fs::write(&bad, "solid x\n this is not stl\n").unwrap();
    let err = Object::from_mesh_file(&bad, &CollisionModel::ConvexHull).unwrap_err();
    assert!(err.to_string().contains("bad.stl"), "{err}");
}

#[test]
fn nan_in_a_pose() {
    let poses =
        [Pose::new(0.1, 0.2, 0.3, 0.0, 0.0, 0.0), Pose { pitch: f64::NAN, ..Pose::default() }];
    let err = pomnetf_geometry::error::check_poses_finite(&poses).unwrap_err().to_string();
    assert!(err.contains("pose 1") && err.contains("pitch") && err.contains("NaN"), "{err}");
}
