use super::*;
use pomnetf_geometry::AlwaysReachable;
use pomnetf_geometry::distance::signed_distance;
use pomnetf_geometry::math::Isometry3;
use pomnetf_geometry::placement::{RestConfig, Rests};

#[test]
fn queries_are_stable_rests_separated_and_seeded() {
    let scene = Scene::builtin("tabletop").unwrap();
    let objects =
        vec![Object::builtin("004_sugar_box").unwrap(), Object::builtin("025_mug").unwrap()];
    let a = random_queries(&scene, &objects, &AlwaysReachable, 12, 3, 0.2);
    assert_eq!(a.len(), 12);
    let oracle = pomnetf_oracle::OracleConfig::default();
    for q in &a {
        let object = &objects[q.object];
        let rests = Rests::new(object, &RestConfig::default()).unwrap();
        for (p, at) in [(q.start, q.start_rest), (q.goal, q.goal_rest)] {
            assert!(scene.in_workspace(&p), "{p:?}");
            assert!(signed_distance(&scene, object, &p.to_isometry()) > 0.0, "{p:?} collides");
            // A stable rest by the rule, on the support and face the case records...
            let placement = rests.rest_of(&scene, object, &p).unwrap();
            assert_eq!((placement.support, placement.face), (at.support, at.face));
            // ... and by the oracle's own computation (its own center of mass and contacts).
            pomnetf_oracle::check_rest(&scene, object, &p, &oracle)
                .unwrap_or_else(|e| panic!("{p:?}: {e}"));
        }
        assert!(q.start.translation_distance(&q.goal) >= 0.2);
    }
    assert_eq!(a.iter().map(|q| q.object).collect::<Vec<_>>(), [0, 1].repeat(6));
    assert_eq!(a, random_queries(&scene, &objects, &AlwaysReachable, 12, 3, 0.2));
    assert_ne!(a, random_queries(&scene, &objects, &AlwaysReachable, 12, 4, 0.2));
    assert!(random_queries(&scene, &[], &AlwaysReachable, 12, 3, 0.2).is_empty());
}

#[test]
fn a_filter_is_asked_about_both_ends_and_obeyed() {
    let scene = Scene::builtin("tabletop").unwrap();
    let objects = vec![Object::builtin("004_sugar_box").unwrap()];
    // Only poses on the left half; the same seed as without the filter gives other queries.
    let mut asked = 0;
    let mut left = |k: usize, p: &Pose| {
        assert_eq!(k, 0);
        asked += 1;
        p.y > 0.0
    };
    let a = random_queries_where(&scene, &objects, &AlwaysReachable, 8, 3, 0.1, &mut left);
    assert_eq!(a.len(), 8);
    assert!(a.iter().all(|q| q.start.y > 0.0 && q.goal.y > 0.0), "{a:?}");
    assert!(asked >= 16);
    assert_ne!(a, random_queries(&scene, &objects, &AlwaysReachable, 8, 3, 0.1));
    let mut never = |_: usize, _: &Pose| false;
    assert!(
        random_queries_where(&scene, &objects, &AlwaysReachable, 2, 3, 0.1, &mut never).is_empty()
    );
}

/// Whether the object, carried as [`straight_carry_is_free`] says (lifted `lift`, straight
/// across, lowered), touches an obstacle: this test's own interpolation (every 1 mm and
/// 0.005 rad) and parry's intersection test of every object part against every obstacle.
fn straight_carry_meets_an_obstacle(
    scene: &Scene,
    object: &Object,
    start: &Pose,
    goal: &Pose,
    lift: Real,
) -> bool {
    use pomnetf_geometry::math::UnitQuaternion;
    let (a, b) = (start.to_isometry(), goal.to_isometry());
    let up = |p: &Isometry3<Real>| {
        let mut p = *p;
        p.translation.vector.z += lift;
        p
    };
    let legs = [(a, up(&a)), (up(&a), up(&b)), (up(&b), b)];
    for (leg, (from, to)) in legs.iter().enumerate() {
        let dt = (to.translation.vector - from.translation.vector).norm();
        let dr = from.rotation.angle_to(&to.rotation);
        let n = ((dt / 0.001).max(dr / 0.005).ceil() as usize).max(1);
        for j in 0..=n {
            if (leg == 0 && j == 0) || (leg == 2 && j == n) {
                continue;
            }
            let s = j as Real / n as Real;
            let t = from.translation.vector.lerp(&to.translation.vector, s);
            let r: UnitQuaternion<Real> = from.rotation.slerp(&to.rotation, s);
            let world_from_obj = Isometry3::from_parts(t.into(), r);
            for (obj_from_part, part) in object.parts() {
                for o in scene.obstacles() {
                    let hit = pomnetf_geometry::parry::query::intersection_test(
                        &(world_from_obj * obj_from_part),
                        &**part,
                        &o.world_from_shape,
                        &*o.shape,
                    )
                    .unwrap();
                    if hit {
                        return true;
                    }
                }
            }
        }
    }
    false
}

