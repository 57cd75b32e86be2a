//! The command line: argument definitions (clap), validation into run settings, and
//! dispatch to the library. `main.rs` only parses, calls [`run`] and maps the outcome
//! to an exit code (0 success, 1 the work failed, 2 bad input or usage).

mod bench;
mod bench_coord;
mod bench_motion;
mod bench_paper;
mod bench_tsp;
mod cell_cmd;
mod check_cmd;
mod coordinate_cmd;
mod demo;
mod export_cmd;
mod fit_cmd;
mod gui_cmd;
mod kinematics;
mod parse;
mod record_cmd;
mod render_cmd;
mod solve_cmd;

use clap::{Parser, Subcommand};
use std::path::PathBuf;

/// Exit code for success.
pub const EXIT_OK: i32 = 0;
/// Exit code when the work failed (no feasible solution, no graphics adapter, …).
pub const EXIT_FAILED: i32 = 1;
/// Exit code for bad input or usage.
pub const EXIT_BAD_INPUT: i32 = 2;

/// An error that ends a command: its message and the exit code it maps to.
#[derive(Debug)]
pub struct CliError {
    /// 1 (work failed) or 2 (bad input).
    pub code: i32,
    /// One line (or a few) saying what went wrong and where.
    pub message: String,
}

impl CliError {
    /// Bad input or usage (exit 2).
    pub fn bad_input(message: impl Into<String>) -> Self {
        Self { code: EXIT_BAD_INPUT, message: message.into() }
    }

    /// The work failed (exit 1).
    pub fn failed(message: impl Into<String>) -> Self {
        Self { code: EXIT_FAILED, message: message.into() }
    }
}

impl From<crate::robot::RobotError> for CliError {
    fn from(e: crate::robot::RobotError) -> Self {
        CliError::bad_input(e.to_string())
    }
}

/// takt: plan multi-robot cells for short cycle times.
#[derive(Debug, Parser)]
#[command(name = "takt", version, about, long_about = None, arg_required_else_help = true)]
pub struct Cli {
    /// What to do.
    #[command(subcommand)]
    pub command: Command,
}

