//! Geometry: the one [`Pose`] type, the one joint vector type ([`Joints`]), and the
//! conversions between SI units inside takt and the millimetres / degrees of files.
//!
//! Orientation in files uses FANUC's W, P, R convention: `R = Rz(r) · Ry(p) · Rx(w)`,
//! rotations about the fixed axes X, then Y, then Z.

use glam::{DMat3, DQuat, DVec3};

/// A joint vector of a six-axis arm, in radians, in the URDF joint convention.
pub type Joints = [f64; 6];

/// Millimetres per metre: files speak millimetres, takt computes in metres.
pub const MM_PER_M: f64 = 1000.0;

/// A rigid transform: rotation then translation (`p' = R·p + t`), metres.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Pose {
    /// Rotation matrix (orthonormal, determinant +1).
    pub rotation: DMat3,
    /// Translation in metres.
    pub translation: DVec3,
}

impl Default for Pose {
    fn default() -> Self {
        Self::IDENTITY
    }
}

impl Pose {
    /// The identity transform.
    pub const IDENTITY: Pose = Pose { rotation: DMat3::IDENTITY, translation: DVec3::ZERO };

    /// A pose from a rotation matrix and a translation in metres.
    pub fn new(rotation: DMat3, translation: DVec3) -> Self {
        Self { rotation, translation }
    }

    /// A pure translation (metres).
    pub fn from_translation(translation: DVec3) -> Self {
        Self { rotation: DMat3::IDENTITY, translation }
    }

    /// A pure rotation.
    pub fn from_rotation(rotation: DMat3) -> Self {
        Self { rotation, translation: DVec3::ZERO }
    }

    /// A rotation of `angle` radians about a unit `axis` through the origin.
    pub fn from_axis_angle(axis: DVec3, angle: f64) -> Self {
        Self::from_rotation(DMat3::from_axis_angle(axis, angle))
    }

    /// From FANUC X, Y, Z (millimetres) and W, P, R (degrees).
    pub fn from_xyz_wpr(xyz_mm: [f64; 3], wpr_deg: [f64; 3]) -> Self {
        Self { rotation: rotation_from_wpr(wpr_deg.map(f64::to_radians)), translation: DVec3::from(xyz_mm) / MM_PER_M }
    }

    /// To FANUC X, Y, Z (millimetres) and W, P, R (degrees).
    pub fn to_xyz_wpr(&self) -> ([f64; 3], [f64; 3]) {
        let wpr = wpr_from_rotation(&self.rotation);
        ((self.translation * MM_PER_M).to_array(), wpr.map(f64::to_degrees))
    }

    /// From a URDF `<origin xyz rpy>`: `R = Rz(yaw)·Ry(pitch)·Rx(roll)`, metres and radians.
    /// URDF's roll-pitch-yaw is the same fixed-axis order as FANUC's W, P, R.
    pub fn from_urdf(xyz_m: [f64; 3], rpy_rad: [f64; 3]) -> Self {
        Self { rotation: rotation_from_wpr(rpy_rad), translation: DVec3::from(xyz_m) }
    }

    /// From a translation (metres) and a unit quaternion `[x, y, z, w]`.
    pub fn from_translation_quaternion(translation: [f64; 3], quat_xyzw: [f64; 4]) -> Self {
        let q = DQuat::from_array(quat_xyzw).normalize();
        Self { rotation: DMat3::from_quat(q), translation: DVec3::from(translation) }
    }

    /// The rotation as a unit quaternion `[x, y, z, w]`.
    pub fn quaternion_xyzw(&self) -> [f64; 4] {
        DQuat::from_mat3(&self.rotation).to_array()
    }

    /// `self · other`: first `other`, then `self` (frames chain left to right).
    #[inline]
    pub fn mul(&self, other: &Pose) -> Pose {
        Pose { rotation: self.rotation * other.rotation, translation: self.rotation * other.translation + self.translation }
    }

    /// The inverse transform.
    #[inline]
    pub fn inverse(&self) -> Pose {
        let rt = self.rotation.transpose();
        Pose { rotation: rt, translation: -(rt * self.translation) }
    }

