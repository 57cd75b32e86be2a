//! A GJK proximity test specialised to the primitives of the hot path, in f32.
//!
//! The question is only "closer than `m`?", so the iteration stops as soon as a bound
//! decides it: the support point in the search direction gives a lower bound on the
//! distance (a separating plane), the current closest point of the simplex an upper
//! bound. Rounded shapes (capsule, ball) run on their core (segment, point) with the
//! radius added to `m`. Shapes are placed by their oriented box frames, which the
//! broad phase already has in the common frame, so no quaternion is built. When
//! neither bound decides (at the margin within rounding, or no convergence) the answer
//! is [`Verdict::Unknown`] and the caller asks parry.

use super::bounds::Obb;
use glam::Vec3;

/// The convex core of a primitive, in the frame of its bounding box (centre and axes
/// of [`Obb`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum Core {
    /// The box itself (half extents from the bounding box).
    Box,
    /// A cylinder along local axis `axis`.
    Cylinder { axis: usize, radius: f32, half_len: f32 },
    /// A segment along local axis `axis` (a capsule's core).
    Segment { axis: usize, half_len: f32 },
    /// The centre (a ball's core).
    Point,
}

/// A primitive for the test: its core and the radius around it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Prim {
    pub core: Core,
    pub radius: f32,
}

/// The answer of [`within`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Verdict {
    /// Farther apart than the margin.
    Clear,
    /// Closer than the margin (or intersecting).
    Hit,
    /// Not decided; ask an exact test.
    Unknown,
}

/// The support point of the core of `p`, placed by `o`, in direction `d`.
#[inline(always)]
fn support(p: &Prim, o: &Obb, d: Vec3) -> Vec3 {
    // The direction in the box frame (the axes are orthonormal columns).
    let l = Vec3::new(d.dot(o.axes.x_axis), d.dot(o.axes.y_axis), d.dot(o.axes.z_axis));
    let s = match p.core {
        Core::Box => o.half.copysign(l),
        Core::Cylinder { axis, radius, half_len } => {
            let e = Vec3::AXES[axis];
            let along = l.dot(e);
            let across = l - e * along;
            let n2 = across.length_squared();
            let rim = if n2 > 1e-30 { across * (radius / n2.sqrt()) } else { Vec3::ZERO };
            rim + e * half_len.copysign(along)
        }
        Core::Segment { axis, half_len } => {
            let e = Vec3::AXES[axis];
            e * half_len.copysign(l.dot(e))
        }
        Core::Point => Vec3::ZERO,
    };
    o.center + o.axes * s
}

const MAX_ITERATIONS: usize = 40;

/// Calls of [`lower_bound`] (tests only).
#[cfg(test)]
pub(crate) static LB_CALLS: std::sync::atomic::AtomicU64 = std::sync::atomic::AtomicU64::new(0);

/// GJK iterations run (tests only).
#[cfg(test)]
pub(crate) static ITERATIONS: std::sync::atomic::AtomicU64 = std::sync::atomic::AtomicU64::new(0);

/// Whether `a` (placed by `oa`) and `b` (placed by `ob`) are closer than `m ≥ 0`.
pub(crate) fn within(a: &Prim, oa: &Obb, b: &Prim, ob: &Obb, m: f32) -> Verdict {
    let m = m + a.radius + b.radius;
    let m2 = m * m;
    // The centres lie in the cores: their difference is a point of A − B.
    let mut v = oa.center - ob.center;
    let mut vv = v.length_squared();
    if vv < m2 || vv <= TOUCH2 {
        return Verdict::Hit;
    }
    let mut simplex = Simplex::default();
    for _ in 0..MAX_ITERATIONS {
        #[cfg(test)]
        ITERATIONS.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
        let w = support(a, oa, -v) - support(b, ob, v);
        let vw = v.dot(w);
        // Lower bound: every point x of A − B has x·v ≥ w·v.
        if vw > 0.0 && vw * vw > m2 * vv {
            return Verdict::Clear;
        }
        // No progress possible: the distance is |v| within rounding, and |v| ≥ m.
        if vv - vw <= 1e-5 * vv {
            return Verdict::Unknown;
        }
        if !simplex.push(w) {
            return Verdict::Unknown;
        }
        match simplex.closest() {
            None => return Verdict::Hit,
            Some(c) => {
                v = c;
                vv = v.length_squared();
            }
        }
        // Upper bound: v is a point of A − B.
        if vv < m2 || vv <= TOUCH2 {
            return Verdict::Hit;
        }
    }
    Verdict::Unknown
}

