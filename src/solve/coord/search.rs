//! The interference-aware search (`takt solve --coordination aware`): the plan planned
//! robot by robot is coordinated (zones and waits), then changed where that beats
//! waiting, every candidate judged by its coordinated objective (busy times with the
//! planned waits, α·Σ + β·max):
//!
//! - **take targets from a robot** whose visits reach into a neighbour's motion: for
//!   the robot pairs with the longest planned waits (the waiting robot and the robots
//!   of the zones it waits for), the targets of either robot whose visits conflict
//!   with the other's path and that lie nearer the other's base (on the wrong side of
//!   the pair) together, each inserted where it adds the least motion into a robot
//!   with a nearer base (also only the one, two or four most intrusive of them: the
//!   whole batch may leave the receiver slower than the waits were); else the most
//!   intrusive target alone, into each other robot
//!   that may do it in turn (the cheapest insertion overall tends to land on a light
//!   robot far away). Each move is judged as inserted and with the tours that gave and
//!   received targets polished for motion (2-opt, or-opt, the exact configuration
//!   choice: [`polished_routes`]). The new edges are planned at once; a batch's target
//!   whose new edge cannot be planned goes to the next cheapest robot (back to its own
//!   when none is left). No re-solve: a routing pass around the moved targets, tried,
//!   put them back where the motion is shortest and the interference largest;
//! - **exchange targets between neighbours**: one of the most intrusive targets goes
//!   to a neighbour whose path its visit reaches into, and one of that neighbour's
//!   targets nearest the first robot's base comes back (each where it adds the least
//!   motion, as inserted and with both tours polished): the loads stay about the same
//!   — a target moved alone adds all its motion to the receiver — while who works in
//!   the shared space changes;
//! - **relieve the slowest robot** (busy time with its waits): one of the three
//!   targets whose removal saves it the most motion goes where it adds the least
//!   motion into another robot (as inserted and with both tours polished), each
//!   (robot, target) once per search: once the waits are gone the cycle is the
//!   longest tour, and moving intruders onto their nearer robot lengthens it;
//! - **phase robots apart**: the robots split into an early and a late side (the split
//!   with the fewest conflicts within one side, and its mirror image), every robot's
//!   targets whose visits reach into a robot of the other side visited first (early)
//!   or last (late), both parts of each tour 2-opted for motion; the whole cell at
//!   once and the robot pairs with the longest waits alone: two neighbours then work
//!   in their shared space half a cycle apart, where a change of one tour alone moves
//!   its shared visits onto whatever the neighbour does then; tried on the start plan
//!   before anything else, and in every round;
//! - **change a robot's tour without changing its targets** — the robots that wait,
//!   most waiting first, then the robots they are in conflict with: reversed (same
//!   motion time, no new edge) or started at another target (three new edges; the
//!   four starts that add the least motion): the conflicting stretches come
//!   at other times, so the zones fall elsewhere on the shared clock; the best change
//!   per robot is kept;
//! - **visit intrusive targets elsewhere in the tour**: a target whose *visit* (the
//!   standing at it, the segments into and out of it and the via points at their far
//!   ends — the gun's approach and departure) reaches into a neighbour's motion, alone
//!   and with the intrusive targets next to it in the tour (a block of up to three),
//!   taken out and visited first or last (while the neighbour tends to stand at home)
//!   or at the places that add the least motion (while the neighbour works elsewhere);
//!   three new edges;
//! - **polish a tour for motion** (most motion first): the moves above trade motion
//!   for waits, and a later plan may not need the detour any more;
//! - **another configuration** of an intrusive target: the configurations with the
//!   least added motion (one per arm posture) are tested, with the gun backed off along
//!   its axis as an estimate of their approach, against the neighbours' path elements
//!   the present visit conflicts with, and the ones clear of more of them are planned
//!   (two new edges) and judged.
//!
//! Every candidate is coordinated with the thorough choice of acquire points and
//! priority ([`Effort::Thorough`], milliseconds once the swept queries are known): the
//! quick one misjudges plans by seconds (a p4 plan: 31.8 s quick, 25.7 s thorough).
//! The candidates of one move are planned one after another (planning decides edges for
//! all of them) and judged a chunk at a time, one candidate per core: the judging only
//! reads the problem, and its swept queries share the memo.
//!
//! New edges are planned by the pipeline's planner under the search's deadline.
//! A candidate is kept only when its objective is lower and it leaves no conflict
//! unresolved and no segment unplanned; otherwise it is dropped (edges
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
use crate::solve::pipeline::{decide_edges, failed_edges, EdgePlanner, PipelineResult, UNPLANNABLE_COST};
use crate::solve::problem::Problem;
use crate::solve::sequence::takt::polished_routes;
use crate::solve::stop::Stop;
use rayon::prelude::*;
use std::time::Instant;

/// Most candidate changes one search evaluates when it runs without a deadline
/// (iteration-limited, reproducible runs).
pub const MAX_EVALUATIONS: usize = 24;

/// Longest one new edge's planning may take in the search (seconds): a query that has
/// found no path by then gives up, and its edge counts as failed for the rest of the
/// run (a candidate that needs it is dropped). Without it one hard edge — the roadmap
/// growing where it has no path — could take the rest of the budget (seen: 10 s of a
/// 17 s search on one candidate). Timed runs only: iteration-limited runs, which
/// repeat themselves, plan without it.
pub const SEARCH_QUERY_SECONDS: f64 = 0.5;

/// Least time left (seconds) for which targets are still moved to other robots.
const MIN_MOVE_SECONDS: f64 = 0.5;

/// Targets moved at once at most, and the least intrusion score (share of a
/// neighbour's path elements in conflict) of a target moved in a batch.
const BATCH_MAX: usize = 12;
const BATCH_MIN_SCORE: f64 = 0.1;

/// Leading parts of a batch (most intrusive first) that are also offered, by size: a
/// whole batch moved may end the waits and leave the receiving robot the slowest by
/// more than they were (p4: five targets from R6 to R5 once W034 became plannable for
/// R5, whose cycle then grew by seconds), while its most intrusive target alone ends
/// most of them.
const BATCH_PARTS: [usize; 3] = [1, 2, 4];

/// Most intrusive targets per round whose other configurations are tried, the
/// configurations (least added motion, one per arm posture) whose probes are tested
/// against the neighbours, and the clearer ones planned and judged per target.
const CONFIG_TARGETS: usize = 6;
const CONFIG_CANDIDATES: usize = 24;
const CONFIG_TRIES: usize = 3;

/// Most intrusive targets per round offered in exchange for a neighbour's target, and
/// the neighbour's targets (nearest the intruder's base) offered for each.
const EXCHANGE_TARGETS: usize = 3;
const EXCHANGE_PARTNERS: usize = 2;

/// Most targets of the slowest robot offered to other robots per round (those whose
/// removal saves it the most motion).
const RELIEVE_TARGETS: usize = 3;

/// Most other starts of one robot's tour tried per round (those adding the least motion).
const TOUR_STARTS: usize = 4;

/// Most intrusive targets per round moved to the start or the end of their tour.
const MOVE_TARGETS: usize = 6;

