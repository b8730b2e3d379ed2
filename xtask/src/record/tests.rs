use std::time::Duration;

use super::*;

/// A record of the tables' small results value, at a made-up commit.
pub(crate) fn fixture() -> Record {
    let prov = Provenance {
        commit: "0123456789abcdef0123456789abcdef01234567".into(),
        dirty: Some(false),
        date: "2026-12-18T10:50:15Z".into(),
        command: "cargo xtask reproduce-table1 --profile smoke".into(),
        note: None,
    };
    build(crate::tables::tests::record(50.0, Some(0.02)), prov).unwrap()
}

#[track_caller]
fn check_utc(secs: u64, expect: &str) {
    assert_eq!(utc_iso8601(UNIX_EPOCH + Duration::from_secs(secs)), expect);
}

#[test]
fn utc_dates_are_iso_8601() {
    check_utc(0, "1970-01-01T00:00:00Z");
    check_utc(951_782_400, "2000-02-29T00:00:00Z");
    check_utc(1_797_591_015, "2026-12-18T10:50:15Z");
    check_utc(4_102_444_799, "2099-12-31T23:59:59Z");
}

#[test]
fn dates_are_checked() {
    for ok in ["2026-12-18", "2026-12-18T10:50:15Z", "2028-02-29", "2000-02-29T23:59:59Z"] {
        assert!(check_date(ok).is_ok(), "{ok}");
    }
    for bad in [
        "2026-13-01",
        "2026-02-29",
        "2026-12-00",
        "26-12-18",
        "2026-12-18 10:50:15",
        "2026-12-18T10:50:15",
        "2026-12-18T24:00:00Z",
        "2026-12-18T10:50Z",
        "yesterday",
    ] {
        assert!(check_date(bad).is_err(), "{bad}");
    }
}

#[test]
fn command_lines_read_back_as_the_same_words() {
    let words = ["cargo", "xtask", "reproduce-table1", "--scenes=a,b", "--note", "it's so", ""];
    let words: Vec<String> = words.map(String::from).to_vec();
    assert_eq!(
        shell_words(&words),
        r#"cargo xtask reproduce-table1 --scenes=a,b --note 'it'\''s so' ''"#
    );
}

