//! Contact between triangles: Munjiza–Andrews potential forces, Coulomb friction, NBS-style grid.
mod grid;
mod potential;

pub use grid::ContactGrid;
pub use potential::{pair_forces, ContactLaw, PairOutput};
