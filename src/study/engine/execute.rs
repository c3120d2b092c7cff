//! Runs a study's cases, each in its own folder named by its id, in parallel on this
//! machine, and writes `results.csv`.
use super::declare::CaseSpec;
use crate::error::{FdemError, Result};
use crate::script::{run_script, ScriptOptions, INTERRUPTED};
use crate::study::outcome::io;
use crate::study::Outcome;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;

/// How the cases run.
#[derive(Clone, Debug)]
pub struct ExecOptions {
    /// Cases at once.
    pub jobs: usize,
    /// Read back the cases that finished in an earlier run of the study.
    pub reuse: bool,
    pub quiet: bool,
}

/// What one case left: its outcome (curve and summary) or why it has none.
#[derive(Clone, Debug)]
pub struct CaseResult {
    pub case: CaseSpec,
    pub id: String,
    pub dir: PathBuf,
    /// `completed`, `stopped`, `unstable`, or `error` (the script failed: `message`).
    pub state: String,
    pub message: String,
    pub outcome: Option<Outcome>,
}

/// The marker a finished case leaves: its id, parameters, state and message.
const MARKER: &str = "case.json";

/// Runs a study's cases: on this machine ([`ExecOptions`]), or elsewhere (the Python
/// binding's Dask executor), as long as each case ends in its folder `out/cases/<id>`
/// as [`run_case`] leaves it, and the results come back in the cases' order.
pub trait Executor {
    fn run(&self, cases: &[CaseSpec], out: &Path) -> Result<Vec<CaseResult>>;
}

impl Executor for ExecOptions {
    fn run(&self, cases: &[CaseSpec], out: &Path) -> Result<Vec<CaseResult>> {
        run_cases(cases, out, self)
    }
}

/// The folder of a case in a study's output folder.
pub fn case_dir(out: &Path, case: &CaseSpec) -> PathBuf {
    out.join("cases").join(case.id())
}

/// The case read back from its folder, if it finished there with these parameters.
pub fn finished(case: &CaseSpec, dir: &Path) -> Option<CaseResult> {
    let text = std::fs::read_to_string(dir.join(MARKER)).ok()?;
    let v: serde_json::Value = serde_json::from_str(&text).ok()?;
    let params: Vec<(String, String)> = serde_json::from_value(v["params"].clone()).ok()?;
    // a case relabelled is the same case: only the scene's values count
    let recorded = CaseSpec {
        scene: case.scene.clone(),
        params,
    };
    let (mut a, mut b) = (recorded.scene_params(), case.scene_params());
    a.sort();
    b.sort();
    if a != b {
        return None;
    }
    let state = v["state"].as_str()?.to_string();
    Some(CaseResult {
        case: case.clone(),
        id: case.id(),
        dir: dir.to_path_buf(),
        message: v["message"].as_str().unwrap_or("").to_string(),
        outcome: (state != "error")
            .then(|| load_outcome(case, dir).ok())
            .flatten(),
        state,
    })
}

/// What a case's run left in `dir`: its first run's curve and summary, or, with the label
/// `_run: "name"`, those of the scene's run of that name (a screening run then the
/// analysis), with the wall time of the first run added to its own.
fn load_outcome(case: &CaseSpec, dir: &Path) -> Result<Outcome> {
    let first = Outcome::load(dir)?;
    let named = case.params.iter().find(|(k, _)| k == "_run");
    match named.map(|(_, v)| v.trim_matches('"')) {
        None => Ok(first),
        Some(name) => {
            let mut o = Outcome::load(&dir.join(name))?;
            o.wall_time += first.wall_time;
            Ok(o)
        }
    }
}

/// Runs one case into `dir` (emptied first) and leaves its marker `case.json`: the unit
/// of work of every executor.
pub fn run_case(case: &CaseSpec, dir: &Path) -> Result<CaseResult> {
    if dir.exists() {
        std::fs::remove_dir_all(dir).map_err(io(dir))?;
    }
    std::fs::create_dir_all(dir).map_err(io(dir))?;
    // the label `_record: true` records the run to `run.mcap` (for `r.render`, …)
    let record = case
        .params
        .iter()
        .any(|(k, v)| k == "_record" && v == "true");
    let opts = ScriptOptions {
        params: case.scene_params(),
        strict_params: true,
        silent: true,
        record: crate::script::RecordSpec {
            mcap: record.then(|| dir.join("run.mcap")),
            ..Default::default()
        },
        ..ScriptOptions::new(dir)
    };
    let (state, message, outcome) = match run_script(&case.scene, opts) {
        Ok((records, _)) if records.is_empty() => (
            "error".to_string(),
            "the scene script ran nothing".to_string(),
            None,
        ),
        Ok(_) => match load_outcome(case, dir) {
            Ok(o) => (o.end.clone(), String::new(), Some(o)),
            Err(e) => ("error".to_string(), e.to_string(), None),
        },
        Err(e) => ("error".to_string(), e.to_string(), None),
    };
    if INTERRUPTED.load(Ordering::Relaxed) {
        return Err(FdemError::Study("interrupted (Ctrl-C)".into()));
    }
    let marker = serde_json::json!({
        "id": case.id(),
        "scene": case.scene.display().to_string(),
        "params": case.params,
        "state": state,
        "message": message,
    });
    let path = dir.join(MARKER);
    std::fs::write(
        &path,
        serde_json::to_string_pretty(&marker).unwrap_or_default(),
    )
    .map_err(io(&path))?;
    Ok(CaseResult {
        case: case.clone(),
        id: case.id(),
        dir: dir.to_path_buf(),
        state,
        message,
        outcome,
    })
}

