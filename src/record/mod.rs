//! Films of a solution's cycle (`takt record`, the app's "Export video…"): every robot
//! on the shared clock, tool paths drawn as they are travelled, targets taking their
//! robot's colour when welded, and a caption with the cycle time, the clock and each
//! robot's state, rendered headless with the app's renderer and encoded to MP4 or GIF.
//!
//! A film draws the robots' link meshes lightened to a grid of about 1.5 pixels at the
//! cell's centre ([`TriMesh::clustered`]): the six FANUCs of p4 are 420 k triangles,
//! which a CPU renderer (llvmpipe transforms vertices on one thread) draws at 2–3
//! frames per second; on a 20 mm grid (720p) they are 89 k, with no difference visible
//! at that size. Collision geometry is not touched (a film only draws).

pub mod caption;
pub mod encode;

use crate::cell::Cell;
use crate::render::headless::{Headless, RenderError};
use crate::render::{build_scene, palette, Bounds, OrbitCamera, Progress, SceneInput, ViewPreset};
use crate::robot::mesh::TriMesh;
use crate::robot::Shape;
use crate::solution::Solution;
use crate::timeline::Timeline;
use caption::{Caption, Item, Painter};
use image::RgbaImage;
use std::sync::Arc;

/// Where the film's camera looks from.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum View {
    /// A fixed standard view.
    Fixed(ViewPreset),
    /// Circling the cell once over the whole film, 30° down.
    Orbit,
}

impl std::str::FromStr for View {
    type Err = String;
    fn from_str(s: &str) -> Result<View, String> {
        if s == "orbit" {
            return Ok(View::Orbit);
        }
        s.parse::<ViewPreset>().map(View::Fixed).map_err(|_| format!("unknown view '{s}' (expected iso, top, front, side or orbit)"))
    }
}

/// How a film is made.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FilmOptions {
    /// Frame size in pixels.
    pub size: [u32; 2],
    /// Frames per second of the video.
    pub fps: u32,
    /// Cycle seconds per video second (2 = twice as fast as the robots).
    pub speed: f64,
    /// The camera.
    pub view: View,
    /// How many times the cycle is shown.
    pub loops: u32,
}

impl Default for FilmOptions {
    fn default() -> Self {
        FilmOptions { size: [1280, 720], fps: 30, speed: 1.0, view: View::Fixed(ViewPreset::Iso), loops: 1 }
    }
}

/// The most frames one film may have (an hour at 30 fps).
pub const MAX_FRAMES: usize = 108_000;

/// MSAA samples of a film's frames: none (a CPU renderer draws a frame about 2.5×
/// faster without; the video encoder softens the edges anyway).
pub const FILM_SAMPLES: u32 = 1;

/// The grid the film's robot meshes are lightened to, in pixels at the cell's centre.
const FILM_MESH_PIXELS: f32 = 3.0;

impl FilmOptions {
    /// Refuses options that make no film: the message names the option.
    pub fn check(&self) -> Result<(), String> {
        if !(1..=120).contains(&self.fps) {
            return Err(format!("--fps {}: expected a whole number of frames per second from 1 to 120", self.fps));
        }
        if !(self.speed.is_finite() && (0.01..=100.0).contains(&self.speed)) {
            return Err(format!("--speed {}: expected a factor from 0.01 to 100", self.speed));
        }
        if !(1..=100).contains(&self.loops) {
            return Err(format!("--loops {}: expected 1 to 100", self.loops));
        }
        Ok(())
    }
}

/// A solution ready to be filmed.
pub struct Film {
    cell: Cell,
    solution: Solution,
    timeline: Timeline,
    options: FilmOptions,
    camera: OrbitCamera,
    painter: Painter,
}

impl Film {
    /// The film of `solution` (a solution of `cell`) with `options`.
    pub fn new(cell: &Cell, solution: &Solution, options: FilmOptions) -> Result<Film, String> {
        options.check()?;
        let timeline = Timeline::new(cell, solution).ok_or_else(|| "the solution does not belong to the cell (other robots or target ids)".to_string())?;
        // Fitted to the robots at home and the whole tours.
        let scene = build_scene(&SceneInput { solution: Some(solution), ..SceneInput::new(cell) });
        let aspect = options.size[0] as f32 / options.size[1].max(1) as f32;
        let camera = fitted(&scene.bounds(), options.view, aspect);
        let pixel = 2.0 * camera.distance * (camera.fov_y * 0.5).tan() / options.size[1].max(1) as f32;
        let cell = light_copy(cell, (FILM_MESH_PIXELS * pixel).clamp(0.002, 0.05));
        let film = Film { cell, solution: solution.clone(), timeline, options, camera, painter: Painter::new()? };
        if film.frames() > MAX_FRAMES {
            return Err(format!("the film would have {} frames (at most {MAX_FRAMES}): lower --fps or --loops, or raise --speed", film.frames()));
        }
        Ok(film)
    }

