//! The optimiser on a background thread. The UI starts a [`Worker`] with a copy of the
//! cell, reads its [`Event`]s once per frame ([`Worker::poll`]) and stops it with
//! [`Worker::cancel`]. The worker never touches the UI's cell; a panic inside it is
//! caught and comes back as [`Event::Failed`].
//!
//! While the solver runs, its progress reports ([`crate::solve::Progress`]) are turned
//! into samples for the convergence plot and, a few times a second, into a displayable
//! [`Solution`] of the current best tours (configurations chosen by the exact DP for
//! the reported order; segments straight until step 3 has planned them). Roadmaps are
//! reported as they are built and whenever a query grows one.

use crate::cell::Cell;
use crate::geom::Joints;
use crate::render::RoadmapView;
use crate::solution::Solution;
use crate::solve::configs::{optimal_nodes, DpScratch};
use crate::solve::output::{solution_from_plan, solution_with_paths, solver_info};
use crate::solve::pipeline::{self, PipelineOptions};
use crate::solve::plan::{default_cache_dir, EdgeState, Planner, QueryLimits, Roadmap, RoadmapParams};
use crate::solve::problem::Problem;
use crate::solve::sequence::{solve, SolverKind, SolverOptions};
use crate::solve::stop::RoadmapProgress;
use crate::solve::{Plan, Progress, Route, Stop, Weights};
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc::{self, Receiver, RecvTimeoutError, Sender};
use std::sync::Arc;
use std::time::{Duration, Instant};

/// How often the current best is turned into a displayable solution, at most.
const BEST_EVERY: Duration = Duration::from_millis(150);

/// How often the roadmaps are looked at for growth.
const ROADMAP_EVERY: Duration = Duration::from_millis(500);

/// What to solve and how.
#[derive(Clone)]
pub struct RunRequest {
    /// A copy of the cell (weights, time limit, seed and metric from its settings).
    pub cell: Cell,
    /// The step 1–2 solver.
    pub solver: SolverKind,
    /// Robot–robot coordination after planning (`aware`, `post`, `off`).
    pub coordination: crate::solve::coord::Coordination,
    /// Plan collision-free paths (step 3); otherwise straight segments, unchecked.
    pub plan_paths: bool,
    /// Search threads (0 = all cores).
    pub threads: usize,
    /// Roadmap cache folder (`None`: no cache).
    pub cache_dir: Option<PathBuf>,
}

impl RunRequest {
    /// A request for `cell` with the default solver and coordination, path planning on,
    /// all cores and the user's roadmap cache.
    pub fn new(cell: Cell) -> Self {
        RunRequest { cell, solver: SolverKind::Takt, coordination: crate::solve::coord::Coordination::default(), plan_paths: true, threads: 0, cache_dir: Some(default_cache_dir()) }
    }
}

/// One point of the convergence plot.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sample {
    /// Seconds since the run started.
    pub t: f64,
    /// Iterations of the reporting search thread.
    pub iteration: u64,
    /// Best objective.
    pub objective: f64,
    /// Its cycle time.
    pub cycle_time: f64,
    /// Its total busy time.
    pub total: f64,
}

/// A robot's roadmap as the plots need it: nodes and edges, with edge states.
#[derive(Clone, Debug, Default)]
pub struct RoadmapData {
    /// Robot index in the cell.
    pub robot: usize,
    /// Node configurations (radians).
    pub nodes: Vec<Joints>,
    /// Edges as node pairs, with whether they were found collision-free (`Some(true)`),
    /// colliding (`Some(false)`) or not checked yet (`None`).
    pub edges: Vec<(u32, u32, Option<bool>)>,
}

impl RoadmapData {
    /// The plot data of `map`.
    pub fn of(map: &Roadmap) -> Self {
        let edges = map
            .edges()
            .iter()
            .enumerate()
            .map(|(i, e)| {
                let state = match map.edge_state(i) {
                    EdgeState::Unknown => None,
                    EdgeState::Valid => Some(true),
                    EdgeState::Invalid => Some(false),
                };
                (e.a, e.b, state)
            })
            .collect();
        RoadmapData { robot: map.robot(), nodes: map.nodes().to_vec(), edges }
    }
}

/// A robot's roadmap for the plots and the 3D view.
#[derive(Clone, Debug)]
pub struct RoadmapShow {
    /// For the joint plot.
    pub data: RoadmapData,
    /// For the 3D view (TCP positions), with the robot's planned path when known.
    pub view: RoadmapView,
}

