//! Analytic inverse kinematics for ortho-parallel arms with a spherical wrist (OPW).
//!
//! The geometry and the shoulder/elbow equations follow Brandstötter, Angerer and
//! Hofbaur, "An Analytical Solution of the Inverse Kinematics Problem of Industrial
//! Serial Manipulators with an Ortho-parallel Basis and a Spherical Wrist" (2014).
//! The wrist is solved from the residual rotation `R36 = (Rz(θ1)·Ry(θ2+θ3))ᵀ·R` as a
//! Z-Y-Z decomposition, with θ6 taken from what θ4 and θ5 leave over, so every
//! returned solution reproduces the orientation even at and near the wrist
//! singularity (θ5 = 0), where θ4 is set to 0 and θ6 carries the whole roll.
//!
//! Convention: `θ = q·sign − offset` maps URDF joints `q` to OPW joints `θ`.
//! All solutions within the joint limits are returned, every extra turn (±360°) of
//! any joint whose range allows it included, duplicates removed. Nothing here
//! allocates once the output vector has grown to its working size.

use crate::geom::{atan2, Joints, Pose};
use glam::{DMat3, DVec3};
use std::f64::consts::{PI, TAU};

/// Two solutions closer than this (max |Δq|, radians) are the same solution.
pub const DEDUP_TOLERANCE: f64 = 1e-7;
/// Joint values this far outside a limit (radians) still count as inside (rounding).
pub const LIMIT_SLACK: f64 = 1e-9;
/// `|sin θ5|` below this is treated as the wrist singularity.
const WRIST_SINGULAR: f64 = 1e-12;

/// The seven OPW lengths (metres) and the joint offset/sign convention.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct OpwParameters {
    /// Horizontal offset of J2 from the J1 axis.
    pub a1: f64,
    /// Offset of the forearm (J4 axis) from J3, perpendicular to the upper arm.
    pub a2: f64,
    /// Lateral offset of the arm plane from the J1 axis.
    pub b: f64,
    /// Height of J2 above the base.
    pub c1: f64,
    /// Upper arm length (J2 to J3).
    pub c2: f64,
    /// Forearm length (J3 to the wrist centre, along the J4 axis).
    pub c3: f64,
    /// Wrist centre to flange.
    pub c4: f64,
    /// Joint offsets in radians: `θ = q·sign − offset`.
    pub offsets: [f64; 6],
    /// Joint sign corrections, each +1 or −1.
    pub signs: [f64; 6],
}

impl OpwParameters {
    /// Checks that every number is finite, the lengths that must be positive are, and the
    /// signs are ±1. Returns a description of the first problem.
    pub fn validate(&self) -> Result<(), String> {
        let lengths = [("a1", self.a1), ("a2", self.a2), ("b", self.b), ("c1", self.c1), ("c2", self.c2), ("c3", self.c3), ("c4", self.c4)];
        for (name, v) in lengths {
            if !v.is_finite() {
                return Err(format!("opw.{name} is not a finite number"));
            }
        }
        if self.c2 <= 0.0 {
            return Err("opw.c2 (upper arm length) must be positive".into());
        }
        if self.a2.hypot(self.c3) <= 0.0 {
            return Err("opw.a2 and opw.c3 cannot both be zero".into());
        }
        for (i, o) in self.offsets.iter().enumerate() {
            if !o.is_finite() {
                return Err(format!("opw.offsets[{i}] is not a finite number"));
            }
        }
        for (i, s) in self.signs.iter().enumerate() {
            if *s != 1.0 && *s != -1.0 {
                return Err(format!("opw.signs[{i}] must be 1 or -1, got {s}"));
            }
        }
        Ok(())
    }
}

/// A ready-to-use OPW solver: parameters, joint limits and precomputed constants.
#[derive(Clone, Debug)]
pub struct OpwSolver {
    params: OpwParameters,
    lower: [f64; 6],
    upper: [f64; 6],
    /// `atan2(a2, c3)`.
    psi3: f64,
    /// `a2² + c3²`.
    k2: f64,
    /// `sqrt(k2)`.
    k: f64,
    /// Per joint, the multiples of 2π that can bring a value in (−π, π] within limits.
    turns: [[f64; MAX_TURNS]; 6],
    /// How many of `turns` are in use per joint.
    n_turns: [usize; 6],
}

