//! Tables I and II from a `pomnetf-bench` record, with the paper's figures beside ours.

use std::fmt::Write as _;

use anyhow::{Context, bail};
use serde_json::Value;

use crate::paper::{
    PaperRow, method_in, methods_of, paper_row, paper_rows, pm, row_title, scene_index,
    scene_title, scenes_of,
};
use crate::results::{Results, SceneResults};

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

#[cfg(test)]
pub(crate) mod tests;
