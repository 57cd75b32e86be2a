//! takt's default solver: ruin-and-recreate iterated local search for the min(sum-max)
//! multiple generalised TSP with assignment restrictions.
//!
//! Each iteration removes strings of clusters around a random seed cluster from a few
//! routes (the adjacent-string removal of Christiaens & Vanden Berghe's SISR), puts them
//! back by cheapest insertion under the full objective `α·Σ + β·max` (node choice per
//! insertion, random "blinks" that skip positions), polishes the touched routes with
//! 2-opt and or-opt, re-optimises their configurations exactly with the layered-graph
//! DP, and accepts by simulated annealing. A new best is polished further with
//! relocate and swap moves across vehicles. One independent search runs per thread;
//! the best wins. With an iteration limit (and no deadline) a run is deterministic for
//! its seed and thread count: the cooling schedule then follows iterations, not time.

use super::SolverOptions;
use crate::solve::configs::{optimal_nodes, DpScratch};
use crate::solve::eval::{route_travel, Weights};
use crate::solve::instance::{Instance, NodeCost, NodeId, Plan, Route};
use crate::solve::stop::{Progress, Stop};
use rand::rngs::StdRng;
use rand::{RngExt, SeedableRng};
use std::sync::Mutex;
use std::time::Instant;

/// Average number of clusters removed per ruin (SISR's c̄).
const AVG_REMOVED: f64 = 10.0;
/// Longest string removed from one route (SISR's L_max).
const MAX_STRING: usize = 10;
/// Probability of skipping an insertion position (SISR's blink rate).
const BLINK: f64 = 0.01;
/// Start and end temperature, as fractions of the initial mean edge cost.
const T_START: f64 = 0.3;
const T_END: f64 = 0.003;
/// Relative weight of the total that breaks ties when α = 0 (pure min-max).
const TIE_BREAK: f64 = 1e-6;

/// Runs the search on `opts.threads` threads and returns the best plan and the total
/// number of iterations.
pub fn solve<C: NodeCost>(inst: &Instance<C>, weights: Weights, stop: &Stop, opts: &SolverOptions) -> (Plan, u64) {
    let threads = if opts.threads == 0 { std::thread::available_parallelism().map(|n| n.get()).unwrap_or(1) } else { opts.threads };
    let internal = Weights { alpha: weights.alpha.max(TIE_BREAK * weights.beta), beta: weights.beta };
    let shared = Mutex::new(f64::INFINITY);
    let started = Instant::now();
    let results: Vec<(f64, Plan, u64)> = std::thread::scope(|s| {
        let handles: Vec<_> = (0..threads)
            .map(|t| {
                let shared = &shared;
                s.spawn(move || {
                    let seed = opts.seed.wrapping_mul(0x9E37_79B9_7F4A_7C15).wrapping_add(t as u64);
                    let mut search = Search::new(inst, internal, seed);
                    search.run(stop, opts, started, shared)
                })
            })
            .collect();
        handles.into_iter().map(|h| h.join().expect("search thread panicked")).collect()
    });
    let iterations = results.iter().map(|r| r.2).sum();
    // Lowest objective; ties to the lowest thread index (deterministic).
    let best = results.into_iter().min_by(|a, b| a.0.total_cmp(&b.0)).expect("at least one thread");
    (best.1, iterations)
}

/// `plan` with the tours of `vehicles` polished one by one, their clusters kept: 2-opt
/// and or-opt (nodes fixed), the exact configuration choice, then 2-opt and or-opt
/// again — the polish every route of a search gets, for a plan changed elsewhere (the
/// interference-aware search's moved targets). Deterministic; travel only, so no
/// weights.
pub fn polished_routes<C: NodeCost>(inst: &Instance<C>, plan: &Plan, vehicles: &[usize]) -> Plan {
    // The route polish reads edge costs only: the search's weights never enter.
    let mut search = Search::new(inst, Weights { alpha: 1.0, beta: 1.0 }, 0);
    search.load(plan);
    let m = search.routes.len();
    for &v in vehicles.iter().filter(|&&v| v < m) {
        search.improve_route(v);
        search.reoptimise_nodes(v);
        search.improve_route(v);
    }
    search.plan()
}

