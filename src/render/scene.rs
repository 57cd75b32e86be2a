//! What to draw, on the CPU: [`build_scene`] turns a cell (robots posed at any joint
//! vectors), an optional solution and an optional roadmap into lists of mesh instances,
//! screen-space lines and points that the [`Renderer`](super::Renderer) uploads. The
//! scene knows cells and solutions; the GPU side knows only these lists.

use super::camera::Bounds;
use super::palette;
use super::primitives::MeshData;
use crate::cell::{Cell, CellRobot, ObstacleShape};
use crate::collide::{TIP_BODY, TIP_RADIUS, TOOL_BODY, TOOL_RADIUS, TOOL_STANDOFF};
use crate::geom::{Joints, Pose};
use crate::robot::{Shape, TriMesh};
use crate::solution::{PointKind, Solution};
use crate::solve::plan::{EdgeState, Roadmap};
use bytemuck::{Pod, Zeroable};
use glam::{DVec3, Mat3, Mat4, Vec3};
use std::collections::HashMap;
use std::sync::Arc;

/// Which mesh an instance draws: a unit primitive or a loaded mesh.
#[derive(Clone, Debug)]
pub enum MeshSource {
    /// [`MeshData::unit_box`].
    Box,
    /// [`MeshData::unit_cylinder`].
    Cylinder,
    /// [`MeshData::unit_sphere`].
    Sphere,
    /// [`MeshData::unit_cone`].
    Cone,
    /// A link or obstacle mesh (identified by its allocation).
    Tri(Arc<TriMesh>),
}

impl MeshSource {
    /// A key that names the mesh for the GPU cache.
    pub fn key(&self) -> usize {
        match self {
            MeshSource::Box => 0,
            MeshSource::Cylinder => 1,
            MeshSource::Sphere => 2,
            MeshSource::Cone => 3,
            MeshSource::Tri(m) => Arc::as_ptr(m) as usize,
        }
    }

    /// The triangles to upload.
    pub fn mesh_data(&self) -> MeshData {
        match self {
            MeshSource::Box => MeshData::unit_box(),
            MeshSource::Cylinder => MeshData::unit_cylinder(32),
            MeshSource::Sphere => MeshData::unit_sphere(12, 24),
            MeshSource::Cone => MeshData::unit_cone(24),
            MeshSource::Tri(m) => MeshData::from_trimesh(m),
        }
    }
}

/// One drawn copy of a mesh (GPU layout: model matrix, normal matrix, colour).
#[repr(C)]
#[derive(Clone, Copy, Debug, Pod, Zeroable, PartialEq)]
pub struct MeshInstance {
    /// Mesh frame → world.
    pub model: [[f32; 4]; 4],
    /// Inverse transpose of the model matrix's linear part (columns, padded).
    pub normal: [[f32; 4]; 3],
    /// Linear RGBA.
    pub color: [f32; 4],
}

impl MeshInstance {
    /// An instance with the transform `model` and colour `color`.
    pub fn new(model: Mat4, color: [f32; 4]) -> MeshInstance {
        let n = Mat3::from_mat4(model).inverse().transpose();
        let col = |v: Vec3| [v.x, v.y, v.z, 0.0];
        MeshInstance { model: model.to_cols_array_2d(), normal: [col(n.x_axis), col(n.y_axis), col(n.z_axis)], color }
    }
}

/// A screen-space line segment of constant pixel width (GPU layout).
#[repr(C)]
#[derive(Clone, Copy, Debug, Pod, Zeroable, PartialEq)]
pub struct LineInstance {
    /// Start, world.
    pub a: [f32; 3],
    /// Width in pixels.
    pub width: f32,
    /// End, world.
    pub b: [f32; 3],
    /// Pulls the line towards the eye in depth (0 = none), so it wins against the
    /// surface it lies on.
    pub depth_bias: f32,
    /// Linear RGBA.
    pub color: [f32; 4],
}

/// A screen-space round point of constant pixel size (GPU layout).
#[repr(C)]
#[derive(Clone, Copy, Debug, Pod, Zeroable, PartialEq)]
pub struct PointInstance {
    /// Centre, world.
    pub pos: [f32; 3],
    /// Diameter in pixels.
    pub size: f32,
    /// Linear RGBA of the fill.
    pub color: [f32; 4],
}