/// The subcommands.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// All IK solutions within the joint limits for a flange (or TCP) pose.
    Ik {
        /// A built-in model name (see `takt robots`) or a robot file (*.json, *.urdf).
        robot: String,
        /// Target pose X,Y,Z,W,P,R in the robot base frame (mm, deg).
        #[arg(long, allow_hyphen_values = true, value_name = "X,Y,Z,W,P,R")]
        pose: String,
        /// Tool (flange → TCP) X,Y,Z,W,P,R (mm, deg); without it the pose is the flange's.
        #[arg(long, allow_hyphen_values = true, value_name = "X,Y,Z,W,P,R")]
        tool: Option<String>,
        /// Print JSON instead of a table.
        #[arg(long)]
        json: bool,
    },
    /// Flange (or TCP) pose for a joint vector.
    Fk {
        /// A built-in model name or a robot file.
        robot: String,
        /// Joints J1..J6 in degrees (URDF convention).
        #[arg(long, allow_hyphen_values = true, value_name = "J1,..,J6")]
        joints: String,
        /// Tool (flange → TCP) X,Y,Z,W,P,R (mm, deg).
        #[arg(long, allow_hyphen_values = true, value_name = "X,Y,Z,W,P,R")]
        tool: Option<String>,
        /// Print JSON instead of text.
        #[arg(long)]
        json: bool,
    },
    /// Lists the built-in robot models.
    Robots {
        /// Print JSON instead of a table.
        #[arg(long)]
        json: bool,
    },
    /// Fits collision boxes to a URDF's collision meshes (each link's mesh inside the
    /// union of its boxes), writes them to fit.json and prints the table.
    FitCollision {
        /// A URDF or a robot file (*.json) whose URDF has mesh collision geometry.
        robot: PathBuf,
        /// The output folder (created; files of the same names are replaced).
        #[arg(long)]
        out: PathBuf,
        /// Boxes for the whole robot (at least one per link, at most 8 per link); more is
        /// tighter and slower to check.
        #[arg(long, default_value_t = crate::robot::collision::DEFAULT_BOX_BUDGET)]
        boxes: usize,
        /// Fit the visual meshes (the real shape) instead of the collision meshes (often
        /// one convex hull per link upstream).
        #[arg(long)]
        from_visual: bool,
        /// With --from-visual: also fit this link's collision mesh (parts the visual mesh
        /// lacks); repeatable.
        #[arg(long, value_name = "LINK")]
        add_collision: Vec<String>,
        /// Print JSON instead of a table.
        #[arg(long)]
        json: bool,
    },
    /// Loads and checks a cell file: structure, robot models, meshes, reachability.
    Validate {
        /// The cell file (*.cell.json).
        cell: PathBuf,
        /// Print JSON (`{"valid": bool, "problems": [...]}`) instead of text.
        #[arg(long)]
        json: bool,
    },
    /// Adds targets from a CSV file (`id,x,y,z,w,p,r[,process_time]`) to a cell.
    Import {
        /// The cell to add to.
        cell: PathBuf,
        /// The CSV file.
        csv: PathBuf,
        /// Where to write the result (default: the cell file itself, kept as .bak).
        #[arg(long)]
        out: Option<PathBuf>,
    },
    /// Solves a cell: assigns and orders targets per robot and picks configurations.
    Solve {
        /// The cell file (*.cell.json).
        cell: PathBuf,
        /// Write the solution file here (*.solution.json).
        #[arg(long)]
        out: Option<PathBuf>,
        /// Weight of the total busy time (default: the cell's setting).
        #[arg(long, allow_negative_numbers = true)]
        alpha: Option<f64>,
        /// Weight of the cycle time (default: the cell's setting).
        #[arg(long, allow_negative_numbers = true)]
        beta: Option<f64>,
        /// Time limit in seconds (default: the cell's setting).
        #[arg(long, allow_negative_numbers = true)]
        seconds: Option<f64>,
        /// Random seed (default: the cell's setting).
        #[arg(long)]
        seed: Option<u64>,
        /// Iteration limit per search thread; with it a run is deterministic.
        #[arg(long)]
        iterations: Option<u64>,
        /// Solver: takt (default) or paper-ga (the paper's genetic algorithms).
        #[arg(long, default_value = "takt")]
        solver: String,
        /// Steps 1-2 only: no collision-free path planning.
        #[arg(long)]
        no_plan: bool,
        /// Print the solution JSON on stdout.
        #[arg(long)]
        json: bool,
        /// Search threads (default: all cores).
        #[arg(long, default_value_t = 0)]
        threads: usize,
        /// Robot–robot interference: aware (default), post (zones and waits after
        /// planning) or off (ignored; the solution is then not collision-free when robots
        /// can interfere).
        #[arg(long, default_value = "aware")]
        coordination: String,
    },
    /// Validates a solution against its cell, independently of the solver.
    Check {
        /// The cell file (*.cell.json).
        cell: PathBuf,
        /// The solution file (*.solution.json).
        solution: PathBuf,
        /// Print JSON (`{"valid", "errors", "cycle_time", "total_motion"}`) instead of text.
        #[arg(long)]
        json: bool,
    },
    /// Replaces a solution's interlock zones and planned waits (its paths unchanged):
    /// the coordination stage alone.
    Coordinate {
        /// The cell file (*.cell.json).
        cell: PathBuf,
        /// The solution file (*.solution.json).
        solution: PathBuf,
        /// Write the coordinated solution here (not one of the inputs).
        #[arg(long)]
        out: PathBuf,
        /// post (zones and waits) or off (none; conflicts reported only).
        #[arg(long, default_value = "post")]
        mode: String,
        /// Also search the acquire points and grant priority (as `aware` does for the
        /// plan it keeps).
        #[arg(long)]
        thorough: bool,
    },
    /// Writes a built-in demo cell (`--list` lists them; p1..p4 are the paper's sizes).
    Demo {
        /// Demo name (p1, p2, p3, p4, panel245, shared2).
        name: Option<String>,
        /// List the demo cells.
        #[arg(long)]
        list: bool,
        /// Where to write the cell file.
        #[arg(long)]
        out: Option<PathBuf>,
    },
    /// Renders the cell (and a solution, a roadmap) to a PNG without a window.
    Render {
        /// The cell file (*.cell.json).
        cell: PathBuf,
        /// A solution of the cell to draw (tours, via points, target colours).
        #[arg(long)]
        solution: Option<PathBuf>,
        /// Draw this robot's roadmap (TCP positions of its nodes and edges).
        #[arg(long, value_name = "ROBOT")]
        prm: Option<String>,
        /// The PNG to write.
        #[arg(long)]
        out: PathBuf,
        /// Image size in pixels, WIDTHxHEIGHT.
        #[arg(long, default_value = "1600x900", allow_hyphen_values = true)]
        size: String,
        /// View: iso, top, front or side.
        #[arg(long, default_value = "iso")]
        view: String,
        /// Print the adapter and timings (start-up, scene, frame, encode) as JSON.
        #[arg(long)]
        json: bool,
        /// Draw the cycle stopped at this time, seconds (needs --solution): the frame
        /// `takt record` shows then, caption included.
        #[arg(long, value_name = "SECONDS", allow_hyphen_values = true)]
        at: Option<f64>,
    },
    /// Films a solution's cycle headless: MP4 (H.264) or GIF, with a caption of the clock
    /// and each robot's state.
    Record {
        /// The cell file (*.cell.json).
        cell: PathBuf,
        /// The solution to film.
        solution: PathBuf,
        /// The video to write: *.mp4 or *.gif.
        #[arg(long)]
        out: PathBuf,
        /// Frame size in pixels, WIDTHxHEIGHT (even numbers for MP4).
        #[arg(long, default_value = "1280x720", allow_hyphen_values = true)]
        size: String,
        /// Frames per second of the video (1–120; at most 50 for GIF).
        #[arg(long, default_value_t = 30, allow_hyphen_values = true)]
        fps: u32,
        /// Cycle seconds per video second (2 plays the cycle twice as fast).
        #[arg(long, default_value_t = 1.0, allow_hyphen_values = true)]
        speed: f64,
        /// Camera: iso, top, front, side, or orbit (one turn over the film).
        #[arg(long, default_value = "iso")]
        view: String,
        /// Times the cycle is shown.
        #[arg(long, default_value_t = 1, allow_hyphen_values = true)]
        loops: u32,
        /// Print frames, duration, size and frames rendered per second as JSON.
        #[arg(long)]
        json: bool,
    },
    /// Writes one robot program per robot of a solution (FANUC LS, KUKA KRL, ABB RAPID, CSV).
    Export(export_cmd::ExportArgs),
    /// The desktop app on a cell (default: the built-in demo p4); `takt` alone does the same.
    Gui(gui_cmd::GuiArgs),
    /// Benchmarks (JSON on stdout).
    Bench {
        /// Which benchmark.
        #[command(subcommand)]
        which: BenchCommand,
    },
}

