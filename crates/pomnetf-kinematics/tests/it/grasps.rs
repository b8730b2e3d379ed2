//! Grasps: boxes of known size, every grasp checked by an independent computation (brute-force
//! ray casts and a separating-axis test written here), determinism, the cache, and the 66 YCB
//! meshes of `../shared/assets/ycb`.

use std::path::{Path, PathBuf};

use nalgebra::Vector3;
use parry3d_f64::shape::{Cuboid, SharedShape};
use pomnetf_geometry::cache::{Miss, Status};
use pomnetf_geometry::math::{Isometry3, Point3, Real};
use pomnetf_geometry::{CollisionModel, Object};
use pomnetf_kinematics::grasp::{
    self, Grasp, GraspConfig, Gripper, cached_grasps, sample_grasps_seeded,
};
use rayon::prelude::*;

/// The Panda hand's boxes as `data/robots/panda/panda.urdf` states them (the official hand
/// and finger meshes inside with a 5 mm margin, the fingers' inner faces at the pads), written
/// out here rather than taken from `Gripper::boxes`: (center in the tool frame, half-extents)
/// of the palm and both fingers.
fn panda_boxes(opening: Real) -> [(Vector3<Real>, Vector3<Real>); 3] {
    let finger = Vector3::new(0.0155, 0.01575, 0.0319);
    let y = opening / 2.0 + 0.01575;
    [
        (Vector3::new(0.0, -0.00175, -0.0834), Vector3::new(0.0367, 0.10725, 0.051)),
        (Vector3::new(0.0, -y, -0.018), finger),
        (Vector3::new(0.0, y, -0.018), finger),
    ]
}

/// A box object of full side lengths `size`, surface from its part.
fn box_object(name: &str, size: [Real; 3]) -> Object {
    let parts = vec![(
        Isometry3::identity(),
        SharedShape::cuboid(size[0] / 2.0, size[1] / 2.0, size[2] / 2.0),
    )];
    Object::from_parts(name, PathBuf::from(format!("test:{name}")), parts, None).unwrap()
}

/// The folder of the YCB meshes (`../shared/assets/ycb`, the folder of its `025_mug.obj`), or
/// `None` after a SKIP line when it is absent ([`pomnetf_testkit::shared`]).
#[track_caller]
fn ycb_dir(test: &str) -> Option<PathBuf> {
    let mug = pomnetf_testkit::shared("assets/ycb/025_mug.obj", test)?;
    Some(mug.parent().expect("a file in a folder").to_path_buf())
}

fn ycb_object(dir: &Path, name: &str, pieces: bool) -> Object {
    let mesh = dir.join(format!("{name}.obj"));
    let model = if pieces {
        CollisionModel::ConvexPieces(dir.join("convex").join(format!("{name}.obj")))
    } else {
        CollisionModel::ConvexHull
    };
    Object::from_mesh_file(&mesh, &model).unwrap()
}

