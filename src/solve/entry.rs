//! The one entry of the whole pipeline after the roadmaps exist: steps 1–3 (the
//! paper's iteration, [`super::pipeline`]), then the robot–robot coordination stage
//! under a [`Coordination`] mode — for `aware` the interference-aware search
//! ([`super::coord::search`]) in the rest of the budget, from the best of
//! [`AWARE_STARTS`] routing runs. `takt solve`, `takt bench
//! coordination` and the app's worker call it; the problem is built once by the caller
//! ([`super::pipeline::prepare`]).

use super::coord::search::{aware_search, SearchInput, SearchReport, SEARCH_QUERY_SECONDS};
use super::coord::{coordinate, coordinate_memo, ConflictMemo, CoordReport, Coordination, Effort};
use super::eval::Weights;
use super::pipeline::{self, PipelineOptions, PipelineResult};
use super::plan::Planner;
use super::problem::Problem;
use super::sequence::SolverOptions;
use super::stop::Stop;
use crate::cell::Cell;
use crate::collide::World;
use crate::solution::Solution;
use std::time::Instant;

/// Share of the time budget the plan robot by robot gets under `aware` (the search
/// has the rest); runs limited by iterations plan with the whole budget, as `post`.
pub const AWARE_PLAN_SHARE: f64 = 0.4;

/// Routing runs that share `aware`'s plan-by-plan budget; the search starts from the
/// one whose coordinated objective (a plan that runs and no conflict left with a robot
/// at home first) is lowest.
pub const AWARE_STARTS: usize = 2;

/// What [`plan_and_coordinate`] produced.
pub struct Coordinated {
    /// The pipeline state of the final plan (edges, rounds, failures).
    pub outcome: PipelineResult,
    /// The solution, coordinated under the mode.
    pub solution: Solution,
    /// What the coordination stage did.
    pub coord: CoordReport,
    /// The cycle time of the final plan before coordination (no waits).
    pub cycle_alone: f64,
    /// What the aware search did (`aware` with a plan that runs).
    pub search: Option<SearchReport>,
}

/// Turns a pipeline state into an uncoordinated solution (via points, times, solver
/// info).
pub type BuildSolution<'a> = dyn Fn(&Problem, &PipelineResult) -> Solution + Sync + 'a;

/// Plans `problem` (steps 1–3 within `popts.seconds`, `aware`: a share of it), then
/// coordinates: `off`/`post` the plan as it is, `aware` through the search until `stop`.
/// A plan with segments that could not be planned is coordinated as it is (the caller
/// reports `outcome.failed`).
#[allow(clippy::too_many_arguments)]
pub fn plan_and_coordinate(
    cell: &Cell,
    world: &World,
    problem: &mut Problem,
    planner: &Planner<'_>,
    weights: Weights,
    stop: &Stop,
    opts: &SolverOptions,
    popts: &PipelineOptions,
    mode: Coordination,
    build: &BuildSolution<'_>,
) -> Result<Coordinated, String> {
    let started = Instant::now();
    let share = if mode == Coordination::Aware && stop.max_iterations.is_none() { AWARE_PLAN_SHARE } else { 1.0 };
    // `aware`: the plan-by-plan share is split over several routing runs (seeds
    // `seed`, `seed + 1`, …); the search starts from the one whose coordinated plan is
    // best — how much a plan's robots wait for each other varies from run to run by
    // more than the search recovers.
    let starts = if share < 1.0 { AWARE_STARTS } else { 1 };
    let first = PipelineOptions { seconds: popts.seconds * share / starts as f64, ..popts.clone() };
    let mut outcome = pipeline::run(problem, world, planner, weights, stop, opts, &first).map_err(|e| e.to_string())?;
    let mut routing_starts = Vec::new();
    // The swept queries of judging the starts are those the search asks first.
    let memo = ConflictMemo::new();
    if starts > 1 {
        let judged = |problem: &Problem, o: &PipelineResult| -> Result<(bool, f64), String> {
            let mut s = build(problem, o);
            let r = coordinate_memo(cell, world, &mut s, Coordination::Aware, Some(&memo), Effort::Thorough)?;
            Ok((!o.collision_free() || !r.unresolved.is_empty(), s.objective))
        };
        let mut best = judged(problem, &outcome)?;
        routing_starts.push(best.1);
        for k in 1..starts {
            if stop.cancelled() {
                break;
            }
            let seeded = SolverOptions { seed: opts.seed.wrapping_add(k as u64), ..opts.clone() };
            let other = pipeline::run(problem, world, planner, weights, stop, &seeded, &first).map_err(|e| e.to_string())?;
            let score = judged(problem, &other)?;
            routing_starts.push(score.1);
            if score < best {
                best = score;
                outcome = other;
            }
        }
    }
    let left = popts.seconds - started.elapsed().as_secs_f64();
    if !outcome.collision_free() && share < 1.0 && left > 0.0 {
        // The search's share goes to planning first: a plan that runs comes first.
        let rest = PipelineOptions { seconds: left, ..popts.clone() };
        let plan = outcome.result.plan.clone();
        outcome = pipeline::resume(problem, world, planner, weights, stop, opts, &rest, outcome, plan).map_err(|e| e.to_string())?;
    }
    if mode == Coordination::Aware && outcome.collision_free() {
        // A per-query time limit only for timed runs: iteration-limited runs repeat
        // themselves exactly, which a wall-clock limit per edge would break.
        let bounded = if stop.deadline.is_some() { planner.bounded(stop.deadline).each_within(SEARCH_QUERY_SECONDS) } else { planner.bounded(None) };
        let input = SearchInput { cell, world, planner: &bounded, weights, build };
        let mut aware = aware_search(&input, problem, outcome, stop, &memo)?;
        aware.search.routing_starts = routing_starts;
        let cycle_alone = build(problem, &aware.outcome).cycle_time;
        return Ok(Coordinated { outcome: aware.outcome, solution: aware.solution, coord: aware.report, cycle_alone, search: Some(aware.search) });
    }
    let mut solution = build(problem, &outcome);
    solution.collision_free = outcome.collision_free();
    let cycle_alone = solution.cycle_time;
    let coord = coordinate(cell, world, &mut solution, mode)?;
    Ok(Coordinated { outcome, solution, coord, cycle_alone, search: None })
}
