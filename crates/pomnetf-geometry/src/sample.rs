//! Seeded pose samplers: uniform poses, valid poses, and NTFields-style start/goal pairs.
//!
//! Every sampler takes the caller's RNG, so a seed fixes the result.

use parry3d_f64::bounding_volume::Aabb;
use rand::Rng;
use serde::{Deserialize, Serialize};

use crate::check::{self, SettingError};
use crate::distance::distance;
use crate::math::{Real, UnitQuaternion, Vector3};
use crate::object::Object;
use crate::pose::Pose;
use crate::reach::Reachability;
use crate::scene::Scene;
use crate::speed::{SpeedSample, speed};

/// How start/goal pairs are drawn (after NTFields): a share of the starts lies in the band near
/// obstacles, the rest anywhere in the workspace; each goal lies at a random direction and
/// distance from its start, inside the workspace.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct PairSamplerConfig {
    /// Share of starts drawn from the band near obstacles, in [0, 1]. Default: 0.5.
    pub near_fraction: Real,
    /// Width of that band: starts with |clearance| at most this, meters. Default: 0.05.
    pub near_band: Real,
    /// Largest start-to-goal translation, meters. Default: 0.3.
    pub goal_max_translation: Real,
    /// Largest start-to-goal rotation angle, radians. Default: pi.
    pub goal_max_rotation: Real,
    /// Draws per sample before a rejection sampler gives up and takes a uniform pose.
    /// Default: 1000.
    pub max_attempts: usize,
    /// Every pose keeps the identity orientation (a translation-only problem). Default: false.
    #[serde(default)]
    pub translation_only: bool,
}

impl PairSamplerConfig {
    /// Checks every setting: `near_fraction` in [0, 1], the band and the goal's reach finite and
    /// at least 0, `max_attempts` at least 1.
    pub fn check(&self) -> Result<(), SettingError> {
        check::within("near_fraction", self.near_fraction, 0.0, 1.0)?;
        check::non_negative("near_band", self.near_band)?;
        check::non_negative("goal_max_translation", self.goal_max_translation)?;
        check::non_negative("goal_max_rotation", self.goal_max_rotation)?;
        check::at_least("max_attempts", self.max_attempts, 1)
    }
}

impl Default for PairSamplerConfig {
    fn default() -> PairSamplerConfig {
        PairSamplerConfig {
            near_fraction: 0.5,
            near_band: 0.05,
            goal_max_translation: 0.3,
            goal_max_rotation: std::f64::consts::PI,
            max_attempts: 1000,
            translation_only: false,
        }
    }
}

/// A rotation uniformly distributed over SO(3) (Shoemake's method).
pub fn uniform_rotation<R: Rng + ?Sized>(rng: &mut R) -> UnitQuaternion<Real> {
    let (u1, u2, u3): (Real, Real, Real) = (rng.random(), rng.random(), rng.random());
    let tau = std::f64::consts::TAU;
    let (a, b) = ((1.0 - u1).sqrt(), u1.sqrt());
    let q = nalgebra::Quaternion::new(
        b * (tau * u3).cos(),
        a * (tau * u2).sin(),
        a * (tau * u2).cos(),
        b * (tau * u3).sin(),
    );
    UnitQuaternion::from_quaternion(q)
}

/// A unit vector uniformly distributed over the sphere.
pub fn uniform_direction(rng: &mut impl Rng) -> Vector3<Real> {
    let z: Real = rng.random_range(-1.0..=1.0);
    let phi: Real = rng.random_range(0.0..std::f64::consts::TAU);
    let r = (1.0 - z * z).max(0.0).sqrt();
    Vector3::new(r * phi.cos(), r * phi.sin(), z)
}

/// A pose with its position uniform in `bounds` and its rotation uniform over SO(3).
pub fn uniform_pose(bounds: &Aabb, rng: &mut impl Rng) -> Pose {
    let p = Vector3::from_fn(|i, _| rng.random_range(bounds.mins[i]..=bounds.maxs[i]));
    Pose::from_parts(p, &uniform_rotation(rng).to_rotation_matrix())
}

/// A valid pose (in the workspace, collision-free, reachable) by rejection, with its speed
/// sample; `None` after `max_attempts` draws.
pub fn valid_pose(
    scene: &Scene,
    object: &Object,
    reach: &(impl Reachability + ?Sized),
    max_attempts: usize,
    rng: &mut impl Rng,
) -> Option<(Pose, SpeedSample)> {
    for _ in 0..max_attempts {
        let pose = uniform_pose(&scene.workspace, rng);
        let s = speed(scene, object, reach, &pose);
        if s.is_valid() {
            return Some((pose, s));
        }
    }
    None
}

/// One start/goal pair per the sampler's rules (the poses may be invalid: the field learns the
/// low speed inside obstacles from them).
pub fn sample_pair(
    scene: &Scene,
    object: &Object,
    cfg: &PairSamplerConfig,
    rng: &mut impl Rng,
) -> (Pose, Pose) {
    let start = if rng.random::<Real>() < cfg.near_fraction {
        near_obstacle_pose(scene, object, cfg, rng)
    } else {
        sampler_pose(scene, cfg, rng)
    };
    let goal = goal_near(scene, &start, cfg, rng);
    (start, goal)
}

/// A uniform pose, or a uniform position with the identity orientation when translation-only.
fn sampler_pose(scene: &Scene, cfg: &PairSamplerConfig, rng: &mut impl Rng) -> Pose {
    if cfg.translation_only {
        let b = &scene.workspace;
        let p = Vector3::from_fn(|i, _| rng.random_range(b.mins[i]..=b.maxs[i]));
        Pose::new(p.x, p.y, p.z, 0.0, 0.0, 0.0)
    } else {
        uniform_pose(&scene.workspace, rng)
    }
}

fn near_obstacle_pose(
    scene: &Scene,
    object: &Object,
    cfg: &PairSamplerConfig,
    rng: &mut impl Rng,
) -> Pose {
    let mut pose = sampler_pose(scene, cfg, rng);
    for _ in 0..cfg.max_attempts {
        if distance(scene, object, &pose).abs() <= cfg.near_band {
            return pose;
        }
        pose = sampler_pose(scene, cfg, rng);
    }
    pose
}

fn goal_near(scene: &Scene, start: &Pose, cfg: &PairSamplerConfig, rng: &mut impl Rng) -> Pose {
    let start_rotation = start.rotation();
    for _ in 0..cfg.max_attempts {
        let translation =
            uniform_direction(rng) * (rng.random::<Real>() * cfg.goal_max_translation);
        let position = start.position() + translation;
        if !scene.workspace.contains_local_point(&position.into()) {
            continue;
        }
        if cfg.translation_only {
            return Pose::new(position.x, position.y, position.z, 0.0, 0.0, 0.0);
        }
        let axis = nalgebra::Unit::new_normalize(uniform_direction(rng));
        let angle = rng.random::<Real>() * cfg.goal_max_rotation;
        let rotation = UnitQuaternion::from_axis_angle(&axis, angle) * start_rotation;
        return Pose::from_parts(position, &rotation.to_rotation_matrix());
    }
    sampler_pose(scene, cfg, rng)
}

#[cfg(test)]
mod tests;