/// Checks `grasps` against the Panda hand and the default config by computations of their own:
/// brute-force rays from each finger's inner face toward the other first meet the surface mesh
/// at the grasp's contacts, the surface there lies inside the friction cone, the width and
/// opening are within the hand's, and no box of the hand at the grasp's opening meets the
/// surface mesh (separating axes) or a collision part (parry's distance query, not the
/// sampler's intersection test).
#[track_caller]
fn check_valid(object: &Object, grasps: &[Grasp]) {
    let cfg = GraspConfig::default();
    let cone = cfg.friction.atan();
    let surface = object.surface();
    let triangles: Vec<[Point3<Real>; 3]> =
        surface.indices.iter().map(|t| t.map(|i| surface.vertices[i as usize])).collect();
    let outward = signed_volume(&triangles).signum();
    for (g, grasp) in grasps.iter().enumerate() {
        let at = format!("{}: grasp {g} {grasp:?}", object.name);
        let iso = grasp.obj_from_grasp;
        let center = Point3::from(iso.translation.vector);
        let y = iso.rotation * Vector3::y();
        let span = (grasp.contacts[1] - grasp.contacts[0]).norm();
        assert!(span <= 0.08 - cfg.width_margin + 1e-12, "{at}: too wide");
        let min_opening = (span + cfg.clearance).min(0.08);
        assert!(grasp.opening >= min_opening - 1e-12 && grasp.opening <= 0.08 + 1e-12, "{at}");
        for (side, sign) in [(0, -1.0), (1, 1.0)] {
            let face = center + y * (sign * grasp.opening / 2.0);
            let dir = -y * sign;
            let (t, tri) = first_hit(&triangles, &face, &dir).unwrap_or_else(|| panic!("{at}"));
            let hit = face + dir * t;
            assert!((hit - grasp.contacts[side]).norm() < 1e-6, "{at}: contact {side} at {hit}");
            let expected = (grasp.opening - span) / 2.0;
            assert!((t - expected).abs() < 1e-6, "{at}: contact {side} off center");
            let n = (tri[1] - tri[0]).cross(&(tri[2] - tri[0])).normalize() * outward;
            // The finger pushes along `dir`; the inward normal is -n.
            let angle = dir.dot(&-n).clamp(-1.0, 1.0).acos();
            assert!(angle <= cone + 1e-9, "{at}: contact {side} at {angle} rad, cone {cone}");
        }
        // The boxes at the grasp's opening miss the collision parts; the palm, and what each
        // finger sweeps closing to width + clearance, miss the surface mesh.
        let boxes = panda_boxes(grasp.opening);
        let swept = |(center, half): (Vector3<Real>, Vector3<Real>)| {
            let reach = (grasp.opening - min_opening) / 2.0;
            let y = center.y - center.y.signum() * reach / 2.0;
            (Vector3::new(center.x, y, center.z), half + Vector3::new(0.0, reach / 2.0, 0.0))
        };
        let against_mesh = [boxes[0], swept(boxes[1]), swept(boxes[2])];
        for (b, (center_in_tcp, half)) in against_mesh.iter().enumerate() {
            let box_from_obj = (iso * Isometry3::from(*center_in_tcp)).inverse();
            for tri in &triangles {
                let local = tri.map(|p| box_from_obj * p);
                assert!(!triangle_meets_box(&local, half), "{at}: box {b} meets the surface");
            }
        }
        for (b, (center_in_tcp, half)) in boxes.iter().enumerate() {
            let obj_from_box = iso * Isometry3::from(*center_in_tcp);
            let cuboid = Cuboid::new(*half);
            for (p, (obj_from_part, part)) in object.parts().iter().enumerate() {
                let d =
                    parry3d_f64::query::distance(&obj_from_box, &cuboid, obj_from_part, &**part)
                        .unwrap();
                assert!(d > 0.0, "{at}: box {b} touches part {p}");
            }
        }
        // The fingers hold the object at first touch: at the grasp's width they are at most
        // 0.1 mm inside it (surface mesh or collision parts), and 0.1 mm narrower they are in
        // it (unless the width is the contacts' distance, where the pads lie on the contacts).
        assert!(grasp.width >= span - 1e-12 && grasp.width <= grasp.opening + 1e-12, "{at}");
        let depth = |opening: Real| finger_depth(object, &triangles, &iso, opening);
        let inside = depth(grasp.width);
        assert!(inside <= 1e-4, "{at}: fingers {:.3} mm inside at the width", inside * 1e3);
        if grasp.width > span + 1e-4 {
            assert!(depth(grasp.width - 1e-4) > 0.0, "{at}: the fingers touch nothing at width");
        }
    }
}

