//! `takt bench paper`: the comparison of the reference paper (Touzani et al., RA-L 2021,
//! Sec. V and Fig. 8) on the demo cells p1–p4.
//!
//! Every cell is solved under five weightings of `α·Σ busy + β·max busy` (paper
//! eq. (5)) — the two single-criterion formulations the paper compares against, min-sum
//! (β = 0) and min-max (α = 0), and its own sum-max formulation as EQ (α = β), MM
//! (β ≫ α: α = 1, β = 10) and MS (α ≫ β: α = 10, β = 1); the paper gives no numbers
//! for "≫", these are ours — by each solver (`takt` and `paper-ga`), every run with the
//! same time budget. By default each run is the full pipeline (steps 1–3: collision-free
//! paths with via points), as the paper's figures come from planned, simulated paths;
//! `--no-plan` stops after steps 1–2.
//!
//! Reported per run: the cycle time (largest busy time) and the total motion time. Per
//! cell and solver, the cycle-time change of the sum-max formulation over the
//! single-criterion ones, `(CT_sum-max − CT_single) / CT_single`, with `CT_sum-max` the
//! best (smallest) cycle time of EQ, MM and MS and `CT_single` the best of min-sum and
//! min-max (the paper reports "improved by 11.9 %, 35.9 %, 71.2 % and 70.98 % … compared
//! to the results of the other formulations" without a formula; against the better of
//! them is the reading that claims least). The changes against min-sum and min-max
//! alone are given too.
//!
//! Output: the Markdown tables on stdout and in `OUT_DIR/paper.md`, the grouped bar
//! chart (like the paper's Fig. 8) in `OUT_DIR/paper.png`. Roadmaps come from the usual
//! cache; every run starts from the same cached roadmaps (runs do not save theirs), so
//! no run profits from another's planning.

#[path = "bench_paper/chart.rs"]
mod chart;
#[path = "bench_paper/report.rs"]
mod report;

use super::CliError;
use crate::cell::{demo, Cell};
use crate::collide::World;
use crate::solution::{PointKind, Solution};
use crate::solve::coord::Coordination;
use crate::solve::entry::plan_and_coordinate;
use crate::solve::output::{solution_from_plan, solution_with_paths, solver_info};
use crate::solve::pipeline::{self, PipelineOptions};
use crate::solve::plan::{default_cache_dir, Planner, QueryLimits, RoadmapParams};
use crate::solve::problem::Problem;
use crate::solve::sequence::{solve, SolverKind, SolverOptions};
use crate::solve::{Stop, Weights};
use rayon::prelude::*;
use std::path::{Path, PathBuf};
use std::sync::Mutex;
use std::time::Instant;

/// The arguments of `takt bench paper`.
#[derive(Debug, Clone, clap::Args)]
pub struct PaperArgs {
    /// Time budget of every run, seconds (the same for every solver and weighting).
    #[arg(long, default_value_t = 10.0, allow_negative_numbers = true)]
    pub seconds: f64,
    /// Seed of every run.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Search threads per run.
    #[arg(long, default_value_t = 1)]
    pub threads: usize,
    /// Runs at the same time (default: the cores divided by --threads).
    #[arg(long, default_value_t = 0)]
    pub jobs: usize,
    /// Steps 1-2 only: no collision-free path planning.
    #[arg(long)]
    pub no_plan: bool,
    /// Robot–robot coordination after planning: `off` (the paper's setting: robots may
    /// interfere), `post` or `aware`, as in `takt solve`.
    #[arg(long, default_value = "off")]
    pub coordination: String,
    /// Motion model of every run (default: the cells' own, `trapezoid`;
    /// `max-joint-time` is the paper's eq. (6) for reproducing its tables).
    #[arg(long)]
    pub metric: Option<String>,
    /// Demo cells, comma-separated.
    #[arg(long, default_value = "p1,p2,p3,p4")]
    pub cells: String,
    /// Solvers, comma-separated (takt, paper-ga).
    #[arg(long, default_value = "takt,paper-ga")]
    pub solvers: String,
    /// Folder for paper.md and paper.png.
    #[arg(long, default_value = "benches/results")]
    pub out_dir: PathBuf,
    /// The chart's file (default: OUT_DIR/paper.png).
    #[arg(long)]
    pub chart: Option<PathBuf>,
}

/// One weighting of the objective.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Formulation {
    /// Short name (table, chart legend).
    pub name: &'static str,
    /// Weight of the total busy time.
    pub alpha: f64,
    /// Weight of the cycle time.
    pub beta: f64,
    /// One of the paper's sum-max weightings (not a single criterion).
    pub sum_max: bool,
}

