//! What a run reports to: the topology once, then curve rows, frames and progress.
//!
//! Recorders, the curve writer and the progress bar are all [`Sink`]s; the simulation
//! knows no more of them than this trait (as rapier's pipeline reports through an event
//! handler).
use super::Sample;
use crate::error::Result;
use crate::model::{Measure, Model};
use std::sync::atomic::AtomicBool;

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
    /// Fidelity of each block now: [`FIDELITY_RIGID`], [`FIDELITY_ELASTIC`] or
    /// [`FIDELITY_FRACTURABLE`] (a block of fidelity auto is elastic until promoted).
    pub fidelity: &'a [u8],
}

/// Codes of [`Frame::fidelity`].
pub const FIDELITY_RIGID: u8 = 0;
pub const FIDELITY_ELASTIC: u8 = 1;
pub const FIDELITY_FRACTURABLE: u8 = 2;

/// One curve row: the sample and what names its values.
pub struct Row<'a> {
    pub sample: &'a Sample,
    /// The model's measures, in the order of `sample.values`.
    pub measures: &'a [Measure],
    /// The time step of the run (s).
    pub dt: f64,
}

impl Row<'_> {
    /// `(name with unit, value)` of the measures, then of the recorded energies and Δt.
    pub fn scalars(&self) -> Vec<(&str, f64)> {
        let e = &self.sample.energy;
        let mut values: Vec<(&str, f64)> = self
            .measures
            .iter()
            .map(|m| m.name.as_str())
            .zip(self.sample.values.iter().copied())
            .collect();
        values.extend([
            ("kinetic_J", e.kinetic),
            ("strain_J", e.strain),
            ("external_work_J", e.external),
            ("support_work_J", e.support),
            ("joint_work_J", e.joint),
            ("contact_work_J", e.contact),
            ("friction_J", e.friction),
            ("contact_damping_J", e.contact_damping),
            ("crushing_J", e.crushing),
            ("dt_s", self.dt),
        ]);
        values
    }
}

/// Where a run is, for a progress display.
#[derive(Clone, Copy, Debug)]
pub struct Status {
    /// Fraction of the planned duration that has run (0…1).
    pub fraction: f64,
    pub step: u64,
    pub time: f64,
    pub contact_pairs: usize,
    /// Auto blocks promoted to fracturable so far, and auto blocks in all.
    pub promoted: (usize, usize),
}

/// Receives a run's topology once, then its rows, frames and progress. Every method has a
/// default that does nothing, so `()` is the sink of a run that reports nowhere.
pub trait Sink: Send {
    fn topology(&mut self, _model: &Model) -> Result<()> {
        Ok(())
    }
    /// Whether [`Sink::frame`] should be called at all (frames cost a stress pass).
    fn wants_frames(&self) -> bool {
        false
    }
    fn frame(&mut self, _frame: &Frame) -> Result<()> {
        Ok(())
    }
    fn row(&mut self, _row: &Row) -> Result<()> {
        Ok(())
    }
    fn progress(&mut self, _status: &Status) {}
    /// Called once however the run ended; an error here turns a completed run into a failed one.
    fn finish(&mut self) -> Result<()> {
        Ok(())
    }
}

impl Sink for () {}

/// When frames are sent: every `n`-th curve row, or at most `f` per simulated second.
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

/// How a run is controlled from outside: frames, a step limit, and a flag that stops it.
#[derive(Clone, Copy, Debug, Default)]
pub struct RunOptions<'a> {
    pub frames: FrameRate,
    /// Stop the run after this many steps.
    pub max_steps: Option<u64>,
    /// Set (e.g. by Ctrl-C) to stop the run within 64 steps; the sinks are still finished.
    pub interrupt: Option<&'a AtomicBool>,
}

impl RunOptions<'_> {
    pub(crate) fn interrupted(&self) -> bool {
        self.interrupt
            .is_some_and(|f| f.load(std::sync::atomic::Ordering::Relaxed))
    }
}
