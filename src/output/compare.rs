//! Comparison charts for the validation page: curves over shaded reference bands.
use super::plot::{png, Drawn};
use crate::error::Result;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use std::path::Path;

/// A curve `(label, points)` in the chart's units.
pub type Curve = (String, Vec<(f64, f64)>);

/// A horizontal reference band `(label, low, high)`.
pub type Band = (String, f64, f64);

const COLOURS: [RGBColor; 8] = [
    RGBColor(200, 30, 40),
    RGBColor(30, 90, 200),
    RGBColor(20, 150, 60),
    RGBColor(160, 60, 190),
    RGBColor(230, 130, 0),
    RGBColor(90, 90, 90),
    RGBColor(0, 160, 170),
    RGBColor(140, 90, 40),
];

/// The legend box of a chart on linear axes.
fn legend<'a, 'b: 'a>(
    chart: &mut ChartContext<
        'a,
        BitMapBackend<'b>,
        Cartesian2d<plotters::coord::types::RangedCoordf64, plotters::coord::types::RangedCoordf64>,
    >,
    at: SeriesLabelPosition,
) -> Drawn {
    chart
        .configure_series_labels()
        .position(at)
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .label_font(("sans-serif", 14))
        .draw()?;
    Ok(())
}

/// Draws `curves` (the first one thick) over shaded `bands`, with a legend.
pub fn comparison_png(
    path: &Path,
    title: &str,
    axes: (&str, &str),
    curves: &[Curve],
    bands: &[Band],
) -> Result<()> {
    png(path, (1000, 620), |root| {
        let x1 = curves
            .iter()
            .flat_map(|c| c.1.iter().map(|p| p.0))
            .fold(1e-9, f64::max);
        let y1 = curves
            .iter()
            .flat_map(|c| c.1.iter().map(|p| p.1))
            .chain(bands.iter().map(|b| b.2))
            .fold(1e-9, f64::max);
        let y0 = curves
            .iter()
            .flat_map(|c| c.1.iter().map(|p| p.1))
            .fold(0.0, f64::min);
        let mut chart = ChartBuilder::on(root)
            .caption(title, ("sans-serif", 22))
            .margin(14)
            .x_label_area_size(44)
            .y_label_area_size(64)
            .build_cartesian_2d(0.0..x1, y0..(1.08 * y1))?;
        chart
            .configure_mesh()
            .x_desc(axes.0)
            .y_desc(axes.1)
            .label_style(("sans-serif", 15))
            .draw()?;
        for (i, (label, lo, hi)) in bands.iter().enumerate() {
            let c = COLOURS[(i + 3) % COLOURS.len()];
            chart
                .draw_series([Rectangle::new(
                    [(0.0, *lo), (x1, *hi)],
                    c.mix(0.18).filled(),
                )])?
                .label(label.as_str())
                .legend(move |(x, y)| {
                    Rectangle::new([(x, y - 6), (x + 18, y + 6)], c.mix(0.3).filled())
                });
        }
        for (i, (label, pts)) in curves.iter().enumerate() {
            let c = COLOURS[i % COLOURS.len()];
            let w = if i == 0 { 3 } else { 1 };
            chart
                .draw_series(LineSeries::new(pts.iter().copied(), c.stroke_width(w)))?
                .label(label.as_str())
                .legend(move |(x, y)| PathElement::new([(x, y), (x + 18, y)], c.stroke_width(3)));
        }
        legend(&mut chart, SeriesLabelPosition::UpperRight)?;
        Ok(())
    })
}

/// A point of the speed–accuracy chart: `(label, wall time s, error %)`.
pub type Trial = (String, f64, f64);

/// The trials that no other is both at least as fast and at least as close to (errors
/// below `floor` count as `floor`, and at least one of the two strictly better), by time.
pub fn pareto_front<'a>(trials: &[&'a Trial], floor: f64) -> Vec<&'a Trial> {
    let y = |e: f64| e.abs().max(floor);
    let mut front: Vec<&Trial> = trials
        .iter()
        .copied()
        .filter(|a| {
            !trials
                .iter()
                .any(|b| b.1 <= a.1 && y(b.2) <= y(a.2) && (b.1 < a.1 || y(b.2) < y(a.2)))
        })
        .collect();
    front.sort_by(|a, b| a.1.total_cmp(&b.1));
    front
}

