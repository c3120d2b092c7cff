//! Studies over many runs: the engine that runs study files (`fdem study`, and
//! `fdem validate` and `fdem sweep`, which run `studies/validation.rhai` and
//! `studies/speed_accuracy.rhai`), and what a case's run left.
pub mod engine;
pub mod outcome;

pub use outcome::{io, peak, smoothed_peak_of, Outcome, SMOOTH_MM};
