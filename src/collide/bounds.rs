//! The cheap bounding volumes of the broad and middle phases, in f32: rigid frames,
//! oriented boxes (OBBs) with their axis-aligned bounds, a structure-of-arrays list of
//! obstacle AABBs, and the separating-axis test used as a *lower bound on distance*.
//!
//! Every test here is conservative: it may say "maybe within the margin" for a pair
//! that is not, never "clear" for a pair that is within it. The exact answer comes from
//! parry afterwards.

use super::gjk::{Core, Prim};
use crate::geom::Pose;
use glam::{Mat3, Quat, Vec3};

/// A rigid transform in f32: `p' = rot·p + pos`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Frame {
    /// Rotation matrix.
    pub rot: Mat3,
    /// Translation.
    pub pos: Vec3,
}

impl Frame {
    /// The identity.
    pub const IDENTITY: Frame = Frame { rot: Mat3::IDENTITY, pos: Vec3::ZERO };

    /// From the f64 [`Pose`].
    #[inline]
    pub fn from_pose(p: &Pose) -> Frame {
        Frame { rot: p.rotation.as_mat3(), pos: p.translation.as_vec3() }
    }

    /// `self · other`.
    #[inline]
    pub fn mul(&self, other: &Frame) -> Frame {
        Frame { rot: self.rot * other.rot, pos: self.rot * other.pos + self.pos }
    }

    /// Applies the transform to a point.
    #[inline]
    pub fn point(&self, p: Vec3) -> Vec3 {
        self.rot * p + self.pos
    }

    /// The inverse transform (the rotation is orthonormal).
    #[inline]
    pub fn inverse(&self) -> Frame {
        let rt = self.rot.transpose();
        Frame { rot: rt, pos: -(rt * self.pos) }
    }

    /// The same transform as a parry pose (unit quaternion + translation).
    #[inline]
    pub fn to_parry(self) -> parry3d::math::Pose {
        parry3d::math::Pose::from_parts(self.pos, Quat::from_mat3(&self.rot).normalize())
    }
}

/// An oriented box: centre, axes (the columns of `axes`, orthonormal) and half extents.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Obb {
    /// Centre in the parent frame.
    pub center: Vec3,
    /// Box axes in the parent frame, as columns.
    pub axes: Mat3,
    /// Half extents along the three axes.
    pub half: Vec3,
}

impl Obb {
    /// The box seen from the frame `f` applies to (`f · box`).
    #[inline]
    pub fn transformed(&self, f: &Frame) -> Obb {
        Obb { center: f.point(self.center), axes: f.rot * self.axes, half: self.half }
    }

    /// Half extents of the axis-aligned box around this box, in the parent frame.
    #[inline]
    pub fn aabb_half(&self) -> Vec3 {
        let a = &self.axes;
        let h = self.half;
        Vec3::new(
            a.x_axis.x.abs() * h.x + a.y_axis.x.abs() * h.y + a.z_axis.x.abs() * h.z,
            a.x_axis.y.abs() * h.x + a.y_axis.y.abs() * h.y + a.z_axis.y.abs() * h.z,
            a.x_axis.z.abs() * h.x + a.y_axis.z.abs() * h.y + a.z_axis.z.abs() * h.z,
        )
    }
}

/// Half side of the square inscribed in a unit circle.
const INSCRIBED: f32 = std::f32::consts::FRAC_1_SQRT_2;

/// Cores are shrunk by this factor so that rounding in the separating-axis test never
/// turns a near miss into a certain hit.
const CORE_SHRINK: f32 = 1.0 - 1e-4;

/// The bounding and inscribed boxes of one convex shape, in one frame.
///
/// `obb` bounds the shape. A round shape (cylinder, capsule) also has `obb45`, the
/// same box turned 45° about its axis: the shape lies in both, so either one being
/// clear of the other shape's boxes proves the pair clear (an octagonal prism, at most
/// 8 % of the radius larger than the cylinder). `cores` are boxes inside the shape
/// (two squares turned by 45° for round shapes): two cores that meet prove a hit.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Volumes {
    /// Bounding box.
    pub obb: Obb,
    /// The bounding box turned by 45° about the axis of a round shape.
    pub obb45: Option<Obb>,
    /// Boxes inside the shape.
    pub cores: [Option<Obb>; 2],
    /// `obb` is the shape itself.
    pub exact_box: bool,
    /// The primitive for the built-in GJK test, placed by `obb` (`None`: parry only).
    pub prim: Option<Prim>,
}

impl Volumes {
    /// A box.
    pub fn cuboid(center: Vec3, axes: Mat3, half: Vec3) -> Volumes {
        let obb = Obb { center, axes, half };
        Volumes { obb, obb45: None, cores: [Some(Obb { half: half * CORE_SHRINK, ..obb }), None], exact_box: true, prim: Some(Prim { core: Core::Box, radius: 0.0 }) }
    }

