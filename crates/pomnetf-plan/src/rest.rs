//! Stable rests in planning: where the object is let go of, and how a path leaves and reaches
//! a rest.
//!
//! - [`lift_off`]: the pose a small height above a stable rest, along its support's normal.
//! - [`lifted_ends`] and [`splice`]: the same for a planner's top-level path.
//! - [`via_lifts`]: an object path from `a` to `b` through the lifted poses of the ends that are
//!   rests: the straight lift off `a`'s support, the path between the lifted poses from a path
//!   function, the straight lowering onto `b`'s support.
//!
//! At a rest the object sits [`RestConfig::gap`] above its support, so its clearance, and with
//! it S* (Eq. 11), is at the speed's floor for every resting pose: a time field has no contrast
//! there to follow. The object path therefore leaves a rest by a straight lift along the
//! support's normal and reaches one by a straight lowering, and the path function (the flow of
//! Eq. 13, RRT-Connect's tree) joins the lifted poses, where the object is clear of its support.
//! A lifted pose outside the workspace or in collision is tried at half the height, then the
//! rest itself is the path function's end.

use std::ops::Deref;

use pomnetf_geometry::distance::signed_distance;
use pomnetf_geometry::math::Vector3;
use pomnetf_geometry::placement::{RestConfig, Rests};
use pomnetf_geometry::{Pose, Real};

use crate::problem::Problem;

/// A problem's rests: its own, or computed for the object with the default settings.
pub(crate) enum ProblemRests<'a> {
    Borrowed(&'a Rests),
    Owned(Box<Rests>),
}

impl Deref for ProblemRests<'_> {
    type Target = Rests;

    fn deref(&self) -> &Rests {
        match self {
            ProblemRests::Borrowed(r) => r,
            ProblemRests::Owned(r) => r,
        }
    }
}

/// The problem's rests ([`Problem::with_rests`]), or the object's with `RestConfig::default()`;
/// `None` when the object has none.
pub(crate) fn problem_rests<'a>(problem: &Problem<'a>) -> Option<ProblemRests<'a>> {
    match problem.rests() {
        Some(r) => Some(ProblemRests::Borrowed(r)),
        None => Rests::new(problem.object(), &RestConfig::default())
            .ok()
            .map(|r| ProblemRests::Owned(Box::new(r))),
    }
}

/// `Ok` when `pose` is a stable rest of the problem's object in its scene, else why not.
pub(crate) fn check_rest(
    problem: &Problem<'_>,
    rests: Option<&Rests>,
    pose: &Pose,
) -> Result<(), String> {
    let Some(rests) = rests else {
        return Err(format!("object `{}` has no stable rest", problem.object().name));
    };
    rests.rest_of(problem.scene(), problem.object(), pose).map(|_| ()).map_err(|e| e.to_string())
}

/// The pose `height` meters above the stable rest `pose` along its support's normal (the same
/// orientation), where an object path leaves or reaches that rest; at half the height when
/// that one is outside the workspace or in collision. `None` when `pose` is not a rest, or
/// neither lifted pose is free.
pub fn lift_off(problem: &Problem<'_>, rests: &Rests, pose: &Pose, height: Real) -> Option<Pose> {
    if height <= 0.0 {
        return None;
    }
    let (scene, object) = (problem.scene(), problem.object());
    let placement = rests.rest_of(scene, object, pose).ok()?;
    let normal = scene.supports[placement.support].world_from_support.rotation * Vector3::z();
    [height, height / 2.0].into_iter().find_map(|h| {
        let lifted = Pose {
            x: pose.x + normal.x * h,
            y: pose.y + normal.y * h,
            z: pose.z + normal.z * h,
            ..*pose
        };
        let free = scene.in_workspace(&lifted)
            && signed_distance(scene, object, &lifted.to_isometry()) > 0.0;
        free.then_some(lifted)
    })
}

/// The object path from `a` to `b` (see the module doc): `inner` joins the lifted poses of the
/// ends that are rests ([`lift_off`]), the ends that are not are its ends themselves; the
/// straight lift and lowering are added around its path. `None` when `inner` gives none.
pub fn via_lifts(
    problem: &Problem<'_>,
    rests: Option<&Rests>,
    height: Real,
    a: &Pose,
    b: &Pose,
    inner: &mut dyn FnMut(&Pose, &Pose) -> Option<Vec<Pose>>,
) -> Option<Vec<Pose>> {
    let lifted = |p: &Pose| rests.and_then(|r| lift_off(problem, r, p, height));
    let (la, lb) = (lifted(a), lifted(b));
    let mid = inner(la.as_ref().unwrap_or(a), lb.as_ref().unwrap_or(b))?;
    Some(splice(a, la.is_some(), mid, b, lb.is_some()))
}

/// The problem's start and goal lifted off their rests by `height` ([`lift_off`]), each `None`
/// where that end is not a rest (or cannot be lifted): the ends a planner's own path function
/// joins, before [`splice`] adds the lift and the lowering.
pub fn lifted_ends(problem: &Problem<'_>, height: Real) -> [Option<Pose>; 2] {
    let rests = problem_rests(problem);
    let lifted = |p: &Pose| rests.as_deref().and_then(|r| lift_off(problem, r, p, height));
    [lifted(problem.start()), lifted(problem.goal())]
}

/// `mid` with `a` before it when `lift_a` and `b` after it when `lower_b`: a path between
/// lifted poses completed down to the rests.
pub fn splice(a: &Pose, lift_a: bool, mid: Vec<Pose>, b: &Pose, lower_b: bool) -> Vec<Pose> {
    let mut res = Vec::with_capacity(mid.len() + 2);
    if lift_a {
        res.push(*a);
    }
    res.extend(mid);
    if lower_b {
        res.push(*b);
    }
    res
}

#[cfg(test)]
mod tests;