/// Something the user can pick in the view.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Selection {
    /// A target, by index in the cell.
    Target(usize),
    /// A robot, by index in the cell.
    Robot(usize),
    /// An obstacle, by index in the cell.
    Obstacle(usize),
}

/// Layers that can be switched off.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Layers {
    /// Floor and grid.
    pub grid: bool,
    /// Target markers.
    pub targets: bool,
    /// Tool paths of the solution.
    pub tours: bool,
    /// Via point markers.
    pub vias: bool,
    /// Obstacles.
    pub obstacles: bool,
    /// The roadmap, when one is given.
    pub roadmap: bool,
    /// Robots in their description's colours (FANUC yellow, ABB orange), with the base
    /// and the gun in the robot's palette colour (the colour of its tour); otherwise the
    /// whole robot in its palette colour.
    pub vendor_colors: bool,
}

impl Default for Layers {
    fn default() -> Self {
        Layers { grid: true, targets: true, tours: true, vias: true, obstacles: true, roadmap: true, vendor_colors: true }
    }
}

/// A roadmap prepared for drawing: the TCP position of each node in the world, the
/// edges not known to collide, and optionally a planned path.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct RoadmapView {
    /// The robot (index in the cell) the roadmap belongs to.
    pub robot: usize,
    /// TCP position per node, world metres.
    pub points: Vec<Vec3>,
    /// Node index pairs of the edges (valid or not yet checked).
    pub edges: Vec<[u32; 2]>,
    /// A path to highlight, as world TCP positions.
    pub path: Vec<Vec3>,
}

impl RoadmapView {
    /// The drawing of `roadmap` (a roadmap of one of `cell`'s robots), with `path`
    /// (joint vectors) highlighted.
    pub fn from_roadmap(cell: &Cell, roadmap: &Roadmap, path: Option<&[Joints]>) -> RoadmapView {
        let robot = roadmap.robot();
        let Some(r) = cell.robots.get(robot) else {
            return RoadmapView::default();
        };
        let tcp = |q: &Joints| to_vec3(r.tcp_in_world(q).translation);
        let edges = roadmap.edges().iter().enumerate().filter(|&(e, _)| roadmap.edge_state(e) != EdgeState::Invalid).map(|(_, e)| [e.a, e.b]).collect();
        RoadmapView { robot, points: roadmap.nodes().iter().map(tcp).collect(), edges, path: path.map(|p| sample_joint_path(p).into_iter().map(|q| tcp(&q)).collect()).unwrap_or_default() }
    }
}

/// What [`build_scene`] draws.
#[derive(Clone, Copy)]
pub struct SceneInput<'a> {
    /// The cell.
    pub cell: &'a Cell,
    /// A solution of the cell (tours, via points, target colours).
    pub solution: Option<&'a Solution>,
    /// One joint vector per robot (radians); `None` draws every robot at home.
    pub poses: Option<&'a [Joints]>,
    /// A roadmap to draw.
    pub roadmap: Option<&'a RoadmapView>,
    /// The selected item (highlighted).
    pub selection: Option<Selection>,
    /// The item under the mouse (lightened).
    pub hover: Option<Selection>,
    /// The solution no longer matches the cell: tours are drawn faded.
    pub stale: bool,
    /// Layers to draw.
    pub layers: Layers,
    /// The cycle played so far (a film frame): tool paths drawn up to the robots' poses,
    /// finished targets in their robot's colour, the others pale.
    pub progress: Option<&'a Progress>,
    /// Per robot of the cell, the bodies (link names; `tool` / `tool tip` for the gun)
    /// closer than the safety margin to another robot at these poses: drawn in
    /// [`palette::CONTACT`].
    pub contacts: Option<&'a [Vec<String>]>,
    /// Tool paths are drawn simplified to within this many metres of the sampled path
    /// (about half a pixel for a film: thousands of sub-pixel segments cost a CPU
    /// renderer milliseconds a frame); 0 draws every sample.
    pub path_tolerance: f32,
}

/// How far a played cycle has come, for [`SceneInput::progress`].
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Progress {
    /// Per robot of the cell, the joint path travelled so far (path points passed, then
    /// the current pose).
    pub travelled: Vec<Vec<Joints>>,
    /// Per target of the cell, whether it is finished.
    pub welded: Vec<bool>,
}

