//! The hot paths that `cargo xtask bench-check` guards against speed regressions.
//!
//! A noisy machine (another job, a slower CPU, a throttled clock) changes every wall-clock time,
//! so no time is compared with a committed one. Each hot path is timed beside a fixed
//! calibration loop in the same process, interleaved round by round, and what is compared is the
//! ratio of the two: how many calibration loops one unit of the hot path costs. Within a round
//! each side keeps the fastest of its samples (noise only ever adds time), and the figure of a
//! path is the median of its rounds' ratios.
//!
//! Every workload is seeded and deterministic (the same units of work in every run): the field
//! paths use a seeded, untrained network of the default architecture (an evaluation costs the
//! same whatever the weights), the planner paths the exact constant-speed field
//! ([`ConstantSpeedField`]) on seeded tabletop queries it solves, so the arm side (grasps, IK,
//! collision checks, smoothing, validation) is what they time.
//!
//! - [`Workload`]: one hot path, its unit of work, built by [`workloads`].
//! - [`measure`]: the figures of a list of workloads ([`Report`]).

use std::hint::black_box;
use std::time::Instant;

use anyhow::{Result, bail};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

/// The schema of [`Report`]; bumped when its meaning changes.
pub const REPORT_SCHEMA: u32 = 1;

/// One hot path: a name, what one unit of it is, and the closure that does one unit.
pub struct Workload<'a> {
    /// The path's name (`field_eval_b1`, `omanip_plan`, ...), the key of the baseline.
    pub name: &'static str,
    /// One unit of work, in words.
    pub unit: &'static str,
    run: Box<dyn FnMut() + 'a>,
}

impl std::fmt::Debug for Workload<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Workload").field("name", &self.name).field("unit", &self.unit).finish()
    }
}

impl<'a> Workload<'a> {
    fn new(name: &'static str, unit: &'static str, run: impl FnMut() + 'a) -> Workload<'a> {
        Workload { name, unit, run: Box::new(run) }
    }
}

/// The figures of one run ([`measure`]), written as JSON by `pomnetf-hotpaths`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Report {
    /// [`REPORT_SCHEMA`].
    pub schema: u32,
    /// The build profile the figures come from (`debug` or `release`): ratios of one profile
    /// say nothing about the other.
    pub build: String,
    /// Rounds per path.
    pub rounds: usize,
    /// The fastest calibration loop seen, in nanoseconds (for the record; not compared).
    pub calibration_ns: f64,
    /// One entry per hot path, in the order measured.
    pub paths: Vec<PathFigure>,
}

/// The figure of one hot path.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PathFigure {
    /// The path's name.
    pub name: String,
    /// One unit of work, in words.
    pub unit: String,
    /// The median over rounds of (fastest unit time / fastest calibration time): the compared
    /// figure.
    pub ratio: f64,
    /// The smallest and largest round ratio (the spread of this run).
    pub ratio_min: f64,
    /// See `ratio_min`.
    pub ratio_max: f64,
    /// The fastest unit time seen, in nanoseconds (for the record; not compared).
    pub unit_ns: f64,
}

/// The build profile of this binary.
pub fn build_profile() -> &'static str {
    if cfg!(debug_assertions) { "debug" } else { "release" }
}

/// The calibration loop: a fixed mix of what the hot paths do (dense f64 arithmetic and
/// dependent loads from an L2-sized table), independent of every crate of the workspace.
#[derive(Debug)]
pub struct Calibration {
    a: Vec<f64>,
    b: Vec<f64>,
    c: Vec<f64>,
    table: Vec<u32>,
}

/// The side of the calibration's matrices.
const CAL_N: usize = 40;
/// Dependent loads per calibration loop.
const CAL_LOADS: usize = 20_000;

impl Default for Calibration {
    fn default() -> Calibration {
        let mut rng = ChaCha8Rng::seed_from_u64(11);
        let mut draw = || rand::Rng::random::<f64>(&mut rng) - 0.5;
        let a: Vec<f64> = (0..CAL_N * CAL_N).map(|_| draw()).collect();
        let b: Vec<f64> = (0..CAL_N * CAL_N).map(|_| draw()).collect();
        // A random cyclic permutation of 64k entries (256 KiB): every load depends on the last.
        let n = 1 << 16;
        let mut order: Vec<u32> = (0..n as u32).collect();
        let mut rng = ChaCha8Rng::seed_from_u64(12);
        for i in (1..n).rev() {
            let j = rand::Rng::random_range(&mut rng, 0..i);
            order.swap(i, j);
        }
        let mut table = vec![0u32; n];
        for w in 0..n {
            table[order[w] as usize] = order[(w + 1) % n];
        }
        Calibration { a, b, c: vec![0.0; CAL_N * CAL_N], table }
    }
}

impl Calibration {
    /// One calibration loop.
    pub fn run(&mut self) {
        let n = CAL_N;
        for i in 0..n {
            for j in 0..n {
                let mut s = 0.0;
                for k in 0..n {
                    s += self.a[i * n + k] * self.b[k * n + j];
                }
                self.c[i * n + j] = s.tanh();
            }
        }
        std::mem::swap(&mut self.a, &mut self.c);
        let mut at = (black_box(self.a[0]).to_bits() as usize) % self.table.len();
        for _ in 0..CAL_LOADS {
            at = self.table[at] as usize;
        }
        black_box(at);
    }
}

