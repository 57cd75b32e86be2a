//! The 3D view: the renderer of [`crate::render`] inside an egui_wgpu paint callback
//! (GPU objects in `callback_resources`; `prepare` renders the scene into an offscreen
//! target of the viewport's pixel size with egui's encoder, `paint` blits it), the
//! orbit camera (left drag orbits, right or middle drag or Shift+drag pans, the wheel
//! zooms), picking and hover tooltips, the translate handles of a selected target and
//! arrow-key nudges.
//!
//! The scene is rendered only when it or the camera changed; otherwise the last image
//! is blitted again (texel for texel). On a CPU renderer (lavapipe) changes are drawn
//! as drafts with one sample instead of 4× MSAA: at half resolution (magnified) while
//! the camera, a handle or playback moves, at full resolution while an optimiser run
//! updates the tours; the full-quality render follows once the view has been still
//! for [`SETTLE_S`] and no run is live.

use super::gizmo::{Gizmo, PointerInput, Projection};
use super::pick::pick;
use super::{Document, UiState};
use crate::cell::Cell;
use crate::geom::{joints_to_deg, Joints};
use crate::render::{build_scene, Blit, Bounds, Layers, OrbitCamera, RenderTarget, Renderer, RoadmapView, Scene, SceneInput, Selection, ViewPreset};
use crate::solution::{PointKind, Solution};
use egui::{Pos2, Rect, Sense, Ui, Vec2};
use glam::Vec3;
use std::hash::{Hash, Hasher};
use std::sync::Arc;

/// The GPU side, kept in egui_wgpu's `callback_resources`.
pub struct ViewportGpu {
    /// Full quality (MSAA).
    fine: Pass,
    /// Drafts on a CPU renderer: one sample (MSAA costs lavapipe about three times the
    /// time of a plain render).
    draft: Option<Pass>,
    blit: Blit,
    format: wgpu::TextureFormat,
    /// The adapter can view a texture in a second format (not on GL).
    view_formats: bool,
    /// What the blit shows now (scene, camera, size, quality), so an unchanged view is
    /// only blitted, not rendered again.
    rendered: Option<u64>,
    /// Frames actually rendered.
    renders: u64,
}

/// A renderer of one sample count and its target.
struct Pass {
    renderer: Renderer,
    target: Option<RenderTarget>,
}

impl Pass {
    fn new(device: &wgpu::Device, format: wgpu::TextureFormat, samples: u32) -> Pass {
        Pass { renderer: Renderer::new(device, format, samples), target: None }
    }
}

impl ViewportGpu {
    /// Creates the renderer for egui's target format and registers it with egui_wgpu.
    /// Returns the MSAA sample count used and whether the adapter is a CPU renderer.
    pub fn install(rs: &egui_wgpu::RenderState) -> (u32, bool) {
        let format = crate::render::gpu::COLOR_FORMAT;
        let flags = rs.adapter.get_texture_format_features(format).flags;
        let samples = if flags.sample_count_supported(4) { 4 } else { 1 };
        let cpu = rs.adapter.get_info().device_type == wgpu::DeviceType::Cpu;
        let draft = (cpu && samples > 1).then(|| Pass::new(&rs.device, format, 1));
        let view_formats = crate::render::gpu::supports_view_formats(&rs.adapter);
        let gpu = ViewportGpu { fine: Pass::new(&rs.device, format, samples), draft, blit: Blit::new(&rs.device, rs.target_format), format, view_formats, rendered: None, renders: 0 };
        rs.renderer.write().callback_resources.insert(gpu);
        (samples, cpu)
    }

    /// How many times the 3D scene was rendered (not just blitted) so far.
    pub fn renders(rs: &egui_wgpu::RenderState) -> u64 {
        rs.renderer.read().callback_resources.get::<ViewportGpu>().map_or(0, |g| g.renders)
    }
}

/// One frame's draw of the view.
struct ViewCallback {
    scene: Arc<Scene>,
    camera: OrbitCamera,
    size: [u32; 2],
    /// Identifies scene, camera and size together.
    key: u64,
    /// A draft (one sample on a CPU renderer).
    draft: bool,
    /// Rendered at reduced resolution (magnified when drawn).
    magnify: bool,
}

