//! A conservative fit of a link's collision mesh: oriented boxes whose union contains
//! the whole mesh (every surface point, so every vertex, and for a closed mesh its whole
//! volume), made by cutting the mesh with planes. Boxes, because the collision hot path
//! tests boxes with its own GJK at a fraction of the cost of general convex hulls.
//!
//! Why it contains the mesh: a cut clips every triangle exactly at the plane, so each
//! side keeps precisely the mesh surface in its half-space. The solid's part in a cell
//! (an intersection of half-spaces) is bounded by that surface and by the cut faces,
//! whose outlines lie on clipped triangle edges; any convex set holding the clipped
//! vertices (here a box around them) therefore holds the surface part, the cut faces and
//! so the solid part.
//!
//! The cuts are chosen greedily: every part tries planes across the link frame's axes
//! and its own principal axes at evenly spaced offsets, and the cut that removes the
//! most box volume is made first, until a link has its most pieces or no cut removes a
//! worthwhile share of the volume. Each box takes the smallest of several orientations:
//! the link frame's, the part's principal axes, and turns about each link axis.

use glam::{DMat3, DVec3, Vec3};

/// How far the fit goes.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FitOptions {
    /// The most convex pieces per link.
    pub max_pieces: usize,
    /// A cut is made only if it removes at least this share of the link's single-hull
    /// volume.
    pub min_gain: f64,
    /// Cut offsets tried per axis (evenly spaced inside the part's extent).
    pub offsets: usize,
    /// The link's own joint axis (through the link origin, link frame), when it has one:
    /// a part may then take a cylinder about it instead of a box, which turning that
    /// joint leaves in place (the segment checks exploit that).
    pub axis: Option<DVec3>,
}

impl Default for FitOptions {
    fn default() -> FitOptions {
        FitOptions { max_pieces: 8, min_gain: 0.01, offsets: 15, axis: None }
    }
}

/// One piece in the link frame, metres: an oriented box, or a cylinder along its third
/// axis (`round`; radius `half.x` = `half.y`, half length `half.z`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FitBox {
    /// Centre.
    pub center: DVec3,
    /// Orientation: the piece's axes are the columns.
    pub axes: DMat3,
    /// Half extents along the axes.
    pub half: DVec3,
    /// A cylinder about `axes.z_axis` rather than a box.
    pub round: bool,
    /// Volume, m³.
    pub volume: f64,
}

impl FitBox {
    /// How far `p` is outside the piece (≤ 0 inside): the largest of the face distances.
    pub fn outside(&self, p: Vec3) -> f64 {
        let l = self.axes.transpose() * (p.as_dvec3() - self.center);
        if self.round {
            ((l.x * l.x + l.y * l.y).sqrt() - self.half.x).max(l.z.abs() - self.half.z)
        } else {
            (l.abs() - self.half).max_element()
        }
    }
}

/// Smallest half extent of a box, metres (a flat part still gets a solid box).
const MIN_HALF: f64 = 0.5e-3;

/// The fit of one link and what it costs in volume.
#[derive(Clone, Debug)]
pub struct LinkFit {
    /// The pieces.
    pub pieces: Vec<FitBox>,
    /// Volume of the mesh itself (m³), when it is closed (every edge shared by exactly
    /// two triangles); otherwise `None`.
    pub mesh_volume: Option<f64>,
    /// Volume of the mesh's single convex hull, m³ (what one hull per link, the usual
    /// upstream collision mesh, costs).
    pub hull_volume: f64,
    /// Volume of the pieces together, m³.
    pub model_volume: f64,
    /// The largest distance of a mesh vertex outside every piece, metres (0 when all
    /// are inside; only rounding could make it positive).
    pub worst_outside: f64,
}

type Tri = [Vec3; 3];

/// A part of the mesh in one cell and its hull.
struct Part {
    tris: Vec<Tri>,
    hull: FitBox,
    /// The best cut and the two sides it makes, found when the part was made.
    best: Option<(f64, Box<(Part, Part)>)>,
}

/// Fits convex pieces to the triangles of one link (link frame, metres).
pub fn fit_link(vertices: &[Vec3], triangles: &[[u32; 3]], options: &FitOptions) -> Result<LinkFit, String> {
    Ok(fit_link_stages(vertices, triangles, options)?.pop().expect("at least the one-piece stage"))
}

