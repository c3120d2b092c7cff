//! `fdem laws`: stress paths of the material laws, drawn from the code itself.
use super::plot::{panel, register_font};
use crate::error::{FdemError, Result};
use crate::fem::{CompressionCurve, CompressionSpec};
use crate::joint::{crack_point_traction, CrackLaw, PointState};
use plotters::prelude::*;
use std::path::Path;

type Series = (String, Vec<(f64, f64)>);

/// Compression of a unit along x and y (Table 1 brick, 40 mm element) with two
/// unload/reload cycles: strain in ‰, stress in MPa.
pub fn compression_paths() -> Vec<Series> {
    let mut out = vec![];
    for (axis, e, gfc) in [("x", 7520e6, 20_000.0), ("y", 3960e6, 15_000.0)] {
        let spec = CompressionSpec::new(10.5e6, 2.0 * 10.5e6 / e, gfc);
        let c = CompressionCurve::new(&spec, e, 0.04).expect("preset is valid");
        // load past the peak, unload to zero stress, reload into softening, unload, reload
        let (mut m, mut pts, mut e_now) = (0.0, vec![], 0.0);
        let go = |to: f64, m: &mut f64, pts: &mut Vec<(f64, f64)>, e_now: &mut f64| {
            let from = *e_now;
            for k in 0..=400 {
                let e = from + (to - from) * k as f64 / 400.0;
                let (s, nm) = c.stress(e, *m);
                *m = nm;
                pts.push((e * 1e3, s * 1e-6));
            }
            *e_now = to;
        };
        go(1.3 * c.ec, &mut m, &mut pts, &mut e_now);
        go(c.plastic_strain(m), &mut m, &mut pts, &mut e_now);
        go(0.5 * (c.ec + c.em), &mut m, &mut pts, &mut e_now);
        go(c.plastic_strain(m), &mut m, &mut pts, &mut e_now);
        go(1.6 * c.em, &mut m, &mut pts, &mut e_now);
        out.push((
            format!("axis {axis}: E = {:.0} MPa, Gfc = {gfc} N/m", e * 1e-6),
            pts,
        ));
    }
    out
}

/// Mortar crack element (J4D bed joint, 20 mm, p = 10 E): opening in tension, and
/// sliding under 0, 0.3 and 1.0 MPa of compression with GfII growing as van der Pluijm.
pub fn crack_paths() -> (Vec<Series>, Vec<Series>) {
    let law = CrackLaw {
        mu_residual: 0.75,
        gf2_per_pa: 106.31e-6,
        penalty: 10.0 * 7520e6,
        ..CrackLaw::new(0.25e6, 0.35e6, 18.0, 125.0, 0.75)
    };
    let h = 0.02;
    let pt = law.point(h);
    // load into softening, unload to zero traction, reload and open to failure
    let (mut st, mut opening, mut o_now) = (PointState::default(), vec![], 0.0);
    let mut go = |to: f64, st: &mut PointState, o_now: &mut f64| {
        let from = *o_now;
        for k in 0..=800 {
            let o = from + (to - from) * k as f64 / 800.0;
            let (s, _, n) = crack_point_traction(o, 0.0, h, *st, &law, &pt);
            *st = n;
            opening.push((o * 1e3, s * 1e-6));
        }
        *o_now = to;
    };
    go(pt.op + 0.3 * pt.ot, &mut st, &mut o_now);
    let z = crate::joint::softening(st.damage);
    let k_u = law.unload_ratio * law.penalty / h;
    go(st.o_max - z * law.ft / k_u, &mut st, &mut o_now);
    go(pt.op + pt.ot, &mut st, &mut o_now);
    let mut sliding = vec![];
    for sigma in [0.0, 0.3e6, 1.0e6] {
        let o = -sigma * pt.op / (2.0 * law.ft);
        let (mut st, mut pts) = (PointState::default(), vec![]);
        let smax = 2.5 * pt.st;
        for k in 0..=3000 {
            let s = smax * k as f64 / 3000.0;
            let (_, tau, n) = crack_point_traction(o, s, h, st, &law, &pt);
            st = n;
            pts.push((s * 1e3, tau * 1e-6));
            if n.damage >= 1.0 {
                break;
            }
        }
        sliding.push((format!("σ = −{:.1} MPa", sigma * 1e-6), pts));
    }
    (
        vec![("mode I, unload and reload at kt/kc = 0.73".into(), opening)],
        sliding,
    )
}

/// Writes `compression.png` and `crack.png` into `dir`.
pub fn write_law_pngs(dir: &Path) -> Result<()> {
    register_font();
    std::fs::create_dir_all(dir).map_err(|source| FdemError::Io {
        path: dir.display().to_string(),
        source,
    })?;
    let draw = |name: &str,
                f: &dyn Fn(
        &DrawingArea<BitMapBackend, plotters::coord::Shift>,
    ) -> std::result::Result<(), Box<dyn std::error::Error>>| {
        let path = dir.join(name);
        let root = BitMapBackend::new(&path, (1400, 560)).into_drawing_area();
        let res = root
            .fill(&WHITE)
            .map_err(|e| e.to_string())
            .and_then(|_| f(&root).map_err(|e| e.to_string()))
            .and_then(|_| root.present().map_err(|e| e.to_string()));
        res.map_err(|e| FdemError::Io {
            path: path.display().to_string(),
            source: std::io::Error::other(e),
        })
    };
    draw("compression.png", &|root| {
        let (l, r) = root.split_horizontally(700);
        let paths = compression_paths();
        panel(
            &l,
            "Unit in compression, axis x",
            "strain (‰)",
            "stress (MPa)",
            &paths[..1],
        )?;
        panel(
            &r,
            "Unit in compression, axis y",
            "strain (‰)",
            "stress (MPa)",
            &paths[1..],
        )
    })?;
    draw("crack.png", &|root| {
        let (l, r) = root.split_horizontally(700);
        let (opening, sliding) = crack_paths();
        panel(
            &l,
            "Mortar joint in tension",
            "opening (mm)",
            "σ (MPa)",
            &opening,
        )?;
        panel(
            &r,
            "Mortar joint in shear",
            "slip (mm)",
            "τ (MPa)",
            &sliding,
        )
    })
}
