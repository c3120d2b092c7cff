//! Where the work goes at a wall's peak: the crack elements by kind, crushing, friction.
use super::cases::{peak, Outcome};
use std::fmt::Write as _;

/// `(label, J)` of every mechanism at the row nearest to the smoothed peak of `o` (the
/// crack elements first, the units' crushing at index 5), the
/// interior bed joints being every bed joint less those on the base and under the beam;
/// `None` when the run did not measure the joint works.
pub fn at_peak(o: &Outcome) -> Option<Vec<(&'static str, f64)>> {
    let k = o.row_near(peak(o).1)?;
    let v = |name: &str| o.column(name).map(|c| c[k]);
    let (bottom, top, bed) = (
        v("bottom_bed_work_J")?,
        v("top_bed_work_J")?,
        v("bed_joint_work_J")?,
    );
    Some(vec![
        ("bottom bed joint (on the base)", bottom),
        ("top bed joint (under the beam)", top),
        ("interior bed joints", bed - bottom - top),
        ("head joints", v("head_joint_work_J")?),
        ("crack elements inside units", v("unit_crack_work_J")?),
        ("crushing of the units", v("crushing_J")?),
        ("contacts between broken faces", v("contact_work_J")?),
        ("elastic energy of the triangles", v("strain_J")?),
        ("kinetic energy", v("kinetic_J")?),
        (
            "damping (mass and viscous)",
            v("mass_damping_J")? + v("viscous_J")?,
        ),
    ])
}

/// One wall of the table: its name, its works at the peak (J) and the work put in (J).
type WallWorks<'a> = (&'a str, Vec<(&'static str, f64)>, f64);

/// A markdown table of [`at_peak`] for several walls side by side, with each share of the
/// work put in (support and external work at that row).
pub fn table(walls: &[(&str, &Outcome)]) -> String {
    let rows: Vec<WallWorks> = walls
        .iter()
        .filter_map(|(name, o)| {
            let k = o.row_near(peak(o).1)?;
            let input = o.column("support_work_J")?[k] + o.column("external_work_J")?[k];
            Some((*name, at_peak(o)?, input))
        })
        .collect();
    let mut md = String::new();
    if rows.is_empty() {
        return md;
    }
    let _ = write!(md, "| at the peak |");
    for (name, _, _) in &rows {
        let _ = write!(md, " {name} (J) | share |");
    }
    let _ = write!(md, "\n|---|");
    for _ in &rows {
        let _ = write!(md, "---|---|");
    }
    for (i, (label, _)) in rows[0].1.iter().enumerate() {
        let _ = write!(md, "\n| {label} |");
        for (_, parts, input) in &rows {
            let j = parts[i].1;
            let _ = write!(md, " {j:.1} | {:.0} % |", 100.0 * j / input);
        }
    }
    let _ = write!(md, "\n| work put in (supports and loads) |");
    for (_, _, input) in &rows {
        let _ = write!(md, " {input:.1} | 100 % |");
    }
    md.push('\n');
    md
}

/// One sentence on how much of the work the units (cracking and crushing) and the interior
/// bed joints take in J4D and in J7D by the peak.
pub fn units_share(j4d: &Outcome, j7d: &Outcome) -> String {
    let share = |o: &Outcome| -> Option<(f64, f64, f64)> {
        let k = o.row_near(peak(o).1)?;
        let input = o.column("support_work_J")?[k] + o.column("external_work_J")?[k];
        let m = at_peak(o)?;
        let pct = |i: usize| 100.0 * m[i].1 / input;
        Some((pct(4), pct(5), pct(2)))
    };
    match (share(j4d), share(j7d)) {
        (Some((c4, p4, b4)), Some((c7, p7, b7))) => format!(
            "By the peak the units take {:.0} % of the work put into J4D (cracking {c4:.0} %, crushing {p4:.0} %) and {:.0} % in J7D (cracking {c7:.0} %, crushing {p7:.0} %), and the interior bed joints {b4:.0} % and {b7:.0} %.\n",
            c4 + p4,
            c7 + p7
        ),
        _ => String::new(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn mechanisms_are_read_at_the_peak_row() {
        let header = [
            "phase",
            "displacement_m",
            "force_N",
            "bottom_bed_work_J",
            "top_bed_work_J",
            "bed_joint_work_J",
            "head_joint_work_J",
            "unit_crack_work_J",
            "crushing_J",
            "contact_work_J",
            "strain_J",
            "kinetic_J",
            "mass_damping_J",
            "viscous_J",
            "support_work_J",
            "external_work_J",
        ];
        // force peaks at row 2 (2 mm); each work column is row index × its column number
        let rows = (0..5)
            .map(|k| {
                let f = [0.0, 50e3, 100e3, 60e3, 20e3][k];
                let mut r = vec![1.0, k as f64 * 1e-3, f];
                r.extend((3..header.len()).map(|c| (k * c) as f64));
                r
            })
            .collect();
        let o = Outcome {
            header: header.map(String::from).to_vec(),
            rows,
            steps: 0,
            wall_time: 0.0,
            end: "completed".into(),
            dt_ratio: 0.5,
            dt_crit: 1e-6,
            dt_limited_by: String::new(),
            warnings: vec![],
            broken: 0,
            beta_chosen: None,
            summary: serde_json::Value::Null,
        };
        let m = at_peak(&o).unwrap();
        // row 2: bottom 6, top 8, bed 10 → interior −4 (a synthetic table), head 12
        assert_eq!(m[0].1, 6.0);
        assert_eq!(m[2].1, 10.0 - 6.0 - 8.0);
        assert_eq!(m[3].1, 12.0);
        let t = table(&[("A", &o)]);
        // work put in at row 2: support 28 + external 30; damping 24 + 26
        assert!(t.contains("| 58.0 | 100 % |"), "{t}");
        assert_eq!(m.last().unwrap().1, 50.0);
        assert!(t.lines().count() == 2 + m.len() + 1, "{t}");
    }
}
