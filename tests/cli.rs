//! The `fdem` command line and the Rhai scene API, end to end.
mod cli {
    mod bonds;
    mod record;
    mod scripts;
}
