//! The Panda: the real franka_description URDF of `../shared/assets/robots/panda` (meshes
//! included) against its FK reference file, and our own `data/robots/panda/panda.urdf`
//! against the real one: its kinematics, and its collision shapes around the real meshes'
//! surfaces.

use std::path::Path;

use nalgebra::{Quaternion, Translation3, UnitQuaternion, Vector3};
use parry3d_f64::shape::SharedShape;
use pomnetf_geometry::math::{Isometry3, Point3, Real};
use pomnetf_kinematics::fk::fk;
use pomnetf_kinematics::grasp::Gripper;
use pomnetf_kinematics::robot::ShapeSource;
use pomnetf_kinematics::{LoadOptions, Robot};
use rand::{Rng, SeedableRng};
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

/// How deep our shapes must hold the real surface: the distance from each point of it to the
/// outside of our link's shapes, meters.
const MARGIN: Real = 0.005;

/// Surface samples per official mesh.
const SAMPLES: usize = 20_000;

/// The base's shapes stop 5 mm above the floor it stands on: the real base's surface is checked
/// lifted to at least this height in the `panda_link0` frame (its bottom, the floor contact,
/// gets the margin sideways only), meters.
const BASE_LIFT: Real = 0.010;

/// How far the real finger pads may lie beyond our fingers' inner faces, meters: the inner
/// face keeps no margin (it is where a grasp touches the object) and sits at the plane of the
/// finger joint's zero, which the real pad passes by 0.13 mm.
const PAD_TOLERANCE: Real = 0.0002;

/// The finger widths (the distance between the fingers' inner faces, twice the finger joint)
/// the fingers are checked at: closed, half and fully open, meters.
const WIDTHS: [Real; 3] = [0.0, 0.04, 0.08];

/// An official mesh as the real URDF places it: its triangles in its link's frame.
struct RealMesh {
    link: String,
    file: String,
    triangles: Vec<[Point3<Real>; 3]>,
}

/// The visual meshes of the real URDF (the collision meshes of links 0-7 and the hand, and the
/// finger mesh the fingers' visuals use: the real URDF's finger collisions are boxes), each
/// in its link's frame by the visual's origin.
fn real_meshes(dir: &Path) -> Vec<RealMesh> {
    let urdf = urdf_rs::read_file(dir.join("panda.urdf")).unwrap();
    let mut res = Vec::new();
    for link in &urdf.links {
        for visual in &link.visual {
            let urdf_rs::Geometry::Mesh { filename, scale } = &visual.geometry else { continue };
            assert!(scale.is_none_or(|s| s.0 == [1.0; 3]), "{}: unscaled", link.name);
            let [x, y, z] = visual.origin.xyz.0;
            let [roll, pitch, yaw] = visual.origin.rpy.0;
            let link_from_mesh = Isometry3::from_parts(
                Translation3::new(x, y, z),
                UnitQuaternion::from_euler_angles(roll, pitch, yaw),
            );
            let mesh = pomnetf_geometry::load::mesh(&dir.join(filename)).unwrap();
            let triangles = mesh
                .indices
                .iter()
                .map(|t| t.map(|i| link_from_mesh * mesh.vertices[i as usize]))
                .collect();
            res.push(RealMesh { link: link.name.clone(), file: filename.clone(), triangles });
        }
    }
    res
}

/// `n` seeded points uniform on the surface of `triangles` (a triangle by its area, then a
/// uniform point in it).
fn surface_samples(triangles: &[[Point3<Real>; 3]], n: usize, seed: u64) -> Vec<Point3<Real>> {
    let mut cumulative = Vec::with_capacity(triangles.len());
    let mut total = 0.0;
    for [a, b, c] in triangles {
        total += (b - a).cross(&(c - a)).norm() / 2.0;
        cumulative.push(total);
    }
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    (0..n)
        .map(|_| {
            let pick: Real = rng.random::<Real>() * total;
            let k = cumulative.partition_point(|&c| c < pick).min(triangles.len() - 1);
            let [a, b, c] = triangles[k];
            let (s, t): (Real, Real) = (rng.random::<Real>().sqrt(), rng.random());
            Point3::from(a.coords * (1.0 - s) + b.coords * (s * (1.0 - t)) + c.coords * (s * t))
        })
        .collect()
}

/// Face planes `(n, offset)`, `n . x <= offset` inside.
type Planes = Vec<(Vector3<Real>, Real)>;