/// The fit after every cut: entry `k` has `k + 1` pieces (fewer entries than
/// `options.max_pieces` when no cut is worth making). The greedy cuts do not depend on
/// how many follow, so this is the fit for every piece count at the cost of one.
pub fn fit_link_stages(vertices: &[Vec3], triangles: &[[u32; 3]], options: &FitOptions) -> Result<Vec<LinkFit>, String> {
    if let Some(t) = triangles.iter().find(|t| t.iter().any(|&i| i as usize >= vertices.len())) {
        return Err(format!("triangle {t:?} names a vertex that does not exist"));
    }
    if vertices.iter().any(|v| !v.is_finite()) {
        return Err("a vertex is not finite".into());
    }
    let tris: Vec<Tri> = triangles.iter().map(|t| t.map(|i| vertices[i as usize])).collect();
    let whole = box_of(&tris, options.axis).ok_or("the mesh has no triangles")?;
    let hull_volume = hull_volume(&tris).ok_or("the mesh is flat or has fewer than four points off one plane")?;
    let mesh_volume = closed_volume(vertices, triangles);
    let stage = |parts: &[Part]| {
        let pieces: Vec<FitBox> = parts.iter().map(|p| p.hull).collect();
        let model_volume = pieces.iter().map(|p| p.volume).sum();
        let worst_outside = vertices.iter().map(|v| outside_all(&pieces, *v)).fold(0.0, f64::max);
        LinkFit { mesh_volume, hull_volume, model_volume, worst_outside, pieces }
    };
    let threshold = options.min_gain * whole.volume;
    let mut parts = vec![make_part(tris, whole, options, threshold, options.max_pieces > 1)];
    let mut stages = vec![stage(&parts)];
    while parts.len() < options.max_pieces.max(1) {
        let Some((k, _)) = parts.iter().enumerate().filter_map(|(k, p)| p.best.as_ref().map(|b| (k, b.0))).max_by(|a, b| a.1.total_cmp(&b.1)) else { break };
        let part = parts.swap_remove(k);
        let (_, sides) = part.best.expect("chosen for its cut");
        let (a, b) = *sides;
        let room = parts.len() + 2 < options.max_pieces;
        parts.push(rescore(a, options, threshold, room));
        parts.push(rescore(b, options, threshold, room));
        stages.push(stage(&parts));
    }
    Ok(stages)
}

/// A part with its best cut searched when `search` (there is room for more pieces).
fn make_part(tris: Vec<Tri>, hull: FitBox, options: &FitOptions, threshold: f64, search: bool) -> Part {
    let mut part = Part { tris, hull, best: None };
    if search {
        part.best = best_cut(&part, options).filter(|(gain, _)| *gain >= threshold);
    }
    part
}

fn rescore(p: Part, options: &FitOptions, threshold: f64, search: bool) -> Part {
    make_part(p.tris, p.hull, options, threshold, search)
}

/// The cut of `part` that removes the most box volume, with the two sides.
fn best_cut(part: &Part, options: &FitOptions) -> Option<(f64, Box<(Part, Part)>)> {
    let mut best: Option<(f64, Box<(Part, Part)>)> = None;
    for n in cut_axes(&part.tris) {
        let (lo, hi) = part.tris.iter().flatten().fold((f32::INFINITY, f32::NEG_INFINITY), |(lo, hi), v| (lo.min(n.dot(*v)), hi.max(n.dot(*v))));
        if hi - lo < 1e-3 {
            continue;
        }
        for k in 1..=options.offsets {
            let d = lo + (hi - lo) * k as f32 / (options.offsets + 1) as f32;
            let (left, right) = split(&part.tris, n, d);
            let (Some(bl), Some(br)) = (box_of(&left, options.axis), box_of(&right, options.axis)) else { continue };
            let gain = part.hull.volume - bl.volume - br.volume;
            if best.as_ref().is_none_or(|b| gain > b.0) {
                best = Some((gain, Box::new((Part { tris: left, hull: bl, best: None }, Part { tris: right, hull: br, best: None }))));
            }
        }
    }
    best
}

