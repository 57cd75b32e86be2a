//! `takt solve`: steps 1–2 (sequence and configurations) on a cell, a per-robot
//! summary, the solution file.

use super::cell_cmd::load_checked;
use super::{out, CliError};
use crate::solve::coord::Coordination;
use crate::solve::output::{solution_from_plan, solver_info};
use crate::solve::problem::Problem;
use crate::solve::sequence::{solve, SolverKind, SolverOptions};
use crate::solve::{Progress, Stop, Weights};
use std::io::{IsTerminal, Write};
use std::path::PathBuf;
use std::sync::mpsc;

/// The validated settings of one `takt solve` run.
#[derive(Debug, Clone)]
pub struct SolveArgs {
    /// The cell file.
    pub cell: PathBuf,
    /// Where to write the solution.
    pub out: Option<PathBuf>,
    /// Override of the cell's α.
    pub alpha: Option<f64>,
    /// Override of the cell's β.
    pub beta: Option<f64>,
    /// Override of the cell's time limit.
    pub seconds: Option<f64>,
    /// Override of the cell's seed.
    pub seed: Option<u64>,
    /// Iteration limit per search thread (deterministic runs).
    pub iterations: Option<u64>,
    /// Solver name.
    pub solver: String,
    /// Skip step 3 (path planning).
    pub no_plan: bool,
    /// Print the solution JSON on stdout.
    pub json: bool,
    /// Search threads (0 = all cores).
    pub threads: usize,
    /// Robot–robot coordination: `aware`, `post` or `off`.
    pub coordination: String,
}

fn check_number(name: &str, v: Option<f64>, positive: bool) -> Result<(), CliError> {
    if let Some(x) = v {
        if !x.is_finite() || x < 0.0 || (positive && x == 0.0) {
            let what = if positive { "a positive number" } else { "a non-negative number" };
            return Err(CliError::bad_input(format!("--{name}: {x} must be {what}")));
        }
    }
    Ok(())
}

/// Runs `takt solve`.
pub fn run(a: SolveArgs) -> Result<(), CliError> {
    let kind = SolverKind::from_name(&a.solver).ok_or_else(|| CliError::bad_input(format!("--solver: unknown solver '{}' (expected takt or paper-ga)", a.solver)))?;
    check_number("alpha", a.alpha, false)?;
    check_number("beta", a.beta, false)?;
    if let Some(x) = a.seconds {
        crate::solve::stop::check_budget(x, true).map_err(|e| CliError::bad_input(format!("--seconds: {e}")))?;
    }
    crate::solve::stop::check_threads(a.threads).map_err(|e| CliError::bad_input(format!("--threads: {e}")))?;
    if let Some(out) = &a.out {
        crate::atomic::check_output(out, &[&a.cell]).map_err(|e| CliError::bad_input(format!("--out: {e}")))?;
    }
    let mode = Coordination::from_name(&a.coordination).ok_or_else(|| CliError::bad_input(format!("--coordination: unknown mode '{}' (expected aware, post or off)", a.coordination)))?;
    let cell = load_checked(&a.cell)?;
    let weights = Weights { alpha: a.alpha.unwrap_or(cell.settings.alpha), beta: a.beta.unwrap_or(cell.settings.beta) };
    if weights.alpha + weights.beta <= 0.0 {
        return Err(CliError::bad_input("alpha and beta cannot both be zero"));
    }
    let seconds = a.seconds.unwrap_or(cell.settings.seconds);
    let seed = a.seed.unwrap_or(cell.settings.seed);
    if !a.no_plan {
        return run_pipeline(&a, &cell, kind, weights, seconds, seed, mode);
    }
    let problem = Problem::build(&cell).map_err(|e| CliError::bad_input(format!("{}: {e}", a.cell.display())))?;

    let result = with_progress(&a, seconds, seed, |stop, opts| solve(kind, &problem.instance, weights, stop, opts)).map_err(|e| CliError::failed(format!("{}: {e}", a.cell.display())))?;

    let solution = solution_from_plan(&cell, &problem, &result.plan, weights, solver_info(kind, seed, &result));
    let header = run_header(&cell, kind, &format!("{} iterations in {:.1} s, seed {seed}", result.iterations, result.seconds));
    finish(&a, &solution, &[header], "segments not collision-checked (--no-plan)")
}