#[test]
fn crossing_cases_rest_in_their_regions_half_turn_and_none_is_a_straight_carry() {
    let objects = vec![
        Object::builtin("004_sugar_box").unwrap(),
        Object::builtin("025_mug").unwrap(),
        Object::builtin("006_mustard_bottle").unwrap(),
    ];
    let cfg = CrossingConfig::default();
    let oracle = pomnetf_oracle::OracleConfig::default();
    for name in pomnetf_geometry::scene::BUILTIN_SCENES {
        let scene = Scene::builtin(name).unwrap();
        assert!(!scene.crossings.is_empty(), "{name}");
        let mut all = |_: usize, _: &Pose| true;
        let cases = crossing_queries(&scene, &objects, &AlwaysReachable, 12, 5, &cfg, &mut all);
        assert_eq!(cases.len(), 12, "{name}");
        let mut turned = 0;
        for (i, q) in cases.iter().enumerate() {
            let at = format!("{name} case {i}");
            let object = &objects[q.object];
            assert_eq!(q.object, i % objects.len(), "{at}: objects in turn");
            let [ra, rb] = q.regions.unwrap();
            let crossing = scene.crossings[i % scene.crossings.len()];
            assert!([ra, rb] == crossing || [rb, ra] == crossing, "{at}: crossings in turn");
            for (pose, region) in [(&q.start, ra), (&q.goal, rb)] {
                // A stable rest by the oracle's own rule, on the region's support, its origin
                // inside the region's bounds.
                pomnetf_oracle::check_rest(&scene, object, pose, &oracle)
                    .unwrap_or_else(|e| panic!("{at}: {e}"));
                let r = &scene.regions[region];
                let rests = Rests::new(object, &RestConfig::default()).unwrap();
                assert_eq!(rests.rest_of(&scene, object, pose).unwrap().support, r.support);
                assert!((r.min[0]..=r.max[0]).contains(&pose.x), "{at}: {pose:?} in {r:?}");
                assert!((r.min[1]..=r.max[1]).contains(&pose.y), "{at}: {pose:?} in {r:?}");
            }
            assert!(q.start.translation_distance(&q.goal) >= cfg.min_separation, "{at}");
            // The turn from the quaternions: 2 acos |q1 . q2|.
            let (a, b) = (q.start.to_isometry().rotation, q.goal.to_isometry().rotation);
            let turn = 2.0 * a.coords.dot(&b.coords).abs().min(1.0).acos();
            turned += usize::from(turn >= std::f64::consts::FRAC_PI_2 - 1e-9);
            assert!(
                straight_carry_meets_an_obstacle(&scene, object, &q.start, &q.goal, cfg.lift),
                "{at}: solved by carrying it straight"
            );
        }
        assert!(2 * turned >= cases.len(), "{name}: {turned} of {} turn", cases.len());
        let again = crossing_queries(&scene, &objects, &AlwaysReachable, 12, 5, &cfg, &mut all);
        assert_eq!(cases, again, "{name}: seeded");
    }
    // No crossings, no cases.
    let bare = Scene::builtin("tabletop").unwrap().with_regions(Vec::new(), Vec::new());
    let mut all = |_: usize, _: &Pose| true;
    assert!(crossing_queries(&bare, &objects, &AlwaysReachable, 4, 5, &cfg, &mut all).is_empty());
}

