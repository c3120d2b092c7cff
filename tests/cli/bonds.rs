//! Bond generators of the stdlib: counts, overlap rules, areas, openings.
use fdem::script::{run_script, ScriptOptions};

/// Checks the script `body`, written as `name.rhai` in a folder of its own: its scenes,
/// or the error as the CLI prints it.
fn check(name: &str, body: &str) -> Result<Vec<fdem::ModelBuilder>, String> {
    static N: std::sync::atomic::AtomicUsize = std::sync::atomic::AtomicUsize::new(0);
    let k = N.fetch_add(1, std::sync::atomic::Ordering::SeqCst);
    let dir = std::env::temp_dir().join(format!("fdem-bonds-{}-{k}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join(format!("{name}.rhai"));
    std::fs::write(&file, body).unwrap();
    let opts = ScriptOptions {
        check: true,
        ..ScriptOptions::new(dir.join("out"))
    };
    run_script(&file, opts)
        .map(|(_, scenes)| scenes)
        .map_err(|e| e.to_string())
}

fn scenes(body: &str) -> Vec<fdem::ModelBuilder> {
    check("bond", body).unwrap()
}

fn wall(bond: &str, extra: &str) -> fdem::ModelBuilder {
    let body = format!(
        r#"import "bonds" as bonds;
import "openings" as openings;
let s = scene();
s.material("brick", #{{ E: 7.5e9, density: 1800, ft: 2e6, GfI: 80 }});
let o = #{{ x0: 0.0, y0: 0.0, length: 0.99, courses: 8, unit_w: 0.22, unit_h: 0.062,
           material: "brick", size: 0.04, thickness: 0.1, group: "wall", prefix: "b" }};
{extra}
bonds::{bond}(s, o);
"#
    );
    scenes(&body).remove(0)
}

fn area(b: &fdem::ModelBuilder) -> f64 {
    b.blocks.iter().map(|k| k.outline.area()).sum()
}

/// x positions of the head joints of each course (wall ends left out).
fn head_joints(b: &fdem::ModelBuilder, courses: usize, unit_h: f64, length: f64) -> Vec<Vec<f64>> {
    (0..courses)
        .map(|c| {
            let y = (c as f64 + 0.5) * unit_h;
            let mut xs: Vec<f64> = b
                .blocks
                .iter()
                .filter(|k| {
                    let bb = k.outline.bounds();
                    bb[1] < y && bb[3] > y
                })
                .map(|k| k.outline.bounds()[2])
                .filter(|x| *x < length - 1e-9)
                .collect();
            xs.sort_by(f64::total_cmp);
            xs
        })
        .collect()
}

#[test]
fn running_bond_has_no_continuous_head_joints() {
    let b = wall("running_bond", "");
    assert!(
        (area(&b) - 0.99 * 8.0 * 0.062).abs() < 1e-9,
        "area {}",
        area(&b)
    );
    // 0.99 m = 4.5 units: 5 blocks in even courses (last one half), 5 in odd (half first)
    assert_eq!(b.blocks.len(), 40);
    let heads = head_joints(&b, 8, 0.062, 0.99);
    for c in 1..8 {
        for x in &heads[c] {
            assert!(
                heads[c - 1].iter().all(|y| (x - y).abs() > 0.05),
                "course {c}: head joint at {x} continues"
            );
        }
    }
}

#[test]
fn stack_bond_has_continuous_head_joints() {
    let b = wall("stack_bond", "");
    let heads = head_joints(&b, 8, 0.062, 0.99);
    assert!(heads.windows(2).all(|w| w[0] == w[1]));
    assert!((area(&b) - 0.99 * 8.0 * 0.062).abs() < 1e-9);
}

#[test]
fn english_flemish_and_header_bonds_fill_the_wall() {
    for bond in ["english_bond", "flemish_bond", "header_bond"] {
        let b = wall(bond, "");
        assert!(
            (area(&b) - 0.99 * 8.0 * 0.062).abs() < 1e-9,
            "{bond}: area {}",
            area(&b)
        );
        let heads = head_joints(&b, 8, 0.062, 0.99);
        for c in 1..8 {
            for x in &heads[c] {
                assert!(
                    heads[c - 1].iter().all(|y| (x - y).abs() > 0.01),
                    "{bond}, course {c}: head joint at {x} continues"
                );
            }
        }
    }
    // English: stretcher courses of 220 mm, header courses of 110 mm with a queen closer
    let b = wall("english_bond", "");
    let widths: Vec<f64> = b
        .blocks
        .iter()
        .map(|k| {
            let bb = k.outline.bounds();
            bb[2] - bb[0]
        })
        .collect();
    assert!(
        widths.iter().any(|w| (w - 0.055).abs() < 1e-9),
        "a queen closer"
    );
    assert!(
        widths.iter().any(|w| (w - 0.11).abs() < 1e-9)
            && widths.iter().any(|w| (w - 0.22).abs() < 1e-9)
    );
}

#[test]
fn window_is_cut_out_of_the_bond() {
    let b = wall(
        "running_bond",
        "o = openings::with_window(o, 0.33, 0.124, 0.33, 0.248, 0.062, 0.1);",
    );
    let opening = 0.33 * 0.248;
    let lintel = (0.33 + 0.2) * 0.062;
    let expect = 0.99 * 8.0 * 0.062 - opening - lintel;
    assert!(
        (area(&b) - expect).abs() < 1e-9,
        "area {} vs {expect}",
        area(&b)
    );
    // no unit overlaps the window
    for k in &b.blocks {
        let bb = k.outline.bounds();
        let overlap = bb[0] < 0.66 - 1e-9
            && bb[2] > 0.33 + 1e-9
            && bb[1] < 0.372 - 1e-9
            && bb[3] > 0.124 + 1e-9;
        assert!(!overlap, "{} overlaps the window", k.name);
    }
}

fn stones(seed: i64, slant: f64) -> fdem::ModelBuilder {
    let body = format!(
        r#"import "stone" as stone;
let s = scene();
s.material("granite", #{{ E: 15.5e9, density: 2650, ft: 3.7e6, GfI: 110 }});
stone::courses(s, #{{ x0: 0.0, y0: 0.0, length: 1.0, height: 1.0, stone_w: 0.25, stone_h: 0.15,
                      scatter: 0.2, slant: {slant}, seed: {seed}, material: "granite", size: 0.06,
                      thickness: 0.2, prefix: "g" }});
"#
    );
    scenes(&body).remove(0)
}

