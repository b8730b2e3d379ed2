//! The committed record of a reproduce run (`data/results/*.json`), from which `cargo xtask
//! readme` renders README.md's results: the run's `results.json` whole, with where it came
//! from (commit, date, machine, command). Its fields are documented in docs/formats.md.
//!
//! - `reproduce-table1 ... --record PATH [--allow-dirty] [--note TEXT]` writes one after a
//!   successful run ([`Provenance::of_checkout`] before it).
//! - `record --from RESULTS --commit C --command CMD --date D --out PATH [--note TEXT]` writes
//!   one for a run made before records existed ([`record_after_the_fact`]).

use std::path::Path;
use std::process::Command;
use std::time::{SystemTime, UNIX_EPOCH};

use anyhow::{Context, bail};
use serde::{Deserialize, Serialize};
use serde_json::Value;

use crate::results::Results;
use crate::{outcomes, tables};

/// The version of the record format.
pub(crate) const RECORD_SCHEMA: u32 = 1;

/// The folder of the committed records, from the project root.
pub(crate) const RECORDS_DIR: &str = "data/results";

/// One committed record of a reproduce run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct Record {
    /// [`RECORD_SCHEMA`].
    pub(crate) schema: u32,
    /// The commit the run was built from (`git rev-parse HEAD`, 40 hex digits).
    pub(crate) commit: String,
    /// Whether tracked files outside [`RECORDS_DIR`] had uncommitted changes when the run
    /// started; `null` when not known (a record made after the fact).
    pub(crate) dirty: Option<bool>,
    /// When the run started, UTC, ISO 8601 (`2026-12-18T10:50:15Z`; a day alone, `2026-12-18`,
    /// for a record made after the fact).
    pub(crate) date: String,
    /// The machine, in words, as `results.machine`.
    pub(crate) machine: String,
    /// The command line of the run, as typed.
    pub(crate) command: String,
    /// The profile, as `results.profile`.
    pub(crate) profile: String,
    /// Wall seconds of the run, as `results.wall_seconds`.
    pub(crate) wall_seconds: f64,
    /// Free text on how the record was made or what the run reused.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub(crate) note: Option<String>,
    /// The run's `results.json` (pomnetf-bench's `Results`), whole: per-case records included,
    /// so every figure can be recomputed from it.
    pub(crate) results: Value,
}

/// Where a run came from, as a record states it.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Provenance {
    /// Full commit hash.
    pub(crate) commit: String,
    /// See [`Record::dirty`].
    pub(crate) dirty: Option<bool>,
    /// See [`Record::date`].
    pub(crate) date: String,
    /// See [`Record::command`].
    pub(crate) command: String,
    /// See [`Record::note`].
    pub(crate) note: Option<String>,
}

impl Provenance {
    /// The checkout's commit and state now, for a run about to start with `args` (the words
    /// after `cargo xtask`). Refuses a tree with uncommitted changes to tracked files outside
    /// [`RECORDS_DIR`] unless `allow_dirty`; the record then says `dirty: true`.
    pub(crate) fn of_checkout(
        root: &Path,
        args: &[String],
        allow_dirty: bool,
        note: Option<String>,
    ) -> anyhow::Result<Provenance> {
        let commit = git(root, &["rev-parse", "--verify", "HEAD"])?;
        let exclude = format!(":(exclude){RECORDS_DIR}");
        let status =
            git(root, &["status", "--porcelain=v1", "--untracked-files=no", "--", ".", &exclude])?;
        let dirty = !status.is_empty();
        if dirty && !allow_dirty {
            let files: Vec<&str> = status.lines().take(5).collect();
            bail!(
                "--record: the tree has uncommitted changes to tracked files ({}{}); commit them \
                 first, or pass --allow-dirty (the record then says `dirty: true`)",
                files.join(", "),
                if status.lines().count() > files.len() { ", ..." } else { "" }
            );
        }
        let mut words = vec!["cargo".to_string(), "xtask".to_string()];
        words.extend(args.iter().cloned());
        Ok(Provenance {
            commit,
            dirty: Some(dirty),
            date: utc_iso8601(SystemTime::now()),
            command: shell_words(&words),
            note,
        })
    }
}

/// A record of `results` with its provenance, checked: the results render (Table I, the
/// outcomes, Table II) and carry the profile, machine and wall time.
pub(crate) fn build(results: Value, prov: Provenance) -> anyhow::Result<Record> {
    let text = |key: &str| {
        results.get(key).and_then(Value::as_str).map(str::to_string).with_context(|| {
            format!("`{key}` missing or not a string (not a pomnetf-bench results.json)")
        })
    };
    let profile = text("profile")?;
    let machine = text("machine")?;
    let wall_seconds = results
        .get("wall_seconds")
        .and_then(Value::as_f64)
        .context("`wall_seconds` missing or not a number")?;
    check_date(&prov.date).context("`date`")?;
    let record = Record {
        schema: RECORD_SCHEMA,
        commit: prov.commit,
        dirty: prov.dirty,
        date: prov.date,
        machine,
        command: prov.command,
        profile,
        wall_seconds,
        note: prov.note,
        results,
    };
    check(&record)?;
    Ok(record)
}

