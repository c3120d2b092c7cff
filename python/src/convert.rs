//! fdem's errors as Python exceptions, and a blocking call that releases the GIL.
use fdem::script::INTERRUPTED;
use pyo3::exceptions::{PyException, PyFileNotFoundError, PyOSError, PyRuntimeError};
use pyo3::prelude::*;
use std::sync::atomic::Ordering;
use std::time::Duration;

pyo3::create_exception!(
    fdem,
    FdemError,
    PyException,
    "Bad input or a failed run of fdem."
);
pyo3::create_exception!(
    fdem,
    ScriptError,
    FdemError,
    "An error in a scene or study script: `file`, `line` and `col` say where."
);

/// fdem's error as the Python exception a Python user expects: `ScriptError` (with
/// `file`, `line`, `col`), `FileNotFoundError` / `OSError`, else `FdemError`; the text
/// is the CLI's one line.
pub fn to_py(py: Python<'_>, e: fdem::FdemError) -> PyErr {
    let text = e.to_string();
    match e {
        fdem::FdemError::Script {
            file, line, col, ..
        } => {
            let err = ScriptError::new_err(text);
            let v = err.value(py);
            let _ = v.setattr("file", file);
            let _ = v.setattr("line", line);
            let _ = v.setattr("col", col);
            err
        }
        fdem::FdemError::Io { source, .. } if source.kind() == std::io::ErrorKind::NotFound => {
            PyFileNotFoundError::new_err(text)
        }
        fdem::FdemError::Io { .. } => PyOSError::new_err(text),
        _ => FdemError::new_err(text),
    }
}

/// Runs `job` on its own thread (on a pool of `threads` if given) while this thread,
/// without the GIL, waits for it; every 50 ms it takes the GIL to look for Ctrl-C and
/// call `tick`. On Ctrl-C (or an error from `tick`) fdem's interrupt flag stops the job
/// at its next check (its outputs and recording stay valid), and the error is returned.
pub fn wait<T: Send + 'static>(
    py: Python<'_>,
    threads: Option<usize>,
    job: impl FnOnce() -> T + Send + 'static,
    mut tick: impl FnMut(Python<'_>) -> PyResult<()>,
) -> PyResult<T> {
    let pool = match threads {
        Some(n) => Some(
            rayon::ThreadPoolBuilder::new()
                .num_threads(n)
                .build()
                .map_err(|e| PyRuntimeError::new_err(format!("thread pool: {e}")))?,
        ),
        None => None,
    };
    let handle = std::thread::spawn(move || match pool {
        Some(p) => p.install(job),
        None => job(),
    });
    loop {
        let done = py.detach(|| {
            for _ in 0..5 {
                if handle.is_finished() {
                    return true;
                }
                std::thread::sleep(Duration::from_millis(10));
            }
            handle.is_finished()
        });
        if let Err(e) = py.check_signals().and_then(|_| tick(py)) {
            INTERRUPTED.store(true, Ordering::Relaxed);
            let _ = py.detach(|| handle.join());
            INTERRUPTED.store(false, Ordering::Relaxed);
            return Err(e);
        }
        if done {
            break;
        }
    }
    handle
        .join()
        .map_err(|_| PyRuntimeError::new_err("fdem panicked (a bug in fdem; please report it)"))
}
