//! The weld approach corridor: the one place where the gun tip may be inside an
//! obstacle.
//!
//! The corridor of a target is the solid cylinder about its approach axis (the target
//! frame's z axis, along which the tool arrives; see CONTRACT.md) of radius
//! `settings.approach_radius` `R`, from the depth `−R` (just past the target, inside the
//! part) to the depth `settings.approach_depth` `D` back along the axis (the depth of a
//! point `x` is `(p − x)·u`, with `p` the target's position and `u` its approach axis).
//!
//! The tip is a cylinder of radius `r` about the segment from the TCP to its back end.
//! A query that names targets (a segment's ends) clips that axis segment against each
//! corridor *shrunk by `r`* (radius `R − r`, depths `−R + r … D − r`): every tip point
//! over the clipped part lies in the corridor, and that part of the tip is exempt from
//! the obstacles. The rest of the tip, up to three pieces of the axis between and
//! around the clipped parts, is checked like every other piece, with the full safety
//! margin ([`TipRest`]).
//!
//! A segment meets a convex solid in one interval, here computed in closed form: a
//! linear slab (the depths) and a quadratic (the distance from the axis). The interval
//! moves continuously with the tip wherever the tip axis meets the inside of the shrunk
//! corridor, so what is checked changes continuously with the configuration: there is
//! no on/off switch that a sampling step could jump over. The only jumps are where the
//! axis just grazes the shrunk corridor's boundary (lies on its mantle or end face);
//! there the exempt part can only vanish, never appear, and the gun body's margin
//! (the full margin times [`TipRest::outside_share`]) can only rise: the set of
//! colliding configurations stays open, like every margin test. Between two checked
//! configurations at most a step apart, a tip point that was exempt at either stays
//! within a step of the corridor; every other point keeps the margin less a step.

use glam::DVec3;

/// The radius of the shrunk corridor is widened by this (metres; 1 µm), so that a tip on
/// the axis within rounding counts as on it when the corridor radius equals the tip's.
pub(crate) const CORRIDOR_TOL: f64 = 1e-6;

/// A target's approach axis in a robot's base frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct ApproachAxis {
    /// The target's position.
    pub point: DVec3,
    /// The unit approach direction (the target frame's z axis): into the part.
    pub axis: DVec3,
}

/// The size of every target's corridor (metres).
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct CorridorSize {
    /// `settings.approach_radius`.
    pub radius: f64,
    /// `settings.approach_depth`.
    pub depth: f64,
}

/// An interval `[lo, hi]` of the tip axis parameter `μ` (0 at the TCP, 1 at the tip's
/// back end).
pub(crate) type Span = (f64, f64);

/// The μ where the tip axis `tcp + μ·(back − tcp)`, `μ ∈ [0, 1]`, lies in `axis`'s
/// corridor of `size` shrunk by `tip_radius`; `None` when nowhere.
pub(crate) fn clip(tcp: DVec3, back: DVec3, tip_radius: f64, axis: &ApproachAxis, size: &CorridorSize) -> Option<Span> {
    let rho = size.radius - tip_radius + CORRIDOR_TOL;
    if rho <= 0.0 {
        return None;
    }
    let (u, w, d) = (axis.axis, tcp - axis.point, back - tcp);
    // The depth of the axis point at μ is s0 + μ·s1.
    let depth = within_linear(-w.dot(u), -d.dot(u), tip_radius - size.radius, size.depth - tip_radius)?;
    // Its distance from the approach axis: |w⊥ + μ·d⊥|² ≤ ρ².
    let (wp, dp) = (w - u * w.dot(u), d - u * d.dot(u));
    let radial = within_quadratic(dp.length_squared(), wp.dot(dp), wp.length_squared() - rho * rho, d.length_squared())?;
    let (lo, hi) = (depth.0.max(radial.0).max(0.0), depth.1.min(radial.1).min(1.0));
    (lo <= hi).then_some((lo, hi))
}

/// The μ with `lo ≤ s0 + μ·s1 ≤ hi` (unbounded ends as infinities).
fn within_linear(s0: f64, s1: f64, lo: f64, hi: f64) -> Option<Span> {
    if s1 == 0.0 {
        return (lo..=hi).contains(&s0).then_some((f64::NEG_INFINITY, f64::INFINITY));
    }
    let (a, b) = ((lo - s0) / s1, (hi - s0) / s1);
    Some((a.min(b), a.max(b)))
}

/// The μ with `a·μ² + 2b·μ + c ≤ 0`, `a ≥ 0`; `scale` is the size of `a` for a
/// segment across the axis (`a` below 1e-24 of it counts as 0: the tip along the axis).
fn within_quadratic(a: f64, b: f64, c: f64, scale: f64) -> Option<Span> {
    if a <= 1e-24 * scale {
        return (c <= 0.0).then_some((f64::NEG_INFINITY, f64::INFINITY));
    }
    let disc = b * b - a * c;
    if disc < 0.0 {
        return None;
    }
    // The stable form of the two roots (−b ± √disc) / a.
    let q = -(b + disc.sqrt().copysign(b));
    let (r1, r2) = if q == 0.0 { (0.0, 0.0) } else { (q / a, c / q) };
    Some((r1.min(r2), r1.max(r2)))
}

/// The parts of the tip checked against the obstacles: all of it, or what is left of
/// its axis `[0, 1]` outside the exempt spans (at most three pieces; fixed size, no
/// allocation).
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct TipRest {
    parts: [Span; 3],
    len: usize,
    whole: bool,
}

impl TipRest {
    /// The whole tip (no exempting target, or no corridor meets it).
    pub const WHOLE: TipRest = TipRest { parts: [(0.0, 1.0); 3], len: 1, whole: true };