/// Nanoseconds per call of `f`, over `reps` calls.
fn time_per_call(f: &mut dyn FnMut(), reps: usize) -> f64 {
    let t = Instant::now();
    for _ in 0..reps {
        f();
    }
    t.elapsed().as_secs_f64() * 1e9 / reps as f64
}

/// Calls of `f` that take about `target_ns` (at least one).
fn reps_for(f: &mut dyn FnMut(), target_ns: f64) -> usize {
    let once = time_per_call(f, 1).max(1.0);
    ((target_ns / once).ceil() as usize).clamp(1, 1_000_000)
}

/// Settings of [`measure`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MeasureConfig {
    /// Rounds per path (the figure is their median). Default 7.
    pub rounds: usize,
    /// Samples of each side per round (each side keeps its fastest). Default 3.
    pub samples: usize,
    /// The length of one sample, in milliseconds (a slow unit makes it longer). Default 20.
    pub sample_ms: f64,
}

impl Default for MeasureConfig {
    fn default() -> MeasureConfig {
        MeasureConfig { rounds: 7, samples: 3, sample_ms: 20.0 }
    }
}

/// Times every workload beside the calibration loop (see the module doc); `progress` is
/// called with each path's name before it is measured.
pub fn measure(
    workloads: &mut [Workload<'_>],
    cfg: &MeasureConfig,
    mut progress: impl FnMut(&str),
) -> Result<Report> {
    if cfg.rounds == 0 || cfg.samples == 0 || cfg.sample_ms.is_nan() || cfg.sample_ms <= 0.0 {
        bail!("rounds, samples and sample_ms must be positive, got {cfg:?}");
    }
    let mut cal = Calibration::default();
    let mut cal_fn = || cal.run();
    let target_ns = cfg.sample_ms * 1e6;
    // Warm the calibration up before sizing its samples.
    time_per_call(&mut cal_fn, 10);
    let cal_reps = reps_for(&mut cal_fn, target_ns);
    let mut best_cal = f64::INFINITY;
    let mut paths = Vec::with_capacity(workloads.len());
    for w in workloads.iter_mut() {
        progress(w.name);
        // One unit warms caches and lazy state up, and sizes the samples.
        (w.run)();
        let reps = reps_for(&mut w.run, target_ns);
        let mut ratios = Vec::with_capacity(cfg.rounds);
        let mut best_unit = f64::INFINITY;
        for _ in 0..cfg.rounds {
            let (mut c_min, mut u_min) = (f64::INFINITY, f64::INFINITY);
            for _ in 0..cfg.samples {
                c_min = c_min.min(time_per_call(&mut cal_fn, cal_reps));
                u_min = u_min.min(time_per_call(&mut w.run, reps));
            }
            best_cal = best_cal.min(c_min);
            best_unit = best_unit.min(u_min);
            ratios.push(u_min / c_min);
        }
        ratios.sort_by(f64::total_cmp);
        paths.push(PathFigure {
            name: w.name.to_string(),
            unit: w.unit.to_string(),
            ratio: ratios[ratios.len() / 2],
            ratio_min: ratios[0],
            ratio_max: ratios[ratios.len() - 1],
            unit_ns: best_unit,
        });
    }
    Ok(Report {
        schema: REPORT_SCHEMA,
        build: build_profile().to_string(),
        rounds: cfg.rounds,
        calibration_ns: best_cal,
        paths,
    })
}

mod suite;

pub use suite::{Fixtures, WORKLOADS, workloads};

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn unknown_paths_and_bad_settings_are_refused() {
        let fx = Fixtures::new().unwrap();
        let err = workloads(&fx, Some(&["warp_drive".to_string()])).unwrap_err();
        assert!(err.to_string().contains("warp_drive"), "{err}");
        let mut none: Vec<Workload<'_>> = Vec::new();
        let cfg = MeasureConfig { rounds: 0, ..MeasureConfig::default() };
        assert!(measure(&mut none, &cfg, |_| {}).is_err());
    }

    #[test]
    fn a_chosen_path_is_measured_into_a_report_with_a_positive_ratio() {
        let fx = Fixtures::new().unwrap();
        let only = ["ik_warm".to_string(), "robot_collision".to_string()];
        let mut work = workloads(&fx, Some(&only)).unwrap();
        let names: Vec<_> = work.iter().map(|w| w.name).collect();
        assert_eq!(names, ["ik_warm", "robot_collision"]);
        let cfg = MeasureConfig { rounds: 1, samples: 1, sample_ms: 1.0 };
        let mut seen = Vec::new();
        let report = measure(&mut work, &cfg, |n| seen.push(n.to_string())).unwrap();
        assert_eq!(seen, only);
        assert_eq!(report.schema, REPORT_SCHEMA);
        assert_eq!(report.build, build_profile());
        for p in &report.paths {
            assert!(p.ratio.is_finite() && p.ratio > 0.0, "{p:?}");
            assert!(p.ratio_min <= p.ratio && p.ratio <= p.ratio_max, "{p:?}");
        }
    }
}
