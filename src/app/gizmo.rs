//! Translate handles for a point in the 3D view: three axis arrows (X red, Y green,
//! Z blue) drawn as egui shapes over the viewport, a constant size on screen; dragging
//! an arrow moves the point along that axis, following the mouse ray.

use egui::{Color32, Pos2, Stroke, Vec2};
use glam::Vec3;

/// Maps between the world and the viewport (points, origin top-left of the viewport).
pub trait Projection {
    /// Where a world point appears, `None` behind the eye.
    fn project(&self, world: Vec3) -> Option<Pos2>;
    /// The world ray (origin, unit direction) under a viewport position.
    fn ray(&self, at: Pos2) -> (Vec3, Vec3);
}

/// Arrow length on screen, points.
const ARROW_PX: f32 = 80.0;
/// How close the pointer must be to an arrow to grab it, points.
const GRAB_PX: f32 = 7.0;

const AXES: [Vec3; 3] = [Vec3::X, Vec3::Y, Vec3::Z];
const COLORS: [Color32; 3] = [Color32::from_rgb(235, 70, 70), Color32::from_rgb(80, 210, 80), Color32::from_rgb(80, 140, 255)];

/// A drag in progress.
#[derive(Clone, Copy, Debug)]
struct Drag {
    axis: usize,
    start: Vec3,
    start_param: f32,
}

/// The handles' state between frames.
#[derive(Clone, Debug, Default)]
pub struct Gizmo {
    drag: Option<Drag>,
}

/// The pointer as the handles see it.
#[derive(Clone, Copy, Debug, Default)]
pub struct PointerInput {
    /// Position in the viewport (`None`: outside).
    pub pos: Option<Pos2>,
    /// Primary button pressed this frame.
    pub pressed: bool,
    /// Primary button held.
    pub down: bool,
}

/// What the handles did this frame.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct GizmoOutput {
    /// The pointer is over an arrow (the view should not orbit).
    pub hovered: bool,
    /// An arrow is being dragged.
    pub active: bool,
    /// The new position of the point while dragging.
    pub moved_to: Option<Vec3>,
    /// The drag ended this frame.
    pub released: bool,
}

impl Gizmo {
    /// True while an arrow is dragged.
    pub fn is_dragging(&self) -> bool {
        self.drag.is_some()
    }

    /// Draws the handles of `point` with `painter` (its clip rect the viewport, whose top
    /// left corner is `origin`) and handles the pointer.
    pub fn show(&mut self, painter: &egui::Painter, origin: Pos2, view: &dyn Projection, point: Vec3, input: PointerInput) -> GizmoOutput {
        let PointerInput { pos: pointer, pressed, down } = input;
        let mut out = GizmoOutput::default();
        let Some(center) = view.project(point) else {
            self.drag = None;
            return out;
        };
        let arrows: Vec<Option<(Pos2, Pos2)>> = AXES.iter().map(|&axis| screen_arrow(view, point, center, axis)).collect();
        let hovered_axis = match (self.drag, pointer) {
            (Some(d), _) => Some(d.axis),
            (None, Some(p)) => {
                arrows.iter().enumerate().filter_map(|(i, a)| a.map(|(s, e)| (i, distance_to_segment(p, s, e)))).filter(|(_, d)| *d <= GRAB_PX).min_by(|a, b| a.1.total_cmp(&b.1)).map(|(i, _)| i)
            }
            _ => None,
        };
        out.hovered = hovered_axis.is_some();
        // Pointer handling.
        if let (Some(axis), Some(p), true, None) = (hovered_axis, pointer, pressed, self.drag) {
            if let Some(s) = axis_param(view, point, AXES[axis], p) {
                self.drag = Some(Drag { axis, start: point, start_param: s });
            }
        }
        if let Some(d) = self.drag {
            if !down {
                self.drag = None;
                out.released = true;
            } else if let Some(p) = pointer {
                out.active = true;
                if let Some(s) = axis_param(view, d.start, AXES[d.axis], p) {
                    out.moved_to = Some(d.start + AXES[d.axis] * (s - d.start_param));
                }
            }
        }
        // Drawing.
        let o = origin.to_vec2();
        for (i, a) in arrows.iter().enumerate() {
            let Some((s, e)) = a else { continue };
            let hot = hovered_axis == Some(i);
            let color = if hot { Color32::from_rgb(255, 230, 90) } else { COLORS[i] };
            let width = if hot { 3.5 } else { 2.5 };
            painter.line_segment([*s + o, *e + o], Stroke::new(width, color));
            let dir = (*e - *s).normalized();
            let side = Vec2::new(-dir.y, dir.x);
            let tip = *e + o + dir * 12.0;
            painter.add(egui::Shape::convex_polygon(vec![tip, *e + o + side * 6.0, *e + o - side * 6.0], color, Stroke::NONE));
            painter.text(tip + dir * 8.0, egui::Align2::CENTER_CENTER, ["X", "Y", "Z"][i], egui::FontId::proportional(12.0), color);
        }
        painter.circle(center + o, 4.0, Color32::WHITE, Stroke::new(1.0, Color32::BLACK));
        out
    }
}

