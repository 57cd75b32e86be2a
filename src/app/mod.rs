//! The desktop app (`takt gui`): an egui/eframe editor for a cell with a live wgpu 3D
//! view, the optimiser on a background thread, playback of the cycle and plots.
//!
//! Layout: the menu and the Run/Stop bar on top; the cell editor on the left
//! (targets, robots, obstacles, settings — [`panels`]); the results on the right;
//! playback, the Gantt chart, the convergence plot and the roadmap plot at the bottom
//! ([`plots`], [`playback`]); the 3D view in the middle ([`viewport`]).
//!
//! Roles, as in egui's demo apps: the [`Document`] (the cell, its file and its undo
//! history) is the only thing edits change; [`UiState`] is view state; the
//! [`worker::Worker`] runs the solver off the UI thread; panels push [`Command`]s that
//! run after the UI pass. GPU objects live in egui_wgpu's `callback_resources`
//! ([`viewport::ViewportGpu`]); without a wgpu adapter the app runs without the view.

pub mod document;
pub mod fields;
pub mod file_dialog;
pub mod frame_stats;
pub mod gizmo;
pub mod interference;
pub mod lean_paint;
pub mod panels;
pub mod pick;
pub mod playback;
pub mod plots;
pub mod present;
pub mod style;
pub mod video_export;
pub mod viewport;
pub mod worker;

mod bars;
mod commands;
mod dialogs;
mod run;

pub use document::Document;

use crate::cell::CellError;
use crate::export::Format;
use crate::geom::Joints;
use crate::render::{Layers, Selection, ViewPreset};
use crate::solution::Solution;
use crate::solve::sequence::SolverKind;
use egui::{Color32, Key, KeyboardShortcut, Modifiers, RichText, Ui};
use file_dialog::{DialogResult, FileDialog, Purpose, Recent};
use frame_stats::FrameStats;
use playback::{Player, Timeline, SPEEDS};
use std::path::{Path, PathBuf};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};
use viewport::{ViewInput, Viewport};
use worker::{Event, RoadmapShow, RunRequest, Sample, Worker};

/// Longest wait for a repaint after a worker event (the live view's frame rate).
const LIVE_REPAINT: Duration = Duration::from_millis(100);

/// The colour of robot `i` (the renderer's palette), for tables and plots.
pub fn robot_color(i: usize) -> Color32 {
    let [r, g, b] = crate::render::palette::robot_color_srgb8(i);
    Color32::from_rgb(r, g, b)
}

/// The tabs of the cell editor.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum LeftTab {
    /// The targets table.
    Targets,
    /// Robot bases, models, homes.
    Robots,
    /// Obstacles.
    Obstacles,
    /// Weights and solver settings.
    Settings,
}

/// The tabs under the view.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum BottomTab {
    /// The Gantt chart of the cycle.
    Gantt,
    /// The convergence plot.
    Convergence,
    /// A roadmap in two joints.
    Roadmap,
}

/// View state: what is selected, which tabs and layers are shown, run options.
pub struct UiState {
    /// The left tab.
    pub left_tab: LeftTab,
    /// The bottom tab.
    pub bottom_tab: BottomTab,
    /// The selected thing.
    pub selection: Option<Selection>,
    /// The thing under the pointer in the view.
    pub hover: Option<Selection>,
    /// Layers of the 3D view.
    pub layers: Layers,
    /// Whose roadmap the plot and the view show.
    pub roadmap_robot: usize,
    /// The two joints of the roadmap plot (0-based).
    pub roadmap_joints: (usize, usize),
    /// Plan collision-free paths (step 3).
    pub plan_paths: bool,
    /// The step 1–2 solver.
    pub solver: SolverKind,
    /// How robot–robot interference is handled after planning.
    pub coordination: crate::solve::coord::Coordination,
    /// Search threads.
    pub threads: usize,
    /// The targets table's filter.
    pub target_filter: String,
    /// Where roadmaps are cached between runs (`None`: built every time).
    pub roadmap_cache: Option<PathBuf>,
    /// Scroll the editor to this thing on the next frame (picked in the view).
    pub scroll_to: Option<Selection>,
    /// No hover highlight or tooltip in the view (screenshots: the pointer of a virtual
    /// display sits in the middle of the window).
    pub no_hover: bool,
}