#[test]
fn records_round_trip_and_carry_the_results_whole() {
    let rec = fixture();
    assert_eq!(rec.profile, "smoke");
    assert_eq!(rec.machine, "2 threads");
    assert_eq!(rec.wall_seconds, 120.0);
    assert_eq!(rec.results, crate::tables::tests::record(50.0, Some(0.02)));
    let dir = scratch_dir("round-trip");
    let path = dir.join("r.json");
    write(&path, &rec).unwrap();
    assert_eq!(read(&path).unwrap(), rec);
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn records_refuse_what_they_do_not_hold_naming_the_field() {
    let mut results = crate::tables::tests::record(50.0, Some(0.02));
    results.as_object_mut().unwrap().remove("machine");
    let prov = Provenance { note: None, ..provenance() };
    let err = format!("{:#}", build(results, prov).unwrap_err());
    assert!(err.contains("`machine`"), "{err}");
    let bad_date = Provenance { date: "18.12.2026".into(), ..provenance() };
    let err = format!("{:#}", build(fixture().results, bad_date).unwrap_err());
    assert!(err.contains("`date`"), "{err}");
    for (field, edit) in [
        ("`schema`", (|r: &mut Record| r.schema = 2) as fn(&mut Record)),
        ("`commit`", |r| r.commit = "a0a5617".into()),
        ("`machine`", |r| r.machine = "a GPU".into()),
        ("`wall_seconds`", |r| r.wall_seconds = 1.0),
        ("`results`", |r| r.results["scenes"] = serde_json::json!([])),
    ] {
        let mut rec = fixture();
        edit(&mut rec);
        let err = format!("{:#}", check(&rec).unwrap_err());
        assert!(err.contains(field), "{field}: {err}");
    }
    let dir = scratch_dir("unknown-key");
    let path = dir.join("r.json");
    let mut value = serde_json::to_value(fixture()).unwrap();
    value["extra"] = 1.into();
    std::fs::write(&path, value.to_string()).unwrap();
    let err = format!("{:#}", read(&path).unwrap_err());
    assert!(err.contains("r.json") && err.contains("extra"), "{err}");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn records_are_read_sorted_by_file_name_json_only() {
    let root = scratch_dir("read-all");
    let dir = root.join(RECORDS_DIR);
    std::fs::create_dir_all(&dir).unwrap();
    let mut second = fixture();
    second.note = Some("second".into());
    write(&dir.join("b.json"), &second).unwrap();
    write(&dir.join("a.json"), &fixture()).unwrap();
    std::fs::write(dir.join("notes.txt"), "not a record").unwrap();
    let all = read_all(&root).unwrap();
    let names: Vec<&str> = all.iter().map(|(n, _)| n.as_str()).collect();
    assert_eq!(names, ["data/results/a.json", "data/results/b.json"]);
    assert_eq!(all[1].1.note.as_deref(), Some("second"));
    std::fs::write(dir.join("c.json"), "{").unwrap();
    let err = format!("{:#}", read_all(&root).unwrap_err());
    assert!(err.contains("c.json"), "{err}");
    std::fs::remove_dir_all(&root).unwrap();
}

#[test]
fn a_dirty_tree_is_refused_unless_allowed_and_the_records_folder_does_not_count() {
    let root = scratch_dir("git");
    let git = |args: &[&str]| {
        let out = Command::new("git")
            .current_dir(&root)
            .args(["-c", "user.name=xtask", "-c", "user.email=xtask@localhost"])
            .args(args)
            .output()
            .unwrap();
        assert!(out.status.success(), "git {args:?}: {}", String::from_utf8_lossy(&out.stderr));
    };
    std::fs::create_dir_all(root.join(RECORDS_DIR)).unwrap();
    std::fs::write(root.join("code.rs"), "1").unwrap();
    std::fs::write(root.join(RECORDS_DIR).join("r.json"), "{}").unwrap();
    git(&["init", "-q"]);
    git(&["add", "code.rs", "data/results/r.json"]);
    git(&["commit", "-q", "-m", "start"]);
    let args: Vec<String> = ["reproduce-table1", "--record", "x.json"].map(String::from).to_vec();
    let clean = Provenance::of_checkout(&root, &args, false, None).unwrap();
    assert_eq!(clean.dirty, Some(false));
    assert_eq!(clean.commit.len(), 40);
    assert_eq!(clean.command, "cargo xtask reproduce-table1 --record x.json");
    check_date(&clean.date).unwrap();
    // A changed record and an untracked file leave the tree clean.
    std::fs::write(root.join(RECORDS_DIR).join("r.json"), "{ }").unwrap();
    std::fs::write(root.join("new.rs"), "2").unwrap();
    assert_eq!(Provenance::of_checkout(&root, &args, false, None).unwrap().dirty, Some(false));
    std::fs::write(root.join("code.rs"), "3").unwrap();
    let err = format!("{:#}", Provenance::of_checkout(&root, &args, false, None).unwrap_err());
    assert!(err.contains("code.rs") && err.contains("--allow-dirty"), "{err}");
    let dirty = Provenance::of_checkout(&root, &args, true, Some("n".into())).unwrap();
    assert_eq!(dirty.dirty, Some(true));
    assert_eq!(dirty.commit, clean.commit);
    std::fs::remove_dir_all(&root).unwrap();
}

fn provenance() -> Provenance {
    Provenance {
        commit: "0123456789abcdef0123456789abcdef01234567".into(),
        dirty: Some(false),
        date: "2026-12-18".into(),
        command: "cargo xtask reproduce-table1".into(),
        note: None,
    }
}

/// An empty folder of its own for one test.
fn scratch_dir(name: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("xtask-record-{}-{name}", std::process::id()));
    if dir.exists() {
        std::fs::remove_dir_all(&dir).unwrap();
    }
    std::fs::create_dir_all(&dir).unwrap();
    dir
}
