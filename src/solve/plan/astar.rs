//! A* over any graph with non-negative edge costs, with a reusable scratch so that
//! repeated searches (lazy re-planning) allocate nothing once warm. Edges the graph
//! marks *lazy* are evaluated only when the search pops the node they lead to (lazy
//! weighted A*, Cohen et al. 2014): an invalid one is dropped and the same search goes
//! on, where a check after the search would have to start it again.

use std::cmp::Ordering;
use std::collections::BinaryHeap;

/// A directed graph for [`AStar`]: nodes `0..node_count()`, and for each node its
/// outgoing edges with their costs (finite, ≥ 0). An undirected graph lists each edge
/// from both ends.
pub trait Graph {
    /// Number of nodes.
    fn node_count(&self) -> usize;
    /// Calls `visit(v, cost, lazy)` for every edge `u → v` to consider; `lazy`: the
    /// edge is not known to be valid, and the search asks before it uses it.
    fn for_each_edge<F: FnMut(u32, f64, bool)>(&self, u: u32, visit: F);
}

/// No parent, and no lazy edge behind an open entry.
const NONE: u32 = u32::MAX;

/// A* search state, reused between searches.
#[derive(Debug, Default)]
pub struct AStar {
    g: Vec<f64>,
    parent: Vec<u32>,
    stamp: Vec<u32>,
    epoch: u32,
    heap: BinaryHeap<Open>,
    expanded: usize,
    evaluated: usize,
}

#[derive(Clone, Copy, Debug)]
struct Open {
    f: f64,
    g: f64,
    node: u32,
    /// The node a lazy edge into `node` leaves ([`NONE`]: reached by a known edge,
    /// whose parent is recorded already).
    lazy_from: u32,
}

impl PartialEq for Open {
    fn eq(&self, other: &Self) -> bool {
        self.cmp(other) == Ordering::Equal
    }
}
impl Eq for Open {}
impl PartialOrd for Open {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}
impl Ord for Open {
    /// The max-heap pops the smallest `f`; on a tie the larger `g` (deeper) first.
    fn cmp(&self, other: &Self) -> Ordering {
        other.f.total_cmp(&self.f).then(self.g.total_cmp(&other.g))
    }
}

impl AStar {
    /// An empty scratch.
    pub fn new() -> Self {
        AStar::default()
    }

    /// Nodes expanded by the last search.
    pub fn expanded(&self) -> usize {
        self.expanded
    }

    /// Lazy edges the last search evaluated.
    pub fn evaluated(&self) -> usize {
        self.evaluated
    }

    /// The cheapest path from `start` to `goal` in `graph`, guided by `heuristic` (a
    /// lower bound on the cost to the goal; 0 makes this Dijkstra's algorithm), every
    /// edge taken as valid: [`AStar::search_lazy`] with nothing to ask.
    pub fn search<G: Graph, H: FnMut(u32) -> f64>(&mut self, graph: &G, start: u32, goal: u32, heuristic: H, path: &mut Vec<u32>) -> Option<f64> {
        self.search_lazy(graph, start, goal, heuristic, |_, _| true, path)
    }