    /// Applies the transform to a point.
    #[inline]
    pub fn transform_point(&self, p: DVec3) -> DVec3 {
        self.rotation * p + self.translation
    }

    /// Applies the rotation to a direction.
    #[inline]
    pub fn transform_vector(&self, v: DVec3) -> DVec3 {
        self.rotation * v
    }

    /// The z axis of this frame in the parent frame (the approach axis of a target).
    #[inline]
    pub fn z_axis(&self) -> DVec3 {
        self.rotation.z_axis
    }

    /// The same frame moved back by `d` (metres) along its own z axis (a gun backed off
    /// a weld along its approach axis).
    #[inline]
    pub fn backed_off(&self, d: f64) -> Pose {
        Pose { rotation: self.rotation, translation: self.translation - self.z_axis() * d }
    }

    /// Distance between the origins, metres.
    pub fn translation_distance(&self, other: &Pose) -> f64 {
        (self.translation - other.translation).length()
    }

    /// Angle of the relative rotation between two poses, radians in `[0, π]`.
    pub fn rotation_distance(&self, other: &Pose) -> f64 {
        let r = self.rotation.transpose() * other.rotation;
        // Trace formula, clamped; near 0 use the skew part for precision.
        let c = ((r.x_axis.x + r.y_axis.y + r.z_axis.z - 1.0) * 0.5).clamp(-1.0, 1.0);
        let s = 0.5 * DVec3::new(r.y_axis.z - r.z_axis.y, r.z_axis.x - r.x_axis.z, r.x_axis.y - r.y_axis.x).length();
        s.atan2(c)
    }

    /// True when every entry is finite.
    pub fn is_finite(&self) -> bool {
        self.rotation.is_finite() && self.translation.is_finite()
    }
}

/// `Rz(r) · Ry(p) · Rx(w)` from `[w, p, r]` in radians.
pub fn rotation_from_wpr([w, p, r]: [f64; 3]) -> DMat3 {
    DMat3::from_rotation_z(r) * DMat3::from_rotation_y(p) * DMat3::from_rotation_x(w)
}

/// `[w, p, r]` in radians with `R = Rz(r)·Ry(p)·Rx(w)`, `p ∈ [-π/2, π/2]`.
///
/// Stable at and near `p = ±90°`: `r` comes from the first column, and `w`, `p` from
/// `Rz(-r)·R = Ry(p)·Rx(w)`, whose entries are well conditioned for any `p`. At exactly
/// ±90° the split between `w` and `r` is arbitrary and this picks `r` from the rounding
/// of the first column (0 when it is exactly zero); the rotation is reproduced either way.
pub fn wpr_from_rotation(m: &DMat3) -> [f64; 3] {
    // Column-major: m.x_axis = first column = (R00, R10, R20).
    let r = m.x_axis.y.atan2(m.x_axis.x);
    let n = DMat3::from_rotation_z(-r) * *m;
    // n = Ry(p)·Rx(w) = [[cp, sp sw, sp cw], [0, cw, -sw], [-sp, cp sw, cp cw]].
    let p = (-n.x_axis.z).atan2(n.x_axis.x);
    let w = (-n.z_axis.y).atan2(n.y_axis.y);
    [w, p, r]
}

/// Wraps an angle to `(-π, π]`.
#[inline]
pub fn wrap_angle(a: f64) -> f64 {
    use std::f64::consts::{PI, TAU};
    // Hot in IK: a branch or two for the usual few turns, `rem_euclid` only beyond.
    if a > PI && a <= 3.0 * PI {
        a - TAU
    } else if a <= -PI && a > -3.0 * PI {
        a + TAU
    } else if a > -PI && a <= PI {
        a
    } else if a.is_finite() {
        let x = a.rem_euclid(TAU);
        if x > PI {
            x - TAU
        } else {
            x
        }
    } else {
        a
    }
}

