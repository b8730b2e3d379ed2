//! Diagnostic: where the arm can hold the object along a field method's object path and along
//! RRT-Connect's on the same cases (issue 17's first measurement: why OManip finds no grasp
//! sequence on the field paths of the U-tunnel).
//!
//! `cargo run --release -p pomnetf-bench --example path_diagnosis -- <run dir> <profile> <scene>
//! <field method>`. For every case: both top-level object paths (the flow of the run's field,
//! RRT-Connect's tree with its shortcuts, each between the poses lifted off the rests), their
//! translation and rotation, and at waypoints every 5 cm / 0.25 rad the share where some grasp
//! holds the object with a collision-free IK solution (`hold_at`, 5 restarts), the longest
//! stretch (m) where none does, and the stored outcome of each method; then the means over the
//! cases each method solved and failed.

use std::path::PathBuf;

use pomnetf_baselines::rrt_connect::{object_path as rrt_path, shortcut};

use pomnetf_baselines::{ObjectSpace, RrtConnectConfig};
use pomnetf_bench::Method;
use pomnetf_bench::case_file::CaseFile;
use pomnetf_bench::case_setup::object_rests;
use pomnetf_bench::planners::method_field;
use pomnetf_bench::profile::Profile;
use pomnetf_bench::records::CaseRecord;
use pomnetf_bench::run_dir::{results_path, table_grasps};
use pomnetf_geometry::{Object, Pose, Real, Scene};
use pomnetf_kinematics::reach::{ReachConfig, ReachMap};
use pomnetf_kinematics::{IkConfig, Robot};
use pomnetf_plan::densify;
use pomnetf_plan::{
    FlowConfig, HoldConfig, Problem, hold_at, lifted_ends, object_path_within, splice,
};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

#[global_allocator]
static GLOBAL: mimalloc::MiMalloc = mimalloc::MiMalloc;

/// Per case: the field planner solved it, RRT-Connect solved it, the two paths' stats.
type Row = (bool, bool, Option<PathStats>, Option<PathStats>);

#[derive(Debug, Default, Clone, Copy)]
struct PathStats {
    length: Real,
    rotation: Real,
    held_share: Real,
    longest_gap: Real,
}

fn stats(
    path: &[Pose],
    scene: &Scene,
    object: &Object,
    robot: &Robot,
    grasps: &[pomnetf_kinematics::Grasp],
) -> PathStats {
    let cfg =
        HoldConfig { ik: IkConfig { restarts: 5, ..IkConfig::default() }, ..HoldConfig::default() };
    let mut rng = ChaCha8Rng::seed_from_u64(0);
    let dense = densify(path, 0.05, 0.25);
    let (mut held, mut gap, mut longest) = (0usize, 0.0, 0.0f64);
    for (i, p) in dense.iter().enumerate() {
        if hold_at(scene, object, robot, grasps, p, &cfg, &mut rng).is_some() {
            held += 1;
            gap = 0.0;
        } else if i > 0 {
            gap += dense[i - 1].translation_distance(p);
            longest = longest.max(gap);
        }
    }
    let length = path.windows(2).map(|w| w[0].translation_distance(&w[1])).sum();
    let rotation = path.windows(2).map(|w| w[0].rotation_angle(&w[1])).sum();
    PathStats {
        length,
        rotation,
        held_share: held as Real / dense.len() as Real,
        longest_gap: longest,
    }
}

fn records(
    run: &std::path::Path,
    scene: &Scene,
    method: Method,
) -> anyhow::Result<Vec<CaseRecord>> {
    #[derive(serde::Deserialize)]
    struct Stored {
        records: Vec<CaseRecord>,
    }
    let path = results_path(run, scene, method);
    let stored: Stored = serde_json::from_slice(&std::fs::read(&path)?)?;
    Ok(stored.records)
}

