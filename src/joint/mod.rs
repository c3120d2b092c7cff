//! Crack elements: Munjiza's combined single and smeared crack model.
mod crack;
mod lanes;
mod softening;

pub use crack::{
    crack_forces, crack_point_traction, crack_stored_energy, intact_crack_forces, point_is_intact,
    CrackLaw, CrackOutput, CrackPoint, PointState,
};
pub use lanes::{intact_crack_forces_lanes, LANES};
pub use softening::{softening, SOFTENING_INTEGRAL};
