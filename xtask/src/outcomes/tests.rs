use serde_json::Value;

use super::*;
use crate::tables::tests::{record, typed};

#[test]
fn outcomes_give_seen_and_unseen_sr_and_failures_by_kind_from_the_records() {
    let md = outcomes(&typed(&record(50.0, Some(0.02)))).unwrap();
    // Seen cases 0-2, two solved; the unseen case 3 failed on the time limit.
    assert!(md.contains("| Table w/ obs (3 seen / 1 unseen) |"), "{md}");
    assert!(md.contains("| Ours | 66.7 / 0.0 | 66.7 / 0.0 |"), "{md}");
    assert!(md.contains("| RRT-Connect | no-arm-motion 1, time-limit 1 |"), "{md}");
    let md = outcomes(&typed(&record(0.0, None))).unwrap();
    assert!(md.contains("| Ours | no-arm-motion 3, time-limit 1 |"), "{md}");
}

#[test]
fn outcomes_refuse_a_summary_the_records_do_not_give() {
    let mut rec = record(50.0, Some(0.02));
    rec["scenes"][0]["methods"][1]["summary"]["success_percent"] = 75.0.into();
    let err = format!("{:#}", outcomes(&typed(&rec)).unwrap_err());
    assert!(err.contains("tabletop pom-netf") && err.contains("summary.success_percent"), "{err}");
    let mut rec = record(50.0, Some(0.02));
    rec["scenes"][0]["methods"][0]["records"][2]["seen"] = Value::Null;
    let err = format!("{:#}", outcomes(&typed(&rec)).unwrap_err());
    assert!(err.contains("records[2].seen"), "{err}");
}

#[test]
fn plan_checks_total_per_scene_and_list_violations() {
    let mut rec = record(50.0, Some(0.02));
    assert_eq!(plan_checks(&typed(&rec)).unwrap(), None, "no method checked");
    let check = |plans: u64, ours: Vec<&str>, real: Option<Vec<&str>>| {
        serde_json::json!({
            "plans": plans, "with_regrasp": 1, "samples": 100, "ours": ours, "real": real,
            "seconds": 0.5,
        })
    };
    rec["scenes"][0]["methods"][0]["plan_check"] = check(2, vec![], Some(vec![]));
    rec["scenes"][0]["methods"][1]["plan_check"] = check(2, vec!["3: too close"], Some(vec![]));
    rec["scenes"][1]["methods"][1]["plan_check"] = check(2, vec![], None);
    let md = plan_checks(&typed(&rec)).unwrap().unwrap();
    assert!(
        md.contains(
            "- tabletop: 4 plans of 4 solved cases (2 with a regrasp), 200 configurations with \
             our Panda; violations: 1 with our Panda, 0 with the real Panda's meshes; 1.0 s."
        ),
        "{md}"
    );
    assert!(md.contains("(1 of 1 method results not checked with them)"), "{md}");
    assert!(md.contains("- all scenes: 6 plans of 6 solved cases"), "{md}");
    assert!(md.contains("- tabletop pom-netf (our Panda): 3: too close"), "{md}");
    rec["scenes"][1]["methods"][1]["plan_check"]["samples"] = Value::Null;
    let err = format!("{:#}", plan_checks(&typed(&rec)).unwrap_err());
    assert!(err.contains("cabinet") && err.contains("methods[1].plan_check.samples"), "{err}");
}
