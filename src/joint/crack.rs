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
    /// Friction coefficient of the intact joint, μ0, in the Mohr–Coulomb shear strength.
    pub mu: f64,
    /// Residual friction coefficient μr, reached as the damage goes to 1.
    pub mu_residual: f64,
    /// Growth of GfII with compression (N/m per Pa): van der Pluijm's 106.31 N/m per MPa
    /// is `1.0631e-4`; 0 keeps GfII constant.
    pub gf2_per_pa: f64,
    /// Unloading/reloading slope after softening began, over the penalty slope `p/h`
    /// (`kt/kc`, Reinhardt; 0.73 in the reference paper).
    pub unload_ratio: f64,
    /// Joint penalty `p` (Pa).
    pub penalty: f64,
}

impl CrackLaw {
    /// A law with constant GfII and friction (μr = μ0).
    pub fn new(ft: f64, fs: f64, gf1: f64, gf2: f64, mu: f64) -> Self {
        Self {
            ft,
            fs,
            gf1,
            gf2,
            mu,
            mu_residual: mu,
            gf2_per_pa: 0.0,
            unload_ratio: 0.73,
            penalty: 1.0,
        }
    }
}

/// Limits of one integration point for an element of length `h`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CrackPoint {
    /// Elastic opening limit `op = 2 h ft / p` (m).
    pub op: f64,
    /// Elastic sliding at the cohesion limit `fs h / p` (m).
    pub sp: f64,
    /// Softening opening `ot = (GfI − ⅔ ft op) / (∫z · ft)` (m): a full mode-I crack,
    /// pre-peak part included, dissipates exactly `GfI`.
    pub ot: f64,
    /// Softening plastic slip `st = GfII / (∫z · fs)` (m).
    pub st: f64,
    /// Penalty slope `k = p/h` (Pa/m): shear, and opening in compression (`2 ft/op = p/h`).
    pub k: f64,
    /// `1/op` (1/m).
    pub inv_op: f64,
}

impl CrackLaw {
    /// Limits for an element of initial length `h` (m).
    pub fn point(&self, h: f64) -> CrackPoint {
        let op = 2.0 * h * self.ft / self.penalty;
        let sp = h * self.fs / self.penalty;
        CrackPoint {
            op,
            sp,
            ot: ((self.gf1 - 2.0 / 3.0 * self.ft * op) / (SOFTENING_INTEGRAL * self.ft)).max(op),
            st: (self.gf2 / (SOFTENING_INTEGRAL * self.fs)).max(sp),
            k: self.penalty / h,
            inv_op: 1.0 / op,
        }
    }
}

/// State of one integration point carried between steps.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct PointState {
    /// Largest damage reached.
    pub damage: f64,
    /// Plastic slip (m).
    pub slip: f64,
    /// Accumulated plastic slip `κ = Σ|Δs_p|` (m).
    pub kappa: f64,
    /// Largest opening reached (m).
    pub o_max: f64,
    /// Opening added to the measured one (m): a crack element inserted where the stress
    /// had reached `σ` starts at the opening that carries `σ` (0 for the others).
    pub o_shift: f64,
}

/// The elastic law of an intact point (`D = 0`, `o ≤ op`, no slip yet), the one definition
/// that [`crack_point_traction`], [`intact_crack_forces`] and the lanes share:
///
/// ```text
/// σ = k o  (o < 0),   σ = (2 r − r²) ft,  r = o/op  (0 ≤ o ≤ op);   k = p/h
/// ```
/// `k`, `inv_op = 1/op` and `ft` are scalars so that the lanes can call it per lane.
#[inline(always)]
pub(crate) fn intact_normal(o: f64, k: f64, inv_op: f64, ft: f64) -> f64 {
    if o < 0.0 {
        k * o
    } else {
        let r = o * inv_op;
        (2.0 * r - r * r) * ft
    }
}

/// Whether an intact point stays elastic: `o ≤ op` and `|τ| ≤ fs + μ (−σ)⁺`.
#[inline(always)]
pub(crate) fn within_elastic_limits(o: f64, sig: f64, tau: f64, op: f64, fs: f64, mu: f64) -> bool {
    o <= op && tau.abs() <= fs + mu * (-sig).max(0.0)
}