#[test]
fn dry_stone_walls_are_reproducible_and_fill_the_wall() {
    let (a, b, c) = (stones(2003, 0.0), stones(2003, 0.0), stones(7, 0.0));
    let outline = |m: &fdem::ModelBuilder| {
        m.blocks
            .iter()
            .map(|k| k.outline.points.clone())
            .collect::<Vec<_>>()
    };
    assert_eq!(outline(&a), outline(&b), "same seed, same wall");
    assert_ne!(outline(&a), outline(&c), "another seed, another wall");
    for m in [&a, &c, &stones(11, 0.06)] {
        assert!((area(m) - 1.0).abs() < 1e-9, "area {}", area(m));
        // sizes scatter but stay near the mean
        for k in &m.blocks {
            let bb = k.outline.bounds();
            assert!(
                bb[2] - bb[0] > 0.05 && bb[2] - bb[0] < 0.6,
                "{}: {:?}",
                k.name,
                bb
            );
        }
    }
    // irregular stones: slanted head joints make some stones non-rectangular
    let irregular = stones(11, 0.06);
    assert!(irregular.blocks.iter().any(|k| (k.outline.area() - {
        let bb = k.outline.bounds();
        (bb[2] - bb[0]) * (bb[3] - bb[1])
    })
    .abs()
        > 1e-6));
    // and the model builds: no overlaps
    let mut m = irregular.clone();
    m.phase(fdem::model::builder::PhaseSpec::new("p", 1e-3));
    assert!(m.build().is_ok());
}

