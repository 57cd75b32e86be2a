//! The paper's GA baseline through the public dispatcher: feasible, deterministic,
//! its reported figures equal a recomputation from the positions, and better than doing
//! nothing.

use takt::solve::sequence::{solve, SolverKind, SolverOptions};
use takt::solve::{evaluate, Instance, NodeCost, NodeId, Plan, Route, Stop, Vehicle, Weights};

/// Nodes on a line; cost = distance (vehicle 1 moves twice as slowly).
struct Line(Vec<f64>);
impl NodeCost for Line {
    fn cost(&self, v: usize, a: NodeId, b: NodeId) -> f64 {
        (self.0[a as usize] - self.0[b as usize]).abs() * (1.0 + v as f64)
    }
}

/// 16 clusters, 3 vehicles (the last one without depot); cluster `c` has `1 + c % 3`
/// options per vehicle; every fourth cluster only vehicle 0 may serve.
fn instance() -> Instance<Line> {
    let mut pos = vec![0.0, 10.0];
    let n = 16;
    let mut vehicles: Vec<Vehicle> = [Some(0), Some(1), None].iter().enumerate().map(|(k, &depot)| Vehicle { name: format!("r{k}"), depot, options: vec![Vec::new(); n] }).collect();
    for c in 0..n {
        for (k, veh) in vehicles.iter_mut().enumerate() {
            if c % 4 == 0 && k != 0 {
                continue;
            }
            for j in 0..=c % 3 {
                veh.options[c].push(pos.len() as NodeId);
                pos.push(((c * 7) % 11) as f64 + 0.3 * j as f64 + 0.1 * k as f64);
            }
        }
    }
    let names = (0..n).map(|c| format!("t{c}")).collect();
    Instance::new("line".into(), names, vec![0.05; n], vehicles, Line(pos), 4, |a, b| (a as f64 - b as f64).abs())
}

const W: Weights = Weights { alpha: 1.0, beta: 2.0 };

#[test]
fn paper_ga_through_the_dispatcher() {
    let inst = instance();
    let opts = SolverOptions { seed: 5, ..Default::default() };
    let a = solve(SolverKind::PaperGa, &inst, W, &Stop::iterations(300), &opts).unwrap();
    a.plan.check(&inst).unwrap();
    // The reported figures, recomputed here from the positions (not through the
    // library's evaluation): a depot tour from and back to node 0 or 1, the depot-less
    // vehicle a closed tour; busy = travel + 0.05 s per cluster.
    let pos = &inst.cost.0;
    let mut busy = Vec::new();
    for (v, route) in a.plan.routes.iter().enumerate() {
        let mut stops: Vec<usize> = route.nodes.iter().map(|&n| n as usize).collect();
        match inst.vehicles[v].depot {
            Some(d) => {
                stops.insert(0, d as usize);
                stops.push(d as usize);
            }
            None if !stops.is_empty() => stops.push(stops[0]),
            None => {}
        }
        let travel: f64 = stops.windows(2).map(|w| (pos[w[0]] - pos[w[1]]).abs() * (1.0 + v as f64)).sum();
        busy.push(travel + 0.05 * route.clusters.len() as f64);
    }
    let (sum, max) = (busy.iter().sum::<f64>(), busy.iter().copied().fold(0.0, f64::max));
    assert!((a.evaluation.objective - (1.0 * sum + 2.0 * max)).abs() < 1e-9, "{} vs {}", a.evaluation.objective, sum + 2.0 * max);
    assert!((a.evaluation.cycle_time - max).abs() < 1e-9);
    for (x, y) in a.evaluation.busy.iter().zip(&busy) {
        assert!((x - y).abs() < 1e-9, "{:?} vs {busy:?}", a.evaluation.busy);
    }
    let b = solve(SolverKind::PaperGa, &inst, W, &Stop::iterations(300), &opts).unwrap();
    assert_eq!(a.plan, b.plan);
    assert_eq!(a.iterations, b.iterations);

    // Everything on vehicle 0, clusters in index order, first options: a poor plan.
    let naive =
        Plan { routes: (0..3).map(|v| if v == 0 { Route { clusters: (0..16).collect(), nodes: (0..16).map(|c| inst.vehicles[0].options[c][0]).collect() } } else { Route::default() }).collect() };
    naive.check(&inst).unwrap();
    assert!(a.evaluation.objective < evaluate(&inst, &naive, W).objective);

    // Resuming from the GA's plan never gets worse, even with no time at all.
    let resume = SolverOptions { initial: Some(a.plan.clone()), ..opts };
    let r = solve(SolverKind::PaperGa, &inst, W, &Stop::iterations(0), &resume).unwrap();
    r.plan.check(&inst).unwrap();
    assert!(r.evaluation.objective <= a.evaluation.objective);
}
