//! The `fdem` command line and the Rhai scene API, end to end.
mod cli {
    /// Runs the built `fdem` binary with `args` and waits for it.
    pub fn run_fdem<I, S>(args: I) -> std::process::Output
    where
        I: IntoIterator<Item = S>,
        S: AsRef<std::ffi::OsStr>,
    {
        std::process::Command::new(env!("CARGO_BIN_EXE_fdem"))
            .args(args)
            .output()
            .unwrap()
    }

    /// Everything a finished child wrote to its piped stderr.
    pub fn take_stderr(child: &mut std::process::Child) -> String {
        use std::io::Read;
        let mut err = String::new();
        if let Some(mut e) = child.stderr.take() {
            let _ = e.read_to_string(&mut err);
        }
        err
    }

    mod bonds;
    mod fuzz;
    mod install;
    mod interrupt;
    mod record;
    mod scripts;
    mod seismic;
    mod study;
    mod validation;
}
