//! The segment query: is the straight joint-space segment `a → b` clear?
//! ([`World::segment_valid`], [`World::segment_check`]).
//!
//! Resolution rule: the segment is cut into `n` equal steps with
//! `n = ceil(Σ_j r_j·|b_j − a_j| / resolution)`, where `r_j` bounds the distance of any
//! robot point distal to joint `j` (tool included) from that joint's axis
//! ([`World::joint_reach`]). A point moves at most `Σ_j r_j·|Δq_j|` for a joint step
//! `Δq`, so between two consecutive checked configurations no point of the robot
//! moves more than `resolution` (10 mm by default, below the default 50 mm margin).
//!
//! Order (OMPL's discrete motion validator): the start `a` is assumed valid and is not
//! checked; the end `b` is checked first, then the interior configurations
//! `a + (b − a)·i/n` coarse to fine by dyadic bisection (`i` = odd multiples of
//! `2^L`, `2^(L−1)`, …, 1), stopping at the first collision. That is
//! [`World::segment_check_dense`]; [`World::segment_check`] gives the same answer from
//! far fewer configurations by certifying whole stretches of the grid at once
//! (`certify.rs`).

use super::certify::grid_point;
use super::config::FirstHit;
use super::world::with_scratch;
use super::World;
use crate::geom::Joints;

/// The most steps a segment may be cut into; a longer one is reported invalid (it
/// cannot come from joints within any real robot's limits).
pub const MAX_SEGMENT_STEPS: usize = 1 << 24;

/// The outcome of checking one segment.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SegmentReport {
    /// No checked configuration collides.
    pub valid: bool,
    /// Configurations checked (the end, then interior ones until the first collision).
    pub checks: usize,
    /// The number of equal steps `n` the segment is cut into (`n` configurations,
    /// `i = 1..=n`, would be checked for a valid segment).
    pub steps: usize,
    /// Where the collision found lies, as the fraction `i/n` along the segment.
    pub first_collision: Option<f64>,
}

impl World {
    /// `Σ_j r_j·|b_j − a_j|`: a bound (metres) on how far any point of robot `robot`
    /// (tool included) moves along the segment `a → b`; infinite for an unknown robot
    /// or non-finite joints.
    pub fn displacement_bound(&self, robot: usize, a: &Joints, b: &Joints) -> f64 {
        let Some(r) = self.robots.get(robot) else { return f64::INFINITY };
        let d = reach_displacement(&r.shapes.joint_reach, a, b);
        if d.is_finite() {
            d
        } else {
            f64::INFINITY
        }
    }

    /// The number of equal steps `n ≥ 1` the segment `a → b` is cut into so that no
    /// point of the robot moves more than the resolution per step.
    pub fn segment_steps(&self, robot: usize, a: &Joints, b: &Joints) -> usize {
        let d = self.displacement_bound(robot, a, b);
        let n = (d / self.options.resolution).ceil();
        if n.is_finite() {
            (n as usize).max(1)
        } else {
            usize::MAX
        }
    }

    /// True when the straight joint-space segment `a → b` of robot `robot` is clear at
    /// the resolution of the module rule (`a` itself assumed valid, not checked).
    /// `exempt`: targets whose approach corridors apply at every configuration of the
    /// segment: the targets at `a` and at `b`, and no other (see the module docs of
    /// `collide` and [`World::config_valid`]).
    pub fn segment_valid(&self, robot: usize, a: &Joints, b: &Joints, exempt: [Option<usize>; 2]) -> bool {
        self.segment_check(robot, a, b, exempt).valid
    }