    /// The cheapest path from `start` to `goal` in `graph`, guided by `heuristic` (a
    /// lower bound on the cost to the goal; 0 makes this Dijkstra's algorithm), using a
    /// lazy edge `u → v` only when `evaluate(u, v)` says it is valid (asked when the
    /// search pops `v` through it; again only when `u` is expanded again). Returns its cost
    /// and writes its nodes, `start` first and `goal` last, to `path`; `None` (and
    /// `path` empty) when the goal cannot be reached or a node is out of range.
    ///
    /// The result is optimal among the paths of known and valid lazy edges for an
    /// admissible heuristic; a node whose cost improves after it was expanded is
    /// expanded again, so consistency is not required.
    pub fn search_lazy<G, H, E>(&mut self, graph: &G, start: u32, goal: u32, mut heuristic: H, mut evaluate: E, path: &mut Vec<u32>) -> Option<f64>
    where
        G: Graph,
        H: FnMut(u32) -> f64,
        E: FnMut(u32, u32) -> bool,
    {
        path.clear();
        self.expanded = 0;
        self.evaluated = 0;
        let n = graph.node_count();
        if start as usize >= n || goal as usize >= n {
            return None;
        }
        self.reset(n);
        self.heap.clear();
        self.open(start, 0.0, NONE);
        self.heap.push(Open { f: heuristic(start), g: 0.0, node: start, lazy_from: NONE });
        while let Some(Open { g, node: u, lazy_from, .. }) = self.heap.pop() {
            let ui = u as usize;
            if lazy_from == NONE {
                if g > self.g[ui] {
                    continue; // stale entry
                }
            } else {
                // Reached as cheaply already, or the edge is not there.
                if self.stamp[ui] == self.epoch && g >= self.g[ui] {
                    continue;
                }
                self.evaluated += 1;
                if !evaluate(lazy_from, u) {
                    continue;
                }
                self.open(u, g, lazy_from);
            }
            if u == goal {
                let mut v = goal;
                while v != NONE {
                    path.push(v);
                    v = self.parent[v as usize];
                }
                path.reverse();
                return Some(g);
            }
            self.expanded += 1;
            let (heap, g_of, parent, stamp, epoch) = (&mut self.heap, &mut self.g, &mut self.parent, &mut self.stamp, self.epoch);
            graph.for_each_edge(u, |v, cost, lazy| {
                let vi = v as usize;
                if vi >= n {
                    return;
                }
                let ng = g + cost;
                if stamp[vi] != epoch || ng < g_of[vi] {
                    if lazy {
                        // Its cost counts once the edge is found valid.
                        heap.push(Open { f: ng + heuristic(v), g: ng, node: v, lazy_from: u });
                    } else {
                        stamp[vi] = epoch;
                        g_of[vi] = ng;
                        parent[vi] = u;
                        heap.push(Open { f: ng + heuristic(v), g: ng, node: v, lazy_from: NONE });
                    }
                }
            });
        }
        None
    }

    /// Sizes the arrays for `n` nodes and starts a new epoch (no clearing).
    fn reset(&mut self, n: usize) {
        if self.g.len() < n {
            self.g.resize(n, f64::INFINITY);
            self.parent.resize(n, NONE);
            self.stamp.resize(n, 0);
        }
        self.epoch = self.epoch.wrapping_add(1);
        if self.epoch == 0 {
            self.stamp.iter_mut().for_each(|s| *s = 0);
            self.epoch = 1;
        }
    }

