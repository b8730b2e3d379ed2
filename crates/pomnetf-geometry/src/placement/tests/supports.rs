//! Supports of scenes: on obstacles, and obstacles marked `support = true`.

use super::*;

#[test]
fn builtin_supports_lie_on_obstacles() {
    let want: [&[(&str, &str)]; 3] = [
        &[("table", "table"), ("block_top", "center_block")],
        &[("floor_left", "floor"), ("floor_right", "floor"), ("floor_front", "floor")],
        &[("cabinet_floor", "bottom"), ("shelf", "shelf")],
    ];
    for (scene_name, want) in BUILTIN_SCENES.iter().zip(want) {
        let scene = Scene::builtin(scene_name).unwrap();
        let got: Vec<(&str, &str)> = (0..scene.supports.len())
            .map(|i| {
                let obstacle = scene.support_obstacle(i).expect("a support on an obstacle");
                (scene.supports[i].name.as_str(), scene.obstacles()[obstacle].name.as_str())
            })
            .collect();
        assert_eq!(got, want);
    }
}

#[test]
fn an_obstacle_marked_support_gives_its_top() {
    let crate_box = box_obstacle(
        "crate",
        [0.3, 0.2, 0.1],
        [0.5, 0.0, 0.05],
        "rpy = [1.5707963267948966, 0.0, 0.4]\nsupport = true\n",
    );
    let drum = "[[obstacles]]\nname = \"drum\"\nkind = \"cylinder\"\nradius = 0.1\nheight = 0.4\n\
                xyz = [0.5, 0.3, 0.2]\nsupport = true\n";
    let text = scene_toml("boxes", [0.0, -0.5, 0.0], [1.0, 0.5, 1.0], &(crate_box + drum));
    let scene =
        Scene::from_toml_str(&text, std::path::Path::new("boxes.toml"), std::path::Path::new("."))
            .unwrap();
    assert_eq!(scene.supports.len(), 2);
    // The crate is rolled onto its side: its 0.3 x 0.1 face looks up, 0.1 above its center.
    let crate_top = &scene.supports[0];
    assert_eq!(crate_top.name, "crate");
    assert_relative_eq!(
        crate_top.world_from_support.translation.vector,
        Vector3::new(0.5, 0.0, 0.15),
        epsilon = 1e-12
    );
    assert_relative_eq!(
        crate_top.world_from_support.rotation * Vector3::z(),
        Vector3::z(),
        epsilon = 1e-12
    );
    let mut size = crate_top.size;
    size.sort_by(Real::total_cmp);
    assert_relative_eq!(size[0], 0.1, epsilon = 1e-12);
    assert_relative_eq!(size[1], 0.3, epsilon = 1e-12);
    let drum_top = &scene.supports[1];
    assert_relative_eq!(drum_top.world_from_support.translation.vector.z, 0.4, epsilon = 1e-12);
    assert_relative_eq!(drum_top.size[0], 0.1 * std::f64::consts::SQRT_2, epsilon = 1e-12);
    assert_eq!(scene.support_obstacle(0), Some(0));
    assert_eq!(scene.support_obstacle(1), Some(1));
    // Rests land on both.
    let object = Object::builtin("055_baseball").unwrap();
    let rests = rests(&object);
    let placements = rests.sample(&scene, &object, 20, &mut ChaCha8Rng::seed_from_u64(0));
    for support in 0..2 {
        assert!(placements.iter().any(|p| p.support == support));
    }
    for p in &placements {
        check_rest(&scene, &object, &rests, p);
    }
    // Sanity of the oracle's distance: the drum's top center is inside the drum, just under.
    let drum = &scene.obstacles()[1];
    let below = Point3::new(0.5, 0.3, 0.399);
    assert!(drum.shape.contains_point(&drum.world_from_shape, &below));
}
