//! Helpers shared by the unit tests.

/// Uniform numbers in [0, 1) from a 64-bit LCG, the same sequence for the same seed.
pub fn uniform01(mut seed: u64) -> impl FnMut() -> f64 {
    move || {
        seed = seed
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (seed >> 11) as f64 / (1u64 << 53) as f64
    }
}
