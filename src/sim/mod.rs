//! The explicit FEM/DEM simulation: flat arrays, one-screen step, phases and measures.
mod checks;
mod contact_stage;
mod energy;
mod forces;
mod rigid;
mod run;
mod state;
mod step;
mod timestep;
mod warm;

pub use checks::INERTIA_RATIO;
pub use energy::Energy;
pub use run::{EndState, Progress, RunResult, Sample};
pub use state::{Simulation, StageClock};
pub use timestep::StepLimit;
