//! Fits the collision shapes of `data/robots/panda/panda.urdf` around the official Panda
//! collision meshes of `../shared/assets/robots/panda` (read by path, never copied), with a
//! margin: writes the links' hulls to `data/robots/panda/meshes/` and prints the URDF
//! `<collision>` elements.
//!
//! `cargo run -p pomnetf-kinematics --example fit_panda_collision [-- MESH_DIR]`
//!
//! - Links 1-7: a convex polytope of our own making around each mesh (the official meshes are
//!   convex hulls): the intersection of the half-spaces `n . x <= h(n) + margin` for the six
//!   axes and some of the mesh's face normals n, where h is the mesh's support function. Every
//!   such half-space holds every point within the margin of the mesh, so the polytope holds the
//!   mesh grown by the margin, exactly. Normals are added where a corner of the polytope reaches
//!   farthest past that, until none reaches more than `EXCESS` past it: a few dozen planes, and
//!   fewer vertices than the mesh has (what a collision test costs).
//! - The base (link 0): a box around its mesh with the margin, its bottom `BASE_FLOOR` above the
//!   floor it stands on (the one place without the margin).
//! - The hand and the fingers: boxes, axis-aligned in their link frames (the frames of the
//!   tool), as the grasp sampler's `Gripper` has them. Each finger's inner face stays at the
//!   plane of the finger joint's zero (where the pad is); every other face has the margin.
//!
//! The check: the depth of a point inside a convex shape is a concave function of the point,
//! so a triangle lies inside a shape at least m deep wherever its three corners do. Each mesh
//! triangle is split into pieces of at most `PIECE` meters a side and the smallest depth of
//! their corners in our shape is printed (the margin, where the mesh's surface is nearest the
//! outside of our shape; the base's corners lifted to `BASE_FLOOR` + margin).

use std::path::{Path, PathBuf};

use nalgebra::Vector3;
use pomnetf_geometry::math::{Point3, Real};

/// The margin between the real surface and the outside of our shapes, meters.
const MARGIN: Real = 0.005;

/// What the polytopes add to `MARGIN`, meters: slack for the printed vertices' rounding.
const SLACK: Real = 0.0001;

/// How far past the mesh grown by the margin a polytope's vertices may reach, meters.
const EXCESS: Real = 0.007;

/// The longest side of a piece of a mesh triangle for the check, meters.
const PIECE: Real = 0.003;

/// Height of the base shape's bottom above the floor, meters.
const BASE_FLOOR: Real = 0.005;

type P = Point3<Real>;

/// A triangle mesh: vertices and triangles.
struct Mesh {
    vertices: Vec<P>,
    triangles: Vec<[u32; 3]>,
}