/// Error against wall time on log axes; the Pareto front (no other run is both faster
/// and more accurate) joined by a line and its points labelled. `quantity` names what
/// the error is of ("peak", "force at 2 mm").
pub fn pareto_png(path: &Path, title: &str, quantity: &str, trials: &[Trial]) -> Result<()> {
    let pts: Vec<&Trial> = trials
        .iter()
        .filter(|t| t.1 > 0.0 && t.2.is_finite())
        .collect();
    let floor = 0.1;
    let y = |e: f64| e.abs().max(floor);
    let front = pareto_front(&pts, floor);
    png(path, (1000, 650), |root| {
        let (t0, t1) = pts.iter().fold((f64::INFINITY, 0.0_f64), |a, t| {
            (a.0.min(t.1), a.1.max(t.1))
        });
        let e1 = pts.iter().fold(1.0_f64, |a, t| a.max(y(t.2)));
        let mut chart = ChartBuilder::on(root)
            .caption(title, ("sans-serif", 22))
            .margin(14)
            .x_label_area_size(44)
            .y_label_area_size(64)
            .build_cartesian_2d(
                // from a power of ten, so that the axis is labelled below its first point
                (decade_below(t0)..1.4 * t1).log_scale(),
                (0.7 * floor..2.0 * e1).log_scale(),
            )?;
        chart
            .configure_mesh()
            .x_desc("wall time (s, 2 threads)")
            .x_label_formatter(&one_two_five)
            .y_desc(format!(
                "|error of the {quantity}| against the reference run (%)"
            ))
            .label_style(("sans-serif", 15))
            .draw()?;
        chart.draw_series(
            pts.iter()
                .map(|t| Circle::new((t.1, y(t.2)), 5, COLOURS[1].filled())),
        )?;
        chart.draw_series(LineSeries::new(
            front.iter().map(|t| (t.1, y(t.2))),
            COLOURS[0].stroke_width(2),
        ))?;
        for t in &pts {
            let on = front.iter().any(|f| f.0 == t.0);
            let style = ("sans-serif", 13)
                .into_font()
                .color(if on { &COLOURS[0] } else { &BLACK });
            // labels of the slowest runs go to the left of their point, inside the chart
            let (x, style) = if t.1 > t1 / 3.0 {
                (t.1 / 1.03, style.pos(Pos::new(HPos::Right, VPos::Top)))
            } else {
                (t.1 * 1.03, style)
            };
            chart.draw_series([Text::new(t.0.clone(), (x, y(t.2) * 1.08), style)])?;
        }
        Ok(())
    })
}

/// Labelled points `(label, x, y, filled)`; hollow markers for the runs that failed.
pub type Marker = (String, f64, f64, bool);

/// A scatter chart of labelled markers on linear axes, with an optional horizontal
/// threshold line `(label, y)`.
pub fn markers_png(
    path: &Path,
    title: &str,
    axes: (&str, &str),
    markers: &[Marker],
    threshold: Option<(&str, f64)>,
) -> Result<()> {
    png(path, (1000, 560), |root| {
        let (mut x0, mut x1, mut y0, mut y1) = (f64::INFINITY, f64::NEG_INFINITY, 0.0_f64, 0.0_f64);
        for m in markers {
            x0 = x0.min(m.1);
            x1 = x1.max(m.1);
            y0 = y0.min(m.2);
            y1 = y1.max(m.2);
        }
        if let Some((_, t)) = threshold {
            y1 = y1.max(t);
        }
        let (dx, dy) = (0.08 * (x1 - x0).max(1e-9), 0.12 * (y1 - y0).max(1e-9));
        let mut chart = ChartBuilder::on(root)
            .caption(title, ("sans-serif", 22))
            .margin(14)
            .x_label_area_size(44)
            .y_label_area_size(64)
            .build_cartesian_2d((x0 - dx)..(x1 + 3.0 * dx), (y0 - dy)..(y1 + dy))?;
        chart
            .configure_mesh()
            .x_desc(axes.0)
            .y_desc(axes.1)
            .label_style(("sans-serif", 15))
            .draw()?;
        if let Some((label, t)) = threshold {
            chart
                .draw_series(LineSeries::new(
                    [(x0 - dx, t), (x1 + 3.0 * dx, t)],
                    COLOURS[4].stroke_width(2),
                ))?
                .label(label)
                .legend(|(x, y)| {
                    PathElement::new([(x, y), (x + 18, y)], COLOURS[4].stroke_width(3))
                });
        }
        for m in markers {
            let c = if m.3 { COLOURS[1] } else { COLOURS[0] };
            let style = if m.3 { c.filled() } else { c.stroke_width(2) };
            chart.draw_series([Circle::new((m.1, m.2), 6, style)])?;
            chart.draw_series([Text::new(
                m.0.clone(),
                (m.1 + 0.01 * (x1 - x0).max(1e-9), m.2 + 0.3 * dy),
                ("sans-serif", 13),
            )])?;
        }
        if threshold.is_some() {
            legend(&mut chart, SeriesLabelPosition::UpperLeft)?;
        }
        Ok(())
    })
}

/// Labels of a log axis at 1, 2 and 5 times a power of ten only (plotters offers every
/// integer multiple, which crowd together near the next decade).
fn one_two_five(v: &f64) -> String {
    let m = v / 10f64.powf(v.log10().floor());
    if [1.0, 2.0, 5.0].iter().any(|k| (m - k).abs() < 1e-6) {
        format!("{v}")
    } else {
        String::new()
    }
}

/// The power of ten at or below `0.9 v` (> 0): a margin left of the first point.
fn decade_below(v: f64) -> f64 {
    10f64.powf((0.9 * v).log10().floor())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pareto_front_keeps_the_undominated_by_time() {
        let t = |l: &str, s: f64, e: f64| (l.to_string(), s, e);
        let trials = [
            t("a", 1.0, 10.0),
            t("b", 2.0, -5.0),
            t("c", 3.0, 6.0), // slower and less accurate than b
            t("d", 0.5, 50.0),
            t("e", 4.0, 1.0),
            t("f", 5.0, 0.01), // below the floor: no closer than e… but slower
            t("g", 4.0, 0.05), // as close as f once floored, and faster
        ];
        let refs: Vec<&Trial> = trials.iter().collect();
        let front: Vec<&str> = pareto_front(&refs, 0.1)
            .iter()
            .map(|t| t.0.as_str())
            .collect();
        assert_eq!(front, ["d", "a", "b", "g"]);
    }
}
