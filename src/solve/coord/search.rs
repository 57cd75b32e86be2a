//! The interference-aware search (`takt solve --coordination aware`): the plan planned
//! robot by robot is coordinated (zones and waits), then changed where that beats
//! waiting, every candidate judged by its coordinated objective (busy times with the
//! planned waits, α·Σ + β·max):
//!
//! - **change a robot's tour without changing its targets** — the robots that wait,
//!   most waiting first, then the robots they are in conflict with: reversed (same
//!   motion time, no new edge) or started at another target (three new edges): the
//!   conflicting stretches come at other times, so the zones fall elsewhere on the
//!   shared clock; the best change per robot is kept;
//! - **visit an intrusive target first or last**: a target whose *visit* (the standing
//!   at it, the segments into and out of it and the via points at their far ends — the
//!   gun's approach and departure) reaches into a neighbour's motion, taken out of the
//!   tour and visited first or last instead (three new edges), when the neighbour
//!   tends to stand at home;
//! - **another configuration** of an intrusive target: the configurations with the
//!   least added motion (one per arm posture) are tested, with the gun backed off along
//!   its axis as an estimate of their approach, against the neighbours' path elements
//!   the present visit conflicts with, and the ones clear of more of them are planned
//!   (two new edges) and judged;
//! - **take a target from a robot** whose visit reaches into a neighbour's motion
//!   (scored by the share of the neighbour's path elements it conflicts with),
//!   give it to another robot that can do it (cheapest insertion), re-solve from there
//!   for a short budget with the edges decided so far kept (and a few short repair
//!   rounds where a new edge cannot be planned), and coordinate again.
//!
//! New edges are planned by the pipeline's planner under the search's deadline.
//! A candidate is kept only when its objective is lower and it leaves no conflict
//! unresolved and no segment unplanned; otherwise the problem is restored (edges
//! decided on the way stay decided: their costs are true). The swept queries of every
//! evaluation go through one [`ConflictMemo`], so only the new segment pairs are
//! queried. Every solution it returns is coordinated by [`coordinate_memo`], so it
//! keeps the safety and deadlock rules of the module docs.

use super::conflicts::{spans_conflict, PathView};
use super::{coordinate_memo, ConflictMemo, CoordReport, Coordination, Effort};
use crate::cell::Cell;
use crate::collide::World;
use crate::geom::Joints;
use crate::solution::{PathPoint, PointKind, Solution};
use crate::solve::eval::Weights;
use crate::solve::instance::{NodeCost, NodeId, Plan};
use crate::solve::pipeline::{decide_edges, failed_edges, resume, EdgePlanner, PipelineOptions, PipelineResult, UNPLANNABLE_COST};
use crate::solve::problem::Problem;
use crate::solve::sequence::SolverOptions;
use crate::solve::stop::Stop;
use rayon::prelude::*;
use std::time::Instant;

/// Most candidate changes one search evaluates when it runs without a deadline
/// (iteration-limited, reproducible runs).
pub const MAX_EVALUATIONS: usize = 24;

/// Shortest and longest budget of one re-solve after targets changed robots (seconds).
const MIN_STEP_SECONDS: f64 = 0.5;
const MAX_STEP_SECONDS: f64 = 3.0;

/// Targets moved at once at most, and the least intrusion score (share of a
/// neighbour's path elements in conflict) of a target moved in a batch.
const BATCH_MAX: usize = 12;
const BATCH_MIN_SCORE: f64 = 0.1;

/// Most intrusive targets per round whose other configurations are tried, the
/// configurations (least added motion, one per arm posture) whose probes are tested
/// against the neighbours, and the clearer ones planned and judged per target.
const CONFIG_TARGETS: usize = 6;
const CONFIG_CANDIDATES: usize = 24;
const CONFIG_TRIES: usize = 3;

/// Most intrusive targets per round moved to the start or the end of their tour.
const MOVE_TARGETS: usize = 6;

/// Repair rounds of a re-solve (after targets changed robots) whose plan has an edge the
/// roadmap cannot give.
const RESOLVE_REPAIR_ROUNDS: usize = 3;

/// Seconds left before `stop`'s deadline (infinite without one); `None` when cancelled.
fn time_left(stop: &Stop) -> Option<f64> {
    if stop.cancelled() {
        return None;
    }
    Some(stop.deadline.map_or(f64::INFINITY, |d| d.saturating_duration_since(Instant::now()).as_secs_f64()))
}

/// What the search did.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct SearchReport {
    /// Candidate plans coordinated (the start included).
    pub evaluations: usize,
    /// Objective of the coordinated start plan.
    pub start_objective: f64,
    /// Cycle time of the coordinated start plan (seconds).
    pub start_cycle: f64,
    /// Changes kept, in order ("W011: R1 → R3", "R2 reversed").
    pub kept: Vec<String>,
}

/// The search's result: the best coordinated solution, its coordination report, the
/// pipeline state it came from (plan, edges) and what the search did.
pub struct Aware {
    /// The best solution, coordinated.
    pub solution: Solution,
    /// Its coordination report.
    pub report: CoordReport,
    /// The pipeline state of its plan.
    pub outcome: PipelineResult,
    /// What the search did.
    pub search: SearchReport,
}

