//! `pomnetf fk`, `pomnetf ik` and `pomnetf reach`.

use std::path::{Path, PathBuf};
use std::process::Command;

use serde_json::Value;

use super::{check_error, ok_json, write};

const READY: &str = "0,-0.785,0,-2.356,0,1.571,0.785";

fn numbers(value: &Value) -> Vec<f64> {
    value.as_array().unwrap().iter().map(|v| v.as_f64().unwrap()).collect()
}

/// `../shared/assets/robots/panda/panda.urdf`, or `None` after a loud SKIP line.
fn real_panda(test: &str) -> Option<PathBuf> {
    pomnetf_testkit::shared("assets/robots/panda/panda.urdf", test)
}

#[test]
fn fk_prints_every_frame() {
    let out = ok_json(&["fk", "--urdf", "panda", "--q", READY]);
    assert_eq!(out["tool"], "panda_hand_tcp");
    let frames = out["frames"].as_array().unwrap();
    assert_eq!(frames.len(), 13);
    let tcp = frames.iter().find(|f| f["name"] == "panda_hand_tcp").unwrap();
    // The reference file's TCP at the ready configuration.
    let xyz = numbers(&tcp["xyz"]);
    for (a, b) in xyz.iter().zip([0.307019570, 0.0, 0.486869558]) {
        assert!((a - b).abs() < 1e-8, "{xyz:?}");
    }
    let quat = numbers(&tcp["quaternion_wxyz"]);
    assert!(quat[0] >= 0.0 && (quat.iter().map(|v| v * v).sum::<f64>() - 1.0).abs() < 1e-12);
    assert_eq!(numbers(&tcp["rpy"]).len(), 3);
    assert_eq!(tcp["parent"], "panda_hand");
    for key in ["xyz", "quaternion_wxyz", "rpy"] {
        assert_eq!(out["tool_pose"][key], tcp[key], "{key}");
    }
}

#[test]
fn fk_of_the_real_urdf_with_a_tool_frame() {
    let Some(urdf) = real_panda("fk_of_the_real_urdf_with_a_tool_frame") else { return };
    let out =
        ok_json(&["fk", "--urdf", urdf.to_str().unwrap(), "--tool", "panda_link8", "--q", READY]);
    assert_eq!(out["tool"], "panda_link8");
    let xyz = numbers(&out["tool_pose"]["xyz"]);
    assert!((xyz[2] - 0.590269558).abs() < 1e-8, "{xyz:?}");
}

#[test]
fn fk_refuses_q_of_the_wrong_length_and_bad_numbers() {
    check_error(&["fk", "--q", "0,0,0"], &["--q", "3 values", "7 joints", "panda_joint7"]);
    check_error(&["fk", "--q", "0,0,zero,0,0,0,0"], &["--q", "value 2 (`zero`)"]);
    check_error(&["fk", "--urdf", "kuka", "--q", READY], &["unknown robot `kuka`"]);
}

#[test]
fn ik_solves_or_fails_with_the_residual() {
    let out = ok_json(&["ik", "--target", "0.5,0.1,0.3,3.14159,0,0", "--seed", "3"]);
    assert_eq!(out["solved"], true);
    let q = numbers(&out["q"]);
    assert_eq!(q.len(), 7);
    assert!(out["residual"]["position"].as_f64().unwrap() <= 1e-3);
    // Its FK lands on the target.
    let fk =
        ok_json(&["fk", "--q", &q.iter().map(|v| v.to_string()).collect::<Vec<_>>().join(",")]);
    let xyz = numbers(&fk["tool_pose"]["xyz"]);
    assert!(
        (xyz[0] - 0.5).abs() < 1e-3 && (xyz[1] - 0.1).abs() < 1e-3 && (xyz[2] - 0.3).abs() < 1e-3
    );
    // Warm-started from a seed.
    let warm = ok_json(&["ik", "--target", "0.3,0,0.5,3.14159,0,0", "--seed-q", READY]);
    assert_eq!(warm["attempts"], 1);
    // Out of reach: a non-zero exit naming the residual.
    let err = check_error(
        &["ik", "--target", "1.5,0,0.3,3.14159,0,0", "--restarts", "3"],
        &["--target 1.5,0,0.3,3.14159,0,0", "not reached", "best residual", "after 4 attempts"],
    );
    assert!(err.contains(" m, "), "{err}");
    check_error(&["ik", "--target", "0.5,0.1,0.3"], &["--target", "6 numbers"]);
    check_error(
        &["ik", "--target", "0.5,0.1,0.3,0,0,0", "--seed-q", "0,0"],
        &["--seed-q", "2 values"],
    );
}

/// A copy of a URDF with one edit, in a temporary folder; returns its path.
fn broken(dir: &Path, text: &str) -> String {
    write(dir, "robot.urdf", text)
}

