use nalgebra::Point3;
use pomnetf_geometry::{Object, Scene};

use super::*;

#[test]
fn the_u_tunnel_guide_goes_around_the_divider() {
    let scene = Scene::builtin("u_tunnel").unwrap();
    let object = Object::builtin("004_sugar_box").unwrap();
    // From deep in the left bay to deep in the right one: the divider between them reaches from
    // the back wall to x = 0.45 m.
    let (start, goal) = (Point3::new(0.7, 0.3, 0.4), Point3::new(0.7, -0.3, 0.4));
    let nav = NavigationFunction::new(&scene, &object, &start, &goal, &NavigationConfig::default());
    let path = nav.path(&start);
    assert!(path.len() > 2, "{path:?}");
    assert_eq!(path.last(), Some(&goal));
    let nearest = path.iter().map(|p| p.x).fold(f64::INFINITY, f64::min);
    assert!(nearest < 0.45, "the path goes around the divider's end, not through it: {nearest}");
    // Descent: the cost falls along the path.
    let values: Vec<f64> = path.iter().map(|p| nav.value(p)).collect();
    assert!(values.windows(2).all(|w| w[1] <= w[0] + 1e-12), "{values:?}");
    let ahead = nav.lookahead(&start, 0.05).unwrap();
    assert!(((ahead - start).norm() - 0.05).abs() < 0.03 && nav.value(&ahead) < nav.value(&start));
}

#[test]
fn a_free_scene_is_a_straight_descent() {
    let scene = Scene::builtin("tabletop").unwrap();
    let object = Object::builtin("004_sugar_box").unwrap();
    let (start, goal) = (Point3::new(0.3, 0.2, 0.35), Point3::new(0.3, -0.2, 0.35));
    let nav = NavigationFunction::new(&scene, &object, &start, &goal, &NavigationConfig::default());
    let length: f64 = nav.path(&start).windows(2).map(|w| (w[1] - w[0]).norm()).sum();
    assert!(length < 0.4 * 1.1, "{length}");
    assert_eq!(nav.lookahead(&goal, 0.1), Some(goal));
}