    /// A shape bounded by the box `half` (hulls, meshes), with no core.
    pub fn bounded(center: Vec3, axes: Mat3, half: Vec3) -> Volumes {
        Volumes { obb: Obb { center, axes, half }, obb45: None, cores: [None, None], exact_box: false, prim: None }
    }

    /// A ball.
    pub fn ball(center: Vec3, r: f32) -> Volumes {
        let core = Obb { center, axes: Mat3::IDENTITY, half: Vec3::splat(r / 3f32.sqrt() * CORE_SHRINK) };
        Volumes { obb: Obb { center, axes: Mat3::IDENTITY, half: Vec3::splat(r) }, obb45: None, cores: [Some(core), None], exact_box: false, prim: Some(Prim { core: Core::Point, radius: r }) }
    }

    /// A round shape of radius `r` about the axis `axes[axis]`: a cylinder (`cap = 0`,
    /// flat ends at `±half_len`) or a capsule (`cap = r`, hemispheres beyond `±half_len`).
    pub fn round(center: Vec3, axes: Mat3, axis: usize, r: f32, half_len: f32, cap: f32) -> Volumes {
        let with = |across: f32, along: f32| {
            let mut h = Vec3::splat(across);
            h[axis] = along;
            h
        };
        let turn = axes * Mat3::from_axis_angle(Vec3::AXES[axis], std::f32::consts::FRAC_PI_4);
        let obb = Obb { center, axes, half: with(r, half_len + cap) };
        let core_half = with(r * INSCRIBED, half_len) * CORE_SHRINK;
        let cores = if half_len > 0.0 {
            [Some(Obb { center, axes, half: core_half }), Some(Obb { center, axes: turn, half: core_half })]
        } else {
            [Some(Obb { center, axes, half: Vec3::splat(r / 3f32.sqrt() * CORE_SHRINK) }), None]
        };
        let prim = if cap > 0.0 { Prim { core: Core::Segment { axis, half_len }, radius: cap } } else { Prim { core: Core::Cylinder { axis, radius: r, half_len }, radius: 0.0 } };
        Volumes { obb, obb45: Some(Obb { axes: turn, ..obb }), cores, exact_box: false, prim: Some(prim) }
    }

    /// The volumes seen from the frame `f` applies to.
    pub fn transformed(&self, f: &Frame) -> Volumes {
        Volumes { obb: self.obb.transformed(f), obb45: self.obb45.map(|o| o.transformed(f)), cores: self.cores.map(|c| c.map(|c| c.transformed(f))), exact_box: self.exact_box, prim: self.prim }
    }
}

/// True when the separating-axis test proves the two boxes are more than `gap` apart.
///
/// The gap along any unit axis is a lower bound on the Euclidean distance, so
/// "separated by more than `gap` along one of the 15 axes" implies "distance > gap".
/// With `gap = 0` and two exact boxes, `false` means the boxes intersect (the SAT is
/// exact for boxes). Edge-edge axes of near-parallel edges are skipped (the face axes
/// cover them); the small slack keeps the test conservative under rounding.
#[inline]
pub(crate) fn obb_separated(a: &Obb, b: &Obb, gap: f32) -> bool {
    const SLACK: f32 = 1e-6;
    // R[i][j] = a_i · b_j, stored as r[i][j], row by row as the face axes of a need
    // them (most pairs separate on one of those).
    let aa = [a.axes.x_axis, a.axes.y_axis, a.axes.z_axis];
    let ba = [b.axes.x_axis, b.axes.y_axis, b.axes.z_axis];
    let d = b.center - a.center;
    let ha = [a.half.x, a.half.y, a.half.z];
    let hb = [b.half.x, b.half.y, b.half.z];
    let mut t = [0.0f32; 3];
    let mut r = [[0.0f32; 3]; 3];
    let mut ar = [[0.0f32; 3]; 3];
    for i in 0..3 {
        for j in 0..3 {
            r[i][j] = aa[i].dot(ba[j]);
            ar[i][j] = r[i][j].abs() + SLACK;
        }
        t[i] = d.dot(aa[i]);
        let rb = hb[0] * ar[i][0] + hb[1] * ar[i][1] + hb[2] * ar[i][2];
        if t[i].abs() - ha[i] - rb > gap {
            return true;
        }
    }
    // Face axes of b.
    for j in 0..3 {
        let ra = ha[0] * ar[0][j] + ha[1] * ar[1][j] + ha[2] * ar[2][j];
        let tj = t[0] * r[0][j] + t[1] * r[1][j] + t[2] * r[2][j];
        if tj.abs() - ra - hb[j] > gap {
            return true;
        }
    }
    // Edge-edge axes a_i × b_j, |a_i × b_j| = sqrt(1 - R_ij²).
    for i in 0..3 {
        let (i1, i2) = ((i + 1) % 3, (i + 2) % 3);
        for j in 0..3 {
            let (j1, j2) = ((j + 1) % 3, (j + 2) % 3);
            let len2 = 1.0 - r[i][j] * r[i][j];
            if len2 < 1e-6 {
                continue;
            }
            let ra = ha[i1] * ar[i2][j] + ha[i2] * ar[i1][j];
            let rb = hb[j1] * ar[i][j2] + hb[j2] * ar[i][j1];
            let tl = (t[i2] * r[i1][j] - t[i1] * r[i2][j]).abs();
            let sep = tl - ra - rb;
            if sep > 0.0 && sep * sep > gap * gap * len2 {
                return true;
            }
        }
    }
    false
}

