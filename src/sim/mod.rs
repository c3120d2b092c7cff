//! The explicit FEM/DEM simulation: flat arrays, one-screen step, phases and sinks.
mod arrays;
mod checks;
mod contacts;
mod energy;
mod forces;
mod ledger;
mod loading;
mod rigid;
mod run;
mod runner;
mod simulation;
mod sink;
mod state;
mod step;
mod timestep;
mod warm;

pub use arrays::Arrays;
pub use checks::INERTIA_RATIO;
pub(crate) use contacts::Contacts;
pub use energy::Energy;
pub use ledger::Ledger;
pub(crate) use loading::Loading;
pub use run::{EndState, RunResult, Sample};
pub use simulation::{Simulation, StageClock, MAX_STEPS};
pub use sink::{Frame, FrameRate, Row, RunOptions, Sink, Status};
pub use state::State;
pub use timestep::StepLimit;
