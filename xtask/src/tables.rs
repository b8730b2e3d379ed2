//! Tables I and II from a `pomnetf-bench` record, with the paper's figures beside ours.

use std::fmt::Write as _;

use anyhow::{Context, bail};
use serde::Serialize;
use serde_json::Value;

use crate::results::{MethodResults, Results, SceneResults};

/// The scenes of the paper's tables: our name, the paper's column title.
pub(crate) const SCENES: [(&str, &str); 3] =
    [("tabletop", "Table w/ obs"), ("u_tunnel", "U-shaped Tunnel"), ("cabinet", "Cabinet")];

/// One cell group of the paper's Table I: Time (s) mean, std; Length (m) mean, std; SR (%).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub(crate) struct PaperCell {
    /// Time mean, s.
    pub(crate) time: f64,
    /// Time std, s.
    pub(crate) time_std: f64,
    /// Length mean, m.
    pub(crate) length: f64,
    /// Length std, m.
    pub(crate) length_std: f64,
    /// SR, percent.
    pub(crate) sr: f64,
}

const fn cell(time: f64, time_std: f64, length: f64, length_std: f64, sr: f64) -> PaperCell {
    PaperCell { time, time_std, length, length_std, sr }
}

/// The paper's rows, one per method of its Table I: our method name (pomnetf-bench's
/// `Method::name`, as the records name it), the paper's row title and, for a field method, its
/// Table II training hours (columns as [`SCENES`]). The rows of our tables are the methods of
/// the record, in this order (others after, under their own names).
pub(crate) const PAPER_ROWS: [(&str, &str, Option<[f64; 3]>); 5] = [
    ("pom-netf", "Ours", Some([1.29, 1.33, 1.38])),
    ("p-ntfields", "P-NTFields", Some([2.73, 2.59, 2.96])),
    ("ntfields", "NTFields", Some([1.30, 1.31, 1.34])),
    ("rrt-connect", "RRT-Connect", None),
    ("jist", "JIST-Based", None),
];

/// The paper's Table I, rows as [`PAPER_ROWS`], columns as [`SCENES`].
pub(crate) const PAPER_TABLE1: [[PaperCell; 3]; 5] = [
    [
        cell(0.065, 0.009, 1.153, 0.121, 98.8),
        cell(0.065, 0.053, 1.704, 1.683, 94.4),
        cell(0.048, 0.014, 0.819, 0.227, 98.8),
    ],
    [
        cell(0.066, 0.008, 1.144, 0.115, 98.4),
        cell(0.067, 0.024, 1.789, 1.712, 94.2),
        cell(0.052, 0.015, 0.831, 0.227, 99.2),
    ],
    [
        cell(0.074, 0.012, 1.196, 0.124, 96.8),
        cell(0.074, 0.095, 1.811, 2.046, 87.6),
        cell(0.062, 0.018, 0.913, 0.308, 99.2),
    ],
    [
        cell(0.340, 0.720, 2.961, 1.813, 98.4),
        cell(0.821, 3.121, 3.537, 3.213, 92.0),
        cell(0.153, 0.170, 1.420, 0.408, 97.2),
    ],
    [
        cell(0.530, 0.944, 3.360, 1.945, 100.0),
        cell(1.206, 4.186, 3.819, 3.452, 97.2),
        cell(0.235, 2.947, 1.503, 0.546, 100.0),
    ],
];

/// A row of the paper's tables ([`PAPER_ROWS`] and [`PAPER_TABLE1`] together).
#[derive(Debug, Clone, Copy)]
pub(crate) struct PaperRow {
    /// Our name of the method.
    pub(crate) method: &'static str,
    /// The paper's row title.
    pub(crate) title: &'static str,
    /// Its Table I cells, columns as [`SCENES`].
    pub(crate) table1: [PaperCell; 3],
    /// Its Table II training hours, columns as [`SCENES`] (field methods).
    pub(crate) hours: Option<[f64; 3]>,
}