/// How deep the Panda's finger boxes at `opening` reach into the object, meters (0 when they
/// miss it): the deepest of the surface mesh's triangles (by the separating-axis test on the
/// boxes shrunk along y: the largest shrink that still meets) and the collision parts (parry's
/// contact query).
fn finger_depth(
    object: &Object,
    triangles: &[[Point3<Real>; 3]],
    obj_from_grasp: &Isometry3<Real>,
    opening: Real,
) -> Real {
    let mut deepest: Real = 0.0;
    for (center_in_tcp, half) in &panda_boxes(opening)[1..] {
        let obj_from_box = obj_from_grasp * Isometry3::from(*center_in_tcp);
        let box_from_obj = obj_from_box.inverse();
        // The inner face moved outward by `d` still meets a triangle: depth at least d.
        let toward_center = -center_in_tcp.y.signum();
        let meets_at = |d: Real| {
            let shrunk = Vector3::new(half.x, half.y - d / 2.0, half.z);
            let shift = Isometry3::translation(0.0, -toward_center * d / 2.0, 0.0);
            triangles.iter().any(|tri| {
                triangle_meets_box(&tri.map(|p| shift.inverse() * (box_from_obj * p)), &shrunk)
            })
        };
        if meets_at(1e-9) {
            let (mut lo, mut hi) = (1e-9, 2.0 * half.y - 1e-6);
            if meets_at(hi) {
                lo = hi;
            }
            while hi - lo > 1e-6 {
                let mid = (lo + hi) / 2.0;
                if meets_at(mid) { lo = mid } else { hi = mid }
            }
            deepest = deepest.max(lo);
        }
        let cuboid = Cuboid::new(*half);
        for (obj_from_part, part) in object.parts() {
            if let Some(c) =
                parry3d_f64::query::contact(&obj_from_box, &cuboid, obj_from_part, &**part, 0.0)
                    .unwrap()
            {
                deepest = deepest.max(-c.dist);
            }
        }
    }
    deepest
}

fn signed_volume(triangles: &[[Point3<Real>; 3]]) -> Real {
    triangles.iter().map(|[a, b, c]| a.coords.dot(&b.coords.cross(&c.coords)) / 6.0).sum()
}

/// The nearest triangle crossed by the ray `origin + t dir`, t > 1e-9 (Moller-Trumbore).
fn first_hit<'a>(
    triangles: &'a [[Point3<Real>; 3]],
    origin: &Point3<Real>,
    dir: &Vector3<Real>,
) -> Option<(Real, &'a [Point3<Real>; 3])> {
    let mut best: Option<(Real, &[Point3<Real>; 3])> = None;
    for tri in triangles {
        let (e1, e2) = (tri[1] - tri[0], tri[2] - tri[0]);
        let p = dir.cross(&e2);
        let det = e1.dot(&p);
        if det.abs() < 1e-15 {
            continue;
        }
        let s = origin - tri[0];
        let u = s.dot(&p) / det;
        let q = s.cross(&e1);
        let v = dir.dot(&q) / det;
        let t = e2.dot(&q) / det;
        let inside = (0.0..=1.0).contains(&u) && v >= 0.0 && u + v <= 1.0 && t > 1e-9;
        if inside && best.is_none_or(|(bt, _)| t < bt) {
            best = Some((t, tri));
        }
    }
    best
}

/// Whether a triangle (in the box's frame) meets the box `[-half, half]`, by the 13 separating
/// axes (Akenine-Moller); touching counts as meeting.
fn triangle_meets_box(tri: &[Point3<Real>; 3], half: &Vector3<Real>) -> bool {
    let v = tri.map(|p| p.coords);
    let edges = [v[1] - v[0], v[2] - v[1], v[0] - v[2]];
    let mut axes: Vec<Vector3<Real>> = vec![Vector3::x(), Vector3::y(), Vector3::z()];
    axes.push(edges[0].cross(&edges[1]));
    for e in &edges {
        for a in [Vector3::x(), Vector3::y(), Vector3::z()] {
            axes.push(a.cross(e));
        }
    }
    !axes.iter().any(|axis| {
        if axis.norm_squared() < 1e-24 {
            return false;
        }
        let projections = v.map(|p| p.dot(axis));
        let (lo, hi) = projections
            .iter()
            .fold((Real::INFINITY, Real::NEG_INFINITY), |(l, h), &x| (l.min(x), h.max(x)));
        let r = half.x * axis.x.abs() + half.y * axis.y.abs() + half.z * axis.z.abs();
        lo > r || hi < -r
    })
}

