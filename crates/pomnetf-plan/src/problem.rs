//! The planning problem and the [`Planner`] trait every planner implements (the field planners of this crate, RRT-Connect and JIST in `pomnetf-baselines`).
use pomnetf_geometry::distance::signed_distance;
use pomnetf_geometry::placement::Rests;
use pomnetf_geometry::{Object, Pose, Reachability, Real, Scene};
use pomnetf_kinematics::{Grasp, Robot};
use serde::{Deserialize, Serialize};

use crate::PlanGrasp;
use crate::PlanOutcome;
use crate::error::{End, Error, PoseErrorKind, Result};
use crate::failure::FailureReason;

/// A planner: a problem in, an outcome with stats out. A failure to plan is an outcome; `Err`
/// is for input the planner cannot work with (a robot it was not configured for, ...).
pub trait Planner {
    /// The planner's name as it appears in records (`pom-netf`, `ntfields`, `p-ntfields`,
    /// `rrt-connect`, `jist`).
    fn name(&self) -> &str;

    /// Plans `problem`. A [`PlanOutcome::Solved`] plan has passed
    /// [`check_plan`](crate::check_plan).
    fn plan(&self, problem: &Problem<'_>) -> Result<PlanOutcome>;
}

/// A planning problem: move `object` from `start` to `goal` in `scene` with `robot`, holding it
/// with one of `grasps` at a time. Built by [`Problem::new`], which checks both poses.
#[derive(Clone, Copy)]
pub struct Problem<'a> {
    scene: &'a Scene,
    object: &'a Object,
    robot: &'a Robot,
    grasps: &'a [Grasp],
    start: Pose,
    goal: Pose,
    reachability: Option<&'a dyn Reachability>,
    rests: Option<&'a Rests>,
    limits: Limits,
}

/// Limits of one planner call.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Limits {
    /// Wall-clock budget of one [`Planner::plan`] call, seconds; a planner stops with
    /// [`FailureReason::TimeLimit`] past it. Default: 30.
    pub time_s: Real,
}

impl Default for Limits {
    fn default() -> Limits {
        Limits { time_s: 30.0 }
    }
}

impl<'a> Problem<'a> {
    /// A problem; `grasps` best first (as the sampler returns them). Refuses a start or goal
    /// pose that has a non-finite coordinate, lies outside `scene.workspace`, or puts `object`
    /// in collision with the scene (clearance at most 0), naming the pose and the reason.
    /// Angles are wrapped. An empty grasp list is allowed: planners report
    /// [`FailureReason::NoGrasps`].
    pub fn new(
        scene: &'a Scene,
        object: &'a Object,
        robot: &'a Robot,
        grasps: &'a [Grasp],
        start: Pose,
        goal: Pose,
    ) -> Result<Problem<'a>> {
        let start = check_end(scene, object, End::Start, &start)?;
        let goal = check_end(scene, object, End::Goal, &goal)?;
        Ok(Problem {
            scene,
            object,
            robot,
            grasps,
            start,
            goal,
            reachability: None,
            rests: None,
            limits: Limits::default(),
        })
    }

    /// The same problem with a reachability map (IK_r): planners report
    /// [`FailureReason::Unreachable`] for an end where it is 0.
    pub fn with_reachability(self, reachability: &'a dyn Reachability) -> Problem<'a> {
        Problem { reachability: Some(reachability), ..self }
    }

    /// The same problem with the object's stable rests computed once by the caller (regrasp
    /// poses must be rests; without them every planner and the validator compute the object's
    /// rests with `RestConfig::default()` for each call).
    pub fn with_rests(self, rests: &'a Rests) -> Problem<'a> {
        Problem { rests: Some(rests), ..self }
    }

    /// The same problem with other limits; refuses a time budget that is not positive.
    pub fn with_limits(self, limits: Limits) -> Result<Problem<'a>> {
        if limits.time_s.is_nan() || limits.time_s <= 0.0 {
            return Err(Error::InvalidValue {
                what: "limits.time_s".into(),
                value: limits.time_s,
                reason: "must be positive",
            });
        }
        Ok(Problem { limits, ..self })
    }

    /// The scene.
    pub fn scene(&self) -> &'a Scene {
        self.scene
    }

    /// The object.
    pub fn object(&self) -> &'a Object {
        self.object
    }

    /// The robot.
    pub fn robot(&self) -> &'a Robot {
        self.robot
    }

    /// The grasps, best first.
    pub fn grasps(&self) -> &'a [Grasp] {
        self.grasps
    }

    /// The start object pose p_s (angles wrapped).
    pub fn start(&self) -> &Pose {
        &self.start
    }

    /// The goal object pose p_g (angles wrapped).
    pub fn goal(&self) -> &Pose {
        &self.goal
    }

    /// The reachability map, if any.
    pub fn reachability(&self) -> Option<&'a dyn Reachability> {
        self.reachability
    }

    /// The object's stable rests, when given by [`Problem::with_rests`].
    pub fn rests(&self) -> Option<&'a Rests> {
        self.rests
    }

    /// The limits.
    pub fn limits(&self) -> &Limits {
        &self.limits
    }

    /// The failure reason when the reachability map marks an end unreachable (IK_r = 0).
    pub fn unreachable_end(&self) -> Option<FailureReason> {
        let map = self.reachability?;
        [(End::Start, &self.start), (End::Goal, &self.goal)].into_iter().find_map(|(end, p)| {
            let reachability = map.reachability(p);
            (reachability <= 0.0).then_some(FailureReason::Unreachable { end, reachability })
        })
    }

    /// The plan record of grasp `index` of the problem.
    pub fn plan_grasp(&self, index: usize) -> PlanGrasp {
        let g = &self.grasps[index];
        PlanGrasp {
            index,
            obj_from_grasp: Pose::from_isometry(&g.obj_from_grasp),
            width: g.width,
            opening: g.opening,
            score: g.score,
        }
    }
}

impl std::fmt::Debug for Problem<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Problem")
            .field("scene", &self.scene.name)
            .field("object", &self.object.name)
            .field("robot", &self.robot.name())
            .field("grasps", &self.grasps.len())
            .field("start", &self.start)
            .field("goal", &self.goal)
            .field("reachability", &self.reachability.is_some())
            .field("rests", &self.rests.is_some())
            .field("limits", &self.limits)
            .finish()
    }
}

fn check_end(scene: &Scene, object: &Object, end: End, pose: &Pose) -> Result<Pose> {
    let invalid = |kind| Error::InvalidPose { end, pose: pose.to_array(), kind };
    let names = ["x", "y", "z", "roll", "pitch", "yaw"];
    if let Some((coordinate, value)) =
        names.into_iter().zip(pose.to_array()).find(|(_, v)| !v.is_finite())
    {
        return Err(invalid(PoseErrorKind::NonFinite { coordinate, value }));
    }
    let pose = pose.wrapped();
    if !scene.in_workspace(&pose) {
        let (min, max) = (scene.workspace.mins, scene.workspace.maxs);
        return Err(invalid(PoseErrorKind::OutsideWorkspace {
            scene: scene.name.clone(),
            min: [min.x, min.y, min.z],
            max: [max.x, max.y, max.z],
        }));
    }
    let clearance = signed_distance(scene, object, &pose.to_isometry());
    if clearance <= 0.0 {
        return Err(invalid(PoseErrorKind::Collision { clearance }));
    }
    Ok(pose)
}

#[cfg(test)]
mod tests;
