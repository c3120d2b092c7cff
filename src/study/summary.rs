//! The short summary at the top of the validation page, from the runs it reports.
use super::cases::{peak, Case, Outcome};
use super::convergence::{extrapolated, plateau_force};
use super::validate::{added_vertical_at, get};

/// "In short": the three brick-wall targets, what the finest meshes give, and where the
/// page explains the misses. Every number comes from `results`, and `toe`, J4D's toe
/// stress at its peak over fc, from its recording; `j4d_band` is the test's J4D band (kN).
pub(super) fn in_short(
    results: &[(&Case, Outcome)],
    toe: Option<f64>,
    j4d_band: [f64; 2],
) -> String {
    let pk = |id: &str| peak(get(results, id)).0;
    let (j4, j7) = (pk("j4d"), pk("j7d"));
    let pct = |v: f64, r: f64| format!("{:+.0} %", 100.0 * (v / r - 1.0));
    let j7_grids = ["j7d_4x2", "j7d_8x4", "j7d_16x8"].map(pk);
    let j7_limit = format!(
        "peaks at {:.1}, {:.1} and {:.1} kN on the [4, 2], [8, 4] and [16, 8] grids{}",
        j7_grids[0],
        j7_grids[1],
        j7_grids[2],
        extrapolated(j7_grids).map_or(
            " (the changes do not shrink fast enough, so no limit is extrapolated)".to_string(),
            |(l, u)| format!(", tending to {l:.1} ± {u:.1} kN as the element size halves")
        )
    );
    let rig = [
        "j4d_rig_3e8",
        "j4d_rig_3e8_8x4",
        "j4d_rig_3e8_12x6",
        "j4d_rig_3e8_16x8",
    ]
    .map(pk);
    let (rig_lo, rig_hi) = (
        rig.iter().copied().fold(f64::INFINITY, f64::min),
        rig.iter().copied().fold(0.0, f64::max),
    );
    // a peak settles if the finer grids agree within ±3 % of their middle
    let within = |lo: f64, hi: f64| hi - lo <= 0.06 * 0.5 * (hi + lo);
    let (rig_coarse, rig_at) = peak(get(results, "j4d_rig_3e8_4x2"));
    let rig_line = format!(
        "On a rig of 3e8 N/m the default grid and the three finer ones peak at {rig_lo:.1}–{rig_hi:.1} kN ({} ±3 %), the coarser [4, 2] grid at {rig_coarse:.1} kN at {rig_at:.2} mm.",
        if within(rig_lo, rig_hi) { "within" } else { "not within" }
    );
    let held = ["j4d", "j4d_8x4", "j4d_12x6", "j4d_16x8"].map(pk);
    let (held_lo, held_hi) = (
        held.iter().copied().fold(f64::INFINITY, f64::min),
        held.iter().copied().fold(0.0, f64::max),
    );
    let held_line = if within(held_lo, held_hi) {
        format!("J4D's peak with the top beam held has settled on the default grid: it and the three finer grids give {:.1}, {:.1}, {:.1} and {:.1} kN, within ±3 %, against {:.1} kN on the coarser [4, 2] grid.", held[0], held[1], held[2], held[3], pk("j4d_4x2"))
    } else {
        format!("J4D's peak with the top beam held does not converge: {:.1}, {:.1}, {:.1} and {:.1} kN on the default grid and the three finer ones.", held[0], held[1], held[2], held[3])
    };
    let (lin4, lin7) = (pk("j4d_linear") / j4, pk("j7d_linear") / j7);
    let linear = if (1.15..=1.35).contains(&lin4) && (0.95..=1.05).contains(&lin7) {
        "lie in"
    } else {
        "do not lie in"
    };
    let uncracked = pk("j7d_uncracked_units");
    let below = if uncracked < 145.0 {
        "still below"
    } else {
        "above"
    };
    let j4d = get(results, "j4d");
    let rig_band = super::rigs::summary_line(results, j4d_band);
    let toe = toe.map_or("the toe stress at it is not recorded".to_string(), |t| {
        format!("at the peak the toe carries {t:.2} fc under it")
    });
    format!(
        "## In short\n\n\
         - **The peaks miss their targets.** On the default mesh J4D peaks at {j4:.1} kN ({} against the recalled 50 kN) and J7D at {j7:.1} kN ({} against 145 kN), so J7D/J4D is {:.2} against the tests' 2.5–3.3. Linear units raise J4D by {:.2} × and J7D by {:.2} ×, which {linear} the targets drawn from the paper (1.15–1.35 and 0.95–1.05).\n\
         - **What the mesh does.** J7D {j7_limit}. J4D's force at 2 mm, on its plateau, is {:.1} kN on the finest grid ([16, 8]; {:.1} kN on the default one). {held_line} {rig_line}\n\
         - **Why J4D is high.** The held beam adds {:.0} kN of compression by J4D's peak, {:.1} times the pre-compression of 29.7 kN, and {toe} (sections \"Stiffness of the vertical restraint\" and \"Compressive stress at the corners\"). The rig's real stiffness is not known here. {rig_band} The paper's FDEM, with the vertical movements of the beams prevented (its section 3), agreed with the test and with Lourenço's micro-model. Two things here would let a model with that restraint land on the test: a rig of such a finite stiffness, or crack elements whose penalty is only 1–2 E, which halves the wall's elastic stiffness (section \"What the numbers say\"). The paper gives neither its rig nor its penalty, so which of them, if either, explains its agreement is not found yet.\n\
         - **Why J7D is low.** Once the head joints fail, the cracks run on through the units beside them, in vertical shear and then tension. Units that cannot crack carry about {uncracked:.0} kN, {below} the test (section \"What the numbers say\").\n",
        pct(j4, 50.0),
        pct(j7, 145.0),
        j7 / j4,
        lin4,
        lin7,
        plateau_force(get(results, "j4d_16x8")),
        plateau_force(j4d),
        added_vertical_at(j4d, peak(j4d).1),
        added_vertical_at(j4d, peak(j4d).1) / 29.7,
    )
}

/// The "In short" line on the independent code: OOFEM's J4D runs (Lourenço's interface
/// model and parameter set) beside fdem's free and held runs.
pub(super) fn peer_line(results: &[(&Case, Outcome)], peer: &super::peer::Peer) -> String {
    use super::peer::peak as peer_peak;
    let (free, free_at) = peer_peak(&peer.free);
    let (unc, unc_at) = peer_peak(&peer.held_uncracked);
    let last = peer.held.last().copied().unwrap_or_default();
    let (f_free, d_free) = peak(get(results, "j4d_free"));
    let (f_held, d_held) = peak(get(results, "j4d"));
    format!(
        "- **An independent code.** OOFEM with Lourenço's composite interface model (a peer's runs, `{}`: Lourenço's parameter set for the 0.30 MPa walls, not Table 1, so the two codes do not model the same material): with the top free to rise it peaks at {free:.1} kN at {free_at:.2} mm against fdem's {f_free:.1} kN at {d_free:.2} mm; with the beam held and units that cannot crack at {unc:.1} kN at {unc_at:.1} mm (76.9 kN on its finer mesh) against fdem's {f_held:.1} kN at {d_held:.2} mm with cracking units; its held run with cracking units stops converging at {:.1} kN, {:.2} mm. Both codes rise far above the test's ≈ 50 kN once the held beam adds compression. Their curves are drawn beside fdem's under the J4D chart.\n",
        super::peer::PEER_DIR,
        last.1,
        last.0,
    )
}
