//! The model: a builder that scripts fill, and the validated, immutable model it builds.
mod assemble;
pub mod builder;
mod pieces;
mod types;

pub use builder::{ModelBuilder, Origin};
pub use types::*;
