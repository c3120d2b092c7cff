//! `fdem validate`: runs the validation walls and writes docs/validation.md with figures.
use super::cases::{io, peak, raw_peak, run_case, Case, Outcome, SMOOTH_MM};
use super::reference::{references, Reference};
use super::rigs::{rig_chart, rig_reading, rig_rows, RIG_CASES};
use super::validate_cases::CASES;
use crate::output::{comparison_png, Band, Curve};
use crate::record::{read_recording, render_frame, Recording};
use crate::Result;
use std::fmt::Write as _;
use std::path::Path;

/// The force (kN) against the top displacement (mm) of a run, for a chart.
pub(super) fn curve(r: &Outcome, label: &str) -> Curve {
    let (f, d) = (
        r.column("force_N").unwrap_or_default(),
        r.column("displacement_m").unwrap_or_default(),
    );
    let pts = d
        .iter()
        .zip(&f)
        .filter(|(d, _)| **d >= 0.0)
        .map(|(d, f)| (d * 1e3, f / 1e3))
        .collect();
    (label.to_string(), pts)
}

/// A chart of horizontal force against top displacement over reference bands.
pub(super) fn force_chart(
    path: &Path,
    title: &str,
    curves: &[Curve],
    bands: &[Band],
) -> Result<()> {
    comparison_png(
        path,
        title,
        ("top displacement (mm)", "horizontal force (kN)"),
        curves,
        bands,
    )
}

/// Displacement (mm) at which the first crack element of each kind broke, in order.
fn crack_sequence(rec: &Recording) -> Vec<(String, f64)> {
    let t = &rec.topology;
    let mut node_body = vec![u32::MAX; t.nodes.len()];
    for (tri, &b) in t.triangles.iter().zip(&t.tri_body) {
        tri.iter().for_each(|&n| node_body[n as usize] = b);
    }
    let name = |n: u32| {
        t.bodies
            .get(node_body[n as usize] as usize)
            .map_or("", |b| b.name.as_str())
    };
    let kind = |j: usize| -> &'static str {
        let n = t.joints[j];
        if !t.joint_between_blocks[j] {
            return "crack through a unit";
        }
        let (a, b) = (name(n[0]), name(n[2]));
        if a == "base" || b == "base" {
            return "bottom bed joint";
        }
        if a == "beam" || b == "beam" {
            return "top bed joint";
        }
        let (p, q) = (t.nodes[n[0] as usize], t.nodes[n[1] as usize]);
        if (q[1] - p[1]).abs() < (q[0] - p[0]).abs() {
            "interior bed joint"
        } else {
            "head joint"
        }
    };
    let disp = rec.columns.iter().position(|c| c == "displacement_m");
    let step_col = rec.columns.iter().position(|c| c == "step");
    let at = |step: u64| -> f64 {
        match (disp, step_col) {
            (Some(d), Some(s)) => rec
                .rows
                .iter()
                .min_by(|a, b| {
                    (a[s] - step as f64)
                        .abs()
                        .total_cmp(&(b[s] - step as f64).abs())
                })
                .map_or(0.0, |r| r[d] * 1e3),
            _ => 0.0,
        }
    };
    let mut seen: Vec<(String, f64)> = vec![];
    for f in &rec.frames {
        for &j in &f.broken {
            let k = kind(j);
            if !seen.iter().any(|s| s.0 == k) {
                seen.push((k.to_string(), at(f.step)));
            }
        }
    }
    seen
}

/// The frame of `rec` nearest to top displacement `mm` (the last one if it has no curve).
fn frame_near_displacement(rec: &Recording, mm: f64) -> usize {
    super::corners::frame_near(rec, mm).map_or(rec.frames.len().saturating_sub(1), |(k, _)| k)
}

fn err_pct(v: f64, r: f64) -> String {
    let e = 100.0 * (v / r - 1.0);
    if e.abs() < 1.0 {
        format!("{e:+.1} %")
    } else {
        format!("{e:+.0} %")
    }
}

