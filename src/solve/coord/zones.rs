//! Mutual-exclusion zones from the conflicts of robot pairs, and where each robot
//! acquires and releases them.
//!
//! A zone held by robot `r` over the point interval `[s, e]` means: `r` acquires it
//! before leaving point `s` and releases it on arriving at point `e`; it holds it on
//! segments `s+1 … e` and while standing at points `s+1 … e−1` (not at `s` or `e`). An
//! element (see `conflicts.rs`) needs: segment `i` → `[i−1, i]`; standing point `p` →
//! `[p−1, p+1]`, impossible at a home point (a robot at home holds no zone): such a
//! conflict is *unresolved*.
//!
//! Per robot pair, every conflict gives a pair of intervals (one per robot): a cell of
//! the pair's coordination diagram. Cells that meet (overlap or share an end point) on
//! *both* robots form components (cell to cell, never through a component's hull, so
//! blobs far apart are not joined by the box around them); each component becomes one
//! zone spanning the hull of its intervals on each robot, unless the hull is mostly
//! empty (less than [`MIN_FILL`] of its area covered by the component's cells, as with
//! a diagonal band of cells): then the component is cut in two along the robot and at
//! the point that leave the least hull area, recursively. Every cell lies in the hull of
//! its part, so every conflicting pair lies inside one common zone.
//!
//! **Deadlock rule: the hold → request graph is acyclic.** A robot may acquire zones
//! while it holds others; each such acquisition adds the edges *held zone → requested
//! zone*. If the graph over all robots' acquisitions has no cycle, no timing can
//! deadlock: in a deadlock every waiting robot waits for a zone held by another waiting
//! robot, which holds it while requesting one held by the next, … — following the
//! waits closes a cycle of such edges. Each robot acquires a zone at the start of its
//! stretch; while the graph has a cycle, one edge of it (the one that costs the least
//! early holding) is removed by acquiring its requested zone together with the held one
//! (one atomic `acquire` list at the held zone's point). In the worst case every group
//! of overlapping stretches of a robot is acquired at once, which has no edge at all.

/// Least share of a zone's hull (per robot pair, in path points × path points) its
/// conflict cells must cover; a sparser component is cut in two.
pub const MIN_FILL: f64 = 0.5;

/// A point interval `[s, e]` of one robot's path (`s < e`).
pub type Interval = (usize, usize);

/// One mutual-exclusion zone between two robots.
#[derive(Clone, Debug, PartialEq)]
pub struct Zone {
    /// The two robots (world indices, the lower first).
    pub robots: [usize; 2],
    /// The stretch each robot needs protected (before grouping).
    pub stretch: [Interval; 2],
}

/// A conflict no zone can resolve: an element at a home point.
#[derive(Clone, Debug, PartialEq)]
pub struct Unresolved {
    /// The two robots.
    pub robots: [usize; 2],
    /// The conflicting element of each (see `conflicts.rs`).
    pub elements: [usize; 2],
}

/// The interval an element needs on a path of `n + 1` points, `None` at a home point.
fn need(e: usize, is_home: &[bool]) -> Option<Interval> {
    if e % 2 == 1 {
        return Some((e / 2, e / 2 + 1));
    }
    let p = e / 2;
    (p > 0 && p + 1 < is_home.len() && !is_home[p]).then(|| (p - 1, p + 1))
}

/// Overlapping or sharing an end point.
fn meet(a: Interval, b: Interval) -> bool {
    a.0.max(b.0) <= a.1.min(b.1)
}

fn hull(a: Interval, b: Interval) -> Interval {
    (a.0.min(b.0), a.1.max(b.1))
}

/// The zones of one robot pair `(ra, rb)` from its conflicts; unresolved conflicts are
/// appended to `unresolved`.
pub fn pair_zones(ra: usize, rb: usize, conflicts: &[(usize, usize)], home_a: &[bool], home_b: &[bool], unresolved: &mut Vec<Unresolved>) -> Vec<Zone> {
    let mut cells: Vec<[Interval; 2]> = Vec::new();
    for &(x, y) in conflicts {
        match (need(x, home_a), need(y, home_b)) {
            (Some(ia), Some(ib)) => cells.push([ia, ib]),
            _ => unresolved.push(Unresolved { robots: [ra, rb], elements: [x, y] }),
        }
    }
    cells.sort_unstable();
    cells.dedup();
    let mut zones: Vec<[Interval; 2]> = Vec::new();
    for comp in components(&cells) {
        split_sparse(comp, &mut zones);
    }
    zones.sort_unstable();
    zones.dedup();
    zones.into_iter().map(|stretch| Zone { robots: [ra, rb], stretch }).collect()
}

