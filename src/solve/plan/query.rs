//! A query on a roadmap: endpoint checks, the straight segment, links of the start and
//! the goal (checked as the search reaches them), lazy A* (check the path's roadmap
//! edges, drop an invalid one, search again), growth when no path is left, then
//! simplification.

use super::astar::AStar;
use super::query_graph::{graph_ref, Link, QueryGraph, Ref, Side, END};
use super::simplify::{path_time, reduce_vertices, shortcut};
use super::{EdgeState, PlanResult, PlanStats, PlanStatus, QueryLimits, Roadmap};
use crate::collide::World;
use crate::geom::Joints;
use crate::robot::ik::LIMIT_SLACK;
use rand::SeedableRng;
use std::time::Instant;

/// What one search round on the current roadmap gave.
enum Round {
    Found(Vec<Joints>),
    NoPath,
    Timeout,
}

/// The query's own state, kept across growth rounds.
struct Query<'a> {
    world: &'a World,
    goal: &'a Joints,
    limits: &'a QueryLimits,
    /// The query's configurations: 0 the start, 1 the goal, then the departure chain
    /// from the start and the approach chain to the goal when they are at targets; with
    /// the side and the target whose corridor applies at each.
    ends: Vec<(Joints, Side, Option<usize>)>,
    /// Links leaving a query configuration.
    out_links: Vec<Link>,
    /// Links from a roadmap node into a goal-side configuration, sorted by node.
    in_links: Vec<Link>,
    astar: AStar,
    ids: Vec<u32>,
    /// The heuristic of every graph node, computed once per round (NaN: not yet): the
    /// lazy searches of a round ask the same nodes again.
    heuristic: Vec<f64>,
    /// The links one search checked, (from, to, index in its list, valid): written to
    /// the links after it.
    learnt: Vec<(Ref, Ref, usize, bool)>,
    stats: PlanStats,
}

impl Roadmap {
    /// A collision-free path from `start` to `goal`, growing the roadmap (by
    /// `limits.grow_by` nodes per round, half of them around the start and the goal, up
    /// to `limits.max_nodes`; past that once by [`QueryLimits::local_growth`] nodes
    /// around them, up to [`QueryLimits::hard_cap`]) while it has none. `exempt`: the targets at the start and
    /// at the goal (their approach corridors apply on the segments that leave the
    /// start and reach the goal); `None` for a home or another free configuration.
    /// `world` must be the collision world the roadmap was built with.
    ///
    /// The roadmap keeps its nodes and every edge state it learns; the start, the goal
    /// and their links are never stored.
    pub fn query(&mut self, world: &World, start: &Joints, goal: &Joints, exempt: [Option<usize>; 2], limits: &QueryLimits) -> PlanResult {
        let t0 = Instant::now();
        let mut q = match Query::new(self, world, start, goal, exempt, limits) {
            Ok(q) => q,
            Err(done) => return done.timed(t0),
        };
        let mut grown_past_limit = false;
        loop {
            match q.round(self) {
                Round::Found(path) => return q.finish(self, path).timed(t0),
                Round::Timeout => return PlanResult::failed(PlanStatus::Timeout, q.stats).timed(t0),
                Round::NoPath => {
                    let mut room = limits.max_nodes.saturating_sub(self.nodes.len()).min(limits.grow_by);
                    let past_limit = room == 0 && !grown_past_limit;
                    if past_limit {
                        room = limits.hard_cap().saturating_sub(self.nodes.len()).min(limits.local_growth());
                        grown_past_limit = true;
                    }
                    if room == 0 || limits.stop.reached(q.stats.searches as u64) {
                        let status = if room == 0 { PlanStatus::NoPath } else { PlanStatus::Timeout };
                        return PlanResult::failed(status, q.stats).timed(t0);
                    }
                    let centers = q.centers();
                    let seed = limits.seed.wrapping_add(q.stats.searches as u64);
                    let (added, checks) = if past_limit { self.grow_around(world, room, &centers, seed) } else { self.grow_counted(world, room, &centers, seed) };
                    q.stats.checks += checks;
                    q.stats.nodes_added += added;
                    if added == 0 {
                        return PlanResult::failed(PlanStatus::NoPath, q.stats).timed(t0);
                    }
                }
            }
        }
    }

