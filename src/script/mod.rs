//! The Rhai front end: functions that fill a [`ModelBuilder`](crate::ModelBuilder), and the runner.
mod api;
mod convert;
mod runner;

pub use runner::{run_script, RunRecord, ScriptOptions};
