//! [`Bars`]: the progress observer of the command-line tools, one indicatif bar per stage on
//! stderr (hidden when stderr is not a terminal). Libraries report to
//! [`pomnetf_geometry::progress::Progress`] and never draw.

use std::sync::Mutex;

use indicatif::{ProgressBar, ProgressStyle};
use pomnetf_geometry::progress::Progress;

/// Draws each stage reported to it as an indicatif bar.
#[derive(Debug, Default)]
pub struct Bars {
    current: Mutex<Option<(ProgressBar, String)>>,
    /// Stages without a total are printed as a line each (a log of the run's stages).
    stage_lines: bool,
}

impl Bars {
    /// No bar until the first stage starts.
    pub fn new() -> Bars {
        Bars::default()
    }

    /// Bars for the stages with a total; each stage without one (`total` 0) printed as one
    /// line on stderr instead of a spinner, so that a log keeps them (`pomnetf-bench`'s
    /// `[profile] scene: stage` lines).
    pub fn with_stage_lines() -> Bars {
        Bars { stage_lines: true, ..Bars::default() }
    }

    fn with(&self, f: impl FnOnce(&ProgressBar, &str)) {
        let current = self.current.lock().unwrap_or_else(|e| e.into_inner());
        if let Some((bar, label)) = current.as_ref() {
            f(bar, label);
        }
    }
}

impl Progress for Bars {
    fn start(&self, label: &str, total: u64) {
        if self.stage_lines && total == 0 {
            self.finish();
            eprintln!("{label}");
            return;
        }
        let bar = if total > 0 { ProgressBar::new(total) } else { ProgressBar::new_spinner() };
        let template = if total > 0 {
            "{msg} [{elapsed_precise}] {wide_bar} {pos}/{len} ({per_sec}, eta {eta})"
        } else {
            "{msg} [{elapsed_precise}] {spinner} {pos}"
        };
        bar.set_style(
            ProgressStyle::with_template(template).unwrap_or_else(|_| ProgressStyle::default_bar()),
        );
        bar.set_message(label.to_string());
        let mut current = self.current.lock().unwrap_or_else(|e| e.into_inner());
        if let Some((old, _)) = current.take() {
            old.finish_and_clear();
        }
        *current = Some((bar, label.to_string()));
    }

    fn advance(&self, units: u64) {
        self.with(|bar, _| bar.inc(units));
    }

    fn note(&self, text: &str) {
        self.with(|bar, label| bar.set_message(format!("{label} {text}")));
    }

    fn finish(&self) {
        let mut current = self.current.lock().unwrap_or_else(|e| e.into_inner());
        if let Some((bar, _)) = current.take() {
            bar.finish_and_clear();
        }
    }
}
