use super::*;

fn record(sr: f64, time: Option<f64>) -> Value {
    let summary = serde_json::json!({
        "cases": 4, "solved": if time.is_some() { 2 } else { 0 },
        "success_percent": sr,
        "time_mean_s": time, "time_std_s": time.map(|_| 0.01),
        "length_mean_m": time.map(|_| 0.8), "length_std_m": time.map(|_| 0.1),
    });
    let scene = |name: &str| {
        serde_json::json!({
            "scene": name, "cases": 4, "unseen_cases": 1,
            "training": [{"method": "pom-netf", "seconds": 290.0, "steps": 3000}],
            "methods": [
                {"method": "rrt-connect", "summary": summary.clone()},
                {"method": "pom-netf", "summary": summary.clone()},
            ],
        })
    };
    serde_json::json!({
        "profile": "smoke", "machine": "2 threads", "wall_seconds": 120.0,
        "scenes": [scene("tabletop"), scene("cabinet")],
    })
}

#[test]
fn table1_puts_rows_in_the_papers_order_with_its_figures_beside_ours() {
    let (md, json) = table1(&record(50.0, Some(0.02))).unwrap();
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
    assert!(table1(&record(101.0, Some(0.02))).is_err());
    assert!(table1(&record(50.0, Some(-1.0))).is_err());
    let (md, _) = table1(&record(0.0, None)).unwrap();
    assert!(md.contains("| – [0.065 ± 0.009] |"), "no solved case: no time: {md}");
    let mut missing = record(50.0, Some(0.02));
    missing["scenes"][1]["methods"].as_array_mut().unwrap().remove(0);
    let err = format!("{:#}", table1(&missing).unwrap_err());
    assert!(err.contains("cabinet") && err.contains("rrt-connect"), "{err}");
    assert!(table1(&serde_json::json!({"scenes": []})).is_err());
}

#[test]
fn table2_gives_hours_beside_the_papers() {
    let (md, json) = table2(&record(50.0, Some(0.02))).unwrap();
    assert!(md.contains("| Ours | 0.081 [1.29] | 0.081 [1.38] |"), "{md}");
    assert!(!md.contains("P-NTFields"), "rows without a field are left out: {md}");
    assert_eq!(json["rows"][0]["scenes"][0]["steps"], 3000);
}