impl<'a> SceneInput<'a> {
    /// The cell alone, robots at home, every layer on.
    pub fn new(cell: &'a Cell) -> SceneInput<'a> {
        SceneInput { cell, solution: None, poses: None, roadmap: None, selection: None, hover: None, stale: false, layers: Layers::default(), progress: None, contacts: None, path_tolerance: 0.0 }
    }
}

/// The drawable content of one frame.
#[derive(Clone, Debug, Default)]
pub struct Scene {
    /// Meshes the instances refer to (by index).
    pub meshes: Vec<MeshSource>,
    /// Opaque, lit instances: (mesh index, instance).
    pub solid: Vec<(u32, MeshInstance)>,
    /// Semi-transparent instances, drawn after everything else.
    pub glass: Vec<(u32, MeshInstance)>,
    /// Lines.
    pub lines: Vec<LineInstance>,
    /// Points.
    pub points: Vec<PointInstance>,
    /// Everything that was added, for fitting the camera.
    pub bounds: Bounds,
    mesh_index: HashMap<usize, u32>,
}

impl Scene {
    /// The box around the scene's content.
    pub fn bounds(&self) -> Bounds {
        self.bounds
    }

    fn mesh(&mut self, source: MeshSource) -> u32 {
        let next = self.meshes.len() as u32;
        let key = source.key();
        *self.mesh_index.entry(key).or_insert_with(|| {
            self.meshes.push(source);
            next
        })
    }

    /// Adds an opaque instance of `source`.
    pub fn add_solid(&mut self, source: MeshSource, model: Mat4, color: [f32; 4]) {
        let m = self.mesh(source);
        self.solid.push((m, MeshInstance::new(model, color)));
    }

    /// Adds a semi-transparent instance of `source`.
    pub fn add_glass(&mut self, source: MeshSource, model: Mat4, color: [f32; 4]) {
        let m = self.mesh(source);
        self.glass.push((m, MeshInstance::new(model, color)));
    }

    /// Adds a line from `a` to `b`.
    pub fn add_line(&mut self, a: Vec3, b: Vec3, width: f32, color: [f32; 4]) {
        self.lines.push(LineInstance { a: a.to_array(), width, b: b.to_array(), depth_bias: 0.0, color });
    }

    /// Adds a polyline through `points`.
    pub fn add_polyline(&mut self, points: &[Vec3], width: f32, color: [f32; 4]) {
        for w in points.windows(2) {
            self.add_line(w[0], w[1], width, color);
        }
    }

