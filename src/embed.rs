//! fdem inside a Rust program: run a script file with parameters, or a model built in Rust.
use crate::script::{run_script, ScriptOptions};
use crate::{Model, Result, RunResult, Simulation};
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// A script file to run, with the `--set` values, limits and folders of `fdem script`.
///
/// ```no_run
/// let runs = fdem::Script::new("scripts/j4d.rhai")
///     .set("push", "2*mm")
///     .out("out/j4d-short")
///     .run()?;
/// println!("peak {} kN", runs[0].result.peak("force_N").unwrap() / 1e3);
/// # Ok::<(), fdem::FdemError>(())
/// ```
#[derive(Clone, Debug)]
pub struct Script {
    path: PathBuf,
    opts: ScriptOptions,
}

/// One `s.run()` of a script: its name, output folder and everything it produced.
#[derive(Clone, Debug)]
pub struct Run {
    pub name: String,
    /// Where its curve.csv, curve.png and summary.json were written.
    pub out: PathBuf,
    pub result: RunResult,
}

impl Script {
    /// The script at `path`, quiet, writing into `out/<script stem>` like `fdem script`.
    pub fn new(path: impl Into<PathBuf>) -> Self {
        let path = path.into();
        let stem = path
            .file_stem()
            .map_or_else(|| "run".into(), |s| s.to_string_lossy().to_string());
        Self {
            opts: ScriptOptions::new(PathBuf::from("out").join(stem)),
            path,
        }
    }

    /// A value for the script's `param(name, default)`: a Rhai expression such as
    /// `"50*mm_s"` or `"[2, 1]"`, or else a bare word.
    pub fn set(mut self, name: &str, value: &str) -> Self {
        self.opts.params.push((name.into(), value.into()));
        self
    }

    /// The output folder of the first run (later runs get sub-folders).
    pub fn out(mut self, dir: impl AsRef<Path>) -> Self {
        self.opts.out = dir.as_ref().to_path_buf();
        self
    }

    /// Stops every run after `n` steps.
    pub fn max_steps(mut self, n: u64) -> Self {
        self.opts.max_steps = Some(n);
        self
    }

    /// A folder of one's own modules, searched after the script's folder.
    pub fn import_path(mut self, dir: impl AsRef<Path>) -> Self {
        self.opts.import_path.push(dir.as_ref().to_path_buf());
        self
    }

    /// Shows the progress bar and the run messages of `fdem script`.
    pub fn verbose(mut self) -> Self {
        self.opts.quiet = false;
        self
    }

    /// Nothing on the terminal: warnings stay in each summary.json, the script's prints go
    /// to `print.txt` and a check's report to `check.txt` in the output folder.
    pub fn silent(mut self) -> Self {
        self.opts.quiet = true;
        self.opts.silent = true;
        self
    }

    /// Reports how far the runs have gone into `p`, for a caller polling it.
    pub fn progress(mut self, p: Arc<crate::script::Progress>) -> Self {
        self.opts.progress = Some(p);
        self
    }

    /// Records every frame of the first run to this MCAP file (later runs beside it, as
    /// `<stem>-<run>.mcap`).
    pub fn record_mcap(mut self, path: impl AsRef<Path>) -> Self {
        self.opts.record.mcap = Some(path.as_ref().to_path_buf());
        self
    }

    /// A `--set` value the script never reads is an error, not a warning.
    pub fn strict_params(mut self) -> Self {
        self.opts.strict_params = true;
        self
    }

    /// Builds the script's models and reports them without running (`fdem check`).
    pub fn check_only(mut self) -> Self {
        self.opts.check = true;
        self
    }

    /// Runs the script; returns its runs in order. A script error carries `file:line:col`.
    pub fn run(self) -> Result<Vec<Run>> {
        let (records, _) = run_script(&self.path, self.opts)?;
        Ok(records
            .into_iter()
            .map(|r| Run {
                name: r.name,
                out: r.out,
                result: (*r.result).clone(),
            })
            .collect())
    }
}

/// Runs a model built in Rust (a [`crate::ModelBuilder`] after `build()`) to its end,
/// without outputs; [`crate::output::write_run`] writes them if wanted.
pub fn run_model(model: Model) -> Result<RunResult> {
    let mut sim = Simulation::new(Arc::new(model))?;
    Ok(sim.run(&mut ()))
}