impl RoadmapShow {
    /// Both views of `map`, with the joint path `path` highlighted.
    pub fn new(cell: &Cell, map: &Roadmap, path: Option<&[Joints]>) -> Self {
        RoadmapShow { data: RoadmapData::of(map), view: RoadmapView::from_roadmap(cell, map, path) }
    }
}

/// The result of a finished run.
pub struct Finished {
    /// The solution.
    pub solution: Solution,
    /// The roadmaps of every robot, their paths highlighted (empty without path
    /// planning).
    pub roadmaps: Vec<RoadmapShow>,
    /// Things the user should know (segments that could not be planned, cache trouble).
    pub warnings: Vec<String>,
    /// Wall time of the whole run, seconds.
    pub seconds: f64,
}

/// What the worker reports.
pub enum Event {
    /// What it is doing now ("building roadmaps", "solving", …).
    Stage(String),
    /// A convergence sample.
    Sample(Sample),
    /// The current best, displayable.
    Best(Box<Solution>),
    /// A robot's roadmap, as built or after it grew.
    Roadmap(Box<RoadmapShow>),
    /// The run ended with a result.
    Finished(Box<Finished>),
    /// The run failed or panicked; the message says why.
    Failed(String),
}

/// A running (or finished) background job.
pub struct Worker {
    rx: Receiver<Event>,
    cancel: Arc<AtomicBool>,
    started: Instant,
    done: bool,
    handle: Option<std::thread::JoinHandle<()>>,
}

impl Worker {
    /// Starts solving `req` on a new thread; `notify` is called after every event (to
    /// wake the UI).
    pub fn start(req: RunRequest, notify: impl Fn() + Send + Sync + 'static) -> Worker {
        Worker::spawn(move |out| run(req, out), notify)
    }

    /// Runs `job` on a new thread, catching a panic as [`Event::Failed`]. The job sends
    /// its events through the [`Outbox`] and returns its result.
    pub fn spawn(job: impl FnOnce(&Outbox) -> Result<Finished, String> + Send + 'static, notify: impl Fn() + Send + Sync + 'static) -> Worker {
        let (tx, rx) = mpsc::channel();
        let cancel = Arc::new(AtomicBool::new(false));
        let outbox = Outbox { tx, cancel: cancel.clone(), notify: Arc::new(notify), started: Instant::now() };
        let handle = std::thread::Builder::new()
            .name("takt-solver".into())
            .spawn(move || {
                let result = catch_unwind(AssertUnwindSafe(|| in_background(|| job(&outbox))));
                let event = match result {
                    Ok(Ok(finished)) => Event::Finished(Box::new(finished)),
                    Ok(Err(message)) => Event::Failed(message),
                    Err(payload) => Event::Failed(format!("the solver crashed (the cell is unchanged): {}", panic_message(payload.as_ref()))),
                };
                outbox.send(event);
            })
            .expect("spawn the solver thread");
        Worker { rx, cancel, started: Instant::now(), done: false, handle: Some(handle) }
    }

    /// Asks the run to stop soon; it still reports its best as [`Event::Finished`].
    pub fn cancel(&self) {
        self.cancel.store(true, Ordering::Relaxed);
    }

    /// True once [`Worker::cancel`] was called.
    pub fn is_cancelled(&self) -> bool {
        self.cancel.load(Ordering::Relaxed)
    }

    /// Seconds since the start.
    pub fn elapsed(&self) -> f64 {
        self.started.elapsed().as_secs_f64()
    }

    /// The events that arrived since the last call.
    pub fn poll(&mut self) -> Vec<Event> {
        let mut out = Vec::new();
        while let Ok(e) = self.rx.try_recv() {
            if matches!(e, Event::Finished(_) | Event::Failed(_)) {
                self.done = true;
            }
            out.push(e);
        }
        if self.done {
            if let Some(h) = self.handle.take() {
                let _ = h.join();
            }
        }
        out
    }

    /// True after the final event was polled.
    pub fn is_done(&self) -> bool {
        self.done
    }
}

impl Drop for Worker {
    fn drop(&mut self) {
        // An abandoned run (the app closes, another cell is opened) stops soon on its own.
        self.cancel();
    }
}

/// The job's side of the channel.
pub struct Outbox {
    tx: Sender<Event>,
    cancel: Arc<AtomicBool>,
    notify: Arc<dyn Fn() + Send + Sync>,
    started: Instant,
}

impl Outbox {
    /// Sends an event and wakes the UI.
    pub fn send(&self, e: Event) {
        let _ = self.tx.send(e);
        (self.notify)();
    }

    /// Sends a stage message.
    pub fn stage(&self, s: impl Into<String>) {
        self.send(Event::Stage(s.into()));
    }

