use super::*;
use pomnetf_geometry::math::{Isometry3, Translation3, UnitQuaternion, Vector3};
use pomnetf_kinematics::{IkConfig, IkOutcome};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

/// A collision-free configuration with the tool pointing down at `(x, y, z)` (tabletop's base
/// is the world frame): the first free one of the IK's solutions from seeded random starts.
fn down_at(robot: &Robot, scene: &Scene, x: Real, y: Real, z: Real) -> Vec<Real> {
    // Pointing down, the fingers' closing axis across the direction from the base.
    let rot = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), y.atan2(x))
        * UnitQuaternion::from_axis_angle(&Vector3::x_axis(), std::f64::consts::PI);
    let target = Isometry3::from_parts(Translation3::new(x, y, z), rot);
    let mut ws = pomnetf_kinematics::collision::CollisionWorkspace::new(robot);
    let collision = pomnetf_kinematics::CollisionConfig::default();
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    let cfg = IkConfig { restarts: 0, ..IkConfig::default() };
    for _ in 0..200 {
        let seed = robot.random_q(&mut rng);
        let solved = pomnetf_kinematics::ik::solve(robot, &target, Some(&seed), &cfg).unwrap();
        let IkOutcome::Solved(solution) = solved else { continue };
        let contact = pomnetf_kinematics::collision::check_q(
            robot,
            scene,
            &solution.q,
            None,
            &collision,
            &mut ws,
        );
        if contact.is_none() {
            return solution.q;
        }
    }
    panic!("no free IK solution at ({x}, {y}, {z})")
}

#[test]
fn a_transit_goes_around_what_the_straight_one_hits_and_is_checked_like_it() {
    let scene = Scene::builtin("tabletop").unwrap();
    let robot = Robot::panda();
    let object = Object::builtin("077_rubiks_cube").unwrap();
    // The hand low on either side of the center block: the straight joint path sweeps it
    // through the block.
    let a = down_at(&robot, &scene, 0.45, 0.26, 0.08);
    let b = down_at(&robot, &scene, 0.45, -0.26, 0.08);
    let rest = Pose::new(0.45, 0.26, 0.035, 0.0, 0.0, 0.0);
    let path_check = PathCheckConfig::default();
    let problem = TransitProblem {
        robot: &robot,
        scene: &scene,
        object: &object,
        rest: &rest,
        step: 0.25,
        path_check: &path_check,
    };
    assert!(straight_transit(&problem, &a, &b).is_none(), "the straight transit is free");
    let cfg = TransitConfig { max_iterations: 2000, ..TransitConfig::default() };
    let found = |seed: u64| {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        search_transit(&problem, &a, &b, &cfg, &mut rng)
    };
    let path = found(0).expect("a transit around the block");
    // Exactly from a to b, at most `step` of any joint between waypoints, and free by the
    // validator's own transit check.
    assert_eq!((path.first().unwrap(), path.last().unwrap()), (&a, &b));
    for w in path.windows(2) {
        let largest = w[0].iter().zip(&w[1]).map(|(x, y)| (x - y).abs()).fold(0.0, Real::max);
        assert!(largest <= problem.step + 1e-12, "{largest}");
    }
    let checked = check_transit(&robot, &scene, &object, &rest, &path, &path_check);
    assert!(checked.is_ok(), "{checked:?}");
    // Seeded: the same seed, the same transit.
    assert_eq!(found(0), Some(path));
    // Where the straight transit is free, it is the one returned.
    let c = down_at(&robot, &scene, 0.3, 0.2, 0.2);
    let straight = straight_transit(&problem, &a, &c).expect("a free straight transit");
    assert_eq!(straight, crate::transit::transit_path(&a, &c, problem.step));
}

#[test]
fn the_transit_probe_rejects_only_transits_the_full_check_rejects() {
    let scene = Scene::builtin("cabinet").unwrap();
    let robot = Robot::panda();
    let object = Object::builtin("003_cracker_box").unwrap();
    let path_check = PathCheckConfig::default();
    let mut rng = ChaCha8Rng::seed_from_u64(3);
    let (mut rejected, mut free) = (0, 0);
    for i in 0..60 {
        // Random transits between random configurations, the object resting somewhere in
        // reach (in the arm's way for some of them).
        let (a, b) = (robot.random_q(&mut rng), robot.random_q(&mut rng));
        let rest = Pose::new(0.3 + 0.01 * i as Real, -0.3 + 0.01 * i as Real, 0.3, 0.0, 0.0, 0.0);
        let path = crate::transit::transit_path(&a, &b, 0.25);
        let full = check_transit(&robot, &scene, &object, &rest, &path, &path_check).is_err();
        let probe = |stride| {
            crate::validate::transit_probe_collides(
                &robot,
                &scene,
                &object,
                &rest,
                &path,
                &path_check,
                stride,
            )
        };
        // Every configuration probed: exactly the full check's verdict (random configurations
        // are within the limits and the path's steps within the continuity bound).
        assert_eq!(probe(1), full, "transit {i}");
        for stride in [2, 8, 64] {
            assert!(!probe(stride) || full, "transit {i}: stride {stride} rejects a free transit");
        }
        if probe(8) {
            rejected += 1;
        }
        if !full {
            free += 1;
        }
    }
    // Both kinds occur, and the strided probe rejects most colliding transits by itself.
    assert!(free >= 3, "{free} of 60 random transits free");
    assert!(
        rejected >= (60 - free) * 3 / 4,
        "probe rejected {rejected} of {} colliding",
        60 - free
    );
}