/// The smallest box around the triangles' corners among the candidate orientations:
/// the link frame, the principal axes, and turns of 7.5° … 82.5° about each link axis;
/// or the cylinder about `axis` (through the origin) when that is smaller. `None`
/// without triangles.
fn box_of(tris: &[Tri], axis: Option<DVec3>) -> Option<FitBox> {
    if tris.is_empty() {
        return None;
    }
    let pts: Vec<DVec3> = tris.iter().flatten().map(|v| v.as_dvec3()).collect();
    let mut frames = vec![DMat3::IDENTITY];
    let [a, b, _] = principal_axes(tris);
    let c = a.cross(b);
    if c.length() > 0.5 {
        frames.push(DMat3::from_cols(a, b, c.normalize()));
    }
    for k in 1..12 {
        let t = (k as f64 * 7.5).to_radians();
        frames.extend([DMat3::from_rotation_x(t), DMat3::from_rotation_y(t), DMat3::from_rotation_z(t)]);
    }
    frames
        .into_iter()
        .map(|axes| {
            let t = axes.transpose();
            let (lo, hi) = pts.iter().fold((DVec3::INFINITY, DVec3::NEG_INFINITY), |(lo, hi), p| {
                let l = t * *p;
                (lo.min(l), hi.max(l))
            });
            let half = ((hi - lo) * 0.5).max(DVec3::splat(MIN_HALF));
            FitBox { center: axes * ((lo + hi) * 0.5), axes, half, round: false, volume: 8.0 * half.x * half.y * half.z }
        })
        .chain(axis.and_then(|u| coaxial_cylinder(&pts, u)))
        .min_by(|x, y| x.volume.total_cmp(&y.volume))
}

/// The cylinder about the line through the origin along `u` around the points.
fn coaxial_cylinder(pts: &[DVec3], u: DVec3) -> Option<FitBox> {
    let z = u.try_normalize()?;
    let x = z.any_orthonormal_vector();
    let axes = DMat3::from_cols(x, z.cross(x), z);
    let (mut lo, mut hi, mut r2) = (f64::INFINITY, f64::NEG_INFINITY, 0.0f64);
    for p in pts {
        let a = p.dot(z);
        lo = lo.min(a);
        hi = hi.max(a);
        r2 = r2.max((*p - z * a).length_squared());
    }
    // A hair wider than the farthest point: rounding must not leave it outside.
    let r = r2.sqrt().max(MIN_HALF) * (1.0 + 1e-9) + 1e-7;
    let h = ((hi - lo) * 0.5).max(MIN_HALF);
    Some(FitBox { center: z * ((lo + hi) * 0.5), axes, half: DVec3::new(r, r, h), round: true, volume: std::f64::consts::PI * r * r * 2.0 * h })
}

/// The link frame's axes and the part's principal axes (those not close to one of the
/// first three).
fn cut_axes(tris: &[Tri]) -> Vec<Vec3> {
    let mut axes = vec![Vec3::X, Vec3::Y, Vec3::Z];
    for v in principal_axes(tris) {
        let v = v.as_vec3().normalize_or_zero();
        if v != Vec3::ZERO && axes.iter().all(|a| a.dot(v).abs() < 0.98) {
            axes.push(v);
        }
    }
    axes
}

/// The principal axes of the triangles' corners (eigenvectors of their covariance).
fn principal_axes(tris: &[Tri]) -> [DVec3; 3] {
    let pts: Vec<DVec3> = tris.iter().flatten().map(|v| v.as_dvec3()).collect();
    let mean = pts.iter().copied().sum::<DVec3>() / pts.len().max(1) as f64;
    let mut cov = [[0.0f64; 3]; 3];
    for p in &pts {
        let d = *p - mean;
        for (i, row) in cov.iter_mut().enumerate() {
            for (j, c) in row.iter_mut().enumerate() {
                *c += d[i] * d[j];
            }
        }
    }
    symmetric_eigenvectors(cov)
}

/// The eigenvectors of a symmetric 3×3 matrix (cyclic Jacobi rotations).
fn symmetric_eigenvectors(mut a: [[f64; 3]; 3]) -> [DVec3; 3] {
    let mut v = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
    for _ in 0..50 {
        let off = a[0][1].abs() + a[0][2].abs() + a[1][2].abs();
        if off < 1e-15 * (a[0][0].abs() + a[1][1].abs() + a[2][2].abs()).max(1e-300) {
            break;
        }
        for (p, q) in [(0, 1), (0, 2), (1, 2)] {
            if a[p][q].abs() < 1e-300 {
                continue;
            }
            let theta = (a[q][q] - a[p][p]) / (2.0 * a[p][q]);
            let t = theta.signum() / (theta.abs() + (theta * theta + 1.0).sqrt());
            let t = if theta == 0.0 { 1.0 } else { t };
            let (c, s) = (1.0 / (t * t + 1.0).sqrt(), t / (t * t + 1.0).sqrt());
            // A ← Jᵀ A J and V ← V J for the rotation J in the (p, q) plane.
            for row in a.iter_mut() {
                let (akp, akq) = (row[p], row[q]);
                row[p] = c * akp - s * akq;
                row[q] = s * akp + c * akq;
            }
            let (rp, rq) = (a[p], a[q]);
            for k in 0..3 {
                a[p][k] = c * rp[k] - s * rq[k];
                a[q][k] = s * rp[k] + c * rq[k];
            }
            for row in v.iter_mut() {
                let (vp, vq) = (row[p], row[q]);
                row[p] = c * vp - s * vq;
                row[q] = s * vp + c * vq;
            }
        }
    }
    [0, 1, 2].map(|k| DVec3::new(v[0][k], v[1][k], v[2][k]))
}

