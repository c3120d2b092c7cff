//! Crushing of units: a Hill-type compression surface coupling σx, σy and τxy.
use super::{CompressionCurve, CompressionSpec, Orthotropic};

/// The compression law of a material as the user gives it: one hardening/softening
/// curve per material axis and the two shape parameters of the Hill-type surface.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HillSpec {
    pub x: CompressionSpec,
    pub y: CompressionSpec,
    /// β: coupling of the normal stresses (−1 with γ = 3 is von Mises when fcx = fcy).
    pub beta: f64,
    /// γ: weight of the shear stress.
    pub gamma: f64,
}

impl HillSpec {
    /// The isotropic-limit surface (β = −1, γ = 3) over the two axes' curves.
    pub fn new(x: CompressionSpec, y: CompressionSpec) -> Self {
        Self {
            x,
            y,
            beta: -1.0,
            gamma: 3.0,
        }
    }

    /// Checks β and γ; the error names the parameter.
    pub fn check_shape(&self) -> Result<(), String> {
        if !(self.beta > -2.0 && self.beta < 2.0) {
            return Err(format!(
                "hill_beta = {} must lie in (−2, 2) for a closed surface",
                self.beta
            ));
        }
        if !(self.gamma > 0.0 && self.gamma.is_finite()) {
            return Err(format!("hill_gamma = {} must be positive", self.gamma));
        }
        Ok(())
    }
}

/// Plastic state of one triangle, in its material frame.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct PlasticState {
    /// Plastic strain `[εx, εy, εxy]` (tensor shear component).
    pub strain: [f64; 3],
    /// Equivalent plastic strain κ (work-equivalent, compression positive).
    pub kappa: f64,
    /// Plastic work dissipated so far per unit volume (J/m³).
    pub work: f64,
    /// The surface at `kappa`, `(ρ, σ̄x σ̄y)`, kept so that an elastic step needs no curve
    /// evaluation (unused while `kappa` is 0: the surface is then that of σb).
    pub surface: [f64; 2],
}

/// The compression law of one element: the axes' curves for its size and the surface.
///
/// ```text
/// q(σ) = ρ σx² + β σx σy + σy²/ρ + γ τxy²,    ρ = σ̄y/σ̄x
/// f(σ, κ) = q(σ) − σ̄x(κ) σ̄y(κ) ≤ 0                       (Lourenço, de Borst & Rots 1997)
/// Δεp = Δλ ∂q/∂σ,   Δw = σ · Δεp = 2 Δλ q,   Δκ = Δw / sqrt(σ̄x σ̄y)
/// ```
/// Dividing by `σ̄x σ̄y` gives the familiar `σx²/σ̄x² + β σxσy/(σ̄xσ̄y) + σy²/σ̄y² +
/// γ τ²/(σ̄xσ̄y) = 1`: uniaxial compression along x or y yields at σ̄x or σ̄y, and any
/// principal direction crushes. The surface acts unless both principal stresses are
/// tensile (tension is the crack elements' part).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HillCompression {
    pub x: CompressionCurve,
    pub y: CompressionCurve,
    pub beta: f64,
    pub gamma: f64,
}

impl HillCompression {
    /// Builds the law for an element of size `h` with axis moduli `ex`, `ey`.
    pub fn new(spec: &HillSpec, ex: f64, ey: f64, h: f64) -> Result<Self, String> {
        spec.check_shape()?;
        Ok(Self {
            x: CompressionCurve::new(&spec.x, ex, h).map_err(|e| format!("along x: {e}"))?,
            y: CompressionCurve::new(&spec.y, ey, h).map_err(|e| format!("along y: {e}"))?,
            beta: spec.beta,
            gamma: spec.gamma,
        })
    }

    /// Strengths `(σ̄x, σ̄y)` at equivalent plastic strain `kappa`.
    #[inline(always)]
    pub fn strengths(&self, kappa: f64) -> (f64, f64) {
        (self.x.strength(kappa), self.y.strength(kappa))
    }

    /// `q(σ)` of the surface with strength ratio `rho`.
    #[inline(always)]
    fn q(&self, s: [f64; 3], rho: f64) -> f64 {
        rho * s[0] * s[0] + self.beta * s[0] * s[1] + s[1] * s[1] / rho + self.gamma * s[2] * s[2]
    }