    /// Adds a round point.
    pub fn add_point(&mut self, pos: Vec3, size: f32, color: [f32; 4]) {
        self.points.push(PointInstance { pos: pos.to_array(), size, color });
    }
}

fn to_vec3(v: DVec3) -> Vec3 {
    v.as_vec3()
}

fn pose_mat(p: &Pose) -> Mat4 {
    let r = p.rotation.as_mat3();
    Mat4::from_cols(r.x_axis.extend(0.0), r.y_axis.extend(0.0), r.z_axis.extend(0.0), p.translation.as_vec3().extend(1.0))
}

fn rgba(c: [f32; 3], a: f32) -> [f32; 4] {
    [c[0], c[1], c[2], a]
}

/// Maps a unit cylinder (radius 1, length 1 along z, centred) onto the segment a → b.
fn cylinder_between(a: Vec3, b: Vec3, radius: f32) -> Option<Mat4> {
    let d = b - a;
    let len = d.length();
    if len < 1e-6 {
        return None;
    }
    let rot = glam::Quat::from_rotation_arc(Vec3::Z, d / len);
    Some(Mat4::from_scale_rotation_translation(Vec3::new(radius, radius, len), rot, (a + b) * 0.5))
}

/// Joint vectors along a joint-space path, every 2° of the largest joint move at most,
/// so that the drawn tool path follows the real motion rather than chords.
fn sample_joint_path(path: &[Joints]) -> Vec<Joints> {
    const STEP: f64 = 2.0 * std::f64::consts::PI / 180.0;
    let mut out = Vec::with_capacity(path.len() * 4);
    if let Some(first) = path.first() {
        out.push(*first);
    }
    for w in path.windows(2) {
        let (a, b) = (w[0], w[1]);
        let span = (0..6).map(|j| (b[j] - a[j]).abs()).fold(0.0, f64::max);
        let n = ((span / STEP).ceil() as usize).clamp(1, 180);
        for k in 1..=n {
            let s = k as f64 / n as f64;
            out.push(std::array::from_fn(|j| a[j] + s * (b[j] - a[j])));
        }
    }
    out
}

/// The part of the joint path `path` still ahead of a robot that has `travelled` (the
/// path points passed, then its pose: [`Progress::travelled`]): its pose, then the path
/// points not yet reached; `None` when `travelled` does not start along `path`.
fn remaining(path: &[Joints], travelled: &[Joints]) -> Option<Vec<Joints>> {
    let (now, passed) = travelled.split_last()?;
    if passed.len() > path.len() || path[..passed.len()] != *passed {
        return None;
    }
    let next = passed.len().min(path.len());
    let mut rest = Vec::with_capacity(path.len() - next + 1);
    // Standing on a path point: the path goes on from it.
    if path.get(next) != Some(now) {
        rest.push(*now);
    }
    rest.extend_from_slice(&path[next..]);
    Some(rest)
}

/// `points` with the points dropped that lie within `tolerance` of the polyline through
/// the rest (Douglas–Peucker; the ends always stay). A tolerance of 0 or less keeps all.
fn simplified(points: &[Vec3], tolerance: f32) -> Vec<Vec3> {
    if tolerance.is_nan() || tolerance <= 0.0 || points.len() < 3 {
        return points.to_vec();
    }
    let mut keep = vec![false; points.len()];
    keep[0] = true;
    keep[points.len() - 1] = true;
    let mut spans = vec![(0, points.len() - 1)];
    while let Some((a, b)) = spans.pop() {
        let (pa, pb) = (points[a], points[b]);
        let far = (a + 1..b).map(|i| (i, distance_to_segment(points[i], pa, pb))).max_by(|x, y| x.1.total_cmp(&y.1));
        if let Some((i, d)) = far {
            if d > tolerance {
                keep[i] = true;
                spans.push((a, i));
                spans.push((i, b));
            }
        }
    }
    points.iter().zip(&keep).filter(|(_, &k)| k).map(|(p, _)| *p).collect()
}

/// Distance from `p` to the segment `a`–`b`.
fn distance_to_segment(p: Vec3, a: Vec3, b: Vec3) -> f32 {
    let ab = b - a;
    let t = if ab.length_squared() > 0.0 { ((p - a).dot(ab) / ab.length_squared()).clamp(0.0, 1.0) } else { 0.0 };
    (a + ab * t).distance(p)
}

/// Builds the scene of `input`.
pub fn build_scene(input: &SceneInput<'_>) -> Scene {
    let mut scene = Scene { bounds: Bounds::EMPTY, ..Scene::default() };
    let cell = input.cell;
    let assigned = target_owners(input);

    for (i, robot) in cell.robots.iter().enumerate() {
        let q = input.poses.and_then(|p| p.get(i)).copied().unwrap_or(robot.home);
        let touching = input.contacts.and_then(|c| c.get(i)).map_or(&[][..], Vec::as_slice);
        let look = RobotLook { selected: input.selection == Some(Selection::Robot(i)), hover: input.hover == Some(Selection::Robot(i)), vendor_colors: input.layers.vendor_colors, touching };
        add_robot(&mut scene, robot, i, &q, look);
    }
    if input.layers.obstacles {
        for (i, o) in cell.obstacles.iter().enumerate() {
            let sel = input.selection == Some(Selection::Obstacle(i));
            let hover = input.hover == Some(Selection::Obstacle(i));
            add_obstacle(&mut scene, &o.shape, sel, hover);
        }
    }
    if input.layers.targets {
        for (i, t) in cell.targets.iter().enumerate() {
            let mut color = assigned.get(&t.id).map(|&r| palette::robot_color(r)).unwrap_or(palette::UNASSIGNED);
            if input.progress.is_some_and(|p| !p.welded.get(i).copied().unwrap_or(false)) {
                color = palette::shade(color, 1.6);
            }
            let sel = input.selection == Some(Selection::Target(i));
            let hover = input.hover == Some(Selection::Target(i));
            add_target(&mut scene, &t.pose, color, sel, hover);
        }
    }
    if let Some(sol) = input.solution {
        add_solution(&mut scene, cell, sol, input);
    }
    if let (Some(rm), true) = (input.roadmap, input.layers.roadmap) {
        add_roadmap(&mut scene, rm);
    }
    if input.layers.grid {
        let bounds = scene.bounds;
        add_floor(&mut scene, bounds);
    }
    scene
}

/// Target id → index of the robot that visits it in the solution.
fn target_owners(input: &SceneInput<'_>) -> HashMap<String, usize> {
    let mut owners = HashMap::new();
    if let Some(sol) = input.solution {
        for rp in &sol.robots {
            if let Some(r) = input.cell.robot_index(&rp.name) {
                for t in &rp.targets {
                    owners.insert(t.clone(), r);
                }
            }
        }
    }
    owners
}

/// How one robot is drawn.
#[derive(Clone, Copy)]
struct RobotLook<'a> {
    selected: bool,
    hover: bool,
    vendor_colors: bool,
    /// Bodies touching another robot (see [`SceneInput::contacts`]).
    touching: &'a [String],
}

