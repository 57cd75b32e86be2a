//! The orbit camera: it circles a target point in the Z-up cell frame (metres), with
//! standard views and fit-to-scene, and maps between pixels and world rays for picking.

use glam::{Mat4, Vec2, Vec3, Vec4};
use std::str::FromStr;

/// An axis-aligned box in the cell frame, metres.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Bounds {
    /// Lowest corner.
    pub min: Vec3,
    /// Highest corner.
    pub max: Vec3,
}

impl Default for Bounds {
    fn default() -> Self {
        Bounds::EMPTY
    }
}

impl Bounds {
    /// The empty box (grows from nothing).
    pub const EMPTY: Bounds = Bounds { min: Vec3::splat(f32::INFINITY), max: Vec3::splat(f32::NEG_INFINITY) };

    /// Grows the box to hold `p` (non-finite points are ignored).
    pub fn add(&mut self, p: Vec3) {
        if p.is_finite() {
            self.min = self.min.min(p);
            self.max = self.max.max(p);
        }
    }

    /// Whether nothing was added.
    pub fn is_empty(&self) -> bool {
        self.min.x > self.max.x
    }

    /// Centre of the box (the origin when empty).
    pub fn center(&self) -> Vec3 {
        if self.is_empty() {
            Vec3::ZERO
        } else {
            (self.min + self.max) * 0.5
        }
    }

    /// The eight corners of the box from `lo` to `hi`.
    pub fn corners(lo: Vec3, hi: Vec3) -> [Vec3; 8] {
        std::array::from_fn(|i| Vec3::new(if i & 1 == 0 { lo.x } else { hi.x }, if i & 2 == 0 { lo.y } else { hi.y }, if i & 4 == 0 { lo.z } else { hi.z }))
    }

    /// Radius of the sphere around the box (1 m when empty).
    pub fn radius(&self) -> f32 {
        if self.is_empty() {
            1.0
        } else {
            ((self.max - self.min).length() * 0.5).max(0.05)
        }
    }
}

/// The standard views.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ViewPreset {
    /// From above the front-right corner, 30° down.
    Iso,
    /// Straight down the Z axis (X to the right).
    Top,
    /// From −Y towards +Y (the XZ plane).
    Front,
    /// From +X towards −X (the YZ plane).
    Side,
}

impl ViewPreset {
    /// All views, in menu order.
    pub const ALL: [ViewPreset; 4] = [ViewPreset::Iso, ViewPreset::Top, ViewPreset::Front, ViewPreset::Side];

    /// The view's name as the CLI spells it.
    pub fn name(self) -> &'static str {
        match self {
            ViewPreset::Iso => "iso",
            ViewPreset::Top => "top",
            ViewPreset::Front => "front",
            ViewPreset::Side => "side",
        }
    }

    /// (yaw, pitch) in radians of the eye seen from the target.
    fn angles(self) -> (f32, f32) {
        let d = std::f32::consts::PI / 180.0;
        match self {
            ViewPreset::Iso => (-55.0 * d, 30.0 * d),
            ViewPreset::Top => (-90.0 * d, MAX_PITCH),
            ViewPreset::Front => (-90.0 * d, 0.0),
            ViewPreset::Side => (0.0, 0.0),
        }
    }
}

impl FromStr for ViewPreset {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        ViewPreset::ALL.into_iter().find(|v| v.name() == s).ok_or_else(|| format!("unknown view '{s}' (expected iso, top, front or side)"))
    }
}

/// Pitch stays this far from straight up/down, so "up" is always defined.
const MAX_PITCH: f32 = 89.5 * std::f32::consts::PI / 180.0;

/// A camera circling `target` at `distance`, looking at it from `yaw` (about Z, from
/// +X) and `pitch` (above the XY plane), with a vertical field of view `fov_y`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct OrbitCamera {
    /// The point looked at, metres.
    pub target: Vec3,
    /// Azimuth of the eye around the target, radians.
    pub yaw: f32,
    /// Elevation of the eye above the target, radians.
    pub pitch: f32,
    /// Eye–target distance, metres.
    pub distance: f32,
    /// Vertical field of view, radians.
    pub fov_y: f32,
}

