//! The command line's arguments, as clap parses them.
use clap::{Parser, Subcommand};
use std::path::PathBuf;

#[derive(Parser)]
#[command(
    name = "fdem",
    version,
    about = "FEM/DEM simulation of masonry, scripted in Rhai"
)]
pub struct Cli {
    /// Worker threads (default: all cores).
    #[arg(long, global = true)]
    pub threads: Option<usize>,
    #[command(subcommand)]
    pub command: Command,
}

#[derive(Subcommand)]
pub enum Command {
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
        /// Colour the triangles by `blocks` (default), `displacement`, `velocity` or `fidelity` (each block's at that frame).
        #[arg(long, default_value = "blocks")]
        colour: String,
    },
    /// Runs studies/validation.rhai, the validation walls (about 10 minutes on 2 cores), and writes validation.md into OUT (docs/ with --docs).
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
    /// Runs studies/speed_accuracy.rhai, the J4D and dry-stone speed–accuracy sweeps (about 6 minutes on 2 cores), and writes speed-accuracy.md into OUT (docs/ with --docs).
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
        /// Declare the cases and build the first of every scene, without running any.
        #[arg(long)]
        check: bool,
        /// Where the reduction writes its pages and charts (default: OUT).
        #[arg(long)]
        pages: Option<PathBuf>,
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

/// What `fdem script` and `fdem check` share: parameters, limits and where modules are found.
#[derive(clap::Args)]
pub struct ScriptArgs {
    /// A value for the script's `param(name, default)`, as name=value (repeatable).
    #[arg(long = "set", value_name = "NAME=VALUE")]
    pub set: Vec<String>,
    /// Raise the script's operation limit (default 1e8).
    #[arg(long)]
    pub max_operations: Option<u64>,
    /// Refuse meshes of more triangles than this, before meshing (default 4e6; overrides
    /// the script's numerics `max_triangles`).
    #[arg(long, value_name = "N")]
    pub max_triangles: Option<f64>,
    /// A folder of your own modules, searched after the script's folder (repeatable; also
    /// FDEM_PATH, a list like PATH).
    #[arg(long = "import-path", value_name = "DIR")]
    pub import_path: Vec<PathBuf>,
    /// A folder whose modules replace the embedded stdlib's (also FDEM_STDLIB).
    #[arg(long, value_name = "DIR")]
    pub stdlib: Option<PathBuf>,
}