fn main() -> anyhow::Result<()> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    anyhow::ensure!(args.len() == 4, "usage: path_diagnosis <run dir> <profile> <scene> <method>");
    let run = PathBuf::from(&args[0]);
    let _profile = Profile::resolve(&args[1])?;
    let scene = Scene::resolve(&args[2])?;
    let method =
        Method::parse(&args[3]).ok_or_else(|| anyhow::anyhow!("{}: no method", args[3]))?;
    let cases: CaseFile = serde_json::from_slice(&std::fs::read(
        run.join("cases").join(format!("{}.json", scene.name)),
    )?)?;
    let robot = Robot::panda();
    let (reach, _) = ReachMap::load_or_build(
        &robot,
        &scene,
        &ReachConfig::default(),
        &run.join("cache/reach"),
        &pomnetf_geometry::progress::Silent,
    )?;
    let objects: Vec<Object> =
        cases.objects.iter().map(|o| Object::builtin(&o.name)).collect::<Result<_, _>>()?;
    let refs: Vec<&Object> = objects.iter().collect();
    let grasps: Vec<_> =
        objects.iter().map(|o| table_grasps(&run, o)).collect::<anyhow::Result<_>>()?;
    let rests = object_rests(&refs);
    let evaluator = method_field(&run, &scene, method)?.expect("a field method");
    let fields =
        objects.iter().map(|o| evaluator.bind(o.cloud())).collect::<Result<Vec<_>, _>>()?;
    let field_records = records(&run, &scene, method)?;
    let rrt_records = records(&run, &scene, Method::RrtConnect)?;
    let rrt_cfg = RrtConnectConfig::default();
    let mut rows: Vec<Row> = Vec::new();
    for (i, q) in cases.queries.iter().enumerate() {
        let k = q.object;
        let mut problem = Problem::new(&scene, &objects[k], &robot, &grasps[k], q.start, q.goal)?
            .with_reachability(&reach);
        if let Some(r) = &rests[k] {
            problem = problem.with_rests(r);
        }
        let [ls, lg] = lifted_ends(&problem, 0.06);
        let (a, b) = (ls.as_ref().unwrap_or(&q.start), lg.as_ref().unwrap_or(&q.goal));
        let flow = object_path_within(&fields[k], a, b, &FlowConfig::default(), &scene.workspace);
        let field_path =
            flow.met().then(|| splice(&q.start, ls.is_some(), flow.poses, &q.goal, lg.is_some()));
        let space = ObjectSpace::new(&problem, &rrt_cfg.validation.object);
        let mut rng = ChaCha8Rng::seed_from_u64(rrt_cfg.seed);
        let far = std::time::Instant::now() + std::time::Duration::from_secs(60);
        let mut tree = rrt_path(&space, a, b, &rrt_cfg, &mut rng, far);
        let rrt = (!tree.poses.is_empty()).then(|| {
            shortcut(&space, &mut tree.poses, &rrt_cfg, &mut rng, far);
            splice(&q.start, ls.is_some(), tree.poses, &q.goal, lg.is_some())
        });
        let f = field_path.as_deref().map(|p| stats(p, &scene, &objects[k], &robot, &grasps[k]));
        let r = rrt.as_deref().map(|p| stats(p, &scene, &objects[k], &robot, &grasps[k]));
        let show = |s: Option<PathStats>| match s {
            Some(s) => format!(
                "len {:.2} m rot {:5.2} rad held {:4.0}% gap {:.2} m",
                s.length,
                s.rotation,
                100.0 * s.held_share,
                s.longest_gap
            ),
            None => "no path".into(),
        };
        let (fr, rr) = (&field_records[i], &rrt_records[i]);
        println!(
            "case {i:2} {:24} {:>5} {:16} | {} || rrt {:>5} {:16} | {}",
            objects[k].name,
            fr.solved,
            fr.failure.clone().unwrap_or_default(),
            show(f),
            rr.solved,
            rr.failure.clone().unwrap_or_default(),
            show(r),
        );
        rows.push((fr.solved, rr.solved, f, r));
    }
    let mean = |sel: &dyn Fn(&Row) -> Option<PathStats>| {
        let v: Vec<PathStats> = rows.iter().filter_map(sel).collect();
        let n = v.len().max(1) as Real;
        (
            v.len(),
            v.iter().map(|s| s.length).sum::<Real>() / n,
            v.iter().map(|s| s.rotation).sum::<Real>() / n,
            100.0 * v.iter().map(|s| s.held_share).sum::<Real>() / n,
            v.iter().map(|s| s.longest_gap).sum::<Real>() / n,
        )
    };
    for (what, m) in [
        ("field path, field solved", mean(&|r| r.2.filter(|_| r.0))),
        ("field path, field failed", mean(&|r| r.2.filter(|_| !r.0))),
        ("rrt path, rrt solved", mean(&|r| r.3.filter(|_| r.1))),
        ("rrt path, rrt failed", mean(&|r| r.3.filter(|_| !r.1))),
        ("field path, field failed and rrt solved", mean(&|r| r.2.filter(|_| !r.0 && r.1))),
        ("rrt path, field failed and rrt solved", mean(&|r| r.3.filter(|_| !r.0 && r.1))),
    ] {
        println!(
            "{what:42}: {:2} cases, length {:.2} m, rotation {:.2} rad, held at {:.0}% of the waypoints, longest unheld stretch {:.2} m",
            m.0, m.1, m.2, m.3, m.4
        );
    }
    Ok(())
}