fn main() {
    let dir = std::env::args().nth(1).map(PathBuf::from).unwrap_or_else(|| {
        pomnetf_testkit::shared_root().join("assets/robots/panda/meshes/collision")
    });
    let out = PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/../../data/robots/panda/meshes"));
    std::fs::create_dir_all(&out).expect("the meshes folder");
    println!("<!-- fit_panda_collision: margin {MARGIN} m -->");
    let mut report = Vec::new();

    let base = load(&dir, "link0");
    let (lo, hi) = aabb_with_margin(&base.vertices, [MARGIN; 6]);
    let lo = [lo[0], lo[1], BASE_FLOOR];
    print_box("panda_link0", &(lo, hi));
    let lifted: Vec<[P; 3]> = pieces(&base)
        .into_iter()
        .map(|t| t.map(|p| P::new(p.x, p.y, p.z.max(BASE_FLOOR + MARGIN))))
        .collect();
    report.push(format!("link0: worst margin {:.5} m", box_margin(&lifted, &lo, &hi)));

    for k in 1..=7 {
        let name = format!("link{k}");
        let mesh = load(&dir, &name);
        let (vertices, planes) = grown_polytope(&mesh, MARGIN + SLACK);
        let file = format!("panda_{name}.stl");
        write_stl(&out.join(&file), &name, &vertices);
        // The check uses the polytope of the written (rounded) vertices.
        let written = load_vertices(&out.join(&file));
        let (hull, faces) = parry3d_f64::transformation::convex_hull(&written);
        let planes_written = face_planes(&hull, &faces);
        let worst = pieces(&mesh)
            .iter()
            .flatten()
            .map(|p| depth(&planes_written, p))
            .fold(Real::INFINITY, Real::min);
        println!("  <link name=\"panda_{name}\">");
        println!("    <collision>");
        println!("      <geometry><mesh filename=\"meshes/{file}\"/></geometry>");
        println!("    </collision>");
        println!("  </link>");
        report.push(format!(
            "{name}: {} planes, {} vertices (the mesh {}), worst margin {worst:.5} m, reaches past the mesh by at most {:.4} m",
            planes.len(),
            hull.len(),
            mesh.vertices.len(),
            hull.iter().map(|p| outside(&mesh, p)).fold(0.0, Real::max),
        ));
    }

    let hand = load(&dir, "hand");
    let (lo, hi) = aabb_with_margin(&hand.vertices, [MARGIN; 6]);
    print_box("panda_hand", &(lo, hi));
    report.push(format!("hand: worst margin {:.5} m", box_margin(&pieces(&hand), &lo, &hi)));
    let finger = load(&dir, "finger");
    // The left finger's mesh as it is; the inner face at y = 0 keeps no margin.
    let (mut lo, hi) =
        aabb_with_margin(&finger.vertices, [MARGIN, MARGIN, 0.0, MARGIN, MARGIN, MARGIN]);
    lo[1] = 0.0;
    print_box("panda_leftfinger", &(lo, hi));
    let min_y = finger.vertices.iter().map(|p| p.y).fold(Real::INFINITY, Real::min);
    report.push(format!("finger: the pad lies at y = {min_y:.6} m in its link frame"));
    for line in report {
        println!("<!-- {line} -->");
    }
}

/// The mesh `NAME.stl` of `dir`.
fn load(dir: &Path, name: &str) -> Mesh {
    let path = dir.join(format!("{name}.stl"));
    let mesh = pomnetf_geometry::load::mesh(&path)
        .unwrap_or_else(|e| panic!("{}: {e}; this example needs ../shared", path.display()));
    Mesh { vertices: mesh.vertices, triangles: mesh.indices }
}

/// The mesh's triangles split in halves across their longest side until no side is longer
/// than `PIECE`.
fn pieces(mesh: &Mesh) -> Vec<[P; 3]> {
    fn split(t: [P; 3], out: &mut Vec<[P; 3]>) {
        let sides = [(t[1] - t[0]).norm(), (t[2] - t[1]).norm(), (t[0] - t[2]).norm()];
        let k = (0..3).max_by(|&i, &j| sides[i].total_cmp(&sides[j])).expect("three sides");
        if sides[k] <= PIECE {
            out.push(t);
            return;
        }
        let (a, b, c) = (t[k], t[(k + 1) % 3], t[(k + 2) % 3]);
        let m = nalgebra::center(&a, &b);
        split([a, m, c], out);
        split([m, b, c], out);
    }
    let mut res = Vec::new();
    for t in &mesh.triangles {
        split(t.map(|i| mesh.vertices[i as usize]), &mut res);
    }
    res
}

