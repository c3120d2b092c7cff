//! Recording to MCAP and replaying: round trip, pictures, corrupt files.
use std::path::PathBuf;

fn record(name: &str, extra: &[&str]) -> (PathBuf, PathBuf, std::process::Output) {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let dir = std::env::temp_dir().join(format!("fdem-rec-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let mcap = dir.join("run.mcap");
    let mut args = vec![
        "script".to_string(),
        root.join("scripts/pushover.rhai").display().to_string(),
        "--out".into(),
        dir.join("out").display().to_string(),
        "--quiet".into(),
        "--mcap".into(),
        mcap.display().to_string(),
    ];
    if !extra.contains(&"--fps") {
        args.extend(["--every".into(), "2".into()]);
    }
    args.extend(extra.iter().map(|s| s.to_string()));
    let o = super::run_fdem(&args);
    (dir, mcap, o)
}

/// A stone block on a held elastic base under gravity (lines 1–7 of a script; the
/// tests add the phase and the runs).
const STONE_ON_BASE: &str = r#"
let s = scene();
s.material("stone", #{ E: 10*GPa, nu: 0.2, density: 2500*kg_m3, ft: 3*MPa, GfI: 100*N_m });
s.block("base", rect(0, -0.05, 0.4, 0.05), #{ material: "stone", fidelity: "elastic", grid: [8, 1], thickness: 0.1 });
s.block("stone", rect(0.1, 0, 0.2, 0.1), #{ material: "stone", size: 40*mm, thickness: 0.1 });
s.fix(#{ body: "base" });
s.gravity(g_earth);
"#;

/// What is written reads back: topology, frames and the curve rows, equal to curve.csv.
#[test]
fn recording_round_trip() {
    let (dir, mcap, o) = record("trip", &["--max-steps", "20000"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let rec = fdem::record::read_recording(&mcap).unwrap();
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("out/summary.json")).unwrap())
            .unwrap();
    assert_eq!(
        rec.topology.nodes.len() as u64,
        summary["nodes"].as_u64().unwrap()
    );
    assert_eq!(
        rec.topology.joints.len() as u64,
        summary["crack_elements"].as_u64().unwrap()
    );
    assert!(rec.frames.len() >= 3, "{} frames", rec.frames.len());
    assert!(rec
        .frames
        .iter()
        .all(|f| f.x_m.len() == 2 * rec.topology.nodes.len()));
    // stresses: the pre-compression of 0.3 MPa shows in σy of the units
    let last = rec.frames.last().unwrap();
    assert_eq!(last.stress_pa.len(), 3 * rec.topology.triangles.len());
    assert_eq!(last.compression_strain.len(), rec.topology.triangles.len());
    let sy: Vec<f32> = last.stress_pa.chunks(3).map(|s| s[1]).collect();
    let mean_sy = sy.iter().sum::<f32>() / sy.len() as f32;
    assert!(mean_sy < -1.0e5 && mean_sy > -1.0e6, "mean σy {mean_sy} Pa");
    // the scalar rows are the curve's rows
    let curve = std::fs::read_to_string(dir.join("out/curve.csv")).unwrap();
    let header: Vec<&str> = curve.lines().next().unwrap().split(',').collect();
    let ci = header.iter().position(|c| *c == "force_N").unwrap();
    let from_csv: Vec<f64> = curve
        .lines()
        .skip(1)
        .map(|l| l.split(',').nth(ci).unwrap().parse().unwrap())
        .collect();
    let from_rec = rec.column("force_N").unwrap();
    assert_eq!(from_csv.len(), from_rec.len());
    for (a, b) in from_csv.iter().zip(&from_rec) {
        assert!((a - b).abs() <= 1e-8 * a.abs().max(1.0), "{a} vs {b}");
    }
    // the last frame is the final state
    assert_eq!(last.step, summary["steps"].as_u64().unwrap());
    // replay draws pictures and exports the scalars
    let png = dir.join("png");
    let r = super::run_fdem([
        "replay",
        mcap.to_str().unwrap(),
        "--png",
        png.to_str().unwrap(),
        "--at",
        "1ms,12000",
    ]);
    assert!(r.status.success(), "{}", String::from_utf8_lossy(&r.stderr));
    assert_eq!(std::fs::read_dir(&png).unwrap().count(), 2);
    // VTK: one file per frame, each consistent in its counts
    let vtk = dir.join("vtk");
    let r = super::run_fdem([
        "replay",
        mcap.to_str().unwrap(),
        "--vtk",
        vtk.to_str().unwrap(),
    ]);
    assert!(r.status.success(), "{}", String::from_utf8_lossy(&r.stderr));
    let pvd = std::fs::read_to_string(vtk.join("series.pvd")).unwrap();
    assert_eq!(pvd.matches("<DataSet").count(), rec.frames.len());
    let name = format!("frame_{:08}.vtu", last.step);
    let vtu = std::fs::read_to_string(vtk.join(name)).unwrap();
    let cells = rec.topology.triangles.len() + last.broken.len();
    assert!(vtu.contains(&format!(
        "NumberOfPoints=\"{}\" NumberOfCells=\"{cells}\"",
        rec.topology.nodes.len()
    )));
    let types = vtu
        .split("Name=\"types\" format=\"ascii\">")
        .nth(1)
        .unwrap()
        .split("</DataArray>")
        .next()
        .unwrap();
    assert_eq!(types.split_whitespace().count(), cells);
}

/// A truncated or foreign file is a clear error, never a panic.
#[test]
fn corrupt_recordings_are_errors() {
    let (dir, mcap, o) = record("corrupt", &["--max-steps", "3000"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let bytes = std::fs::read(&mcap).unwrap();
    let cut = dir.join("cut.mcap");
    std::fs::write(&cut, &bytes[..bytes.len() / 2]).unwrap();
    let junk = dir.join("junk.mcap");
    std::fs::write(&junk, b"this is not an mcap file").unwrap();
    for f in [&cut, &junk] {
        let r = super::run_fdem(["replay", f.to_str().unwrap(), "--summary"]);
        assert_eq!(r.status.code(), Some(2), "{}", f.display());
        let err = String::from_utf8_lossy(&r.stderr);
        assert!(
            err.contains("not a readable fdem recording") && !err.contains("panicked"),
            "{err}"
        );
    }
}

/// An unwritable recording path fails before the run starts.
#[test]
fn unwritable_recording_fails_early() {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let o = super::run_fdem([
        "script",
        root.join("scripts/pushover.rhai").to_str().unwrap(),
        "--quiet",
        "--mcap",
        "/nonexistent/dir/run.mcap",
    ]);
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("/nonexistent/dir/run.mcap"), "{err}");
}

/// A script can record its own runs, inside the output folder only.
#[test]
fn scripts_record_their_runs() {
    let dir = std::env::temp_dir().join(format!("fdem-rec-{}-script", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let body = format!(
        "{STONE_ON_BASE}{}",
        r#"s.phase("settle", #{ duration: 2*ms, mass_damping: 300.0 });
s.run(#{ name: "first", mcap: "first.mcap", every: 2 });
s.run(#{ name: "escape", mcap: "../escape.mcap" });
"#
    );
    let file = dir.join("rec.rhai");
    std::fs::write(&file, body).unwrap();
    let out = dir.join("out");
    let o = super::run_fdem([
        "script",
        file.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--quiet",
    ]);
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("inside the output folder") && err.contains(":10:"),
        "{err}"
    );
    let rec = fdem::record::read_recording(&out.join("first.mcap")).unwrap();
    assert!(rec.frames.len() >= 2 && !rec.rows.is_empty());
    assert!(!dir.join("escape.mcap").exists());
}

/// Rerun files, live and converted from MCAP; `--fps` bounds the frame count.
#[cfg(feature = "rerun")]
#[test]
fn rrd_live_and_replayed() {
    let dir = std::env::temp_dir().join(format!("fdem-rec-{}-rrd", std::process::id()));
    let live = dir.join("live.rrd");
    std::fs::create_dir_all(&dir).unwrap();
    let (_, mcap, o) = record(
        "rrd",
        &[
            "--max-steps",
            "20000",
            "--rrd",
            live.to_str().unwrap(),
            "--fps",
            "4000",
        ],
    );
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let rec = fdem::record::read_recording(&mcap).unwrap();
    // 20,000 steps of the pushover's Δt: at most 4000 frames per simulated second, plus
    // the first and the last
    let span = rec.frames.last().unwrap().time_s - rec.frames[0].time_s;
    assert!(
        rec.frames.len() as f64 <= span * 4000.0 + 2.0 && rec.frames.len() >= 3,
        "{} frames over {span} s",
        rec.frames.len()
    );
    let converted = dir.join("converted.rrd");
    let o = super::run_fdem([
        "replay",
        mcap.to_str().unwrap(),
        "--rrd",
        converted.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    for f in [&live, &converted] {
        let bytes = std::fs::read(f).unwrap();
        assert!(
            bytes.len() > 10_000,
            "{}: {} bytes",
            f.display(),
            bytes.len()
        );
        assert_eq!(&bytes[..4], b"RRF2", "{} is not an .rrd file", f.display());
    }
    // an unwritable .rrd fails before the run
    let o = super::run_fdem([
        "script",
        "scripts/pushover.rhai",
        "--quiet",
        "--rrd",
        "/nonexistent/dir/run.rrd",
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("/nonexistent/dir/run.rrd"));
}

/// Frames carry the contact force on every node: a settled stone's contacts carry its
/// weight, and the base takes the opposite force.
#[test]
fn frames_record_contact_forces() {
    let dir = std::env::temp_dir().join(format!("fdem-rec-{}-contact", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let body = format!(
        "{STONE_ON_BASE}{}",
        r#"s.phase("settle", #{ duration: 30*ms, mass_damping: 400.0 });
s.run();
"#
    );
    let file = dir.join("contact.rhai");
    std::fs::write(&file, body).unwrap();
    let mcap = dir.join("run.mcap");
    let o = super::run_fdem([
        "script",
        file.to_str().unwrap(),
        "--out",
        dir.join("out").to_str().unwrap(),
        "--quiet",
        "--mcap",
        mcap.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let rec = fdem::record::read_recording(&mcap).unwrap();
    let t = &rec.topology;
    let stone = t.bodies.iter().position(|b| b.name == "stone").unwrap() as u32;
    let mut of_stone = vec![false; t.nodes.len()];
    for (tri, &b) in t.triangles.iter().zip(&t.tri_body) {
        if b == stone {
            tri.iter().for_each(|&n| of_stone[n as usize] = true);
        }
    }
    let f = rec.frames.last().unwrap();
    assert_eq!(2 * f.contact_nodes.len(), f.contact_n.len());
    let (mut up_stone, mut total) = (0.0, 0.0);
    for (k, &n) in f.contact_nodes.iter().enumerate() {
        let fy = f.contact_n[2 * k + 1] as f64;
        total += fy;
        if of_stone[n as usize] {
            up_stone += fy;
        }
    }
    let weight = 2500.0 * 0.2 * 0.1 * 0.1 * 9.81;
    assert!(
        (up_stone / weight - 1.0).abs() < 0.05,
        "contacts carry {up_stone:.3} N of the stone's {weight:.3} N"
    );
    assert!(
        total.abs() < 1e-3 * weight,
        "action and reaction: {total:.3e} N"
    );
}

/// Runs `cmd` quietly; whether it succeeded.
fn quiet(cmd: &mut std::process::Command) -> bool {
    cmd.stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::null())
        .status()
        .is_ok_and(|s| s.success())
}

/// Foxglove's 3D panel draws the recording: every `/foxglove/scene` message, read with the
/// Python `mcap` package, validates against Foxglove's published JSON schema of
/// `foxglove.SceneUpdate` (from the npm registry's @foxglove/schemas). The readers are
/// installed into a virtual environment under the build folder; without python3, pip,
/// npm or node the test says so and passes without checking.
#[test]
fn foxglove_scenes_validate_against_the_published_schema() {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let target = PathBuf::from(env!("CARGO_BIN_EXE_fdem"))
        .parent()
        .unwrap()
        .to_path_buf();
    let venv = target.join("py-foxglove");
    let python = venv.join("bin/python");
    let imports =
        || quiet(std::process::Command::new(&python).args(["-c", "import mcap, jsonschema"]));
    let ready = imports()
        || (quiet(
            std::process::Command::new("python3")
                .args(["-m", "venv"])
                .arg(&venv),
        ) && quiet(
            // bounded, so that a machine without PyPI skips within minutes
            std::process::Command::new("timeout")
                .arg("180")
                .arg(venv.join("bin/pip"))
                .args([
                    "install",
                    "--quiet",
                    "--timeout",
                    "20",
                    "--retries",
                    "1",
                    "mcap>=1.2",
                    "jsonschema>=4",
                ]),
        ) && imports());
    let schema = target.join("foxglove-SceneUpdate.json");
    let have_schema = schema.exists()
        || quiet(
            std::process::Command::new("bash")
                .arg(root.join("tests/python/foxglove_schema.sh"))
                .arg(&schema),
        );
    if !(ready && have_schema) {
        let _ = std::fs::remove_file(&schema);
        eprintln!("skipped: could not install the Python mcap/jsonschema packages or fetch @foxglove/schemas");
        return;
    }
    let (dir, mcap, o) = record("foxglove", &["--max-steps", "20000"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let check = std::process::Command::new(&python)
        .arg(root.join("tests/python/check_foxglove.py"))
        .arg(&mcap)
        .arg(&schema)
        .output()
        .unwrap();
    let out = String::from_utf8_lossy(&check.stdout);
    assert!(
        check.status.success(),
        "{out}{}",
        String::from_utf8_lossy(&check.stderr)
    );
    assert!(out.contains("valid against"), "{out}");
    let _ = std::fs::remove_dir_all(&dir);
}