#[test]
fn arches_have_the_ring_area() {
    let body = r#"import "arches" as arches;
let s = scene();
s.material("granite", #{ E: 15.5e9, density: 2650, ft: 3.7e6, GfI: 110 });
let o = #{ material: "granite", size: 0.05, thickness: 0.2, prefix: "v" };
arches::semicircular(s, o, 0.2, 0.4, 1.0, 0.12, 15);
let t = scene();
t.material("granite", #{ E: 15.5e9, density: 2650, ft: 3.7e6, GfI: 110 });
arches::segmental(t, o, 0.0, 0.0, 2.0, 0.5, 0.2, 9);
"#;
    let sc = scenes(body);
    let (semi, seg) = (&sc[0], &sc[1]);
    assert_eq!(semi.blocks.len(), 15);
    // polygons: chords instead of arcs, so a little under π/2 (R² − r²)
    let ring = std::f64::consts::FRAC_PI_2 * (0.62f64.powi(2) - 0.5f64.powi(2));
    assert!(
        (area(semi) / ring - 1.0).abs() < 0.01,
        "{} vs {ring}",
        area(semi)
    );
    assert_eq!(seg.blocks.len(), 9);
    // segmental: span 2 m, rise 0.5 m → r = 1.25 m, half angle asin(0.8)
    let r: f64 = 1.25;
    let angle = 2.0 * (0.8f64).asin();
    let expect = 0.5 * angle * ((r + 0.2).powi(2) - r * r);
    assert!(
        (area(seg) / expect - 1.0).abs() < 0.01,
        "{} vs {expect}",
        area(seg)
    );
    let springing = seg.blocks[0]
        .outline
        .points
        .iter()
        .map(|p| p[1])
        .fold(f64::INFINITY, f64::min);
    assert!(springing.abs() < 1e-9, "springs at y = 0: {springing}");
}

#[test]
fn bricks_and_joints_give_the_unit_size() {
    let body = r#"import "bonds" as bonds;
let s = scene();
s.material("brick", #{ E: 7.5e9, density: 1800, ft: 2e6, GfI: 80 });
bonds::running_bond(s, #{ x0: 0.0, y0: 0.0, length: 0.66, courses: 2, brick_w: 0.21, brick_h: 0.052, joint: 0.01,
                          material: "brick", size: 0.04, thickness: 0.1, group: "w", prefix: "b" });
"#;
    let b = scenes(body).remove(0);
    let bb = b.blocks[0].outline.bounds();
    assert!(
        (bb[2] - bb[0] - 0.22).abs() < 1e-12 && (bb[3] - bb[1] - 0.062).abs() < 1e-12,
        "{bb:?}"
    );
    assert!((area(&b) - 0.66 * 2.0 * 0.062).abs() < 1e-9);
}

/// The bonds take the units' fidelity: `auto` for every unit, or only for those named in
/// `fracturable` (the others elastic).
#[test]
fn bonds_take_the_units_fidelity() {
    use fdem::model::Fidelity;
    let count =
        |b: &fdem::ModelBuilder, f: Fidelity| b.blocks.iter().filter(|k| k.fidelity == f).count();
    let all = wall("running_bond", "o.fidelity = \"auto\";");
    assert_eq!(count(&all, Fidelity::Auto), all.blocks.len());
    let some = wall(
        "running_bond",
        "o.fidelity = \"auto\"; o.fracturable = [\"bc0u0\", \"bc1u0\"];",
    );
    assert_eq!(count(&some, Fidelity::Auto), 2);
    assert_eq!(count(&some, Fidelity::Elastic), some.blocks.len() - 2);
    let plain = wall("running_bond", "");
    assert_eq!(count(&plain, Fidelity::Fracturable), plain.blocks.len());
}

/// `numerics.fidelity` builds every fracturable unit as it names: "elastic" as if each
/// unit had been declared elastic (the same nodes, no crack element inside a unit),
/// "rigid" as rigid bodies on those nodes, "block" each unit's own; any other value is
/// an error at its line.
#[test]
fn numerics_fidelity_builds_every_fracturable_unit_so() {
    use fdem::model::{Fidelity, Model};
    let built = |extra: &str| wall("running_bond", extra).build().unwrap();
    let in_units = |m: &Model| {
        let body = |t: u32| m.tri_body[t as usize];
        m.joints
            .iter()
            .filter(|j| body(j.tris[0]) == body(j.tris[1]))
            .count()
    };
    let own = built("s.numerics(#{ fidelity: \"block\" });");
    assert!(in_units(&own) > 100, "{}", in_units(&own));
    let declared = built("o.fidelity = \"elastic\";");
    assert!(declared.nodes.len() < own.nodes.len() / 2);
    for (name, f) in [("elastic", Fidelity::Elastic), ("rigid", Fidelity::Rigid)] {
        let m = built(&format!("s.numerics(#{{ fidelity: \"{name}\" }});"));
        assert!(m.bodies.iter().all(|b| b.fidelity == f), "{name}");
        assert_eq!(in_units(&m), 0, "{name}");
        assert_eq!(m.nodes, declared.nodes, "{name}");
        assert_eq!(m.joints.len(), declared.joints.len(), "{name}");
    }
    let bad = "let s = scene();\ns.numerics(#{ fidelity: \"solid\" });\n";
    let e = check("bad", bad).map(|_| ()).expect_err("an error");
    assert!(
        e.contains("bad.rhai:2:") && e.contains("numerics fidelity `solid`"),
        "{e}"
    );
}