impl egui_wgpu::CallbackTrait for ViewCallback {
    fn prepare(
        &self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        _screen: &egui_wgpu::ScreenDescriptor,
        encoder: &mut wgpu::CommandEncoder,
        resources: &mut egui_wgpu::CallbackResources,
    ) -> Vec<wgpu::CommandBuffer> {
        let Some(gpu) = resources.get_mut::<ViewportGpu>() else { return Vec::new() };
        let (format, view_formats) = (gpu.format, gpu.view_formats);
        let pass = match (&mut gpu.draft, self.draft) {
            (Some(draft), true) => draft,
            _ => &mut gpu.fine,
        };
        let mut new_target = false;
        if pass.target.as_ref().is_none_or(|t| t.size != self.size) {
            pass.target = Some(RenderTarget::new(device, format, pass.renderer.samples(), self.size, view_formats));
            new_target = true;
        }
        let Some(target) = &pass.target else { return Vec::new() };
        if gpu.rendered != Some(self.key) || new_target {
            pass.renderer.prepare(device, queue, &self.scene, &self.camera, self.size);
            pass.renderer.render(encoder, target);
            gpu.rendered = Some(self.key);
            gpu.renders += 1;
        }
        gpu.blit.set_source(device, target);
        Vec::new()
    }

    fn paint(&self, _info: egui::PaintCallbackInfo, pass: &mut wgpu::RenderPass<'static>, resources: &egui_wgpu::CallbackResources) {
        if let Some(gpu) = resources.get::<ViewportGpu>() {
            gpu.blit.paint(pass, self.magnify);
        }
    }
}

/// The camera mapped onto a viewport of `size` points.
struct CameraView {
    camera: OrbitCamera,
    size: Vec2,
}

impl Projection for CameraView {
    fn project(&self, world: Vec3) -> Option<Pos2> {
        self.camera.project(world, glam::Vec2::new(self.size.x, self.size.y)).map(|p| Pos2::new(p.x, p.y))
    }
    fn ray(&self, at: Pos2) -> (Vec3, Vec3) {
        self.camera.ray(glam::Vec2::new(at.x, at.y), glam::Vec2::new(self.size.x, self.size.y))
    }
}

/// What the view draws this frame (besides the document's cell).
pub struct ViewInput<'a> {
    /// The solution shown (tours), if any.
    pub solution: Option<&'a Solution>,
    /// Robot poses (playback), one per robot.
    pub poses: &'a [Joints],
    /// The roadmap to draw.
    pub roadmap: Option<&'a RoadmapView>,
    /// Tours drawn dimmed.
    pub stale: bool,
    /// Changes whenever the cell, the solution or the roadmap shown changes (the scene
    /// is rebuilt only when something it depends on changed).
    pub content: u64,
    /// An optimiser run is in progress (its live best is shown).
    pub live: bool,
    /// The cycle played so far (presentation mode), drawn as a film draws it.
    pub progress: Option<&'a crate::render::Progress>,
    /// Per robot, its bodies touching another robot (drawn in the contact colour).
    pub contacts: Option<&'a [Vec<String>]>,
}

/// The view's state between frames.
pub struct Viewport {
    /// The camera.
    pub camera: OrbitCamera,
    /// Whether a GPU renderer was installed.
    pub gpu: bool,
    /// MSAA samples of the renderer.
    pub samples: u32,
    /// The renderer runs on the CPU: draw drafts while the view changes.
    pub cpu_renderer: bool,
    /// The window's main layer is painted by [`super::lean_paint`] (so the view's
    /// callback is one it paints).
    pub lean_paint: bool,
    /// Scene and camera of the last frame, and when they last changed (egui time, s).
    last_view: (u64, f64),
    gizmo: Gizmo,
    scene: Option<(u64, Arc<Scene>)>,
    pending_fit: Option<ViewPreset>,
    /// Scene rebuilds so far (for the frame statistics).
    pub rebuilds: u64,
    /// The last frame drew the view at reduced resolution (it was moving).
    reduced: bool,
}

/// Seconds without change after which a CPU renderer draws the view at full resolution.
pub const SETTLE_S: f64 = 0.3;

/// Nudge steps of the arrow keys, metres: plain, with Shift (fine), with Ctrl (coarse).
const NUDGE: [f64; 3] = [0.010, 0.001, 0.100];