/// The cells grouped into components of cells that meet on both robots (union–find;
/// `cells` sorted by their interval on the first robot).
fn components(cells: &[[Interval; 2]]) -> Vec<Vec<[Interval; 2]>> {
    let mut parent: Vec<usize> = (0..cells.len()).collect();
    fn root(parent: &mut [usize], mut i: usize) -> usize {
        while parent[i] != i {
            parent[i] = parent[parent[i]];
            i = parent[i];
        }
        i
    }
    for i in 0..cells.len() {
        for j in i + 1..cells.len() {
            // Sorted by start on the first robot: later cells start later still.
            if cells[j][0].0 > cells[i][0].1 {
                break;
            }
            if meet(cells[i][0], cells[j][0]) && meet(cells[i][1], cells[j][1]) {
                let (a, b) = (root(&mut parent, i), root(&mut parent, j));
                parent[a.max(b)] = a.min(b);
            }
        }
    }
    let mut out: Vec<Vec<[Interval; 2]>> = Vec::new();
    let mut slot: Vec<Option<usize>> = vec![None; cells.len()];
    for (i, &cell) in cells.iter().enumerate() {
        let r = root(&mut parent, i);
        let k = *slot[r].get_or_insert_with(|| {
            out.push(Vec::new());
            out.len() - 1
        });
        out[k].push(cell);
    }
    out
}

/// The hull of some cells on both robots.
fn hull_of(cells: &[[Interval; 2]]) -> [Interval; 2] {
    cells.iter().skip(1).fold(cells[0], |h, c| [hull(h[0], c[0]), hull(h[1], c[1])])
}

fn area(h: &[Interval; 2]) -> usize {
    (h[0].1 - h[0].0) * (h[1].1 - h[1].0)
}

/// Unit squares of the hull `h` covered by at least one cell.
fn covered(cells: &[[Interval; 2]], h: &[Interval; 2]) -> usize {
    let (w, d) = (h[0].1 - h[0].0, h[1].1 - h[1].0);
    let mut grid = vec![false; w * d];
    for c in cells {
        for x in c[0].0..c[0].1 {
            for y in c[1].0..c[1].1 {
                grid[(x - h[0].0) * d + (y - h[1].0)] = true;
            }
        }
    }
    grid.iter().filter(|&&g| g).count()
}

/// Appends the zones of one component: its hull, or (when the hull is sparser than
/// [`MIN_FILL`]) the zones of its two halves. A cell goes to the side of the cut its
/// start is on; the cut tried on each robot at every start point, the one with the
/// least sum of hull areas kept.
fn split_sparse(mut cells: Vec<[Interval; 2]>, out: &mut Vec<[Interval; 2]>) {
    let h = hull_of(&cells);
    if cells.len() == 1 || covered(&cells, &h) as f64 >= MIN_FILL * area(&h) as f64 {
        out.push(h);
        return;
    }
    let mut best: Option<(usize, usize, usize)> = None; // (area, robot, cut)
    for k in 0..2 {
        let mut cuts: Vec<usize> = cells.iter().map(|c| c[k].0).collect();
        cuts.sort_unstable();
        cuts.dedup();
        for &cut in cuts.iter().skip(1) {
            let (lo, hi): (Vec<[Interval; 2]>, Vec<[Interval; 2]>) = cells.iter().partition(|c| c[k].0 < cut);
            let a = area(&hull_of(&lo)) + area(&hull_of(&hi));
            if best.is_none_or(|b| a < b.0) {
                best = Some((a, k, cut));
            }
        }
    }
    let Some((_, k, cut)) = best.filter(|b| b.0 < area(&h)) else {
        out.push(h);
        return;
    };
    let (lo, hi): (Vec<[Interval; 2]>, Vec<[Interval; 2]>) = cells.drain(..).partition(|c| c[k].0 < cut);
    split_sparse(lo, out);
    split_sparse(hi, out);
}

/// Per robot, per path point: the zone indices to acquire before leaving it and to
/// release on arriving at it.
pub type Schedule = Vec<Vec<(Vec<usize>, Vec<usize>)>>;