    /// [`Roadmap::query`] on the roadmap as it is: no growth (a missing path is
    /// [`PlanStatus::NoPath`]). Takes `&self`: queries may run on many threads at once,
    /// sharing what each learns of the edges.
    pub fn query_fixed(&self, world: &World, start: &Joints, goal: &Joints, exempt: [Option<usize>; 2], limits: &QueryLimits) -> PlanResult {
        let t0 = Instant::now();
        let mut q = match Query::new(self, world, start, goal, exempt, limits) {
            Ok(q) => q,
            Err(done) => return done.timed(t0),
        };
        match q.round(self) {
            Round::Found(path) => q.finish(self, path),
            Round::Timeout => PlanResult::failed(PlanStatus::Timeout, q.stats),
            Round::NoPath => PlanResult::failed(PlanStatus::NoPath, q.stats),
        }
        .timed(t0)
    }
}

/// The configuration of reference `r` of a query with configurations `ends`.
fn config_of<'m>(map: &'m Roadmap, ends: &'m [(Joints, Side, Option<usize>)], r: Ref) -> &'m Joints {
    if r & END != 0 {
        &ends[(r & !END) as usize].0
    } else {
        &map.nodes[r as usize]
    }
}

/// Checks the segment of `link` (a query with configurations `ends`), counting the
/// work in `stats`.
fn check_link(world: &World, map: &Roadmap, ends: &[(Joints, Side, Option<usize>)], link: &Link, stats: &mut PlanStats) -> bool {
    let r = world.segment_check(map.robot, config_of(map, ends, link.from), config_of(map, ends, link.to), link.exempt);
    stats.checks += r.checks as u64;
    stats.edges_checked += 1;
    stats.edges_invalid += usize::from(!r.valid);
    r.valid
}

impl PlanResult {
    fn timed(mut self, t0: Instant) -> PlanResult {
        self.stats.seconds = t0.elapsed().as_secs_f64();
        self
    }
}