impl Default for OrbitCamera {
    fn default() -> Self {
        let (yaw, pitch) = ViewPreset::Iso.angles();
        OrbitCamera { target: Vec3::ZERO, yaw, pitch, distance: 8.0, fov_y: 35f32.to_radians() }
    }
}

impl OrbitCamera {
    /// A standard view of `bounds`, fitted for a landscape viewport.
    pub fn preset(view: ViewPreset, bounds: &Bounds) -> OrbitCamera {
        let mut c = OrbitCamera::default();
        c.set_view(view);
        c.fit(bounds);
        c
    }

    /// Turns to a standard view, keeping target and distance.
    pub fn set_view(&mut self, view: ViewPreset) {
        (self.yaw, self.pitch) = view.angles();
    }

    /// Centres on `bounds` and backs off until it fits a landscape viewport.
    pub fn fit(&mut self, bounds: &Bounds) {
        self.fit_aspect(bounds, 1.0);
    }

    /// Centres on `bounds` and backs off until it fits a viewport of this aspect ratio.
    pub fn fit_aspect(&mut self, bounds: &Bounds, aspect: f32) {
        self.fit_sphere(bounds, aspect);
        if bounds.is_empty() {
            return;
        }
        // The sphere is loose for flat cells: pull in until the box's corners fill the
        // view (a few fixed-point steps; perspective makes it not quite linear).
        let size = Vec2::new(1000.0 * aspect.max(1e-3), 1000.0);
        for _ in 0..6 {
            let (mut lo, mut hi) = (Vec2::splat(f32::INFINITY), Vec2::splat(f32::NEG_INFINITY));
            for c in Bounds::corners(bounds.min, bounds.max) {
                let Some(p) = self.project(c, size) else { return };
                lo = lo.min(p);
                hi = hi.max(p);
            }
            // Centre the projected box, then scale it to fill the view.
            let off = (lo + hi) * 0.5 - size * 0.5;
            self.pan(-off.x, -off.y, size.y);
            let extent = ((hi - lo) / size).max_element();
            if !(extent.is_finite() && extent > 1e-3) {
                return;
            }
            self.distance *= (extent / 0.92).clamp(0.5, 1.5);
        }
    }

    /// Centres on `bounds` and backs off until the sphere around them fits a viewport of
    /// this aspect ratio: looser than [`OrbitCamera::fit_aspect`], but it stays fitted
    /// from every direction (a camera that orbits while a film plays).
    pub fn fit_sphere(&mut self, bounds: &Bounds, aspect: f32) {
        let half_y = self.fov_y * 0.5;
        let half_x = (half_y.tan() * aspect.max(1e-3)).atan();
        self.target = bounds.center();
        self.distance = bounds.radius() / half_y.min(half_x).sin();
    }

    /// Turns the camera by a mouse drag of (dx, dy) pixels.
    pub fn orbit(&mut self, dx: f32, dy: f32) {
        const RAD_PER_PX: f32 = 0.008;
        self.yaw -= dx * RAD_PER_PX;
        self.pitch = (self.pitch + dy * RAD_PER_PX).clamp(-MAX_PITCH, MAX_PITCH);
    }

    /// Moves the target so that the scene follows a drag of (dx, dy) pixels in a
    /// viewport `viewport_height` pixels high.
    pub fn pan(&mut self, dx: f32, dy: f32, viewport_height: f32) {
        let per_px = 2.0 * self.distance * (self.fov_y * 0.5).tan() / viewport_height.max(1.0);
        let (right, up) = self.right_up();
        self.target += (-dx * right + dy * up) * per_px;
    }

    /// Multiplies the distance by `factor` (< 1 comes closer).
    pub fn zoom(&mut self, factor: f32) {
        if factor.is_finite() && factor > 0.0 {
            self.distance = (self.distance * factor).clamp(0.05, 1.0e4);
        }
    }

    /// Unit vector from the target to the eye.
    pub fn back(&self) -> Vec3 {
        let (sy, cy) = self.yaw.sin_cos();
        let (sp, cp) = self.pitch.sin_cos();
        Vec3::new(cp * cy, cp * sy, sp)
    }

