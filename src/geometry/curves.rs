//! Curved outlines (circles, rounded rectangles, ring sectors for voussoirs, stones rounded
//! by Bézier corners), flattened by lyon into polygons whose chords stay within a stated
//! tolerance of the true curve.
use super::Polygon;
use lyon::geom::{point, vector, Angle, Arc, QuadraticBezierSegment};

/// Default flattening tolerance (m): the largest gap between a chord and its arc.
pub const TOLERANCE: f64 = 2e-4;

/// The points of the arc about `c` of radius `r` from `a0` through `sweep` (rad), the
/// start point first, every chord within `tol` of the arc (lyon's arc flattening).
fn arc_points(c: [f64; 2], r: f64, a0: f64, sweep: f64, tol: f64) -> Vec<[f64; 2]> {
    let arc = Arc {
        center: point(c[0], c[1]),
        radii: vector(r, r),
        start_angle: Angle::radians(a0),
        sweep_angle: Angle::radians(sweep),
        x_rotation: Angle::radians(0.0),
    };
    let start = arc.from();
    std::iter::once([start.x, start.y])
        .chain(arc.flattened(tol).map(|p| [p.x, p.y]))
        .collect()
}

/// A circle about `c` of radius `r`, inscribed polygon with chords within `tol` (m).
pub fn circle(c: [f64; 2], r: f64, tol: f64) -> Polygon {
    let mut pts = arc_points(c, r, 0.0, std::f64::consts::TAU, tol);
    pts.pop(); // the end repeats the start
    Polygon::new(pts)
}

/// A ring sector (a voussoir): between radii `r_in` and `r_out` about `c`, from angle `a0`
/// to `a1` (rad, counter-clockwise), both arcs flattened within `tol` (m).
pub fn ring_sector(c: [f64; 2], r_in: f64, r_out: f64, a0: f64, a1: f64, tol: f64) -> Polygon {
    let mut pts = arc_points(c, r_out, a0, a1 - a0, tol);
    pts.extend(arc_points(c, r_in, a1, a0 - a1, tol));
    Polygon::new(pts)
}

/// A rectangle from its lower-left corner and size with corners rounded to radius `r`
/// (at most half the shorter side), the arcs flattened within `tol` (m).
pub fn rounded_rect(x: f64, y: f64, w: f64, h: f64, r: f64, tol: f64) -> Polygon {
    let r = r.min(0.5 * w.min(h));
    if r <= 0.0 {
        return Polygon::rectangle(x, y, w, h);
    }
    let q = std::f64::consts::FRAC_PI_2;
    let corners = [
        ([x + w - r, y + r], -q),
        ([x + w - r, y + h - r], 0.0),
        ([x + r, y + h - r], q),
        ([x + r, y + r], 2.0 * q),
    ];
    let pts = corners
        .iter()
        .flat_map(|&(c, a0)| arc_points(c, r, a0, q, tol))
        .collect();
    Polygon::new(pts)
}

/// A smooth closed outline through the midpoints of a polygon's edges: each corner is
/// replaced by the quadratic Bézier segment from the midpoint before it to the midpoint
/// after it, with the corner as its control point (a rounded, irregular stone); flattened
/// within `tol` (m).
pub fn rounded_polygon(points: &[[f64; 2]], tol: f64) -> Polygon {
    let n = points.len();
    let mid = |a: [f64; 2], b: [f64; 2]| point(0.5 * (a[0] + b[0]), 0.5 * (a[1] + b[1]));
    let mut out = vec![];
    for i in 0..n {
        let (prev, p, next) = (points[(i + n - 1) % n], points[i], points[(i + 1) % n]);
        let seg = QuadraticBezierSegment {
            from: mid(prev, p),
            ctrl: point(p[0], p[1]),
            to: mid(p, next),
        };
        out.push([seg.from.x, seg.from.y]);
        // every flattened point after the start; the end is the next segment's start
        let pts: Vec<[f64; 2]> = seg.flattened(tol).map(|q| [q.x, q.y]).collect();
        out.extend_from_slice(&pts[..pts.len().saturating_sub(1)]);
    }
    Polygon::new(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Largest distance from the chords' midpoints to the true circle of radius `r`.
    fn chord_gap(p: &Polygon, c: [f64; 2], r: f64) -> f64 {
        let n = p.points.len();
        (0..n)
            .map(|i| {
                let (a, b) = (p.points[i], p.points[(i + 1) % n]);
                let m = [(a[0] + b[0]) / 2.0 - c[0], (a[1] + b[1]) / 2.0 - c[1]];
                r - m[0].hypot(m[1])
            })
            .fold(0.0, f64::max)
    }

    #[test]
    fn a_circle_stays_within_its_tolerance() {
        for tol in [1e-3, 2e-4, 1e-5] {
            let c = circle([3.0, -2.0], 0.5, tol);
            let gap = chord_gap(&c, [3.0, -2.0], 0.5);
            assert!(
                gap <= tol * 1.0001 && gap > 0.2 * tol,
                "tol {tol}: gap {gap}"
            );
            // the inscribed polygon's area falls short of π r² by about (2/3) gap · perimeter
            let short = std::f64::consts::PI * 0.25 - c.area();
            assert!(
                short > 0.0 && short < 2.0 * std::f64::consts::PI * 0.5 * tol,
                "{short}"
            );
            assert!(c.is_simple());
        }
    }

    #[test]
    fn a_voussoir_and_a_rounded_rectangle() {
        let (r_in, r_out) = (1.0, 1.2);
        let (a0, a1) = (0.3, 0.5);
        let v = ring_sector([0.0, 0.0], r_in, r_out, a0, a1, 1e-5);
        let exact = 0.5 * (a1 - a0) * (r_out * r_out - r_in * r_in);
        assert!(
            (v.area() - exact).abs() < 1e-4 * exact,
            "{} vs {exact}",
            v.area()
        );
        assert!(v.is_simple());
        let rr = rounded_rect(0.0, 0.0, 0.2, 0.1, 0.02, 1e-6);
        let exact = 0.2 * 0.1 - (4.0 - std::f64::consts::PI) * 0.02 * 0.02;
        assert!((rr.area() - exact).abs() < 1e-6, "{} vs {exact}", rr.area());
        assert!(rr.is_simple());
        assert_eq!(rounded_rect(0.0, 0.0, 0.2, 0.1, 0.0, 1e-4).points.len(), 4);
    }

    /// A unit square with Bézier corners: each corner loses a third of the triangle between
    /// its two edge midpoints, so the area is 1 − 4 · (1/3 · 1/8) = 5/6.
    #[test]
    fn a_square_with_bezier_corners() {
        let sq = [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]];
        for tol in [1e-3, 1e-5] {
            let p = rounded_polygon(&sq, tol);
            // the inscribed flattening falls short of the curve's area by O(tol · perimeter)
            let short = 5.0 / 6.0 - p.area();
            assert!(
                short >= -1e-12 && short < 4.0 * tol,
                "tol {tol}: area {}",
                p.area()
            );
            assert!(p.is_simple());
        }
    }
}
