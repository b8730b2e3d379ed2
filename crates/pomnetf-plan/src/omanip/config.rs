//! The settings of OManip.

use pomnetf_geometry::Real;
use pomnetf_kinematics::{IkConfig, PathCheckConfig};
use serde::Deserialize;

use crate::transit::TransitConfig;
use crate::validate::ValidationConfig;
use pomnetf_geometry::check::{self, SettingError};

/// Settings of [`omanip`]; every default is documented.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct OManipConfig {
    /// Recursion levels of decouple (0: no decouple, one grasp must carry the object all the
    /// way). Default: 4 (at most 15 grasp changes; the iterative deepening finds the plans with
    /// the fewest levels first).
    pub max_depth: usize,
    /// Intermediate poses tried per decouple, in the order of [`decouple_candidates`]: 1 is
    /// Alg. 1's single in-place rotation at the start; more add the other in-place rotations at
    /// the start and then at the goal, tried when the earlier ones give no motion; 0: none
    /// (decouple sets the object down only where the other settings say). Default: 4.
    pub decouple_candidates: usize,
    /// Whether decouple first sets the object down near the path itself: on the stable rest
    /// nearest to the waypoint where the grasp that carried the object farthest along the path
    /// stopped, backed off by [`OManipConfig::split_backoff`] waypoints; both halves are
    /// replanned to and from that rest. Tried before the in-place rotations, and only when that
    /// grasp carried the object past the path's first waypoint and stopped before its last.
    /// Default: true.
    pub split_on_path: bool,
    /// Waypoints a path split backs off from where the farthest grasp stopped, so that the
    /// regrasp pose is not at the edge of that grasp's reach. Default: 3.
    pub split_backoff: usize,
    /// Further set-downs near the path, after [`OManipConfig::split_on_path`]'s and before the
    /// in-place rotations: on the rests nearest to the waypoints of the path's middle three
    /// fifths where the object is farthest from the obstacles (the arm has the most room to let
    /// go and take it again), at least a fifth of the path apart, each half solved
    /// recursively. 0: none. Default: 3.
    pub clearance_splits: usize,
    /// Set-downs chosen by the grasps, tried at each decouple after the others (an extension
    /// where the paper is silent, see the module doc): of the stable rests over the sub-problem's ends,
    /// its midpoint and its waypoints of most clearance (each of the first
    /// [`OManipConfig::regrasp_faces`] resting faces at [`OManipConfig::regrasp_yaws`] yaws),
    /// the ones where some grasp that holds the object at the start and some grasp that holds
    /// it at the goal also hold it (the hand clear of the obstacles, an IK solution with the
    /// arm collision-free), up to this many, those with the most such grasps first. 0: none.
    /// Default: 6.
    pub regrasp_rests: usize,
    /// Resting faces (largest first) of the rests [`OManipConfig::regrasp_rests`] screens.
    /// Default: 6.
    pub regrasp_faces: usize,
    /// Yaws (evenly spaced about the support's normal) of the rests
    /// [`OManipConfig::regrasp_rests`] screens on each face. Default: 4.
    pub regrasp_yaws: usize,
    /// Whether a sub-problem of decouple (one that starts or ends at a regrasp rest) on
    /// whose object path no grasp gives a motion is tried as a carry in joint space, an
    /// extension where the paper is silent (see the module doc): for each grasp that holds
    /// the object at both of its ends ([`OManipConfig::regrasp_rests`]' screen), the straight
    /// lift off the start's rest, a straight line in joint space to the configuration above the
    /// goal's rest, the straight lowering onto it, the object where the hand takes it. Default:
    /// true.
    pub joint_carry: bool,
    /// Grasps tried per sub-problem by [`OManipConfig::joint_carry`], in score order (the held
    /// one first). Default: 8.
    pub carry_grasps: usize,
    /// The farthest apart the ends of a sub-problem may be for [`OManipConfig::joint_carry`],
    /// m: a carry turns the object over near where it rests (a regrasp's own move); every
    /// longer way the object travels is the path function's. Default: 0.1.
    pub carry_max_translation: Real,
    /// Largest change of any joint between the waypoints of a carry's line in joint space, rad
    /// or m (the object's waypoints follow from them). Default: 0.05.
    pub carry_step: Real,
    /// Work bound of [`OManipConfig::regrasp_rests`]: grasp screens over the call
    /// ([`OManipStats::rest_screens`]); once spent, decouple goes on with the other set-downs
    /// only. Default: 20 000 (about a second on a 2-core laptop).
    pub max_rest_screens: usize,
    /// How far the object is lifted off a stable rest (and lowered onto one) along the
    /// support's normal before the path function takes over, m (see [`crate::rest`]); 0 lets
    /// the path function start at the rest itself. Default: 0.06 (of 0, 0.03, 0.06 and 0.09,
    /// the most cases solved on the quick profile: docs/field-tuning.md).
    pub lift_height: Real,
    /// Largest translation between IK waypoints along the object path, m. Default: 0.01.
    pub waypoint_translation: Real,
    /// Largest rotation between IK waypoints, rad. Default: 0.05 (about 3 degrees).
    pub waypoint_rotation: Real,
    /// Continuity bound of the trajectory IK: the largest change of any joint between
    /// consecutive waypoints, rad or m. Default: 0.3 (below the validator's 0.5).
    pub max_joint_step: Real,
    /// Largest change of any joint between the waypoints of a regrasp transit, rad or m.
    /// Default: 0.25.
    pub transit_step: Real,
    /// The search for a regrasp transit when the straight one collides (see
    /// [`crate::transit`]). Default: `TransitConfig::default()`.
    pub transit: TransitConfig,
    /// IK solutions tried for the first waypoint of a grasp when the previous ones collide.
    /// Default: 4.
    pub first_waypoint_attempts: usize,
    /// Random restarts of the quick first screen of each grasp at the path's last waypoint
    /// (see the module doc); the grasps it refuses are tried again with `ik.restarts` when no
    /// grasp passed. Default: 0 (one descent from the held configuration or home).
    pub screen_restarts: usize,
    /// The IK solver. Default: `IkConfig::default()` with 10 restarts (1 mm, 0.01 rad).
    pub ik: IkConfig,
    /// The joint path check of each grasp's motion. Default: `PathCheckConfig::default()`.
    pub path_check: PathCheckConfig,
    /// The object check each (sub-)path must pass before grasps are tried on it: a path that
    /// fails it would fail the plan's validation whatever the grasp. Default:
    /// `ValidationConfig::default()` (the validator's).
    pub object_check: ValidationConfig,
    /// Work budget: grasps tried along object paths over the call (each [`OManipStats::grasps_tried`],
    /// most refused at the ends without IK); past it the call fails with
    /// [`FailureReason::WorkBudget`]. Default: 250 000 (the quick profile's solved plans under
    /// its former 5 s wall clock took at most 200 124).
    pub max_grasp_tries: usize,
    /// Work budget: IK waypoints solved over the call ([`OManipStats::waypoints`], the bulk of
    /// OManip's work). Default: 250 000 (solved plans of the quick profile under its former 5 s
    /// wall clock: at most 287 886, all but one below 140 000; on a 2-core laptop about 60 000
    /// a second).
    pub max_ik_waypoints: usize,
    /// Work budget: object paths asked of the path function over the call (decouple's
    /// halves, [`OManipStats::replans`]). Default: 1 500 (solved plans of the quick profile: at
    /// most 1 159).
    pub max_replans: usize,
}