/// Rounds in which the moved targets whose new edges cannot be planned are inserted
/// elsewhere.
const INSERTION_REPAIRS: usize = 3;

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
    /// Coordinated objectives of the routing plans the search could start from, in the
    /// order planned (it starts from the lowest; empty when there was one).
    pub routing_starts: Vec<f64>,
    /// When the last kept change was found: candidate plans coordinated by then and
    /// seconds into the search (`None` when nothing was kept).
    pub last_kept: Option<(usize, f64)>,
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
/// without a deadline, [`MAX_EVALUATIONS`] candidates. `problem` keeps the edge costs
/// decided on the way. The swept queries go through `memo` (one per world and margin;
/// it may hold those of the start plan already).
pub fn aware_search<P: EdgePlanner>(input: &SearchInput<'_, P>, problem: &mut Problem, outcome: PipelineResult, stop: &Stop, memo: &ConflictMemo) -> Result<Aware, String> {
    let evaluate = |problem: &Problem, outcome: &PipelineResult| coordinated(input, problem, outcome, memo);
    let (solution, report) = evaluate(problem, &outcome)?;
    let mut search = SearchReport { start_objective: solution.objective, start_cycle: solution.cycle_time, ..SearchReport::default() };
    let mut best = Aware { solution, report, outcome, search: SearchReport::default() };
    let out_of_budget = |n: usize| stop.cancelled() || stop.deadline.map_or(n >= MAX_EVALUATIONS, |d| Instant::now() >= d);
    let ordered = stop.deadline.is_none();
    let mut trial = Trial { evaluate: &evaluate, out_of_budget: &out_of_budget, ordered, evaluations: 1, started: Instant::now(), last_kept: None };
    let mut tried: Vec<Vec<(usize, usize)>> = Vec::new();
    // (robot, target, configuration) changes judged once: the rest of the plan rarely
    // changes enough between rounds to make a rejected one worth another plan.
    let mut tried_configurations: std::collections::HashSet<(usize, usize, NodeId)> = std::collections::HashSet::new();
    // Whether every move but the reassignment was judged against the present best.
    let mut judged = false;
    let mut tried_exchanges: std::collections::HashSet<[(usize, usize); 2]> = std::collections::HashSet::new();
    let mut tried_relief: std::collections::HashSet<(usize, usize)> = std::collections::HashSet::new();
    // The start phased first: the reassignments below are then judged on its timing.
    let plans = phased_tours(input.cell, problem, &best);
    keep_best_of(problem, input, &mut best, &mut search.kept, plans, &mut trial)?;
    'search: loop {
        let mut improved = false;
        // First targets that reach into a neighbour's motion go to other robots (the
        // change with the most to gain, judged without a re-solve so that it costs
        // about one evaluation): the targets on the wrong side of a robot pair with a
        // long wait together, else the most intrusive one alone.
        let reassigned = match reassign_step(input, problem, &mut best, &mut search.kept, &mut tried, stop, &mut trial)? {
            Reassigned::OutOfBudget => break,
            Reassigned::NothingLeft => false,
            Reassigned::Tried(better) => {
                improved |= better;
                true
            }
        };
        // The other moves were judged against this very plan last round (same edges,
        // same verdicts): only another reassignment can change it.
        if judged && !improved {
            if !reassigned {
                break;
            }
            continue;
        }
        // Intrusive targets exchanged with a target of the neighbour they reach into:
        // the loads stay about the same (a target moved alone adds all its motion to
        // the receiver), who works in the shared space changes.
        let plans = exchanges(input, problem, &mut best, &mut tried_exchanges, &trial);
        let (better, exhausted) = keep_best_of(problem, input, &mut best, &mut search.kept, plans, &mut trial)?;
        improved |= better;
        if exhausted {
            break 'search;
        }
        // The slowest robot relieved of a target: once the waits are gone the cycle is
        // the longest tour, which moving intruders onto their nearer robot lengthens.
        let plans = relieving(input, problem, &mut best, &mut tried_relief, &trial);
        let (better, exhausted) = keep_best_of(problem, input, &mut best, &mut search.kept, plans, &mut trial)?;
        improved |= better;
        if exhausted {
            break 'search;
        }
        // Robots in conflict phased apart: their shared visits at opposite ends of the
        // cycle, all robots at once and the pairs that wait longest alone.
        let plans = phased_tours(input.cell, problem, &best);
        let (better, exhausted) = keep_best_of(problem, input, &mut best, &mut search.kept, plans, &mut trial)?;
        improved |= better;
        if exhausted {
            break 'search;
        }
        // Tour changes of the robots that wait, most waiting first, then of the robots
        // they share conflicts with (whose stretches decide when the zones are free):
        // reversed (no new edge) and started at another target (three new edges each).
        for r in tour_change_order(&best) {
            let n = best.outcome.result.plan.routes[r].nodes.len();
            let mut changes: Vec<TourChange> = Vec::new();
            if n >= 2 {
                changes.push(TourChange::Reverse);
            }
            // Started elsewhere: the starts that add the least motion (two new edges
            // through home replace two old ones).
            let route = &best.outcome.result.plan.routes[r];
            let inst = &problem.instance;
            let depot = inst.vehicles[r].depot.unwrap_or(0);
            let through_home = |k: usize| inst.cost.cost(r, route.nodes[k - 1], depot) + inst.cost.cost(r, depot, route.nodes[k]) - inst.cost.cost(r, route.nodes[k - 1], route.nodes[k]);
            let mut starts: Vec<(f64, usize)> = (1..n).map(|k| (through_home(k), k)).collect();
            starts.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
            changes.extend(starts.into_iter().take(TOUR_STARTS).map(|(_, k)| TourChange::StartAt(k)));
            let plans: Vec<(String, Plan)> = changes.into_iter().map(|change| (change.describe(&input.cell.robots[r].name, n), change.applied(&best.outcome.result.plan, r))).collect();
            let (better, exhausted) = keep_best_of(problem, input, &mut best, &mut search.kept, plans, &mut trial)?;
            improved |= better;
            if exhausted {
                break 'search;
            }
        }
        // The targets whose visits reach into a neighbour's motion, alone and with the
        // intrusive targets next to them in the tour, visited elsewhere in it: first or
        // last (while the neighbour tends to stand at home) or where they add the least
        // motion (while the neighbour works elsewhere).
        let ranked = intrusive_targets(input.cell, problem, &best);
        for &((r, t), _) in ranked.iter().take(MOVE_TARGETS) {
            let route = &best.outcome.result.plan.routes[r];
            let Some(k) = route.clusters.iter().position(|&c| c as usize == t) else { continue };
            let intrusive = |c: u32| ranked.iter().any(|&((o, u), _)| o == r && u == c as usize);
            let mut plans: Vec<(String, Plan)> = Vec::new();
            for (from, len) in tour_blocks(&route.clusters, k, intrusive) {
                let ids: Vec<&str> = route.clusters[from..from + len].iter().map(|&c| input.cell.targets[c as usize].id.as_str()).collect();
                for to in block_destinations(problem, route, r, from, len) {
                    let change = TourChange::Move { from, len, to };
                    plans.push((format!("{} ({})", change.describe(&input.cell.robots[r].name, route.clusters.len()), ids.join(" ")), change.applied(&best.outcome.result.plan, r)));
                }
            }
            let (better, exhausted) = keep_best_of(problem, input, &mut best, &mut search.kept, plans, &mut trial)?;
            improved |= better;
            if exhausted {
                break 'search;
            }
        }
        // Tours polished for motion, one robot at a time, most work first: the moves
        // above and the moved targets leave detours that cost the robot on its own.
        let mut by_work: Vec<usize> = (0..best.solution.robots.len()).collect();
        by_work.sort_by(|&a, &b| best.solution.robots[b].motion_time.total_cmp(&best.solution.robots[a].motion_time).then(a.cmp(&b)));
        for r in by_work {
            let plan = polished_routes(&problem.instance, &best.outcome.result.plan, &[r]);
            if plan == best.outcome.result.plan {
                continue;
            }
            let label = format!("{}'s tour polished", input.cell.robots[r].name);
            let (better, exhausted) = keep_best_of(problem, input, &mut best, &mut search.kept, vec![(label, plan)], &mut trial)?;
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
        if !improved && !reassigned {
            break;
        }
        judged = !improved;
    }
    search.evaluations = trial.evaluations;
    search.last_kept = trial.last_kept;
    best.search = search;
    Ok(best)
}

