//! Seeded random rests: a support by area (or a given one), a face (or a uniform orientation
//! for a round object), a position in the rectangle and a yaw, kept when accepted.

use std::f64::consts::PI;

use rand::Rng;

use super::{Placement, Rests};
use crate::math::Real;
use crate::object::Object;
use crate::scene::Scene;

impl Rests {
    /// Up to `n` seeded random stable rests in `scene`, each collision-free (positive clearance:
    /// it rests at `gap`), with its origin in the workspace and accepted by [`Rests::rest_of`].
    /// Each draw takes a support (by area), a face (uniformly; a uniform orientation for a round
    /// object), a position uniform in the rectangle and a uniform yaw; at most
    /// `n * sample_attempts` draws.
    pub fn sample<R: Rng + ?Sized>(
        &self,
        scene: &Scene,
        object: &Object,
        n: usize,
        rng: &mut R,
    ) -> Vec<Placement> {
        self.sample_where(scene, object, n, rng, &mut |_| true)
    }

    /// [`Rests::sample`] keeping only the rests for which `keep` is true (a support, a region).
    pub fn sample_where<R: Rng + ?Sized>(
        &self,
        scene: &Scene,
        object: &Object,
        n: usize,
        rng: &mut R,
        keep: &mut dyn FnMut(&Placement) -> bool,
    ) -> Vec<Placement> {
        let areas: Vec<Real> = scene.supports.iter().map(|s| s.size[0] * s.size[1]).collect();
        let total: Real = areas.iter().sum();
        if areas.is_empty() || total.is_nan() || total <= 0.0 {
            return Vec::new();
        }
        let mut pick = |rng: &mut R| {
            let mut r = rng.random::<Real>() * total;
            for (i, a) in areas.iter().enumerate() {
                if r < *a {
                    return i;
                }
                r -= a;
            }
            areas.len() - 1
        };
        self.draw(scene, object, n, rng, &mut pick, keep)
    }

    /// [`Rests::sample_where`] on one support: every draw on `support` (index into the
    /// scene's supports), at most `n * sample_attempts` draws. Empty when there is no such
    /// support.
    pub fn sample_on<R: Rng + ?Sized>(
        &self,
        scene: &Scene,
        object: &Object,
        support: usize,
        n: usize,
        rng: &mut R,
        keep: &mut dyn FnMut(&Placement) -> bool,
    ) -> Vec<Placement> {
        if support >= scene.supports.len() {
            return Vec::new();
        }
        // A rest on another support (one the object overhangs onto) is not on this one.
        let keep = &mut |p: &Placement| p.support == support && keep(p);
        self.draw(scene, object, n, rng, &mut |_| support, keep)
    }

    /// The draws of [`Rests::sample_where`], each on the support `pick` gives.
    fn draw<R: Rng + ?Sized>(
        &self,
        scene: &Scene,
        object: &Object,
        n: usize,
        rng: &mut R,
        pick: &mut dyn FnMut(&mut R) -> usize,
        keep: &mut dyn FnMut(&Placement) -> bool,
    ) -> Vec<Placement> {
        let mut res = Vec::with_capacity(n);
        let attempts = n.saturating_mul(self.config.sample_attempts.max(1));
        for _ in 0..attempts {
            if res.len() == n {
                break;
            }
            let support = pick(rng);
            let size = scene.supports[support].size;
            let xy =
                [(rng.random::<Real>() - 0.5) * size[0], (rng.random::<Real>() - 0.5) * size[1]];
            let pose = match self.round {
                Some(_) => {
                    let rotation = crate::sample::uniform_rotation(rng);
                    self.round_pose(scene, support, xy, &rotation)
                }
                None => {
                    let face = rng.random_range(0..self.faces.len());
                    let yaw = rng.random_range(-PI..PI);
                    self.pose_on(scene, support, face, xy, yaw)
                }
            };
            if let Some(placement) = self.accept(scene, object, &pose)
                && keep(&placement)
            {
                res.push(placement);
            }
        }
        res
    }
}
