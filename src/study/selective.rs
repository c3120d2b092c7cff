//! Selective mass scaling on the validation page: what β costs and changes in J4D and J7D.
use super::cases::{peak, Case, Outcome};
use super::convergence::{plateau_force, PLATEAU_MM};
use std::fmt::Write as _;

/// The rows: run id, wall, grid, β, what the run is (joint penalty 40 E throughout); the
/// β that `"auto"` chose is read from the run's summary.
const ROWS: [(&str, &str, &str, &str, &str); 7] = [
    ("j4d_lumped", "J4D", "[6, 3]", "0 (lumped)", "to 24 mm"),
    ("j4d_beta3", "J4D", "[6, 3]", "3", "to 8 mm"),
    ("j4d_beta15", "J4D", "[6, 3]", "15", "to 8 mm"),
    (
        "j4d_selective",
        "J4D",
        "[6, 3]",
        "auto (default)",
        "to 24 mm",
    ),
    ("j7d_lumped", "J7D", "[6, 3]", "0 (lumped)", "to 8 mm"),
    (
        "j7d_selective",
        "J7D",
        "[6, 3]",
        "auto (default)",
        "to 8 mm",
    ),
    (
        "j4d_4x2_beta15",
        "J4D",
        "[4, 2]",
        "15 (the default until the [6, 3] switch of 16 Dec 2026, with this grid)",
        "to 24 mm",
    ),
];

/// Step of a run (s): the critical step times the safety factor.
fn step_of(r: &Outcome) -> f64 {
    r.dt_crit * r.dt_ratio
}

/// The section: steps, times and forces per β, and how far the default moves the answers.
pub fn section(results: &[(&Case, Outcome)]) -> String {
    let get = |id: &str| super::validate::get(results, id);
    let mut md = String::new();
    let _ = writeln!(md, "## Selective mass scaling: the step that the penalty sets\n\nWith the lumped mass the crack elements' penalty, not the triangles, sets the time step of these walls: the node copies that a crack element joins vibrate against each other on its stiff spring. Selective mass scaling (`numerics: #{{ selective_mass: β }}`, `docs/method.md`) gives that relative motion (1 + β) times its mass and leaves the copies' motion together, the wall's own deformation, with the lumped mass; groups split as elements break, and the copies joined to the held base and beam share their groups with those nodes. The walls' default is `\"auto\"` at the joint penalty 40 E (the runs of this page): the smallest β of 3, 7, 15, 31, … with which the crack elements no longer set Δt (the triangles do, or contact at the walls' `contact_floor` of 0.1; each phase is bounded with the directions it holds, and the Δt column is the push's, `docs/method.md`). The rows below compare it with fixed β, at 40 E, 2 threads, none of them recorded (the wall times of runs run one after the other on this VM scatter by 10–30 %).\n\n| wall | grid | β | run | Δt (s) | limited by | steps | wall time (s) | F({PLATEAU_MM} mm) (kN) | peak (kN at mm) |\n|---|---|---|---|---|---|---|---|---|---|");
    for (id, wall, grid, beta, what) in ROWS {
        let r = get(id);
        let (p, d) = peak(r);
        let beta = match r.beta_chosen {
            Some(b) => format!("{beta}: {b:.0}"),
            None => beta.to_string(),
        };
        let _ = writeln!(
            md,
            "| {wall} | {grid} | {beta} | {what} | {:.3e} | {} | {} | {:.1} | {:.1} | {p:.1} at {d:.2} |",
            step_of(r),
            r.dt_limited_by,
            r.steps,
            r.wall_time,
            plateau_force(r),
        );
    }
    let (j4, j4l) = (get("j4d_selective"), get("j4d_lumped"));
    let (j7, j7l) = (get("j7d_selective"), get("j7d_lumped"));
    let old = get("j4d_4x2_beta15");
    let chosen = j4.beta_chosen.map_or("the default β".to_string(), |b| {
        format!("the β = {b:.0} that \"auto\" chose")
    });
    let pct = |a: f64, b: f64| 100.0 * (a / b - 1.0);
    let (p4, p4l) = (peak(j4).0, peak(j4l).0);
    let _ = writeln!(
        md,
        "\n- **Cost.** On the [6, 3] grid at 40 E, {chosen} lengthens J4D's step {:.2} × and J7D's {:.2} × over the lumped mass; J4D to collapse takes {:.1} s instead of {:.1} s and J7D {:.1} s instead of {:.1} s (each step costs a little more: every node's forces are gathered before the groups' sums). The previous default, the [4, 2] grid with β = 15, took J4D to collapse in {:.1} s with a step of {:.3e} s: the grid on which the held peak has settled (section \"Mesh convergence\") costs about {:.1} times as much.",
        step_of(j4) / step_of(j4l),
        step_of(j7) / step_of(j7l),
        j4.wall_time,
        j4l.wall_time,
        j7.wall_time,
        j7l.wall_time,
        old.wall_time,
        step_of(old),
        j4.wall_time / old.wall_time,
    );
    let _ = writeln!(
        md,
        "- **Accuracy.** J4D's F({PLATEAU_MM} mm) moves by {:+.1} % and J7D's peak by {:+.1} % against the lumped mass; J4D's peak, which the mesh moves by several per cent (section \"Mesh convergence\"), by {:+.1} %. The extra inertia acts only where node copies move against each other, at the cracks as they open, which is why the curve before the first drop does not change.\n",
        pct(plateau_force(j4), plateau_force(j4l)),
        pct(peak(j7).0, peak(j7l).0),
        pct(p4, p4l),
    );
    md
}
