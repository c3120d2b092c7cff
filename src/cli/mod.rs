//! The command line: its arguments (clap) and the commands longer than a call.
pub mod args;
pub mod commands;
