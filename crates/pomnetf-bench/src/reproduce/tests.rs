use pomnetf_kinematics::grasp::{GraspConfig, Gripper};

use super::*;

fn rec(case: usize, seen: bool, solved: bool, time_s: Real, length_m: Real) -> CaseRecord {
    CaseRecord {
        case,
        object: "o".into(),
        seen,
        solved,
        time_s,
        validation_s: 0.01,
        length_m,
        rotation_rad: length_m / 2.0,
        se3_length_m: length_m * 1.1,
        regrasps: usize::from(case == 0),
        failure: (!solved).then(|| "no-arm-motion".into()),
    }
}

#[test]
fn summaries_count_only_solved_cases_for_time_and_length() {
    let records = [
        rec(0, true, true, 0.1, 1.0),
        rec(1, true, true, 0.3, 2.0),
        rec(2, true, false, 9.0, 0.0),
        rec(3, false, false, 9.0, 0.0),
    ];
    let s = summarize(&records);
    assert_eq!((s.cases, s.solved, s.with_regrasp), (4, 2, 1));
    assert!((s.success_percent - 50.0).abs() < 1e-12);
    assert!((s.seen_success_percent.unwrap() - 200.0 / 3.0).abs() < 1e-9);
    assert_eq!(s.unseen_success_percent, Some(0.0));
    assert!((s.time_mean_s.unwrap() - 0.2).abs() < 1e-12);
    assert!((s.rotation_mean_rad.unwrap() - 0.75).abs() < 1e-12);
    assert!((s.se3_length_mean_m.unwrap() - 1.65).abs() < 1e-12);
    assert!((s.time_std_s.unwrap() - 0.1).abs() < 1e-12);
    assert!((s.length_mean_m.unwrap() - 1.5).abs() < 1e-12);
    assert!((s.length_std_m.unwrap() - 0.5).abs() < 1e-12);
    let none = summarize(&[]);
    assert_eq!((none.cases, none.success_percent, none.time_mean_s), (0, 0.0, None));
    assert_eq!(none.seen_success_percent, None);
}

