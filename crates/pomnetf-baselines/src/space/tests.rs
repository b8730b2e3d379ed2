use pomnetf_geometry::{Object, Pose, Scene};
use pomnetf_kinematics::Robot;

use super::*;

#[test]
fn the_space_counts_its_queries_and_refuses_everything_once_its_budget_is_spent() {
    let scene = Scene::builtin("tabletop").unwrap();
    let object = Object::builtin("061_foam_brick").unwrap();
    let robot = Robot::panda();
    let (a, b) =
        (Pose::new(0.3, -0.2, 0.4, 0.0, 0.0, 0.0), Pose::new(0.3, 0.2, 0.4, 0.0, 0.0, 1.0));
    let problem = Problem::new(&scene, &object, &robot, &[], a, b).unwrap();
    let cfg = ValidationConfig::default();
    // Unbudgeted: the motion's queries are counted (fewer than its 201 checked poses: the
    // clearance certifies many), and it passes.
    let free = ObjectSpace::new(&problem, &cfg);
    assert!(free.is_valid(&a));
    assert_eq!(free.queries(), 1);
    assert!(free.motion(&a, &b).is_some());
    let one_motion = free.queries() - 1;
    assert!((2..=201).contains(&one_motion), "{one_motion}");
    assert!(!free.spent());
    // A budget of one motion's queries and the pose before it: that motion passes, and then
    // nothing does.
    let budgeted = ObjectSpace::new(&problem, &cfg).with_query_budget(one_motion + 1);
    assert!(budgeted.is_valid(&a));
    assert!(budgeted.motion(&a, &b).is_some());
    assert!(budgeted.spent());
    assert!(!budgeted.is_valid(&a));
    assert!(budgeted.motion(&a, &b).is_none());
    assert_eq!(budgeted.queries(), one_motion + 1, "a spent space makes no query");
}