/// Normal traction at opening `o`, given the largest opening `o_max` and softening `z`.
///
/// ```text
/// σ = p o / h                          o < 0, before softening
/// σ = (2 o/op − (o/op)²) z ft          0 ≤ o ≤ op
/// σ = z ft                             o > op, loading
/// σ = k_u (o − o_p)                    o < o_max once o_max > op: unloading/reloading
/// k_u = (kt/kc) p/h,  o_p = o_max − σ_env(o_max)/k_u
/// ```
#[inline(always)]
fn normal_traction(o: f64, o_max: f64, z: f64, h: f64, law: &CrackLaw, pt: &CrackPoint) -> f64 {
    if o_max > pt.op && o < o_max {
        let k = law.unload_ratio * law.penalty / h;
        let o_p = o_max - z * law.ft / k;
        return k * (o - o_p);
    }
    if o < 0.0 {
        pt.k * o
    } else if o <= pt.op {
        let r = o * pt.inv_op;
        (2.0 * r - r * r) * z * law.ft
    } else {
        z * law.ft
    }
}

/// Traction `(σ, τ)` and the new state at one integration point with opening `o` and
/// sliding `s`, for an element of initial length `h`.
///
/// Opening follows Munjiza's combined single and smeared crack curve; sliding is
/// elastic–plastic with a Mohr–Coulomb limit whose cohesion softens with the same z(D):
///
/// ```text
/// GfII = GfII0 + g (−σ)⁺,  st = GfII / (∫z · fs)        (van der Pluijm, g = 106.31 N/m/MPa)
/// D   = max(D_prev, ‖((o − op)⁺/ot, κ/st)‖), clamped to 1
/// σ   = normal_traction(o, o_max, z(D)): Munjiza's curve, unloading at (kt/kc) p/h
/// μ   = μ0 − (μ0 − μr) D
/// τ   = (p/h)(s − s_p),  |τ| ≤ τ_y = z(D) fs + μ (−σ)⁺
/// ```
/// On yield the plastic slip `s_p` follows and `κ` accumulates. A full mode-II crack
/// dissipates `GfII` in cohesion; friction adds `μ|σ| κ`.
#[inline(always)]
pub fn crack_point_traction(
    o: f64,
    s: f64,
    h: f64,
    st: PointState,
    law: &CrackLaw,
    pt: &CrackPoint,
) -> (f64, f64, PointState) {
    if st.damage == 0.0 && st.kappa == 0.0 && o <= pt.op && st.o_max <= pt.op {
        // intact and inside the elastic limits: the general path below with D = 0, z = 1
        let sigma = intact_normal(o, pt.k, pt.inv_op, law.ft);
        let trial = pt.k * (s - st.slip);
        if within_elastic_limits(o, sigma, trial, pt.op, law.fs, law.mu) {
            let next = PointState {
                o_max: st.o_max.max(o),
                ..st
            };
            return (sigma, trial, next);
        }
    }
    let dn = ((o - pt.op) / pt.ot).max(0.0);
    let sigma_at = |z: f64| normal_traction(o, st.o_max, z, h, law, pt);
    // the compression that sets GfII comes from the damage reached so far
    let z_prev = softening(st.damage);
    let compression = (-sigma_at(z_prev)).max(0.0);
    let slip_length = if law.gf2_per_pa > 0.0 {
        pt.st * (1.0 + law.gf2_per_pa * compression / law.gf2)
    } else {
        pt.st
    };
    let d0 = (dn * dn + (st.kappa / slip_length).powi(2))
        .sqrt()
        .max(st.damage)
        .min(1.0);
    if d0 >= 1.0 {
        return (0.0, 0.0, PointState { damage: 1.0, ..st });
    }
    let z = if d0 > st.damage {
        softening(d0)
    } else {
        z_prev
    };
    let sigma = sigma_at(z);
    let compression = (-sigma).max(0.0);
    let k = pt.k;
    let mu = law.mu - (law.mu - law.mu_residual) * d0;
    let yield_ = z * law.fs + mu * compression;
    let trial = k * (s - st.slip);
    let mut next = st;
    let tau = if trial.abs() > yield_ {
        let t = yield_.copysign(trial);
        next.kappa += (trial.abs() - yield_) / k;
        next.slip = s - t / k;
        t
    } else {
        trial
    };
    next.o_max = st.o_max.max(o);
    next.damage = (dn * dn + (next.kappa / slip_length).powi(2))
        .sqrt()
        .max(d0)
        .min(1.0);
    (sigma, tau, next)
}

/// Result of one crack-element evaluation.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct CrackOutput {
    /// Forces on nodes 0..4, `[f0x, f0y, …, f3x, f3y]` (N).
    pub forces: [f64; 8],
    /// State of the three integration points (end 0–3, middle, end 1–2).
    pub state: [PointState; 3],
}