    /// The eye position.
    pub fn eye(&self) -> Vec3 {
        self.target + self.back() * self.distance
    }

    /// Screen right and up as world vectors.
    fn right_up(&self) -> (Vec3, Vec3) {
        let back = self.back();
        let right = Vec3::Z.cross(back).normalize_or(Vec3::X);
        (right, back.cross(right))
    }

    /// Near and far clip distances.
    fn clip(&self) -> (f32, f32) {
        ((self.distance * 0.01).max(0.005), self.distance * 50.0 + 10.0)
    }

    /// World → clip space for a viewport of this aspect ratio (depth 0..1).
    pub fn view_proj(&self, aspect: f32) -> Mat4 {
        let (near, far) = self.clip();
        let proj = glam::camera::rh::proj::directx::perspective(self.fov_y, aspect.max(1e-3), near, far);
        let view = glam::camera::rh::view::look_at_mat4(self.eye(), self.target, Vec3::Z);
        proj * view
    }

    /// The world ray (origin, unit direction) under a pixel (origin top-left) of a
    /// viewport of `size` pixels.
    pub fn ray(&self, pixel: Vec2, size: Vec2) -> (Vec3, Vec3) {
        let inv = self.view_proj(size.x / size.y.max(1.0)).inverse();
        let ndc = Vec2::new(2.0 * pixel.x / size.x.max(1.0) - 1.0, 1.0 - 2.0 * pixel.y / size.y.max(1.0));
        let near = inv * Vec4::new(ndc.x, ndc.y, 0.0, 1.0);
        let far = inv * Vec4::new(ndc.x, ndc.y, 1.0, 1.0);
        let (a, b) = (near.truncate() / near.w, far.truncate() / far.w);
        (a, (b - a).normalize_or(-self.back()))
    }

    /// The pixel (origin top-left) where a world point appears, `None` behind the eye.
    pub fn project(&self, world: Vec3, size: Vec2) -> Option<Vec2> {
        let clip = self.view_proj(size.x / size.y.max(1.0)) * world.extend(1.0);
        if clip.w <= 1e-6 {
            return None;
        }
        let ndc = clip.truncate() / clip.w;
        Some(Vec2::new((ndc.x + 1.0) * 0.5 * size.x, (1.0 - ndc.y) * 0.5 * size.y))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn project_and_ray_agree() {
        let mut b = Bounds::EMPTY;
        b.add(Vec3::new(-2.0, -1.0, 0.0));
        b.add(Vec3::new(3.0, 2.0, 1.5));
        for view in ViewPreset::ALL {
            let cam = OrbitCamera::preset(view, &b);
            let size = Vec2::new(800.0, 600.0);
            let p = Vec3::new(0.7, 0.3, 0.9);
            let px = cam.project(p, size).unwrap();
            let (o, d) = cam.ray(px, size);
            let closest = o + d * (p - o).dot(d);
            assert!((closest - p).length() < 1e-3, "{view:?}: {closest} vs {p}");
        }
    }

    #[test]
    fn fit_keeps_the_box_on_screen() {
        let mut b = Bounds::EMPTY;
        b.add(Vec3::new(-4.0, -2.0, 0.0));
        b.add(Vec3::new(4.0, 2.0, 2.0));
        let cam = OrbitCamera::preset(ViewPreset::Iso, &b);
        let size = Vec2::new(1920.0, 1080.0);
        for &x in &[b.min.x, b.max.x] {
            for &y in &[b.min.y, b.max.y] {
                for &z in &[b.min.z, b.max.z] {
                    let px = cam.project(Vec3::new(x, y, z), size).unwrap();
                    assert!(px.x >= 0.0 && px.x <= size.x && px.y >= 0.0 && px.y <= size.y, "{px}");
                }
            }
        }
    }

    #[test]
    fn views_parse_by_name() {
        for v in ViewPreset::ALL {
            assert_eq!(v.name().parse::<ViewPreset>().unwrap(), v);
        }
        assert!("diagonal".parse::<ViewPreset>().is_err());
    }

    #[test]
    fn top_view_looks_down() {
        let cam = OrbitCamera::preset(ViewPreset::Top, &Bounds::EMPTY);
        assert!(cam.back().z > 0.99);
    }
}
