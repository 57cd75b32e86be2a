//! The paper's iteration of steps 1–3: sequence and configurations, check every edge of
//! every tour, plan the colliding ones, replace exactly those edge costs by the planned
//! path times, re-optimise from the previous plan, and repeat until no edge of the plan
//! collides or the round limit is reached.
//!
//! Step 3 itself is behind [`EdgePlanner`] (the PRM of [`super::plan`] in production,
//! anything in tests), so this loop knows nothing of roadmaps. Progress: the solver's
//! [`Progress`](super::Progress) reports go where [`SolverOptions::progress`] says; the
//! roadmaps report their growth and their checked edges
//! ([`RoadmapProgress`](super::stop::RoadmapProgress)) on the channel the planner was
//! given ([`Planner::new_reporting`](super::plan::Planner::new_reporting)), while
//! queries run and after every round ([`EdgePlanner::round_done`]).

use super::eval::Weights;
use super::instance::{NodeCost, NodeId, Plan};
use super::problem::{NodeKind, Problem};
use super::sequence::{solve, SolveError, SolveResult, SolverKind, SolverOptions};
use super::stop::Stop;
use crate::collide::World;
use crate::geom::Joints;
use rayon::prelude::*;
use std::collections::HashMap;
use std::time::Instant;

/// Plans a collision-free joint-space path between two configurations of one robot.
pub trait EdgePlanner: Sync {
    /// Via points strictly between `a` and `b` and the path's motion time, or `None` when
    /// no path was found. `exempt` names the targets at the two ends (their approach corridors apply).
    fn plan(&self, robot: usize, a: &Joints, b: &Joints, exempt: [Option<usize>; 2]) -> Option<(Vec<Joints>, f64)>;

    /// Called after each round's edges are decided: a planner that reports its progress
    /// (roadmaps grown, edges checked) reports it now. Nothing by default.
    fn round_done(&self) {}
}

impl EdgePlanner for super::plan::Planner<'_> {
    fn plan(&self, robot: usize, a: &Joints, b: &Joints, exempt: [Option<usize>; 2]) -> Option<(Vec<Joints>, f64)> {
        super::plan::Planner::plan(self, robot, a, b, exempt).found()
    }

    fn round_done(&self) {
        self.report();
    }
}

/// Cost given to an edge that could not be planned: large enough that the solver avoids
/// it whenever any alternative exists.
pub const UNPLANNABLE_COST: f64 = 1.0e4;

/// How one edge of a robot's graph turned out.
#[derive(Clone, Debug)]
pub enum EdgeState {
    /// The straight segment is collision-free.
    Straight,
    /// Planned around obstacles: via points from the lower to the higher node id.
    Planned(Vec<Joints>),
    /// No collision-free path found.
    Failed,
}

/// An edge of a robot's graph, `(robot, lower node, higher node)`.
pub type EdgeKey = (usize, NodeId, NodeId);

/// What the pipeline returns.
pub struct PipelineResult {
    /// The last solve's result (plan and its evaluation under the final edge costs).
    pub result: SolveResult,
    /// Every edge decided so far.
    pub edges: HashMap<EdgeKey, EdgeState>,
    /// Rounds of (solve, check, plan) done.
    pub rounds: usize,
    /// Edges of the final plan that could not be planned (empty when collision-free).
    pub failed: Vec<EdgeKey>,
    /// Straight-segment checks and plans done.
    pub edges_checked: usize,
    /// Edges that needed planning.
    pub edges_planned: usize,
}

impl PipelineResult {
    /// Via points of robot `r` going from node `a` to node `b` (in that direction).
    pub fn via(&self, r: usize, a: NodeId, b: NodeId) -> Vec<Joints> {
        match self.edges.get(&key(r, a, b)) {
            Some(EdgeState::Planned(v)) => {
                let mut v = v.clone();
                if a > b {
                    v.reverse();
                }
                v
            }
            _ => Vec::new(),
        }
    }

