//! The robot–robot part of `takt check` (CONTRACT.md "The shared timeline …"): the
//! promise of `collision_free` between robots, verified with its own dense sampling and
//! nothing of the solver's coordination code.
//!
//! # What is checked
//!
//! 1. **Zone order** (per robot, walking its path): a zone a robot acquires is one of
//!    the `interlocks` and names the robot; it never acquires a zone twice nor releases
//!    one it does not hold; every zone is released by the end of its path (at the latest
//!    on arriving home). Deadlock: a robot that acquires zones while it holds others adds
//!    the edges *held → requested*; over all robots these edges must form no cycle (in a
//!    deadlock each waiting robot holds a zone that the next waiting robot requests, so
//!    the waits close such a cycle; without one no timing can deadlock).
//! 2. **Nominal timeline**: arrival = previous departure + `time_from_prev`, departure =
//!    arrival + process time + `wait`; no zone is held by two robots at once in it (1 ms
//!    slack): the planned waits are the ones the interlocks need.
//! 3. **Interference**: a path is elements, each standing point and each segment. A
//!    robot holds, standing at point `p`, the zones held after the releases at `p`; on the
//!    segment leaving `p`, those plus the ones acquired at `p`. Every pair of elements of
//!    two robots that hold no common zone is checked over its whole motion: both are
//!    sampled so that no robot point moves more than [`SAMPLE_STEP`] (5 mm) between
//!    samples (a point is one sample), and every pair of samples is tested with
//!    [`World::robot_robot_valid`] (the cell's safety margin) unless a bound proves it
//!    clear: samples are taken in blocks of 16; two blocks whose middle configurations
//!    keep the margin plus half of each block's displacement bound
//!    ([`World::displacement_bound`], [`World::robot_robot_clear`]) are clear pair by
//!    pair, and so are two whole elements. The verdict is that of testing every pair. Each interfering robot pair is reported with the path points and the
//!    nominal times of its first few element pairs, and how many more there are.

use crate::cell::Cell;
use crate::check::SAMPLE_STEP;
use crate::collide::World;
use crate::geom::Joints;
use crate::solution::{PathPoint, PointKind, Solution};
use rayon::prelude::*;

/// Element pairs reported per interfering robot pair (the rest are counted).
pub const REPORTED_PER_PAIR: usize = 3;

/// The most samples an element may need; beyond it the element is reported, not checked.
const MAX_SAMPLES: usize = 200_000;

/// Slack of the nominal-timeline zone check (seconds).
const TIME_SLACK: f64 = 1e-3;

/// One robot of the solution as this check sees it.
struct Robot<'a> {
    name: &'a str,
    index: usize,
    path: &'a [PathPoint],
    /// Per element: the zones held (sorted).
    held: Vec<Vec<&'a str>>,
    /// Per element: nominal start and end time.
    times: Vec<(f64, f64)>,
    /// Per element: its ends, its number of steps `n` (samples `i/n`, `i = 0..=n`) and
    /// the most any robot point moves along it.
    spans: Vec<Span>,
}

/// One element's motion: `a → b` (a point: `a = b`, `n = 0`).
#[derive(Clone, Copy)]
struct Span {
    a: Joints,
    b: Joints,
    n: usize,
    d: f64,
}

impl Span {
    fn at(&self, s: f64) -> Joints {
        std::array::from_fn(|j| self.a[j] + (self.b[j] - self.a[j]) * s)
    }

    fn sample(&self, i: usize) -> Joints {
        if self.n == 0 {
            self.a
        } else {
            self.at(i as f64 / self.n as f64)
        }
    }

    /// The samples `lo..=hi`: their middle configuration and how far a point moves
    /// from one end to the other.
    fn block(&self, lo: usize, hi: usize) -> (Joints, f64) {
        if self.n == 0 {
            return (self.a, 0.0);
        }
        (self.at((lo + hi) as f64 / (2 * self.n) as f64), self.d * (hi - lo) as f64 / self.n as f64)
    }
}