/// Search budget and reproducibility of a benchmark run.
#[derive(Debug, clap::Args)]
pub struct SearchArgs {
    /// Time limit, seconds.
    #[arg(long, default_value_t = 10.0)]
    pub seconds: f64,
    /// Seed.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Search threads (default: all cores).
    #[arg(long, default_value_t = 0)]
    pub threads: usize,
    /// Iteration limit per thread (deterministic runs).
    #[arg(long)]
    pub iterations: Option<u64>,
}

/// The benchmarks.
#[derive(Debug, Subcommand)]
pub enum BenchCommand {
    /// IK throughput: all solutions of random reachable poses.
    Ik {
        /// A built-in model name or a robot file.
        robot: String,
        /// Number of poses.
        #[arg(long, default_value_t = 100_000)]
        poses: usize,
        /// Seed of the random joint vectors the poses come from.
        #[arg(long, default_value_t = 1)]
        seed: u64,
    },
    /// Builds one robot's roadmap with every edge validated, on one core.
    Prm {
        /// The cell file.
        cell: PathBuf,
        /// Robot name in the cell.
        #[arg(long)]
        robot: String,
        /// Number of roadmap nodes.
        #[arg(long, default_value_t = 7000)]
        nodes: usize,
        /// Sampling seed.
        #[arg(long, default_value_t = 1)]
        seed: u64,
    },
    /// Multiple TSP on a TSPLIB / mTSPLib / Set-I file (depot = first node, real
    /// Euclidean distances).
    Mtsp {
        /// The instance file.
        file: PathBuf,
        /// Number of salesmen.
        #[arg(long)]
        salesmen: usize,
        /// minmax (longest tour) or minsum (total length).
        #[arg(long, default_value = "minmax")]
        objective: String,
        /// Time, seed, threads, iterations.
        #[command(flatten)]
        run: SearchArgs,
    },
    /// The paper's comparison: min-sum, min-max, EQ, MM, MS weightings on p1-p4 with both solvers (Markdown table, PNG chart).
    Paper(bench_paper::PaperArgs),
    /// Robot–robot coordination off / post / aware on one plan per cell: cycle, waits, zones, check (Markdown table).
    Coordination(bench_coord::CoordArgs),
    /// A solution's segment and cycle times against an independent time-optimal
    /// parameterisation of the same path (phase-plane integration).
    Motion {
        /// The cell file.
        cell: PathBuf,
        /// The solution file.
        solution: PathBuf,
        /// Metric for takt's times (default: the cell's): max-joint-time, trapezoid, s-curve.
        #[arg(long)]
        metric: Option<String>,
        /// Grid points per segment of the reference integration.
        #[arg(long, default_value_t = crate::bench::topp::DEFAULT_GRID)]
        grid: usize,
    },
    /// Generalised TSP on a GTSPLIB file (TSPLIB distance rounding).
    Gtsp {
        /// The instance file (*.gtsp).
        file: PathBuf,
        /// Time, seed, threads, iterations.
        #[command(flatten)]
        run: SearchArgs,
    },
}

