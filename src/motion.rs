//! The motion model: how long a joint-space segment takes, and where the robot is at
//! each instant of it. One model serves every consumer — sequencing costs, the
//! planner's edge costs, the solution's times, `takt check`, the app's playback and
//! Gantt, the CSV export and `takt bench paper` — through [`MotionModel::time`] and
//! [`MotionModel::interpolate`].
//!
//! Every motion is a straight segment in joint space from rest to rest: the robot stops
//! at targets, at home and at via points (no corner blending), so the path a solution
//! lists is exactly the path executed. Along the segment `q(s) = a + s·(b − a)`,
//! `s ∈ [0, 1]`, joint `j` moves `d_j = |b_j − a_j|`; its limits bound the path
//! parameter's speed, acceleration and jerk by `v_j/d_j`, `a_j/d_j`, `j_j/d_j`, so the
//! synchronised straight-line motion is a one-dimensional rest-to-rest problem with
//!
//! ```text
//! ṡ ≤ 1/τ,  τ = max_j d_j/v_j      s̈ ≤ 1/κ,  κ = max_j d_j/a_j      s⃛ ≤ 1/ι,  ι = max_j d_j/j_j
//! ```
//!
//! whose time-optimal solution is known in closed form ([`Profile`]):
//!
//! - [`Metric::MaxJointTime`], the paper's eq. (6): `T = τ`, every joint at full speed
//!   from the first instant (no acceleration limit; for reproducing the paper).
//! - [`Metric::Trapezoid`] (default), acceleration-true: accelerate at `1/κ`, cruise at
//!   `1/τ`, brake: `T = τ + κ/τ` when `τ² ≥ κ`, else `T = 2√κ`. This is the exact
//!   time-optimal straight-line motion: every joint within both limits along the whole
//!   motion, and no straight-line motion is faster.
//! - [`Metric::SCurve`], jerk-limited: the seven-phase profile (jerk `±1/ι`), the exact
//!   time-optimal straight-line rest-to-rest motion under all three limits.
//!
//! `max-joint-time` and `trapezoid` are metrics on joint space (triangle inequality;
//! tested), so they serve as admissible A* heuristics; `s-curve` is tested for it too.

use crate::geom::Joints;
use crate::robot::RobotModel;

/// How the motion time between two configurations is measured.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Metric {
    /// The paper's eq. (6): `max_j |Δq_j| / v_max,j`, no acceleration (`max-joint-time`).
    MaxJointTime,
    /// Time-optimal synchronised straight-line motion under per-joint velocity and
    /// acceleration limits, rest to rest (`trapezoid`, the default).
    #[default]
    Trapezoid,
    /// Time-optimal synchronised straight-line motion under per-joint velocity,
    /// acceleration and jerk limits, rest to rest (`s-curve`).
    SCurve,
}

impl Metric {
    /// Every metric, in file-name order.
    pub const ALL: [Metric; 3] = [Metric::MaxJointTime, Metric::Trapezoid, Metric::SCurve];

    /// The name used in files and on the command line.
    pub fn as_str(self) -> &'static str {
        match self {
            Metric::MaxJointTime => "max-joint-time",
            Metric::Trapezoid => "trapezoid",
            Metric::SCurve => "s-curve",
        }
    }

    /// One line for people: what the metric models.
    pub fn describe(self) -> &'static str {
        match self {
            Metric::MaxJointTime => "the paper's eq. (6): max over joints of |Δq|/v_max, no acceleration (about 3× too fast on real robots)",
            Metric::Trapezoid => "time-optimal straight-line motion under joint speed and acceleration limits, stopping at every point",
            Metric::SCurve => "as trapezoid, and jerk-limited (seven-phase S-curve)",
        }
    }
}

impl std::fmt::Display for Metric {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.as_str())
    }
}

impl std::str::FromStr for Metric {
    type Err = String;

    /// Parses a metric name; the error lists the accepted names.
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        Metric::ALL.into_iter().find(|m| m.as_str() == s).ok_or_else(|| {
            let names: Vec<_> = Metric::ALL.iter().map(|m| m.as_str()).collect();
            format!("unknown metric '{s}' (expected one of: {})", names.join(", "))
        })
    }
}

