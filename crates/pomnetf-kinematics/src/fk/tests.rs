use super::*;
use crate::robot::Robot;
use crate::urdf::LoadOptions;
use nalgebra::Vector3;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use std::path::Path;

/// A 3-joint arm with a prismatic joint in the middle.
const RPR: &str = r#"<robot name="rpr">
  <link name="base"/><link name="a"/><link name="b"/><link name="tool"/>
  <joint name="j1" type="revolute"><parent link="base"/><child link="a"/>
    <origin xyz="0 0 0.2"/><axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <joint name="j2" type="prismatic"><parent link="a"/><child link="b"/>
    <origin xyz="0.1 0 0" rpy="0 0.3 0"/><axis xyz="1 0 0"/><limit lower="0" upper="0.5" effort="1" velocity="1"/></joint>
  <joint name="j3" type="continuous"><parent link="b"/><child link="tool"/>
    <origin xyz="0 0 0.1" rpy="0.2 0 0"/><axis xyz="0 1 1"/></joint>
</robot>"#;

fn rpr() -> Robot {
    Robot::from_urdf_str(RPR, Path::new("rpr.urdf"), Path::new("."), &LoadOptions::default())
        .unwrap()
}

/// Central finite differences of the tool pose: (linear, angular) per joint.
fn finite_difference_jacobian(robot: &Robot, q: &[Real]) -> Matrix6xX<Real> {
    let h = 1e-6;
    let mut res = Matrix6xX::zeros(robot.dof());
    for j in 0..robot.dof() {
        let mut plus = q.to_vec();
        let mut minus = q.to_vec();
        plus[j] += h;
        minus[j] -= h;
        let (a, b) = (tool_pose(robot, &plus), tool_pose(robot, &minus));
        let linear = (a.translation.vector - b.translation.vector) / (2.0 * h);
        let angular = (a.rotation * b.rotation.inverse()).scaled_axis() / (2.0 * h);
        for r in 0..3 {
            res[(r, j)] = linear[r];
            res[(r + 3, j)] = angular[r];
        }
    }
    res
}

#[test]
fn jacobian_matches_finite_differences() {
    let mut rng = ChaCha8Rng::seed_from_u64(5);
    for robot in [Robot::panda(), rpr()] {
        let mut frames = vec![Isometry3::identity(); robot.n_frames()];
        let mut jac = Matrix6xX::zeros(robot.dof());
        for _ in 0..100 {
            let q = robot.random_q(&mut rng);
            fk_into(&robot, &q, &mut frames);
            jacobian_into(&robot, &frames, &mut jac);
            let fd = finite_difference_jacobian(&robot, &q);
            let err = (&jac - &fd).abs().max();
            assert!(err < 1e-7, "{}: |J - J_fd| = {err} at {q:?}", robot.name());
        }
    }
}

#[test]
fn tool_pose_and_chain_fk_agree_with_fk_into() {
    let robot = Robot::panda();
    let mut rng = ChaCha8Rng::seed_from_u64(6);
    let mut chain = vec![Isometry3::identity(); robot.chain().len()];
    for _ in 0..20 {
        let q = robot.random_q(&mut rng);
        let frames = fk(&robot, &q);
        let tool = tool_pose(&robot, &q);
        assert!(
            (tool.to_homogeneous() - frames[robot.tool()].to_homogeneous()).abs().max() < 1e-14
        );
        chain_fk_into(&robot, &q, &mut chain);
        for (i, &k) in robot.chain().iter().enumerate() {
            assert_eq!(chain[i], frames[k]);
        }
        let mut jac = Matrix6xX::zeros(robot.dof());
        let mut jac_chain = Matrix6xX::zeros(robot.dof());
        jacobian_into(&robot, &frames, &mut jac);
        chain_jacobian_into(&robot, &chain, &mut jac_chain);
        assert_eq!(jac, jac_chain);
    }
}

#[test]
fn prismatic_joint_translates_along_its_axis() {
    let robot = rpr();
    let a = tool_pose(&robot, &[0.0, 0.0, 0.0]);
    let b = tool_pose(&robot, &[0.0, 0.25, 0.0]);
    // The axis is the joint frame's x, which is pitched 0.3 rad about y.
    let axis = Vector3::new(0.3f64.cos(), 0.0, -0.3f64.sin());
    assert!(((b.translation.vector - a.translation.vector) - axis * 0.25).norm() < 1e-12);
    assert!(a.rotation.angle_to(&b.rotation) < 1e-12);
}

#[test]
fn panda_zero_configuration_by_hand() {
    // At q = 0 the Panda stands straight: the flange is at x = 0.088, z = 0.333 + 0.316 + 0.384
    // - 0.107 = 0.926, pointing down; the TCP 0.1034 lower.
    let robot = Robot::panda();
    let frames = fk(&robot, &[0.0; 7]);
    let flange = frames[robot.frame_index("panda_link8").unwrap()].translation.vector;
    assert!((flange - Vector3::new(0.088, 0.0, 0.926)).norm() < 1e-12, "{flange}");
    let tcp = frames[robot.tool()];
    assert!((tcp.translation.vector - Vector3::new(0.088, 0.0, 0.8226)).norm() < 1e-12);
    assert!((tcp.rotation * Vector3::z() + Vector3::z()).norm() < 1e-12, "approach points down");
}