/// The arrow of `axis` on screen (start, end), `None` when it points at the eye.
fn screen_arrow(view: &dyn Projection, point: Vec3, center: Pos2, axis: Vec3) -> Option<(Pos2, Pos2)> {
    // Probe a short step along the axis to find its screen direction.
    let (o, _) = view.ray(center);
    let step = ((point - o).length() * 0.05).max(1e-3);
    let q = view.project(point + axis * step)?;
    let d = q - center;
    if d.length() < 1e-3 {
        return None;
    }
    // Shorter when the axis points towards the eye, so arrows do not cover each other.
    let (_, dir) = view.ray(center);
    let foreshortening = (1.0 - axis.dot(dir).abs()).clamp(0.15, 1.0).sqrt();
    Some((center, center + d.normalized() * ARROW_PX * foreshortening))
}

/// The parameter along the line `point + s·axis` closest to the ray under `at`;
/// `None` when the ray runs (nearly) along the axis.
pub fn axis_param(view: &dyn Projection, point: Vec3, axis: Vec3, at: Pos2) -> Option<f32> {
    let (o, d) = view.ray(at);
    let w0 = point - o;
    let b = axis.dot(d);
    let denom = 1.0 - b * b;
    if denom < 1e-4 {
        return None;
    }
    let s = (b * d.dot(w0) - axis.dot(w0)) / denom;
    s.is_finite().then_some(s)
}

/// Distance from `p` to the segment `a`–`b`.
fn distance_to_segment(p: Pos2, a: Pos2, b: Pos2) -> f32 {
    let ab = b - a;
    let t = ((p - a).dot(ab) / ab.length_sq().max(1e-9)).clamp(0.0, 1.0);
    (a + ab * t - p).length()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A camera looking down −Y at the origin from y = −10, 1 point = 1 cm at the origin.
    struct Front;
    impl Projection for Front {
        fn project(&self, w: Vec3) -> Option<Pos2> {
            Some(Pos2::new(400.0 + w.x * 100.0, 300.0 - w.z * 100.0))
        }
        fn ray(&self, at: Pos2) -> (Vec3, Vec3) {
            (Vec3::new((at.x - 400.0) / 100.0, -10.0, (300.0 - at.y) / 100.0), Vec3::Y)
        }
    }

    #[test]
    fn the_axis_parameter_follows_the_pointer() {
        let s0 = axis_param(&Front, Vec3::ZERO, Vec3::X, Pos2::new(400.0, 300.0)).unwrap();
        let s1 = axis_param(&Front, Vec3::ZERO, Vec3::X, Pos2::new(450.0, 320.0)).unwrap();
        assert!((s1 - s0 - 0.5).abs() < 1e-5, "{s0} {s1}");
        // Y runs along the view ray: no parameter.
        assert!(axis_param(&Front, Vec3::ZERO, Vec3::Y, Pos2::new(450.0, 320.0)).is_none());
    }

    #[test]
    fn dragging_the_z_arrow_moves_the_point_up() {
        let ctx = egui::Context::default();
        let mut g = Gizmo::default();
        let mut moved = None;
        let mut out = ctx.run_ui(Default::default(), |ui| {
            let painter = ui.painter().clone();
            // Press on the Z arrow (drawn upwards from the centre).
            let at = |y: f32, pressed: bool, down: bool| PointerInput { pos: Some(Pos2::new(400.0, y)), pressed, down };
            let out = g.show(&painter, Pos2::ZERO, &Front, Vec3::ZERO, at(260.0, true, true));
            assert!(out.hovered);
            let out = g.show(&painter, Pos2::ZERO, &Front, Vec3::ZERO, at(240.0, false, true));
            moved = out.moved_to;
            let out = g.show(&painter, Pos2::ZERO, &Front, Vec3::ZERO, at(240.0, false, false));
            assert!(out.released);
        });
        out.textures_delta.clear();
        let m = moved.unwrap();
        assert!((m.z - 0.2).abs() < 1e-4 && m.x.abs() < 1e-6, "{m}");
    }
}