/// The outward face planes of a convex polyhedron, from the hull of its points.
fn polyhedron_planes(shape: &SharedShape) -> Option<Planes> {
    let points = shape.as_convex_polyhedron()?.points();
    let (hull, faces) = parry3d_f64::transformation::convex_hull(points);
    let center = hull.iter().map(|p| p.coords).sum::<Vector3<Real>>() / hull.len() as Real;
    let planes = faces
        .iter()
        .filter_map(|t| {
            let [a, b, c] = t.map(|i| hull[i as usize]);
            let n = (b - a).cross(&(c - a));
            (n.norm() > 1e-15).then(|| {
                let n = n.normalize() * (a.coords - center).dot(&n).signum();
                (n, n.dot(&a.coords))
            })
        })
        .collect();
    Some(planes)
}

/// How deep `p` (in the shape's frame) lies inside `shape`: the distance to its boundary,
/// negative outside (then a lower bound of minus the distance). Computed here from the
/// shape's dimensions or a polyhedron's face `planes`, not by parry's point queries.
fn depth(shape: &SharedShape, planes: Option<&[(Vector3<Real>, Real)]>, p: &Point3<Real>) -> Real {
    if let Some(planes) = planes {
        planes.iter().map(|(n, d)| d - n.dot(&p.coords)).fold(Real::INFINITY, Real::min)
    } else if let Some(c) = shape.as_cuboid() {
        let h = c.half_extents;
        (h.x - p.x.abs()).min(h.y - p.y.abs()).min(h.z - p.z.abs())
    } else if let Some(c) = shape.as_capsule() {
        let (a, b) = (c.segment.a, c.segment.b);
        let t = ((p - a).dot(&(b - a)) / (b - a).norm_squared()).clamp(0.0, 1.0);
        c.radius - (p - (a + (b - a) * t)).norm()
    } else if let Some(c) = shape.as_cylinder() {
        // parry's cylinder runs along its local y axis.
        (c.radius - p.x.hypot(p.z)).min(c.half_height - p.y.abs())
    } else if let Some(b) = shape.as_ball() {
        b.radius - p.coords.norm()
    } else {
        panic!("a shape of our Panda that is not a box, capsule, cylinder, sphere or polyhedron")
    }
}

/// The depth of a finger box's point (box frame, the box axis-aligned with the tool frame)
/// measured from every face but the inner one, which faces the other finger (the finger's
/// center at tool-frame y of sign `side`), and the point's distance inside that inner face.
fn finger_depth(half: &Vector3<Real>, side: Real, p: &Point3<Real>) -> (Real, Real) {
    let outer = half.y - side * p.y;
    let inner = half.y + side * p.y;
    ((half.x - p.x.abs()).min(half.z - p.z.abs()).min(outer), inner)
}

/// The worst of the samples of one mesh: the smallest depth over the points (each at its
/// deepest shape), the point, and for a finger the farthest a point lies past the inner face.
#[derive(Debug)]
struct Worst {
    depth: Real,
    at: Point3<Real>,
    past_pad: Real,
}

/// For points and shapes `(frame_from_shape, shape)` in one frame, the worst depth; with
/// `pad_side` (a finger's, see [`finger_depth`]) the shapes are the finger's box and its inner
/// face is exempt from the margin.
fn worst_of(
    points: &[Point3<Real>],
    shapes: &[(Isometry3<Real>, SharedShape)],
    pad_side: Option<Real>,
) -> Worst {
    let mut worst = Worst { depth: Real::INFINITY, at: Point3::origin(), past_pad: 0.0 };
    let planes: Vec<Option<Planes>> = shapes.iter().map(|(_, s)| polyhedron_planes(s)).collect();
    for p in points {
        let mut deepest = Real::NEG_INFINITY;
        for ((frame_from_shape, shape), planes) in shapes.iter().zip(&planes) {
            let local = frame_from_shape.inverse_transform_point(p);
            let d = match pad_side {
                Some(side) => {
                    let half = shape.as_cuboid().expect("a finger is one box").half_extents;
                    let (d, inner) = finger_depth(&half, side, &local);
                    worst.past_pad = worst.past_pad.max(-inner);
                    d
                }
                None => depth(shape, planes.as_deref(), &local),
            };
            deepest = deepest.max(d);
        }
        if deepest < worst.depth {
            worst.depth = deepest;
            worst.at = *p;
        }
    }
    worst
}