    /// The cancel flag the job must honour.
    pub fn cancel_flag(&self) -> Arc<AtomicBool> {
        self.cancel.clone()
    }

    /// True when the user pressed Stop.
    pub fn cancelled(&self) -> bool {
        self.cancel.load(Ordering::Relaxed)
    }

    /// Seconds since the job started.
    pub fn elapsed(&self) -> f64 {
        self.started.elapsed().as_secs_f64()
    }
}

/// The text of a panic payload.
fn panic_message(payload: &(dyn std::any::Any + Send)) -> String {
    if let Some(s) = payload.downcast_ref::<&str>() {
        (*s).to_string()
    } else if let Some(s) = payload.downcast_ref::<String>() {
        s.clone()
    } else {
        "unknown panic".to_string()
    }
}

/// The nice value of the solver's threads: the lowest priority that still guarantees
/// progress (the scheduler gives a nice-19 thread ≈ 1.5 % of a contended core, where
/// SCHED_IDLE could starve it, e.g. while tests load every core).
#[cfg(target_os = "linux")]
const SOLVER_NICE: i32 = 19;

/// Lowers the calling thread's priority to [`SOLVER_NICE`] (on Linux the nice value
/// belongs to the thread and the threads it spawns inherit it), so on a machine whose
/// cores the solver fills, the UI thread and a CPU renderer's threads still run at
/// once. Elsewhere a no-op.
fn lower_priority() {
    #[cfg(target_os = "linux")]
    // SAFETY: setpriority only reads its integer arguments; `who = 0` with PRIO_PROCESS
    // names the calling thread on Linux. A failure leaves the thread as it was.
    unsafe {
        libc::setpriority(libc::PRIO_PROCESS, 0, SOLVER_NICE);
    }
}

/// Runs `job` at background priority: this thread and a rayon pool of its own (so the
/// roadmap and IK work, which use rayon, run in the background too; the global pool is
/// the UI's).
fn in_background<R: Send>(job: impl FnOnce() -> R + Send) -> R {
    lower_priority();
    match rayon::ThreadPoolBuilder::new().thread_name(|i| format!("takt-solver-{i}")).start_handler(|_| lower_priority()).build() {
        Ok(pool) => pool.install(job),
        Err(_) => job(),
    }
}

/// Sampling step of the nominal-timeline contact search of an `off` plan (seconds).
const CONTACT_STEP: f64 = 0.01;

