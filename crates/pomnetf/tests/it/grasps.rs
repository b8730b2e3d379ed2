//! `pomnetf grasps` and `pomnetf render grasps`.

use serde_json::Value;

use super::{check_error, ok_json, pomnetf};

fn numbers(value: &Value) -> Vec<f64> {
    value.as_array().unwrap().iter().map(|v| v.as_f64().unwrap()).collect()
}

#[test]
fn grasps_prints_the_best_n_as_poses_in_the_object_frame() {
    let args = ["grasps", "--object", "004_sugar_box", "--n", "5"];
    let out = ok_json(&args);
    assert_eq!(out["object"], "004_sugar_box");
    let grasps = out["grasps"].as_array().unwrap();
    assert_eq!(grasps.len(), 5);
    assert!(out["n_found"].as_u64().unwrap() >= 10);
    let scores: Vec<f64> = grasps.iter().map(|g| g["score"].as_f64().unwrap()).collect();
    assert!(scores.windows(2).all(|w| w[0] >= w[1]), "best first: {scores:?}");
    for g in grasps {
        // The sugar box is 0.0491 m deep, the only side under the 0.08 m opening: the contacts
        // are that far apart, and the flat pads hold it there (the first touch, found to 0.05 mm).
        assert!((g["span"].as_f64().unwrap() - 0.0491).abs() < 1e-6, "{g}");
        let width = g["width"].as_f64().unwrap();
        assert!((0.0491 - 1e-6..=0.0491 + 5e-5 + 1e-6).contains(&width), "{g}");
        let q = numbers(&g["quaternion_wxyz"]);
        assert!((q.iter().map(|c| c * c).sum::<f64>() - 1.0).abs() < 1e-9);
        // rpy (R = Rz(yaw) Ry(pitch) Rx(roll)) and the quaternion are the same rotation.
        let [roll, pitch, yaw] = numbers(&g["rpy"])[..] else { panic!("{g}") };
        let (cr, sr, cp, sp, cy, sy) = (
            (roll / 2.0).cos(),
            (roll / 2.0).sin(),
            (pitch / 2.0).cos(),
            (pitch / 2.0).sin(),
            (yaw / 2.0).cos(),
            (yaw / 2.0).sin(),
        );
        let from_rpy = [
            cr * cp * cy + sr * sp * sy,
            sr * cp * cy - cr * sp * sy,
            cr * sp * cy + sr * cp * sy,
            cr * cp * sy - sr * sp * cy,
        ];
        let dot: f64 = from_rpy.iter().zip(&q).map(|(a, b)| a * b).sum();
        assert!(dot.abs() > 1.0 - 1e-9, "{g}");
        // The position is the midpoint of the contacts.
        let p = numbers(&g["position"]);
        let (c0, c1) = (numbers(&g["contacts"][0]), numbers(&g["contacts"][1]));
        for k in 0..3 {
            assert!((p[k] - (c0[k] + c1[k]) / 2.0).abs() < 1e-9, "{g}");
        }
    }
    // The same seed prints the same bytes; another seed other grasps.
    let again = pomnetf(&args);
    assert_eq!(again.stdout, pomnetf(&args).stdout);
    assert_eq!(serde_json::from_slice::<Value>(&again.stdout).unwrap(), out);
    let other = ok_json(&[&args[..], &["--seed", "1"]].concat());
    assert_ne!(other["grasps"], out["grasps"]);
}

#[test]
fn grasps_are_cached_per_object() {
    let dir = tempfile::tempdir().unwrap();
    let cache = dir.path().to_str().unwrap();
    let args = ["grasps", "--object", "025_mug", "--points", "64", "--cache", cache];
    let first = ok_json(&args);
    assert_eq!(first["cache"]["status"], "created");
    assert!(dir.path().join("025_mug.grasps.json").exists());
    let second = ok_json(&args);
    assert_eq!(second["cache"]["status"], "reused");
    assert_eq!(second["n_found"], first["n_found"]);
    let other = ok_json(&[&args[..], &["--seed", "2"]].concat());
    assert_eq!(other["cache"]["status"], "replaced");
}

#[test]
fn grasps_refuses_broken_input() {
    check_error(&["grasps", "--object", "999_teapot"], &["unknown object `999_teapot`"]);
    check_error(&["grasps", "--object", "004_sugar_box", "--n", "0"], &["--n"]);
    check_error(&["grasps", "--object", "004_sugar_box", "--points", "0"], &["--points"]);
    let dir = tempfile::tempdir().unwrap();
    let missing = dir.path().join("nowhere.obj");
    check_error(&["grasps", "--object", missing.to_str().unwrap()], &["nowhere.obj", "not found"]);
}

#[test]
fn render_grasps_writes_a_png_and_an_svg() {
    let dir = tempfile::tempdir().unwrap();
    for (name, magic) in [("grasps.png", &b"\x89PNG\r\n\x1a\n"[..]), ("grasps.svg", &b"<svg"[..])] {
        let out_path = dir.path().join(name);
        let out = ok_json(&[
            "render",
            "grasps",
            "--object",
            "025_mug",
            "--n",
            "4",
            "--out",
            out_path.to_str().unwrap(),
        ]);
        assert_eq!(out["drawn"], 4);
        let bytes = std::fs::read(&out_path).unwrap();
        assert!(bytes.starts_with(magic), "{name}");
    }
    let bmp = dir.path().join("grasps.bmp");
    check_error(
        &["render", "grasps", "--object", "025_mug", "--out", bmp.to_str().unwrap()],
        &["grasps.bmp", "png"],
    );
}
