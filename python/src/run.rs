//! `run`, `check`, `api` and one study case (`run_case`, the unit of a Dask task).
use crate::convert::{to_py, wait};
use fdem::script::Progress;
use numpy::PyArray1;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::path::PathBuf;
use std::sync::atomic::Ordering;
use std::sync::Arc;

/// A script with its options, as `fdem script` takes them.
fn script(
    path: PathBuf,
    params: Vec<(String, String)>,
    out: Option<PathBuf>,
    record: Option<PathBuf>,
    max_steps: Option<u64>,
) -> fdem::Script {
    let mut s = fdem::Script::new(path).silent().strict_params();
    for (k, v) in &params {
        s = s.set(k, v);
    }
    if let Some(o) = out {
        s = s.out(o);
    }
    if let Some(r) = record {
        s = s.record_mcap(r);
    }
    if let Some(n) = max_steps {
        s = s.max_steps(n);
    }
    s
}

/// One run as a dict: `name`, `path`, `end_state`, `reason`, `columns` (numpy arrays by
/// the curve's column names), `peaks`, `summary` (summary.json's text), `warnings`.
fn run_dict<'py>(py: Python<'py>, r: &fdem::Run) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("name", &r.name)?;
    d.set_item("path", r.out.display().to_string())?;
    d.set_item("end_state", r.result.end.label())?;
    let reason = match &r.result.end {
        fdem::sim::EndState::Unstable(why) | fdem::sim::EndState::Error(why) => why.clone(),
        _ => String::new(),
    };
    d.set_item("reason", reason)?;
    d.set_item("warnings", r.result.warnings.clone())?;
    let o = fdem::study::Outcome::load(&r.out).map_err(|e| to_py(py, e))?;
    let columns = PyDict::new(py);
    let peaks = PyDict::new(py);
    for (i, h) in o.header.iter().enumerate() {
        let c: Vec<f64> = o.rows.iter().map(|row| row[i]).collect();
        let peak = fdem::sim::peak::largest(&c).map_or(f64::NAN, |k| c[k]);
        peaks.set_item(h, peak)?;
        columns.set_item(h, PyArray1::from_vec(py, c))?;
    }
    d.set_item("columns", columns)?;
    d.set_item("peaks", peaks)?;
    let summary = std::fs::read_to_string(r.out.join("summary.json")).unwrap_or_default();
    d.set_item("summary", summary)?;
    Ok(d)
}

/// Runs a script; returns its runs as dicts. `progress(run, fraction, step)` is called
/// about every 50 ms from this thread.
#[pyfunction]
#[pyo3(signature = (script_path, params, out=None, threads=None, record=None, max_steps=None, progress=None))]
#[allow(clippy::too_many_arguments)]
pub fn run<'py>(
    py: Python<'py>,
    script_path: PathBuf,
    params: Vec<(String, String)>,
    out: Option<PathBuf>,
    threads: Option<usize>,
    record: Option<PathBuf>,
    max_steps: Option<u64>,
    progress: Option<Bound<'py, PyAny>>,
) -> PyResult<Vec<Bound<'py, PyDict>>> {
    let cell = Arc::new(Progress::default());
    let s = script(script_path, params, out, record, max_steps).progress(cell.clone());
    let runs = wait(
        py,
        threads,
        move || s.run(),
        |_| match &progress {
            Some(f) => f
                .call1((
                    cell.runs.load(Ordering::Relaxed),
                    cell.fraction(),
                    cell.step.load(Ordering::Relaxed),
                ))
                .map(|_| ()),
            None => Ok(()),
        },
    )?
    .map_err(|e| to_py(py, e))?;
    runs.iter().map(|r| run_dict(py, r)).collect()
}

/// Builds a script's models without running them; returns per run its `name`, `path`
/// (with mesh.png) and the check report of `fdem check`.
#[pyfunction]
#[pyo3(signature = (script_path, params, out))]
pub fn check<'py>(
    py: Python<'py>,
    script_path: PathBuf,
    params: Vec<(String, String)>,
    out: PathBuf,
) -> PyResult<(Vec<(String, String)>, String)> {
    let s = script(script_path, params, Some(out.clone()), None, None).check_only();
    let runs = wait(py, None, move || s.run(), |_| Ok(()))?.map_err(|e| to_py(py, e))?;
    let report = std::fs::read_to_string(out.join("check.txt")).unwrap_or_default();
    Ok((
        runs.iter()
            .map(|r| (r.name.clone(), r.out.display().to_string()))
            .collect(),
        report,
    ))
}

/// The scene language's reference, as `fdem api` prints it (Markdown).
#[pyfunction]
pub fn api() -> String {
    fdem::script::api_markdown()
}

/// Runs one study case into its folder (emptied first) and leaves its `case.json`:
/// returns `(state, message)`. With `reuse`, a folder that already holds the finished
/// case is kept (a task run again after its worker died, once the case was done).
#[pyfunction]
#[pyo3(signature = (scene, params, dir, threads=1, reuse=false))]
pub fn run_case(
    py: Python<'_>,
    scene: PathBuf,
    params: Vec<(String, String)>,
    dir: PathBuf,
    threads: usize,
    reuse: bool,
) -> PyResult<(String, String)> {
    let case = fdem::study::engine::CaseSpec { scene, params };
    if let Some(done) = reuse
        .then(|| fdem::study::engine::finished(&case, &dir))
        .flatten()
    {
        return Ok((done.state, done.message));
    }
    let r = wait(
        py,
        Some(threads.max(1)),
        move || fdem::study::engine::run_case(&case, &dir),
        |_| Ok(()),
    )?
    .map_err(|e| to_py(py, e))?;
    Ok((r.state, r.message))
}
