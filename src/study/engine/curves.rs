//! Reductions of the cases' curves and summaries beyond their peaks: the smoothed value
//! at a displacement, the ringing and the inertia of a phase, any value of summary.json,
//! and the Pareto front of cost against error.
use super::reduce::{err, floats, to_array, RResult, Results};
use crate::script::named;
use crate::sim::peak::{moving_magnitude, moving_magnitude_at};
use crate::study::{smoothed_peak_of, SMOOTH_MM};
use rhai::{Array, Dynamic, Engine};

/// Ringing of `|f|` over the rows of one phase: the RMS of its departure from the
/// ±`half_window` moving average `m`, over the largest `m` of the phase (%),
/// `100 · √(mean (|f| − m)²) / max m`; NaN for a phase without rows or force.
pub fn ringing(f: &[f64], x: &[f64], phases: &[f64], phase: f64, half_window: f64) -> f64 {
    let m = moving_magnitude(f, x, half_window);
    let rows: Vec<usize> = (0..m.len())
        .filter(|&k| phases.get(k) == Some(&phase))
        .collect();
    let top = rows.iter().map(|&k| m[k]).fold(0.0, f64::max);
    if rows.is_empty() || top <= 0.0 {
        return f64::NAN;
    }
    let ms = rows
        .iter()
        .map(|&k| (f[k].abs() - m[k]).powi(2))
        .sum::<f64>()
        / rows.len() as f64;
    100.0 * ms.sqrt() / top
}

/// Which points lie on the Pareto front of `(cost, error)`, both to be small: a point is
/// on it when no other point is at most as costly and as wrong and better in one of the
/// two. NaN points are never on it.
pub fn pareto_front(cost: &[f64], error: &[f64]) -> Vec<bool> {
    let n = cost.len().min(error.len());
    (0..n)
        .map(|i| {
            let (c, e) = (cost[i], error[i]);
            let dominated = (0..n)
                .any(|j| j != i && cost[j] <= c && error[j] <= e && (cost[j] < c || error[j] < e));
            !c.is_nan() && !e.is_nan() && !dominated
        })
        .collect()
}

fn in_mm(d: &[f64]) -> Vec<f64> {
    d.iter().map(|v| v * 1e3).collect()
}

/// A value of summary.json by its dotted path (`"time_step.selective_mass_chosen"`) as
/// Rhai: a number as a float, a string, a bool, a list, or `()` where there is none.
fn summary_value(summary: &serde_json::Value, path: &str) -> Dynamic {
    let mut v = summary;
    for key in path.split('.') {
        match v.get(key) {
            Some(next) => v = next,
            None => return Dynamic::UNIT,
        }
    }
    json_to_rhai(v)
}

fn json_to_rhai(v: &serde_json::Value) -> Dynamic {
    use serde_json::Value as J;
    match v {
        J::Number(n) => n.as_f64().map_or(Dynamic::UNIT, Dynamic::from_float),
        J::String(s) => s.clone().into(),
        J::Bool(b) => (*b).into(),
        J::Array(a) => a.iter().map(json_to_rhai).collect::<Array>().into(),
        J::Object(_) | J::Null => Dynamic::UNIT,
    }
}