/// A lower bound on the distance of `a` (placed by `oa`) and `b` (placed by `ob`), and
/// the unit direction `n` of the separating plane it comes from: every point of `a`
/// lies at least the bound (plus the radii) further along `n` than every point of `b`
/// (the plane gap along `n`). 0 (and no direction) when they may touch. The iteration
/// stops once the bound reaches `want` (no more is needed), once it is within
/// [`LB_TOL_ABS`] + [`LB_TOL_REL`]·distance of the distance itself, or when GJK makes no
/// progress; the bound is valid wherever it stops (every point `x` of the Minkowski
/// difference has `x·v ≥ w·v` for the support point `w` in direction `−v`).
pub(crate) fn lower_bound(a: &Prim, oa: &Obb, b: &Prim, ob: &Obb, want: f32) -> (f32, Vec3) {
    #[cfg(test)]
    LB_CALLS.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
    let radii = a.radius + b.radius;
    let want = want + radii;
    let mut v = oa.center - ob.center;
    let mut vv = v.length_squared();
    if vv <= radii * radii || vv <= TOUCH2 {
        return (0.0, Vec3::ZERO);
    }
    let (mut lb, mut dir) = (0.0f32, Vec3::ZERO);
    let mut simplex = Simplex::default();
    for _ in 0..MAX_ITERATIONS {
        let w = support(a, oa, -v) - support(b, ob, v);
        let vw = v.dot(w);
        let norm = vv.sqrt();
        if vw > lb * norm {
            (lb, dir) = (vw / norm, v / norm);
        }
        // |v| is an upper bound on the distance of the cores.
        if lb >= want || norm - lb <= LB_TOL_ABS + LB_TOL_REL * norm || !simplex.push(w) {
            break;
        }
        match simplex.closest() {
            None => return (0.0, Vec3::ZERO),
            Some(c) => {
                v = c;
                vv = v.length_squared();
            }
        }
        if vv <= radii * radii || vv <= TOUCH2 {
            return (0.0, Vec3::ZERO);
        }
    }
    if lb > radii {
        (lb - radii, dir)
    } else {
        (0.0, Vec3::ZERO)
    }
}

/// The plane gap of `a` and `b` along the unit axis `u`, either way round: how far the
/// one lies beyond the other along `±u` (radii included; negative when their shadows on
/// the axis overlap). A lower bound on their distance when positive.
pub(crate) fn axis_gap(a: &Prim, oa: &Obb, b: &Prim, ob: &Obb, u: Vec3) -> f32 {
    // a beyond b along u: min over a of a·u less max over b of b·u.
    let ab = support(a, oa, -u).dot(u) - a.radius - support(b, ob, u).dot(u) - b.radius;
    let ba = -support(a, oa, u).dot(u) - a.radius + support(b, ob, -u).dot(u) - b.radius;
    ab.max(ba)
}

/// [`lower_bound`] stops when it is this close to the distance (metres) …
pub(crate) const LB_TOL_ABS: f32 = 5e-4;
/// … plus this share of the distance.
pub(crate) const LB_TOL_REL: f32 = 0.05;

/// Squared distance under which two shapes count as touching (1 µm).
const TOUCH2: f32 = 1e-12;

/// The simplex of GJK: up to four points of the Minkowski difference.
#[derive(Default)]
struct Simplex {
    p: [Vec3; 4],
    n: usize,
}

impl Simplex {
    /// Adds a point; `false` when it is (numerically) already there.
    fn push(&mut self, w: Vec3) -> bool {
        if self.p[..self.n].iter().any(|q| (*q - w).length_squared() <= 1e-14 * w.length_squared().max(1e-6)) {
            return false;
        }
        if self.n == 4 {
            return false;
        }
        self.p[self.n] = w;
        self.n += 1;
        true
    }

