//! Broken inputs give errors that name the file, the field and the value, never a panic.

use std::path::Path;

use pomnetf_geometry::{CollisionModel, Error, FieldErrorKind, MeshErrorKind, Object, Pose, Scene};
use pomnetf_testkit::{box_obstacle, scene_toml};

/// A scene of one box, `block`, 0.1 x 0.2 x 0.3 m at (0.5, 0.5, 0.5) in the unit cube.
fn good() -> String {
    scene_toml(
        "one_box",
        [0.0, 0.0, 0.0],
        [1.0, 1.0, 1.0],
        &box_obstacle("block", [0.1, 0.2, 0.3], [0.5, 0.5, 0.5], ""),
    )
}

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
    let scene = Scene::from_toml_str(&good(), Path::new("good.toml"), Path::new(".")).unwrap();
    assert_eq!(scene.obstacles().len(), 1);
}

#[test]
fn unknown_key() {
    check_scene_error(&good().replace("size = [0.1", "colour = \"red\"\nsize = [0.1"), &["colour"]);
    check_scene_error(&good().replace("d_min = 0.005", "dmin = 0.005"), &["dmin"]);
}

#[test]
fn negative_box_size() {
    check_scene_error(
        &good().replace("size = [0.1, 0.2, 0.3]", "size = [0.1, -0.2, 0.3]"),
        &["obstacles[0].size[1]", "-0.2", "positive"],
    );
}

#[test]
fn misplaced_and_missing_fields() {
    check_scene_error(
        &good().replace("size = [0.1, 0.2, 0.3]", "radius = 0.1"),
        &["obstacles[0]", "radius"],
    );
    check_scene_error(
        &good()
            .replace("kind = \"box\"", "kind = \"cylinder\"")
            .replace("size = [0.1, 0.2, 0.3]", "radius = 0.1"),
        &["obstacles[0].height", "missing"],
    );
    check_scene_error(
        &good().replace("kind = \"box\"", "kind = \"pyramid\""),
        &["obstacles[0].kind", "pyramid"],
    );
    check_scene_error(
        &good().replace("max = [1.0, 1.0, 1.0]", "max = [1.0, 0.0, 1.0]"),
        &["workspace.max[1]"],
    );
    check_scene_error(&good().replace("schema = 1", "schema = 2"), &["schema", "2"]);
    check_scene_error(&good().replace("d_max = 0.05", "d_max = 0.001"), &["speed.d_max", "0.001"]);
    check_scene_error(
        &good().replace("xyz = [0.5, 0.5, 0.5]", "xyz = [0.5, nan, 0.5]"),
        &["obstacles[0].xyz[1]", "NaN"],
    );
}

