//! `pomnetf placements`, `pomnetf render scene --placements` and `pomnetf object export`.

use pomnetf_geometry::distance::{distance, signed_distance};
use pomnetf_geometry::{CollisionModel, Object, Pose, RestConfig, Rests, Scene};
use serde_json::Value;

use super::{check_error, ok_json, pomnetf, write};

fn pose_of(value: &Value) -> Pose {
    let a: Vec<f64> = value.as_array().unwrap().iter().map(|v| v.as_f64().unwrap()).collect();
    Pose::from_array(<[f64; 6]>::try_from(a.as_slice()).unwrap())
}

#[test]
fn placements_prints_seeded_rests_that_rest_of_accepts() {
    let args =
        ["placements", "--scene", "tabletop", "--object", "025_mug", "--n", "6", "--seed", "3"];
    let out = ok_json(&args);
    assert_eq!(out["object"], "025_mug");
    let placements = out["placements"].as_array().unwrap();
    assert_eq!(placements.len(), 6);
    let faces = out["faces"].as_array().unwrap();
    // The mug's hull gives its bottom, its rim and two sides (see pomnetf-geometry's tests).
    assert_eq!(faces.len(), 4);
    let scene = Scene::builtin("tabletop").unwrap();
    let object = Object::builtin("025_mug").unwrap();
    let rests = Rests::new(&object, &RestConfig::default()).unwrap();
    for p in placements {
        let pose = pose_of(&p["pose"]);
        let placement = rests.rest_of(&scene, &object, &pose).unwrap();
        let support = p["support_index"].as_u64().unwrap() as usize;
        assert_eq!(placement.support, support);
        assert_eq!(p["support"], scene.supports[support].name);
        assert_eq!(p["face"].as_u64().unwrap() as usize, placement.face);
        assert_eq!(p["normal"], faces[placement.face]["normal"]);
        assert!(distance(&scene, &object, &pose) > 0.0);
    }
    // The same seed prints the same bytes.
    assert_eq!(pomnetf(&args).stdout, pomnetf(&args).stdout);
    let mut other_args = args;
    other_args[8] = "4";
    let other = ok_json(&other_args);
    assert_ne!(other["placements"], out["placements"]);
}

#[test]
fn placements_on_one_support_and_broken_inputs() {
    let out = ok_json(&[
        "placements",
        "--scene",
        "cabinet",
        "--object",
        "055_baseball",
        "--n",
        "5",
        "--support",
        "shelf",
    ]);
    let placements = out["placements"].as_array().unwrap();
    assert_eq!(placements.len(), 5);
    assert!(placements.iter().all(|p| p["support"] == "shelf"));
    assert!(out["round_radius"].as_f64().unwrap() > 0.0);
    check_error(
        &["placements", "--scene", "cabinet", "--object", "055_baseball", "--support", "roof"],
        &["--support roof", "cabinet_floor, shelf"],
    );
    let dir = tempfile::tempdir().unwrap();
    let config = write(dir.path(), "rest.toml", "gapp = 0.002\n");
    check_error(
        &["placements", "--scene", "tabletop", "--object", "025_mug", "--config", &config],
        &["rest.toml", "gapp"],
    );
    let config = write(dir.path(), "small.toml", "gap = 0.0\n");
    check_error(
        &["placements", "--scene", "tabletop", "--object", "025_mug", "--config", &config],
        &["RestConfig.gap"],
    );
    // A wider gap moves every rest up with it.
    let config = write(dir.path(), "wide.toml", "gap = 0.002\nheight_tolerance = 0.004\n");
    let out = ok_json(&[
        "placements",
        "--scene",
        "tabletop",
        "--object",
        "003_cracker_box",
        "--n",
        "3",
        "--config",
        &config,
    ]);
    assert_eq!(out["placements"].as_array().unwrap().len(), 3);
}

#[test]
fn render_scene_draws_sampled_rests() {
    let dir = tempfile::tempdir().unwrap();
    let png = dir.path().join("rests.png");
    let png = png.to_str().unwrap();
    let out = ok_json(&[
        "render",
        "scene",
        "--scene",
        "u_tunnel",
        "--object",
        "013_apple",
        "--placements",
        "8",
        "--seed",
        "2",
        "--out",
        png,
    ]);
    assert_eq!(out["poses"], 8);
    assert_eq!(&std::fs::read(png).unwrap()[..8], b"\x89PNG\r\n\x1a\n");
    let poses = write(dir.path(), "poses.json", "[[0.35, 0.15, 0.1, 0, 0, 0]]");
    check_error(
        &[
            "render",
            "scene",
            "--scene",
            "tabletop",
            "--object",
            "013_apple",
            "--placements",
            "3",
            "--poses",
            &poses,
            "--out",
            png,
        ],
        &["--placements"],
    );
}

