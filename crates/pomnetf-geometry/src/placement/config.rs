//! The settings of stable rests.

use std::f64::consts::PI;

use serde::Deserialize;

use crate::check::{self, Rule, SettingError};
use crate::math::Real;

/// Settings of stable rests; every default documented with its unit.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct RestConfig {
    /// The center of mass's projection lies at least this far inside the contact polygon, meters,
    /// or `h * tan(min_tip_angle)` where that is less (see the module docs). Default: 0.005.
    pub min_com_margin: Real,
    /// The angle a resting object must tilt by before it tips over, radians: bounds the margin
    /// a low face needs (`h * tan(min_tip_angle)`, `h` the center of mass's height above the face).
    /// Default: 0.1.
    pub min_tip_angle: Real,
    /// A placement puts the face this far above the support surface, meters, so a resting
    /// object's clearance to its support is `gap` (positive, not penetrating). Default: 0.001.
    pub gap: Real,
    /// [`Rests::rest_of`](super::Rests::rest_of) accepts the object's lowest point between 0 and this above the
    /// support's plane, meters; at least `gap`. Default: 0.003.
    pub height_tolerance: Real,
    /// Largest angle between a face's outward normal and the support's downward normal that
    /// [`Rests::rest_of`](super::Rests::rest_of) accepts, radians. Default: 0.02.
    pub tilt_tolerance: Real,
    /// Hull facets whose normals differ by less than this are merged into one face, radians.
    /// Default: 0.01.
    pub coplanar_angle: Real,
    /// The contact set of a face down is the points of the object's geometry within this of
    /// the face's plane, meters (see the module docs). Default: 0.0005.
    pub contact_band: Real,
    /// Largest angle between a face's plane and the plane fitted through its contact set,
    /// radians. Default: 0.01.
    pub contact_tilt_tolerance: Real,
    /// How far inside its contact polygon the center of mass must project, meters (on a flat
    /// face, by the face's own margin where that is more; on a point or line contact of round
    /// parts, within `contact_band` of it). Default: 0.0015.
    pub curved_com_margin: Real,
    /// The center of mass's projection lies at least this far inside the support's rectangle,
    /// meters. Default: 0.005.
    pub edge_margin: Real,
    /// Deepest overlap with the support's own obstacle that [`Rests::rest_of`](super::Rests::rest_of) still counts as
    /// touching, meters. Default: 1e-6.
    pub penetration_tolerance: Real,
    /// Segments per full turn of the tessellation of curved parts (cylinders, balls, capsules)
    /// in the hull; at least 8. Default: 32 (a multiple of 4, so a cylinder's points include its
    /// local +-x and +-y generators).
    pub curve_segments: usize,
    /// Draws per wanted rest before [`Rests::sample`](super::Rests::sample) gives up. Default: 200.
    pub sample_attempts: usize,
}

impl Default for RestConfig {
    fn default() -> RestConfig {
        RestConfig {
            min_com_margin: 0.005,
            min_tip_angle: 0.1,
            gap: 0.001,
            height_tolerance: 0.003,
            tilt_tolerance: 0.02,
            coplanar_angle: 0.01,
            contact_band: 0.0005,
            contact_tilt_tolerance: 0.01,
            curved_com_margin: 0.0015,
            edge_margin: 0.005,
            penetration_tolerance: 1e-6,
            curve_segments: 32,
            sample_attempts: 200,
        }
    }
}

impl RestConfig {
    /// Checks every setting: margins, angles and tolerances finite and at least 0, angles below
    /// pi / 2, `gap` positive, `height_tolerance` at least `gap`, `curve_segments` at least 8.
    /// [`Rests::new`](super::Rests::new) refuses a config that fails it.
    pub fn check(&self) -> Result<(), SettingError> {
        let non_negative = [
            ("min_com_margin", self.min_com_margin),
            ("min_tip_angle", self.min_tip_angle),
            ("tilt_tolerance", self.tilt_tolerance),
            ("coplanar_angle", self.coplanar_angle),
            ("contact_band", self.contact_band),
            ("contact_tilt_tolerance", self.contact_tilt_tolerance),
            ("curved_com_margin", self.curved_com_margin),
            ("edge_margin", self.edge_margin),
            ("penetration_tolerance", self.penetration_tolerance),
        ];
        for (field, value) in non_negative {
            check::non_negative(field, value)?;
        }
        check::positive("gap", self.gap)?;
        check::finite("height_tolerance", self.height_tolerance)?;
        check::at_least("height_tolerance", self.height_tolerance, self.gap)?;
        for (field, value) in
            [("min_tip_angle", self.min_tip_angle), ("coplanar_angle", self.coplanar_angle)]
        {
            if value >= PI / 2.0 {
                return Err(SettingError::new(field, value, Rule::Other("must be below pi / 2")));
            }
        }
        check::at_least("curve_segments", self.curve_segments, 8)
    }
}
