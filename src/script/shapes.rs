//! Curved shapes of the scene language: circles, rounded rectangles and ring sectors,
//! flattened by lyon within a tolerance (default 0.2 mm) before meshing.
use super::api::Shape;
use super::convert::{err, num, RResult};
use super::docs::named;
use crate::geometry::curves::{circle, ring_sector, rounded_polygon, rounded_rect, TOLERANCE};
use rhai::{Dynamic, Engine};

fn positive(v: f64, what: &str, f: &str) -> RResult<f64> {
    if v > 0.0 {
        Ok(v)
    } else {
        err(format!("{f}: `{what}` must be positive, got {v}"))
    }
}

/// A tolerance that is positive and not too fine for the curve: at most 1e5 chords.
fn tolerance(tol: f64, r: f64, f: &str) -> RResult<f64> {
    let tol = positive(tol, "tolerance", f)?;
    if tol < r * 1e-9 {
        return err(format!("{f}: tolerance {tol} m is too fine for radius {r} m (it would make millions of points)"));
    }
    Ok(tol)
}

fn make_circle(cx: Dynamic, cy: Dynamic, r: Dynamic, tol: f64) -> RResult<Shape> {
    let r = positive(num(&r, "r")?, "r", "circle")?;
    let c = [num(&cx, "cx")?, num(&cy, "cy")?];
    Ok(Shape(circle(c, r, tolerance(tol, r, "circle")?)))
}

fn make_rounded(
    x: Dynamic,
    y: Dynamic,
    w: Dynamic,
    h: Dynamic,
    r: Dynamic,
    tol: f64,
) -> RResult<Shape> {
    let f = "rounded_rect";
    let (w, h) = (
        positive(num(&w, "width")?, "width", f)?,
        positive(num(&h, "height")?, "height", f)?,
    );
    let r = num(&r, "r")?;
    if !(r >= 0.0) {
        return err(format!("{f}: `r` must be zero or positive, got {r}"));
    }
    let tol = tolerance(tol, r.max(w.min(h)), f)?;
    Ok(Shape(rounded_rect(
        num(&x, "x")?,
        num(&y, "y")?,
        w,
        h,
        r,
        tol,
    )))
}

#[allow(clippy::too_many_arguments)]
fn make_sector(
    cx: Dynamic,
    cy: Dynamic,
    r_in: Dynamic,
    r_out: Dynamic,
    a0: Dynamic,
    a1: Dynamic,
    tol: f64,
) -> RResult<Shape> {
    let f = "ring_sector";
    let r_in = positive(num(&r_in, "r_in")?, "r_in", f)?;
    let r_out = num(&r_out, "r_out")?;
    let (a0, a1) = (num(&a0, "a0")?, num(&a1, "a1")?);
    if !(r_out > r_in) {
        return err(format!("{f}: r_out {r_out} must exceed r_in {r_in}"));
    }
    if !(a1 > a0 && a1 - a0 < 360.0) {
        return err(format!(
            "{f}: a1 {a1}° must exceed a0 {a0}° by less than 360°"
        ));
    }
    let c = [num(&cx, "cx")?, num(&cy, "cy")?];
    let tol = tolerance(tol, r_out, f)?;
    Ok(Shape(ring_sector(
        c,
        r_in,
        r_out,
        a0.to_radians(),
        a1.to_radians(),
        tol,
    )))
}

fn make_rounded_polygon(a: rhai::Array, tol: f64) -> RResult<Shape> {
    let pts = super::convert::points(&a)?;
    if pts.len() < 3 {
        return err(format!(
            "rounded_polygon: {} points, at least 3 are needed",
            pts.len()
        ));
    }
    let size = crate::geometry::Polygon::new(pts.clone()).bounds();
    let tol = tolerance(
        tol,
        (size[2] - size[0]).max(size[3] - size[1]),
        "rounded_polygon",
    )?;
    let p = rounded_polygon(&pts, tol);
    if !p.is_simple() {
        return err("rounded_polygon: the outline crosses itself");
    }
    Ok(Shape(p))
}

pub(super) fn register(engine: &mut Engine) {
    named(
        engine,
        "rounded_polygon",
        &["points: [[m,m]]", "Shape"],
        |a: rhai::Array| make_rounded_polygon(a, TOLERANCE),
    );
    named(
        engine,
        "rounded_polygon",
        &["points: [[m,m]]", "tolerance: m", "Shape"],
        |a: rhai::Array, tol: Dynamic| make_rounded_polygon(a, num(&tol, "tolerance")?),
    );
    named(
        engine,
        "circle",
        &["cx: m", "cy: m", "r: m", "Shape"],
        |cx, cy, r| make_circle(cx, cy, r, TOLERANCE),
    );
    named(
        engine,
        "circle",
        &["cx: m", "cy: m", "r: m", "tolerance: m", "Shape"],
        |cx, cy, r, tol: Dynamic| make_circle(cx, cy, r, num(&tol, "tolerance")?),
    );
    named(
        engine,
        "rounded_rect",
        &["x: m", "y: m", "width: m", "height: m", "r: m", "Shape"],
        |x, y, w, h, r| make_rounded(x, y, w, h, r, TOLERANCE),
    );
    named(
        engine,
        "ring_sector",
        &[
            "cx: m", "cy: m", "r_in: m", "r_out: m", "a0: °", "a1: °", "Shape",
        ],
        |cx, cy, ri, ro, a0, a1| make_sector(cx, cy, ri, ro, a0, a1, TOLERANCE),
    );
}