/// A robot's motion model: the metric and the joint speed, acceleration and jerk
/// limits, with reciprocals precomputed for the hot path.
#[derive(Clone, Copy, Debug)]
pub struct MotionModel {
    /// The metric.
    pub kind: Metric,
    /// Maximum joint speeds, rad/s.
    pub v_max: Joints,
    /// Maximum joint accelerations, rad/s².
    pub a_max: Joints,
    /// Maximum joint jerks, rad/s³.
    pub j_max: Joints,
    inv_v: Joints,
    inv_a: Joints,
    inv_j: Joints,
}

impl MotionModel {
    /// The model of `robot` under `kind`.
    pub fn new(kind: Metric, robot: &RobotModel) -> Self {
        Self::from_limits(kind, robot.max_velocities(), robot.max_accelerations(), robot.max_jerks())
    }

    /// From explicit limits (all must be positive).
    pub fn from_limits(kind: Metric, v_max: Joints, a_max: Joints, j_max: Joints) -> Self {
        MotionModel { kind, v_max, a_max, j_max, inv_v: v_max.map(|v| 1.0 / v), inv_a: a_max.map(|a| 1.0 / a), inv_j: j_max.map(|j| 1.0 / j) }
    }

    /// `(τ, κ, ι)` of the segment `a → b` (module docs): the reciprocal bounds on the
    /// path parameter's speed, acceleration and jerk.
    #[inline]
    fn scales(&self, a: &Joints, b: &Joints) -> (f64, f64, f64) {
        let (mut tau, mut kappa, mut iota) = (0.0f64, 0.0f64, 0.0f64);
        for j in 0..6 {
            let d = (b[j] - a[j]).abs();
            tau = tau.max(d * self.inv_v[j]);
            kappa = kappa.max(d * self.inv_a[j]);
            iota = iota.max(d * self.inv_j[j]);
        }
        (tau, kappa, iota)
    }

    /// Motion time from `a` to `b`, seconds (rest to rest, straight line in joint space).
    #[inline]
    pub fn time(&self, a: &Joints, b: &Joints) -> f64 {
        match self.kind {
            Metric::MaxJointTime => {
                let mut t = 0.0f64;
                for j in 0..6 {
                    t = t.max((b[j] - a[j]).abs() * self.inv_v[j]);
                }
                t
            }
            Metric::Trapezoid => {
                let (mut tau, mut kappa) = (0.0f64, 0.0f64);
                for j in 0..6 {
                    let d = (b[j] - a[j]).abs();
                    tau = tau.max(d * self.inv_v[j]);
                    kappa = kappa.max(d * self.inv_a[j]);
                }
                trapezoid_time(tau, kappa)
            }
            Metric::SCurve => self.profile(a, b).duration(),
        }
    }

    /// The path parameter's time-optimal profile along `a → b`.
    pub fn profile(&self, a: &Joints, b: &Joints) -> Profile {
        let (tau, kappa, iota) = self.scales(a, b);
        match self.kind {
            Metric::MaxJointTime => Profile::constant_speed(tau),
            Metric::Trapezoid => Profile::limited(tau, kappa, 0.0),
            Metric::SCurve => Profile::limited(tau, kappa, iota),
        }
    }

    /// Joint positions at time `t` of the motion `a → b` (duration
    /// [`MotionModel::time`]): every joint follows the path parameter's profile, so the
    /// robot stays on the straight segment in joint space and every joint within its
    /// limits. `t` is clamped to the motion.
    pub fn interpolate(&self, a: &Joints, b: &Joints, t: f64) -> Joints {
        let s = self.profile(a, b).position(t);
        std::array::from_fn(|j| a[j] + s * (b[j] - a[j]))
    }

    /// Joint velocities (rad/s) at time `t` of the motion `a → b`.
    pub fn velocity(&self, a: &Joints, b: &Joints, t: f64) -> Joints {
        let v = self.profile(a, b).velocity(t);
        std::array::from_fn(|j| v * (b[j] - a[j]))
    }
}

