//! Files a run leaves behind: `curve.csv`, `curve.png` and `summary.json`.
mod check;
mod compare;
mod curve;
mod laws;
pub use crate::sim::peak;
mod plot;
pub mod table;

use crate::error::{FdemError, Result};
use crate::sim::RunResult;
pub use check::{check_report, timed_step_cost, write_mesh_png};
pub use compare::{comparison_png, markers_png, pareto_png, Band, Curve, Marker, Trial};
pub use curve::CurveCsv;
pub use laws::{compression_paths, crack_paths, write_law_pngs};
pub(crate) use plot::png as png_chart;
pub use plot::{register_font, write_curve_png};
use std::path::Path;

/// Energy columns of `curve.csv`, after the measures.
pub const ENERGY_COLUMNS: &[&str] = &[
    "kinetic_J",
    "strain_J",
    "external_work_J",
    "support_work_J",
    "viscous_J",
    "mass_damping_J",
    "joint_work_J",
    "contact_work_J",
    "friction_J",
    "contact_damping_J",
    "crushing_J",
    "joint_elastic_J",
    "energy_error",
];

fn io(path: &Path) -> impl Fn(std::io::Error) -> FdemError + '_ {
    move |source| FdemError::Io {
        path: path.display().to_string(),
        source,
    }
}

/// Writes `curve.csv` and `summary.json` into `dir`.
pub fn write_run(dir: &Path, r: &RunResult) -> Result<()> {
    let path = dir.join("curve.csv");
    let mut w = table::writer(&path)?;
    table::write_row(&mut w, &path, curve::header(&r.measures))?;
    for s in &r.samples {
        table::write_row(&mut w, &path, curve::cells(s))?;
    }
    table::finish(w, &path)?;
    write_summary(dir, r)
}

/// Writes `summary.json` into `dir`.
pub fn write_summary(dir: &Path, r: &RunResult) -> Result<()> {
    let path = dir.join("summary.json");
    std::fs::write(&path, serde_json::to_string_pretty(&summary(r)).unwrap()).map_err(io(&path))
}

/// Blocks of fidelity auto: how many, when and why each was promoted, and how many sat at
/// each fidelity over time (after each step with a promotion).
fn auto_fidelity(r: &RunResult) -> serde_json::Value {
    let mut over_time =
        vec![serde_json::json!({ "time_s": 0.0, "elastic": r.auto_blocks, "fracturable": 0 })];
    for (k, p) in r.promotions.iter().enumerate() {
        if r.promotions.get(k + 1).is_some_and(|q| q.step == p.step) {
            continue;
        }
        over_time.push(serde_json::json!({
            "time_s": p.time_s, "step": p.step,
            "elastic": r.auto_blocks - (k + 1), "fracturable": k + 1,
        }));
    }
    serde_json::json!({
        "blocks": r.auto_blocks,
        "promoted": r.promotions.len(),
        "promotions": r.promotions,
        "over_time": over_time,
        "dt_unpromoted_per_phase_s": r.unpromoted_dt,
        "step_change": r.step_change,
    })
}

/// The summary as JSON.
pub fn summary(r: &RunResult) -> serde_json::Value {
    let peaks: serde_json::Map<String, serde_json::Value> = r
        .measures
        .iter()
        .map(|m| (m.clone(), serde_json::json!(r.peak(m).unwrap_or(0.0))))
        .collect();
    let last = r.samples.last().map(|s| s.energy).unwrap_or_default();
    serde_json::json!({
        "nodes": r.counts.0,
        "triangles": r.counts.1,
        "crack_elements": r.counts.2,
        "crack_elements_in_units": r.joint_counts.0,
        "mortar_joints": r.joint_counts.1,
        "interface_elements": r.joint_counts.1,
        "broken_crack_elements": r.broken,
        "inserted_crack_elements": r.inserted,
        "auto_fidelity": auto_fidelity(r),
        "contact_pairs": r.contact_pairs,
        "contact_detections": r.detections,
        "steps": r.steps,
        "dt_s": r.limit.dt,
        "dt_per_phase_s": r.phase_dt,
        "dt_crit_s": r.limit.dt_crit,
        "dt_over_dt_crit": r.limit.dt / r.limit.dt_crit,
        "dt_limited_by": r.limit.limited_by,
        "time_step": r.limit,
        "wall_time_s": r.wall_time,
        "peaks": peaks,
        "energy": last,
        "energy_balance_error": r.energy_error(),
        "end_state": r.end.label(),
        "warnings": r.warnings,
        "phase_stops": r.phase_stops.iter().map(|(p, by, t)| serde_json::json!({ "phase": p, "by": by, "time_s": t })).collect::<Vec<_>>(),
        "end_reason": match &r.end { crate::sim::EndState::Unstable(m) => m.clone(), _ => String::new() },
    })
}