/// The fixed inputs of one search.
pub struct SearchInput<'a, P: EdgePlanner> {
    /// The cell.
    pub cell: &'a Cell,
    /// The collision world the paths were planned in (and the robot pairs are checked in).
    pub world: &'a World,
    /// Step 3.
    pub planner: &'a P,
    /// The objective's weights.
    pub weights: Weights,
    /// The solver options of the run (seed, threads, progress).
    pub opts: &'a SolverOptions,
    /// The pipeline settings (solver, rounds); `seconds` is set per re-solve.
    pub popts: &'a PipelineOptions,
    /// Turns a pipeline state into an uncoordinated solution (via points, times).
    pub build: &'a (dyn Fn(&Problem, &PipelineResult) -> Solution + Sync),
}

/// A candidate judged, lexicographically, lower is better: a plan with an unplanned
/// segment is never better than one without, then fewer unresolved conflicts, then the
/// coordinated objective.
fn score(solution: &Solution, report: &CoordReport, outcome: &PipelineResult) -> (bool, usize, f64) {
    (!outcome.collision_free(), report.unresolved.len(), solution.objective)
}

/// Runs the search from `outcome` (the plan planned robot by robot) until `stop` or,
/// without a deadline, [`MAX_EVALUATIONS`] candidates. `problem` ends as the kept
/// plan's problem (targets taken from robots stay taken).
pub fn aware_search<P: EdgePlanner>(input: &SearchInput<'_, P>, problem: &mut Problem, outcome: PipelineResult, stop: &Stop) -> Result<Aware, String> {
    let memo = &ConflictMemo::new();
    let evaluate = |problem: &Problem, outcome: &PipelineResult| coordinated(input, problem, outcome, memo);
    let (solution, report) = evaluate(problem, &outcome)?;
    let mut search = SearchReport { evaluations: 0, start_objective: solution.objective, start_cycle: solution.cycle_time, kept: Vec::new() };
    let mut best = Aware { solution, report, outcome, search: SearchReport::default() };
    let out_of_budget = |n: usize| stop.cancelled() || stop.deadline.map_or(n >= MAX_EVALUATIONS, |d| Instant::now() >= d);
    let ordered = stop.deadline.is_none();
    let mut trial = Trial { evaluate: &evaluate, out_of_budget: &out_of_budget, ordered, evaluations: 1 };
    let mut tried: Vec<Vec<(usize, usize)>> = Vec::new();
    // (robot, target, configuration) changes judged once: the rest of the plan rarely
    // changes enough between rounds to make a rejected one worth another plan.
    let mut tried_configurations: std::collections::HashSet<(usize, usize, NodeId)> = std::collections::HashSet::new();
    'search: loop {
        let mut improved = false;
        // Tour changes of the robots that wait, most waiting first, then of the robots
        // they share conflicts with (whose stretches decide when the zones are free):
        // reversed (no new edge) and started at another target (three new edges each).
        for r in tour_change_order(&best) {
            let n = best.outcome.result.plan.routes[r].nodes.len();
            let mut changes: Vec<TourChange> = Vec::new();
            if n >= 2 {
                changes.push(TourChange::Reverse);
            }
            changes.extend((1..n).map(TourChange::StartAt));
            let plans: Vec<(String, Plan)> = changes.into_iter().map(|change| (change.describe(&input.cell.robots[r].name), change.applied(&best.outcome.result.plan, r))).collect();
            let (better, exhausted) = keep_best_of(problem, input, &mut best, &mut search.kept, plans, &mut trial)?;
            improved |= better;
            if exhausted {
                break 'search;
            }
        }
        // The targets whose visits reach into a neighbour's motion visited first or
        // last instead, while the neighbour tends to stand at home.
        for ((r, t), _) in intrusive_targets(input.cell, problem, &best).into_iter().take(MOVE_TARGETS) {
            let route = &best.outcome.result.plan.routes[r];
            let Some(k) = route.clusters.iter().position(|&c| c as usize == t) else { continue };
            let n = route.clusters.len();
            let changes = [(k > 0).then_some(TourChange::Move(k, TourEnd::First)), (k + 1 < n).then_some(TourChange::Move(k, TourEnd::Last))];
            let plans: Vec<(String, Plan)> = changes
                .into_iter()
                .flatten()
                .map(|change| (format!("{} ({})", change.describe(&input.cell.robots[r].name), input.cell.targets[t].id), change.applied(&best.outcome.result.plan, r)))
                .collect();
            let (better, exhausted) = keep_best_of(problem, input, &mut best, &mut search.kept, plans, &mut trial)?;
            improved |= better;
            if exhausted {
                break 'search;
            }
        }
        // Other configurations of the targets whose visits reach into a neighbour's
        // motion: those clear of more of the neighbour's path elements.
        let ranked: Vec<((usize, usize), f64)> = intrusive_targets(input.cell, problem, &best);
        for &((r, t), _) in ranked.iter().take(CONFIG_TARGETS) {
            let Some(k) = best.outcome.result.plan.routes[r].clusters.iter().position(|&c| c as usize == t) else { continue };
            let label = format!("{} on {}: another configuration", input.cell.targets[t].id, input.cell.robots[r].name);
            let plans: Vec<(String, Plan)> = clearer_configurations(input, problem, &best, r, k, memo)
                .into_iter()
                .filter(|&n| tried_configurations.insert((r, t, n)))
                .map(|n| {
                    let mut plan = best.outcome.result.plan.clone();
                    plan.routes[r].nodes[k] = n;
                    (label.clone(), plan)
                })
                .collect();
            let (better, exhausted) = keep_best_of(problem, input, &mut best, &mut search.kept, plans, &mut trial)?;
            improved |= better;
            if exhausted {
                break 'search;
            }
        }
        // Then targets that reach into a neighbour's motion go elsewhere: first every
        // target at least half as intrusive as the worst (a batch, as a territory),
        // then one at a time.
        let ranked: Vec<((usize, usize), f64)> = intrusive_targets(input.cell, problem, &best).into_iter().filter(|(c, _)| !tried.contains(&vec![*c])).collect();
        let Some(&(_, top)) = ranked.first() else {
            if improved {
                continue;
            }
            break;
        };
        let batch: Vec<(usize, usize)> = ranked.iter().filter(|(_, x)| *x >= (0.5 * top).max(BATCH_MIN_SCORE)).map(|(c, _)| *c).take(BATCH_MAX).collect();
        let single = vec![ranked[0].0];
        let moves = if batch.len() > 1 && !tried.contains(&batch) { batch } else { single };
        tried.push(moves.clone());
        let Some(left) = time_left(stop) else { break };
        if left < MIN_STEP_SECONDS || out_of_budget(trial.evaluations) {
            break;
        }
        let Some(initial) = moves.iter().try_fold(best.outcome.result.plan.clone(), |plan, &(r, t)| reassign(problem, &plan, r, t)) else { continue };
        let taken: Vec<Vec<NodeId>> = moves.iter().map(|&(r, t)| std::mem::take(&mut problem.instance.vehicles[r].options[t])).collect();
        let step = if left.is_finite() { (left / 3.0).clamp(MIN_STEP_SECONDS, MAX_STEP_SECONDS) } else { MAX_STEP_SECONDS };
        // Without a deadline (an iteration-limited run) the re-solve is limited by
        // iterations only, so that the run is reproducible.
        let step_stop = stop.part(stop.deadline.map(|_| step));
        // An edge the roadmap cannot give is steered around in short repair rounds.
        let popts = PipelineOptions { seconds: step, repair_rounds: RESOLVE_REPAIR_ROUNDS, ..input.popts.clone() };
        let cand = resume(problem, input.world, input.planner, input.weights, &step_stop, input.opts, &popts, best.outcome.clone(), initial).map_err(|e| e.to_string())?;
        let (s, rep) = evaluate(problem, &cand)?;
        trial.evaluations += 1;
        if score(&s, &rep, &cand) < score(&best.solution, &best.report, &best.outcome) {
            for &(r, t) in &moves {
                let to = owner(&cand.result.plan, t).map_or("?", |o| input.cell.robots[o].name.as_str());
                search.kept.push(format!("{}: {} → {to}", input.cell.targets[t].id, input.cell.robots[r].name));
            }
            best = Aware { solution: s, report: rep, outcome: cand, search: SearchReport::default() };
        } else {
            for (&(r, t), opts) in moves.iter().zip(taken) {
                problem.instance.vehicles[r].options[t] = opts;
            }
            // The edges decided on the way stay decided (their costs are in `problem`).
            for (k, e) in cand.edges {
                best.outcome.edges.entry(k).or_insert(e);
            }
        }
    }
    // The kept plan's acquire points and priority chosen with the thorough effort
    // (its paths stay; every query is in the memo).
    let mut polished = best.solution.clone();
    let report = coordinate_memo(input.cell, input.world, &mut polished, Coordination::Aware, Some(memo), Effort::Thorough)?;
    if polished.objective < best.solution.objective {
        best.solution = polished;
        best.report = report;
    }
    search.evaluations = trial.evaluations;
    best.search = search;
    Ok(best)
}

