//! Seeded random queries on a built-in scene with the analytic field `T = D / s` (the flow goes
//! straight), planned by `FieldPlanner` (flow, OManip, RMP smoothing, validation); prints the
//! success rate, the regrasp share and the median stage timings as JSON.
//!
//! `cargo run --release -p pomnetf-plan --example constant_speed_queries -- [queries] [scene]
//! [object] [seed]` (defaults: 100, tabletop, 004_sugar_box, 0).

use pomnetf_geometry::distance::signed_distance;
use pomnetf_geometry::{ConstantSpeedField, Object, Pose, PoseMetric, Scene};
use pomnetf_kinematics::Robot;
use pomnetf_kinematics::grasp::{GraspConfig, Gripper, sample_grasps_seeded};
use pomnetf_plan::{FieldPlanner, FieldPlannerConfig, Limits, PlanOutcome, Planner, Problem};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let queries: usize = args.first().map_or(100, |a| a.parse().expect("queries: a number"));
    let scene = Scene::builtin(args.get(1).map_or("tabletop", String::as_str)).unwrap();
    let object = Object::builtin(args.get(2).map_or("004_sugar_box", String::as_str)).unwrap();
    let seed: u64 = args.get(3).map_or(0, |a| a.parse().expect("seed: a number"));
    let robot = Robot::panda();
    let grasps = sample_grasps_seeded(&object, &Gripper::panda(), &GraspConfig::default(), 0);
    let field = ConstantSpeedField { metric: PoseMetric::default(), speed: 1.0 };
    let planner = FieldPlanner::new("constant", field, FieldPlannerConfig::default()).unwrap();
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let (lo, hi) = (scene.workspace.mins, scene.workspace.maxs);
    let mut random_free_pose = || loop {
        let mut a = [
            rng.random_range(lo.x..hi.x),
            rng.random_range(lo.y..hi.y),
            rng.random_range(lo.z..hi.z),
            0.0,
            0.0,
            0.0,
        ];
        // Upright, or turned about one axis.
        a[3 + rng.random_range(0..3usize)] = rng.random_range(-3.1..3.1);
        let pose = Pose::from_array(a);
        if signed_distance(&scene, &object, &pose.to_isometry()) > 0.0 {
            return pose;
        }
    };
    let (mut solved, mut with_regrasp) = (0, 0);
    // Segments of the solved plans: smoothed, returned unchanged by RMP, smoothed but refused.
    let mut smoothing_counts = [0usize; 3];
    let mut reasons = std::collections::BTreeMap::<String, usize>::new();
    // Stage timings of the solved queries, then the total of every query.
    let mut times: [Vec<f64>; 5] = Default::default();
    let mut every_total = Vec::new();
    for _ in 0..queries {
        let (start, goal) = (random_free_pose(), random_free_pose());
        // The work budgets decide, not the clock (the default 5 s would make the counts depend
        // on the machine and its load).
        let problem = Problem::new(&scene, &object, &robot, &grasps, start, goal)
            .unwrap()
            .with_limits(Limits { time_s: 120.0 })
            .unwrap();
        let outcome = planner.plan(&problem).unwrap();
        let t = outcome.stats().timings;
        every_total.push(t.total_s);
        let plan = match &outcome {
            PlanOutcome::Solved(plan) => plan,
            PlanOutcome::Failed(f) => {
                let reason = serde_json::to_value(&f.reason).unwrap();
                *reasons.entry(reason["kind"].as_str().unwrap().to_string()).or_default() += 1;
                continue;
            }
        };
        solved += 1;
        with_regrasp += usize::from(!plan.regrasps.is_empty());
        let sm = plan.stats.smoothing;
        for (n, x) in smoothing_counts.iter_mut().zip([sm.smoothed, sm.unchanged, sm.fallbacks]) {
            *n += x;
        }
        let stages = [t.flow_s, t.omanip_s, t.smoothing_s, t.validation_s, t.total_s];
        for (v, x) in times.iter_mut().zip(stages) {
            v.push(x);
        }
    }
    let median = |v: &mut Vec<f64>| {
        v.sort_by(f64::total_cmp);
        if v.is_empty() { f64::NAN } else { v[v.len() / 2] }
    };
    let [flow, omanip, smoothing, validation, total] = &mut times;
    let summary = serde_json::json!({
        "scene": scene.name,
        "object": object.name,
        "queries": queries,
        "solved": solved,
        "success_rate": solved as f64 / queries as f64,
        "solved_with_regrasp": with_regrasp,
        "regrasp_share_of_solved": with_regrasp as f64 / solved.max(1) as f64,
        "failures": reasons,
        "segments_smoothed_unchanged_fallback": smoothing_counts,
        "median_solved_s": {
            "flow": median(flow),
            "omanip": median(omanip),
            "smoothing": median(smoothing),
            "validation": median(validation),
            "total": median(total),
        },
        "median_every_query_total_s": median(&mut every_total),
    });
    println!("{}", serde_json::to_string_pretty(&summary).unwrap());
}
