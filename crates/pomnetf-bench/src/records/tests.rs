use pomnetf_geometry::math::Real;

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
