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
//! the pair's coordination diagram. Cells whose intervals meet (overlap or share an end
//! point) on *both* robots are merged, to a fixpoint, and each merged component becomes
//! one zone spanning the hull of its intervals on each robot: one zone per blob of the
//! diagram, not one per chain of stretches that overlap on either robot (which joins
//! blobs far apart on the other robot and makes both robots wait for the whole hull).
//! Every conflicting pair then lies inside one common zone.
//!
//! **Deadlock rule: a robot never acquires a zone while it holds one.** On each robot
//! the zone intervals that overlap (from all its pairs) are merged into *groups*; all
//! zones of a group are acquired at once (one atomic `acquire` list) at the group's first
//! point and each is released at the end of its own interval. A robot that waits holds
//! nothing, so a robot that holds zones never waits, runs to its releases, and no cycle
//! of waiting robots exists.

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
    let mut comps: Vec<[Interval; 2]> = Vec::new();
    for &(x, y) in conflicts {
        match (need(x, home_a), need(y, home_b)) {
            (Some(ia), Some(ib)) => comps.push([ia, ib]),
            _ => unresolved.push(Unresolved { robots: [ra, rb], elements: [x, y] }),
        }
    }
    // Merge to a fixpoint.
    let mut merged = true;
    while merged {
        merged = false;
        let mut i = 0;
        while i < comps.len() {
            let mut j = i + 1;
            while j < comps.len() {
                if meet(comps[i][0], comps[j][0]) && meet(comps[i][1], comps[j][1]) {
                    let c = comps.swap_remove(j);
                    comps[i] = [hull(comps[i][0], c[0]), hull(comps[i][1], c[1])];
                    merged = true;
                } else {
                    j += 1;
                }
            }
            i += 1;
        }
    }
    comps.sort_unstable();
    comps.into_iter().map(|stretch| Zone { robots: [ra, rb], stretch }).collect()
}

/// Where each robot acquires and releases each zone: per robot, per path point, the
/// zone indices to acquire before leaving it and to release on arriving at it (the
/// group rule of the module docs). `points[r]` is robot `r`'s number of path points.
pub fn schedule(zones: &[Zone], points: &[usize]) -> Vec<Vec<(Vec<usize>, Vec<usize>)>> {
    let mut out: Vec<Vec<(Vec<usize>, Vec<usize>)>> = points.iter().map(|&n| vec![(Vec::new(), Vec::new()); n]).collect();
    for (r, plan) in out.iter_mut().enumerate() {
        // (interval, zone) on robot r, by start.
        let mut mine: Vec<(Interval, usize)> = zones.iter().enumerate().flat_map(|(z, zone)| (0..2).filter(move |&k| zone.robots[k] == r).map(move |k| (zone.stretch[k], z))).collect();
        mine.sort_unstable();
        let mut k = 0;
        while k < mine.len() {
            let start = mine[k].0 .0;
            let mut end = mine[k].0 .1;
            let mut g = k + 1;
            while g < mine.len() && mine[g].0 .0 < end {
                end = end.max(mine[g].0 .1);
                g += 1;
            }
            for &((_, e), z) in &mine[k..g] {
                if start < plan.len() && e < plan.len() {
                    plan[start].0.push(z);
                    plan[e].1.push(z);
                }
            }
            k = g;
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn home_conflicts_are_unresolved_and_overlaps_merge() {
        let home = [true, false, false, false, false, true]; // 6 points, 11 elements
        let mut un = Vec::new();
        // Segment 2 (element 3) with segment 1 of b; point 2 (element 4) with point 3 of
        // b (element 6); home point 0 of a with anything.
        let zones = pair_zones(0, 1, &[(3, 1), (4, 6), (0, 5)], &home, &home, &mut un);
        assert_eq!(un, vec![Unresolved { robots: [0, 1], elements: [0, 5] }]);
        // (1,2)×(0,1) and (1,3)×(2,4) overlap on a but not on b: two blobs, two zones.
        assert_eq!(zones, vec![Zone { robots: [0, 1], stretch: [(1, 2), (0, 1)] }, Zone { robots: [0, 1], stretch: [(1, 3), (2, 4)] }]);
        // Cells meeting on both robots (here diagonal neighbours sharing corners) merge.
        let zones = pair_zones(0, 1, &[(3, 3), (5, 5), (7, 7)], &home, &home, &mut un);
        assert_eq!(zones, vec![Zone { robots: [0, 1], stretch: [(1, 4), (1, 4)] }]);
        // Disjoint stretches stay apart.
        let zones = pair_zones(0, 1, &[(1, 9), (9, 1)], &home, &home, &mut un);
        assert_eq!(zones.len(), 2);
    }

    #[test]
    fn overlapping_zones_of_a_robot_are_acquired_at_once() {
        let zones = vec![Zone { robots: [0, 1], stretch: [(1, 3), (2, 4)] }, Zone { robots: [0, 2], stretch: [(2, 5), (1, 2)] }, Zone { robots: [0, 2], stretch: [(5, 6), (3, 4)] }];
        let s = schedule(&zones, &[8, 6, 6]);
        assert_eq!(s[0][1].0, vec![0, 1], "one group on robot 0: acquired together at its first point");
        assert_eq!(s[0][3].1, vec![0]);
        assert_eq!(s[0][5].1, vec![1]);
        assert_eq!(s[0][5].0, vec![2], "touching at a point: released, then acquired");
        assert_eq!(s[2][1].0, vec![1]);
        assert_eq!(s[2][3].0, vec![2]);
    }
}