impl Default for UiState {
    fn default() -> Self {
        // One core stays free for the UI and the software renderer.
        let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
        UiState {
            left_tab: LeftTab::Targets,
            bottom_tab: BottomTab::Gantt,
            selection: None,
            hover: None,
            layers: Layers { roadmap: false, ..Layers::default() },
            roadmap_robot: 0,
            roadmap_joints: (1, 2),
            plan_paths: true,
            solver: SolverKind::Takt,
            coordination: crate::solve::coord::Coordination::default(),
            threads: cores.saturating_sub(1).max(1),
            target_filter: String::new(),
            roadmap_cache: Some(crate::solve::plan::default_cache_dir()),
            scroll_to: None,
            no_hover: false,
        }
    }
}

/// A solution on display, with what came with it.
pub struct Shown {
    /// The solution.
    pub solution: Solution,
    /// Its cycle for playback (`None` when it does not fit the cell any more).
    pub timeline: Option<Timeline>,
    /// The document state it was computed for.
    pub state: u64,
    /// Warnings of the run.
    pub warnings: Vec<String>,
    /// Per robot, its roadmap (full pipeline only).
    pub roadmaps: Vec<Option<RoadmapShow>>,
    /// Result of the last export or save of this solution.
    pub export_message: Option<String>,
}

/// What the panels and shortcuts ask for; run after the UI pass.
#[derive(Clone, Debug, PartialEq)]
pub enum Command {
    /// Show the open dialog (asks first when there are unsaved changes).
    Open,
    /// Open this file (asks first when there are unsaved changes).
    OpenPath(PathBuf),
    /// Open a built-in demo.
    OpenDemo(String),
    /// Save (Save As when the cell has no file).
    Save,
    /// Save under a new name.
    SaveAs,
    /// Import targets from CSV.
    ImportCsv,
    /// Save the shown solution.
    SaveSolution,
    /// Export robot programs of the shown solution.
    Export(Format),
    /// Film the shown solution (asks for the file).
    ExportVideo,
    /// Enter presentation mode (full screen, the cycle looping).
    Present,
    /// Undo.
    Undo,
    /// Redo.
    Redo,
    /// Start the optimiser.
    Run,
    /// Stop it.
    Stop,
    /// Close the app (asks first when there are unsaved changes).
    Quit,
}

/// An action waiting for the answer to "discard unsaved changes?".
#[derive(Clone, Debug, PartialEq)]
enum Pending {
    Open,
    OpenPath(PathBuf),
    OpenDemo(String),
    Quit,
}

/// A modal dialog.
enum Modal {
    /// An error: a title and lines (each problem with its file, line, field).
    Error { title: String, lines: Vec<String> },
    /// Unsaved changes: save, discard or cancel, then do the pending action.
    Unsaved(Pending),
}

/// How the app was started (`takt gui` flags).
#[derive(Default)]
pub struct AppOptions {
    /// Save a screenshot of the window here once it has settled (after the run when
    /// `run_on_start`), then quit.
    pub screenshot: Option<PathBuf>,
    /// Print frame-time statistics once a second (and repaint continuously).
    pub frame_stats: bool,
    /// Turn the camera a little every frame (to measure frames that re-render the view).
    pub orbit: bool,
    /// Press Run once the window is up.
    pub run_on_start: bool,
    /// Quit after this many seconds.
    pub quit_after: Option<f64>,
    /// The window size in points (default 1600 × 1000).
    pub window_size: Option<[f32; 2]>,
    /// The recent-files list (`None`: the user's, in the config folder).
    pub recent: Option<Recent>,
    /// Paint with egui's own painter even on a CPU renderer (see [`lean_paint`]); for
    /// comparisons.
    pub egui_painter: bool,
    /// Paint the panels' background instead of relying on the window being cleared to
    /// the panel colour (for hosts that clear to something else, like egui_kittest).
    pub painted_background: bool,
}

/// The run in progress.
struct Running {
    worker: Worker,
    /// The document state it solves.
    state: u64,
    stage: String,
    live: Option<Shown>,
    roadmaps: Vec<Option<RoadmapShow>>,
    seconds: f64,
}

/// Screenshot progress.
enum Shot {
    Waiting { frames: u32 },
    Requested(Arc<Mutex<Option<Arc<egui::ColorImage>>>>),
    Done,
}

