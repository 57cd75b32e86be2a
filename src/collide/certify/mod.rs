//! Segment certification by conservative advancement: a straight joint-space segment
//! is proven clear in whole stretches from lower bounds on the clearance of the robot
//! at a few configurations, instead of testing every configuration of the fixed-step
//! rule ([`World::segment_check`], [`World::segment_check_dense`]).
//!
//! # Constraints, gaps and their rates
//!
//! A robot's collision question splits into *constraints* `k`: each moving body against
//! all obstacles (distance ≥ the safety margin), and each self-collision pair of bodies
//! (distance ≥ [`SELF_MARGIN`](super::SELF_MARGIN)). Each constraint is a set of piece
//! pairs: a piece of the *distal* body (the moving body; the pair's body further down
//! the chain) against an obstacle or a piece of the *proximal* body. Everything below is
//! seen from the proximal side's frame (the robot base for obstacles, which do not move
//! in it), in which only the joints between the two sides move anything.
//!
//! At a configuration, a piece pair's distance is bounded from below by a *plane gap*:
//! along a unit direction `n`, the least of `n·x` over the proximal piece less the
//! largest over the distal piece (GJK's separating plane, [`gjk::lower_bound`]); by the
//! gap of their axis-aligned bounds when they are far apart, and by parry's `distance`
//! for hulls and meshes. Keep `n` fixed in the proximal frame and move along the
//! segment `q(t) = a + t·(b − a)`: a point `p` of the distal piece moves at
//! `Σ_j q̇_j·ω_j × (p − o_j)`, so the gap changes at most at the rate
//! `L = Σ_j ρ_j·|b_j − a_j|` per unit of `t`, with `ρ_j` bounding `|n·(ω_j × (p − o_j))|`
//! over the piece and all configurations:
//!
//! - in general `ρ_j` = the piece's reach from joint `j`: the chain lengths from the
//!   joint's child link origin to the piece's link origin plus the piece's bounding
//!   radius ([`sphere_reach`](super::robot_shapes::sphere_reach));
//! - for the last joint before the piece's link (its axis fixed in the link frame): the
//!   distance of the piece's bounding sphere from that axis, and 0 when the piece is a
//!   ball, cylinder or capsule about that very axis (turning it leaves its volume as it
//!   is);
//! - for the first joint after the proximal side (its axis `ω` fixed in the proximal
//!   frame, as `n` is): the reach times `|n × ω|` (`n·(ω × r) = r·(n × ω)`).
//!
//! When the proximal piece is round about that first joint's axis, the pair follows its
//! *distance* instead (bounded below by the gap at `t₀`): turning the distal side about
//! the axis is turning the proximal piece the other way, which leaves the distance as it
//! is, so that joint's rate is 0 and every other joint's is as above without `n`.
//! The gap along `ω` itself is a plane gap too, and that joint's rate for it is 0: a
//! pair gets the better of the two radii.
//!
//! Long primitive pieces (the upper arm, the forearm, the gun) count as up to
//! [`MAX_SLICES`] slices across their long axis (boxes, cylinders and capsules cut into
//! shorter ones of the same kind, together exactly the piece), each with its own reach:
//! the end of a long link near its joint moves slowly, and its far end is far from what
//! the near end touches.
//!
//! # The certificate
//!
//! For a piece pair with gap `g` along `n` at `t₀`, every `t` with
//! `|t − t₀| ≤ (g − margin − slack) / L(n)` keeps margin + slack ([`CERT_SLACK`]).
//! A constraint's radius `τ_k(t₀)` is the least over its piece pairs (pairs pruned by
//! their bounds' gap count with the rate without the direction, which bounds every
//! `L(n)`). An interval `[t₀, t₁]` is clear for constraint `k` when
//! `τ_k(t₀) + τ_k(t₁) ≥ t₁ − t₀`, and clear when every constraint is; a constraint
//! proven on an interval stays proven on its parts (a bit mask).
//!
//! A radius is only refined as far as it is useful: at a middle point up to what would
//! prove both halves with the radii at their other ends, at the two ends of the segment
//! up to [`END_NEED`]. Within a constraint the pairs are refined in the order of the
//! radius their bounds allow, and a pair whose bounds cannot lower the radius found so
//! far is skipped; GJK stops once its bound is large enough.
//!
//! # The order, and why every answer agrees with the fixed-step rule
//!
//! The segment keeps the fixed-step grid `t = i/n` of the resolution rule. The end `b`
//! is evaluated first, then the start `a` (its radii only; it is assumed valid, as in
//! the fixed-step rule), then intervals breadth first (coarse to fine, as the dyadic
//! order of the fixed-step rule), each split at its middle grid point when it is not
//! proven clear; an interval of one step whose ends are valid is accepted, exactly as
//! the fixed-step rule accepts two consecutive valid grid points. Every evaluated point
//! is a grid point computed with the fixed-step rule's formula; where some gap is below
//! margin + slack, the full configuration check of the fixed-step rule decides it. So a
//! grid point is either checked by the same predicate, or lies in an interval where
//! every point keeps margin + [`CERT_SLACK`] (0.2 mm, far above the f32 rounding of the
//! check, about 1 µm): a segment certified valid is valid under the fixed-step rule,
//! and a collision reported is one the fixed-step check also finds, at that grid point.
//!
//! The approach corridors (the targets named for the segment's ends) only relax the
//! rules: they take parts of the tip out of the obstacle check. The gaps are always
//! measured for the whole tip against the full margin (a bound for every part of it),
//! and where the gun comes close to a part, the configuration check that decides is the
//! fixed-step rule's own, with the corridors. So near an exempting target, where the tip
//! is in the part, certification proceeds grid point by grid point exactly as the
//! fixed-step rule, and elsewhere in stretches. A robot with more
//! than [`MAX_CONSTRAINTS`] constraints uses the fixed-step check.

