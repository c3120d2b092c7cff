//! `fdem laws`: stress paths of the material laws, drawn from the code itself.
use super::plot::{panel, register_font};
use crate::error::{FdemError, Result};
use crate::fem::{stress_path, CompressionSpec, HillCompression, HillSpec, Orthotropic, Prism};
use crate::joint::{crack_point_traction, CrackLaw, PointState};
use plotters::prelude::*;
use std::path::Path;

type Series = (String, Vec<(f64, f64)>);

/// The Table 1 brick's crushing law (40 mm element): `(label, load direction)` of the
/// material-point prisms drawn, compression along x, along y, at 45°, and pure shear.
pub const PRISMS: [(&str, [f64; 3]); 4] = [
    ("along x", [-1.0, 0.0, 0.0]),
    ("along y", [0.0, -1.0, 0.0]),
    ("at 45°", [-0.5, -0.5, 0.5]),
    ("pure shear", [0.0, 0.0, 1.0]),
];

/// The Table 1 brick (Ex 7520, Ey 3960 MPa, νxy 0.09, fc 10.5 MPa, Gfcx 20, Gfcy 15 kN/m,
/// εc = 2 fc/E) for a 40 mm element.
pub fn table1_brick() -> (HillCompression, Orthotropic) {
    let (ex, ey, fc) = (7520e6, 3960e6, 10.5e6);
    let spec = HillSpec::new(
        CompressionSpec::new(fc, 2.0 * fc / ex, 20_000.0),
        CompressionSpec::new(fc, 2.0 * fc / ey, 15_000.0),
    );
    let hill = HillCompression::new(&spec, ex, ey, 0.04).expect("preset is valid");
    (hill, Orthotropic::new(ex, ey, 0.09, ey / (2.0 * 1.09)))
}

/// Stress paths of the prisms of `PRISMS`, each loaded past its peak, unloaded to zero stress,
/// reloaded into softening, unloaded and reloaded again: strain along the load in ‰,
/// stress in MPa (compression positive).
pub fn compression_paths() -> Vec<Series> {
    let (hill, c) = table1_brick();
    PRISMS
        .iter()
        .map(|(label, load)| {
            let mut p = Prism::new(&hill, &c, *load);
            let mut pts = vec![];
            let mut e_now = 0.0;
            let mut go = |to: f64, e_now: &mut f64, pts: &mut Vec<(f64, f64)>| {
                let from = *e_now;
                for k in 1..=400 {
                    let e = from + (to - from) * k as f64 / 400.0;
                    let q = p.to(e);
                    pts.push((e * 1e3, q.stress * 1e-6));
                }
                *e_now = to;
            };
            // the strain of the peak, found on the way
            let probe = stress_path(&hill, &c, *load, (1..=400).map(|k| k as f64 * 5e-5));
            let top = probe
                .iter()
                .max_by(|a, b| a.stress.total_cmp(&b.stress))
                .expect("non-empty");
            let ep = top.strain;
            // elastic strain along the load per unit stress: (C⁻¹ L) : L / |L|²
            let det = c.q11 * c.q22 - c.q12 * c.q12;
            let cl = [
                (c.q22 * load[0] - c.q12 * load[1]) / det,
                (c.q11 * load[1] - c.q12 * load[0]) / det,
                load[2] / (2.0 * c.g),
            ];
            let ll = load[0] * load[0] + load[1] * load[1] + load[2] * load[2];
            let flex = (cl[0] * load[0] + cl[1] * load[1] + 2.0 * cl[2] * load[2]) / ll;
            go(1.5 * ep, &mut e_now, &mut pts);
            let back = |pts: &Vec<(f64, f64)>| pts.last().map_or(0.0, |p| p.1 * 1e6) * flex;
            let to = e_now - back(&pts);
            go(to, &mut e_now, &mut pts);
            go(3.0 * ep, &mut e_now, &mut pts);
            let to = e_now - back(&pts);
            go(to, &mut e_now, &mut pts);
            go(6.0 * ep, &mut e_now, &mut pts);
            (label.to_string(), pts)
        })
        .collect()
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

/// Draws one chart into a drawing area.
type Painter<'a> = &'a dyn Fn(
    &DrawingArea<BitMapBackend, plotters::coord::Shift>,
) -> std::result::Result<(), Box<dyn std::error::Error>>;

/// Writes `compression.png` and `crack.png` into `dir`.
pub fn write_law_pngs(dir: &Path) -> Result<()> {
    register_font();
    std::fs::create_dir_all(dir).map_err(|source| FdemError::Io {
        path: dir.display().to_string(),
        source,
    })?;
    let draw = |name: &str, f: Painter| {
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
            "Brick prisms along the material axes",
            "strain along the load (‰)",
            "stress (MPa)",
            &paths[..2],
        )?;
        panel(
            &r,
            "Brick prisms at 45° and in pure shear",
            "strain along the load (‰)",
            "stress (MPa)",
            &paths[2..],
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
