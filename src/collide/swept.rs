//! Swept robot–robot queries: can robot 1 somewhere on its joint segment `a0 → a1` and
//! robot 2 somewhere on its segment `b0 → b1` come closer than a margin, at *any*
//! relative timing? ([`World::segments_conflict`]; a robot standing still is the
//! segment `q → q`.) Also the world-frame bounds of a robot ([`World::robot_bounds`]).
//!
//! # The rule (sound, no sampling gaps)
//!
//! No point of a robot moves more than `D = Σ_j r_j·|Δq_j|` along a joint segment
//! ([`World::displacement_bound`]; linear in the segment, so a sub-segment of fraction
//! `f` has `f·D`), and no point of one of its pieces more than `d = Σ_j r_{j,k}·|Δq_j|`
//! with the piece's own reach `r_{j,k}` (0 for the joints it does not move with; the
//! bases and upper arms move far less than the gun). Every configuration of a
//! sub-segment puts each piece within `f·d/2` of where it is at the sub-segment's middle
//! configuration. Hence a pair of sub-segments is **clear** when, at the two middles,
//! every piece pair `(k, l)` of the two robots keeps `margin + (f₁·d₁ₖ + f₂·d₂ₗ)/2`
//! (bodies likewise in the broad phase): any pair of configurations of the two
//! sub-segments then keeps `margin`. Otherwise, when the two middles themselves are
//! closer than `margin`, the pair is in conflict for certain; else the sub-segment with
//! the larger `D` is halved and both halves are examined (depth first). When both
//! sub-segments move at most the resolution (`SWEPT_RESOLUTION`, 5 mm) and are still
//! not proven clear, the pair is declared a conflict: the answer is conservative by at
//! most the resolution (a pair reported in conflict comes within `margin + resolution`;
//! a pair reported clear never comes within `margin`).
//!
//! Broad phase: the first test is the two whole segments (`f = 1`), which the
//! robot–robot query decides first from the bodies' bounding boxes grown by their
//! inflated margins (the swept bounding boxes of the bodies); far-apart pairs end there.
//! A body pair proven clear for two sub-segments is clear for every pair of halves of
//! them (their configurations are among those proven), so each half examines only the
//! body pairs its parent left unproven (a bit mask). Of the two robots' placements only
//! the one whose middle moved is recomputed.
//!
//! Allocation-free: the subdivision stack is a fixed array on the call stack.

use super::options::MAX_PIECES;
use super::robot_robot::{all_pairs, pair_frame, pairs_clear, place_if_moved, unproven_pairs, Inflation, PairMask};
use super::segment::reach_displacement;
use super::world::with_scratch;
use super::World;
use crate::geom::Joints;

/// `out[i] = Σ_j reach[i][j]·|b_j − a_j|`: how far body or piece `i` moves at most along
/// `a → b` (metres, rounded up to f32).
fn fill_displacements(reach: &[[f64; 6]], a: &Joints, b: &Joints, out: &mut [f32; MAX_PIECES]) {
    for (o, r) in out.iter_mut().zip(reach) {
        let v = reach_displacement(r, a, b);
        // Rounded up: the bound must not shrink in the conversion.
        let f = v as f32;
        *o = if f64::from(f) < v { f.next_up() } else { f };
    }
}

/// The resolution of the swept queries (metres): sub-segments are no longer halved once
/// both robots move at most this along them.
pub const SWEPT_RESOLUTION: f64 = 0.005;

/// The most sub-segment pairs one swept query examines; beyond it the pair is reported
/// in conflict (conservative) instead of running on.
pub const SWEPT_MAX_TESTS: usize = 1 << 20;

/// The deepest subdivision stack (each level halves one of the two segments).
const STACK: usize = 192;

/// Where a swept query found the two robots too close: the fractions along each
/// segment of the middles of the two smallest sub-segments not proven clear.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SweptConflict {
    /// Fraction along robot 1's segment (0 = `a0`, 1 = `a1`).
    pub s1: f64,
    /// Fraction along robot 2's segment.
    pub s2: f64,
}

