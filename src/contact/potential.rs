//! Potential contact force between two triangles, with a friction spring and dashpots.
use super::damping::{dashpot, ContactPoint, SideInertia};

/// Contact law of one pair of solids.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ContactLaw {
    /// Normal penalty `p` (Pa).
    pub penalty: f64,
    /// Tangential spring stiffness per unit thickness (N/m per m).
    pub tangential: f64,
    /// Coulomb friction coefficient.
    pub mu: f64,
    /// Damping ratio of the contact modes with a free rigid body on a side.
    pub damping_ratio: f64,
    /// Damping ratio of the contact modes between deformable sides (a held side counts
    /// as neither).
    pub node_damping_ratio: f64,
}

/// The normal stiffness of a pair in units of `p t`: a face pressed by `d` over one
/// element into a triangle of its height `H` carries about `3 p t d` (`φ = 3 d/H` over a
/// length `H`).
pub const CONTACT_STIFFNESS: f64 = 3.0;

/// What a pair carries from step to step while it stays in touch (reset when it
/// separates).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct PairHistory {
    /// Elastic tangential slip (m).
    pub slip: f64,
    /// The largest share of the pair's faces in touch so far: it scales the dashpots,
    /// which then keep one coefficient while the faces separate again.
    pub touch: f64,
}

/// Result of one pair evaluation.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct PairOutput {
    /// Forces on the nodes of triangle a (0..3) then b (3..6), `[fx, fy]` pairs (N).
    pub forces: [f64; 12],
    /// The pair's history after the step.
    pub history: PairHistory,
    /// Normal stiffness of the pair (N/m), 0 out of touch, shared between the nodes of
    /// `a` (0..3) and `b` (3..6) as the force is: what it adds to their contact modes.
    pub stiffness: [f64; 6],
    /// Energy dissipated by friction in this step (J).
    pub friction_work: f64,
    /// Energy dissipated by the pair's dashpots in this step, `(c_n v_n² + c_t v_t²) Δt`
    /// with the forces they applied (J): the loss of impacts.
    pub damping_work: f64,
    /// Magnitude of the normal force (N).
    pub normal: f64,
}

#[inline(always)]
fn cross(a: [f64; 2], b: [f64; 2]) -> f64 {
    a[0] * b[1] - a[1] * b[0]
}

/// Area coordinates of `p` in triangle `t` (counter-clockwise).
#[inline(always)]
fn area_coords(t: &[[f64; 2]; 3], p: [f64; 2]) -> [f64; 3] {
    let d = |i: usize| [t[i][0] - p[0], t[i][1] - p[1]];
    let a2 = cross(
        [t[1][0] - t[0][0], t[1][1] - t[0][1]],
        [t[2][0] - t[0][0], t[2][1] - t[0][1]],
    );
    [
        cross(d(1), d(2)) / a2,
        cross(d(2), d(0)) / a2,
        cross(d(0), d(1)) / a2,
    ]
}

/// Running sums of one directional pass.
#[derive(Default)]
struct Acc {
    /// Forces on the contactor (0..3) and target (3..6) nodes.
    f: [[f64; 2]; 6],
    /// Σ |force| · point and Σ |force|, for the friction point.
    wp: [f64; 2],
    w: f64,
    /// Σ of the fractions of the free edges that lie inside the target.
    inside: f64,
    /// The edge whose force is largest: its force and its outward normal.
    main: (f64, [f64; 2]),
}