/// Signed volume of each group of an OBJ file written by `object export` (outward: positive).
fn group_volumes(text: &str) -> Vec<f64> {
    let mut vertices: Vec<[f64; 3]> = Vec::new();
    let mut res: Vec<f64> = Vec::new();
    for line in text.lines() {
        let mut words = line.split_whitespace();
        match words.next() {
            Some("o") => res.push(0.0),
            Some("v") => {
                let v: Vec<f64> = words.map(|w| w.parse().unwrap()).collect();
                vertices.push([v[0], v[1], v[2]]);
            }
            Some("f") => {
                let [a, b, c] = <[usize; 3]>::try_from(
                    words.map(|w| w.parse::<usize>().unwrap() - 1).collect::<Vec<_>>(),
                )
                .unwrap()
                .map(|i| vertices[i]);
                let det = a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0])
                    + a[2] * (b[0] * c[1] - b[1] * c[0]);
                *res.last_mut().unwrap() += det / 6.0;
            }
            _ => {}
        }
    }
    res
}

#[test]
fn object_export_writes_the_collision_parts_as_obj_groups() {
    let dir = tempfile::tempdir().unwrap();
    let scene = Scene::builtin("tabletop").unwrap();
    let probes = [
        Pose::new(0.35, 0.15, 0.03, 0.0, 0.0, 0.0),
        Pose::new(0.36, 0.05, 0.2, 0.4, 1.0, -0.3),
        Pose::new(0.45, 0.1, 0.33, 0.0, 0.2, 2.0),
    ];
    // The widest tessellation error: a 32-segment circle of the 0.0412 m mug falls 0.2 mm short.
    // Boxes are exact (up to the penetration query's precision).
    for (name, tolerance) in [
        ("003_cracker_box", 1e-6_f64),
        ("025_mug", 5e-4),
        ("055_baseball", 5e-4),
        ("043_phillips_screwdriver", 5e-4),
    ] {
        let path = dir.path().join(format!("{name}.obj"));
        let out = ok_json(&["object", "export", "--object", name, "--out", path.to_str().unwrap()]);
        let object = Object::builtin(name).unwrap();
        assert_eq!(out["parts"].as_u64().unwrap() as usize, object.parts().len());
        let text = std::fs::read_to_string(&path).unwrap();
        let volumes = group_volumes(&text);
        assert_eq!(volumes.len(), object.parts().len());
        for (volume, (_, shape)) in volumes.iter().zip(object.parts()) {
            let exact = shape.mass_properties(1.0).mass();
            assert!(
                *volume > 0.0 && *volume <= exact * (1.0 + 1e-9),
                "{name}: {volume} of {exact}"
            );
            assert!(*volume > 0.95 * exact, "{name}: {volume} of {exact}");
        }
        // Read back with one convex piece per group: the same clearances. The file is in the
        // object frame; our loader re-centers it on its own box, which a tessellated curve can
        // move a little (the screwdriver's capsule), so the file's frame is put back.
        let back =
            Object::from_mesh_file(&path, &CollisionModel::ConvexPieces(path.clone())).unwrap();
        assert_eq!(back.parts().len(), object.parts().len());
        let shift = back.obj_from_file.inverse();
        assert!(shift.translation.vector.norm() < tolerance.max(1e-9), "{name}: re-centered");
        for pose in &probes {
            let a = distance(&scene, &object, pose);
            let b = signed_distance(&scene, &back, &(pose.to_isometry() * shift));
            assert!((a - b).abs() <= tolerance && b >= a - 1e-6, "{name} at {pose:?}: {a} vs {b}");
        }
    }
    check_error(
        &[
            "object",
            "export",
            "--object",
            "025_mug",
            "--out",
            dir.path().join("mug.stl").to_str().unwrap(),
        ],
        &["mug.stl", ".obj"],
    );
    check_error(
        &[
            "object",
            "export",
            "--object",
            "999_teapot",
            "--out",
            dir.path().join("t.obj").to_str().unwrap(),
        ],
        &["unknown object `999_teapot`"],
    );
}
