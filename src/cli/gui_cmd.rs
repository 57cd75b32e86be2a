//! `takt gui [CELL]` (and `takt` alone): the desktop app on a cell file or the built-in
//! default demo. Without a display it says so and names the headless commands (exit 1).

use super::CliError;
use std::path::PathBuf;

/// The `takt gui` arguments.
#[derive(Debug, Default, clap::Args)]
pub struct GuiArgs {
    /// The cell file to open (default: the built-in demo p4, 50 welds and 6 robots).
    pub cell: Option<PathBuf>,
    /// Open a built-in demo cell instead (p1, p2, p3, p4, panel245, shared2).
    #[arg(long, conflicts_with = "cell")]
    pub demo: Option<String>,
    /// Press Run as soon as the window is up.
    #[arg(long)]
    pub run: bool,
    /// Save a PNG of the whole window once it has settled (after the run with --run), then quit.
    #[arg(long, value_name = "PNG")]
    pub screenshot: Option<PathBuf>,
    /// Print frame-time statistics to stderr once a second (the app repaints continuously).
    #[arg(long)]
    pub frame_stats: bool,
    /// Turn the camera continuously (with --frame-stats: frame times while the view is
    /// re-rendered every frame, as when orbiting).
    #[arg(long)]
    pub orbit: bool,
    /// Quit after this many seconds.
    #[arg(long, value_name = "SECONDS")]
    pub quit_after: Option<f64>,
    /// Window size in points, WIDTHxHEIGHT (default 1600x1000).
    #[arg(long, value_name = "WxH")]
    pub size: Option<String>,
}

/// What to run instead when there is no display.
const HEADLESS: &str = "headless commands: `takt solve CELL --out SOL`, `takt render CELL --solution SOL --out PNG`, `takt check CELL SOL`, `takt export CELL SOL --format fanuc-ls --out DIR`; or start the app under a virtual display: `xvfb-run -a takt gui`";

/// Runs `takt gui`.
pub fn run(a: GuiArgs) -> Result<(), CliError> {
    if let Some(s) = a.quit_after {
        if !s.is_finite() || s <= 0.0 {
            return Err(CliError::bad_input(format!("--quit-after: {s} must be a positive number")));
        }
    }
    let size = crate::render::headless::parse_size(a.size.as_deref().unwrap_or("1600x1000")).map_err(|e| CliError::bad_input(format!("--size: {e}")))?;
    let doc = match (&a.cell, &a.demo) {
        (_, Some(name)) => crate::cell::demo::load(name).map(|c| crate::app::Document::new(c, None)),
        (path, None) => crate::app::initial_document(path.as_deref()),
    }
    .map_err(|e| CliError::bad_input(e.to_string()))?;
    if !has_display() {
        return Err(CliError::failed(format!("no display to open the desktop app on (neither DISPLAY nor WAYLAND_DISPLAY is set); {HEADLESS}")));
    }
    let opts = crate::app::AppOptions {
        screenshot: a.screenshot,
        frame_stats: a.frame_stats,
        orbit: a.orbit,
        run_on_start: a.run,
        quit_after: a.quit_after,
        window_size: Some([size[0] as f32, size[1] as f32]),
        recent: None,
        painted_background: false,
        // TAKT_PAINTER=egui: egui's own painter on a CPU renderer too (for comparisons).
        egui_painter: std::env::var("TAKT_PAINTER").is_ok_and(|v| v == "egui"),
    };
    crate::app::run(doc, opts).map_err(|e| CliError::failed(format!("the desktop app could not open a window ({e}); {HEADLESS}")))
}

/// True when a window can be opened: always off Linux/BSD, else when an X11 or Wayland
/// display is named.
fn has_display() -> bool {
    if !cfg!(all(unix, not(target_os = "macos"))) {
        return true;
    }
    let set = |v: &str| std::env::var_os(v).is_some_and(|s| !s.is_empty());
    set("DISPLAY") || set("WAYLAND_DISPLAY")
}