    fn open(&mut self, v: u32, g: f64, parent: u32) {
        let vi = v as usize;
        self.stamp[vi] = self.epoch;
        self.g[vi] = g;
        self.parent[vi] = parent;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{RngExt, SeedableRng};

    /// Edges `(to, cost, lazy, valid)`: a lazy edge may be invalid (the search learns
    /// it from `evaluate`); a known one is valid.
    struct Lists(Vec<Vec<(u32, f64, bool, bool)>>);

    impl Graph for Lists {
        fn node_count(&self) -> usize {
            self.0.len()
        }
        fn for_each_edge<F: FnMut(u32, f64, bool)>(&self, u: u32, mut visit: F) {
            for &(v, c, lazy, _) in &self.0[u as usize] {
                visit(v, c, lazy);
            }
        }
    }

    impl Lists {
        /// Whether some valid edge `u → v` is lazy (what `evaluate` answers).
        fn valid(&self, u: u32, v: u32) -> bool {
            self.0[u as usize].iter().any(|e| e.0 == v && e.2 && e.3)
        }
    }

    /// Dijkstra by repeated linear scans over the valid edges: slow and obviously right.
    fn naive(g: &Lists, s: usize, t: usize) -> Option<f64> {
        let n = g.0.len();
        let mut d = vec![f64::INFINITY; n];
        let mut done = vec![false; n];
        d[s] = 0.0;
        loop {
            let u = (0..n).filter(|&u| !done[u] && d[u].is_finite()).min_by(|&a, &b| d[a].total_cmp(&d[b]))?;
            if u == t {
                return Some(d[t]);
            }
            done[u] = true;
            for &(v, c, _, valid) in &g.0[u] {
                if valid {
                    d[v as usize] = d[v as usize].min(d[u] + c);
                }
            }
        }
    }

    /// Random graphs of points on a line (edge cost ≥ distance), a share `lazy` of the
    /// edges lazy and half of those invalid; the search with the distance to the goal
    /// as its heuristic against Dijkstra on the valid edges.
    fn matches_dijkstra(lazy: f64) {
        let mut rng = rand::rngs::StdRng::seed_from_u64(7);
        let mut astar = AStar::new();
        let mut path = Vec::new();
        for round in 0..300 {
            let n = rng.random_range(2..40);
            let x: Vec<f64> = (0..n).map(|_| rng.random_range(0.0..10.0)).collect();
            let mut lists = Lists(vec![Vec::new(); n]);
            for _ in 0..n * 3 {
                let (a, b) = (rng.random_range(0..n), rng.random_range(0..n));
                if lists.0[a].iter().any(|e| e.0 == b as u32) {
                    continue; // one edge per pair: `evaluate` names an edge by its ends
                }
                let c = (x[a] - x[b]).abs() * rng.random_range(1.0..2.0);
                let is_lazy = rng.random_bool(lazy);
                let valid = !is_lazy || rng.random_bool(0.5);
                lists.0[a].push((b as u32, c, is_lazy, valid));
                lists.0[b].push((a as u32, c, is_lazy, valid));
            }
            let (s, t) = (rng.random_range(0..n), rng.random_range(0..n));
            let want = naive(&lists, s, t);
            let mut asked = Vec::new();
            let got = astar.search_lazy(
                &lists,
                s as u32,
                t as u32,
                |v| (x[v as usize] - x[t]).abs(),
                |u, v| {
                    asked.push((u, v));
                    lists.valid(u, v)
                },
                &mut path,
            );
            assert_eq!(astar.evaluated(), asked.len());
            assert!(asked.iter().all(|&(u, v)| lists.0[u as usize].iter().any(|e| e.0 == v && e.2)), "round {round}: asked about a known edge");
            match (want, got) {
                (None, None) => assert!(path.is_empty()),
                (Some(w), Some(g)) => {
                    assert!((w - g).abs() < 1e-9, "round {round}: {w} vs {g}");
                    assert_eq!((path[0], *path.last().unwrap()), (s as u32, t as u32));
                    let cost: f64 = path.windows(2).map(|p| lists.0[p[0] as usize].iter().filter(|e| e.0 == p[1] && e.3).map(|e| e.1).fold(f64::INFINITY, f64::min)).sum();
                    assert!((cost - g).abs() < 1e-9, "round {round}: the path uses an invalid edge or costs {cost}, not {g}");
                }
                other => panic!("round {round}: {other:?}"),
            }
        }
    }

    #[test]
    fn matches_dijkstra_on_random_graphs_with_an_admissible_heuristic() {
        matches_dijkstra(0.0);
    }

    #[test]
    fn with_lazy_edges_matches_dijkstra_on_the_valid_edges() {
        matches_dijkstra(0.4);
        matches_dijkstra(1.0);
    }

    #[test]
    fn out_of_range_nodes_give_no_path() {
        let g = Lists(vec![vec![(1, 1.0, false, true)], vec![]]);
        let mut path = vec![5];
        assert_eq!(AStar::new().search(&g, 0, 7, |_| 0.0, &mut path), None);
        assert!(path.is_empty());
    }
}
