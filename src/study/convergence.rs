//! Mesh and penalty convergence of the TU Eindhoven walls for the validation page: the
//! force at a point of the curve on J4D's plateau, and the peak after it.
use super::cases::{force_at, peak, Case, Outcome};
use crate::output::{Band, Curve};
use crate::Result;
use std::fmt::Write as _;
use std::path::Path;

/// Top displacement (mm) at which the curves are compared: on the J4D plateau, before
/// the force first drops (at 2.3–2.8 mm in every mesh, as head joints, interior bed
/// joints and units begin to break).
pub const PLATEAU_MM: f64 = 2.0;

/// The force (kN) at PLATEAU_MM of a run, NaN if it stopped before.
pub fn plateau_force(o: &Outcome) -> f64 {
    force_at(o, PLATEAU_MM).unwrap_or(f64::NAN)
}

/// The charts end here (mm): the default J4D run goes on to collapse at 24 mm.
const CHART_MM: f64 = 8.0;

/// The meshes of every series, in the order of its runs; the insertion runs use the first
/// five.
pub(super) const MESHES: [&str; 7] = [
    "[4, 2] grid per unit",
    "[6, 3] grid per unit (default)",
    "[8, 4] grid per unit",
    "Delaunay, 40 mm",
    "Delaunay, 30 mm",
    "[12, 6] grid per unit",
    "[16, 8] grid per unit",
];

/// Indices in [`MESHES`] of the last structured refinement, [12, 6] → [16, 8].
const LAST_REFINEMENT: (usize, usize) = (5, 6);

/// Indices in [`MESHES`] of the grids that halve the element size twice: [4, 2], [8, 4],
/// [16, 8].
const HALVINGS: [usize; 3] = [0, 2, 6];

/// One wall and restraint: its runs on the seven meshes.
struct Series {
    title: &'static str,
    ids: [&'static str; 7],
}

const SERIES: [Series; 3] = [
    Series {
        title: "J4D, top beam held",
        ids: [
            "j4d_4x2",
            "j4d",
            "j4d_8x4",
            "j4d_delaunay",
            "j4d_delaunay_30",
            "j4d_12x6",
            "j4d_16x8",
        ],
    },
    Series {
        title: "J4D, rig of 3e8 N/m",
        ids: [
            "j4d_rig_3e8_4x2",
            "j4d_rig_3e8",
            "j4d_rig_3e8_8x4",
            "j4d_rig_3e8_delaunay",
            "j4d_rig_3e8_delaunay_30",
            "j4d_rig_3e8_12x6",
            "j4d_rig_3e8_16x8",
        ],
    },
    Series {
        title: "J7D, top beam held",
        ids: [
            "j7d_4x2",
            "j7d",
            "j7d_8x4",
            "j7d_delaunay",
            "j7d_delaunay_30",
            "j7d_12x6",
            "j7d_16x8",
        ],
    },
];

/// Middle of the band that `values` span and its half-width relative to the middle (%);
/// both NaN if any value is (a run that stopped short), so that no band is claimed.
pub fn band(values: &[f64]) -> (f64, f64) {
    if values.iter().any(|v| v.is_nan()) {
        return (f64::NAN, f64::NAN);
    }
    let lo = values.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = values.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let mid = 0.5 * (lo + hi);
    (mid, 100.0 * 0.5 * (hi - lo) / mid)
}

/// Whether a band and the last structured refinement both stay within ±3 % (the accuracy
/// issue's criterion for a converged value).
fn converged(half_width: f64, last: f64) -> &'static str {
    if half_width <= 3.0 && last.abs() <= 3.0 {
        "yes"
    } else {
        "**no**"
    }
}

