//! `pomnetf render plan`.

use std::f64::consts::PI;
use std::path::Path;

use pomnetf_geometry::{Pose, Scene};
use pomnetf_plan::{PLAN_SCHEMA, Plan, PlanGrasp, PlanOutcome, PlanStats, Regrasp, Segment};

use super::{check_error, ok_json, write};

/// `n` poses evenly from `a` to `b`, both included.
fn line(a: &Pose, b: &Pose, n: usize) -> Vec<Pose> {
    (0..n).map(|k| a.interpolate(b, k as f64 / (n - 1) as f64)).collect()
}

/// The Panda's ready configuration with joint 1 turned by `turn` (rad).
fn ready(turn: f64) -> Vec<f64> {
    vec![turn, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785]
}

/// A hand-made plan on tabletop: the sugar box carried in two segments with a regrasp between
/// them (the configurations are not IK solutions: drawing does not check them).
fn small_plan() -> Plan {
    let scene = Scene::builtin("tabletop").unwrap();
    let (a, mid, b) = (
        Pose::new(0.35, 0.18, 0.1, 0.0, 0.0, 0.0),
        Pose::new(0.45, 0.0, 0.16, 0.0, 0.0, 0.5),
        Pose::new(0.6, -0.15, 0.1, PI, 0.0, 1.0),
    );
    let grasp = |index| PlanGrasp {
        index,
        obj_from_grasp: Pose::new(0.0, 0.0, 0.03, PI, 0.0, 0.0),
        width: 0.049,
        opening: 0.08,
        score: 0.9,
    };
    let first = Segment {
        grasp: grasp(0),
        object_path: line(&a, &mid, 8),
        joint_path: (0..8).map(|k| ready(0.5 - 0.05 * k as f64)).collect(),
        smoothed: false,
    };
    let second = Segment {
        grasp: grasp(3),
        object_path: line(&mid, &b, 8),
        joint_path: (0..8).map(|k| ready(0.1 - 0.08 * k as f64)).collect(),
        smoothed: true,
    };
    let regrasp = Regrasp {
        pose: mid,
        before: 0,
        after: 1,
        transit: vec![first.joint_path[7].clone(), second.joint_path[0].clone()],
        opening: 0.06,
    };
    let mut object_path = first.object_path.clone();
    object_path.extend_from_slice(&second.object_path[1..]);
    Plan {
        schema: PLAN_SCHEMA,
        planner: "hand-made".into(),
        scene: "tabletop".into(),
        object: "004_sugar_box".into(),
        robot: "panda".into(),
        joint_names: (1..=7).map(|i| format!("panda_joint{i}")).collect(),
        world_from_base: Pose::from_isometry(&scene.world_from_base),
        start: a,
        goal: b,
        object_path,
        segments: vec![first, second],
        regrasps: vec![regrasp],
        stats: PlanStats::default(),
    }
}

fn write_plan(dir: &Path, name: &str, plan: &Plan) -> String {
    write(dir, name, &serde_json::to_string_pretty(plan).unwrap())
}

#[test]
fn render_plan_draws_a_png_and_an_svg() {
    let dir = tempfile::tempdir().unwrap();
    let plan = write_plan(dir.path(), "plan.json", &small_plan());
    let png = dir.path().join("plan.png");
    let out = ok_json(&["render", "plan", "--plan", &plan, "--out", png.to_str().unwrap()]);
    assert_eq!(out["scene"], "tabletop");
    assert_eq!(out["object"], "004_sugar_box");
    assert_eq!(out["segments"], 2);
    assert_eq!(out["regrasps"], 1);
    // Each segment's first and middle configurations, and the last one.
    assert_eq!(out["arms"], 5);
    let bytes = std::fs::read(&png).unwrap();
    assert!(bytes.starts_with(b"\x89PNG\r\n\x1a\n"), "a PNG file");
    assert!(bytes.len() > 20_000, "a picture, not a blank: {} bytes", bytes.len());

    // The planner outcome form (`"outcome": "solved"`) reads too; SVG, at most two arms.
    let outcome = serde_json::to_string(&PlanOutcome::Solved(small_plan())).unwrap();
    let outcome = write(dir.path(), "outcome.json", &outcome);
    let svg = dir.path().join("plan.svg");
    let args =
        ["render", "plan", "--plan", &outcome, "--arms", "2", "--out", svg.to_str().unwrap()];
    assert_eq!(ok_json(&args)["arms"], 2);
    let text = std::fs::read_to_string(&svg).unwrap();
    assert!(text.starts_with("<svg"), "an SVG file");
    for label in
        ["regrasp 1", "start", "goal", "segment 2: grasp #3 (RMP)", "arm at 2 configurations"]
    {
        assert!(text.contains(label), "the picture shows `{label}`");
    }
}

#[test]
fn bad_plans_are_clear_errors_naming_the_file() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("plan.png");
    let out = out.to_str().unwrap();
    let render = |plan: &str| ["render", "plan", "--plan", plan, "--out", out].map(String::from);
    let run = |plan: &str, want: &[&str]| {
        let args = render(plan);
        let args: Vec<&str> = args.iter().map(String::as_str).collect();
        check_error(&args, want);
        assert!(!Path::new(out).exists(), "no picture from a bad plan");
    };
    let missing = dir.path().join("missing.json");
    run(missing.to_str().unwrap(), &["missing.json"]);
    run(&write(dir.path(), "garbage.json", "{ not json"), &["garbage.json", "not valid JSON"]);
    run(&write(dir.path(), "other.json", r#"{"schema": 1}"#), &["other.json", "not a plan"]);
    let failed = r#"{"outcome": "failed", "planner": "pom-netf", "reason": {"kind": "no-grasps"}}"#;
    run(&write(dir.path(), "failed.json", failed), &["failed.json", "no plan", "no-grasps"]);

    let mut plan = small_plan();
    plan.schema = PLAN_SCHEMA + 1;
    run(&write_plan(dir.path(), "schema.json", &plan), &["schema.json", "schema"]);
    let mut plan = small_plan();
    plan.joint_names[6] = "wrist".into();
    run(&write_plan(dir.path(), "joints.json", &plan), &["joints.json", "wrist", "panda_joint7"]);
    let mut plan = small_plan();
    plan.segments[1].joint_path[2].pop();
    run(&write_plan(dir.path(), "short.json", &plan), &["short.json", "segments[1].joint_path[2]"]);
    let mut plan = small_plan();
    plan.scene = "nowhere".into();
    run(&write_plan(dir.path(), "scene.json", &plan), &["nowhere", "--scene"]);
    let plan = write_plan(dir.path(), "plan.json", &small_plan());
    let args = ["render", "plan", "--plan", &plan, "--scene", "u_tunnel", "--out", out];
    check_error(&args, &["plan.json", "tabletop", "u_tunnel"]);
    let args = ["render", "plan", "--plan", &plan, "--out", "plan.bmp"];
    check_error(&args, &["plan.bmp", "unknown picture format"]);
}
