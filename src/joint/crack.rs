//! Four-node crack element between two triangle edges.
use super::{softening, SOFTENING_INTEGRAL};

/// Material of a crack element (SI units).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CrackLaw {
    /// Tensile strength `ft` (Pa).
    pub ft: f64,
    /// Cohesion, the shear strength without normal stress `fs` (Pa).
    pub fs: f64,
    /// Mode I fracture energy `GfI` (N/m).
    pub gf1: f64,
    /// Mode II fracture energy `GfII` (N/m).
    pub gf2: f64,
    /// Friction coefficient in the Mohr–Coulomb shear strength.
    pub mu: f64,
    /// Joint penalty `p` (Pa).
    pub penalty: f64,
}

/// Limits of one integration point for an element of length `h`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CrackPoint {
    /// Elastic opening limit `op = 2 h ft / p` (m).
    pub op: f64,
    /// Elastic sliding limit `sp = 2 h fs / p` (m).
    pub sp: f64,
    /// Softening opening `ot = (GfI − ⅔ ft op) / (∫z · ft)` (m): a full mode-I crack,
    /// pre-peak part included, dissipates exactly `GfI`.
    pub ot: f64,
    /// Softening sliding `st = (GfII − ⅔ fs sp) / (∫z · fs)` (m).
    pub st: f64,
}

impl CrackLaw {
    /// Limits for an element of initial length `h` (m).
    pub fn point(&self, h: f64) -> CrackPoint {
        let op = 2.0 * h * self.ft / self.penalty;
        let sp = 2.0 * h * self.fs / self.penalty;
        CrackPoint {
            op,
            sp,
            ot: ((self.gf1 - 2.0 / 3.0 * self.ft * op) / (SOFTENING_INTEGRAL * self.ft)).max(op),
            st: ((self.gf2 - 2.0 / 3.0 * self.fs * sp) / (SOFTENING_INTEGRAL * self.fs)).max(sp),
        }
    }
}

/// Traction `(σ, τ, D)` at one integration point with opening `o`, sliding `s`
/// and the largest damage reached so far `d_hist`.
///
/// ```text
/// D = ‖((o − op)⁺/ot, (|s| − sp)⁺/st)‖, kept irreversible, clamped to 1
/// σ = p o / h                          o < 0
/// σ = (2 o/op − (o/op)²) z(D) ft       0 ≤ o ≤ op
/// σ = z(D) ft                          o > op
/// τ = sign(s) [shape(|s|/sp) z(D) fs + (−μ σ)⁺ · min(1, |s|/sp)]
/// ```
/// where `shape(r) = 2r − r²` for `r ≤ 1` and 1 beyond.
#[inline(always)]
pub fn crack_point_traction(o: f64, s: f64, d_hist: f64, law: &CrackLaw, pt: &CrackPoint) -> (f64, f64, f64) {
    let dn = ((o - pt.op) / pt.ot).max(0.0);
    let ds = ((s.abs() - pt.sp) / pt.st).max(0.0);
    let d = (dn * dn + ds * ds).sqrt().max(d_hist).min(1.0);
    if d >= 1.0 {
        return (0.0, 0.0, 1.0);
    }
    let z = if d > 0.0 { softening(d) } else { 1.0 };
    let sigma = if o < 0.0 {
        2.0 * o * law.ft / pt.op
    } else if o <= pt.op {
        let r = o / pt.op;
        (2.0 * r - r * r) * z * law.ft
    } else {
        z * law.ft
    };
    let r = (s.abs() / pt.sp).min(1.0);
    let shape = 2.0 * r - r * r;
    let friction = (-law.mu * sigma).max(0.0);
    let tau = (shape * z * law.fs + friction * r).copysign(s);
    (sigma, tau, d)
}

/// Result of one crack-element evaluation.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct CrackOutput {
    /// Forces on nodes 0..4, `[f0x, f0y, …, f3x, f3y]` (N).
    pub forces: [f64; 8],
    /// Damage at the three integration points (end 0–3, middle, end 1–2).
    pub damage: [f64; 3],
}