    /// True when every edge of the final plan is collision-free (straight or planned).
    pub fn collision_free(&self) -> bool {
        self.failed.is_empty()
    }
}

fn key(r: usize, a: NodeId, b: NodeId) -> EdgeKey {
    (r, a.min(b), a.max(b))
}

/// Pipeline settings.
#[derive(Clone, Debug)]
pub struct PipelineOptions {
    /// The step 1–2 solver.
    pub solver: SolverKind,
    /// Most rounds of re-optimisation after the first solve.
    pub max_rounds: usize,
    /// Fraction of the time budget for the first solve (the rest is shared by the rounds).
    pub first_share: f64,
    /// The whole time budget of the pipeline, seconds.
    pub seconds: f64,
}

impl Default for PipelineOptions {
    fn default() -> Self {
        PipelineOptions { solver: SolverKind::Takt, max_rounds: 8, first_share: 0.5, seconds: 10.0 }
    }
}

/// The edges (as node pairs) a plan uses, per robot, home at both ends.
fn plan_edges(plan: &Plan) -> Vec<EdgeKey> {
    let mut out = Vec::new();
    for (r, route) in plan.routes.iter().enumerate() {
        if route.nodes.is_empty() {
            continue;
        }
        let mut prev = 0;
        for &n in &route.nodes {
            out.push(key(r, prev, n));
            prev = n;
        }
        out.push(key(r, prev, 0));
    }
    out.sort_unstable();
    out.dedup();
    out
}

/// The target a node of robot `r` stands at, if any (for its approach corridor).
fn target_of(problem: &Problem, r: usize, n: NodeId) -> Option<usize> {
    match problem.nodes[r][n as usize] {
        NodeKind::Home => None,
        NodeKind::Target { target, .. } => Some(target),
    }
}

/// Runs steps 1–3 on `problem` until its plan is collision-free or the limits are hit.
/// The edge costs of `problem` are updated in place (planned times, failures).
pub fn run<P: EdgePlanner>(problem: &mut Problem, world: &World, planner: &P, weights: Weights, stop: &Stop, opts: &SolverOptions, popts: &PipelineOptions) -> Result<PipelineResult, SolveError> {
    let started = Instant::now();
    let seconds = popts.seconds;
    let mut edges: HashMap<EdgeKey, EdgeState> = HashMap::new();
    let (mut edges_checked, mut edges_planned) = (0, 0);
    let round_stop = |share: f64| {
        let left = (seconds - started.elapsed().as_secs_f64()).max(0.0);
        let mut s = Stop::after(left * share);
        s.max_iterations = stop.max_iterations;
        s.cancel = stop.cancel.clone();
        s
    };
    let mut result = solve(popts.solver, &problem.instance, weights, &round_stop(popts.first_share), opts)?;
    let mut rounds = 1;
    loop {
        // Step 3 on every edge of the plan not decided yet, in parallel.
        let todo: Vec<EdgeKey> = plan_edges(&result.plan).into_iter().filter(|k| !edges.contains_key(k)).collect();
        let decide = |&(r, a, b): &EdgeKey| {
            let costs = &problem.instance.cost;
            let (qa, qb) = (*costs.joints(r, a), *costs.joints(r, b));
            let exempt = [target_of(problem, r, a), target_of(problem, r, b)];
            if world.segment_valid(r, &qa, &qb, exempt) {
                return ((r, a, b), EdgeState::Straight, None);
            }
            match planner.plan(r, &qa, &qb, exempt) {
                Some((via, time)) => ((r, a, b), EdgeState::Planned(via), Some(time)),
                None => ((r, a, b), EdgeState::Failed, Some(UNPLANNABLE_COST)),
            }
        };
        // Roadmaps grow while planning; with an iteration limit the edges are planned in
        // order so that a run is reproducible, otherwise in parallel.
        let decided: Vec<(EdgeKey, EdgeState, Option<f64>)> =
            if stop.max_iterations.is_some() { todo.iter().map(decide).collect() } else { todo.par_iter().map(decide).collect() };
        edges_checked += decided.len();
        planner.round_done();
        let mut changed = false;
        for (k, state, cost) in decided {
            if let Some(c) = cost {
                problem.instance.cost.set_override(k.0, k.1, k.2, c);
                changed = true;
                edges_planned += 1;
            }
            edges.insert(k, state);
        }
        let failed: Vec<EdgeKey> = plan_edges(&result.plan).into_iter().filter(|k| matches!(edges.get(k), Some(EdgeState::Failed))).collect();
        let out_of_time = stop.reached(0) || started.elapsed().as_secs_f64() >= seconds;
        if !changed || rounds > popts.max_rounds || out_of_time {
            // Re-evaluate under the final costs (planned times replace straight ones).
            result.evaluation = super::eval::evaluate(&problem.instance, &result.plan, weights);
            return Ok(PipelineResult { result, edges, rounds, failed, edges_checked, edges_planned });
        }
        // Re-optimise from the current plan with the new edge costs.
        let share = if rounds >= popts.max_rounds { 1.0 } else { 0.5 };
        let resume = SolverOptions { initial: Some(result.plan.clone()), ..opts.clone() };
        let next = solve(popts.solver, &problem.instance, weights, &round_stop(share), &resume)?;
        result = SolveResult { iterations: result.iterations + next.iterations, seconds: started.elapsed().as_secs_f64(), ..next };
        rounds += 1;
    }
}