/// The solve job: steps 1–2, or the full pipeline with roadmaps.
fn run(req: RunRequest, out: &Outbox) -> Result<Finished, String> {
    let cell = &req.cell;
    let s = cell.settings;
    let weights = Weights { alpha: s.alpha, beta: s.beta };
    if !(weights.alpha >= 0.0 && weights.beta >= 0.0 && weights.alpha + weights.beta > 0.0) {
        return Err("α and β must be non-negative and not both zero".into());
    }
    let problems = cell.validate();
    if !problems.is_empty() {
        let list: Vec<String> = problems.iter().take(5).map(|p| p.to_string()).collect();
        return Err(format!("the cell has {} problem(s): {}", problems.len(), list.join("; ")));
    }
    let stop = Stop::after(s.seconds).with_cancel(out.cancel_flag());
    if !req.plan_paths {
        out.stage("building the problem (IK of every target)");
        let problem = Problem::build(cell).map_err(|e| e.to_string())?;
        out.stage("solving (steps 1–2)");
        let result = with_relay(out, cell, &problem, weights, None, req.threads, |opts| solve(req.solver, &problem.instance, weights, &stop, opts)).map_err(|e| e.to_string())?;
        let solution = solution_from_plan(cell, &problem, &result.plan, weights, solver_info(req.solver, s.seed, &result));
        return Ok(Finished { solution, roadmaps: Vec::new(), warnings: vec!["segments not collision-checked (path planning off)".into()], seconds: out.elapsed() });
    }

    out.stage("building the collision world");
    let crate::solve::pipeline::Prepared { world, mut problem, note } = crate::solve::pipeline::prepare(cell)?;
    // The relay turns reports into displayable bests while the pipeline changes
    // `problem`'s costs: it reads a copy (the same nodes; IK is not run twice).
    let display = problem.clone();
    let params = RoadmapParams { seed: s.seed, ..RoadmapParams::default() };
    let mut maps = Vec::with_capacity(cell.robots.len());
    let mut from_cache = 0;
    for (r, robot) in cell.robots.iter().enumerate() {
        if out.cancelled() {
            return Err("stopped while building the roadmaps".into());
        }
        let label = format!("roadmap of {} ({} of {})", robot.name, r + 1, cell.robots.len());
        out.stage(label.clone());
        // The roadmap's own reports, relayed as the stage line while it is sampled,
        // connected or loaded.
        let (tx, rx) = mpsc::channel::<RoadmapProgress>();
        let (map, hit) = std::thread::scope(|scope| {
            scope.spawn(|| {
                for p in rx {
                    out.stage(format!("{label}: {p}"));
                }
            });
            let mut built = Roadmap::load_or_build_reporting(cell, &world, r, &params, req.cache_dir.as_deref(), Some(tx));
            // The roadmap keeps its sender for later reports: drop it so the relay ends.
            if let Ok((map, _)) = &mut built {
                map.set_progress(None);
            }
            built
        })
        .map_err(|e| e.to_string())?;
        from_cache += hit as usize;
        out.send(Event::Roadmap(Box::new(RoadmapShow::new(cell, &map, None))));
        maps.push(map);
    }
    let planner = Planner::from_roadmaps(&world, maps, QueryLimits::default());
    out.stage("solving and planning (steps 1–3), then coordinating the robots");
    let popts = PipelineOptions { solver: req.solver, seconds: s.seconds, ..PipelineOptions::default() };
    let build = |problem: &Problem, outcome: &pipeline::PipelineResult| {
        let info = crate::solution::SolverInfo { roadmaps_from_cache: Some(from_cache), planned_segments: Some(outcome.edges_planned), ..solver_info(req.solver, s.seed, &outcome.result) };
        solution_with_paths(cell, problem, &outcome.result.plan, weights, info, &|r, a, b| outcome.via(r, a, b), true)
    };
    let done = with_relay(out, cell, &display, weights, Some(&planner), req.threads, |opts| {
        crate::solve::entry::plan_and_coordinate(cell, &world, &mut problem, &planner, weights, &stop, opts, &popts, req.coordination, &build)
    })?;
    let mut warnings: Vec<String> = note.into_iter().collect();
    if let Some(dir) = &req.cache_dir {
        if let Err(e) = planner.save_changed(dir) {
            warnings.push(format!("the roadmap cache could not be written: {e}"));
        }
    }
    if !done.outcome.collision_free() {
        let list: Vec<String> = done.outcome.failed.iter().map(|&(r, _, _)| cell.robots[r].name.clone()).collect();
        warnings.push(format!("{} segment(s) could not be planned collision-free (robots {})", list.len(), list.join(", ")));
    }
    if !done.coord.unresolved.is_empty() {
        warnings.push(format!("{} robot–robot conflict(s) with a neighbour at home: not collision-free", done.coord.unresolved.len()));
    }
    if req.coordination == crate::solve::coord::Coordination::Off && done.coord.conflicts > 0 {
        // Where the robots of an uncoordinated plan would meet, run as planned.
        let plain = crate::collide::World::new(cell).map_err(|e| e.to_string())?;
        if let Some(tl) = super::playback::Timeline::new(cell, &done.solution) {
            let meets: Vec<String> = tl.first_contacts(&plain, CONTACT_STEP).iter().map(|&(a, b, t)| format!("{}–{} at {t:.1} s", cell.robots[a].name, cell.robots[b].name)).collect();
            if !meets.is_empty() {
                warnings.push(format!("robots interfere: {} (coordination off; sampled every {:.0} ms)", meets.join(", "), CONTACT_STEP * 1000.0));
            }
        }
    }
    let solution = done.solution;
    let roadmaps = planner
        .into_roadmaps()
        .iter()
        .enumerate()
        .map(|(r, map)| {
            let path: Vec<Joints> = solution.robots[r].path.iter().map(|p| p.joints).collect();
            RoadmapShow::new(cell, map, Some(&path))
        })
        .collect();
    Ok(Finished { solution, roadmaps, warnings, seconds: out.elapsed() })
}

/// Runs `work` with solver options whose progress goes to a relay thread that turns
/// reports into samples and displayable bests (and watches the roadmaps grow).
fn with_relay<R>(out: &Outbox, cell: &Cell, display: &Problem, weights: Weights, planner: Option<&Planner<'_>>, threads: usize, work: impl FnOnce(&SolverOptions) -> R) -> R {
    let (tx, rx) = mpsc::channel::<Progress>();
    let opts = SolverOptions { seed: cell.settings.seed, threads, progress: Some(tx), initial: None };
    std::thread::scope(|scope| {
        scope.spawn(|| relay(out, cell, display, weights, planner, rx));
        let r = work(&opts);
        drop(opts);
        r
    })
}

