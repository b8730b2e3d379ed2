//! The Panda: the real franka_description URDF of `../shared/assets/robots/panda` (meshes
//! included) against its FK reference file, and our own `data/robots/panda/panda.urdf`
//! against the real one.

use std::path::Path;

use nalgebra::{Quaternion, UnitQuaternion};
use pomnetf_geometry::math::{Isometry3, Point3, Real};
use pomnetf_kinematics::fk::fk;
use pomnetf_kinematics::robot::ShapeSource;
use pomnetf_kinematics::{LoadOptions, Robot};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

use crate::shared_panda;

/// One configuration of the reference file: its name, q, and per frame the position, the
/// quaternion (w, x, y, z), rpy and, where given, the rotation matrix rows.
#[derive(Debug, Default)]
struct RefConfig {
    name: String,
    q: Vec<Real>,
    frames: Vec<RefFrame>,
}

#[derive(Debug, Default)]
struct RefFrame {
    name: String,
    pos: [Real; 3],
    quat_wxyz: [Real; 4],
    rpy: [Real; 3],
    rows: Vec<[Real; 3]>,
}

/// The numbers between the first `[` after `key` and the next `]`.
fn numbers_after(line: &str, key: &str) -> Vec<Real> {
    let start = line.find(key).unwrap_or_else(|| panic!("`{key}` in `{line}`")) + key.len();
    let open = start + line[start..].find('[').expect("[");
    let close = open + line[open..].find(']').expect("]");
    line[open + 1..close].split(',').map(|v| v.trim().parse().expect("a number")).collect()
}

fn parse_reference(text: &str) -> Vec<RefConfig> {
    let mut res: Vec<RefConfig> = Vec::new();
    for line in text.lines() {
        let trimmed = line.trim();
        if let Some(rest) = trimmed.strip_prefix("## config ") {
            let name = rest.split_whitespace().next().unwrap().to_string();
            res.push(RefConfig { name, q: numbers_after(trimmed, "q ="), frames: Vec::new() });
        } else if trimmed.starts_with("R[") {
            let frame = res.last_mut().unwrap().frames.last_mut().unwrap();
            let v = numbers_after(trimmed, "=");
            frame.rows.push([v[0], v[1], v[2]]);
        } else if trimmed.starts_with("panda_") {
            let name = trimmed.split_whitespace().next().unwrap().to_string();
            let p = numbers_after(trimmed, "pos =");
            let q = numbers_after(trimmed, "quat_wxyz =");
            let r = numbers_after(trimmed, "rpy =");
            res.last_mut().unwrap().frames.push(RefFrame {
                name,
                pos: [p[0], p[1], p[2]],
                quat_wxyz: [q[0], q[1], q[2], q[3]],
                rpy: [r[0], r[1], r[2]],
                rows: Vec::new(),
            });
        }
    }
    res
}

fn angle_diff(a: Real, b: Real) -> Real {
    pomnetf_geometry::math::wrap_angle(a - b).abs()
}

