//! The robot–robot query: do two robots, each at its own configuration, keep the
//! safety margin from each other? ([`World::robot_robot_valid`],
//! [`World::robot_robot_contacts`]). Every body counts here, the bases and the whole
//! gun included (no exemption between robots). Robot 2's geometry is brought into
//! robot 1's base frame; then body bounds, piece bounds, SAT and parry as for obstacles.

use super::bounds::{aabb_overlap, Frame};
use super::config::{pair_phase, Phase, Side};
use super::contact::{Contact, Contacted};
use super::world::{with_scratch, Placement, RobotEntry};
use super::World;
use crate::geom::Joints;
use glam::Vec3;

impl World {
    /// True when robot `r1` at `q1` and robot `r2` at `q2` stay at least the safety
    /// margin apart. `false` for an unknown index, `r1 == r2`, or non-finite joints.
    pub fn robot_robot_valid(&self, r1: usize, q1: &Joints, r2: usize, q2: &Joints) -> bool {
        self.robot_robot_clear(r1, q1, r2, q2, f64::from(self.margin))
    }

    /// True when robot `r1` at `q1` and robot `r2` at `q2` stay at least `margin`
    /// (metres) apart: [`World::robot_robot_valid`] with another margin (the swept
    /// queries of `swept.rs` inflate it by how far the robots can move). `false` for an
    /// unknown index, `r1 == r2`, non-finite joints or a margin that is not a finite
    /// number ≥ 0.
    pub fn robot_robot_clear(&self, r1: usize, q1: &Joints, r2: usize, q2: &Joints, margin: f64) -> bool {
        if !(margin.is_finite() && margin >= 0.0) {
            return false;
        }
        let mut found = false;
        self.robot_robot(r1, q1, r2, q2, margin as f32, &mut |_, _| {
            found = true;
            true
        })
        .map(|_| !found)
        .unwrap_or(false)
    }

    /// Every pair of bodies of robots `r1` at `q1` and `r2` at `q2` closer than the
    /// safety margin, named from `r1`'s side (`link` is `r1`'s body).
    pub fn robot_robot_contacts(&self, r1: usize, q1: &Joints, r2: usize, q2: &Joints) -> Vec<Contact> {
        let mut pairs: Vec<(usize, usize)> = Vec::new();
        let ok = self.robot_robot(r1, q1, r2, q2, self.margin, &mut |a, b| {
            if !pairs.contains(&(a, b)) {
                pairs.push((a, b));
            }
            false
        });
        let (Some(e1), Some(e2)) = (self.robots.get(r1), self.robots.get(r2)) else { return Vec::new() };
        if ok.is_none() {
            return vec![Contact { link: e1.name.clone(), with: Contacted::NonFiniteJoints }];
        }
        pairs.into_iter().map(|(a, b)| Contact { link: e1.shapes.bodies[a].name.clone(), with: Contacted::Robot { robot: e2.name.clone(), link: e2.shapes.bodies[b].name.clone() } }).collect()
    }

    /// Every pair of robots closer than the safety margin with robot `i` at `poses[i]`:
    /// `(a, b, contacts named from a's side)` with `a < b`, in index order. Robots
    /// without a pose are left out.
    pub fn robot_pair_contacts(&self, poses: &[Joints]) -> Vec<(usize, usize, Vec<Contact>)> {
        let n = poses.len().min(self.robots.len());
        let mut out = Vec::new();
        for a in 0..n {
            for b in a + 1..n {
                let contacts = self.robot_robot_contacts(a, &poses[a], b, &poses[b]);
                if !contacts.is_empty() {
                    out.push((a, b, contacts));
                }
            }
        }
        out
    }

    /// Calls `hit(body1, body2)` for colliding body pairs until it returns `true`.
    /// `None` when the query is malformed.
    fn robot_robot(&self, r1: usize, q1: &Joints, r2: usize, q2: &Joints, m: f32, hit: &mut dyn FnMut(usize, usize) -> bool) -> Option<()> {
        if r1 == r2 {
            return None;
        }
        let (e1, e2) = (self.robots.get(r1)?, self.robots.get(r2)?);
        if !q1.iter().chain(q2).all(|v| v.is_finite()) {
            return None;
        }
        with_scratch(|s| {
            let [p1, p2] = s;
            p1.place(e1, q1);
            p2.place(e2, q2);
            let t12 = pair_frame(e1, e2);
            move_placement(p2, &t12);
            robot_pairs(self, (e1, p1), (e2, p2), m, &Inflation::NONE, &t12, all_pairs(e1.shapes.bodies.len(), e2.shapes.bodies.len()), hit);
        });
        Some(())
    }
}