/// Issue: plans checked with the official meshes collided, because our primitives held the
/// meshes' hull vertices only. Every official collision mesh (links 0-7, the hand, both
/// fingers) lies inside our link's shapes with a 5 mm margin, by 20 000 seeded, area-weighted
/// samples of its surface each: every sample is inside some shape of the link, at least 5 mm
/// from its boundary (so at least 5 mm from the outside of the union). Depths are computed here
/// from the shapes' dimensions. Two documented exceptions (`data/robots/panda/panda.urdf`):
/// the base stands on the floor and our base stops above it, so link 0 is checked lifted to
/// `BASE_LIFT`; the fingers' inner faces (the pads, where a grasp touches the object) keep no
/// margin, so that face is left out of the finger's depth, and the real pad may pass it by at
/// most `PAD_TOLERANCE`. The fingers are placed at their joint values by the real URDF's
/// joints, in the hand frame, at the closed, half and fully open width, against our fingers
/// where our FK places them, and against `Gripper::panda()`'s boxes in the tool frame (the
/// hand against its palm box too).
#[test]
fn our_panda_shapes_hold_the_real_collision_surfaces_with_a_5_mm_margin() {
    let test = "our_panda_shapes_hold_the_real_collision_surfaces_with_a_5_mm_margin";
    let Some(dir) = shared_panda(test) else { return };
    let urdf = urdf_rs::read_file(dir.join("panda.urdf")).unwrap();
    let joint = |name: &str| urdf.joints.iter().find(|j| j.name == name).unwrap();
    let origin_of = |j: &urdf_rs::Joint| {
        let [x, y, z] = j.origin.xyz.0;
        let [roll, pitch, yaw] = j.origin.rpy.0;
        Isometry3::from_parts(
            Translation3::new(x, y, z),
            UnitQuaternion::from_euler_angles(roll, pitch, yaw),
        )
    };
    let hand_from_tcp = origin_of(joint("panda_hand_tcp_joint"));
    let gripper = Gripper::panda();
    let meshes = real_meshes(&dir);
    let names: Vec<&str> = meshes.iter().map(|m| m.link.as_str()).collect();
    assert_eq!(names.len(), 11, "links 0-7, the hand and two fingers: {names:?}");
    let mut lines = Vec::new();
    let mut failures = Vec::new();
    for (k, mesh) in meshes.iter().enumerate() {
        let mut samples = surface_samples(&mesh.triangles, SAMPLES, 100 + k as u64);
        let finger = mesh.link.ends_with("finger");
        let widths: &[Real] = if finger { &WIDTHS } else { &[0.0] };
        for &w in widths {
            let robot = Robot::panda().with_held_joint("panda_finger_joint1", w / 2.0).unwrap();
            let frames = fk(&robot, &robot.home());
            let hand = robot.frame_index("panda_hand").unwrap();
            let link = robot.frame_index(&mesh.link).unwrap();
            // Ours in the link frame (the hand frame for the fingers), and the Gripper's.
            let (points, ours, grippers) = if finger {
                let j = urdf.joints.iter().find(|j| j.child.link == mesh.link).unwrap();
                // Both finger joints move w / 2 (the second mimics the first, factor 1).
                assert!(j.mimic.as_ref().is_none_or(|m| m.multiplier.is_none_or(|f| f == 1.0)));
                let axis = Vector3::from(j.axis.xyz.0);
                let hand_from_finger = origin_of(j) * Translation3::from(axis * (w / 2.0));
                let points: Vec<Point3<Real>> =
                    samples.iter().map(|p| hand_from_finger * p).collect();
                let hand_from_base = frames[hand].inverse();
                let ours: Vec<(Isometry3<Real>, SharedShape)> = robot.frames()[link]
                    .shapes
                    .iter()
                    .map(|s| (hand_from_base * frames[link] * s.link_from_shape, s.shape.clone()))
                    .collect();
                let side = if axis.y > 0.0 { 2 } else { 1 };
                let (tcp_from_box, cuboid) = gripper.boxes(w)[side];
                let grippers = vec![(hand_from_tcp * tcp_from_box, SharedShape::new(cuboid))];
                (points, ours, Some(grippers))
            } else {
                let ours: Vec<(Isometry3<Real>, SharedShape)> = robot.frames()[link]
                    .shapes
                    .iter()
                    .map(|s| (s.link_from_shape, s.shape.clone()))
                    .collect();
                if mesh.link == "panda_link0" {
                    for p in &mut samples {
                        p.z = p.z.max(BASE_LIFT);
                    }
                }
                let grippers = (mesh.link == "panda_hand").then(|| {
                    let (tcp_from_box, cuboid) = gripper.boxes(w)[0];
                    vec![(hand_from_tcp * tcp_from_box, SharedShape::new(cuboid))]
                });
                (samples.clone(), ours, grippers)
            };
            let side = finger.then(|| {
                // The side of the hand's y axis the finger is on: the left finger's +y.
                let c = ours[0].0.translation.vector.y;
                assert!(ours.len() == 1 && c != 0.0, "{}: one box off the middle", mesh.link);
                c.signum()
            });
            let mut checks = vec![("URDF", worst_of(&points, &ours, side))];
            if let Some(g) = grippers {
                checks.push(("Gripper::panda()", worst_of(&points, &g, side)));
            }
            for (what, worst) in checks {
                lines.push(format!(
                    "{:<18} {:<17} w {w:.2}: {} shapes, worst margin {:5.2} mm at {:.4?}{}",
                    mesh.link,
                    what,
                    ours.len(),
                    worst.depth * 1e3,
                    [worst.at.x, worst.at.y, worst.at.z],
                    if finger {
                        format!(", past the pad {:.2} mm", worst.past_pad * 1e3)
                    } else {
                        String::new()
                    },
                ));
                if worst.depth < MARGIN - 1e-9 || worst.past_pad > PAD_TOLERANCE {
                    failures
                        .push(format!("{} ({}, {what}, w {w}): {worst:?}", mesh.link, mesh.file));
                }
            }
        }
    }
    eprintln!("worst surface margin per official mesh ({SAMPLES} samples each):");
    for line in &lines {
        eprintln!("  {line}");
    }
    assert!(failures.is_empty(), "closer than {MARGIN} m to the outside: {failures:#?}");
}

