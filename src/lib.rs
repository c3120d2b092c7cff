//! fdem: combined finite-discrete element simulation of masonry, scripted in Rhai.
pub mod bench;
pub mod contact;
pub mod error;
pub mod fem;
pub mod geometry;
pub mod joint;
pub mod model;
pub mod output;
pub mod record;
pub mod script;
pub mod sim;
#[cfg(test)]
mod testing;

pub use error::{FdemError, Result};
pub use model::{Model, ModelBuilder};
pub use sim::{RunResult, Simulation};
