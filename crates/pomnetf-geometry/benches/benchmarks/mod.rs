pub(crate) mod dataset;
pub(crate) mod speed;

use pomnetf_geometry::{Object, Pose, Scene};
use rand::SeedableRng;

/// `n` uniform poses over the scene's workspace, seeded.
pub(crate) fn random_poses(scene: &Scene, n: usize) -> Vec<Pose> {
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(0);
    (0..n).map(|_| pomnetf_geometry::sample::uniform_pose(&scene.workspace, &mut rng)).collect()
}

/// The YCB-sized object of the benches: the embedded sugar box.
pub(crate) fn sugar_box() -> Object {
    Object::builtin("004_sugar_box").expect("the embedded set has a sugar box")
}