use super::bounds::{aabb_gap2, Obb};
use super::config::FirstHit;
use super::gjk::{self, Core, Prim};
use super::narrow::mesh_contains;
use super::segment::SegmentReport;
use super::world::{with_local, with_scratch, Placement, RobotEntry};
use super::World;
use crate::geom::Joints;
use glam::Vec3;
use std::cell::RefCell;
use std::collections::VecDeque;

mod constraints;
pub(crate) use constraints::{Constraint, ConstraintDef, Constraints, Term};

/// The most constraints (moving bodies with obstacles, plus self-collision pairs) a
/// robot may have for certification (one bit each); beyond, the fixed-step check runs.
pub const MAX_CONSTRAINTS: usize = 64;

/// A certified stretch keeps at least the margin plus this (metres; 0.2 mm), so that
/// f32 rounding of the fixed-step check cannot turn a certified grid point into a hit.
pub const CERT_SLACK: f32 = 2e-4;

/// parry's `distance` is trusted to within this much (metres).
const PARRY_DISTANCE_TOL: f32 = 1e-4;

/// Segments of at most this many steps are checked with the fixed-step rule: it checks
/// no more configurations than certification would evaluate.
const DENSE_BELOW: usize = 3;

/// The radius wanted at the two ends of a segment (parameter units): larger radii there
/// cost more pairs to refine than the middle points they would save (measured on the
/// p3 roadmap: 0.15–0.25 best).
const END_NEED: f32 = 0.2;

/// Where a term lies at a placement: its bounds, and its box and primitive when it has
/// one.
#[derive(Clone, Copy, Debug)]
struct TermVolume {
    center: Vec3,
    aabb_half: Vec3,
    obb: Obb,
    prim: Option<Prim>,
}

impl TermVolume {
    #[inline]
    fn prim(&self) -> Option<(&Obb, &Prim)> {
        self.prim.as_ref().map(|p| (&self.obb, p))
    }
}

/// The volume of term `t` (piece `t.piece` placed in `p`): the piece's own, or its
/// slice's.
#[inline]
fn term_volume(r: &RobotEntry, p: &Placement, t: &Term) -> TermVolume {
    let k = t.piece;
    let prim = r.shapes.pieces[k].vol.prim;
    let whole = TermVolume { center: p.obbs[k].center, aabb_half: p.halves[k], obb: p.obbs[k], prim };
    let (Some(s), Some(prim)) = (t.slice, prim) else { return whole };
    let mut o = p.obbs[k];
    o.center += o.axes.col(s.axis) * s.offset;
    o.half[s.axis] = s.core_half + prim.radius;
    let core = match prim.core {
        Core::Cylinder { axis, radius, .. } => Core::Cylinder { axis, radius, half_len: s.core_half },
        Core::Segment { axis, .. } => Core::Segment { axis, half_len: s.core_half },
        c => c,
    };
    TermVolume { center: o.center, aabb_half: o.aabb_half(), obb: o, prim: Some(Prim { core, radius: prim.radius }) }
}

/// A pair to refine: the radius its bounds' gap allows, its term and the other side
/// (an obstacle, or a piece of the proximal body by its place in the body).
#[derive(Clone, Copy, Debug)]
struct Candidate {
    tau: f32,
    term: u32,
    other: u32,
}

