pub(crate) mod grasp;
pub(crate) mod kinematics;
