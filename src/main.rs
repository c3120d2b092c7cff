//! The `fdem` command line.
// `!(x > 0.0)` rejects a NaN along with the values out of range.
#![allow(clippy::neg_cmp_op_on_partial_ord)]
use clap::{Parser, Subcommand};
use fdem::record::FrameRate;
use fdem::script::{run_script, RecordSpec, ScriptOptions};
use fdem::sim::EndState;
use std::path::PathBuf;
use std::process::ExitCode;

mod replay;

#[derive(Parser)]
#[command(
    name = "fdem",
    version,
    about = "FEM/DEM simulation of masonry, scripted in Rhai"
)]
struct Cli {
    /// Worker threads (default: all cores).
    #[arg(long, global = true)]
    threads: Option<usize>,
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Runs a Rhai scene script.
    Script {
        file: PathBuf,
        /// Output folder (default: out/<script stem>/).
        #[arg(long)]
        out: Option<PathBuf>,
        /// No progress bar or messages.
        #[arg(long)]
        quiet: bool,
        /// Stop every run after this many steps.
        #[arg(long)]
        max_steps: Option<u64>,
        /// Record the run to an MCAP file (replay it with `fdem replay`).
        #[arg(long)]
        mcap: Option<PathBuf>,
        /// Record the run to a Rerun file (needs the default `rerun` feature).
        #[arg(long)]
        rrd: Option<PathBuf>,
        /// Record a frame every N curve rows (default 5).
        #[arg(long, conflicts_with = "fps")]
        every: Option<usize>,
        /// Record at most F frames per simulated second instead.
        #[arg(long)]
        fps: Option<f64>,
        #[command(flatten)]
        script: ScriptArgs,
    },
    /// Writes the stdlib modules embedded in this binary into a folder, to read or copy.
    Stdlib {
        #[arg(long, default_value = "stdlib")]
        out: PathBuf,
    },
    /// Reads a recording: summary, scalar CSV, or PNG pictures of the deformed mesh.
    Replay {
        file: PathBuf,
        /// Frames, time span and the peak of every channel.
        #[arg(long)]
        summary: bool,
        /// Write the scalar channels to this CSV file.
        #[arg(long)]
        csv: Option<PathBuf>,
        /// Write PNG pictures into this folder.
        #[arg(long)]
        png: Option<PathBuf>,
        /// Write one VTU per frame and a series.pvd for ParaView into this folder.
        #[arg(long)]
        vtk: Option<PathBuf>,
        /// Convert the recording into this Rerun file.
        #[arg(long)]
        rrd: Option<PathBuf>,
        /// Where to draw: displacements (18mm, 0.02m), times (0.05s, 30ms) or steps (12000),
        /// comma-separated; default the last frame.
        #[arg(long)]
        at: Option<String>,
        /// Draw the displacements this many times larger (stated on the picture).
        #[arg(long, default_value_t = 1.0)]
        magnify: f64,
        /// Colour the triangles by `blocks` (default), `displacement` or `velocity`.
        #[arg(long, default_value = "blocks")]
        colour: String,
    },
    /// Runs the validation walls (15–23 minutes on 2 cores) and writes validation.md into OUT (docs/ with --docs).
    Validate {
        /// Folder for the runs and their recordings.
        #[arg(long, default_value = "out/validation")]
        out: PathBuf,
        /// Reuse the runs already in the output folder; only rewrite the page.
        #[arg(long)]
        reuse: bool,
        /// Write the page into the checkout's docs/ (validation.md) instead of OUT.
        #[arg(long)]
        docs: bool,
    },
    /// Runs the J4D and dry-stone speed–accuracy sweeps (about 6 minutes on 2 cores) and writes speed-accuracy.md into OUT (docs/ with --docs).
    Sweep {
        /// Folder for the runs.
        #[arg(long, default_value = "out/sweep")]
        out: PathBuf,
        /// Reuse the runs already in the output folder; only rewrite the page.
        #[arg(long)]
        reuse: bool,
        /// Write the page into the checkout's docs/ (speed-accuracy.md) instead of OUT.
        #[arg(long)]
        docs: bool,
    },
    /// Reruns the checks against closed forms (statics, rocking, sliding, waves and
    /// damping, arches) and writes verification.md into OUT (docs/ with --docs).
    Verify {
        /// Folder for the page's figures and data.
        #[arg(long, default_value = "out/verification")]
        out: PathBuf,
        /// Write the page into the checkout's docs/ (verification.md) instead of OUT.
        #[arg(long)]
        docs: bool,
        /// Only these checks (comma-separated: statics, rocking, sliding, waves, arches).
        #[arg(long, value_delimiter = ',')]
        only: Vec<String>,
    },
    /// Builds the script's models and times a few steps, without running them: counts, time step, cost, mesh.png.
    Check {
        file: PathBuf,
        #[arg(long)]
        out: Option<PathBuf>,
        #[command(flatten)]
        script: ScriptArgs,
    },
    /// Runs a study file: its declared cases (in parallel, each in OUT/cases/<id>), then
    /// results.csv and the file's `reduce(r)`.
    Study {
        file: PathBuf,
        /// Output folder (default: out/<study stem>/).
        #[arg(long)]
        out: Option<PathBuf>,
        /// Cases at once (default 1; each gets its share of the threads).
        #[arg(long, default_value_t = 1, value_parser = clap::value_parser!(u32).range(1..))]
        jobs: u32,
        /// Read back the cases that finished in an earlier run; run only the others.
        #[arg(long)]
        reuse: bool,
        /// A value for the study file's `param(name, default)`, as name=value (repeatable).
        #[arg(long = "set", value_name = "NAME=VALUE")]
        set: Vec<String>,
        /// Allow more than 10,000 cases.
        #[arg(long)]
        yes: bool,
        /// No progress bar.
        #[arg(long)]
        quiet: bool,
    },
    /// Prints the reference of the scene language (docs/dsl.md) as markdown.
    Api,
    /// Draws the stress paths of the material laws (compression.png, crack.png).
    Laws {
        #[arg(long, default_value = "docs/img")]
        out: PathBuf,
    },
    /// Runs the reference benchmark scene and prints triangle-steps per second last.
    Bench {
        /// Cells per side: 50 (5,000 triangles) or 100 (20,000).
        #[arg(long, default_value_t = 50, value_parser = clap::value_parser!(u32).range(1..))]
        size: u32,
        #[arg(long, default_value_t = 10_000)]
        steps: u64,
        /// Also measure the memory bandwidth (STREAM triad) of the thread pool.
        #[arg(long)]
        bandwidth: bool,
        /// Also time every stage of the step and print its share.
        #[arg(long)]
        stages: bool,
        /// Run a shipped script instead (`facade`, `j4d`, … of scripts/), into out/bench/NAME.
        #[arg(long, conflicts_with_all = ["size", "steps", "stages"])]
        case: Option<String>,
        /// Run N rounds and print every run, then best and median per thread count.
        #[arg(long, value_name = "N", default_value_t = 1, value_parser = clap::value_parser!(u32).range(1..), conflicts_with_all = ["stages", "bandwidth"])]
        repeat: u32,
        /// Thread counts to alternate within each round, e.g. 1,2 (default: --threads).
        #[arg(long, value_name = "LIST", value_delimiter = ',', value_parser = clap::value_parser!(u32).range(1..), conflicts_with_all = ["stages", "bandwidth"])]
        thread_counts: Vec<u32>,
    },
}