/// The configuration at fraction `s` of `a → b`.
#[inline]
fn lerp(a: &Joints, b: &Joints, s: f64) -> Joints {
    std::array::from_fn(|j| a[j] + (b[j] - a[j]) * s)
}

impl World {
    /// Can robot `r1` on its segment `a0 → a1` and robot `r2` on `b0 → b1` come closer
    /// than `margin` (metres) at some relative timing? `None` when proven clear for every
    /// pair of configurations; otherwise where (see the module rule: conservative by at
    /// most [`SWEPT_RESOLUTION`]). A malformed query (unknown robot, `r1 == r2`,
    /// non-finite joints or margin) is reported as a conflict at the starts.
    #[allow(clippy::too_many_arguments)]
    pub fn segments_conflict(&self, r1: usize, a0: &Joints, a1: &Joints, r2: usize, b0: &Joints, b1: &Joints, margin: f64) -> Option<SweptConflict> {
        let start = SweptConflict { s1: 0.0, s2: 0.0 };
        let d1 = self.displacement_bound(r1, a0, a1);
        let d2 = self.displacement_bound(r2, b0, b1);
        if !(d1.is_finite() && d2.is_finite() && margin.is_finite() && margin >= 0.0) || r1 == r2 || r1 >= self.robots.len() || r2 >= self.robots.len() {
            return Some(start);
        }
        let res = SWEPT_RESOLUTION;
        let (e1, e2) = (&self.robots[r1], &self.robots[r2]);
        // Each body's and piece's own displacement bound along the whole segments: a
        // pair of sub-segments is clear when every pair of pieces at the two middles
        // keeps the margin plus half of what those two pieces move (the module rule,
        // piece by piece; the bases and upper arms move far less than the gun).
        let mut d = [[0.0f32; MAX_PIECES]; 4];
        let [db1, dp1, db2, dp2] = &mut d;
        fill_displacements(&e1.shapes.body_reach, a0, a1, db1);
        fill_displacements(&e1.shapes.piece_reach, a0, a1, dp1);
        fill_displacements(&e2.shapes.body_reach, b0, b1, db2);
        fill_displacements(&e2.shapes.piece_reach, b0, b1, dp2);
        let (nb1, np1, nb2, np2) = (e1.shapes.bodies.len(), e1.shapes.pieces.len(), e2.shapes.bodies.len(), e2.shapes.pieces.len());
        let t12 = pair_frame(e1, e2);
        let m = margin as f32;
        with_scratch(|s| {
            let [p1, p2] = s;
            let (mut last1, mut last2): (Option<Joints>, Option<Joints>) = (None, None);
            // (lo1, hi1, lo2, hi2) fractions and the body pairs not yet proven clear.
            let mut stack = [(0.0f64, 0.0f64, 0.0f64, 0.0f64, 0 as PairMask); STACK];
            stack[0] = (0.0, 1.0, 0.0, 1.0, all_pairs(nb1, nb2));
            let mut len = 1usize;
            let mut tests = 0usize;
            while len > 0 {
                len -= 1;
                let (lo1, hi1, lo2, hi2, mask) = stack[len];
                let (m1, m2) = (0.5 * (lo1 + hi1), 0.5 * (lo2 + hi2));
                let (e1f, e2f) = (d1 * (hi1 - lo1), d2 * (hi2 - lo2));
                tests += 1;
                place_if_moved(p1, &mut last1, e1, &lerp(a0, a1, m1), None);
                place_if_moved(p2, &mut last2, e2, &lerp(b0, b1, m2), Some(&t12));
                let inflation = Inflation { fraction: [(hi1 - lo1) as f32, (hi2 - lo2) as f32], body: [&db1[..nb1], &db2[..nb2]], piece: [&dp1[..np1], &dp2[..np2]] };
                let left = unproven_pairs(self, (e1, p1), (e2, p2), m, &inflation, &t12, mask);
                if left == 0 {
                    continue;
                }
                // A conflict at the resolution, or the two middles themselves too close:
                // a conflict for certain, no need to halve down to the resolution (tested
                // last: not needed where the query ends anyway).
                let done = (e1f <= res && e2f <= res) || tests >= SWEPT_MAX_TESTS || len + 2 > STACK;
                if done || !pairs_clear(self, (e1, p1), (e2, p2), m, &t12, left) {
                    return Some(SweptConflict { s1: m1, s2: m2 });
                }
                // Halve the one that moves more; the half nearer the other's middle first
                // is not known, so the second half is examined first (pushed last).
                if e1f >= e2f {
                    stack[len] = (lo1, m1, lo2, hi2, left);
                    stack[len + 1] = (m1, hi1, lo2, hi2, left);
                } else {
                    stack[len] = (lo1, hi1, lo2, m2, left);
                    stack[len + 1] = (lo1, hi1, m2, hi2, left);
                }
                len += 2;
            }
            None
        })
    }