/// Integrates the force of edge `a→b` of the contactor inside `target`:
///
/// ```text
/// f_edge = −p t ∫ φ_t(P) n_c dΓ,   φ_t = 3 min(λ0, λ1, λ2)
/// ```
/// shared between the edge nodes by the linear shape functions and returned to the
/// target nodes through the area coordinates of each point. φ_t is piecewise linear
/// between the points where two λ are equal, so two Gauss points per piece are exact.
#[inline(always)]
fn edge_in_target(
    a: [f64; 2],
    b: [f64; 2],
    ia: usize,
    ib: usize,
    target: &[[f64; 2]; 3],
    pt: f64,
    acc: &mut Acc,
) {
    let l0 = area_coords(target, a);
    let l1 = area_coords(target, b);
    let (mut s0, mut s1) = (0.0_f64, 1.0_f64);
    for i in 0..3 {
        let dl = l1[i] - l0[i];
        if dl == 0.0 {
            if l0[i] < 0.0 {
                return;
            }
        } else if dl > 0.0 {
            s0 = s0.max(-l0[i] / dl);
        } else {
            s1 = s1.min(-l0[i] / dl);
        }
    }
    if s1 - s0 <= 1e-12 {
        return;
    }
    acc.inside += s1 - s0;
    let mut br = [s0, 0.0, 0.0, 0.0, s1];
    let mut nb = 1;
    for (i, j) in [(0, 1), (1, 2), (0, 2)] {
        let den = (l1[i] - l0[i]) - (l1[j] - l0[j]);
        if den != 0.0 {
            let s = (l0[j] - l0[i]) / den;
            if s > s0 && s < s1 {
                br[nb] = s;
                nb += 1;
            }
        }
    }
    br[nb] = s1;
    br[1..nb].sort_unstable_by(|x, y| x.total_cmp(y));
    let (ex, ey) = (b[0] - a[0], b[1] - a[1]);
    let len = (ex * ex + ey * ey).sqrt();
    // outward normal of a counter-clockwise contactor edge, times −p t |e|
    let (nx, ny) = (ey / len, -ex / len);
    const G: f64 = 0.577_350_269_189_625_8;
    let before = acc.w;
    for k in 0..nb {
        let (lo, hi) = (br[k], br[k + 1]);
        let (mid, half) = (0.5 * (lo + hi), 0.5 * (hi - lo));
        for g in [-G, G] {
            let s = mid + g * half;
            let lam = [
                l0[0] + s * (l1[0] - l0[0]),
                l0[1] + s * (l1[1] - l0[1]),
                l0[2] + s * (l1[2] - l0[2]),
            ];
            let phi = 3.0 * lam[0].min(lam[1]).min(lam[2]).max(0.0);
            let mag = pt * phi * len * half;
            let (fx, fy) = (-mag * nx, -mag * ny);
            acc.f[ia][0] += (1.0 - s) * fx;
            acc.f[ia][1] += (1.0 - s) * fy;
            acc.f[ib][0] += s * fx;
            acc.f[ib][1] += s * fy;
            for (f, l) in acc.f[3..].iter_mut().zip(lam) {
                f[0] -= l * fx;
                f[1] -= l * fy;
            }
            acc.wp[0] += mag * (a[0] + s * ex);
            acc.wp[1] += mag * (a[1] + s * ey);
            acc.w += mag;
        }
    }
    if acc.w - before > acc.main.0 {
        acc.main = (acc.w - before, [nx, ny]);
    }
}

/// Forces between triangles `a` and `b` (both counter-clockwise).
///
/// Normal part: the potential force of `a`'s free edges in `b` plus that of `b`'s free
/// edges in `a` (`free`: bit k set when edge k→k+1 is on an outline or a broken crack).
/// Interior edges are skipped: their contributions cancel between neighbouring
/// triangles and would only tilt each pair's normal. The frame `(n, t)` of friction and
/// damping is the normal of the edge that carries most of the force. Friction: an
/// elastic slip `δ += v_t Δt` with force `−k_t δ` capped at `μ |f_n|`, applied at the
/// force-weighted contact point. Damping: dashpots `−c v_n` and, while the friction
/// sticks, `−c_t v_t` within the room the cap leaves, `c` from [`dashpot`] with the
/// pair's stiffness `k = 3 p t s` (`s` the largest share of its faces in touch so far).
/// The normal dashpot is not clamped by `f_n`: a pair that a blow pressed in and the
/// body's turn pulls out again gives back the impulse its dashpot took (the dashpot's
/// impulse over a touch is `c Δd`, zero for a pair that leaves at the depth it came
/// in), so a flat face that lands takes the blow at the corner that stays down, as
/// Housner's impact does (`docs/method.md`).
#[allow(clippy::too_many_arguments)]
#[inline(always)]
pub fn pair_forces(
    xa: [[f64; 2]; 3],
    xb: [[f64; 2]; 3],
    free: [u8; 2],
    va: [[f64; 2]; 3],
    vb: [[f64; 2]; 3],
    inertia: [SideInertia; 2],
    thickness: f64,
    law: &ContactLaw,
    history: PairHistory,
    dt: f64,
) -> PairOutput {
    if boxes_apart(&xa, &xb) || edge_line_apart(&xa, &xb) || edge_line_apart(&xb, &xa) {
        // no point of either triangle can lie inside the other: the evaluation would find
        // nothing, and the pair's elastic slip resets as for any pair out of touch
        return PairOutput::default();
    }
    overlapping_pair_forces(xa, xb, free, va, vb, inertia, thickness, law, history, dt)
}

