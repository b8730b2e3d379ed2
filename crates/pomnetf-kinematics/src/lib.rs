//! `pomnetf-kinematics`: the robot side of prehensile manipulation.
//!
//! It will hold the URDF robot model (urdf-rs + nalgebra), forward kinematics into a caller's
//! buffer, the geometric Jacobian, damped-least-squares IK with joint limits, the reachability map
//! that implements `pomnetf_geometry::Reachability` (IK_r of Eq. 11), robot-scene collision
//! checks, and the antipodal grasp sampler (SPEC.md §4).
//! This crate is empty until the kinematics issue lands.