/// Removes and returns the candidate of least radius if that is below `below`.
#[inline]
fn next_candidate(cand: &mut Vec<Candidate>, below: f32) -> Option<Candidate> {
    let (mut k, mut least) = (usize::MAX, below);
    for (i, c) in cand.iter().enumerate() {
        if c.tau < least {
            (k, least) = (i, c.tau);
        }
    }
    (k != usize::MAX).then(|| cand.swap_remove(k))
}

/// Per-thread buffers of one point's evaluation.
#[derive(Default)]
pub(crate) struct Buffers {
    /// Squared gaps of one body's bounds to every obstacle's.
    gaps: Vec<f32>,
    volumes: Vec<TermVolume>,
    cand: Vec<Candidate>,
}

/// An interval of grid steps `[i0, i1]` to prove, with the slab rows of its ends and the
/// constraints already proven on it.
#[derive(Clone, Copy, Debug)]
struct Interval {
    i0: usize,
    i1: usize,
    s0: usize,
    s1: usize,
    done: u64,
}

/// The rates of one distal piece along the current segment: without the fixed-axis
/// joint, and that joint's (to be scaled by `|n × ω|`).
#[derive(Clone, Copy, Debug, Default)]
struct Rate {
    rest: f32,
    fixed: f32,
}

impl Rate {
    /// The largest rate over all directions.
    #[inline]
    fn max(self) -> f32 {
        self.rest + self.fixed
    }
}

/// Per-thread buffers of certification, reused (they only grow).
#[derive(Default)]
struct CertScratch {
    /// Radius rows (one per evaluated point, `K` values each; parameter units).
    slab: Vec<f32>,
    /// The rates of every term along the current segment.
    rates: Vec<Rate>,
    /// The radius wanted per constraint at the point being evaluated.
    need: Vec<f32>,
    bufs: Buffers,
    queue: VecDeque<Interval>,
}

thread_local! {
    static CERT: RefCell<CertScratch> = RefCell::new(CertScratch::default());
}

/// What evaluating one grid point found.
enum Point {
    /// Its radius row.
    Clear(usize),
    /// The fixed-step check finds a collision there.
    Hit,
}

/// The radius (parameter units) a gap `gap` above `floor` (margin + slack) gives at the
/// rate `rate`; infinite for a rate of 0.
#[inline]
fn radius(gap: f32, floor: f32, rate: f32) -> f32 {
    let c = gap - floor;
    if rate > 0.0 {
        c / rate
    } else {
        f32::INFINITY
    }
}

/// The gap above `floor` at which a pair at rate `rate` has radius `tau`.
#[inline]
fn gap_for(tau: f32, floor: f32, rate: f32) -> f32 {
    if tau.is_finite() {
        floor + tau * rate
    } else {
        f32::INFINITY
    }
}

/// The radius of a constraint being refined: the least so far, and whether some pair's
/// gap is below the floor.
struct Best {
    tau: f32,
    near: bool,
}

impl Best {
    /// Takes a pair: its gap `gap` along `n` (`None`: no direction) at the rates `rate`;
    /// when that lowers the radius and `along` is given, the gap along the fixed axis `ω`
    /// itself (`along()`), whose rate leaves that joint out, may raise it again.
    #[inline]
    fn take(&mut self, gap: f32, n: Option<Vec3>, omega: Option<Vec3>, along: Option<impl FnOnce() -> f32>, rate: Rate, floor: f32) {
        if gap < floor {
            self.near = true;
            self.tau = 0.0;
            return;
        }
        let r = match (n, omega) {
            (Some(n), Some(w)) => rate.rest + rate.fixed * n.cross(w).length().min(1.0),
            _ => rate.max(),
        };
        let mut tau = radius(gap, floor, r);
        if tau < self.tau {
            if let Some(g) = along.map(|f| f()).filter(|&g| g >= floor) {
                tau = tau.max(radius(g, floor, rate.rest));
            }
            self.tau = self.tau.min(tau);
        }
    }
}