fn add_robot(scene: &mut Scene, robot: &CellRobot, index: usize, q: &Joints, look: RobotLook<'_>) {
    let model = &robot.model;
    let frames = model.link_frames(q);
    let highlight = |c: [f32; 3]| {
        if look.selected {
            palette::shade(c, 1.45)
        } else if look.hover {
            palette::shade(c, 1.2)
        } else {
            c
        }
    };
    let body = highlight(palette::robot_color(index));
    for (li, (link, frame)) in model.links.iter().zip(&frames).enumerate() {
        let world = robot.base.mul(frame);
        let geometry = if link.visual.is_empty() { &link.collision } else { &link.visual };
        for g in geometry {
            // The base link reads darker in the palette look, like a real arm's base; in
            // the vendor look it carries the palette colour that ties robot and tour.
            let color = match (look.vendor_colors, g.color) {
                _ if look.touching.contains(&link.name) => palette::CONTACT,
                (true, Some(c)) if li > 0 => highlight([c[0], c[1], c[2]]),
                (true, _) => body,
                (false, _) if li == 0 => palette::shade(body, 0.45),
                (false, _) => body,
            };
            add_shape(scene, &world.mul(&g.origin), &g.shape, rgba(color, 1.0));
        }
    }
    // The tool (spot-weld gun), drawn as the collision model sees it: a cylinder from
    // the flange to the stand-off point, then the thin tip to the TCP.
    let flange = robot.base.mul(&model.fk(q));
    let tcp = flange.mul(&robot.tool);
    let (f, t) = (to_vec3(flange.translation), to_vec3(tcp.translation));
    let reach = (t - f).length();
    if reach > 1e-4 {
        let standoff = (TOOL_STANDOFF as f32).min(reach);
        let s = t + (f - t) / reach * standoff;
        let marked = |name: &str, color: [f32; 3]| if look.touching.iter().any(|b| b == name) { palette::CONTACT } else { color };
        let gun = marked(TOOL_BODY, palette::shade(body, 0.6));
        if let Some(m) = cylinder_between(f, s, TOOL_RADIUS as f32) {
            scene.add_solid(MeshSource::Cylinder, m, rgba(gun, 1.0));
        }
        if let Some(m) = cylinder_between(s, t, TIP_RADIUS as f32) {
            scene.add_solid(MeshSource::Cylinder, m, rgba(marked(TIP_BODY, [0.15, 0.15, 0.15]), 1.0));
        }
    }
    scene.bounds.add(to_vec3(robot.base.translation));
    scene.bounds.add(t);
    for fr in &frames {
        scene.bounds.add(to_vec3(robot.base.mul(fr).translation));
    }
}

/// Adds one link geometry piece placed at `pose` (world).
fn add_shape(scene: &mut Scene, pose: &Pose, shape: &Shape, color: [f32; 4]) {
    let m = pose_mat(pose);
    let (lo, hi) = match shape {
        Shape::Box { half_extents } => (-half_extents.as_vec3(), half_extents.as_vec3()),
        Shape::Cylinder { radius: r, length: l } => (Vec3::new(-*r as f32, -*r as f32, -*l as f32 * 0.5), Vec3::new(*r as f32, *r as f32, *l as f32 * 0.5)),
        Shape::Capsule { radius: r, length: l } => {
            let h = Vec3::new(*r as f32, *r as f32, (*l * 0.5 + *r) as f32);
            (-h, h)
        }
        Shape::Sphere { radius } => (Vec3::splat(-*radius as f32), Vec3::splat(*radius as f32)),
        Shape::Mesh(mesh) => {
            let (lo, hi) = mesh.bounds();
            (Vec3::from_array(lo), Vec3::from_array(hi))
        }
    };
    for c in Bounds::corners(lo, hi) {
        scene.bounds.add(m.transform_point3(c));
    }
    match shape {
        Shape::Box { half_extents } => scene.add_solid(MeshSource::Box, m * Mat4::from_scale(half_extents.as_vec3() * 2.0), color),
        Shape::Cylinder { radius, length } => scene.add_solid(MeshSource::Cylinder, m * Mat4::from_scale(Vec3::new(*radius as f32, *radius as f32, *length as f32)), color),
        Shape::Capsule { radius, length } => {
            let (r, l) = (*radius as f32, *length as f32);
            scene.add_solid(MeshSource::Cylinder, m * Mat4::from_scale(Vec3::new(r, r, l)), color);
            for z in [-0.5 * l, 0.5 * l] {
                scene.add_solid(MeshSource::Sphere, m * Mat4::from_translation(Vec3::Z * z) * Mat4::from_scale(Vec3::splat(r)), color);
            }
        }
        Shape::Sphere { radius } => scene.add_solid(MeshSource::Sphere, m * Mat4::from_scale(Vec3::splat(*radius as f32)), color),
        Shape::Mesh(mesh) => scene.add_solid(MeshSource::Tri(mesh.clone()), m, color),
    }
}

