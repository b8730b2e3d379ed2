//! The rule: which faces of the hull an object rests on ([`Rests::new`]; see the module docs
//! of [`crate::placement`]).

use super::contact::contact_set;
use super::hull::{merged_faces, push_hull_points, round_radius};
use super::{FaceFrame, RestConfig, RestingFace, Rests};
use crate::error::{Error, NoRestKind, Result};
use crate::math::Real;
use crate::object::Object;

impl Rests {
    /// The resting faces of `object` (see the module docs for the rule).
    ///
    /// Errors: a setting of `cfg` out of range, or an object whose hull cannot be computed or
    /// over none of whose faces its center of mass lies (a degenerate object; no solid object
    /// gets there).
    pub fn new(object: &Object, cfg: &RestConfig) -> Result<Rests> {
        cfg.check().map_err(|e| e.within("RestConfig"))?;
        let no_rest = |kind: NoRestKind| Error::NoRest { object: object.name.clone(), kind };
        let parts = object.parts().to_vec();
        let com = object.center_of_mass();
        let mut points = Vec::new();
        for (iso, shape) in &parts {
            push_hull_points(iso, shape.as_ref(), cfg.curve_segments, &mut points);
        }
        if points.iter().any(|p| !p.coords.iter().all(|c| c.is_finite()))
            || !com.coords.iter().all(|c| c.is_finite())
        {
            return Err(no_rest(NoRestKind::NotFinite));
        }
        let (vertices, triangles) = parry3d_f64::transformation::try_convex_hull(&points)
            .map_err(|_| no_rest(NoRestKind::NoHull))?;
        let scale = vertices.iter().map(|v| (v - com).norm()).fold(0.0, Real::max);
        if triangles.is_empty() || scale <= 0.0 {
            return Err(no_rest(NoRestKind::NoHull));
        }
        let candidates = merged_faces(&parts, &vertices, &triangles, &com, scale, cfg);
        let required = |face: &RestingFace| {
            cfg.min_com_margin.min(face.com_height.max(0.0) * cfg.min_tip_angle.tan())
        };
        // What touches the support with the face down: flat enough, and on a curved face (where
        // the facet only approximates where the surface touches) the center of mass over it.
        let settled = |face: &RestingFace, frame: &FaceFrame| {
            let contact = contact_set(&parts, face, frame, &com, cfg);
            // A flat face's merged facets may rise off its plane beyond the band (a large face
            // of a finely meshed body): its margin is the contact polygon's too.
            let margin = if face.flat {
                required(face).max(cfg.curved_com_margin)
            } else {
                cfg.curved_com_margin
            };
            contact.tilt <= cfg.contact_tilt_tolerance && contact.holds(margin, cfg.contact_band)
        };
        let mut chosen: Vec<(RestingFace, FaceFrame)> = candidates
            .iter()
            .filter(|(f, frame)| f.flat && f.com_margin >= required(f) && settled(f, frame))
            .map(|(f, frame)| {
                (RestingFace { required_margin: required(f), ..f.clone() }, frame.clone())
            })
            .collect();
        if chosen.is_empty() {
            // Round rests: the curved facets under the center of mass, else any such facet.
            for want_flat in [false, true] {
                chosen = candidates
                    .iter()
                    .filter(|(f, frame)| {
                        f.flat == want_flat && f.com_margin > 0.0 && settled(f, frame)
                    })
                    .map(|(f, frame)| {
                        (RestingFace { required_margin: 0.0, ..f.clone() }, frame.clone())
                    })
                    .collect();
                if !chosen.is_empty() {
                    break;
                }
            }
        }
        if chosen.is_empty() {
            return Err(no_rest(NoRestKind::NoFaceUnder));
        }
        chosen.sort_by(|(a, _), (b, _)| {
            b.area
                .total_cmp(&a.area)
                .then(a.normal.z.total_cmp(&b.normal.z))
                .then(a.normal.y.total_cmp(&b.normal.y))
                .then(a.normal.x.total_cmp(&b.normal.x))
        });
        let (faces, frames) = chosen.into_iter().unzip();
        let round = round_radius(&parts, &com, scale);
        Ok(Rests {
            object: object.name.clone(),
            config: cfg.clone(),
            com,
            faces,
            frames,
            parts,
            radius: scale,
            round,
        })
    }
}