/// `T` of the acceleration-limited rest-to-rest profile with scales `τ`, `κ`.
#[inline]
fn trapezoid_time(tau: f64, kappa: f64) -> f64 {
    if tau * tau >= kappa {
        if tau > 0.0 {
            tau + kappa / tau
        } else {
            0.0
        }
    } else {
        2.0 * kappa.sqrt()
    }
}

/// A time-optimal rest-to-rest profile of the path parameter `s` from 0 to 1: jerk
/// phases of length `tj` (jerk `±jerk`), constant-acceleration phases `ta` (at
/// `±accel`), a cruise `tc` (at `speed`), mirrored for braking. A trapezoid has
/// `tj = 0`; eq. (6) has `tj = ta = 0` (an instant jump to full speed).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Profile {
    /// Jerk during the jerk phases (path units/s³; unused when `tj = 0`).
    pub jerk: f64,
    /// Peak acceleration (path units/s²).
    pub accel: f64,
    /// Peak speed (path units/s).
    pub speed: f64,
    /// Length of each of the four jerk phases, s.
    pub tj: f64,
    /// Length of each of the two constant-acceleration phases, s.
    pub ta: f64,
    /// Length of the cruise, s.
    pub tc: f64,
}

impl Profile {
    /// No motion.
    const REST: Profile = Profile { jerk: 0.0, accel: 0.0, speed: 0.0, tj: 0.0, ta: 0.0, tc: 0.0 };

    /// Constant speed `1/τ` from the first instant (eq. (6)).
    pub fn constant_speed(tau: f64) -> Profile {
        if tau <= 0.0 {
            return Profile::REST;
        }
        Profile { jerk: 0.0, accel: 0.0, speed: 1.0 / tau, tj: 0.0, ta: 0.0, tc: tau }
    }

    /// The time-optimal profile under `ṡ ≤ 1/τ`, `s̈ ≤ 1/κ` and, when `ι > 0`,
    /// `s⃛ ≤ 1/ι` (module docs).
    pub fn limited(tau: f64, kappa: f64, iota: f64) -> Profile {
        if tau <= 0.0 || kappa <= 0.0 {
            return Profile::REST;
        }
        let (v_lim, a_lim) = (1.0 / tau, 1.0 / kappa);
        if iota <= 0.0 {
            // Trapezoid: ramps of v/a; distance v²/a spent ramping.
            let speed = if tau * tau >= kappa { v_lim } else { a_lim.sqrt() };
            let ta = speed / a_lim;
            let tc = (1.0 - speed * ta) / speed;
            return Profile { jerk: 0.0, accel: a_lim, speed, tj: 0.0, ta, tc: tc.max(0.0) };
        }
        let jerk = 1.0 / iota;
        // Reaching speed v: with a_p = min(a_lim, √(v·jerk)) the ramp lasts a_p/jerk + v/a_p
        // and covers v·(a_p/jerk + v/a_p)/2; braking mirrors it.
        let ramp = |v: f64| {
            let ap = a_lim.min((v * jerk).sqrt());
            (ap, ap / jerk + v / ap)
        };
        let (ap, t_ramp) = ramp(v_lim);
        let (speed, ap) = if v_lim * t_ramp <= 1.0 {
            (v_lim, ap)
        } else {
            // No cruise: the peak speed v solves v·t_ramp(v) = 1.
            let v_a = a_lim * a_lim / jerk; // the speed at which a_lim is first reached
            let v = if v_a * (2.0 * a_lim / jerk) <= 1.0 {
                // a_lim is reached: v²/a + v·a/j − 1 = 0.
                let r = a_lim / jerk;
                0.5 * a_lim * (-r + (r * r + 4.0 / a_lim).sqrt())
            } else {
                // Pure jerk ramps: 2·v^{3/2}/√j = 1.
                (0.5 * jerk.sqrt()).powf(2.0 / 3.0)
            };
            (v.min(v_lim), ramp(v.min(v_lim)).0)
        };
        let tj = ap / jerk;
        let ta = (speed / ap - tj).max(0.0);
        let t_ramp = 2.0 * tj + ta;
        let tc = ((1.0 - speed * t_ramp) / speed).max(0.0);
        Profile { jerk, accel: ap, speed, tj, ta, tc }
    }