/// The motion time of robot `r` along `a → via… → b` under the problem's metric.
pub fn path_time(problem: &Problem, r: usize, a: &Joints, via: &[Joints], b: &Joints) -> f64 {
    let m = problem.instance.cost.model(r);
    let mut t = 0.0;
    let mut prev = a;
    for v in via.iter().chain(std::iter::once(b)) {
        t += m.time(prev, v);
        prev = v;
    }
    t
}

/// Total cost of one route edge, straight or planned (for reports).
pub fn edge_cost(problem: &Problem, r: usize, a: NodeId, b: NodeId) -> f64 {
    problem.instance.cost.cost(r, a, b)
}

/// The collision world and problem a solve plans with: neighbours at home as obstacles
/// ([`World::for_planning`]) when the cell allows it, else the cell's obstacles only —
/// when some robot's home lies within the margin of a neighbour's, or a target can only
/// be reached inside a neighbour's home volume — with a note saying why (the robots may
/// then meet a neighbour at home, which the coordination reports).
pub struct Prepared {
    /// The world to plan in.
    pub world: World,
    /// The problem built with it (configurations colliding at their target left out).
    pub problem: Problem,
    /// Why the neighbours at home are not obstacles, when they are not.
    pub note: Option<String>,
}

/// Builds the [`Prepared`] world and problem of `cell`; `Err` is bad input (a home in
/// collision, no robot for a target) even without the neighbours.
pub fn prepare(cell: &crate::cell::Cell) -> Result<Prepared, String> {
    let planning = World::for_planning(cell).map_err(|e| e.to_string()).and_then(|w| {
        w.check_homes().map_err(|e| e.to_string())?;
        let problem = Problem::build_checked(cell, Some(&w)).map_err(|e| e.to_string())?;
        Ok((w, problem))
    });
    match planning {
        Ok((world, problem)) => Ok(Prepared { world, problem, note: None }),
        Err(why) => {
            let world = World::new(cell).map_err(|e| e.to_string())?;
            world.check_homes().map_err(|e| e.to_string())?;
            let problem = Problem::build_checked(cell, Some(&world)).map_err(|e| e.to_string())?;
            let note = if cell.robots.len() > 1 { Some(format!("paths are not planned around the neighbours at home ({why})")) } else { None };
            Ok(Prepared { world, problem, note })
        }
    }
}