/// At most this many turn variants per joint (a range of up to ±540°).
const MAX_TURNS: usize = 3;

impl OpwSolver {
    /// A solver for `params` with joint limits `lower..=upper` (URDF convention, radians).
    pub fn new(params: OpwParameters, lower: [f64; 6], upper: [f64; 6]) -> Self {
        let k2 = params.a2 * params.a2 + params.c3 * params.c3;
        let mut turns = [[0.0; MAX_TURNS]; 6];
        let mut n_turns = [0usize; 6];
        for i in 0..6 {
            // v = q + 2πk with q ∈ (−π, π] can reach [lower, upper] only for these k.
            let k_min = ((lower[i] - PI) / TAU).ceil() as i64;
            let k_max = ((upper[i] + PI) / TAU).floor() as i64;
            for k in k_min..=k_max {
                if n_turns[i] < MAX_TURNS {
                    turns[i][n_turns[i]] = k as f64 * TAU;
                    n_turns[i] += 1;
                }
            }
        }
        Self { params, lower, upper, psi3: params.a2.atan2(params.c3), k2, k: k2.sqrt(), turns, n_turns }
    }

    /// The parameters.
    pub fn params(&self) -> &OpwParameters {
        &self.params
    }

    /// Flange pose in the base frame for URDF joints `q`.
    pub fn forward(&self, q: &Joints) -> Pose {
        let p = &self.params;
        let t: [f64; 6] = std::array::from_fn(|i| q[i] * p.signs[i] - p.offsets[i]);
        let (s1, c1) = t[0].sin_cos();
        let (s2, c2) = t[1].sin_cos();
        let (s23p, c23p) = (t[1] + t[2] + self.psi3).sin_cos();
        let cx1 = p.c2 * s2 + self.k * s23p + p.a1;
        let cy1 = p.b;
        let cz1 = p.c2 * c2 + self.k * c23p;
        let centre = DVec3::new(cx1 * c1 - cy1 * s1, cx1 * s1 + cy1 * c1, cz1 + p.c1);
        let r0c = DMat3::from_rotation_z(t[0]) * DMat3::from_rotation_y(t[1] + t[2]);
        let rce = DMat3::from_rotation_z(t[3]) * DMat3::from_rotation_y(t[4]) * DMat3::from_rotation_z(t[5]);
        let r = r0c * rce;
        Pose::new(r, centre + p.c4 * r.z_axis)
    }

    /// All IK solutions for the flange pose `pose` (base frame), within limits, every
    /// extra turn included, deduplicated, written to `out` (cleared first).
    /// A pose out of reach gives no solution; nothing here fails or panics.
    pub fn inverse(&self, pose: &Pose, out: &mut Vec<Joints>) {
        out.clear();
        let mut arm = [[0.0f64; 6]; 8];
        let n = self.inverse_branches(pose, &mut arm);
        for i in 0..n {
            // Turn variants of distinct principal solutions are distinct, so duplicates
            // only need removing among the (at most eight) principal ones, modulo 2π.
            if arm[..i].iter().any(|o| same_angles(o, &arm[i])) {
                continue;
            }
            self.push_turns(&arm[i], out);
        }
    }