/// An object the arm holds nowhere (the filter refuses it) is given up, and the cases go on in
/// turn over the others until there are as many as asked.
#[test]
fn an_object_held_nowhere_is_given_up_and_the_others_fill_the_cases() {
    let scene = Scene::builtin("tabletop").unwrap();
    let objects: Vec<Object> = ["061_foam_brick", "004_sugar_box", "077_rubiks_cube"]
        .iter()
        .map(|n| Object::builtin(n).unwrap())
        .collect();
    let cfg = CrossingConfig::default();
    let mut asked_about_sugar = 0;
    let mut refuse_sugar = |k: usize, _: &Pose| {
        asked_about_sugar += usize::from(k == 1);
        k != 1
    };
    let cases = crossing_queries(&scene, &objects, &AlwaysReachable, 7, 5, &cfg, &mut refuse_sugar);
    assert_eq!(cases.len(), 7, "as many cases as asked");
    let order: Vec<usize> = cases.iter().map(|q| q.object).collect();
    assert_eq!(order, [0, 2, 0, 2, 0, 2, 0], "the others in turn");
    // Given up after one case's tries, not asked again.
    assert!(
        asked_about_sugar > 0 && asked_about_sugar <= super::CROSSING_TRIES,
        "{asked_about_sugar}"
    );
    // Nobody held anywhere: no cases, and it ends.
    let mut none = |_: usize, _: &Pose| false;
    assert!(crossing_queries(&scene, &objects, &AlwaysReachable, 3, 5, &cfg, &mut none).is_empty());
}

/// Every rest the planner or the case generator can make of `object` in `scene` (seeded
/// draws, poses in the air put down, the rests over a point) passes the oracle's rest rule
/// (its own contact points, center of mass and fit).
fn assert_rests_pass_the_oracle(scene: &Scene, object: &Object, rng: &mut ChaCha8Rng) {
    let oracle = pomnetf_oracle::OracleConfig::default();
    let yaws = [0.0, FRAC_PI_2, std::f64::consts::PI, -FRAC_PI_2];
    let rests = Rests::new(object, &RestConfig::default()).unwrap();
    let mut poses: Vec<Pose> = rests.sample(scene, object, 8, rng).iter().map(|p| p.pose).collect();
    assert!(!poses.is_empty(), "{}: no rest in {}", object.name, scene.name);
    for _ in 0..16 {
        let air = Pose::new(
            rng.random_range(0.25..0.75),
            rng.random_range(-0.4..0.4),
            0.6,
            rng.random_range(-3.1..3.1),
            rng.random_range(-1.5..1.5),
            rng.random_range(-3.1..3.1),
        );
        poses.extend(rests.nearest(scene, object, &air).map(|p| p.pose));
        let over = pomnetf_geometry::math::Point3::new(air.x, air.y, 0.6);
        poses.extend(rests.rests_over(scene, object, &over, 6, &yaws).iter().map(|p| p.pose));
    }
    for pose in &poses {
        if let Err(why) = pomnetf_oracle::check_rest(scene, object, pose, &oracle) {
            panic!("{} in {} at {pose:?}: ours rests, the oracle: {why}", object.name, scene.name);
        }
    }
}

/// The placement model and the oracle agree on every built-in object. The objects whose
/// near-contacts are curved (the ellipsoid fruit, the screwdrivers) or rise off a face (the
/// knife's pitched handle, the spoon) are the ones that once disagreed.
#[test]
fn every_rest_of_every_built_in_object_passes_the_oracle() {
    let objects = pomnetf_geometry::object::builtin_objects(None).unwrap();
    assert_eq!(objects.len(), 50);
    for scene_name in ["tabletop", "cabinet"] {
        let scene = Scene::builtin(scene_name).unwrap();
        let mut rng = ChaCha8Rng::seed_from_u64(7);
        for object in &objects {
            assert_rests_pass_the_oracle(&scene, object, &mut rng);
        }
    }
}

/// The same on the real YCB meshes of `../shared/assets/ycb` (this test needs ../shared; it
/// skips loudly without it), read as the benchmark reads `--objects-dir`: the fruit and balls
/// tessellated finely, the clamps and the Duplo brick whose center of mass (of the real, not
/// convex, body) lies far from their hull's.
#[test]
fn every_rest_of_the_ycb_meshes_passes_the_oracle() {
    let test = "every_rest_of_the_ycb_meshes_passes_the_oracle";
    let Some(details) = pomnetf_testkit::shared("assets/ycb/DETAILS.tsv", test) else { return };
    let dir = details.parent().unwrap().to_path_buf();
    let mut paths: Vec<std::path::PathBuf> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "obj"))
        .collect();
    paths.sort();
    assert!(paths.len() >= 50, "{} meshes in {}", paths.len(), dir.display());
    let scene = Scene::builtin("cabinet").unwrap();
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    for path in &paths {
        let model = pomnetf_geometry::CollisionModel::ConvexHull;
        let object = Object::from_mesh_file(path, &model).unwrap();
        assert_rests_pass_the_oracle(&scene, &object, &mut rng);
    }
}