/// `atan2(y, x)` to within a few ulps of the correctly rounded value, about three
/// times faster than the C library's (IK calls it a dozen times per pose).
///
/// Reduction: octant by `|y| ≤ |x|`, then `atan t = π/6 + atan((√3·t − 1)/(t + √3))`
/// for `t > tan(π/12)`, leaving `|t| ≤ 0.268` where 13 terms of the Taylor series are
/// below 1e-17. Zeros, infinities and NaN go to the standard function.
#[inline]
pub fn atan2(y: f64, x: f64) -> f64 {
    use std::f64::consts::{FRAC_PI_2, PI};
    let (ax, ay) = (x.abs(), y.abs());
    if !(ax > 0.0 && ay > 0.0 && ax < f64::INFINITY && ay < f64::INFINITY) {
        return y.atan2(x);
    }
    let (t, swapped) = if ay <= ax { (ay / ax, false) } else { (ax / ay, true) };
    let mut r = atan_unit(t);
    if swapped {
        r = FRAC_PI_2 - r;
    }
    if x < 0.0 {
        r = PI - r;
    }
    r.copysign(y)
}

/// `atan t` for `t ∈ [0, 1]`.
#[inline]
fn atan_unit(t: f64) -> f64 {
    const TAN_PI_12: f64 = 0.267_949_192_431_122_7;
    const SQRT_3: f64 = 1.732_050_807_568_877_2;
    if t > TAN_PI_12 {
        std::f64::consts::FRAC_PI_6 + atan_small((SQRT_3 * t - 1.0) / (t + SQRT_3))
    } else {
        atan_small(t)
    }
}

/// Taylor series of `atan u` for `|u| ≤ tan(π/12)`.
#[inline]
fn atan_small(u: f64) -> f64 {
    /// `(-1)^k / (2k + 1)`.
    const C: [f64; 13] = {
        let mut c = [0.0; 13];
        let mut k = 0;
        while k < 13 {
            c[k] = if k % 2 == 0 { 1.0 } else { -1.0 } / (2 * k + 1) as f64;
            k += 1;
        }
        c
    };
    let u2 = u * u;
    let mut s = C[12];
    for k in (0..12).rev() {
        // Plain multiply-add: `mul_add` is a library call without a target FMA.
        s = s * u2 + C[k];
    }
    s * u
}

/// Joints from degrees.
pub fn joints_from_deg(deg: [f64; 6]) -> Joints {
    deg.map(f64::to_radians)
}

