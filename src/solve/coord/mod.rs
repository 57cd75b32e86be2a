//! Robot–robot coordination of a solution (CONTRACT.md "The shared timeline, robot–robot
//! interference and interlocks"): which stretches of two robots' paths can come closer
//! than the margin at some relative timing, mutual-exclusion zones over them, where the
//! robots acquire and release the zones, and the planned waits of the nominal timeline.
//!
//! Entry point: [`coordinate`] (one stage after the paths are planned; the CLI, `takt
//! bench paper` and the app's worker call it).
//!
//! # Safety and deadlock rules
//!
//! 1. **Conflicts** (`conflicts.rs`): for every robot pair, every pair of path elements
//!    (segments and standing points) that the sound swept query
//!    [`World::segments_conflict`] cannot prove clear at the cell's safety margin.
//! 2. **Zones** (`zones.rs`): every conflicting pair lies inside one common zone of the
//!    two robots (one zone per blob of the pair's coordination diagram, a sparse blob cut
//!    into denser parts). A conflict with a robot standing at **home** cannot be put in a
//!    zone (a robot at home holds none): it is reported as unresolved, and the solution
//!    is then not `collision_free`.
//! 3. **The hold → request graph is acyclic**: a robot acquires each zone at the start
//!    of its stretch, also while it holds others, which adds the edges *held zone →
//!    requested zone*; where these edges over all robots would close a cycle, the
//!    requested zone is acquired together with the held one instead (one atomic
//!    `acquire` list). Without a cycle no timing can deadlock: in a deadlock each waiting
//!    robot holds a zone the next waiting robot requests, and following the waits
//!    closes a cycle of such edges.
//! 4. **Waits** (`timeline.rs`): the nominal timeline (all robots start at t = 0 at home,
//!    motion times from the file, process times from the cell, zones granted in order of
//!    request time, ties by robot index) gives each point's `wait`; busy = motion +
//!    process + wait and `cycle_time` = max busy. Safety for any timing follows from the
//!    zones, not from the simulation. `aware` also picks the grant priority at equal
//!    request times that gives the best objective (the cell controller must then grant
//!    ties in that order; any other order is still safe, only slower).

pub mod choose;
pub mod conflicts;
pub mod search;
pub mod timeline;
pub mod zones;

use crate::cell::Cell;
use crate::collide::World;
use crate::solution::{Interlock, PathPoint, PointKind, Solution};
pub use choose::Effort;
pub use conflicts::ConflictMemo;
use conflicts::PathView;

/// How robot–robot interference is handled (`takt solve --coordination`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Coordination {
    /// Interference ignored (the paper's setting): no zones; the solution is
    /// `collision_free` only if no robot pair can interfere at all.
    Off,
    /// Every robot planned on its own (around the neighbours at home), then zones and
    /// waits added.
    Post,
    /// Waits in the objective: a plan robot by robot with part of the budget (the
    /// better coordinated of two routing runs), then the
    /// interference-aware search ([`search`]: tours of waiting robots reversed or
    /// started elsewhere or polished for motion, intrusive targets visited elsewhere in
    /// the tour, in other configurations or by other robots), every candidate
    /// judged by its coordinated objective; the grant priority at equal request times
    /// is chosen among the robot order, the longest robot first and
    /// [`AWARE_RANDOM_RANKS`] random orders.
    #[default]
    Aware,
}

impl Coordination {
    /// The mode of a command-line name (`off`, `post`, `aware`).
    pub fn from_name(name: &str) -> Option<Coordination> {
        match name {
            "off" => Some(Coordination::Off),
            "post" => Some(Coordination::Post),
            "aware" => Some(Coordination::Aware),
            _ => None,
        }
    }

    /// The command-line name.
    pub fn name(self) -> &'static str {
        match self {
            Coordination::Off => "off",
            Coordination::Post => "post",
            Coordination::Aware => "aware",
        }
    }
}

/// One robot pair (solution robot indices, the lower first) and its conflicting element
/// pairs (see `conflicts.rs`).
pub type PairConflicts = ([usize; 2], Vec<(usize, usize)>);

/// What [`coordinate`] did.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct CoordReport {
    /// Conflicting element pairs over all robot pairs.
    pub conflicts: usize,
    /// Robot pairs with at least one conflict.
    pub pairs_in_conflict: usize,
    /// Zones written (0 for `off`).
    pub zones: usize,
    /// Sum of the planned waits (seconds).
    pub total_wait: f64,
    /// Conflicts no zone can resolve, one line each (robots, path points).
    pub unresolved: Vec<String>,
    /// Wall time of the stage (seconds).
    pub seconds: f64,
    /// Per robot pair in conflict (solution robot indices, the lower first): its
    /// conflicting element pairs (see `conflicts.rs`).
    pub pair_conflicts: Vec<PairConflicts>,
}