impl World {
    /// Certifies the segment `a → b` of robot `r` cut into `n` steps, with the tool
    /// approach corridors of the targets `exempt` (module docs); `None` when the fixed-step check
    /// must decide (too few steps, no constraints).
    pub(crate) fn certify(&self, r: &RobotEntry, a: &Joints, b: &Joints, n: usize, exempt: [Option<usize>; 2]) -> Option<SegmentReport> {
        let cons = r.cert.as_ref()?;
        let kc = cons.list.len();
        if n <= DENSE_BELOW || kc == 0 {
            return None;
        }
        let all = if kc == 64 { u64::MAX } else { (1u64 << kc) - 1 };
        let report = with_scratch(|s| {
            with_local(&CERT, |cs: &mut CertScratch| {
                cs.slab.clear();
                cs.queue.clear();
                segment_rates(cons, a, b, &mut cs.rates);
                cs.need.clear();
                cs.need.resize(kc, END_NEED);
                cs.bufs.gaps.resize(r.placed.aabbs.padded_len(), 0.0);
                let place = &mut s[0];
                let mut checks = 1;
                let invalid = |checks: usize, i: usize| SegmentReport { valid: false, checks, steps: n, first_collision: Some(i as f64 / n as f64) };
                let Point::Clear(s1) = self.eval_point(r, cons, place, cs, grid_point(a, b, n, n), 0, Some(exempt)) else { return invalid(checks, n) };
                checks += 1;
                let Point::Clear(s0) = self.eval_point(r, cons, place, cs, *a, 0, None) else { unreachable!("the start is not checked") };
                cs.queue.push_back(Interval { i0: 0, i1: n, s0, s1, done: 0 });
                let step = 1.0 / n as f32;
                while let Some(iv) = cs.queue.pop_front() {
                    let span = (iv.i1 - iv.i0) as f32 * step;
                    let mut done = iv.done;
                    let (r0, r1) = (iv.s0 * kc, iv.s1 * kc);
                    for k in 0..kc {
                        if done >> k & 1 == 0 && cs.slab[r0 + k] + cs.slab[r1 + k] >= span {
                            done |= 1 << k;
                        }
                    }
                    if done == all || iv.i1 - iv.i0 <= 1 {
                        continue;
                    }
                    #[cfg(test)]
                    stats::split(!done & all, iv.i1 - iv.i0);
                    let mid = iv.i0 + (iv.i1 - iv.i0) / 2;
                    let (left, right) = ((mid - iv.i0) as f32 * step, (iv.i1 - mid) as f32 * step);
                    for k in 0..kc {
                        cs.need[k] = if done >> k & 1 == 1 { 0.0 } else { (left - cs.slab[r0 + k]).max(right - cs.slab[r1 + k]).max(0.0) };
                    }
                    checks += 1;
                    let Point::Clear(sm) = self.eval_point(r, cons, place, cs, grid_point(a, b, mid, n), done, Some(exempt)) else { return invalid(checks, mid) };
                    cs.queue.push_back(Interval { i0: iv.i0, i1: mid, s0: iv.s0, s1: sm, done });
                    cs.queue.push_back(Interval { i0: mid, i1: iv.i1, s0: sm, s1: iv.s1, done });
                }
                SegmentReport { valid: true, checks, steps: n, first_collision: None }
            })
        });
        self.count(report.checks as u64);
        Some(report)
    }

    /// Places `q` and appends its radius row (constraints outside `done`, each refined up
    /// to `cs.need`) to the slab; where a gap is below margin + slack, the fixed-step
    /// rule's configuration check with the corridors of `decide` decides (`None`: the start,
    /// not checked).
    #[allow(clippy::too_many_arguments)]
    fn eval_point(&self, r: &RobotEntry, cons: &Constraints, place: &mut Placement, cs: &mut CertScratch, q: Joints, done: u64, decide: Option<[Option<usize>; 2]>) -> Point {
        place.place(r, &q);
        let kc = cons.list.len();
        let slot = cs.slab.len() / kc;
        cs.slab.resize(cs.slab.len() + kc, 0.0);
        let row = &mut cs.slab[slot * kc..];
        #[cfg(test)]
        let calls = gjk::LB_CALLS.load(std::sync::atomic::Ordering::Relaxed);
        let near = self.radii(r, cons, place, done, &cs.need, &cs.rates, row, &mut cs.bufs);
        #[cfg(test)]
        stats::eval(slot < 2, gjk::LB_CALLS.load(std::sync::atomic::Ordering::Relaxed) - calls);
        if let (true, Some(exempt)) = (near, decide) {
            let mut sink = FirstHit::default();
            self.check_placed(r, place, exempt, &mut sink);
            if sink.found {
                return Point::Hit;
            }
        }
        Point::Clear(slot)
    }

    /// Writes to `out[k]`, for each constraint `k` not in `done`, its radius (parameter
    /// units, 0 when some gap is below margin + slack), refined until it reaches
    /// `need[k]`; `out[k] = 0` for the constraints in `done`. True when some gap is
    /// below margin + slack.
    #[allow(clippy::too_many_arguments)]
    fn radii(&self, r: &RobotEntry, cons: &Constraints, p: &Placement, done: u64, need: &[f32], rates: &[Rate], out: &mut [f32], bufs: &mut Buffers) -> bool {
        let mut near = false;
        for (k, def) in cons.list.iter().enumerate() {
            if done >> k & 1 == 1 {
                out[k] = 0.0;
                continue;
            }
            let omega = def.axis.map(|(link, axis)| p.frames[link].rot * axis);
            let mut best = Best { tau: need[k], near: false };
            let (terms, rates) = (&cons.terms[def.terms.clone()], &rates[def.terms.clone()]);
            match def.kind {
                Constraint::Obstacles { body } => self.body_obstacles(r, p, body, terms, rates, omega, &mut best, bufs),
                Constraint::SelfPair { proximal, distal } => self.self_pair(r, p, (proximal, distal), def, terms, rates, omega, &mut best, bufs),
            }
            near |= best.near;
            out[k] = best.tau;
        }
        near
    }

