//! Simple polygons (convex or not): exact f64 predicates, lyon paths for drawing.
use lyon::math::{point, Point};
use lyon::path::Path;
use robust::{orient2d, Coord};

/// A simple closed polygon, counter-clockwise, in metres.
#[derive(Clone, Debug, PartialEq)]
pub struct Polygon {
    pub points: Vec<[f64; 2]>,
}

impl Polygon {
    /// Builds a polygon; the orientation is made counter-clockwise.
    pub fn new(mut points: Vec<[f64; 2]>) -> Self {
        if signed_area(&points) < 0.0 {
            points.reverse();
        }
        Self { points }
    }

    /// Axis-aligned rectangle from its lower-left corner and size.
    pub fn rectangle(x: f64, y: f64, w: f64, h: f64) -> Self {
        Self::new(vec![[x, y], [x + w, y], [x + w, y + h], [x, y + h]])
    }

    /// Area (m²).
    pub fn area(&self) -> f64 {
        signed_area(&self.points)
    }

    /// The outline as a lyon path.
    pub fn path(&self) -> Path {
        let mut b = Path::builder();
        let mut it = self.points.iter();
        if let Some(p) = it.next() {
            b.begin(pt(*p));
            for p in it {
                b.line_to(pt(*p));
            }
            b.end(true);
        }
        b.build()
    }

    /// Whether `p` lies inside the polygon: non-zero winding number, each crossing decided
    /// by an exact orientation (points on the outline may go either way).
    pub fn contains(&self, p: [f64; 2]) -> bool {
        winding_number(&self.points, p) != 0
    }

    /// Bounding box `[xmin, ymin, xmax, ymax]`.
    pub fn bounds(&self) -> [f64; 4] {
        bounds(&self.points)
    }

    /// Translated copy.
    pub fn translated(&self, dx: f64, dy: f64) -> Self {
        Self {
            points: self.points.iter().map(|p| [p[0] + dx, p[1] + dy]).collect(),
        }
    }

    /// Copy rotated by `angle` (rad) about `centre`.
    pub fn rotated(&self, angle: f64, centre: [f64; 2]) -> Self {
        let (s, c) = angle.sin_cos();
        Self {
            points: self
                .points
                .iter()
                .map(|p| {
                    let (x, y) = (p[0] - centre[0], p[1] - centre[1]);
                    [centre[0] + c * x - s * y, centre[1] + s * x + c * y]
                })
                .collect(),
        }
    }

    /// Whether the outline is a simple polygon (no two non-adjacent edges cross).
    pub fn is_simple(&self) -> bool {
        let n = self.points.len();
        if n < 3 {
            return false;
        }
        for i in 0..n {
            for j in i + 1..n {
                if j == i + 1 || (i == 0 && j == n - 1) {
                    continue;
                }
                let (a, b) = (self.points[i], self.points[(i + 1) % n]);
                let (c, d) = (self.points[j], self.points[(j + 1) % n]);
                if segments_intersect(a, b, c, d) {
                    return false;
                }
            }
        }
        true
    }
}

/// Bounding box `[xmin, ymin, xmax, ymax]` of points (m).
pub fn bounds(points: &[[f64; 2]]) -> [f64; 4] {
    points.iter().fold(
        [
            f64::INFINITY,
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::NEG_INFINITY,
        ],
        |b, p| {
            [
                b[0].min(p[0]),
                b[1].min(p[1]),
                b[2].max(p[0]),
                b[3].max(p[1]),
            ]
        },
    )
}

/// Exact orientation of `c` against the line `a`→`b`: positive to the left (Shewchuk).
pub fn orientation(a: [f64; 2], b: [f64; 2], c: [f64; 2]) -> f64 {
    let co = |p: [f64; 2]| Coord { x: p[0], y: p[1] };
    orient2d(co(a), co(b), co(c))
}

/// Winding number of the closed outline `pts` around `p`; every crossing is decided by an
/// exact orientation, so the answer does not depend on rounding far from the origin.
pub fn winding_number(pts: &[[f64; 2]], p: [f64; 2]) -> i32 {
    let n = pts.len();
    let mut winding = 0;
    for i in 0..n {
        let (a, b) = (pts[i], pts[(i + 1) % n]);
        if a[1] <= p[1] {
            if b[1] > p[1] && orientation(a, b, p) > 0.0 {
                winding += 1;
            }
        } else if b[1] <= p[1] && orientation(a, b, p) < 0.0 {
            winding -= 1;
        }
    }
    winding
}