/// `robot R1 at path[0] (home)` / `robot R1 on path[2] -> path[3]`.
fn element_label(name: &str, path: &[PathPoint], e: usize) -> String {
    let label = |i: usize| match path.get(i).map(|p| &p.kind) {
        Some(PointKind::Home) => format!("path[{i}] (home)"),
        Some(PointKind::Target(id)) => format!("path[{i}] (target {id})"),
        _ => format!("path[{i}]"),
    };
    if e.is_multiple_of(2) {
        format!("robot {name} at {}", label(e / 2))
    } else {
        format!("robot {name} on {} -> {}", label(e / 2), label(e / 2 + 1))
    }
}

/// Coordinates `solution` (planned without looking at robot pairs) in place under
/// `mode`: any earlier zones and waits are replaced; for `post`/`aware` zones, acquire and
/// release lists and waits are written and the figures (busy, cycle, objective)
/// recomputed; `collision_free` stays true only when no conflict is left unresolved
/// (`off`: when no conflict exists at all). `Err` when the solution's robots are not
/// the cell's or the zone order deadlocks (neither happens for a solution of the cell).
/// `aware` chooses acquire points and priority with [`Effort::Thorough`], `post` with
/// [`Effort::Quick`] (see [`choose`]).
pub fn coordinate(cell: &Cell, world: &World, solution: &mut Solution, mode: Coordination) -> Result<CoordReport, String> {
    let effort = if mode == Coordination::Aware { Effort::Thorough } else { Effort::Quick };
    coordinate_memo(cell, world, solution, mode, None, effort)
}

/// [`coordinate`] with the swept queries answered from `memo` where it has them (see
/// [`ConflictMemo`]) and the given effort of the schedule choice.
pub fn coordinate_memo(cell: &Cell, world: &World, solution: &mut Solution, mode: Coordination, memo: Option<&ConflictMemo>, effort: Effort) -> Result<CoordReport, String> {
    let started = std::time::Instant::now();
    let mut report = CoordReport::default();
    let index: Vec<usize> = solution.robots.iter().map(|r| cell.robot_index(&r.name).ok_or_else(|| format!("robot {} is not in cell {}", r.name, cell.name))).collect::<Result<_, _>>()?;
    solution.interlocks.clear();
    for r in &mut solution.robots {
        for p in &mut r.path {
            p.wait = 0.0;
            p.acquire.clear();
            p.release.clear();
        }
    }
    let joints: Vec<Vec<crate::geom::Joints>> = solution.robots.iter().map(|r| r.path.iter().map(|p| p.joints).collect()).collect();
    let homes: Vec<Vec<bool>> = solution.robots.iter().map(|r| r.path.iter().map(|p| p.kind == PointKind::Home).collect()).collect();
    let margin = world.safety_margin();
    let mut zones = Vec::new();
    let mut unresolved = Vec::new();
    for a in 0..solution.robots.len() {
        for b in a + 1..solution.robots.len() {
            let va = PathView { robot: index[a], points: &joints[a] };
            let vb = PathView { robot: index[b], points: &joints[b] };
            let found = conflicts::conflicts_memo(world, va, vb, margin, memo);
            if found.is_empty() {
                continue;
            }
            report.conflicts += found.len();
            report.pairs_in_conflict += 1;
            // Zones are in the solution's robot indices.
            zones.extend(zones::pair_zones(a, b, &found, &homes[a], &homes[b], &mut unresolved));
            report.pair_conflicts.push(([a, b], found));
        }
    }
    if mode == Coordination::Off {
        solution.collision_free &= report.conflicts == 0;
        refresh_figures(cell, solution);
        report.seconds = started.elapsed().as_secs_f64();
        return Ok(report);
    }
    // Unresolved: one line per robot pair and element of the robot at home.
    for u in &unresolved {
        let [a, b] = u.robots;
        let line = format!(
            "{} can come within {:.0} mm of {}",
            element_label(&solution.robots[a].name, &solution.robots[a].path, u.elements[0]),
            margin * 1000.0,
            element_label(&solution.robots[b].name, &solution.robots[b].path, u.elements[1])
        );
        report.unresolved.push(line);
    }
    let names: Vec<String> = (0..zones.len()).map(|k| format!("Z{}", k + 1)).collect();
    let timing = choose::Timing {
        time_from_prev: solution.robots.iter().map(|rp| rp.path.iter().map(|p| p.time_from_prev).collect()).collect(),
        process: solution.robots.iter().map(|rp| rp.path.iter().map(|p| process_time(cell, p)).collect()).collect(),
    };
    let weights = crate::solve::Weights { alpha: solution.alpha, beta: solution.beta };
    let ranks = candidate_ranks(&timing, mode);
    let chosen = choose::choose(&zones, &timing, weights, &ranks, effort).map_err(|d| {
        let who: Vec<String> = d.waiting.iter().map(|&(r, p)| format!("{} at path[{p}]", solution.robots[r].name)).collect();
        format!("the zone order deadlocks: {} wait for each other", who.join(", "))
    })?;
    let points: Vec<usize> = solution.robots.iter().map(|r| r.path.len()).collect();
    let plan = chosen.holds.schedule(&points);
    let tl = chosen.timeline;
    for (r, rp) in solution.robots.iter_mut().enumerate() {
        for ((p, (acq, rel)), &w) in rp.path.iter_mut().zip(&plan[r]).zip(&tl.waits[r]) {
            p.acquire = acq.iter().map(|&z| names[z].clone()).collect();
            p.release = rel.iter().map(|&z| names[z].clone()).collect();
            p.wait = w;
        }
    }
    solution.interlocks = zones.iter().zip(&names).map(|(z, name)| Interlock { zone: name.clone(), robots: z.robots.iter().map(|&r| solution.robots[r].name.clone()).collect() }).collect();
    report.zones = zones.len();
    report.total_wait = tl.waits.iter().flatten().sum();
    solution.collision_free &= report.unresolved.is_empty();
    refresh_figures(cell, solution);
    report.seconds = started.elapsed().as_secs_f64();
    Ok(report)
}

