//! `pomnetf plan --case`: a case of a reproduce run replayed beside the run's record.

use pomnetf_bench::Method;
use pomnetf_bench::profile::Profile;
use pomnetf_bench::reproduce::{RunOptions, run};

use super::{check_error, ok_json};

/// A reproduce run of one sampling method on two tabletop cases (no field to train, a 5 s
/// limit: the solved case takes a fraction of a second) in `<out>/<profile name>`; the
/// profile's TOML file.
fn tiny_run(out: &std::path::Path) -> (Profile, String) {
    let mut profile = Profile::resolve("smoke").unwrap();
    profile.name = "plan-case-test".into();
    profile.scenes = vec!["tabletop".into()];
    profile.methods = vec![Method::Jist];
    profile.unseen_objects = Vec::new();
    profile.cases.per_scene = 2;
    // A safety net only: the work budgets decide, so a loaded machine gets the same outcomes.
    profile.planning.time_limit_s = 120.0;
    let opts = RunOptions {
        profile: profile.clone(),
        scenes: None,
        methods: None,
        out_dir: out.join(&profile.name),
        objects_dir: None,
        train_only: false,
        check_plans: false,
    };
    run(&opts, &pomnetf_geometry::progress::Silent).unwrap();
    let file = out.join("plan-case-test.toml");
    std::fs::write(&file, toml::to_string(&profile).unwrap()).unwrap();
    (profile, file.to_str().unwrap().to_string())
}

#[test]
fn plan_case_replays_a_stored_case_and_says_whether_it_agrees() {
    let dir = tempfile::tempdir().unwrap();
    let (profile, profile_file) = tiny_run(dir.path());
    let run_dir = dir.path().join(&profile.name);
    let cases = run_dir.join("cases/tabletop.json");
    let out = dir.path().join("replayed.json");
    let out_dir = dir.path().to_str().unwrap();
    let case = |i: usize| format!("{}:{i}", cases.display());
    let stored_plans = run_dir.join("plans/tabletop-jist");
    let solved: usize = std::fs::read_dir(&stored_plans)
        .unwrap()
        .filter_map(|e| e.unwrap().path().file_stem()?.to_str()?.parse().ok())
        .min()
        .expect("jist solves a tiny case");
    let summary = ok_json(&[
        "plan",
        "--case",
        &case(solved),
        "--profile",
        &profile_file,
        "--out-dir",
        out_dir,
        "--output",
        out.to_str().unwrap(),
    ]);
    assert_eq!(summary["method"], "jist", "the profile's first: {summary}");
    assert_eq!((&summary["scene"], &summary["case"]), (&"tabletop".into(), &solved.into()));
    assert_eq!(summary["replayed"]["solved"], true, "{summary}");
    assert_eq!(summary["stored"]["solved"], true, "{summary}");
    assert_eq!(summary["stored"]["differing_inputs"], serde_json::json!([]), "{summary}");
    assert_eq!(summary["agree"], true, "{summary}");
    assert_eq!(summary["plan"]["agree"], true, "{summary}");
    assert_eq!(summary["replayed"]["length_m"], summary["stored"]["length_m"]);
    assert_eq!(summary["plan"]["segments"]["replayed"], summary["plan"]["segments"]["stored"]);
    assert_eq!(summary["out"], out.to_str().unwrap());
    // The replayed plan and the stored one draw.
    let stored = stored_plans.join(format!("{solved}.json"));
    for (plan, picture) in [(&out, "replayed.png"), (&stored, "stored.png")] {
        let picture = dir.path().join(picture);
        let drawn = ok_json(&[
            "render",
            "plan",
            "--plan",
            plan.to_str().unwrap(),
            "--out",
            picture.to_str().unwrap(),
        ]);
        assert_eq!(drawn["scene"], "tabletop");
        assert!(std::fs::metadata(&picture).unwrap().len() > 0);
    }

    // Bad input names the argument.
    let bare = dir.path().join("bare");
    let bare = bare.to_str().unwrap();
    let check = |case: &str, profile: &str, out_dir: &str, more: &[&str], want: &[&str]| {
        let args = ["plan", "--case", case, "--profile", profile, "--out-dir", out_dir];
        check_error(&[&args[..], more].concat(), want);
    };
    check(&case(2), &profile_file, out_dir, &[], &["--case", "tabletop.json:2", "2 cases"]);
    check(
        &case(0),
        &profile_file,
        out_dir,
        &["--method", "ntfields"],
        &["--method ntfields", "does not run it"],
    );
    check(
        &case(0),
        "quick",
        out_dir,
        &[],
        &["--profile quick", "tabletop.json", "--profile plan-case-test?"],
    );
    check(
        &case(0),
        &profile_file,
        bare,
        &[],
        &["reach-tabletop-panda.bin", "cargo xtask reproduce-table1 --profile plan-case-test"],
    );
}

#[test]
fn plan_case_arguments_are_checked() {
    check_error(&["plan", "--case", "cases/tabletop.json"], &["--case", "<cases file>:<index>"]);
    check_error(&["plan", "--case", "cases/tabletop.json:x"], &["`x` is not a case index"]);
    check_error(
        &["plan", "--case", "cases/tabletop.json:0", "--method", "prm"],
        &["--method prm: not a method", "rrt-connect"],
    );
    check_error(
        &["plan", "--case", "cases/tabletop.json:0", "--profile", "nothing"],
        &["--profile nothing"],
    );
    check_error(
        &["plan", "--case", "nothing/tabletop.json:0", "--profile", "smoke"],
        &["--case nothing/tabletop.json:0", "cannot read the cases file"],
    );
    // An ad-hoc query's flags do not mix with --case; the replay's need it.
    check_error(
        &["plan", "--case", "cases/tabletop.json:0", "--scene", "tabletop"],
        &["--scene", "--case"],
    );
    check_error(&["plan", "--method", "jist", "--scene", "tabletop"], &["--case"]);
}
