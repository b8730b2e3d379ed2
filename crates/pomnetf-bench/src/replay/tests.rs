use pomnetf_plan::Timings;

use super::*;
use pomnetf_geometry::progress::Silent;

use crate::records::Results;
use crate::reproduce::{RunOptions, run};

/// The smoke profile's sizes on one scene, with one sampling method and one field method
/// (a field of 5 steps: its cases fail), and a 5 s limit: the solved case takes a fraction of
/// a second, a case cut at the limit is not replayed.
fn tiny_profile() -> Profile {
    let mut profile = Profile::resolve("smoke").unwrap();
    profile.name = "replay-test".into();
    profile.scenes = vec!["tabletop".into()];
    profile.methods = vec![Method::Jist, Method::PomNetf];
    profile.unseen_objects = Vec::new();
    profile.cases.per_scene = 3;
    profile.data.tuples_per_object = 200;
    profile.train.steps = 5;
    // A safety net only: the work budgets decide, so a loaded machine gets the same outcomes.
    profile.planning.time_limit_s = 120.0;
    profile
}

fn run_pipeline(profile: &Profile, run_dir: &Path) -> Results {
    let opts = RunOptions {
        profile: profile.clone(),
        scenes: None,
        methods: None,
        out_dir: run_dir.to_path_buf(),
        objects_dir: None,
        train_only: false,
        check_plans: false,
    };
    run(&opts, &Silent).unwrap()
}

fn options(profile: &Profile, run_dir: &Path, case: usize, method: Method) -> ReplayOptions {
    ReplayOptions {
        profile: profile.clone(),
        run_dir: run_dir.to_path_buf(),
        objects_dir: None,
        cases_file: run_dir.join("cases/tabletop.json"),
        case,
        method: Some(method),
    }
}

/// A plan without its wall-clock timings (everything else is the planner's deterministic
/// work).
fn untimed(plan: &Plan) -> Plan {
    let mut res = plan.clone();
    res.stats.timings = Timings::default();
    res
}

#[track_caller]
fn check_error(opts: &ReplayOptions, want: &[&str]) {
    let err = format!("{:#}", replay(opts).unwrap_err());
    for w in want {
        assert!(err.contains(w), "the error should name `{w}`: {err}");
    }
}