/// The paper's rows, in its order.
fn paper_rows() -> impl Iterator<Item = PaperRow> {
    PAPER_ROWS.iter().zip(PAPER_TABLE1).map(|(&(method, title, hours), table1)| PaperRow {
        method,
        title,
        table1,
        hours,
    })
}

fn scene_index(name: &str) -> Option<usize> {
    SCENES.iter().position(|(s, _)| *s == name)
}

/// The paper's row of a method, if any.
fn paper_row(name: &str) -> Option<PaperRow> {
    paper_rows().find(|r| r.method == name)
}

/// A method's row title: the paper's, else its own name.
fn row_title(name: &str) -> &str {
    paper_row(name).map_or(name, |r| r.title)
}

/// A scene's column title: the paper's, else its own name.
fn scene_title(name: &str) -> &str {
    scene_index(name).map_or(name, |i| SCENES[i].1)
}

/// The record's scenes, at least one.
fn scenes_of(results: &Results) -> anyhow::Result<&[SceneResults]> {
    if results.scenes.is_empty() {
        bail!("the record has no scenes");
    }
    Ok(&results.scenes)
}

/// The names in `names` once each, in the paper's row order (others last).
fn in_paper_order<'a>(names: impl Iterator<Item = &'a str>) -> Vec<String> {
    let mut methods: Vec<String> = Vec::new();
    for name in names {
        if !methods.iter().any(|x| x == name) {
            methods.push(name.to_string());
        }
    }
    methods.sort_by_key(|m| PAPER_ROWS.iter().position(|r| r.0 == m).unwrap_or(usize::MAX));
    methods
}

/// The methods planned in any scene, in the paper's row order (others last).
fn methods_of(scenes: &[SceneResults]) -> Vec<String> {
    in_paper_order(scenes.iter().flat_map(|s| s.methods.iter().map(|m| m.method.as_str())))
}

/// A scene's results of one method.
fn method_in<'a>(scene: &'a SceneResults, method: &str) -> Option<&'a MethodResults> {
    scene.methods.iter().find(|m| m.method == method)
}

fn pm(mean: Option<f64>, std: Option<f64>, digits: usize) -> String {
    match (mean, std) {
        (Some(m), Some(s)) => format!("{m:.digits$} ± {s:.digits$}"),
        _ => "–".into(),
    }
}

/// Table I as Markdown (under its own heading) and as JSON; see [`table1_body`].
pub(crate) fn table1(results: &Results) -> anyhow::Result<(String, Value)> {
    let (body, json) = table1_body(results)?;
    let (profile, machine) = (&results.profile, &results.machine);
    Ok((format!("## Table I ({profile} profile, {machine})\n\n{body}"), json))
}