    /// [`World::segment_valid`] with the number of configurations evaluated and where it
    /// failed. The segment is certified in stretches from clearance bounds
    /// (conservative advancement; the rules are in the module docs of `collide`): the answer of
    /// [`World::segment_check_dense`], with far fewer configurations.
    pub fn segment_check(&self, robot: usize, a: &Joints, b: &Joints, exempt: [Option<usize>; 2]) -> SegmentReport {
        if let Some(r) = self.robots.get(robot) {
            if a.iter().chain(b).all(|v| v.is_finite()) {
                let n = self.segment_steps(robot, a, b);
                if n <= MAX_SEGMENT_STEPS {
                    if let Some(report) = self.certify(r, a, b, n, exempt) {
                        return report;
                    }
                }
            }
        }
        self.segment_check_dense(robot, a, b, exempt)
    }

    /// The fixed-step check: every grid configuration `a + (b − a)·i/n`, `i = 1..=n`, of
    /// the resolution rule in the module's order, up to the first collision.
    pub fn segment_check_dense(&self, robot: usize, a: &Joints, b: &Joints, exempt: [Option<usize>; 2]) -> SegmentReport {
        let invalid = SegmentReport { valid: false, checks: 0, steps: 0, first_collision: Some(1.0) };
        let Some(r) = self.robots.get(robot) else { return invalid };
        if !a.iter().chain(b).all(|v| v.is_finite()) {
            return invalid;
        }
        let n = self.segment_steps(robot, a, b);
        if n > MAX_SEGMENT_STEPS {
            return SegmentReport { steps: n, ..invalid };
        }
        let mut checks = 0usize;
        let mut first_collision = None;
        with_scratch(|s| {
            let place = &mut s[0];
            for i in SegmentOrder::new(n) {
                place.place(r, &grid_point(a, b, i, n));
                checks += 1;
                let mut sink = FirstHit::default();
                self.check_placed(r, place, exempt, &mut sink);
                if sink.found {
                    first_collision = Some(i as f64 / n as f64);
                    break;
                }
            }
        });
        self.count(checks as u64);
        SegmentReport { valid: first_collision.is_none(), checks, steps: n, first_collision }
    }
}

/// The order in which a segment of `n` steps is checked: `n` (the end), then
/// `1..n` coarse to fine (odd multiples of decreasing powers of two).
#[derive(Clone, Debug)]
pub struct SegmentOrder {
    n: usize,
    stride: usize,
    next: usize,
    end_done: bool,
}

impl SegmentOrder {
    /// The order for `n ≥ 1` steps (`n = 0` yields nothing).
    pub fn new(n: usize) -> SegmentOrder {
        let stride = if n <= 1 { 0 } else { (n - 1).checked_next_power_of_two().map_or(1 << (usize::BITS - 1), |p| if p > n - 1 { p / 2 } else { p }) };
        SegmentOrder { n, stride, next: stride, end_done: n == 0 }
    }
}

impl Iterator for SegmentOrder {
    type Item = usize;
    fn next(&mut self) -> Option<usize> {
        if !self.end_done {
            self.end_done = true;
            return Some(self.n);
        }
        while self.stride > 0 {
            if self.next < self.n {
                let i = self.next;
                self.next += 2 * self.stride;
                return Some(i);
            }
            self.stride /= 2;
            self.next = self.stride;
        }
        None
    }
}

/// `Σ_j r_j·|b_j − a_j|`: how far a point at most `r_j` from each joint axis `j` (distal
/// to it) moves along the joint segment `a → b` (metres).
pub(crate) fn reach_displacement(reach: &[f64; 6], a: &Joints, b: &Joints) -> f64 {
    (0..6).map(|j| reach[j] * (b[j] - a[j]).abs()).sum()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn order_visits_every_step_once_end_first() {
        for n in 1..200 {
            let order: Vec<usize> = SegmentOrder::new(n).collect();
            assert_eq!(order[0], n);
            let mut sorted = order.clone();
            sorted.sort_unstable();
            assert_eq!(sorted, (1..=n).collect::<Vec<_>>(), "n = {n}");
        }
        assert_eq!(SegmentOrder::new(8).collect::<Vec<_>>(), vec![8, 4, 2, 6, 1, 3, 5, 7]);
        assert_eq!(SegmentOrder::new(0).count(), 0);
    }
}