/// A lower bound of the object's smallest width (over all directions, the extent of its
/// surface between two parallel planes), meters: the smallest extent over a grid of directions,
/// less what the width can change between a direction and its nearest grid neighbor.
fn min_width_lower_bound(object: &Object) -> Real {
    let (hull, _) = parry3d_f64::transformation::convex_hull(&object.surface().vertices);
    let center = object.aabb().center();
    let radius = hull.iter().map(|p| (p - center).norm()).fold(0.0, Real::max);
    // Directions through a grid on three faces of the cube (a hemisphere: widths are even).
    const N: i32 = 150;
    let step = 1.0 / Real::from(N);
    let mut min_width = Real::INFINITY;
    for face in 0..3 {
        for i in -N..=N {
            for j in -N..=N {
                let mut d = Vector3::zeros();
                d[face] = 1.0;
                d[(face + 1) % 3] = Real::from(i) * step;
                d[(face + 2) % 3] = Real::from(j) * step;
                let d = d.normalize();
                let (lo, hi) =
                    hull.iter().fold((Real::INFINITY, Real::NEG_INFINITY), |(l, h), p| {
                        let x = p.coords.dot(&d);
                        (l.min(x), h.max(x))
                    });
                min_width = min_width.min(hi - lo);
            }
        }
    }
    // Every unit direction is within an angle of step / sqrt(2) of a grid direction, and the
    // width changes by at most 2 * radius * |d1 - d2|.
    min_width - 2.0 * radius * step / std::f64::consts::SQRT_2
}

#[test]
fn a_box_is_grasped_across_its_narrow_faces() {
    let object = box_object("slab", [0.04, 0.12, 0.2]);
    let grasps = sample_grasps_seeded(&object, &Gripper::panda(), &GraspConfig::default(), 0);
    assert!(grasps.len() >= 10, "{} grasps", grasps.len());
    for g in &grasps {
        // Flat pads on flat faces: held at the contacts' distance, to the bisection's 0.05 mm.
        assert!((g.span() - 0.04).abs() < 1e-9, "{g:?}");
        assert!((0.04 - 1e-12..=0.04 + grasp::TOUCH_RESOLUTION).contains(&g.width), "{g:?}");
        let y = g.obj_from_grasp.rotation * Vector3::y();
        assert!(y.x.abs() > 1.0 - 1e-9, "closing along x: {y}");
        assert!(g.contact_angles.iter().all(|&a| a < 1e-6), "{g:?}");
        assert!((0.0..=1.0).contains(&g.score));
    }
    assert!(grasps.windows(2).all(|w| w[0].score >= w[1].score), "sorted best first");
    check_valid(&object, &grasps);
}

#[test]
fn a_box_too_wide_everywhere_has_no_grasps() {
    let object = box_object("crate", [0.09, 0.1, 0.12]);
    assert!(
        sample_grasps_seeded(&object, &Gripper::panda(), &GraspConfig::default(), 0).is_empty()
    );
    // Just under the opening less the margin it fits again.
    let object = box_object("crate", [0.0765, 0.1, 0.12]);
    let grasps = sample_grasps_seeded(&object, &Gripper::panda(), &GraspConfig::default(), 0);
    assert!(!grasps.is_empty());
    check_valid(&object, &grasps);
}