/// How the zones whose stretches overlap on a robot are acquired.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum AcquireRule {
    /// Each at the start of its own stretch, merged only where the hold → request graph
    /// would have a cycle (the module docs).
    Ordered,
    /// Every group of overlapping stretches at once at its first point: a robot never
    /// acquires while it holds (no edge at all). Coarser: the zones are reserved
    /// earlier, which sometimes gives a shorter nominal cycle.
    Grouped,
}

/// One zone on one robot: acquired before leaving point `acquire`, released on
/// arriving at point `release`; `start` is where its stretch begins (`acquire ≤ start`:
/// acquiring earlier is always safe, it only holds longer).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Hold {
    /// The zone.
    pub zone: usize,
    /// Where it is acquired.
    pub acquire: usize,
    /// Where its stretch starts.
    pub start: usize,
    /// Where it is released.
    pub release: usize,
}

/// Every robot's holds: where each zone is acquired and released.
#[derive(Clone, Debug, PartialEq)]
pub struct Holds {
    /// Per robot.
    pub robots: Vec<Vec<Hold>>,
    zones: usize,
}

impl Holds {
    /// Each zone acquired at the start of its stretch (the graph may have cycles; see
    /// [`Holds::make_acyclic`]). `points[r]` is robot `r`'s number of path points.
    pub fn at_starts(zones: &[Zone], points: &[usize]) -> Holds {
        let mut robots: Vec<Vec<Hold>> = vec![Vec::new(); points.len()];
        for (z, zone) in zones.iter().enumerate() {
            for k in 0..2 {
                let (r, (s, e)) = (zone.robots[k], zone.stretch[k]);
                if r < points.len() && s < e && e < points[r] {
                    robots[r].push(Hold { zone: z, acquire: s, start: s, release: e });
                }
            }
        }
        Holds { robots, zones: zones.len() }
    }

    /// The holds under `rule`, acyclic.
    pub fn new(zones: &[Zone], points: &[usize], rule: AcquireRule) -> Holds {
        let mut h = Holds::at_starts(zones, points);
        match rule {
            AcquireRule::Ordered => h.make_acyclic(),
            AcquireRule::Grouped => h.group_overlaps(),
        }
        h
    }

    /// While the hold → request graph has a cycle, the edge on it whose merge holds its
    /// zone the fewest points early is removed: its requested zone is acquired together
    /// with the held one.
    pub fn make_acyclic(&mut self) {
        while let Some((r, h, q)) = cheapest_edge_on_a_cycle(&self.robots, self.zones) {
            let at = self.robots[r].iter().find(|x| x.zone == h).map_or(0, |x| x.acquire);
            if let Some(x) = self.robots[r].iter_mut().find(|x| x.zone == q) {
                x.acquire = at;
            }
        }
    }

    /// Every group of overlapping holds of a robot acquired at the group's first point.
    pub fn group_overlaps(&mut self) {
        for mine in &mut self.robots {
            mine.sort_by_key(|h| (h.acquire, h.release, h.zone));
            let mut k = 0;
            while k < mine.len() {
                let (start, mut end) = (mine[k].acquire, mine[k].release);
                let mut g = k + 1;
                while g < mine.len() && mine[g].acquire < end {
                    end = end.max(mine[g].release);
                    g += 1;
                }
                for h in &mut mine[k..g] {
                    h.acquire = start;
                }
                k = g;
            }
        }
    }

    /// True when the hold → request graph has no cycle.
    pub fn is_acyclic(&self) -> bool {
        cheapest_edge_on_a_cycle(&self.robots, self.zones).is_none()
    }

    /// The acquire and release lists per robot and point (`points[r]` points each).
    pub fn schedule(&self, points: &[usize]) -> Schedule {
        let mut out: Schedule = points.iter().map(|&n| vec![(Vec::new(), Vec::new()); n]).collect();
        for (r, mine) in self.robots.iter().enumerate() {
            for h in mine {
                out[r][h.acquire].0.push(h.zone);
                out[r][h.release].1.push(h.zone);
            }
            for p in &mut out[r] {
                p.0.sort_unstable();
                p.1.sort_unstable();
            }
        }
        out
    }
}