/// The solution of a pipeline state, coordinated under `aware` with the quick effort
/// (swept queries through `memo`), and its coordination report.
fn coordinated<P: EdgePlanner>(input: &SearchInput<'_, P>, problem: &Problem, outcome: &PipelineResult, memo: &ConflictMemo) -> Result<(Solution, CoordReport), String> {
    let mut s = (input.build)(problem, outcome);
    let r = coordinate_memo(input.cell, input.world, &mut s, Coordination::Aware, Some(memo), Effort::Quick)?;
    Ok((s, r))
}

/// A pipeline state's coordinated solution and report (see `coordinated`).
type Evaluate<'a> = dyn Fn(&Problem, &PipelineResult) -> Result<(Solution, CoordReport), String> + 'a;

/// How the candidates of one search are judged: the evaluation (coordinated solution of
/// a pipeline state), the budget, whether edges are decided in order, the count so far.
struct Trial<'a> {
    evaluate: &'a Evaluate<'a>,
    out_of_budget: &'a dyn Fn(usize) -> bool,
    ordered: bool,
    evaluations: usize,
}

/// Replaces `best` by the best of `plans` (labelled; the label goes to `kept`) when it
/// beats `best`. Returns whether it did and whether the budget ran out before every plan
/// was judged. Planning a candidate's new edges adds them to `best`'s decided edges
/// whatever comes of it; a plan with an edge that cannot be planned is skipped.
fn keep_best_of<P: EdgePlanner>(
    problem: &mut Problem,
    input: &SearchInput<'_, P>,
    best: &mut Aware,
    kept: &mut Vec<String>,
    plans: Vec<(String, Plan)>,
    trial: &mut Trial<'_>,
) -> Result<(bool, bool), String> {
    let mut found: Option<(String, Aware)> = None;
    let mut exhausted = false;
    for (label, plan) in plans {
        if (trial.out_of_budget)(trial.evaluations) {
            exhausted = true;
            break;
        }
        let Some(cand) = with_plan(problem, input, &mut best.outcome, plan, trial.ordered) else { continue };
        let (s, rep) = (trial.evaluate)(problem, &cand)?;
        trial.evaluations += 1;
        let bar = found.as_ref().map_or_else(|| score(&best.solution, &best.report, &best.outcome), |(_, a)| score(&a.solution, &a.report, &a.outcome));
        if score(&s, &rep, &cand) < bar {
            found = Some((label, Aware { solution: s, report: rep, outcome: cand, search: SearchReport::default() }));
        }
    }
    let better = found.is_some();
    if let Some((label, a)) = found {
        kept.push(label);
        *best = a;
    }
    Ok((better, exhausted))
}