/// Checks a record: its schema, a full commit hash, its date, its copies of the results'
/// profile, machine and wall time, and that it renders.
pub(crate) fn check(record: &Record) -> anyhow::Result<()> {
    if record.schema != RECORD_SCHEMA {
        bail!("`schema` is {}, this xtask reads {RECORD_SCHEMA}", record.schema);
    }
    if record.commit.len() != 40 || !record.commit.bytes().all(|b| b.is_ascii_hexdigit()) {
        bail!("`commit` is `{}`, not a full commit hash", record.commit);
    }
    check_date(&record.date).context("`date`")?;
    let results = Results::parse(&record.results).context("`results`")?;
    for (key, ours, theirs) in [
        ("profile", &record.profile, &results.profile),
        ("machine", &record.machine, &results.machine),
    ] {
        if theirs != ours {
            bail!("`{key}` is `{ours}` but `results.{key}` is {theirs:?}");
        }
    }
    let wall = results.wall_seconds;
    if wall != record.wall_seconds {
        bail!("`wall_seconds` is {} but `results.wall_seconds` is {wall:?}", record.wall_seconds);
    }
    // It renders: every table README.md shows.
    let renders = || -> anyhow::Result<()> {
        tables::table1_body(&results).context("Table I")?;
        outcomes::outcomes(&results).context("outcomes")?;
        outcomes::plan_checks(&results).context("plan checks")?;
        tables::table2_body(&results).context("Table II")?;
        Ok(())
    };
    renders().context("`results`")
}

/// Reads and checks a record.
pub(crate) fn read(path: &Path) -> anyhow::Result<Record> {
    let text = std::fs::read_to_string(path).with_context(|| format!("{}", path.display()))?;
    let record: Record = serde_json::from_str(&text)
        .with_context(|| format!("{}: not a record (docs/formats.md)", path.display()))?;
    check(&record).with_context(|| format!("{}", path.display()))?;
    Ok(record)
}

/// Writes a record atomically (a temporary file beside it, then a rename).
pub(crate) fn write(path: &Path, record: &Record) -> anyhow::Result<()> {
    let mut text = serde_json::to_string_pretty(record).context("rendering the record")?;
    text.push('\n');
    crate::write(path, &text)
}

/// The committed records, sorted by file name: every `*.json` in [`RECORDS_DIR`].
pub(crate) fn read_all(root: &Path) -> anyhow::Result<Vec<(String, Record)>> {
    let dir = root.join(RECORDS_DIR);
    let mut names = Vec::new();
    for entry in std::fs::read_dir(&dir).with_context(|| format!("{}", dir.display()))? {
        let entry = entry.with_context(|| format!("{}", dir.display()))?;
        let name = entry.file_name().to_string_lossy().into_owned();
        if name.ends_with(".json") && entry.path().is_file() {
            names.push(name);
        }
    }
    names.sort();
    names
        .into_iter()
        .map(|name| {
            let rel = format!("{RECORDS_DIR}/{name}");
            read(&dir.join(&name)).map(|r| (rel, r))
        })
        .collect()
}

/// `cargo xtask record`: a record of a `results.json` made before `--record` existed, with its
/// commit, date and command given by hand; `dirty` is `null` (not known), and the note says
/// how the record was made.
pub(crate) fn record_after_the_fact(args: &[String], root: &Path) -> anyhow::Result<()> {
    let mut from = None;
    let mut commit = None;
    let mut command = None;
    let mut date = None;
    let mut out = None;
    let mut note = None;
    let mut it = args.iter();
    while let Some(flag) = it.next() {
        let (name, inline) = match flag.split_once('=') {
            Some((n, v)) => (n, Some(v.to_string())),
            None => (flag.as_str(), None),
        };
        let slot = match name {
            "--from" => &mut from,
            "--commit" => &mut commit,
            "--command" => &mut command,
            "--date" => &mut date,
            "--out" => &mut out,
            "--note" => &mut note,
            _ => bail!("unknown flag `{flag}`\n{USAGE}"),
        };
        let value = match inline {
            Some(v) => v,
            None => it.next().with_context(|| format!("{name} needs a value"))?.clone(),
        };
        *slot = Some(value);
    }
    let need =
        |v: Option<String>, name: &str| v.with_context(|| format!("{name} is needed\n{USAGE}"));
    let (from, commit, command, date, out) = (
        need(from, "--from")?,
        need(commit, "--commit")?,
        need(command, "--command")?,
        need(date, "--date")?,
        need(out, "--out")?,
    );
    let from_path = root.join(&from);
    let text =
        std::fs::read_to_string(&from_path).with_context(|| format!("{}", from_path.display()))?;
    let results: Value = serde_json::from_str(&text)
        .with_context(|| format!("{}: not a pomnetf-bench results.json", from_path.display()))?;
    let commit = git(root, &["rev-parse", "--verify", &format!("{commit}^{{commit}}")])
        .with_context(|| format!("--commit {commit}"))?;
    let made = format!("Recorded after the run from `{from}` by `cargo xtask record`.");
    let prov = Provenance {
        commit,
        dirty: None,
        date,
        command,
        note: Some(match note {
            Some(n) => format!("{made} {n}"),
            None => made,
        }),
    };
    let record = build(results, prov).with_context(|| format!("{}", from_path.display()))?;
    let out_path = root.join(&out);
    write(&out_path, &record)?;
    eprintln!("[xtask] wrote {out}; `cargo xtask readme` renders it into README.md");
    Ok(())
}