/// The app.
pub struct TaktApp {
    doc: Document,
    recent: Recent,
    st: UiState,
    shown: Option<Shown>,
    run: Option<Running>,
    /// Which robot bodies touch at the playback time.
    interference: interference::Interference,
    samples: Vec<Sample>,
    player: Player,
    viewport: Viewport,
    file_dialog: Option<FileDialog>,
    modal: Option<Modal>,
    cmds: Vec<Command>,
    opts: AppOptions,
    stats: FrameStats,
    /// Bumped whenever the shown solution or roadmap changes (view cache key).
    generation: u64,
    /// Cached per-state checks: (state, unreachable flags, problems).
    checks: (u64, Vec<bool>, Vec<crate::cell::Problem>),
    status: String,
    quit_allowed: bool,
    started: Instant,
    shot: Option<Shot>,
    title_sent: String,
    adapter: String,
    frames: u64,
    /// Frames the lean painter drew.
    lean_frames: u64,
    /// egui's wgpu state (for the renderer's statistics).
    render_state: Option<egui_wgpu::RenderState>,
    /// The format of the export whose folder dialog is open.
    export_format: Option<Format>,
    /// Presentation mode, while on.
    present: Option<present::Presentation>,
    /// The video being exported.
    video: Option<video_export::VideoExport>,
    /// The window's device's first uncaptured error (shown, not a panic).
    device_errors: Option<Arc<Mutex<Option<String>>>>,
}

impl TaktApp {
    /// The app on `doc`. With a wgpu render state the 3D view's renderer is installed
    /// into it; without one the app runs without the view.
    pub fn new(render_state: Option<&egui_wgpu::RenderState>, doc: Document, mut opts: AppOptions) -> Self {
        let (gpu, samples, cpu, adapter) = match render_state {
            Some(rs) => {
                let (samples, cpu) = viewport::ViewportGpu::install(rs);
                if cpu && !opts.egui_painter {
                    lean_paint::LeanGpu::install(rs);
                }
                let info = rs.adapter.get_info();
                (true, samples, cpu, format!("{} ({:?})", info.name, info.backend))
            }
            None => (false, 1, false, "no GPU".to_string()),
        };
        let recent = opts.recent.take().unwrap_or_else(Recent::load_default);
        let shot = opts.screenshot.as_ref().map(|_| Shot::Waiting { frames: 0 });
        let mut app = TaktApp {
            doc,
            recent,
            st: UiState::default(),
            shown: None,
            interference: interference::Interference::default(),
            run: None,
            samples: Vec::new(),
            player: Player::default(),
            viewport: Viewport::new(gpu, samples, cpu, gpu && cpu && !opts.egui_painter),
            file_dialog: None,
            modal: None,
            cmds: Vec::new(),
            opts,
            stats: FrameStats::default(),
            generation: 0,
            checks: (0, Vec::new(), Vec::new()),
            status: String::new(),
            quit_allowed: false,
            started: Instant::now(),
            shot,
            title_sent: String::new(),
            adapter,
            frames: 0,
            lean_frames: 0,
            render_state: render_state.cloned(),
            export_format: None,
            present: None,
            video: None,
            device_errors: render_state.map(|rs| crate::render::headless::catch_device_errors(&rs.device)),
        };
        if let Some(p) = app.doc.path().map(Path::to_path_buf) {
            app.recent.add(&p);
        }
        app.st.no_hover = app.opts.screenshot.is_some();
        if app.opts.run_on_start {
            app.cmds.push(Command::Run);
        }
        app
    }

    /// Frames whose main layer the lean painter drew (see [`lean_paint`]).
    pub fn lean_painted_frames(&self) -> u64 {
        self.lean_frames
    }

    /// Whether the wgpu adapter renders on the CPU (lavapipe, llvmpipe).
    pub fn cpu_renderer(&self) -> bool {
        self.viewport.cpu_renderer
    }

    /// Whether the 3D view was last drawn at full quality (not a draft while it moves).
    pub fn view_settled(&self) -> bool {
        !self.viewport.reduced()
    }

    /// The document.
    pub fn document(&self) -> &Document {
        &self.doc
    }

    /// The document, for scripted edits (tests).
    pub fn document_mut(&mut self) -> &mut Document {
        &mut self.doc
    }

    /// View state, for scripted use (tests).
    pub fn ui_state_mut(&mut self) -> &mut UiState {
        &mut self.st
    }

    /// True while the optimiser runs.
    pub fn is_solving(&self) -> bool {
        self.run.is_some()
    }

    /// The finished solution on display.
    pub fn solution(&self) -> Option<&Solution> {
        self.shown.as_ref().map(|s| &s.solution)
    }

    /// The convergence samples of the last run.
    pub fn samples(&self) -> &[Sample] {
        &self.samples
    }

    /// True when the shown solution was computed for another state of the cell.
    pub fn is_stale(&self) -> bool {
        self.shown.as_ref().is_some_and(|s| s.state != self.doc.state())
    }

    /// The error dialog's title and lines, if one is open.
    pub fn error(&self) -> Option<(&str, &[String])> {
        match &self.modal {
            Some(Modal::Error { title, lines }) => Some((title, lines)),
            _ => None,
        }
    }