/// Candidate plans exchanging targets between robot pairs in conflict: each of the
/// [`EXCHANGE_TARGETS`] most intrusive targets `t` of a robot `r` goes to a neighbour
/// `s` whose path its visit conflicts with, and one of the [`EXCHANGE_PARTNERS`] targets
/// of `s` nearest `r`'s base (that `r` may do) goes to `r`; each inserted where it
/// adds the least motion, as inserted and with both tours polished ([`moved_plan`],
/// new edges planned into `best`'s). Each exchange is offered once per search.
fn exchanges<P: EdgePlanner>(
    input: &SearchInput<'_, P>,
    problem: &mut Problem,
    best: &mut Aware,
    tried: &mut std::collections::HashSet<[(usize, usize); 2]>,
    trial: &Trial<'_>,
) -> Vec<(String, Plan)> {
    let cell = input.cell;
    let mut pairs: Vec<[(usize, usize); 2]> = Vec::new();
    for ((r, t), _) in intrusive_targets(cell, problem, best).into_iter().take(EXCHANGE_TARGETS) {
        let mut neighbours: Vec<usize> =
            intrusions(best, r).into_iter().filter(|i| matches!(&best.solution.robots[r].path[i.point].kind, PointKind::Target(id) if cell.target_index(id) == Some(t))).map(|i| i.neighbour).collect();
        neighbours.sort_unstable();
        neighbours.dedup();
        for s in neighbours.into_iter().filter(|&s| problem.instance.vehicles[s].allows(t)) {
            let mut theirs: Vec<(f64, u32)> =
                best.outcome.result.plan.routes[s].clusters.iter().filter(|&&u| problem.instance.vehicles[r].allows(u as usize)).map(|&u| (base_distance(cell, r, u as usize), u)).collect();
            theirs.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
            pairs.extend(theirs.into_iter().take(EXCHANGE_PARTNERS).map(|(_, u)| [(r, t), (s, u as usize)]).filter(|k| tried.insert(*k)));
        }
    }
    let mut plans = Vec::new();
    for [(r, t), (s, u)] in pairs {
        let receives = move |o: usize, from: usize, _: usize| (from == r && o == s) || (from == s && o == r);
        let label = format!("{} ({}) exchanged with {} ({})", cell.targets[t].id, cell.robots[r].name, cell.targets[u].id, cell.robots[s].name);
        for polish in [false, true] {
            if (trial.out_of_budget)(trial.evaluations) {
                return plans;
            }
            if let Some(cand) = moved_plan(input, problem, &mut best.outcome, &[(r, t), (s, u)], &receives, polish, trial) {
                plans.push((label.clone(), cand.result.plan));
            }
        }
    }
    plans
}

/// Candidate plans taking one target from the robot with the longest busy time (waits
/// included): the [`RELIEVE_TARGETS`] whose removal saves it the most motion (edge costs
/// as the solver sees them) and that another robot may do, each inserted where it adds
/// the least motion into another robot, as inserted and with both tours polished
/// ([`moved_plan`], new edges planned into `best`'s). Each (robot, target) is offered
/// once per search.
fn relieving<P: EdgePlanner>(input: &SearchInput<'_, P>, problem: &mut Problem, best: &mut Aware, tried: &mut std::collections::HashSet<(usize, usize)>, trial: &Trial<'_>) -> Vec<(String, Plan)> {
    let robots = &best.solution.robots;
    let Some(r) = (0..robots.len()).max_by(|&a, &b| robots[a].busy_time.total_cmp(&robots[b].busy_time).then(b.cmp(&a))) else { return Vec::new() };
    let targets = removal_savings(problem, &best.outcome.result.plan, r).into_iter().map(|(_, t)| t).filter(|&t| tried.insert((r, t))).take(RELIEVE_TARGETS).collect::<Vec<_>>();
    let receives = |o: usize, from: usize, _: usize| o != from;
    let mut plans = Vec::new();
    for t in targets {
        for polish in [false, true] {
            if (trial.out_of_budget)(trial.evaluations) {
                return plans;
            }
            if let Some(cand) = moved_plan(input, problem, &mut best.outcome, &[(r, t)], &receives, polish, trial) {
                let to = owner(&cand.result.plan, t).map_or("?", |o| input.cell.robots[o].name.as_str());
                plans.push((format!("{}: {} → {to} (relieving the slowest)", input.cell.targets[t].id, input.cell.robots[r].name), cand.result.plan));
            }
        }
    }
    plans
}

/// The targets of robot `r`'s tour that another robot may do, with the motion time
/// their removal saves `r` (edge costs as the solver sees them), most first.
fn removal_savings(problem: &Problem, plan: &Plan, r: usize) -> Vec<(f64, usize)> {
    let inst = &problem.instance;
    let route = &plan.routes[r];
    let depot = inst.vehicles[r].depot.unwrap_or(0);
    let n = route.nodes.len();
    let node = |k: usize| if k == 0 || k > n { depot } else { route.nodes[k - 1] };
    let mut out: Vec<(f64, usize)> = (1..=n)
        .map(|k| (inst.cost.cost(r, node(k - 1), node(k)) + inst.cost.cost(r, node(k), node(k + 1)) - inst.cost.cost(r, node(k - 1), node(k + 1)), route.clusters[k - 1] as usize))
        .filter(|&(_, t)| inst.vehicles.iter().enumerate().any(|(o, v)| o != r && v.allows(t)))
        .collect();
    out.sort_by(|a, b| b.0.total_cmp(&a.0).then(a.1.cmp(&b.1)));
    out
}

/// Most robot pairs (longest planned waits first) whose two tours are phased apart on
/// their own ([`phased_tours`]), besides the whole cell at once.
const PHASED_PAIRS: usize = 2;

