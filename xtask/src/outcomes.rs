//! The cases' outcomes (SR on seen and unseen objects, failures by kind) and the oracle's
//! plan checks, recomputed from a record's per-case records.

use std::fmt::Write as _;

use anyhow::{Context, bail};

use crate::paper::{method_in, methods_of, row_title, scene_title, scenes_of};
use crate::results::{MethodResults, Results};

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
mod tests;