fn relay(out: &Outbox, cell: &Cell, display: &Problem, weights: Weights, planner: Option<&Planner<'_>>, rx: Receiver<Progress>) {
    let mut last_best = Instant::now() - BEST_EVERY;
    let mut last_map = Instant::now();
    let mut pending: Option<Progress> = None;
    let mut best_objective = f64::INFINITY;
    let mut node_counts: Vec<usize> = planner.map(|p| (0..cell.robots.len()).map(|r| p.roadmap(r).map_or(0, |m| m.node_count())).collect()).unwrap_or_default();
    let mut scratch = DpScratch::default();
    loop {
        let msg = rx.recv_timeout(Duration::from_millis(50));
        match msg {
            Ok(p) => {
                // Later rounds restart their clock; the relay's clock is the run's.
                if p.objective.is_finite() {
                    out.send(Event::Sample(Sample { t: out.elapsed(), iteration: p.iteration, objective: p.objective, cycle_time: p.cycle_time, total: p.total }));
                }
                if p.objective <= best_objective || pending.is_none() {
                    best_objective = best_objective.min(p.objective);
                    pending = Some(p);
                }
            }
            Err(RecvTimeoutError::Timeout) => {}
            Err(RecvTimeoutError::Disconnected) => break,
        }
        if last_best.elapsed() >= BEST_EVERY {
            if let Some(p) = pending.take() {
                if let Some(sol) = display_solution(cell, display, weights, &p, &mut scratch) {
                    out.send(Event::Best(Box::new(sol)));
                }
                last_best = Instant::now();
            }
        }
        if let Some(planner) = planner {
            if last_map.elapsed() >= ROADMAP_EVERY {
                last_map = Instant::now();
                for (r, count) in node_counts.iter_mut().enumerate() {
                    if let Some(map) = planner.roadmap(r) {
                        if map.node_count() != *count {
                            *count = map.node_count();
                            out.send(Event::Roadmap(Box::new(RoadmapShow::new(cell, &map, None))));
                        }
                    }
                }
            }
        }
    }
}

/// The solution of a progress report's routes, configurations by the exact DP.
fn display_solution(cell: &Cell, problem: &Problem, weights: Weights, p: &Progress, scratch: &mut DpScratch) -> Option<Solution> {
    let inst = &problem.instance;
    if p.routes.len() != inst.vehicles.len() {
        return None;
    }
    let mut routes = Vec::with_capacity(p.routes.len());
    for (v, clusters) in p.routes.iter().enumerate() {
        if clusters.iter().any(|&c| inst.vehicles[v].options.get(c as usize).is_none_or(|o| o.is_empty())) {
            return None;
        }
        let mut nodes = Vec::new();
        optimal_nodes(inst, v, clusters, &mut nodes, scratch);
        routes.push(Route { clusters: clusters.clone(), nodes });
    }
    let info = crate::solution::SolverInfo { name: "running".into(), seed: cell.settings.seed, seconds: p.elapsed, iterations: p.iteration, roadmaps_from_cache: None, planned_segments: None };
    Some(solution_from_plan(cell, problem, &Plan { routes }, weights, info))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn wait(w: &mut Worker) -> Vec<Event> {
        let mut all = Vec::new();
        let t = Instant::now();
        while !w.is_done() {
            all.extend(w.poll());
            std::thread::sleep(Duration::from_millis(10));
            assert!(t.elapsed() < Duration::from_secs(120), "worker did not finish");
        }
        all
    }

    #[test]
    fn a_panicking_job_reports_failed() {
        let mut w = Worker::spawn(|_| panic!("boom"), || {});
        let events = wait(&mut w);
        let msg = events.iter().find_map(|e| if let Event::Failed(m) = e { Some(m.clone()) } else { None }).unwrap();
        assert!(msg.contains("boom"), "{msg}");
    }

    #[test]
    fn steps_one_and_two_finish_with_samples_and_a_solution() {
        let mut cell = crate::cell::demo::load("p1").unwrap();
        cell.settings.seconds = 0.5;
        let req = RunRequest { plan_paths: false, threads: 1, cache_dir: None, ..RunRequest::new(cell.clone()) };
        let mut w = Worker::start(req, || {});
        let events = wait(&mut w);
        assert!(events.iter().any(|e| matches!(e, Event::Sample(_))));
        let fin = events.into_iter().find_map(|e| if let Event::Finished(f) = e { Some(f) } else { None }).expect("finished");
        assert_eq!(fin.solution.robots.len(), cell.robots.len());
        let n: usize = fin.solution.robots.iter().map(|r| r.targets.len()).sum();
        assert_eq!(n, cell.targets.len());
    }
}