/// The section: a table over the meshes, the bands, and the J4D curves on every mesh over
/// the experiment's band, if there is one.
pub fn section(
    results: &[(&Case, Outcome)],
    img: &Path,
    experiment: Option<&Band>,
) -> Result<String> {
    let get = |id: &str| super::validate::get(results, id);
    let mut md = String::new();
    let _ = writeln!(md, "## Mesh convergence: the curve to {PLATEAU_MM} mm, and the peak after it\n\nEvery wall on seven meshes, with everything else at its default (J4D pushed 6 to 8 mm, J4D on the rig 8 mm, J7D 4 to 8 mm). F({PLATEAU_MM} mm) is the force at {PLATEAU_MM} mm of top displacement, averaged over ±0.125 mm like the peaks: a point of the curve where J4D is on its plateau, before its force first drops as head joints, interior bed joints and units begin to break. The peak is the page's smoothed peak.\n");
    let mut head = String::from("| mesh |");
    let mut rule = String::from("|---|");
    for s in &SERIES {
        let _ = write!(
            head,
            " {}: F({PLATEAU_MM} mm) (kN) | {}: peak (kN at mm) |",
            s.title, s.title
        );
        rule.push_str("---|---|");
    }
    let _ = writeln!(md, "{head}\n{rule}");
    let at = |id: &str| plateau_force(get(id));
    for (k, mesh) in MESHES.iter().enumerate() {
        let mut row = format!("| {mesh} |");
        for s in &SERIES {
            let (p, d) = peak(get(s.ids[k]));
            let _ = write!(row, " {:.1} | {p:.1} at {d:.2} |", at(s.ids[k]));
        }
        let _ = writeln!(md, "{row}");
    }
    let (mut band_row, mut last_row, mut ok_row, mut limit_row) = (
        "| band of the seven meshes (middle ± half-width) |".to_string(),
        "| last structured refinement, [12, 6] → [16, 8] |".to_string(),
        "| converged (both within ±3 %) |".to_string(),
        "| limit as the element size halves, [4, 2] → [8, 4] → [16, 8] (Aitken) |".to_string(),
    );
    let limit = |v: &[f64]| {
        extrapolated(HALVINGS.map(|k| v[k])).map_or(
            "none (the changes do not shrink fast enough)".to_string(),
            |(l, u)| format!("{l:.1} ± {u:.1}"),
        )
    };
    for s in &SERIES {
        let f: Vec<f64> = s.ids.iter().map(|id| at(id)).collect();
        let p: Vec<f64> = s.ids.iter().map(|id| peak(get(id)).0).collect();
        let ((fm, fw), (pm, pw)) = (band(&f), band(&p));
        let (a, b) = LAST_REFINEMENT;
        let (fl, pl) = (100.0 * (f[b] / f[a] - 1.0), 100.0 * (p[b] / p[a] - 1.0));
        let _ = write!(band_row, " {fm:.1} ± {fw:.1} % | {pm:.1} ± {pw:.1} % |");
        let _ = write!(last_row, " {fl:+.1} % | {pl:+.1} % |");
        let _ = write!(ok_row, " {} | {} |", converged(fw, fl), converged(pw, pl));
        let _ = write!(limit_row, " {} | {} |", limit(&f), limit(&p));
    }
    let _ = writeln!(md, "{band_row}\n{last_row}\n{ok_row}\n{limit_row}");
    for (s, file, title) in [
        (
            &SERIES[0],
            "j4d_meshes.png",
            "J4D, top beam held: seven meshes",
        ),
        (
            &SERIES[1],
            "j4d_rig_meshes.png",
            "J4D on a rig of 3e8 N/m: seven meshes",
        ),
    ] {
        let curves: Vec<Curve> = s
            .ids
            .iter()
            .zip(MESHES)
            .map(|(id, mesh)| {
                let (label, pts) = super::validate::curve(get(id), mesh);
                (label, pts.into_iter().filter(|p| p.0 <= CHART_MM).collect())
            })
            .collect();
        super::validate::force_chart(
            &img.join(file),
            title,
            &curves,
            experiment.map_or(&[][..], std::slice::from_ref),
        )?;
        let _ = writeln!(md, "\n![{title}](img/validation/{file})");
    }
    md.push('\n');
    Ok(md)
}

/// Joint penalties of the penalty series (× E) and the runs at them, the default 40 E at
/// [`DEFAULT_PENALTY`].
const PENALTIES: [f64; 5] = [5.0, 10.0, 20.0, 40.0, 80.0];
const DEFAULT_PENALTY: usize = 3;
const J4D_PENALTY: [&str; 5] = ["j4d_p5", "j4d_p10", "j4d_p20", "j4d_p40", "j4d_p80"];
const J7D_PENALTY: [&str; 5] = ["j7d_p5", "j7d_p10", "j7d_p20", "j7d", "j7d_p80"];

/// Largest ratio of successive steps that [`extrapolated`] extrapolates: the correction
/// is then at most nine times the last step.
pub const MAX_AITKEN_RATIO: f64 = 0.9;

/// The limit of a sequence whose steps shrink geometrically, from its last three values
/// (Aitken): `v∞ = v3 + d2 r / (1 − r)` with `d1 = v2 − v1`, `d2 = v3 − v2`, `r = d2/d1`,
/// and as its uncertainty the larger of the correction `|d2 r / (1 − r)|` and the last step
/// `|d2|` (three values cannot show that the steps go on shrinking as fast as the first
/// pair suggests); `None` unless `0 < r ≤ MAX_AITKEN_RATIO`: steps that shrink more
/// slowly put the limit at many times the last step, on a ratio that two rounded values
/// cannot pin down.
pub fn extrapolated([v1, v2, v3]: [f64; 3]) -> Option<(f64, f64)> {
    let (d1, d2) = (v2 - v1, v3 - v2);
    let r = d2 / d1;
    (r > 0.0 && r <= MAX_AITKEN_RATIO).then(|| {
        let c = d2 * r / (1.0 - r);
        (v3 + c, c.abs().max(d2.abs()))
    })
}

