#![doc = include_str!("../README.md")]
#![warn(missing_docs)]

// One concept per file, every module private: the API is the list of `pub use` below. The
// files depend on each other bottom-up, with no cycle (xtask's tidy test checks it):
//   error, flow, failure, stats          (no crate imports but each other's types)
//   plan (the record), problem           (the problem, the Planner trait)
//   rest, validate, unwind, hold         (checks on plans and poses)
//   transit, rmp (with rmp::segments)    (regrasp transits, smoothing)
//   omanip/ (config, ctx, search, grasp, decouple, carry, chain)
//   finish (the planners' shared tail), call (the planners' skeleton), field_planner
mod call;
mod error;
mod failure;
mod field_planner;
mod finish;
mod flow;
mod hold;
mod omanip;
mod plan;
mod problem;
mod rest;
mod rmp;
mod stats;
mod transit;
mod unwind;
mod validate;

pub use call::{HalfPaths, PlanCall};
pub use error::{End, Error, PoseErrorKind, Result};
pub use failure::{
    ArmFailure, Budget, ContactRecord, Failure, FailureReason, ObjectPathFailure, PlanFailure,
};
pub use field_planner::{FieldPlanner, FieldPlannerConfig};
pub use finish::{PlanTail, deadline_after};
pub use flow::{FlowConfig, FlowPath, FlowStop, object_path, object_path_within};
pub use hold::{HoldConfig, hold_at};
pub use omanip::{
    OManipConfig, OManipFailure, OManipOutcome, OManipSolution, decouple, decouple_candidates,
    densify, omanip, straight_path,
};
pub use plan::{PLAN_SCHEMA, Plan, PlanGrasp, PlanOutcome, Regrasp, Segment};
pub use problem::{Limits, Planner, Problem};
pub use rest::{lift_off, lifted_ends, splice, via_lifts};
pub use rmp::{
    Fallback, RmpConfig, RmpReport, RmpStats, RmpStatus, poses_at, smooth, smooth_segment,
};
pub use stats::{
    FlowStats, OManipStats, ObjectPathStats, PlanStats, PlanValidationStats, SmoothingStats,
    Timings,
};
pub use transit::{TransitConfig, transit_path};
pub use unwind::unwind_rotations;
pub use validate::{
    PlanValidationConfig, ValidationConfig, check_object_path, check_object_path_counted,
    check_plan, check_segment, check_transit, path_lengths,
};