#[test]
fn a_replay_plans_a_stored_case_as_the_table_planned_it() {
    let dir = tempfile::tempdir().unwrap();
    let profile = tiny_profile();
    let run_dir = dir.path().join(&profile.name);
    let results = run_pipeline(&profile, &run_dir);
    let methods = &results.scenes[0].methods;
    let jist = methods.iter().find(|m| m.method == Method::Jist).unwrap();
    let solved = jist.records.iter().find(|r| r.solved).expect("jist solves a tiny case");

    // The solved case: the same record and the same plan, but for its timings.
    let res = replay(&options(&profile, &run_dir, solved.case, Method::Jist)).unwrap();
    assert_eq!((res.scene.as_str(), res.method), ("tabletop", Method::Jist));
    let Stored::Found { value: stored, differing_inputs, .. } = &res.stored else {
        panic!("the run's record: {:?}", res.stored);
    };
    assert_eq!(stored, solved);
    assert!(differing_inputs.is_empty(), "the table's inputs: {differing_inputs:?}");
    assert_eq!(res.record_agrees(), Some(true), "{:?}\n{stored:?}", res.record);
    assert_eq!(res.plan_agrees(), Some(true));
    assert_eq!(res.agrees(), Some(true));
    let stored_plan = res.stored_plan.value().expect("the run stored the plan");
    let plan = res.outcome.plan().expect("solved again");
    assert_eq!(untimed(plan), untimed(stored_plan));

    // A field method: the same checkpoint, limits and cases as the table's (the same key); its
    // cases that the table did not solve have no stored plan.
    let field = methods.iter().find(|m| m.method == Method::PomNetf).unwrap();
    let res = replay(&options(&profile, &run_dir, 0, Method::PomNetf)).unwrap();
    let Stored::Found { value: stored, differing_inputs, .. } = &res.stored else {
        panic!("the run's record: {:?}", res.stored);
    };
    assert_eq!(stored, &field.records[0]);
    assert!(differing_inputs.is_empty(), "the table's inputs: {differing_inputs:?}");
    if !stored.solved {
        assert!(res.stored_plan.value().is_none());
    }
    eprintln!("pom-netf case 0: the run {stored:?}, the replay {:?}", res.record);

    // Bad input: errors naming the argument.
    let opts = options(&profile, &run_dir, 0, Method::Jist);
    check_error(
        &ReplayOptions { case: 3, ..opts.clone() },
        &["--case", "tabletop.json:3", "3 cases"],
    );
    check_error(
        &ReplayOptions { method: Some(Method::RrtConnect), ..opts.clone() },
        &["--method rrt-connect", "does not run it"],
    );
    let mut other = profile.clone();
    other.cases.seed += 1;
    check_error(
        &ReplayOptions { profile: other, ..opts.clone() },
        &["--profile replay-test", "tabletop.json", "settings.seed (1, 2)"],
    );
    let mut other = profile.clone();
    other.name = "quick".into();
    other.cases.per_scene = 10;
    check_error(
        &ReplayOptions { profile: other, ..opts.clone() },
        &["--profile quick", "settings.per_scene (3, 10)", "--profile replay-test?"],
    );
    let mut other = profile.clone();
    other.scenes = vec!["cabinet".into()];
    check_error(&ReplayOptions { profile: other, ..opts.clone() }, &["scene `tabletop`"]);
    check_error(
        &ReplayOptions { cases_file: run_dir.join("cases/nothing.json"), ..opts.clone() },
        &["--case", "nothing.json"],
    );

    // Missing artefacts: the file named, and the command that makes it; nothing computed.
    let bare = dir.path().join("bare");
    std::fs::create_dir_all(bare.join("cases")).unwrap();
    std::fs::copy(run_dir.join("cases/tabletop.json"), bare.join("cases/tabletop.json")).unwrap();
    let in_bare = |method| ReplayOptions {
        run_dir: bare.clone(),
        cases_file: bare.join("cases/tabletop.json"),
        ..options(&profile, &run_dir, 0, method)
    };
    let rerun = "run `cargo xtask reproduce-table1 --profile replay-test` first";
    check_error(&in_bare(Method::Jist), &["reach-tabletop-panda.bin", rerun]);
    copy_dir(&run_dir.join("cache/reach"), &bare.join("cache/reach"));
    check_error(&in_bare(Method::Jist), &["061_foam_brick.grasps.json", rerun]);
    copy_dir(&run_dir.join("cache/grasps"), &bare.join("cache/grasps"));
    check_error(&in_bare(Method::PomNetf), &["tabletop-pom-netf/field.toml", rerun]);
    let res = replay(&in_bare(Method::Jist)).unwrap();
    assert!(matches!(res.stored, Stored::Missing { .. }));
    assert_eq!(res.agrees(), None, "nothing stored to agree with");
    assert!(!bare.join("fields").exists() && !bare.join("results").exists());
}

fn copy_dir(from: &Path, to: &Path) {
    std::fs::create_dir_all(to).unwrap();
    for entry in std::fs::read_dir(from).unwrap() {
        let path = entry.unwrap().path();
        std::fs::copy(&path, to.join(path.file_name().unwrap())).unwrap();
    }
}

#[test]
fn case_and_method_arguments_are_checked() {
    let (file, index) = parse_case("target/pomnetf/quick/cases/tabletop.json:12").unwrap();
    assert_eq!(
        (file.as_path(), index),
        (Path::new("target/pomnetf/quick/cases/tabletop.json"), 12)
    );
    assert_eq!(parse_case("C:/runs/cases/cabinet.json:0").unwrap().1, 0);
    let err = |arg: &str| parse_case(arg).unwrap_err().to_string();
    let e = err("cases/tabletop.json");
    assert!(e.contains("--case cases/tabletop.json") && e.contains("<cases file>:<index>"), "{e}");
    let e = err("cases/tabletop.json:three");
    assert!(e.contains("`three` is not a case index"), "{e}");
    assert!(err("cases/tabletop.json:-1").contains("`-1` is not a case index"));
    assert!(err(":4").contains("no cases file"));
    assert_eq!(parse_method("rrt-connect").unwrap(), Method::RrtConnect);
    let e = parse_method("rrt").unwrap_err().to_string();
    assert!(e.contains("--method rrt: not a method") && e.contains("pom-netf"), "{e}");
}
