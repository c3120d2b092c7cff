//! Studies over many runs: `fdem validate` (the paper's walls against the tests) and
//! `fdem sweep` (the speed–accuracy sweeps), each a list of named script cases.
pub mod cases;
mod convergence;
pub mod corners;
pub mod engine;
mod insertion;
pub mod mechanisms;
pub mod peer;
pub mod reference;
mod rigs;
mod selective;
mod shear_bounds;
mod summary;
pub mod validate;
mod validate_cases;

pub use cases::{peak, raw_peak, ringing, run_case, Case, Outcome, SMOOTH_MM};