/// Writes the solution file, then prints it (`--json`) or the per-robot summary.
fn finish(a: &SolveArgs, solution: &crate::solution::Solution, header: &[String], closing: &str) -> Result<(), CliError> {
    if let Some(path) = &a.out {
        solution.save(path).map_err(|e| CliError::failed(e.to_string()))?;
    }
    if a.json {
        out(solution.to_json_string().trim_end());
        return Ok(());
    }
    for line in header {
        out(line);
    }
    out(&format!("{:<8} {:>7} {:>5} {:>10} {:>10}  sequence", "robot", "targets", "via", "motion s", "busy s"));
    for r in &solution.robots {
        let vias = r.path.iter().filter(|p| p.kind == crate::solution::PointKind::Via).count();
        out(&format!("{:<8} {:>7} {:>5} {:>10.3} {:>10.3}  {}", r.name, r.targets.len(), vias, r.motion_time, r.busy_time, r.targets.join(" ")));
    }
    out(&format!(
        "cycle time {:.3} s, total motion {:.3} s, objective {:.4} (alpha {}, beta {}); {closing}",
        solution.cycle_time, solution.total_motion, solution.objective, solution.alpha, solution.beta
    ));
    if let Some(m) = solution.metric {
        // Say which clock the figures are on, and that its limits may be assumed ones.
        out(&format!("times: metric {m} — {}; `takt robots` says where the joint limits come from", m.describe()));
    }
    if let Some(path) = &a.out {
        out(&format!("wrote {}", path.display()));
    }
    Ok(())
}

/// A cell planned (steps 1–3) and coordinated: the solution, the collision world, the
/// coordination report and the report lines of the run.
pub(crate) struct Planned {
    /// Every robot's path, clear of obstacles, with zones and waits (none for `off`).
    pub solution: crate::solution::Solution,
    /// The cell's collision world.
    pub world: crate::collide::World,
    /// What the coordination stage did.
    pub coord: crate::solve::coord::CoordReport,
    /// The cycle time of the plan before coordination (no waits).
    pub cycle_alone: f64,
    /// What the run did (solver, rounds, roadmaps, segments, the aware search).
    pub header: Vec<String>,
}

/// The full pipeline (steps 1–3): collision world, problem without colliding
/// configurations, roadmaps (cached on disk), iterated solve/check/plan, then the
/// coordination stage (`aware`: the interference-aware search in the rest of the
/// budget; [`crate::solve::entry`]); exit 1 when a segment cannot be planned around the
/// obstacles.
#[allow(clippy::too_many_arguments)]
pub(crate) fn planned(a: &SolveArgs, cell: &crate::cell::Cell, kind: SolverKind, weights: Weights, seconds: f64, seed: u64, mode: Coordination) -> Result<Planned, CliError> {
    use crate::solve::entry::{plan_and_coordinate, Coordinated};
    use crate::solve::output::solution_with_paths;
    use crate::solve::pipeline::{self, PipelineOptions, PipelineResult};
    use crate::solve::plan::{default_cache_dir, Planner, QueryLimits, RoadmapParams};
    let started = std::time::Instant::now();
    let name = a.cell.display().to_string();
    let pipeline::Prepared { world, mut problem, note } = pipeline::prepare(cell).map_err(|e| CliError::bad_input(format!("{name}: {e}")))?;
    if let Some(note) = note {
        eprintln!("warning: {note}");
    }
    let cache = default_cache_dir();
    let params = RoadmapParams { seed, ..RoadmapParams::default() };
    let (planner, cached) = Planner::new(cell, &world, &params, QueryLimits::default(), Some(&cache)).map_err(|e| CliError::failed(format!("{name}: {e}")))?;
    let from_cache = cached.iter().filter(|c| **c).count();
    let popts = PipelineOptions { solver: kind, seconds, ..PipelineOptions::default() };
    let build = |problem: &Problem, outcome: &PipelineResult| {
        let info = crate::solution::SolverInfo { roadmaps_from_cache: Some(from_cache), planned_segments: Some(outcome.edges_planned), ..solver_info(kind, seed, &outcome.result) };
        solution_with_paths(cell, problem, &outcome.result.plan, weights, info, &|r, x, y| outcome.via(r, x, y), true)
    };
    let done = with_progress(a, seconds, seed, |stop, opts| plan_and_coordinate(cell, &world, &mut problem, &planner, weights, stop, opts, &popts, mode, &build))
        .map_err(|e| CliError::failed(format!("{name}: {e}")))?;
    let Coordinated { outcome, solution, coord, cycle_alone, search } = done;
    if let Err(e) = planner.save_changed(&cache) {
        eprintln!("warning: the roadmap cache could not be written: {e}");
    }
    if !outcome.collision_free() {
        let list: Vec<String> = outcome.failed.iter().map(|&(r, x, y)| format!("{}: {} -> {}", cell.robots[r].name, node_name(cell, &problem, r, x), node_name(cell, &problem, r, y))).collect();
        return Err(CliError::failed(format!("{name}: no collision-free path found for {} segment(s): {}", list.len(), list.join("; "))));
    }
    let result = &outcome.result;
    let mut header = vec![
        run_header(cell, kind, &format!("{} iterations, {} rounds, {:.1} s, seed {seed}", result.iterations, outcome.rounds, started.elapsed().as_secs_f64())),
        format!("roadmaps: {from_cache} of {} loaded from the cache; {} segments checked, {} planned around obstacles", cell.robots.len(), outcome.edges_checked, outcome.edges_planned),
    ];
    if let Some(s) = search {
        let kept = match s.last_kept {
            Some((n, t)) if !s.kept.is_empty() => format!("kept {} (the last at plan {n}, {t:.1} s into the search)", s.kept.join(", ")),
            _ => "nothing kept".to_string(),
        };
        let starts = if s.routing_starts.len() > 1 {
            let each: Vec<String> = s.routing_starts.iter().map(|o| format!("{o:.4}")).collect();
            format!(" from the best of {} routing plans (coordinated objectives {})", s.routing_starts.len(), each.join(" / "))
        } else {
            String::new()
        };
        header.push(format!(
            "aware search{starts}: {} coordinated plans, cycle {:.3} s → {:.3} s, objective {:.4} → {:.4}; {kept}",
            s.evaluations, s.start_cycle, solution.cycle_time, s.start_objective, solution.objective
        ));
    }
    Ok(Planned { solution, world, coord, cycle_alone, header })
}