/// The polytope `n . x <= h(n) + grow` over the six axes and a choice of the mesh's face
/// normals n (see the module docs): its vertices and its planes `(n, offset)`. The normals are
/// added one at a time, each the face normal that cuts off most of the vertex reaching
/// farthest past the mesh, until no vertex reaches more than `grow + EXCESS` past it.
fn grown_polytope(mesh: &Mesh, grow: Real) -> (Vec<P>, Vec<(Vector3<Real>, Real)>) {
    let center = P::from(
        mesh.vertices.iter().map(|p| p.coords).sum::<Vector3<Real>>() / mesh.vertices.len() as Real,
    );
    let faces = face_planes(&mesh.vertices, &mesh.triangles);
    let support = |n: &Vector3<Real>| {
        mesh.vertices.iter().map(|p| n.dot(&p.coords)).fold(Real::NEG_INFINITY, Real::max)
    };
    let mut planes: Vec<(Vector3<Real>, Real)> = Vec::new();
    for axis in [Vector3::x(), Vector3::y(), Vector3::z()] {
        for n in [axis, -axis] {
            planes.push((n, support(&n) + grow));
        }
    }
    loop {
        let vertices = intersection_vertices(&planes, &center);
        // The vertex farthest past the mesh, and the face plane it is farthest past.
        let (far, (face, reach)) = vertices
            .iter()
            .map(|v| {
                let (k, d) = faces
                    .iter()
                    .enumerate()
                    .map(|(k, (n, d))| (k, n.dot(&v.coords) - d))
                    .max_by(|a, b| a.1.total_cmp(&b.1))
                    .expect("faces");
                (v, (k, d))
            })
            .max_by(|a, b| a.1.1.total_cmp(&b.1.1))
            .expect("vertices");
        debug_assert!(far.coords.norm().is_finite());
        if reach <= grow + EXCESS {
            return (vertices, planes);
        }
        let n = faces[face].0;
        planes.push((n, support(&n) + grow));
    }
}

/// The vertices of the intersection of the half-spaces `n . x <= d` around `center` (inside
/// all of them): by duality about `center`, each half-space n . (x - center) <= e is the point
/// n / e, and each facet a . q = 1 of those points' hull is the vertex center + a.
fn intersection_vertices(planes: &[(Vector3<Real>, Real)], center: &P) -> Vec<P> {
    let dual: Vec<P> =
        planes.iter().map(|(n, d)| P::from(n / (d - n.dot(&center.coords)))).collect();
    let (hull, facets) = parry3d_f64::transformation::convex_hull(&dual);
    let mut vertices: Vec<P> = Vec::new();
    for f in &facets {
        let [a, b, c] = f.map(|i| hull[i as usize]);
        let normal = (b - a).cross(&(c - a));
        let v = center + normal / normal.dot(&a.coords);
        if vertices.iter().all(|w| (w - v).norm() > 1e-7) {
            vertices.push(v);
        }
    }
    vertices
}

/// Writes `vertices` as an ASCII STL file of their hull's triangles, positions to 0.1 um
/// rounded away from the center (STL keeps single precision: the written polytope is checked
/// as read back).
fn write_stl(path: &Path, name: &str, vertices: &[P]) {
    let center: Vector3<Real> =
        vertices.iter().map(|p| p.coords).sum::<Vector3<Real>>() / vertices.len() as Real;
    let away = |x: Real, c: Real| {
        let s = x * 1e7;
        if x >= c { s.ceil() / 1e7 } else { s.floor() / 1e7 }
    };
    let rounded: Vec<P> = vertices
        .iter()
        .map(|p| P::new(away(p.x, center.x), away(p.y, center.y), away(p.z, center.z)))
        .collect();
    let (hull, faces) = parry3d_f64::transformation::convex_hull(&rounded);
    let planes = face_planes(&hull, &faces);
    let mut text = format!(
        "solid panda_{name} collision polytope of pomnetf, fit by \
         crates/pomnetf-kinematics/examples/fit_panda_collision.rs around Franka's official \
         {name} collision mesh grown by {MARGIN} m (meters, link frame)\n"
    );
    let hull_center: Vector3<Real> =
        hull.iter().map(|p| p.coords).sum::<Vector3<Real>>() / hull.len() as Real;
    for t in &faces {
        let [a, b, c] = t.map(|i| hull[i as usize]);
        let mut n = (b - a).cross(&(c - a));
        if n.norm() < 1e-15 {
            continue;
        }
        // Counter-clockwise seen from outside.
        let [a, b, c] = if n.dot(&(a.coords - hull_center)) < 0.0 {
            n = -n;
            [a, c, b]
        } else {
            [a, b, c]
        };
        let n = n.normalize();
        text += &format!("  facet normal {} {} {}\n    outer loop\n", n.x, n.y, n.z);
        for p in [a, b, c] {
            text += &format!("      vertex {} {} {}\n", p.x, p.y, p.z);
        }
        text += "    endloop\n  endfacet\n";
    }
    text += &format!("endsolid panda_{name}\n");
    debug_assert!(!planes.is_empty());
    std::fs::write(path, text).expect("the mesh file");
}