fn add_obstacle(scene: &mut Scene, shape: &ObstacleShape, selected: bool, hover: bool) {
    let base = if selected {
        palette::SELECTION
    } else if hover {
        palette::shade(palette::OBSTACLE, 1.3)
    } else {
        palette::OBSTACLE
    };
    let alpha = if selected { 0.5 } else { palette::OBSTACLE_ALPHA };
    let face = rgba(base, alpha);
    let edge = rgba(palette::shade(base, 0.5), 1.0);
    let edge_width = if selected { 2.5 } else { 1.2 };
    let m = pose_mat(shape.pose());
    match shape {
        ObstacleShape::Box { size, .. } => {
            let s = size.as_vec3();
            scene.add_glass(MeshSource::Box, m * Mat4::from_scale(s), face);
            let corners = Bounds::corners(-s * 0.5, s * 0.5).map(|c| m.transform_point3(c));
            for (i, &c) in corners.iter().enumerate() {
                scene.bounds.add(c);
                // Corners differing in one bit share an edge.
                for bit in [1, 2, 4] {
                    if i & bit == 0 {
                        scene.add_line(c, corners[i | bit], edge_width, edge);
                    }
                }
            }
        }
        ObstacleShape::Cylinder { radius, length, .. } => {
            let (r, l) = (*radius as f32, *length as f32);
            scene.add_glass(MeshSource::Cylinder, m * Mat4::from_scale(Vec3::new(r, r, l)), face);
            const N: usize = 48;
            for z in [-0.5 * l, 0.5 * l] {
                let ring: Vec<Vec3> = (0..=N)
                    .map(|k| {
                        let a = std::f32::consts::TAU * k as f32 / N as f32;
                        m.transform_point3(Vec3::new(r * a.cos(), r * a.sin(), z))
                    })
                    .collect();
                ring.iter().for_each(|&p| scene.bounds.add(p));
                scene.add_polyline(&ring, edge_width, edge);
            }
        }
        ObstacleShape::Mesh { mesh, .. } => {
            scene.add_glass(MeshSource::Tri(mesh.clone()), m, face);
            let (lo, hi) = mesh.bounds();
            scene.bounds.add(m.transform_point3(Vec3::from_array(lo)));
            scene.bounds.add(m.transform_point3(Vec3::from_array(hi)));
        }
    }
}

/// A target: a point at the weld spot and a small cone along its approach (tool z)
/// axis, pointing at the spot.
fn add_target(scene: &mut Scene, pose: &Pose, color: [f32; 3], selected: bool, hover: bool) {
    const LENGTH: f32 = 0.07;
    const RADIUS: f32 = 0.014;
    let p = to_vec3(pose.translation);
    let z = to_vec3(pose.z_axis()).normalize_or(Vec3::Z);
    let scale = if selected {
        1.6
    } else if hover {
        1.3
    } else {
        1.0
    };
    // The cone's base sits LENGTH behind the spot, its apex on the spot.
    let rot = glam::Quat::from_rotation_arc(Vec3::Z, z);
    let m = Mat4::from_scale_rotation_translation(Vec3::new(RADIUS, RADIUS, LENGTH) * scale, rot, p - z * LENGTH * scale);
    scene.add_solid(MeshSource::Cone, m, rgba(color, 1.0));
    if selected {
        scene.add_point(p, 18.0, rgba(palette::SELECTION, 1.0));
    }
    scene.add_point(p, if selected { 11.0 } else { 8.0 }, rgba(color, 1.0));
    scene.bounds.add(p);
}