/// Axis-aligned boxes in structure-of-arrays form, in chunks of [`AabbSoa::LANES`]
/// padded with boxes that overlap nothing, so the overlap loop vectorises.
#[derive(Clone, Debug, Default)]
pub(crate) struct AabbSoa {
    chunks: Vec<AabbChunk>,
    len: usize,
}

/// [`AabbSoa::LANES`] boxes: per axis, their lower and upper bounds.
#[derive(Clone, Copy, Debug)]
struct AabbChunk {
    min: [[f32; AabbSoa::LANES]; 3],
    max: [[f32; AabbSoa::LANES]; 3],
}

impl AabbSoa {
    /// Boxes tested per chunk.
    pub const LANES: usize = 8;

    /// From `(centre, half extents)` pairs.
    pub fn new(boxes: &[(Vec3, Vec3)]) -> AabbSoa {
        let empty = AabbChunk { min: [[f32::INFINITY; Self::LANES]; 3], max: [[f32::NEG_INFINITY; Self::LANES]; 3] };
        let mut chunks = vec![empty; boxes.len().div_ceil(Self::LANES)];
        for (k, (c, h)) in boxes.iter().enumerate() {
            let chunk = &mut chunks[k / Self::LANES];
            for axis in 0..3 {
                chunk.min[axis][k % Self::LANES] = c[axis] - h[axis];
                chunk.max[axis][k % Self::LANES] = c[axis] + h[axis];
            }
        }
        AabbSoa { chunks, len: boxes.len() }
    }

    /// Number of (real) boxes.
    pub fn len(&self) -> usize {
        self.len
    }

    /// Calls `hit(k)` for every box `k` that overlaps the box `center ± half`, in
    /// increasing order, until `hit` returns `true` (then returns `true`).
    #[inline]
    pub fn overlapping(&self, center: Vec3, half: Vec3, mut hit: impl FnMut(usize) -> bool) -> bool {
        let lo = center - half;
        let hi = center + half;
        for (c, chunk) in self.chunks.iter().enumerate() {
            // The gap along each axis (positive when apart), the largest of the three.
            let mut gap = [0.0f32; Self::LANES];
            for (k, g) in gap.iter_mut().enumerate() {
                let gx = fmax(lo.x - chunk.max[0][k], chunk.min[0][k] - hi.x);
                let gy = fmax(lo.y - chunk.max[1][k], chunk.min[1][k] - hi.y);
                let gz = fmax(lo.z - chunk.max[2][k], chunk.min[2][k] - hi.z);
                *g = fmax(fmax(gx, gy), gz);
            }
            if gap.iter().fold(f32::INFINITY, |a, g| fmin(a, *g)) > 0.0 {
                continue;
            }
            let mut mask = 0u32;
            for (k, g) in gap.iter().enumerate() {
                mask |= ((*g <= 0.0) as u32) << k;
            }
            while mask != 0 {
                let k = mask.trailing_zeros() as usize;
                mask &= mask - 1;
                if hit(c * Self::LANES + k) {
                    return true;
                }
            }
        }
        false
    }
}

impl AabbSoa {
    /// Writes to `out[k]` the squared Euclidean distance between box `k` and the box
    /// `center ± half` (0 when they overlap); `out` must hold [`AabbSoa::padded_len`]
    /// values (the padding gets infinity).
    #[inline]
    pub fn gap2(&self, center: Vec3, half: Vec3, out: &mut [f32]) {
        let lo = center - half;
        let hi = center + half;
        for (chunk, o) in self.chunks.iter().zip(out.chunks_exact_mut(Self::LANES)) {
            for (k, g) in o.iter_mut().enumerate() {
                let gx = fmax(fmax(lo.x - chunk.max[0][k], chunk.min[0][k] - hi.x), 0.0);
                let gy = fmax(fmax(lo.y - chunk.max[1][k], chunk.min[1][k] - hi.y), 0.0);
                let gz = fmax(fmax(lo.z - chunk.max[2][k], chunk.min[2][k] - hi.z), 0.0);
                *g = gx * gx + gy * gy + gz * gz;
            }
        }
    }

