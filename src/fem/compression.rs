//! Compression hardening and softening of units along one material axis (paper Fig. 3).

/// Parameters of the compression law along one axis, as the user gives them.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CompressionSpec {
    /// Compressive strength `fc` (Pa, positive).
    pub fc: f64,
    /// Total strain at the peak `εc` (positive, ≥ fc/E).
    pub peak_strain: f64,
    /// Compressive fracture energy `Gfc` (N/m): area of the softening branch above the
    /// residual stress, times the element size.
    pub gfc: f64,
    /// `σb/fc`, where hardening starts (default 1/3).
    pub start_ratio: f64,
    /// `σm/fc`, where parabolic softening turns exponential (default 1/2).
    pub mid_ratio: f64,
    /// `σr/fc`, the residual stress (default 1/10).
    pub residual_ratio: f64,
    /// Unloading/reloading slope over the initial modulus, `kt/kc` (default 0.935).
    pub unload_ratio: f64,
}

impl CompressionSpec {
    pub fn new(fc: f64, peak_strain: f64, gfc: f64) -> Self {
        Self {
            fc,
            peak_strain,
            gfc,
            start_ratio: 1.0 / 3.0,
            mid_ratio: 0.5,
            residual_ratio: 0.1,
            unload_ratio: 0.935,
        }
    }
}

/// The curve of one axis for one element: compression positive, strain `e`, stress `s`.
///
/// ```text
/// s = E e                                                e ≤ εb = σb/E
/// s = min(E e, σb + (fc − σb) sqrt(2r − r²)),  r = (e − εb)/(εc − εb)      εb < e ≤ εc
/// s = fc − (fc − σm) ((e − εc)/(εm − εc))²                                 εc < e ≤ εm
/// s = σr + (σm − σr) exp(−β (e − εm)),  β = 2 (fc − σm) / ((εm − εc)(σm − σr))    e > εm
/// ```
/// `εm` follows from the regularised energy: `∫_{εc}^{∞} (s − σr) de = Gfc / h`, i.e.
/// `(εm − εc) [(fc − σr) − (fc − σm)/3 + (σm − σr)² / (2 (fc − σm))] = Gfc / h`.
/// Unloading and reloading follow one line of slope `k = (kt/kc) E` from the largest
/// compression reached; below the plastic strain the axis is linear in tension.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CompressionCurve {
    pub e: f64,
    pub fc: f64,
    pub eb: f64,
    pub sb: f64,
    pub ec: f64,
    pub em: f64,
    pub sm: f64,
    pub sr: f64,
    pub beta: f64,
    pub k: f64,
}

impl CompressionCurve {
    /// Builds the curve for modulus `e_mod` and element size `h`; the error names the field.
    pub fn new(spec: &CompressionSpec, e_mod: f64, h: f64) -> Result<Self, String> {
        let s = spec;
        if !(s.fc > 0.0) {
            return Err(format!("fc = {} must be positive", s.fc));
        }
        if !(s.gfc > 0.0) {
            return Err(format!("Gfc = {} must be positive", s.gfc));
        }
        if !(s.residual_ratio >= 0.0
            && s.residual_ratio < s.mid_ratio
            && s.mid_ratio < 1.0
            && s.start_ratio > 0.0
            && s.start_ratio < 1.0)
        {
            return Err("the curve needs 0 ≤ σr < σm < fc and 0 < σb < fc".into());
        }
        if !(s.peak_strain >= s.fc / e_mod) {
            return Err(format!(
                "peak strain εc = {} is below fc/E = {:.3e}",
                s.peak_strain,
                s.fc / e_mod
            ));
        }
        if !(s.unload_ratio > 0.0 && s.unload_ratio <= 1.0) {
            return Err(format!("kt/kc = {} must be in (0, 1]", s.unload_ratio));
        }
        let (fc, sb, sm, sr) = (
            s.fc,
            s.start_ratio * s.fc,
            s.mid_ratio * s.fc,
            s.residual_ratio * s.fc,
        );
        let bracket = (fc - sr) - (fc - sm) / 3.0 + (sm - sr).powi(2) / (2.0 * (fc - sm));
        let span = s.gfc / h / bracket;
        let k = s.unload_ratio * e_mod;
        // steepest softening slope, at εm, must stay below the unloading slope
        if 2.0 * (fc - sm) / span >= k {
            return Err(format!(
                "Gfc = {} N/m is too small for an element of {:.3e} m: the softening branch would snap back (raise Gfc or refine the mesh)",
                s.gfc, h
            ));
        }
        let ec = s.peak_strain;
        Ok(Self {
            e: e_mod,
            fc,
            eb: sb / e_mod,
            sb,
            ec,
            em: ec + span,
            sm,
            sr,
            beta: 2.0 * (fc - sm) / (span * (sm - sr).max(f64::MIN_POSITIVE)),
            k,
        })
    }