    /// The up to eight principal OPW branches as URDF joints wrapped to (−π, π], before
    /// limits. Returns how many are valid (unreachable shoulder/elbow branches are left out).
    pub fn inverse_branches(&self, pose: &Pose, out: &mut [Joints; 8]) -> usize {
        let p = &self.params;
        let r = &pose.rotation;
        let ez = r.z_axis;
        let c = pose.translation - p.c4 * ez;
        if !c.is_finite() || !r.is_finite() {
            return 0;
        }
        let rxy2 = c.x * c.x + c.y * c.y;
        let under = rxy2 - p.b * p.b;
        if under < 0.0 {
            return 0;
        }
        let nx1 = under.sqrt() - p.a1;
        let dz = c.z - p.c1;
        let s1_2 = nx1 * nx1 + dz * dz;
        let nx2 = nx1 + 2.0 * p.a1;
        let s2_2 = nx2 * nx2 + dz * dz;
        let s1 = s1_2.sqrt();
        let s2 = s2_2.sqrt();
        let c2 = p.c2;
        // Sines and cosines come from the lengths themselves (no trig calls): θ1 is
        // base ∓ lateral, and θ2 + θ3 = γ ± (β − α) by the addition formulas.
        let rho = rxy2.sqrt();
        let (sb, cb) = if rho > 0.0 { (c.y / rho, c.x / rho) } else { (0.0, 1.0) };
        let (sl, cl) = if rho > 0.0 { (p.b / rho, under.sqrt() / rho) } else { (0.0, 1.0) };
        let base_angle = atan2(c.y, c.x);
        let lateral = if p.b == 0.0 { 0.0 } else { atan2(p.b, nx1 + p.a1) };
        let theta1 = [(base_angle - lateral, sb * cl - cb * sl, cb * cl + sb * sl), (base_angle + lateral - PI, -(sb * cl + cb * sl), -(cb * cl - sb * sl))];
        let (spsi, cpsi) = (p.a2 / self.k, p.c3 / self.k);

        let mut count = 0;
        for (side, (s, s_2)) in [(0usize, (s1, s1_2)), (1, (s2, s2_2))] {
            // Law of cosines: the shoulder angle α and the elbow angle β of this side.
            let Some((alpha, sa, ca)) = acos_checked((s_2 + c2 * c2 - self.k2) / (2.0 * s * c2)) else { continue };
            let Some((beta, sbt, cbt)) = acos_checked((s_2 - c2 * c2 - self.k2) / (2.0 * c2 * self.k)) else { continue };
            let (t1, st1, ct1) = theta1[side];
            // φ: direction of the wrist centre seen from J2 (front), mirrored for the back.
            let (phi, sphi, cphi) = if side == 0 { (atan2(nx1, dz), nx1 / s, dz / s) } else { (-atan2(nx2, dz), -nx2 / s, dz / s) };
            // γ = φ − ψ3 and δ = β − α.
            let (sg, cg) = (sphi * cpsi - cphi * spsi, cphi * cpsi + sphi * spsi);
            let (sd, cd) = (sbt * ca - cbt * sa, cbt * ca + sbt * sa);
            // Residual rotation seen from the forearm: Rz(-θ1)·R, then Ry(-θ23).
            let m = rz_t_mul(st1, ct1, r);
            for elbow in [1.0, -1.0] {
                let t2 = phi - elbow * alpha;
                let t3 = elbow * beta - self.psi3;
                let (s23, c23) = (sg * cd + elbow * cg * sd, cg * cd - elbow * sg * sd);
                let w = ry_t_mul(s23, c23, &m);
                // Z-Y-Z of the wrist: third column (c4 s5, s4 s5, c5).
                let (x, y, z) = (w.z_axis.x, w.z_axis.y, w.z_axis.z);
                let s5 = (x * x + y * y).sqrt();
                let t5 = atan2(s5, z);
                let (st4, ct4, t4) = if s5 > WRIST_SINGULAR { (y / s5, x / s5, atan2(y, x)) } else { (0.0, 1.0, 0.0) };
                // θ6 from what is left: Ry(-θ5)·Rz(-θ4)·W = Rz(θ6).
                let n00 = ct4 * w.x_axis.x + st4 * w.x_axis.y;
                let n10 = -st4 * w.x_axis.x + ct4 * w.x_axis.y;
                let n20 = w.x_axis.z;
                let m00 = z * n00 - s5 * n20;
                let t6 = atan2(n10, m00);
                for flip in [false, true] {
                    let th = if flip { [t1, t2, t3, t4 + PI, -t5, t6 + PI] } else { [t1, t2, t3, t4, t5, t6] };
                    let sol = &mut out[count];
                    for i in 0..6 {
                        sol[i] = crate::geom::wrap_angle((th[i] + p.offsets[i]) * p.signs[i]);
                    }
                    count += 1;
                }
            }
        }
        count
    }