/// The triangles clipped to each side of the plane `n·x = d`.
fn split(tris: &[Tri], n: Vec3, d: f32) -> (Vec<Tri>, Vec<Tri>) {
    let (mut left, mut right) = (Vec::new(), Vec::new());
    for t in tris {
        let s = t.map(|v| n.dot(v) - d);
        if s.iter().all(|&x| x <= 0.0) {
            left.push(*t);
        } else if s.iter().all(|&x| x >= 0.0) {
            right.push(*t);
        } else {
            fan(&clip(t, &s, -1.0), &mut left);
            fan(&clip(t, &s, 1.0), &mut right);
        }
    }
    (left, right)
}

/// The polygon of triangle `t` on the side where `sign · s ≥ 0` (`s` the signed
/// distances of its corners).
fn clip(t: &Tri, s: &[f32; 3], sign: f32) -> Vec<Vec3> {
    let mut out = Vec::with_capacity(4);
    for i in 0..3 {
        let j = (i + 1) % 3;
        let (a, b) = (sign * s[i], sign * s[j]);
        if a >= 0.0 {
            out.push(t[i]);
        }
        if (a > 0.0 && b < 0.0) || (a < 0.0 && b > 0.0) {
            let u = a / (a - b);
            out.push(t[i] + (t[j] - t[i]) * u);
        }
    }
    out
}

fn fan(poly: &[Vec3], out: &mut Vec<Tri>) {
    for k in 2..poly.len() {
        out.push([poly[0], poly[k - 1], poly[k]]);
    }
}

/// The volume of the convex hull of the triangles' corners, `None` when flat or empty
/// (parry's hull may panic on degenerate input; that is `None` too).
fn hull_volume(tris: &[Tri]) -> Option<f64> {
    let mut pts: Vec<Vec3> = tris.iter().flatten().copied().collect();
    pts.sort_by(|a, b| a.x.total_cmp(&b.x).then(a.y.total_cmp(&b.y)).then(a.z.total_cmp(&b.z)));
    pts.dedup();
    if pts.len() < 4 {
        return None;
    }
    let (vertices, triangles) = std::panic::catch_unwind(|| parry3d::transformation::try_convex_hull(&pts)).ok()?.ok()?;
    let center = vertices.iter().map(|v| v.as_dvec3()).sum::<DVec3>() / vertices.len().max(1) as f64;
    let volume: f64 = triangles
        .iter()
        .map(|t| {
            let [a, b, c] = t.map(|i| vertices[i as usize].as_dvec3() - center);
            a.dot(b.cross(c)).abs() / 6.0
        })
        .sum();
    (volume > 1e-12).then_some(volume)
}

/// How far `p` is outside the nearest piece (0 when inside one).
fn outside_all(pieces: &[FitBox], p: Vec3) -> f64 {
    pieces.iter().map(|b| b.outside(p)).fold(f64::INFINITY, f64::min).max(0.0)
}