/// The full pipeline with the coordination stage (`mode`), then the file and the
/// summary.
#[allow(clippy::too_many_arguments)]
fn run_pipeline(a: &SolveArgs, cell: &crate::cell::Cell, kind: SolverKind, weights: Weights, seconds: f64, seed: u64, mode: Coordination) -> Result<(), CliError> {
    let Planned { solution, coord, cycle_alone, mut header, .. } = planned(a, cell, kind, weights, seconds, seed, mode)?;
    header.push(format!(
        "coordination {}: {} conflicting stretch pairs between {} robot pairs, {} zones, total wait {:.3} s, cycle {:.3} s alone → {:.3} s ({:.2} s)",
        mode.name(),
        coord.conflicts,
        coord.pairs_in_conflict,
        coord.zones,
        coord.total_wait,
        cycle_alone,
        solution.cycle_time,
        coord.seconds
    ));
    for line in coord.unresolved.iter().take(10) {
        header.push(format!("warning: unresolved: {line}"));
    }
    if coord.unresolved.len() > 10 {
        header.push(format!("warning: … and {} more unresolved conflicts", coord.unresolved.len() - 10));
    }
    let closing = if solution.collision_free {
        "every segment collision-free, robots coordinated"
    } else if mode == Coordination::Off {
        "segments clear of obstacles; robots may interfere (--coordination off): collision_free false"
    } else {
        "segments clear of obstacles, but robots can meet a neighbour standing at home: collision_free false"
    };
    finish(a, &solution, &header, closing)
}

/// A node of robot `r` for messages: "home" or the target id.
fn node_name(cell: &crate::cell::Cell, problem: &Problem, r: usize, n: crate::solve::NodeId) -> String {
    match problem.nodes[r][n as usize] {
        crate::solve::problem::NodeKind::Home => "home".into(),
        crate::solve::problem::NodeKind::Target { target, .. } => cell.targets[target].id.clone(),
    }
}

/// Runs `work` with the run's stop and solver options, drawing the progress bar on a
/// terminal from the solver's events until `work` returns.
fn with_progress<R>(a: &SolveArgs, seconds: f64, seed: u64, work: impl FnOnce(&Stop, &SolverOptions) -> R) -> R {
    let (tx, rx) = mpsc::channel::<Progress>();
    let opts = SolverOptions { seed, threads: a.threads, progress: Some(tx), initial: None };
    let stop = Stop::after(seconds).with_iterations(a.iterations);
    let show = std::io::stderr().is_terminal() && !a.json;
    std::thread::scope(|s| {
        let bar = s.spawn(move || progress_bar(rx, seconds, show));
        let r = work(&stop, &opts);
        // Dropping the options drops the sender, which ends the bar.
        drop(opts);
        let _ = bar.join();
        r
    })
}

/// Draws a one-line progress display on stderr until the solver drops its sender.
fn progress_bar(rx: mpsc::Receiver<Progress>, seconds: f64, show: bool) {
    let mut last: Option<Progress> = None;
    let started = std::time::Instant::now();
    loop {
        match rx.recv_timeout(std::time::Duration::from_millis(200)) {
            Ok(p) => last = Some(p),
            Err(mpsc::RecvTimeoutError::Timeout) => {}
            Err(mpsc::RecvTimeoutError::Disconnected) => break,
        }
        if show {
            let t = started.elapsed().as_secs_f64();
            let frac = (t / seconds).clamp(0.0, 1.0);
            let filled = (frac * 30.0) as usize;
            let best = last.as_ref().map(|p| format!("best {:.4}  cycle {:.3} s  total {:.3} s", p.objective, p.cycle_time, p.total)).unwrap_or_default();
            let mut e = std::io::stderr().lock();
            let _ = write!(e, "\r[{}{}] {:>5.1}/{:.0} s  {best}   ", "#".repeat(filled), " ".repeat(30 - filled), t, seconds);
            let _ = e.flush();
        }
    }
    if show {
        let _ = writeln!(std::io::stderr());
    }
}

/// The first line of a solve's report: the cell, its size, the solver and `run` (how it
/// ran) in parentheses.
fn run_header(cell: &crate::cell::Cell, kind: SolverKind, run: &str) -> String {
    format!("{}: {} targets, {} robots, solver {} ({run})", cell.name, cell.targets.len(), cell.robots.len(), kind.name())
}
