//! Progress of long work, reported to an observer: libraries never draw bars themselves.
//!
//! A long function (dataset generation, building a reachability map, training, a benchmark
//! run) takes `&dyn Progress` and calls [`Progress::start`] once per stage, then
//! [`Progress::advance`] as units of work complete and [`Progress::note`] for a short status
//! (the current loss). [`Silent`] ignores everything; the command-line tools pass an observer
//! that draws indicatif bars (`pomnetf_bench::progress::Bars`). Observers must be `Sync`: work
//! split across threads advances the same one.

/// An observer of long work. Every method has an empty default.
pub trait Progress: Sync {
    /// A stage named `label` with `total` units of work begins (0: unknown).
    fn start(&self, label: &str, total: u64) {
        let _ = (label, total);
    }

    /// `units` more units of the current stage are done.
    fn advance(&self, units: u64) {
        let _ = units;
    }

    /// A short status line for the current stage (`loss 0.0123`).
    fn note(&self, text: &str) {
        let _ = text;
    }

    /// The current stage is done.
    fn finish(&self) {}
}

/// The observer that shows nothing (tests, library callers).
#[derive(Debug, Clone, Copy, Default)]
pub struct Silent;

impl Progress for Silent {}