/// Robot `r`'s partner in a conflicting robot pair and `r`'s side of it (0: the first,
/// whose elements come first in the pair's conflicts); `None` when `r` is not in it.
fn partner([a, b]: [usize; 2], r: usize) -> Option<(usize, usize)> {
    if a == r {
        Some((b, 0))
    } else if b == r {
        Some((a, 1))
    } else {
        None
    }
}

/// The robots whose tours are changed, in order: those that wait, most waiting first,
/// then the robots in conflict with a waiting one.
fn tour_change_order(best: &Aware) -> Vec<usize> {
    let mut waiting: Vec<(usize, f64)> = best.solution.robots.iter().enumerate().map(|(r, rp)| (r, rp.path.iter().map(|p| p.wait).sum::<f64>())).filter(|&(_, w)| w > 0.0).collect();
    waiting.sort_by(|a, b| b.1.total_cmp(&a.1).then(a.0.cmp(&b.0)));
    let mut order: Vec<usize> = waiting.iter().map(|&(r, _)| r).collect();
    for &(w, _) in &waiting {
        for (pair, _) in &best.report.pair_conflicts {
            let Some((other, _)) = partner(*pair, w) else { continue };
            if !order.contains(&other) {
                order.push(other);
            }
        }
    }
    order
}

/// How far (metres) the gun is backed off along its axis to estimate a configuration's
/// approach and departure ([`visit_probes`]).
const PROBE_DISTANCES: [f64; 2] = [0.15, 0.45];

/// The standing pose `q` of robot `r` at a target and the arm with the gun backed off
/// along its axis by the [`PROBE_DISTANCES`] (each the IK solution nearest in motion
/// time to the one before, as the planned departure chooses): an estimate of the
/// visit's approach and departure before they are planned.
fn visit_probes(cell: &Cell, r: usize, q: &Joints) -> Vec<Joints> {
    let robot = &cell.robots[r];
    let tcp = robot.model.fk_tcp(q, &robot.tool);
    let mut out = vec![*q];
    let mut sols = Vec::with_capacity(16);
    let motion = crate::motion::MotionModel::new(cell.settings.metric, &robot.model);
    let apart = |a: &Joints, b: &Joints| motion.time(a, b);
    for d in PROBE_DISTANCES {
        robot.model.ik_tcp(&tcp.backed_off(d), &robot.tool, &mut sols);
        let prev = out[out.len() - 1];
        let Some(next) = sols.iter().min_by(|a, b| apart(a, &prev).total_cmp(&apart(b, &prev))) else { break };
        out.push(*next);
    }
    out
}