    /// The axis-aligned bounds of every body of robot `robot` at `q` in the cell frame
    /// (metres: minimum and maximum corner); `None` for an unknown robot or non-finite
    /// joints.
    pub fn robot_bounds(&self, robot: usize, q: &Joints) -> Option<([f64; 3], [f64; 3])> {
        let e = self.robots.get(robot)?;
        if !q.iter().all(|v| v.is_finite()) {
            return None;
        }
        let frame = super::bounds::Frame::from_pose(&e.base);
        Some(with_scratch(|s| {
            let p = &mut s[0];
            p.place(e, q);
            let (mut lo, mut hi) = ([f64::INFINITY; 3], [f64::NEG_INFINITY; 3]);
            for (c, h) in p.body_center.iter().zip(&p.body_half) {
                let b = super::bounds::Obb { center: *c, axes: glam::Mat3::IDENTITY, half: *h }.transformed(&frame);
                let half = b.aabb_half();
                for k in 0..3 {
                    lo[k] = lo[k].min(f64::from(b.center[k] - half[k]));
                    hi[k] = hi[k].max(f64::from(b.center[k] + half[k]));
                }
            }
            (lo, hi)
        }))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geom::joints_from_deg;
    use crate::solve::testing::facing_pair;
    use rand::{RngExt, SeedableRng};

    /// Dense check: every pair of samples (no point moving more than `step` between
    /// samples) at the plain margin.
    fn dense_conflict(w: &World, a0: &Joints, a1: &Joints, b0: &Joints, b1: &Joints, step: f64) -> bool {
        let n1 = (w.displacement_bound(0, a0, a1) / step).ceil().max(1.0) as usize;
        let n2 = (w.displacement_bound(1, b0, b1) / step).ceil().max(1.0) as usize;
        (0..=n1).any(|i| {
            let qa = lerp(a0, a1, i as f64 / n1 as f64);
            (0..=n2).any(|k| !w.robot_robot_valid(0, &qa, 1, &lerp(b0, b1, k as f64 / n2 as f64)))
        })
    }

    #[test]
    fn each_piece_moves_at_most_its_own_bound_which_is_at_most_the_robots() {
        let cell = facing_pair(3600.0);
        let w = World::new(&cell).unwrap();
        let e = &w.robots[0];
        let sh = &e.shapes;
        for (p, r) in sh.pieces.iter().zip(&sh.piece_reach) {
            for (j, (&rp, &rb)) in r.iter().zip(&sh.body_reach[p.body]).enumerate() {
                assert!(rp <= rb && rb <= sh.joint_reach[j], "piece ≤ body ≤ robot at joint {j}");
            }
        }
        assert!(sh.bodies.iter().zip(&sh.body_reach).any(|(b, r)| b.fixed && r.iter().all(|&v| v == 0.0)), "the base moves with no joint");
        let mut rng = rand::rngs::StdRng::seed_from_u64(27);
        let (mut p0, mut p) = (crate::collide::world::Placement::default(), crate::collide::world::Placement::default());
        let mut d = [0.0f32; MAX_PIECES];
        let mut tighter = 0;
        for _ in 0..40 {
            let a: Joints = std::array::from_fn(|_| rng.random_range(-1.5..1.5));
            let b: Joints = std::array::from_fn(|_| rng.random_range(-1.5..1.5));
            fill_displacements(&sh.piece_reach, &a, &b, &mut d);
            let whole = w.displacement_bound(0, &a, &b);
            p0.place(e, &a);
            for k in 1..=8 {
                let s = k as f64 / 8.0;
                p.place(e, &lerp(&a, &b, s));
                for (i, (now, start)) in p.obbs.iter().zip(&p0.obbs).enumerate().take(sh.pieces.len()) {
                    let moved = (now.center - start.center).length();
                    assert!(moved <= d[i] * s as f32 + 1e-4, "piece {i} moved {moved} m, bound {}", d[i] * s as f32);
                }
            }
            tighter += d[..sh.pieces.len()].iter().filter(|&&v| f64::from(v) < 0.5 * whole).count();
        }
        assert!(tighter > 0, "some pieces move far less than the robot's farthest point");
    }

    #[test]
    fn swept_agrees_with_dense_sampling() {
        let cell = facing_pair(3600.0);
        let w = World::new(&cell).unwrap();
        let m = w.safety_margin();
        let mut rng = rand::rngs::StdRng::seed_from_u64(14);
        let (mut conflicts, mut clear) = (0, 0);
        let rand_q = |rng: &mut rand::rngs::StdRng| -> Joints { joints_from_deg(std::array::from_fn(|j| if j < 3 { rng.random_range(-40.0..40.0) } else { rng.random_range(-90.0..90.0) })) };
        for _ in 0..60 {
            let (a0, a1, b0) = (rand_q(&mut rng), rand_q(&mut rng), rand_q(&mut rng));
            // Every third pair: robot 2 stands still (the point–segment case).
            let b1 = if rng.random_range(0..3) == 0 { b0 } else { rand_q(&mut rng) };
            let swept = w.segments_conflict(0, &a0, &a1, 1, &b0, &b1, m);
            let dense = dense_conflict(&w, &a0, &a1, &b0, &b1, 0.01);
            if dense {
                assert!(swept.is_some(), "dense sampling finds a conflict the swept query misses: {a0:?}→{a1:?} / {b0:?}→{b1:?}");
                conflicts += 1;
            } else if swept.is_none() {
                clear += 1;
            }
            if let Some(c) = swept {
                // The reported place is within the resolution of the margin.
                let (qa, qb) = (lerp(&a0, &a1, c.s1), lerp(&b0, &b1, c.s2));
                assert!(!w.robot_robot_clear(0, &qa, 1, &qb, m + SWEPT_RESOLUTION), "reported conflict is not near: {c:?}");
            }
        }
        assert!(conflicts >= 5 && clear >= 5, "the sample should hold both answers: {conflicts} conflicts, {clear} clear");
    }

    #[test]
    fn standing_robots_and_malformed_queries() {
        let cell = facing_pair(4500.0);
        let w = World::new(&cell).unwrap();
        let zero = [0.0; 6];
        let turned = joints_from_deg([60.0, 0.0, 0.0, 0.0, 0.0, 0.0]);
        let m = w.safety_margin();
        assert!(w.segments_conflict(0, &zero, &zero, 1, &zero, &zero, m).is_some());
        assert!(w.segments_conflict(0, &turned, &turned, 1, &zero, &zero, m).is_none());
        // Swinging from turned through zero meets the other tool.
        let back = joints_from_deg([-60.0, 0.0, 0.0, 0.0, 0.0, 0.0]);
        assert!(w.segments_conflict(0, &turned, &back, 1, &zero, &zero, m).is_some());
        assert!(w.segments_conflict(0, &zero, &zero, 0, &zero, &zero, m).is_some(), "a robot with itself");
        assert!(w.segments_conflict(0, &[f64::NAN; 6], &zero, 1, &zero, &zero, m).is_some());
        let (lo, hi) = w.robot_bounds(1, &zero).unwrap();
        assert!(lo[0] > 1.5 && hi[0] > 4.4, "R2 stands at x = 4.5 m facing -x: {lo:?} {hi:?}");
    }
}
