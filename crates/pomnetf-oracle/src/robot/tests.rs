use nalgebra::{Quaternion, UnitQuaternion};

use super::*;
use crate::panda;

/// One frame of `panda_fk_reference.txt`.
#[derive(Debug)]
struct Reference {
    config: String,
    q: Vec<f64>,
    frame: String,
    pos: [f64; 3],
    quat_wxyz: [f64; 4],
}

/// The numbers in brackets after `key` on `line`.
fn numbers_after(line: &str, key: &str) -> Option<Vec<f64>> {
    let at = line.find(key)? + key.len();
    let rest = &line[at..];
    let open = rest.find('[')?;
    let close = rest.find(']')?;
    Some(rest[open + 1..close].split(',').map(|v| v.trim().parse().unwrap()).collect())
}

/// Every frame line of the reference file (`## config <name>  q = [..]` headers, then
/// `<frame> pos = [..] quat_wxyz = [..] rpy = [..]` lines; `R[i]` lines and comments skipped).
fn parse_reference(text: &str) -> Vec<Reference> {
    let mut res = Vec::new();
    let (mut config, mut q) = (String::new(), Vec::new());
    for line in text.lines() {
        if let Some(header) = line.strip_prefix("## config ") {
            config = header.split_whitespace().next().unwrap().to_string();
            q = numbers_after(line, "q =").unwrap();
        } else if line.starts_with("panda_") {
            let frame = line.split_whitespace().next().unwrap().to_string();
            let pos = numbers_after(line, "pos =").unwrap();
            let quat = numbers_after(line, "quat_wxyz =").unwrap();
            res.push(Reference {
                config: config.clone(),
                q: q.clone(),
                frame,
                pos: [pos[0], pos[1], pos[2]],
                quat_wxyz: [quat[0], quat[1], quat[2], quat[3]],
            });
        }
    }
    res
}

/// The tool frame of the reference at its three configurations, copied from
/// `../shared/assets/robots/panda/panda_fk_reference.txt` so that the check runs without it.
const TCP_REFERENCE: &str = "\
## config zero  q = [0, 0, 0, 0, 0, 0, 0]
panda_hand_tcp   pos = [ 0.088000000, -0.000000000,  0.822600000]  quat_wxyz = [ 0.000000000,  0.923879533,  0.382683432, -0.000000000]
## config ready  q = [0, -0.785, 0, -2.356, 0, 1.571, 0.785]
panda_hand_tcp   pos = [ 0.307019570, -0.000000000,  0.486869558]  quat_wxyz = [ 0.000000000,  0.999999980,  0.000199082,  0.000000000]
## config extra  q = [0.3, -0.5, 0.2, -1.8, 0.1, 1.2, -0.4]
panda_hand_tcp   pos = [ 0.277362732,  0.198422296,  0.608774616]  quat_wxyz = [ 0.018930446, -0.663698979, -0.745989791,  0.051425037]
";

/// Compares every reference frame with the robot's FK; returns how many were compared.
#[track_caller]
fn check_fk(robot: &OracleRobot, references: &[Reference]) -> usize {
    for r in references {
        let frames = robot.fk(&r.q, 0.0);
        let k = robot.link_index(&r.frame).unwrap_or_else(|| panic!("no frame {}", r.frame));
        let pose = frames[k];
        let what = format!("{} at {}", r.frame, r.config);
        for a in 0..3 {
            let d = (pose.translation.vector[a] - r.pos[a]).abs();
            // Printed to 9 decimals.
            assert!(d <= 1e-9, "{what}: position[{a}] off by {d:e}");
        }
        let [w, x, y, z] = r.quat_wxyz;
        let theirs = UnitQuaternion::new_normalize(Quaternion::new(w, x, y, z));
        let angle = pose.rotation.angle_to(&theirs);
        assert!(angle <= 3e-9, "{what}: rotation off by {angle:e} rad");
    }
    references.len()
}