fn point_label(path: &[PathPoint], i: usize) -> String {
    match path.get(i).map(|p| &p.kind) {
        Some(PointKind::Home) => format!("path[{i}] (home)"),
        Some(PointKind::Target(id)) => format!("path[{i}] (target {id})"),
        _ => format!("path[{i}]"),
    }
}

fn element_label(path: &[PathPoint], e: usize) -> String {
    if e.is_multiple_of(2) {
        format!("at {}", point_label(path, e / 2))
    } else {
        format!("on {} → {}", point_label(path, e / 2), point_label(path, e / 2 + 1))
    }
}

/// Samples per block of the two-level scan.
const BLOCK: usize = 16;

/// The first pair of samples `(i, k)` of elements `x` of `ra` and `y` of `rb` closer
/// than `m`. Sample pairs are skipped only where a bound proves them clear: a block of
/// samples (all within `d/2` of its middle configuration, per robot point) is clear of
/// another when the two middles keep `m + (d₁ + d₂)/2`; first for the whole elements, then
/// per block pair; the remaining blocks are tested sample by sample.
fn first_hit(world: &World, ra: usize, x: &Span, rb: usize, y: &Span, m: f64) -> Option<(usize, usize)> {
    let (qa, da) = x.block(0, x.n);
    let (qb, db) = y.block(0, y.n);
    if world.robot_robot_clear(ra, &qa, rb, &qb, m + 0.5 * (da + db)) {
        return None;
    }
    let blocks = |n: usize| (0..=n).step_by(BLOCK).map(move |lo| (lo, (lo + BLOCK - 1).min(n)));
    for (a0, a1) in blocks(x.n) {
        let (qa, da) = x.block(a0, a1);
        for (b0, b1) in blocks(y.n) {
            let (qb, db) = y.block(b0, b1);
            if world.robot_robot_clear(ra, &qa, rb, &qb, m + 0.5 * (da + db)) {
                continue;
            }
            for i in a0..=a1 {
                let q1 = x.sample(i);
                for k in b0..=b1 {
                    if !world.robot_robot_valid(ra, &q1, rb, &y.sample(k)) {
                        return Some((i, k));
                    }
                }
            }
        }
    }
    None
}