/// Table I without a heading, with the case statistics and the run's wall time below it, as
/// Markdown and as JSON (ours and the paper's per method and scene); checks the record's
/// structure and sanity bounds on the way (every method of the record present in every scene,
/// SR in [0, 100], times and lengths of solved plans positive and finite).
pub(crate) fn table1_body(results: &Results) -> anyhow::Result<(String, Value)> {
    let scenes = scenes_of(results)?;
    let methods = methods_of(scenes);
    let mut md = String::new();
    let mut header = "| Method |".to_string();
    let mut rule = "|---|".to_string();
    for s in scenes {
        let title = scene_title(&s.scene);
        write!(header, " {title} ({} cases): Time (s) | Length (m) | SR (%) |", s.cases).ok();
        rule.push_str("---|---|---|");
    }
    writeln!(md, "{header}\n{rule}").ok();
    let mut json_rows = Vec::new();
    for method in &methods {
        let row_title = row_title(method);
        let mut line = format!("| {row_title} |");
        let mut json_cells = Vec::new();
        for s in scenes {
            let scene = s.scene.as_str();
            let m = method_in(s, method)
                .with_context(|| format!("{scene}: no results for {method}"))?;
            let sum = &m.summary;
            let sr = sum
                .success_percent
                .with_context(|| format!("{scene} {method}: no success_percent"))?;
            if !(0.0..=100.0).contains(&sr) {
                bail!("{scene} {method}: SR {sr} outside [0, 100]");
            }
            for (key, value) in
                [("time_mean_s", sum.time_mean_s), ("length_mean_m", sum.length_mean_m)]
            {
                match value {
                    Some(v) if !(v.is_finite() && v > 0.0) => {
                        bail!("{scene} {method}: {key} = {v} is not positive")
                    }
                    None if sum.solved > 0 => bail!("{scene} {method}: {key} missing"),
                    _ => {}
                }
            }
            let paper = match (paper_row(method), scene_index(scene)) {
                (Some(r), Some(c)) => Some(r.table1[c]),
                _ => None,
            };
            let ours_t = pm(sum.time_mean_s, sum.time_std_s, 3);
            let ours_l = pm(sum.length_mean_m, sum.length_std_m, 3);
            let (pt, pl, psr) = match paper {
                Some(p) => (
                    format!(" [{:.3} ± {:.3}]", p.time, p.time_std),
                    format!(" [{:.3} ± {:.3}]", p.length, p.length_std),
                    format!(" [{:.1}]", p.sr),
                ),
                None => (String::new(), String::new(), String::new()),
            };
            write!(line, " {ours_t}{pt} | {ours_l}{pl} | {sr:.1}{psr} |").ok();
            json_cells.push(serde_json::json!({
                "scene": scene,
                "ours": sum,
                "paper": paper,
            }));
        }
        writeln!(md, "{line}").ok();
        json_rows
            .push(serde_json::json!({ "method": method, "row": row_title, "scenes": json_cells }));
    }
    writeln!(
        md,
        "\nOurs first, the paper's in brackets (RTX 3090 with a 16-thread i7). Time and Length \
         are mean ± std over the solved cases; SR over all cases, seen and unseen objects.\n"
    )
    .ok();
    // What the cases ask: how far apart their ends are, how long the shortest solution.
    let mut case_stats = Vec::new();
    for s in scenes {
        let (scene, cases) = (s.scene.as_str(), s.cases);
        let straight = s.straight_distance_mean_m;
        let shortest = s.shortest_length_mean_m;
        let turned = s.turned_cases;
        let fmt = |v: Option<f64>| v.map_or("–".to_string(), |v| format!("{v:.3} m"));
        writeln!(
            md,
            "- {scene}: start and goal {} apart on average (straight line); the shortest solved \
             Length of each case {} on average; {} of {cases} cases turn the object 90 degrees \
             or more.",
            fmt(straight),
            fmt(shortest),
            turned.map_or("–".to_string(), |t| t.to_string()),
        )
        .ok();
        case_stats.push(serde_json::json!({
            "scene": scene,
            "cases": cases,
            "straight_distance_mean_m": straight,
            "shortest_length_mean_m": shortest,
            "turned_cases": turned,
        }));
    }
    let wall = results.wall_seconds;
    writeln!(md, "\nThis run took {:.1} min (reused artefacts cost nothing).", wall / 60.0).ok();
    let json = serde_json::json!({
        "profile": results.profile,
        "machine": results.machine,
        "wall_seconds": wall,
        "rows": json_rows,
        "cases": case_stats,
    });
    Ok((md, json))
}

/// Table II as Markdown (under its own heading) and as JSON; see [`table2_body`].
pub(crate) fn table2(results: &Results) -> anyhow::Result<(String, Value)> {
    let (body, json) = table2_body(results)?;
    let (profile, machine) = (&results.profile, &results.machine);
    Ok((
        format!("## Table II: training time, hours ({profile} profile, {machine})\n\n{body}"),
        json,
    ))
}

