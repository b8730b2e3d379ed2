//! The paper's Tables I and II (its rows, titles and figures, keyed by our method names) and
//! how our tables order and title what a record holds.

use anyhow::bail;
use serde::Serialize;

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
pub(crate) fn paper_rows() -> impl Iterator<Item = PaperRow> {
    PAPER_ROWS.iter().zip(PAPER_TABLE1).map(|(&(method, title, hours), table1)| PaperRow {
        method,
        title,
        table1,
        hours,
    })
}

pub(crate) fn scene_index(name: &str) -> Option<usize> {
    SCENES.iter().position(|(s, _)| *s == name)
}

/// The paper's row of a method, if any.
pub(crate) fn paper_row(name: &str) -> Option<PaperRow> {
    paper_rows().find(|r| r.method == name)
}

/// A method's row title: the paper's, else its own name.
pub(crate) fn row_title(name: &str) -> &str {
    paper_row(name).map_or(name, |r| r.title)
}

/// A scene's column title: the paper's, else its own name.
pub(crate) fn scene_title(name: &str) -> &str {
    scene_index(name).map_or(name, |i| SCENES[i].1)
}

/// The record's scenes, at least one.
pub(crate) fn scenes_of(results: &Results) -> anyhow::Result<&[SceneResults]> {
    if results.scenes.is_empty() {
        bail!("the record has no scenes");
    }
    Ok(&results.scenes)
}

/// The names in `names` once each, in the paper's row order (others last).
pub(crate) fn in_paper_order<'a>(names: impl Iterator<Item = &'a str>) -> Vec<String> {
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
pub(crate) fn methods_of(scenes: &[SceneResults]) -> Vec<String> {
    in_paper_order(scenes.iter().flat_map(|s| s.methods.iter().map(|m| m.method.as_str())))
}

/// A scene's results of one method.
pub(crate) fn method_in<'a>(scene: &'a SceneResults, method: &str) -> Option<&'a MethodResults> {
    scene.methods.iter().find(|m| m.method == method)
}

pub(crate) fn pm(mean: Option<f64>, std: Option<f64>, digits: usize) -> String {
    match (mean, std) {
        (Some(m), Some(s)) => format!("{m:.digits$} ± {s:.digits$}"),
        _ => "–".into(),
    }
}