#[test]
fn our_panda_matches_the_fk_reference_at_the_tool() {
    let robot = panda::ours();
    assert_eq!(robot.dof(), 7);
    assert_eq!(robot.joint_names(), (1..=7).map(|i| format!("panda_joint{i}")).collect::<Vec<_>>());
    assert_eq!(check_fk(&robot, &parse_reference(TCP_REFERENCE)), 3);
}

#[test]
fn both_pandas_match_every_frame_of_the_fk_reference() {
    let test = "both_pandas_match_every_frame_of_the_fk_reference";
    if pomnetf_testkit::shared("assets/robots/panda/panda.urdf", test).is_none() {
        return;
    }
    let dir = panda::shared_dir().expect("the real Panda is there");
    let text = std::fs::read_to_string(dir.join("panda_fk_reference.txt")).unwrap();
    let references = parse_reference(&text);
    assert_eq!(references.len(), 30, "three configurations of ten frames");
    assert_eq!(check_fk(&panda::ours(), &references), 30);
    assert_eq!(check_fk(&panda::real().unwrap(), &references), 30);
}

#[test]
fn the_fingers_open_by_half_the_width_each_along_the_hand_y_axis() {
    let robot = panda::ours();
    let q = [0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785];
    let frames = robot.fk(&q, 0.06);
    let hand = frames[robot.link_index("panda_hand").unwrap()];
    for (name, y) in [("panda_leftfinger", 0.03), ("panda_rightfinger", -0.03)] {
        let finger = hand.inverse() * frames[robot.link_index(name).unwrap()];
        let t = finger.translation.vector;
        assert!((t - Vector3::new(0.0, y, 0.0584)).norm() < 1e-12, "{name}: {t:?}");
    }
    // Wider than the stroke: each finger stops at its limit.
    let frames = robot.fk(&q, 0.2);
    let left = frames[robot.link_index("panda_hand").unwrap()].inverse()
        * frames[robot.link_index("panda_leftfinger").unwrap()];
    assert!((left.translation.vector.y - 0.04).abs() < 1e-12);
    assert!(robot.is_hand(robot.link_index("panda_leftfinger").unwrap()));
    assert!(robot.is_hand(robot.link_index("panda_hand").unwrap()));
    assert!(!robot.is_hand(robot.link_index("panda_link7").unwrap()));
    // The fingers (both, the mimic one included) are the links the finger joints move.
    let finger = |name: &str| robot.is_finger(robot.link_index(name).unwrap());
    assert!(finger("panda_leftfinger") && finger("panda_rightfinger"));
    assert!(!finger("panda_hand") && !finger("panda_hand_tcp") && !finger("panda_link7"));
}

#[test]
fn primitives_keep_their_axes_along_the_link_z() {
    // A link with a cylinder and a capsule along z, 0.2 m long, 0.05 m radius (capsule: 0.1 m
    // between its caps' centers).
    let text = r#"<robot name="r">
      <link name="base"/>
      <link name="a">
        <collision><geometry><cylinder radius="0.05" length="0.2"/></geometry></collision>
        <collision><origin xyz="1 0 0"/><geometry><capsule radius="0.05" length="0.1"/></geometry></collision>
        <collision><origin xyz="2 0 0" rpy="0 1.5707963267948966 0"/><geometry><box size="0.1 0.2 0.3"/></geometry></collision>
      </link>
      <joint name="j" type="revolute"><parent link="base"/><child link="a"/>
        <axis xyz="0 0 1"/><limit lower="-1" upper="1" velocity="1" effort="1"/></joint>
    </robot>"#;
    let robot = OracleRobot::from_urdf_str(text, "base", "a", None).unwrap();
    let a = robot.link_index("a").unwrap();
    let shapes = robot.shapes(a);
    let extent = |s: &LinkShape| s.shape.compute_aabb(&s.link_from_shape).half_extents();
    let close = |v: Vector3<f64>, w: [f64; 3]| (v - Vector3::from(w)).norm() < 1e-12;
    assert!(close(extent(&shapes[0]), [0.05, 0.05, 0.1]), "{:?}", extent(&shapes[0]));
    assert!(close(extent(&shapes[1]), [0.05, 0.05, 0.1]), "{:?}", extent(&shapes[1]));
    // Ry(90 deg) puts the box's z along x.
    assert!(close(extent(&shapes[2]), [0.15, 0.1, 0.05]), "{:?}", extent(&shapes[2]));
}

