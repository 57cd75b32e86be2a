//! "Export video…": films the shown solution on a background thread with the code of
//! `takt record` (its own headless device, the default film options), with progress
//! and cancel in the results panel.

use crate::cell::Cell;
use crate::record::{record_to_file, Film, FilmOptions, FILM_SAMPLES};
use crate::render::headless::Headless;
use crate::solution::Solution;
use egui::Ui;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::Arc;
use std::thread::JoinHandle;

/// A film being made.
pub struct VideoExport {
    path: PathBuf,
    done: Arc<AtomicUsize>,
    total: Arc<AtomicUsize>,
    cancel: Arc<AtomicBool>,
    job: Option<JoinHandle<Result<Option<crate::record::Recorded>, String>>>,
}

impl VideoExport {
    /// Starts filming `solution` of `cell` into `path` (.mp4 or .gif).
    pub fn start(cell: Cell, solution: Solution, path: &Path) -> VideoExport {
        let (done, total, cancel) = (Arc::new(AtomicUsize::new(0)), Arc::new(AtomicUsize::new(0)), Arc::new(AtomicBool::new(false)));
        let (d, n, c, out) = (done.clone(), total.clone(), cancel.clone(), path.to_path_buf());
        let job = std::thread::Builder::new()
            .name("takt video".into())
            .spawn(move || {
                let film = Film::new(&cell, &solution, FilmOptions::default())?;
                let mut gpu = Headless::with_samples(FILM_SAMPLES).map_err(|e| e.to_string())?;
                record_to_file(&film, &mut gpu, &out, &mut |k, frames| {
                    d.store(k, Ordering::Relaxed);
                    n.store(frames, Ordering::Relaxed);
                    !c.load(Ordering::Relaxed)
                })
            })
            .ok();
        VideoExport { path: path.to_path_buf(), done, total, cancel, job }
    }

    /// Asks the job to stop after the frame it is on (no file is written).
    pub fn cancel(&self) {
        self.cancel.store(true, Ordering::Relaxed);
    }

    /// The outcome once the job has ended: the line for the results panel.
    pub fn poll(&mut self) -> Option<Result<String, String>> {
        if self.job.as_ref().is_some_and(|j| !j.is_finished()) {
            return None;
        }
        let outcome = match self.job.take().map(JoinHandle::join) {
            None => Err("cannot start the video thread".to_string()),
            Some(Err(_)) => Err("the video export stopped unexpectedly".to_string()),
            Some(Ok(Err(e))) => Err(format!("video not saved: {e}")),
            Some(Ok(Ok(None))) => Err("video export cancelled (no file written)".to_string()),
            Some(Ok(Ok(Some(done)))) => Ok(format!("exported the video to {} ({:.1} MB)", self.path.display(), done.bytes as f64 / 1e6)),
        };
        Some(outcome)
    }

    /// Progress bar and Cancel button; returns true when Cancel was clicked.
    pub fn ui(&self, ui: &mut Ui) -> bool {
        let (k, n) = (self.done.load(Ordering::Relaxed), self.total.load(Ordering::Relaxed));
        let mut cancel = false;
        ui.horizontal(|ui| {
            let frac = if n > 0 { k as f32 / n as f32 } else { 0.0 };
            let name = self.path.file_name().map_or_else(String::new, |f| f.to_string_lossy().into_owned());
            ui.add(egui::ProgressBar::new(frac).desired_width(180.0).text(format!("🎬 {name}: frame {k}/{n}")));
            cancel = ui.button("Cancel").clicked();
        });
        cancel
    }
}