const USAGE: &str = "usage: cargo xtask record --from RESULTS.json --commit C --command CMD \
                     --date YYYY-MM-DD[THH:MM:SSZ] --out data/results/NAME.json [--note TEXT]";

/// Runs git in `root`; its trimmed stdout.
fn git(root: &Path, args: &[&str]) -> anyhow::Result<String> {
    let out = Command::new("git")
        .current_dir(root)
        .args(args)
        .output()
        .with_context(|| format!("running git {}", args.join(" ")))?;
    if !out.status.success() {
        bail!("git {} failed: {}", args.join(" "), String::from_utf8_lossy(&out.stderr).trim());
    }
    Ok(String::from_utf8(out.stdout).context("git's output is not UTF-8")?.trim().to_string())
}

/// A time as UTC ISO 8601 to the second, `YYYY-MM-DDTHH:MM:SSZ`.
pub(crate) fn utc_iso8601(t: SystemTime) -> String {
    let secs = t.duration_since(UNIX_EPOCH).map_or(0, |d| d.as_secs());
    let (mut days, day_secs) = (secs / 86_400, secs % 86_400);
    let mut year = 1970;
    while days >= days_in_year(year) {
        days -= days_in_year(year);
        year += 1;
    }
    let mut month = 1;
    while days >= days_in_month(year, month) {
        days -= days_in_month(year, month);
        month += 1;
    }
    format!(
        "{year:04}-{month:02}-{:02}T{:02}:{:02}:{:02}Z",
        days + 1,
        day_secs / 3600,
        day_secs / 60 % 60,
        day_secs % 60
    )
}

fn is_leap(year: u64) -> bool {
    (year.is_multiple_of(4) && !year.is_multiple_of(100)) || year.is_multiple_of(400)
}

fn days_in_year(year: u64) -> u64 {
    if is_leap(year) { 366 } else { 365 }
}

fn days_in_month(year: u64, month: u64) -> u64 {
    match month {
        2 if is_leap(year) => 29,
        2 => 28,
        4 | 6 | 9 | 11 => 30,
        _ => 31,
    }
}

/// Accepts `YYYY-MM-DD` and `YYYY-MM-DDTHH:MM:SSZ` (UTC) with fields in range.
pub(crate) fn check_date(date: &str) -> anyhow::Result<()> {
    let bad = || anyhow::anyhow!("`{date}` is not YYYY-MM-DD or YYYY-MM-DDTHH:MM:SSZ (UTC)");
    let (day, time) = match date.split_once('T') {
        Some((d, t)) => (d, Some(t.strip_suffix('Z').ok_or_else(bad)?)),
        None => (date, None),
    };
    let fields = |text: &str, sep: char, widths: [usize; 3]| -> Option<[u64; 3]> {
        let parts: Vec<&str> = text.split(sep).collect();
        if parts.len() != 3 {
            return None;
        }
        let mut res = [0; 3];
        for ((slot, part), width) in res.iter_mut().zip(&parts).zip(widths) {
            if part.len() != width || !part.bytes().all(|b| b.is_ascii_digit()) {
                return None;
            }
            *slot = part.parse().ok()?;
        }
        Some(res)
    };
    let [year, month, mday] = fields(day, '-', [4, 2, 2]).ok_or_else(bad)?;
    if !(1..=12).contains(&month) || mday == 0 || mday > days_in_month(year, month) {
        return Err(bad());
    }
    if let Some(time) = time {
        let [h, m, s] = fields(time, ':', [2, 2, 2]).ok_or_else(bad)?;
        if h > 23 || m > 59 || s > 59 {
            return Err(bad());
        }
    }
    Ok(())
}

/// Words joined into a command line a POSIX shell reads back as the same words (single quotes
/// around any word with other characters than letters, digits and `-_./=,:+@%`).
pub(crate) fn shell_words(words: &[String]) -> String {
    let plain = |w: &str| {
        !w.is_empty() && w.bytes().all(|b| b.is_ascii_alphanumeric() || b"-_./=,:+@%".contains(&b))
    };
    let quoted: Vec<String> = words
        .iter()
        .map(|w| if plain(w) { w.clone() } else { format!("'{}'", w.replace('\'', "'\\''")) })
        .collect();
    quoted.join(" ")
}

#[cfg(test)]
pub(crate) mod tests;