/// Candidate plans in which robots in conflict work in their shared space at opposite
/// ends of the cycle: robots split into an early and a late side (the split with the
/// fewest conflicting stretch pairs between robots of one side, and its mirror image),
/// each robot's targets whose visits reach into a robot of the other side visited
/// first (early) or last (late), both parts of the tour ordered for motion
/// ([`phased_route`]). One robot's tour changed alone moves its shared visits onto
/// whatever its neighbours do then; all at once, the visits of two neighbours in
/// their shared space fall half a cycle apart. Also each of the [`PHASED_PAIRS`]
/// robot pairs with the longest waits alone, both ways round. Never the present plan.
fn phased_tours(cell: &Cell, problem: &Problem, best: &Aware) -> Vec<(String, Plan)> {
    let n = best.solution.robots.len();
    if !(2..=16).contains(&n) {
        return Vec::new();
    }
    let weight = |pair: [usize; 2]| best.report.pair_conflicts.iter().find(|(p, _)| *p == pair || *p == [pair[1], pair[0]]).map_or(0, |(_, f)| f.len());
    // Sides as bit masks (a set bit: early); the split with the fewest conflicts
    // within one side, robot 0 early (the mirror image is the other candidate).
    let within = |mask: u32| -> usize { best.report.pair_conflicts.iter().filter(|([a, b], _)| (mask >> a & 1) == (mask >> b & 1)).map(|(_, f)| f.len()).sum() };
    let Some(split) = (0..1u32 << (n - 1)).map(|m| m << 1 | 1).min_by_key(|&m| (within(m), m)) else { return Vec::new() };
    let all = (1u32 << n) - 1;
    let mut sides: Vec<(String, u32, u32)> = [split, all & !split].into_iter().map(|m| (String::from("all robots"), m, all)).collect();
    for (_, w, o) in blocked_by(best).into_iter().filter(|&(_, w, o)| weight([w, o]) > 0).take(PHASED_PAIRS) {
        let names = format!("{} and {}", cell.robots[w].name, cell.robots[o].name);
        sides.push((names.clone(), 1 << w, 1 << w | 1 << o));
        sides.push((names, 1 << o, 1 << w | 1 << o));
    }
    // Each robot's intrusive visits, the target of each: the same for every candidate.
    let visits: Vec<Vec<(usize, u32)>> = (0..n)
        .map(|r| {
            intrusions(best, r)
                .into_iter()
                .filter_map(|i| match &best.solution.robots[r].path[i.point].kind {
                    PointKind::Target(id) => cell.target_index(id).map(|t| (i.neighbour, t as u32)),
                    _ => None,
                })
                .collect()
        })
        .collect();
    let mut out: Vec<(String, Plan)> = Vec::new();
    for (who, early, changed) in sides {
        let mut plan = best.outcome.result.plan.clone();
        for r in (0..n).filter(|&r| changed >> r & 1 == 1) {
            let first = early >> r & 1 == 1;
            // Targets whose visits reach into a changed robot of the other side.
            let shared: Vec<u32> = visits[r].iter().filter(|&&(o, _)| changed >> o & 1 == 1 && (early >> o & 1 == 1) != first).map(|&(_, t)| t).collect();
            if !shared.is_empty() {
                plan.routes[r] = phased_route(problem, r, &plan.routes[r], |c| shared.contains(&c), first);
            }
        }
        if plan != best.outcome.result.plan && !out.iter().any(|(_, p)| *p == plan) {
            let order: Vec<&str> = (0..n).filter(|&r| changed >> r & 1 == 1 && early >> r & 1 == 1).map(|r| cell.robots[r].name.as_str()).collect();
            out.push((format!("{who} phased (shared space first: {})", order.join(" ")), plan));
        }
    }
    out
}

/// Robot `r`'s `route` with its targets that are `shared` visited first (`first`) or
/// last, each part in the tour's present order, then improved for motion by 2-opt
/// within each part (the edge costs as the solver sees them; the part's ends included,
/// so each part may also run backwards).
fn phased_route(problem: &Problem, r: usize, route: &crate::solve::instance::Route, shared: impl Fn(u32) -> bool, first: bool) -> crate::solve::instance::Route {
    let inst = &problem.instance;
    let depot = inst.vehicles[r].depot.unwrap_or(0);
    let pairs: Vec<(u32, NodeId)> = route.clusters.iter().copied().zip(route.nodes.iter().copied()).collect();
    let (mut front, back): (Vec<_>, Vec<_>) = pairs.into_iter().partition(|&(c, _)| shared(c) == first);
    let cut = front.len();
    front.extend(back);
    let mut tour = front;
    let node = |tour: &[(u32, NodeId)], i: isize| if i < 0 || i as usize >= tour.len() { depot } else { tour[i as usize].1 };
    // 2-opt: reversing tour[i..=j] (both in one part) replaces the edges into i and out
    // of j.
    let mut improved = true;
    while improved {
        improved = false;
        for (lo, hi) in [(0, cut), (cut, tour.len())] {
            for i in lo..hi {
                for j in i + 1..hi {
                    let (a, b, c, d) = (node(&tour, i as isize - 1), tour[i].1, tour[j].1, node(&tour, j as isize + 1));
                    let gain = inst.cost.cost(r, a, b) + inst.cost.cost(r, c, d) - inst.cost.cost(r, a, c) - inst.cost.cost(r, b, d);
                    if gain > 1e-9 {
                        tour[i..=j].reverse();
                        improved = true;
                    }
                }
            }
        }
    }
    crate::solve::instance::Route { clusters: tour.iter().map(|x| x.0).collect(), nodes: tour.iter().map(|x| x.1).collect() }
}

/// What one reassignment step came to.
enum Reassigned {
    /// No intrusive target is left to move.
    NothingLeft,
    /// The budget ran out.
    OutOfBudget,
    /// A move was tried (and kept when true).
    Tried(bool),
}

/// Moves intrusive targets of `best` to other robots — the first batch not tried yet of
/// a robot pair with a planned wait ([`blocked_by`], [`foreign_intruders`]; each to a
/// robot with a nearer base), else the most intrusive target not tried alone, to each
/// other robot that may do it in turn — plans the new edges ([`moved_plan`]) and keeps
/// the best plan when it beats `best`.
fn reassign_step<P: EdgePlanner>(
    input: &SearchInput<'_, P>,
    problem: &mut Problem,
    best: &mut Aware,
    kept: &mut Vec<String>,
    tried: &mut Vec<Vec<(usize, usize)>>,
    stop: &Stop,
    trial: &mut Trial<'_>,
) -> Result<Reassigned, String> {
    // A robot that waits long for one neighbour: the targets of the two on the wrong
    // side of the pair whose visits reach into the other's path go elsewhere together.
    let batch = blocked_by(best).into_iter().map(|(_, w, o)| foreign_intruders(input.cell, problem, best, [w, o])).find(|batch| !batch.is_empty() && !tried.contains(batch));
    let territorial = batch.is_some();
    let moves = match batch {
        Some(batch) => batch,
        None => {
            let Some(&(first, _)) = intrusive_targets(input.cell, problem, best).iter().find(|(c, _)| !tried.contains(&vec![*c])) else { return Ok(Reassigned::NothingLeft) };
            vec![first]
        }
    };
    tried.push(moves.clone());
    let Some(left) = time_left(stop) else { return Ok(Reassigned::OutOfBudget) };
    if left < MIN_MOVE_SECONDS || (trial.out_of_budget)(trial.evaluations) {
        return Ok(Reassigned::OutOfBudget);
    }
    // A batch's targets go to robots whose bases are nearer to them (the cheapest
    // insertion among them); a single target to each other robot that may do it: the
    // cheapest insertion overall often lands on a light robot far away whose long legs
    // reach into everybody's motion.
    let from_base = |r: usize, t: usize| base_distance(input.cell, r, t);
    // (targets moved, the robot they all go to): a batch whole and its leading parts
    // to the robots with nearer bases, a single target to each robot in turn.
    let options: Vec<(usize, Option<usize>)> = if territorial {
        batch_parts(moves.len()).into_iter().map(|n| (n, None)).collect()
    } else {
        let (r, t) = moves[0];
        problem.instance.vehicles.iter().enumerate().filter(|&(o, v)| o != r && v.allows(t)).map(|(o, _)| (1, Some(o))).collect()
    };
    let mut found: Option<((), Aware)> = None;
    // Each move as inserted and with the tours it touched polished for motion (the
    // inserted targets otherwise cost their receivers seconds of detours); planned one
    // after another, judged a chunk at a time.
    let mut tries = options.into_iter().flat_map(|(n, to)| [(n, to, false), (n, to, true)]).peekable();
    while tries.peek().is_some() {
        let mut chunk = Vec::new();
        while chunk.len() < trial.chunk() && !(trial.out_of_budget)(trial.evaluations + chunk.len()) {
            let Some((n, to, polish)) = tries.next() else { break };
            let receives = |o: usize, r: usize, t: usize| o != r && to.is_none_or(|to| o == to) && (!territorial || from_base(o, t) < from_base(r, t));
            if let Some(cand) = moved_plan(input, problem, &mut best.outcome, &moves[..n], &receives, polish, trial) {
                chunk.push(((), cand));
            }
        }
        if chunk.is_empty() && (trial.out_of_budget)(trial.evaluations) {
            break;
        }
        trial.judge_into(problem, chunk, best, &mut found)?;
    }
    let Some(((), a)) = found else { return Ok(Reassigned::Tried(false)) };
    for &(r, t) in &moves {
        match owner(&a.outcome.result.plan, t) {
            Some(to) if to != r => kept.push(format!("{}: {} → {}", input.cell.targets[t].id, input.cell.robots[r].name, input.cell.robots[to].name)),
            _ => {}
        }
    }
    *best = a;
    trial.kept_now();
    Ok(Reassigned::Tried(true))
}