    /// The cycle's timeline.
    pub fn timeline(&self) -> &Timeline {
        &self.timeline
    }

    /// Frames in the film: the cycle `loops` times at `speed`, plus the last frame (the
    /// cycle's end, everyone home).
    pub fn frames(&self) -> usize {
        let seconds = self.timeline.cycle * self.options.loops as f64 / self.options.speed;
        (seconds * self.options.fps as f64).round().min(MAX_FRAMES as f64 * 2.0) as usize + 1
    }

    /// Video seconds the film lasts.
    pub fn duration(&self) -> f64 {
        self.frames() as f64 / self.options.fps as f64
    }

    /// The cycle time shown in frame `k`.
    pub fn time_of(&self, k: usize) -> f64 {
        let t = k as f64 / self.options.fps as f64 * self.options.speed;
        let cycle = self.timeline.cycle;
        if cycle <= 0.0 {
            return 0.0;
        }
        let last = k + 1 >= self.frames();
        if last {
            cycle
        } else {
            t % cycle
        }
    }

    /// The camera of frame `k`.
    pub fn camera(&self, k: usize) -> OrbitCamera {
        let mut c = self.camera;
        if self.options.view == View::Orbit {
            c.yaw += std::f32::consts::TAU * k as f32 / self.frames().max(1) as f32;
        }
        c
    }

    /// Frame `k`: the scene at its time, the caption over it.
    pub fn frame(&self, gpu: &mut Headless, k: usize) -> Result<RgbaImage, RenderError> {
        self.frame_at(gpu, self.time_of(k), &self.camera(k))
    }

    /// The frame at cycle time `t` seen by `camera` (what `takt render --at` draws).
    pub fn frame_at(&self, gpu: &mut Headless, t: f64, camera: &OrbitCamera) -> Result<RgbaImage, RenderError> {
        let t = t.clamp(0.0, self.timeline.cycle);
        let poses = self.timeline.poses(t);
        let progress = progress_at(&self.cell, &self.timeline, t);
        let input = SceneInput { solution: Some(&self.solution), poses: Some(&poses), progress: Some(&progress), ..SceneInput::new(&self.cell) };
        let mut img = gpu.render(&build_scene(&input), camera, self.options.size)?;
        self.painter.draw(&mut img, &self.caption(t));
        Ok(img)
    }

    /// The caption at cycle time `t`.
    pub fn caption(&self, t: f64) -> Caption {
        caption_at(&self.cell, &self.timeline, t, self.options.speed)
    }
}

/// How far `timeline` (a cycle of `cell`) has come at cycle time `t`, as the renderer
/// draws it (a film's frames, the app's presentation mode).
pub fn progress_at(cell: &Cell, timeline: &Timeline, t: f64) -> Progress {
    Progress { travelled: timeline.robots.iter().map(|r| r.travelled(t)).collect(), welded: timeline.welded(cell, t) }
}

/// The caption of `timeline` (a cycle of `cell`) at cycle time `t`, played at `speed`:
/// the film's and the app's presentation mode's.
pub fn caption_at(cell: &Cell, timeline: &Timeline, t: f64, speed: f64) -> Caption {
    let speed = if speed == 1.0 { String::new() } else { format!("  ·  ×{} speed", trim(speed)) };
    let items = timeline
        .robots
        .iter()
        .map(|r| {
            let name = cell.robots.get(r.robot).map_or("?", |c| c.name.as_str());
            Item { text: format!("{name} {}", r.state(t)), swatch: Some(srgb(palette::robot_color(r.robot))) }
        })
        .collect();
    Caption { title: format!("{}  ·  cycle {:.2} s{speed}", cell.name, timeline.cycle), clock: format!("t = {t:5.2} s"), items }
}

fn trim(x: f64) -> String {
    let s = format!("{x:.2}");
    s.trim_end_matches('0').trim_end_matches('.').to_string()
}

