//! Crack elements: Munjiza's combined single and smeared crack model.
mod crack;
mod lanes;
mod softening;

pub use crack::{
    crack_edge_frame, crack_forces, crack_point_traction, crack_stored_energy,
    inserted_point_state, intact_crack_forces, point_is_intact, strength_reached, CrackLaw,
    CrackOutput, CrackPoint, PointState,
};
pub use lanes::{intact_crack_forces_lanes, LANES};
pub use softening::{softening, SOFTENING_INTEGRAL};

/// Random intact-path test cases shared by the crack and lane tests.
#[cfg(test)]
pub(crate) mod random {
    /// Uniform numbers in [−½, ½), the same sequence for the same seed.
    pub fn uniform(seed: u64) -> impl FnMut() -> f64 {
        let mut u = crate::testing::uniform01(seed);
        move || u() - 0.5
    }

    /// A crack element of length `h` turned by a random angle, its nodes moved by up to
    /// ±1.5 `op`: about as often inside its elastic limits as outside.
    pub fn element(rnd: &mut impl FnMut() -> f64, h: f64, op: f64) -> [[f64; 2]; 4] {
        let a = 6.0 * rnd();
        let (c, sn) = (a.cos(), a.sin());
        let base = [[0.0, 0.0], [h, 0.0], [h, 0.0], [0.0, 0.0]];
        base.map(|p| {
            let q = [p[0] + 3.0 * op * rnd(), p[1] + 3.0 * op * rnd()];
            [c * q[0] - sn * q[1], sn * q[0] + c * q[1]]
        })
    }
}
