use super::*;

#[test]
fn the_shipped_profiles_load_and_name_their_file() {
    for name in ["quick", "smoke", "paper"] {
        let p = Profile::resolve(name).unwrap();
        assert_eq!(p.name, name);
        assert_eq!(p.methods, Method::TABLE_I, "{name} runs every row of Table I");
        assert_eq!(p.scenes, ["tabletop", "u_tunnel", "cabinet"]);
        resolve_objects(&p.seen_objects, None).unwrap();
        resolve_objects(&p.unseen_objects, None).unwrap();
    }
    // Step budgets, never a time cap: the same fields on every machine.
    for name in ["quick", "smoke", "paper", "quick-250"] {
        let p = Profile::resolve(name).unwrap();
        assert!(p.train.max_seconds.is_infinite(), "{name} trains to a step budget");
    }
    let quick = Profile::resolve("quick").unwrap();
    let steps = |p: &Profile, v| p.train_config(v).steps;
    assert_eq!(steps(&quick, Variant::PomNetf), steps(&quick, Variant::Ntfields));
    assert!(steps(&quick, Variant::PNtfields) < steps(&quick, Variant::PomNetf));
    let paper = Profile::resolve("paper").unwrap();
    assert_eq!(paper.train_steps, TrainSteps::default(), "paper: every variant the same steps");
    assert_eq!(resolve_objects(&paper.seen_objects, None).unwrap().len(), 45);
    assert_eq!(resolve_objects(&paper.unseen_objects, None).unwrap().len(), 5);
}

#[test]
fn bad_profiles_are_refused_naming_the_file_and_field() {
    let dir = std::env::temp_dir().join(format!("pomnetf-profile-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let text = std::fs::read_to_string(profiles_dir().join("smoke.toml")).unwrap();
    for (from, to, expect) in [
        ("time_limit_s = 20.0", "time_limit_s = 0.0", "planning.time_limit_s"),
        ("unseen_share = 0.25", "unseen_share = 1.5", "cases.unseen_share"),
        ("per_scene = 4", "per_scene = 0", "cases.per_scene"),
        ("\"jist\"]", "\"jist\", \"prm\"]", "methods"),
        ("tuples_per_object = 500", "tuples_per_object = \"many\"", "tuples_per_object"),
        ("[cases]", "[train_steps]\np-ntfields = 0\n\n[cases]", "train_steps.p-ntfields"),
        ("[cases]", "[train_steps]\nprm = 3\n\n[cases]", "prm"),
    ] {
        assert!(text.contains(from), "{from}");
        let path = dir.join("bad.toml");
        std::fs::write(&path, text.replace(from, to)).unwrap();
        let err = format!("{:#}", Profile::load(&path).unwrap_err());
        assert!(err.contains("bad.toml") && err.contains(expect), "{err}");
    }
    let err = format!("{:#}", Profile::resolve("no-such-profile").unwrap_err());
    assert!(err.contains("no-such-profile"), "{err}");
    let err = format!("{:#}", resolve_objects(&["999_nothing".into()], None).unwrap_err());
    assert!(err.contains("999_nothing"), "{err}");
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn methods_parse_their_names() {
    for m in Method::ALL {
        assert_eq!(Method::parse(m.name()), Some(m));
        assert_eq!(serde_json::to_value(m).unwrap(), m.name());
    }
    assert_eq!(Method::parse("prm"), None);
    assert!(Method::PomNetf.variant().is_some() && Method::Jist.variant().is_none());
}

#[test]
fn a_capped_profile_keeps_its_other_sizes_and_its_own_folder() {
    let paper = Profile::resolve("paper").unwrap();
    let capped = paper.capped(Some(20), Some(5)).unwrap();
    assert_eq!(capped.name, "paper-capped");
    for v in [Variant::PomNetf, Variant::PNtfields, Variant::Ntfields] {
        assert_eq!(capped.train_config(v).steps, 20, "{v:?}: equal step budgets");
    }
    assert_eq!(capped.cases.per_scene, 5);
    assert_eq!(capped.data, paper.data);
    assert_eq!(capped.seen_objects, paper.seen_objects);
    let quick = Profile::resolve("quick").unwrap();
    let few = quick.capped(Some(1000), None).unwrap();
    assert_eq!(few.train_config(Variant::PomNetf).steps, 1000);
    assert_eq!(
        few.train_config(Variant::PNtfields).steps,
        quick.train_config(Variant::PNtfields).steps
    );
    assert_eq!(few.cases.per_scene, quick.cases.per_scene);
    let err = format!("{:#}", quick.capped(Some(0), None).unwrap_err());
    assert!(err.contains("steps"), "{err}");
}

#[test]
fn a_run_on_other_meshes_has_its_own_folder() {
    let quick = Profile::resolve("quick").unwrap();
    assert_eq!(run_name(&quick, None), "quick");
    assert_eq!(run_name(&quick, Some(Path::new("../shared/assets/ycb"))), "quick-ycb");
    assert_eq!(run_name(&quick, Some(Path::new("/data/meshes/"))), "quick-meshes");
}