/// The mutable search state of one thread.
struct Search<'a, C: NodeCost> {
    inst: &'a Instance<C>,
    w: Weights,
    rng: StdRng,
    routes: Vec<Vec<u32>>,
    nodes: Vec<Vec<NodeId>>,
    travel: Vec<f64>,
    service: Vec<f64>,
    /// `(vehicle, position)` of each cluster; `u32::MAX` vehicle when unassigned.
    pos: Vec<(u32, u32)>,
    /// Whether any cluster has more than one option for some vehicle (else no DP).
    multi_option: bool,
    dp: DpScratch,
    buf_nodes: Vec<NodeId>,
    removed: Vec<u32>,
    /// The run's stop: past its deadline (or cancelled), construction appends instead of
    /// searching every position and the local searches end early, so the budget holds
    /// however many clusters there are (the plan is still complete).
    stop: Stop,
}

impl<'a, C: NodeCost> Search<'a, C> {
    fn new(inst: &'a Instance<C>, w: Weights, seed: u64) -> Self {
        let m = inst.vehicles.len();
        let multi_option = inst.vehicles.iter().any(|v| v.options.iter().any(|o| o.len() > 1));
        Search {
            inst,
            w,
            rng: StdRng::seed_from_u64(seed),
            routes: vec![Vec::new(); m],
            nodes: vec![Vec::new(); m],
            travel: vec![0.0; m],
            service: vec![0.0; m],
            pos: vec![(u32::MAX, 0); inst.n_clusters()],
            multi_option,
            dp: DpScratch::default(),
            buf_nodes: Vec::new(),
            removed: Vec::new(),
            stop: Stop::default(),
        }
    }

    /// The budget is spent (the deadline passed or the run was cancelled); an
    /// iteration-limited run is never late.
    fn late(&self) -> bool {
        self.stop.deadline.is_some_and(|d| Instant::now() >= d) || self.stop.cancelled()
    }

    /// Route `v`'s cheapest option of cluster `c` appended after its last node: O(options),
    /// the construction's fallback once the budget is spent.
    fn append_insertion(&self, c: usize, v: usize) -> Option<(usize, NodeId, f64)> {
        let opts = &self.inst.vehicles[v].options[c];
        let len = self.nodes[v].len();
        let Some((a, b)) = self.neighbours_at(v, len) else { return opts.first().map(|&x| (0, x, 0.0)) };
        let cost = &self.inst.cost;
        let base = cost.cost(v, a, b);
        opts.iter().map(|&x| (len, x, cost.cost(v, a, x) + cost.cost(v, x, b) - base)).min_by(|p, q| p.2.total_cmp(&q.2))
    }

    fn busy(&self, v: usize) -> f64 {
        self.travel[v] + self.service[v]
    }

    fn objective(&self) -> f64 {
        let (mut sum, mut max) = (0.0, 0.0f64);
        for v in 0..self.routes.len() {
            let b = self.busy(v);
            sum += b;
            max = max.max(b);
        }
        self.w.objective(sum, max)
    }

    /// Largest busy time over vehicles other than `skip` (and `skip2`).
    fn max_busy_except(&self, skip: usize, skip2: usize) -> f64 {
        let mut m = 0.0f64;
        for v in 0..self.routes.len() {
            if v != skip && v != skip2 {
                m = m.max(self.busy(v));
            }
        }
        m
    }

    fn plan(&self) -> Plan {
        Plan { routes: self.routes.iter().zip(&self.nodes).map(|(c, n)| Route { clusters: c.clone(), nodes: n.clone() }).collect() }
    }

    fn load(&mut self, plan: &Plan) {
        for (v, r) in plan.routes.iter().enumerate() {
            self.routes[v] = r.clusters.clone();
            self.nodes[v] = r.nodes.clone();
            self.refresh(v);
        }
    }