    /// Stress returned onto the surface from the elastic trial stress `trial`
    /// (`[σx, σy, τxy]`, Pa), and the new state. Backward Euler:
    ///
    /// ```text
    /// σ = (I + Δλ C P)⁻¹ σ_trial,   P = ∂²q/∂σ² (with ρ of the current strengths),
    /// sqrt(q(σ)) = sqrt(σ̄x σ̄y)(κ + 2 Δλ sqrt(q(σ)))      solved for Δλ in a bracket
    /// ```
    /// The strength ratio ρ is iterated to its value at the step's end (to 1e-6, at most 8 passes;
    /// the small increments of an explicit step need one).
    #[inline]
    pub fn return_map(
        &self,
        trial: [f64; 3],
        c: &Orthotropic,
        state: PlasticState,
    ) -> ([f64; 3], PlasticState) {
        let s = trial;
        // both principal stresses tensile: σ1 + σ2 ≥ 0 and σ1 σ2 ≥ 0
        if s[0] + s[1] >= 0.0 && s[0] * s[1] - s[2] * s[2] >= 0.0 {
            return (trial, state);
        }
        // a triangle that never yielded is checked against the first yield, σb; one that
        // did, against the surface it keeps
        let [rho0, ab0] = if state.kappa == 0.0 {
            [self.y.sb / self.x.sb, self.x.sb * self.y.sb]
        } else {
            state.surface
        };
        if self.q(s, rho0) <= ab0 {
            return (trial, state);
        }
        let mut rho = rho0;
        let mut out = (trial, state);
        let mut dl = 0.0;
        for _ in 0..8 {
            dl = self.solve_multiplier(trial, c, state.kappa, rho, dl);
            let (sn, q) = self.stress_at(trial, c, rho, dl);
            let flow = [
                dl * (2.0 * rho * sn[0] + self.beta * sn[1]),
                dl * (self.beta * sn[0] + 2.0 * sn[1] / rho),
                dl * self.gamma * sn[2], // tensor component: ½ of the engineering Δγ
            ];
            let kappa = state.kappa + 2.0 * dl * q.sqrt();
            out = (
                sn,
                PlasticState {
                    strain: [
                        state.strain[0] + flow[0],
                        state.strain[1] + flow[1],
                        state.strain[2] + flow[2],
                    ],
                    kappa,
                    work: state.work + 2.0 * dl * q,
                    surface: [0.0; 2],
                },
            );
            let (a1, b1) = self.strengths(kappa);
            let next = b1 / a1;
            out.1.surface = [next, a1 * b1];
            if (next - rho).abs() <= 1e-6 * rho {
                break;
            }
            rho = next;
        }
        out
    }

    /// `σ(Δλ) = (I + Δλ C P)⁻¹ σ_trial` and its `q`. Above Δλ = 1 (far beyond any
    /// physical multiplier, which is a strain over a stress) the normal block is solved as
    /// `(1/Δλ) (I/Δλ + C P)⁻¹ σ_trial`, so that a bracket searched that far out cannot
    /// overflow the determinant into a NaN.
    #[inline(always)]
    fn stress_at(&self, t: [f64; 3], c: &Orthotropic, rho: f64, dl: f64) -> ([f64; 3], f64) {
        let (p11, p12, p22) = (2.0 * rho, self.beta, 2.0 / rho);
        // M = I + Δλ Cn Pn (normal block); the shear decouples
        let a = [
            c.q11 * p11 + c.q12 * p12,
            c.q11 * p12 + c.q12 * p22,
            c.q12 * p11 + c.q22 * p12,
            c.q12 * p12 + c.q22 * p22,
        ];
        let (scale, diag, off) = if dl > 1.0 {
            (1.0 / dl, 1.0 / dl, 1.0)
        } else {
            (1.0, 1.0, dl)
        };
        let m11 = diag + off * a[0];
        let m12 = off * a[1];
        let m21 = off * a[2];
        let m22 = diag + off * a[3];
        let det = m11 * m22 - m12 * m21;
        let s = [
            scale * (m22 * t[0] - m12 * t[1]) / det,
            scale * (m11 * t[1] - m21 * t[0]) / det,
            t[2] / (1.0 + dl * c.g * 2.0 * self.gamma),
        ];
        (s, self.q(s, rho))
    }

    /// Residual of the consistency condition at multiplier `dl`.
    #[inline(always)]
    fn residual(&self, t: [f64; 3], c: &Orthotropic, kappa0: f64, rho: f64, dl: f64) -> f64 {
        let (_, q) = self.stress_at(t, c, rho, dl);
        let r = q.sqrt();
        let (a, b) = self.strengths(kappa0 + 2.0 * dl * r);
        r - (a * b).sqrt()
    }