/// `fdem bench --repeat N [--thread-counts LIST]`: the reference scene or a case, run
/// `N` rounds with the thread counts alternating, reported as best and median.
fn repeated_bench(
    size: u32,
    steps: u64,
    case: Option<&str>,
    rounds: u32,
    counts: &[u32],
) -> ExitCode {
    let counts: Vec<usize> = if counts.is_empty() {
        vec![rayon::current_num_threads()]
    } else {
        counts.iter().map(|&t| t as usize).collect()
    };
    let root = project_root();
    let result = match case {
        Some(name) => {
            fdem::bench::repeat(&format!("case {name}"), rounds as usize, &counts, || {
                let r = fdem::bench::run_case(&root, name, &PathBuf::from("out/bench").join(name))?;
                Ok((r.triangle_steps_per_s(), r.wall_time))
            })
        }
        None => {
            let what = format!("reference scene {size}x{size}, {steps} steps");
            fdem::bench::repeat(&what, rounds as usize, &counts, || {
                let r = fdem::bench::run_reference(size as usize, steps, false)?;
                Ok((r.triangle_steps_per_s(), r.wall_time))
            })
        }
    };
    bench_exit(result.map(|r| r.to_string()))
}

/// Prints a benchmark's report, or its error in one line: exit code 3 when the run went
/// unstable, 2 otherwise.
fn bench_exit(report: fdem::Result<String>) -> ExitCode {
    match report {
        Ok(text) => {
            println!("{text}");
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("error: {e}");
            let unstable = matches!(e, fdem::FdemError::Unstable { .. });
            ExitCode::from(if unstable { 3 } else { 2 })
        }
    }
}