/// Checks the robot–robot promise of `sol` (see the module docs); one error line per
/// problem. Robots unknown to the cell are skipped (the main check reports them).
pub fn check_robot_pairs(cell: &Cell, sol: &Solution, world: &World) -> Vec<String> {
    let mut errors = Vec::new();
    let mut robots: Vec<Robot<'_>> = Vec::new();
    let mut waits_for: Vec<HoldWait<'_>> = Vec::new();
    for rp in &sol.robots {
        let Some(index) = cell.robot_index(&rp.name) else { continue };
        if rp.path.is_empty() {
            continue;
        }
        let path = rp.path.as_slice();
        // Zone order and held zones per element.
        let mut held: Vec<&str> = Vec::new();
        let mut per_element: Vec<Vec<&str>> = Vec::with_capacity(2 * path.len());
        for (p, point) in path.iter().enumerate() {
            for z in &point.release {
                match held.iter().position(|h| h == z) {
                    Some(k) => {
                        held.remove(k);
                    }
                    None => errors.push(format!("robot {}: {} releases zone {z}, which it does not hold", rp.name, point_label(path, p))),
                }
            }
            let mut standing = held.clone();
            standing.sort_unstable();
            per_element.push(standing);
            if p + 1 == path.len() {
                break;
            }
            for q in &point.acquire {
                for h in &held {
                    waits_for.push(HoldWait { robot: &rp.name, at: point_label(path, p), held: h, requested: q });
                }
            }
            for z in &point.acquire {
                match sol.interlocks.iter().find(|i| &i.zone == z) {
                    None => errors.push(format!("robot {}: {} acquires zone {z}, which is not in interlocks", rp.name, point_label(path, p))),
                    Some(i) if !i.robots.contains(&rp.name) => {
                        errors.push(format!("robot {}: {} acquires zone {z}, whose interlock names only {}", rp.name, point_label(path, p), i.robots.join(", ")))
                    }
                    _ => {}
                }
                if held.contains(&z.as_str()) {
                    errors.push(format!("robot {}: {} acquires zone {z} a second time", rp.name, point_label(path, p)));
                } else {
                    held.push(z);
                }
            }
            let mut moving = held.clone();
            moving.sort_unstable();
            per_element.push(moving);
        }
        if !held.is_empty() {
            errors.push(format!("robot {}: the path ends holding zone(s) {}: every zone acquired must be released by the time the robot is home", rp.name, held.join(", ")));
        }
        // Nominal times.
        let mut times = Vec::with_capacity(per_element.len());
        let mut t = 0.0;
        for (p, point) in path.iter().enumerate() {
            if p > 0 {
                times.push((t, t + point.time_from_prev));
                t += point.time_from_prev;
            }
            let process = match &point.kind {
                PointKind::Target(id) => cell.target_index(id).map_or(0.0, |k| cell.targets[k].process_time),
                _ => 0.0,
            };
            times.push((t, t + process + point.wait));
            t += process + point.wait;
        }
        // Spans.
        let mut spans = Vec::with_capacity(per_element.len());
        for e in 0..per_element.len() {
            let (a, b) = if e % 2 == 0 { (path[e / 2].joints, path[e / 2].joints) } else { (path[e / 2].joints, path[e / 2 + 1].joints) };
            let d = world.displacement_bound(index, &a, &b);
            let n = (d / SAMPLE_STEP).ceil().max(if e % 2 == 0 { 0.0 } else { 1.0 });
            if !(n.is_finite() && n <= MAX_SAMPLES as f64) {
                errors.push(format!("robot {}: {}: too long to check against the other robots", rp.name, element_label(path, e)));
                spans.push(Span { a, b: a, n: 0, d: f64::INFINITY });
                continue;
            }
            spans.push(Span { a, b, n: n as usize, d });
        }
        robots.push(Robot { name: &rp.name, index, path, held: per_element, times, spans });
    }
    // A robot done with its cycle stands at its last point until the cycle ends.
    let cycle = robots.iter().filter_map(|r| r.times.last().map(|t| t.1)).fold(0.0, f64::max);
    for r in &mut robots {
        if let Some(t) = r.times.last_mut() {
            t.1 = cycle;
        }
    }
    if let Some(cycle) = hold_wait_cycle(&waits_for) {
        let steps: Vec<String> = cycle.iter().map(|e| format!("{} holds {} at {} while it requests {}", e.robot, e.held, e.at, e.requested)).collect();
        errors.push(format!("the zones can deadlock: {}", steps.join("; ")));
    }
    check_nominal_zones(&robots, &mut errors);
    let m = world.safety_margin();
    for a in 0..robots.len() {
        for b in a + 1..robots.len() {
            let (ra, rb) = (&robots[a], &robots[b]);
            let pairs: Vec<(usize, usize)> = (0..ra.held.len()).flat_map(|x| (0..rb.held.len()).map(move |y| (x, y))).filter(|&(x, y)| !ra.held[x].iter().any(|z| rb.held[y].contains(z))).collect();
            let hits: Vec<(usize, usize, usize, usize)> =
                pairs.par_iter().filter_map(|&(x, y)| first_hit(world, ra.index, &ra.spans[x], rb.index, &rb.spans[y], m).map(|(i, k)| (x, y, i, k))).collect();
            for &(x, y, i, k) in hits.iter().take(REPORTED_PER_PAIR) {
                let when = |r: &Robot<'_>, e: usize, i: usize| {
                    let (t0, t1) = r.times[e];
                    let n = r.spans[e].n.max(1);
                    let t = if e % 2 == 1 { t0 + (t1 - t0) * i as f64 / n as f64 } else { t0 };
                    if e % 2 == 1 {
                        format!("t ≈ {t:.3} s")
                    } else {
                        format!("{t0:.3}–{t1:.3} s")
                    }
                };
                errors.push(format!(
                    "robots {} and {} interfere (closer than {:.0} mm, no common zone): {} {} (nominal {}) and {} {} (nominal {})",
                    ra.name,
                    rb.name,
                    m * 1000.0,
                    ra.name,
                    element_label(ra.path, x),
                    when(ra, x, i),
                    rb.name,
                    element_label(rb.path, y),
                    when(rb, y, k)
                ));
            }
            if hits.len() > REPORTED_PER_PAIR {
                errors.push(format!("robots {} and {} interfere at {} more pairs of path stretches", ra.name, rb.name, hits.len() - REPORTED_PER_PAIR));
            }
        }
    }
    errors
}

