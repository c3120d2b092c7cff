//! What a case's run left in its folder (curve.csv and summary.json), and the measures
//! of its curve: the smoothed peak and the inertia ratio.
use crate::{FdemError, Result};
use std::path::Path;

/// An I/O error on `p` as fdem's error.
pub fn io(p: &Path) -> impl Fn(std::io::Error) -> FdemError + '_ {
    move |source| FdemError::Io {
        path: p.display().to_string(),
        source,
    }
}

/// What a run left in its folder: curve.csv columns and summary.json.
#[derive(Clone, Debug)]
pub struct Outcome {
    pub header: Vec<String>,
    pub rows: Vec<Vec<f64>>,
    pub steps: u64,
    pub wall_time: f64,
    pub end: String,
    /// The run's warnings (summary.json).
    pub warnings: Vec<String>,
    /// The whole summary.json.
    pub summary: serde_json::Value,
}

impl Outcome {
    pub fn load(dir: &Path) -> Result<Self> {
        let table = crate::output::table::read_numbers(&dir.join("curve.csv"))?;
        let (header, rows) = (table.header, table.rows);
        let sp = dir.join("summary.json");
        let summary: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(&sp).map_err(io(&sp))?)
                .map_err(|e| FdemError::Invalid(format!("{}: {e}", sp.display())))?;
        Ok(Self {
            header,
            rows,
            steps: summary["steps"].as_u64().unwrap_or(0),
            wall_time: summary["wall_time_s"].as_f64().unwrap_or(0.0),
            end: summary["end_state"].as_str().unwrap_or("").to_string(),
            warnings: summary["warnings"]
                .as_array()
                .map(|a| {
                    a.iter()
                        .filter_map(|w| w.as_str().map(str::to_string))
                        .collect()
                })
                .unwrap_or_default(),
            summary,
        })
    }

    /// Median over the rows of phase `phase` of kinetic / (strain + joint work), the
    /// quantity of the run's inertia check.
    pub fn kinetic_ratio(&self, phase: f64) -> f64 {
        let (Some(ph), Some(k), Some(s), Some(j)) = (
            self.column("phase"),
            self.column("kinetic_J"),
            self.column("strain_J"),
            self.column("joint_work_J"),
        ) else {
            return f64::NAN;
        };
        let mut r: Vec<f64> = (0..ph.len())
            .filter(|&i| ph[i] == phase)
            .map(|i| k[i] / (s[i] + j[i].max(0.0)).max(1e-30))
            .collect();
        r.sort_by(f64::total_cmp);
        r.get(r.len() / 2).copied().unwrap_or(f64::NAN)
    }

    pub fn column(&self, name: &str) -> Option<Vec<f64>> {
        let i = self.header.iter().position(|c| c == name)?;
        Some(self.rows.iter().map(|r| r[i]).collect())
    }
}

/// Half-width of the moving window over which the peak is taken (mm): dynamic spikes at
/// crack events and during sliding are averaged out of the reported peak.
pub const SMOOTH_MM: f64 = 0.125;

/// The smoothed peak of a force `f` over a displacement `d` (m): where it is (m) and
/// the force averaged over ±SMOOTH_MM of displacement there.
pub fn smoothed_peak_of(f: &[f64], d: &[f64]) -> Option<(f64, f64)> {
    let d_mm: Vec<f64> = d.iter().map(|v| v * 1e3).collect();
    crate::output::peak::smoothed_peak(f, &d_mm, SMOOTH_MM).map(|(k, m)| (d[k], m))
}