/// A bullet with the Aitken limit of the last three values `v` of a penalty series (taken
/// at `over`) and how far the default's `value`, at `default` × E, lies below it, or why
/// there is none.
pub(super) fn limit_line(
    what: &str,
    v: [f64; 3],
    over: &str,
    (value, default): (f64, f64),
) -> String {
    match extrapolated(v) {
        Some((lim, u)) => format!("- {what} tends to {lim:.1} kN ± {u:.1} kN as α grows (Aitken's extrapolation over {over}); the default {default} E lies {:.1} % below that limit.", 100.0 * (1.0 - value / lim)),
        None => format!("- {what}: the changes over {over} do not shrink fast enough (their ratio lies outside 0–{MAX_AITKEN_RATIO}), so no limit is extrapolated."),
    }
}

/// The section on the joint penalty: J4D's F(PLATEAU_MM) and J7D's peak from 5 to 80 E.
pub fn penalty_section(results: &[(&Case, Outcome)]) -> String {
    let get = |id: &str| super::validate::get(results, id);
    let f4: Vec<f64> = J4D_PENALTY
        .iter()
        .map(|id| plateau_force(get(id)))
        .collect();
    let p7: Vec<f64> = J7D_PENALTY.iter().map(|id| peak(get(id)).0).collect();
    let mut md = String::new();
    let _ = writeln!(md, "## Joint penalty: the compliance of the crack elements

Every crack element, in the mortar joints and inside the units, is elastic with the slope p/h before it softens, p = α E; its compliance is an artefact of the method that vanishes as α grows (the walls' default is α = 40 since 16 December 2026, α = 10 before; the lumped step shrinks as 1/√α, the selective mass of the walls keeps it: section \"Selective mass scaling\"). J4D on the default mesh, F({PLATEAU_MM} mm), and the J7D peak:\n\n| penalty α | J4D F({PLATEAU_MM} mm) (kN) | change from the previous α | J7D peak (kN) | change from the previous α |\n|---|---|---|---|---|");
    for k in 0..PENALTIES.len() {
        let change = |v: &[f64]| {
            if k == 0 {
                "–".to_string()
            } else {
                format!("{:+.1} %", 100.0 * (v[k] / v[k - 1] - 1.0))
            }
        };
        let _ = writeln!(
            md,
            "| {} E{} | {:.1} | {} | {:.1} | {} |",
            PENALTIES[k],
            if k == DEFAULT_PENALTY {
                " (default)"
            } else {
                ""
            },
            f4[k],
            change(&f4),
            p7[k],
            change(&p7)
        );
    }
    md.push('\n');
    for (what, v) in [
        (format!("J4D F({PLATEAU_MM} mm)"), &f4),
        ("The J7D peak".to_string(), &p7),
    ] {
        let _ = writeln!(
            md,
            "{}",
            limit_line(
                &what,
                [v[2], v[3], v[4]],
                "20, 40 and 80 E",
                (v[DEFAULT_PENALTY], PENALTIES[DEFAULT_PENALTY])
            )
        );
    }
    md.push('\n');
    md
}

#[cfg(test)]
mod tests {
    use super::*;

    /// 1 − 2⁻ⁿ: steps halve, the limit is 1 and the last correction 0.125; steps that
    /// shrink tenfold keep the last step, not the smaller correction, as the uncertainty.
    #[test]
    fn aitken_finds_the_limit_of_halving_steps() {
        let (lim, u) = extrapolated([0.5, 0.75, 0.875]).unwrap();
        assert!((lim - 1.0).abs() < 1e-12 && (u - 0.125).abs() < 1e-12);
        let (lim, u) = extrapolated([0.0, 1.0, 1.1]).unwrap();
        assert!((lim - 1.1 - 0.1 / 9.0).abs() < 1e-12 && (u - 0.1).abs() < 1e-12);
        assert_eq!(extrapolated([1.0, 2.0, 4.0]), None);
        assert_eq!(extrapolated([1.0, 2.0, 1.5]), None);
        // a ratio of 0.95 would put the limit 19 last steps further: not extrapolated
        assert_eq!(extrapolated([1.0, 2.0, 2.95]), None);
        assert!(extrapolated([1.0, 2.0, 2.85]).is_some());
    }

    #[test]
    fn band_is_the_middle_and_the_relative_half_width() {
        let (m, w) = band(&[60.0, 61.2, 60.3]);
        assert!((m - 60.6).abs() < 1e-12 && (w - 100.0 * 0.6 / 60.6).abs() < 1e-12);
        assert_eq!(converged(2.9, -3.0), "yes");
        assert_eq!(converged(3.1, 0.0), "**no**");
        assert_eq!(converged(1.0, 3.5), "**no**");
        let (m, w) = band(&[60.0, f64::NAN]);
        assert!(m.is_nan() && w.is_nan());
        assert_eq!(converged(w, 0.0), "**no**");
    }
}
