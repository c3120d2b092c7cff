//! The `fdem` command line: parses the arguments and hands each command to the library
//! (`cli/commands.rs` for those longer than a call).
// `!(x > 0.0)` rejects a NaN along with the values out of range.
#![allow(clippy::neg_cmp_op_on_partial_ord)]
use clap::Parser;
use cli::args::{Cli, Command};
use cli::commands::{
    bench_exit, exit, own_study, project_root, repeated_bench, script, StudyFlags,
};
use fdem::record::FrameRate;
use fdem::script::RecordSpec;
use std::path::PathBuf;
use std::process::ExitCode;

mod cli;
mod replay;

fn main() -> ExitCode {
    // a panic anywhere, a worker thread too, ends the process with one line, never a hang
    std::panic::set_hook(Box::new(|info| {
        eprintln!("error: internal error (a bug in fdem, please report it): {info}");
        std::process::exit(101);
    }));
    let cli = Cli::parse();
    if let Some(n) = cli.threads {
        if let Err(e) = rayon::ThreadPoolBuilder::new()
            .num_threads(n)
            .build_global()
        {
            eprintln!("error: cannot start {n} threads: {e}");
            return ExitCode::from(1);
        }
    }
    match cli.command {
        Command::Script {
            file,
            out,
            quiet,
            max_steps,
            mcap,
            rrd,
            every,
            fps,
            script: args,
        } => {
            let rate = match fps {
                Some(f) if !(f > 0.0) => {
                    eprintln!("error: --fps {f} must be positive");
                    return ExitCode::from(2);
                }
                Some(f) => FrameRate::PerSecond(f),
                None => FrameRate::Rows(every.unwrap_or(5).max(1)),
            };
            #[cfg(not(feature = "rerun"))]
            if rrd.is_some() {
                eprintln!("error: --rrd: this fdem was built without the `rerun` feature (record with --mcap and convert later with `fdem replay --rrd` from a default build)");
                return ExitCode::from(2);
            }
            let record = RecordSpec { mcap, rrd, rate };
            script(file, out, quiet, false, max_steps, record, args)
        }
        Command::Check {
            file,
            out,
            script: args,
        } => script(file, out, true, true, None, RecordSpec::default(), args),
        Command::Stdlib { out } => match fdem::script::write_stdlib(&out) {
            Ok(()) => {
                println!(
                    "wrote {} modules into {}",
                    fdem::script::STDLIB_MODULES.len(),
                    out.display()
                );
                ExitCode::SUCCESS
            }
            Err(e) => {
                eprintln!("error: {}: {e}", out.display());
                ExitCode::from(1)
            }
        },
        Command::Replay {
            file,
            summary,
            csv,
            png,
            vtk,
            rrd,
            at,
            magnify,
            colour,
        } => exit(
            replay::look(magnify, &colour).and_then(|look| {
                replay::run(
                    &file,
                    summary,
                    replay::Outputs { csv, png, vtk, rrd },
                    at,
                    look,
                )
            }),
            2,
        ),
        Command::Bench {
            size,
            steps,
            bandwidth,
            stages,
            case,
            repeat,
            thread_counts,
        } => {
            if repeat > 1 || !thread_counts.is_empty() {
                return repeated_bench(size, steps, case.as_deref(), repeat, &thread_counts);
            }
            if bandwidth {
                println!(
                    "memory bandwidth (triad, {} threads): {:.1} GB/s",
                    rayon::current_num_threads(),
                    fdem::bench::memory_bandwidth()
                );
            }
            let report = match &case {
                Some(name) => fdem::bench::run_case(
                    &project_root(),
                    name,
                    &PathBuf::from("out/bench").join(name),
                )
                .map(|r| r.to_string()),
                None => {
                    fdem::bench::run_reference(size as usize, steps, stages).map(|r| r.to_string())
                }
            };
            bench_exit(report)
        }
        Command::Sweep { out, reuse, docs } => own_study("speed_accuracy.rhai", out, reuse, docs),
        Command::Validate { out, reuse, docs } => own_study("validation.rhai", out, reuse, docs),
        Command::Verify { out, docs, only } => exit(
            fdem::verify::run(&out, docs.then(project_root).as_deref(), &only),
            1,
        ),
        Command::Study {
            file,
            out,
            jobs,
            reuse,
            set,
            yes,
            check,
            pages,
            quiet,
        } => cli::commands::study(
            file,
            StudyFlags {
                out,
                check,
                pages,
                jobs,
                reuse,
                set,
                yes,
                quiet,
            },
        ),
        Command::Api => {
            print!("{}", fdem::script::api_markdown());
            ExitCode::SUCCESS
        }
        Command::Laws { out } => exit(fdem::output::write_law_pngs(&out), 1),
    }
}