    /// Appends every copy of `q` (turns of ±2π per joint) that lies within the limits.
    /// `q` is wrapped to (−π, π], so the candidate turns per joint are precomputed.
    fn push_turns(&self, q: &Joints, out: &mut Vec<Joints>) {
        let mut vals = [[0.0f64; MAX_TURNS]; 6];
        let mut lens = [0usize; 6];
        for i in 0..6 {
            let (lo, hi) = (self.lower[i] - LIMIT_SLACK, self.upper[i] + LIMIT_SLACK);
            for &t in &self.turns[i][..self.n_turns[i]] {
                let v = q[i] + t;
                if v >= lo && v <= hi {
                    vals[i][lens[i]] = v.clamp(self.lower[i], self.upper[i]);
                    lens[i] += 1;
                }
            }
            if lens[i] == 0 {
                return;
            }
        }
        // The first variant of every joint, then copies with each further variant.
        let first = out.len();
        out.push(std::array::from_fn(|i| vals[i][0]));
        for i in 0..6 {
            let end = out.len();
            for &v in &vals[i][1..lens[i]] {
                for j in first..end {
                    let mut c = out[j];
                    c[i] = v;
                    out.push(c);
                }
            }
        }
    }
}

/// True when two joint vectors agree within [`DEDUP_TOLERANCE`], angles compared modulo 2π.
#[inline]
fn same_angles(a: &Joints, b: &Joints) -> bool {
    a.iter().zip(b).all(|(x, y)| {
        // Both are wrapped to (−π, π], so "equal modulo 2π" means |Δ| ≈ 0 or ≈ 2π.
        let d = (x - y).abs();
        d <= DEDUP_TOLERANCE || (d - TAU).abs() <= DEDUP_TOLERANCE
    })
}

/// `acos` of a cosine computed from lengths, with its sine and cosine: rounding just
/// past ±1 is clamped, a value clearly past it (the pose is out of reach for this
/// branch) gives `None`.
#[inline]
fn acos_checked(x: f64) -> Option<(f64, f64, f64)> {
    if !x.is_finite() || x.abs() > 1.0 + 1e-10 {
        return None;
    }
    let c = x.clamp(-1.0, 1.0);
    Some((c.acos(), ((1.0 - c) * (1.0 + c)).sqrt(), c))
}

/// `Rz(θ)ᵀ · m` for `(sin θ, cos θ)`.
#[inline]
fn rz_t_mul(s: f64, c: f64, m: &DMat3) -> DMat3 {
    let f = |v: DVec3| DVec3::new(c * v.x + s * v.y, -s * v.x + c * v.y, v.z);
    DMat3::from_cols(f(m.x_axis), f(m.y_axis), f(m.z_axis))
}

