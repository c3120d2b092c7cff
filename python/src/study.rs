//! `study`: a study file's declarations and reduction in fdem, its cases run by a Python
//! callable (the Dask executor of `fdem.study`) or on this machine.
use crate::convert::{to_py, wait};
use fdem::study::engine::{
    case_dir, finished, run_study_with, CaseResult, CaseSpec, ExecOptions, Executor, StudyOptions,
};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::cell::RefCell;
use std::collections::HashMap;
use std::path::{Path, PathBuf};

/// Cases run by a Python callable: it gets the cases still to run, as dicts of `id`,
/// `scene`, `params` (`[(name, value)]`) and `dir`, and returns once each has finished
/// in its folder (as `run_case` leaves it), with `{id: message}` for the cases it could
/// not run; the results are then read back from the folders.
struct PyExecutor<'py> {
    run: Bound<'py, PyAny>,
    reuse: bool,
    /// The Python exception the callable raised, handed back to the caller.
    failed: RefCell<Option<PyErr>>,
}

impl Executor for PyExecutor<'_> {
    fn run(&self, cases: &[CaseSpec], out: &Path) -> fdem::Result<Vec<CaseResult>> {
        let py = self.run.py();
        let todo: Vec<&CaseSpec> = cases
            .iter()
            .filter(|c| !self.reuse || finished(c, &case_dir(out, c)).is_none())
            .collect();
        let list = || -> PyResult<Vec<Bound<'_, PyDict>>> {
            todo.iter()
                .map(|c| {
                    let d = PyDict::new(py);
                    d.set_item("id", c.id())?;
                    d.set_item("scene", c.scene.display().to_string())?;
                    d.set_item("params", c.params.clone())?;
                    d.set_item("dir", case_dir(out, c).display().to_string())?;
                    Ok(d)
                })
                .collect()
        };
        if !self.reuse {
            // every case runs again: no marker of an earlier run may stand for it
            for c in &todo {
                let _ = std::fs::remove_file(case_dir(out, c).join("case.json"));
            }
        }
        let mut failures = HashMap::new();
        if !todo.is_empty() {
            let called = list()
                .and_then(|l| self.run.call1((l,)))
                .and_then(|r| r.extract::<Option<HashMap<String, String>>>());
            match called {
                Ok(f) => failures = f.unwrap_or_default(),
                Err(e) => {
                    *self.failed.borrow_mut() = Some(e);
                    return Err(fdem::FdemError::Study(
                        "the executor raised an exception".into(),
                    ));
                }
            }
        }
        Ok(cases
            .iter()
            .map(|c| {
                let dir = case_dir(out, c);
                finished(c, &dir).unwrap_or_else(|| CaseResult {
                    case: c.clone(),
                    id: c.id(),
                    state: "error".into(),
                    message: failures.get(&c.id()).cloned().unwrap_or_else(|| {
                        format!("the executor left no finished case in {}", dir.display())
                    }),
                    outcome: None,
                    dir,
                })
            })
            .collect())
    }
}

/// Runs a study file: declared here, its cases run by `executor` (a callable as above;
/// `None`: on this machine, `jobs` at a time), then results.csv and the file's
/// `reduce(r)`. Returns the output folder, the cases (`id`, `params`, `state`, `message`,
/// `dir`) and the brackets of its bisections.
#[pyfunction]
#[pyo3(signature = (path, out, params, executor=None, jobs=1, reuse=true, yes=false, pages=None))]
#[allow(clippy::too_many_arguments)]
pub fn study<'py>(
    py: Python<'py>,
    path: PathBuf,
    out: PathBuf,
    params: Vec<(String, String)>,
    executor: Option<Bound<'py, PyAny>>,
    jobs: usize,
    reuse: bool,
    yes: bool,
    pages: Option<PathBuf>,
) -> PyResult<Bound<'py, PyDict>> {
    let opts = StudyOptions {
        out,
        exec: ExecOptions {
            jobs: jobs.max(1),
            reuse,
            quiet: true,
        },
        params,
        yes,
        pages,
    };
    let report = match executor {
        Some(run) => {
            let exec = PyExecutor {
                run,
                reuse,
                failed: RefCell::new(None),
            };
            let r = run_study_with(&path, &opts, &exec);
            if let Some(e) = exec.failed.into_inner() {
                return Err(e);
            }
            r
        }
        // on this machine, off the GIL, and Ctrl-C stops it between cases
        None => wait(
            py,
            None,
            move || fdem::study::engine::run_study(&path, &opts),
            |_| Ok(()),
        )?,
    }
    .map_err(|e| to_py(py, e))?;
    let d = PyDict::new(py);
    d.set_item("out", report.out.display().to_string())?;
    let cases: PyResult<Vec<Bound<'_, PyDict>>> = report
        .results
        .iter()
        .map(|r| {
            let c = PyDict::new(py);
            c.set_item("id", &r.id)?;
            c.set_item("params", r.case.params.clone())?;
            c.set_item("state", &r.state)?;
            c.set_item("message", &r.message)?;
            c.set_item("dir", r.dir.display().to_string())?;
            Ok(c)
        })
        .collect();
    d.set_item("cases", cases?)?;
    let brackets: Vec<(String, f64, f64)> = report
        .brackets
        .iter()
        .map(|b| (b.param.clone(), b.fails, b.holds))
        .collect();
    d.set_item("brackets", brackets)?;
    Ok(d)
}