    /// Recomputes a route's travel, service and position index.
    fn refresh(&mut self, v: usize) {
        self.travel[v] = route_travel(self.inst, v, &self.nodes[v]);
        self.service[v] = self.routes[v].iter().map(|&c| self.inst.service[c as usize]).sum();
        for (i, &c) in self.routes[v].iter().enumerate() {
            self.pos[c as usize] = (v as u32, i as u32);
        }
    }

    /// The nodes before and after insertion position `i` of route `v` (depot or wrap).
    #[inline]
    fn neighbours_at(&self, v: usize, i: usize) -> Option<(NodeId, NodeId)> {
        let nodes = &self.nodes[v];
        match self.inst.vehicles[v].depot {
            Some(d) => Some((if i == 0 { d } else { nodes[i - 1] }, if i == nodes.len() { d } else { nodes[i] })),
            None if nodes.is_empty() => None,
            None => Some((nodes[(i + nodes.len() - 1) % nodes.len()], nodes[i % nodes.len()])),
        }
    }

    /// Cheapest insertion of cluster `c` into route `v`: `(position, node, Δtravel)`.
    fn best_insertion(&mut self, c: usize, v: usize, blink: bool) -> Option<(usize, NodeId, f64)> {
        let opts = &self.inst.vehicles[v].options[c];
        if opts.is_empty() {
            return None;
        }
        let len = self.nodes[v].len();
        let cost = &self.inst.cost;
        let mut best: Option<(usize, NodeId, f64)> = None;
        // The last position tried (a one-node cycle has a single distinct position).
        let last = if self.inst.vehicles[v].depot.is_none() && len == 1 { 0 } else { len };
        for i in 0..=last {
            // Blink (skip) a position, but never leave the cluster without any.
            if blink && len > 0 && (i < last || best.is_some()) && self.rng.random_bool(BLINK) {
                continue;
            }
            let Some((a, b)) = self.neighbours_at(v, i) else {
                // Empty cycle: any node, no travel.
                return Some((0, opts[0], 0.0));
            };
            let base = cost.cost(v, a, b);
            for &x in opts {
                let d = cost.cost(v, a, x) + cost.cost(v, x, b) - base;
                if best.is_none_or(|(_, _, bd)| d < bd) {
                    best = Some((i, x, d));
                }
            }
        }
        best
    }

    fn insert(&mut self, c: usize, v: usize, i: usize, node: NodeId) {
        self.routes[v].insert(i, c as u32);
        self.nodes[v].insert(i, node);
    }

    /// Inserts every cluster in `self.removed` at its best place under the objective.
    fn recreate(&mut self, blink: bool) {
        let mut order = std::mem::take(&mut self.removed);
        // Random order; clusters with fewer allowed vehicles first, as they have less choice.
        for i in (1..order.len()).rev() {
            let j = self.rng.random_range(0..=i);
            order.swap(i, j);
        }
        let allowed = |c: u32| self.inst.vehicles.iter().filter(|v| v.allows(c as usize)).count();
        let counts: Vec<usize> = order.iter().map(|&c| allowed(c)).collect();
        let mut idx: Vec<usize> = (0..order.len()).collect();
        idx.sort_by_key(|&k| counts[k]);
        let sorted: Vec<u32> = idx.iter().map(|&k| order[k]).collect();
        for (k, &c) in sorted.iter().enumerate() {
            if self.late() {
                self.append_in_chain(&sorted[k..]);
                break;
            }
            let c = c as usize;
            let mut best: Option<(f64, usize, usize, NodeId, f64)> = None;
            for v in 0..self.routes.len() {
                let Some((i, node, dt)) = self.best_insertion(c, v, blink) else { continue };
                let d = self.insertion_delta(c, v, dt);
                if best.is_none_or(|b| d < b.0) {
                    best = Some((d, v, i, node, dt));
                }
            }
            let (_, v, i, node, _) = best.expect("every cluster has an allowed vehicle (checked before solving)");
            self.insert(c, v, i, node);
            self.refresh(v);
        }
        order.clear();
        self.removed = order;
    }

    /// The change of the objective when cluster `c` joins route `v` at a travel cost of `dt`.
    fn insertion_delta(&self, c: usize, v: usize, dt: f64) -> f64 {
        let nb = self.busy(v) + dt + self.inst.service[c];
        let others = self.max_busy_except(v, usize::MAX);
        self.w.alpha * (dt + self.inst.service[c]) + self.w.beta * (nb.max(others) - self.busy(v).max(others))
    }