/// The five weightings, in the order of the tables and the chart.
pub(crate) const FORMULATIONS: [Formulation; 5] = [
    Formulation { name: "min-sum", alpha: 1.0, beta: 0.0, sum_max: false },
    Formulation { name: "min-max", alpha: 0.0, beta: 1.0, sum_max: false },
    Formulation { name: "EQ", alpha: 1.0, beta: 1.0, sum_max: true },
    Formulation { name: "MM", alpha: 1.0, beta: 10.0, sum_max: true },
    Formulation { name: "MS", alpha: 10.0, beta: 1.0, sum_max: true },
];

/// The cycle-time improvements the paper reports for problems 1–4 (percent, negative =
/// shorter).
pub(crate) const PAPER_IMPROVEMENT: [(&str, f64); 4] = [("p1", -11.9), ("p2", -35.9), ("p3", -71.2), ("p4", -70.98)];

/// What one run gave.
#[derive(Clone, Debug)]
pub(crate) struct Run {
    /// Demo cell name.
    pub cell: String,
    /// Solver.
    pub solver: SolverKind,
    /// Weighting.
    pub formulation: Formulation,
    /// The figures, or why the run failed.
    pub outcome: Result<Figures, String>,
}

/// The figures of a finished run.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Figures {
    /// Largest busy time, s.
    pub cycle_time: f64,
    /// Sum of motion times, s.
    pub total_motion: f64,
    /// The objective under the run's weights.
    pub objective: f64,
    /// Via points over all paths.
    pub vias: usize,
    /// Wall time of the run, s.
    pub seconds: f64,
    /// The robots keep the margin from each other on the shared clock (`None`: not
    /// checked, steps 1–2).
    pub robots_apart: Option<bool>,
}

/// The settings of the whole comparison after validation.
pub(crate) struct Settings {
    /// The demo cells by name, in the order given.
    pub cells: Vec<(String, Cell)>,
    /// The solvers, in the order given.
    pub solvers: Vec<SolverKind>,
    /// Budget of every run, seconds.
    pub seconds: f64,
    /// Seed of every run.
    pub seed: u64,
    /// Search threads per run.
    pub threads: usize,
    /// Runs at the same time.
    pub jobs: usize,
    /// Steps 1–3 (true) or 1–2.
    pub plan: bool,
    /// The motion model of every run.
    pub metric: crate::motion::Metric,
    /// Robot–robot coordination after planning.
    pub coordination: Coordination,
}

/// Runs `takt bench paper`.
pub fn run(a: &PaperArgs) -> Result<(), CliError> {
    let settings = validate(a)?;
    let chart_path = a.chart.clone().unwrap_or_else(|| a.out_dir.join("paper.png"));
    let table_path = a.out_dir.join("paper.md");
    let cache = default_cache_dir();
    let worlds = build_worlds(&settings, &cache)?;
    let jobs: Vec<(usize, SolverKind, Formulation)> = (0..settings.cells.len()).flat_map(|c| settings.solvers.iter().flat_map(move |&s| FORMULATIONS.iter().map(move |&f| (c, s, f)))).collect();
    eprintln!("bench paper: {} runs of {} s ({}), {} at a time", jobs.len(), settings.seconds, if settings.plan { "steps 1-3" } else { "steps 1-2" }, settings.jobs);
    let pool = rayon::ThreadPoolBuilder::new().num_threads(settings.jobs).build().map_err(|e| CliError::failed(format!("cannot start threads: {e}")))?;
    let done = Mutex::new(0usize);
    let runs: Vec<Run> = pool.install(|| {
        jobs.par_iter()
            .map(|&(c, solver, formulation)| {
                let (name, cell) = &settings.cells[c];
                let outcome = run_one(cell, worlds.get(c), solver, formulation, &settings, &cache);
                let mut n = done.lock().unwrap_or_else(|e| e.into_inner());
                *n += 1;
                match &outcome {
                    Ok(f) => eprintln!("[{n}/{}] {name} {} {}: cycle {:.3} s, total motion {:.3} s ({:.1} s)", jobs.len(), solver.name(), formulation.name, f.cycle_time, f.total_motion, f.seconds),
                    Err(e) => eprintln!("[{n}/{}] {name} {} {}: failed: {e}", jobs.len(), solver.name(), formulation.name),
                }
                Run { cell: name.clone(), solver, formulation, outcome }
            })
            .collect()
    });
    let command = command_line(a);
    let markdown = report::markdown(&runs, &settings, &command, &chart_path, &table_path);
    super::out(markdown.trim_end());
    let write = |path: &Path, bytes: &[u8]| -> Result<(), CliError> {
        if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
            std::fs::create_dir_all(dir).map_err(|e| CliError::failed(format!("{}: cannot create: {e}", dir.display())))?;
        }
        crate::atomic::write_replacing(path, bytes, false).map_err(|e| CliError::failed(format!("{}: cannot write: {e}", path.display())))
    };
    let png = chart::png(&runs, &settings).map_err(|e| CliError::failed(format!("the chart: {e}")))?;
    write(&table_path, markdown.as_bytes())?;
    write(&chart_path, &png)?;
    eprintln!("wrote {} and {}", table_path.display(), chart_path.display());
    let failed: Vec<String> = runs.iter().filter(|r| r.outcome.is_err()).map(|r| format!("{} {} {}", r.cell, r.solver.name(), r.formulation.name)).collect();
    if !failed.is_empty() {
        return Err(CliError::failed(format!("{} run(s) failed (marked in the tables): {}", failed.len(), failed.join(", "))));
    }
    Ok(())
}

