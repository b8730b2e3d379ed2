use super::*;
use crate::robot::{JointKind, ShapeSource};
use pomnetf_geometry::Primitive;

fn load(text: &str, opts: &LoadOptions) -> Result<Robot> {
    Robot::from_urdf_str(text, Path::new("t.urdf"), Path::new("."), opts)
}

fn joint(name: &str, kind: &str, parent: &str, child: &str, extra: &str) -> String {
    format!(
        r#"<joint name="{name}" type="{kind}"><parent link="{parent}"/><child link="{child}"/>
        <origin xyz="0 0 0.1"/><axis xyz="0 0 1"/>{extra}</joint>"#
    )
}

const LIMIT: &str = r#"<limit lower="-1" upper="1" effort="1" velocity="1"/>"#;

#[test]
fn bad_numbers_are_located() {
    let text = "<robot name=\"r\">\n<!-- <origin xyz=\"a b c\"/> -->\n<link name=\"a\">\n<collision><origin xyz='1 2 x'/></collision>\n</link>\n</robot>";
    let bad = find_bad_number(text).unwrap();
    assert_eq!(bad.element, "link `a`");
    assert!(bad.message.starts_with("line 4: <origin xyz=\"1 2 x\">"), "{}", bad.message);
    assert!(find_bad_number("<robot><link name=\"a\"/><box size=\"1 2 3\"/></robot>").is_none());
    let bad = find_bad_number("<robot><box size=\"1 2 3 4\"/></robot>").unwrap();
    assert_eq!(bad.element, "line 1");
    assert_eq!(
        parse_attributes(r#" a="1" b='x y' c = "z""#),
        [("a", "1"), ("b", "x y"), ("c", "z")]
    );
}

#[test]
fn default_tool_prefers_tcp_then_the_only_leaf() {
    let links = r#"<link name="base"/><link name="a"/><link name="b"/><link name="c"/>"#;
    // A chain: the leaf.
    let chain = format!(
        "<robot name=\"r\">{links}{}{}{}</robot>",
        joint("j1", "revolute", "base", "a", LIMIT),
        joint("j2", "revolute", "a", "b", LIMIT),
        joint("j3", "fixed", "b", "c", "")
    );
    assert_eq!(load(&chain, &LoadOptions::default()).unwrap().tool_name(), "c");
    // Two leaves: an error naming both, unless one is a TCP or the tool is given.
    let tree = format!(
        "<robot name=\"r\">{links}{}{}{}</robot>",
        joint("j1", "revolute", "base", "a", LIMIT),
        joint("j2", "prismatic", "a", "b", LIMIT),
        joint("j3", "fixed", "a", "c", "")
    );
    let err = load(&tree, &LoadOptions::default()).unwrap_err().to_string();
    assert!(err.contains("b, c") && err.contains("tool"), "{err}");
    let robot = load(&tree, &LoadOptions { tool: Some("c".into()), ..Default::default() }).unwrap();
    assert_eq!(robot.dof(), 1, "the prismatic joint to b is off the chain, held");
    assert_eq!(robot.held_joints()[0].name, "j2");
    let tcp = tree.replace("\"c\"", "\"my_tcp\"");
    assert_eq!(load(&tcp, &LoadOptions::default()).unwrap().tool_name(), "my_tcp");
}

#[test]
fn joint_kinds() {
    let links = r#"<link name="base"/><link name="a"/><link name="b"/>"#;
    let text = format!(
        "<robot name=\"r\">{links}{}{}</robot>",
        joint("j1", "continuous", "base", "a", ""),
        joint("j2", "floating", "base", "b", "")
    );
    let robot = load(&text, &LoadOptions { tool: Some("a".into()), ..Default::default() }).unwrap();
    assert_eq!(robot.joints()[0].kind, JointKind::Continuous);
    assert_eq!(
        (robot.joints()[0].lower, robot.joints()[0].upper),
        (Real::NEG_INFINITY, Real::INFINITY)
    );
    let err = load(&text, &LoadOptions { tool: Some("b".into()), ..Default::default() })
        .unwrap_err()
        .to_string();
    assert!(
        err.contains("joint `j2`") && err.contains("floating joints are not supported"),
        "{err}"
    );
    let bad_axis = text.replace(r#"<axis xyz="0 0 1"/>"#, r#"<axis xyz="0 0 0"/>"#);
    let err = load(&bad_axis, &LoadOptions { tool: Some("a".into()), ..Default::default() })
        .unwrap_err()
        .to_string();
    assert!(err.contains("joint `j1`") && err.contains("axis"), "{err}");
    let reversed = format!(
        "<robot name=\"r\">{links}{}{}</robot>",
        joint(
            "j1",
            "revolute",
            "base",
            "a",
            r#"<limit lower="1" upper="-1" effort="1" velocity="1"/>"#
        ),
        joint("j2", "fixed", "a", "b", "")
    );
    let err = load(&reversed, &LoadOptions::default()).unwrap_err().to_string();
    assert!(err.contains("joint `j1`") && err.contains("not an interval"), "{err}");
    let unlimited = format!(
        "<robot name=\"r\">{links}{}{}</robot>",
        joint("j1", "revolute", "base", "a", ""),
        joint("j2", "fixed", "a", "b", "")
    );
    let err = load(&unlimited, &LoadOptions::default()).unwrap_err().to_string();
    assert!(err.contains("joint `j1`") && err.contains("needs <limit"), "{err}");
}

#[test]
fn primitives_follow_the_urdf_conventions() {
    let text = r#"<robot name="r"><link name="base">
      <collision><origin xyz="0 0 1"/><geometry><capsule radius="0.05" length="0.1"/></geometry></collision>
      <collision><geometry><cylinder radius="0.1" length="0.4"/></geometry></collision>
      <collision><geometry><sphere radius="0.2"/></geometry></collision>
    </link></robot>"#;
    let robot = load(text, &LoadOptions::default()).unwrap();
    let shapes = &robot.frames()[0].shapes;
    assert_eq!(
        shapes[0].source,
        ShapeSource::Primitive(Primitive::Capsule { radius: 0.05, height: 0.2 })
    );
    // Both along local z: the capsule spans z in [0.9, 1.1], the cylinder [-0.2, 0.2].
    let aabb = |i: usize| shapes[i].shape.compute_aabb(&shapes[i].link_from_shape);
    assert!((aabb(0).maxs.z - 1.1).abs() < 1e-12 && (aabb(0).mins.z - 0.9).abs() < 1e-12);
    assert!((aabb(1).maxs.z - 0.2).abs() < 1e-12 && (aabb(1).maxs.x - 0.1).abs() < 1e-12);
    let bad = text.replace(r#"<sphere radius="0.2"/>"#, r#"<sphere radius="-0.2"/>"#);
    let err = load(&bad, &LoadOptions::default()).unwrap_err().to_string();
    assert!(
        err.contains("link `base`")
            && err.contains("collision geometry 2")
            && err.contains("radius"),
        "{err}"
    );
}

#[test]
fn mesh_filenames_resolve() {
    let dir = tempfile::tempdir().unwrap();
    let pkg = dir.path().join("pkg");
    std::fs::create_dir_all(pkg.join("meshes")).unwrap();
    std::fs::write(pkg.join("meshes/a.stl"), "solid").unwrap();
    let paths = [("pkg".to_string(), pkg.clone())];
    let found = resolve_mesh("package://pkg/meshes/a.stl", Path::new("/nowhere"), &paths).unwrap();
    assert_eq!(found, pkg.join("meshes/a.stl"));
    assert_eq!(resolve_mesh("meshes/a.stl", &pkg, &[]).unwrap(), pkg.join("meshes/a.stl"));
    let absolute = pkg.join("meshes/a.stl").display().to_string();
    assert_eq!(
        resolve_mesh(&absolute, Path::new("/nowhere"), &[]).unwrap(),
        pkg.join("meshes/a.stl")
    );
    assert_eq!(
        resolve_mesh(&format!("file://{absolute}"), Path::new("/x"), &[]).unwrap(),
        pkg.join("meshes/a.stl")
    );
    let err = resolve_mesh("package://pkg/meshes/b.stl", Path::new("."), &paths).unwrap_err();
    assert!(err.contains("meshes/b.stl"), "{err}");
    let err = resolve_mesh("http://example.com/a.stl", Path::new("."), &[]).unwrap_err();
    assert!(err.contains("unsupported URI"), "{err}");
    assert_eq!(parse_package_path("pkg=/a/b"), Some(("pkg".into(), PathBuf::from("/a/b"))));
    assert_eq!(parse_package_path("pkg"), None);
}

#[test]
fn builtin_and_resolve() {
    let robot = Robot::resolve("panda", &LoadOptions::default()).unwrap();
    assert_eq!(robot.source(), Path::new("builtin:panda"));
    let with_tool = Robot::builtin(
        "panda",
        &LoadOptions { tool: Some("panda_link8".into()), ..Default::default() },
    )
    .unwrap();
    assert_eq!(with_tool.tool_name(), "panda_link8");
    assert_eq!(with_tool.dof(), 7);
}