    /// The window title: the file, an unsaved marker, the app.
    pub fn title(&self) -> String {
        format!("{}{} — takt", if self.doc.is_dirty() { "● " } else { "" }, self.doc.title())
    }

    /// Queues a command (as a menu or button would).
    pub fn command(&mut self, c: Command) {
        self.cmds.push(c);
    }

    /// The frame of the side, top and bottom panels. Their background is the window's
    /// clear colour unless [`AppOptions::painted_background`]: a CPU renderer pays for
    /// every filled pixel (a full-window fill costs about 50 ms on lavapipe at
    /// 1600 × 1000), while clearing is nearly free.
    fn panel_frame(&self, style: &egui::Style) -> egui::Frame {
        let frame = egui::Frame::side_top_panel(style);
        if self.opts.painted_background {
            frame
        } else {
            frame.fill(Color32::TRANSPARENT)
        }
    }

    /// One whole frame as eframe runs it: [`TaktApp::logic`], then [`TaktApp::show`]
    /// (what the tests drive).
    pub fn frame(&mut self, ui: &mut Ui) {
        let ctx = ui.ctx().clone();
        self.logic(&ctx);
        self.show(ui);
    }

    /// The frame's work that needs no drawing: drain the solver's channel (so a hidden
    /// window running a solve does not let it grow), re-run the checks of an edited
    /// cell, run queued commands, the close and quit logic, the playback clock and the
    /// window title. eframe calls it before every `ui`, and while the window is hidden.
    pub fn logic(&mut self, ctx: &egui::Context) {
        self.poll_worker();
        self.poll_video(ctx);
        self.device_error();
        self.refresh_checks();
        self.run_commands(ctx);
        self.close_request(ctx);
        self.advance_clock(ctx);
        self.window_title(ctx);
        if let Some(limit) = self.opts.quit_after {
            if self.started.elapsed().as_secs_f64() >= limit {
                self.quit_allowed = true;
                ctx.send_viewport_cmd(egui::ViewportCommand::Close);
            }
        }
    }

    /// Draws the whole window into `ui`; what the panels asked for this frame (a
    /// button's command, a shortcut) is run right after them.
    pub fn show(&mut self, ui: &mut Ui) {
        let t0 = Instant::now();
        let ctx = ui.ctx().clone();
        let state_before = self.doc.state();
        self.frames += 1;
        if self.frames == 1 {
            let cpu = self.viewport.cpu_renderer;
            ctx.all_styles_mut(|s| style::for_renderer(s, cpu));
        }
        if self.present.is_some() {
            self.presentation(ui);
        } else {
            self.shortcuts(&ctx);
            self.panels(ui);
        }
        self.dialogs(&ctx);
        self.run_commands(&ctx);
        self.screenshot(&ctx);
        // An edit shows in the next frame (the view and checks follow the document).
        if self.opts.frame_stats || self.doc.state() != state_before {
            ctx.request_repaint();
        }
        if self.viewport.lean_paint {
            if let Some(rs) = &self.render_state {
                self.lean_frames += lean_paint::take_over(&ctx, rs) as u64;
            }
        }
        let renders = self.render_state.as_ref().map_or(0, viewport::ViewportGpu::renders);
        self.stats.frame(t0.elapsed(), self.run.is_some(), renders, self.opts.frame_stats);
    }

    /// The editing layout: menu, editor, results, timeline and status around the view.
    fn panels(&mut self, ui: &mut Ui) {
        let frame = self.panel_frame(ui.style());
        egui::Panel::top("menu").frame(frame).show(ui, |ui| self.top_bar(ui));
        egui::Panel::bottom("status").frame(frame).show(ui, |ui| self.status_bar(ui));
        egui::Panel::left("editor").frame(frame).resizable(true).default_size(580.0).size_range(320.0..=900.0).show(ui, |ui| self.editor(ui));
        egui::Panel::right("results").frame(frame).resizable(true).default_size(340.0).size_range(240.0..=700.0).show(ui, |ui| self.results(ui));
        egui::Panel::bottom("timeline").frame(frame).resizable(true).default_size(260.0).size_range(120.0..=700.0).show(ui, |ui| self.bottom(ui));
        egui::CentralPanel::default().frame(egui::Frame::NONE).show(ui, |ui| self.view(ui));
    }