/// The hold → request edges of `holds` (robot, held zone, requested zone, how many
/// points early the requested zone would be held if merged), from every acquisition
/// that happens while zones are held.
fn edges(holds: &[Vec<Hold>]) -> Vec<(usize, usize, usize, usize)> {
    let mut out = Vec::new();
    for (r, mine) in holds.iter().enumerate() {
        for q in mine {
            let p = q.acquire;
            for h in mine {
                // h is held at point p: acquired before leaving a < p, released on
                // arriving at e > p.
                if h.acquire < p && p < h.release {
                    out.push((r, h.zone, q.zone, p - h.acquire));
                }
            }
        }
    }
    out
}

/// An edge on a cycle of the hold → request graph, the one whose merge holds its zone
/// the fewest points early (`None` when the graph is acyclic).
fn cheapest_edge_on_a_cycle(holds: &[Vec<Hold>], zones: usize) -> Option<(usize, usize, usize)> {
    let all = edges(holds);
    let mut next: Vec<Vec<usize>> = vec![Vec::new(); zones];
    for (k, &(_, h, _, _)) in all.iter().enumerate() {
        next[h].push(k);
    }
    let cycle = find_cycle(zones, |z| next[z].iter().map(|&k| (all[k].2, k)).collect())?;
    cycle.into_iter().map(|k| all[k]).min_by_key(|e| (e.3, e.0, e.1, e.2)).map(|(r, h, q, _)| (r, h, q))
}