impl Viewport {
    /// A view; `gpu` when a renderer was installed.
    pub fn new(gpu: bool, samples: u32, cpu_renderer: bool, lean_paint: bool) -> Self {
        Viewport {
            camera: OrbitCamera::default(),
            gpu,
            samples,
            cpu_renderer,
            lean_paint,
            last_view: (0, f64::NEG_INFINITY),
            gizmo: Gizmo::default(),
            scene: None,
            pending_fit: Some(ViewPreset::Iso),
            rebuilds: 0,
            reduced: false,
        }
    }

    /// Whether the view was last drawn at reduced resolution (moving on a CPU renderer;
    /// a full-resolution frame follows once it settles).
    pub fn reduced(&self) -> bool {
        self.reduced
    }

    /// Asks for a standard view of the whole scene on the next frame.
    pub fn set_view(&mut self, view: ViewPreset) {
        self.pending_fit = Some(view);
    }

    /// Fits the scene, keeping the direction.
    pub fn fit(&mut self) {
        if let Some((_, scene)) = &self.scene {
            self.camera.fit(&scene.bounds());
        }
    }

    /// Shows the view in the rest of `ui`.
    pub fn show(&mut self, ui: &mut Ui, doc: &mut Document, st: &mut UiState, input: &ViewInput<'_>) {
        let (rect, response) = ui.allocate_exact_size(ui.available_size(), Sense::click_and_drag());
        let size = rect.size();
        let ppp = ui.ctx().pixels_per_point();
        let pointer = ui.input(|i| i.pointer.hover_pos()).filter(|p| rect.contains(*p)).map(|p| (p - rect.min).to_pos2());

        // The scene (rebuilt only when its inputs changed).
        let scene = self.scene_for(doc.cell(), st, input);
        if let Some(view) = self.pending_fit.take() {
            let aspect = size.x / size.y.max(1.0);
            let mut cam = OrbitCamera::preset(view, &scene.bounds());
            cam.fit_aspect(&scene.bounds(), aspect);
            self.camera = cam;
        }
        // The 3D drawing goes under everything else drawn here; it is filled in at the
        // end, once this frame's camera moves are known.
        let slot = ui.painter().add(egui::Shape::Noop);
        let view = CameraView { camera: self.camera, size };
        // The handles of the selected target.
        let mut over_gizmo = false;
        if let Some(Selection::Target(i)) = st.selection {
            if let Some(t) = doc.cell().targets.get(i) {
                let (pressed, down) = ui.input(|inp| (inp.pointer.primary_pressed(), inp.pointer.primary_down()));
                let painter = ui.painter_at(rect);
                let input = PointerInput { pos: pointer, pressed: pressed && pointer.is_some(), down };
                let out = self.gizmo.show(&painter, rect.min, &view, t.pose.translation.as_vec3(), input);
                over_gizmo = out.hovered || out.active;
                if let Some(p) = out.moved_to {
                    let id = t.id.clone();
                    let p = p.as_dvec3();
                    doc.edit(&format!("move {id}"), Some(super::fields::merge_key(("move target", i))), |c| c.targets[i].pose.translation = p);
                }
                if out.released {
                    doc.end_merge();
                }
            }
        }
        // Camera.
        if !over_gizmo && !self.gizmo.is_dragging() {
            let (shift, secondary, middle) = ui.input(|i| (i.modifiers.shift, i.pointer.secondary_down(), i.pointer.middle_down()));
            if response.dragged() {
                let d = response.drag_delta();
                if secondary || middle || shift {
                    self.camera.pan(d.x, d.y, size.y);
                } else {
                    self.camera.orbit(d.x, d.y);
                }
            }
        }
        if response.hovered() {
            let scroll = ui.input(|i| i.smooth_scroll_delta.y);
            if scroll != 0.0 {
                self.camera.zoom((-scroll * 0.0015).exp());
            }
        }
        // Picking and hover.
        let hovered = if self.gizmo.is_dragging() || over_gizmo || st.no_hover { None } else { pointer.and_then(|p| pick(doc.cell(), input.poses, &view, p)) };
        st.hover = hovered;
        if response.clicked() && !over_gizmo {
            st.selection = hovered;
        }
        if response.double_clicked() {
            self.focus(doc.cell(), st.selection, &scene);
        }
        if let (Some(h), true) = (hovered, response.hovered() && !response.dragged()) {
            response.clone().on_hover_ui_at_pointer(|ui| tooltip(ui, doc.cell(), input.solution, h));
        }
        if response.hovered() || response.has_focus() {
            self.keys(ui, doc, st);
        }
        if self.gpu {
            let view_key = {
                let mut h = std::collections::hash_map::DefaultHasher::new();
                self.scene.as_ref().map(|(k, _)| *k).hash(&mut h);
                size.x.to_bits().hash(&mut h);
                size.y.to_bits().hash(&mut h);
                let c = &self.camera;
                [c.target.x, c.target.y, c.target.z, c.yaw, c.pitch, c.distance, c.fov_y].map(f32::to_bits).hash(&mut h);
                h.finish()
            };
            let now = ui.input(|i| i.time);
            if view_key != self.last_view.0 {
                self.last_view = (view_key, now);
            }
            let moving = now - self.last_view.1 < SETTLE_S;
            // A live run changes the tours every few hundred ms: on a CPU renderer the
            // view stays a draft until the run ends (a full-quality render is a frame
            // of ≈ 60 ms there).
            self.reduced = self.cpu_renderer && (moving || input.live);
            // Drafts: one sample, and half the resolution while the camera or a
            // handle moves (a live run alone keeps the resolution).
            let scale = if self.reduced {
                // One more frame once it has settled, at full quality.
                ui.ctx().request_repaint_after(std::time::Duration::from_secs_f64(SETTLE_S));
                if moving {
                    0.5
                } else {
                    1.0
                }
            } else {
                1.0
            };
            let px = [(size.x * ppp * scale).round().max(1.0) as u32, (size.y * ppp * scale).round().max(1.0) as u32];
            let key = {
                let mut h = std::collections::hash_map::DefaultHasher::new();
                (view_key, px, self.reduced).hash(&mut h);
                h.finish()
            };
            ui.painter()
                .set(slot, super::lean_paint::callback(rect, ViewCallback { scene: scene.clone(), camera: self.camera, size: px, key, draft: self.reduced, magnify: scale < 1.0 }, self.lean_paint));
        } else {
            ui.painter().set(slot, egui::Shape::rect_filled(rect, 0.0, egui::Color32::from_rgb(60, 64, 72)));
            ui.painter().text(rect.center(), egui::Align2::CENTER_CENTER, "3D view unavailable: no wgpu adapter", egui::FontId::proportional(16.0), egui::Color32::LIGHT_GRAY);
        }

        self.overlay(ui, rect, st, input, doc.cell());
    }

