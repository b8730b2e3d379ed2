use super::*;
use pomnetf_kinematics::grasp::{GraspConfig, Gripper, sample_grasps_seeded};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

fn setup() -> (Scene, Object, Robot, Vec<Grasp>) {
    let scene = Scene::builtin("tabletop").unwrap();
    let object = Object::builtin("004_sugar_box").unwrap();
    let grasps = sample_grasps_seeded(&object, &Gripper::panda(), &GraspConfig::default(), 0);
    (scene, object, Robot::panda(), grasps)
}

#[test]
fn a_free_pose_in_reach_is_held_by_a_checked_configuration() {
    let (scene, object, robot, grasps) = setup();
    // Upright in front of the block, well within reach.
    let pose = Pose::new(0.33, 0.15, 0.12, 0.0, 0.0, 0.0);
    let mut rng = ChaCha8Rng::seed_from_u64(3);
    let (g, q) = hold_at(&scene, &object, &robot, &grasps, &pose, &HoldConfig::default(), &mut rng)
        .expect("held");
    // Independently: the hand is where the grasp puts it, and nothing collides.
    let tool = pomnetf_kinematics::fk::tool_pose(&robot, &q);
    let want = pose.to_isometry() * grasps[g].obj_from_grasp;
    assert!((tool.translation.vector - want.translation.vector).norm() < 2e-3);
    assert!(tool.rotation.angle_to(&want.rotation) < 0.02);
    let attached = Attached { object: &object, tool_from_obj: grasps[g].obj_from_grasp.inverse() };
    let mut ws = CollisionWorkspace::new(&robot);
    let contact =
        check_q(&robot, &scene, &q, Some(&attached), &CollisionConfig::default(), &mut ws);
    assert!(contact.is_none(), "{contact:?}");
}

#[test]
fn poses_beyond_reach_or_without_grasps_are_not_held() {
    let (scene, object, robot, grasps) = setup();
    let mut rng = ChaCha8Rng::seed_from_u64(3);
    let far = Pose::new(1.6, 0.0, 0.2, 0.0, 0.0, 0.0);
    assert!(
        hold_at(&scene, &object, &robot, &grasps, &far, &HoldConfig::default(), &mut rng).is_none()
    );
    let near = Pose::new(0.33, 0.15, 0.12, 0.0, 0.0, 0.0);
    assert!(
        hold_at(&scene, &object, &robot, &[], &near, &HoldConfig::default(), &mut rng).is_none()
    );
}