    /// Total duration, s.
    pub fn duration(&self) -> f64 {
        2.0 * self.ramp_time() + self.tc
    }

    fn ramp_time(&self) -> f64 {
        2.0 * self.tj + self.ta
    }

    /// `(s, ṡ)` at time `t ∈ [0, ramp_time]` of the speed-up ramp.
    fn ramp(&self, t: f64) -> (f64, f64) {
        let (j, a, tj, ta) = (self.jerk, self.accel, self.tj, self.ta);
        if t < tj {
            return (j * t * t * t / 6.0, 0.5 * j * t * t);
        }
        let (s1, v1) = if tj > 0.0 { (j * tj * tj * tj / 6.0, 0.5 * j * tj * tj) } else { (0.0, 0.0) };
        let u = t - tj;
        if u < ta {
            return (s1 + v1 * u + 0.5 * a * u * u, v1 + a * u);
        }
        let (s2, v2) = (s1 + v1 * ta + 0.5 * a * ta * ta, v1 + a * ta);
        let w = (u - ta).min(tj);
        let jerk_part = if tj > 0.0 { j * w * w * w / 6.0 } else { 0.0 };
        let jerk_speed = if tj > 0.0 { 0.5 * j * w * w } else { 0.0 };
        (s2 + v2 * w + 0.5 * a * w * w - jerk_part, v2 + a * w - jerk_speed)
    }

    /// Path parameter at time `t` (clamped: 0 before, 1 after).
    pub fn position(&self, t: f64) -> f64 {
        let total = self.duration();
        // A NaN duration (never produced by the constructors) counts as no motion.
        if total.is_nan() || total <= 0.0 || t >= total {
            return 1.0;
        }
        if t <= 0.0 {
            return 0.0;
        }
        let tr = self.ramp_time();
        let s = if t <= tr {
            self.ramp(t).0
        } else if t <= tr + self.tc {
            self.ramp(tr).0 + self.speed * (t - tr)
        } else {
            1.0 - self.ramp(total - t).0
        };
        s.clamp(0.0, 1.0)
    }

