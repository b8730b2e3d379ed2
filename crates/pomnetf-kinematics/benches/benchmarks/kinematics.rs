//! FK, Jacobian and IK of the embedded Panda.

use std::hint::black_box;

use criterion::Criterion;
use pomnetf_geometry::math::{Isometry3, Real};
use pomnetf_kinematics::fk::{fk_into, jacobian_into, tool_pose};
use pomnetf_kinematics::ik::{self, IkWorkspace, solve_with};
use pomnetf_kinematics::{IkConfig, Robot};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

/// 1024 random configurations within the limits, seeded.
fn configurations(robot: &Robot) -> Vec<Vec<Real>> {
    let mut rng = ChaCha8Rng::seed_from_u64(1);
    (0..1024).map(|_| robot.random_q(&mut rng)).collect()
}

/// FK of all 13 frames into a reused buffer.
pub(crate) fn fk_panda(c: &mut Criterion) {
    let robot = Robot::panda();
    let qs = configurations(&robot);
    let mut frames = vec![Isometry3::identity(); robot.n_frames()];
    let mut i = 0;
    c.bench_function("fk_panda", |b| {
        b.iter(|| {
            i = (i + 1) % qs.len();
            fk_into(&robot, black_box(&qs[i]), &mut frames);
            black_box(&frames);
        })
    });
}

/// The 6 x 7 Jacobian from FK's frames (FK not included).
pub(crate) fn jacobian_panda(c: &mut Criterion) {
    let robot = Robot::panda();
    let qs = configurations(&robot);
    let all: Vec<Vec<Isometry3<Real>>> = qs
        .iter()
        .map(|q| {
            let mut frames = vec![Isometry3::identity(); robot.n_frames()];
            fk_into(&robot, q, &mut frames);
            frames
        })
        .collect();
    let mut jac = nalgebra::Matrix6xX::zeros(robot.dof());
    let mut i = 0;
    c.bench_function("jacobian_panda", |b| {
        b.iter(|| {
            i = (i + 1) % all.len();
            jacobian_into(&robot, black_box(&all[i]), &mut jac);
            black_box(&jac);
        })
    });
}

/// IK from a seed 0.05 rad from the answer in every joint (a step of a trajectory), no
/// restarts, through the allocation-free core.
pub(crate) fn ik_panda_warm(c: &mut Criterion) {
    let robot = Robot::panda();
    let qs = configurations(&robot);
    let cases: Vec<(Isometry3<Real>, Vec<Real>)> = qs
        .iter()
        .map(|q| {
            let mut seed: Vec<Real> = q.iter().map(|v| v + 0.05).collect();
            robot.clamp(&mut seed);
            (tool_pose(&robot, q), seed)
        })
        .collect();
    let cfg = IkConfig { restarts: 0, ..IkConfig::default() };
    let mut ws = IkWorkspace::new(&robot);
    let mut rng = ChaCha8Rng::seed_from_u64(0);
    let mut q = vec![0.0; robot.dof()];
    let mut i = 0;
    c.bench_function("ik_panda_warm", |b| {
        b.iter(|| {
            i = (i + 1) % cases.len();
            let (target, seed) = &cases[i];
            black_box(solve_with(&robot, black_box(target), seed, &cfg, &mut rng, &mut ws, &mut q))
        })
    });
}

/// IK of a random reachable target from the home configuration, with up to 30 random restarts
/// (the default settings), through `ik::solve`.
pub(crate) fn ik_panda_cold(c: &mut Criterion) {
    let robot = Robot::panda();
    let targets: Vec<Isometry3<Real>> =
        configurations(&robot).iter().map(|q| tool_pose(&robot, q)).collect();
    let cfg = IkConfig::default();
    let mut i = 0;
    c.bench_function("ik_panda_cold", |b| {
        b.iter(|| {
            i = (i + 1) % targets.len();
            black_box(ik::solve(&robot, black_box(&targets[i]), None, &cfg).unwrap())
        })
    });
}