    fn scene_for(&mut self, cell: &Cell, st: &UiState, input: &ViewInput<'_>) -> Arc<Scene> {
        let mut h = std::collections::hash_map::DefaultHasher::new();
        input.content.hash(&mut h);
        input.stale.hash(&mut h);
        st.selection.hash(&mut h);
        st.hover.hash(&mut h);
        layers_key(&st.layers).hash(&mut h);
        for q in input.poses {
            for v in q {
                v.to_bits().hash(&mut h);
            }
        }
        input.contacts.hash(&mut h);
        if let Some(p) = input.progress {
            p.welded.hash(&mut h);
            p.travelled.iter().map(Vec::len).for_each(|n| n.hash(&mut h));
        }
        let key = h.finish();
        if let Some((k, s)) = &self.scene {
            if *k == key {
                return s.clone();
            }
        }
        let scene = Arc::new(build_scene(&SceneInput {
            cell,
            solution: input.solution,
            poses: Some(input.poses),
            roadmap: input.roadmap,
            selection: st.selection,
            hover: st.hover,
            stale: input.stale,
            layers: st.layers,
            progress: input.progress,
            contacts: input.contacts,
            path_tolerance: 0.0,
        }));
        self.rebuilds += 1;
        self.scene = Some((key, scene.clone()));
        scene
    }

