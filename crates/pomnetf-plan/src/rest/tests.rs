use super::*;
use pomnetf_geometry::{Object, Scene};
use pomnetf_kinematics::Robot;
use rand::SeedableRng;

#[test]
fn a_rest_is_lifted_along_its_support_and_spliced_back() {
    let scene = Scene::builtin("tabletop").unwrap();
    let object = Object::builtin("004_sugar_box").unwrap();
    let robot = Robot::panda();
    let rests = Rests::new(&object, &RestConfig::default()).unwrap();
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(3);
    let placements = rests.sample(&scene, &object, 8, &mut rng);
    assert!(placements.len() >= 2, "{placements:?}");
    let (a, b) = (placements[0].pose, placements[1].pose);
    let problem = Problem::new(&scene, &object, &robot, &[], a, b).unwrap();
    for p in [&a, &b] {
        let lifted = lift_off(&problem, &rests, p, 0.03).expect("a rest lifts");
        let normal = scene.supports[rests.rest_of(&scene, &object, p).unwrap().support]
            .world_from_support
            .rotation
            * Vector3::z();
        let moved = lifted.position() - p.position();
        // Straight up the support's normal by the height (the table's: +z), same orientation.
        assert!((moved - normal * 0.03).norm() < 1e-12, "{moved:?}");
        assert_eq!(lifted.rotation_angle(p), 0.0);
    }
    // An end in the air is not lifted, and no height means no lift.
    let air = Pose { z: a.z + 0.1, ..a };
    assert!(lift_off(&problem, &rests, &air, 0.03).is_none());
    assert!(lift_off(&problem, &rests, &a, 0.0).is_none());
    // via_lifts: the inner path joins the lifted poses, the rests are added around it.
    let mut asked = Vec::new();
    let mut inner = |x: &Pose, y: &Pose| {
        asked.push((*x, *y));
        Some(vec![*x, *y])
    };
    let path = via_lifts(&problem, Some(&rests), 0.03, &a, &b, &mut inner).unwrap();
    assert_eq!(path.len(), 4);
    assert_eq!((path[0], path[3]), (a, b));
    assert_eq!(asked, [(path[1], path[2])]);
    assert!((path[1].z - a.z - 0.03).abs() < 1e-12 && (path[2].z - b.z - 0.03).abs() < 1e-12);
    // From the air to a rest: only the rest end is lowered onto.
    let path = via_lifts(&problem, Some(&rests), 0.03, &air, &b, &mut |x, y| Some(vec![*x, *y]));
    assert_eq!(path.unwrap().len(), 3);
    // No rests known: the inner path alone.
    let path = via_lifts(&problem, None, 0.03, &a, &b, &mut |x, y| Some(vec![*x, *y]));
    assert_eq!(path.unwrap(), vec![a, b]);
}