/// The sizes of the leading parts of a batch of `len` targets offered, ending with the
/// whole batch ([`BATCH_PARTS`]).
fn batch_parts(len: usize) -> Vec<usize> {
    BATCH_PARTS.iter().copied().filter(|&n| n < len).chain([len]).collect()
}

/// `base`'s plan with the targets `moves` (`(robot, target)`) each inserted where it
/// adds the least motion into a robot `receives(robot, from, target)` accepts (with
/// `polish`, the tours that gave and received targets then polished for motion,
/// [`polished_routes`]; `None` when that changes nothing, the plan as inserted being
/// the other candidate), the new edges planned (remembered in `base`'s edges); a moved
/// target with an edge its new robot cannot plan goes to the next cheapest robot
/// accepted (in a batch back to its own when none is left), at most
/// [`INSERTION_REPAIRS`] times. `None` when no plan that runs came of it.
fn moved_plan<P: EdgePlanner>(
    input: &SearchInput<'_, P>,
    problem: &mut Problem,
    base: &mut PipelineResult,
    moves: &[(usize, usize)],
    receives: &dyn Fn(usize, usize, usize) -> bool,
    polish: bool,
    trial: &Trial<'_>,
) -> Option<PipelineResult> {
    let mut plan = moves.iter().try_fold(base.result.plan.clone(), |plan, &(r, t)| inserted_cheapest(problem, &plan, t, |o| receives(o, r, t)))?;
    if polish {
        let mut touched: Vec<usize> = moves.iter().flat_map(|&(r, t)| [Some(r), owner(&plan, t)]).flatten().collect();
        touched.sort_unstable();
        touched.dedup();
        let polished = polished_routes(&problem.instance, &plan, &touched);
        if polished == plan {
            return None;
        }
        plan = polished;
    }
    let mut refused: std::collections::HashSet<(usize, usize)> = std::collections::HashSet::new();
    let origin = |t: usize| moves.iter().find(|m| m.1 == t).map(|m| m.0);
    for round in 0..=INSERTION_REPAIRS {
        let (decided, planned) = decide_edges(problem, input.world, input.planner, &plan, &mut base.edges, trial.ordered);
        base.edges_checked += decided;
        base.edges_planned += planned;
        let failed = failed_edges(&plan, &base.edges);
        if failed.is_empty() {
            break;
        }
        let nodes: &Problem = problem;
        let stuck: Vec<(usize, usize)> =
            failed.iter().flat_map(|&(r, a, b)| [a, b].into_iter().filter_map(move |n| nodes.target_of(r, n).map(|t| (r, t)))).filter(|&(r, t)| origin(t).is_some_and(|o| o != r)).collect();
        if stuck.is_empty() || round == INSERTION_REPAIRS || (trial.out_of_budget)(trial.evaluations) {
            return None;
        }
        refused.extend(stuck.iter().copied());
        for &(_, t) in &stuck {
            let home = origin(t).unwrap_or(usize::MAX);
            let elsewhere = inserted_cheapest(problem, &plan, t, |o| receives(o, home, t) && !refused.contains(&(o, t)));
            // Back to its own robot only within a batch (the others stay moved).
            plan = elsewhere.or_else(|| if moves.len() > 1 { inserted_cheapest(problem, &plan, t, |o| o == home) } else { None })?;
        }
    }
    with_plan(problem, input, base, plan, trial.ordered)
}

/// The solution of a pipeline state, coordinated under `aware` with the thorough effort
/// (swept queries through `memo`), and its coordination report.
fn coordinated<P: EdgePlanner>(input: &SearchInput<'_, P>, problem: &Problem, outcome: &PipelineResult, memo: &ConflictMemo) -> Result<(Solution, CoordReport), String> {
    let mut s = (input.build)(problem, outcome);
    let r = coordinate_memo(input.cell, input.world, &mut s, Coordination::Aware, Some(memo), Effort::Thorough)?;
    Ok((s, r))
}

/// A pipeline state's coordinated solution and report (see `coordinated`).
type Evaluate<'a> = dyn Fn(&Problem, &PipelineResult) -> Result<(Solution, CoordReport), String> + Sync + 'a;

/// How the candidates of one search are judged: the evaluation (coordinated solution of
/// a pipeline state), the budget, whether edges are decided in order, the count so far.
struct Trial<'a> {
    evaluate: &'a Evaluate<'a>,
    out_of_budget: &'a dyn Fn(usize) -> bool,
    ordered: bool,
    evaluations: usize,
    started: Instant,
    last_kept: Option<(usize, f64)>,
}

impl Trial<'_> {
    /// Records that a change was kept after the evaluations so far.
    fn kept_now(&mut self) {
        self.last_kept = Some((self.evaluations, self.started.elapsed().as_secs_f64()));
    }

    /// How many candidates are judged at once: one per core.
    fn chunk(&self) -> usize {
        rayon::current_num_threads().max(1)
    }

    /// Judges the candidates (labelled) in parallel — the evaluation reads the problem
    /// only; its swept queries share the memo — and puts into `found` each that beats
    /// both `best` and what `found` holds by then ([`score`]; the earlier at a tie).
    fn judge_into<T: Sync>(&mut self, problem: &Problem, cands: Vec<(T, PipelineResult)>, best: &Aware, found: &mut Option<(T, Aware)>) -> Result<(), String> {
        let judged: Vec<Result<(Solution, CoordReport), String>> = cands.par_iter().map(|(_, c)| (self.evaluate)(problem, c)).collect();
        self.evaluations += cands.len();
        for ((label, outcome), j) in cands.into_iter().zip(judged) {
            let (solution, report) = j?;
            let bar = found.as_ref().map_or_else(|| score(&best.solution, &best.report, &best.outcome), |(_, a)| score(&a.solution, &a.report, &a.outcome));
            if score(&solution, &report, &outcome) < bar {
                *found = Some((label, Aware { solution, report, outcome, search: SearchReport::default() }));
            }
        }
        Ok(())
    }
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
    let mut plans = plans.into_iter().peekable();
    while plans.peek().is_some() && !exhausted {
        // A chunk of candidates planned one after another (planning decides edges for
        // all), then judged at once, one per core.
        let mut chunk = Vec::new();
        while chunk.len() < trial.chunk() {
            if (trial.out_of_budget)(trial.evaluations + chunk.len()) {
                exhausted = true;
                break;
            }
            let Some((label, plan)) = plans.next() else { break };
            if let Some(cand) = with_plan(problem, input, &mut best.outcome, plan, trial.ordered) {
                chunk.push((label, cand));
            }
        }
        trial.judge_into(problem, chunk, best, &mut found)?;
    }
    let better = found.is_some();
    if let Some((label, a)) = found {
        kept.push(label);
        *best = a;
        trial.kept_now();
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
    /// The `len` targets from position `from` taken out and visited, in their order,
    /// at position `to` of the tour left (0: first; its length: last) — three new
    /// edges. A visit that reaches into a neighbour's whole motion can only run while
    /// the neighbour stands at home; one that reaches into part of it, while the
    /// neighbour works elsewhere.
    Move { from: usize, len: usize, to: usize },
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
            TourChange::Move { from, len, to } => {
                let clusters: Vec<u32> = route.clusters.drain(from..from + len).collect();
                let nodes: Vec<NodeId> = route.nodes.drain(from..from + len).collect();
                route.clusters.splice(to..to, clusters);
                route.nodes.splice(to..to, nodes);
            }
        }
    }

    /// `plan` with this change made to robot `r`'s tour.
    fn applied(self, plan: &Plan, r: usize) -> Plan {
        let mut out = plan.clone();
        self.apply(&mut out.routes[r]);
        out
    }

    /// What the change does to `robot`'s tour of `n` targets, in words.
    fn describe(self, robot: &str, n: usize) -> String {
        match self {
            TourChange::Reverse => format!("{robot} reversed"),
            TourChange::StartAt(k) => format!("{robot} starts at its target {}", k + 1),
            TourChange::Move { from, len, to } => {
                let what = if len == 1 { format!("its target {}", from + 1) } else { format!("its targets {}–{}", from + 1, from + len) };
                let place = if to == 0 {
                    "first".to_string()
                } else if to + len == n {
                    "last".to_string()
                } else {
                    // `to` counts in the tour without the block: the target before it.
                    let before = if to <= from { to } else { to + len };
                    format!("after its target {before}")
                };
                format!("{robot} visits {what} {place}")
            }
        }
    }
}