/// The hand's shapes in the URDF are the grasp sampler's boxes: at the closed, a middle and
/// the full opening, `panda_hand`, `panda_leftfinger` and `panda_rightfinger` have one box
/// each, which `Gripper::panda().boxes(w)` gives in the tool frame (the palm, the -y finger,
/// the +y finger), with the numbers the URDF's header states.
#[test]
fn embedded_panda_hand_is_the_grippers_boxes() {
    // Tool frame (panda_hand_tcp): palm half (0.0367, 0.10725, 0.051) at (0, -0.00175,
    // -0.0834); fingers half (0.0155, 0.01575, 0.0319) at (0, +-(w/2 + 0.01575), -0.018).
    let gripper = Gripper::panda();
    assert_eq!(gripper.max_opening, 0.08);
    for w in [0.0, 0.03, 0.08] {
        let robot = Robot::panda().with_held_joint("panda_finger_joint1", w / 2.0).unwrap();
        let frames = fk(&robot, &robot.home());
        let tcp_from_base: Isometry3<Real> = frames[robot.tool()].inverse();
        let boxes = gripper.boxes(w);
        let check = |link: &str, k: usize, center: [Real; 3], half: [Real; 3]| {
            let f = robot.frame_index(link).unwrap();
            let shapes = &robot.frames()[f].shapes;
            assert_eq!(shapes.len(), 1, "{link}");
            let pose = tcp_from_base * frames[f] * shapes[0].link_from_shape;
            let cuboid = shapes[0].shape.as_cuboid().expect("a box");
            let (tcp_from_box, gripper_box) = &boxes[k];
            for a in 0..3 {
                let c = pose.translation.vector[a];
                assert!((c - center[a]).abs() < 1e-12, "{link} w {w}: {pose}");
                assert!((c - tcp_from_box.translation.vector[a]).abs() < 1e-12, "{link} w {w}");
                assert!((cuboid.half_extents[a] - half[a]).abs() < 1e-12, "{link}");
                assert!((gripper_box.half_extents[a] - half[a]).abs() < 1e-12, "{link}");
            }
            assert!(pose.rotation.angle() < 1e-12, "{link} is axis-aligned in the tcp frame");
            assert!(tcp_from_box.rotation.angle() < 1e-12, "{link}");
        };
        let y = w / 2.0 + 0.01575;
        check("panda_hand", 0, [0.0, -0.00175, -0.0834], [0.0367, 0.10725, 0.051]);
        check("panda_rightfinger", 1, [0.0, -y, -0.018], [0.0155, 0.01575, 0.0319]);
        check("panda_leftfinger", 2, [0.0, y, -0.018], [0.0155, 0.01575, 0.0319]);
    }
    assert!(
        Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/../../data/robots/panda/panda.urdf"))
            .exists()
    );
}

