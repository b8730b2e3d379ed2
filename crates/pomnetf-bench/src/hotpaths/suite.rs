//! The workloads of [`super::measure`]: each hot path and its seeded unit of work.

use std::hint::black_box;

use anyhow::{Context, Result, bail};
use candle_core::{DType, Device};
use candle_nn::{AdamW, Optimizer, ParamsAdamW, VarMap};
use pomnetf_field::config::ModelConfig;
use pomnetf_field::convert::PairBatch;
use pomnetf_field::eval::FieldEvaluator;
use pomnetf_field::model::{FOURIER_B, PoseNormalization, TimeFieldNet};
use pomnetf_field::pointnet::ShapeInput;
use pomnetf_field::train::{TrainConfig, Variant, variant_loss};
use pomnetf_geometry::dataset::{DatasetConfig, generate};
use pomnetf_geometry::math::{Isometry3, Real};
use pomnetf_geometry::sample::PairSamplerConfig;
use pomnetf_geometry::{
    AlwaysReachable, ConstantSpeedField, Object, Pose, PoseMetric, Scene, TimeField, TimeSample,
};
use pomnetf_kinematics::collision::{CollisionWorkspace, check_q};
use pomnetf_kinematics::fk::tool_pose;
use pomnetf_kinematics::grasp::{GraspConfig, Gripper, sample_grasps_seeded};
use pomnetf_kinematics::ik::{IkWorkspace, solve_with};
use pomnetf_kinematics::{CollisionConfig, IkConfig, Robot};
use pomnetf_plan::{
    FieldPlanner, FieldPlannerConfig, FlowConfig, Limits, PlanOutcome, PlanValidationConfig,
    Planner, Problem, check_plan, object_path_within,
};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

use crate::cases::random_queries;

use super::Workload;

/// The names of the workloads [`workloads`] builds, in order.
pub const WORKLOADS: [&str; 9] = [
    "field_eval_b1",
    "field_eval_b64",
    "object_path",
    "field_train_step_b256",
    "ik_warm",
    "robot_collision",
    "grasps_sample",
    "omanip_plan",
    "check_plan",
];

/// What the field workloads borrow: a seeded, untrained network of the default architecture
/// for the tabletop workspace.
#[derive(Debug)]
pub struct Fixtures {
    evaluator: FieldEvaluator,
}

impl Fixtures {
    /// The untrained evaluator (seeded by the default model config).
    pub fn new() -> Result<Fixtures> {
        let scene = Scene::builtin("tabletop").context("the built-in tabletop scene")?;
        let config = ModelConfig::default();
        let norm = PoseNormalization::from_workspace(&scene.workspace, config.angle_feature_scale);
        let varmap = VarMap::new();
        let net = TimeFieldNet::new(&config, norm, &varmap, DType::F32, &Device::Cpu)?;
        Ok(Fixtures { evaluator: FieldEvaluator::new(&net, &varmap)? })
    }
}

