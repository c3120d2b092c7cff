//! Closed-form shear strengths of a running-bond wall (Mann & Müller), for the validation page.
use super::Outcome;
use std::fmt::Write as _;

/// The bond and the Table 1 values the closed forms need (SI).
#[derive(Clone, Copy, Debug)]
pub struct Bond {
    /// Cohesion of the bed joints `c` (Pa).
    pub cohesion: f64,
    /// Friction coefficient of the bed joints `μ`.
    pub friction: f64,
    /// Tensile strength of the units `f_bt` (Pa).
    pub unit_tension: f64,
    /// Unit pitch along the bed joints `Δx` and across them `Δy` (m).
    pub pitch: [f64; 2],
}

/// Mean shear stresses (Pa) at which a wall under vertical compression `sigma` (Pa,
/// positive) fails, for three idealisations:
///
/// ```text
/// head joints carrying shear (Coulomb on the bed joints):  τ = c + μ σ
/// head joints carrying none (Mann & Müller 1982):
///   friction in the bed joints:   τ = (c + μ σ) / (1 + 2 μ Δy/Δx)
///   tension in the units:         τ = (f_bt / 2.3) sqrt(1 + σ / f_bt)
/// ```
///
/// Without shear in the head joints each unit is turned by the shear on its bed faces,
/// and the bed-joint compression varies by ±2 τ Δy/Δx along it; the friction form is the
/// Coulomb condition on its less compressed half. Returned as `[coulomb, friction, unit]`.
pub fn shear_strengths(b: &Bond, sigma: f64) -> [f64; 3] {
    let coulomb = b.cohesion + b.friction * sigma;
    let lever = 1.0 + 2.0 * b.friction * b.pitch[1] / b.pitch[0];
    let unit = b.unit_tension / 2.3 * (1.0 + sigma / b.unit_tension).sqrt();
    [coulomb, coulomb / lever, unit]
}

/// The J4D/J5D mortar of `stdlib/materials.rhai` (`tu_eindhoven`) and the TU Eindhoven brick.
pub const J4D_BOND: Bond = Bond {
    cohesion: 0.35e6,
    friction: 0.75,
    unit_tension: 2.0e6,
    pitch: [0.22, 0.0625],
};

/// The J7D mortar of `stdlib/materials.rhai` and the same brick.
pub const J7D_BOND: Bond = Bond {
    cohesion: 0.224e6,
    ..J4D_BOND
};

/// A wall of the page: its name, pre-compression (Pa), bond and fdem run.
pub struct Wall<'a> {
    pub name: &'a str,
    pub sigma: f64,
    pub bond: Bond,
    pub run: &'a Outcome,
}

/// Gross horizontal section of the TU Eindhoven walls, 0.99 × 0.10 m (m²).
const SECTION: f64 = 0.099;

/// The page's section: the closed forms at the nominal pre-compression and at the one
/// the rigid restraint has added by fdem's peak, against fdem's peak (all in kN).
pub fn section(walls: &[Wall<'_>]) -> String {
    let mut md = String::from(
        "## Closed-form shear strengths (Mann & Müller)\n\nThe shear strength of a running-bond wall in closed form, as the resultant of a mean shear stress over the gross section (0.99 × 0.10 m). Three idealisations, from the Table 1 values (bed-joint cohesion c and friction μ, unit tensile strength 2.0 MPa) and the unit pitch of the model (Δx = 220 mm, Δy = 62.5 mm): the Coulomb strength c + μσ of the bed joints, which needs head joints that pass the shear; and the two modes of Mann & Müller (1982), who let the head joints carry no shear: friction in the bed joints, (c + μσ)/(1 + 2μΔy/Δx), and tension in the units, (f_bt/2.3)√(1 + σ/f_bt). The formulas are as usually quoted (recalled, not read from the 1982 paper here). σ is taken both at the nominal pre-compression and with the vertical reaction that the rigid restraint has added by fdem's peak.\n\n| wall | σ (MPa) | Coulomb, head joints active (kN) | M&M bed-joint friction (kN) | M&M unit tension (kN) | fdem peak (kN) |\n|---|---|---|---|---|---|\n",
    );
    for w in walls {
        let (p, d) = super::peak(w.run);
        let added = 1e3 * super::validate::added_vertical_at(w.run, d);
        for (label, sigma) in [
            ("nominal", w.sigma),
            ("at fdem's peak", w.sigma + added / SECTION),
        ] {
            let [c, f, u] = shear_strengths(&w.bond, sigma).map(|t| t * SECTION / 1e3);
            let _ = writeln!(
                md,
                "| {} ({label}) | {:.2} | {c:.0} | {f:.0} | {u:.0} | {p:.1} |",
                w.name,
                sigma / 1e6
            );
        }
    }
    md.push_str("\nRead with the peaks above: where the head joints have failed (at σx ≈ 0 a head joint fails in shear at its cohesion), Mann & Müller's smaller mode is the wall's strength in this theory; the Coulomb column is the strength if they keep passing shear.\n\n");
    md
}

#[cfg(test)]
mod tests {
    use super::*;

    const J7D: Bond = J7D_BOND;

    #[test]
    fn the_bonds_are_those_of_the_stdlib() {
        let m = include_str!("../../stdlib/materials.rhai");
        let t = include_str!("../../stdlib/typologies.rhai");
        for v in ["fs: 0.35e6", "fs: 0.224e6", "ft: 2.0e6", "mu: 0.75"] {
            assert!(m.contains(v), "{v}");
        }
        assert!(t.contains("unit_w: 0.22, unit_h: 0.0625"));
    }

    #[test]
    fn the_closed_forms_match_a_hand_calculation() {
        // σ = 2.12 MPa: c + μσ = 1.814 MPa; 1 + 2 · 0.75 · 0.0625/0.22 = 1.42614;
        // (2.0/2.3) sqrt(1 + 1.06) = 1.248061 MPa
        let [c, f, u] = shear_strengths(&J7D, 2.12e6);
        assert!((c - 1.814e6).abs() < 1.0);
        assert!((f - 1.271968e6).abs() < 1.0, "{f}");
        assert!((u - 1.248061e6).abs() < 1.0, "{u}");
    }

    #[test]
    fn every_mode_grows_with_the_compression_and_friction_stays_below_coulomb() {
        let mut last = [0.0; 3];
        for k in 0..20 {
            let s = shear_strengths(&J7D, k as f64 * 0.25e6);
            assert!(s[1] < s[0]);
            for m in 0..3 {
                assert!(s[m] > last[m]);
            }
            last = s;
        }
    }
}