/// Forces of a crack element joining edge 0→1 of triangle A (A on its left)
/// to edge 3→2 of triangle B; nodes 0↔3 and 1↔2 coincide initially. `pt` holds the
/// limits `law.point(h0)` for the element's initial length `h0`, computed once.
///
/// ```text
/// ê = (x1 + x2 − x0 − x3) / ‖·‖,  n = (ê_y, −ê_x)   (points from A to B)
/// δ = x_B − x_A,  o = δ·n,  s = δ·ê               at each Simpson point
/// f_B = −(σ n + τ ê) w t,  f_A = −f_B,   w = h/6, 4h/6, h/6
/// ```
#[inline(always)]
pub fn crack_forces(
    x: [[f64; 2]; 4],
    state: [PointState; 3],
    h0: f64,
    pt: &CrackPoint,
    thickness: f64,
    law: &CrackLaw,
) -> CrackOutput {
    let f = CrackFrame::of(x);
    let mut out = CrackOutput::default();
    let mut traction = [[0.0; 2]; 3];
    for k in 0..3 {
        let (o, s) = f.opening_sliding(k);
        let o = o + state[k].o_shift;
        let (sig, tau, new) = crack_point_traction(o, s, h0, state[k], law, pt);
        out.state[k] = new;
        traction[k] = [sig, tau];
    }
    out.forces = f.nodal_forces(traction, thickness);
    out
}

/// Forces of an intact crack element (every point at `D = 0`, `κ = 0`, `s_p = 0`) while
/// its three points stay inside the elastic limits, else `None`:
///
/// ```text
/// o ≤ op,  σ = (p/h) o (o < 0) or (2 o/op − (o/op)²) ft,  τ = (p/h) s,  |τ| ≤ fs + μ (−σ)⁺
/// ```
/// The same forces as [`crack_forces`]; no state is read or changed (while `o_max ≤ op`
/// the largest opening does not enter the law).
#[inline(always)]
pub fn intact_crack_forces(
    x: [[f64; 2]; 4],
    pt: &CrackPoint,
    thickness: f64,
    law: &CrackLaw,
) -> Option<[f64; 8]> {
    let f = CrackFrame::of(x);
    let mut traction = [[0.0; 2]; 3];
    let mut inside = true;
    for (k, t) in traction.iter_mut().enumerate() {
        let (o, s) = f.opening_sliding(k);
        let sig = intact_normal(o, pt.k, pt.inv_op, law.ft);
        let tau = pt.k * s;
        inside &= within_elastic_limits(o, sig, tau, pt.op, law.fs, law.mu);
        *t = [sig, tau];
    }
    inside.then(|| f.nodal_forces(traction, thickness))
}

/// Whether a point state is still intact in the sense of [`intact_crack_forces`].
pub fn point_is_intact(st: &PointState, pt: &CrackPoint) -> bool {
    st.damage == 0.0 && st.kappa == 0.0 && st.slip == 0.0 && st.o_max <= pt.op && st.o_shift == 0.0
}

/// The state of a crack element inserted into a continuum whose stress on its edge is
/// `(σ, τ)` (normal along `n`, shear along `ê`, the frame of [`crack_forces`]): every point
/// carries that traction at zero opening and sliding, `τ` capped at the Mohr–Coulomb limit.
///
/// ```text
/// σ ≥ 0:  o_shift = op (1 − √(1 − min(σ/ft, 1)))     (2 r − r²) ft = σ
/// σ < 0:  o_shift = σ h / p
/// s_p = −τ_c h / p,   τ_c = clamp(τ, ±(fs + μ (−σ)⁺))
/// ```
pub fn inserted_point_state(sigma: f64, tau: f64, law: &CrackLaw, pt: &CrackPoint) -> PointState {
    let o_shift = if sigma >= 0.0 {
        pt.op * (1.0 - (1.0 - (sigma / law.ft).min(1.0)).sqrt())
    } else {
        sigma / pt.k
    };
    let cap = law.fs + law.mu * (-sigma).max(0.0);
    PointState {
        slip: -tau.clamp(-cap, cap) / pt.k,
        o_max: o_shift.max(0.0),
        o_shift,
        ..Default::default()
    }
}