#[test]
fn ycb_grasps_pass_the_independent_checks() {
    let Some(dir) = ycb_dir("ycb_grasps_pass_the_independent_checks") else { return };
    // The mug's handle and rim take denser surface samples (its 512 give one grasp).
    for (name, pieces, n_points) in
        [("025_mug", true, 2048), ("004_sugar_box", false, 96), ("065-h_cups", true, 96)]
    {
        let cfg = GraspConfig { n_points, ..GraspConfig::default() };
        let object = ycb_object(&dir, name, pieces);
        let grasps = grasp::sample_grasps_seeded(&object, &Gripper::panda(), &cfg, 1);
        assert!(!grasps.is_empty(), "{name}");
        check_valid(&object, &grasps);
    }
}

#[test]
fn same_seed_same_grasps_whatever_the_thread_count() {
    let object = box_object("sugar", [0.049, 0.094, 0.176]);
    let (gripper, cfg) = (Gripper::panda(), GraspConfig::default());
    let on = |threads: usize, seed: u64| {
        let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
        pool.install(|| sample_grasps_seeded(&object, &gripper, &cfg, seed))
    };
    let one = on(1, 7);
    assert!(one.len() >= 10);
    assert_eq!(one, on(3, 7));
    assert_eq!(one, sample_grasps_seeded(&object, &gripper, &cfg, 7));
    assert_ne!(one, on(1, 8), "another seed, other grasps");
}

/// The status of a cache file replaced because the key's fields `changed` differ.
fn stale(changed: &[&str]) -> Status {
    Status::Replaced(Miss::Stale { changed: changed.iter().map(|s| s.to_string()).collect() })
}

#[test]
fn the_cache_is_reused_until_its_key_changes() {
    let dir = tempfile::tempdir().unwrap();
    let (gripper, cfg) = (Gripper::panda(), GraspConfig { n_points: 64, ..Default::default() });
    let object = box_object("block", [0.04, 0.06, 0.1]);
    let first = cached_grasps(dir.path(), &object, &gripper, &cfg, 0).unwrap();
    assert_eq!(first.status, Status::Created);
    assert_eq!(first.path, grasp::cache_path(dir.path(), &object));
    assert!(first.path.ends_with("block.grasps.json"));
    assert_eq!(first.grasps, sample_grasps_seeded(&object, &gripper, &cfg, 0));

    let again = cached_grasps(dir.path(), &object, &gripper, &cfg, 0).unwrap();
    assert_eq!(again.status, Status::Reused);
    assert_eq!(again.grasps.len(), first.grasps.len());
    for (a, b) in again.grasps.iter().zip(&first.grasps) {
        // JSON keeps every digit, but serde_json's parser may round the last bit.
        assert!(
            (a.obj_from_grasp.translation.vector - b.obj_from_grasp.translation.vector).norm()
                < 1e-15
        );
        assert!(a.obj_from_grasp.rotation.angle_to(&b.obj_from_grasp.rotation) < 1e-7);
        assert!((a.width - b.width).abs() < 1e-15 && (a.score - b.score).abs() < 1e-15);
    }

    // The same name with other geometry, another config, another seed, a broken file.
    let bigger = box_object("block", [0.05, 0.06, 0.1]);
    let changed = cached_grasps(dir.path(), &bigger, &gripper, &cfg, 0).unwrap();
    assert_eq!(changed.status, stale(&["key", "object_digest"]));
    assert!(changed.grasps.iter().any(|g| (g.width - 0.05).abs() < 1e-9));
    assert_eq!(
        cached_grasps(dir.path(), &bigger, &gripper, &cfg, 0).unwrap().status,
        Status::Reused
    );
    let other_cfg = GraspConfig { friction: 0.3, ..cfg.clone() };
    assert_eq!(
        cached_grasps(dir.path(), &bigger, &gripper, &other_cfg, 0).unwrap().status,
        stale(&["config", "key"])
    );
    assert_eq!(
        cached_grasps(dir.path(), &bigger, &gripper, &other_cfg, 1).unwrap().status,
        stale(&["key", "seed"])
    );
    // The read-only load: the file's grasps for its key, else an error naming the file.
    let stored = grasp::stored_grasps(dir.path(), &bigger, &gripper, &other_cfg, 1).unwrap();
    assert_eq!(stored.status, Status::Reused);
    assert_eq!(
        stored.grasps,
        cached_grasps(dir.path(), &bigger, &gripper, &other_cfg, 1).unwrap().grasps
    );
    let err = grasp::stored_grasps(dir.path(), &bigger, &gripper, &other_cfg, 2).unwrap_err();
    let err = err.to_string();
    assert!(err.contains("block.grasps.json") && err.contains("stale: key, seed changed"), "{err}");
    let err = grasp::stored_grasps(dir.path(), &box_object("other", [0.04; 3]), &gripper, &cfg, 0)
        .unwrap_err()
        .to_string();
    assert!(err.contains("other.grasps.json"), "{err}");
    std::fs::write(&changed.path, "{ not json").unwrap();
    let repaired = cached_grasps(dir.path(), &bigger, &gripper, &other_cfg, 1).unwrap();
    assert!(matches!(repaired.status, Status::Replaced(Miss::Unreadable(_))), "{repaired:?}");
    assert!(!repaired.grasps.is_empty());
    assert_ne!(
        grasp::cache_key(&object, &gripper, &cfg, 0),
        grasp::cache_key(&bigger, &gripper, &cfg, 0)
    );
}