#[test]
fn cases_are_stored_reused_and_redrawn_when_their_inputs_change() {
    let dir = std::env::temp_dir().join(format!("pomnetf-cases-{}", std::process::id()));
    std::fs::remove_dir_all(&dir).ok();
    let mut profile = Profile::resolve("smoke").unwrap();
    profile.cases.per_scene = 4;
    let opts = RunOptions {
        profile,
        scenes: None,
        methods: None,
        out_dir: dir.clone(),
        objects_dir: None,
        train_only: false,
        check_plans: false,
        progress: false,
    };
    let scene = Scene::builtin("tabletop").unwrap();
    let seen = vec![Object::builtin("061_foam_brick").unwrap()];
    let unseen = vec![Object::builtin("004_sugar_box").unwrap()];
    let reach = pomnetf_geometry::AlwaysReachable;
    let robot = Robot::panda();
    let grasps: Vec<Vec<Grasp>> = seen
        .iter()
        .chain(&unseen)
        .map(|o| {
            pomnetf_kinematics::grasp::sample_grasps_seeded(
                o,
                &Gripper::panda(),
                &GraspConfig::default(),
                0,
            )
        })
        .collect();
    let case_file = |opts: &RunOptions| {
        case_file(opts, &scene, &robot, &seen, &unseen, &grasps, &reach).unwrap()
    };
    let a = case_file(&opts);
    assert_eq!(a.queries.len(), 4);
    // The arm holds the object at every end (checked with its own seed here).
    assert!(a.held_ends.starts_with("hold robot=panda"), "{}", a.held_ends);
    let mut rng = ChaCha8Rng::seed_from_u64(99);
    for q in &a.queries {
        let (o, g) = (seen.iter().chain(&unseen).nth(q.object).unwrap(), &grasps[q.object]);
        for p in [q.start, q.goal] {
            let held = hold_at(&scene, o, &robot, g, &p, &HoldConfig::default(), &mut rng);
            assert!(held.is_some(), "{p:?}");
        }
    }
    assert_eq!(a.queries.iter().filter(|q| !a.objects[q.object].seen).count(), 1);
    let path = dir.join("cases/tabletop.json");
    let written = std::fs::metadata(&path).unwrap().modified().unwrap();
    assert_eq!(case_file(&opts), a);
    assert_eq!(std::fs::metadata(&path).unwrap().modified().unwrap(), written, "reused");
    let mut other = opts.clone();
    other.profile.cases.seed += 1;
    let b = case_file(&other);
    assert_ne!(a.queries, b.queries, "another seed draws other cases");
    let mut unchecked = opts.clone();
    unchecked.profile.cases.held_ends = false;
    let c = case_file(&unchecked);
    assert_eq!(c.held_ends, "not checked");
    assert_eq!(case_file(&opts), a, "redrawn the same with the check back on");
    // A stored case whose end is not a stable rest (lifted 1 cm off the table) is refused,
    // naming the file and the end.
    let mut tampered = a.clone();
    tampered.queries[1].goal.z += 0.01;
    std::fs::write(&path, serde_json::to_string(&tampered).unwrap()).unwrap();
    let err = super::case_file(&opts, &scene, &robot, &seen, &unseen, &grasps, &reach)
        .unwrap_err()
        .to_string();
    assert!(err.contains("tabletop.json") && err.contains("queries[1].goal"), "{err}");
    assert!(err.contains("not a stable rest"), "{err}");
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn the_shortest_length_is_the_least_over_the_methods_that_solved_each_case() {
    let method = |m: Method, records: Vec<CaseRecord>| MethodResults {
        method: m,
        reused: false,
        summary: summarize(&records),
        records,
        plan_check: None,
    };
    let methods = [
        method(Method::PomNetf, vec![rec(0, true, true, 0.1, 1.0), rec(1, true, false, 1.0, 0.0)]),
        method(Method::Jist, vec![rec(0, true, true, 0.1, 0.5), rec(1, true, false, 1.0, 0.0)]),
        method(
            Method::RrtConnect,
            vec![rec(0, true, false, 0.1, 0.0), rec(1, true, true, 1.0, 2.0)],
        ),
    ];
    assert_eq!(shortest_length_mean(&methods), Some((0.5 + 2.0) / 2.0));
    assert_eq!(shortest_length_mean(&methods[..1]), Some(1.0));
    assert_eq!(shortest_length_mean(&[]), None);
}

#[test]
fn in_parallel_gives_every_index_once_in_order_and_names_the_failing_one() {
    let square = |_: &(), i: usize| -> anyhow::Result<usize> { Ok(i * i) };
    let init = || Ok(());
    let one = in_parallel(50, 1, init, square).unwrap();
    assert_eq!(one, (0..50).map(|i| i * i).collect::<Vec<_>>());
    for threads in [2, 4, 100] {
        assert_eq!(in_parallel(50, threads, init, square).unwrap(), one, "{threads} threads");
    }
    assert!(in_parallel(0, 4, init, square).unwrap().is_empty());
    // Each thread builds its own state (a planner need not be shared).
    let built = std::sync::atomic::AtomicUsize::new(0);
    let count = || {
        built.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
        Ok(std::thread::current().id())
    };
    let own = |id: &std::thread::ThreadId, _| Ok(*id == std::thread::current().id());
    assert!(in_parallel(20, 3, count, own).unwrap().into_iter().all(|same| same));
    assert!(built.load(std::sync::atomic::Ordering::Relaxed) <= 3);
    let err = in_parallel(
        30,
        2,
        init,
        |_, i| {
            if i == 17 { anyhow::bail!("broken input") } else { Ok(i) }
        },
    )
    .unwrap_err();
    assert!(format!("{err:#}").contains("case 17: broken input"), "{err:#}");
}
