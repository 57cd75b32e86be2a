//! `takt record CELL SOL --out cycle.mp4|cycle.gif [--size WxH] [--fps N] [--speed X]
//! [--view iso|top|front|side|orbit] [--loops N] [--json]`: a film of the solution's
//! cycle, rendered headless with the app's renderer and encoded without ffmpeg.
//!
//! Exit codes: 2 for bad input (options, unknown format, a solution of another cell);
//! 1 when no graphics adapter can be opened, rendering or encoding fails, or the file
//! cannot be written (written atomically: no partial file, an old one kept).
//! `--json` prints `{"frames", "duration_s", "size", "fps", "bytes", "seconds",
//! "frames_per_second", "render_seconds", "encode_seconds", "adapter", "backend"}`:
//! `frames_per_second` is frames rendered and encoded per wall-clock second, the figure
//! to compare with `fps` (≥ `fps` is faster than real time); `render_seconds` is the
//! rendering thread's time in frames, `encode_seconds` the encoder thread's busy time
//! (the two overlap).

use super::cell_cmd::cell_error;
use super::render_cmd::load_solution_of;
use super::{out, CliError};
use crate::cell::Cell;
use crate::record::encode::Format;
use crate::record::{record_to_file, Film, FilmOptions, View, FILM_SAMPLES};
use crate::render::headless::{parse_size, Headless};
use std::io::{IsTerminal, Write};
use std::path::Path;
use std::time::Instant;

/// What `takt record` was asked for.
pub struct RecordArgs<'a> {
    /// The cell file.
    pub cell: &'a Path,
    /// The solution file.
    pub solution: &'a Path,
    /// The video to write (.mp4 or .gif).
    pub out: &'a Path,
    /// `WxH`.
    pub size: &'a str,
    /// Frames per second.
    pub fps: u32,
    /// Cycle seconds per video second.
    pub speed: f64,
    /// iso, top, front, side or orbit.
    pub view: &'a str,
    /// Times the cycle is shown.
    pub loops: u32,
    /// Print the figures as JSON.
    pub json: bool,
}

/// Runs `takt record`.
pub fn run(a: &RecordArgs<'_>) -> Result<(), CliError> {
    let size = parse_size(a.size).map_err(|e| CliError::bad_input(format!("--size: {e}")))?;
    let view: View = a.view.parse().map_err(|e: String| CliError::bad_input(format!("--view: {e}")))?;
    let format = Format::from_path(a.out).map_err(|e| CliError::bad_input(format!("--out: {e}")))?;
    let options = FilmOptions { size, fps: a.fps, speed: a.speed, view, loops: a.loops };
    options.check().map_err(CliError::bad_input)?;
    format.check(size, a.fps).map_err(|e| CliError::bad_input(format!("--size/--fps: {e}")))?;
    crate::atomic::check_output(a.out, &[a.cell, a.solution]).map_err(|e| CliError::bad_input(format!("--out: {e}")))?;
    let cell = Cell::load(a.cell).map_err(cell_error)?;
    let solution = load_solution_of(&cell, a.cell, a.solution)?;
    let film = Film::new(&cell, &solution, options).map_err(|e| CliError::bad_input(format!("{}: {e}", a.solution.display())))?;
    let mut gpu = Headless::with_samples(FILM_SAMPLES).map_err(|e| CliError::failed(e.to_string()))?;

    let started = Instant::now();
    let show = std::io::stderr().is_terminal() && !a.json;
    let mut last_drawn = Instant::now();
    let mut bar = |done: usize, total: usize| {
        if show && (done == total || last_drawn.elapsed().as_millis() >= 200) {
            last_drawn = Instant::now();
            let filled = done * 30 / total.max(1);
            let rate = done as f64 / started.elapsed().as_secs_f64().max(1e-9);
            let mut e = std::io::stderr().lock();
            let _ = write!(e, "\r[{}{}] frame {done}/{total}  {rate:.1} frames/s   ", "#".repeat(filled), " ".repeat(30 - filled));
            let _ = e.flush();
        }
        true
    };
    let recorded = record_to_file(&film, &mut gpu, a.out, &mut bar).map_err(CliError::failed)?.ok_or_else(|| CliError::failed("cancelled"))?;
    let bytes = recorded.bytes;
    let seconds = started.elapsed().as_secs_f64();
    if show {
        eprintln!();
    }
    let frames = film.frames();
    let rate = frames as f64 / seconds.max(1e-9);
    if a.json {
        out(&serde_json::json!({
            "frames": frames,
            "duration_s": film.duration(),
            "size": size,
            "fps": a.fps,
            "bytes": bytes,
            "seconds": seconds,
            "frames_per_second": rate,
            "render_seconds": recorded.render_seconds,
            "encode_seconds": recorded.encode_seconds,
            "adapter": gpu.adapter.name,
            "backend": gpu.adapter.backend.to_string(),
        })
        .to_string());
    } else {
        eprintln!(
            "{}: {frames} frames, {:.2} s of video ({}x{} at {} fps, cycle {:.2} s ×{} loops at ×{} speed), {:.1} MB; {rate:.1} frames/s rendered and encoded ({:.1}× real time) on {}",
            a.out.display(),
            film.duration(),
            size[0],
            size[1],
            a.fps,
            film.timeline().cycle,
            a.loops,
            a.speed,
            bytes as f64 / 1e6,
            rate / a.fps as f64,
            gpu.adapter.name
        );
    }
    Ok(())
}