/// The edges (labels) of one cycle of a directed graph on `n` nodes whose out-edges of
/// node `v` are `out(v)` as (head, label); `None` when acyclic. Iterative DFS.
pub fn find_cycle<L: Copy>(n: usize, out: impl Fn(usize) -> Vec<(usize, L)>) -> Option<Vec<L>> {
    // 0 new, 1 on the stack, 2 done.
    let mut state = vec![0u8; n];
    for start in 0..n {
        if state[start] != 0 {
            continue;
        }
        // Stack of (node, its out-edges, next edge index, label of the edge into it).
        type Frame<L> = (usize, Vec<(usize, L)>, usize, Option<L>);
        let mut stack: Vec<Frame<L>> = vec![(start, out(start), 0, None)];
        state[start] = 1;
        while let Some(top) = stack.last_mut() {
            if top.2 == top.1.len() {
                state[top.0] = 2;
                stack.pop();
                continue;
            }
            let (w, label) = top.1[top.2];
            top.2 += 1;
            match state[w] {
                0 => {
                    state[w] = 1;
                    let ow = out(w);
                    stack.push((w, ow, 0, Some(label)));
                }
                1 => {
                    // The cycle: from w's place on the stack to the top, then this edge.
                    let from = stack.iter().position(|f| f.0 == w).unwrap_or(0);
                    let mut cycle: Vec<L> = stack[from + 1..].iter().filter_map(|f| f.3).collect();
                    cycle.push(label);
                    return Some(cycle);
                }
                _ => {}
            }
        }
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn home_conflicts_are_unresolved_and_blobs_become_zones() {
        let home = [true, false, false, false, false, true]; // 6 points, 11 elements
        let mut un = Vec::new();
        // Segment 2 (element 3) with segment 1 of b; point 2 (element 4) with point 3 of
        // b (element 6); home point 0 of a with anything.
        let zones = pair_zones(0, 1, &[(3, 1), (4, 6), (0, 5)], &home, &home, &mut un);
        assert_eq!(un, vec![Unresolved { robots: [0, 1], elements: [0, 5] }]);
        // (1,2)×(0,1) and (1,3)×(2,4) overlap on a but not on b: two blobs, two zones.
        assert_eq!(zones, vec![Zone { robots: [0, 1], stretch: [(1, 2), (0, 1)] }, Zone { robots: [0, 1], stretch: [(1, 3), (2, 4)] }]);
        // A dense block of cells is one zone.
        let zones = pair_zones(0, 1, &[(1, 1), (1, 3), (3, 1), (3, 3)], &home, &home, &mut un);
        assert_eq!(zones, vec![Zone { robots: [0, 1], stretch: [(0, 2), (0, 2)] }]);
        // A diagonal band (segment i of a with segment i of b) is one component, but its
        // hull is two-thirds empty: cut until each part is at least half covered, so
        // that b can follow a a segment behind instead of waiting for the whole stretch.
        let zones = pair_zones(0, 1, &[(3, 3), (5, 5), (7, 7)], &home, &home, &mut un);
        let stretches: Vec<[Interval; 2]> = zones.iter().map(|z| z.stretch).collect();
        assert_eq!(stretches, vec![[(1, 2), (1, 2)], [(2, 4), (2, 4)]]);
        // Disjoint stretches stay apart.
        let zones = pair_zones(0, 1, &[(1, 9), (9, 1)], &home, &home, &mut un);
        assert_eq!(zones.len(), 2);
    }

    #[test]
    fn every_conflict_lies_in_a_zone_of_its_pair() {
        use rand::{RngExt, SeedableRng};
        let mut rng = rand::rngs::StdRng::seed_from_u64(11);
        let home = |n: usize| (0..n).map(|p| p == 0 || p + 1 == n).collect::<Vec<bool>>();
        for round in 0..200 {
            let (na, nb) = (rng.random_range(3..20), rng.random_range(3..20));
            let (ha, hb) = (home(na), home(nb));
            let conflicts: Vec<(usize, usize)> = (0..rng.random_range(1..60)).map(|_| (rng.random_range(1..2 * na - 2), rng.random_range(1..2 * nb - 2))).collect();
            let mut un = Vec::new();
            let zones = pair_zones(0, 1, &conflicts, &ha, &hb, &mut un);
            assert!(un.is_empty(), "round {round}: no element at home");
            let inside = |i: Interval, z: Interval| z.0 <= i.0 && i.1 <= z.1;
            for &(x, y) in &conflicts {
                let (ia, ib) = (need(x, &ha).unwrap(), need(y, &hb).unwrap());
                assert!(zones.iter().any(|z| inside(ia, z.stretch[0]) && inside(ib, z.stretch[1])), "round {round}: conflict ({x}, {y}) outside every zone");
            }
        }
    }

    #[test]
    fn overlapping_zones_are_acquired_one_by_one_unless_that_closes_a_cycle() {
        // Robot 0 holds zone 0 (with robot 1) when it needs zone 1 (with robot 2): no
        // other robot holds one while waiting for the other, so it acquires each at its
        // own point.
        let zones = vec![Zone { robots: [0, 1], stretch: [(1, 3), (2, 4)] }, Zone { robots: [0, 2], stretch: [(2, 5), (1, 2)] }, Zone { robots: [0, 2], stretch: [(5, 6), (3, 4)] }];
        let s = Holds::new(&zones, &[8, 6, 6], AcquireRule::Ordered).schedule(&[8, 6, 6]);
        assert_eq!(s[0][1].0, vec![0]);
        assert_eq!(s[0][2].0, vec![1]);
        assert_eq!(s[0][3].1, vec![0]);
        assert_eq!(s[0][5].1, vec![1]);
        assert_eq!(s[0][5].0, vec![2], "touching at a point: released, then acquired");
        assert_eq!(s[2][1].0, vec![1]);
        assert_eq!(s[2][3].0, vec![2]);
        // Two robots needing two zones in opposite orders with overlap: robot 0 would
        // hold 0 while waiting for 1, robot 1 hold 1 while waiting for 0. The cheaper
        // edge (robot 0: one point early) is merged: robot 0 takes both at once.
        let zones = vec![Zone { robots: [0, 1], stretch: [(1, 4), (3, 6)] }, Zone { robots: [0, 1], stretch: [(2, 5), (1, 4)] }];
        let s = Holds::new(&zones, &[7, 7], AcquireRule::Ordered).schedule(&[7, 7]);
        assert_eq!(s[0][1].0, vec![0, 1]);
        assert!(s[0][2].0.is_empty());
        assert_eq!(s[1][1].0, vec![1]);
        assert_eq!(s[1][3].0, vec![0], "robot 1 still acquires zone 0 while holding 1: no cycle is left");
    }

    #[test]
    fn a_cycle_is_found_with_its_edges() {
        // 0 → 1 → 2 → 0 plus a tail 3 → 0.
        let g: Vec<Vec<(usize, char)>> = vec![vec![(1, 'a')], vec![(2, 'b')], vec![(0, 'c')], vec![(0, 'd')]];
        let mut c = find_cycle(4, |v| g[v].clone()).expect("a cycle");
        c.sort_unstable();
        assert_eq!(c, vec!['a', 'b', 'c']);
        let dag: Vec<Vec<(usize, char)>> = vec![vec![(1, 'a'), (2, 'b')], vec![(2, 'c')], vec![]];
        assert!(find_cycle(3, |v| dag[v].clone()).is_none());
    }
}