#[test]
fn real_panda_urdf_loads_with_meshes_and_matches_the_fk_reference() {
    let Some(dir) = shared_panda("real_panda_urdf_loads_with_meshes_and_matches_the_fk_reference")
    else {
        return;
    };
    let robot = Robot::from_urdf_file(&dir.join("panda.urdf"), &LoadOptions::default()).unwrap();
    assert_eq!(robot.dof(), 7);
    assert_eq!(robot.tool_name(), "panda_hand_tcp");
    assert_eq!(robot.base_name(), "panda_link0");
    // Every link with a mesh got its convex hull.
    let hulls = robot
        .frames()
        .iter()
        .flat_map(|f| &f.shapes)
        .filter(|s| matches!(s.source, ShapeSource::MeshHull { .. }))
        .count();
    assert_eq!(hulls, 9, "link0..link7 and the hand have collision meshes");

    let text = std::fs::read_to_string(dir.join("panda_fk_reference.txt")).unwrap();
    let configs = parse_reference(&text);
    assert_eq!(configs.len(), 3, "zero, ready and extra");
    let mut worst_pos: Real = 0.0;
    let mut worst_rot: Real = 0.0;
    let mut compared = 0;
    for config in &configs {
        let frames = fk(&robot, &config.q);
        assert_eq!(config.frames.len(), 10, "{}", config.name);
        for reference in &config.frames {
            let k =
                robot.frame_index(&reference.name).unwrap_or_else(|| panic!("{}", reference.name));
            let pose = &frames[k];
            let what = format!("config {} frame {}", config.name, reference.name);
            for a in 0..3 {
                let d = (pose.translation.vector[a] - reference.pos[a]).abs();
                worst_pos = worst_pos.max(d);
                assert!(d <= 1e-9, "{what}: position[{a}] off by {d}");
            }
            let q = pose.rotation.coords; // (x, y, z, w)
            let ours = [q.w, q.x, q.y, q.z];
            let plus =
                (0..4).map(|i| (ours[i] - reference.quat_wxyz[i]).abs()).fold(0.0, Real::max);
            let minus =
                (0..4).map(|i| (ours[i] + reference.quat_wxyz[i]).abs()).fold(0.0, Real::max);
            assert!(
                plus.min(minus) <= 1e-9,
                "{what}: quaternion {ours:?} vs {:?}",
                reference.quat_wxyz
            );
            let [w, x, y, z] = reference.quat_wxyz;
            let theirs = UnitQuaternion::new_normalize(Quaternion::new(w, x, y, z));
            let angle = pose.rotation.angle_to(&theirs);
            worst_rot = worst_rot.max(angle);
            // The quaternion is printed to 9 decimals: its own rounding allows ~2e-9 rad.
            assert!(angle <= 3e-9, "{what}: rotation off by {angle} rad");
            let (roll, pitch, yaw) = pose.rotation.euler_angles();
            for (a, (ours, theirs)) in [roll, pitch, yaw].iter().zip(reference.rpy).enumerate() {
                let d = angle_diff(*ours, theirs);
                assert!(d <= 1e-9, "{what}: rpy[{a}] = {ours} vs {theirs}");
            }
            let m = pose.rotation.to_rotation_matrix();
            for (r, row) in reference.rows.iter().enumerate() {
                for c in 0..3 {
                    let d = (m[(r, c)] - row[c]).abs();
                    assert!(d <= 1e-9, "{what}: R[{r}][{c}] off by {d}");
                }
            }
            compared += 1;
        }
    }
    assert_eq!(compared, 30);
    eprintln!(
        "FK vs reference: 30 frames, worst position {worst_pos:.1e} m, worst angle {worst_rot:.1e} rad"
    );
}

#[test]
fn our_panda_equals_the_real_one_at_1000_random_configurations() {
    let Some(dir) = shared_panda("our_panda_equals_the_real_one_at_1000_random_configurations")
    else {
        return;
    };
    let real = Robot::from_urdf_file(&dir.join("panda.urdf"), &LoadOptions::default()).unwrap();
    let ours = Robot::panda();
    assert_eq!(ours.dof(), real.dof());
    for (a, b) in ours.joints().iter().zip(real.joints()) {
        assert_eq!(a.name, b.name);
        assert_eq!((a.lower, a.upper), (b.lower, b.upper), "{}", a.name);
    }
    let mut names: Vec<&str> = ours.frames().iter().map(|f| f.name.as_str()).collect();
    let mut real_names: Vec<&str> = real.frames().iter().map(|f| f.name.as_str()).collect();
    names.sort();
    real_names.sort();
    assert_eq!(names, real_names, "the same link names");
    let pairs: Vec<(usize, usize)> = ours
        .frames()
        .iter()
        .enumerate()
        .map(|(k, f)| (k, real.frame_index(&f.name).unwrap()))
        .collect();
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    let mut worst: Real = 0.0;
    for _ in 0..1000 {
        let q = ours.random_q(&mut rng);
        let a = fk(&ours, &q);
        let b = fk(&real, &q);
        for &(ka, kb) in &pairs {
            let d = (a[ka].translation.vector - b[kb].translation.vector).norm();
            let r = a[ka].rotation.angle_to(&b[kb].rotation);
            worst = worst.max(d).max(r);
            assert!(d <= 1e-6 && r <= 1e-6, "{} at {q:?}: {d} m, {r} rad", ours.frames()[ka].name);
        }
    }
    eprintln!(
        "our Panda vs the real one: worst difference {worst:.1e} (m or rad) over 1000 configurations"
    );
}