/// Table II without a heading, as Markdown and JSON: per field method and scene the measured
/// wall time of its training (hours; `training[].seconds`, never a budget or cap), the steps
/// it trained and the seconds per step; where a method trained fewer steps than the most any
/// method trained in that scene, also the hours derived at that step count (its seconds per
/// step times those steps), marked as derived; then per scene the per-step time of P-NTFields
/// and NTFields over POM-NeTF's. The paper's hours are in brackets. The rows are the paper's
/// field methods ([`PaperRow::hours`]) that trained in some scene.
pub(crate) fn table2_body(results: &Results) -> anyhow::Result<(String, Value)> {
    let scenes = scenes_of(results)?;
    let mut md = String::new();
    let mut header = "| Method |".to_string();
    let mut rule = "|---|".to_string();
    for s in scenes {
        write!(header, " {} |", scene_title(&s.scene)).ok();
        rule.push_str("---|");
    }
    writeln!(md, "{header}\n{rule}").ok();
    let fields: Vec<PaperRow> = paper_rows().filter(|r| r.hours.is_some()).collect();
    // Per scene, the training of each field method (in the paper's order).
    let mut trainings: Vec<Vec<Option<Training>>> = Vec::new();
    for s in scenes {
        let per_method =
            fields.iter().map(|r| training_of(s, r.method)).collect::<anyhow::Result<_>>()?;
        trainings.push(per_method);
    }
    let mut rows = Vec::new();
    for (r, row) in fields.iter().enumerate() {
        if trainings.iter().all(|t| t[r].is_none()) {
            continue;
        }
        let (method, title) = (row.method, row.title);
        let mut line = format!("| {title} |");
        let mut cells = Vec::new();
        for (s, per_method) in scenes.iter().zip(&trainings) {
            let scene = s.scene.as_str();
            let paper = scene_index(scene).and_then(|c| row.hours.map(|h| h[c]));
            let paper_text = paper.map_or(String::new(), |p| format!(" [{p:.2}]"));
            let Some(t) = per_method[r] else {
                write!(line, " –{paper_text} |").ok();
                continue;
            };
            let most_steps = per_method.iter().flatten().map(|t| t.steps).max().unwrap_or(t.steps);
            let per_step = t.seconds / t.steps as f64;
            write!(
                line,
                " {:.3}{paper_text}: {} steps, {per_step:.4} s/step",
                t.seconds / 3600.0,
                t.steps
            )
            .ok();
            let derived = (t.steps < most_steps).then(|| {
                let hours = per_step * most_steps as f64 / 3600.0;
                write!(line, "; *derived* at {most_steps} steps: {hours:.3}").ok();
                serde_json::json!({ "steps": most_steps, "hours": hours })
            });
            line.push_str(" |");
            cells.push(serde_json::json!({
                "scene": scene,
                "hours": t.seconds / 3600.0,
                "seconds": t.seconds,
                "steps": t.steps,
                "seconds_per_step": per_step,
                "derived": derived,
                "paper_hours": paper,
            }));
        }
        writeln!(md, "{line}").ok();
        rows.push(serde_json::json!({ "method": method, "row": title, "scenes": cells }));
    }
    writeln!(
        md,
        "\nOurs first: the measured wall time of each field's training (all sessions of a \
         resumed one), hours, on this run's machine; the paper's hours in brackets (RTX 3090). \
         *derived*: not measured, the method's seconds per step times the most steps any method \
         trained in that scene.\n"
    )
    .ok();
    writeln!(
        md,
        "Seconds per step over POM-NeTF's (in brackets the ratio of the paper's hours; the paper \
         says P-NTFields costs about twice POM-NeTF per step):\n"
    )
    .ok();
    // The ratios' rows: POM-NeTF (0), P-NTFields (1), NTFields (2).
    let index = |name: &str| fields.iter().position(|r| r.method == name);
    let ratio_rows = [index("pom-netf"), index("p-ntfields"), index("ntfields")];
    let mut ratios = Vec::new();
    for (s, per_method) in scenes.iter().zip(&trainings) {
        let scene = s.scene.as_str();
        let training = |r: usize| ratio_rows[r].and_then(|i| per_method[i]);
        let hours = |r: usize| {
            let c = scene_index(scene)?;
            ratio_rows[r].and_then(|i| fields[i].hours).map(|h| h[c])
        };
        let per_step = |r: usize| training(r).map(|t| t.seconds / t.steps as f64);
        let ratio = |r: usize| match (per_step(r), per_step(0)) {
            (Some(a), Some(b)) if b > 0.0 => Some(a / b),
            _ => None,
        };
        let paper_ratio = |r: usize| Some(hours(r)? / hours(0)?);
        let text = |r: usize| {
            let ours = ratio(r).map_or("–".to_string(), |x| format!("{x:.2}"));
            let paper = paper_ratio(r).map_or(String::new(), |x| format!(" [{x:.2}]"));
            format!("{ours}{paper}")
        };
        writeln!(
            md,
            "- {scene}: P-NTFields / POM-NeTF {}, NTFields / POM-NeTF {}.",
            text(1),
            text(2)
        )
        .ok();
        ratios.push(serde_json::json!({
            "scene": scene,
            "p_ntfields_over_pom_netf": ratio(1),
            "ntfields_over_pom_netf": ratio(2),
            "paper_hours_p_ntfields_over_pom_netf": paper_ratio(1),
            "paper_hours_ntfields_over_pom_netf": paper_ratio(2),
        }));
    }
    let json = serde_json::json!({
        "profile": results.profile, "machine": results.machine, "rows": rows,
        "per_step_ratios": ratios,
    });
    Ok((md, json))
}

