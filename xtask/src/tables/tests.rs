use super::*;

/// The typed results of a results value.
pub(crate) fn typed(results: &Value) -> Results {
    Results::parse(results).unwrap()
}

/// A small results value: two scenes, two methods of four cases each (three of seen objects).
pub(crate) fn record(sr: f64, time: Option<f64>) -> Value {
    let solved = if time.is_some() { 2 } else { 0 };
    let summary = serde_json::json!({
        "cases": 4, "solved": solved,
        "success_percent": sr,
        "time_mean_s": time, "time_std_s": time.map(|_| 0.01),
        "length_mean_m": time.map(|_| 0.8), "length_std_m": time.map(|_| 0.1),
    });
    // Cases 0-2 seen, 3 unseen; the first `solved` of them solved.
    let records: Vec<Value> = (0..4)
        .map(|i| {
            serde_json::json!({
                "case": i, "seen": i < 3, "solved": i < solved,
                "failure": (i >= solved).then_some(if i == 3 { "time-limit" } else { "no-arm-motion" }),
            })
        })
        .collect();
    let scene = |name: &str| {
        serde_json::json!({
            "scene": name, "cases": 4, "unseen_cases": 1,
            "training": [
                {"method": "pom-netf", "seconds": 288.0, "steps": 3200},
                {"method": "p-ntfields", "seconds": 288.0, "steps": 400},
            ],
            "methods": [
                {"method": "rrt-connect", "summary": summary.clone(), "records": records.clone()},
                {"method": "pom-netf", "summary": summary.clone(), "records": records.clone()},
            ],
        })
    };
    serde_json::json!({
        "schema": 1, "profile": "smoke", "machine": "2 threads", "wall_seconds": 120.0,
        "scenes": [scene("tabletop"), scene("cabinet")],
    })
}

#[test]
fn table1_puts_rows_in_the_papers_order_with_its_figures_beside_ours() {
    let (md, json) = table1(&typed(&record(50.0, Some(0.02)))).unwrap();
    let ours = md.find("| Ours |").unwrap();
    let rrt = md.find("| RRT-Connect |").unwrap();
    assert!(ours < rrt, "{md}");
    assert!(md.contains("Table w/ obs (4 cases)") && md.contains("Cabinet (4 cases)"), "{md}");
    // Ours on tabletop, then the paper's 0.065 ± 0.009 s and 98.8 %; cabinet's 0.048 s.
    assert!(md.contains("0.020 ± 0.010 [0.065 ± 0.009]"), "{md}");
    assert!(md.contains("50.0 [98.8]") && md.contains("[0.048 ± 0.014]"), "{md}");
    assert_eq!(json["rows"][0]["method"], "pom-netf");
    assert_eq!(json["rows"][0]["scenes"][1]["paper"]["sr"], 98.8);
}

#[test]
fn table1_refuses_records_out_of_bounds_or_incomplete() {
    assert!(table1(&typed(&record(101.0, Some(0.02)))).is_err());
    assert!(table1(&typed(&record(50.0, Some(-1.0)))).is_err());
    let (md, _) = table1(&typed(&record(0.0, None))).unwrap();
    assert!(md.contains("| – [0.065 ± 0.009] |"), "no solved case: no time: {md}");
    let mut missing = record(50.0, Some(0.02));
    missing["scenes"][1]["methods"].as_array_mut().unwrap().remove(0);
    let err = format!("{:#}", table1(&typed(&missing)).unwrap_err());
    assert!(err.contains("cabinet") && err.contains("rrt-connect"), "{err}");
    assert!(Results::parse(&serde_json::json!({"scenes": []})).is_err(), "no schema");
    let mut empty = record(50.0, Some(0.02));
    empty["scenes"] = serde_json::json!([]);
    assert!(table1(&typed(&empty)).is_err());
}

#[test]
fn results_of_a_schema_this_xtask_does_not_know_are_refused() {
    let mut rec = record(50.0, Some(0.02));
    rec["schema"] = 2.into();
    let err = format!("{:#}", Results::parse(&rec).unwrap_err());
    assert!(err.contains("`schema` is 2, this xtask reads 1"), "{err}");
    rec.as_object_mut().unwrap().remove("schema");
    let err = format!("{:#}", Results::parse(&rec).unwrap_err());
    assert!(err.contains("`schema` is missing"), "{err}");
}

#[test]
fn table2_gives_measured_hours_steps_and_seconds_per_step_beside_the_papers() {
    let (md, json) = table2(&typed(&record(50.0, Some(0.02)))).unwrap();
    // 288 s = 0.080 h over 3200 steps: 0.09 s a step; the paper's 1.29 h in brackets.
    assert!(
        md.contains("| Ours | 0.080 [1.29]: 3200 steps, 0.0900 s/step | 0.080 [1.38]:"),
        "{md}"
    );
    // P-NTFields: 0.72 s a step over 400 steps; at POM-NeTF's 3200 steps 2304 s = 0.640 h.
    assert!(
        md.contains("| P-NTFields | 0.080 [2.73]: 400 steps, 0.7200 s/step; *derived* at 3200 steps: 0.640 |"),
        "{md}"
    );
    assert!(!md.contains("| NTFields"), "rows without a field are left out: {md}");
    assert!(
        md.contains("- tabletop: P-NTFields / POM-NeTF 8.00 [2.12], NTFields / POM-NeTF –"),
        "{md}"
    );
    let ours = &json["rows"][0]["scenes"][0];
    assert_eq!(ours["steps"], 3200);
    assert_eq!(ours["seconds"], 288.0);
    assert!(ours["derived"].is_null(), "the most steps: nothing derived");
    let p = &json["rows"][1]["scenes"][1];
    assert_eq!(p["derived"]["steps"], 3200);
    assert!((p["derived"]["hours"].as_f64().unwrap() - 0.64).abs() < 1e-12);
    assert_eq!(p["paper_hours"], 2.96);
    assert!(
        (json["per_step_ratios"][0]["p_ntfields_over_pom_netf"].as_f64().unwrap() - 8.0).abs()
            < 1e-12
    );
}

#[test]
fn table2_refuses_a_training_without_steps_naming_the_field() {
    let mut rec = record(50.0, Some(0.02));
    rec["scenes"][1]["training"][1]["steps"] = 0.into();
    let err = format!("{:#}", table2(&typed(&rec)).unwrap_err());
    assert!(err.contains("cabinet") && err.contains("training[1].steps"), "{err}");
    rec["scenes"][1]["training"][1]["seconds"] = Value::Null;
    let err = format!("{:#}", table2(&typed(&rec)).unwrap_err());
    assert!(err.contains("training[1].seconds"), "{err}");
}
