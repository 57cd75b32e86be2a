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

impl EdgePlanner for super::plan::Bounded<'_, '_> {
    fn plan(&self, robot: usize, a: &Joints, b: &Joints, exempt: [Option<usize>; 2]) -> Option<(Vec<Joints>, f64)> {
        super::plan::Bounded::plan(self, robot, a, b, exempt).found()
    }
}

/// Cost given to an edge that could not be planned: large enough that the solver avoids
/// it whenever any alternative exists.
pub const UNPLANNABLE_COST: f64 = 1.0e4;

/// Default of [`PipelineOptions::repair_rounds`].
pub const REPAIR_ROUNDS: usize = 4;

/// Solver budget of one such repair round (seconds).
pub const REPAIR_SECONDS: f64 = 0.5;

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
#[derive(Clone)]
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
    /// Most extra rounds after the budget is spent while the plan still has a failed
    /// edge (short solves that steer around it).
    pub repair_rounds: usize,
}

impl Default for PipelineOptions {
    fn default() -> Self {
        PipelineOptions { solver: SolverKind::Takt, max_rounds: 8, first_share: 0.5, seconds: 10.0, repair_rounds: REPAIR_ROUNDS }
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

/// Runs steps 1–3 on `problem` until its plan is collision-free or the limits are hit.
/// The edge costs of `problem` are updated in place (planned times, failures).
pub fn run<P: EdgePlanner>(problem: &mut Problem, world: &World, planner: &P, weights: Weights, stop: &Stop, opts: &SolverOptions, popts: &PipelineOptions) -> Result<PipelineResult, SolveError> {
    run_from(problem, world, planner, weights, stop, opts, popts, HashMap::new(), (0, 0))
}

/// [`run`] again after a change of `problem` (targets taken from a robot): the solver
/// starts from `initial` (a plan feasible for the changed problem), the edges `previous`
/// decided stay decided (their costs are in `problem` already), and its counts go on.
#[allow(clippy::too_many_arguments)]
pub fn resume<P: EdgePlanner>(
    problem: &mut Problem,
    world: &World,
    planner: &P,
    weights: Weights,
    stop: &Stop,
    opts: &SolverOptions,
    popts: &PipelineOptions,
    previous: PipelineResult,
    initial: Plan,
) -> Result<PipelineResult, SolveError> {
    let opts = SolverOptions { initial: Some(initial), ..opts.clone() };
    let counts = (previous.edges_checked, previous.edges_planned);
    run_from(problem, world, planner, weights, stop, &opts, popts, previous.edges, counts)
}

#[allow(clippy::too_many_arguments)]
fn run_from<P: EdgePlanner>(
    problem: &mut Problem,
    world: &World,
    planner: &P,
    weights: Weights,
    stop: &Stop,
    opts: &SolverOptions,
    popts: &PipelineOptions,
    mut edges: HashMap<EdgeKey, EdgeState>,
    counts: (usize, usize),
) -> Result<PipelineResult, SolveError> {
    let started = Instant::now();
    let seconds = popts.seconds;
    let (mut edges_checked, mut edges_planned) = counts;
    let mut repairs = 0;
    let round_stop = |share: f64| stop.part(Some((seconds - started.elapsed().as_secs_f64()).max(0.0) * share));
    let mut result = solve(popts.solver, &problem.instance, weights, &round_stop(popts.first_share), opts)?;
    let mut rounds = 1;
    loop {
        let (decided, changed) = decide_edges(problem, world, planner, &result.plan, &mut edges, stop.max_iterations.is_some());
        edges_checked += decided;
        edges_planned += changed;
        planner.round_done();
        let changed = changed > 0;
        penalise_dead_ends(problem, &edges);
        calibrate_unplanned(problem, &edges);
        let failed = failed_edges(&result.plan, &edges);
        let out_of_time = stop.reached(0) || started.elapsed().as_secs_f64() >= seconds;
        let cancelled = stop.cancelled();
        // Out of time with a failed edge in the plan: a few short repair rounds (over
        // the budget, bounded) rather than a plan that cannot run.
        let repairing = out_of_time && !failed.is_empty() && !cancelled && repairs < popts.repair_rounds;
        if !changed || (rounds > popts.max_rounds && !repairing) || (out_of_time && !repairing) {
            // Re-evaluate under the final costs (planned times replace straight ones).
            result.evaluation = super::eval::evaluate(&problem.instance, &result.plan, weights);
            return Ok(PipelineResult { result, edges, rounds, failed, edges_checked, edges_planned });
        }
        // Re-optimise from the current plan with the new edge costs.
        let share = if rounds >= popts.max_rounds { 1.0 } else { 0.5 };
        let resume = SolverOptions { initial: Some(result.plan.clone()), ..opts.clone() };
        repairs += usize::from(repairing);
        let round = if repairing { stop.part(Some(REPAIR_SECONDS)) } else { round_stop(share) };
        let next = solve(popts.solver, &problem.instance, weights, &round, &resume)?;
        result = SolveResult { iterations: result.iterations + next.iterations, seconds: started.elapsed().as_secs_f64(), ..next };
        rounds += 1;
    }
}

/// The edges of `plan` that `edges` says could not be planned.
pub fn failed_edges(plan: &Plan, edges: &HashMap<EdgeKey, EdgeState>) -> Vec<EdgeKey> {
    plan_edges(plan).into_iter().filter(|k| matches!(edges.get(k), Some(EdgeState::Failed))).collect()
}

/// Step 3 on every edge of `plan` not in `edges` yet (in parallel unless `ordered`:
/// roadmaps grow while planning, so reproducible runs plan in order): straight when
/// the segment is clear, else planned, else failed; the planned and failed ones get
/// their costs overridden in `problem`. Returns (edges decided, edges overridden).
pub fn decide_edges<P: EdgePlanner>(problem: &mut Problem, world: &World, planner: &P, plan: &Plan, edges: &mut HashMap<EdgeKey, EdgeState>, ordered: bool) -> (usize, usize) {
    let todo: Vec<EdgeKey> = plan_edges(plan).into_iter().filter(|k| !edges.contains_key(k)).collect();
    let decide = |&(r, a, b): &EdgeKey| {
        let costs = &problem.instance.cost;
        let (qa, qb) = (*costs.joints(r, a), *costs.joints(r, b));
        let exempt = [problem.target_of(r, a), problem.target_of(r, b)];
        if world.segment_valid(r, &qa, &qb, exempt) {
            return ((r, a, b), EdgeState::Straight, None);
        }
        match planner.plan(r, &qa, &qb, exempt) {
            Some((via, time)) => ((r, a, b), EdgeState::Planned(via), Some(time)),
            None => ((r, a, b), EdgeState::Failed, Some(UNPLANNABLE_COST)),
        }
    };
    let decided: Vec<(EdgeKey, EdgeState, Option<f64>)> = if ordered { todo.iter().map(decide).collect() } else { todo.par_iter().map(decide).collect() };
    let count = decided.len();
    let mut overridden = 0;
    for (k, state, cost) in decided {
        if let Some(c) = cost {
            problem.instance.cost.set_override(k.0, k.1, k.2, c);
            overridden += 1;
        }
        edges.insert(k, state);
    }
    (count, overridden)
}

/// Penalises ([`super::problem::RobotCosts::penalise`]) every target node of which each
/// decided edge failed: its configuration is likely unreachable through the free space
/// (an approach blocked near the target), so the next solve tries another configuration
/// or robot instead of another edge into the same dead end.
fn penalise_dead_ends(problem: &mut Problem, edges: &HashMap<EdgeKey, EdgeState>) {
    // (robot, node) → (failed, succeeded)
    let mut tally: HashMap<(usize, NodeId), (usize, usize)> = HashMap::new();
    for (&(r, a, b), state) in edges {
        for n in [a, b] {
            let e = tally.entry((r, n)).or_default();
            match state {
                EdgeState::Failed => e.0 += 1,
                _ => e.1 += 1,
            }
        }
    }
    // (robot, target) → (dead nodes, nodes with a planned edge)
    let mut per_target: HashMap<(usize, usize), (usize, usize)> = HashMap::new();
    for (&(r, n), &(failed, ok)) in &tally {
        let NodeKind::Target { target, .. } = problem.nodes[r][n as usize] else { continue };
        let e = per_target.entry((r, target)).or_default();
        if ok > 0 {
            e.1 += 1;
        } else if failed > 0 {
            e.0 += 1;
        }
        // Dead, or mostly failing: a configuration that can be left towards one
        // neighbour but not reached from most others (an approach through a narrow
        // opening) would otherwise cost a failed edge per round, the solver trying one
        // new partner after another.
        let mostly_failing = failed >= MOSTLY_FAILED && failed > ok;
        if (ok == 0 && failed > 0 || mostly_failing) && problem.instance.cost.penalty(r, n) < UNPLANNABLE_COST {
            problem.instance.cost.penalise(r, n, UNPLANNABLE_COST);
        }
    }
    // A target none of whose tried configurations could be reached, after several: the
    // robot's other configurations of it are likely dead ends too (blocked approach).
    // Only where another robot may do the target: for its only robot, the untried
    // configurations are the way out.
    for ((r, t), (dead, ok)) in per_target {
        let elsewhere = problem.instance.vehicles.iter().enumerate().any(|(o, v)| o != r && v.allows(t));
        if ok == 0 && dead >= DEAD_CONFIGURATIONS && elsewhere {
            for n in problem.instance.vehicles[r].options[t].clone() {
                if problem.instance.cost.penalty(r, n) < UNPLANNABLE_COST {
                    problem.instance.cost.penalise(r, n, UNPLANNABLE_COST);
                }
            }
        }
    }
}

/// Dead configurations of one target after which a robot's other configurations of it
/// are given up as well.
const DEAD_CONFIGURATIONS: usize = 2;

/// Failed edges (more than its planned ones) after which a configuration is given up
/// although some of its edges were planned.
const MOSTLY_FAILED: usize = 2;

/// Sets each robot's offset for edges not planned yet
/// ([`super::problem::RobotCosts::set_unplanned_offset`]) to the median extra time of
/// its planned edges over their straight segments.
fn calibrate_unplanned(problem: &mut Problem, edges: &HashMap<EdgeKey, EdgeState>) {
    let robots = problem.nodes.len();
    let mut extra: Vec<Vec<f64>> = vec![Vec::new(); robots];
    for (&(r, a, b), state) in edges {
        if matches!(state, EdgeState::Planned(_)) {
            let c = &problem.instance.cost;
            extra[r].push(c.cost(r, a, b) - c.straight(r, a, b) - c.penalty(r, a) - c.penalty(r, b));
        }
    }
    for (r, mut x) in extra.into_iter().enumerate() {
        if x.is_empty() {
            continue;
        }
        x.sort_by(f64::total_cmp);
        problem.instance.cost.set_unplanned_offset(r, x[x.len() / 2]);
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
            let world = World::for_planning_alone(cell).map_err(|e| e.to_string())?;
            world.check_homes().map_err(|e| e.to_string())?;
            let problem = Problem::build_checked(cell, Some(&world)).map_err(|e| e.to_string())?;
            // A robot may stand at home for any time holding no zone (CONTRACT.md), so what
            // reaches into its home volume can never be made safe by an interlock.
            let why = super::home_blocks::home_conflicts_of(cell, &problem).unwrap_or(why);
            let note = (cell.robots.len() > 1)
                .then(|| format!("paths are not planned around the neighbours at home ({why}); no interlock can make a path through a neighbour standing at home safe: move that home or the target"));
            Ok(Prepared { world, problem, note })
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn shared() -> Problem {
        Problem::build(&crate::cell::demo::load("shared2").expect("the demo loads")).expect("reachable")
    }

    #[test]
    fn a_target_whose_tried_configurations_all_fail_is_given_up_for_that_robot() {
        let mut problem = shared();
        let t = (0..problem.instance.n_clusters()).find(|&c| problem.instance.vehicles.iter().all(|v| v.allows(c))).unwrap();
        let opts = problem.instance.vehicles[0].options[t].clone();
        assert!(opts.len() > DEAD_CONFIGURATIONS, "several configurations");
        let mut edges = HashMap::new();
        // Two configurations of t tried, every edge failed; another target's node has
        // one failed and one planned edge.
        edges.insert(key(0, 0, opts[0]), EdgeState::Failed);
        edges.insert(key(0, opts[0], opts[1]), EdgeState::Failed);
        let u = (0..problem.instance.n_clusters()).find(|&c| c != t && problem.instance.vehicles[0].allows(c)).unwrap();
        let w = problem.instance.vehicles[0].options[u][0];
        edges.insert(key(0, 0, w), EdgeState::Failed);
        edges.insert(key(0, w, opts[1]), EdgeState::Planned(Vec::new()));
        penalise_dead_ends(&mut problem, &edges);
        let c = &problem.instance.cost;
        // opts[1] has a planned edge: t has a reachable configuration, so only opts[0]
        // is a dead end.
        assert_eq!(c.penalty(0, opts[0]), UNPLANNABLE_COST);
        assert_eq!(c.penalty(0, opts[1]), 0.0);
        assert_eq!(c.penalty(0, w), 0.0, "one planned edge: not a dead end");
        // Without the planned edge both tried configurations are dead: every
        // configuration of t is given up for robot 0, none for robot 1.
        edges.remove(&key(0, w, opts[1]));
        edges.insert(key(0, opts[1], opts[2]), EdgeState::Failed);
        penalise_dead_ends(&mut problem, &edges);
        let c = &problem.instance.cost;
        assert!(opts.iter().all(|&n| c.penalty(0, n) == UNPLANNABLE_COST));
        assert!(problem.instance.vehicles[1].options[t].iter().all(|&n| c.penalty(1, n) == 0.0));
        // Penalised once, not again.
        penalise_dead_ends(&mut problem, &edges);
        assert_eq!(problem.instance.cost.penalty(0, opts[0]), UNPLANNABLE_COST);
    }

    #[test]
    fn a_configuration_whose_edges_mostly_fail_is_given_up_though_one_was_planned() {
        let mut problem = shared();
        let nodes: Vec<NodeId> = (0..problem.instance.n_clusters()).filter_map(|c| problem.instance.vehicles[1].options[c].first().copied()).collect();
        let (n, others) = (nodes[0], &nodes[1..]);
        let mut edges = HashMap::new();
        // One planned edge and one failed: kept.
        edges.insert(key(1, n, others[0]), EdgeState::Planned(Vec::new()));
        edges.insert(key(1, n, others[1]), EdgeState::Failed);
        penalise_dead_ends(&mut problem, &edges);
        assert_eq!(problem.instance.cost.penalty(1, n), 0.0);
        // A second failed edge: more failed than planned, given up.
        edges.insert(key(1, n, others[2]), EdgeState::Failed);
        penalise_dead_ends(&mut problem, &edges);
        assert_eq!(problem.instance.cost.penalty(1, n), UNPLANNABLE_COST);
        // Its partners keep their one planned or one failed edge each: not penalised
        // for that alone (a failed edge alone makes others[1] and others[2] dead ends).
        assert_eq!(problem.instance.cost.penalty(1, others[0]), 0.0);
    }

    #[test]
    fn unplanned_edges_cost_the_median_extra_time_of_the_planned_ones() {
        let mut problem = shared();
        let nodes: Vec<NodeId> = (0..problem.instance.n_clusters()).filter_map(|c| problem.instance.vehicles[1].options[c].first().copied()).collect();
        let mut edges = HashMap::new();
        for (k, extra) in [0.2, 0.6, 1.0].into_iter().enumerate() {
            let (a, b) = (nodes[k], nodes[k + 1]);
            let t = problem.instance.cost.straight(1, a, b) + extra;
            problem.instance.cost.set_override(1, a, b, t);
            edges.insert(key(1, a, b), EdgeState::Planned(Vec::new()));
        }
        edges.insert(key(1, nodes[5], nodes[6]), EdgeState::Failed);
        calibrate_unplanned(&mut problem, &edges);
        let c = &problem.instance.cost;
        let (a, b) = (nodes[7], nodes[8]);
        assert!((c.cost(1, a, b) - c.straight(1, a, b) - 0.6).abs() < 1e-9, "median of 0.2, 0.6, 1.0");
        assert!((c.cost(0, 0, problem.instance.vehicles[0].options[0][0]) - c.straight(0, 0, problem.instance.vehicles[0].options[0][0])).abs() < 1e-12, "robot 0 has no planned edge");
        // An overridden edge keeps its planned time.
        let (a, b) = (nodes[0], nodes[1]);
        assert!((c.cost(1, a, b) - c.straight(1, a, b) - 0.2).abs() < 1e-9);
    }
}
