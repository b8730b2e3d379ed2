//! The oracle's settings.

use pomnetf_geometry::check::{self, SettingError};
use serde::{Deserialize, Serialize};

/// Settings of the oracle; every default is documented.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct OracleConfig {
    /// Largest change of any joint between interpolated samples, rad (m for a prismatic
    /// joint). Default: 0.005.
    pub max_joint_step: f64,
    /// Largest finger-width change between samples of the hand opening or closing, m.
    /// Default: 0.001.
    pub max_finger_step: f64,
    /// Penetration allowed where contact is expected (the hand on the object it holds or lets
    /// go, the resting object on its support), m. Default: 0.001.
    pub contact_tolerance: f64,
    /// Penetration below which two shapes only touch, m. Default: 1e-6.
    pub touch_tolerance: f64,
    /// Largest distance between the object where the hand holds it and the segment's object
    /// pose at a waypoint, m. Default: 0.002.
    pub hand_translation: f64,
    /// Largest rotation between the same, rad. Default: 0.02.
    pub hand_rotation: f64,
    /// Largest distance between the plan's ends, the segments' ends and the regrasp poses
    /// that must agree, m. Default: 0.001.
    pub endpoint_translation: f64,
    /// Largest rotation between the same, rad. Default: 0.01.
    pub endpoint_rotation: f64,
    /// Largest joint difference where a transit joins its segments, rad. Default: 1e-6.
    pub join_tolerance: f64,
    /// How far a waypoint may pass a joint limit (rounding), rad. Default: 1e-9.
    pub limit_tolerance: f64,
    /// Check the rest rule at every regrasp. Default: true.
    pub rest_rule: bool,
    /// Highest the object's lowest point may be above its support, m. Default: 0.003.
    pub rest_height_tolerance: f64,
    /// The contact set is the points of the object within this of its lowest point, m: what
    /// touches the support once the object has settled onto it. Default: 0.0005.
    pub rest_contact_band: f64,
    /// Largest angle between the support's plane and a plane fitted through the contact set,
    /// rad. Default: 0.02.
    pub rest_tilt_tolerance: f64,
    /// How far inside the contact polygon the center of mass must project (for a point or
    /// line contact of round parts: at most how far from it), m. Default: 0.001.
    pub rest_com_margin: f64,
}

impl Default for OracleConfig {
    fn default() -> OracleConfig {
        OracleConfig {
            max_joint_step: 0.005,
            max_finger_step: 0.001,
            contact_tolerance: 1e-3,
            touch_tolerance: 1e-6,
            hand_translation: 2e-3,
            hand_rotation: 0.02,
            endpoint_translation: 1e-3,
            endpoint_rotation: 0.01,
            join_tolerance: 1e-6,
            limit_tolerance: 1e-9,
            rest_rule: true,
            rest_height_tolerance: 3e-3,
            rest_contact_band: 5e-4,
            rest_tilt_tolerance: 0.02,
            rest_com_margin: 1e-3,
        }
    }
}

impl OracleConfig {
    /// The defaults without the rest rule (every other regrasp check stays).
    pub fn without_rest_rule() -> OracleConfig {
        OracleConfig { rest_rule: false, ..OracleConfig::default() }
    }

    /// Checks every setting: the interpolation steps positive, every tolerance finite and at
    /// least 0. The path of a refused setting is its field's name; callers prefix theirs.
    pub fn check(&self) -> Result<(), SettingError> {
        check::positive("max_joint_step", self.max_joint_step)?;
        check::positive("max_finger_step", self.max_finger_step)?;
        let tolerances = [
            ("contact_tolerance", self.contact_tolerance),
            ("touch_tolerance", self.touch_tolerance),
            ("hand_translation", self.hand_translation),
            ("hand_rotation", self.hand_rotation),
            ("endpoint_translation", self.endpoint_translation),
            ("endpoint_rotation", self.endpoint_rotation),
            ("join_tolerance", self.join_tolerance),
            ("limit_tolerance", self.limit_tolerance),
            ("rest_height_tolerance", self.rest_height_tolerance),
            ("rest_contact_band", self.rest_contact_band),
            ("rest_tilt_tolerance", self.rest_tilt_tolerance),
            ("rest_com_margin", self.rest_com_margin),
        ];
        tolerances.iter().try_for_each(|(field, value)| check::non_negative(field, *value))
    }
}
