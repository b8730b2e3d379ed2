//! Broken robots and inputs give errors (or failure outcomes) that name the file and the
//! element, never a panic.

use std::path::Path;

use pomnetf_geometry::math::{Isometry3, Real, Translation3, UnitQuaternion};
use pomnetf_kinematics::ik::{self, IkOutcome};
use pomnetf_kinematics::{IkConfig, LoadOptions, Robot};

/// A two-joint arm with a hand link: base -> l1 -> l2 -> tool.
const ARM: &str = r#"<?xml version="1.0"?>
<robot name="arm2">
  <link name="base"/>
  <link name="l1"><collision><geometry><box size="0.1 0.1 0.1"/></geometry></collision></link>
  <link name="l2"/>
  <link name="tool"/>
  <joint name="j1" type="revolute">
    <parent link="base"/><child link="l1"/>
    <origin xyz="0 0 0.1" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-3" upper="3" effort="1" velocity="1"/>
  </joint>
  <joint name="j2" type="revolute">
    <parent link="l1"/><child link="l2"/>
    <origin xyz="0 0 0.3"/><axis xyz="0 1 0"/>
    <limit lower="-2" upper="2" effort="1" velocity="1"/>
  </joint>
  <joint name="j3" type="fixed">
    <parent link="l2"/><child link="tool"/>
    <origin xyz="0 0 0.3"/>
  </joint>
  <transmission name="t1"><type>transmission_interface/SimpleTransmission</type></transmission>
  <gazebo reference="l1"><material>Gazebo/Grey</material></gazebo>
</robot>
"#;

/// Loads `text` as `robot.urdf` in a temporary folder.
fn load(text: &str, opts: &LoadOptions) -> Result<Robot, pomnetf_kinematics::Error> {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("robot.urdf");
    std::fs::write(&path, text).unwrap();
    Robot::from_urdf_file(&path, opts)
}

#[track_caller]
fn check_error(text: &str, opts: &LoadOptions, want: &[&str]) {
    let err = load(text, opts).expect_err("the URDF should be refused").to_string();
    assert!(err.contains("robot.urdf"), "the error names the file: {err}");
    for w in want {
        assert!(err.contains(w), "the error should contain `{w}`: {err}");
    }
}

#[test]
fn good_arm_loads_ignoring_transmission_and_gazebo_tags() {
    let robot = load(ARM, &LoadOptions::default()).unwrap();
    assert_eq!(robot.dof(), 2);
    assert_eq!(robot.tool_name(), "tool");
    let pose = pomnetf_kinematics::tool_pose(&robot, &[0.0, 0.0]);
    assert!((pose.translation.vector.z - 0.7).abs() < 1e-12);
}

