//! fdem from Python: argument conversion, numpy arrays and the GIL; every answer comes
//! from the fdem crate (`fdem.run`, `fdem.check`, `fdem.api`, `fdem.replay`, and the
//! study executor behind `fdem.study`).
use pyo3::prelude::*;

mod convert;
mod recording;
mod run;
mod study;

pub use convert::{FdemError, ScriptError};

#[pymodule]
fn _fdem(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add("FdemError", py.get_type::<FdemError>())?;
    m.add("ScriptError", py.get_type::<ScriptError>())?;
    m.add("UNITS", fdem::script::UNITS.to_vec())?;
    m.add_function(wrap_pyfunction!(run::run, m)?)?;
    m.add_function(wrap_pyfunction!(run::check, m)?)?;
    m.add_function(wrap_pyfunction!(run::api, m)?)?;
    m.add_function(wrap_pyfunction!(run::run_case, m)?)?;
    m.add_function(wrap_pyfunction!(recording::replay, m)?)?;
    m.add_function(wrap_pyfunction!(study::study, m)?)?;
    Ok(())
}