    /// `[0, 1]` less the spans `exempt` (any order, may overlap).
    pub fn outside(exempt: [Option<Span>; 2]) -> TipRest {
        let mut spans: [Span; 2] = [(2.0, 2.0); 2];
        let mut n = 0;
        for s in exempt.into_iter().flatten() {
            spans[n] = s;
            n += 1;
        }
        if n == 0 {
            return TipRest::WHOLE;
        }
        if n == 2 && spans[1].0 < spans[0].0 {
            spans.swap(0, 1);
        }
        let mut rest = TipRest { parts: [(0.0, 0.0); 3], len: 0, whole: false };
        let mut from = 0.0f64;
        for &(lo, hi) in &spans[..n] {
            if lo > from {
                rest.push((from, lo));
            }
            from = from.max(hi);
        }
        if from < 1.0 {
            rest.push((from, 1.0));
        }
        rest
    }

    fn push(&mut self, s: Span) {
        self.parts[self.len] = s;
        self.len += 1;
    }

    /// True when the whole tip is checked, as it is without a corridor.
    pub fn is_whole(&self) -> bool {
        self.whole
    }

    /// The pieces of the axis to check (μ spans, each of positive length).
    pub fn parts(&self) -> &[Span] {
        &self.parts[..self.len]
    }

    /// The share of the tip's length outside the corridors (1 for the whole tip).
    pub fn outside_share(&self) -> f64 {
        self.parts().iter().map(|(lo, hi)| hi - lo).sum()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const SIZE: CorridorSize = CorridorSize { radius: 0.020, depth: 0.150 };
    /// A target at the origin approached along +z (the tool points up into a part
    /// above it): back along the axis is −z.
    const AXIS: ApproachAxis = ApproachAxis { point: DVec3::ZERO, axis: DVec3::Z };
    const R: f64 = 0.010;

    fn close(a: Option<Span>, b: Option<Span>) -> bool {
        match (a, b) {
            (None, None) => true,
            (Some(x), Some(y)) => (x.0 - y.0).abs() < 1e-9 && (x.1 - y.1).abs() < 1e-9,
            _ => false,
        }
    }

    #[test]
    fn a_tip_on_the_axis_at_the_target_is_inside() {
        let tcp = DVec3::ZERO;
        let back = DVec3::new(0.0, 0.0, -0.1);
        assert!(close(clip(tcp, back, R, &AXIS, &SIZE), Some((0.0, 1.0))));
        // 60 mm back: the shrunk corridor ends at depth 140 mm, μ = 0.8.
        let (tcp, back) = (DVec3::new(0.0, 0.0, -0.06), DVec3::new(0.0, 0.0, -0.16));
        assert!(close(clip(tcp, back, R, &AXIS, &SIZE), Some((0.0, 0.8))));
        // 30 mm past the target: the shrunk corridor starts at depth −10 mm, μ = 0.2.
        let (tcp, back) = (DVec3::new(0.0, 0.0, 0.03), DVec3::new(0.0, 0.0, -0.07));
        assert!(close(clip(tcp, back, R, &AXIS, &SIZE), Some((0.2, 1.0))));
    }

    #[test]
    fn a_tip_off_the_axis_is_inside_only_within_the_radius() {
        let at = |x: f64| clip(DVec3::new(x, 0.0, 0.0), DVec3::new(x, 0.0, -0.1), R, &AXIS, &SIZE);
        assert!(close(at(0.0099), Some((0.0, 1.0))));
        assert!(at(0.0101).is_none());
        // Tilted by 45° about y through the target: off the axis by μ·0.1·sin 45°, out
        // at 10 mm.
        let s = std::f64::consts::FRAC_1_SQRT_2;
        let c = clip(DVec3::ZERO, DVec3::new(0.1 * s, 0.0, -0.1 * s), R, &AXIS, &SIZE).unwrap();
        // (Within the 1 µm the corridor is widened by.)
        assert!((c.0).abs() < 1e-12 && (c.1 - 0.010 / (0.1 * s)).abs() < 1e-4, "{c:?}");
        // Across the axis, 50 mm back: inside over the middle 20 mm of its 100 mm.
        let c = clip(DVec3::new(-0.05, 0.0, -0.05), DVec3::new(0.05, 0.0, -0.05), R, &AXIS, &SIZE).unwrap();
        assert!((c.0 - 0.4).abs() < 1e-4 && (c.1 - 0.6).abs() < 1e-4, "{c:?}");
    }

    #[test]
    fn a_corridor_as_thin_as_the_tip_holds_only_a_tip_on_the_axis() {
        let thin = CorridorSize { radius: R, depth: 0.15 };
        assert!(clip(DVec3::ZERO, DVec3::new(0.0, 0.0, -0.1), R, &AXIS, &thin).is_some());
        assert!(clip(DVec3::new(1e-5, 0.0, 0.0), DVec3::new(1e-5, 0.0, -0.1), R, &AXIS, &thin).is_none());
    }

    #[test]
    fn the_rest_is_the_axis_outside_the_spans() {
        assert!(TipRest::outside([None, None]).is_whole());
        assert_eq!(TipRest::outside([Some((0.0, 1.0)), None]).parts(), &[]);
        assert_eq!(TipRest::outside([Some((0.0, 0.8)), None]).parts(), &[(0.8, 1.0)]);
        assert_eq!(TipRest::outside([Some((0.6, 0.7)), Some((0.2, 0.3))]).parts(), &[(0.0, 0.2), (0.3, 0.6), (0.7, 1.0)]);
        assert_eq!(TipRest::outside([Some((0.1, 0.5)), Some((0.4, 0.9))]).parts(), &[(0.0, 0.1), (0.9, 1.0)]);
        assert!(!TipRest::outside([Some((0.1, 0.5)), None]).is_whole());
    }
}