/// [`pair_forces`] without the bounding-box cull.
#[allow(clippy::too_many_arguments)]
#[inline(always)]
fn overlapping_pair_forces(
    xa: [[f64; 2]; 3],
    xb: [[f64; 2]; 3],
    free: [u8; 2],
    va: [[f64; 2]; 3],
    vb: [[f64; 2]; 3],
    inertia: [SideInertia; 2],
    thickness: f64,
    law: &ContactLaw,
    history: PairHistory,
    dt: f64,
) -> PairOutput {
    let pt = law.penalty * thickness;
    let mut ab = Acc::default();
    for i in 0..3 {
        if free[0] & (1 << i) != 0 {
            edge_in_target(xa[i], xa[(i + 1) % 3], i, (i + 1) % 3, &xb, pt, &mut ab);
        }
    }
    let mut ba = Acc::default();
    for i in 0..3 {
        if free[1] & (1 << i) != 0 {
            edge_in_target(xb[i], xb[(i + 1) % 3], i, (i + 1) % 3, &xa, pt, &mut ba);
        }
    }
    let mut out = PairOutput::default();
    let w = ab.w + ba.w;
    if w <= 0.0 {
        return out;
    }
    let mut fa = [0.0; 2];
    for k in 0..3 {
        for (d, fa_d) in fa.iter_mut().enumerate() {
            let on_a = ab.f[k][d] + ba.f[3 + k][d];
            let on_b = ab.f[3 + k][d] + ba.f[k][d];
            out.forces[2 * k + d] = on_a;
            out.forces[6 + 2 * k + d] = on_b;
            *fa_d += on_a;
        }
    }
    let fn_mag = (fa[0] * fa[0] + fa[1] * fa[1]).sqrt();
    out.normal = fn_mag;
    if fn_mag <= 0.0 {
        return out;
    }
    let p = [(ab.wp[0] + ba.wp[0]) / w, (ab.wp[1] + ba.wp[1]) / w];
    let la = clamp_coords(area_coords(&xa, p));
    let lb = clamp_coords(area_coords(&xb, p));
    let vel = |v: &[[f64; 2]; 3], l: [f64; 3]| {
        [
            l[0] * v[0][0] + l[1] * v[1][0] + l[2] * v[2][0],
            l[0] * v[0][1] + l[1] * v[1][1] + l[2] * v[2][1],
        ]
    };
    let (pa, pb) = (vel(&va, la), vel(&vb, lb));
    // the frame of friction and damping: the normal of the face that carries most of the
    // force (an edge of `a` pushes `a` against its outward normal, one of `b` along its
    // own), not the resultant, which a corner reaching into the other triangle tilts
    let (nx, ny) = if ab.main.0 >= ba.main.0 {
        (-ab.main.1[0], -ab.main.1[1])
    } else {
        (ba.main.1[0], ba.main.1[1])
    };
    let (tx, ty) = (-ny, nx);
    let (rx, ry) = (pa[0] - pb[0], pa[1] - pb[1]);
    let (vt, vn) = (rx * tx + ry * ty, rx * nx + ry * ny);
    let kt = law.tangential * thickness;
    // the pair's stiffness grows with the share of its faces in touch (the largest while
    // it stays in touch): a corner that barely reaches in, whose force direction means
    // little, gets a weak dashpot
    let touch = (0.5 * (ab.inside + ba.inside)).min(1.0).max(history.touch);
    out.history.touch = touch;
    let k_n = CONTACT_STIFFNESS * pt * touch;
    for k in 0..3 {
        out.stiffness[k] = k_n * la[k];
        out.stiffness[3 + k] = k_n * lb[k];
    }
    let at = ContactPoint { la, lb, p };
    let zeta = if inertia.iter().any(SideInertia::is_free_rigid) {
        law.damping_ratio
    } else {
        law.node_damping_ratio
    };
    let fd = -dashpot(zeta, k_n, 1.0, &inertia, &at, [nx, ny], dt) * vn;
    // Coulomb's bound on the elastic normal force: a bound on the net force, dashpot
    // included, let the dashpots' chatter of a sliding block carry friction (the sliding
    // test's block stopped 12 % short), since a pair pulled apart by its dashpot cannot
    // give back the friction it took
    let cap = law.mu * fn_mag;
    let trial = history.slip + vt * dt;
    let (ft, new_slip) = if kt * trial.abs() > cap {
        out.friction_work = cap * (trial.abs() - cap / kt);
        (-cap.copysign(trial), (cap / kt).copysign(trial))
    } else {
        let room = cap - kt * trial.abs();
        let ratio = law.tangential / law.penalty;
        let c_t = dashpot(zeta, ratio * k_n, ratio, &inertia, &at, [tx, ty], dt);
        let f_t = (-c_t * vt).clamp(-room, room);
        out.damping_work -= f_t * vt * dt;
        (-kt * trial + f_t, trial)
    };
    out.damping_work -= fd * vn * dt;
    out.history.slip = new_slip;
    let (gx, gy) = (ft * tx + fd * nx, ft * ty + fd * ny);
    for k in 0..3 {
        out.forces[2 * k] += la[k] * gx;
        out.forces[2 * k + 1] += la[k] * gy;
        out.forces[6 + 2 * k] -= lb[k] * gx;
        out.forces[6 + 2 * k + 1] -= lb[k] * gy;
    }
    out
}