/// Runs every case into `out` (or, with `reuse`, reads what an earlier run left there)
/// and writes `validation.md` and `img/validation/` into `out`, or into the checkout's
/// `docs/` with `to_docs`.
pub fn run(root: &Path, out: &Path, reuse: bool, to_docs: bool) -> Result<()> {
    let docs = if to_docs {
        root.join("docs")
    } else {
        out.to_path_buf()
    };
    let img = docs.join("img/validation");
    std::fs::create_dir_all(&img).map_err(io(&img))?;
    let refs = references(&root.join("tests/data/validation_peaks.csv"))?;
    let mut results: Vec<(&Case, Outcome)> = vec![];
    for c in CASES.iter().chain(RIG_CASES) {
        results.push((c, run_case(root, out, c, reuse, "validate")?));
    }
    let peer = super::peer::Peer::load(root)?;
    write_page(&docs, &img, out, (&refs, &peer), &results)
}

pub(super) fn get<'a>(results: &'a [(&Case, Outcome)], id: &str) -> &'a Outcome {
    &results.iter().find(|r| r.0.id == id).unwrap().1
}

/// Whether `x` lies in the closed band `[lo, hi]`.
fn within(x: f64, [lo, hi]: [f64; 2]) -> bool {
    x >= lo && x <= hi
}

