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

/// One robot's joint segment, keyed by the exact bits of its two ends in a fixed order
/// (a swept query does not depend on the direction of travel); a standing point is
/// the segment `q → q`.
type SegmentKey = (usize, [u64; 12]);

/// Answers of swept queries already decided, keyed by the exact joint vectors (no
/// hashing of the answer's inputs: a hit is the same query). The interference-aware
/// search evaluates many plans that share most of their segments; with a memo only
/// the new pairs are queried.
#[derive(Debug, Default)]
pub struct ConflictMemo {
    inner: Mutex<MemoInner>,
}

/// Every segment seen gets a number once; an answer is keyed by the two numbers (the
/// lower first), so that a path pair's thousands of lookups hash two `u32`s each, under
/// one lock per batch: the search's threads looked the pairs up one lock at a time
/// before, and waited on each other for it.
#[derive(Debug, Default)]
struct MemoInner {
    ids: FastMap<SegmentKey, u32>,
    answers: FastMap<(u32, u32), bool>,
}

impl MemoInner {
    /// The number of robot `robot`'s segment `s`, given one if it is new.
    fn id(&mut self, robot: usize, s: (&Joints, &Joints)) -> u32 {
        let next = self.ids.len() as u32;
        *self.ids.entry((robot, segment_bits(s.0, s.1))).or_insert(next)
    }
}

impl ConflictMemo {
    /// An empty memo.
    pub fn new() -> ConflictMemo {
        ConflictMemo::default()
    }

    /// Number of queries remembered.
    pub fn len(&self) -> usize {
        self.lock().answers.len()
    }

    /// True when nothing is remembered.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    fn lock(&self) -> std::sync::MutexGuard<'_, MemoInner> {
        // A panic elsewhere cannot leave a wrong answer in it: entries are whole.
        self.inner.lock().unwrap_or_else(|e| e.into_inner())
    }
}

fn segment_bits(a: &Joints, b: &Joints) -> [u64; 12] {
    let (x, y) = if a.iter().map(|v| v.to_bits()).lt(b.iter().map(|v| v.to_bits())) { (a, b) } else { (b, a) };
    std::array::from_fn(|k| if k < 6 { x[k].to_bits() } else { y[k - 6].to_bits() })
}

/// The key of the answer for segments numbered `x` and `y` (either order).
fn pair_key(x: u32, y: u32) -> (u32, u32) {
    (x.min(y), x.max(y))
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
    let k = {
        let mut m = memo.lock();
        let k = pair_key(m.id(ra, (a0, a1)), m.id(rb, (b0, b1)));
        if let Some(&v) = m.answers.get(&k) {
            return v;
        }
        k
    };
    let v = world.segments_conflict(ra, a0, a1, rb, b0, b1, margin).is_some();
    memo.lock().answers.insert(k, v);
    v
}

/// Whether each of `pairs` (element of `a`, element of `b`) conflicts: answered from
/// the memo where it holds the pair (`ids`: the memo and the segment numbers of `a`'s
/// and `b`'s elements), the others queried in parallel and remembered.
fn decide(world: &World, a: PathView<'_>, b: PathView<'_>, margin: f64, ids: Option<&(&ConflictMemo, Vec<u32>, Vec<u32>)>, pairs: &[(usize, usize)]) -> Vec<bool> {
    let query = |&(x, y): &(usize, usize)| {
        let ((a0, a1), (b0, b1)) = (a.span(x), b.span(y));
        world.segments_conflict(a.robot, a0, a1, b.robot, b0, b1, margin).is_some()
    };
    let Some((memo, ida, idb)) = ids else { return pairs.par_iter().map(query).collect() };
    let keys: Vec<(u32, u32)> = pairs.iter().map(|&(x, y)| pair_key(ida[x], idb[y])).collect();
    let mut known: Vec<Option<bool>> = {
        let m = memo.lock();
        keys.iter().map(|k| m.answers.get(k).copied()).collect()
    };
    let missing: Vec<usize> = (0..pairs.len()).filter(|&i| known[i].is_none()).collect();
    let found: Vec<bool> = missing.par_iter().map(|&i| query(&pairs[i])).collect();
    let mut m = memo.lock();
    for (&i, &v) in missing.iter().zip(&found) {
        m.answers.insert(keys[i], v);
        known[i] = Some(v);
    }
    known.into_iter().map(|v| v != Some(false)).collect()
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
    let ids = memo.map(|memo| {
        let mut m = memo.lock();
        let ida: Vec<u32> = (0..na).map(|e| m.id(a.robot, a.span(e))).collect();
        let idb: Vec<u32> = (0..nb).map(|e| m.id(b.robot, b.span(e))).collect();
        drop(m);
        (memo, ida, idb)
    });
    let decide = |pairs: &[(usize, usize)]| decide(world, a, b, margin, ids.as_ref(), pairs);
    // Segment × segment.
    let seg_pairs: Vec<(usize, usize)> = (0..na).filter(|x| x % 2 == 1).flat_map(|x| (0..nb).filter(|y| y % 2 == 1).map(move |y| (x, y))).collect();
    let seg_hits: Vec<(usize, usize)> = seg_pairs.iter().zip(decide(&seg_pairs)).filter_map(|(&p, hit)| hit.then_some(p)).collect();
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
    let mut out: Vec<(usize, usize)> = point_pairs.iter().zip(decide(&point_pairs)).filter_map(|(&p, hit)| hit.then_some(p)).collect();
    out.extend(seg_hits);
    out.sort_unstable();
    out
}
