//! Recording runs frame by frame to MCAP, and reading recordings back for replay.
mod foxglove;
mod mcap_file;
mod replay;
#[cfg(feature = "rerun")]
mod rrd;
mod vtk;

pub use foxglove::{scene_update, SceneUpdate, SCENE as FOXGLOVE_SCENE};
pub use mcap_file::McapRecorder;
pub use replay::{read_recording, render_frame, BodyInfo, RecordedFrame, Recording, Topology};
#[cfg(feature = "rerun")]
pub use rrd::{convert_to_rrd, RrdRecorder};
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
    /// Plastic state of each triangle (its `kappa` is the equivalent plastic strain).
    pub compression: &'a [crate::fem::PlasticState],
    /// Contact force on each node (N), summed over its contact pairs.
    pub contact: &'a [[f64; 2]],
}

/// Receives the topology once, then frames and scalar rows.
pub trait Recorder: Send {
    fn topology(&mut self, model: &Model) -> Result<()>;
    fn frame(&mut self, frame: &Frame) -> Result<()>;
    /// One curve row: `(name with unit, value)`.
    fn scalars(&mut self, step: u64, time: f64, values: &[(&str, f64)]) -> Result<()>;
    fn finish(&mut self) -> Result<()>;
}

/// The compressive principal stress of `[σx, σy, τxy]` as a positive number (Pa).
pub fn compressive_principal(s: [f64; 3]) -> f64 {
    (-crate::fem::principal_stresses(s).1).max(0.0)
}

/// The colour map of every recorder: white (no compression) to dark blue at `x` = 1, the
/// scale's top; RGB in 0…255.
pub fn stress_rgb(x: f64) -> [u8; 3] {
    let x = x.clamp(0.0, 1.0);
    let lerp = |a: f64, b: f64| (a + (b - a) * x) as u8;
    [lerp(235.0, 20.0), lerp(225.0, 40.0), lerp(210.0, 140.0)]
}

/// Set by Ctrl-C: runs stop at their next curve row, and recordings are closed cleanly.
pub static INTERRUPTED: std::sync::atomic::AtomicBool = std::sync::atomic::AtomicBool::new(false);

/// Sends everything to several recorders (MCAP and Rerun side by side).
#[derive(Default)]
pub struct Recorders(pub Vec<Box<dyn Recorder>>);

impl Recorders {
    /// Returns the first error but still feeds every recorder.
    fn each(&mut self, mut f: impl FnMut(&mut dyn Recorder) -> Result<()>) -> Result<()> {
        let mut first = Ok(());
        for r in &mut self.0 {
            let res = f(r.as_mut());
            if first.is_ok() {
                first = res;
            }
        }
        first
    }
}

impl Recorder for Recorders {
    fn topology(&mut self, model: &Model) -> Result<()> {
        self.each(|r| r.topology(model))
    }
    fn frame(&mut self, frame: &Frame) -> Result<()> {
        self.each(|r| r.frame(frame))
    }
    fn scalars(&mut self, step: u64, time: f64, values: &[(&str, f64)]) -> Result<()> {
        self.each(|r| r.scalars(step, time, values))
    }
    fn finish(&mut self) -> Result<()> {
        self.each(|r| r.finish())
    }
}

/// When frames are recorded: every `n`-th curve row, or at most `f` per simulated second.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum FrameRate {
    Rows(usize),
    PerSecond(f64),
}

impl Default for FrameRate {
    fn default() -> Self {
        FrameRate::Rows(5)
    }
}