/// Our primitives lie around the real collision meshes: every mesh hull vertex of the real
/// URDF's arm links is inside our link's shapes or within 6 mm of them. (The hand's boxes are
/// the ones the issue states, not a fit to the hand's mesh.)
#[test]
fn our_panda_primitives_cover_the_real_collision_meshes() {
    let Some(dir) = shared_panda("our_panda_primitives_cover_the_real_collision_meshes") else {
        return;
    };
    let real = Robot::from_urdf_file(&dir.join("panda.urdf"), &LoadOptions::default()).unwrap();
    let ours = Robot::panda();
    for frame in real.frames() {
        if !frame.name.starts_with("panda_link") {
            continue;
        }
        let Some(mine) = ours.frame_index(&frame.name) else { continue };
        let mine = &ours.frames()[mine];
        for shape in &frame.shapes {
            let Some(poly) = shape.shape.as_convex_polyhedron() else { continue };
            for p in poly.points() {
                let p: Point3<Real> = shape.link_from_shape * p;
                let d = mine
                    .shapes
                    .iter()
                    .map(|s| {
                        let local = s.link_from_shape.inverse_transform_point(&p);
                        let proj = s.shape.project_local_point(&local, true);
                        if proj.is_inside { 0.0 } else { (proj.point - local).norm() }
                    })
                    .fold(Real::INFINITY, Real::min);
                // The base stops 5 mm above the floor on purpose.
                assert!(
                    d <= 0.006,
                    "{}: mesh vertex {p:?} is {d} m outside our shapes",
                    frame.name
                );
            }
        }
    }
}

#[test]
fn embedded_panda_has_the_hand_geometry_of_the_issue() {
    // Stated in the panda_hand_tcp frame: palm box half (0.03, 0.10, 0.03) at (0, 0, -0.07);
    // fingers half (0.01, 0.0105, 0.027) at (0, +-(w/2 + 0.0105), -0.018).
    for w in [0.0, 0.03, 0.08] {
        let robot = Robot::panda().with_held_joint("panda_finger_joint1", w / 2.0).unwrap();
        let frames = fk(&robot, &robot.home());
        let tcp_from_base: Isometry3<Real> = frames[robot.tool()].inverse();
        let check = |link: &str, center: [Real; 3], half: [Real; 3]| {
            let k = robot.frame_index(link).unwrap();
            let shapes = &robot.frames()[k].shapes;
            assert_eq!(shapes.len(), 1, "{link}");
            let pose = tcp_from_base * frames[k] * shapes[0].link_from_shape;
            let cuboid = shapes[0].shape.as_cuboid().expect("a box");
            for a in 0..3 {
                assert!(
                    (pose.translation.vector[a] - center[a]).abs() < 1e-12,
                    "{link} w {w}: {pose}"
                );
                assert!((cuboid.half_extents[a] - half[a]).abs() < 1e-12, "{link}");
            }
            assert!(pose.rotation.angle() < 1e-12, "{link} is axis-aligned in the tcp frame");
        };
        let y = w / 2.0 + 0.0105;
        check("panda_hand", [0.0, 0.0, -0.07], [0.03, 0.10, 0.03]);
        check("panda_leftfinger", [0.0, y, -0.018], [0.01, 0.0105, 0.027]);
        check("panda_rightfinger", [0.0, -y, -0.018], [0.01, 0.0105, 0.027]);
    }
    assert!(
        Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/../../data/robots/panda/panda.urdf"))
            .exists()
    );
}
