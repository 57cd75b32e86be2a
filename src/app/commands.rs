//! What the panels and shortcuts ask for, run after the UI pass: opening, saving, importing,
//! exporting, undo, running; the unsaved-changes guard; what a file dialog's choice does.

use super::*;

impl TaktApp {
    pub(super) fn run_commands(&mut self, ctx: &egui::Context) {
        let cmds = std::mem::take(&mut self.cmds);
        if !cmds.is_empty() {
            // What they open or change shows in the next frame.
            ctx.request_repaint();
        }
        for c in cmds {
            match c {
                Command::Open => self.guarded(Pending::Open, ctx),
                Command::OpenPath(p) => self.guarded(Pending::OpenPath(p), ctx),
                Command::OpenDemo(n) => self.guarded(Pending::OpenDemo(n), ctx),
                Command::Quit => self.guarded(Pending::Quit, ctx),
                Command::Save => match self.doc.path().map(Path::to_path_buf) {
                    Some(p) => {
                        self.save_to(&p);
                    }
                    None => self.cmds.push(Command::SaveAs),
                },
                Command::SaveAs => {
                    let name = self.doc.path().and_then(|p| p.file_name()).map_or_else(|| format!("{}.cell.json", self.doc.title()), |n| n.to_string_lossy().into_owned());
                    self.file_dialog = Some(FileDialog::near(Purpose::SaveCellAs, self.doc.path(), &name));
                }
                Command::ImportCsv => self.file_dialog = Some(FileDialog::near(Purpose::ImportCsv, self.doc.path(), "")),
                Command::SaveSolution => {
                    let name = format!("{}.solution.json", self.doc.title().trim_end_matches(".cell.json"));
                    self.file_dialog = Some(FileDialog::near(Purpose::SaveSolution, self.doc.path(), &name));
                }
                Command::ExportVideo => {
                    let name = format!("{}.mp4", self.doc.title().trim_end_matches(".cell.json"));
                    self.file_dialog = Some(FileDialog::near(Purpose::SaveVideo, self.doc.path(), &name));
                }
                Command::Present => self.enter_presentation(ctx),
                Command::Export(f) => {
                    self.export_format = Some(f);
                    self.file_dialog = Some(FileDialog::near(Purpose::ExportFolder, self.doc.path(), &format!("programs-{}", f.name())));
                }
                Command::Undo => {
                    if !self.doc.undo() {
                        self.status = "nothing to undo".into();
                    }
                }
                Command::Redo => {
                    if !self.doc.redo() {
                        self.status = "nothing to redo".into();
                    }
                }
                Command::Run => self.start_run(ctx),
                Command::Stop => {
                    if let Some(r) = &self.run {
                        r.worker.cancel();
                        self.status = "stopping…".into();
                    }
                }
            }
        }
    }

    /// Does `p` now, or asks first when there are unsaved changes.
    pub(super) fn guarded(&mut self, p: Pending, ctx: &egui::Context) {
        if self.doc.is_dirty() {
            self.modal = Some(Modal::Unsaved(p));
        } else {
            self.proceed(p, ctx);
        }
    }

    pub(super) fn proceed(&mut self, p: Pending, ctx: &egui::Context) {
        match p {
            Pending::Open => self.file_dialog = Some(FileDialog::near(Purpose::OpenCell, self.doc.path(), "")),
            Pending::OpenPath(path) => self.open(&path),
            Pending::OpenDemo(name) => match crate::cell::demo::load(&name) {
                Ok(cell) => self.replace_document(Document::new(cell, None)),
                Err(e) => self.show_cell_error(&format!("Cannot open the demo {name}"), &e),
            },
            Pending::Quit => {
                self.quit_allowed = true;
                ctx.send_viewport_cmd(egui::ViewportCommand::Close);
            }
        }
    }

    /// Opens a cell file; a malformed one is reported and the current cell kept.
    pub fn open(&mut self, path: &Path) {
        match Document::open(path) {
            Ok(doc) => {
                self.recent.add(path);
                self.replace_document(doc);
                self.status = format!("opened {}", path.display());
            }
            Err(e) => {
                if matches!(e, CellError::Read { .. }) {
                    self.recent.remove(path);
                }
                self.show_cell_error(&format!("Cannot open {}", path.display()), &e);
            }
        }
    }

    pub(super) fn replace_document(&mut self, doc: Document) {
        if let Some(r) = self.run.take() {
            r.worker.cancel();
        }
        self.doc = doc;
        self.shown = None;
        self.samples.clear();
        self.player = Player::default();
        self.st.selection = None;
        self.st.hover = None;
        self.st.roadmap_robot = 0;
        self.viewport.set_view(ViewPreset::Iso);
        self.generation += 1;
    }

    pub(super) fn save_to(&mut self, path: &Path) -> bool {
        match self.doc.save_as(path) {
            Ok(()) => {
                self.recent.add(path);
                self.status = format!("saved {} (previous version kept as .bak)", path.display());
                true
            }
            Err(e) => {
                self.show_cell_error(&format!("Cannot save {}", path.display()), &e);
                false
            }
        }
    }

    pub(super) fn show_cell_error(&mut self, title: &str, e: &CellError) {
        let lines = if e.problems().is_empty() { vec![e.to_string()] } else { e.problems().iter().map(|p| format!("{}: {p}", e.path().display())).collect() };
        self.modal = Some(Modal::Error { title: title.to_string(), lines });
    }

    pub(super) fn dialog_chosen(&mut self, purpose: Purpose, path: &Path) {
        match purpose {
            Purpose::OpenCell => self.open(path),
            Purpose::SaveCellAs => {
                self.save_to(path);
            }
            Purpose::ImportCsv => match crate::cell::csv::read_targets(path).and_then(|t| self.doc.import_targets(t, path)) {
                Ok(n) => self.status = format!("imported {n} targets from {}", path.display()),
                Err(e) => self.show_cell_error(&format!("Cannot import {}", path.display()), &e),
            },
            Purpose::SaveSolution => {
                if let Some(s) = &mut self.shown {
                    s.export_message = Some(match s.solution.save(path) {
                        Ok(()) => format!("exported the solution to {}", path.display()),
                        Err(e) => e.to_string(),
                    });
                }
            }
            Purpose::SaveVideo => {
                if let Some(s) = &self.shown {
                    self.video = Some(video_export::VideoExport::start(self.doc.cell().clone(), s.solution.clone(), path));
                }
            }
            Purpose::ExportFolder => {
                let Some(format) = self.export_format.take() else { return };
                let cell = self.doc.cell();
                if let Some(s) = &mut self.shown {
                    let result = crate::export::export(cell, &s.solution, format, &crate::export::ExportOptions::default()).and_then(|files| crate::export::write_files(path, &files));
                    s.export_message = Some(match result {
                        Ok(written) => format!("exported {} {} file(s) to {}", written.len(), format.name(), path.display()),
                        Err(e) => e.to_string(),
                    });
                }
            }
        }
    }
}
