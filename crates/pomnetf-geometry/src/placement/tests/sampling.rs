//! The seeded samplers, over every built-in object and scene.

use super::*;

#[test]
fn every_builtin_object_rests_on_the_tabletop_table() {
    let scene = tabletop();
    let mut counts = Vec::new();
    for object in builtin_objects(None).unwrap() {
        let rests = rests(&object);
        let mut rng = ChaCha8Rng::seed_from_u64(1);
        let on_table =
            rests.sample_where(&scene, &object, 20, &mut rng, &mut |p: &Placement| p.support == 0);
        for placement in &on_table {
            assert_eq!(placement.support, 0);
            check_rest(&scene, &object, &rests, placement);
        }
        counts.push((object.name.clone(), on_table.len()));
    }
    eprintln!("rests from 20 samples on the tabletop's table: {counts:?}");
    assert_eq!(counts.len(), 50);
    for (name, count) in &counts {
        assert_eq!(*count, 20, "{name}");
    }
}

#[test]
fn sampled_rests_cover_every_support_of_the_builtin_scenes() {
    // Objects standing tall enough for the U-tunnel's workspace (its origins 5 cm up at least).
    let names =
        ["003_cracker_box", "025_mug", "013_apple", "055_baseball", "043_phillips_screwdriver"];
    for scene_name in BUILTIN_SCENES {
        let scene = Scene::builtin(scene_name).unwrap();
        let mut per_support = vec![0; scene.supports.len()];
        for name in names {
            let object = Object::builtin(name).unwrap();
            let rests = rests(&object);
            let mut rng = ChaCha8Rng::seed_from_u64(2);
            for placement in rests.sample(&scene, &object, 30, &mut rng) {
                check_rest(&scene, &object, &rests, &placement);
                per_support[placement.support] += 1;
            }
        }
        assert!(per_support.iter().all(|&c| c > 0), "{scene_name}: {per_support:?}");
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 12, ..ProptestConfig::default() })]

    #[test]
    fn sampled_rests_pass_rest_of_and_the_oracle(seed in any::<u64>(), pick in 0usize..50, scene_pick in 0usize..3) {
        let objects = builtin_objects(None).unwrap();
        let object = &objects[pick];
        let scene = Scene::builtin(BUILTIN_SCENES[scene_pick]).unwrap();
        let rests = rests(object);
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        for placement in rests.sample(&scene, object, 5, &mut rng) {
            check_rest(&scene, object, &rests, &placement);
        }
    }
}

#[test]
fn sampling_is_seeded() {
    let object = Object::builtin("025_mug").unwrap();
    let rests = rests(&object);
    let scene = Scene::builtin("cabinet").unwrap();
    let draw = |seed| rests.sample(&scene, &object, 10, &mut ChaCha8Rng::seed_from_u64(seed));
    assert_eq!(draw(3), draw(3));
    assert_ne!(draw(3), draw(4));
    assert!(rests.sample(&scene, &object, 0, &mut ChaCha8Rng::seed_from_u64(3)).is_empty());
}