    /// Replaces the simplex by the smallest sub-simplex holding its point closest to
    /// the origin and returns that point; `None` when the origin is inside.
    fn closest(&mut self) -> Option<Vec3> {
        match self.n {
            1 => Some(self.p[0]),
            2 => {
                let (v, s) = segment(self.p[0], self.p[1]);
                self.set(s);
                Some(v)
            }
            3 => {
                let (v, s) = triangle(self.p[0], self.p[1], self.p[2]);
                self.set(s);
                Some(v)
            }
            _ => {
                let (v, s) = tetrahedron(self.p)?;
                self.set(s);
                Some(v)
            }
        }
    }

    fn set(&mut self, s: Sub) {
        self.p[..s.n].copy_from_slice(&s.p[..s.n]);
        self.n = s.n;
    }
}

/// A sub-simplex.
#[derive(Clone, Copy)]
struct Sub {
    p: [Vec3; 4],
    n: usize,
}

impl Sub {
    fn of(points: &[Vec3]) -> Sub {
        let mut p = [Vec3::ZERO; 4];
        p[..points.len()].copy_from_slice(points);
        Sub { p, n: points.len() }
    }
}

/// Closest point to the origin on segment `ab`.
fn segment(a: Vec3, b: Vec3) -> (Vec3, Sub) {
    let ab = b - a;
    let len2 = ab.length_squared();
    if len2 <= 1e-20 {
        return (a, Sub::of(&[a]));
    }
    let t = -a.dot(ab) / len2;
    if t <= 0.0 {
        (a, Sub::of(&[a]))
    } else if t >= 1.0 {
        (b, Sub::of(&[b]))
    } else {
        (a + ab * t, Sub::of(&[a, b]))
    }
}

/// Closest point to the origin on triangle `abc` (Voronoi regions, after Ericson,
/// Real-Time Collision Detection §5.1.5), with degenerate triangles handled by edges.
fn triangle(a: Vec3, b: Vec3, c: Vec3) -> (Vec3, Sub) {
    let ab = b - a;
    let ac = c - a;
    let d1 = -ab.dot(a);
    let d2 = -ac.dot(a);
    if d1 <= 0.0 && d2 <= 0.0 {
        return (a, Sub::of(&[a]));
    }
    let d3 = -ab.dot(b);
    let d4 = -ac.dot(b);
    if d3 >= 0.0 && d4 <= d3 {
        return (b, Sub::of(&[b]));
    }
    let vc = d1 * d4 - d3 * d2;
    if vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0 {
        let t = d1 / (d1 - d3);
        return (a + ab * t, Sub::of(&[a, b]));
    }
    let d5 = -ab.dot(c);
    let d6 = -ac.dot(c);
    if d6 >= 0.0 && d5 <= d6 {
        return (c, Sub::of(&[c]));
    }
    let vb = d5 * d2 - d1 * d6;
    if vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0 {
        let t = d2 / (d2 - d6);
        return (a + ac * t, Sub::of(&[a, c]));
    }
    let va = d3 * d6 - d5 * d4;
    if va <= 0.0 && d4 - d3 >= 0.0 && d5 - d6 >= 0.0 {
        let t = (d4 - d3) / ((d4 - d3) + (d5 - d6));
        return (b + (c - b) * t, Sub::of(&[b, c]));
    }
    let sum = va + vb + vc;
    let area2 = ab.cross(ac).length_squared();
    if sum.is_nan() || sum <= 0.0 || area2 <= 1e-12 * ab.length_squared() * ac.length_squared() {
        // Degenerate (collinear): the best of the edges.
        let mut best = segment(a, b);
        for cand in [segment(a, c), segment(b, c)] {
            if cand.0.length_squared() < best.0.length_squared() {
                best = cand;
            }
        }
        return best;
    }
    let v = vb / sum;
    let w = vc / sum;
    (a + ab * v + ac * w, Sub::of(&[a, b, c]))
}