#[test]
fn self_collision_pairs_leave_out_rigid_and_adjacent_links_and_the_allowed_ones() {
    let all = OracleRobot::from_urdf_str(
        panda::URDF,
        panda::BASE,
        panda::TOOL,
        Some(std::path::Path::new(panda::MESH_DIR)),
    )
    .unwrap();
    let pairs = all.self_collision_pairs();
    // Adjacent (one joint apart) and rigidly joined links are never pairs.
    for (a, b) in [("panda_link0", "panda_link1"), ("panda_link7", "panda_hand")] {
        assert!(!pairs.contains(&(a, b)) && !pairs.contains(&(b, a)), "{a}, {b}");
    }
    assert!(pairs.contains(&("panda_link1", "panda_link3")));
    assert!(pairs.contains(&("panda_leftfinger", "panda_rightfinger")));
    // With the SRDF's pairs allowed: the base links against the forearm and the hand, and
    // panda_link5 against the fingers.
    let sorted = |pairs: Vec<(&str, &str)>| {
        let mut res: Vec<(String, String)> = pairs
            .into_iter()
            .map(|(a, b)| if a < b { (a.into(), b.into()) } else { (b.into(), a.into()) })
            .collect();
        res.sort();
        res
    };
    let mut want = Vec::new();
    for a in ["panda_link0", "panda_link1", "panda_link2"] {
        for b in [
            "panda_link5",
            "panda_link6",
            "panda_link7",
            "panda_hand",
            "panda_leftfinger",
            "panda_rightfinger",
        ] {
            want.push((a, b));
        }
    }
    want.extend([("panda_link5", "panda_leftfinger"), ("panda_link5", "panda_rightfinger")]);
    assert_eq!(sorted(panda::ours().self_collision_pairs()), sorted(want));
}

#[test]
fn broken_robots_are_errors() {
    let err = OracleRobot::from_urdf_str(panda::URDF, "nowhere", panda::TOOL, None).unwrap_err();
    assert!(err.to_string().contains("no link `nowhere`"), "{err}");
    let err = OracleRobot::from_urdf_str(panda::URDF, panda::TOOL, panda::BASE, None).unwrap_err();
    assert!(err.to_string().contains("is not below"), "{err}");
    let err = panda::ours().with_allowed_pairs(&[("panda_link1", "panda_link9")]).unwrap_err();
    assert!(err.to_string().contains("panda_link9"), "{err}");
    let mesh = r#"<robot name="m"><link name="a"><collision><geometry>
        <mesh filename="package://m/meshes/a.stl"/></geometry></collision></link></robot>"#;
    let err = OracleRobot::from_urdf_str(mesh, "a", "a", None).unwrap_err();
    assert!(err.to_string().contains("needs a mesh folder"), "{err}");
}

#[test]
fn the_real_pandas_meshes_load_as_hulls() {
    let test = "the_real_pandas_meshes_load_as_hulls";
    if pomnetf_testkit::shared("assets/robots/panda/panda.urdf", test).is_none() {
        return;
    }
    let robot = panda::real().expect("the real Panda is there");
    for (i, name) in robot.link_names().iter().enumerate() {
        let n = robot.n_shapes(i);
        let expect = match *name {
            "panda_link8" | "panda_hand_tcp" => 0,
            "panda_leftfinger" | "panda_rightfinger" => 4,
            _ => 1,
        };
        assert_eq!(n, expect, "{name}");
    }
    let pairs = srdf_disabled_pairs(
        r#"<disable_collisions link1="a" link2="b" reason="Never"/>
           <disable_collisions link2="d" link1="c"/>"#,
    );
    assert_eq!(pairs, [("a".to_string(), "b".to_string()), ("c".into(), "d".into())]);
}
