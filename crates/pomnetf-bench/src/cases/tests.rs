use super::*;
use pomnetf_geometry::AlwaysReachable;
use pomnetf_geometry::distance::signed_distance;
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