    /// Construction once the budget is spent: `rest` appended at route ends, in a chain
    /// through the neighbour lists (each next cluster a near one of the last when it can
    /// be), each to the vehicle it costs least: O(clusters × (neighbours + vehicles)).
    fn append_in_chain(&mut self, rest: &[u32]) {
        let mut pending = vec![false; self.inst.n_clusters()];
        rest.iter().for_each(|&c| pending[c as usize] = true);
        let mut next_in_order = 0;
        let mut current = rest.first().copied();
        while let Some(c) = current {
            let c = c as usize;
            pending[c] = false;
            let mut best: Option<(f64, usize, usize, NodeId, f64)> = None;
            for v in 0..self.routes.len() {
                let Some((i, node, dt)) = self.append_insertion(c, v) else { continue };
                let d = self.insertion_delta(c, v, dt);
                if best.is_none_or(|b| d < b.0) {
                    best = Some((d, v, i, node, dt));
                }
            }
            // Appended: the route's figures grow by the insertion's cost (no O(route)
            // refresh per cluster).
            if let Some((_, v, i, node, dt)) = best {
                self.insert(c, v, i, node);
                self.travel[v] += dt;
                self.service[v] += self.inst.service[c];
                self.pos[c] = (v as u32, i as u32);
            }
            current = self.inst.neighbors[c].iter().copied().find(|&n| pending[n as usize]).or_else(|| {
                while next_in_order < rest.len() && !pending[rest[next_in_order] as usize] {
                    next_in_order += 1;
                }
                rest.get(next_in_order).copied()
            });
        }
    }

    /// Removes strings of clusters around a random seed cluster (SISR adjacent strings).
    fn ruin(&mut self) -> Vec<bool> {
        let n = self.inst.n_clusters();
        let m = self.routes.len();
        let mut touched = vec![false; m];
        let avg_len = (self.routes.iter().map(Vec::len).sum::<usize>() as f64 / m as f64).max(1.0);
        let l_max = (MAX_STRING as f64).min(avg_len);
        let k_s = (4.0 * AVG_REMOVED / (1.0 + l_max) - 1.0).max(1.0);
        let strings = (self.rng.random_range(1.0..k_s + 1.0).floor() as usize).clamp(1, m);
        let cap = (n / 2).max(1);
        // Half the time the seed comes from the busiest route: the cycle time is there.
        let busiest = (0..m).max_by(|&a, &b| self.busy(a).total_cmp(&self.busy(b))).unwrap_or(0);
        let seed = if self.w.beta > 0.0 && !self.routes[busiest].is_empty() && self.rng.random_bool(0.5) {
            self.routes[busiest][self.rng.random_range(0..self.routes[busiest].len())] as usize
        } else {
            self.rng.random_range(0..n)
        };
        let mut candidates = Vec::with_capacity(1 + self.inst.neighbors[seed].len());
        candidates.push(seed as u32);
        candidates.extend_from_slice(&self.inst.neighbors[seed]);
        let mut ruined = 0;
        for &c in &candidates {
            if ruined >= strings || self.removed.len() >= cap {
                break;
            }
            let (v, i) = self.pos[c as usize];
            let v = v as usize;
            if v == u32::MAX as usize || touched[v] || self.routes[v].is_empty() {
                continue;
            }
            let len = self.routes[v].len();
            let l_cap = (l_max as usize).min(len).max(1);
            let l = self.rng.random_range(1..=l_cap);
            // A string of length l containing position i.
            let lo = (i as usize + 1).saturating_sub(l);
            let hi = (i as usize).min(len - l);
            let start = self.rng.random_range(lo..=hi);
            for c in self.routes[v].drain(start..start + l) {
                self.pos[c as usize] = (u32::MAX, 0);
                self.removed.push(c);
            }
            self.nodes[v].drain(start..start + l);
            self.refresh(v);
            touched[v] = true;
            ruined += 1;
        }
        touched
    }