/// Whether the bounding boxes of two triangles are strictly apart.
#[inline(always)]
fn boxes_apart(a: &[[f64; 2]; 3], b: &[[f64; 2]; 3]) -> bool {
    let range = |t: &[[f64; 2]; 3], d: usize| {
        (
            t[0][d].min(t[1][d]).min(t[2][d]),
            t[0][d].max(t[1][d]).max(t[2][d]),
        )
    };
    (0..2).any(|d| {
        let ((a0, a1), (b0, b1)) = (range(a, d), range(b, d));
        a1 < b0 || b1 < a0
    })
}

/// Whether the line of an edge of `a` (counter-clockwise) has all of `b` on its outer
/// side, by more than 1e-9 of the edge's length: the separating axes of the two
/// triangles that `a`'s edges give. Of the seismic wall's 735 pairs per step whose boxes
/// overlap (faces at rest on each other, within the buffer), 384 are not in touch; the
/// margin keeps a pair that the potential could still find in touch through rounding, so
/// the run is the same bit for bit (its contact stage 2–9 % faster).
#[inline(always)]
fn edge_line_apart(a: &[[f64; 2]; 3], b: &[[f64; 2]; 3]) -> bool {
    (0..3).any(|k| {
        let (p, q) = (a[k], a[(k + 1) % 3]);
        let (ex, ey) = (q[0] - p[0], q[1] - p[1]);
        // outward normal (ey, −ex) times |e|; b's nearest vertex along it
        let gap = b
            .iter()
            .map(|v| ey * (v[0] - p[0]) - ex * (v[1] - p[1]))
            .fold(f64::INFINITY, f64::min);
        gap > 1e-9 * (ex * ex + ey * ey)
    })
}

#[inline(always)]
fn clamp_coords(l: [f64; 3]) -> [f64; 3] {
    let c = [l[0].max(0.0), l[1].max(0.0), l[2].max(0.0)];
    let s = c[0] + c[1] + c[2];
    if s > 0.0 {
        [c[0] / s, c[1] / s, c[2] / s]
    } else {
        [1.0 / 3.0; 3]
    }
}