    /// Path speed at time `t` (0 outside the motion).
    pub fn velocity(&self, t: f64) -> f64 {
        let total = self.duration();
        if total.is_nan() || total <= 0.0 || t <= 0.0 || t >= total {
            return 0.0;
        }
        let tr = self.ramp_time();
        if t <= tr {
            self.ramp(t).1
        } else if t <= tr + self.tc {
            self.speed
        } else {
            self.ramp(total - t).1
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{RngExt, SeedableRng};

    const V: Joints = [2.0, 2.0, 2.0, 4.0, 4.0, 5.0];
    const A: Joints = [4.0, 4.0, 4.0, 8.0, 8.0, 10.0];
    const J: Joints = [40.0, 40.0, 40.0, 80.0, 80.0, 100.0];

    fn model(kind: Metric) -> MotionModel {
        MotionModel::from_limits(kind, V, A, J)
    }

    #[test]
    fn max_joint_time_is_eq_6() {
        let m = model(Metric::MaxJointTime);
        let t = m.time(&[0.0; 6], &[1.0, -0.5, 0.0, 3.0, 0.0, 0.0]);
        assert!((t - 0.75).abs() < 1e-15); // joint 4: 3 rad at 4 rad/s
    }

    #[test]
    fn trapezoid_long_and_short_moves() {
        let m = model(Metric::Trapezoid);
        // Joint 1: v²/a = 1 rad. A 3 rad move: 3/2 + 2/4 = 2.0 s.
        assert!((m.time(&[0.0; 6], &[3.0, 0.0, 0.0, 0.0, 0.0, 0.0]) - 2.0).abs() < 1e-12);
        // A 0.25 rad move never reaches full speed: 2·√(0.25/4) = 0.5 s.
        assert!((m.time(&[0.0; 6], &[0.25, 0.0, 0.0, 0.0, 0.0, 0.0]) - 0.5).abs() < 1e-12);
        // The speed limit of one joint and the acceleration limit of another combine:
        // joint 1 (v 2, a 4) moves 2, joint 4 (v 4, a 8) moves 6: τ = max(1, 1.5) = 1.5,
        // κ = max(0.5, 0.75) = 0.75, T = 1.5 + 0.5 = 2.0 (joint 4 alone: 1.5 + 0.5).
        assert!((m.time(&[0.0; 6], &[2.0, 0.0, 0.0, 6.0, 0.0, 0.0]) - 2.0).abs() < 1e-12);
        // A wrist twice as quick to accelerate as to run: τ from joint 1, κ from joint 4.
        let quick = MotionModel::from_limits(Metric::Trapezoid, [1.0; 6], [1.0, 1.0, 1.0, 4.0, 4.0, 4.0], J);
        // d = (1, 0, 0, 0.5): τ = 1, κ = max(1, 0.125) = 1 → T = 2; joint 4 alone would be ≈ 1.0.
        assert!((quick.time(&[0.0; 6], &[1.0, 0.0, 0.0, 0.5, 0.0, 0.0]) - 2.0).abs() < 1e-12);
    }

    #[test]
    fn s_curve_matches_the_closed_forms_of_a_single_joint() {
        let m = model(Metric::SCurve);
        // Joint 1: v 2, a 4, j 40. Long move d = 4: ramp to v lasts a/j + v/a = 0.1 + 0.5
        // and covers v·0.6/2 = 0.6 each way; cruise (4 − 1.2)/2 = 1.4: T = 2.6.
        assert!((m.time(&[0.0; 6], &[4.0, 0.0, 0.0, 0.0, 0.0, 0.0]) - 2.6).abs() < 1e-12);
        // Tiny move d = 0.001: pure jerk phases, T = 4·(d/(2j))^{1/3}.
        let d: f64 = 0.001;
        let t = m.time(&[0.0; 6], &[d, 0.0, 0.0, 0.0, 0.0, 0.0]);
        assert!((t - 4.0 * (d / (2.0 * 40.0)).cbrt()).abs() < 1e-12, "{t}");
        // Medium d = 0.5: a reached, v not: v²/a + v·a/j = d → v = 1.2284…, T = 2·(a/j + v/a).
        let d = 0.5;
        let v = 0.5 * 4.0 * (-0.1 + (0.01f64 + 4.0 * d / 4.0).sqrt());
        let t = m.time(&[0.0; 6], &[d, 0.0, 0.0, 0.0, 0.0, 0.0]);
        assert!((t - 2.0 * (0.1 + v / 4.0)).abs() < 1e-12, "{t}");
    }

    #[test]
    fn metrics_satisfy_the_triangle_inequality() {
        let mut rng = rand::rngs::StdRng::seed_from_u64(2);
        for kind in Metric::ALL {
            let m = model(kind);
            for _ in 0..10_000 {
                let p: [Joints; 3] = std::array::from_fn(|_| std::array::from_fn(|_| rng.random_range(-3.0..3.0)));
                assert!(m.time(&p[0], &p[2]) <= m.time(&p[0], &p[1]) + m.time(&p[1], &p[2]) + 1e-12, "{kind}");
            }
        }
    }

    /// Random segments and limits: sampled joint velocities and accelerations stay
    /// within limits, the motion starts and ends at rest on the segment's ends.
    #[test]
    fn sampled_motion_keeps_every_limit() {
        let mut rng = rand::rngs::StdRng::seed_from_u64(7);
        for case in 0..600 {
            let kind = [Metric::Trapezoid, Metric::SCurve][case % 2];
            let v: Joints = std::array::from_fn(|_| rng.random_range(0.5..5.0));
            let a: Joints = std::array::from_fn(|j| v[j] * rng.random_range(0.5..8.0));
            let jk: Joints = std::array::from_fn(|j| a[j] * rng.random_range(2.0..30.0));
            let m = MotionModel::from_limits(kind, v, a, jk);
            let scale = [0.01, 0.3, 3.0][case % 3];
            let p: Joints = std::array::from_fn(|_| rng.random_range(-scale..scale));
            let q: Joints = std::array::from_fn(|_| rng.random_range(-scale..scale));
            let total = m.time(&p, &q);
            let n = 4000;
            let dt = total / n as f64;
            let pos = |t: f64| m.interpolate(&p, &q, t);
            for k in 0..=n {
                let t = k as f64 * dt;
                let vel = m.velocity(&p, &q, t);
                for j in 0..6 {
                    assert!(vel[j].abs() <= v[j] * (1.0 + 1e-9) + 1e-12, "case {case} {kind}: joint {j} speed {} > {}", vel[j], v[j]);
                }
                if k > 0 && k < n {
                    let (x0, x1, x2) = (pos(t - dt), pos(t), pos(t + dt));
                    for j in 0..6 {
                        let acc = (x0[j] - 2.0 * x1[j] + x2[j]) / (dt * dt);
                        // A second difference across a jump of the acceleration (trapezoid)
                        // reads up to the limit; allow for its rounding.
                        assert!(acc.abs() <= a[j] * (1.0 + 1e-6) + 1e-6, "case {case} {kind}: joint {j} accel {acc} > {}", a[j]);
                        let fd = (x2[j] - x0[j]) / (2.0 * dt);
                        assert!((fd - vel[j]).abs() <= a[j] * dt + 1e-9, "case {case}: velocity is not the derivative");
                    }
                }
            }
            assert_eq!(pos(0.0), p);
            let end = pos(total);
            assert!((0..6).all(|j| (end[j] - q[j]).abs() < 1e-12));
            assert!(m.velocity(&p, &q, 0.0).iter().chain(&m.velocity(&p, &q, total)).all(|x| x.abs() < 1e-12));
        }
    }

    /// The jerk of the S-curve, from third differences, stays within the limits.
    #[test]
    fn s_curve_keeps_the_jerk_limit() {
        let mut rng = rand::rngs::StdRng::seed_from_u64(11);
        for case in 0..200 {
            let v: Joints = std::array::from_fn(|_| rng.random_range(0.5..5.0));
            let a: Joints = std::array::from_fn(|j| v[j] * rng.random_range(0.5..8.0));
            let jk: Joints = std::array::from_fn(|j| a[j] * rng.random_range(2.0..30.0));
            let m = MotionModel::from_limits(Metric::SCurve, v, a, jk);
            let q: Joints = std::array::from_fn(|_| rng.random_range(-2.0..2.0));
            let p = [0.0; 6];
            let total = m.time(&p, &q);
            let n = 2000;
            let dt = total / n as f64;
            for k in 0..n {
                let t = k as f64 * dt;
                let v0 = m.velocity(&p, &q, t);
                let v1 = m.velocity(&p, &q, t + dt);
                let v2 = m.velocity(&p, &q, t + 2.0 * dt);
                for j in 0..6 {
                    let jerk = (v0[j] - 2.0 * v1[j] + v2[j]) / (dt * dt);
                    assert!(jerk.abs() <= jk[j] * (1.0 + 1e-6) + 1e-6, "case {case}: joint {j} jerk {jerk} > {}", jk[j]);
                    let acc = (v1[j] - v0[j]) / dt;
                    assert!(acc.abs() <= a[j] * (1.0 + 1e-6) + 1e-6, "case {case}: joint {j} accel {acc} > {}", a[j]);
                }
            }
        }
    }

    #[test]
    fn interpolation_runs_from_start_to_end_monotonically() {
        for kind in Metric::ALL {
            let m = model(kind);
            let (a, b) = ([0.0; 6], [2.5, -1.0, 0.3, 0.0, 1.0, -2.0]);
            let total = m.time(&a, &b);
            let mut last = -1.0;
            for k in 0..=50 {
                let q = m.interpolate(&a, &b, total * f64::from(k) / 50.0);
                let s = q[0] / b[0];
                assert!(s >= last - 1e-12 && (0.0..=1.0 + 1e-12).contains(&s));
                last = s;
            }
            assert!((m.interpolate(&a, &b, total)[0] - b[0]).abs() < 1e-12);
        }
    }

    #[test]
    fn a_segment_of_no_length_takes_no_time() {
        for kind in Metric::ALL {
            let m = model(kind);
            let q = [0.3; 6];
            assert_eq!(m.time(&q, &q), 0.0);
            assert_eq!(m.interpolate(&q, &q, 0.5), q);
        }
    }
}