/// Runs (or, with `reuse`, reads back) every case into `out/cases/<id>`, `jobs` at a
/// time, each on its share of the threads; the results are in the cases' order.
pub fn run_cases(cases: &[CaseSpec], out: &Path, o: &ExecOptions) -> Result<Vec<CaseResult>> {
    let root = out.join("cases");
    std::fs::create_dir_all(&root).map_err(io(&root))?;
    let bar = if o.quiet {
        indicatif::ProgressBar::hidden()
    } else {
        indicatif::ProgressBar::new(cases.len() as u64)
    };
    bar.set_style(
        indicatif::ProgressStyle::with_template(
            "{bar:30} {pos}/{len} cases, {elapsed} so far, about {eta} left  {msg}",
        )
        .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
    );
    let slots: Vec<Mutex<Option<Result<CaseResult>>>> =
        cases.iter().map(|_| Mutex::new(None)).collect();
    let mut todo = vec![];
    for (k, c) in cases.iter().enumerate() {
        match o.reuse.then(|| finished(c, &case_dir(out, c))).flatten() {
            Some(r) => *slots[k].lock().unwrap() = Some(Ok(r)),
            None => todo.push(k),
        }
    }
    bar.inc((cases.len() - todo.len()) as u64);
    let jobs = o.jobs.clamp(1, todo.len().max(1));
    let threads = (rayon::current_num_threads() / jobs).max(1);
    let next = AtomicUsize::new(0);
    std::thread::scope(|s| {
        for _ in 0..jobs {
            s.spawn(|| {
                let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build();
                loop {
                    let n = next.fetch_add(1, Ordering::Relaxed);
                    if n >= todo.len() || INTERRUPTED.load(Ordering::Relaxed) {
                        break;
                    }
                    let k = todo[n];
                    let c = &cases[k];
                    bar.set_message(c.id());
                    let dir = case_dir(out, c);
                    let r = match &pool {
                        Ok(p) => p.install(|| run_case(c, &dir)),
                        Err(e) => Err(FdemError::Study(format!("thread pool: {e}"))),
                    };
                    *slots[k].lock().unwrap() = Some(r);
                    bar.inc(1);
                }
            });
        }
    });
    bar.finish_and_clear();
    if INTERRUPTED.load(Ordering::Relaxed) {
        return Err(FdemError::Study(
            "interrupted (Ctrl-C): the finished cases are kept; run again with --reuse to go on"
                .into(),
        ));
    }
    slots
        .into_iter()
        .map(|m| {
            m.into_inner()
                .unwrap()
                .unwrap_or_else(|| Err(FdemError::Study("a case was not run".into())))
        })
        .collect()
}

/// Writes `out/results.csv`: per case its id, parameters, end state, steps, wall time
/// (s), number of warnings (in its summary.json), message, and the peak (value of largest magnitude) of every curve column.
pub fn write_results(out: &Path, parameters: &[String], results: &[CaseResult]) -> Result<()> {
    let mut columns: Vec<String> = vec![];
    for r in results {
        for h in r.outcome.iter().flat_map(|o| &o.header) {
            if !columns.contains(h) {
                columns.push(h.clone());
            }
        }
    }
    let path = out.join("results.csv");
    let mut w = crate::output::table::writer(&path)?;
    let mut header: Vec<String> = vec!["case".into()];
    header.extend(parameters.iter().cloned());
    header.extend(["end_state", "steps", "wall_time_s", "warnings", "message"].map(String::from));
    // the clock columns have no peak worth a column
    columns.retain(|c| !matches!(c.as_str(), "step" | "time_s" | "phase"));
    header.extend(columns.iter().map(|c| format!("peak {c}")));
    crate::output::table::write_row(&mut w, &path, &header)?;
    for r in results {
        let mut row = vec![r.id.clone()];
        for p in parameters {
            let v = r.case.params.iter().find(|(k, _)| k == p);
            row.push(
                v.map(|(_, v)| v.trim_matches('"').to_string())
                    .unwrap_or_default(),
            );
        }
        let o = r.outcome.as_ref();
        row.push(r.state.clone());
        row.push(o.map(|o| o.steps.to_string()).unwrap_or_default());
        row.push(o.map(|o| format!("{:.3}", o.wall_time)).unwrap_or_default());
        row.push(o.map(|o| o.warnings.len().to_string()).unwrap_or_default());
        row.push(r.message.clone());
        for c in &columns {
            let peak = o
                .and_then(|o| o.column(c))
                .and_then(|v| crate::sim::peak::largest(&v).map(|k| v[k]));
            row.push(peak.map(|p| format!("{p:.9e}")).unwrap_or_default());
        }
        crate::output::table::write_row(&mut w, &path, &row)?;
    }
    crate::output::table::finish(w, &path)
}
