//! The walls with their unit crack elements inserted on demand, for the validation page:
//! the same five meshes and the penalty series as the intrinsic runs.
use super::cases::{peak, Case, Outcome};
use super::convergence::{band, plateau_force, MESHES, PLATEAU_MM};
use std::fmt::Write as _;

/// J4D and J7D with insertion on the five meshes of the mesh convergence, in its order,
/// and the intrinsic J4D runs of the same meshes, those of the mesh convergence (pushed
/// 6 mm, the inserted ones 8 mm; none for the default [6, 3] mesh, whose intrinsic run goes
/// to collapse with recording).
const J4D: [&str; 5] = [
    "j4d_ins_4x2",
    "j4d_ins",
    "j4d_ins_8x4",
    "j4d_ins_delaunay",
    "j4d_ins_delaunay_30",
];
const J7D: [&str; 5] = [
    "j7d_ins_4x2",
    "j7d_ins",
    "j7d_ins_8x4",
    "j7d_ins_delaunay",
    "j7d_ins_delaunay_30",
];
const J4D_INTRINSIC: [Option<&str>; 5] = [
    Some("j4d_4x2"),
    None,
    Some("j4d_8x4"),
    Some("j4d_delaunay"),
    Some("j4d_delaunay_30"),
];

/// Penalties of the insertion series (× E): now only the mortar joints have the penalty's
/// compliance before they crack.
const PENALTIES: [(f64, &str, &str); 4] = [
    (5.0, "j4d_ins_p5", "j7d_ins_p5"),
    (10.0, "j4d_ins", "j7d_ins"),
    (20.0, "j4d_ins_p20", "j7d_ins_p20"),
    (40.0, "j4d_ins_p40", "j7d_ins_p40"),
];

/// The section: meshes, bands, times and the penalty series.
pub fn section(results: &[(&Case, Outcome)]) -> String {
    let get = |id: &str| super::validate::get(results, id);
    let at = |id: &str| plateau_force(get(id));
    let mut md = String::new();
    let _ = writeln!(md, "## Crack elements inserted on demand\n\nThe same walls with `--set 'numerics=#{{ insert_cracks: true }}'` (`docs/method.md`): each unit is a continuum until the stress of two triangles on an edge reaches the crack law's strength, and only then does a crack element take part there, so the units have neither the penalty's compliance nor crack elements that soften all over before one crack forms. The mortar joints are unchanged. J4D is pushed 8 mm (with insertion its peak comes as late as 7 mm) and J7D 4 mm, J4D on the default mesh to collapse and J7D on it 6 mm; the intrinsic J4D runs whose times the last column compares are those of \"Mesh convergence\", pushed 6 mm.\n");
    let _ = writeln!(md, "| mesh | J4D: F({PLATEAU_MM} mm) (kN) | J4D: peak (kN at mm) | J7D: F({PLATEAU_MM} mm) (kN) | J7D: peak (kN at mm) | J4D wall time (s), inserted (8 mm) / intrinsic (6 mm) |\n|---|---|---|---|---|---|");
    for (k, mesh) in MESHES.iter().take(J4D.len()).enumerate() {
        let ((p4, d4), (p7, d7)) = (peak(get(J4D[k])), peak(get(J7D[k])));
        let time = match J4D_INTRINSIC[k] {
            Some(id) => format!("{:.0} / {:.0}", get(J4D[k]).wall_time, get(id).wall_time),
            None => format!("{:.0} (to collapse)", get(J4D[k]).wall_time),
        };
        let _ = writeln!(
            md,
            "| {mesh} | {:.1} | {p4:.1} at {d4:.2} | {:.1} | {p7:.1} at {d7:.2} | {time} |",
            at(J4D[k]),
            at(J7D[k])
        );
    }
    let series = |ids: &[&str; 5], f: &dyn Fn(&str) -> f64| band(&(*ids).map(f));
    let pk = |id: &str| peak(get(id)).0;
    let (f4, p4, f7, p7) = (
        series(&J4D, &at),
        series(&J4D, &pk),
        series(&J7D, &at),
        series(&J7D, &pk),
    );
    let _ = writeln!(
        md,
        "| band of the five meshes (middle ± half-width) | {:.1} ± {:.1} % | {:.1} ± {:.1} % | {:.1} ± {:.1} % | {:.1} ± {:.1} % | |\n",
        f4.0, f4.1, p4.0, p4.1, f7.0, f7.1, p7.0, p7.1
    );
    let _ = writeln!(md, "Penalty of the crack elements (before insertion only the mortar joints are elastic with it), F({PLATEAU_MM} mm) on the default mesh, pushed 2.5 mm:\n\n| penalty α | J4D F({PLATEAU_MM} mm) (kN) | J7D F({PLATEAU_MM} mm) (kN) | steps to 2.5 mm |\n|---|---|---|---|");
    for (alpha, j4, j7) in PENALTIES {
        let steps = if alpha == 10.0 {
            "–".to_string()
        } else {
            get(j4).steps.to_string()
        };
        let _ = writeln!(
            md,
            "| {alpha:.0} E{} | {:.1} | {:.1} | {steps} |",
            if alpha == 10.0 { " (default)" } else { "" },
            at(j4),
            at(j7)
        );
    }
    md.push('\n');
    // over 10, 20 and 40 E: the series has no 80 E run
    let [_, a, b, c] = PENALTIES;
    for (wall, ids) in [("J4D", [a.1, b.1, c.1]), ("J7D", [a.2, b.2, c.2])] {
        let what = format!("With insertion, {wall} F({PLATEAU_MM} mm)");
        let v = ids.map(at);
        let line = super::convergence::limit_line(&what, v, "10, 20 and 40 E", (v[0], 10.0));
        let _ = writeln!(md, "{line}");
    }
    md.push('\n');
    md
}
