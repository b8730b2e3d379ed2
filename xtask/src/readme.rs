//! `cargo xtask readme [--check]`: README.md's results, between [`BEGIN`] and [`END`], rendered
//! from the committed records (`data/results/*.json`, sorted by file name), so that no figure
//! there is typed by hand; `--check` fails when README.md differs from the rendering.
//!
//! Per record: a heading with the profile, date, machine, commit and command; Table I with the
//! case statistics; SR on seen and unseen objects and the failures by kind (recomputed from the
//! per-case records); the oracle's plan-check totals when the run checked its plans; Table II.

use std::fmt::Write as _;
use std::path::Path;

use anyhow::{Context, bail};

use crate::record::{self, Record};
use crate::results::Results;
use crate::{outcomes, tables};

/// The line before the rendered results in README.md.
pub(crate) const BEGIN: &str = "<!-- results:begin -->";
/// The line after them.
pub(crate) const END: &str = "<!-- results:end -->";

/// `cargo xtask readme [--check]`.
pub(crate) fn readme(args: &[String], root: &Path) -> anyhow::Result<()> {
    let check = match args {
        [] => false,
        [flag] if flag == "--check" => true,
        _ => bail!("usage: cargo xtask readme [--check]"),
    };
    let path = root.join("README.md");
    let current = std::fs::read_to_string(&path).with_context(|| format!("{}", path.display()))?;
    let expected = rendered_readme(root, &current).context("README.md")?;
    if expected == current {
        eprintln!("[xtask] README.md's results are the records' rendering");
        return Ok(());
    }
    if check {
        bail!("{}", difference_hint(&expected, &current));
    }
    crate::write(&path, &expected)?;
    eprintln!("[xtask] rewrote README.md's results from {}/*.json", record::RECORDS_DIR);
    Ok(())
}

/// README.md's text `current` with its results section rendered from the committed records.
pub(crate) fn rendered_readme(root: &Path, current: &str) -> anyhow::Result<String> {
    let records = record::read_all(root)?;
    splice(current, &render_section(&records)?)
}

/// The text between the markers: every record in turn; refuses no records at all.
pub(crate) fn render_section(records: &[(String, Record)]) -> anyhow::Result<String> {
    if records.is_empty() {
        bail!(
            "no record in {}/: README.md's results are rendered from them (`cargo xtask \
             reproduce-table1 --record {}/table1-quick.json`)",
            record::RECORDS_DIR,
            record::RECORDS_DIR
        );
    }
    let mut res = format!(
        "<!-- Rendered by `cargo xtask readme` from {}/*.json: edit the records, not this. -->\n",
        record::RECORDS_DIR
    );
    for (path, rec) in records {
        res.push('\n');
        res.push_str(&render_record(Path::new(path), rec).with_context(|| path.clone())?);
    }
    Ok(res)
}

/// One record's part of the section; `path` is the record's, from the project root.
pub(crate) fn render_record(path: &Path, rec: &Record) -> anyhow::Result<String> {
    let results = &Results::parse(&rec.results)?;
    let short = rec.commit.get(..7).unwrap_or(&rec.commit);
    let state = match rec.dirty {
        Some(false) => String::new(),
        Some(true) => " with uncommitted changes".to_string(),
        None => " (the tree's state not recorded)".to_string(),
    };
    let mut md = format!(
        "### {} profile, {}, {}, {short}{state}: `{}`\n\n",
        rec.profile, rec.date, rec.machine, rec.command
    );
    write!(md, "Record `{}`, commit {}.", path.display(), rec.commit).ok();
    if let Some(note) = &rec.note {
        write!(md, "\n{note}").ok();
    }
    md.push_str("\n\n#### Table I\n\n");
    let (table1, _) = tables::table1_body(results).context("Table I")?;
    md.push_str(&table1);
    md.push_str("\n#### Outcomes by object and failure\n\n");
    md.push_str(&outcomes::outcomes(results).context("outcomes")?);
    md.push_str("\n#### Plan checks\n\n");
    match outcomes::plan_checks(results).context("plan checks")? {
        Some(checks) => md.push_str(&checks),
        None => md.push_str("The run did not check its plans with the oracle (`--check-plans`).\n"),
    }
    md.push_str("\n#### Table II: training time, hours\n\n");
    let (table2, _) = tables::table2_body(results).context("Table II")?;
    md.push_str(&table2);
    Ok(md)
}

/// `readme` with the text between its marker lines replaced by `section`.
pub(crate) fn splice(readme: &str, section: &str) -> anyhow::Result<String> {
    let (head, _, tail) = split(readme)?;
    let mut res = String::with_capacity(readme.len() + section.len());
    res.push_str(head);
    res.push_str(BEGIN);
    res.push('\n');
    res.push_str(section);
    if !section.ends_with('\n') {
        res.push('\n');
    }
    res.push_str(END);
    res.push_str(tail);
    Ok(res)
}

/// The text before [`BEGIN`], between the marker lines, and from the end of [`END`] on; each
/// marker once, on a line of its own, in order.
fn split(readme: &str) -> anyhow::Result<(&str, &str, &str)> {
    let find = |marker: &str| -> anyhow::Result<usize> {
        let mut hits = readme.match_indices(marker).map(|(i, _)| i);
        let Some(at) = hits.next() else { bail!("no `{marker}` line") };
        if hits.next().is_some() {
            bail!("`{marker}` more than once");
        }
        let line_start = at == 0 || readme.as_bytes()[at - 1] == b'\n';
        let line_end = matches!(readme.as_bytes().get(at + marker.len()), None | Some(b'\n'));
        if !(line_start && line_end) {
            bail!("`{marker}` is not on a line of its own");
        }
        Ok(at)
    };
    let (begin, end) = (find(BEGIN)?, find(END)?);
    if end < begin {
        bail!("`{END}` comes before `{BEGIN}`");
    }
    let inner = (begin + BEGIN.len() + 1).min(end);
    Ok((&readme[..begin], &readme[inner..end], &readme[end + END.len()..]))
}

/// Where README.md (`found`) first differs from the rendering (`expected`), and the fix.
pub(crate) fn difference_hint(expected: &str, found: &str) -> String {
    let mut exp = expected.lines();
    let mut got = found.lines();
    let mut line = 1;
    loop {
        match (exp.next(), got.next()) {
            (Some(a), Some(b)) if a == b => line += 1,
            (a, b) => {
                let show =
                    |l: Option<&str>| l.map_or("(end of file)".to_string(), |l| format!("`{l}`"));
                return format!(
                    "README.md differs from the rendering of {}/*.json, first at line {line}:\n  \
                     README.md: {}\n  rendered:  {}\nrun `cargo xtask readme` and commit README.md",
                    record::RECORDS_DIR,
                    show(b),
                    show(a)
                );
            }
        }
    }
}

#[cfg(test)]
mod tests;
