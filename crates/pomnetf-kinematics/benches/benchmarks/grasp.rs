//! The antipodal grasp sampler on a mid-size object with the default settings.

use std::hint::black_box;
use std::path::Path;

use criterion::Criterion;
use pomnetf_geometry::{CollisionModel, Object};
use pomnetf_kinematics::grasp::{GraspConfig, Gripper, sample_grasps_seeded};

/// `grasps_sample`: the embedded mug (a tube of 16 boxes and a handle), default config (512
/// surface points, 8 approach directions each); and `grasps_sample_ycb_mug`, the YCB mug mesh
/// with its convex pieces, when `../shared/assets/ycb` is there.
pub(crate) fn grasps_sample(c: &mut Criterion) {
    let (gripper, cfg) = (Gripper::panda(), GraspConfig::default());
    let mug = Object::builtin("025_mug").expect("the embedded mug");
    c.bench_function("grasps_sample", |b| {
        b.iter(|| black_box(sample_grasps_seeded(black_box(&mug), &gripper, &cfg, 0)))
    });
    let Some(ycb_mug) = pomnetf_testkit::shared("assets/ycb/025_mug.obj", "grasps_sample_ycb_mug")
    else {
        return;
    };
    let ycb = ycb_mug.parent().unwrap_or(Path::new("."));
    let pieces = CollisionModel::ConvexPieces(ycb.join("convex/025_mug.obj"));
    match Object::from_mesh_file(&ycb_mug, &pieces) {
        Ok(mug) => {
            c.bench_function("grasps_sample_ycb_mug", |b| {
                b.iter(|| black_box(sample_grasps_seeded(black_box(&mug), &gripper, &cfg, 0)))
            });
        }
        Err(e) => eprintln!("SKIP grasps_sample_ycb_mug: {e}"),
    }
}
