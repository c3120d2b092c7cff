//! Scripts run through the binary: outputs, error positions and exit codes.
use std::path::{Path, PathBuf};

pub(super) fn write_script(name: &str, body: &str) -> (PathBuf, PathBuf) {
    let dir = std::env::temp_dir().join(format!("fdem-cli-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join(format!("{name}.rhai"));
    std::fs::write(&file, body).unwrap();
    (file, dir.join("out"))
}

/// `fdem check FILE --out OUT`: builds the script's models without running them.
fn check(file: &Path, out: &Path) -> std::process::Output {
    super::run_fdem([
        "check",
        file.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ])
}

fn fdem(file: &Path, out: &Path) -> std::process::Output {
    super::run_fdem([
        "script",
        file.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--quiet",
    ])
}

const PRESSED_BLOCK: &str = r#"
let s = scene();
s.material("stone", #{ E: 10*GPa, nu: 0.2, density: 2500*kg_m3, ft: 3*MPa, GfI: 100*N_m, friction: 0.6, damping: 0.1 });
s.block("base", rect(0, -0.05, 0.4, 0.05), #{ material: "stone", fidelity: "elastic", grid: [8, 1], thickness: 0.1 });
s.block("stone", rect(0.1, 0, 0.2, 0.1), #{ material: "stone", fidelity: "fracturable", size: 40*mm, thickness: 0.1 });
s.fix(#{ body: "base" });
let p = s.pressure(#{ body: "stone", side: "top" }, 0.5*MPa);
s.measure("base_force_N", "reaction_y", #{ body: "base" });
s.measure("settlement_m", "displacement_y", #{ body: "stone", side: "top" });
s.phase("load", #{ duration: 6*ms, ramp: [#{ load: p, to: 1.0, over: 3*ms }], mass_damping: 400.0 });
let r = s.run();
print(`peak ${r.peak("base_force_N")}`);
"#;

/// A block pressed onto a held base: the base carries the applied pressure.
#[test]
fn pressed_block_writes_curve_and_summary() {
    let (file, out) = write_script("pressed", PRESSED_BLOCK);
    let o = fdem(&file, &out);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let curve = std::fs::read_to_string(out.join("curve.csv")).unwrap();
    let header: Vec<&str> = curve.lines().next().unwrap().split(',').collect();
    for col in [
        "step",
        "time_s",
        "phase",
        "base_force_N",
        "settlement_m",
        "kinetic_J",
        "energy_error",
    ] {
        assert!(header.contains(&col), "missing column {col}: {header:?}");
    }
    let last: Vec<f64> = curve
        .lines()
        .last()
        .unwrap()
        .split(',')
        .map(|v| v.parse().unwrap())
        .collect();
    let force = last[header.iter().position(|c| *c == "base_force_N").unwrap()];
    let settlement = last[header.iter().position(|c| *c == "settlement_m").unwrap()];
    // no gravity: the held base carries exactly the pressure on 0.2 m × 0.1 m
    let expect = 0.5e6 * 0.2 * 0.1;
    assert!(
        (force / expect - 1.0).abs() < 0.01,
        "base reaction {force} N, expected {expect} N"
    );
    assert!(settlement < 0.0, "the stone settles: {settlement}");
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    for key in [
        "nodes",
        "triangles",
        "crack_elements",
        "interface_elements",
        "steps",
        "dt_s",
        "wall_time_s",
        "energy_balance_error",
    ] {
        assert!(summary.get(key).is_some(), "summary lacks {key}");
    }
    assert_eq!(summary["end_state"], "completed");
    assert!(summary["energy_balance_error"].as_f64().unwrap() < 0.02);
    assert!(String::from_utf8_lossy(&o.stdout).contains("peak"));
}

#[test]
fn syntax_error_reports_file_line_col() {
    let (file, out) = write_script("syntax", "let s = scene();\nlet x = ;\n");
    let o = fdem(&file, &out);
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains(&format!("{}:2:", file.display())), "{err}");
    assert_eq!(err.trim().lines().count(), 1, "one line: {err}");
}

#[test]
fn bad_option_reports_its_position() {
    let (file, out) = write_script("badopt", "let s = scene();\n\ns.material(\"m\", #{ E: 1e9, density: 1000, ft: 1e6, GfI: 10, colour: 3 });\n");
    let o = fdem(&file, &out);
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains(":3:") && err.contains("unknown option `colour`"),
        "{err}"
    );
}

#[test]
fn unknown_material_is_a_clear_error() {
    let (file, out) = write_script(
        "nomat",
        "let s = scene();\ns.block(\"b\", rect(0, 0, 1, 1), #{ material: \"granite\", size: 0.2, thickness: 0.1 });\ns.phase(\"p\", #{ duration: 0.001 });\ns.run();\n",
    );
    let o = fdem(&file, &out);
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        // at the s.block line, not at s.run
        err.contains("unknown material `granite`") && err.contains(":2:"),
        "{err}"
    );
}

#[test]
fn too_large_step_stops_as_unstable() {
    let body = PRESSED_BLOCK.replace(
        "let r = s.run();",
        "s.numerics(#{ dt: 2e-5 });\nlet r = s.run();\nprint(r.state);",
    );
    let (file, out) = write_script("unstable", &body);
    let o = fdem(&file, &out);
    assert_eq!(
        o.status.code(),
        Some(3),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("unstable") && (err.contains("node") || err.contains("critical step")),
        "{err}"
    );
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    assert_eq!(summary["end_state"], "unstable");
}

#[test]
fn bad_material_values_name_the_field() {
    for (bad, field) in [
        ("ft: -1.0", "`ft`"),
        ("ft: 1e6, Ey: -5.0", "`E (Ex, Ey)`"),
        ("ft: 1e6, mu: -0.2", "`mu`"),
        ("ft: 1e6, fc: 1e7, Gfc: 1e-3", "snap back"),
        ("ft: 1e6, nu: 0.5", "`nu (−1 < nu < 0.5)`"),
        ("ft: 1e6, kt_kc_crack: 0.0", "`kt_kc_crack"),
        ("ft: 1e6, fc: 1e7, Gfc: 1e4, hill_beta: 3.0", "hill_beta"),
        ("ft: 1e6, fc: 1e7, Gfc: 1e4, kt_kc: 0.9", "`kt_kc` is gone"),
    ] {
        let body = format!(
            "let s = scene();\ns.material(\"brick\", #{{ E: 1e9, density: 1000, GfI: 10, {bad} }});\ns.block(\"b\", rect(0, 0, 1, 1), #{{ material: \"brick\", size: 0.3, thickness: 0.1 }});\ns.phase(\"p\", #{{ duration: 0.001 }});\ns.run();\n"
        );
        let (file, out) = write_script("badvalue", &body);
        let o = fdem(&file, &out);
        assert_eq!(o.status.code(), Some(2), "{bad}");
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(
            err.contains("material `brick`") && err.contains(field),
            "{bad}: {err}"
        );
    }
}

pub(super) const BASE: &str = r#"
let s = scene();
s.material("stone", #{ E: 10*GPa, nu: 0.2, density: 2500*kg_m3, ft: 3*MPa, GfI: 100*N_m });
s.block("base", rect(0, -0.05, 0.4, 0.05), #{ material: "stone", fidelity: "elastic", grid: [8, 1], thickness: 0.1 });
"#;

/// Each user error gets its message and the line of the call that caused it: the s.block,
/// s.fix, s.support, s.pressure or s.measure line for errors found when the model is built.
#[test]
fn user_errors_have_messages_and_lines() {
    let cases = [
        // a model without supports
        ("s.phase(\"p\", #{ duration: 0.001 });\ns.run();\n", "mechanism", 6),
        // a run without an end
        ("s.fix(#{ body: \"base\" });\ns.run();\n", "no phase", 6),
        // an import that is not there
        ("import \"no_such_module\" as x;\n", "no_such_module", 5),
        // a bonded block that touches nothing
        ("s.block(\"far\", rect(1, 1, 0.1, 0.1), #{ material: \"stone\", size: 0.05, thickness: 0.1, group: \"g\" });\ns.block(\"near\", rect(0, 0, 0.1, 0.1), #{ material: \"stone\", size: 0.05, thickness: 0.1, group: \"g\" });\ns.block(\"next\", rect(0.1, 0, 0.1, 0.1), #{ material: \"stone\", size: 0.05, thickness: 0.1, group: \"g\" });\ns.bond(\"g\", \"stone\");\ns.fix(#{ body: \"base\" });\ns.phase(\"p\", #{ duration: 0.001 });\ns.run();\n", "touches no other block", 5),
        // overlapping blocks
        ("s.block(\"b\", rect(0.1, -0.02, 0.1, 0.1), #{ material: \"stone\", size: 0.05, thickness: 0.1 });\ns.fix(#{ body: \"base\" });\ns.phase(\"p\", #{ duration: 0.001 });\ns.run();\n", "overlap", 5),
        // an empty selection
        ("s.fix(#{ body: \"base\", region: [5, 5, 6, 6] });\ns.phase(\"p\", #{ duration: 0.001 });\ns.run();\n", "matches no node", 5),
        // a zero dimension
        ("s.block(\"b\", rect(0, 0, 0.0, 0.1), #{ material: \"stone\", size: 0.05, thickness: 0.1 });\n", "must be positive", 5),
        // a wrong type
        ("s.block(\"b\", rect(0, 0, 0.1, 0.1), #{ material: \"stone\", size: \"big\", thickness: 0.1 });\n", "`size` must be a number", 5),
        // a history that was never loaded
        ("s.support(#{ nodes: #{ body: \"base\" }, x: #{ history: 3 }, y: \"fixed\" });\ns.phase(\"p\", #{ duration: 0.001 });\ns.run();\n", "history that does not exist (0 loaded)", 5),
        // a negative load id
        ("s.fix(#{ body: \"base\" });\ns.phase(\"p\", #{ duration: 0.001, ramp: [#{ load: -1, to: 1.0 }] });\n", "`load` must be a whole number ≥ 0", 6),
        // an insertion threshold above the strength
        ("s.fix(#{ body: \"base\" });\ns.numerics(#{ insert_cracks: true, insert_at: 1.5 });\ns.phase(\"p\", #{ duration: 0.001 });\ns.run();\n", "numerics insert_at 1.5 must lie in (0, 1]", 6),
        // a promotion threshold outside (0, 1], at its s.numerics line
        ("s.fix(#{ body: \"base\" });\ns.numerics(#{ promote_at: 0.0 });\ns.phase(\"p\", #{ duration: 0.001 });\ns.run();\n", "numerics promote_at 0 must lie in (0, 1]", 6),
        ("s.fix(#{ body: \"base\" });\ns.numerics(#{ fidelity: \"fast\" });\n", "numerics fidelity `fast` is not `block`", 6),
        // a grid without cells
        ("s.block(\"b\", rect(0, 0.1, 0.1, 0.1), #{ material: \"stone\", grid: [0, 4], thickness: 0.1 });\n", "`grid` must be a whole number ≥ 1", 5),
        // an endless phase, at its s.phase line
        ("s.fix(#{ body: \"base\" });\ns.phase(\"p\", #{ duration: 1e30 });\ns.run();\n", "phase `p` (1.000e30 s): the phases would take", 6),
        // a step that is not positive, at its s.numerics line
        ("s.fix(#{ body: \"base\" });\ns.numerics(#{ dt: -1.0 });\ns.phase(\"p\", #{ duration: 0.001 });\ns.run();\n", "numerics dt -1 must be positive", 6),
        // a self-intersecting polygon, at its s.block line
        ("s.block(\"bow\", polygon([[0, 0.1], [0.2, 0.3], [0.2, 0.1], [0, 0.3]]), #{ material: \"stone\", size: 0.05, thickness: 0.1 });\ns.fix(#{ body: \"base\" });\ns.phase(\"p\", #{ duration: 0.001 });\ns.run();\n", "block `bow` (id 1): polygon is not simple", 5),
        // a mesh far too fine
        ("s.block(\"b\", rect(0, 0.1, 1, 1), #{ material: \"stone\", size: 1e-7, thickness: 0.1 });\ns.fix(#{ body: \"base\" });\ns.phase(\"p\", #{ duration: 0.001 });\ns.run();\n", "triangles, past the limit", 5),
        // a misspelled stdlib option fails at the caller's line with the nearest key
        ("import \"bonds\" as bonds;\nbonds::running_bond(s, #{ x0: 0.0, y0: 0.0, length: 0.4, coursescourses: 2, unit_w: 0.2, unit_h: 0.05, material: \"stone\", size: 0.05, thickness: 0.1 });\n", "unknown option `coursescourses` (did you mean `courses`?)", 6),
        // a stdlib call without a required option
        ("import \"bonds\" as bonds;\nbonds::running_bond(s, #{ x0: 0.0, y0: 0.0, length: 0.4, unit_w: 0.2, unit_h: 0.05, material: \"stone\", size: 0.05, thickness: 0.1 });\n", "missing option `courses`", 6),
        // a misspelled key of a native function's options
        ("s.block(\"b\", rect(0, 0.1, 0.1, 0.1), #{ material: \"stone\", size: 0.05, thickness: 0.1, fidelty: \"elastic\" });\n", "did you mean `fidelity`?", 5),
        // two rectangles crossing as a "+" (no corner of either inside the other)
        ("s.block(\"h\", rect(0.0, 0.2, 0.3, 0.05), #{ material: \"stone\", size: 0.05, thickness: 0.1 });\ns.block(\"v\", rect(0.1, 0.1, 0.05, 0.3), #{ material: \"stone\", size: 0.05, thickness: 0.1 });\ns.fix(#{ body: \"base\" });\ns.phase(\"p\", #{ duration: 0.001 });\ns.run();\n", "blocks `h` and `v` overlap", 6),
        // a selection of a block that does not exist, printed as written, with the blocks
        ("s.fix(#{ body: \"nosuchbody\" });\ns.phase(\"p\", #{ duration: 0.001 });\ns.run();\n", "selection `#{ body: \"nosuchbody\" }` matches no node (there is no block `nosuchbody`; blocks: base)", 5),
        // a build error about a block made inside a stdlib function: the script's line, then
        // the module lines the call went through
        ("import \"bonds\" as bonds;\nbonds::running_bond(s, #{ x0: 0.0, y0: -0.02, length: 0.4, courses: 1, unit_w: 0.2, unit_h: 0.05, material: \"stone\", size: 0.05, thickness: 0.1 });\ns.fix(#{ body: \"base\" });\ns.phase(\"p\", #{ duration: 0.001 });\ns.run();\n", "overlap (through bonds.rhai:", 6),
        // a curved shape with a bad radius
        ("let c = circle(0, 0, -0.1);\n", "circle: `r` must be positive, got -0.1", 5),
        ("let v = ring_sector(0, 0, 1.0, 0.9, 0, 10);\n", "r_out 0.9 must exceed r_in 1", 5),
        // an endless loop stops at the operation limit, within seconds
        ("let i = 0;\nloop { i += 1; }\n", "limit of 1e8 operations (an endless loop?)", 6),
        // a block name used twice, at the second one
        ("s.block(\"base\", rect(0, 0.1, 0.1, 0.1), #{ material: \"stone\", size: 0.05, thickness: 0.1 });\n", "a block named `base` already exists", 5),
        // an error thrown inside a stdlib function: one line, the script's line first
        ("import \"materials\" as materials;\nmaterials::tu_eindhoven(s, \"J9D\", \"linear\");\n", "unknown TU Eindhoven wall \"J9D\" (J4D, J5D, J7D) (through materials.rhai:", 6),
        // a structured TU wall whose half units cannot match the beams' grid
        ("import \"typologies\" as walls;\nwalls::tu_eindhoven_wall(s, \"J4D\", \"linear\", [7, 2]);\n", "needs an even nx", 6),
        // crack lines: a bad choice in a bond, and a line off the mesh
        ("import \"bonds\" as bonds;\nbonds::running_bond(s, #{ x0: 0.0, y0: 0.0, length: 0.4, courses: 1, unit_w: 0.2, unit_h: 0.05, material: \"stone\", unit_grid: [4, 1], thickness: 0.1, unit_cracks: \"diagonal\" });\n", "unit_cracks is \"everywhere\" or \"middle\", not \"diagonal\"", 6),
        ("s.block(\"u\", rect(0, 0.1, 0.2, 0.1), #{ material: \"stone\", grid: [4, 2], thickness: 0.1, cracks: [[0.07, 0.1, 0.07, 0.2]] });\ns.phase(\"p\", #{ duration: 0.001 });\ns.run();\n", "the crack line (0.07, 0.1)–(0.07, 0.2) lies on no edge of its mesh", 5),
    ];
    for (k, (tail, needle, line)) in cases.iter().enumerate() {
        let (file, out) = write_script(&format!("usererr{k}"), &format!("{BASE}{tail}"));
        let o = fdem(&file, &out);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "case {k}: {err}");
        assert!(
            err.contains(needle),
            "case {k}: expected `{needle}` in {err}"
        );
        assert!(
            err.contains(&format!("{}:{line}:", file.display())),
            "case {k}: expected line {line} in {err}"
        );
        assert_eq!(
            err.trim_end().lines().count(),
            1,
            "case {k}: one line: {err}"
        );
    }
}

/// `fdem check` reports the model and draws it without running it.
#[test]
fn check_reports_counts_and_draws_the_mesh() {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let out = std::env::temp_dir().join(format!("fdem-check-{}", std::process::id()));
    let o = check(&root.join("scripts/pushover.rhai"), &out);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let text = String::from_utf8_lossy(&o.stdout);
    assert!(
        text.contains("23 blocks") && text.contains("bonded joints") && text.contains("limited by"),
        "{text}"
    );
    // the cost comes from steps timed on this machine, not from a formula
    assert!(text.contains("timed steps of the intact model"), "{text}");
    // the two steel beams never touch: their pair's penalty is lowered, and the crack
    // elements, not contact, set the step
    assert!(
        text.contains("limited by crack elements")
            && text
                .contains("contact penalty lowered so that contact does not set Δt: steel–steel ×"),
        "{text}"
    );
    let png = std::fs::read(out.join("mesh.png")).unwrap();
    assert_eq!(&png[1..4], b"PNG");
    assert!(
        !out.join("curve.csv").exists(),
        "check must not run the model"
    );
}

/// Two bonded grids whose vertices nearly meet (32 against 31 cells on 0.99 m) make
/// slivers; `fdem check` names the block of the thinnest, and a clean model gets no warning.
#[test]
fn sliver_triangles_are_reported_with_their_block() {
    let blocks = |nx_top: u32| {
        format!(
            r#"let s = scene();
s.material("stone", #{{ E: 10*GPa, nu: 0.2, density: 2500*kg_m3, ft: 3*MPa, GfI: 100*N_m, friction: 0.6, damping: 0.1 }});
s.block("base", rect(0, -0.05, 0.99, 0.05), #{{ material: "stone", fidelity: "elastic", grid: [32, 1], thickness: 0.1, group: "g" }});
s.block("top", rect(0, 0, 0.99, 0.05), #{{ material: "stone", fidelity: "elastic", grid: [{nx_top}, 1], thickness: 0.1, group: "g" }});
s.bond("g", "stone");
s.fix(#{{ body: "base" }});
s.phase("p", #{{ duration: 1e-4 }});
s.run();
"#
        )
    };
    for (nx, warned) in [(31, true), (32, false)] {
        let (file, out) = write_script(&format!("sliver{nx}"), &blocks(nx));
        let o = check(&file, &out);
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(o.status.success(), "{err}");
        assert_eq!(err.contains("sliver triangles"), warned, "[{nx}, 1]: {err}");
        if warned {
            assert!(
                err.contains("4 sliver triangles") && err.contains("in block `top`"),
                "{err}"
            );
        }
    }
}

/// Every shipped script runs through the real CLI (shortened to a few thousand steps).
#[test]
fn every_shipped_script_runs() {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let mut n = 0;
    for entry in std::fs::read_dir(root.join("scripts")).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_some_and(|e| e == "rhai") {
            let out =
                std::env::temp_dir().join(format!("fdem-scripts-{}-{}", std::process::id(), n));
            let o = super::run_fdem([
                "script",
                path.to_str().unwrap(),
                "--out",
                out.to_str().unwrap(),
                "--quiet",
                "--max-steps",
                "3000",
            ]);
            assert!(
                o.status.success(),
                "{}: {}",
                path.display(),
                String::from_utf8_lossy(&o.stderr)
            );
            assert!(
                out.join("curve.csv").exists() && out.join("summary.json").exists(),
                "{}",
                path.display()
            );
            n += 1;
        }
    }
    assert!(n >= 1);
}

/// A base following a ground-acceleration record moves by ½ a t²; a block dropped from
/// a ledge stops the run by the collapse condition when it reaches 0.5 m/s.
#[test]
fn ground_motion_and_collapse_end_condition() {
    let (file, out) = write_script(
        "ground",
        r#"
let s = scene();
s.material("stone", #{ E: 10*GPa, nu: 0.2, density: 2500*kg_m3, ft: 3*MPa, GfI: 100*N_m, friction: 0.8 });
s.block("base", rect(0, -0.05, 0.4, 0.05), #{ material: "stone", fidelity: "elastic", grid: [8, 1], thickness: 0.1 });
let quake = s.acceleration_csv("quake.csv", 1.0);
s.support(#{ nodes: #{ body: "base" }, x: #{ history: quake }, y: "fixed" });
s.measure("base_x_m", "displacement_x", #{ body: "base" });
s.phase("settle", #{ duration: 0.005 });
s.phase("shake", #{ duration: 0.015 });
s.run("shake");
let f = scene();
f.material("stone", #{ E: 10*GPa, nu: 0.2, density: 2500*kg_m3, ft: 3*MPa, GfI: 100*N_m });
f.block("ledge", rect(0, -0.05, 0.2, 0.05), #{ material: "stone", fidelity: "elastic", grid: [4, 1], thickness: 0.1 });
f.block("stone", rect(0.3, 0.0, 0.1, 0.1), #{ material: "stone", fidelity: "elastic", grid: [2, 2], thickness: 0.1 });
f.fix(#{ body: "ledge" });
f.gravity(g_earth);
f.phase("fall", #{ duration: 1.0, stop_when: [#{ collapse: 0.5 }] });
let r = f.run("fall");
print(`fell for ${r.steps * r.dt} s`);
"#,
    );
    // 2 m/s² for 10 ms, then nothing: x = ½ a t1² + a t1 (t − t1) at t = 20 ms; the
    // record spans the settle and shake phases and follows the analysis clock (a record
    // restarted with the shake phase would end at 0.375 mm instead of 0.300 mm)
    std::fs::write(
        file.parent().unwrap().join("quake.csv"),
        "time_s,acc_m_s2\n0,2\n0.01,2\n0.01001,0\n1,0\n",
    )
    .unwrap();
    let o = fdem(&file, &out);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let curve = std::fs::read_to_string(out.join("curve.csv")).unwrap();
    let header: Vec<&str> = curve.lines().next().unwrap().split(',').collect();
    let col = header.iter().position(|c| *c == "base_x_m").unwrap();
    let x: f64 = curve
        .lines()
        .last()
        .unwrap()
        .split(',')
        .nth(col)
        .unwrap()
        .parse()
        .unwrap();
    let expect = 0.5 * 2.0 * 0.01f64.powi(2) + 2.0 * 0.01 * 0.01;
    assert!(
        (x / expect - 1.0).abs() < 0.01,
        "base moved {x} m, expected {expect} m"
    );
    let text = String::from_utf8_lossy(&o.stdout);
    let t: f64 = text
        .split("fell for ")
        .nth(1)
        .unwrap()
        .split(' ')
        .next()
        .unwrap()
        .parse()
        .unwrap();
    assert!(
        (t / (0.5 / 9.81) - 1.0).abs() < 0.02,
        "fell for {t} s, expected {} s",
        0.5 / 9.81
    );
}

/// docs/dsl.md is the output of `fdem api`, and every registered function is documented,
/// with its parameters named.
#[test]
fn dsl_reference_is_generated_and_complete() {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let documented: Vec<&str> = fdem::script::API_DOCS.iter().map(|d| d.0).collect();
    for name in fdem::script::registered_names() {
        assert!(
            documented.contains(&name.as_str()),
            "`{name}` is registered but not documented in API_DOCS"
        );
    }
    let names = fdem::script::registered_names();
    for d in &documented {
        assert!(
            names.iter().any(|n| n == d),
            "`{d}` is documented but not registered"
        );
    }
    let fresh = fdem::script::api_markdown();
    // every parameter has a name and a unit or type in the reference
    for line in fresh
        .lines()
        .filter(|l| l.starts_with("- `") && !l.contains("::"))
    {
        assert!(!line.contains("_:"), "a parameter without a name: {line}");
    }
    let file = std::fs::read_to_string(root.join("docs/dsl.md")).unwrap();
    assert!(
        file == fresh,
        "docs/dsl.md is stale: run `cargo run --release -- api > docs/dsl.md`"
    );
}

/// The operation limit stops a runaway script with its line; --max-operations sets it.
#[test]
fn operation_limit_is_enforced_and_adjustable() {
    let (file, out) = write_script(
        "runaway",
        "let s = scene();\nlet i = 0;\nloop { i += 1; }\n",
    );
    let o = super::run_fdem([
        "script",
        file.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--quiet",
        "--max-operations",
        "10000",
    ]);
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("operations") && err.contains(":3:"), "{err}");
}

/// Courses are selected by the bonds' block names.
#[test]
fn courses_are_selected_by_name_prefix() {
    let body = r#"import "bonds" as bonds;
let s = scene();
s.material("brick", #{ E: 7.5e9, density: 1800, ft: 2e6, GfI: 80 });
bonds::running_bond(s, #{ x0: 0.0, y0: 0.0, length: 0.44, courses: 3, unit_w: 0.22, unit_h: 0.062,
                          material: "brick", size: 0.04, thickness: 0.1, group: "w", prefix: "b" });
s.bond("w", "brick");
s.fix(#{ name_prefix: "bc0u" });
s.measure("top_course_m", "displacement_y", #{ name_prefix: "bc2u" });
s.phase("p", #{ duration: 0.0005 });
s.run();
s.measure("nothing_m", "displacement_y", #{ name_prefix: "bc9u" });
s.run("again");
"#;
    let (file, out) = write_script("courses", body);
    let o = fdem(&file, &out);
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(out.join("curve.csv").exists(), "the first run went through");
    assert!(
        // at the s.measure line that made the empty selection, not at the second run
        err.contains("matches no node") && err.contains(":11:"),
        "{err}"
    );
}

/// `fdem bench --repeat` alternates the thread counts and reports best and median of each.
#[test]
fn repeated_bench_reports_best_and_median_per_thread_count() {
    let o = super::run_fdem([
        "bench",
        "--size",
        "6",
        "--steps",
        "100",
        "--repeat",
        "2",
        "--thread-counts",
        "1,2",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let text = String::from_utf8_lossy(&o.stdout);
    let runs: Vec<&str> = text
        .lines()
        .filter(|l| l.trim_start().starts_with("run "))
        .collect();
    assert_eq!(runs.len(), 4, "{text}");
    assert!(
        runs[0].contains("1 threads") && runs[1].contains("2 threads"),
        "{text}"
    );
    assert!(
        text.contains("1 threads: best") && text.contains("x 1 threads"),
        "{text}"
    );
    let rate: f64 = text.lines().last().unwrap().trim().parse().unwrap();
    assert!(rate > 0.0, "{text}");
    // a thread count of zero is refused by the command line
    let o = super::run_fdem(["bench", "--thread-counts", "0"]);
    assert_eq!(o.status.code(), Some(2));
    // and so are the options a repeated run would ignore
    let o = super::run_fdem(["bench", "--repeat", "2", "--stages"]);
    assert_eq!(o.status.code(), Some(2));
}

/// `fdem bench` runs the reference scene and ends with its triangle-steps per second.
#[test]
fn bench_prints_its_rate_last() {
    let o = super::run_fdem(["bench", "--size", "10", "--steps", "200"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let text = String::from_utf8_lossy(&o.stdout);
    let rate: f64 = text.lines().last().unwrap().trim().parse().unwrap();
    assert!(rate > 0.0 && text.contains("220 triangles"), "{text}");
    // a case that is not a shipped script is refused in one line
    let o = super::run_fdem(["bench", "--case", "no_such_wall"]);
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("no_such_wall") && err.lines().count() == 1,
        "{err}"
    );
}

/// Curved outlines are flattened within their tolerance: a circle's area falls short of
/// π r² by less than its perimeter times the tolerance, and a round stone on a base meshes
/// and runs.
#[test]
fn curved_shapes_keep_their_area_and_run() {
    let tail = "let a = circle(0, 0, 0.1).area;\nlet b = circle(0, 0, 0.1, 1e-3).area;\nlet q = rounded_polygon([[0, 0], [1, 0], [1, 1], [0, 1]]).area;\nprint(`areas ${a} ${b}`);\nprint(`rounded square ${q}`);\ns.block(\"pebble\", circle(0.2, 0.1001, 0.1), #{ material: \"stone\", size: 0.03, thickness: 0.1 });\ns.block(\"v\", ring_sector(0.2, 0.0, 0.4, 0.5, 60, 80), #{ material: \"stone\", size: 0.03, thickness: 0.1 });\ns.fix(#{ body: \"base\" });\ns.gravity(g_earth);\ns.phase(\"drop\", #{ duration: 2e-3 });\ns.run();\n";
    let (file, out) = write_script("curves", &format!("{BASE}{tail}"));
    let o = fdem(&file, &out);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let text = String::from_utf8_lossy(&o.stdout);
    let line = text.lines().find(|l| l.starts_with("areas")).unwrap();
    let v: Vec<f64> = line
        .split(' ')
        .skip(1)
        .map(|x| x.parse().unwrap())
        .collect();
    let exact = std::f64::consts::PI * 0.01;
    let perimeter = 2.0 * std::f64::consts::PI * 0.1;
    for (area, tol) in v.iter().zip([2e-4, 1e-3]) {
        let short = exact - area;
        assert!(
            short > 0.0 && short < perimeter * tol,
            "area {area}, tolerance {tol}"
        );
    }
    assert!(v[1] < v[0], "a coarser tolerance loses more area");
    // a unit square with Bézier corners: 5/6, less what the 0.2 mm flattening cuts off
    let line = text
        .lines()
        .find(|l| l.starts_with("rounded square"))
        .unwrap();
    let q: f64 = line.rsplit(' ').next().unwrap().parse().unwrap();
    assert!(q <= 5.0 / 6.0 && q > 5.0 / 6.0 - 8e-4, "{q}");
}

/// summary.json splits the crack elements into those inside units and the mortar joints
/// between bonded blocks, with the same numbers `fdem check` prints.
#[test]
fn summary_counts_mortar_joints_and_unit_crack_elements() {
    let tail = "s.block(\"a\", rect(0, 0, 0.2, 0.1), #{ material: \"stone\", grid: [2, 1], thickness: 0.1, group: \"g\" });\ns.block(\"b\", rect(0.2, 0, 0.2, 0.1), #{ material: \"stone\", grid: [2, 1], thickness: 0.1, group: \"g\" });\ns.bond(\"g\", \"stone\");\ns.fix(#{ body: \"base\" });\ns.phase(\"p\", #{ duration: 1e-5 });\ns.run();\n";
    let (file, out) = write_script("joint_counts", &format!("{BASE}{tail}"));
    let o = fdem(&file, &out);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let s: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    let n = |k: &str| s[k].as_u64().unwrap();
    // two 2 x 1 grids: 3 internal edges each inside the units; the shared edge of the two
    // blocks is split by the grid into 1 joint
    assert_eq!(n("crack_elements_in_units"), 6, "{s}");
    assert_eq!(n("mortar_joints"), 1, "{s}");
    assert_eq!(n("interface_elements"), n("mortar_joints"));
    assert_eq!(
        n("crack_elements"),
        n("crack_elements_in_units") + n("mortar_joints")
    );
    let c = check(&file, &out);
    let text = String::from_utf8_lossy(&c.stdout);
    assert!(
        text.contains("6 crack elements in units, 1 bonded joints"),
        "{text}"
    );
}

/// The large façade (studies/scenes/large_facade.rhai) repeats its storeys and bays: on
/// a coarse grid, each storey adds the same blocks and triangles, and so does each bay.
#[test]
fn the_large_facade_repeats_its_storeys_and_bays() {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let scene = root.join("studies/scenes/large_facade.rhai");
    let count = |storeys: i64, bays: i64| -> (u64, u64) {
        let out = std::env::temp_dir().join(format!(
            "fdem-large-{}-{storeys}-{bays}",
            std::process::id()
        ));
        let o = super::run_fdem([
            "check",
            scene.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
            "--set",
            &format!("storeys={storeys}"),
            "--set",
            &format!("bays={bays}"),
            "--set",
            "mesh=[2, 1]",
        ]);
        let text = String::from_utf8_lossy(&o.stdout).to_string();
        assert!(
            o.status.success(),
            "{text}{}",
            String::from_utf8_lossy(&o.stderr)
        );
        let field = |unit: &str| -> u64 {
            let line = text.lines().find(|l| l.contains(" blocks, ")).unwrap();
            let at = line.find(unit).unwrap();
            line[..at].rsplit(' ').next().unwrap().parse().unwrap()
        };
        (field(" blocks"), field(" triangles"))
    };
    let (b1, t1) = count(1, 1);
    let (b2, t2) = count(2, 1);
    let (b3, t3) = count(3, 1);
    assert_eq!((b3 - b2, t3 - t2), (b2 - b1, t2 - t1));
    let (_, t12) = count(1, 2);
    let (_, t13) = count(1, 3);
    assert_eq!(t13 - t12, t12 - t1);
    assert!(t2 > t1 && t12 > t1, "{t1} {t2} {t12}");
}