    /// The number of values [`AabbSoa::gap2`] writes.
    pub fn padded_len(&self) -> usize {
        self.chunks.len() * Self::LANES
    }
}

/// Squared Euclidean distance between the boxes `ca ± ha` and `cb ± hb` (0 when they
/// overlap): a lower bound on the distance of anything inside them.
#[inline]
pub(crate) fn aabb_gap2(ca: Vec3, ha: Vec3, cb: Vec3, hb: Vec3) -> f32 {
    let g = ((ca - cb).abs() - ha - hb).max(Vec3::ZERO);
    g.length_squared()
}

/// `max` as one instruction (`maxps`); the bounds are never NaN.
#[inline(always)]
fn fmax(a: f32, b: f32) -> f32 {
    if a > b {
        a
    } else {
        b
    }
}

/// `min` as one instruction (`minps`).
#[inline(always)]
fn fmin(a: f32, b: f32) -> f32 {
    if a < b {
        a
    } else {
        b
    }
}

/// True when the boxes `ca ± ha` and `cb ± hb` overlap.
#[inline]
pub(crate) fn aabb_overlap(ca: Vec3, ha: Vec3, cb: Vec3, hb: Vec3) -> bool {
    let d = (ca - cb).abs();
    let s = ha + hb;
    d.x <= s.x && d.y <= s.y && d.z <= s.z
}

#[cfg(test)]
mod tests {
    use super::*;

    fn obb(center: [f32; 3], rot: Mat3, half: [f32; 3]) -> Obb {
        Obb { center: Vec3::from(center), axes: rot, half: Vec3::from(half) }
    }

    #[test]
    fn sat_is_a_lower_bound_on_distance() {
        // Two unit cubes 0.3 apart along x: separated by 0.29, not by 0.31.
        let a = obb([0.0; 3], Mat3::IDENTITY, [0.5; 3]);
        let b = obb([1.3, 0.0, 0.0], Mat3::IDENTITY, [0.5; 3]);
        assert!(obb_separated(&a, &b, 0.29));
        assert!(!obb_separated(&a, &b, 0.31));
        // Rotated about z by 45°: the corner of b points at a.
        let r = Mat3::from_rotation_z(std::f32::consts::FRAC_PI_4);
        let b = obb([0.5 + 0.5 * 2f32.sqrt() + 0.1, 0.0, 0.0], r, [0.5; 3]);
        assert!(obb_separated(&a, &b, 0.09));
        assert!(!obb_separated(&a, &b, 0.11));
        // Overlapping boxes are never separated.
        let b = obb([0.9, 0.2, -0.1], Mat3::from_rotation_x(0.3) * r, [0.5; 3]);
        assert!(!obb_separated(&a, &b, 0.0));
    }

    #[test]
    fn sat_edge_axes() {
        // Two boxes crossed edge to edge: a along x, b along y rotated 45° about its length,
        // above a: only an edge-edge axis (or a face axis of b) separates them.
        let a = obb([0.0; 3], Mat3::from_rotation_x(std::f32::consts::FRAC_PI_4), [1.0, 0.1, 0.1]);
        let b = obb([0.0, 0.0, 0.1 * 2f32.sqrt() * 2.0 + 0.05], Mat3::from_rotation_y(std::f32::consts::FRAC_PI_4), [0.1, 1.0, 0.1]);
        assert!(obb_separated(&a, &b, 0.04));
        assert!(!obb_separated(&a, &b, 0.06));
    }

    #[test]
    fn soa_overlaps_in_order() {
        let boxes: Vec<(Vec3, Vec3)> = (0..11).map(|k| (Vec3::new(k as f32, 0.0, 0.0), Vec3::splat(0.25))).collect();
        let soa = AabbSoa::new(&boxes);
        let mut seen = Vec::new();
        soa.overlapping(Vec3::new(4.5, 0.0, 0.0), Vec3::new(0.3, 0.1, 0.1), |k| {
            seen.push(k);
            false
        });
        assert_eq!(seen, vec![4, 5]);
        assert!(soa.overlapping(Vec3::new(10.0, 0.0, 0.0), Vec3::splat(0.1), |k| k == 10));
        assert!(!soa.overlapping(Vec3::new(0.0, 5.0, 0.0), Vec3::splat(0.1), |_| true));
    }
}