/// `Ry(θ)ᵀ · m` for `(sin θ, cos θ)`.
#[inline]
fn ry_t_mul(s: f64, c: f64, m: &DMat3) -> DMat3 {
    let f = |v: DVec3| DVec3::new(c * v.x - s * v.z, v.y, s * v.x + c * v.z);
    DMat3::from_cols(f(m.x_axis), f(m.y_axis), f(m.z_axis))
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{RngExt, SeedableRng};

    fn fanuc() -> OpwSolver {
        let d = f64::to_radians;
        OpwSolver::new(
            OpwParameters { a1: 0.312, a2: -0.225, b: 0.0, c1: 0.670, c2: 1.075, c3: 1.280, c4: 0.215, offsets: [0.0, 0.0, d(-90.0), 0.0, 0.0, d(180.0)], signs: [1.0, 1.0, -1.0, -1.0, -1.0, -1.0] },
            [-185.0, -60.0, -79.0, -360.0, -125.0, -360.0].map(d),
            [185.0, 76.0, 180.0, 360.0, 125.0, 360.0].map(d),
        )
    }

    fn pose_err(a: &Pose, b: &Pose) -> (f64, f64) {
        (a.translation_distance(b), a.rotation_distance(b))
    }

    #[test]
    fn round_trip_fanuc_and_turns() {
        let s = fanuc();
        let q = [0.3, 0.2, -0.4, 1.0, 0.5, -2.0];
        let pose = s.forward(&q);
        let mut out = Vec::new();
        s.inverse(&pose, &mut out);
        assert!(out.iter().any(|o| o.iter().zip(&q).all(|(a, b)| (a - b).abs() < 1e-9)));
        // J4 and J6 have ±360°: every principal solution appears in 2 × 2 turn variants.
        assert!(out.len() >= 8, "{}", out.len());
        for o in &out {
            let (dt, dr) = pose_err(&s.forward(o), &pose);
            assert!(dt < 1e-9 && dr < 1e-9, "{dt} {dr}");
        }
    }

    #[test]
    fn out_of_reach_has_no_solution() {
        let s = fanuc();
        let mut out = vec![[1.0; 6]];
        s.inverse(&Pose::from_translation(DVec3::new(10.0, 0.0, 1.0)), &mut out);
        assert!(out.is_empty());
        let nan = Pose::from_translation(DVec3::new(f64::NAN, 0.0, 1.0));
        s.inverse(&nan, &mut out);
        assert!(out.is_empty());
    }

    #[test]
    fn wrist_singularity_reproduces_pose() {
        let s = fanuc();
        for q5 in [0.0, 1e-14, 1e-9, 1e-5] {
            let q = [0.1, 0.3, 0.2, 0.7, q5, 0.4];
            let pose = s.forward(&q);
            let mut out = Vec::new();
            s.inverse(&pose, &mut out);
            assert!(!out.is_empty());
            for o in &out {
                assert!(o.iter().all(|x| x.is_finite()));
                let (dt, dr) = pose_err(&s.forward(o), &pose);
                assert!(dt < 1e-9 && dr < 1e-9, "q5={q5}: {dt} {dr}");
            }
        }
    }

    #[test]
    fn shoulder_singularity_has_no_nan() {
        let s = fanuc();
        // Wrist centre on the J1 axis.
        let pose = Pose::new(DMat3::IDENTITY, DVec3::new(0.0, 0.0, 2.5 + 0.215));
        let mut out = Vec::new();
        s.inverse(&pose, &mut out);
        for o in &out {
            assert!(o.iter().all(|x| x.is_finite()));
            let (dt, dr) = pose_err(&s.forward(o), &pose);
            assert!(dt < 1e-6 && dr < 1e-6);
        }
    }

    #[test]
    fn lateral_offset_b_round_trips() {
        // A made-up arm with every OPW parameter non-zero, to exercise b.
        let p = OpwParameters { a1: 0.15, a2: -0.1, b: 0.08, c1: 0.5, c2: 0.7, c3: 0.6, c4: 0.1, offsets: [0.1, -0.2, 0.3, 0.0, 0.0, 0.0], signs: [1.0, -1.0, 1.0, -1.0, 1.0, 1.0] };
        let s = OpwSolver::new(p, [-PI; 6], [PI; 6]);
        let mut rng = rand::rngs::StdRng::seed_from_u64(3);
        let mut out = Vec::new();
        for _ in 0..2000 {
            let q: Joints = std::array::from_fn(|_| rng.random_range(-3.0..3.0));
            let pose = s.forward(&q);
            s.inverse(&pose, &mut out);
            assert!(out.iter().any(|o| o.iter().zip(&q).all(|(a, b)| (a - b).abs() < 1e-6)), "{q:?} not in {out:?}");
            for o in &out {
                let (dt, dr) = pose_err(&s.forward(o), &pose);
                assert!(dt < 1e-8 && dr < 1e-8);
            }
        }
    }
}
