//! The modal dialogs (errors, unsaved changes), the file dialog's frame, and the
//! `--screenshot` capture.

use super::*;

impl TaktApp {
    pub(super) fn dialogs(&mut self, ctx: &egui::Context) {
        if let Some(d) = &mut self.file_dialog {
            match d.show(ctx) {
                DialogResult::Open => {}
                DialogResult::Cancelled => self.file_dialog = None,
                DialogResult::Chosen(path) => {
                    let purpose = d.purpose;
                    self.file_dialog = None;
                    self.dialog_chosen(purpose, &path);
                }
            }
        }
        enum Answer {
            Close,
            Discard(Pending),
            Save(Pending),
        }
        let mut answer = None;
        match &self.modal {
            Some(Modal::Error { title, lines }) => {
                let r = egui::Modal::new(egui::Id::unique("takt-error")).show(ctx, |ui| {
                    ui.set_max_width(640.0);
                    ui.heading(RichText::new(title).color(panels::ERROR));
                    egui::ScrollArea::vertical().max_height(320.0).show(ui, |ui| {
                        for l in lines {
                            ui.label(RichText::new(l).monospace());
                        }
                    });
                    ui.add_space(6.0);
                    if ui.button("OK").clicked() {
                        answer = Some(Answer::Close);
                    }
                });
                if r.should_close() {
                    answer = Some(Answer::Close);
                }
            }
            Some(Modal::Unsaved(p)) => {
                let title = self.doc.title();
                let r = egui::Modal::new(egui::Id::unique("takt-unsaved")).show(ctx, |ui| {
                    ui.heading("Unsaved changes");
                    ui.label(format!("{title} has changes that are not saved."));
                    ui.horizontal(|ui| {
                        if ui.button("Save").clicked() {
                            answer = Some(Answer::Save(p.clone()));
                        }
                        if ui.button("Discard changes").clicked() {
                            answer = Some(Answer::Discard(p.clone()));
                        }
                        if ui.button("Cancel").clicked() {
                            answer = Some(Answer::Close);
                        }
                    });
                });
                if r.should_close() && answer.is_none() {
                    answer = Some(Answer::Close);
                }
            }
            None => {}
        }
        if answer.is_some() {
            ctx.request_repaint();
        }
        match answer {
            None => {}
            Some(Answer::Close) => self.modal = None,
            Some(Answer::Discard(p)) => {
                self.modal = None;
                self.proceed(p, ctx);
            }
            Some(Answer::Save(p)) => {
                self.modal = None;
                match self.doc.path().map(Path::to_path_buf) {
                    // A failed save shows its error instead of going on.
                    Some(path) => {
                        if self.save_to(&path) {
                            self.proceed(p, ctx);
                        }
                    }
                    None => self.cmds.push(Command::SaveAs),
                }
            }
        }
    }

    pub(super) fn screenshot(&mut self, ctx: &egui::Context) {
        let Some(path) = self.opts.screenshot.clone() else { return };
        let busy = self.run.is_some() || (self.opts.run_on_start && self.frames < 3) || self.viewport.reduced();
        match &mut self.shot {
            Some(Shot::Waiting { frames }) => {
                if busy {
                    *frames = 0;
                } else {
                    *frames += 1;
                }
                ctx.request_repaint();
                if *frames >= 10 {
                    let slot = Arc::new(Mutex::new(None));
                    let s2 = slot.clone();
                    let c2 = ctx.clone();
                    ctx.request_screenshot(move |img| {
                        *s2.lock().unwrap_or_else(|e| e.into_inner()) = Some(img);
                        c2.request_repaint();
                    });
                    self.shot = Some(Shot::Requested(slot));
                }
            }
            Some(Shot::Requested(slot)) => {
                let img = slot.lock().unwrap_or_else(|e| e.into_inner()).take();
                ctx.request_repaint_after(Duration::from_millis(50));
                if let Some(img) = img {
                    match save_png(&img, &path) {
                        Ok(()) => eprintln!("takt: wrote {}", path.display()),
                        Err(e) => eprintln!("takt: {}: {e}", path.display()),
                    }
                    self.shot = Some(Shot::Done);
                    self.quit_allowed = true;
                    ctx.send_viewport_cmd(egui::ViewportCommand::Close);
                }
            }
            _ => {}
        }
    }

    // ----- commands ---------------------------------------------------------------
}

/// Writes an egui image as PNG.
pub(super) fn save_png(img: &egui::ColorImage, path: &Path) -> Result<(), String> {
    let [w, h] = img.size;
    let bytes: Vec<u8> = img.pixels.iter().flat_map(|c| c.to_array()).collect();
    let buf = image::RgbaImage::from_raw(w as u32, h as u32, bytes).ok_or("bad image size")?;
    let tmp = path.with_extension("png.tmp");
    buf.save_with_format(&tmp, image::ImageFormat::Png).map_err(|e| e.to_string())?;
    std::fs::rename(&tmp, path).map_err(|e| e.to_string())
}
