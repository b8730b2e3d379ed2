//! The structural checks of a plan (its chain, its ends, its segments' and regrasps' shapes),
//! the joint limits, and pose agreement.

use super::{At, Checker, Kind, Place, max_abs_diff, pose_error};
use crate::plan_json::{PlanJson, PoseArray, isometry};

impl Checker<'_> {
    /// The structural checks; false when the plan cannot be walked at all.
    pub(super) fn structure(&mut self, plan: &PlanJson) -> bool {
        let cfg = self.cfg;
        let names = self.robot.joint_names();
        if plan.joint_names != names {
            let what =
                format!("joint names {:?} are not the robot's chain {names:?}", plan.joint_names);
            self.violation(Place::Plan, None, Kind::Structure, what);
            return false;
        }
        let (dt, dr) = pose_error(&isometry(&plan.world_from_base), &self.scene.world_from_base);
        if dt > 1e-9 || dr > 1e-9 {
            let what =
                format!("world_from_base is {:.2} mm / {dr:.4} rad off the scene's", dt * 1e3);
            self.violation(Place::Plan, None, Kind::Structure, what);
        }
        if plan.segments.is_empty() {
            self.violation(Place::Plan, None, Kind::Structure, "no segments".into());
            return false;
        }
        let mut walkable = true;
        let dof = self.robot.dof();
        let bad_q = |q: &Vec<f64>| q.len() != dof || q.iter().any(|v| !v.is_finite());
        for (i, s) in plan.segments.iter().enumerate() {
            if s.joint_path.is_empty() || s.joint_path.len() != s.object_path.len() {
                let what = format!(
                    "{} configurations for {} object poses",
                    s.joint_path.len(),
                    s.object_path.len()
                );
                self.violation(Place::Segment(i), None, Kind::Structure, what);
                walkable = false;
            }
            if let Some(w) = s.joint_path.iter().position(bad_q) {
                let what = format!("configuration {w} is not {dof} finite values");
                self.violation(Place::Segment(i), None, Kind::Structure, what);
                walkable = false;
            }
            if !(s.grasp.width.is_finite() && s.grasp.opening.is_finite()) {
                self.violation(
                    Place::Segment(i),
                    None,
                    Kind::Structure,
                    "grasp width not finite".into(),
                );
                walkable = false;
            }
        }
        if plan.regrasps.len() + 1 != plan.segments.len() {
            let what = format!(
                "{} regrasps between {} segments",
                plan.regrasps.len(),
                plan.segments.len()
            );
            self.violation(Place::Plan, None, Kind::Structure, what);
            walkable = false;
        }
        for (k, r) in plan.regrasps.iter().enumerate() {
            if (r.before, r.after) != (k, k + 1) {
                let what =
                    format!("joins segments {} and {}, not {k} and {}", r.before, r.after, k + 1);
                self.violation(Place::Regrasp(k), None, Kind::Structure, what);
                walkable = false;
            }
            if r.transit.is_empty() {
                self.violation(Place::Transit(k), None, Kind::Structure, "empty transit".into());
                walkable = false;
            }
            if let Some(w) = r.transit.iter().position(bad_q) {
                let what = format!("configuration {w} is not {dof} finite values");
                self.violation(Place::Transit(k), None, Kind::Structure, what);
                walkable = false;
            }
        }
        if !walkable {
            return false;
        }
        let first = &plan.segments[0].object_path[0];
        let last = plan.segments.last().and_then(|s| s.object_path.last()).expect("checked");
        self.same_pose(Place::Plan, "the first object pose", first, "the start", &plan.start);
        self.same_pose(Place::Plan, "the last object pose", last, "the goal", &plan.goal);
        for (k, r) in plan.regrasps.iter().enumerate() {
            let (before, after) = (&plan.segments[k], &plan.segments[k + 1]);
            let end = before.object_path.last().expect("checked");
            self.same_pose(
                Place::Regrasp(k),
                "the segment before's last pose",
                end,
                "the regrasp pose",
                &r.pose,
            );
            let start = &after.object_path[0];
            self.same_pose(
                Place::Regrasp(k),
                "the segment after's first pose",
                start,
                "the regrasp pose",
                &r.pose,
            );
            let joins = [
                ("first", &r.transit[0], "last", before.joint_path.last().expect("checked")),
                ("last", r.transit.last().expect("checked"), "first", &after.joint_path[0]),
            ];
            for (which, q, other, q_segment) in joins {
                let d = max_abs_diff(q, q_segment);
                if d > cfg.join_tolerance {
                    let what = format!(
                        "its {which} configuration is {d:.2e} rad from the {other} of the segment {}",
                        if which == "first" { "before" } else { "after" }
                    );
                    self.violation(Place::Transit(k), None, Kind::Structure, what);
                }
            }
        }
        true
    }

    pub(super) fn same_pose(
        &mut self,
        place: Place,
        a_name: &str,
        a: &PoseArray,
        b_name: &str,
        b: &PoseArray,
    ) {
        let (dt, dr) = pose_error(&isometry(a), &isometry(b));
        if dt > self.cfg.endpoint_translation || dr > self.cfg.endpoint_rotation {
            let what = format!("{a_name} is {:.2} mm / {dr:.4} rad from {b_name}", dt * 1e3);
            self.violation(place, None, Kind::Structure, what);
        }
    }

    pub(super) fn limits(&mut self, place: Place, path: &[Vec<f64>]) {
        let limits = self.robot.joint_limits();
        for (w, q) in path.iter().enumerate() {
            for (v, l) in q.iter().zip(&limits) {
                let tol = self.cfg.limit_tolerance;
                if *v < l.lower - tol || *v > l.upper + tol {
                    let what = format!(
                        "{} = {v:.6} is outside its limits [{}, {}]",
                        l.name, l.lower, l.upper
                    );
                    self.violation(place, Some(At { waypoint: w, s: 0.0 }), Kind::JointLimit, what);
                }
            }
        }
    }
}
