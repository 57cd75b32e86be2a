//! Conflict analysis of two robots' paths: which stretches can come within the margin
//! at some relative timing.
//!
//! A path of `n + 1` points has `2n + 1` *elements*: element `2p` is the robot standing
//! at point `p`, element `2i − 1` the robot on segment `i` (point `i − 1` → point `i`).
//! A conflict is a pair of elements, one per robot, that
//! [`World::segments_conflict`] cannot prove clear. Segment pairs are tested first (in
//! parallel); a standing point is tested only against the elements whose segments
//! conflict with a segment through that point (a point is part of both its segments, so
//! anything else is already proven clear).

use crate::collide::World;
use crate::fast_hash::FastMap;
use crate::geom::Joints;
use rayon::prelude::*;
use std::sync::Mutex;

/// The exact key of one swept query: the two robots and the bits of the four joint
/// vectors, each robot's segment with its ends in a fixed order (the query does not
/// depend on the direction of travel), robot pairs in a fixed order.
type QueryKey = (usize, usize, [u64; 12], [u64; 12]);

/// Answers of swept queries already decided, keyed by the exact joint vectors (no
/// hashing of the answer's inputs: a hit is the same query). The interference-aware
/// search evaluates many plans that share most of their segments; with a memo only
/// the new pairs are queried.
#[derive(Debug, Default)]
pub struct ConflictMemo {
    answers: Mutex<FastMap<QueryKey, bool>>,
}

impl ConflictMemo {
    /// An empty memo.
    pub fn new() -> ConflictMemo {
        ConflictMemo::default()
    }

    /// Number of queries remembered.
    pub fn len(&self) -> usize {
        self.answers.lock().map_or(0, |m| m.len())
    }

    /// True when nothing is remembered.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    fn get(&self, k: &QueryKey) -> Option<bool> {
        self.answers.lock().ok()?.get(k).copied()
    }

    fn insert(&self, k: QueryKey, v: bool) {
        if let Ok(mut m) = self.answers.lock() {
            m.insert(k, v);
        }
    }
}

fn segment_bits(a: &Joints, b: &Joints) -> [u64; 12] {
    let (x, y) = if a.iter().map(|v| v.to_bits()).lt(b.iter().map(|v| v.to_bits())) { (a, b) } else { (b, a) };
    std::array::from_fn(|k| if k < 6 { x[k].to_bits() } else { y[k - 6].to_bits() })
}

fn query_key(ra: usize, a: (&Joints, &Joints), rb: usize, b: (&Joints, &Joints)) -> QueryKey {
    let (ka, kb) = (segment_bits(a.0, a.1), segment_bits(b.0, b.1));
    if ra <= rb {
        (ra, rb, ka, kb)
    } else {
        (rb, ra, kb, ka)
    }
}

/// One robot's path as the analysis sees it.
#[derive(Clone, Copy, Debug)]
pub struct PathView<'a> {
    /// The robot's index in the world.
    pub robot: usize,
    /// The joint vectors of the path points.
    pub points: &'a [Joints],
}

impl PathView<'_> {
    /// Number of elements (`2n + 1` for `n + 1` points; 0 for an empty path).
    pub fn elements(&self) -> usize {
        (2 * self.points.len()).saturating_sub(1)
    }

    /// The joint segment of element `e` (a point is the segment `q → q`).
    pub fn span(&self, e: usize) -> (&Joints, &Joints) {
        if e.is_multiple_of(2) {
            (&self.points[e / 2], &self.points[e / 2])
        } else {
            (&self.points[e / 2], &self.points[e / 2 + 1])
        }
    }

    /// The segments (element indices) an element lies on: itself for a segment, the
    /// one or two segments through a point (none for a one-point path).
    fn covering(&self, e: usize) -> impl Iterator<Item = usize> + '_ {
        let n = self.elements();
        let (lo, hi) = if e % 2 == 1 { (e, e) } else { (e.saturating_sub(1), (e + 1).min(n.saturating_sub(1))) };
        (lo..=hi).filter(move |&x| x % 2 == 1 && x < n)
    }
}

/// Can robot `a.0` somewhere on its joint segment `a.1` and robot `b.0` on `b.1` come
/// within `margin` at some relative timing ([`World::segments_conflict`]), answered from
/// `memo` when it holds the query (and remembered there).
pub fn spans_conflict(world: &World, a: (usize, (&Joints, &Joints)), b: (usize, (&Joints, &Joints)), margin: f64, memo: Option<&ConflictMemo>) -> bool {
    let ((ra, (a0, a1)), (rb, (b0, b1))) = (a, b);
    let Some(memo) = memo else { return world.segments_conflict(ra, a0, a1, rb, b0, b1, margin).is_some() };
    let k = query_key(ra, (a0, a1), rb, (b0, b1));
    if let Some(v) = memo.get(&k) {
        return v;
    }
    let v = world.segments_conflict(ra, a0, a1, rb, b0, b1, margin).is_some();
    memo.insert(k, v);
    v
}

/// Every conflicting pair `(element of a, element of b)` of two robots' paths, sorted,
/// at `margin` (metres).
pub fn conflicts(world: &World, a: PathView<'_>, b: PathView<'_>, margin: f64) -> Vec<(usize, usize)> {
    conflicts_memo(world, a, b, margin, None)
}

/// [`conflicts`], answering the queries `memo` already holds from it and adding the
/// new ones (one memo per world and margin).
pub fn conflicts_memo(world: &World, a: PathView<'_>, b: PathView<'_>, margin: f64, memo: Option<&ConflictMemo>) -> Vec<(usize, usize)> {
    let (na, nb) = (a.elements(), b.elements());
    let test = |x: usize, y: usize| spans_conflict(world, (a.robot, a.span(x)), (b.robot, b.span(y)), margin, memo);
    // Segment × segment.
    let seg_pairs: Vec<(usize, usize)> = (0..na).filter(|x| x % 2 == 1).flat_map(|x| (0..nb).filter(|y| y % 2 == 1).map(move |y| (x, y))).collect();
    let seg_hits: Vec<(usize, usize)> = seg_pairs.into_par_iter().filter(|&(x, y)| test(x, y)).collect();
    let mut seg_conflict = vec![false; na * nb];
    for &(x, y) in &seg_hits {
        seg_conflict[x * nb + y] = true;
    }
    // Pairs with a standing point: tested when a segment pair around them conflicts (or
    // when a robot has no segment at all).
    let candidate = |x: usize, y: usize| {
        let (mut cx, mut any) = (a.covering(x).peekable(), false);
        if cx.peek().is_none() || b.covering(y).next().is_none() {
            return true;
        }
        for s in cx {
            for t in b.covering(y) {
                any |= seg_conflict[s * nb + t];
            }
        }
        any
    };
    let point_pairs: Vec<(usize, usize)> = (0..na).flat_map(|x| (0..nb).map(move |y| (x, y))).filter(|&(x, y)| (x % 2 == 0 || y % 2 == 0) && candidate(x, y)).collect();
    let mut out: Vec<(usize, usize)> = point_pairs.into_par_iter().filter(|&(x, y)| test(x, y)).collect();
    out.extend(seg_hits);
    out.sort_unstable();
    out
}