/// Most targets in one block of intrusive targets moved together ([`tour_blocks`]).
const BLOCK_MAX: usize = 3;

/// Places tried for a moved block besides the two ends of the tour: those adding the
/// least motion.
const BLOCK_PLACES: usize = 3;

/// The stretches of a tour moved for the target at position `k`, as `(from, len)`: the
/// target alone and, when its neighbours in the tour are `intrusive` too, the run of
/// such targets around it (at most [`BLOCK_MAX`], the nearer ones first).
fn tour_blocks(clusters: &[u32], k: usize, intrusive: impl Fn(u32) -> bool) -> Vec<(usize, usize)> {
    let (mut lo, mut hi) = (k, k + 1);
    while hi - lo < BLOCK_MAX {
        let left = lo > 0 && intrusive(clusters[lo - 1]);
        let right = hi < clusters.len() && intrusive(clusters[hi]);
        match (left, right) {
            (_, true) if hi - k <= k - lo || !left => hi += 1,
            (true, _) => lo -= 1,
            _ => break,
        }
    }
    let mut out = vec![(k, 1)];
    if hi - lo > 1 {
        out.push((lo, hi - lo));
    }
    out
}

/// Where the block `from..from + len` of robot `r`'s `route` is tried instead (places in
/// the tour without the block): first, last and the [`BLOCK_PLACES`] others that add
/// the least motion (edge costs as the solver sees them), never its own place.
fn block_destinations(problem: &Problem, route: &crate::solve::instance::Route, r: usize, from: usize, len: usize) -> Vec<usize> {
    let inst = &problem.instance;
    let depot = inst.vehicles[r].depot.unwrap_or(0);
    let rest: Vec<NodeId> = route.nodes[..from].iter().chain(&route.nodes[from + len..]).copied().collect();
    let (first, last) = (route.nodes[from], route.nodes[from + len - 1]);
    let node = |i: usize| if i == 0 || i > rest.len() { depot } else { rest[i - 1] };
    let added = |to: usize| inst.cost.cost(r, node(to), first) + inst.cost.cost(r, last, node(to + 1)) - inst.cost.cost(r, node(to), node(to + 1));
    let ends = [0, rest.len()];
    let mut inner: Vec<(f64, usize)> = (1..rest.len()).map(|to| (added(to), to)).collect();
    inner.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
    let mut out: Vec<usize> = ends.into_iter().chain(inner.into_iter().map(|x| x.1)).filter(|&to| to != from).collect();
    out.dedup();
    out.truncate(2 + BLOCK_PLACES);
    out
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

/// `(wait, waiting robot, robot waited for)` of the coordinated plan, longest first:
/// each planned wait shared among the other robots of the zones acquired there.
fn blocked_by(best: &Aware) -> Vec<(f64, usize, usize)> {
    let sol = &best.solution;
    let robot = |name: &String| sol.robots.iter().position(|r| &r.name == name);
    let mut total: std::collections::BTreeMap<(usize, usize), f64> = std::collections::BTreeMap::new();
    for (w, rp) in sol.robots.iter().enumerate() {
        for p in rp.path.iter().filter(|p| p.wait > 0.0) {
            let others: Vec<usize> = p.acquire.iter().filter_map(|z| sol.interlocks.iter().find(|i| &i.zone == z)).flat_map(|i| i.robots.iter().filter_map(robot)).filter(|&o| o != w).collect();
            for &o in &others {
                *total.entry((w, o)).or_default() += p.wait / others.len() as f64;
            }
        }
    }
    let mut out: Vec<(f64, usize, usize)> = total.into_iter().map(|((w, o), t)| (t, w, o)).collect();
    out.sort_by(|a, b| b.0.total_cmp(&a.0).then(a.1.cmp(&b.1)).then(a.2.cmp(&b.2)));
    out
}

/// The targets of two robots in conflict, each visited by the one of the two whose
/// base is further from it, whose visits conflict with the other's path and that
/// another robot may do: the targets on the wrong side of the pair (territories by
/// [`base_distance`]), as `(robot, target)`, most intrusive first, at most
/// [`BATCH_MAX`].
fn foreign_intruders(cell: &Cell, problem: &Problem, best: &Aware, pair: [usize; 2]) -> Vec<(usize, usize)> {
    let sol = &best.solution;
    let from_base = |r: usize, t: usize| base_distance(cell, r, t);
    let mut found: Vec<(f64, usize, usize)> = Vec::new();
    for (r, other) in [(pair[0], pair[1]), (pair[1], pair[0])] {
        let path = &sol.robots[r].path;
        let elements = (2 * sol.robots[other].path.len()).saturating_sub(1).max(1) as f64;
        for i in intrusions(best, r).into_iter().filter(|i| i.neighbour == other) {
            let PointKind::Target(id) = &path[i.point].kind else { continue };
            let Some(t) = cell.target_index(id) else { continue };
            let score = i.elements.len() as f64 / elements;
            let movable = problem.instance.vehicles.iter().enumerate().any(|(o, v)| o != r && v.allows(t));
            if score >= BATCH_MIN_SCORE && from_base(r, t) > from_base(other, t) && movable {
                found.push((score, r, t));
            }
        }
    }
    found.sort_by(|x, y| y.0.total_cmp(&x.0).then((x.1, x.2).cmp(&(y.1, y.2))));
    found.into_iter().take(BATCH_MAX).map(|(_, r, t)| (r, t)).collect()
}

/// Distance (metres) from robot `r`'s base to target `t`: which robot of a pair a
/// target's side of the cell belongs to.
fn base_distance(cell: &Cell, r: usize, t: usize) -> f64 {
    cell.robots[r].base.translation.distance(cell.targets[t].pose.translation)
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

/// `plan` with target `t` taken from its robot and inserted where it adds the least
/// motion time into the tour of a robot `to_robot` accepts and that may do it (`None`
/// when no such robot may; the edge costs as the solver sees them, failed edges at
/// their unplannable cost).
fn inserted_cheapest(problem: &Problem, plan: &Plan, t: usize, to_robot: impl Fn(usize) -> bool) -> Option<Plan> {
    let inst = &problem.instance;
    let mut out = plan.clone();
    if let Some(from) = owner(plan, t) {
        let route = &mut out.routes[from];
        let k = route.clusters.iter().position(|&c| c as usize == t)?;
        route.clusters.remove(k);
        route.nodes.remove(k);
    }
    let mut best: Option<(f64, usize, usize, NodeId)> = None;
    for (o, v) in inst.vehicles.iter().enumerate() {
        if !to_robot(o) || !v.allows(t) {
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

    /// shared2 with every weld open to both robots.
    fn shared_open() -> (Cell, Problem) {
        let (mut cell, _) = shared();
        for t in &mut cell.targets {
            t.robots = None;
        }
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
        let moved = inserted_cheapest(&problem, &plan, t, |o| o != 0).expect("robot 1 may do it");
        assert_eq!(owner(&moved, t), Some(1));
        // Back to its robot when only that robot is accepted: the same plan's targets.
        let back = inserted_cheapest(&problem, &moved, t, |o| o == 0).expect("robot 0 may do it");
        assert_eq!(owner(&back, t), Some(0));
        assert_eq!(back.routes.iter().map(|r| r.clusters.len()).sum::<usize>(), cell.targets.len(), "every target once");
        problem.instance.vehicles[0].options[t].clear();
        moved.check(&problem.instance).expect("feasible once robot 0 may not do it");
        // A target only robot 0 may do has nowhere to go.
        let only = (0..cell.targets.len()).find(|&c| !problem.instance.vehicles[1].allows(c) && problem.instance.vehicles[0].allows(c)).unwrap();
        assert!(inserted_cheapest(&problem, &plan, only, |o| o != 0).is_none());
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
    fn a_wait_is_charged_to_the_other_robots_of_the_zones_acquired_there() {
        let (cell, problem) = shared();
        let home = |r: usize| cell.robots[r].home;
        let mut solution = crate::solve::coord::tests::solution_of(&cell, &[vec![home(0), home(0), home(0)], vec![home(1), home(1), home(1)]]);
        solution.interlocks = vec![crate::solution::Interlock { zone: "Z1".into(), robots: vec!["R1".into(), "R2".into()] }];
        let best = |solution: Solution| Aware { solution, report: CoordReport::default(), outcome: empty_outcome(&problem), search: SearchReport::default() };
        assert!(blocked_by(&best(solution.clone())).is_empty(), "nobody waits");
        solution.robots[1].path[1].wait = 0.5;
        solution.robots[1].path[1].acquire = vec!["Z1".into()];
        solution.robots[0].path[1].acquire = vec!["Z1".into()];
        assert_eq!(blocked_by(&best(solution.clone())), vec![(0.5, 1, 0)], "R2 waits 0.5 s for R1; R1 acquires without waiting");
        solution.robots[0].path[2].wait = 0.8;
        solution.robots[0].path[2].acquire = vec!["Z1".into()];
        assert_eq!(blocked_by(&best(solution)), vec![(0.8, 0, 1), (0.5, 1, 0)], "longest first");
    }

    #[test]
    fn the_targets_on_the_wrong_side_of_a_pair_are_the_ones_moved_together() {
        // shared2 with every weld open to both robots (the seam is midway between them).
        let (cell, problem) = shared_open();
        let from_base = |r: usize, t: usize| base_distance(&cell, r, t);
        let both: Vec<usize> = (0..cell.targets.len()).filter(|&t| problem.instance.vehicles.iter().all(|v| v.allows(t))).collect();
        let near_r2 = *both.iter().find(|&&t| from_base(1, t) < from_base(0, t)).expect("a target nearer R2 both reach");
        let near_r1 = *both.iter().find(|&&t| from_base(0, t) < from_base(1, t)).expect("a target nearer R1 both reach");
        let home = |r: usize| cell.robots[r].home;
        // R1 visits a target nearer R2's base, then one nearer its own; both visits
        // conflict with R2's path (elements 2 and 6: standing at points 1 and 3).
        let mut solution = crate::solve::coord::tests::solution_of(&cell, &[vec![home(0); 5], vec![home(1); 3]]);
        solution.robots[0].path[1].kind = PointKind::Target(cell.targets[near_r2].id.clone());
        solution.robots[0].path[3].kind = PointKind::Target(cell.targets[near_r1].id.clone());
        let report = CoordReport { pair_conflicts: vec![([0, 1], vec![(2, 1), (2, 2), (6, 3)])], ..CoordReport::default() };
        let best = Aware { solution, report, outcome: empty_outcome(&problem), search: SearchReport::default() };
        assert_eq!(foreign_intruders(&cell, &problem, &best, [0, 1]), vec![(0, near_r2)], "only the visit on R2's side");
        assert_eq!(foreign_intruders(&cell, &problem, &best, [1, 0]), vec![(0, near_r2)], "either order of the pair");
    }

    #[test]
    fn a_batch_is_offered_whole_and_by_its_most_intrusive_targets() {
        assert_eq!(batch_parts(1), [1]);
        assert_eq!(batch_parts(3), [1, 2, 3]);
        assert_eq!(batch_parts(4), [1, 2, 4]);
        assert_eq!(batch_parts(7), [1, 2, 4, 7]);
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
        assert_eq!(TourChange::StartAt(1).describe("R2", 4), "R2 starts at its target 2");
        let moved = |from: usize, len: usize, to: usize| {
            let mut r = route.clone();
            TourChange::Move { from, len, to }.apply(&mut r);
            r
        };
        assert_eq!(moved(2, 1, 0), Route { clusters: vec![9, 4, 7, 2], nodes: vec![90, 40, 70, 20] });
        assert_eq!(moved(1, 1, 3), Route { clusters: vec![4, 9, 2, 7], nodes: vec![40, 90, 20, 70] });
        assert_eq!(moved(0, 2, 1), Route { clusters: vec![9, 4, 7, 2], nodes: vec![90, 40, 70, 20] }, "a block keeps its order");
        assert_eq!(TourChange::Move { from: 1, len: 1, to: 3 }.describe("R6", 4), "R6 visits its target 2 last");
        assert_eq!(TourChange::Move { from: 2, len: 1, to: 0 }.describe("R6", 4), "R6 visits its target 3 first");
        assert_eq!(TourChange::Move { from: 0, len: 2, to: 1 }.describe("R6", 4), "R6 visits its targets 1–2 after its target 3");
        assert_eq!(TourChange::Move { from: 3, len: 1, to: 1 }.describe("R6", 4), "R6 visits its target 4 after its target 1");
    }

    /// Robot `r`'s tour over the first `n` of `targets` it may do (first configurations).
    fn tour_of(problem: &Problem, r: usize, targets: impl Iterator<Item = usize>, n: usize) -> Route {
        let v = &problem.instance.vehicles[r];
        let own: Vec<usize> = targets.filter(|&t| v.allows(t)).take(n).collect();
        Route { clusters: own.iter().map(|&t| t as u32).collect(), nodes: own.iter().map(|&t| v.options[t][0]).collect() }
    }

    /// Motion time of robot `r`'s tour through home, edge costs as the solver sees them.
    fn tour_cost(problem: &Problem, r: usize, route: &Route) -> f64 {
        let inst = &problem.instance;
        let depot = inst.vehicles[r].depot.unwrap_or(0);
        let stops: Vec<NodeId> = std::iter::once(depot).chain(route.nodes.iter().copied()).chain(std::iter::once(depot)).collect();
        stops.windows(2).map(|w| inst.cost.cost(r, w[0], w[1])).sum()
    }

    #[test]
    fn the_slowest_robot_is_relieved_first_of_the_targets_that_cost_it_most() {
        // shared2 with every weld open to both robots, R1 doing six of them.
        let (cell, problem) = shared_open();
        let route = tour_of(&problem, 0, 0..cell.targets.len(), 6);
        let plan = Plan { routes: vec![route.clone(), Route::default()] };
        let savings = removal_savings(&problem, &plan, 0);
        assert_eq!(savings.len(), 6, "every target another robot may do");
        assert!(savings.windows(2).all(|w| w[0].0 >= w[1].0), "most saved first");
        for &(saved, t) in &savings {
            let k = route.clusters.iter().position(|&c| c as usize == t).unwrap();
            let mut without = route.clone();
            without.clusters.remove(k);
            without.nodes.remove(k);
            let expected = tour_cost(&problem, 0, &route) - tour_cost(&problem, 0, &without);
            assert!((saved - expected).abs() < 1e-9, "{} saves {saved}, not {expected}", cell.targets[t].id);
        }
    }

    #[test]
    fn a_phased_tour_visits_its_shared_targets_at_one_end_in_no_more_motion_than_partitioned() {
        let (cell, problem) = shared();
        let route = tour_of(&problem, 0, 0..cell.targets.len(), 8);
        assert_eq!(route.clusters.len(), 8);
        let shared: Vec<u32> = route.clusters.iter().copied().skip(1).step_by(2).collect();
        for first in [true, false] {
            let phased = phased_route(&problem, 0, &route, |c| shared.contains(&c), first);
            let mut pairs: Vec<(u32, NodeId)> = phased.clusters.iter().copied().zip(phased.nodes.iter().copied()).collect();
            let mut before: Vec<(u32, NodeId)> = route.clusters.iter().copied().zip(route.nodes.iter().copied()).collect();
            let (at_front, at_back) = if first { (&phased.clusters[..4], &phased.clusters[4..]) } else { (&phased.clusters[4..], &phased.clusters[..4]) };
            assert!(at_front.iter().all(|c| shared.contains(c)) && at_back.iter().all(|c| !shared.contains(c)), "first {first}: {:?}", phased.clusters);
            // The plain partition in the present order is where the 2-opt starts.
            let (mut plain, rest): (Vec<_>, Vec<_>) = before.iter().copied().partition(|&(c, _)| shared.contains(&c) == first);
            plain.extend(rest);
            let plain = Route { clusters: plain.iter().map(|x| x.0).collect(), nodes: plain.iter().map(|x| x.1).collect() };
            assert!(tour_cost(&problem, 0, &phased) <= tour_cost(&problem, 0, &plain) + 1e-9);
            pairs.sort_unstable();
            before.sort_unstable();
            assert_eq!(pairs, before, "the same targets, each with its configuration");
        }
        let none = phased_route(&problem, 0, &route, |_| false, true);
        assert!(tour_cost(&problem, 0, &none) <= tour_cost(&problem, 0, &route) + 1e-9, "nothing shared: the tour 2-opted");
    }

    #[test]
    fn robots_in_conflict_are_phased_apart_both_ways_round() {
        let (cell, problem) = shared();
        // Distinct targets per robot (robot 1's from the end of the list).
        let routes = [tour_of(&problem, 0, 0..cell.targets.len(), 3), tour_of(&problem, 1, (0..cell.targets.len()).rev(), 3)];
        let home = |r: usize| cell.robots[r].home;
        // Each robot: home, its three targets, home; the visits of the middle targets
        // (standing at point 2: element 4) conflict with each other.
        let mut solution = crate::solve::coord::tests::solution_of(&cell, &[vec![home(0); 5], vec![home(1); 5]]);
        for (r, route) in routes.iter().enumerate() {
            for (k, &c) in route.clusters.iter().enumerate() {
                solution.robots[r].path[k + 1].kind = PointKind::Target(cell.targets[c as usize].id.clone());
            }
        }
        let mut outcome = empty_outcome(&problem);
        outcome.result.plan = Plan { routes: routes.to_vec() };
        let report = CoordReport { pair_conflicts: vec![([0, 1], vec![(4, 4)])], ..CoordReport::default() };
        let best = Aware { solution, report, outcome, search: SearchReport::default() };
        let plans = phased_tours(&cell, &problem, &best);
        // Nobody waits: no pair alone, only the whole cell, R1 early, then R2 early.
        assert_eq!(plans.len(), 2, "{:?}", plans.iter().map(|p| &p.0).collect::<Vec<_>>());
        let (b, e) = (routes[0].clusters[1], routes[1].clusters[1]);
        let [early, late] = [&plans[0].1, &plans[1].1];
        assert_eq!(early.routes[0].clusters[0], b, "R1 visits its shared target first");
        assert_eq!(early.routes[1].clusters.last(), Some(&e), "R2 visits its shared target last");
        assert_eq!(late.routes[0].clusters.last(), Some(&b));
        assert_eq!(late.routes[1].clusters[0], e);
        assert_eq!(plans[0].0, "all robots phased (shared space first: R1)");
        for (plan, r) in [early, late].into_iter().flat_map(|p| [(p, 0), (p, 1)]) {
            let (mut now, mut was) = (plan.routes[r].clusters.clone(), routes[r].clusters.clone());
            now.sort_unstable();
            was.sort_unstable();
            assert_eq!(now, was, "R{} keeps its targets", r + 1);
        }
    }

    #[test]
    fn a_block_is_the_target_with_its_intrusive_neighbours_in_the_tour() {
        let tour = [10, 11, 12, 13, 14, 15];
        let intrusive = |set: &'static [u32]| move |c: u32| set.contains(&c);
        assert_eq!(tour_blocks(&tour, 2, intrusive(&[12])), vec![(2, 1)], "alone");
        assert_eq!(tour_blocks(&tour, 2, intrusive(&[11, 12, 13, 14])), vec![(2, 1), (1, 3)], "at most three, around it");
        assert_eq!(tour_blocks(&tour, 0, intrusive(&[10, 11, 12, 13])), vec![(0, 1), (0, 3)], "at the start of the tour");
        assert_eq!(tour_blocks(&tour, 5, intrusive(&[14, 15])), vec![(5, 1), (4, 2)], "at its end");
    }

    #[test]
    fn a_block_goes_to_both_ends_and_the_cheapest_other_places_never_its_own() {
        let (cell, problem) = shared();
        let route = tour_of(&problem, 0, 0..cell.targets.len(), 7);
        for (from, len) in [(0, 1), (2, 2), (6, 1), (3, 3)] {
            let to = block_destinations(&problem, &route, 0, from, len);
            let rest = route.clusters.len() - len;
            assert!(to.len() <= 2 + BLOCK_PLACES && !to.is_empty(), "{from},{len}: {to:?}");
            assert!(!to.contains(&from), "{from},{len}: its own place {to:?}");
            assert!(to.iter().all(|&p| p <= rest), "{from},{len}: {to:?}");
            for end in [0, rest] {
                assert!(end == from || to.contains(&end), "{from},{len}: end {end} missing from {to:?}");
            }
            let mut unique = to.clone();
            unique.sort_unstable();
            unique.dedup();
            assert_eq!(unique.len(), to.len(), "each place once");
        }
    }
}