/// How many random grant priorities `aware` tries besides the fixed ones.
pub const AWARE_RANDOM_RANKS: usize = 32;

/// The grant priorities (rank per robot, lower first at equal request times) tried:
/// `post` only the robot order; `aware` also the robots by descending work (motion +
/// process: the longest robot first) and [`AWARE_RANDOM_RANKS`] fixed-seed random
/// orders.
fn candidate_ranks(timing: &choose::Timing, mode: Coordination) -> Vec<Vec<usize>> {
    use rand::seq::SliceRandom;
    use rand::SeedableRng;
    let n = timing.process.len();
    let mut out = vec![(0..n).collect::<Vec<usize>>()];
    if mode != Coordination::Aware || n < 2 {
        return out;
    }
    let work: Vec<f64> = timing.time_from_prev.iter().zip(&timing.process).map(|(m, p)| m.iter().skip(1).sum::<f64>() + p.iter().sum::<f64>()).collect();
    let mut order: Vec<usize> = (0..n).collect();
    order.sort_by(|&a, &b| work[b].total_cmp(&work[a]).then(a.cmp(&b)));
    let mut rank = vec![0; n];
    for (k, &r) in order.iter().enumerate() {
        rank[r] = k;
    }
    out.push(rank);
    let mut rng = rand::rngs::StdRng::seed_from_u64(0x7a6b_c00d);
    for _ in 0..AWARE_RANDOM_RANKS {
        let mut rank: Vec<usize> = (0..n).collect();
        rank.shuffle(&mut rng);
        out.push(rank);
    }
    out
}

fn process_time(cell: &Cell, p: &PathPoint) -> f64 {
    match &p.kind {
        PointKind::Target(id) => cell.target_index(id).map_or(0.0, |t| cell.targets[t].process_time),
        _ => 0.0,
    }
}

/// Busy times (motion + process + wait), cycle time and objective from the paths.
fn refresh_figures(cell: &Cell, solution: &mut Solution) {
    for rp in &mut solution.robots {
        let motion: f64 = rp.path.iter().map(|p| p.time_from_prev).sum();
        let rest: f64 = rp.path.iter().map(|p| process_time(cell, p) + p.wait).sum();
        rp.motion_time = motion;
        rp.busy_time = motion + rest;
    }
    let sum: f64 = solution.robots.iter().map(|r| r.busy_time).sum();
    solution.cycle_time = solution.robots.iter().map(|r| r.busy_time).fold(0.0, f64::max);
    solution.total_motion = solution.robots.iter().map(|r| r.motion_time).sum();
    solution.objective = crate::solve::Weights { alpha: solution.alpha, beta: solution.beta }.objective(sum, solution.cycle_time);
}

#[cfg(test)]
mod tests;