    /// Refines `best` with a pair of placed pieces (`None`: no primitive; then parry's
    /// `exact` distance): GJK's plane gap up to `want` and its direction, 0 when
    /// `inside()` (a piece wholly inside a closed mesh), and the gap along the fixed axis
    /// when that joint moves the pair.
    #[allow(clippy::too_many_arguments)]
    #[inline]
    fn refine(
        &self,
        best: &mut Best,
        a: Option<(&Obb, &Prim)>,
        b: Option<(&Obb, &Prim)>,
        want: f32,
        omega: Option<Vec3>,
        rate: Rate,
        floor: f32,
        exact: impl FnOnce() -> f32,
        inside: impl FnOnce() -> bool,
    ) {
        let (gap, dir, prims) = match (a, b, self.options.parry_narrow_phase) {
            (Some(x), Some(y), false) => {
                let (g, n) = gjk::lower_bound(x.1, x.0, y.1, y.0, want);
                (g, Some(n), Some((x, y)))
            }
            _ => (exact(), None, None),
        };
        let gap = if gap > 0.0 && inside() { 0.0 } else { gap };
        let along = match (prims, omega) {
            (Some(((oa, pa), (ob, pb))), Some(w)) if rate.fixed > 0.0 => Some(move || gjk::axis_gap(pa, oa, pb, ob, w)),
            _ => None,
        };
        best.take(gap, dir, omega, along, rate, floor);
    }

    /// Refines `best` with the pairs of body `b`'s terms and the obstacles: every pair
    /// whose bounds' gap allows a radius below `best` is a candidate; candidates are
    /// refined in the order of that radius, until the next one cannot lower `best`.
    #[allow(clippy::too_many_arguments)]
    fn body_obstacles(&self, r: &RobotEntry, p: &Placement, b: usize, terms: &[Term], rates: &[Rate], omega: Option<Vec3>, best: &mut Best, bufs: &mut Buffers) {
        let floor = self.margin + CERT_SLACK;
        let fastest = rates.iter().map(|x| x.max()).fold(0.0f32, f32::max);
        let reach = gap_for(best.tau, floor, fastest);
        r.placed.aabbs.gap2(p.body_center[b], p.body_half[b], &mut bufs.gaps);
        bufs.volumes.clear();
        bufs.volumes.extend(terms.iter().map(|t| term_volume(r, p, t)));
        bufs.cand.clear();
        for (o, &g2) in bufs.gaps[..r.placed.placed.len()].iter().enumerate() {
            if g2 >= reach * reach {
                continue;
            }
            let placed = &r.placed.placed[o];
            for (i, (v, rate)) in bufs.volumes.iter().zip(rates).enumerate() {
                let g = aabb_gap2(v.center, v.aabb_half, placed.aabb_center, placed.aabb_half).sqrt();
                let tau = if g < floor { 0.0 } else { radius(g, floor, rate.max()) };
                if tau < best.tau {
                    bufs.cand.push(Candidate { tau, term: i as u32, other: o as u32 });
                }
            }
        }
        while let Some(c) = next_candidate(&mut bufs.cand, best.tau) {
            let (i, o) = (c.term as usize, c.other as usize);
            let (t, rate, v) = (&terms[i], rates[i], &bufs.volumes[i]);
            let (placed, geom) = (&r.placed.placed[o], &self.obstacles[o]);
            let want = gap_for(best.tau, floor, rate.max());
            let piece = &r.shapes.pieces[t.piece];
            let other = placed.vol.prim.as_ref().map(|pb| (&placed.vol.obb, pb));
            let exact = || parry_lower_bound(&p.piece_pose(r, t.piece), piece.shape.as_ref(), &placed.parry, geom.shape.as_ref());
            // A piece (slice) clear of a closed mesh's surface with a point inside it lies
            // wholly inside.
            let inside = || {
                let inner = if t.slice.is_some() { v.center } else { p.frames[r.shapes.bodies[piece.body].link].point(piece.inner) };
                geom.solid && geom.shape.as_trimesh().is_some_and(|mesh| mesh_contains(mesh, placed.to_local.point(inner)))
            };
            self.refine(best, v.prim(), other, want, omega, rate, floor, exact, inside);
            if best.near {
                return;
            }
        }
    }

