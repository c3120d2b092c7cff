//! `fdem study` through the binary: cases in parallel, reuse after a kill, and bad
//! declarations refused before any case runs.
use std::path::{Path, PathBuf};

/// A block pushed along a rigid base by a fraction `push` of its weight, with friction
/// `mu`; it slides when `push > mu`. `duration` sets how long a case runs.
fn scene(duration: f64) -> String {
    format!(
        r#"
let mu = param("mu", 0.6);
let push = param("push", 0.5);
let s = scene();
s.material("stone", #{{ E: 1*GPa, nu: 0.2, density: 2000*kg_m3, ft: 3*MPa, GfI: 100*N_m, friction: mu }});
s.block("base", rect(-0.3, -0.05, 0.6, 0.05), #{{ material: "stone", fidelity: "rigid", grid: [6, 1], thickness: 0.1 }});
s.block("stone", rect(-0.05, 0.0, 0.1, 0.05), #{{ material: "stone", fidelity: "rigid", grid: [2, 1], thickness: 0.1 }});
s.fix(#{{ body: "base" }});
s.gravity(g_earth);
let f = s.force(#{{ body: "stone" }}, push * 0.1 * 0.05 * 0.1 * 2000 * g_earth, 0);
s.measure("slide_m", "displacement_x", #{{ body: "stone" }});
s.phase("settle", #{{ duration: 0.02, mass_damping: 200.0 }});
s.phase("push", #{{ duration: {duration}, ramp: [#{{ load: f, to: 1.0, over: 0.001 }}] }});
s.run();
"#
    )
}

/// The reduction: a table of the slides, and the slide of the first case at 0.1 s.
const REDUCE: &str = r#"
fn reduce(r) {
    r.write("page.md", table([["mu", r.param("mu")], ["push", r.param("push")], ["slide (m)", r.peak("slide_m")]]));
}
"#;

/// A folder with `scene.rhai` and `name.rhai` (the study `body`).
fn study(name: &str, duration: f64, body: &str) -> (PathBuf, PathBuf) {
    let dir = std::env::temp_dir().join(format!("fdem-study-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join("scene.rhai"), scene(duration)).unwrap();
    let file = dir.join(format!("{name}.rhai"));
    std::fs::write(&file, body).unwrap();
    (file, dir.join("out"))
}

fn args<'a>(file: &'a Path, out: &'a Path, more: &[&'a str]) -> Vec<&'a str> {
    let mut a = vec![
        "study",
        file.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--quiet",
    ];
    a.extend_from_slice(more);
    a
}

/// results.csv without the wall-time column (the only one a rerun may change).
fn results(out: &Path) -> Vec<Vec<String>> {
    let mut reader = csv::ReaderBuilder::new()
        .has_headers(false)
        .from_path(out.join("results.csv"))
        .unwrap();
    let rows: Vec<Vec<String>> = reader
        .records()
        .map(|r| r.unwrap().iter().map(String::from).collect())
        .collect();
    let wall = rows[0].iter().position(|h| h == "wall_time_s").unwrap();
    rows.into_iter()
        .map(|mut r| {
            r.remove(wall);
            r
        })
        .collect()
}

const GRID: &str =
    "let st = study(\"scene.rhai\");\nst.grid(#{ mu: [0.3, 0.6], push: [0.2, 0.45, 0.7] });\n";

/// Six cases at `--jobs 1` and `--jobs 2` give the same results.csv, with the slides
/// Coulomb's law expects: none below μ, some above; and the reduction's page.
#[test]
fn a_grid_gives_the_same_results_for_any_jobs() {
    let (file, out1) = study("jobs", 0.1, &format!("{GRID}{REDUCE}"));
    let out2 = out1.with_file_name("out2");
    for (out, jobs) in [(&out1, "1"), (&out2, "2")] {
        let o = super::run_fdem(args(&file, out, &["--jobs", jobs]));
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    }
    let (r1, r2) = (results(&out1), results(&out2));
    assert_eq!(r1, r2);
    assert_eq!(r1.len(), 7);
    let col = |h: &str| r1[0].iter().position(|c| c == h).unwrap();
    let (mu, push, slide) = (col("mu"), col("push"), col("peak slide_m"));
    for r in &r1[1..] {
        let (mu, push, s): (f64, f64, f64) = (
            r[mu].parse().unwrap(),
            r[push].parse().unwrap(),
            r[slide].parse().unwrap(),
        );
        if push < mu {
            assert!(s.abs() < 1e-6, "μ {mu}, push {push}: slid {s} m");
        } else {
            assert!(s > 1e-3, "μ {mu}, push {push}: slid only {s} m");
        }
    }
    let page = std::fs::read_to_string(out1.join("page.md")).unwrap();
    assert!(page.starts_with("| mu | push | slide (m) |"), "{page}");
    assert_eq!(page.lines().count(), 8, "{page}");
}

/// The reductions beyond peaks, on one sliding block: the smoothed value of the slide at
/// a time against Newton's x = (push − μ) g t²/2, the summary's Δt ratio and warnings,
/// the inertia of the push (kinetic over stored energy: a sliding block is all kinetic,
/// so the run warns that it is not quasi-static),
/// the Pareto front; a label the scene does not see; a summary key no run has is an
/// error naming it.
#[test]
fn the_reductions_read_curves_and_summaries() {
    let body = r#"let st = study("scene.rhai");
st.add(#{ mu: 0.3, push: 0.7, _label: "sliding" });
fn reduce(r) {
    r.write("label.txt", r.param("_label")[0]);
    let at = r.value_at("slide_m", "time_s", 0.07);
    let ratio = r.summary("dt_over_dt_crit");
    let warnings = r.summary("warnings");
    let kinetic = r.kinetic_ratio(1);
    let ringing = r.ringing("slide_m", "time_s", 1);
    let front = pareto([1.0, 2.0, 3.0, 2.5], [3.0, 2.0, 1.0, 2.5]);
    r.write("helpers.txt", `${at[0]} ${ratio[0]} ${warnings[0].len()} ${kinetic[0]} ${ringing[0]} ${front}`);
    r.write("warnings.txt", warnings[0][0]);
}
"#;
    let (file, out) = study("helpers", 0.1, body);
    let o = super::run_fdem(args(&file, &out, &[]));
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let text = std::fs::read_to_string(out.join("helpers.txt")).unwrap();
    let v: Vec<&str> = text.split(' ').collect();
    let num = |k: usize| v[k].parse::<f64>().unwrap();
    // the push starts after the 0.02 s settling, ramped over 1 ms (half of it lost)
    let t = 0.07 - 0.02 - 0.0005;
    let newton = 0.5 * (0.7 - 0.3) * 9.81 * t * t;
    assert!(
        (num(0) / newton - 1.0).abs() < 0.03,
        "slide {} against {newton}",
        v[0]
    );
    assert!(num(1) > 0.0 && num(1) <= 1.0, "dt ratio {}", v[1]);
    // its one warning: the push is not quasi-static (the block slides)
    let warning = std::fs::read_to_string(out.join("warnings.txt")).unwrap();
    assert!(
        v[2] == "1" && warning.contains("kinetic energy"),
        "{text} {warning}"
    );
    assert!(num(3) > 1.0, "kinetic over stored {}", v[3]);
    assert!(num(4) >= 0.0, "ringing {}", v[4]);
    assert_eq!(v[5..].join(" "), "[true, true, true, false]", "{text}");
    // a label (a name starting with `_`) is the study's, not the scene's: relabelled,
    // the case is the same one and is read back
    assert_eq!(
        std::fs::read_to_string(out.join("label.txt")).unwrap(),
        "sliding"
    );
    let marker = std::fs::read_dir(out.join("cases"))
        .unwrap()
        .next()
        .unwrap()
        .unwrap()
        .path()
        .join("case.json");
    let when = std::fs::metadata(&marker).unwrap().modified().unwrap();
    let relabelled = file.with_file_name("relabelled.rhai");
    std::fs::write(&relabelled, body.replace("\"sliding\"", "\"renamed\"")).unwrap();
    let o = super::run_fdem(args(&relabelled, &out, &["--reuse"]));
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert_eq!(
        std::fs::read_to_string(out.join("label.txt")).unwrap(),
        "renamed"
    );
    assert_eq!(
        std::fs::metadata(&marker).unwrap().modified().unwrap(),
        when
    );
    refused_on_reuse(
        &file,
        &body.replace("\"dt_over_dt_crit\"", "\"dt_over\""),
        &out,
        "no run's summary.json has `dt_over`",
    );
}

/// The page helpers and the labels that change how a case runs: `_record` leaves a
/// recording that `render` draws, `_run` reads a scene's later run (here a block that
/// stays put, then the named run that slides) with both runs' wall times; charts,
/// tables beside the study, included text and fixed decimals, into `--pages`.
#[test]
fn pages_recordings_and_named_runs() {
    let body = r#"let st = study("scene.rhai");
st.add(#{ mu: 0.3, push: 0.7, _record: true });
let two = study("two.rhai");
two.add(#{ push: 0.7, _run: "analysis" });
fn reduce(r) {
    r.render(0, "img/last.png");
    r.render(0, "img/early.png", 0.001);
    let refs = read_table("ref.csv");
    let slide = r.value_near("slide_m", "time_s", 0.07);
    let at = r.smoothed_peak_at("slide_m", "slide_m");
    r.scatter("img/points.png", #{ title: "t", x_axis: "x", y_axis: "y", labels: ["a", "b"], x: [1.0, 2.0], y: [0.5, 0.0], hollow: [false, true],
        threshold: #{ label: "limit", y: 0.4 } });
    r.pareto_chart("img/front.png", #{ title: "t", quantity: "slide", labels: ["a", "b"], cost: r.wall_time(), error: [1.0, 2.0] });
    r.compare_chart("img/curves.png", #{ title: "t", x: "t (s)", y: "x (m)", bands: [#{ label: refs.what[0], low: refs.low[0], high: refs.high[0] }],
        curves: [#{ label: "slide", x: r.column(0, "time_s"), y: r.column(0, "slide_m") }] });
    r.write("page.md", include("notes.md") + `${slide[0]} ${slide[1]} ${at[0]} ${r.crack_sequence(0).len()} ${fixed(-0.5, 1)} ${signed(3.14159, 2)} ${r.scene()} ${r.sets()[1]}`);
}
"#;
    let (file, out) = study("pages", 0.1, body);
    let dir = file.parent().unwrap();
    // the first run pushes with a tenth of the weight (the block holds), the named one
    // with the case's push (it slides)
    let two = scene(0.1).replace("push * 0.1 * 0.05", "0.1 * 0.1 * 0.05")
        + scene(0.1)
            .replace("s.run();", "s.run(\"analysis\");")
            .as_str();
    std::fs::write(dir.join("two.rhai"), two).unwrap();
    std::fs::write(
        dir.join("ref.csv"),
        "# a reference\nwhat,low,high\nband,0.01,0.02\n",
    )
    .unwrap();
    std::fs::write(dir.join("notes.md"), "notes: ").unwrap();
    let pages = dir.join("pages");
    let o = super::run_fdem(args(&file, &out, &["--pages", pages.to_str().unwrap()]));
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    for png in ["last", "early", "points", "front", "curves"] {
        let p = pages.join("img").join(format!("{png}.png"));
        assert!(
            std::fs::metadata(&p)
                .map(|m| m.len() > 1000)
                .unwrap_or(false),
            "{png}"
        );
    }
    let text = std::fs::read_to_string(pages.join("page.md")).unwrap();
    let v: Vec<&str> = text.trim_start_matches("notes: ").split(' ').collect();
    let num = |k: usize| v[k].parse::<f64>().unwrap();
    let t = 0.07 - 0.02 - 0.0005;
    let newton = 0.5 * (0.7 - 0.6) * 9.81 * t * t;
    // case 0 at μ = 0.3; case 1's named run at the scene's μ = 0.6, sliding with 0.1 g
    assert!((num(0) / (newton * 4.0) - 1.0).abs() < 0.03, "{text}");
    assert!((num(1) / newton - 1.0).abs() < 0.05, "{text}");
    assert!(num(2) > 0.0, "{text}");
    assert_eq!(&v[3..6], ["0", "-0.5", "+3.14"], "{text}");
    assert!(
        text.contains("[\"scene\", \"two\"] --set push=0.7"),
        "{text}"
    );
    let first = out
        .join("cases")
        .read_dir()
        .unwrap()
        .map(|e| e.unwrap().path());
    let mut timed = vec![];
    for d in first {
        if d.join("analysis").exists() {
            let wall = |p: &Path| -> f64 {
                let v: serde_json::Value =
                    serde_json::from_str(&std::fs::read_to_string(p.join("summary.json")).unwrap())
                        .unwrap();
                v["wall_time_s"].as_f64().unwrap()
            };
            timed.push(wall(&d) + wall(&d.join("analysis")));
        } else {
            assert!(d.join("run.mcap").exists(), "{}", d.display());
        }
    }
    let csv = std::fs::read_to_string(out.join("results.csv")).unwrap();
    assert_eq!(timed.len(), 1, "{csv}");
    assert!(csv.contains(&format!("{:.3}", timed[0])), "{csv} {timed:?}");
}

/// `after` declares cases from the results before: a push of ten times the first case's
/// slide (0.19 of the weight) on μ = 0.6 leaves the block where it is; a function that
/// gives no list of cases is an error naming `after`.
#[test]
fn after_declares_cases_from_results() {
    let body = "let st = study(\"scene.rhai\");\nst.add(#{ mu: 0.3, push: 0.7 });\nst.after(|r| [#{ mu: 0.6, push: 10.0 * r.peak(\"slide_m\")[0] }]);\n";
    let (file, out) = study("after", 0.1, body);
    let o = super::run_fdem(args(&file, &out, &[]));
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let r = results(&out);
    assert_eq!(r.len(), 3, "{r:?}");
    let col = |h: &str| r[0].iter().position(|c| c == h).unwrap();
    let num = |row: usize, h: &str| r[row][col(h)].parse::<f64>().unwrap();
    let first = num(1, "peak slide_m");
    assert!(first > 1e-3, "{r:?}");
    assert!(
        (num(2, "push") / (10.0 * first) - 1.0).abs() < 1e-9,
        "{r:?}"
    );
    assert!(num(2, "peak slide_m").abs() < 1e-6, "{r:?}");
    refused_on_reuse(
        &file,
        &body.replace("[#{ mu: 0.6, push: 10.0 * r.peak(\"slide_m\")[0] }]", "3"),
        &out,
        "after(r): gave `3`, not a list of cases",
    );
}

/// The study `body`, written beside `file` and run on the cases `out` already holds,
/// fails with `message`.
fn refused_on_reuse(file: &Path, body: &str, out: &Path, message: &str) {
    let bad = file.with_file_name("bad.rhai");
    std::fs::write(&bad, body).unwrap();
    let o = super::run_fdem(args(&bad, out, &["--reuse"]));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(!o.status.success() && err.contains(message), "{err}");
}

/// A study killed while a case runs loses only that case: rerun with `--reuse`, it runs
/// what is left and its results equal an uninterrupted study's.
#[test]
fn a_killed_study_resumes_with_reuse() {
    let (file, out) = study("kill", 1.5, GRID);
    let mut child = std::process::Command::new(env!("CARGO_BIN_EXE_fdem"))
        .args(args(&file, &out, &[]))
        .stderr(std::process::Stdio::null())
        .spawn()
        .unwrap();
    let cases = out.join("cases");
    let done = || {
        std::fs::read_dir(&cases)
            .map(|d| {
                d.filter(|e| e.as_ref().unwrap().path().join("case.json").exists())
                    .count()
            })
            .unwrap_or(0)
    };
    let start = std::time::Instant::now();
    while done() < 2 {
        assert!(
            child.try_wait().unwrap().is_none(),
            "the study ended before the kill"
        );
        assert!(
            start.elapsed().as_secs() < 120,
            "no two cases finished in 120 s"
        );
        std::thread::sleep(std::time::Duration::from_millis(20));
    }
    child.kill().unwrap();
    child.wait().unwrap();
    let finished = done();
    assert!(finished < 6, "all cases had finished");
    let o = super::run_fdem(args(&file, &out, &["--reuse"]));
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let whole = out.with_file_name("whole");
    let o = super::run_fdem(args(&file, &whole, &[]));
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert_eq!(results(&out), results(&whole));
}

/// A bisection on the push finds Coulomb's threshold: the block slides once the push
/// passes μ = 0.6 of its weight, and five rounds from [0.2, 1.0] bracket 0.6 within 0.025.
#[test]
fn a_bisection_brackets_the_friction_threshold() {
    let body = "let st = study(\"scene.rhai\");\nst.set(\"mu\", 0.6);\nst.bisect(#{ param: \"push\", low: 1.0, high: 0.2, rounds: 5, holds: |r| r.peak(\"slide_m\")[0].abs() < 1e-4 });\nfn reduce(r) { let b = r.bracket(\"push\"); r.write(\"b.txt\", `${b.fails} ${b.holds}`); }\n";
    let (file, out) = study("bisect", 0.1, body);
    let o = super::run_fdem(args(&file, &out, &[]));
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert_eq!(results(&out).len(), 6);
    let text = std::fs::read_to_string(out.join("b.txt")).unwrap();
    let v: Vec<f64> = text.split(' ').map(|x| x.parse().unwrap()).collect();
    let (fails, holds) = (v[0], v[1]);
    assert!(
        holds <= 0.6 + 1e-9 && fails >= 0.6 - 1e-9,
        "bracket {holds}..{fails}"
    );
    assert!(
        (fails - holds - 0.025).abs() < 1e-9,
        "bracket {holds}..{fails}"
    );
}

/// Bad declarations exit 2 with the study file's place, before any case runs.
#[test]
fn bad_studies_are_refused_before_any_case_runs() {
    let bad = [
        ("none", "let st = study(\"scene.rhai\");\n", "declares no case"),
        ("typo", "let st = study(\"scene.rhai\");\nst.grid(#{ muu: [0.3] });\n", "parameter `muu` is given but the script never reads"),
        ("huge", "let st = study(\"scene.rhai\");\nlet v = []; for i in 0..1000 { v.push(i * 0.001); }\nst.grid(#{ mu: v, push: v });\n", "huge.rhai:3:4: grid: 1000000 cases"),
        ("scalar", "let st = study(\"scene.rhai\");\nst.grid(#{ mu: 0.3 });\n", "scalar.rhai:2:4: grid: `mu` needs a list of values"),
        ("noscene", "let st = study(\"nothere.rhai\");\n", "noscene.rhai:1:10: study(\"nothere.rhai\"): no scene script"),
    ];
    for (name, body, expect) in bad {
        let (file, out) = study(name, 0.1, body);
        let o = super::run_fdem(args(&file, &out, &[]));
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{name}: {err}");
        assert!(err.contains(expect), "{name}: {err}");
        assert_eq!(err.lines().count(), 1, "{name}: {err}");
        assert!(!out.join("cases").exists(), "{name}: a case ran");
    }
    // a reduction that names a column no run wrote: the runs are kept for --reuse
    let (file, out) = study("column", 0.1, "let st = study(\"scene.rhai\");\nst.add(#{ mu: 0.3 });\nfn reduce(r) { r.peak(\"force_N\"); }\n");
    let o = super::run_fdem(args(&file, &out, &[]));
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(
        err.contains("column.rhai:3:18: no run wrote a column `force_N`"),
        "{err}"
    );
    assert!(out.join("results.csv").exists());
}

/// The example studies of `studies/` run (with short pushes and coarse grids) and write
/// their pages.
/// fdem's own studies (`fdem validate`, `fdem sweep`, the restraint study) declare their
/// cases and build the first of every scene with its values (a parameter a scene never reads is an error).
#[test]
fn fdems_own_studies_declare_and_build() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let studies = [
        ("validation", 27, 4),
        ("speed_accuracy", 45, 3),
        ("restraint_stiffness", 21, 2),
        ("auto_seismic", 11, 1),
    ];
    for (name, cases, scenes) in studies {
        let file = root.join("studies").join(format!("{name}.rhai"));
        let out =
            std::env::temp_dir().join(format!("fdem-study-{}-check-{name}", std::process::id()));
        let o = super::run_fdem(args(&file, &out, &["--check"]));
        let text = String::from_utf8_lossy(&o.stdout);
        assert!(
            o.status.success(),
            "{name}: {}",
            String::from_utf8_lossy(&o.stderr)
        );
        assert!(
            text.contains(&format!("{cases} cases declared on {scenes} scenes")),
            "{name}: {text}"
        );
        assert!(!out.join("results.csv").exists(), "{name}: ran cases");
    }
}

#[test]
fn the_example_studies_run() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let out = std::env::temp_dir().join(format!("fdem-study-{}-examples", std::process::id()));
    let runs = [
        (
            "shear_compression",
            vec!["--set", "push=0.3*mm"],
            "envelope.md",
            11,
        ),
        (
            "mesh_convergence",
            vec![
                "--set",
                "push=0.3*mm",
                "--set",
                "grids=[[2, 1], [4, 2], [8, 4]]",
            ],
            "convergence.md",
            4,
        ),
    ];
    for (name, sets, page, rows) in runs {
        let file = root.join("studies").join(format!("{name}.rhai"));
        let dir = out.join(name);
        let mut more = vec!["--jobs", "2"];
        more.extend(sets.iter().copied());
        let o = super::run_fdem(args(&file, &dir, &more));
        assert!(
            o.status.success(),
            "{name}: {}",
            String::from_utf8_lossy(&o.stderr)
        );
        let r = results(&dir);
        assert_eq!(r.len(), rows, "{name}");
        let end = r[0].iter().position(|h| h == "end_state").unwrap();
        assert!(
            r[1..].iter().all(|row| row[end] == "completed"),
            "{name}: {r:?}"
        );
        let text = std::fs::read_to_string(dir.join(page)).unwrap();
        assert!(
            text.contains("| σ (MPa) |") || text.contains("| cells per unit |"),
            "{name}: {text}"
        );
        assert!(dir.join(page.replace(".md", ".png")).exists(), "{name}");
    }
}
