//! The commands that are more than one call into the library: a script run and its exit
//! code, a study, repeated benchmarks.
use super::args::ScriptArgs;
use fdem::script::{run_script, RecordSpec, ScriptOptions};
use fdem::sim::EndState;
use std::path::PathBuf;
use std::process::ExitCode;

/// `fdem bench --repeat N [--thread-counts LIST]`: the reference scene or a case, run
/// `N` rounds with the thread counts alternating, reported as best and median.
pub fn repeated_bench(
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
pub fn bench_exit(report: fdem::Result<String>) -> ExitCode {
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

/// Runs a script (`check`: builds and reports its models only) and turns the outcome into
/// one line and an exit code.
pub fn script(
    file: PathBuf,
    out: Option<PathBuf>,
    quiet: bool,
    check: bool,
    max_steps: Option<u64>,
    record: RecordSpec,
    args: ScriptArgs,
) -> ExitCode {
    let params = match set_values(&args.set) {
        Ok(p) => p,
        Err(code) => return code,
    };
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
pub fn project_root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// Success, or the error on one line and exit code `code`.
pub fn exit(r: fdem::Result<()>, code: u8) -> ExitCode {
    match r {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(code)
        }
    }
}

/// The flags of `fdem study`.
pub struct StudyFlags {
    pub out: Option<PathBuf>,
    /// Declare and check the cases only.
    pub check: bool,
    pub pages: Option<PathBuf>,
    pub jobs: u32,
    pub reuse: bool,
    pub set: Vec<String>,
    pub yes: bool,
    pub quiet: bool,
}

/// `fdem study`: runs a study file's cases on this machine, then its reduction.
pub fn study(file: PathBuf, f: StudyFlags) -> ExitCode {
    let _ = ctrlc::set_handler(|| {
        fdem::script::INTERRUPTED.store(true, std::sync::atomic::Ordering::Relaxed)
    });
    let params = match set_values(&f.set) {
        Ok(p) => p,
        Err(code) => return code,
    };
    let stem = file
        .file_stem()
        .unwrap_or_default()
        .to_string_lossy()
        .to_string();
    let opts = fdem::study::engine::StudyOptions {
        out: f.out.unwrap_or_else(|| PathBuf::from("out").join(stem)),
        exec: fdem::study::engine::ExecOptions {
            jobs: f.jobs as usize,
            reuse: f.reuse,
            quiet: f.quiet,
        },
        params,
        yes: f.yes,
        pages: f.pages,
    };
    if f.check {
        let r = fdem::study::engine::check_study(&file, &opts).map(|cases| {
            let scenes: std::collections::BTreeSet<_> = cases.iter().map(|c| &c.scene).collect();
            println!(
                "{} cases declared on {} scenes; the scenes build with their values",
                cases.len(),
                scenes.len()
            );
        });
        return exit(r, 2);
    }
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

/// `fdem validate` and `fdem sweep`: the checkout's study file `name`, its cases one at a
/// time on every thread (wall times as a user's single run), its page into `OUT` or, with
/// `docs`, into the checkout's `docs/`.
pub fn own_study(name: &str, out: PathBuf, reuse: bool, docs: bool) -> ExitCode {
    let root = project_root();
    let flags = StudyFlags {
        out: Some(out),
        check: false,
        pages: docs.then(|| root.join("docs")),
        jobs: 1,
        reuse,
        set: vec![],
        yes: false,
        quiet: false,
    };
    study(root.join("studies").join(name), flags)
}

/// `--set name=value` pairs, trimmed; a pair without `=` is one line and exit code 2.
fn set_values(set: &[String]) -> Result<Vec<(String, String)>, ExitCode> {
    set.iter()
        .map(|s| match s.split_once('=') {
            Some((k, v)) => Ok((k.trim().to_string(), v.trim().to_string())),
            None => {
                eprintln!("error: --set {s}: use name=value");
                Err(ExitCode::from(2))
            }
        })
        .collect()
}
