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
use crate::render::headless::{Headless, Pending, RenderError};
use crate::render::{add_floor, build_scene, floor_scene, palette, Bounds, Layers, OrbitCamera, Progress, SceneInput, ViewPreset};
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

/// How far a film's drawn tool paths may stray from the sampled motion, in pixels at
/// the cell's centre.
const PATH_PIXELS: f32 = 0.5;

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
    /// Metres a pixel spans at the cell's centre.
    pixel: f32,
    /// The content every frame is drawn within (robots at home, whole tours): the
    /// floor is drawn under it, the same in every frame.
    bounds: Bounds,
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
        let film = Film { cell, solution: solution.clone(), timeline, options, camera, pixel, bounds: scene.bounds(), painter: Painter::new()? };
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

    /// Frame `k`: the scene at its time, the caption over it, drawn into `spare` (an
    /// earlier frame's pixels, reused; empty for a new buffer).
    pub fn frame(&self, gpu: &mut Headless, k: usize, spare: Vec<u8>) -> Result<RgbaImage, RenderError> {
        let pending = self.submit_frame(gpu, k)?;
        self.finish_frame(gpu, pending, k, spare)
    }

    /// Starts rendering frame `k` ([`Headless::submit`]): the next frame can render
    /// while the one before is finished.
    pub fn submit_frame(&self, gpu: &mut Headless, k: usize) -> Result<Pending, RenderError> {
        self.submit_at(gpu, self.time_of(k), &self.camera(k))
    }

    /// Reads frame `k` back into `spare` and draws its caption.
    pub fn finish_frame(&self, gpu: &mut Headless, pending: Pending, k: usize, spare: Vec<u8>) -> Result<RgbaImage, RenderError> {
        self.finish_at(gpu, pending, self.time_of(k), spare)
    }

    /// The frame at cycle time `t` seen by `camera` (what `takt render --at` draws).
    pub fn frame_at(&self, gpu: &mut Headless, t: f64, camera: &OrbitCamera) -> Result<RgbaImage, RenderError> {
        let pending = self.submit_at(gpu, t, camera)?;
        self.finish_at(gpu, pending, t, Vec::new())
    }

    fn finish_at(&self, gpu: &mut Headless, pending: Pending, t: f64, spare: Vec<u8>) -> Result<RgbaImage, RenderError> {
        let mut img = gpu.finish(pending, spare)?;
        self.painter.draw(&mut img, &self.caption(t.clamp(0.0, self.timeline.cycle)));
        Ok(img)
    }

    /// Renders the floor once into `gpu`'s backdrop for a film of a fixed view (an orbit
    /// sees it from another side every frame): every frame then draws only the rest.
    pub fn set_backdrop(&self, gpu: &mut Headless) -> Result<(), RenderError> {
        gpu.clear_backdrop();
        if let View::Fixed(_) = self.options.view {
            gpu.set_backdrop(&floor_scene(self.bounds), &self.camera, self.options.size)?;
        }
        Ok(())
    }

    fn submit_at(&self, gpu: &mut Headless, t: f64, camera: &OrbitCamera) -> Result<Pending, RenderError> {
        let t = t.clamp(0.0, self.timeline.cycle);
        let poses = self.timeline.poses(t);
        let progress = progress_at(&self.cell, &self.timeline, t);
        let layers = Layers { grid: false, ..Layers::default() };
        let input = SceneInput { solution: Some(&self.solution), poses: Some(&poses), progress: Some(&progress), path_tolerance: PATH_PIXELS * self.pixel, layers, ..SceneInput::new(&self.cell) };
        let mut scene = build_scene(&input);
        if !gpu.has_backdrop(camera, self.options.size) {
            add_floor(&mut scene, self.bounds);
        }
        gpu.submit(&scene, camera, self.options.size)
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

/// What recording a film took: the file's size and where the time went.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Recorded {
    /// Bytes of the video file.
    pub bytes: usize,
    /// Seconds spent rendering and reading back frames (the rendering thread).
    pub render_seconds: f64,
    /// Seconds the encoder was busy (its own thread, in parallel with rendering).
    pub encode_seconds: f64,
}