    /// The multiplier Δλ ≥ 0 that puts the stress on the surface: a bracket around
    /// `guess` (the previous pass's multiplier) or, without one, around a uniaxial
    /// estimate with the stiffer modulus, then the Illinois variant of regula falsi.
    fn solve_multiplier(
        &self,
        t: [f64; 3],
        c: &Orthotropic,
        kappa0: f64,
        rho: f64,
        guess: f64,
    ) -> f64 {
        let f = |dl: f64| self.residual(t, c, kappa0, rho, dl);
        let (a, b) = self.strengths(kappa0);
        let scale = (a * b).sqrt();
        let tol = 1e-10 * scale;
        let (x0, step) = if guess > 0.0 {
            (guess, 1.02)
        } else {
            let e = c.q11.max(c.q22);
            (
                ((self.q(t, rho).sqrt() / scale - 1.0) / (2.0 * e)).max(1e-30),
                2.0,
            )
        };
        let f0 = f(x0);
        if f0.abs() <= tol {
            return x0;
        }
        let (mut lo, mut f_lo, mut hi, mut f_hi) = (x0, f0, x0, f0);
        let mut k = step;
        for _ in 0..200 {
            if f_lo > 0.0 && f_hi < 0.0 {
                break;
            }
            if f0 > 0.0 {
                // the root lies above: move the upper end out
                lo = hi;
                f_lo = f_hi;
                // finite however far the bracket is pushed out
                hi = (hi * k).min(1e300);
                f_hi = f(hi);
            } else {
                // the root lies below: move the lower end in, down to 0
                hi = lo;
                f_hi = f_lo;
                lo /= k;
                if lo < 1e-12 * x0 {
                    lo = 0.0;
                }
                f_lo = f(lo);
                if lo == 0.0 && f_lo <= 0.0 {
                    return 0.0;
                }
            }
            k *= k;
        }
        if !(f_lo > 0.0 && f_hi < 0.0) {
            return hi;
        }
        let mut side = 0;
        for _ in 0..100 {
            let m = (lo * f_hi - hi * f_lo) / (f_hi - f_lo);
            let fm = f(m);
            if fm.abs() <= tol || hi - lo <= 1e-15 * hi {
                return m;
            }
            if fm > 0.0 {
                lo = m;
                f_lo = fm;
                if side == 1 {
                    f_hi *= 0.5;
                }
                side = 1;
            } else {
                hi = m;
                f_hi = fm;
                if side == -1 {
                    f_lo *= 0.5;
                }
                side = -1;
            }
        }
        0.5 * (lo + hi)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fem::{stress_path, PathPoint};

    const FC: f64 = 10.5e6;

    fn law(gfc_y: f64) -> (HillCompression, Orthotropic) {
        let (ex, ey) = (7.52e9, 3.96e9);
        let spec = HillSpec::new(
            CompressionSpec::new(FC, 2.0 * FC / ex, 20_000.0),
            CompressionSpec::new(FC, 2.0 * FC / ey, gfc_y),
        );
        (
            HillCompression::new(&spec, ex, ey, 0.05).unwrap(),
            Orthotropic::new(ex, ey, 0.09, 3e9),
        )
    }

    fn peak(path: &[PathPoint]) -> f64 {
        path.iter().map(|p| p.stress).fold(0.0, f64::max)
    }

    fn drive(
        h: &HillCompression,
        c: &Orthotropic,
        load: [f64; 3],
        n: usize,
        de: f64,
    ) -> Vec<PathPoint> {
        stress_path(h, c, load, (1..=n).map(|k| k as f64 * de))
    }

    #[test]
    fn uniaxial_compression_peaks_at_fc_along_both_axes() {
        let (h, c) = law(20_000.0);
        for load in [[-1.0, 0.0, 0.0], [0.0, -1.0, 0.0]] {
            let path = drive(&h, &c, load, 400, 2e-5);
            let p = peak(&path);
            assert!((p / FC - 1.0).abs() < 2e-3, "{load:?}: peak {p:.4e}");
        }
    }

    #[test]
    fn a_diagonal_strut_crushes_at_fc() {
        // uniaxial compression at 45° to the material axes: σx = σy = −σ/2, τ = σ/2
        let (h, c) = law(20_000.0);
        let path = drive(&h, &c, [-0.5, -0.5, 0.5], 400, 2e-5);
        let p = peak(&path);
        assert!((p / FC - 1.0).abs() < 0.02, "strut peak {p:.4e}");
    }

    #[test]
    fn pure_shear_yields_at_the_von_mises_limit() {
        let (h, c) = law(20_000.0);
        let path = drive(&h, &c, [0.0, 0.0, 1.0], 400, 2e-5);
        let p = peak(&path);
        assert!(
            (p / (FC / 3f64.sqrt()) - 1.0).abs() < 2e-3,
            "shear peak {p:.4e}"
        );
    }

    #[test]
    fn tension_is_left_to_the_crack_elements() {
        let (h, c) = law(20_000.0);
        let t = [3.0 * FC, 2.0 * FC, 0.1 * FC];
        let (s, st) = h.return_map(t, &c, PlasticState::default());
        assert_eq!(s, t);
        assert_eq!(st, PlasticState::default());
    }

    #[test]
    fn returned_stress_lies_on_the_surface_and_dissipates() {
        let (h, c) = law(15_000.0);
        let mut state = PlasticState::default();
        let mut rng = crate::testing::uniform01(7);
        for _ in 0..2000 {
            let t = [
                -3.0 * FC * rng(),
                (1.0 - 3.0 * rng()) * FC,
                (rng() - 0.5) * 2.0 * FC,
            ];
            let (s, st) = h.return_map(t, &c, state);
            let (a, b) = h.strengths(st.kappa);
            let q = h.q(s, b / a);
            if st != state {
                assert!(st.kappa > state.kappa && st.work > state.work);
                let off = q.sqrt() / (a * b).sqrt() - 1.0;
                assert!(off.abs() < 1e-6, "off the surface by {off:.3e}");
                state = PlasticState {
                    strain: [0.0; 3],
                    ..st
                };
                if state.kappa > 0.02 {
                    state = PlasticState::default();
                }
            } else {
                assert!(q <= a * b * (1.0 + 1e-12) || (t[0] + t[1] >= 0.0));
            }
        }
    }
}
