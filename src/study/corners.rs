//! The units' compressive stress at a wall's compressed corners, read from its recording.
use crate::record::{compressive_principal, RecordedFrame, Recording, Topology};
use std::fmt::Write as _;

/// Side (m) of the square at each corner of the wall whose unit triangles count as that
/// corner: two courses of the TU Eindhoven walls (62.5 mm each).
pub const CORNER_SIDE: f64 = 0.125;

/// Compressive state of a wall's units in one frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CornerStress {
    /// Largest principal compression (Pa, positive) in the bottom right corner: the toe
    /// of a wall pushed towards +x.
    pub toe: f64,
    /// The same in the top left corner, under the beam.
    pub top: f64,
    /// The largest anywhere in the units.
    pub anywhere: f64,
    /// Unit triangles on the crushing surface (κ > 0) and all unit triangles.
    pub crushing: usize,
    pub units: usize,
}

/// [`CornerStress`] of frame `f`, over the triangles of bodies tagged `unit`; corners of
/// the units' bounding box in the reference configuration. `None` when the frame holds no
/// stresses or the model has no units.
pub fn corner_stress(t: &Topology, f: &RecordedFrame) -> Option<CornerStress> {
    let is_unit = |k: usize| {
        t.bodies
            .get(t.tri_body[k] as usize)
            .is_some_and(|b| b.tag == "unit")
    };
    let units: Vec<usize> = (0..t.triangles.len()).filter(|&k| is_unit(k)).collect();
    if units.is_empty() || f.stress_pa.len() < 3 * t.triangles.len() {
        return None;
    }
    let centroid = |k: usize| {
        let n = t.triangles[k].map(|i| t.nodes[i as usize]);
        [
            (n[0][0] + n[1][0] + n[2][0]) / 3.0,
            (n[0][1] + n[1][1] + n[2][1]) / 3.0,
        ]
    };
    let nodes: Vec<[f64; 2]> = units
        .iter()
        .flat_map(|&k| t.triangles[k].map(|i| t.nodes[i as usize]))
        .collect();
    let [x0, y0, x1, y1] = crate::geometry::bounds(&nodes);
    let compression = |k: usize| {
        let s = &f.stress_pa[3 * k..3 * k + 3];
        compressive_principal([s[0] as f64, s[1] as f64, s[2] as f64])
    };
    let largest = |keep: &dyn Fn([f64; 2]) -> bool| {
        units
            .iter()
            .filter(|&&k| keep(centroid(k)))
            .map(|&k| compression(k))
            .fold(0.0, f64::max)
    };
    Some(CornerStress {
        toe: largest(&|c| c[0] > x1 - CORNER_SIDE && c[1] < y0 + CORNER_SIDE),
        top: largest(&|c| c[0] < x0 + CORNER_SIDE && c[1] > y1 - CORNER_SIDE),
        anywhere: largest(&|_| true),
        crushing: units
            .iter()
            .filter(|&&k| f.compression_strain.get(k).is_some_and(|&kp| kp > 0.0))
            .count(),
        units: units.len(),
    })
}

/// The frame of `rec` nearest to top displacement `mm`, and the curve row nearest to that
/// frame's step.
pub(super) fn frame_near(rec: &Recording, mm: f64) -> Option<(usize, &[f64])> {
    let col = |name: &str| rec.columns.iter().position(|c| c == name);
    let (d, s) = (col("displacement_m")?, col("step")?);
    let row_at = |key: &dyn Fn(&[f64]) -> f64| {
        rec.rows
            .iter()
            .min_by(|a, b| key(a).abs().total_cmp(&key(b).abs()))
    };
    let step = row_at(&|r| r[d] * 1e3 - mm)?[s];
    let k = (0..rec.frames.len()).min_by(|&a, &b| {
        (rec.frames[a].step as f64 - step)
            .abs()
            .total_cmp(&(rec.frames[b].step as f64 - step).abs())
    })?;
    Some((k, row_at(&|r| r[s] - rec.frames[k].step as f64)?))
}