/// The vertices of a mesh file written by [`write_stl`].
fn load_vertices(path: &Path) -> Vec<P> {
    pomnetf_geometry::load::mesh(path).expect("the written mesh").vertices
}

/// The outward planes `(n, offset)` of a convex hull's triangles.
fn face_planes(points: &[P], faces: &[[u32; 3]]) -> Vec<(Vector3<Real>, Real)> {
    let center: Vector3<Real> =
        points.iter().map(|p| p.coords).sum::<Vector3<Real>>() / points.len() as Real;
    faces
        .iter()
        .filter_map(|t| {
            let [a, b, c] = t.map(|i| points[i as usize]);
            let n = (b - a).cross(&(c - a));
            (n.norm() > 1e-15).then(|| {
                let n = n.normalize() * (a.coords - center).dot(&n).signum();
                (n, n.dot(&a.coords))
            })
        })
        .collect()
}

/// How deep `p` lies inside the polytope of `planes` (negative outside), meters.
fn depth(planes: &[(Vector3<Real>, Real)], p: &P) -> Real {
    planes.iter().map(|(n, d)| d - n.dot(&p.coords)).fold(Real::INFINITY, Real::min)
}

/// How far `p` lies outside the mesh (a convex hull) by its face planes, meters: a lower bound
/// of the distance near edges.
fn outside(mesh: &Mesh, p: &P) -> Real {
    let planes = face_planes(&mesh.vertices, &mesh.triangles);
    -depth(&planes, p)
}

fn round_up(x: Real) -> Real {
    (x * 1e4 - 1e-6).ceil() / 1e4
}

fn round_down(x: Real) -> Real {
    (x * 1e4 + 1e-6).floor() / 1e4
}

/// The axis-aligned box around `points` with margins (-x, +x, -y, +y, -z, +z) beyond them, as
/// (low corner, high corner), rounded outward to 0.1 mm.
fn aabb_with_margin(points: &[P], margins: [Real; 6]) -> ([Real; 3], [Real; 3]) {
    let mut lo = [Real::INFINITY; 3];
    let mut hi = [Real::NEG_INFINITY; 3];
    for p in points {
        for a in 0..3 {
            lo[a] = lo[a].min(p[a]);
            hi[a] = hi[a].max(p[a]);
        }
    }
    for a in 0..3 {
        lo[a] = round_down(lo[a] - margins[2 * a]);
        hi[a] = round_up(hi[a] + margins[2 * a + 1]);
    }
    (lo, hi)
}

/// The smallest depth of the pieces' corners in the box `lo`..`hi`, meters.
fn box_margin(pieces: &[[P; 3]], lo: &[Real; 3], hi: &[Real; 3]) -> Real {
    pieces
        .iter()
        .flatten()
        .map(|p| (0..3).map(|a| (p[a] - lo[a]).min(hi[a] - p[a])).fold(Real::INFINITY, Real::min))
        .fold(Real::INFINITY, Real::min)
}

fn print_box(link: &str, (lo, hi): &([Real; 3], [Real; 3])) {
    // Centers to 0.05 mm: the faces at 0.1 mm stay where they are.
    let center: Vec<Real> = (0..3).map(|a| ((lo[a] + hi[a]) * 1e4).round() / 2e4).collect();
    let size: Vec<Real> = (0..3).map(|a| ((hi[a] - lo[a]) * 1e4).round() / 1e4).collect();
    println!(
        "  <link name=\"{link}\">  <!-- x [{}, {}] y [{}, {}] z [{}, {}] -->",
        lo[0], hi[0], lo[1], hi[1], lo[2], hi[2]
    );
    println!("    <collision>");
    println!("      <origin xyz=\"{} {} {}\"/>", center[0], center[1], center[2]);
    println!("      <geometry><box size=\"{} {} {}\"/></geometry>", size[0], size[1], size[2]);
    println!("    </collision>");
    println!("  </link>");
}