/// Whether the closed segments `a`–`b` and `c`–`d` share a point (touching counts), from
/// exact orientations.
pub fn segments_intersect(a: [f64; 2], b: [f64; 2], c: [f64; 2], d: [f64; 2]) -> bool {
    let (o1, o2) = (orientation(a, b, c), orientation(a, b, d));
    let (o3, o4) = (orientation(c, d, a), orientation(c, d, b));
    let within = |p: [f64; 2], q: [f64; 2], r: [f64; 2]| {
        r[0] >= p[0].min(q[0])
            && r[0] <= p[0].max(q[0])
            && r[1] >= p[1].min(q[1])
            && r[1] <= p[1].max(q[1])
    };
    if o1 * o2 < 0.0 && o3 * o4 < 0.0 {
        return true;
    }
    (o1 == 0.0 && within(a, b, c))
        || (o2 == 0.0 && within(a, b, d))
        || (o3 == 0.0 && within(c, d, a))
        || (o4 == 0.0 && within(c, d, b))
}

fn pt(p: [f64; 2]) -> Point {
    point(p[0] as f32, p[1] as f32)
}

fn signed_area(p: &[[f64; 2]]) -> f64 {
    let n = p.len();
    (0..n)
        .map(|i| p[i][0] * p[(i + 1) % n][1] - p[(i + 1) % n][0] * p[i][1])
        .sum::<f64>()
        * 0.5
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Random rotated rectangles, near and 1e5 m from the origin: points a little inside
    /// each edge are inside, points a little outside are not (f32 predicates fail here:
    /// their spacing at 1e5 m is 8 mm).
    #[test]
    fn contains_far_from_the_origin() {
        let mut r = crate::testing::uniform01(5);
        for k in 0..2000 {
            let far = [0.0, 1e5][k % 2];
            let (w, h) = (0.05 + r(), 0.05 + r());
            let o = [far * (r() - 0.5), far * (r() - 0.5)];
            let poly = Polygon::rectangle(o[0], o[1], w, h).rotated(std::f64::consts::TAU * r(), o);
            let p = &poly.points;
            for i in 0..4 {
                let (a, b) = (p[i], p[(i + 1) % 4]);
                let t = 0.05 + 0.9 * r();
                let m = [a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1])];
                let l = (b[0] - a[0]).hypot(b[1] - a[1]);
                // the inward normal of a counter-clockwise outline points left
                let n = [-(b[1] - a[1]) / l, (b[0] - a[0]) / l];
                let d = 1e-6 * w.min(h) + 4.0 * far * f64::EPSILON;
                assert!(
                    poly.contains([m[0] + d * n[0], m[1] + d * n[1]]),
                    "inside {k}/{i}"
                );
                assert!(
                    !poly.contains([m[0] - d * n[0], m[1] - d * n[1]]),
                    "outside {k}/{i}"
                );
            }
            assert!(poly.is_simple());
        }
    }

    #[test]
    fn bow_tie_is_not_simple_and_touching_segments_intersect() {
        let bow = Polygon {
            points: vec![[0.0, 0.0], [1.0, 1.0], [1.0, 0.0], [0.0, 1.0]],
        };
        assert!(!bow.is_simple());
        assert!(segments_intersect(
            [0.0, 0.0],
            [1.0, 0.0],
            [0.5, 0.0],
            [0.5, 1.0]
        ));
        assert!(!segments_intersect(
            [0.0, 0.0],
            [1.0, 0.0],
            [0.5, 1e-12],
            [0.5, 1.0]
        ));
        assert!(segments_intersect(
            [0.0, 0.0],
            [2.0, 0.0],
            [1.0, 0.0],
            [3.0, 0.0]
        ));
        assert!(!segments_intersect(
            [0.0, 0.0],
            [1.0, 0.0],
            [1.5, 0.0],
            [3.0, 0.0]
        ));
    }
}