/// One field's training, as the record gives it.
#[derive(Debug, Clone, Copy)]
struct Training {
    /// Measured training wall seconds.
    seconds: f64,
    /// Optimizer steps, at least 1.
    steps: u64,
}

/// The training of `method` in a scene's `training` list, checked (positive finite seconds, at
/// least one step); `None` when the scene has none for it.
fn training_of(s: &SceneResults, method: &str) -> anyhow::Result<Option<Training>> {
    let scene = s.scene.as_str();
    let Some(list) = &s.training else { return Ok(None) };
    let Some((i, rec)) = list.iter().enumerate().find(|(_, x)| x.method.as_deref() == Some(method))
    else {
        return Ok(None);
    };
    let seconds = rec
        .seconds
        .with_context(|| format!("{scene}: `training[{i}].seconds` ({method}) missing"))?;
    let steps =
        rec.steps.with_context(|| format!("{scene}: `training[{i}].steps` ({method}) missing"))?;
    if !(seconds.is_finite() && seconds > 0.0) {
        bail!("{scene}: `training[{i}].seconds` ({method}) = {seconds} is not positive");
    }
    if steps == 0 {
        bail!("{scene}: `training[{i}].steps` ({method}) is 0");
    }
    Ok(Some(Training { seconds, steps }))
}

/// The cases' outcomes per method and scene as Markdown, recomputed from the per-case records
/// (and checked against each summary): SR on seen and on unseen objects, then the failures by
/// kind (the records' `failure`).
pub(crate) fn outcomes(results: &Results) -> anyhow::Result<String> {
    let scenes = scenes_of(results)?;
    let methods = methods_of(scenes);
    let mut outcomes = Vec::new();
    for method in &methods {
        let mut row = Vec::new();
        for s in scenes {
            let scene = s.scene.as_str();
            let m = method_in(s, method)
                .with_context(|| format!("{scene}: no results for {method}"))?;
            row.push(case_outcomes(scene, method, m)?);
        }
        outcomes.push(row);
    }
    let mut sr_header = "| Method |".to_string();
    let mut failure_header = "| Method |".to_string();
    let mut rule = "|---|".to_string();
    for (c, s) in scenes.iter().enumerate() {
        let title = scene_title(&s.scene);
        // Every method plans the same cases; the first row's counts are the scene's.
        let (seen, unseen) = outcomes.first().map_or((0, 0), |r| (r[c].seen, r[c].unseen));
        write!(sr_header, " {title} ({seen} seen / {unseen} unseen) |").ok();
        write!(failure_header, " {title} |").ok();
        rule.push_str("---|");
    }
    let mut md = format!("SR (%) on seen / unseen objects:\n\n{sr_header}\n{rule}\n");
    for (method, row) in methods.iter().zip(&outcomes) {
        write!(md, "| {} |", row_title(method)).ok();
        for o in row {
            let sr = |solved: usize, n: usize| {
                if n == 0 {
                    "–".to_string()
                } else {
                    format!("{:.1}", 100.0 * solved as f64 / n as f64)
                }
            };
            write!(md, " {} / {} |", sr(o.seen_solved, o.seen), sr(o.unseen_solved, o.unseen)).ok();
        }
        md.push('\n');
    }
    write!(md, "\nFailed cases by kind (the records' `failure`):\n\n{failure_header}\n{rule}\n")
        .ok();
    for (method, row) in methods.iter().zip(&outcomes) {
        write!(md, "| {} |", row_title(method)).ok();
        for o in row {
            let kinds: Vec<String> =
                o.failures.iter().map(|(kind, n)| format!("{kind} {n}")).collect();
            let cell = if kinds.is_empty() { "none".to_string() } else { kinds.join(", ") };
            write!(md, " {cell} |").ok();
        }
        md.push('\n');
    }
    Ok(md)
}

