//! Intact crack elements several at a time: [`intact_crack_forces`] in lanes.
//!
//! Each quantity is an array over the lanes and every formula a loop over them, so the
//! compiler keeps the lanes in vector registers and the latencies of their square roots
//! and divisions overlap.
//! The law itself is not repeated here: every lane calls the scalar `intact_normal` and
//! `within_elastic_limits` of `crack.rs`, which [`intact_crack_forces`] calls too, so the
//! forces are the same bit for bit (a test checks it).
use super::crack::{intact_normal, within_elastic_limits};
#[cfg(doc)]
use super::intact_crack_forces;
use super::{CrackLaw, CrackPoint};

/// Number of crack elements evaluated together.
pub const LANES: usize = 4;

type Lanes = [f64; LANES];

#[inline(always)]
fn each(f: impl FnMut(usize) -> f64) -> Lanes {
    std::array::from_fn(f)
}

/// Forces of [`LANES`] intact crack elements (see [`intact_crack_forces`] for the law)
/// and whether each stayed inside its elastic limits; the forces of a lane that did not
/// are not meaningful.
#[inline(always)]
pub fn intact_crack_forces_lanes(
    x: &[[[f64; 2]; 4]; LANES],
    pt: [&CrackPoint; LANES],
    thickness: Lanes,
    law: [&CrackLaw; LANES],
) -> ([[f64; 8]; LANES], [bool; LANES]) {
    let c = |node: usize, dim: usize| each(|l| x[l][node][dim]);
    let (x0, y0, x1, y1) = (c(0, 0), c(0, 1), c(1, 0), c(1, 1));
    let (x2, y2, x3, y3) = (c(2, 0), c(2, 1), c(3, 0), c(3, 1));
    // frame: ê = (x1 + x2 − x0 − x3)/‖·‖, n = (ê_y, −ê_x), δ at the ends and the middle
    let ex = each(|l| 0.5 * (x1[l] + x2[l] - x0[l] - x3[l]));
    let ey = each(|l| 0.5 * (y1[l] + y2[l] - y0[l] - y3[l]));
    let h = each(|l| (ex[l] * ex[l] + ey[l] * ey[l]).sqrt());
    let inv_h = each(|l| 1.0 / h[l]);
    let (ux, uy) = (each(|l| ex[l] * inv_h[l]), each(|l| ey[l] * inv_h[l]));
    let (nx, ny) = (uy, each(|l| -ux[l]));
    let d0 = [each(|l| x3[l] - x0[l]), each(|l| y3[l] - y0[l])];
    let d1 = [each(|l| x2[l] - x1[l]), each(|l| y2[l] - y1[l])];
    let dm = [
        each(|l| 0.5 * (d0[0][l] + d1[0][l])),
        each(|l| 0.5 * (d0[1][l] + d1[1][l])),
    ];
    let weights = [1.0 / 6.0, 4.0 / 6.0, 1.0 / 6.0];
    let (k, op, inv_op) = (
        each(|l| pt[l].k),
        each(|l| pt[l].op),
        each(|l| pt[l].inv_op),
    );
    let (ft, fs, mu) = (
        each(|l| law[l].ft),
        each(|l| law[l].fs),
        each(|l| law[l].mu),
    );
    let mut inside = [true; LANES];
    let mut fb = [[[0.0; LANES]; 2]; 3];
    for (p, d) in [d0, dm, d1].iter().enumerate() {
        let o = each(|l| d[0][l] * nx[l] + d[1][l] * ny[l]);
        let s = each(|l| d[0][l] * ux[l] + d[1][l] * uy[l]);
        let sig = each(|l| intact_normal(o[l], k[l], inv_op[l], ft[l]));
        let tau = each(|l| k[l] * s[l]);
        for l in 0..LANES {
            inside[l] &= within_elastic_limits(o[l], sig[l], tau[l], op[l], fs[l], mu[l]);
        }
        let cw = each(|l| -(h[l] * weights[p]) * thickness[l]);
        fb[p][0] = each(|l| cw[l] * (sig[l] * nx[l] + tau[l] * ux[l]));
        fb[p][1] = each(|l| cw[l] * (sig[l] * ny[l] + tau[l] * uy[l]));
    }
    // B nodes: end 0 → node 3, end 1 → node 2, middle split; A gets the opposite
    let f3 = [0, 1].map(|a| each(|l| fb[0][a][l] + 0.5 * fb[1][a][l]));
    let f2 = [0, 1].map(|a| each(|l| fb[2][a][l] + 0.5 * fb[1][a][l]));
    let forces = std::array::from_fn(|l| {
        [
            -f3[0][l], -f3[1][l], -f2[0][l], -f2[1][l], f2[0][l], f2[1][l], f3[0][l], f3[1][l],
        ]
    });
    (forces, inside)
}

#[cfg(test)]
mod tests {
    use super::super::{intact_crack_forces, CrackLaw};
    use super::*;

    /// Every lane equals the one-element path bit for bit, inside and outside the limits.
    #[test]
    fn lanes_equal_the_single_element_path() {
        let laws = [
            CrackLaw {
                penalty: 1e11,
                ..CrackLaw::new(2e6, 2.8e6, 80.0, 500.0, 0.75)
            },
            CrackLaw {
                penalty: 3e10,
                ..CrackLaw::new(0.3e6, 0.4e6, 10.0, 50.0, 0.6)
            },
        ];
        let mut rnd = crate::joint::random::uniform(11);
        let (mut inside, mut outside) = (0, 0);
        for _ in 0..500 {
            let law: [&CrackLaw; LANES] = std::array::from_fn(|l| &laws[l % 2]);
            let h: Lanes = std::array::from_fn(|_| 0.02 + 0.01 * rnd());
            let pts: [CrackPoint; LANES] = std::array::from_fn(|l| law[l].point(h[l]));
            let t: Lanes = std::array::from_fn(|_| 0.1 + 0.05 * rnd());
            let x: [[[f64; 2]; 4]; LANES] =
                std::array::from_fn(|l| crate::joint::random::element(&mut rnd, h[l], pts[l].op));
            let (f, ok) = intact_crack_forces_lanes(&x, std::array::from_fn(|l| &pts[l]), t, law);
            for l in 0..LANES {
                match intact_crack_forces(x[l], &pts[l], t[l], law[l]) {
                    Some(one) => {
                        assert!(ok[l]);
                        assert_eq!(f[l], one);
                        inside += 1;
                    }
                    None => {
                        assert!(!ok[l]);
                        outside += 1;
                    }
                }
            }
        }
        assert!(
            inside > 200 && outside > 200,
            "{inside} inside, {outside} outside"
        );
    }
}
