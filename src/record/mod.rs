//! Recording runs frame by frame to MCAP, and reading recordings back for replay.
mod mcap_file;
mod replay;
mod vtk;

pub use mcap_file::McapRecorder;
pub use replay::{read_recording, render_frame, RecordedFrame, Recording};
pub use vtk::write_vtk;

use crate::error::Result;
use crate::model::Model;

/// One recorded instant: slices of the simulation's arrays, no copies.
pub struct Frame<'a> {
    pub step: u64,
    pub time: f64,
    pub positions: &'a [[f64; 2]],
    pub joint_state: &'a [[crate::joint::PointState; 3]],
    pub broken: &'a [bool],
    /// Biot stress `[σx, σy, τxy]` of each triangle in its material frame (Pa).
    pub stress: &'a [[f64; 3]],
    /// Largest compressive strain reached along x and y by each triangle.
    pub compression: &'a [[f64; 2]],
}

/// Receives the topology once, then frames and scalar rows.
pub trait Recorder: Send {
    fn topology(&mut self, model: &Model) -> Result<()>;
    fn frame(&mut self, frame: &Frame) -> Result<()>;
    /// One curve row: `(name with unit, value)`.
    fn scalars(&mut self, step: u64, time: f64, values: &[(&str, f64)]) -> Result<()>;
    fn finish(&mut self) -> Result<()>;
}

/// Set by Ctrl-C: runs stop at their next curve row, and recordings are closed cleanly.
pub static INTERRUPTED: std::sync::atomic::AtomicBool = std::sync::atomic::AtomicBool::new(false);