/// One acquisition while holding a zone: an edge *held → requested* of the deadlock
/// graph.
struct HoldWait<'a> {
    robot: &'a str,
    at: String,
    held: &'a str,
    requested: &'a str,
}

/// A cycle of hold → request edges, if any: zones with no incoming edge are peeled off
/// until none is left; what stays has a cycle, walked from any of its zones.
fn hold_wait_cycle<'e, 'a>(edges: &'e [HoldWait<'a>]) -> Option<Vec<&'e HoldWait<'a>>> {
    let mut alive: Vec<&HoldWait<'_>> = edges.iter().collect();
    loop {
        let before = alive.len();
        let heads: std::collections::HashSet<&str> = alive.iter().map(|e| e.requested).collect();
        // An edge out of a zone nothing leads to cannot be on a cycle.
        alive.retain(|e| heads.contains(e.held));
        if alive.len() == before {
            break;
        }
    }
    let first = alive.first()?;
    // Every zone left has an incoming edge from a zone left: walking backwards must
    // repeat a zone. zones[i + 1] → zones[i] is walked[i].
    let mut zones: Vec<&str> = vec![first.requested, first.held];
    let mut walked: Vec<&HoldWait<'_>> = vec![first];
    loop {
        let last = zones[zones.len() - 1];
        if let Some(k) = zones[..zones.len() - 1].iter().position(|z| *z == last) {
            // zones[k] = last: the edges walked from k on close the cycle.
            let mut cycle = walked[k..].to_vec();
            cycle.reverse();
            return Some(cycle);
        }
        let into = alive.iter().find(|e| e.requested == last)?;
        walked.push(into);
        zones.push(into.held);
    }
}

/// No zone held by two robots at once on the nominal timeline.
fn check_nominal_zones(robots: &[Robot<'_>], errors: &mut Vec<String>) {
    // (zone, robot, from, to) hold intervals: maximal runs of elements holding it.
    let mut holds: Vec<(&str, usize, f64, f64)> = Vec::new();
    for (r, robot) in robots.iter().enumerate() {
        for e in 0..robot.held.len() {
            for &z in &robot.held[e] {
                match holds.last_mut() {
                    Some(h) if h.0 == z && h.1 == r && (h.3 - robot.times[e].0).abs() < 1e-12 => h.3 = robot.times[e].1,
                    _ => holds.push((z, r, robot.times[e].0, robot.times[e].1)),
                }
            }
        }
    }
    for (i, a) in holds.iter().enumerate() {
        for b in &holds[i + 1..] {
            if a.0 == b.0 && a.1 != b.1 && a.2 < b.3 - TIME_SLACK && b.2 < a.3 - TIME_SLACK {
                errors.push(format!(
                    "nominal timeline: robots {} ({:.3}–{:.3} s) and {} ({:.3}–{:.3} s) both hold zone {} (the waits do not follow the interlocks)",
                    robots[a.1].name, a.2, a.3, robots[b.1].name, b.2, b.3, a.0
                ));
            }
        }
    }
}