    /// Centres the camera on the selected thing (or fits everything).
    fn focus(&mut self, cell: &Cell, sel: Option<Selection>, scene: &Scene) {
        let mut b = Bounds::EMPTY;
        match sel {
            Some(Selection::Target(i)) => {
                if let Some(t) = cell.targets.get(i) {
                    let p = t.pose.translation.as_vec3();
                    b.add(p - Vec3::splat(0.4));
                    b.add(p + Vec3::splat(0.4));
                }
            }
            Some(Selection::Robot(i)) => {
                if let Some(r) = cell.robots.get(i) {
                    let p = r.base.translation.as_vec3();
                    b.add(p - Vec3::new(1.5, 1.5, 0.0));
                    b.add(p + Vec3::new(1.5, 1.5, 2.5));
                }
            }
            Some(Selection::Obstacle(i)) => {
                if let Some(o) = cell.obstacles.get(i) {
                    let p = o.shape.pose().translation.as_vec3();
                    b.add(p - Vec3::splat(1.0));
                    b.add(p + Vec3::splat(1.0));
                }
            }
            None => b = scene.bounds(),
        }
        if !b.is_empty() {
            self.camera.fit(&b);
        }
    }

    /// Arrow keys nudge the selected target (X with ←/→, Y with ↑/↓, Z with Page
    /// Up/Down; Shift fine, Ctrl coarse); F fits; 1–4 pick a standard view.
    fn keys(&mut self, ui: &mut Ui, doc: &mut Document, st: &mut UiState) {
        if ui.ctx().egui_wants_keyboard_input() {
            return;
        }
        let (keys, mods) = ui.input(|i| {
            let keys: Vec<egui::Key> = i.events.iter().filter_map(|e| if let egui::Event::Key { key, pressed: true, .. } = e { Some(*key) } else { None }).collect();
            (keys, i.modifiers)
        });
        let step = if mods.shift {
            NUDGE[1]
        } else if mods.command {
            NUDGE[2]
        } else {
            NUDGE[0]
        };
        for key in keys {
            let delta = match key {
                egui::Key::ArrowLeft => Some(glam::DVec3::new(-step, 0.0, 0.0)),
                egui::Key::ArrowRight => Some(glam::DVec3::new(step, 0.0, 0.0)),
                egui::Key::ArrowUp => Some(glam::DVec3::new(0.0, step, 0.0)),
                egui::Key::ArrowDown => Some(glam::DVec3::new(0.0, -step, 0.0)),
                egui::Key::PageUp => Some(glam::DVec3::new(0.0, 0.0, step)),
                egui::Key::PageDown => Some(glam::DVec3::new(0.0, 0.0, -step)),
                egui::Key::F => {
                    self.fit();
                    None
                }
                _ => {
                    let views = [egui::Key::Num1, egui::Key::Num2, egui::Key::Num3, egui::Key::Num4];
                    if let Some(k) = views.iter().position(|v| *v == key) {
                        self.set_view(ViewPreset::ALL[k]);
                    }
                    None
                }
            };
            if let (Some(d), Some(Selection::Target(i))) = (delta, st.selection) {
                if let Some(t) = doc.cell().targets.get(i) {
                    let id = t.id.clone();
                    doc.edit(&format!("nudge {id}"), Some(super::fields::merge_key(("nudge", i))), |c| c.targets[i].pose.translation += d);
                }
            }
        }
    }