impl Default for OManipConfig {
    fn default() -> OManipConfig {
        OManipConfig {
            max_depth: 4,
            decouple_candidates: 4,
            split_on_path: true,
            split_backoff: 3,
            clearance_splits: 3,
            regrasp_rests: 6,
            regrasp_faces: 6,
            regrasp_yaws: 4,
            max_rest_screens: 30_000,
            joint_carry: true,
            carry_grasps: 8,
            carry_max_translation: 0.1,
            carry_step: 0.05,
            lift_height: 0.06,
            waypoint_translation: 0.01,
            waypoint_rotation: 0.05,
            max_joint_step: 0.3,
            transit_step: 0.25,
            transit: TransitConfig::default(),
            first_waypoint_attempts: 4,
            screen_restarts: 0,
            ik: IkConfig { restarts: 10, ..IkConfig::default() },
            path_check: PathCheckConfig::default(),
            object_check: ValidationConfig::default(),
            max_grasp_tries: 250_000,
            max_ik_waypoints: 250_000,
            max_replans: 1_500,
        }
    }
}

impl OManipConfig {
    /// Refuses settings with which OManip cannot work (paths relative to this config).
    pub fn check(&self) -> Result<(), SettingError> {
        for (field, value) in [
            ("waypoint_translation", self.waypoint_translation),
            ("waypoint_rotation", self.waypoint_rotation),
            ("max_joint_step", self.max_joint_step),
            ("transit_step", self.transit_step),
            ("carry_step", self.carry_step),
        ] {
            check::positive(field, value)?;
        }
        self.transit.check().map_err(|e| e.within("transit"))?;
        self.path_check.check().map_err(|e| e.within("path_check"))?;
        self.ik.check().map_err(|e| e.within("ik"))?;
        self.object_check.check().map_err(|e| e.within("object_check"))?;
        check::non_negative("carry_max_translation", self.carry_max_translation)?;
        check::non_negative("lift_height", self.lift_height)?;
        for (field, value) in [
            ("first_waypoint_attempts", self.first_waypoint_attempts),
            ("max_grasp_tries", self.max_grasp_tries),
            ("max_ik_waypoints", self.max_ik_waypoints),
            ("max_replans", self.max_replans),
        ] {
            check::at_least(field, value, 1)?;
        }
        Ok(())
    }
}