/// The outcomes of one method's cases in one scene.
#[derive(Debug, Default)]
struct CaseOutcomes {
    seen: usize,
    seen_solved: usize,
    unseen: usize,
    unseen_solved: usize,
    /// Failed cases per failure kind (`unknown` for a failed case without one).
    failures: std::collections::BTreeMap<String, usize>,
}

fn case_outcomes(scene: &str, method: &str, m: &MethodResults) -> anyhow::Result<CaseOutcomes> {
    let records = m.records.as_ref().with_context(|| format!("{scene} {method}: no `records`"))?;
    let mut res = CaseOutcomes::default();
    for (i, r) in records.iter().enumerate() {
        let field = |key: &str, value: Option<bool>| {
            value.with_context(|| {
                format!("{scene} {method}: `records[{i}].{key}` missing or not a boolean")
            })
        };
        let (seen, solved) = (field("seen", r.seen)?, field("solved", r.solved)?);
        let (n, n_solved) = if seen {
            (&mut res.seen, &mut res.seen_solved)
        } else {
            (&mut res.unseen, &mut res.unseen_solved)
        };
        *n += 1;
        if solved {
            *n_solved += 1;
        } else {
            let kind = r.failure.as_deref().unwrap_or("unknown");
            *res.failures.entry(kind.to_string()).or_default() += 1;
        }
    }
    // The summary is what Table I shows: it must be the records' own.
    let sum = &m.summary;
    let cases = records.len();
    let solved = res.seen_solved + res.unseen_solved;
    for (key, theirs, ours) in [("cases", sum.cases, cases), ("solved", Some(sum.solved), solved)] {
        if theirs != Some(ours as u64) {
            bail!("{scene} {method}: `summary.{key}` is {theirs:?}, the records give {ours}");
        }
    }
    let percent = |k: usize, n: usize| (n > 0).then(|| 100.0 * k as f64 / n as f64);
    for (key, theirs, ours) in [
        ("success_percent", sum.success_percent, percent(solved, cases)),
        ("seen_success_percent", sum.seen_success_percent, percent(res.seen_solved, res.seen)),
        (
            "unseen_success_percent",
            sum.unseen_success_percent,
            percent(res.unseen_solved, res.unseen),
        ),
    ] {
        if let (Some(theirs), Some(ours)) = (theirs, ours)
            && (theirs - ours).abs() > 1e-9
        {
            bail!("{scene} {method}: `summary.{key}` is {theirs}, the records give {ours}");
        }
    }
    Ok(res)
}

