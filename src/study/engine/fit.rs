//! Fits for study reductions: a fragility curve (lognormal by maximum likelihood).

/// The standard normal distribution function, `Φ(x) = ½ erfc(−x/√2)`, with erfc from
/// its Chebyshev-fitted form (Numerical Recipes' `erfcc`, relative error < 1.2·10⁻⁷).
pub fn normal_cdf(x: f64) -> f64 {
    let z = (x / std::f64::consts::SQRT_2).abs();
    let t = 1.0 / (1.0 + 0.5 * z);
    let poly = -z * z - 1.265_512_23
        + t * (1.000_023_68
            + t * (0.374_091_96
                + t * (0.096_784_18
                    + t * (-0.186_288_06
                        + t * (0.278_868_07
                            + t * (-1.135_203_98
                                + t * (1.488_515_87 + t * (-0.822_152_23 + t * 0.170_872_77))))))));
    let erfc = t * poly.exp();
    if x >= 0.0 {
        1.0 - 0.5 * erfc
    } else {
        0.5 * erfc
    }
}

/// Log-likelihood of collapse / no-collapse outcomes `y` at intensities `x` under the
/// fragility `P(collapse | x) = Φ(ln(x/θ)/β)`.
fn log_likelihood(x: &[f64], y: &[bool], ln_theta: f64, beta: f64) -> f64 {
    x.iter()
        .zip(y)
        .map(|(&x, &y)| {
            let p = normal_cdf((x.ln() - ln_theta) / beta).clamp(1e-300, 1.0 - 1e-16);
            if y {
                p.ln()
            } else {
                (1.0 - p).ln()
            }
        })
        .sum()
}

/// A fitted fragility curve: `P(collapse | x) = Φ((ln x − ln θ)/β)`, with the covariance
/// of `(ln θ, β)` from the observed information (the inverse Hessian of −ln L at the
/// maximum; NaN where the Hessian is not positive definite).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Fragility {
    pub median: f64,
    pub beta: f64,
    pub cov: [[f64; 2]; 2],
}

impl Fragility {
    /// `Φ((ln x − ln θ)/β)`.
    pub fn probability(&self, x: f64) -> f64 {
        normal_cdf((x.ln() - self.median.ln()) / self.beta)
    }

    /// The band of the probability at `x`: its least and largest value over the
    /// confidence ellipse of `(ln θ, ln β)` of radius `z` standard errors (from `cov` by
    /// `var ln β = var β / β²`). Where `u = (ln x − ln θ)/β` is nearly linear in the two
    /// this is the delta method's `Φ(u ± z σ_u)`; unlike it, it stays within the curves of
    /// plausible θ and β when β is uncertain (a few walls per level), so it tends to 0 and
    /// 1 at the ends.
    pub fn band(&self, x: f64, z: f64) -> (f64, f64) {
        let c = &self.cov;
        let (va, vc, cac) = (
            c[0][0],
            c[1][1] / (self.beta * self.beta),
            c[0][1] / self.beta,
        );
        let (l11, l21) = (
            va.max(0.0).sqrt(),
            if va > 0.0 { cac / va.sqrt() } else { 0.0 },
        );
        let l22 = (vc - l21 * l21).max(0.0).sqrt();
        if !(l11.is_finite() && l22.is_finite()) {
            return (f64::NAN, f64::NAN);
        }
        let (a0, c0) = (self.median.ln(), self.beta.ln());
        let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
        for k in 0..720 {
            let t = std::f64::consts::TAU * k as f64 / 720.0;
            let (p, q) = (z * t.cos(), z * t.sin());
            let (a, c) = (a0 + l11 * p, c0 + l21 * p + l22 * q);
            let u = (x.ln() - a) / c.exp();
            lo = lo.min(u);
            hi = hi.max(u);
        }
        (normal_cdf(lo), normal_cdf(hi))
    }
}

/// The covariance of `(ln θ, β)`: the inverse of the Hessian of `−ln L`, by central
/// differences at the maximum.
fn covariance(x: &[f64], y: &[bool], ln_theta: f64, beta: f64) -> [[f64; 2]; 2] {
    let f = |a: f64, b: f64| -log_likelihood(x, y, a, b);
    let (ha, hb) = (1e-4 * (1.0 + ln_theta.abs()), 1e-4 * beta);
    let faa =
        (f(ln_theta + ha, beta) - 2.0 * f(ln_theta, beta) + f(ln_theta - ha, beta)) / (ha * ha);
    let fbb =
        (f(ln_theta, beta + hb) - 2.0 * f(ln_theta, beta) + f(ln_theta, beta - hb)) / (hb * hb);
    let fab =
        (f(ln_theta + ha, beta + hb) - f(ln_theta + ha, beta - hb) - f(ln_theta - ha, beta + hb)
            + f(ln_theta - ha, beta - hb))
            / (4.0 * ha * hb);
    let det = faa * fbb - fab * fab;
    if !(faa > 0.0 && det > 0.0) {
        return [[f64::NAN; 2]; 2];
    }
    [[fbb / det, -fab / det], [-fab / det, faa / det]]
}