/// What `fdem script` and `fdem check` share: parameters, limits and where modules are found.
#[derive(clap::Args)]
struct ScriptArgs {
    /// A value for the script's `param(name, default)`, as name=value (repeatable).
    #[arg(long = "set", value_name = "NAME=VALUE")]
    set: Vec<String>,
    /// Raise the script's operation limit (default 1e8).
    #[arg(long)]
    max_operations: Option<u64>,
    /// Refuse meshes of more triangles than this, before meshing (default 4e6; overrides
    /// the script's numerics `max_triangles`).
    #[arg(long, value_name = "N")]
    max_triangles: Option<f64>,
    /// A folder of your own modules, searched after the script's folder (repeatable; also
    /// FDEM_PATH, a list like PATH).
    #[arg(long = "import-path", value_name = "DIR")]
    import_path: Vec<PathBuf>,
    /// A folder whose modules replace the embedded stdlib's (also FDEM_STDLIB).
    #[arg(long, value_name = "DIR")]
    stdlib: Option<PathBuf>,
}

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
        Command::Sweep { out, reuse, docs } => exit(
            fdem::study::sweep::run(&project_root(), &out, reuse, docs),
            1,
        ),
        Command::Validate { out, reuse, docs } => exit(
            fdem::study::validate::run(&project_root(), &out, reuse, docs),
            1,
        ),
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
            quiet,
        } => {
            let _ = ctrlc::set_handler(|| {
                fdem::script::INTERRUPTED.store(true, std::sync::atomic::Ordering::Relaxed)
            });
            let mut params = vec![];
            for s in &set {
                let Some((k, v)) = s.split_once('=') else {
                    eprintln!("error: --set {s}: give name=value");
                    return ExitCode::from(2);
                };
                params.push((k.to_string(), v.to_string()));
            }
            let stem = file
                .file_stem()
                .unwrap_or_default()
                .to_string_lossy()
                .to_string();
            let opts = fdem::study::engine::StudyOptions {
                out: out.unwrap_or_else(|| PathBuf::from("out").join(stem)),
                exec: fdem::study::engine::ExecOptions {
                    jobs: jobs as usize,
                    reuse,
                    quiet,
                },
                params,
                yes,
            };
            let r = fdem::study::engine::run_study(&file, &opts).map(|r| {
                let failed = r.results.iter().filter(|c| c.state == "error").count();
                println!(
                    "{} cases ({failed} failed): {}",
                    r.results.len(),
                    r.out.join("results.csv").display()
                );
            });
            exit(r, 2)
        }
        Command::Api => {
            print!("{}", fdem::script::api_markdown());
            ExitCode::SUCCESS
        }
        Command::Laws { out } => exit(fdem::output::write_law_pngs(&out), 1),
    }
}

/// Runs a script (`check`: builds and reports its models only) and turns the outcome into
/// one line and an exit code.
fn script(
    file: PathBuf,
    out: Option<PathBuf>,
    quiet: bool,
    check: bool,
    max_steps: Option<u64>,
    record: RecordSpec,
    args: ScriptArgs,
) -> ExitCode {
    let mut params = vec![];
    for s in &args.set {
        let Some((k, v)) = s.split_once('=') else {
            eprintln!("error: --set {s}: use name=value");
            return ExitCode::from(2);
        };
        params.push((k.trim().to_string(), v.trim().to_string()));
    }
    if let Some(n) = args.max_operations {
        fdem::script::MAX_OPERATIONS.store(n, std::sync::atomic::Ordering::Relaxed);
    }
    if let Some(n) = args.max_triangles.filter(|n| !(*n >= 1.0)) {
        eprintln!("error: --max-triangles {n} must be at least 1");
        return ExitCode::from(2);
    }
    let stem = file
        .file_stem()
        .map(|s| s.to_string_lossy().to_string())
        .unwrap_or_else(|| "run".into());
    let out = out.unwrap_or_else(|| PathBuf::from("out").join(stem));
    // `--stdlib DIR`; else `FDEM_STDLIB`; else the embedded modules alone
    let stdlib = args
        .stdlib
        .or_else(|| std::env::var_os("FDEM_STDLIB").map(PathBuf::from));
    let mut import_path = args.import_path;
    if let Some(list) = std::env::var_os("FDEM_PATH") {
        import_path.extend(std::env::split_paths(&list).filter(|p| !p.as_os_str().is_empty()));
    }
    if let Some(missing) = import_path.iter().find(|p| !p.is_dir()) {
        eprintln!("error: import path {} is not a folder", missing.display());
        return ExitCode::from(2);
    }
    let _ = ctrlc::set_handler(|| {
        fdem::script::INTERRUPTED.store(true, std::sync::atomic::Ordering::Relaxed)
    });
    let opts = ScriptOptions {
        out,
        quiet,
        stdlib,
        import_path,
        max_triangles: args.max_triangles,
        check,
        max_steps,
        record,
        params,
        strict_params: false,
        build_only: false,
        silent: false,
        progress: None,
    };
    match run_script(&file, opts) {
        Err(_) if fdem::script::INTERRUPTED.load(std::sync::atomic::Ordering::Relaxed) => {
            eprintln!("error: interrupted (Ctrl-C) while the script ran; runs it finished kept their outputs");
            ExitCode::from(130)
        }
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(2)
        }
        Ok((records, _)) => {
            for r in &records {
                match &r.result.end {
                    EndState::Unstable(reason) => {
                        eprintln!("error: run `{}` unstable: {reason}", r.name);
                        return ExitCode::from(3);
                    }
                    EndState::Error(reason) => {
                        eprintln!("error: run `{}` stopped: {reason}", r.name);
                        return ExitCode::from(1);
                    }
                    EndState::Interrupted => {
                        eprintln!(
                            "error: run `{}` interrupted; its outputs hold every row up to then",
                            r.name
                        );
                        return ExitCode::from(130);
                    }
                    EndState::Completed | EndState::Stopped => {}
                }
            }
            ExitCode::SUCCESS
        }
    }
}

/// The checkout the binary was built from: its scripts, stdlib and docs.
fn project_root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// Success, or the error on one line and exit code `code`.
fn exit(r: fdem::Result<()>, code: u8) -> ExitCode {
    match r {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(code)
        }
    }
}
