//! Simple polygons (convex or not) backed by lyon paths.
use lyon::algorithms::hit_test::hit_test_path;
use lyon::math::{point, Point};
use lyon::path::{FillRule, Path};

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

    /// Whether `p` lies inside the polygon (lyon hit test, non-zero rule).
    pub fn contains(&self, p: [f64; 2]) -> bool {
        hit_test_path(&pt(p), self.path().iter(), FillRule::NonZero, 1e-9)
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
                let seg = |k: usize| lyon::geom::LineSegment {
                    from: pt(self.points[k]),
                    to: pt(self.points[(k + 1) % n]),
                };
                if seg(i).intersects(&seg(j)) {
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