/// Checks the arguments and loads the cells.
fn validate(a: &PaperArgs) -> Result<Settings, CliError> {
    crate::solve::stop::check_budget(a.seconds, true).map_err(|e| CliError::bad_input(format!("--seconds: {e}")))?;
    crate::solve::stop::check_threads(a.threads).map_err(|e| CliError::bad_input(format!("--threads: {e}")))?;
    crate::solve::stop::check_threads(a.jobs).map_err(|e| CliError::bad_input(format!("--jobs: {e}")))?;
    let metric_override: Option<crate::motion::Metric> = match &a.metric {
        Some(name) => Some(name.parse().map_err(|e: String| CliError::bad_input(format!("--metric: {e}")))?),
        None => None,
    };
    let list = |s: &str| s.split(',').map(str::trim).filter(|x| !x.is_empty()).map(String::from).collect::<Vec<_>>();
    let mut cells = Vec::new();
    for name in list(&a.cells) {
        let mut cell = demo::load(&name).map_err(|_| CliError::bad_input(format!("--cells: {}", demo::unknown_message(&name))))?;
        if let Some(m) = metric_override {
            cell.settings.metric = m;
        }
        if cells.iter().any(|(n, _)| *n == name) {
            return Err(CliError::bad_input(format!("--cells: {name} is listed twice")));
        }
        cells.push((name, cell));
    }
    let mut solvers = Vec::new();
    for name in list(&a.solvers) {
        let kind = SolverKind::from_name(&name).ok_or_else(|| CliError::bad_input(format!("--solvers: unknown solver '{name}' (expected takt, paper-ga)")))?;
        if !solvers.contains(&kind) {
            solvers.push(kind);
        }
    }
    if cells.is_empty() || solvers.is_empty() {
        return Err(CliError::bad_input("--cells and --solvers need at least one name each"));
    }
    let cores = std::thread::available_parallelism().map(|n| n.get()).unwrap_or(1);
    let threads = if a.threads == 0 { cores } else { a.threads };
    let jobs = if a.jobs == 0 { (cores / threads).max(1) } else { a.jobs };
    let metric = metric_override.unwrap_or_else(|| cells[0].1.settings.metric);
    if let Some((name, _)) = cells.iter().find(|(_, c)| c.settings.metric != metric) {
        return Err(CliError::bad_input(format!("--cells: {name} uses another metric than {}; pass --metric to compare under one", cells[0].0)));
    }
    let coordination = Coordination::from_name(&a.coordination).ok_or_else(|| CliError::bad_input(format!("--coordination: unknown mode '{}' (expected off, post, aware)", a.coordination)))?;
    if a.no_plan && coordination != Coordination::Off {
        return Err(CliError::bad_input("--coordination post/aware needs planned paths: leave out --no-plan"));
    }
    Ok(Settings { cells, solvers, seconds: a.seconds, seed: a.seed, threads, jobs, plan: !a.no_plan, metric, coordination })
}