#[test]
fn transforms_compose() {
    let object = box_object("slab", [0.04, 0.12, 0.2]);
    let g = &sample_grasps_seeded(&object, &Gripper::panda(), &GraspConfig::default(), 3)[0];
    let world_from_obj = Isometry3::new(Vector3::new(0.5, -0.1, 0.3), Vector3::new(0.2, -0.4, 1.1));
    let world_from_hand = grasp::world_from_hand(&world_from_obj, g);
    let back = grasp::world_from_obj(&world_from_hand, g);
    assert!((back.translation.vector - world_from_obj.translation.vector).norm() < 1e-12);
    assert!(back.rotation.angle_to(&world_from_obj.rotation) < 1e-9);
    let again = grasp::obj_from_grasp(&world_from_obj, &world_from_hand);
    assert!((again.translation.vector - g.obj_from_grasp.translation.vector).norm() < 1e-12);
    // The contacts sit on the tool's y axis, -y first.
    let c0 = world_from_hand * Point3::new(0.0, -g.span() / 2.0, 0.0);
    assert!((c0 - world_from_obj * g.contacts[0]).norm() < 1e-12);
}

/// Issue 3: at least 10 grasps for every YCB object that fits the opening somewhere; the
/// objects that do not are listed, and each is shown too wide in every direction.
#[test]
fn every_ycb_object_that_fits_gets_ten_grasps() {
    let Some(dir) = ycb_dir("every_ycb_object_that_fits_gets_ten_grasps") else { return };
    let mut names: Vec<String> = std::fs::read_dir(&dir)
        .unwrap()
        .filter_map(|e| {
            let path = e.unwrap().path();
            (path.extension()? == "obj").then(|| path.file_stem()?.to_str().map(str::to_string))?
        })
        .collect();
    names.sort();
    assert_eq!(names.len(), 66, "{names:?}");
    let (gripper, cfg) = (Gripper::panda(), GraspConfig::default());
    let dense = GraspConfig { n_points: 4 * cfg.n_points, ..cfg.clone() };
    let max_width = gripper.max_grasp_width(cfg.clearance);
    let started = std::time::Instant::now();
    let results: Vec<(String, usize, Option<Real>)> = names
        .par_iter()
        .map(|name| {
            let object = ycb_object(&dir, name, true);
            let mut grasps = sample_grasps_seeded(&object, &gripper, &cfg, 0);
            if grasps.len() < 10 {
                // Thin features (a mug's handle and rim, a chain's links) between the hand's
                // 31 mm wide finger boxes: found at 4 times the surface samples.
                grasps = sample_grasps_seeded(&object, &gripper, &dense, 0);
            }
            check_valid(&object, &grasps[..grasps.len().min(3)]);
            let lower_bound = (grasps.len() < 10).then(|| min_width_lower_bound(&object));
            (name.clone(), grasps.len(), lower_bound)
        })
        .collect();
    let mut counts: Vec<usize> = results.iter().map(|r| r.1).filter(|&n| n >= 10).collect();
    counts.sort();
    eprintln!(
        "YCB grasps ({:.1} s): {} of {} objects with >= 10; among them min {}, median {}, max {}",
        started.elapsed().as_secs_f64(),
        counts.len(),
        results.len(),
        counts.first().unwrap_or(&0),
        counts.get(counts.len() / 2).unwrap_or(&0),
        counts.last().unwrap_or(&0),
    );
    let mut fewest: Vec<&(String, usize, Option<Real>)> =
        results.iter().filter(|r| r.1 >= 10).collect();
    fewest.sort_by_key(|r| r.1);
    let fewest: Vec<String> = fewest.iter().take(5).map(|r| format!("{} {}", r.0, r.1)).collect();
    eprintln!("  fewest: {}", fewest.join(", "));
    for (name, n, lower_bound) in &results {
        if let Some(lb) = lower_bound {
            eprintln!("  does not fit: {name}: {n} grasps, smallest width >= {lb:.4} m");
            assert!(*lb > max_width, "{name} has {n} grasps but fits: smallest width >= {lb}");
        }
    }
}