/// The built-in Panda leaves out of its self-collision checks exactly the pairs the real
/// arm's SRDF disables (those our rule would check), and with them about as many random
/// configurations self-collide as with the official meshes: our shapes are 5 mm larger, not
/// another arm.
#[test]
fn our_panda_checks_the_self_collision_pairs_the_real_srdf_keeps() {
    let ours = Robot::panda();
    let name = |k: usize| ours.frames()[k].name.clone();
    for &(a, b) in ours.self_collision_pairs() {
        let (a, b) = (name(a), name(b));
        assert!(
            !pomnetf_kinematics::urdf::PANDA_ALLOWED_PAIRS
                .iter()
                .any(|&(x, y)| (x, y) == (a.as_str(), b.as_str())
                    || (y, x) == (a.as_str(), b.as_str())),
            "{a} / {b} is checked"
        );
    }
    assert!(ours.self_collision_pairs().len() >= 3, "{:?}", ours.self_collision_pairs());
    // A pair naming a link the robot lacks is an error naming it.
    let err = Robot::panda().with_allowed_pairs(&[("panda_link5", "panda_link9")]).unwrap_err();
    assert!(err.to_string().contains("panda_link9"), "{err}");
    // The same robot with the rule alone checks link 5 against link 7.
    let bare = Robot::from_urdf_str(
        pomnetf_kinematics::urdf::PANDA_URDF,
        Path::new("panda.urdf"),
        &Path::new(env!("CARGO_MANIFEST_DIR")).join("../../data/robots/panda"),
        &LoadOptions::default(),
    )
    .unwrap();
    let (l5, l7) =
        (bare.frame_index("panda_link5").unwrap(), bare.frame_index("panda_link7").unwrap());
    assert!(bare.self_collision_pairs().contains(&(l5.min(l7), l5.max(l7))));
    assert_ne!(bare.digest(), ours.digest());

    let Some(dir) = shared_panda("our_panda_checks_the_self_collision_pairs_the_real_srdf_keeps")
    else {
        return;
    };
    let srdf = std::fs::read_to_string(dir.join("panda.srdf")).unwrap();
    let disabled: Vec<(String, String)> = srdf
        .split("<disable_collisions")
        .skip(1)
        .map(|e| {
            let attr = |key: &str| {
                let at = e.find(&format!("{key}=\"")).unwrap() + key.len() + 2;
                e[at..at + e[at..].find('"').unwrap()].to_string()
            };
            (attr("link1"), attr("link2"))
        })
        .collect();
    assert_eq!(disabled.len(), pomnetf_kinematics::urdf::PANDA_ALLOWED_PAIRS.len());
    for (a, b) in &disabled {
        assert!(
            pomnetf_kinematics::urdf::PANDA_ALLOWED_PAIRS
                .iter()
                .any(|&(x, y)| (x, y) == (a.as_str(), b.as_str())
                    || (y, x) == (a.as_str(), b.as_str())),
            "the SRDF disables {a} / {b}"
        );
    }
    // Random configurations in self-collision, ours against the official meshes with the
    // SRDF's pairs (our pairs are the SRDF's: the check above).
    let real = Robot::from_urdf_file(&dir.join("panda.urdf"), &LoadOptions::default())
        .unwrap()
        .with_allowed_pairs(
            &disabled.iter().map(|(a, b)| (a.as_str(), b.as_str())).collect::<Vec<_>>(),
        )
        .unwrap();
    let scene = pomnetf_geometry::Scene::new(
        "empty".into(),
        String::new(),
        std::path::PathBuf::from("test:empty"),
        parry3d_f64::bounding_volume::Aabb::new(Point3::origin(), Point3::new(1.0, 1.0, 1.0)),
        Isometry3::identity(),
        Vec::new(),
        pomnetf_geometry::SpeedConstants { d_min: 0.005, d_max: 0.05, s_const: 1.0 },
        Vec::new(),
    );
    let cfg = pomnetf_kinematics::CollisionConfig::default();
    let mut rng = ChaCha8Rng::seed_from_u64(11);
    let (mut ws_ours, mut ws_real) = (
        pomnetf_kinematics::collision::CollisionWorkspace::new(&ours),
        pomnetf_kinematics::collision::CollisionWorkspace::new(&real),
    );
    let (mut hits_ours, mut hits_real, n) = (0, 0, 2000);
    for _ in 0..n {
        let q = ours.random_q(&mut rng);
        let c = pomnetf_kinematics::collision::check_q(&ours, &scene, &q, None, &cfg, &mut ws_ours);
        hits_ours += usize::from(c.is_some());
        let c = pomnetf_kinematics::collision::check_q(&real, &scene, &q, None, &cfg, &mut ws_real);
        hits_real += usize::from(c.is_some());
    }
    eprintln!(
        "self-collision in {n} random configurations: ours {hits_ours}, official meshes {hits_real}"
    );
    assert!(hits_real <= hits_ours, "our shapes hold the real ones");
    assert!(hits_ours <= 2 * hits_real + n / 50, "ours {hits_ours}, real {hits_real}");
}