/// Other configurations of the target at position `k` of robot `r`'s tour whose visit
/// stands clear of more of the neighbours' path elements than the present one: of the
/// neighbour elements the present visit conflicts with, those in conflict with the
/// configuration or its gun backed off ([`visit_probes`]) are counted, for the present
/// configuration and for the [`CONFIG_CANDIDATES`] with the least added motion (edge
/// costs as the solver sees them, none given up as a dead end); at most
/// [`CONFIG_TRIES`] with a lower count are returned, fewest first, then least added
/// motion.
fn clearer_configurations<P: EdgePlanner>(input: &SearchInput<'_, P>, problem: &Problem, best: &Aware, r: usize, k: usize, memo: &ConflictMemo) -> Vec<NodeId> {
    let inst = &problem.instance;
    let route = &best.outcome.result.plan.routes[r];
    let (t, now) = (route.clusters[k] as usize, route.nodes[k]);
    let Some(p) = best.solution.robots[r].path.iter().position(|pp| matches!(&pp.kind, PointKind::Target(id) if input.cell.target_index(id) == Some(t))) else { return Vec::new() };
    let found: Vec<Intrusion> = intrusions(best, r).into_iter().filter(|i| i.point == p).collect();
    if found.is_empty() {
        return Vec::new();
    }
    let paths: Vec<Vec<Joints>> = found.iter().map(|i| best.solution.robots[i.neighbour].path.iter().map(|pp| pp.joints).collect()).collect();
    let margin = input.world.safety_margin();
    // Conflicting neighbour elements, counted up to `limit`.
    let conflicts_of = |n: NodeId, limit: usize| -> usize {
        let probes = visit_probes(input.cell, r, inst.cost.joints(r, n));
        let mut count = 0;
        for (i, points) in found.iter().zip(&paths) {
            let view = PathView { robot: i.neighbour, points };
            for &e in &i.elements {
                if probes.iter().any(|q| spans_conflict(input.world, (r, (q, q)), (i.neighbour, view.span(e)), margin, Some(memo))) {
                    count += 1;
                    if count >= limit {
                        return count;
                    }
                }
            }
        }
        count
    };
    let present = conflicts_of(now, usize::MAX);
    if present == 0 {
        // The visit's conflicts lie on its legs, away from the target.
        return Vec::new();
    }
    let depot = inst.vehicles[r].depot.unwrap_or(0);
    let prev = if k == 0 { depot } else { route.nodes[k - 1] };
    let next = route.nodes.get(k + 1).copied().unwrap_or(depot);
    let added = |n: NodeId| inst.cost.cost(r, prev, n) + inst.cost.cost(r, n, next);
    let mut options: Vec<(f64, NodeId)> = inst.vehicles[r].options[t].iter().filter(|&&n| n != now && inst.cost.penalty(r, n) < UNPLANNABLE_COST).map(|&n| (added(n), n)).collect();
    options.sort_by(|x, y| x.0.total_cmp(&y.0).then(x.1.cmp(&y.1)));
    // Configurations that differ in the last joint only (the gun rolled about its own
    // axis) or by whole turns of a joint sweep the same volume: the cheapest of each
    // arm posture is tested.
    let arm = |n: NodeId| -> [i64; 5] { std::array::from_fn(|j| (inst.cost.joints(r, n)[j].rem_euclid(std::f64::consts::TAU) * 1e6).round() as i64) };
    let mut seen = std::collections::HashSet::new();
    seen.insert(arm(now));
    options.retain(|&(_, n)| seen.insert(arm(n)));
    options.truncate(CONFIG_CANDIDATES);
    let mut clearer: Vec<(usize, f64, NodeId)> = options.par_iter().map(|&(c, n)| (conflicts_of(n, present), c, n)).filter(|x| x.0 < present).collect();
    clearer.sort_by(|x, y| x.0.cmp(&y.0).then(x.1.total_cmp(&y.1)).then(x.2.cmp(&y.2)));
    clearer.into_iter().take(CONFIG_TRIES).map(|x| x.2).collect()
}

/// A change of one robot's tour that keeps its targets and configurations.
#[derive(Clone, Copy, Debug)]
enum TourChange {
    /// The same tour backwards (same motion time; no new edge).
    Reverse,
    /// The same cycle through home started at the k-th target (three new edges).
    StartAt(usize),
    /// The k-th target taken out and visited at one end of the tour instead (three new
    /// edges): a visit that reaches into a neighbour's whole motion can only run while
    /// the neighbour stands at home.
    Move(usize, TourEnd),
}

/// The first or the last place of a tour.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum TourEnd {
    First,
    Last,
}

impl TourChange {
    fn apply(self, route: &mut crate::solve::instance::Route) {
        match self {
            TourChange::Reverse => {
                route.clusters.reverse();
                route.nodes.reverse();
            }
            TourChange::StartAt(k) => {
                route.clusters.rotate_left(k);
                route.nodes.rotate_left(k);
            }
            TourChange::Move(k, end) => {
                let (c, n) = (route.clusters.remove(k), route.nodes.remove(k));
                let at = if end == TourEnd::First { 0 } else { route.clusters.len() };
                route.clusters.insert(at, c);
                route.nodes.insert(at, n);
            }
        }
    }

    /// `plan` with this change made to robot `r`'s tour.
    fn applied(self, plan: &Plan, r: usize) -> Plan {
        let mut out = plan.clone();
        self.apply(&mut out.routes[r]);
        out
    }