/// [`corner_stress`] at the frame of `rec` nearest to top displacement `mm`.
pub fn corner_stress_at(rec: &Recording, mm: f64) -> Option<CornerStress> {
    let (k, _) = frame_near(rec, mm)?;
    corner_stress(&rec.topology, &rec.frames[k])
}

/// Markdown rows `| wall | δ | force | added vertical force | σ_II at the toe | at the top
/// corner | anywhere | crushing |` of `rec` at each displacement of `at` (`(what, mm)`),
/// stresses also as fractions of `fc` (Pa).
pub fn rows(wall: &str, rec: &Recording, at: &[(&str, f64)], fc: f64) -> String {
    let col = |name: &str| rec.columns.iter().position(|c| c == name);
    let mut md = String::new();
    for (what, mm) in at {
        let (Some((k, row)), Some(d), Some(fx), Some(fy)) = (
            frame_near(rec, *mm),
            col("displacement_m"),
            col("force_N"),
            col("vertical_N"),
        ) else {
            continue;
        };
        let Some(c) = corner_stress(&rec.topology, &rec.frames[k]) else {
            continue;
        };
        let mpa = |v: f64| format!("{:.1} ({:.2} fc)", v / 1e6, v / fc);
        let at = match what {
            &"" => format!("{:.2}", row[d] * 1e3),
            w => format!("{w}, {:.2}", row[d] * 1e3),
        };
        let _ = writeln!(
            md,
            "| {wall} | {at} | {:.1} | {:.0} | {} | {} | {} | {} of {} |",
            row[fx] / 1e3,
            -row[fy] / 1e3,
            mpa(c.toe),
            mpa(c.top),
            mpa(c.anywhere),
            c.crushing,
            c.units
        );
    }
    md
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::record::BodyInfo;

    /// Four unit triangles, one at each corner of a 1 m square, and one beam triangle.
    fn square() -> Topology {
        let mut t = Topology::default();
        let corners = [
            (0.0, 0.0),
            (0.95, 0.0),
            (0.0, 0.95),
            (0.95, 0.95),
            (0.4, 1.2),
        ];
        for (body, (x, y)) in corners.into_iter().enumerate() {
            let n = t.nodes.len() as u32;
            t.nodes.extend([[x, y], [x + 0.05, y], [x, y + 0.05]]);
            t.triangles.push([n, n + 1, n + 2]);
            t.tri_body.push(body as u32);
        }
        t.bodies = (0..5)
            .map(|b| BodyInfo {
                name: format!("b{b}"),
                tag: if b < 4 { "unit" } else { "beam" }.into(),
            })
            .collect();
        t
    }

    #[test]
    fn the_corners_take_the_compression_of_their_own_triangles_only() {
        let t = square();
        // σy of each triangle: bottom left, bottom right, top left, top right, beam
        let sy = [-1e6, -7e6, -5e6, -2e6, -50e6];
        let f = RecordedFrame {
            stress_pa: sy.iter().flat_map(|&s| [0.0, s as f32, 0.0]).collect(),
            compression_strain: vec![0.0, 1e-3, 0.0, 0.0, 1.0],
            ..Default::default()
        };
        let c = corner_stress(&t, &f).unwrap();
        assert!((c.toe - 7e6).abs() < 1.0, "{c:?}");
        assert!((c.top - 5e6).abs() < 1.0, "{c:?}");
        // the beam's 50 MPa is not a unit's
        assert!((c.anywhere - 7e6).abs() < 1.0, "{c:?}");
        assert_eq!((c.crushing, c.units), (1, 4));
    }

    #[test]
    fn a_frame_without_stresses_gives_nothing() {
        let t = square();
        assert_eq!(corner_stress(&t, &RecordedFrame::default()), None);
    }
}