fn srgb(c: [f32; 3]) -> [u8; 3] {
    c.map(palette::linear_to_srgb8)
}

fn fitted(bounds: &Bounds, view: View, aspect: f32) -> OrbitCamera {
    let mut c = OrbitCamera::default();
    match view {
        View::Fixed(v) => {
            c.set_view(v);
            c.fit_aspect(bounds, aspect);
        }
        View::Orbit => {
            c.set_view(ViewPreset::Iso);
            c.fit_sphere(bounds, aspect);
        }
    }
    c
}

/// `cell` with every robot's drawn meshes lightened to a grid of `grid` metres (models
/// shared between robots stay shared).
fn light_copy(cell: &Cell, grid: f32) -> Cell {
    let mut out = cell.clone();
    let mut done: Vec<(*const crate::robot::RobotModel, Arc<crate::robot::RobotModel>)> = Vec::new();
    for r in &mut out.robots {
        let key = Arc::as_ptr(&r.model);
        if let Some((_, m)) = done.iter().find(|(k, _)| *k == key) {
            r.model = m.clone();
            continue;
        }
        let mut model = (*r.model).clone();
        for g in model.links.iter_mut().flat_map(|l| l.visual.iter_mut()) {
            if let Shape::Mesh(m) = &g.shape {
                g.shape = Shape::Mesh(Arc::new(TriMesh::clustered(m, grid)));
            }
        }
        let model = Arc::new(model);
        done.push((key, model.clone()));
        r.model = model;
    }
    out
}

/// Films `film` into the video file `path` (format by its extension), written atomically
/// (no partial file; an old file stays until the new one is complete). Returns the
/// file's size, or `None` when `progress` cancelled.
pub fn record_to_file(film: &Film, gpu: &mut Headless, path: &std::path::Path, progress: &mut dyn FnMut(usize, usize) -> bool) -> Result<Option<usize>, String> {
    let format = encode::Format::from_path(path)?;
    let Some(bytes) = record(film, gpu, format, progress)? else { return Ok(None) };
    crate::atomic::write_replacing(path, &bytes, false).map_err(|e| format!("{}: cannot write: {e}", path.display()))?;
    Ok(Some(bytes.len()))
}

/// Renders every frame of `film` on `gpu` and encodes them into `format`, calling
/// `progress(frames done, frames)` after each; `progress` returning false cancels
/// (`Ok(None)`). Rendering and encoding run on two threads.
pub fn record(film: &Film, gpu: &mut Headless, format: encode::Format, progress: &mut dyn FnMut(usize, usize) -> bool) -> Result<Option<Vec<u8>>, String> {
    let o = film.options;
    let n = film.frames();
    let render = |gpu: &mut Headless, k: usize| film.frame(gpu, k).map_err(|e| e.to_string());
    // A GIF's palette comes from the first frame and the last (every tour and target in
    // its colour).
    let first = render(gpu, 0)?;
    let last = if n > 1 { Some(render(gpu, n - 1)?) } else { None };
    let sample: Vec<&RgbaImage> = std::iter::once(&first).chain(last.as_ref()).collect();
    // The encoder refuses a size or rate its format cannot carry.
    let mut encoder = encode::encoder(format, o.size, o.fps, &sample)?;
    // Both are sent as they are (frame 0 and frame n − 1), not rendered again.
    let (mut first, mut last) = (Some(first), last);
    let (tx, rx) = std::sync::mpsc::sync_channel::<RgbaImage>(4);
    std::thread::scope(|s| {
        let worker = s.spawn(move || -> Result<Box<dyn encode::Encoder>, String> {
            for img in rx {
                encoder.push(&img)?;
            }
            Ok(encoder)
        });
        let mut feed = || -> Result<bool, String> {
            for k in 0..n {
                let img = match (first.take(), k + 1 == n) {
                    (Some(img), _) => img,
                    (None, true) => last.take().map_or_else(|| render(gpu, k), Ok)?,
                    (None, false) => render(gpu, k)?,
                };
                if tx.send(img).is_err() {
                    // The encoder stopped: its error is the one to report.
                    return Ok(true);
                }
                if !progress(k + 1, n) {
                    return Ok(false);
                }
            }
            Ok(true)
        };
        let finished = feed();
        drop(tx);
        let encoder = worker.join().map_err(|_| "the video encoder stopped unexpectedly".to_string())??;
        match finished? {
            true => encoder.finish().map(Some),
            false => Ok(None),
        }
    })
}