    /// Envelope stress at compressive strain `e` (both positive in compression).
    #[inline(always)]
    pub fn envelope(&self, e: f64) -> f64 {
        if e <= self.eb {
            self.e * e
        } else if e <= self.ec {
            let r = ((e - self.eb) / (self.ec - self.eb)).min(1.0);
            (self.e * e).min(self.sb + (self.fc - self.sb) * (2.0 * r - r * r).sqrt())
        } else if e <= self.em {
            let r = (e - self.ec) / (self.em - self.ec);
            self.fc - (self.fc - self.sm) * r * r
        } else {
            self.sr + (self.sm - self.sr) * (-self.beta * (e - self.em)).exp()
        }
    }

    /// Stress at compressive strain `e` given the largest compression `e_max` reached so
    /// far; returns the stress (compression positive, tension negative) and the new `e_max`.
    #[inline(always)]
    pub fn stress(&self, e: f64, e_max: f64) -> (f64, f64) {
        if e >= e_max {
            return (self.envelope(e), e);
        }
        let s_max = self.envelope(e_max);
        // still on the initial elastic line: unload along E
        if s_max >= self.e * e_max * (1.0 - 1e-12) {
            return (self.e * e, e_max);
        }
        let ep = e_max - s_max / self.k;
        (self.k * (e - ep), e_max)
    }

    /// Plastic strain left by the largest compression `e_max`.
    pub fn plastic_strain(&self, e_max: f64) -> f64 {
        let s_max = self.envelope(e_max);
        if s_max >= self.e * e_max * (1.0 - 1e-12) {
            0.0
        } else {
            e_max - s_max / self.k
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn curve(h: f64) -> CompressionCurve {
        CompressionCurve::new(&CompressionSpec::new(10.5e6, 0.004, 20_000.0), 7.52e9, h).unwrap()
    }

    #[test]
    fn softening_energy_is_gfc_over_h() {
        let (h, gfc) = (0.02, 20_000.0);
        let c = curve(h);
        let n = 2_000_000;
        let end = c.em + 40.0 / c.beta;
        let de = (end - c.ec) / n as f64;
        let area: f64 = (0..n)
            .map(|i| (c.envelope(c.ec + (i as f64 + 0.5) * de) - c.sr) * de)
            .sum();
        assert!((area * h / gfc - 1.0).abs() < 0.001, "{}", area * h);
    }

    #[test]
    fn peak_and_continuity() {
        let c = curve(0.02);
        assert!((c.envelope(c.ec) - c.fc).abs() < 1e-6 * c.fc);
        for e in [c.eb, c.ec, c.em] {
            let (a, b) = (c.envelope(e * (1.0 - 1e-9)), c.envelope(e * (1.0 + 1e-9)));
            assert!((a - b).abs() < 1e-4 * c.fc, "jump at {e}: {a} {b}");
        }
        assert!((c.envelope(c.em) - c.sm).abs() < 1e-6 * c.fc);
        assert!((c.envelope(1.0) - c.sr).abs() < 1e-3 * c.fc);
    }

    #[test]
    fn unload_reload_slope_is_kt_over_kc() {
        let c = curve(0.02);
        let e1 = 0.5 * (c.ec + c.em);
        let (s1, m) = c.stress(e1, 0.0);
        let (s2, _) = c.stress(e1 - 1e-4, m);
        let slope = (s1 - s2) / 1e-4;
        assert!((slope / c.e - 0.935).abs() < 1e-9, "{}", slope / c.e);
        // reloading follows the same line back to the envelope
        let (s3, _) = c.stress(e1 - 0.5e-4, m);
        assert!((s3 - (s2 + 0.5e-4 * slope)).abs() < 1e-6 * c.fc);
    }

    #[test]
    fn bad_parameters_name_the_field() {
        let mut s = CompressionSpec::new(10.5e6, 0.004, 20_000.0);
        s.gfc = 10.0;
        let e = CompressionCurve::new(&s, 7.52e9, 0.05).unwrap_err();
        assert!(e.contains("Gfc") && e.contains("snap back"), "{e}");
        let s = CompressionSpec::new(10.5e6, 1e-4, 20_000.0);
        assert!(CompressionCurve::new(&s, 7.52e9, 0.02)
            .unwrap_err()
            .contains("peak strain"));
        let s = CompressionSpec::new(-1.0, 0.004, 20_000.0);
        assert!(CompressionCurve::new(&s, 7.52e9, 0.02)
            .unwrap_err()
            .contains("fc"));
    }
}