    /// Refines `best` with the pairs of the proximal body's pieces and the distal body's
    /// terms of the self pair `bodies`, candidates first as in [`World::body_obstacles`].
    #[allow(clippy::too_many_arguments)]
    fn self_pair(&self, r: &RobotEntry, p: &Placement, bodies: (usize, usize), def: &ConstraintDef, terms: &[Term], rates: &[Rate], omega: Option<Vec3>, best: &mut Best, bufs: &mut Buffers) {
        let (proximal, distal) = bodies;
        let floor = self.options.self_margin as f32 + CERT_SLACK;
        let fastest = rates.iter().map(|x| x.max()).fold(0.0f32, f32::max);
        let reach = gap_for(best.tau, floor, fastest);
        if aabb_gap2(p.body_center[proximal], p.body_half[proximal], p.body_center[distal], p.body_half[distal]) >= reach * reach {
            return;
        }
        bufs.volumes.clear();
        bufs.volumes.extend(terms.iter().map(|t| term_volume(r, p, t)));
        bufs.cand.clear();
        let rate_of = |round: bool, rate: Rate| if round { Rate { fixed: 0.0, ..rate } } else { rate };
        for (a, (ka, &round)) in r.shapes.bodies[proximal].pieces.clone().zip(&def.proximal_round).enumerate() {
            for (i, (v, rate)) in bufs.volumes.iter().zip(rates).enumerate() {
                let g = aabb_gap2(p.obbs[ka].center, p.halves[ka], v.center, v.aabb_half).sqrt();
                let tau = if g < floor { 0.0 } else { radius(g, floor, rate_of(round, *rate).max()) };
                if tau < best.tau {
                    bufs.cand.push(Candidate { tau, term: i as u32, other: a as u32 });
                }
            }
        }
        let first = r.shapes.bodies[proximal].pieces.start;
        while let Some(c) = next_candidate(&mut bufs.cand, best.tau) {
            let (i, a) = (c.term as usize, c.other as usize);
            let (ka, t, v) = (first + a, &terms[i], &bufs.volumes[i]);
            let rate = rate_of(def.proximal_round[a], rates[i]);
            let want = gap_for(best.tau, floor, rate.max());
            let (pa, pb) = (&r.shapes.pieces[ka], &r.shapes.pieces[t.piece]);
            let own = pa.vol.prim.as_ref().map(|pr| (&p.obbs[ka], pr));
            let exact = || parry_lower_bound(&p.piece_pose(r, ka), pa.shape.as_ref(), &p.piece_pose(r, t.piece), pb.shape.as_ref());
            self.refine(best, own, v.prim(), want, omega, rate, floor, exact, || false);
            if best.near {
                return;
            }
        }
    }
}

/// parry's distance of two shapes less its tolerance; 0 for a pair it does not support.
fn parry_lower_bound(p1: &parry3d::math::Pose, s1: &dyn parry3d::shape::Shape, p2: &parry3d::math::Pose, s2: &dyn parry3d::shape::Shape) -> f32 {
    parry3d::query::distance(p1, s1, p2, s2).map(|d| (d.distance - PARRY_DISTANCE_TOL).max(0.0)).unwrap_or(0.0)
}

/// The rates of every term of `cons` along the segment `a → b` (rounded up).
fn segment_rates(cons: &Constraints, a: &Joints, b: &Joints, out: &mut Vec<Rate>) {
    let up = |l: f64| (l * (1.0 + 1e-5)) as f32;
    out.clear();
    out.extend(cons.terms.iter().map(|t| {
        let l = |j: usize| t.weights[j] * (b[j] - a[j]).abs();
        let fixed = t.fixed.map_or(0.0, l);
        Rate { rest: up((0..6).map(l).sum::<f64>() - fixed), fixed: up(fixed) }
    }));
}

/// Grid point `i` of the segment `a → b` cut into `n` steps, exactly as the fixed-step
/// check computes it (the end is `b` itself).
#[inline]
pub(crate) fn grid_point(a: &Joints, b: &Joints, i: usize, n: usize) -> Joints {
    let t = i as f64 / n as f64;
    std::array::from_fn(|j| if i == n { b[j] } else { a[j] + (b[j] - a[j]) * t })
}

