//! The softening curve z(D) of the combined single and smeared crack model.

const A: f64 = 0.63;
const B: f64 = 1.8;
const C: f64 = 6.0;

/// `∫₀¹ z(D) dD` for a = 0.63, b = 1.8, c = 6.0 (computed by the test below).
pub const SOFTENING_INTEGRAL: f64 = 0.386_307_29;

/// Munjiza's softening curve, `z(0) = 1`, `z(1) = 0`:
///
/// ```text
/// z(D) = [1 − (a+b−1)/(a+b) · exp(D (a + c b) / ((a+b)(1 − a − b)))] · [a (1−D) + b (1−D)^c]
/// ```
#[inline(always)]
pub fn softening(d: f64) -> f64 {
    if d <= 0.0 {
        return 1.0;
    }
    if d >= 1.0 {
        return 0.0;
    }
    let ab = A + B;
    let e = (d * (A + C * B) / (ab * (1.0 - ab))).exp();
    let one = 1.0 - d;
    (1.0 - (ab - 1.0) / ab * e) * (A * one + B * one.powi(6))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn check_values() {
        for (d, z) in [
            (0.0, 1.0),
            (0.1, 0.8783),
            (0.25, 0.5878),
            (0.5, 0.3041),
            (0.75, 0.1501),
            (1.0, 0.0),
        ] {
            assert!((softening(d) - z).abs() < 1e-4, "z({d}) = {}", softening(d));
        }
    }

    #[test]
    fn integral_matches_constant() {
        let n = 200_000;
        let h = 1.0 / n as f64;
        let s: f64 = (0..n).map(|i| softening((i as f64 + 0.5) * h) * h).sum();
        assert!((s - SOFTENING_INTEGRAL).abs() < 1e-6, "{s}");
    }
}