    fn describe(self, robot: &str) -> String {
        match self {
            TourChange::Reverse => format!("{robot} reversed"),
            TourChange::StartAt(k) => format!("{robot} starts at its target {}", k + 1),
            TourChange::Move(k, TourEnd::First) => format!("{robot} visits its target {} first", k + 1),
            TourChange::Move(k, TourEnd::Last) => format!("{robot} visits its target {} last", k + 1),
        }
    }
}

/// `base` with `plan` instead of its own: the plan's new edges decided (checked, planned
/// by `input.planner`; remembered in `base`'s edges whatever comes of the candidate),
/// the evaluation recomputed; `None` when an edge of the plan cannot be planned.
fn with_plan<P: EdgePlanner>(problem: &mut Problem, input: &SearchInput<'_, P>, base: &mut PipelineResult, plan: Plan, ordered: bool) -> Option<PipelineResult> {
    let (decided, planned) = decide_edges(problem, input.world, input.planner, &plan, &mut base.edges, ordered);
    base.edges_checked += decided;
    base.edges_planned += planned;
    if !failed_edges(&plan, &base.edges).is_empty() {
        return None;
    }
    let evaluation = crate::solve::eval::evaluate(&problem.instance, &plan, input.weights);
    let result = crate::solve::sequence::SolveResult { plan, evaluation, iterations: base.result.iterations, seconds: base.result.seconds };
    // Field by field: cloning `base` whole would copy its plan only to drop it.
    Some(PipelineResult { result, edges: base.edges.clone(), rounds: base.rounds, failed: Vec::new(), edges_checked: base.edges_checked, edges_planned: base.edges_planned })
}

/// The robot serving target `t` in `plan`.
fn owner(plan: &Plan, t: usize) -> Option<usize> {
    plan.routes.iter().position(|r| r.clusters.contains(&(t as u32)))
}

/// The path elements of the visit of the target at point `p` of `path`: the standing
/// at it, the segments into and out of it and the via points at their far ends (the
/// first link of the gun's approach and departure along its axis, where a visit
/// reaches furthest into a neighbour's space), with the segments beyond them — never
/// the standing at the previous or next target or home.
fn visit_elements(path: &[PathPoint], p: usize) -> std::ops::RangeInclusive<usize> {
    let stop = |q: &PathPoint| q.kind != PointKind::Via;
    let before = path[..p].iter().rposition(stop).unwrap_or(0).max(p.saturating_sub(2));
    let after = path.get(p + 1..).and_then(|rest| rest.iter().position(stop)).map_or(path.len().saturating_sub(1), |k| p + 1 + k).min(p + 2);
    2 * before + 1..=(2 * after).saturating_sub(1).max(2 * before + 1)
}

/// One visit of a target that reaches into a neighbour's motion: the path point of the
/// target, the neighbour and the neighbour's path elements in conflict with
/// some element of the visit (sorted, each once).
struct Intrusion {
    point: usize,
    neighbour: usize,
    elements: Vec<usize>,
}

/// Every visit of robot `r`'s targets (see [`visit_elements`]) that conflicts with a
/// neighbour's path, per neighbour, from the coordination report.
fn intrusions(best: &Aware, r: usize) -> Vec<Intrusion> {
    let path = &best.solution.robots[r].path;
    let elements = (2 * path.len()).saturating_sub(1);
    // The visits (target points) each element of r's path belongs to.
    let mut visits_of: Vec<Vec<usize>> = vec![Vec::new(); elements];
    for (p, _) in path.iter().enumerate().filter(|(_, q)| matches!(q.kind, PointKind::Target(_))) {
        for e in visit_elements(path, p).filter(|&e| e < elements) {
            visits_of[e].push(p);
        }
    }
    let mut out = Vec::new();
    for (pair, found) in &best.report.pair_conflicts {
        let Some((other, side)) = partner(*pair, r) else { continue };
        let mut per_point: std::collections::BTreeMap<usize, Vec<usize>> = std::collections::BTreeMap::new();
        for &(x, y) in found {
            let (mine, theirs) = if side == 0 { (x, y) } else { (y, x) };
            for &p in visits_of.get(mine).into_iter().flatten() {
                per_point.entry(p).or_default().push(theirs);
            }
        }
        for (point, mut elements) in per_point {
            elements.sort_unstable();
            elements.dedup();
            out.push(Intrusion { point, neighbour: other, elements });
        }
    }
    out
}

/// `(robot, target)` pairs of the coordinated plan whose visit (see [`visit_elements`])
/// conflicts with a neighbour's path, most intrusive first: the share of the
/// neighbour's path elements (segments and standing points) in conflict with some
/// element of the visit, summed over neighbours. Only targets another robot may do;
/// with their scores.
fn intrusive_targets(cell: &Cell, problem: &Problem, best: &Aware) -> Vec<((usize, usize), f64)> {
    let sol = &best.solution;
    let mut score: std::collections::HashMap<(usize, usize), f64> = std::collections::HashMap::new();
    for r in 0..sol.robots.len() {
        for i in intrusions(best, r) {
            let PointKind::Target(id) = &sol.robots[r].path[i.point].kind else { continue };
            let Some(t) = cell.target_index(id) else { continue };
            let others = (2 * sol.robots[i.neighbour].path.len()).saturating_sub(1).max(1) as f64;
            *score.entry((r, t)).or_default() += i.elements.len() as f64 / others;
        }
    }
    let vehicles = &problem.instance.vehicles;
    let mut out: Vec<((usize, usize), f64)> = score.into_iter().filter(|&((r, t), _)| vehicles.iter().enumerate().any(|(o, v)| o != r && v.allows(t))).collect();
    out.sort_by(|x, y| y.1.total_cmp(&x.1).then(x.0.cmp(&y.0)));
    out
}

