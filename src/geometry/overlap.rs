//! Whether two blocks' outlines overlap: robust f64 predicates, touching is not overlapping.
use super::polygon::{orientation, winding_number};
use super::Polygon;

/// Where a point lies against a polygon, with boundary distances below a tolerance
/// counted as on the boundary.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Place {
    Inside,
    Boundary,
    Outside,
}

/// Signed distance of `c` from the line through `a` and `b` (left positive), from the
/// exactly rounded orientation determinant (Shewchuk's `orient2d`).
fn side_distance(a: [f64; 2], b: [f64; 2], c: [f64; 2]) -> f64 {
    orientation(a, b, c) / (b[0] - a[0]).hypot(b[1] - a[1]).max(f64::MIN_POSITIVE)
}

/// Distance from `p` to the segment `a`–`b`.
fn segment_distance(a: [f64; 2], b: [f64; 2], p: [f64; 2]) -> f64 {
    let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
    let l2 = dx * dx + dy * dy;
    let t = if l2 > 0.0 {
        (((p[0] - a[0]) * dx + (p[1] - a[1]) * dy) / l2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    (p[0] - a[0] - t * dx).hypot(p[1] - a[1] - t * dy)
}

/// Where `p` lies against `poly`: on the boundary within `eps` (m), else by the
/// winding number, whose crossings are decided by exact orientations.
pub fn place(poly: &Polygon, p: [f64; 2], eps: f64) -> Place {
    let pts = &poly.points;
    let n = pts.len();
    if (0..n).any(|i| segment_distance(pts[i], pts[(i + 1) % n], p) <= eps) {
        return Place::Boundary;
    }
    if winding_number(pts, p) != 0 {
        Place::Inside
    } else {
        Place::Outside
    }
}

/// Whether the segments `a`–`b` and `c`–`d` cross properly: each one's ends lie more than
/// `eps` on opposite sides of the other's line.
fn cross_properly(a: [f64; 2], b: [f64; 2], c: [f64; 2], d: [f64; 2], eps: f64) -> bool {
    let (c1, d1) = (side_distance(a, b, c), side_distance(a, b, d));
    let (a1, b1) = (side_distance(c, d, a), side_distance(c, d, b));
    ((c1 > eps && d1 < -eps) || (c1 < -eps && d1 > eps))
        && ((a1 > eps && b1 < -eps) || (a1 < -eps && b1 > eps))
}

/// Points just inside `poly`: a quarter, a half and three quarters along each edge, moved
/// inward by `inset` (m), and each corner moved inward along its bisector.
fn inner_samples(poly: &Polygon, inset: f64) -> Vec<[f64; 2]> {
    let pts = &poly.points;
    let n = pts.len();
    let mut out = Vec::with_capacity(4 * n);
    for i in 0..n {
        let (a, b) = (pts[i], pts[(i + 1) % n]);
        let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
        let l = dx.hypot(dy).max(f64::MIN_POSITIVE);
        // inward normal of a counter-clockwise edge
        let nrm = [-dy / l, dx / l];
        for t in [0.25, 0.5, 0.75] {
            out.push([
                a[0] + t * dx + inset * nrm[0],
                a[1] + t * dy + inset * nrm[1],
            ]);
        }
        // the corner at `b`, between this edge and the next
        let c = pts[(i + 2) % n];
        let (ex, ey) = (c[0] - b[0], c[1] - b[1]);
        let m = ex.hypot(ey).max(f64::MIN_POSITIVE);
        let bis = [nrm[0] + (-ey / m), nrm[1] + (ex / m)];
        let bl = bis[0].hypot(bis[1]);
        if bl > 1e-12 {
            out.push([b[0] + inset * bis[0] / bl, b[1] + inset * bis[1] / bl]);
        }
    }
    out
}

/// Whether the interiors of two simple polygons overlap. Edges that lie on each other,
/// corners that touch, and gaps or overlaps thinner than `eps` count as touching, with
/// `eps` a billionth of the pair's size plus 1e-13 of their distance from the origin
/// (the rounding of rotated coordinates): an edge crossing another, or a point just inside
/// one polygon lying inside the other, is an overlap.
pub fn interiors_overlap(a: &Polygon, b: &Polygon) -> bool {
    let (p, q) = (a.bounds(), b.bounds());
    let size = (p[2].max(q[2]) - p[0].min(q[0])).hypot(p[3].max(q[3]) - p[1].min(q[1]));
    let far = p.iter().chain(&q).fold(0.0_f64, |m, v| m.max(v.abs()));
    let eps = 1e-9 * size + 1e-13 * far;
    if p[0] >= q[2] - eps || q[0] >= p[2] - eps || p[1] >= q[3] - eps || q[1] >= p[3] - eps {
        return false;
    }
    let (na, nb) = (a.points.len(), b.points.len());
    for i in 0..na {
        let (a0, a1) = (a.points[i], a.points[(i + 1) % na]);
        for j in 0..nb {
            if cross_properly(a0, a1, b.points[j], b.points[(j + 1) % nb], eps) {
                return true;
            }
        }
    }
    // no crossing: one interior reaches into the other only past a shared boundary
    let inset = 1e3 * eps;
    inner_samples(a, inset)
        .into_iter()
        .any(|s| place(b, s, eps) == Place::Inside)
        || inner_samples(b, inset)
            .into_iter()
            .any(|s| place(a, s, eps) == Place::Inside)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A rectangle `w × h` rotated by `angle` about `origin` (its lower-left corner).
    fn rect(origin: [f64; 2], w: f64, h: f64, angle: f64) -> Polygon {
        Polygon::rectangle(origin[0], origin[1], w, h).rotated(angle, origin)
    }

    #[test]
    fn the_issue_cases() {
        // a block lying on an inclined base, both rotated by 25° about one point
        let base = Polygon::rectangle(-0.5, -0.2, 1.0, 0.2).rotated(25f64.to_radians(), [0.0, 0.0]);
        let block = Polygon::rectangle(0.0, 0.0, 0.2, 0.1).rotated(25f64.to_radians(), [0.0, 0.0]);
        assert!(!interiors_overlap(&base, &block));
        // two crossing rectangles: a "+"
        let h = Polygon::rectangle(-0.5, -0.1, 1.0, 0.2);
        let v = Polygon::rectangle(-0.1, -0.5, 0.2, 1.0);
        assert!(interiors_overlap(&h, &v));
        // partly overlapping along a shared line: [0, 2] × [0, 1] and [1, 3] × [0, 1]
        let a = Polygon::rectangle(0.0, 0.0, 2.0, 1.0);
        let b = Polygon::rectangle(1.0, 0.0, 2.0, 1.0);
        assert!(interiors_overlap(&a, &b));
        // one inside the other
        let inner = Polygon::rectangle(0.5, 0.25, 0.5, 0.5);
        assert!(interiors_overlap(&a, &inner));
        assert!(interiors_overlap(&inner, &a));
    }

    /// Random rectangles, rotated, far from the origin too: the neighbour across an edge
    /// touches, moved apart by 1e-4 of the size it is apart, moved in by 1e-3 it overlaps.
    #[test]
    fn touching_apart_and_overlapping_rectangles() {
        let mut r = crate::testing::uniform01(11);
        let mut counts = [0; 3];
        for k in 0..3000 {
            let far = [0.0, 1e3, 1e5][k % 3];
            let (w, h) = (0.05 + r(), 0.05 + r());
            let angle = std::f64::consts::TAU * r();
            let o = [far * (r() - 0.5), far * (r() - 0.5)];
            let a = rect(o, w, h, angle);
            // the neighbour on the far side of edge 0 (the bottom before rotation), shifted
            // along that edge so that at least half its width faces the edge
            let (c, s) = (angle.cos(), angle.sin());
            let (w2, h2) = (0.05 + r(), 0.05 + r());
            let along = r() * w - 0.5 * w2;
            let make = |gap: f64| {
                let p = [
                    o[0] + along * c + (h2 + gap) * s,
                    o[1] + along * s - (h2 + gap) * c,
                ];
                rect(p, w2, h2, angle)
            };
            let size = w.min(h).min(w2).min(h2);
            assert!(!interiors_overlap(&a, &make(0.0)), "touching {k}");
            assert!(!interiors_overlap(&a, &make(1e-4 * size)), "apart {k}");
            assert!(
                interiors_overlap(&a, &make(-1e-3 * size)),
                "overlapping {k}"
            );
            counts[k % 3] += 1;
        }
        assert_eq!(counts, [1000; 3]);
    }
}