/// Joints to degrees.
pub fn joints_to_deg(rad: &Joints) -> [f64; 6] {
    rad.map(f64::to_degrees)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn assert_rot_close(a: &DMat3, b: &DMat3, tol: f64) {
        let d = (*a - *b).to_cols_array().iter().fold(0.0f64, |m, x| m.max(x.abs()));
        assert!(d < tol, "rotations differ by {d}:\n{a:?}\n{b:?}");
    }

    #[test]
    fn wpr_round_trip_generic() {
        for &(w, p, r) in &[(10.0, 20.0, 30.0), (-170.0, 45.0, 179.0), (180.0, 0.0, 0.0), (0.0, -60.0, -90.0)] {
            let pose = Pose::from_xyz_wpr([100.0, -200.0, 300.0], [w, p, r]);
            let (xyz, wpr) = pose.to_xyz_wpr();
            let back = Pose::from_xyz_wpr(xyz, wpr);
            assert_rot_close(&pose.rotation, &back.rotation, 1e-12);
            assert!((back.translation - pose.translation).length() < 1e-15);
            // Away from gimbal lock the angles themselves come back.
            assert!((wrap_angle((wpr[0] - w).to_radians())).abs() < 1e-9);
            assert!((wpr[1] - p).abs() < 1e-9);
            assert!((wrap_angle((wpr[2] - r).to_radians())).abs() < 1e-9);
        }
    }

    #[test]
    fn wpr_round_trip_near_gimbal_lock() {
        for p in [90.0, -90.0, 89.9999999, -89.9999999, 89.999, 90.0 - 1e-12] {
            for (w, r) in [(0.0, 0.0), (30.0, -40.0), (-170.0, 175.0), (90.0, 90.0)] {
                let rot = rotation_from_wpr([w, p, r].map(f64::to_radians));
                let wpr = wpr_from_rotation(&rot);
                assert!(wpr.iter().all(|x| x.is_finite()));
                assert_rot_close(&rot, &rotation_from_wpr(wpr), 1e-12);
            }
        }
    }

    #[test]
    fn wpr_axis_convention() {
        // R = Rz(90°): x axis maps to y.
        let pose = Pose::from_xyz_wpr([0.0; 3], [0.0, 0.0, 90.0]);
        assert!((pose.transform_vector(DVec3::X) - DVec3::Y).length() < 1e-15);
        // Fixed axes: first Rx(90) (y→z), then Rz(90) (z stays): y → z.
        let pose = Pose::from_xyz_wpr([0.0; 3], [90.0, 0.0, 90.0]);
        assert!((pose.transform_vector(DVec3::Y) - DVec3::Z).length() < 1e-15);
        // W=180 flips the approach axis downwards, the usual weld orientation.
        let pose = Pose::from_xyz_wpr([0.0; 3], [180.0, 0.0, 0.0]);
        assert!((pose.z_axis() + DVec3::Z).length() < 1e-15);
    }

    #[test]
    fn compose_and_invert() {
        let a = Pose::from_xyz_wpr([10.0, 20.0, 30.0], [10.0, 20.0, 30.0]);
        let b = Pose::from_xyz_wpr([-5.0, 2.0, 7.0], [-40.0, 80.0, 3.0]);
        let ab = a.mul(&b);
        let back = ab.mul(&b.inverse());
        assert_rot_close(&back.rotation, &a.rotation, 1e-12);
        assert!((back.translation - a.translation).length() < 1e-15);
        assert!(a.mul(&a.inverse()).rotation_distance(&Pose::IDENTITY) < 1e-12);
        let p = DVec3::new(0.3, -0.2, 0.1);
        assert!((ab.transform_point(p) - a.transform_point(b.transform_point(p))).length() < 1e-15);
    }

    #[test]
    fn rotation_distance_is_the_angle() {
        let a = Pose::IDENTITY;
        for deg in [1e-7, 0.1, 45.0, 179.0] {
            let b = Pose::from_axis_angle(DVec3::new(1.0, 2.0, 3.0).normalize(), f64::to_radians(deg));
            assert!((a.rotation_distance(&b).to_degrees() - deg).abs() < 1e-9 * deg.max(1.0));
        }
    }

    #[test]
    fn fast_atan2_matches_the_library() {
        use rand::{RngExt, SeedableRng};
        let mut rng = rand::rngs::StdRng::seed_from_u64(5);
        let mut worst = 0.0f64;
        for _ in 0..2_000_000 {
            let scale = 10f64.powi(rng.random_range(-8..8));
            let (y, x) = (rng.random_range(-1.0..1.0) * scale, rng.random_range(-1.0..1.0));
            worst = worst.max((atan2(y, x) - y.atan2(x)).abs());
        }
        for (y, x) in [(0.0, 1.0), (0.0, -1.0), (-0.0, -1.0), (1.0, 0.0), (-1.0, 0.0), (0.0, 0.0), (f64::NAN, 1.0), (1.0, f64::INFINITY)] {
            let (a, b) = (atan2(y, x), f64::atan2(y, x));
            assert!(a == b || (a.is_nan() && b.is_nan()), "atan2({y}, {x}) = {a}, expected {b}");
        }
        assert!((atan2(1.0, 1.0) - std::f64::consts::FRAC_PI_4).abs() < 2e-16);
        let t = 0.267_949_192_431_122_7;
        assert!((atan2(t, 1.0) - t.atan()).abs() < 1e-15);
        assert!(worst < 1e-15, "worst error {worst:e}");
    }

    #[test]
    fn wrap() {
        assert!((wrap_angle(3.0 * std::f64::consts::PI) - std::f64::consts::PI).abs() < 1e-12);
        assert!((wrap_angle(-0.5) + 0.5).abs() < 1e-15);
        assert_eq!(wrap_angle(-std::f64::consts::PI), std::f64::consts::PI);
        for k in -20..20 {
            let a = 0.3 + f64::from(k) * std::f64::consts::TAU;
            assert!((wrap_angle(a) - 0.3).abs() < 1e-12, "{a}");
        }
    }
}