    fn overlay(&mut self, ui: &mut Ui, rect: Rect, st: &mut UiState, input: &ViewInput<'_>, cell: &Cell) {
        let area = Rect::from_min_size(rect.min + Vec2::new(8.0, 8.0), Vec2::new(rect.width() - 16.0, 30.0));
        let mut child = ui.new_child(egui::UiBuilder::new().max_rect(area).layout(egui::Layout::left_to_right(egui::Align::Center)));
        egui::Frame::popup(child.style()).inner_margin(4.0).show(&mut child, |ui| {
            ui.horizontal(|ui| {
                for v in ViewPreset::ALL {
                    let name = match v {
                        ViewPreset::Iso => "Iso",
                        ViewPreset::Top => "Top",
                        ViewPreset::Front => "Front",
                        ViewPreset::Side => "Side",
                    };
                    if ui.small_button(name).clicked() {
                        self.set_view(v);
                    }
                }
                if ui.small_button("Fit").on_hover_text("Fit the whole cell (F); double-click a thing to focus it").clicked() {
                    self.fit();
                }
                ui.menu_button("Layers", |ui| {
                    let l = &mut st.layers;
                    ui.checkbox(&mut l.grid, "Floor grid");
                    ui.checkbox(&mut l.targets, "Targets");
                    ui.checkbox(&mut l.tours, "Tours");
                    ui.checkbox(&mut l.vias, "Via points");
                    ui.checkbox(&mut l.obstacles, "Obstacles");
                    ui.checkbox(&mut l.roadmap, "Roadmap (chosen robot)");
                    ui.checkbox(&mut l.vendor_colors, "Vendor colours").on_hover_text("Robots in their makers' colours, base and gun in the tour colour; off: the whole robot in its tour colour");
                });
                if input.stale && input.solution.is_some() {
                    ui.label(egui::RichText::new("⚠ tours stale").color(super::panels::WARN).strong());
                }
            });
        });
        let hint = match st.selection {
            Some(Selection::Target(i)) => cell.targets.get(i).map(|t| format!("{}: drag an arrow to move · arrows/PgUp/PgDn nudge 10 mm (Shift 1, Ctrl 100)", t.id)),
            _ => Some("drag: orbit · right/middle/Shift drag: pan · wheel: zoom · click: select".to_string()),
        };
        if let Some(h) = hint {
            ui.painter().text(rect.left_bottom() + Vec2::new(8.0, -8.0), egui::Align2::LEFT_BOTTOM, h, egui::FontId::proportional(12.0), egui::Color32::from_gray(30));
        }
    }
}

fn layers_key(l: &Layers) -> [bool; 7] {
    [l.grid, l.targets, l.tours, l.vias, l.obstacles, l.roadmap, l.vendor_colors]
}

/// The hover tooltip: what it is, where, and what the solution does with it.
fn tooltip(ui: &mut Ui, cell: &Cell, solution: Option<&Solution>, h: Selection) {
    match h {
        Selection::Target(i) => {
            let Some(t) = cell.targets.get(i) else { return };
            let (xyz, wpr) = t.pose.to_xyz_wpr();
            ui.strong(format!("target {}", t.id));
            ui.label(format!("X {:.1}  Y {:.1}  Z {:.1} mm", xyz[0], xyz[1], xyz[2]));
            ui.label(format!("W {:.1}  P {:.1}  R {:.1}°", wpr[0], wpr[1], wpr[2]));
            if t.process_time > 0.0 {
                ui.label(format!("process {:.2} s", t.process_time));
            }
            let visit = solution.and_then(|s| {
                s.robots.iter().find_map(|r| {
                    let k = r.targets.iter().position(|id| id == &t.id)?;
                    let q = r.path.iter().find(|p| p.kind == PointKind::Target(t.id.clone()))?.joints;
                    Some((r.name.clone(), k + 1, q))
                })
            });
            match visit {
                Some((robot, k, q)) => {
                    ui.label(format!("{robot}, stop {k}"));
                    let d = joints_to_deg(&q);
                    ui.label(format!("config  {:.1} {:.1} {:.1} {:.1} {:.1} {:.1}°", d[0], d[1], d[2], d[3], d[4], d[5]));
                }
                None => {
                    ui.weak("not assigned");
                }
            }
        }
        Selection::Robot(i) => {
            let Some(r) = cell.robots.get(i) else { return };
            ui.strong(format!("robot {} ({})", r.name, r.model.display_name));
            let (xyz, wpr) = r.base.to_xyz_wpr();
            ui.label(format!("base X {:.0}  Y {:.0}  Z {:.0} mm, yaw {:.1}°", xyz[0], xyz[1], xyz[2], wpr[2]));
            if let Some(p) = solution.and_then(|s| s.robots.iter().find(|p| p.name == r.name)) {
                ui.label(format!("{} targets, busy {:.3} s", p.targets.len(), p.busy_time));
            }
        }
        Selection::Obstacle(i) => {
            let Some(o) = cell.obstacles.get(i) else { return };
            ui.strong(format!("obstacle {} ({})", o.name, o.shape.kind()));
            let (xyz, _) = o.shape.pose().to_xyz_wpr();
            ui.label(format!("centre X {:.0}  Y {:.0}  Z {:.0} mm", xyz[0], xyz[1], xyz[2]));
        }
    }
}
