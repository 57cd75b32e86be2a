//! A solver plan of a cell turned into the [`Solution`] users and files see.

use super::eval::Weights;
use super::instance::{NodeId, Plan};
use super::problem::Problem;
use super::sequence::SolveResult;
use crate::cell::Cell;
use crate::geom::Joints;
use crate::solution::{PathPoint, PointKind, RobotPath, Solution, SolverInfo};

/// The solution of `cell` for `plan` with straight segments only (steps 1–2), times
/// from the problem's costs and the figures under `weights`; not collision-checked.
pub fn solution_from_plan(cell: &Cell, problem: &Problem, plan: &Plan, weights: Weights, solver: SolverInfo) -> Solution {
    solution_with_paths(cell, problem, plan, weights, solver, &|_, _, _| Vec::new(), false)
}

/// The solution of `cell` for `plan`, with the via points `via(robot, from, to)` of
/// every edge between path points; segment times come from the metric along the
/// points, so a planned edge's time is the time of its path.
pub fn solution_with_paths(cell: &Cell, problem: &Problem, plan: &Plan, weights: Weights, solver: SolverInfo, via: &dyn Fn(usize, NodeId, NodeId) -> Vec<Joints>, collision_free: bool) -> Solution {
    let inst = &problem.instance;
    let robots = plan
        .routes
        .iter()
        .enumerate()
        .map(|(r, route)| {
            let home = cell.robots[r].home;
            let model = inst.cost.model(r);
            let mut path = vec![PathPoint::new(PointKind::Home, home, 0.0)];
            let push = |path: &mut Vec<PathPoint>, kind: PointKind, joints: Joints| {
                let t = model.time(&path.last().expect("starts at home").joints, &joints);
                path.push(PathPoint::new(kind, joints, t));
            };
            let mut prev = 0;
            let mut step = |path: &mut Vec<PathPoint>, to: NodeId, kind: PointKind| {
                for v in via(r, prev, to) {
                    push(path, PointKind::Via, v);
                }
                push(path, kind, *inst.cost.joints(r, to));
                prev = to;
            };
            for (&c, &node) in route.clusters.iter().zip(&route.nodes) {
                step(&mut path, node, PointKind::Target(cell.targets[c as usize].id.clone()));
            }
            if !route.clusters.is_empty() {
                step(&mut path, 0, PointKind::Home);
            }
            let motion: f64 = path.iter().map(|p| p.time_from_prev).sum();
            let process: f64 = route.clusters.iter().map(|&c| inst.service[c as usize]).sum();
            RobotPath {
                name: cell.robots[r].name.clone(),
                motion_time: motion,
                busy_time: motion + process,
                targets: route.clusters.iter().map(|&c| cell.targets[c as usize].id.clone()).collect(),
                path,
            }
        })
        .collect();
    let robots: Vec<RobotPath> = robots;
    let sum: f64 = robots.iter().map(|r| r.busy_time).sum();
    let cycle_time = robots.iter().map(|r| r.busy_time).fold(0.0, f64::max);
    Solution {
        cell: cell.name.clone(),
        alpha: weights.alpha,
        beta: weights.beta,
        objective: weights.objective(sum, cycle_time),
        cycle_time,
        total_motion: robots.iter().map(|r| r.motion_time).sum(),
        collision_free,
        metric: Some(cell.settings.metric),
        robots,
        interlocks: Vec::new(),
        solver,
    }
}

/// Solver information for a finished run.
pub fn solver_info(kind: super::sequence::SolverKind, seed: u64, result: &SolveResult) -> SolverInfo {
    SolverInfo { name: kind.name().into(), seed, seconds: result.seconds, iterations: result.iterations, roadmaps_from_cache: None, planned_segments: None }
}