    /// Presentation mode: the view alone, full screen, the cycle looping under the
    /// caption.
    fn presentation(&mut self, ui: &mut Ui) {
        let ctx = ui.ctx().clone();
        match present::keys(&ctx) {
            present::PresentKey::Leave => self.leave_presentation(&ctx),
            present::PresentKey::ToggleOrbit => {
                if let Some(p) = &mut self.present {
                    p.orbit = !p.orbit;
                }
            }
            present::PresentKey::None => {}
        }
        let cycle = self.displayed().and_then(|s| s.timeline.as_ref()).map_or(0.0, |t| t.cycle);
        if ctx.input_mut(|i| i.consume_key(Modifiers::NONE, Key::Space)) {
            self.player.toggle(cycle);
        }
        egui::CentralPanel::default().frame(egui::Frame::NONE).show(ui, |ui| {
            self.view(ui);
            let caption = self.displayed().and_then(|s| s.timeline.as_ref()).map(|tl| crate::record::caption_at(self.doc.cell(), tl, self.player.time, self.player.speed));
            if let Some(c) = caption {
                present::overlay(ui, &c);
            }
        });
    }

    /// Enters presentation mode when there is a cycle to show.
    fn enter_presentation(&mut self, ctx: &egui::Context) {
        if self.displayed().and_then(|s| s.timeline.as_ref()).is_none() {
            self.status = "nothing to present: run the optimiser first".into();
            return;
        }
        self.present = Some(present::Presentation { orbit: false, was_playing: self.player.playing });
        self.player.looping = true;
        self.player.playing = true;
        ctx.send_viewport_cmd(egui::ViewportCommand::Fullscreen(true));
    }

    fn leave_presentation(&mut self, ctx: &egui::Context) {
        if let Some(p) = self.present.take() {
            self.player.playing = p.was_playing;
        }
        ctx.send_viewport_cmd(egui::ViewportCommand::Fullscreen(false));
    }

    /// Shows the window device's error, once, instead of wgpu's panic.
    fn device_error(&mut self) {
        let Some(reason) = self.device_errors.as_ref().and_then(|e| e.lock().ok().and_then(|mut e| e.take())) else { return };
        self.modal = Some(Modal::Error {
            title: "The graphics device reported an error".into(),
            lines: vec![reason, "The 3D view may be wrong from now on; the cell and the results are not affected. Save your work and restart takt.".into()],
        });
    }

    /// Picks up the end of a video export.
    fn poll_video(&mut self, ctx: &egui::Context) {
        let Some(v) = &mut self.video else { return };
        match v.poll() {
            None => ctx.request_repaint_after(Duration::from_millis(200)),
            Some(outcome) => {
                let line = outcome.unwrap_or_else(|e| e);
                self.status = line.clone();
                if let Some(s) = &mut self.shown {
                    s.export_message = Some(line);
                }
                self.video = None;
            }
        }
    }

    /// Moves the playback to cycle time `t` seconds (clamped to the cycle) and pauses it.
    pub fn seek(&mut self, t: f64) {
        let cycle = self.displayed().and_then(|s| s.timeline.as_ref()).map_or(0.0, |tl| tl.cycle);
        self.player.time = if t.is_finite() { t.clamp(0.0, cycle) } else { 0.0 };
        self.player.playing = false;
    }

    /// Whether presentation mode is on.
    pub fn is_presenting(&self) -> bool {
        self.present.is_some()
    }

    /// Whether a video export is running.
    pub fn is_exporting_video(&self) -> bool {
        self.video.is_some()
    }

    /// The frame statistics' closing line.
    pub fn frame_stats_line(&self) -> String {
        self.stats.final_line()
    }

    // ----- per-frame logic ---------------------------------------------------------

    /// Reachability and validation of the current state (recomputed after edits).
    fn refresh_checks(&mut self) {
        let state = self.doc.state();
        if self.checks.0 == state {
            return;
        }
        let cell = self.doc.cell();
        let unreachable = (0..cell.targets.len()).map(|t| !(0..cell.robots.len()).any(|r| cell.targets[t].allows(&cell.robots[r].name) && cell.reach(r, t).is_reachable())).collect();
        self.checks = (state, unreachable, cell.validate());
    }