/// `plan` with target `t` taken from robot `r` and inserted where it adds the least
/// motion time into the tour of another robot that may do it (`None` when no other
/// robot may).
fn reassign(problem: &Problem, plan: &Plan, r: usize, t: usize) -> Option<Plan> {
    let inst = &problem.instance;
    let mut out = plan.clone();
    let route = &mut out.routes[r];
    let k = route.clusters.iter().position(|&c| c as usize == t)?;
    route.clusters.remove(k);
    route.nodes.remove(k);
    let mut best: Option<(f64, usize, usize, NodeId)> = None;
    for (o, v) in inst.vehicles.iter().enumerate() {
        if o == r || !v.allows(t) {
            continue;
        }
        let depot = v.depot.unwrap_or(0);
        let nodes = &out.routes[o].nodes;
        for i in 0..=nodes.len() {
            let prev = if i == 0 { depot } else { nodes[i - 1] };
            let next = if i == nodes.len() { depot } else { nodes[i] };
            for &n in &v.options[t] {
                let delta = inst.cost.cost(o, prev, n) + inst.cost.cost(o, n, next) - inst.cost.cost(o, prev, next);
                if best.is_none_or(|b| delta < b.0) {
                    best = Some((delta, o, i, n));
                }
            }
        }
    }
    let (_, o, i, n) = best?;
    out.routes[o].clusters.insert(i, t as u32);
    out.routes[o].nodes.insert(i, n);
    Some(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::solve::instance::Route;

    /// A two-robot cell where every target is in reach of both.
    fn shared() -> (Cell, Problem) {
        let cell = crate::cell::demo::load("shared2").expect("the demo loads");
        let problem = Problem::build(&cell).expect("every target is reachable");
        (cell, problem)
    }

    /// A pipeline state with empty tours for both robots, nothing failed.
    fn empty_outcome(problem: &Problem) -> PipelineResult {
        let plan = Plan { routes: vec![Route::default(), Route::default()] };
        let evaluation = crate::solve::eval::evaluate(&problem.instance, &plan, Weights { alpha: 1.0, beta: 1.0 });
        let result = crate::solve::sequence::SolveResult { plan, evaluation, iterations: 0, seconds: 0.0 };
        PipelineResult { result, edges: Default::default(), rounds: 1, failed: Vec::new(), edges_checked: 0, edges_planned: 0 }
    }

    #[test]
    fn a_target_moves_to_the_other_robot_at_its_cheapest_place() {
        let (cell, mut problem) = shared();
        let both = (0..cell.targets.len()).filter(|&t| problem.instance.vehicles.iter().all(|v| v.allows(t))).collect::<Vec<_>>();
        let t = both[0];
        // Robot 0 does every target it may (first configuration), robot 1 the rest.
        let mut plan = Plan { routes: vec![Route::default(), Route::default()] };
        for c in 0..cell.targets.len() {
            let v = if problem.instance.vehicles[0].allows(c) { 0 } else { 1 };
            plan.routes[v].clusters.push(c as u32);
            plan.routes[v].nodes.push(problem.instance.vehicles[v].options[c][0]);
        }
        plan.check(&problem.instance).unwrap();
        let moved = reassign(&problem, &plan, 0, t).expect("robot 1 may do it");
        assert_eq!(owner(&moved, t), Some(1));
        problem.instance.vehicles[0].options[t].clear();
        moved.check(&problem.instance).expect("feasible once robot 0 may not do it");
        // A target only robot 0 may do has nowhere to go.
        let only = (0..cell.targets.len()).find(|&c| !problem.instance.vehicles[1].allows(c) && problem.instance.vehicles[0].allows(c)).unwrap();
        assert!(reassign(&problem, &plan, 0, only).is_none());
    }

    #[test]
    fn an_unplanned_segment_outweighs_conflicts_at_home_which_outweigh_the_objective() {
        let (cell, problem) = shared();
        let outcome = |failed: bool| PipelineResult { failed: if failed { vec![(0, 0, 1)] } else { Vec::new() }, ..empty_outcome(&problem) };
        let sol = |objective: f64| {
            let mut s = crate::solve::coord::tests::solution_of(&cell, &[vec![cell.robots[0].home], vec![cell.robots[1].home]]);
            s.objective = objective;
            s
        };
        let report = |unresolved: usize| CoordReport { unresolved: vec!["at home".into(); unresolved], ..CoordReport::default() };
        // A cheaper plan with a failed edge never beats one that runs, even one with
        // conflicts at home; fewer conflicts at home beat a lower objective.
        assert!(score(&sol(10.0), &report(3), &outcome(false)) < score(&sol(1.0), &report(0), &outcome(true)));
        assert!(score(&sol(10.0), &report(1), &outcome(false)) < score(&sol(1.0), &report(2), &outcome(false)));
        assert!(score(&sol(1.0), &report(0), &outcome(false)) < score(&sol(2.0), &report(0), &outcome(false)));
    }

    #[test]
    fn tours_change_for_the_waiting_robots_first_then_for_those_they_conflict_with() {
        let (cell, problem) = shared();
        let outcome = empty_outcome(&problem);
        let home = |r: usize| cell.robots[r].home;
        let mut solution = crate::solve::coord::tests::solution_of(&cell, &[vec![home(0), home(0), home(0)], vec![home(1), home(1), home(1)]]);
        solution.robots[1].path[1].wait = 0.5;
        let mut best = Aware { solution, report: CoordReport::default(), outcome, search: SearchReport::default() };
        assert_eq!(tour_change_order(&best), vec![1], "no conflicts: only the waiting robot");
        best.report.pair_conflicts = vec![([0, 1], vec![(1, 1)])];
        assert_eq!(tour_change_order(&best), vec![1, 0], "then the robot it waits for");
        best.solution.robots[1].path[1].wait = 0.0;
        assert!(tour_change_order(&best).is_empty(), "nobody waits: no tour changes");
    }

    #[test]
    fn probes_back_the_gun_off_along_its_axis() {
        let (cell, problem) = shared();
        let q = *problem.instance.cost.joints(0, problem.instance.vehicles[0].options.iter().find(|o| !o.is_empty()).unwrap()[0]);
        let probes = visit_probes(&cell, 0, &q);
        assert_eq!(probes[0], q, "the standing pose first");
        assert_eq!(probes.len(), 1 + PROBE_DISTANCES.len());
        let robot = &cell.robots[0];
        let at = robot.model.fk_tcp(&q, &robot.tool);
        for (p, d) in probes[1..].iter().zip(PROBE_DISTANCES) {
            let back = robot.model.fk_tcp(p, &robot.tool);
            assert!(((at.translation - back.translation).length() - d).abs() < 1e-6, "{d} m back");
            assert!((back.translation - (at.translation - at.z_axis() * d)).length() < 1e-6, "along the tool axis");
        }
    }

    #[test]
    fn a_visit_spans_the_segments_and_via_points_next_to_its_target() {
        let kinds = [PointKind::Home, PointKind::Via, PointKind::Target("A".into()), PointKind::Via, PointKind::Via, PointKind::Target("B".into()), PointKind::Home];
        let path: Vec<PathPoint> = kinds.into_iter().map(|k| PathPoint::new(k, [0.0; 6], 0.0)).collect();
        // Elements: 2p standing at p, 2i - 1 the segment into i. A (point 2): from the
        // segment leaving home to the segment beyond the via point after it; B (point
        // 5): from the segment beyond the via point before it to the segment home.
        assert_eq!(visit_elements(&path, 2), 1..=7);
        assert_eq!(visit_elements(&path, 5), 7..=11);
        // A long leg: only the two via points next to the target count.
        let kinds = [PointKind::Home, PointKind::Via, PointKind::Via, PointKind::Via, PointKind::Target("A".into()), PointKind::Via, PointKind::Via, PointKind::Via, PointKind::Home];
        let path: Vec<PathPoint> = kinds.into_iter().map(|k| PathPoint::new(k, [0.0; 6], 0.0)).collect();
        assert_eq!(visit_elements(&path, 4), 5..=11);
    }

    #[test]
    fn tour_changes_keep_the_targets_and_their_configurations() {
        let route = Route { clusters: vec![4, 7, 9, 2], nodes: vec![40, 70, 90, 20] };
        let mut r = route.clone();
        TourChange::StartAt(2).apply(&mut r);
        assert_eq!(r, Route { clusters: vec![9, 2, 4, 7], nodes: vec![90, 20, 40, 70] });
        let mut r = route.clone();
        TourChange::Reverse.apply(&mut r);
        assert_eq!(r, Route { clusters: vec![2, 9, 7, 4], nodes: vec![20, 90, 70, 40] });
        assert_eq!(TourChange::StartAt(1).describe("R2"), "R2 starts at its target 2");
        let mut r = route.clone();
        TourChange::Move(2, TourEnd::First).apply(&mut r);
        assert_eq!(r, Route { clusters: vec![9, 4, 7, 2], nodes: vec![90, 40, 70, 20] });
        let mut r = route.clone();
        TourChange::Move(1, TourEnd::Last).apply(&mut r);
        assert_eq!(r, Route { clusters: vec![4, 9, 2, 7], nodes: vec![40, 90, 20, 70] });
        assert_eq!(TourChange::Move(1, TourEnd::Last).describe("R6"), "R6 visits its target 2 last");
    }
}
