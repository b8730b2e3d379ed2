//! Cases planned in parallel with the outcomes of a sequential run: [`in_parallel`] on
//! [`planning_threads`] threads, each with its own state (its planners).

use std::sync::Mutex;
use std::sync::atomic::{AtomicUsize, Ordering};

use anyhow::Context;

/// `f(state, i)` for every `i` in `0..n` on `threads` scoped threads, each with its own
/// `state` from `init` (built on that thread), the results in the order of `i`; the first
/// error (naming its index) stops the workers.
pub fn in_parallel<S, T: Send>(
    n: usize,
    threads: usize,
    init: impl Fn() -> anyhow::Result<S> + Sync,
    f: impl Fn(&S, usize) -> anyhow::Result<T> + Sync,
) -> anyhow::Result<Vec<T>> {
    let next = AtomicUsize::new(0);
    let failed = std::sync::atomic::AtomicBool::new(false);
    let slots: Mutex<Vec<Option<T>>> = Mutex::new((0..n).map(|_| None).collect());
    let worker = || -> anyhow::Result<()> {
        let state = init()?;
        loop {
            let i = next.fetch_add(1, Ordering::Relaxed);
            if i >= n || failed.load(Ordering::Relaxed) {
                return Ok(());
            }
            match f(&state, i).with_context(|| format!("case {i}")) {
                Ok(v) => slots.lock().expect("no worker panics holding the lock")[i] = Some(v),
                Err(e) => {
                    failed.store(true, Ordering::Relaxed);
                    return Err(e);
                }
            }
        }
    };
    std::thread::scope(|scope| -> anyhow::Result<()> {
        let handles: Vec<_> =
            (0..threads.clamp(1, n.max(1))).map(|_| scope.spawn(worker)).collect();
        let mut first = Ok(());
        for h in handles {
            let res = h.join().map_err(|_| anyhow::anyhow!("a worker thread panicked"))?;
            if first.is_ok() {
                first = res;
            }
        }
        first
    })?;
    Ok(slots
        .into_inner()
        .expect("the workers are done")
        .into_iter()
        .map(|v| v.expect("every index done"))
        .collect())
}

/// Cases planned at once: one per core (`std::thread::available_parallelism`), or
/// `POMNETF_PLANNING_THREADS`. Outcomes do not depend on it (every call is seeded and stops on
/// work budgets); the measured times do a little (cores share caches and memory bandwidth).
pub fn planning_threads() -> usize {
    std::env::var("POMNETF_PLANNING_THREADS")
        .ok()
        .and_then(|v| v.parse::<usize>().ok())
        .filter(|&t| t > 0)
        .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()))
}

#[cfg(test)]
mod tests;