const ARM: &str = r#"<robot name="arm1">
  <link name="base"/>
  <link name="l1"><collision><geometry><box size="0.1 0.1 0.1"/></geometry></collision></link>
  <link name="tool"/>
  <joint name="j1" type="revolute"><parent link="base"/><child link="l1"/>
    <origin xyz="0 0 0.1"/><axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <joint name="j2" type="fixed"><parent link="l1"/><child link="tool"/><origin xyz="0.3 0 0"/></joint>
</robot>"#;

#[test]
fn broken_urdfs_name_the_file_and_the_element() {
    let dir = tempfile::tempdir().unwrap();
    let good = broken(dir.path(), ARM);
    let out = ok_json(&["fk", "--urdf", &good, "--q", "1.5707963267948966"]);
    let xyz = numbers(&out["tool_pose"]["xyz"]);
    assert!((xyz[1] - 0.3).abs() < 1e-12, "{xyz:?}");
    let cases: [(&str, &str, &[&str]); 4] = [
        (
            r#"<child link="l1"/>"#,
            r#"<child link="l9"/>"#,
            &["robot.urdf", "joint `j1`", "child link `l9`"],
        ),
        (
            r#"xyz="0.3 0 0""#,
            r#"xyz="0.3 0 O""#,
            &["robot.urdf", "joint `j2`", "`O` is not a number"],
        ),
        (
            "</robot>",
            r#"<joint name="j3" type="fixed"><parent link="tool"/><child link="base"/></joint></robot>"#,
            &["robot.urdf", "cycle"],
        ),
        (
            r#"<box size="0.1 0.1 0.1"/>"#,
            r#"<mesh filename="package://arm_description/meshes/l1.stl"/>"#,
            &["robot.urdf", "link `l1`", "package `arm_description`"],
        ),
    ];
    for (from, to, want) in cases {
        let path = broken(dir.path(), &ARM.replace(from, to));
        check_error(&["fk", "--urdf", &path, "--q", "0"], want);
    }
    let path = broken(dir.path(), ARM);
    check_error(
        &["fk", "--urdf", &path, "--tool", "hand", "--q", "0"],
        &["robot.urdf", "no link `hand`"],
    );
    check_error(
        &["fk", "--urdf", &path, "--package-path", "nonsense", "--q", "0"],
        &["--package-path `nonsense`", "NAME=DIR"],
    );
}

#[test]
fn package_uris_resolve_through_the_option_and_ros_package_path() {
    let dir = tempfile::tempdir().unwrap();
    let share = dir.path().join("share");
    let pkg = share.join("arm_description");
    std::fs::create_dir_all(pkg.join("meshes")).unwrap();
    let stl = "solid t\nfacet normal 0 0 0\nouter loop\nvertex 0 0 0\nvertex 0.1 0 0\nvertex 0 0.1 0\nendloop\nendfacet\n\
               facet normal 0 0 0\nouter loop\nvertex 0 0 0\nvertex 0 0.1 0\nvertex 0 0 0.1\nendloop\nendfacet\n\
               facet normal 0 0 0\nouter loop\nvertex 0 0 0\nvertex 0 0 0.1\nvertex 0.1 0 0\nendloop\nendfacet\nendsolid t\n";
    std::fs::write(pkg.join("meshes/l1.stl"), stl).unwrap();
    let urdf = write(
        dir.path(),
        "robot.urdf",
        &ARM.replace(
            r#"<box size="0.1 0.1 0.1"/>"#,
            r#"<mesh filename="package://arm_description/meshes/l1.stl"/>"#,
        ),
    );
    let option = format!("arm_description={}", pkg.display());
    ok_json(&["fk", "--urdf", &urdf, "--package-path", &option, "--q", "0"]);
    let out = Command::new(env!("CARGO_BIN_EXE_pomnetf"))
        .args(["fk", "--urdf", &urdf, "--q", "0"])
        .env("ROS_PACKAGE_PATH", &share)
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
}

#[test]
fn reach_reports_the_share_and_caches_the_map() {
    let dir = tempfile::tempdir().unwrap();
    let scene = write(
        dir.path(),
        "scene.toml",
        &pomnetf_testkit::scene_toml("open", [0.3, -0.1, 0.1], [0.5, 0.1, 0.3], ""),
    );
    let cache = dir.path().join("cache");
    let args = [
        "reach",
        "--scene",
        &scene,
        "--resolution",
        "0.1",
        "--directions",
        "6",
        "--cache",
        cache.to_str().unwrap(),
    ];
    let first = ok_json(&args);
    assert_eq!(first["nodes"], 27);
    assert_eq!(first["cache"]["status"], "built");
    assert!(first["reachable_share"].as_f64().unwrap() > 0.9, "{first}");
    let again = ok_json(&args);
    assert_eq!(again["cache"]["status"], "hit");
    assert_eq!(again["reachable_share"], first["reachable_share"]);
    check_error(&["reach", "--scene", &scene, "--resolution=-1"], &["reach.resolution", "-1"]);
}