fn add_solution(scene: &mut Scene, cell: &Cell, sol: &Solution, input: &SceneInput<'_>) {
    for rp in &sol.robots {
        let Some(r) = cell.robot_index(&rp.name) else { continue };
        let robot = &cell.robots[r];
        let mut color = palette::robot_color(r);
        if input.stale {
            color = palette::shade(palette::UNASSIGNED, 1.6);
        }
        let tcp = |q: &Joints| to_vec3(robot.tcp_in_world(q).translation);
        if input.layers.tours {
            let joints: Vec<Joints> = rp.path.iter().map(|p| p.joints).collect();
            let drawn = |path: &[Joints]| simplified(&sample_joint_path(path).iter().map(tcp).collect::<Vec<Vec3>>(), input.path_tolerance);
            match input.progress.and_then(|p| p.travelled.get(r)) {
                // A film frame: the whole tour faint, the stretch travelled bold.
                Some(done) => {
                    // The faint part only ahead of the robot (the bold one covers the rest).
                    let faint = drawn(remaining(&joints, done).as_deref().unwrap_or(&joints));
                    scene.add_polyline(&faint, 1.2, rgba(palette::shade(color, 1.6), 1.0));
                    let done = drawn(done);
                    let from = scene.lines.len();
                    scene.add_polyline(&done, 3.0, rgba(color, 1.0));
                    // In front of the faint tour it runs along (their chords differ).
                    scene.lines[from..].iter_mut().for_each(|l| l.depth_bias = 1.0);
                }
                None => scene.add_polyline(&drawn(&joints), if input.stale { 1.5 } else { 2.5 }, rgba(color, 1.0)),
            }
        }
        if input.layers.vias {
            for p in rp.path.iter().filter(|p| p.kind == PointKind::Via) {
                let at = tcp(&p.joints);
                scene.add_point(at, 7.0, rgba([1.0, 1.0, 1.0], 1.0));
                scene.add_point(at, 4.0, rgba(palette::shade(color, 0.6), 1.0));
            }
        }
    }
}

fn add_roadmap(scene: &mut Scene, rm: &RoadmapView) {
    let c = rgba(palette::ROADMAP, 0.9);
    for e in &rm.edges {
        if let (Some(&a), Some(&b)) = (rm.points.get(e[0] as usize), rm.points.get(e[1] as usize)) {
            scene.add_line(a, b, 1.0, [c[0], c[1], c[2], 0.35]);
        }
    }
    for &p in &rm.points {
        scene.add_point(p, 3.0, c);
    }
    scene.add_polyline(&rm.path, 3.5, rgba(palette::ROADMAP_PATH, 1.0));
}

/// The most grid lines drawn along one side of the floor.
const MAX_GRID_LINES: f32 = 400.0;

/// A scene of the floor alone under content within `bounds` (see [`add_floor`]).
pub fn floor_scene(bounds: Bounds) -> Scene {
    let mut scene = Scene { bounds: Bounds::EMPTY, ..Scene::default() };
    add_floor(&mut scene, bounds);
    scene
}