/// The independent oracle's checks of the stored plans (`plan_check` of each method's
/// results), totalled per scene and over the run, as Markdown with every violation listed;
/// `None` when no method's plans were checked.
pub(crate) fn plan_checks(results: &Results) -> anyhow::Result<Option<String>> {
    let scenes = scenes_of(results)?;
    let mut lines = Vec::new();
    let mut violations = Vec::new();
    let mut total = CheckTotals::default();
    for s in scenes {
        let scene = s.scene.as_str();
        let mut totals = CheckTotals::default();
        for (i, m) in s.methods.iter().enumerate() {
            let method = m.method.as_str();
            let Some(check) = &m.plan_check else { continue };
            let at = |key: &str| format!("{scene}: `methods[{i}].plan_check.{key}` ({method})");
            let count =
                |key: &str, v: Option<u64>| v.with_context(|| format!("{} missing", at(key)));
            totals.methods += 1;
            totals.plans += count("plans", check.plans)?;
            totals.with_regrasp += count("with_regrasp", check.with_regrasp)?;
            totals.samples += count("samples", check.samples)?;
            totals.seconds +=
                check.seconds.with_context(|| format!("{} missing", at("seconds")))?;
            totals.solved += m.summary.solved;
            let ours = check.ours.as_ref().with_context(|| format!("{} missing", at("ours")))?;
            totals.ours += ours.len();
            for v in ours {
                violations.push(format!("{scene} {method} (our Panda): {v}"));
            }
            match &check.real {
                None => totals.real_unchecked += 1,
                Some(real) => {
                    totals.real += real.len();
                    for v in real {
                        violations.push(format!("{scene} {method} (the real Panda's meshes): {v}"));
                    }
                }
            }
        }
        if totals.methods > 0 {
            lines.push(format!("- {scene}: {}", totals.text()));
            total.add(&totals);
        }
    }
    if total.methods == 0 {
        return Ok(None);
    }
    let mut md = "Every stored plan checked by the independent oracle (`--check-plans`), with our \
                  Panda and with the real Panda's meshes:\n\n"
        .to_string();
    for line in &lines {
        writeln!(md, "{line}").ok();
    }
    writeln!(md, "- all scenes: {}", total.text()).ok();
    if !violations.is_empty() {
        writeln!(md, "\nViolations:\n").ok();
        for v in &violations {
            writeln!(md, "- {v}").ok();
        }
    }
    Ok(Some(md))
}

/// Every table of a record's results rendered once, to refuse one that does not render.
pub(crate) fn check_renders(results: &Results) -> anyhow::Result<()> {
    table1_body(results).context("Table I")?;
    outcomes(results).context("outcomes")?;
    plan_checks(results).context("plan checks")?;
    table2_body(results).context("Table II")?;
    Ok(())
}

/// Plan-check counts summed over methods (and scenes).
#[derive(Debug, Default)]
struct CheckTotals {
    /// Methods whose plans were checked.
    methods: usize,
    plans: u64,
    with_regrasp: u64,
    samples: u64,
    /// The checked methods' solved cases.
    solved: u64,
    /// Violations with our Panda.
    ours: usize,
    /// Violations with the real Panda's meshes.
    real: usize,
    /// Methods whose plans were not checked with the real Panda's meshes.
    real_unchecked: usize,
    seconds: f64,
}

impl CheckTotals {
    fn add(&mut self, other: &CheckTotals) {
        self.methods += other.methods;
        self.plans += other.plans;
        self.with_regrasp += other.with_regrasp;
        self.samples += other.samples;
        self.solved += other.solved;
        self.ours += other.ours;
        self.real += other.real;
        self.real_unchecked += other.real_unchecked;
        self.seconds += other.seconds;
    }

    fn text(&self) -> String {
        let real = if self.real_unchecked == 0 {
            format!("{} with the real Panda's meshes", self.real)
        } else {
            format!(
                "{} with the real Panda's meshes ({} of {} method results not checked with them)",
                self.real, self.real_unchecked, self.methods
            )
        };
        format!(
            "{} plans of {} solved cases ({} with a regrasp), {} configurations with our Panda; \
             violations: {} with our Panda, {real}; {:.1} s.",
            self.plans, self.solved, self.with_regrasp, self.samples, self.ours, self.seconds
        )
    }
}

#[cfg(test)]
pub(crate) mod tests;