#[test]
fn joint_referring_to_a_missing_link() {
    check_error(
        &ARM.replace(r#"<child link="l2"/>"#, r#"<child link="l2_typo"/>"#),
        &LoadOptions::default(),
        &["joint `j2`", "child link `l2_typo`", "not defined"],
    );
    check_error(
        &ARM.replace(r#"<parent link="l1"/>"#, r#"<parent link="nowhere"/>"#),
        &LoadOptions::default(),
        &["joint `j2`", "parent link `nowhere`"],
    );
}

#[test]
fn a_cycle_of_joints() {
    let cyclic = ARM.replace(
        "</robot>",
        r#"<joint name="back" type="fixed"><parent link="tool"/><child link="base"/></joint></robot>"#,
    );
    check_error(&cyclic, &LoadOptions::default(), &["cycle", "base", "tool"]);
}

#[test]
fn a_link_with_two_parents() {
    let twice = ARM.replace(
        "</robot>",
        r#"<joint name="again" type="fixed"><parent link="base"/><child link="l2"/></joint></robot>"#,
    );
    check_error(&twice, &LoadOptions::default(), &["link `l2`", "`j2`", "`again`"]);
}

#[test]
fn no_path_to_the_tool_frame() {
    let opts =
        LoadOptions { base: Some("l2".into()), tool: Some("l1".into()), ..Default::default() };
    check_error(
        ARM,
        &opts,
        &["link `l1`", "no path from the base link `l2` to the tool frame `l1`"],
    );
    let opts = LoadOptions { tool: Some("gripper".into()), ..Default::default() };
    check_error(ARM, &opts, &["no link `gripper`", "l1, l2"]);
}

#[test]
fn a_malformed_number() {
    check_error(
        &ARM.replace(r#"<origin xyz="0 0 0.3"/><axis"#, r#"<origin xyz="0 0 0.3x"/><axis"#),
        &LoadOptions::default(),
        &["joint `j2`", "line 14", "`0.3x` is not a number"],
    );
    check_error(
        &ARM.replace(r#"lower="-2""#, r#"lower="minus two""#),
        &LoadOptions::default(),
        &["joint `j2`", "`minus` is not a number"],
    );
    check_error(
        &ARM.replace(r#"size="0.1 0.1 0.1""#, r#"size="0.1 0.1""#),
        &LoadOptions::default(),
        &["link `l1`", "expected 3 numbers, found 2"],
    );
}

#[test]
fn a_missing_mesh() {
    let with_mesh =
        ARM.replace(r#"<box size="0.1 0.1 0.1"/>"#, r#"<mesh filename="meshes/missing.stl"/>"#);
    check_error(
        &with_mesh,
        &LoadOptions::default(),
        &["link `l1`", "meshes/missing.stl", "not found"],
    );
    let with_package = ARM.replace(
        r#"<box size="0.1 0.1 0.1"/>"#,
        r#"<mesh filename="package://no_such_package/meshes/l1.stl"/>"#,
    );
    check_error(
        &with_package,
        &LoadOptions::default(),
        &["link `l1`", "package `no_such_package`", "--package-path"],
    );
}

#[test]
fn meshes_resolve_relative_absolute_file_and_package() {
    let dir = tempfile::tempdir().unwrap();
    let pkg = dir.path().join("my_robot_description");
    std::fs::create_dir_all(pkg.join("meshes")).unwrap();
    // A unit tetrahedron as ASCII STL.
    let stl = "solid t\nfacet normal 0 0 0\nouter loop\nvertex 0 0 0\nvertex 0.1 0 0\nvertex 0 0.1 0\nendloop\nendfacet\n\
               facet normal 0 0 0\nouter loop\nvertex 0 0 0\nvertex 0 0.1 0\nvertex 0 0 0.1\nendloop\nendfacet\n\
               facet normal 0 0 0\nouter loop\nvertex 0 0 0\nvertex 0 0 0.1\nvertex 0.1 0 0\nendloop\nendfacet\n\
               facet normal 0 0 0\nouter loop\nvertex 0.1 0 0\nvertex 0 0.1 0\nvertex 0 0 0.1\nendloop\nendfacet\nendsolid t\n";
    let mesh = pkg.join("meshes/l1.stl");
    std::fs::write(&mesh, stl).unwrap();
    let urdf_path = pkg.join("robot.urdf");
    let opts = LoadOptions {
        package_paths: vec![("my_robot_description".into(), pkg.clone())],
        ..Default::default()
    };
    for filename in [
        "meshes/l1.stl".to_string(),
        mesh.display().to_string(),
        format!("file://{}", mesh.display()),
        "package://my_robot_description/meshes/l1.stl".to_string(),
    ] {
        let text = ARM.replace(
            r#"<box size="0.1 0.1 0.1"/>"#,
            &format!(r#"<mesh filename="{filename}" scale="2 2 2"/>"#),
        );
        std::fs::write(&urdf_path, &text).unwrap();
        let robot =
            Robot::from_urdf_file(&urdf_path, &opts).unwrap_or_else(|e| panic!("{filename}: {e}"));
        let l1 = &robot.frames()[robot.frame_index("l1").unwrap()];
        let aabb = l1.shapes[0].shape.compute_local_aabb();
        assert!((aabb.maxs.x - 0.2).abs() < 1e-6, "{filename}: scaled by 2: {aabb:?}");
    }
}

#[test]
fn q_of_the_wrong_length() {
    let robot = Robot::panda();
    let err = robot.check_q(&[0.0; 6]).unwrap_err().to_string();
    for w in ["6 values", "7 joints", "panda_joint1", "panda_joint7"] {
        assert!(err.contains(w), "`{w}` in {err}");
    }
    let err = ik::solve(&robot, &Isometry3::identity(), Some(&[0.0; 8]), &IkConfig::default())
        .unwrap_err()
        .to_string();
    assert!(err.contains("8 values"), "{err}");
    let err = robot.check_q(&[0.0, 0.0, Real::NAN, 0.0, 0.0, 0.0, 0.0]).unwrap_err().to_string();
    assert!(err.contains("q[2] (panda_joint3)"), "{err}");
}

#[test]
fn an_unreachable_target_is_a_failure_with_its_residual() {
    let robot = Robot::panda();
    // 2 m in front of the base: beyond the arm's reach (about 1.1 m from the shoulder).
    let target =
        Isometry3::from_parts(Translation3::new(2.0, 0.0, 0.5), UnitQuaternion::identity());
    let cfg = IkConfig { restarts: 5, ..IkConfig::default() };
    match ik::solve(&robot, &target, None, &cfg).unwrap() {
        IkOutcome::Failed(f) => {
            assert!(f.residual.position > 0.8, "{f:?}");
            assert!(robot.within_limits(&f.best_q));
            assert_eq!(f.attempts, 6);
        }
        IkOutcome::Solved(s) => panic!("solved an unreachable target: {s:?}"),
    }
}

#[test]
fn unknown_robot_name() {
    let err = Robot::resolve("kuka", &LoadOptions::default()).unwrap_err().to_string();
    assert!(err.contains("unknown robot `kuka`") && err.contains("panda"), "{err}");
    let err = Robot::resolve("missing.urdf", &LoadOptions::default()).unwrap_err().to_string();
    assert!(err.contains("missing.urdf"), "{err}");
    assert!(
        Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/../../data/robots/panda/panda.urdf"))
            .exists()
    );
}

/// Every config's `check()` names the refused setting by its dotted path, built by the configs
/// that hold it.
#[test]
fn configs_name_refused_settings_by_their_path() {
    use pomnetf_kinematics::grasp::GraspConfig;
    use pomnetf_kinematics::{CollisionConfig, PathCheckConfig, ReachConfig};
    let reach = ReachConfig {
        ik: IkConfig { max_step: -1.0, ..IkConfig::default() },
        ..ReachConfig::default()
    };
    let err = reach.check().unwrap_err().within("reach");
    assert_eq!(err.to_string(), "reach.ik.max_step = -1: must be a positive finite number");
    let path = PathCheckConfig {
        collision: CollisionConfig { margin: Real::NAN, ..CollisionConfig::default() },
        ..PathCheckConfig::default()
    };
    assert_eq!(path.check().unwrap_err().path(), "collision.margin");
    let path = PathCheckConfig { resolution: 0.0, ..PathCheckConfig::default() };
    assert_eq!(path.check().unwrap_err().path(), "resolution");
    let grasp = GraspConfig { com_weight: 1.5, ..GraspConfig::default() };
    assert_eq!(grasp.check().unwrap_err().to_string(), "com_weight = 1.5: must lie in [0, 1]");
    for ok in [
        ReachConfig::default().check(),
        PathCheckConfig::default().check(),
        GraspConfig::default().check(),
        IkConfig::default().check(),
    ] {
        assert_eq!(ok, Ok(()));
    }
    let err = ReachConfig { directions: 7, ..ReachConfig::default() }.check().unwrap_err();
    assert_eq!(err.to_string(), "directions = 7: must be one of 6, 14, 18, 26");
}