/// Adds the floor under content within `bounds`: a thin slab 1 m beyond it and a 0.5 m
/// grid (whole metres stronger), plus the world axes at the origin.
pub fn add_floor(scene: &mut Scene, bounds: Bounds) {
    let b = bounds;
    let sane = !b.is_empty() && b.min.is_finite() && b.max.is_finite();
    let (lo, hi) = if sane { (b.min, b.max) } else { (Vec3::splat(-2.0), Vec3::splat(2.0)) };
    // 0.5 m squares, coarser by tens for huge cells: at most MAX_GRID_LINES a side.
    let extent = (hi - lo).max_element() + 2.0;
    let mut step = 0.5f32;
    while extent / step > MAX_GRID_LINES {
        step *= 10.0;
    }
    let (x0, x1) = (((lo.x - 1.0) / step).floor() * step, ((hi.x + 1.0) / step).ceil() * step);
    let (y0, y1) = (((lo.y - 1.0) / step).floor() * step, ((hi.y + 1.0) / step).ceil() * step);
    let slab = Mat4::from_scale_rotation_translation(Vec3::new(x1 - x0, y1 - y0, 0.01), glam::Quat::IDENTITY, Vec3::new((x0 + x1) * 0.5, (y0 + y1) * 0.5, -0.008));
    scene.add_solid(MeshSource::Box, slab, rgba([0.80, 0.81, 0.82], 1.0));
    let grid = palette::GRID;
    let line = |scene: &mut Scene, a: Vec3, b: Vec3, major: bool| {
        let (w, col) = if major { (1.2, rgba(grid, 1.0)) } else { (1.0, rgba(palette::shade(grid, 1.4), 1.0)) };
        scene.lines.push(LineInstance { a: a.to_array(), width: w, b: b.to_array(), depth_bias: 1.0, color: col });
    };
    let nx = ((x1 - x0) / step).round() as i32;
    for i in 0..=nx {
        let x = x0 + i as f32 * step;
        line(scene, Vec3::new(x, y0, 0.0), Vec3::new(x, y1, 0.0), ((x / (2.0 * step)).round() - x / (2.0 * step)).abs() < 1e-3);
    }
    let ny = ((y1 - y0) / step).round() as i32;
    for i in 0..=ny {
        let y = y0 + i as f32 * step;
        line(scene, Vec3::new(x0, y, 0.0), Vec3::new(x1, y, 0.0), ((y / (2.0 * step)).round() - y / (2.0 * step)).abs() < 1e-3);
    }
    // Axis cross at the origin: X red, Y green.
    scene.lines.push(LineInstance { a: [0.0, 0.0, 0.0], width: 2.5, b: [0.5, 0.0, 0.0], depth_bias: 1.0, color: [0.8, 0.05, 0.05, 1.0] });
    scene.lines.push(LineInstance { a: [0.0, 0.0, 0.0], width: 2.5, b: [0.0, 0.5, 0.0], depth_bias: 1.0, color: [0.05, 0.6, 0.05, 1.0] });
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_path_ahead_starts_at_the_pose_and_skips_what_was_passed() {
        let q = |x: f64| -> Joints { [x, 0.0, 0.0, 0.0, 0.0, 0.0] };
        let path = [q(0.0), q(1.0), q(2.0), q(3.0)];
        // Between points 1 and 2.
        assert_eq!(remaining(&path, &[q(0.0), q(1.0), q(1.5)]), Some(vec![q(1.5), q(2.0), q(3.0)]));
        // Standing on point 1 (welding there).
        assert_eq!(remaining(&path, &[q(0.0), q(1.0)]), Some(vec![q(1.0), q(2.0), q(3.0)]));
        // At the start, at the end.
        assert_eq!(remaining(&path, &[q(0.0)]), Some(path.to_vec()));
        assert_eq!(remaining(&path, &path), Some(vec![q(3.0)]));
        // Not along this path.
        assert_eq!(remaining(&path, &[q(9.0), q(1.0)]), None);
        assert_eq!(remaining(&path, &[]), None);
    }

    #[test]
    fn simplified_paths_keep_their_ends_and_stay_within_the_tolerance() {
        // A straight run of points is two.
        let line: Vec<Vec3> = (0..50).map(|i| Vec3::new(i as f32 * 0.01, 0.0, 0.0)).collect();
        assert_eq!(simplified(&line, 1e-4), vec![line[0], line[49]]);
        // A wave: every dropped point lies within the tolerance of the kept polyline,
        // and a tolerance above the wave's height keeps only the ends.
        let wave: Vec<Vec3> = (0..200).map(|i| Vec3::new(i as f32 * 0.01, (i as f32 * 0.1).sin() * 0.05, 0.0)).collect();
        for tol in [0.001f32, 0.005, 0.02] {
            let kept = simplified(&wave, tol);
            assert!(kept.len() < wave.len() && kept.len() > 2, "{tol}: {}", kept.len());
            assert_eq!((kept[0], kept[kept.len() - 1]), (wave[0], wave[199]));
            for p in &wave {
                let d = kept.windows(2).map(|w| distance_to_segment(*p, w[0], w[1])).fold(f32::INFINITY, f32::min);
                assert!(d <= tol * 1.0001, "{tol}: {p} is {d} away");
            }
        }
        assert_eq!(simplified(&wave, 1.0).len(), 2);
        assert_eq!(simplified(&wave, 0.0), wave);
        assert_eq!(simplified(&wave[..2], 1.0), wave[..2].to_vec());
    }
}