/// Peak of the force (kN) averaged over ±SMOOTH_MM of displacement, and where it is (mm).
pub fn peak(r: &Outcome) -> (f64, f64) {
    let (f, d) = (
        r.column("force_N").unwrap_or_default(),
        r.column("displacement_m").unwrap_or_default(),
    );
    smoothed_peak_of(&f, &d).map_or((0.0, 0.0), |(at, m)| (m / 1e3, at * 1e3))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn force_and_displacement(r: &Outcome) -> (Vec<f64>, Vec<f64>) {
        (
            r.column("force_N").unwrap_or_default(),
            r.column("displacement_m").unwrap_or_default(),
        )
    }

    /// The ringing of the force in phase `phase` (%), as `r.ringing` reduces it.
    fn ringing(r: &Outcome, phase: f64) -> f64 {
        let (f, d) = force_and_displacement(r);
        let d_mm: Vec<f64> = d.iter().map(|v| v * 1e3).collect();
        let ph = r.column("phase").unwrap_or_default();
        crate::study::engine::ringing(&f, &d_mm, &ph, phase, SMOOTH_MM)
    }

    /// Largest single value of the force (kN) and where it is (mm), spikes included.
    fn raw_peak(r: &Outcome) -> (f64, f64) {
        let (f, d) = force_and_displacement(r);
        crate::output::peak::largest(&f).map_or((0.0, 0.0), |k| {
            (f[k].abs() / 1e3, d.get(k).map_or(0.0, |v| v * 1e3))
        })
    }

    /// An outcome of rows `(phase, displacement m, force N)`.
    fn outcome(rows: impl Iterator<Item = [f64; 3]>) -> Outcome {
        Outcome {
            header: ["phase", "displacement_m", "force_N"]
                .map(String::from)
                .to_vec(),
            rows: rows.map(|r| r.to_vec()).collect(),
            steps: 0,
            wall_time: 0.0,
            end: "completed".into(),
            warnings: vec![],
            summary: serde_json::Value::Null,
        }
    }

    /// A triangle up to 100 kN at 2 mm and down to 0 at 4 mm, rows every 0.01 mm, with a
    /// 100 kN spike on one row at 3 mm.
    fn spiked_triangle() -> Outcome {
        triangle(100e3)
    }

    fn triangle(spike: f64) -> Outcome {
        outcome((0..=400).map(|k| {
            let d_mm = k as f64 * 0.01;
            let f = 100e3 * (1.0 - (d_mm - 2.0).abs() / 2.0) + if k == 300 { spike } else { 0.0 };
            [1.0, d_mm * 1e-3, f]
        }))
    }

    /// The smoothed peak averages ±0.125 mm (25 rows here): at the apex the mean of the
    /// triangle is 100 kN less 50 kN/mm × the rows' mean distance, 2 × 0.78 / 25 mm; the
    /// spike adds only 100/25 kN to its rows' mean of 50 kN.
    #[test]
    fn smoothed_peak_passes_over_a_spike() {
        let o = spiked_triangle();
        let (p, at) = peak(&o);
        let expected = 100.0 - 50.0 * (2.0 * 0.78 / 25.0);
        assert!((p - expected).abs() < 1e-9, "{p} kN, expected {expected}");
        assert!((at - 2.0).abs() < 1e-9, "at {at} mm");
        let (raw, raw_at) = raw_peak(&o);
        assert!((raw - 150.0).abs() < 1e-9 && (raw_at - 3.0).abs() < 1e-9);
    }

    /// A plateau of 100 kN alternating ±5 kN from row to row departs from its moving
    /// average by about 5 kN everywhere: ringing ≈ 5 % (the odd windows keep ±0.2 kN).
    #[test]
    fn ringing_of_an_alternating_plateau() {
        let o = outcome((0..=400).map(|k| {
            let f = 100e3 + if k % 2 == 0 { 5e3 } else { -5e3 };
            [1.0, k as f64 * 1e-5, f]
        }));
        let r = ringing(&o, 1.0);
        assert!((r - 5.0).abs() < 0.25, "ringing {r} %");
        // a smooth triangle rings only where the window rounds its apex and ends (0.588 %);
        // one spike of 100 kN over 401 rows adds about 96 kN / √401 = 4.8 kN (5.085 % in
        // all). Both values from an independent direct evaluation of the definition.
        let smooth = ringing(&triangle(0.0), 1.0);
        assert!((smooth - 0.5885).abs() < 0.001, "{smooth} %");
        let spiked = ringing(&spiked_triangle(), 1.0);
        assert!((spiked - 5.0846).abs() < 0.001, "{spiked} %");
        assert!(ringing(&o, 2.0).is_nan());
    }

    /// The inertia ratio is the median over the phase's rows of kinetic / (strain + joint⁺).
    #[test]
    fn kinetic_ratio_is_the_phase_median() {
        let o = Outcome {
            header: ["phase", "kinetic_J", "strain_J", "joint_work_J"]
                .map(String::from)
                .to_vec(),
            rows: vec![
                vec![0.0, 9.0, 1.0, 0.0],
                vec![1.0, 1.0, 9.0, 1.0],
                vec![1.0, 3.0, 10.0, -5.0],
                vec![1.0, 2.0, 10.0, 0.0],
            ],
            ..spiked_triangle()
        };
        assert!((o.kinetic_ratio(1.0) - 0.2).abs() < 1e-12);
        assert!(o.kinetic_ratio(3.0).is_nan());
    }
}