#[test]
fn missing_mesh_file() {
    let text = good().replace(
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

#[test]
fn a_support_on_no_obstacle_is_refused() {
    // The block's top is the 0.1 x 0.2 rectangle at z = 0.65 around (0.5, 0.5).
    let with_support = |xyz: &str, size: &str| {
        format!("{}\n[[supports]]\nname = \"shelf\"\nxyz = {xyz}\nsize = {size}\n", good())
    };
    let parse = |text: &str| Scene::from_toml_str(text, Path::new("s.toml"), Path::new("."));
    let scene = parse(&with_support("[0.5, 0.5, 0.65]", "[0.1, 0.2]")).unwrap();
    assert_eq!(scene.support_obstacle(0), Some(0));
    // Within the 1 mm tolerance of the top, and of its edges.
    parse(&with_support("[0.5, 0.5, 0.6505]", "[0.1, 0.2]")).unwrap();
    parse(&with_support("[0.5, 0.5, 0.65]", "[0.101, 0.2]")).unwrap();
    for (xyz, size) in [
        // In the air, above the top, larger than the top, off to the side, under the block.
        ("[0.5, 0.5, 0.9]", "[0.1, 0.1]"),
        ("[0.5, 0.5, 0.652]", "[0.1, 0.2]"),
        ("[0.5, 0.5, 0.65]", "[0.2, 0.2]"),
        ("[0.58, 0.5, 0.65]", "[0.1, 0.2]"),
        ("[0.5, 0.5, 0.35]", "[0.1, 0.2]"),
    ] {
        check_scene_error(&with_support(xyz, size), &["supports[0]", "\"shelf\"", "no obstacle"]);
    }
}

#[test]
fn an_obstacle_support_must_be_a_box_or_a_cylinder_facing_up() {
    check_scene_error(
        &good().replace(
            "xyz = [0.5, 0.5, 0.5]",
            "xyz = [0.5, 0.5, 0.5]\nsupport = true\nrpy = [0.3, 0.0, 0.0]",
        ),
        &["obstacles[0].support", "tilted"],
    );
    check_scene_error(
        &good().replace(
            "kind = \"box\"\nsize = [0.1, 0.2, 0.3]",
            "kind = \"sphere\"\nradius = 0.1\nsupport = true",
        ),
        &["obstacles[0].support", "box and cylinder"],
    );
    let text = format!(
        "{}\n[[supports]]\nname = \"block\"\nxyz = [0.5, 0.5, 0.65]\nsize = [0.1, 0.2]\n",
        good()
    )
    .replace("xyz = [0.5, 0.5, 0.5]", "xyz = [0.5, 0.5, 0.5]\nsupport = true");
    check_scene_error(&text, &["obstacles[0].support", "exists already"]);
    // A box upside down still has a top.
    let text = good().replace(
        "xyz = [0.5, 0.5, 0.5]",
        "xyz = [0.5, 0.5, 0.5]\nsupport = true\nrpy = [3.141592653589793, 0.0, 0.0]",
    );
    let scene = Scene::from_toml_str(&text, Path::new("s.toml"), Path::new(".")).unwrap();
    assert_eq!(scene.supports.len(), 1);
    assert!((scene.supports[0].world_from_support.translation.vector.z - 0.65).abs() < 1e-12);
}

#[test]
fn an_object_part_cannot_be_a_support() {
    let text = "schema = 1\n[[objects]]\nname = \"cube\"\nsplit = \"seen\"\nparts = [{ kind = \"box\", size = [0.1, 0.1, 0.1], support = true }]\n";
    let err = pomnetf_geometry::object::objects_from_manifest_str(text, Path::new("m.toml"))
        .unwrap_err()
        .to_string();
    assert!(err.contains("m.toml") && err.contains("objects[0].parts[0].support"), "{err}");
}

#[test]
fn a_mesh_object_gets_rests() {
    // A sliver tetrahedron: its center of mass lies over some of its faces only.
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("sliver.obj");
    std::fs::write(
        &path,
        "v 0 0 0\nv 1 0 0\nv 0 0.1 0\nv 0.9 0.05 0.02\nf 1 3 2\nf 1 2 4\nf 2 3 4\nf 3 1 4\n",
    )
    .unwrap();
    let object = Object::from_mesh_file(&path, &CollisionModel::ConvexHull).unwrap();
    let rests =
        pomnetf_geometry::Rests::new(&object, &pomnetf_geometry::RestConfig::default()).unwrap();
    assert!(!rests.faces().is_empty());
    for face in rests.faces() {
        assert!(face.flat && face.com_margin >= face.required_margin, "{face:?}");
    }
}

#[test]
fn regions_and_crossings_are_read_and_checked() {
    // The block's top (0.1 x 0.2 m at z = 0.65, world x 0.45-0.55, y 0.4-0.6) is the support.
    let with = |regions: &str| {
        good().replace("xyz = [0.5, 0.5, 0.5]", "xyz = [0.5, 0.5, 0.5]\nsupport = true") + regions
    };
    let good = with(
        "[[regions]]\nname = \"top\"\nsupport = \"block\"\n\
         [[regions]]\nname = \"top_left\"\nsupport = \"block\"\nmin = [0.45, 0.5]\nmax = [0.55, 0.6]\n\
         [[crossings]]\nbetween = [\"top\", \"top_left\"]\n",
    );
    let scene = Scene::from_toml_str(&good, Path::new("s.toml"), Path::new(".")).unwrap();
    assert_eq!(scene.regions.len(), 2);
    assert_eq!(scene.regions[0].support, 0);
    // Without bounds a region is its support's rectangle.
    let [r0, r1] = [&scene.regions[0], &scene.regions[1]];
    assert!((r0.min[0] - 0.45).abs() < 1e-12 && (r0.max[1] - 0.6).abs() < 1e-12, "{r0:?}");
    assert_eq!((r1.min, r1.max), ([0.45, 0.5], [0.55, 0.6]));
    assert_eq!(scene.crossings, vec![[0, 1]]);
    // Regions do not change the digest (no distance depends on them).
    let bare = with("");
    let bare = Scene::from_toml_str(&bare, Path::new("s.toml"), Path::new(".")).unwrap();
    assert_eq!(scene.digest(), bare.digest());
    let region = |name: &str, extra: &str| {
        format!("[[regions]]\nname = \"{name}\"\nsupport = \"block\"\n{extra}")
    };
    check_scene_error(
        &with("[[regions]]\nname = \"a\"\nsupport = \"table\"\n"),
        &["regions[0].support", "\"table\"", "block"],
    );
    check_scene_error(
        &with(&region("a", "min = [0.5, 0.5]\nmax = [0.5, 0.6]\n")),
        &["regions[0].max[0]", "must exceed"],
    );
    check_scene_error(
        &with(&region("a", "min = [0.0, 0.0]\nmax = [0.2, 0.2]\n")),
        &["regions[0].min", "off its support"],
    );
    check_scene_error(
        &with(&region("a", "min = [nan, 0.5]\nmax = [0.5, 0.6]\n")),
        &["regions[0].min"],
    );
    check_scene_error(&with(&(region("a", "") + &region("a", ""))), &["regions[1].name", "unique"]);
    check_scene_error(
        &with(&(region("a", "") + "[[crossings]]\nbetween = [\"a\", \"b\"]\n")),
        &["crossings[0].between[1]", "\"b\"", "no region"],
    );
    check_scene_error(
        &with(&(region("a", "") + "[[crossings]]\nbetween = [\"a\", \"a\"]\n")),
        &["crossings[0].between", "two different regions"],
    );
}

#[test]
fn errors_carry_typed_kinds() {
    let parse = |text: &str| Scene::from_toml_str(text, Path::new("s.toml"), Path::new("."));
    let err = parse(&good().replace("size = [0.1, 0.2, 0.3]", "size = [0.1, -0.2, 0.3]"));
    assert!(
        matches!(
            &err,
            Err(Error::InvalidField { field, kind: FieldErrorKind::NotPositive, .. })
                if field == "obstacles[0].size[1]"
        ),
        "{err:?}"
    );
    let err = parse(&good().replace("kind = \"box\"", "kind = \"pyramid\""));
    assert!(
        matches!(&err, Err(Error::Parse { entry: Some(at), .. }) if at == "obstacles[0].kind"),
        "{err:?}"
    );
    let err = parse(&good().replace("d_max = 0.05", "d_max = 0.001"));
    assert!(
        matches!(&err, Err(Error::InvalidField { kind: FieldErrorKind::NotAbove { bound, .. }, .. }) if *bound == 0.005),
        "{err:?}"
    );
}