    fn shortcuts(&mut self, ctx: &egui::Context) {
        let typing = ctx.egui_wants_keyboard_input();
        let cycle = self.displayed().and_then(|s| s.timeline.as_ref()).map_or(0.0, |t| t.cycle);
        let running = self.run.is_some();
        let cmd = Modifiers::COMMAND;
        let shift_cmd = Modifiers::COMMAND | Modifiers::SHIFT;
        ctx.input_mut(|i| {
            // Longer combinations first: Ctrl+Z also matches Ctrl+Shift+Z logically.
            if i.consume_shortcut(&KeyboardShortcut::new(shift_cmd, Key::S)) {
                self.cmds.push(Command::SaveAs);
            }
            if i.consume_shortcut(&KeyboardShortcut::new(cmd, Key::S)) {
                self.cmds.push(Command::Save);
            }
            if i.consume_shortcut(&KeyboardShortcut::new(cmd, Key::O)) {
                self.cmds.push(Command::Open);
            }
            if i.consume_shortcut(&KeyboardShortcut::new(Modifiers::NONE, Key::F5)) {
                self.cmds.push(if running { Command::Stop } else { Command::Run });
            }
            if typing {
                return;
            }
            if i.consume_shortcut(&KeyboardShortcut::new(shift_cmd, Key::Z)) || i.consume_shortcut(&KeyboardShortcut::new(cmd, Key::Y)) {
                self.cmds.push(Command::Redo);
            }
            if i.consume_shortcut(&KeyboardShortcut::new(cmd, Key::Z)) {
                self.cmds.push(Command::Undo);
            }
            if i.consume_shortcut(&KeyboardShortcut::new(Modifiers::NONE, Key::Space)) {
                self.player.toggle(cycle);
            }
            if i.consume_shortcut(&KeyboardShortcut::new(Modifiers::NONE, Key::F11)) {
                self.cmds.push(Command::Present);
            }
        });
        if typing {
            return;
        }
        if let Some(Selection::Target(i)) = self.st.selection {
            if i < self.doc.cell().targets.len() {
                if ctx.input_mut(|inp| inp.consume_shortcut(&KeyboardShortcut::new(cmd, Key::D))) {
                    panels::targets::duplicate(&mut self.doc, &mut self.st, i);
                } else if ctx.input_mut(|inp| inp.consume_key(Modifiers::NONE, Key::Delete)) {
                    panels::targets::delete(&mut self.doc, &mut self.st, i);
                }
            }
        }
    }

    /// The solution the view, the Gantt chart and playback show: the live best while
    /// running, else the finished one.
    fn displayed(&self) -> Option<&Shown> {
        self.run.as_ref().and_then(|r| r.live.as_ref()).or(self.shown.as_ref())
    }

    fn displayed_stale(&self) -> bool {
        self.displayed().is_some_and(|s| s.state != self.doc.state())
    }

    fn roadmaps(&self) -> &[Option<RoadmapShow>] {
        match &self.run {
            Some(r) if !r.roadmaps.is_empty() => &r.roadmaps,
            _ => self.shown.as_ref().map_or(&[], |s| &s.roadmaps),
        }
    }

    fn advance_clock(&mut self, ctx: &egui::Context) {
        let cycle = self.displayed().and_then(|s| s.timeline.as_ref()).map_or(0.0, |t| t.cycle);
        if self.player.playing {
            let dt = ctx.input(|i| i.stable_dt).min(0.1) as f64;
            self.player.advance(dt, cycle);
            ctx.request_repaint();
        }
        if self.player.time > cycle {
            self.player.time = cycle;
        }
    }

    fn window_title(&mut self, ctx: &egui::Context) {
        let t = self.title();
        if t != self.title_sent {
            ctx.send_viewport_cmd(egui::ViewportCommand::Title(t.clone()));
            self.title_sent = t;
        }
    }

    fn close_request(&mut self, ctx: &egui::Context) {
        if ctx.input(|i| i.viewport().close_requested()) && !self.quit_allowed {
            if self.doc.is_dirty() {
                ctx.send_viewport_cmd(egui::ViewportCommand::CancelClose);
                self.modal = Some(Modal::Unsaved(Pending::Quit));
            } else if let Some(run) = &self.run {
                run.worker.cancel();
            }
        }
    }

    fn editor(&mut self, ui: &mut Ui) {
        ui.horizontal(|ui| {
            for (tab, name) in [(LeftTab::Targets, "Targets"), (LeftTab::Robots, "Robots"), (LeftTab::Obstacles, "Obstacles"), (LeftTab::Settings, "Settings")] {
                ui.selectable_value(&mut self.st.left_tab, tab, name);
            }
        });
        ui.separator();
        match self.st.left_tab {
            LeftTab::Targets => panels::targets::show(ui, &mut self.doc, &mut self.st, &self.checks.1),
            LeftTab::Robots => panels::robots::show(ui, &mut self.doc, &mut self.st),
            LeftTab::Obstacles => panels::obstacles::show(ui, &mut self.doc, &mut self.st),
            LeftTab::Settings => panels::settings::show(ui, &mut self.doc, &mut self.st),
        }
        self.st.scroll_to = None;
    }