pub fn register(engine: &mut Engine) {
    named(
        engine,
        "summary",
        &["r: Results", "key: string", "array"],
        |r: &mut Results, key: &str| -> RResult<Array> {
            let known = r.cases.iter().any(|c| {
                c.outcome
                    .as_ref()
                    .is_some_and(|o| !summary_value(&o.summary, key).is_unit())
            });
            if !known && r.cases.iter().any(|c| c.outcome.is_some()) {
                return err(format!(
                    "no run's summary.json has `{key}` (keys such as dt_s, dt_over_dt_crit, dt_limited_by, energy_balance_error, warnings, broken_crack_elements; a dotted path reaches inside)"
                ));
            }
            Ok(r.cases
                .iter()
                .map(|c| {
                    c.outcome
                        .as_ref()
                        .map_or(Dynamic::UNIT, |o| summary_value(&o.summary, key))
                })
                .collect())
        },
    );
    named(
        engine,
        "kinetic_ratio",
        &["r: Results", "phase: int", "array"],
        |r: &mut Results, phase: i64| -> Array {
            to_array(r.cases.iter().map(|c| {
                c.outcome
                    .as_ref()
                    .map_or(f64::NAN, |o| o.kinetic_ratio(phase as f64))
            }))
        },
    );
    named(
        engine,
        "value_at",
        &[
            "r: Results",
            "force: string",
            "displacement_m: string",
            "at_m: number",
            "array",
        ],
        |r: &mut Results, force: &str, disp: &str, at: Dynamic| -> RResult<Array> {
            let at = floats(&vec![at], "value_at: the displacement")?[0];
            let (f, d) = (r.columns(force)?, r.columns(disp)?);
            Ok(to_array(f.iter().zip(&d).map(|(f, d)| {
                moving_magnitude_at(f, &in_mm(d), SMOOTH_MM, at * 1e3).unwrap_or(f64::NAN)
            })))
        },
    );
    for (name, position) in [("smoothed_peak", false), ("smoothed_peak_at", true)] {
        let sig = [
            "r: Results",
            "force: string",
            "displacement_m: string",
            "array",
        ];
        named(
            engine,
            name,
            &sig,
            move |r: &mut Results, force: &str, disp: &str| -> RResult<Array> {
                let (f, d) = (r.columns(force)?, r.columns(disp)?);
                Ok(to_array(f.iter().zip(&d).map(|(f, d)| {
                    // where it is (m), or its value
                    smoothed_peak_of(f, d).map_or(f64::NAN, |(at, m)| if position { at } else { m })
                })))
            },
        );
    }
    named(
        engine,
        "value_near",
        &[
            "r: Results",
            "column: string",
            "key: string",
            "at: number",
            "array",
        ],
        |r: &mut Results, col: &str, key: &str, at: Dynamic| -> RResult<Array> {
            let at = floats(&vec![at], "value_near: the key's value")?[0];
            let (v, x) = (r.columns(col)?, r.columns(key)?);
            Ok(to_array(v.iter().zip(&x).map(|(v, x)| {
                let row = (0..x.len().min(v.len()))
                    .min_by(|&a, &b| (x[a] - at).abs().total_cmp(&(x[b] - at).abs()));
                row.map_or(f64::NAN, |k| v[k])
            })))
        },
    );
    named(
        engine,
        "ringing",
        &[
            "r: Results",
            "force: string",
            "displacement_m: string",
            "phase: int",
            "array",
        ],
        |r: &mut Results, force: &str, disp: &str, phase: i64| -> RResult<Array> {
            let (f, d, p) = (r.columns(force)?, r.columns(disp)?, r.columns("phase")?);
            Ok(to_array((0..f.len()).map(|k| {
                ringing(&f[k], &in_mm(&d[k]), &p[k], phase as f64, SMOOTH_MM)
            })))
        },
    );
    named(
        engine,
        "pareto",
        &["cost: array", "error: array", "array"],
        |c: Array, e: Array| -> RResult<Array> {
            let (c, e) = (floats(&c, "pareto cost")?, floats(&e, "pareto error")?);
            if c.len() != e.len() {
                return err(format!("pareto: {} costs but {} errors", c.len(), e.len()));
            }
            Ok(pareto_front(&c, &e)
                .into_iter()
                .map(Dynamic::from)
                .collect())
        },
    );
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A steady force of 10 with a ±1 square wave on it: the ringing is the wave's RMS
    /// over the plateau, 10 %; a phase without rows has none.
    #[test]
    fn ringing_of_a_square_wave() {
        let x: Vec<f64> = (0..2001).map(|k| k as f64 * 0.001).collect();
        let f: Vec<f64> = (0..2001)
            .map(|k| 10.0 + if k % 2 == 0 { 1.0 } else { -1.0 })
            .collect();
        let phases = vec![1.0; 2001];
        let r = ringing(&f, &x, &phases, 1.0, 0.125);
        assert!((r - 10.0).abs() < 0.1, "{r}");
        assert!(ringing(&f, &x, &phases, 2.0, 0.125).is_nan());
    }

    #[test]
    fn the_pareto_front_keeps_the_undominated() {
        let cost = [1.0, 2.0, 3.0, 2.0, 4.0, f64::NAN];
        let error = [5.0, 2.0, 1.0, 3.0, 1.0, 0.0];
        assert_eq!(
            pareto_front(&cost, &error),
            [true, true, true, false, false, false]
        );
    }
}
