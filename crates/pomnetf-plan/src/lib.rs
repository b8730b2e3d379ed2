#![doc = include_str!("../README.md")]
#![warn(missing_docs)]

pub mod error;
pub mod field_planner;
pub mod finish;
pub mod flow;
pub mod hold;
pub mod omanip;
pub mod plan;
pub mod rest;
pub mod rmp;
pub mod transit;
pub mod unwind;
pub mod validate;

pub use error::{End, Error, PoseErrorKind, Result};
pub use field_planner::{FieldPlanner, FieldPlannerConfig};
pub use finish::{PlanTail, deadline_after};
pub use flow::{FlowConfig, FlowPath, FlowStop, object_path, object_path_within};
pub use hold::{HoldConfig, hold_at};
pub use omanip::{
    OManipConfig, OManipFailure, OManipOutcome, OManipSolution, omanip, straight_path,
};
pub use plan::{
    Budget, Failure, FailureReason, FlowStats, Limits, OManipStats, PLAN_SCHEMA, Plan, PlanGrasp,
    PlanOutcome, PlanStats, Planner, Problem, Regrasp, Segment, SmoothingStats, Timings,
};
pub use rest::{lift_off, lifted_ends, splice, via_lifts};
pub use rmp::{Fallback, RmpConfig, RmpReport, RmpStats, RmpStatus, poses_at, smooth_segment};
pub use transit::TransitConfig;
pub use unwind::unwind_rotations;
pub use validate::{
    ArmFailure, ContactRecord, ObjectPathFailure, ObjectPathStats, PlanFailure,
    PlanValidationConfig, PlanValidationStats, ValidationConfig, check_object_path,
    check_object_path_counted, check_plan,
};