/// The lognormal fragility curve of collapse (`true`) / no-collapse outcomes at positive
/// intensities (a PGA, a scale factor) by maximum likelihood (Baker 2015): the median
/// `θ` and the dispersion `β` that maximise
///
/// ```text
/// ln L = Σ y ln Φ(ln(x/θ)/β) + (1 − y) ln(1 − Φ(ln(x/θ)/β))
/// ```
///
/// found by Nelder–Mead on `(ln θ, ln β)`. `Err` when the outcomes do not overlap (every
/// collapse above every survival, or all one kind): the likelihood then has no maximum.
pub fn fit_lognormal(x: &[f64], y: &[bool]) -> Result<Fragility, String> {
    if x.len() != y.len() || x.len() < 2 {
        return Err("fit_lognormal: give as many outcomes as intensities, two or more".into());
    }
    if let Some(bad) = x.iter().find(|v| !(**v > 0.0 && v.is_finite())) {
        return Err(format!("fit_lognormal: intensity {bad} is not positive"));
    }
    let lowest_collapse = x
        .iter()
        .zip(y)
        .filter(|p| *p.1)
        .map(|p| *p.0)
        .fold(f64::INFINITY, f64::min);
    let highest_survival = x
        .iter()
        .zip(y)
        .filter(|p| !*p.1)
        .map(|p| *p.0)
        .fold(0.0, f64::max);
    if !(lowest_collapse <= highest_survival) {
        return Err("fit_lognormal: every collapse lies above every survival (or all outcomes are alike): the likelihood has no maximum".into());
    }
    let f = |v: [f64; 2]| -log_likelihood(x, y, v[0], v[1].exp());
    let mean_ln = x.iter().map(|v| v.ln()).sum::<f64>() / x.len() as f64;
    let mut s = [
        [mean_ln, (0.4f64).ln()],
        [mean_ln + 0.3, (0.4f64).ln()],
        [mean_ln, (0.6f64).ln()],
    ];
    let mut fs = s.map(f);
    for _ in 0..2000 {
        let mut k = [0, 1, 2];
        k.sort_by(|&a, &b| fs[a].total_cmp(&fs[b]));
        (s, fs) = (k.map(|i| s[i]), k.map(|i| fs[i]));
        if (fs[2] - fs[0]).abs() < 1e-12 * (1.0 + fs[0].abs()) {
            break;
        }
        let c = [(s[0][0] + s[1][0]) / 2.0, (s[0][1] + s[1][1]) / 2.0];
        let at = |t: f64| [c[0] + t * (s[2][0] - c[0]), c[1] + t * (s[2][1] - c[1])];
        let r = at(-1.0);
        let fr = f(r);
        if fr < fs[0] {
            let e = at(-2.0);
            let fe = f(e);
            (s[2], fs[2]) = if fe < fr { (e, fe) } else { (r, fr) };
        } else if fr < fs[1] {
            (s[2], fs[2]) = (r, fr);
        } else {
            let (q, fq) = if fr < fs[2] {
                let q = at(-0.5);
                (q, f(q))
            } else {
                let q = at(0.5);
                (q, f(q))
            };
            if fq < fs[2].min(fr) {
                (s[2], fs[2]) = (q, fq);
            } else {
                for i in 1..3 {
                    s[i] = [(s[0][0] + s[i][0]) / 2.0, (s[0][1] + s[i][1]) / 2.0];
                    fs[i] = f(s[i]);
                }
            }
        }
    }
    let best = if fs[0] <= fs[1] && fs[0] <= fs[2] {
        s[0]
    } else if fs[1] <= fs[2] {
        s[1]
    } else {
        s[2]
    };
    let (median, beta) = (best[0].exp(), best[1].exp());
    Ok(Fragility {
        median,
        beta,
        cov: covariance(x, y, best[0], beta),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn normal_cdf_golden_values() {
        for (x, p) in [
            (0.0, 0.5),
            (1.0, 0.841_344_746),
            (-1.96, 0.024_997_895),
            (3.0, 0.998_650_102),
        ] {
            assert!(
                (normal_cdf(x) - p).abs() < 2e-7,
                "Φ({x}) = {}",
                normal_cdf(x)
            );
        }
    }

    /// Outcomes drawn as exact fractions from a known curve (θ = 0.4 g, β = 0.5: at each
    /// level the share of collapses is Φ's, over 1000 walls) give back θ and β; outcomes
    /// that do not overlap are refused.
    #[test]
    fn the_fit_recovers_a_known_fragility_curve() {
        let (theta, beta) = (0.4, 0.5);
        let (mut x, mut y) = (vec![], vec![]);
        for k in 1..=12 {
            let level = 0.1 * k as f64;
            let collapses = (1000.0 * normal_cdf((level / theta).ln() / beta)).round() as usize;
            for i in 0..1000 {
                x.push(level);
                y.push(i < collapses);
            }
        }
        let fit = fit_lognormal(&x, &y).unwrap();
        let (t, b) = (fit.median, fit.beta);
        assert!(
            (t / theta - 1.0).abs() < 0.005 && (b / beta - 1.0).abs() < 0.01,
            "θ {t}, β {b}"
        );
        // the standard errors shrink as 1/√n: a tenth of the walls, √10 times wider
        let tenth: (Vec<f64>, Vec<bool>) =
            x.iter().zip(&y).step_by(10).map(|(a, b)| (*a, *b)).unzip();
        let small = fit_lognormal(&tenth.0, &tenth.1).unwrap();
        for i in 0..2 {
            let ratio = (small.cov[i][i] / fit.cov[i][i]).sqrt();
            assert!((ratio / 10f64.sqrt() - 1.0).abs() < 0.1, "se ratio {ratio}");
        }
        // the band holds the true curve, and is narrow for 12,000 outcomes
        for level in [0.2, 0.4, 0.8] {
            let (lo, hi) = fit.band(level, 1.96);
            let p = normal_cdf((level / theta).ln() / beta);
            assert!(lo < p && p < hi && hi - lo < 0.03, "{level}: {lo} {p} {hi}");
        }
        let e = fit_lognormal(&[0.1, 0.2, 0.3, 0.4], &[false, false, true, true]).unwrap_err();
        assert!(e.contains("no maximum"), "{e}");
    }
}