    /// 2-opt and or-opt within route `v` (nodes fixed), first improvement, until none.
    fn improve_route(&mut self, v: usize) {
        let cost = &self.inst.cost;
        let depot = self.inst.vehicles[v].depot;
        // ext = [start] + movable nodes + [end]; without a depot the first node anchors.
        let mut improved = true;
        let mut guard = 0;
        while improved && guard < 50 && !self.late() {
            improved = false;
            guard += 1;
            let nodes = &self.nodes[v];
            let (ext, off): (Vec<NodeId>, usize) = match depot {
                Some(d) => (std::iter::once(d).chain(nodes.iter().copied()).chain(std::iter::once(d)).collect(), 1),
                None if nodes.len() < 3 => return,
                None => (nodes.iter().copied().chain(std::iter::once(nodes[0])).collect(), 0),
            };
            let k = ext.len();
            // 2-opt: reverse ext[i..=j], 1 ≤ i < j ≤ k-2.
            'two: for i in 1..k.saturating_sub(2) {
                if self.late() {
                    break;
                }
                for j in i + 1..k - 1 {
                    let d = cost.cost(v, ext[i - 1], ext[j]) + cost.cost(v, ext[i], ext[j + 1]) - cost.cost(v, ext[i - 1], ext[i]) - cost.cost(v, ext[j], ext[j + 1]);
                    if d < -1e-12 {
                        let (a, b) = (i - off, j - off);
                        self.routes[v][a..=b].reverse();
                        self.nodes[v][a..=b].reverse();
                        improved = true;
                        break 'two;
                    }
                }
            }
            if improved {
                continue;
            }
            // or-opt: move ext[i..i+s] (s = 1..3) to between ext[j] and ext[j+1].
            'or: for s in 1..=3usize {
                for i in 1..k.saturating_sub(s) {
                    if i + s > k - 1 || self.late() {
                        break;
                    }
                    let (p, f, l, nx) = (ext[i - 1], ext[i], ext[i + s - 1], ext[i + s]);
                    let remove = cost.cost(v, p, f) + cost.cost(v, l, nx) - cost.cost(v, p, nx);
                    for j in 0..k - 1 {
                        if j + 1 >= i && j < i + s {
                            continue;
                        }
                        let (a, b) = (ext[j], ext[j + 1]);
                        let fwd = cost.cost(v, a, f) + cost.cost(v, l, b);
                        let rev = cost.cost(v, a, l) + cost.cost(v, f, b);
                        let add = fwd.min(rev) - cost.cost(v, a, b);
                        if add - remove < -1e-12 {
                            let reversed = rev < fwd;
                            self.move_segment(v, i - off, s, j + 1 - off, reversed);
                            improved = true;
                            break 'or;
                        }
                    }
                }
            }
        }
        self.refresh(v);
    }

    /// Moves `s` clusters starting at `from` so that they start before old index `to`.
    fn move_segment(&mut self, v: usize, from: usize, s: usize, to: usize, reversed: bool) {
        let mut seg_c: Vec<u32> = self.routes[v].drain(from..from + s).collect();
        let mut seg_n: Vec<NodeId> = self.nodes[v].drain(from..from + s).collect();
        if reversed {
            seg_c.reverse();
            seg_n.reverse();
        }
        let at = if to > from { to - s } else { to };
        self.routes[v].splice(at..at, seg_c);
        self.nodes[v].splice(at..at, seg_n);
    }

    /// True when the DP over route `v` is cheap enough to run every iteration
    /// (Σ m_i·m_{i+1} small); otherwise it runs only when a new best is polished.
    fn dp_is_cheap(&self, v: usize) -> bool {
        const CHEAP: usize = 20_000;
        let opts = &self.inst.vehicles[v].options;
        let sizes = self.routes[v].iter().map(|&c| opts[c as usize].len());
        let mut work = 0;
        let mut prev = 1;
        for m in sizes {
            work += prev * m;
            prev = m;
        }
        work + prev <= CHEAP
    }

    /// Exact configuration choice for route `v` by the layered-graph DP.
    fn reoptimise_nodes(&mut self, v: usize) {
        // An improvement only (the nodes are valid as they are): skipped once late.
        if !self.multi_option || self.routes[v].is_empty() || self.late() {
            return;
        }
        let mut out = std::mem::take(&mut self.buf_nodes);
        let c = optimal_nodes(self.inst, v, &self.routes[v], &mut out, &mut self.dp);
        if c < self.travel[v] - 1e-12 {
            self.nodes[v].clear();
            self.nodes[v].extend_from_slice(&out);
            self.travel[v] = c;
        }
        self.buf_nodes = out;
    }

    /// Relocate and swap moves across vehicles, best insertion, until no improvement.
    fn inter_route_search(&mut self) {
        let m = self.routes.len();
        if m < 2 {
            return;
        }
        let n = self.inst.n_clusters();
        let mut improved = true;
        let mut passes = 0;
        while improved && passes < 20 {
            improved = false;
            passes += 1;
            for c in 0..n {
                if self.late() {
                    return;
                }
                let (u, i) = self.pos[c];
                let (u, i) = (u as usize, i as usize);
                // Take c out of route u, then look for a better place in another route.
                let old_nodes = self.nodes[u].clone();
                let old_routes = self.routes[u].clone();
                let old_obj = self.objective();
                self.routes[u].remove(i);
                self.nodes[u].remove(i);
                self.refresh(u);
                let mut best: Option<(f64, usize, usize, NodeId)> = None;
                for v in 0..m {
                    if v == u {
                        continue;
                    }
                    let Some((j, node, dt)) = self.best_insertion(c, v, false) else { continue };
                    let nb = self.busy(v) + dt + self.inst.service[c];
                    let others = self.max_busy_except(v, usize::MAX);
                    let sum = (0..m).map(|k| self.busy(k)).sum::<f64>() + dt + self.inst.service[c];
                    let obj = self.w.objective(sum, nb.max(others));
                    if obj < old_obj - 1e-9 && best.is_none_or(|b| obj < b.0) {
                        best = Some((obj, v, j, node));
                    }
                }
                match best {
                    Some((_, v, j, node)) => {
                        self.insert(c, v, j, node);
                        self.refresh(v);
                        improved = true;
                    }
                    None => {
                        self.routes[u] = old_routes;
                        self.nodes[u] = old_nodes;
                        self.refresh(u);
                    }
                }
            }
            for v in 0..m {
                self.improve_route(v);
                self.reoptimise_nodes(v);
            }
        }
    }

    fn run(&mut self, stop: &Stop, opts: &SolverOptions, started: Instant, shared: &Mutex<f64>) -> (f64, Plan, u64) {
        let n = self.inst.n_clusters();
        self.stop = stop.clone();
        match &opts.initial {
            Some(p) => self.load(p),
            None => {
                self.removed = (0..n as u32).collect();
                self.recreate(false);
            }
        }
        for v in 0..self.routes.len() {
            self.improve_route(v);
            self.reoptimise_nodes(v);
        }
        self.inter_route_search();
        let mut current = self.objective();
        let mut best = (current, self.plan());
        self.report(opts, started, 0, shared, &best.1, best.0);
        if n < 2 {
            return (best.0, best.1, 0);
        }
        let mean_edge = (0..self.routes.len()).map(|v| self.travel[v]).sum::<f64>() / (n + self.routes.len()) as f64;
        let scale = if mean_edge > 0.0 { mean_edge } else { 1.0 };
        let by_iterations = stop.deadline.is_none() && stop.max_iterations.is_some();
        let mut iteration = 0u64;
        // The accepted state, restored after a rejected move (buffers reused).
        let mut saved_routes = self.routes.clone();
        let mut saved_nodes = self.nodes.clone();
        while !stop.reached(iteration) {
            iteration += 1;
            let frac = if by_iterations { iteration as f64 / stop.max_iterations.unwrap_or(1).max(1) as f64 } else { stop.progress(started, iteration) };
            let temp = scale * T_START * (T_END / T_START).powf(frac);
            let touched = self.ruin();
            self.recreate(true);
            for v in 0..self.routes.len() {
                // Routes that received clusters changed too.
                if touched[v] || self.routes[v].len() != saved_routes[v].len() {
                    self.improve_route(v);
                    if self.dp_is_cheap(v) {
                        self.reoptimise_nodes(v);
                    }
                }
            }
            let cand = self.objective();
            // Simulated-annealing acceptance (SISR): accept if below current − T·ln(u).
            let threshold = current - temp * self.rng.random_range(f64::EPSILON..1.0).ln();
            if cand < best.0 - 1e-12 {
                for v in 0..self.routes.len() {
                    self.reoptimise_nodes(v);
                }
                self.inter_route_search();
                current = self.objective();
                best = (current, self.plan());
                saved_routes.clone_from(&self.routes);
                saved_nodes.clone_from(&self.nodes);
                self.report(opts, started, iteration, shared, &best.1, best.0);
            } else if cand < threshold {
                current = cand;
                saved_routes.clone_from(&self.routes);
                saved_nodes.clone_from(&self.nodes);
            } else {
                self.routes.clone_from(&saved_routes);
                self.nodes.clone_from(&saved_nodes);
                for v in 0..self.routes.len() {
                    self.refresh(v);
                }
            }
        }
        (best.0, best.1, iteration)
    }

    /// Sends a progress report when this thread's best is the best of all threads.
    fn report(&self, opts: &SolverOptions, started: Instant, iteration: u64, shared: &Mutex<f64>, plan: &Plan, obj: f64) {
        let Some(tx) = &opts.progress else { return };
        let mut g = shared.lock().unwrap_or_else(|e| e.into_inner());
        if obj >= *g {
            return;
        }
        *g = obj;
        let _ = tx.send(Progress::of_plan(self.inst, plan, self.w, iteration, started));
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::solve::configs::optimal_nodes;
    use crate::solve::eval::evaluate;
    use crate::solve::instance::Vehicle;

    use crate::solve::testing::Points;

    /// Two vehicles with their own depots, 1–3 options per cluster, some clusters
    /// allowed for one vehicle only, service times.
    fn tiny(seed: u64, n: usize) -> Instance<Points> {
        let mut rng = StdRng::seed_from_u64(seed);
        let mut pts = vec![[0.0, 0.0], [1.0, 1.0]];
        let mut opts = Vec::new();
        for _ in 0..n {
            let k = rng.random_range(1..4);
            let o: Vec<NodeId> = (0..k)
                .map(|_| {
                    pts.push([rng.random_range(0.0..1.0), rng.random_range(0.0..1.0)]);
                    (pts.len() - 1) as NodeId
                })
                .collect();
            opts.push(o);
        }
        let mut vehicles = vec![Vehicle { name: "A".into(), depot: Some(0), options: opts.clone() }, Vehicle { name: "B".into(), depot: Some(1), options: opts }];
        vehicles[0].options[0].clear(); // cluster 0: B only
        vehicles[1].options[1].clear(); // cluster 1: A only
        let service = (0..n).map(|i| 0.05 * (i % 3) as f64).collect();
        Instance::new("tiny".into(), (0..n).map(|i| format!("c{i}")).collect(), service, vehicles, Points(pts), 6, |a, b| (a as f64 - b as f64).abs())
    }

    #[test]
    fn polished_routes_keep_each_vehicles_clusters_and_never_add_travel() {
        let mut shortened = 0;
        for seed in 0..20 {
            let inst = tiny(seed, 7);
            // A deliberately poor plan: clusters in index order, each on the first
            // vehicle allowed, its first option.
            let mut plan = Plan { routes: vec![Route::default(), Route::default()] };
            for c in 0..inst.n_clusters() {
                let v = if inst.vehicles[0].options[c].is_empty() { 1 } else { 0 };
                plan.routes[v].clusters.push(c as u32);
                plan.routes[v].nodes.push(inst.vehicles[v].options[c][0]);
            }
            let out = polished_routes(&inst, &plan, &[0]);
            out.check(&inst).expect("a feasible plan");
            assert_eq!(out.routes[1], plan.routes[1], "seed {seed}: a vehicle not asked for is untouched");
            let mut before = plan.routes[0].clusters.clone();
            let mut after = out.routes[0].clusters.clone();
            before.sort_unstable();
            after.sort_unstable();
            assert_eq!(before, after, "seed {seed}: the same clusters");
            let (b, a) = (route_travel(&inst, 0, &plan.routes[0].nodes), route_travel(&inst, 0, &out.routes[0].nodes));
            assert!(a <= b + 1e-12, "seed {seed}: {a} > {b}");
            shortened += usize::from(a < b - 1e-9);
        }
        assert!(shortened > 10, "polishing shortened only {shortened} of 20 poor tours");
    }

    /// Exhaustive optimum: every assignment, every order, DP node choice.
    fn exhaustive(inst: &Instance<Points>, w: Weights) -> f64 {
        let n = inst.n_clusters();
        let mut best = f64::INFINITY;
        let mut dp = DpScratch::default();
        let mut nodes = Vec::new();
        for mask in 0u32..(1 << n) {
            let sets: [Vec<u32>; 2] = [(0..n as u32).filter(|c| mask & (1 << c) == 0).collect(), (0..n as u32).filter(|c| mask & (1 << c) != 0).collect()];
            if (0..2).any(|v| sets[v].iter().any(|&c| !inst.vehicles[v].allows(c as usize))) {
                continue;
            }
            let mut route_best = [f64::INFINITY; 2];
            for v in 0..2 {
                let mut perm = sets[v].clone();
                permutations(&mut perm, 0, &mut |p| {
                    let t = optimal_nodes(inst, v, p, &mut nodes, &mut dp) + p.iter().map(|&c| inst.service[c as usize]).sum::<f64>();
                    route_best[v] = route_best[v].min(t);
                });
            }
            best = best.min(w.objective(route_best[0] + route_best[1], route_best[0].max(route_best[1])));
        }
        best
    }

    fn permutations(p: &mut Vec<u32>, k: usize, f: &mut dyn FnMut(&[u32])) {
        if k == p.len() {
            f(p);
            return;
        }
        for i in k..p.len() {
            p.swap(k, i);
            permutations(p, k + 1, f);
            p.swap(k, i);
        }
    }

    #[test]
    fn tiny_instances_are_solved_to_the_exhaustive_optimum() {
        for seed in 0..6 {
            let inst = tiny(seed, 7);
            for w in [Weights { alpha: 1.0, beta: 1.0 }, Weights { alpha: 0.0, beta: 1.0 }, Weights { alpha: 1.0, beta: 0.0 }] {
                let opt = exhaustive(&inst, w);
                let opts = SolverOptions { seed, threads: 1, ..Default::default() };
                let (plan, _) = solve(&inst, w, &Stop::iterations(3000), &opts);
                plan.check(&inst).unwrap();
                let got = evaluate(&inst, &plan, w).objective;
                assert!(got <= opt + 1e-9 + 1e-6 * opt, "seed {seed} {w:?}: got {got}, optimum {opt}");
            }
        }
    }

    #[test]
    fn deterministic_for_seed_and_threads_on_iteration_limit() {
        let inst = tiny(9, 8);
        let w = Weights { alpha: 1.0, beta: 1.0 };
        let opts = SolverOptions { seed: 4, threads: 2, ..Default::default() };
        let a = solve(&inst, w, &Stop::iterations(300), &opts);
        let b = solve(&inst, w, &Stop::iterations(300), &opts);
        assert_eq!(a.0, b.0);
        assert_eq!(a.1, b.1);
    }

    #[test]
    fn restrictions_are_respected_and_stop_at_start_still_gives_a_plan() {
        let inst = tiny(3, 8);
        let opts = SolverOptions { seed: 1, threads: 1, ..Default::default() };
        let (plan, iters) = solve(&inst, Weights { alpha: 1.0, beta: 1.0 }, &Stop::iterations(0), &opts);
        assert_eq!(iters, 0);
        plan.check(&inst).unwrap();
        assert!(plan.routes[1].clusters.contains(&0) && plan.routes[0].clusters.contains(&1));
    }
}