/// The enclosed volume of a closed mesh (every edge used by exactly two triangles, in
/// opposite directions); `None` otherwise.
pub fn closed_volume(vertices: &[Vec3], triangles: &[[u32; 3]]) -> Option<f64> {
    use std::collections::HashMap;
    // Weld coincident vertices first: STL repeats them per triangle.
    let mut ids: HashMap<[u32; 3], u32> = HashMap::new();
    let key = |v: Vec3| [v.x.to_bits(), v.y.to_bits(), v.z.to_bits()];
    let welded: Vec<u32> = vertices
        .iter()
        .map(|v| {
            let n = ids.len() as u32;
            *ids.entry(key(*v)).or_insert(n)
        })
        .collect();
    let mut edges: HashMap<(u32, u32), i32> = HashMap::new();
    let mut volume = 0.0;
    for t in triangles {
        let w = t.map(|i| welded[i as usize]);
        if w[0] == w[1] || w[1] == w[2] || w[0] == w[2] {
            continue;
        }
        for i in 0..3 {
            let (a, b) = (w[i], w[(i + 1) % 3]);
            *edges.entry((a.min(b), a.max(b))).or_default() += if a < b { 1 } else { -1 };
        }
        let [a, b, c] = t.map(|i| vertices[i as usize].as_dvec3());
        volume += a.dot(b.cross(c)) / 6.0;
    }
    // Closed and consistently oriented: each edge once each way.
    let closed = !edges.is_empty() && edges.values().all(|&c| c == 0);
    (closed && volume.abs() > 0.0).then_some(volume.abs())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// An L made of two boxes (closed, outward triangles).
    fn l_shape() -> (Vec<Vec3>, Vec<[u32; 3]>) {
        let mut v = Vec::new();
        let mut t = Vec::new();
        for (lo, hi) in [(Vec3::new(0.0, 0.0, 0.0), Vec3::new(1.0, 0.2, 0.2)), (Vec3::new(0.0, 0.0, 0.2), Vec3::new(0.2, 0.2, 1.0))] {
            let base = v.len() as u32;
            for i in 0..8 {
                v.push(Vec3::new(if i & 1 == 0 { lo.x } else { hi.x }, if i & 2 == 0 { lo.y } else { hi.y }, if i & 4 == 0 { lo.z } else { hi.z }));
            }
            for f in [[0, 2, 3, 1], [4, 5, 7, 6], [0, 1, 5, 4], [2, 6, 7, 3], [0, 4, 6, 2], [1, 3, 7, 5]] {
                t.push([base + f[0], base + f[1], base + f[2]]);
                t.push([base + f[0], base + f[2], base + f[3]]);
            }
        }
        (v, t)
    }

    #[test]
    fn an_l_shape_is_fitted_tightly_and_contained() {
        let (v, t) = l_shape();
        let fit = fit_link(&v, &t, &FitOptions::default()).unwrap();
        // Two boxes, 0.04 + 0.032 m³ (they touch at z = 0.2 but are two closed boxes).
        let truth = 0.04 + 0.032;
        assert!((fit.mesh_volume.unwrap() - truth).abs() < 1e-6, "{:?}", fit.mesh_volume);
        assert!(fit.hull_volume > 1.8 * truth, "one hull is fat: {}", fit.hull_volume);
        assert!(fit.model_volume < 1.05 * truth, "cut into the two boxes: {} pieces, {}", fit.pieces.len(), fit.model_volume);
        assert!(fit.worst_outside < 1e-6);
        // Every point of the surface is inside: sample the triangles.
        for tri in &t {
            let [a, b, c] = tri.map(|i| v[i as usize]);
            for (u, w) in [(0.2, 0.3), (0.6, 0.1), (0.1, 0.8), (0.33, 0.33)] {
                let p = a + (b - a) * u + (c - a) * w;
                assert!(outside_all(&fit.pieces, p) < 1e-5, "{p}");
            }
        }
    }

    #[test]
    fn a_cut_triangle_keeps_both_halves() {
        let t = [Vec3::ZERO, Vec3::X, Vec3::Y];
        let (l, r) = split(&[t], Vec3::X, 0.5);
        let area = |ts: &[Tri]| ts.iter().map(|t| (t[1] - t[0]).cross(t[2] - t[0]).length() * 0.5).sum::<f32>();
        assert!((area(&l) + area(&r) - 0.5).abs() < 1e-6);
        assert!(l.iter().flatten().all(|p| p.x <= 0.5 + 1e-6) && r.iter().flatten().all(|p| p.x >= 0.5 - 1e-6));
    }

    #[test]
    fn jacobi_finds_the_principal_axes() {
        // Covariance of a cloud stretched along (1, 1, 0).
        let u = DVec3::new(1.0, 1.0, 0.0).normalize();
        let m = |i: usize, j: usize| 4.0 * u[i] * u[j] + if i == j { 0.1 } else { 0.0 };
        let vs = symmetric_eigenvectors([[m(0, 0), m(0, 1), m(0, 2)], [m(1, 0), m(1, 1), m(1, 2)], [m(2, 0), m(2, 1), m(2, 2)]]);
        assert!(vs.iter().any(|v| v.dot(u).abs() > 1.0 - 1e-9), "{vs:?}");
        for (i, a) in vs.iter().enumerate() {
            for b in &vs[i + 1..] {
                assert!(a.dot(*b).abs() < 1e-9);
            }
        }
    }

    #[test]
    fn an_open_mesh_has_no_volume() {
        let (v, mut t) = l_shape();
        t.pop();
        assert_eq!(closed_volume(&v, &t), None);
    }
}