impl<'a> Query<'a> {
    /// Checks the query; `Err` carries the final answer: a bad query, an invalid
    /// endpoint, or the straight segment when it is clear. Then adds the departure from
    /// the start and the approach to the goal (when they are at targets) and the links
    /// between the query's own configurations.
    fn new(map: &Roadmap, world: &'a World, start: &'a Joints, goal: &'a Joints, exempt: [Option<usize>; 2], limits: &'a QueryLimits) -> Result<Query<'a>, PlanResult> {
        let mut stats = PlanStats::default();
        if map.robot >= world.robot_count() || limits.check().is_err() {
            return Err(PlanResult::failed(PlanStatus::BadQuery, stats));
        }
        let fine = |q: &Joints| q.iter().all(|v| v.is_finite()) && map.space.contains(q, LIMIT_SLACK);
        stats.checks += 1;
        if !fine(start) || !world.config_valid(map.robot, start, exempt[0]) {
            return Err(PlanResult::failed(PlanStatus::InvalidStart, stats));
        }
        stats.checks += 1;
        if !fine(goal) || !world.config_valid(map.robot, goal, exempt[1]) {
            return Err(PlanResult::failed(PlanStatus::InvalidGoal, stats));
        }
        let direct = world.segment_check(map.robot, start, goal, exempt);
        stats.checks += direct.checks as u64;
        stats.edges_checked += 1;
        if direct.valid {
            stats.raw_points = 2;
            stats.raw_time = map.motion.time(start, goal);
            return Err(PlanResult { status: PlanStatus::Exact, via: Vec::new(), time: stats.raw_time, stats });
        }
        stats.edges_invalid += 1;
        let mut q = Query {
            world,
            goal,
            limits,
            ends: vec![(*start, Side::Start, exempt[0]), (*goal, Side::Goal, exempt[1])],
            out_links: Vec::new(),
            in_links: Vec::new(),
            astar: AStar::new(),
            ids: Vec::new(),
            heuristic: Vec::new(),
            learnt: Vec::new(),
            stats,
        };
        // Departure and approach chains, joined to their ends (checked valid already).
        let mut sides: [Vec<Ref>; 2] = [vec![END], vec![END | 1]];
        for (end, side) in [(0usize, Side::Start), (1, Side::Goal)] {
            let Some(t) = exempt[end] else { continue };
            let (chain, checks) = map.departure_counted(world, &q.ends[end].0, t);
            q.stats.checks += checks;
            let mut prev = END | end as Ref;
            for (k, d) in chain.into_iter().enumerate() {
                let i = END | q.ends.len() as Ref;
                let cost = map.motion.time(q.config(map, prev), &d);
                q.ends.push((d, side, None));
                let (from, to) = if side == Side::Start { (prev, i) } else { (i, prev) };
                // Only the link at the weld has the target at an end.
                let exempt = if k == 0 { [Some(t), None] } else { [None, None] };
                q.out_links.push(Link { from, to, cost, state: EdgeState::Valid, exempt });
                sides[end].push(i);
                prev = i;
            }
        }
        // Every start-side configuration (the start, its departure) to every goal-side
        // one (the goal, its approach), unchecked, except the direct start–goal segment
        // (invalid): a retreat along one axis, a move across and an advance along the
        // other, without a detour through the roadmap.
        for &s in &sides[0] {
            for &g in &sides[1] {
                if (s, g) == (END, END | 1) {
                    continue;
                }
                let (a, b) = (&q.ends[(s & !END) as usize], &q.ends[(g & !END) as usize]);
                let cost = map.motion.time(&a.0, &b.0);
                q.out_links.push(Link { from: s, to: g, cost, state: EdgeState::Unknown, exempt: [a.2, b.2] });
            }
        }
        Ok(q)
    }

    /// The configurations the roadmap grows around: the query's own.
    fn centers(&self) -> Vec<Joints> {
        self.ends.iter().map(|e| e.0).collect()
    }

    /// Links every query configuration to its `connect_k` nearest roadmap nodes,
    /// keeping the links (and what is known of them) from earlier rounds.
    fn link(&mut self, map: &Roadmap) {
        for (i, &(q, side, exempt)) in self.ends.iter().enumerate() {
            let me = END | i as Ref;
            for (node, _) in map.nearest(&q, self.limits.connect_k) {
                let cost = map.motion.time(&q, &map.nodes[node as usize]);
                let (list, from, to, ex) = match side {
                    Side::Start => (&mut self.out_links, me, node, [exempt, None]),
                    Side::Goal => (&mut self.in_links, node, me, [None, exempt]),
                };
                if !list.iter().any(|l| l.from == from && l.to == to) {
                    list.push(Link { from, to, cost, state: EdgeState::Unknown, exempt: ex });
                }
            }
        }
        // Sorted by the roadmap node they leave, for the search's lookups.
        self.in_links.sort_by_key(|l| (l.from, l.to));
    }

    /// Lazy A* on the roadmap as it is: the query's links are checked as the search
    /// reaches them, the roadmap edges of a found path after it (the path's first
    /// invalid edge marked, then the search starts again).
    fn round(&mut self, map: &Roadmap) -> Round {
        self.link(map);
        let (motion, goal) = (&map.motion, self.goal);
        let n = map.nodes.len();
        self.heuristic.clear();
        self.heuristic.resize(n + self.ends.len(), f64::NAN);
        loop {
            if self.limits.stop.reached(self.stats.searches as u64) {
                return Round::Timeout;
            }
            self.stats.searches += 1;
            let graph = QueryGraph { map, ends: self.ends.len(), out_links: &self.out_links, in_links: &self.in_links };
            let (s, g) = (graph.id(END), graph.id(END | 1));
            let (ends, cache, learnt, stats, world) = (&self.ends, &mut self.heuristic, &mut self.learnt, &mut self.stats, self.world);
            learnt.clear();
            let h = |v: u32| {
                let slot = &mut cache[v as usize];
                if slot.is_nan() {
                    let q = if (v as usize) < n { &map.nodes[v as usize] } else { &ends[v as usize - n].0 };
                    *slot = motion.time(q, goal);
                }
                *slot
            };
            let evaluate = |u: u32, v: u32| {
                let (from, to) = (graph_ref(map, u), graph_ref(map, v));
                if let Some(&(.., valid)) = learnt.iter().find(|l| (l.0, l.1) == (from, to)) {
                    return valid;
                }
                let list = if from & END != 0 { graph.out_links } else { graph.in_links };
                let Some(k) = list.iter().position(|l| (l.from, l.to) == (from, to)) else { return false };
                let valid = check_link(world, map, ends, &list[k], stats);
                learnt.push((from, to, k, valid));
                valid
            };
            let found = self.astar.search_lazy(&graph, s, g, h, evaluate, &mut self.ids);
            self.stats.expanded += self.astar.expanded();
            for &(from, _, k, valid) in &self.learnt {
                let list = if from & END != 0 { &mut self.out_links } else { &mut self.in_links };
                list[k].state = if valid { EdgeState::Valid } else { EdgeState::Invalid };
            }
            if found.is_none() {
                return Round::NoPath;
            }
            if self.check_path(map) {
                let path = self.ids.iter().map(|&v| *self.config(map, graph_ref(map, v))).collect();
                return Round::Found(path);
            }
        }
    }

    /// The configuration of a reference.
    fn config<'m>(&'m self, map: &'m Roadmap, r: Ref) -> &'m Joints {
        config_of(map, &self.ends, r)
    }

    /// Checks the edges of the A* path in `ids`, the ends first (0, m − 1, 1, m − 2, …,
    /// for `m` edges): the edges near the start and the goal are the likeliest to fail.
    /// Stops at the first invalid edge (marked, so the next search avoids it) and
    /// returns false; true when every edge is valid.
    fn check_path(&mut self, map: &Roadmap) -> bool {
        let m = self.ids.len() - 1;
        for i in 0..m {
            let t = if i % 2 == 0 { i / 2 } else { m - 1 - i / 2 };
            let (u, v) = (graph_ref(map, self.ids[t]), graph_ref(map, self.ids[t + 1]));
            if !self.check_edge(map, u, v) {
                return false;
            }
        }
        true
    }

    /// Checks the edge `u → v` of the path.
    fn check_edge(&mut self, map: &Roadmap, u: Ref, v: Ref) -> bool {
        if u & END == 0 && v & END == 0 {
            let Some(&(_, e)) = map.adjacency[u as usize].iter().find(|&&(n, e)| n == v && map.states.get(e as usize) != EdgeState::Invalid) else { return false };
            if map.states.get(e as usize) == EdgeState::Unknown {
                self.stats.edges_checked += 1;
            }
            let (ok, checks) = map.check_edge(self.world, e as usize);
            self.stats.checks += checks as u64;
            self.stats.edges_invalid += usize::from(!ok);
            return ok;
        }
        // A link on the path was checked when the search reached its far end through it.
        let list = if u & END != 0 { &self.out_links } else { &self.in_links };
        let Some(k) = list.iter().position(|l| l.from == u && l.to == v) else { return false };
        let link = list[k];
        if link.state != EdgeState::Unknown {
            return link.state == EdgeState::Valid;
        }
        let valid = check_link(self.world, map, &self.ends, &link, &mut self.stats);
        let list = if u & END != 0 { &mut self.out_links } else { &mut self.in_links };
        list[k].state = if valid { EdgeState::Valid } else { EdgeState::Invalid };
        valid
    }

    /// Simplifies the found path and builds the answer.
    fn finish(mut self, map: &Roadmap, mut path: Vec<Joints>) -> PlanResult {
        self.stats.raw_points = path.len();
        self.stats.raw_time = path_time(&map.motion, &path);
        let (world, robot) = (self.world, map.robot);
        let exempt = [self.ends[0].2, self.ends[1].2];
        let mut checks = 0u64;
        let mut valid = |a: &Joints, b: &Joints, from_start: bool, to_goal: bool| {
            let ex = [if from_start { exempt[0] } else { None }, if to_goal { exempt[1] } else { None }];
            let r = world.segment_check(robot, a, b, ex);
            checks += r.checks as u64;
            r.valid
        };
        let mut rng = rand::rngs::StdRng::seed_from_u64(self.limits.seed);
        shortcut(&mut path, self.limits.shortcut_tries, &mut rng, &mut valid);
        if self.limits.vertex_reduction {
            reduce_vertices(&mut path, &mut valid);
        }
        self.stats.checks += checks;
        let time = path_time(&map.motion, &path);
        let via = path[1..path.len() - 1].to_vec();
        PlanResult { status: PlanStatus::Exact, via, time, stats: self.stats }
    }
}