    fn results(&mut self, ui: &mut Ui) {
        ui.heading("Results");
        let live = self.run.as_ref().is_some_and(|r| r.live.is_some());
        let stale = self.displayed_stale();
        let mut cmds = Vec::new();
        egui::ScrollArea::vertical().id_salt("results").show(ui, |ui| {
            panels::results::show(ui, self.doc.cell(), self.displayed(), live, stale, self.video.is_some(), &mut cmds);
            if let Some(v) = &self.video {
                if v.ui(ui) {
                    v.cancel();
                }
            }
        });
        self.cmds.extend(cmds);
    }

    fn bottom(&mut self, ui: &mut Ui) {
        // Fill the panel (it would shrink to its content otherwise).
        ui.set_min_height(ui.available_height());
        self.playback_bar(ui);
        ui.separator();
        ui.horizontal(|ui| {
            for (tab, name) in [(BottomTab::Gantt, "Gantt"), (BottomTab::Convergence, "Convergence"), (BottomTab::Roadmap, "Roadmap")] {
                ui.selectable_value(&mut self.st.bottom_tab, tab, name);
            }
        });
        let h = (ui.available_height() - 24.0).max(60.0);
        match self.st.bottom_tab {
            BottomTab::Gantt => {
                let time = self.player.time;
                let cell = self.doc.cell();
                let scrub = match self.displayed() {
                    Some(Shown { timeline: Some(tl), solution, .. }) => plots::gantt(ui, cell, tl, solution, time, h),
                    Some(_) => {
                        ui.weak("The solution no longer fits the cell (robots or targets changed): run again.");
                        None
                    }
                    None => {
                        ui.weak("Run the optimiser to see each robot's cycle: motions, process times and idle time.");
                        None
                    }
                };
                if let Some(t) = scrub {
                    self.player.time = t;
                }
            }
            BottomTab::Convergence => plots::convergence(ui, &self.samples, h - 20.0),
            BottomTab::Roadmap => self.roadmap_tab(ui, h),
        }
    }

    fn roadmap_tab(&mut self, ui: &mut Ui, h: f32) {
        let cell = self.doc.cell();
        let n = cell.robots.len();
        if n == 0 {
            return;
        }
        self.st.roadmap_robot = self.st.roadmap_robot.min(n - 1);
        ui.horizontal(|ui| {
            ui.label("Robot");
            let combo = egui::ComboBox::from_id_salt("roadmap robot").selected_text(&cell.robots[self.st.roadmap_robot].name).show_ui(ui, |ui| {
                for (i, r) in cell.robots.iter().enumerate() {
                    ui.selectable_value(&mut self.st.roadmap_robot, i, &r.name);
                }
            });
            fields::name(&combo.response, egui::Role::ComboBox, "roadmap robot");
            ui.label("joints");
            for (k, which) in [(0, "x"), (1, "y")] {
                let cur = if k == 0 { &mut self.st.roadmap_joints.0 } else { &mut self.st.roadmap_joints.1 };
                let combo = egui::ComboBox::from_id_salt(("roadmap joint", which)).selected_text(format!("J{}", *cur + 1)).width(50.0).show_ui(ui, |ui| {
                    for j in 0..6 {
                        ui.selectable_value(cur, j, format!("J{}", j + 1));
                    }
                });
                fields::name(&combo.response, egui::Role::ComboBox, &format!("roadmap joint {which}"));
            }
            ui.checkbox(&mut self.st.layers.roadmap, "show in 3D view");
        });
        let robot = self.st.roadmap_robot;
        let map = self.roadmaps().get(robot).and_then(|m| m.as_ref());
        let path: Option<Vec<Joints>> = self.displayed().and_then(|s| s.solution.robots.get(robot)).map(|r| r.path.iter().map(|p| p.joints).collect());
        match map {
            Some(m) => plots::roadmap(ui, self.doc.cell(), &m.data, path.as_deref(), self.st.roadmap_joints, h - 50.0),
            None => {
                ui.weak("No roadmap yet: run the optimiser with path planning on (Settings) to build one per robot.");
            }
        }
    }