/// With planning: every cell's collision world, its roadmaps built into the cache once
/// (so that every run starts from the same ones).
fn build_worlds(s: &Settings, cache: &Path) -> Result<Vec<World>, CliError> {
    if !s.plan {
        return Ok(Vec::new());
    }
    let mut worlds = Vec::with_capacity(s.cells.len());
    for (name, cell) in &s.cells {
        let bad = |e: String| CliError::bad_input(format!("{}: {e}", demo::origin(name).display()));
        // Coordinated runs plan around the neighbours at home, as `takt solve` does; the
        // paper's setting plans every robot alone.
        let world = if s.coordination == Coordination::Off {
            World::for_planning_alone(cell).map_err(|e| bad(e.to_string()))?
        } else {
            let prepared = crate::solve::pipeline::prepare(cell).map_err(bad)?;
            if let Some(note) = prepared.note {
                eprintln!("{name}: {note}");
            }
            prepared.world
        };
        world.check_homes().map_err(|e| bad(e.to_string()))?;
        let started = Instant::now();
        let (_, cached) = Planner::new(cell, &world, &roadmap_params(s), QueryLimits::default(), Some(cache)).map_err(|e| CliError::failed(format!("{name}: {e}")))?;
        let built = cached.iter().filter(|c| !**c).count();
        eprintln!("{name}: roadmaps ready ({built} built, {} from the cache, {:.1} s)", cached.len() - built, started.elapsed().as_secs_f64());
        worlds.push(world);
    }
    Ok(worlds)
}

fn roadmap_params(s: &Settings) -> RoadmapParams {
    RoadmapParams { seed: s.seed, ..RoadmapParams::default() }
}

/// One solve of `cell` (steps 1–3 when `world` is given, else steps 1–2).
fn run_one(cell: &Cell, world: Option<&World>, solver: SolverKind, f: Formulation, s: &Settings, cache: &Path) -> Result<Figures, String> {
    let started = Instant::now();
    let weights = Weights { alpha: f.alpha, beta: f.beta };
    let opts = SolverOptions { seed: s.seed, threads: s.threads, ..Default::default() };
    let stop = Stop::after(s.seconds);
    let solution: Solution = match world {
        None => {
            let problem = Problem::build(cell).map_err(|e| e.to_string())?;
            let result = solve(solver, &problem.instance, weights, &stop, &opts).map_err(|e| e.to_string())?;
            solution_from_plan(cell, &problem, &result.plan, weights, solver_info(solver, s.seed, &result))
        }
        Some(world) => {
            let mut problem = Problem::build_checked(cell, Some(world)).map_err(|e| e.to_string())?;
            let (planner, _) = Planner::new(cell, world, &roadmap_params(s), QueryLimits::default(), Some(cache)).map_err(|e| e.to_string())?;
            let popts = PipelineOptions { solver, seconds: s.seconds, ..PipelineOptions::default() };
            let build = |problem: &Problem, outcome: &pipeline::PipelineResult| {
                solution_with_paths(cell, problem, &outcome.result.plan, weights, solver_info(solver, s.seed, &outcome.result), &|r, x, y| outcome.via(r, x, y), true)
            };
            let done = plan_and_coordinate(cell, world, &mut problem, &planner, weights, &stop, &opts, &popts, s.coordination, &build)?;
            if !done.outcome.collision_free() {
                return Err(format!("no collision-free path for {} segment(s)", done.outcome.failed.len()));
            }
            done.solution
        }
    };
    // Off: false where two robots can come closer than the margin at some timing (the
    // paper does not ask); post/aware: false where a conflict stayed unresolved.
    let robots_apart = world.map(|_| solution.collision_free);
    let vias = solution.robots.iter().map(|r| r.path.iter().filter(|p| p.kind == PointKind::Via).count()).sum();
    Ok(Figures { cycle_time: solution.cycle_time, total_motion: solution.total_motion, objective: solution.objective, vias, seconds: started.elapsed().as_secs_f64(), robots_apart })
}

/// The command line that regenerates the results (the options that differ from the
/// defaults).
fn command_line(a: &PaperArgs) -> String {
    let mut s = format!("takt bench paper --seconds {}", a.seconds);
    if a.seed != 1 {
        s += &format!(" --seed {}", a.seed);
    }
    if a.threads != 1 {
        s += &format!(" --threads {}", a.threads);
    }
    if a.jobs != 0 {
        s += &format!(" --jobs {}", a.jobs);
    }
    if a.no_plan {
        s += " --no-plan";
    }
    if a.coordination != "off" {
        s += &format!(" --coordination {}", a.coordination);
    }
    if let Some(m) = &a.metric {
        s += &format!(" --metric {m}");
    }
    if a.cells != "p1,p2,p3,p4" {
        s += &format!(" --cells {}", a.cells);
    }
    if a.solvers != "takt,paper-ga" {
        s += &format!(" --solvers {}", a.solvers);
    }
    if a.out_dir != Path::new("benches/results") {
        s += &format!(" --out-dir {}", a.out_dir.display());
    }
    if let Some(c) = &a.chart {
        s += &format!(" --chart {}", c.display());
    }
    s
}
