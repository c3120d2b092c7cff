//! Typed errors carrying the ids of what went wrong.
use crate::geometry::MeshError;

/// Everything that can stop fdem.
#[derive(Debug, thiserror::Error)]
pub enum FdemError {
    #[error("invalid model: {0}")]
    Invalid(String),
    #[error("block `{block}` (id {id}): {source}")]
    Mesh {
        block: String,
        id: usize,
        source: MeshError,
    },
    #[error("block `{block}`: unknown material `{solid}`")]
    UnknownSolid { block: String, solid: String },
    #[error("blocks `{a}` and `{b}` overlap")]
    Overlap { a: String, b: String },
    /// The selection as written, and what may explain it (empty or starting with " (").
    #[error("selection `{0}` matches no node{1}")]
    EmptySelection(String, String),
    #[error("unknown measure `{0}`")]
    UnknownMeasure(String),
    #[error("unstable at step {step} (t = {time:.6e} s): {reason}")]
    Unstable {
        step: u64,
        time: f64,
        reason: String,
    },
    #[error("{file}:{line}:{col}: {message}")]
    Script {
        file: String,
        line: usize,
        col: usize,
        message: String,
    },
    /// A study that cannot run as declared (its file and what is wrong).
    #[error("{0}")]
    Study(String),
    #[error("{path}: {source}")]
    Io {
        path: String,
        source: std::io::Error,
    },
}

pub type Result<T> = std::result::Result<T, FdemError>;