/// Robot 2's base frame seen from robot 1's.
pub(crate) fn pair_frame(e1: &RobotEntry, e2: &RobotEntry) -> Frame {
    Frame::from_pose(&e1.base.inverse().mul(&e2.base))
}

/// What [`robot_pairs`] adds to the margin of each pair: `(f₁·d₁ + f₂·d₂)/2` with the
/// bodies' (pieces') displacements `d` along whole segments and the fractions `f` of
/// them the query covers (the swept query's rule, per body and piece instead of one
/// bound for the whole robot). Empty slices add nothing.
pub(crate) struct Inflation<'a> {
    /// Fraction of each robot's segment.
    pub fraction: [f32; 2],
    /// Per robot, each body's displacement bound along its whole segment (metres).
    pub body: [&'a [f32]; 2],
    /// Per robot, each piece's displacement bound along its whole segment (metres).
    pub piece: [&'a [f32]; 2],
}

impl Inflation<'_> {
    /// No inflation: the plain margin.
    pub const NONE: Inflation<'static> = Inflation { fraction: [0.0; 2], body: [&[], &[]], piece: [&[], &[]] };

    #[inline]
    fn of(&self, d: [&[f32]; 2], a: usize, b: usize) -> f32 {
        let at = |k: usize, i: usize| d[k].get(i).map_or(0.0, |v| v * self.fraction[k]);
        0.5 * (at(0, a) + at(1, b))
    }
}

/// Re-places robot `r` of a swept query only when its configuration changed (the
/// subdivision halves one segment at a time, so the other's middle repeats).
pub(crate) fn place_if_moved(p: &mut Placement, last: &mut Option<Joints>, e: &RobotEntry, q: &Joints, to_first: Option<&Frame>) {
    if last.as_ref() == Some(q) {
        return;
    }
    p.place(e, q);
    if let Some(t) = to_first {
        move_placement(p, t);
    }
    *last = Some(*q);
}

/// The body pairs of two robots a query still has to examine: bit `a·n₂ + b` for body
/// `a` of robot 1 and body `b` of robot 2 (`n₂` bodies). A pair proven clear for a pair
/// of sub-segments is clear for every pair of sub-segments inside them (their
/// configurations are among the proven ones), so the swept query's halves inherit what
/// is left. Robots with more than 128 body pairs are examined whole every time.
pub(crate) type PairMask = u128;

/// Every body pair of robots with `n1` and `n2` bodies.
pub(crate) fn all_pairs(n1: usize, n2: usize) -> PairMask {
    match n1 * n2 {
        n if n < 128 => (1u128 << n) - 1,
        _ => PairMask::MAX,
    }
}

/// The body pairs among `mask` that robots 1 and 2, placed (robot 2 already in robot
/// 1's base frame), are not proven to keep `m` plus each pair's inflation apart; 0 when
/// all are. Stops at the first pair not proven clear: it and the pairs after it stay in
/// the result (a later, finer test examines them).
#[allow(clippy::too_many_arguments)]
pub(crate) fn unproven_pairs(world: &World, e1: (&RobotEntry, &Placement), e2: (&RobotEntry, &Placement), m: f32, inflation: &Inflation<'_>, t12: &Frame, mask: PairMask) -> PairMask {
    robot_pairs(world, e1, e2, m, inflation, t12, mask, &mut |_, _| true)
}

/// True when robots 1 and 2, placed (robot 2 already in robot 1's base frame), keep `m`
/// apart over the body pairs of `mask`; stops at the first pair too close.
pub(crate) fn pairs_clear(world: &World, e1: (&RobotEntry, &Placement), e2: (&RobotEntry, &Placement), m: f32, t12: &Frame, mask: PairMask) -> bool {
    let mut found = false;
    robot_pairs(world, e1, e2, m, &Inflation::NONE, t12, mask, &mut |_, _| {
        found = true;
        true
    });
    !found
}

