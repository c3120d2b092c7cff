//! Keeps the pool's other workers stealing, not sleeping, while a run steps.
//!
//! A step of a small model has four parallel stages of 20–80 µs each. A rayon worker that
//! finds no work yields and then sleeps, and waking it costs about as much as a stage, so
//! on J4D the second thread hardly ever took part. While a run is stepping, one helper
//! job per other worker loops on [`rayon::yield_now`], which steals and runs the stages'
//! halves as soon as they are split off. The arithmetic is untouched: results stay
//! bit-identical for any thread count.
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};

/// Set in the helpers' counter once the runner stops waiting for them.
const CLOSED: usize = 1 << (usize::BITS - 1);

/// How long the runner waits for its helpers to start (other runs may hold the workers).
const START_WAIT: std::time::Duration = std::time::Duration::from_millis(2);

/// Idle rounds of a helper between two yields to the operating system.
const SPINS_PER_OS_YIELD: u32 = 256;

/// Runs `f` on a worker of the current pool while the other workers keep stealing.
pub(crate) fn with_warm_pool<R: Send>(f: impl FnOnce() -> R + Send) -> R {
    let helpers = rayon::current_num_threads() - 1;
    let started = AtomicUsize::new(0);
    let done = AtomicBool::new(false);
    let mut out = None;
    rayon::scope(|s| {
        for _ in 0..helpers {
            s.spawn(|_| steal_until(&started, &done));
        }
        // wait (briefly) until the helpers run on the other workers, then close the door:
        // a helper starting later returns at once, so this worker never runs one itself
        let clock = std::time::Instant::now();
        while started.load(Ordering::Acquire) < helpers && clock.elapsed() < START_WAIT {
            std::hint::spin_loop();
        }
        started.fetch_or(CLOSED, Ordering::AcqRel);
        out = Some(f());
        done.store(true, Ordering::Release);
    });
    out.unwrap()
}

/// A helper: runs whatever work the pool has until `done`.
fn steal_until(started: &AtomicUsize, done: &AtomicBool) {
    if started.fetch_add(1, Ordering::AcqRel) & CLOSED != 0 {
        return;
    }
    let mut idle = 0u32;
    while !done.load(Ordering::Acquire) {
        if rayon::yield_now() == Some(rayon::Yield::Executed) {
            idle = 0;
        } else {
            idle += 1;
            if idle.is_multiple_of(SPINS_PER_OS_YIELD) {
                std::thread::yield_now();
            } else {
                std::hint::spin_loop();
            }
        }
    }
}