#[cfg(test)]
pub(crate) mod stats {
    use std::sync::Mutex;
    pub static SPLITS: Mutex<Vec<u64>> = Mutex::new(Vec::new());
    pub static SPANS: Mutex<Vec<u64>> = Mutex::new(Vec::new());
    /// Evaluations and their GJK calls: ends, middles.
    pub static EVALS: Mutex<[(u64, u64); 2]> = Mutex::new([(0, 0); 2]);
    pub fn eval(end: bool, calls: u64) {
        let mut e = EVALS.lock().unwrap();
        let x = &mut e[if end { 0 } else { 1 }];
        x.0 += 1;
        x.1 += calls;
    }
    pub fn split(open: u64, span: usize) {
        let mut s = SPLITS.lock().unwrap();
        s.resize(64, 0);
        for k in 0..64 {
            s[k] += open >> k & 1;
        }
        let mut sp = SPANS.lock().unwrap();
        sp.resize(32, 0);
        sp[(usize::BITS - span.leading_zeros()) as usize] += 1;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::cell::Cell;
    use rand::{RngExt, SeedableRng};

    /// The exact distance of constraint `con` at a placement (parry, every pair).
    fn exact(world: &World, r: &RobotEntry, p: &Placement, con: Constraint) -> f32 {
        let dist =
            |ka: usize, pose_b: &parry3d::math::Pose, sb: &dyn parry3d::shape::Shape| parry3d::query::distance(&p.piece_pose(r, ka), r.shapes.pieces[ka].shape.as_ref(), pose_b, sb).unwrap().distance;
        let mut d = f32::INFINITY;
        match con {
            Constraint::Obstacles { body } => {
                for k in r.shapes.bodies[body].pieces.clone() {
                    for (o, placed) in r.placed.placed.iter().enumerate() {
                        d = d.min(dist(k, &placed.parry, world.obstacles[o].shape.as_ref()));
                    }
                }
            }
            Constraint::SelfPair { proximal, distal } => {
                for ka in r.shapes.bodies[proximal].pieces.clone() {
                    for kb in r.shapes.bodies[distal].pieces.clone() {
                        d = d.min(dist(ka, &p.piece_pose(r, kb), r.shapes.pieces[kb].shape.as_ref()));
                    }
                }
            }
        }
        d
    }

    /// What a radius claims holds: from each end of random segments, every
    /// configuration within the radius of a constraint keeps that constraint's margin
    /// plus the slack (exact distances, parry), in the p3 and p4 cells.
    #[test]
    fn radii_are_sound() {
        let mut tested = 0usize;
        for name in ["p3", "p4"] {
            let cell = Cell::load(format!("{}/assets/cells/{name}.cell.json", env!("CARGO_MANIFEST_DIR"))).unwrap();
            let world = World::new(&cell).unwrap();
            let r = &world.robots[0];
            let cons = r.cert.as_ref().unwrap();
            let kc = cons.list.len();
            assert!(kc > 20, "{kc} constraints");
            let (lo, hi) = (r.model.lower_limits(), r.model.upper_limits());
            let mut rng = rand::rngs::StdRng::seed_from_u64(3);
            let (mut p, mut at) = (Placement::default(), Placement::default());
            let mut out = vec![0.0f32; kc];
            let mut bufs = Buffers { gaps: vec![0.0f32; r.placed.aabbs.padded_len()], ..Default::default() };
            let mut rates = Vec::new();
            let need = vec![1.0f32; kc];
            for _ in 0..100 {
                let a: Joints = std::array::from_fn(|j| rng.random_range(lo[j]..hi[j]));
                let s = rng.random_range(0.01..1.0);
                let b: Joints = std::array::from_fn(|j| a[j] + s * (rng.random_range(lo[j]..hi[j]) - a[j]));
                segment_rates(cons, &a, &b, &mut rates);
                for (from, sign) in [(0.0f64, 1.0f64), (1.0, -1.0)] {
                    p.place(r, &grid_point(&a, &b, from as usize, 1));
                    world.radii(r, cons, &p, 0, &need, &rates, &mut out, &mut bufs);
                    for (k, def) in cons.list.iter().enumerate() {
                        let floor = match def.kind {
                            Constraint::Obstacles { .. } => world.margin,
                            Constraint::SelfPair { .. } => world.options.self_margin as f32,
                        };
                        let tau = out[k].min(1.0) as f64;
                        if tau <= 0.0 {
                            continue;
                        }
                        for i in 1..=6 {
                            let t = from + sign * tau * i as f64 / 6.0;
                            at.place(r, &std::array::from_fn(|j| a[j] + (b[j] - a[j]) * t));
                            let d = exact(&world, r, &at, def.kind);
                            assert!(d >= floor + CERT_SLACK - 2e-5, "{name} {:?}: distance {d} at t = {t} within the radius {tau} of t = {from}", def.kind);
                            tested += 1;
                        }
                    }
                }
            }
        }
        assert!(tested > 5_000, "{tested}");
    }

    /// The symmetry rules find the round pieces of the KUKA's primitive model: the base
    /// about J1, the upper arm's hub about J2, the forearm about J4, the flange about J6
    /// (in the p3 cell, the robot moved clear of the car).
    #[test]
    fn round_pieces_get_no_rate_for_their_axis() {
        let mut cell = Cell::load(concat!(env!("CARGO_MANIFEST_DIR"), "/assets/cells/p3.cell.json")).unwrap();
        cell.robots[0].model = crate::robot::catalog::builtin("kuka-kr6-r700-sixx").unwrap().unwrap();
        cell.robots[0].base = crate::geom::Pose::from_translation(glam::DVec3::new(20.0, 20.0, 0.0));
        cell.robots[0].home = [0.0; 6];
        let world = World::new(&cell).unwrap();
        let r = &world.robots[0];
        let cons = r.cert.as_ref().unwrap();
        let body = |name: &str| r.shapes.bodies.iter().position(|b| b.name == name).unwrap();
        let obstacles = |b: usize| cons.list.iter().find(|d| d.kind == Constraint::Obstacles { body: b }).unwrap();
        let max_weight = |d: &ConstraintDef, j: usize| cons.terms[d.terms.clone()].iter().map(|t| t.weights[j]).fold(0.0, f64::max);
        // link_4 (one cylinder along J4, in slices) against obstacles: J4 moves it not at
        // all, J3 does.
        let d = obstacles(body("link_4"));
        assert_eq!(max_weight(d, 3), 0.0, "{:?}", cons.terms[d.terms.clone()].iter().map(|t| t.weights).collect::<Vec<_>>());
        assert!(max_weight(d, 2) > 0.1);
        // link_6 (a disc about J6).
        assert_eq!(max_weight(obstacles(body("link_6")), 5), 0.0);
        // The base (a cylinder about J1) against link_2: no rate for J1 with it.
        let d = cons.list.iter().find(|d| d.kind == Constraint::SelfPair { proximal: body("base_link"), distal: body("link_2") }).unwrap();
        assert_eq!(d.proximal_round, vec![true]);
        assert_eq!(d.axis.map(|(link, _)| link), Some(1));
        // link_2's hub (its last piece, a cylinder about J2) has no J2 rate; its arm does.
        assert_eq!(cons.terms[d.terms.end - 1].weights[1], 0.0);
        assert!(max_weight(d, 1) > 0.1);
    }

    /// Where certification spends its evaluations (`cargo test --release --lib
    /// split_stats -- --ignored --nocapture`): per constraint, in how many splits it was
    /// still open, on a 2,000-node roadmap of R1 in the p3 cell.
    #[test]
    #[ignore]
    fn split_stats() {
        let cell = Cell::load(concat!(env!("CARGO_MANIFEST_DIR"), "/assets/cells/p3.cell.json")).unwrap();
        let world = World::new(&cell).unwrap();
        let params = crate::solve::plan::RoadmapParams::with_nodes(2000, 1);
        let map = crate::solve::plan::Roadmap::build(&cell, &world, 0, &params).unwrap();
        let (mut valid, mut ev_valid, mut ev_invalid, mut steps) = (0, 0, 0, 0);
        for e in map.edges() {
            let (a, b) = (&map.nodes()[e.a as usize], &map.nodes()[e.b as usize]);
            let r = world.segment_check(0, a, b, [None, None]);
            steps += r.steps;
            if r.valid {
                valid += 1;
                ev_valid += r.checks;
            } else {
                ev_invalid += r.checks;
            }
        }
        let n = map.edges().len();
        println!(
            "{n} edges, {valid} valid; evaluations per valid edge {:.1}, per invalid {:.1}; steps per edge {:.0}",
            ev_valid as f64 / valid as f64,
            ev_invalid as f64 / (n - valid) as f64,
            steps as f64 / n as f64
        );
        let r = &world.robots[0];
        let cons = r.cert.as_ref().unwrap();
        let s = stats::SPLITS.lock().unwrap();
        for (k, d) in cons.list.iter().enumerate() {
            let name = |b: usize| r.shapes.bodies[b].name.clone();
            let label = match d.kind {
                Constraint::Obstacles { body } => format!("{} / obstacles", name(body)),
                Constraint::SelfPair { proximal, distal } => format!("{} / {}", name(proximal), name(distal)),
            };
            println!("{label:>28}: open in {} splits", s[k]);
        }
        println!("splits by log2 span: {:?}", stats::SPANS.lock().unwrap());
        println!("evaluations and GJK calls (ends, middles): {:?}", stats::EVALS.lock().unwrap());
    }
}