/// The hot paths named in `only` (all of [`WORKLOADS`] when `None`), set up (a few seconds).
pub fn workloads<'a>(fx: &'a Fixtures, only: Option<&[String]>) -> Result<Vec<Workload<'a>>> {
    if let Some(names) = only {
        for n in names {
            if !WORKLOADS.contains(&n.as_str()) {
                bail!("no hot path `{n}` (the paths: {})", WORKLOADS.join(", "));
            }
        }
    }
    let wanted = |n: &str| only.is_none_or(|o| o.iter().any(|x| x == n));
    let scene = Scene::builtin("tabletop").context("the built-in tabletop scene")?;
    let sugar = Object::builtin("004_sugar_box").context("the embedded sugar box")?;
    let mug = Object::builtin("025_mug").context("the embedded mug")?;
    let robot = Robot::panda();
    let mut res = Vec::new();

    // The field: an untrained, seeded network of the default architecture.
    let config = ModelConfig::default();
    let norm = PoseNormalization::from_workspace(&scene.workspace, config.angle_feature_scale);
    let mut pairs_rng = ChaCha8Rng::seed_from_u64(0);
    let mut draw = || pomnetf_geometry::sample::uniform_pose(&scene.workspace, &mut pairs_rng);
    let starts: Vec<Pose> = (0..64).map(|_| draw()).collect();
    let goals: Vec<Pose> = (0..64).map(|_| draw()).collect();
    if wanted("field_eval_b1") || wanted("field_eval_b64") || wanted("object_path") {
        if wanted("field_eval_b1") {
            let (f, s, g) = (fx.evaluator.bind(sugar.cloud())?, starts.clone(), goals.clone());
            let mut out = [TimeSample::default()];
            res.push(Workload::new("field_eval_b1", "64 single-pair evaluations", move || {
                for i in 0..s.len() {
                    f.eval_batch(&s[i..i + 1], &g[i..i + 1], &mut out);
                    black_box(&out);
                }
            }));
        }
        if wanted("field_eval_b64") {
            let (f, s, g) = (fx.evaluator.bind(sugar.cloud())?, starts.clone(), goals.clone());
            let mut out = vec![TimeSample::default(); 64];
            res.push(Workload::new("field_eval_b64", "one batch of 64 pairs", move || {
                f.eval_batch(&s, &g, &mut out);
                black_box(&out);
            }));
        }
        if wanted("object_path") {
            let (f, s, g) = (fx.evaluator.bind(sugar.cloud())?, starts.clone(), goals.clone());
            let (flow, ws) = (FlowConfig::default(), scene.workspace);
            res.push(Workload::new("object_path", "8 flows of Eq. 13", move || {
                for i in 0..8 {
                    black_box(object_path_within(&f, &s[i], &g[i], &flow, &ws));
                }
            }));
        }
    }
    if wanted("field_train_step_b256") {
        let data_cfg = DatasetConfig {
            tuples_per_object: 300,
            seed: 0,
            sampler: PairSamplerConfig::default(),
        };
        let data = generate(
            &scene,
            std::slice::from_ref(&sugar),
            &AlwaysReachable,
            &data_cfg,
            &pomnetf_geometry::progress::Silent,
        );
        let metric = PoseMetric { rot_weight: config.rot_weight };
        let device = Device::Cpu;
        let indices: Vec<usize> = (0..256).map(|i| (i * 7) % data.len()).collect();
        let (batch, targets) =
            PairBatch::from_dataset(&data, &indices, &metric, DType::F32, &device)?;
        let shapes = ShapeInput::new(&data.clouds, DType::F32, &device)?;
        let cfg =
            TrainConfig { variant: Variant::PomNetf, model: config.clone(), ..Default::default() };
        let varmap = VarMap::new();
        let net = TimeFieldNet::new(&config, norm, &varmap, DType::F32, &device)?;
        let params = varmap
            .data()
            .lock()
            .map_err(|_| anyhow::anyhow!("the variable map's lock is poisoned"))?
            .iter()
            .filter(|(k, _)| k.as_str() != FOURIER_B)
            .map(|(_, v)| v.clone())
            .collect();
        let mut opt = AdamW::new(params, ParamsAdamW::default())?;
        res.push(Workload::new(
            "field_train_step_b256",
            "one POM-NeTF training step at batch 256",
            move || {
                let mut step = || -> anyhow::Result<()> {
                    let codes = net.shape_codes(&shapes)?;
                    let l = variant_loss(&net, &cfg, &batch, &codes, &targets, &metric)?;
                    Ok(opt.backward_step(&l)?)
                };
                step().expect("a training step on valid data");
            },
        ));
    }
    if wanted("ik_warm") {
        let mut rng = ChaCha8Rng::seed_from_u64(1);
        let cases: Vec<(Isometry3<Real>, Vec<Real>)> = (0..64)
            .map(|_| {
                let q = robot.random_q(&mut rng);
                let mut seed: Vec<Real> = q.iter().map(|v| v + 0.05).collect();
                robot.clamp(&mut seed);
                (tool_pose(&robot, &q), seed)
            })
            .collect();
        let r = robot.clone();
        let cfg = IkConfig { restarts: 0, ..IkConfig::default() };
        let mut ws = IkWorkspace::new(&r);
        let mut q = vec![0.0; r.dof()];
        res.push(Workload::new("ik_warm", "64 warm-started IK solves", move || {
            // A fresh generator per unit: restarts are off, but the work stays identical.
            let mut rng = ChaCha8Rng::seed_from_u64(0);
            for (target, seed) in &cases {
                black_box(solve_with(&r, target, seed, &cfg, &mut rng, &mut ws, &mut q));
            }
        }));
    }
    if wanted("robot_collision") {
        let mut rng = ChaCha8Rng::seed_from_u64(2);
        let qs: Vec<Vec<Real>> = (0..64).map(|_| robot.random_q(&mut rng)).collect();
        let (r, s) = (robot.clone(), scene.clone());
        let cfg = CollisionConfig::default();
        let mut ws = CollisionWorkspace::new(&r);
        res.push(Workload::new("robot_collision", "64 arm collision checks", move || {
            for q in &qs {
                black_box(check_q(&r, &s, q, None, &cfg, &mut ws));
            }
        }));
    }
    if wanted("grasps_sample") {
        let (m, gripper, cfg) = (mug.clone(), Gripper::panda(), GraspConfig::default());
        res.push(Workload::new(
            "grasps_sample",
            "the mug's grasp set (default settings)",
            move || {
                black_box(sample_grasps_seeded(&m, &gripper, &cfg, 0));
            },
        ));
    }
    if wanted("omanip_plan") || wanted("check_plan") {
        let grasps = sample_grasps_seeded(&sugar, &Gripper::panda(), &GraspConfig::default(), 0);
        let field =
            ConstantSpeedField { metric: PoseMetric { rot_weight: config.rot_weight }, speed: 1.0 };
        let planner = FieldPlanner::new("constant-speed", field, FieldPlannerConfig::default())?;
        let mut solved = Vec::new();
        // Rest-to-rest queries; a query the planner does not solve within a second is not a
        // workload (most of them cross the block, where a straight flow cannot).
        let limits = Limits { time_s: 1.0 };
        for q in random_queries(&scene, std::slice::from_ref(&sugar), &AlwaysReachable, 64, 7, 0.2)
        {
            let problem = Problem::new(&scene, &sugar, &robot, &grasps, q.start, q.goal)?
                .with_limits(limits)?;
            if let PlanOutcome::Solved(plan) = planner.plan(&problem)? {
                solved.push((q, plan));
                if solved.len() == 2 {
                    break;
                }
            }
        }
        if solved.len() < 2 {
            bail!(
                "the constant-speed planner solved {} of 64 tabletop queries, not 2",
                solved.len()
            );
        }
        let (s, o, r, g) = (scene.clone(), sugar.clone(), robot.clone(), grasps.clone());
        if wanted("omanip_plan") {
            let (s, o, r, g) = (s.clone(), o.clone(), r.clone(), g.clone());
            let cases: Vec<_> = solved.iter().map(|(q, _)| *q).collect();
            res.push(Workload::new(
                "omanip_plan",
                "2 full rest-to-rest tabletop plans (flow, OManip, smoothing, validation)",
                move || {
                    for q in &cases {
                        let problem = Problem::new(&s, &o, &r, &g, q.start, q.goal)
                            .expect("a query that was valid at setup")
                            .with_limits(limits)
                            .expect("a positive time limit");
                        black_box(planner.plan(&problem).expect("a valid query plans"));
                    }
                },
            ));
        }
        if wanted("check_plan") {
            let vcfg = PlanValidationConfig::default();
            res.push(Workload::new(
                "check_plan",
                "validation of 2 rest-to-rest tabletop plans",
                move || {
                    for (q, plan) in &solved {
                        let problem = Problem::new(&s, &o, &r, &g, q.start, q.goal)
                            .expect("a query that was valid at setup");
                        black_box(check_plan(&problem, plan, &vcfg).is_ok());
                    }
                },
            ));
        }
    }
    Ok(res)
}