/// A triangle's side of a pair with equal node inverse masses and no stiffness of other
/// pairs, for tests.
#[cfg(test)]
pub(crate) fn nodes(inv_mass: f64) -> SideInertia {
    SideInertia::Nodes {
        inv_mass: [inv_mass; 3],
        stiffness: [0.0; 3],
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const LAW: ContactLaw = ContactLaw {
        penalty: 1e9,
        tangential: 0.0,
        mu: 0.0,
        damping_ratio: 0.0,
        node_damping_ratio: 0.0,
    };

    /// The cull changes nothing: pairs of random triangles a little apart or just
    /// touching give the full evaluation's output exactly, and the culled ones get none.
    #[test]
    fn bounding_box_cull_is_exact() {
        let law = ContactLaw {
            tangential: 1e8,
            mu: 0.6,
            damping_ratio: 0.1,
            node_damping_ratio: 0.1,
            ..LAW
        };
        let mut rnd = crate::testing::uniform01(3);
        let (mut culled, mut touching) = (0, 0);
        for _ in 0..20_000 {
            // two small counter-clockwise triangles with corners near each other
            let tri = |r: &mut dyn FnMut() -> f64, cx: f64| {
                let (x, y) = (cx + 0.02 * r(), 0.02 * r());
                [
                    [x, y],
                    [x + 0.5 + 0.1 * r(), y + 0.1 * r()],
                    [x + 0.1 * r(), y + 0.5],
                ]
            };
            let a = tri(&mut rnd, 0.0);
            let shift = 0.45 + 0.2 * rnd();
            let b = tri(&mut rnd, shift);
            let v = [[0.01, -0.02], [0.0, 0.01], [0.02, 0.0]];
            let args = (
                a,
                b,
                [7, 7],
                v,
                [[0.0; 2]; 3],
                [nodes(3.0), nodes(1.5)],
                0.1,
                &law,
                PairHistory {
                    slip: 1e-7,
                    touch: 0.5,
                },
                1e-6,
            );
            let full = overlapping_pair_forces(
                args.0, args.1, args.2, args.3, args.4, args.5, args.6, args.7, args.8, args.9,
            );
            let fast = pair_forces(
                args.0, args.1, args.2, args.3, args.4, args.5, args.6, args.7, args.8, args.9,
            );
            assert_eq!(fast, full);
            if boxes_apart(&a, &b) {
                culled += 1;
            } else if full.normal > 0.0 {
                touching += 1;
            }
        }
        assert!(
            culled > 2000 && touching > 2000,
            "{culled} culled, {touching} touching"
        );
    }

    #[test]
    fn separated_triangles_feel_nothing() {
        let a = [[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]];
        let b = [[2.0, 0.0], [3.0, 0.0], [2.0, 1.0]];
        let o = pair_forces(
            a,
            b,
            [7, 7],
            [[0.0; 2]; 3],
            [[0.0; 2]; 3],
            [nodes(3.0); 2],
            1.0,
            &LAW,
            PairHistory::default(),
            1e-6,
        );
        assert_eq!(o.normal, 0.0);
    }

    #[test]
    fn flat_overlap_pushes_apart_with_zero_net_force() {
        // a: base triangle below y = 0.01; b: triangle resting on y = 0 with its bottom edge inside a.
        let a = [[-1.0, -1.0], [1.0, -1.0], [0.0, 0.01]];
        let b = [[-0.1, 0.0], [0.1, 0.0], [0.0, 0.5]];
        let o = pair_forces(
            a,
            b,
            [7, 7],
            [[0.0; 2]; 3],
            [[0.0; 2]; 3],
            [nodes(3.0); 2],
            1.0,
            &LAW,
            PairHistory::default(),
            1e-6,
        );
        let (mut sx, mut sy, mut by) = (0.0, 0.0, 0.0);
        for k in 0..6 {
            sx += o.forces[2 * k];
            sy += o.forces[2 * k + 1];
            if k >= 3 {
                by += o.forces[2 * k + 1];
            }
        }
        assert!(sx.abs() < 1e-6 * o.normal && sy.abs() < 1e-6 * o.normal);
        assert!(by > 0.0, "b pushed up: {by}");
    }
}

#[cfg(test)]
mod regression {
    use super::*;

    /// Two triangles that only touch near a corner, without overlap, feel nothing.
    #[test]
    fn corner_without_overlap_is_force_free() {
        let a = [[0.125, -0.025], [0.125, 0.0], [0.1, 0.0]];
        let b = [
            [0.10000000780043083, -3.979432664666151e-10],
            [0.10000000497821294, 0.024999983505176654],
            [0.075000002663116, 0.02499997992303701],
        ];
        let law = ContactLaw {
            penalty: 1e10,
            tangential: 0.0,
            mu: 0.0,
            damping_ratio: 0.0,
            node_damping_ratio: 0.0,
        };
        for free in [[2u8, 1u8], [7, 7]] {
            let o = pair_forces(
                a,
                b,
                free,
                [[0.0; 2]; 3],
                [[0.0; 2]; 3],
                [nodes(3.0); 2],
                0.1,
                &law,
                PairHistory::default(),
                1e-6,
            );
            assert!(o.normal < 1e-3, "{free:?}: {:?}", o.forces);
            let _ = o;
        }
    }
}