/// Films `film` into the video file `path` (format by its extension), written atomically
/// (no partial file; an old file stays until the new one is complete). Returns the
/// file's size and timings, or `None` when `progress` cancelled.
pub fn record_to_file(film: &Film, gpu: &mut Headless, path: &std::path::Path, progress: &mut dyn FnMut(usize, usize) -> bool) -> Result<Option<Recorded>, String> {
    let format = encode::Format::from_path(path)?;
    let Some((recorded, bytes)) = record(film, gpu, format, progress)? else { return Ok(None) };
    crate::atomic::write_replacing(path, &bytes, false).map_err(|e| format!("{}: cannot write: {e}", path.display()))?;
    Ok(Some(recorded))
}

/// Renders every frame of `film` on `gpu` and encodes them into `format`, calling
/// `progress(frames done, frames)` after each; `progress` returning false cancels
/// (`Ok(None)`). Rendering and encoding run on two threads, and each frame renders
/// while the one before is read back. Gives the timings and the file's bytes.
pub fn record(film: &Film, gpu: &mut Headless, format: encode::Format, progress: &mut dyn FnMut(usize, usize) -> bool) -> Result<Option<(Recorded, Vec<u8>)>, String> {
    film.set_backdrop(gpu).map_err(|e| e.to_string())?;
    let out = record_frames(film, gpu, format, progress);
    gpu.clear_backdrop();
    out
}

fn record_frames(film: &Film, gpu: &mut Headless, format: encode::Format, progress: &mut dyn FnMut(usize, usize) -> bool) -> Result<Option<(Recorded, Vec<u8>)>, String> {
    let o = film.options;
    let n = film.frames();
    let render_seconds = std::cell::Cell::new(0.0);
    let timed = |f: &mut dyn FnMut() -> Result<RgbaImage, RenderError>| {
        let started = std::time::Instant::now();
        let img = f().map_err(|e| e.to_string());
        render_seconds.set(render_seconds.get() + started.elapsed().as_secs_f64());
        img
    };
    let render = |gpu: &mut Headless, k: usize| timed(&mut || film.frame(gpu, k, Vec::new()));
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
    // Encoded frames' buffers go back to the renderer to be drawn into again.
    let (recycle, spares) = std::sync::mpsc::channel::<Vec<u8>>();
    std::thread::scope(|s| {
        let worker = s.spawn(move || -> Result<(Box<dyn encode::Encoder>, f64), String> {
            let mut busy = 0.0;
            for img in rx {
                let started = std::time::Instant::now();
                encoder.push(&img)?;
                busy += started.elapsed().as_secs_f64();
                let _ = recycle.send(img.into_raw());
            }
            Ok((encoder, busy))
        });
        let mut feed = || -> Result<bool, String> {
            // Frame k + 1 renders while frame k is read back and captioned.
            let mut ahead: Option<Pending> = None;
            for k in 0..n {
                let img = match (first.take(), k + 1 == n) {
                    (Some(img), _) => img,
                    (None, true) => last.take().map_or_else(|| render(gpu, k), Ok)?,
                    (None, false) => timed(&mut || {
                        let pending = match ahead.take() {
                            Some(p) => p,
                            None => film.submit_frame(gpu, k)?,
                        };
                        if k + 2 < n {
                            ahead = Some(film.submit_frame(gpu, k + 1)?);
                        }
                        film.finish_frame(gpu, pending, k, spares.try_recv().unwrap_or_default())
                    })?,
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
        let (encoder, encode_seconds) = worker.join().map_err(|_| "the video encoder stopped unexpectedly".to_string())??;
        match finished? {
            true => {
                let started = std::time::Instant::now();
                let bytes = encoder.finish()?;
                let encode_seconds = encode_seconds + started.elapsed().as_secs_f64();
                Ok(Some((Recorded { bytes: bytes.len(), render_seconds: render_seconds.get(), encode_seconds }, bytes)))
            }
            false => Ok(None),
        }
    })
}