/// Forces of a crack element joining edge 0→1 of triangle A (A on its left)
/// to edge 3→2 of triangle B; nodes 0↔3 and 1↔2 coincide initially.
///
/// ```text
/// ê = (x1 + x2 − x0 − x3) / ‖·‖,  n = (ê_y, −ê_x)   (points from A to B)
/// δ = x_B − x_A,  o = δ·n,  s = δ·ê               at each Simpson point
/// f_B = −(σ n + τ ê) w t,  f_A = −f_B,   w = h/6, 4h/6, h/6
/// ```
#[inline(always)]
pub fn crack_forces(
    x: [[f64; 2]; 4],
    d_hist: [f64; 3],
    h0: f64,
    thickness: f64,
    law: &CrackLaw,
) -> CrackOutput {
    let ex = 0.5 * (x[1][0] + x[2][0] - x[0][0] - x[3][0]);
    let ey = 0.5 * (x[1][1] + x[2][1] - x[0][1] - x[3][1]);
    let h = (ex * ex + ey * ey).sqrt();
    let (ux, uy) = (ex / h, ey / h);
    let (nx, ny) = (uy, -ux);
    let pt = law.point(h0);
    let d0 = [x[3][0] - x[0][0], x[3][1] - x[0][1]];
    let d1 = [x[2][0] - x[1][0], x[2][1] - x[1][1]];
    let dm = [0.5 * (d0[0] + d1[0]), 0.5 * (d0[1] + d1[1])];
    let mut out = CrackOutput::default();
    let w = [h / 6.0, 4.0 * h / 6.0, h / 6.0];
    let mut fb = [[0.0; 2]; 3];
    for (k, d) in [d0, dm, d1].into_iter().enumerate() {
        let o = d[0] * nx + d[1] * ny;
        let s = d[0] * ux + d[1] * uy;
        let (sig, tau, dmg) = crack_point_traction(o, s, d_hist[k], law, &pt);
        out.damage[k] = dmg;
        let c = -w[k] * thickness;
        fb[k] = [c * (sig * nx + tau * ux), c * (sig * ny + tau * uy)];
    }
    // B nodes: end 0 → node 3, end 1 → node 2, middle split; A gets the opposite.
    let f3 = [fb[0][0] + 0.5 * fb[1][0], fb[0][1] + 0.5 * fb[1][1]];
    let f2 = [fb[2][0] + 0.5 * fb[1][0], fb[2][1] + 0.5 * fb[1][1]];
    out.forces = [-f3[0], -f3[1], -f2[0], -f2[1], f2[0], f2[1], f3[0], f3[1]];
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn law() -> CrackLaw {
        CrackLaw { ft: 2e6, fs: 2.8e6, gf1: 80.0, gf2: 500.0, mu: 0.75, penalty: 1e11 }
    }

    #[test]
    fn mode_one_energy_equals_gf1() {
        let l = law();
        let pt = l.point(0.02);
        let (mut w, mut dh, mut prev) = (0.0, 0.0, 0.0);
        let n = 400_000;
        let omax = pt.op + pt.ot;
        for i in 1..=n {
            let o = omax * i as f64 / n as f64;
            let (sig, _, d) = crack_point_traction(o, 0.0, dh, &l, &pt);
            let (sig0, _, _) = crack_point_traction(prev, 0.0, dh, &l, &pt);
            w += 0.5 * (sig + sig0) * (o - prev);
            dh = d;
            prev = o;
        }
        assert!((w - l.gf1).abs() < 0.002 * l.gf1, "{w}");
    }

    #[test]
    fn peak_traction_is_ft() {
        let l = law();
        let pt = l.point(0.02);
        let (sig, _, d) = crack_point_traction(pt.op, 0.0, 0.0, &l, &pt);
        assert!((sig - l.ft).abs() < 1e-9 * l.ft && d == 0.0);
    }
}
