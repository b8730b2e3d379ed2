//! What every case of a scene is planned with, as the table holds it: the one per-case setup
//! of [`crate::reproduce`] and [`crate::replay`], so that a replay cannot drift from the table.

use anyhow::bail;
use pomnetf_geometry::placement::{RestConfig, Rests};
use pomnetf_geometry::{Object, Scene};
use pomnetf_kinematics::Robot;
use pomnetf_kinematics::grasp::Grasp;
use pomnetf_kinematics::reach::ReachMap;
use pomnetf_plan::{Limits, Problem};

use crate::cases::Query;
use crate::profile::Profile;

/// What every case of a scene is planned with, as the table holds it.
#[derive(Debug, Clone, Copy)]
pub struct CaseSetup<'a> {
    /// The scene.
    pub scene: &'a Scene,
    /// The robot (the Panda).
    pub robot: &'a Robot,
    /// The scene's reachability map.
    pub reach: &'a ReachMap,
    /// The objects of the cases file, in its order (seen, then unseen).
    pub objects: &'a [&'a Object],
    /// Their grasps, best first ([`crate::run_dir::table_grasps`]).
    pub grasps: &'a [Vec<Grasp>],
    /// Their stable rests ([`object_rests`]).
    pub rests: &'a [Option<Rests>],
    /// The profile (its planning limits).
    pub profile: &'a Profile,
}

/// The problem of one case as the table plans it: the case's object with its grasps, start
/// and goal, the scene's reachability map, the profile's limits and the object's stable rests
/// when it has them. An error when the case names no object of `setup`.
pub fn case_problem<'a>(setup: &CaseSetup<'a>, query: &Query) -> anyhow::Result<Problem<'a>> {
    let k = query.object;
    let (Some(object), Some(grasps), Some(rests)) =
        (setup.objects.get(k), setup.grasps.get(k), setup.rests.get(k))
    else {
        bail!("object {k}: the case names none of the {} objects", setup.objects.len());
    };
    let limits = Limits { time_s: setup.profile.planning.time_limit_s };
    let mut problem =
        Problem::new(setup.scene, object, setup.robot, grasps, query.start, query.goal)?
            .with_reachability(setup.reach)
            .with_limits(limits)?;
    if let Some(r) = rests {
        problem = problem.with_rests(r);
    }
    Ok(problem)
}

/// The stable rests of each object (`None` for an object without any: its problems have no
/// rests, and its planners compute none).
pub fn object_rests(objects: &[&Object]) -> Vec<Option<Rests>> {
    objects.iter().map(|o| Rests::new(o, &RestConfig::default()).ok()).collect()
}