/// Runs a parsed command line.
pub fn run(cli: Cli) -> Result<(), CliError> {
    match cli.command {
        Command::Ik { robot, pose, tool, json } => kinematics::ik(&robot, &pose, tool.as_deref(), json),
        Command::Fk { robot, joints, tool, json } => kinematics::fk(&robot, &joints, tool.as_deref(), json),
        Command::Robots { json } => kinematics::robots(json),
        Command::FitCollision { robot, out, boxes, from_visual, add_collision, json } => {
            fit_cmd::run(&fit_cmd::FitArgs { robot: &robot, out: &out, boxes, from_visual, add_collision: &add_collision, json })
        }
        Command::Validate { cell, json } => cell_cmd::validate(&cell, json),
        Command::Import { cell, csv, out } => cell_cmd::import(&cell, &csv, out.as_deref()),
        Command::Solve { cell, out, alpha, beta, seconds, seed, iterations, solver, no_plan, json, threads, coordination } => {
            solve_cmd::run(solve_cmd::SolveArgs { cell, out, alpha, beta, seconds, seed, iterations, solver, no_plan, json, threads, coordination })
        }
        Command::Check { cell, solution, json } => check_cmd::check(&cell, &solution, json),
        Command::Coordinate { cell, solution, out, mode, thorough } => coordinate_cmd::run(&cell, &solution, &out, &mode, thorough),
        Command::Demo { name, list, out } => demo::demo(name.as_deref(), list, out.as_deref()),
        Command::Render { cell, solution, prm, out, size, view, json, at } => {
            render_cmd::render(&render_cmd::RenderArgs { cell: &cell, solution: solution.as_deref(), prm: prm.as_deref(), out: &out, size: &size, view: &view, json, at })
        }
        Command::Record { cell, solution, out, size, fps, speed, view, loops, json } => {
            record_cmd::run(&record_cmd::RecordArgs { cell: &cell, solution: &solution, out: &out, size: &size, fps, speed, view: &view, loops, json })
        }
        Command::Export(args) => export_cmd::run(&args),
        Command::Gui(args) => gui_cmd::run(args),
        Command::Bench { which } => match which {
            BenchCommand::Ik { robot, poses, seed } => bench::ik(&robot, poses, seed),
            BenchCommand::Prm { cell, robot, nodes, seed } => bench::prm(&cell, &robot, nodes, seed),
            BenchCommand::Mtsp { file, salesmen, objective, run } => bench_tsp::mtsp(&file, salesmen, &objective, run.seconds, run.seed, run.threads, run.iterations),
            BenchCommand::Paper(args) => bench_paper::run(&args),
            BenchCommand::Coordination(args) => bench_coord::run(&args),
            BenchCommand::Motion { cell, solution, metric, grid } => bench_motion::run(&cell, &solution, metric.as_deref(), grid),
            BenchCommand::Gtsp { file, run } => bench_tsp::gtsp(&file, run.seconds, run.seed, run.threads, run.iterations),
        },
    }
}

/// Prints a line to stdout; a closed pipe (`takt … | head`) ends quietly.
pub(crate) fn out(text: &str) {
    use std::io::Write;
    let mut stdout = std::io::stdout().lock();
    if writeln!(stdout, "{text}").is_err() {
        std::process::exit(EXIT_OK);
    }
}