fn write_page(
    docs: &Path,
    img: &Path,
    out: &Path,
    (refs, peer): (&[Reference], &super::peer::Peer),
    results: &[(&Case, Outcome)],
) -> Result<()> {
    let find =
        |wall: &str, source: &str| refs.iter().find(|r| r.wall == wall && r.source == source);
    let mut md = String::new();
    let _ = writeln!(md, "# Validation\n\nGenerated by `fdem validate --docs` (it reruns every analysis below, about {:.0} minutes on the 2-core VM, and rewrites this page and `docs/img/validation/`). The walls are those of the reference paper, section 3: the TU Eindhoven shear walls J4D, J5D and J7D (Raijmakers & Vermeltfoort 1992) and Oliveira's (2003) dry-stone wall. Scripts: `scripts/j4d.rhai`, `scripts/j5d.rhai`, `scripts/j7d.rhai`, `scripts/dry_stone_wall.rhai`; the variants are the same scripts with `--set` values (listed per run below). No parameter differs between walls except the pre-compression and the mortar values of Table 1.\n", results.iter().map(|r| r.1.wall_time).sum::<f64>() / 60.0);
    let (rec4, rec7) = (
        read_recording(&out.join("j4d").join("run.mcap"))?,
        read_recording(&out.join("j7d").join("run.mcap"))?,
    );
    let (d4, d7) = (peak(get(results, "j4d")).1, peak(get(results, "j7d")).1);
    let fc = 10.5e6; // Table 1: fcx = fcy of the TU Eindhoven brick
    let toe = super::corners::corner_stress_at(&rec4, d4).map(|c| c.toe / fc);
    let j4d_band = find("J4D", "experiment")
        .map(|r| [r.low, r.high])
        .ok_or_else(|| {
            crate::error::FdemError::Invalid(
                "tests/data/validation_peaks.csv has no J4D experiment row".into(),
            )
        })?;
    md.push_str(&super::summary::in_short(results, toe, j4d_band));
    md.push_str(&super::summary::peer_line(results, peer));
    let _ = writeln!(md, "\n## Reference data and how reliable it is\n\nThe reference values are in `tests/data/validation_peaks.csv`. The paper's figures (the experimental curves and its own FDEM curves) are not available here, and no digitised curve could be found, so every reference is a **peak with a band**, drawn as a shaded band on the charts, never as a curve:\n");
    let _ = writeln!(
        md,
        "| wall | source | peak (kN) | band (kN) | reliability |\n|---|---|---|---|---|"
    );
    for r in refs {
        let _ = writeln!(
            md,
            "| {} | {} | {} | {}–{} | {} |",
            r.wall, r.source, r.peak, r.low, r.high, r.note
        );
    }
    let _ = writeln!(md, "\nOne set of curves comes from an independent code: J4D run in OOFEM (open source, `devel` 6169879, version 3.0) with `masonry02`, the composite interface model of Lourenço & Rots (1997), on this page's geometry: elastic units of 2 × 2 quadrilaterals per half unit, zero-thickness interfaces on every joint and a potential crack in the middle of every unit, rigid beams, the top one kept horizontal. It uses the parameter set commonly quoted for Lourenço's thesis (E = 16,700 MPa, joint ft = 0.25 MPa, c = 0.35 MPa, tan φ = 0.75, GfII = 0.125 N/mm, a compression cap of 10.5 MPa), not the seed paper's Table 1, so it checks the mechanics (the restraint, the dilatancy, the sliding limit), not fdem's numbers. The data and their provenance are in `{}/` (copied from the peer's hand-over; the OOFEM patches it needed are listed in its README). Its held run with cracking units stops converging at 1.17 mm, so that curve ends there.", super::peer::PEER_DIR);
    // peak table
    let _ = writeln!(md, "\n## Peak loads\n\n| wall | run | fdem peak (kN) | at δ (mm) | experiment, recalled (kN) | error | seed paper FDEM, derived (kN) | error | target | met |\n|---|---|---|---|---|---|---|---|---|---|");
    // the accuracy issue's targets against the experiment: (low %, high %)
    let rows: [(&str, &str, &str, [f64; 2]); 4] = [
        ("J4D", "j4d", "J4D", [-15.0, 15.0]),
        ("J5D", "j5d", "J5D", [-15.0, 15.0]),
        ("J7D", "j7d", "J7D", [-5.0, 20.0]),
        // no experimental peak, no numerical target (the are qualitative, below)
        ("DRY", "dry", "DRY", [f64::NAN, f64::NAN]),
    ];
    for (wall, id, refwall, [lo, hi]) in rows {
        let (p, d) = peak(get(results, id));
        let exp = find(refwall, "experiment");
        let fd = find(refwall, "derived: seed paper FDEM");
        let (e_txt, e_err, met) = match exp {
            Some(e) => (
                format!("{} ({}–{})", e.peak, e.low, e.high),
                err_pct(p, e.peak),
                if within(100.0 * (p / e.peak - 1.0), [lo, hi]) {
                    "yes"
                } else {
                    "**no**"
                },
            ),
            None => ("not available".into(), "–".into(), "cannot be judged"),
        };
        let (f_txt, f_err) = match fd {
            Some(f) => (format!("{}", f.peak), err_pct(p, f.peak)),
            None => ("–".into(), "–".into()),
        };
        let run = id;
        let target = if lo.is_nan() {
            "–".to_string()
        } else {
            format!("{lo:+.0} … {hi:+.0} %")
        };
        let _ = writeln!(md, "| {wall} | {run} | {p:.1} | {d:.2} | {e_txt} | {e_err} | {f_txt} | {f_err} | {target} | {met} |");
    }
    let pk = |id: &str| peak(get(results, id)).0;
    let _ = writeln!(md, "\nRatios, which do not depend on the uncertain absolute values (targets of the accuracy issue, from the tests and the paper's relative findings):\n\n| ratio | fdem | target | met |\n|---|---|---|---|");
    for (label, r, band) in [
        ("J7D / J4D peak", pk("j7d") / pk("j4d"), [2.5, 3.3]),
        (
            "J4D linear / nonlinear units",
            pk("j4d_linear") / pk("j4d"),
            [1.15, 1.35],
        ),
        (
            "J7D linear / nonlinear units",
            pk("j7d_linear") / pk("j7d"),
            [0.95, 1.05],
        ),
    ] {
        let met = if within(r, band) { "yes" } else { "**no**" };
        let _ = writeln!(
            md,
            "| {label} | {r:.2} | {:.2}–{:.2} | {met} |",
            band[0], band[1]
        );
    }
    let f4 = super::convergence::plateau_force(get(results, "j4d"));
    let _ = writeln!(md, "\nHow much the J4D peak and the curve before it depend on the mesh is in the section \"Mesh convergence\" below. The force at {} mm, on J4D's plateau, is {f4:.1} kN on the default mesh ({} against 50 kN), and with it in place of the J4D peak the J7D/J4D ratio is {:.2} (the J7D peak is converged in the mesh).", super::convergence::PLATEAU_MM, err_pct(f4, 50.0), pk("j7d") / f4);
    let _ = writeln!(md, "\nPeaks are of the force averaged over a window of ±{SMOOTH_MM} mm of top displacement, so that the short dynamic spikes at crack events are not counted; the single largest values are in the run table at the end.\n\nJ4D and J5D are nominally the same wall (same geometry, pre-compression and Table 1 values); J5D is run from its own script, `scripts/j5d.rhai`, so a difference between the two rows is numerical (the push length and the order in which cracks open), not physical.\n");
    // charts
    for (wall, ids, file, title) in [
        (
            "J4D",
            &[
                "j4d",
                "j4d_linear",
                "j4d_slow",
                "j4d_delaunay",
                "j4d_free",
                "j4d_rig_1e9",
                "j4d_rig_3e8",
                "j4d_rig_1e8",
            ][..],
            "j4d.png",
            "J4D / J5D: horizontal force against top displacement",
        ),
        (
            "J7D",
            &["j7d", "j7d_linear"][..],
            "j7d.png",
            "J7D: horizontal force against top displacement",
        ),
        (
            "DRY",
            &["dry_30", "dry", "dry_200", "dry_beam"][..],
            "dry.png",
            "Dry-stone wall: horizontal force against top displacement",
        ),
    ] {
        let curves: Vec<Curve> = ids
            .iter()
            .map(|id| {
                let (c, r) = results.iter().find(|r| r.0.id == *id).unwrap();
                curve(r, c.label)
            })
            .collect();
        if wall == "J4D" {
            // fdem's held and free runs beside the independent code's, on a chart of
            // their own (the J4D chart has no colours left)
            let mut both = curves[..1].to_vec();
            both.push(curves[4].clone());
            both.extend(peer.curves());
            let file = "j4d_peer.png";
            let title = "J4D: fdem and an independent code (OOFEM, Lourenço's interface model)";
            force_chart(&img.join(file), title, &both, &[])?;
            let _ = writeln!(md, "![{title}](img/validation/{file})\n");
        }
        let bands: Vec<Band> = refs
            .iter()
            .filter(|r| r.wall == wall)
            .map(|r| {
                (
                    format!("{} ({}–{} kN)", r.source, r.low, r.high),
                    r.low,
                    r.high.max(r.low * 1.001),
                )
            })
            .collect();
        force_chart(&img.join(file), title, &curves, &bands)?;
        let _ = writeln!(md, "![{title}](img/validation/{file})\n");
    }
    // variants
    let (pj, _) = peak(get(results, "j4d"));
    let (pl, _) = peak(get(results, "j4d_linear"));
    let (ps, _) = peak(get(results, "j4d_slow"));
    let (pc, _) = peak(get(results, "j4d_delaunay"));
    let (pm, _) = peak(get(results, "j4d_mass1"));
    let (pf, df) = peak(get(results, "j4d_free"));
    let (p7, _) = peak(get(results, "j7d"));
    let (p7l, _) = peak(get(results, "j7d_linear"));
    let rigs = rig_rows(results);
    let vmax = get(results, "j4d")
        .column("vertical_N")
        .unwrap_or_default()
        .into_iter()
        .fold(0.0_f64, |a, b| a.max(-b))
        / 1e3;
    let _ = writeln!(md, "## Linear against nonlinear units\n\nThe paper finds about +25 % peak for J4D/J5D with linear-elastic units and no significant difference for J7D.\n\n| wall | nonlinear (kN) | linear (kN) | linear / nonlinear | paper |\n|---|---|---|---|---|\n| J4D/J5D | {pj:.1} | {pl:.1} | {:+.0} % | about +25 % |\n| J7D | {p7:.1} | {p7l:.1} | {:+.0} % | no significant difference |\n", 100.0 * (pl / pj - 1.0), 100.0 * (p7l / p7 - 1.0));
    let grids = [
        ("[4, 2]", "j4d_4x2", "j4d_linear_4x2"),
        ("[6, 3] (default)", "j4d", "j4d_linear"),
        ("[8, 4]", "j4d_8x4", "j4d_linear_8x4"),
        ("[12, 6]", "j4d_12x6", "j4d_linear_12x6"),
        ("[16, 8]", "j4d_16x8", "j4d_linear_16x8"),
    ];
    let _ = writeln!(md, "The J4D ratio on five grids (linear units pushed 8 mm, the nonlinear runs of \"Mesh convergence\"): the linear peak comes after the plateau too, and moves with the mesh more than the nonlinear one.\n\n| grid | nonlinear (kN) | linear (kN) | linear / nonlinear |\n|---|---|---|---|");
    for (grid, n, l) in grids {
        let (pn, pl) = (pk(n), pk(l));
        let _ = writeln!(md, "| {grid} | {pn:.1} | {pl:.1} | {:.2} |", pl / pn);
    }
    md.push('\n');
    let _ = writeln!(md, "## Loading rate, mesh and boundary condition (J4D)\n\n| change | peak (kN) | against the default run |\n|---|---|---|\n| default: 100 mm/s, [6, 3] grid per unit, mass scaling 2, top beam held vertically | {pj:.1} | – |\n| half the loading rate, 50 mm/s | {ps:.1} | {} |\n| no mass scaling (half the inertia) | {pm:.1} | {} |\n| Delaunay mesh, 40 mm | {pc:.1} | {} |\n| top beam free vertically, pre-compression constant | {pf:.1} (at {df:.2} mm) | {} |\n", err_pct(ps, pj), err_pct(pm, pj), err_pct(pc, pj), err_pct(pf, pj));
    let _ = writeln!(md, "- **Loading rate and inertia.** Halving the rate changes the peak by {}, and halving the inertia (no mass scaling) by {}: inertia is not what sets the peak at 100 mm/s with the default mass scaling 2, so the default is quasi-static enough for the peak (the post-peak drops are dynamic either way).", err_pct(ps, pj), err_pct(pm, pj));
    let _ = writeln!(md, "- **Mesh.** The structured [6, 3] grid per unit and a 40 mm Delaunay mesh differ by {} at the peak: cracks through units can only follow element edges, so the unit mesh changes the crack path and the peak. Over seven meshes the peak spreads more than that, while the curve before it does not (section \"Mesh convergence\" below): this is the largest numerical uncertainty of these runs.", err_pct(pc, pj));
    let _ = writeln!(md, "- **Boundary condition.** With the top beam held vertically, as the test is described, the wall cannot lift as it rocks and cracks, and the restraint adds compression: the beam's vertical reaction grows from 0 to {vmax:.0} kN on top of the {:.1} kN pre-compression. With the pre-compression held constant instead the peak is {pf:.1} kN. The experimental peak lies between the two idealisations; the real test rig restrained the beam with a finite stiffness that is not known here, so neither idealisation is the test exactly.\n", 0.30 * 0.99 * 0.1 * 1e3);
    let hold_v = added_vertical_at(get(results, "j4d"), peak(get(results, "j4d")).1);
    let _ = writeln!(md, "## Stiffness of the vertical restraint (J4D, J7D)\n\nThe test rig held the top beam through a frame whose vertical stiffness is not reported in the sources available here. `--set vertical=K` puts an elastic layer of stiffness K (N/m) between the beam and a held top; for scale, the wall's own axial stiffness is E_y A / H = 3.9e8 N/m, and a steel cross-beam of 2 m span (I = 1.8e-4 m⁴) gives 48 EI/L³ ≈ 2.3e8 N/m. No value is chosen: the default stays the rigid restraint the paper describes.\n\n| restraint | J4D peak (kN at mm) | added vertical force at the J4D peak (kN) | J7D peak (kN) | J7D / J4D | linear / nonlinear units, J4D | linear / nonlinear units, J7D |\n|---|---|---|---|---|---|---|\n| rigid (default) | {pj:.1} at {:.2} | {hold_v:.0} | {p7:.1} | {:.2} | {:.2} | {:.2} |", peak(get(results, "j4d")).1, p7 / pj, pl / pj, p7l / p7);
    for r in &rigs {
        let lin = r
            .linear
            .map_or("– | –".to_string(), |(a, b)| format!("{a:.2} | {b:.2}"));
        let _ = writeln!(
            md,
            "| K = {} N/m | {:.1} at {:.2} | {:.0} | {:.1} | {:.2} | {lin} |",
            r.k,
            r.j4d.0,
            r.j4d.1,
            r.added,
            r.j7d,
            r.j7d / r.j4d.0
        );
    }
    let _ = writeln!(
        md,
        "| none (pre-compression constant) | {pf:.1} at {df:.2} | 0 | – | – | – | – |\n"
    );
    rig_chart(&mut md, img, &rigs, refs)?;
    md.push_str(&rig_reading(&rigs, p7, pl / pj, j4d_band));
    md.push_str(&super::rigs::fine_rig(results, j4d_band).0);
    let j4d_test: Option<Band> = find("J4D", "experiment").map(|r| {
        (
            format!("experiment, recalled ({}–{} kN)", r.low, r.high),
            r.low,
            r.high,
        )
    });
    md.push_str(&super::convergence::section(
        results,
        img,
        j4d_test.as_ref(),
    )?);
    md.push_str(&super::convergence::penalty_section(results));
    md.push_str(&super::insertion::section(results));
    md.push_str(&super::selective::section(results));
    let _ = writeln!(md, "## What the J7D peak does not depend on\n\nJ7D is below the test and further below the paper's FDEM. These runs change one numerical or modelling choice each:\n\n| change | J7D peak (kN) | against the default run |\n|---|---|---|\n| default: 100 mm/s, mass damping 20 1/s, mass scaling 2, joint penalty 40 E, selective mass auto | {p7:.1} | – |");
    let numerical = ["j7d_slow", "j7d_mass1", "j7d_damped", "j7d_p20", "j7d_p10"];
    for id in numerical {
        let label = CASES.iter().find(|c| c.id == id).map_or("", |c| c.label);
        let _ = writeln!(
            md,
            "| {label} | {:.1} | {:+.1} % |",
            pk(id),
            100.0 * (pk(id) / p7 - 1.0)
        );
    }
    let pu = pk("j7d_uncracked_units");
    let spread = numerical
        .iter()
        .map(|id| (pk(id) / p7 - 1.0).abs())
        .fold(0.0, f64::max);
    let _ = writeln!(md, "| units that cannot crack (elastic, crushing kept) | {pu:.1} | {} |\n\nRate, inertia, damping and joint penalty move the J7D peak by at most {:.1} %: it is converged in them and quasi-static. Even with units that cannot crack the peak is {pu:.1} kN, so the cracks through units take {:.0} % off it, and the joints alone carry {} than the derived paper value of 167 kN.\n", err_pct(pu, p7), 100.0 * spread, 100.0 * (1.0 - p7 / pu), if pu < 167.0 { "less" } else { "more" });
    md.push_str(&super::shear_bounds::section(&[
        super::shear_bounds::Wall {
            name: "J4D",
            sigma: 0.30e6,
            bond: super::shear_bounds::J4D_BOND,
            run: get(results, "j4d"),
        },
        super::shear_bounds::Wall {
            name: "J7D",
            sigma: 2.12e6,
            bond: super::shear_bounds::J7D_BOND,
            run: get(results, "j7d"),
        },
    ]));
    let _ = writeln!(md, "## An assumed value: the units' peak compressive strain

The paper gives no peak strain for the units' compression curves; fdem assumes εc = 2 fc/E per axis (`docs/materials.md`). `--set peak_strain=k` sets k fc/E:

| εc | J4D peak (kN) | J7D peak (kN) |
|---|---|---|
| 1.5 fc/E | {:.1} ({}) | {:.1} ({}) |
| 2 fc/E (default) | {pj:.1} | {p7:.1} |
| 3 fc/E | {:.1} ({}) | {:.1} ({}) |

The assumption moves neither wall by more than a few per cent, so it does not explain their distance from the tests.
", pk("j4d_eps15"), err_pct(pk("j4d_eps15"), pj), pk("j7d_eps15"), err_pct(pk("j7d_eps15"), p7), pk("j4d_eps3"), err_pct(pk("j4d_eps3"), pj), pk("j7d_eps3"), err_pct(pk("j7d_eps3"), p7));
    let dry_rows: Vec<(f64, f64)> = [("dry_30", 30.0), ("dry", 100.0), ("dry_200", 200.0)]
        .iter()
        .map(|(id, n)| (*n, peak(get(results, id)).0))
        .collect();
    let (pdb, _) = peak(get(results, "dry_beam"));
    let _ = writeln!(md, "## Where the work goes at the peak (J4D, J7D)\n\nWork absorbed so far by each mechanism at the row of the smoothed peak (the `*_work_J` columns that `--set works=true` adds to the walls' curve.csv: the crack elements by kind, each the elastic energy they hold plus what they dissipated in fracture and friction; `crushing_J`, `contact_work_J`, `strain_J`, `kinetic_J`), and its share of the work put in by the supports and loads; the shares add up to 100 % less the energy balance's residual (below 1 %) and rounding.\n\n{}\n{}", super::mechanisms::table(&[("J4D", get(results, "j4d")), ("J7D", get(results, "j7d"))]), super::mechanisms::units_share(get(results, "j4d"), get(results, "j7d")));
    let _ = writeln!(md, "## Compressive stress at the corners (J4D, J7D)\n\nThe largest principal compression in the units at the wall's two compressed corners, each a square of two courses ({:.0} mm): the toe at the bottom right, and the top left corner under the pushed beam; the largest anywhere in the units; and how many unit triangles are on the crushing surface (κ > 0: past σb = fc/3 of the compression law). From the recordings, at the frame nearest to each displacement; fc = 10.5 MPa (Table 1). The added vertical force is the held beam's reaction on top of the pre-compression.\n\n| wall | at δ (mm) | force (kN) | added vertical force (kN) | toe, bottom right (MPa) | top left corner (MPa) | anywhere in the units (MPa) | unit triangles crushing |\n|---|---|---|---|---|---|---|---|\n{}{}", 1e3 * super::corners::CORNER_SIDE, super::corners::rows("J4D", &rec4, &[("", 1.0), ("", 2.0), ("peak", d4)], fc), super::corners::rows("J7D", &rec7, &[("", 1.0), ("peak", d7)], fc));
    let _ = writeln!(md, "## Dry-stone wall: vertical load and loading\n\nThe beam is pushed at one point (its lower left corner) so that it may rotate and lift, with the vertical load constant. The sliding bound is μ (N + W) with the stones' and the beam's weight W = 6.7 kN.\n\n| vertical load (kN) | peak (kN) | sliding bound μ(N + W) (kN) | peak / bound |\n|---|---|---|---|");
    for (n, p) in &dry_rows {
        let bound = 0.62 * (n + 6.7);
        let _ = writeln!(md, "| {n:.0} | {p:.1} | {bound:.1} | {:.2} |", p / bound);
    }
    let below = dry_rows.iter().all(|(n, p)| *p < 0.62 * (n + 6.7));
    let rising = dry_rows.windows(2).all(|w| w[1].1 > w[0].1);
    let yes = |b: bool| if b { "yes" } else { "**no**" };
    let _ = writeln!(md, "\nTargets of the accuracy issue: the peak stays below the sliding bound at every load: {}; it rises with the vertical load: {}. With the beam's rotation held (x prescribed on every beam node, the loading of earlier versions) the 100 kN wall carries {pdb:.1} kN.\n", yes(below), yes(rising));
    let (d60, d30) = (get(results, "dry_60"), get(results, "dry"));
    let _ = writeln!(md, "Stone mesh (100 kN, pushed 5 mm): at 30 mm, the default, the peak is {:.1} kN and {} crack elements inside stones have broken; at 60 mm, the mesh before 15 December 2026, {:.1} kN and {} broken. A 60 mm mesh cannot resolve the stress under the rotating wall's toe, so its stones do not split at 100 kN.\n", peak(d30).0, d30.broken, peak(d60).0, d60.broken);
    // crack sequence and pictures
    let _ = writeln!(md, "## Crack sequence\n\nThe paper: horizontal tensile cracks in the bottom and top bed joints first, then a diagonal stepped crack that runs through units and leads to collapse. First broken crack element of each kind, from the recording (`fdem replay out/validation/j4d/run.mcap`):\n");
    let mut beams_first = false;
    for (id, rec) in [("j4d", &rec4), ("j7d", &rec7)] {
        let seq = crack_sequence(rec);
        if id == "j4d" {
            beams_first = seq.len() >= 2
                && seq[..2]
                    .iter()
                    .all(|(k, _)| k == "bottom bed joint" || k == "top bed joint");
        }
        let _ = writeln!(
            md,
            "- {}: {}",
            id.to_uppercase(),
            seq.iter()
                .map(|(k, d)| format!("{k} at {d:.2} mm"))
                .collect::<Vec<_>>()
                .join(", then ")
        );
    }
    let _ = writeln!(md, "\nThe paper's sequence for J4D/J5D, bed joints against both beams before any other crack element: {}.", if beams_first { "yes" } else { "**no**" });
    let (rec, dpk) = (&rec4, d4);
    let k = frame_near_displacement(rec, dpk + 0.3);
    render_frame(rec, k, &img.join("j4d_breakdown.png"))?;
    let _ = writeln!(md, "\n### J4D crack pattern just after the peak ({:.1} mm)\n\nBroken crack elements red, damaged (D > 0.5) orange, deformation at true scale.\n\n![J4D after the peak](img/validation/j4d_breakdown.png)\n", dpk + 0.3);
    let _ = writeln!(md, "### J4D collapse sequence (the paper's Figure 8)\n");
    for mm in [18.0, 21.0, 24.0] {
        let k = frame_near_displacement(rec, mm);
        let file = format!("j4d_{mm:.0}mm.png");
        render_frame(rec, k, &img.join(&file))?;
        let _ = writeln!(
            md,
            "δ = {mm:.0} mm:\n\n![J4D at {mm:.0} mm](img/validation/{file})\n"
        );
    }
    render_frame(
        &rec7,
        frame_near_displacement(&rec7, d7 + 0.3),
        &img.join("j7d_breakdown.png"),
    )?;
    let _ = writeln!(md, "### J7D crack pattern just after the peak\n\n![J7D after the peak](img/validation/j7d_breakdown.png)\n");
    let dry = read_recording(&out.join("dry").join("run.mcap"))?;
    render_frame(&dry, dry.frames.len() - 1, &img.join("dry_failure.png"))?;
    let dry2 = read_recording(&out.join("dry_200").join("run.mcap"))?;
    render_frame(
        &dry2,
        dry2.frames.len() - 1,
        &img.join("dry_200_failure.png"),
    )?;
    let _ = writeln!(md, "### Dry-stone wall at the end of the push (100 kN, then 200 kN)\n\n![dry-stone wall, 100 kN](img/validation/dry_failure.png)\n\n![dry-stone wall, 200 kN](img/validation/dry_200_failure.png)\n");
    let _ = writeln!(md, "## Runs\n\n| run | script and settings | steps | wall time (s) | end | peak, smoothed (kN) | largest single value (kN at mm) |\n|---|---|---|---|---|---|---|");
    for (c, r) in results {
        let sets = c
            .sets
            .iter()
            .map(|(k, v)| format!("--set {k}={v}"))
            .collect::<Vec<_>>()
            .join(" ");
        let (p, _) = peak(r);
        let (q, dq) = raw_peak(r);
        let _ = writeln!(
            md,
            "| {} | `{} {}` | {} | {:.0} | {} | {p:.1} | {q:.1} at {dq:.2} |",
            c.id, c.script, sets, r.steps, r.wall_time, r.end
        );
    }
    let path = docs.join("validation.md");
    let mut text = md;
    text.push_str(NOTES);
    std::fs::write(&path, text).map_err(io(&path))?;
    eprintln!("validate: wrote {}", path.display());
    Ok(())
}

/// The restraint's added vertical force (kN, compression positive) at top displacement
/// `d_mm`: the run's `vertical_N` at the row nearest to it.
pub(super) fn added_vertical_at(r: &Outcome, d_mm: f64) -> f64 {
    r.row_near(d_mm)
        .zip(r.column("vertical_N"))
        .map_or(0.0, |(k, v)| -v[k] / 1e3)
}

/// The hand-written part of the page: what the numbers above mean.
const NOTES: &str = include_str!("validate_notes.md");
