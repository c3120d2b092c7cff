//! What a run produced: its curve rows, how it ended, its counts and warnings.
use super::{Energy, StepLimit};

/// One row of the curve.
#[derive(Clone, Debug, PartialEq)]
pub struct Sample {
    pub step: u64,
    pub time: f64,
    pub phase: usize,
    /// Measures, in the model's order (reactions averaged since the previous row).
    pub values: Vec<f64>,
    pub energy: Energy,
}

/// How a run ended.
#[derive(Clone, Debug, PartialEq)]
pub enum EndState {
    Completed,
    /// Stopped at the step limit of the run options.
    Stopped,
    /// Stopped by Ctrl-C.
    Interrupted,
    Unstable(String),
    /// Stopped by an error outside the physics, e.g. a full disk while recording.
    Error(String),
}

impl EndState {
    pub fn label(&self) -> &'static str {
        match self {
            EndState::Completed => "completed",
            EndState::Stopped => "stopped",
            EndState::Interrupted => "interrupted",
            EndState::Error(_) => "error",
            EndState::Unstable(_) => "unstable",
        }
    }
}

/// Everything a run produced.
#[derive(Clone, Debug)]
pub struct RunResult {
    pub measures: Vec<String>,
    pub samples: Vec<Sample>,
    pub end: EndState,
    pub steps: u64,
    pub wall_time: f64,
    /// The step limit of the last phase run.
    pub limit: StepLimit,
    /// Δt of every phase (s): each phase is bounded with the directions it holds.
    pub phase_dt: Vec<f64>,
    /// `(nodes, triangles, crack elements)`; the crack elements split into those inside
    /// units and the mortar joints between blocks in `joint_counts`.
    pub counts: (usize, usize, usize),
    pub joint_counts: (usize, usize),
    /// Crack elements broken by the end of the run.
    pub broken: usize,
    /// Crack elements inside units inserted by the end of the run (0 unless
    /// `numerics.insert_unit_cracks`; those still dormant never took part).
    pub inserted: usize,
    /// Blocks of fidelity `Auto`, and those promoted to fracturable, in order.
    pub auto_blocks: usize,
    pub promotions: Vec<super::Promotion>,
    /// Δt of each phase before the first promotion, where it was longer than full
    /// fidelity's (empty otherwise), and when the run changed to full fidelity's.
    pub unpromoted_dt: Vec<f64>,
    pub step_change: Option<super::StepChange>,
    /// Contact pairs in the last broad-phase list, and how many detections ran.
    pub contact_pairs: usize,
    pub detections: u64,
    /// The phases that an end condition stopped early: `(phase, what, time in s)`.
    pub phase_stops: Vec<(String, String, f64)>,
    /// Checks that passed the run but whose results deserve a second look.
    pub warnings: Vec<String>,
    /// `(block name, largest stress over strength reached)` for every body.
    pub block_strength: Vec<(String, f64)>,
}

impl RunResult {
    /// Column of a measure by name.
    pub fn column(&self, name: &str) -> Option<Vec<f64>> {
        let i = self.measures.iter().position(|m| m == name)?;
        Some(self.samples.iter().map(|s| s.values[i]).collect())
    }

    /// Value of largest magnitude of a measure (0 for a run without rows).
    pub fn peak(&self, name: &str) -> Option<f64> {
        self.column(name)
            .map(|c| super::peak::largest(&c).map_or(0.0, |k| c[k]))
    }

    /// Largest energy residual over the rows relative to the largest energy term reached
    /// in the run (so that the first steps, where every term is nearly zero, do not count
    /// as large relative errors).
    pub fn energy_error(&self) -> f64 {
        let residual = self
            .samples
            .iter()
            .map(|s| s.energy.residual().abs())
            .fold(0.0, f64::max);
        let scale = self
            .samples
            .iter()
            .map(|s| s.energy.scale())
            .fold(0.0, f64::max);
        if scale > 0.0 {
            residual / scale
        } else {
            0.0
        }
    }
}