    fn view(&mut self, ui: &mut Ui) {
        let cell = self.doc.cell();
        let shown = self.run.as_ref().and_then(|r| r.live.as_ref()).or(self.shown.as_ref());
        let stale = shown.is_some_and(|s| s.state != self.doc.state());
        // Tours of a solution that no longer fits the cell are not drawn.
        let solution = shown.filter(|s| s.timeline.is_some()).map(|s| &s.solution);
        let poses: Vec<Joints> = match shown.and_then(|s| s.timeline.as_ref()) {
            Some(tl) if !stale => tl.poses(self.player.time),
            _ => cell.robots.iter().map(|r| r.home).collect(),
        };
        let roadmaps = match &self.run {
            Some(r) if !r.roadmaps.is_empty() => &r.roadmaps,
            _ => self.shown.as_ref().map_or(&[][..], |s| &s.roadmaps[..]),
        };
        let roadmap = roadmaps.get(self.st.roadmap_robot).and_then(|m| m.as_ref()).map(|m| &m.view);
        let content = {
            use std::hash::{Hash, Hasher};
            let mut h = std::collections::hash_map::DefaultHasher::new();
            (self.doc.state(), self.generation).hash(&mut h);
            h.finish()
        };
        if self.opts.orbit || self.present.is_some_and(|p| p.orbit) {
            self.viewport.camera.orbit(0.5, 0.0);
            ui.ctx().request_repaint();
        }
        // Presenting: the tool paths so far and the welded targets, as in a film.
        let progress = match (self.present, shown.and_then(|s| s.timeline.as_ref())) {
            (Some(_), Some(tl)) if !stale => Some(crate::record::progress_at(cell, tl, self.player.time)),
            _ => None,
        };
        // A played plan whose robots meet shows the touching bodies (an `off` plan).
        let touching = match solution {
            Some(_) if !stale => Some(self.interference.at(cell, self.doc.state(), &poses)),
            _ => None,
        };
        let input = ViewInput { solution, poses: &poses, roadmap, stale, content, live: self.run.is_some(), progress: progress.as_ref(), contacts: touching.map(|t| &t.bodies[..]) };
        let before = self.st.selection;
        self.viewport.show(ui, &mut self.doc, &mut self.st, &input);
        // A pick in the view brings its editor up.
        if self.st.selection != before {
            if let Some(sel) = self.st.selection {
                self.st.left_tab = match sel {
                    Selection::Target(_) => LeftTab::Targets,
                    Selection::Robot(_) => LeftTab::Robots,
                    Selection::Obstacle(_) => LeftTab::Obstacles,
                };
                self.st.scroll_to = Some(sel);
            }
        }
    }
}

impl eframe::App for TaktApp {
    /// The panels are not filled (see `TaktApp::panel_frame`): the window is cleared
    /// to their colour.
    fn clear_color(&self, visuals: &egui::Visuals) -> [f32; 4] {
        visuals.panel_fill.to_normalized_gamma_f32()
    }

    fn logic(&mut self, ctx: &egui::Context, _frame: &mut eframe::Frame) {
        TaktApp::logic(self, ctx);
    }

    fn ui(&mut self, ui: &mut Ui, _frame: &mut eframe::Frame) {
        self.show(ui);
    }

    fn on_exit(&mut self) {
        if let Some(r) = &self.run {
            r.worker.cancel();
        }
        if self.opts.frame_stats {
            eprintln!("{}", self.stats.final_line());
        }
    }
}

/// Opens the app window on `doc` (blocking until it closes).
pub fn run(doc: Document, opts: AppOptions) -> Result<(), String> {
    let size = opts.window_size.unwrap_or([1600.0, 1000.0]);
    let native = eframe::NativeOptions {
        viewport: egui::ViewportBuilder::default().with_title("takt").with_app_id("takt").with_inner_size(size).with_min_inner_size([640.0, 480.0]),
        renderer: eframe::Renderer::Wgpu,
        // No gradients to dither; saves a little per pixel on CPU renderers.
        dithering: false,
        ..Default::default()
    };
    let holder: Arc<Mutex<Option<Document>>> = Arc::new(Mutex::new(Some(doc)));
    let opts_holder = Arc::new(Mutex::new(Some(opts)));
    eframe::run_native(
        "takt",
        native,
        Box::new(move |cc| {
            let doc = holder.lock().unwrap_or_else(|e| e.into_inner()).take().ok_or("app created twice")?;
            let opts = opts_holder.lock().unwrap_or_else(|e| e.into_inner()).take().unwrap_or_default();
            Ok(Box::new(TaktApp::new(cc.wgpu_render_state.as_ref(), doc, opts)))
        }),
    )
    .map_err(|e| e.to_string())
}

/// The document `takt gui` opens: the file, or the built-in default demo.
pub fn initial_document(path: Option<&Path>) -> Result<Document, CellError> {
    match path {
        Some(p) => Document::open(p),
        None => Ok(Document::new(crate::cell::demo::load(crate::cell::demo::DEFAULT)?, None)),
    }
}