/// Whether the stress `(σ, τ)` on an edge has reached the fraction `at` of its crack
/// law's strength: `σ ≥ at ft` or `|τ| ≥ at fs + μ (−σ)⁺` (at = 1: the strength itself;
/// the cohesion and tensile strength are scaled, the friction is not).
#[inline(always)]
pub fn strength_reached(sigma: f64, tau: f64, law: &CrackLaw, at: f64) -> bool {
    sigma >= at * law.ft || tau.abs() >= at * law.fs + law.mu * (-sigma).max(0.0)
}

/// Edge frame of a crack element from its nodes: unit tangent `ê` and normal `n` (from A
/// to B), as [`crack_forces`] builds it.
#[inline(always)]
pub fn crack_edge_frame(x: [[f64; 2]; 4]) -> ([f64; 2], [f64; 2]) {
    let f = CrackFrame::of(x);
    (f.u, f.n)
}

/// Elastic energy held by the undamaged points of a crack element (J): the compliance
/// that the penalty adds to the continuum, `Σ ½ (σ o + τ (s − s_p)) w t` over the Simpson
/// points with `D = 0` (softening points are left out: their energy is being dissipated).
pub fn crack_stored_energy(
    x: [[f64; 2]; 4],
    state: [PointState; 3],
    h0: f64,
    pt: &CrackPoint,
    thickness: f64,
    law: &CrackLaw,
) -> f64 {
    let f = CrackFrame::of(x);
    let mut e = 0.0;
    for (k, st) in state.iter().enumerate() {
        if st.damage == 0.0 {
            let (o, s) = f.opening_sliding(k);
            let o = o + st.o_shift;
            let (sig, tau, _) = crack_point_traction(o, s, h0, *st, law, pt);
            e += 0.5 * (sig * o + tau * (s - st.slip)) * f.w[k] * thickness;
        }
    }
    e
}

/// Current geometry of a crack element: unit tangent `u`, normal `n` (from A to B), the
/// relative displacements `d` of B from A at the three Simpson points and their weights.
struct CrackFrame {
    u: [f64; 2],
    n: [f64; 2],
    d: [[f64; 2]; 3],
    w: [f64; 3],
}

impl CrackFrame {
    #[inline(always)]
    fn of(x: [[f64; 2]; 4]) -> Self {
        let ex = 0.5 * (x[1][0] + x[2][0] - x[0][0] - x[3][0]);
        let ey = 0.5 * (x[1][1] + x[2][1] - x[0][1] - x[3][1]);
        let h = (ex * ex + ey * ey).sqrt();
        let inv_h = 1.0 / h;
        let (ux, uy) = (ex * inv_h, ey * inv_h);
        let d0 = [x[3][0] - x[0][0], x[3][1] - x[0][1]];
        let d1 = [x[2][0] - x[1][0], x[2][1] - x[1][1]];
        let dm = [0.5 * (d0[0] + d1[0]), 0.5 * (d0[1] + d1[1])];
        Self {
            u: [ux, uy],
            n: [uy, -ux],
            d: [d0, dm, d1],
            w: [h * (1.0 / 6.0), h * (4.0 / 6.0), h * (1.0 / 6.0)],
        }
    }

    /// Nodal forces from the tractions `[σ, τ]` at the three points:
    /// `f_B = −(σ n + τ u) w t` per point, ends to their nodes, the middle split; A opposite.
    #[inline(always)]
    fn nodal_forces(&self, traction: [[f64; 2]; 3], thickness: f64) -> [f64; 8] {
        let (n, u) = (self.n, self.u);
        let fb = std::array::from_fn::<_, 3, _>(|k| {
            let [sig, tau] = traction[k];
            let c = -self.w[k] * thickness;
            [c * (sig * n[0] + tau * u[0]), c * (sig * n[1] + tau * u[1])]
        });
        // B nodes: end 0 → node 3, end 1 → node 2, middle split
        let f3 = [fb[0][0] + 0.5 * fb[1][0], fb[0][1] + 0.5 * fb[1][1]];
        let f2 = [fb[2][0] + 0.5 * fb[1][0], fb[2][1] + 0.5 * fb[1][1]];
        [-f3[0], -f3[1], -f2[0], -f2[1], f2[0], f2[1], f3[0], f3[1]]
    }

    /// Opening `δ·n` and sliding `δ·u` at point `k`.
    #[inline(always)]
    fn opening_sliding(&self, k: usize) -> (f64, f64) {
        let d = self.d[k];
        (
            d[0] * self.n[0] + d[1] * self.n[1],
            d[0] * self.u[0] + d[1] * self.u[1],
        )
    }
}

#[cfg(test)]
#[path = "crack_tests.rs"]
mod tests;