/// Re-expresses a placement's boxes in another frame (`t · boxes`).
fn move_placement(p: &mut Placement, t: &Frame) {
    for (obb, half) in p.obbs.iter_mut().zip(p.halves.iter_mut()) {
        *obb = obb.transformed(t);
        *half = obb.aabb_half();
    }
    for (c, h) in p.body_center.iter_mut().zip(p.body_half.iter_mut()) {
        // The bounds of a moved box: the moved box of the bounds, bounded again.
        let b = super::bounds::Obb { center: *c, axes: glam::Mat3::IDENTITY, half: *h }.transformed(t);
        *c = b.center;
        *h = b.aabb_half();
    }
}

/// Examines the body pairs of `mask` (all of them when the robots have more than 128
/// pairs) and calls `hit(body1, body2)` for each that is too close, until it returns
/// `true`; returns the pairs of `mask` not proven clear (those found too close and those
/// left unexamined).
#[allow(clippy::too_many_arguments)]
fn robot_pairs(
    world: &World,
    e1: (&RobotEntry, &Placement),
    e2: (&RobotEntry, &Placement),
    m0: f32,
    inflation: &Inflation<'_>,
    t12: &Frame,
    mask: PairMask,
    hit: &mut dyn FnMut(usize, usize) -> bool,
) -> PairMask {
    let (n1, n2) = (e1.0.shapes.bodies.len(), e2.0.shapes.bodies.len());
    if n1 * n2 > 128 {
        // Without a mask: all pairs (MAX) until every one has been proven clear (0).
        let mut unproven = 0;
        for a in 0..n1 {
            for b in 0..n2 {
                if !body_pair_clear(world, e1, e2, a, b, m0, inflation, t12) {
                    unproven = PairMask::MAX;
                    if hit(a, b) {
                        return unproven;
                    }
                }
            }
        }
        return unproven;
    }
    // Only the set bits, lowest first.
    let (mut left, mut todo) = (mask, mask);
    while todo != 0 {
        let k = todo.trailing_zeros() as usize;
        todo &= todo - 1;
        let (a, b) = (k / n2, k % n2);
        if body_pair_clear(world, e1, e2, a, b, m0, inflation, t12) {
            left &= !(1u128 << k);
        } else if hit(a, b) {
            break;
        }
    }
    left
}

/// True when body `a` of robot 1 and body `b` of robot 2 keep `m0` plus their
/// inflation apart: their bounding boxes first, then piece by piece.
#[allow(clippy::too_many_arguments)]
#[inline]
fn body_pair_clear(world: &World, (e1, p1): (&RobotEntry, &Placement), (e2, p2): (&RobotEntry, &Placement), a: usize, b: usize, m0: f32, inflation: &Inflation<'_>, t12: &Frame) -> bool {
    let mv = Vec3::splat(m0 + inflation.of(inflation.body, a, b));
    if !aabb_overlap(p1.body_center[a], p1.body_half[a] + mv, p2.body_center[b], p2.body_half[b]) {
        return true;
    }
    let (ba, bb) = (&e1.shapes.bodies[a], &e2.shapes.bodies[b]);
    for ka in ba.pieces.clone() {
        for kb in bb.pieces.clone() {
            let m = m0 + inflation.of(inflation.piece, ka, kb);
            let mv = Vec3::splat(m);
            if !aabb_overlap(p1.obbs[ka].center, p1.halves[ka] + mv, p2.obbs[kb].center, p2.halves[kb]) {
                continue;
            }
            let (pa, pb) = (&e1.shapes.pieces[ka], &e2.shapes.pieces[kb]);
            let frame_b = t12.mul(&p2.frames[bb.link]);
            let sa = Side { obb: &p1.obbs[ka], vol: &pa.vol, frame: Some(&p1.frames[ba.link]), shape: pa.shape.as_ref() };
            let sb = Side { obb: &p2.obbs[kb], vol: &pb.vol, frame: Some(&frame_b), shape: pb.shape.as_ref() };
            let touching = match pair_phase(&sa, &sb, m, !world.options.parry_narrow_phase) {
                Phase::Clear => false,
                Phase::Hit => true,
                Phase::Exact => world.exact(&sa, &sb, m, || (p1.piece_pose(e1, ka), frame_b.mul(&pb.local).to_parry())),
            };
            if touching {
                return false;
            }
        }
    }
    true
}