/// Closest point to the origin on tetrahedron `p`; `None` when the origin is inside.
fn tetrahedron(p: [Vec3; 4]) -> Option<(Vec3, Sub)> {
    let [a, b, c, d] = p;
    let vol = (b - a).dot((c - a).cross(d - a));
    let scale = (b - a).length() * (c - a).length() * (d - a).length();
    let degenerate = vol.abs() <= 1e-6 * scale;
    // Faces with the opposite vertex: the origin is outside a face when it lies on the
    // other side of the face's plane from that vertex.
    let faces = [(a, b, c, d), (a, c, d, b), (a, d, b, c), (b, d, c, a)];
    let mut best: Option<(Vec3, Sub)> = None;
    let mut outside_any = false;
    for (x, y, z, opp) in faces {
        let n = (y - x).cross(z - x);
        let so = -x.dot(n);
        let sd = (opp - x).dot(n);
        let outside = degenerate || so * sd < 0.0 || (so != 0.0 && sd == 0.0);
        if !outside {
            continue;
        }
        outside_any = true;
        let cand = triangle(x, y, z);
        if best.as_ref().is_none_or(|b| cand.0.length_squared() < b.0.length_squared()) {
            best = Some(cand);
        }
    }
    if !outside_any {
        return None;
    }
    best
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::{Mat3, Quat};
    use parry3d::math::Pose as PPose;
    use parry3d::query::{closest_points, ClosestPoints};
    use parry3d::shape::{Ball, Capsule, Cuboid, Cylinder, SharedShape};
    use rand::{RngExt, SeedableRng};

    /// A random primitive as (prim, half extents of its box, parry shape, parry frame in
    /// the box frame).
    fn random_prim(rng: &mut rand::rngs::StdRng) -> (Prim, Vec3, SharedShape, Mat3) {
        let r = rng.random_range(0.02f32..0.3);
        let hl = rng.random_range(0.02f32..0.6);
        match rng.random_range(0..4) {
            0 => {
                let h = Vec3::new(rng.random_range(0.01..0.5), rng.random_range(0.01..0.5), rng.random_range(0.005..0.5));
                (Prim { core: Core::Box, radius: 0.0 }, h, SharedShape::new(Cuboid::new(h)), Mat3::IDENTITY)
            }
            1 => (
                Prim { core: Core::Cylinder { axis: 2, radius: r, half_len: hl }, radius: 0.0 },
                Vec3::new(r, r, hl),
                SharedShape::new(Cylinder::new(hl, r)),
                Mat3::from_rotation_x(std::f32::consts::FRAC_PI_2),
            ),
            2 => (Prim { core: Core::Segment { axis: 2, half_len: hl }, radius: r }, Vec3::new(r, r, hl + r), SharedShape::new(Capsule::new_z(hl, r)), Mat3::IDENTITY),
            _ => (Prim { core: Core::Point, radius: r }, Vec3::splat(r), SharedShape::new(Ball::new(r)), Mat3::IDENTITY),
        }
    }

    /// A random primitive turned at random and placed within `±spread` of the origin:
    /// the primitive, its box, the parry shape and the parry shape's pose.
    fn random_placed(rng: &mut rand::rngs::StdRng, spread: f32) -> (Prim, Obb, SharedShape, PPose) {
        let (p, half, shape, local) = random_prim(rng);
        let q = Quat::from_euler(glam::EulerRot::XYZ, rng.random_range(-3.2..3.2), rng.random_range(-3.2..3.2), rng.random_range(-3.2..3.2));
        let c = Vec3::new(rng.random_range(-spread..spread), rng.random_range(-spread..spread), rng.random_range(-spread..spread));
        (p, Obb { center: c, axes: Mat3::from_quat(q), half }, shape, PPose::from_parts(c, (q * Quat::from_mat3(&local)).normalize()))
    }

    /// Support of a primitive in f64 (the oracle's own, written out separately).
    fn support64(p: &Prim, o: &Obb, d: glam::DVec3) -> glam::DVec3 {
        let axes = o.axes.as_dmat3();
        let l = axes.transpose() * d;
        let sg = |x: f64| if x >= 0.0 { 1.0 } else { -1.0 };
        let h = o.half.as_dvec3();
        let (s, radius) = match p.core {
            Core::Box => (glam::DVec3::new(sg(l.x) * h.x, sg(l.y) * h.y, sg(l.z) * h.z), 0.0),
            Core::Cylinder { axis, radius, half_len } => {
                let mut a = l;
                a[axis] = 0.0;
                let mut s = if a.length() > 0.0 { a * (radius as f64 / a.length()) } else { glam::DVec3::ZERO };
                s[axis] = sg(l[axis]) * half_len as f64;
                (s, 0.0)
            }
            Core::Segment { axis, half_len } => {
                let mut s = glam::DVec3::ZERO;
                s[axis] = sg(l[axis]) * half_len as f64;
                (s, p.radius as f64)
            }
            Core::Point => (glam::DVec3::ZERO, p.radius as f64),
        };
        // The rounded shape's support: the core's plus the radius along d.
        o.center.as_dvec3() + axes * s + d.normalize_or_zero() * radius
    }

    /// Rigorous bounds `[lo, hi]` on the distance of two shapes (Frank–Wolfe on the
    /// Minkowski difference, f64): `hi` is the norm of a point of A − B, `lo` the gap
    /// of a separating plane.
    fn oracle(pa: &Prim, oa: &Obb, pb: &Prim, ob: &Obb) -> (f64, f64) {
        let mut x = oa.center.as_dvec3() - ob.center.as_dvec3();
        let mut lo = 0.0f64;
        for _ in 0..400_000 {
            let w = support64(pa, oa, -x) - support64(pb, ob, x);
            let hi = x.length();
            if hi < 1e-12 {
                return (0.0, 0.0);
            }
            lo = lo.max(x.dot(w) / hi);
            if hi - lo < 1e-7 {
                break;
            }
            let dwx = w - x;
            let g = (-x.dot(dwx) / dwx.length_squared()).clamp(0.0, 1.0);
            x += dwx * g;
        }
        (lo.max(0.0), x.length())
    }

    #[test]
    fn agrees_with_an_exact_oracle_on_random_pairs() {
        let mut rng = rand::rngs::StdRng::seed_from_u64(7);
        let mut unknown = 0;
        let mut counts = [0usize; 2];
        let (mut parry_disagrees, mut parry_wrong) = (0, 0);
        let n = 20_000;
        for k in 0..n {
            let (pa, oa, sa, ppa) = random_placed(&mut rng, 0.5);
            let (pb, ob, sb, ppb) = random_placed(&mut rng, 0.5);
            let m = if rng.random_range(0..3) == 0 { 0.0 } else { rng.random_range(0.0f32..0.1) };
            let parry_hit = if m > 0.0 {
                !matches!(closest_points(&ppa, sa.as_ref(), &ppb, sb.as_ref(), m).unwrap(), ClosestPoints::Disjoint)
            } else {
                parry3d::query::intersection_test(&ppa, sa.as_ref(), &ppb, sb.as_ref()).unwrap().intersecting
            };
            let verdict = within(&pa, &oa, &pb, &ob, m);
            if verdict == Verdict::Unknown {
                unknown += 1;
                continue;
            }
            let hit = verdict == Verdict::Hit;
            counts[hit as usize] += 1;
            if hit != parry_hit || k % 50 == 0 {
                let (lo, hi) = oracle(&pa, &oa, &pb, &ob);
                let m = m as f64;
                let tol = 2e-5;
                if hit {
                    assert!(lo <= m + tol, "GJK says hit, the oracle proves distance ≥ {lo} > {m}: {pa:?} {oa:?} / {pb:?} {ob:?}");
                } else {
                    assert!(hi >= m - tol, "GJK says clear, the oracle proves distance ≤ {hi} < {m}: {pa:?} {oa:?} / {pb:?} {ob:?}");
                }
                if hit != parry_hit {
                    parry_disagrees += 1;
                    if (parry_hit && lo > m + tol) || (!parry_hit && hi < m - tol) {
                        parry_wrong += 1;
                    }
                }
            }
        }
        println!("{n} pairs: {counts:?} clear/hit, {unknown} undecided; parry disagrees on {parry_disagrees}, proven wrong on {parry_wrong}");
        assert!(unknown < n / 200, "{unknown} undecided of {n}");
        assert!(counts[0] > n / 10 && counts[1] > n / 10, "{counts:?}");
    }

    /// The bound is a plane gap (checked with exact f64 supports, which proves it a lower
    /// bound on the distance), and within GJK's tolerance of the distance (an exact
    /// oracle, on a share of the pairs).
    #[test]
    fn lower_bound_is_a_plane_gap_close_to_the_distance() {
        let mut rng = rand::rngs::StdRng::seed_from_u64(9);
        let (mut zero, mut tight) = (0, 0);
        let n = 4_000;
        for k in 0..n {
            let (pa, oa, _, _) = random_placed(&mut rng, 0.8);
            let (pb, ob, _, _) = random_placed(&mut rng, 0.8);
            let want = if k % 4 == 0 { rng.random_range(0.0f32..0.2) } else { f32::INFINITY };
            let (lb, dir) = lower_bound(&pa, &oa, &pb, &ob, want);
            if lb == 0.0 {
                zero += 1;
                continue;
            }
            // The plane gap along n: min of a·n less max of b·n (radii included).
            let d = dir.as_dvec3();
            let gap = support64(&pa, &oa, -d).dot(d) - support64(&pb, &ob, d).dot(d);
            assert!((dir.length() - 1.0).abs() < 1e-4 && gap >= lb as f64 - 2e-5, "plane gap {gap} below the bound {lb}: {pa:?} {oa:?} / {pb:?} {ob:?}");
            // The gap along an axis is a plane gap too.
            let u = Vec3::new(rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0)).normalize();
            let g = axis_gap(&pa, &oa, &pb, &ob, u) as f64;
            let ud = u.as_dvec3();
            let exact = (support64(&pa, &oa, -ud).dot(ud) - support64(&pb, &ob, ud).dot(ud)).max(support64(&pb, &ob, -ud).dot(ud) - support64(&pa, &oa, ud).dot(ud));
            assert!((g - exact).abs() < 2e-5, "axis gap {g}, exact {exact}");
            if want.is_infinite() && k % 20 == 1 {
                let (lo, _) = oracle(&pa, &oa, &pb, &ob);
                // GJK stops within its tolerance of the distance of the cores (radii added).
                let tol = (LB_TOL_ABS + LB_TOL_REL * (lo as f32 + pa.radius + pb.radius)) as f64 + 2e-5;
                assert!(lb as f64 >= lo - tol, "lower bound {lb} far below the distance {lo}");
                tight += 1;
            }
        }
        println!("{n} pairs: {zero} zero, {tight} checked against the oracle");
        assert!(zero < n / 2 && tight > 50);
    }

    #[test]
    fn simple_cases() {
        let unit = Obb { center: Vec3::ZERO, axes: Mat3::IDENTITY, half: Vec3::splat(0.5) };
        let bx = Prim { core: Core::Box, radius: 0.0 };
        let other = Obb { center: Vec3::new(1.3, 0.0, 0.0), ..unit };
        assert_eq!(within(&bx, &unit, &bx, &other, 0.29), Verdict::Clear);
        assert_eq!(within(&bx, &unit, &bx, &other, 0.31), Verdict::Hit);
        let ball = Prim { core: Core::Point, radius: 0.2 };
        let at = |x: f32, y: f32, z: f32| Obb { center: Vec3::new(x, y, z), axes: Mat3::IDENTITY, half: Vec3::splat(0.2) };
        // A ball off a box corner: distance √3·0.1 − 0.2 + ... = |(0.6,0.6,0.6) − (0.5,0.5,0.5)| − 0.2 < 0.
        assert_eq!(within(&bx, &unit, &ball, &at(0.6, 0.6, 0.6), 0.0), Verdict::Hit);
        assert_eq!(within(&bx, &unit, &ball, &at(0.7, 0.7, 0.7), 0.1), Verdict::Clear, "0.346 − 0.2 = 0.146 > 0.1");
        assert_eq!(within(&bx, &unit, &ball, &at(0.0, 0.0, 0.0), 0.0), Verdict::Hit);
    }
}