/// The grasps every benchmark uses: those of the 50 built-in objects (the sampler's defaults,
/// seed 0, as `pomnetf-bench` caches them), every one of them through the independent checks.
#[test]
fn the_grasps_of_every_builtin_object_pass_the_independent_checks() {
    let objects = pomnetf_geometry::object::builtin_objects(None).unwrap();
    assert_eq!(objects.len(), 50);
    let (gripper, cfg) = (Gripper::panda(), GraspConfig::default());
    let counts: Vec<(String, usize, usize, Real)> = objects
        .par_iter()
        .map(|object| {
            let grasps = sample_grasps_seeded(object, &gripper, &cfg, 0);
            check_valid(object, &grasps);
            // Held wider than the contacts' distance: a pad's edge touched first.
            let wider: Vec<Real> =
                grasps.iter().map(|g| g.width - g.span()).filter(|&d| d > 1e-4).collect();
            let widest = wider.iter().copied().fold(0.0, Real::max);
            (object.name.clone(), grasps.len(), wider.len(), widest)
        })
        .collect();
    let total: usize = counts.iter().map(|c| c.1).sum();
    let none: Vec<&str> = counts.iter().filter(|c| c.1 == 0).map(|c| c.0.as_str()).collect();
    let wider: usize = counts.iter().map(|c| c.2).sum();
    let widest = counts.iter().max_by(|a, b| a.3.total_cmp(&b.3)).unwrap();
    eprintln!(
        "{total} grasps of {} built-in objects checked; without grasps: {none:?}; {wider} held \
         wider than their contacts' distance (first touch at a pad's edge), by up to {:.2} mm \
         ({})",
        counts.len(),
        widest.3 * 1e3,
        widest.0
    );
    // Rounded walls under the pads (bottles, cans, fruit) are touched first by a pad's edge:
    // the first-touch check of `check_valid` is exercised.
    assert!(wider > 1000, "{wider} grasps held wider than their span");
    // Wider than the hand's 8 cm everywhere (a 10.2 cm can, a 9 cm cube, 12.7 and 9.5 cm
    // balls): no grasp, which the benchmark reports as `no-grasps`.
    assert_eq!(
        none,
        ["002_master_chef_can", "036_wood_block", "053_mini_soccer_ball", "054_softball"]
    );
    // 24 075 with the hand's boxes holding the real hand's meshes by 5 mm (36 800 with the
    // earlier, smaller boxes: the palm's face is 7.6 mm nearer the pads, so grasps are shallower).
    assert!(total > 20_000, "{total} grasps");
}
