//! The Rhai front end: functions that fill a [`ModelBuilder`](crate::ModelBuilder), and the runner.
mod api;
mod convert;
mod docs;
mod ground_api;
mod keys;
mod options;
mod run_api;
mod runner;
mod shapes;
mod specs;
mod stdlib;

pub use api::UNITS;
pub use docs::{api_markdown, registered_names, API_DOCS};
pub(crate) use docs::{named, readable};
pub(crate) use runner::script_error;
pub use runner::{
    run_script, Progress, RecordSpec, RunRecord, ScriptOptions, INTERRUPTED, MAX_OPERATIONS,
};
pub use stdlib::{write_stdlib, EmbeddedStdlib, MODULES as STDLIB_MODULES};
