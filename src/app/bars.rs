//! The menu bar (File, Edit, View, the run controls), the status bar and the playback bar.

use super::*;

impl TaktApp {
    pub(super) fn top_bar(&mut self, ui: &mut Ui) {
        egui::MenuBar::new().ui(ui, |ui| {
            ui.menu_button("File", |ui| self.file_menu(ui));
            ui.menu_button("Edit", |ui| {
                let undo = self.doc.undo_label().map(|l| format!("Undo {l}"));
                if ui.add_enabled(undo.is_some(), egui::Button::new(undo.unwrap_or_else(|| "Undo".into())).shortcut_text("Ctrl+Z")).clicked() {
                    self.cmds.push(Command::Undo);
                }
                let redo = self.doc.redo_label().map(|l| format!("Redo {l}"));
                if ui.add_enabled(redo.is_some(), egui::Button::new(redo.unwrap_or_else(|| "Redo".into())).shortcut_text("Ctrl+Shift+Z")).clicked() {
                    self.cmds.push(Command::Redo);
                }
                ui.separator();
                if ui.button("Add target").clicked() {
                    let near = match self.st.selection {
                        Some(Selection::Target(i)) => Some(i),
                        _ => None,
                    };
                    panels::targets::add(&mut self.doc, &mut self.st, near);
                }
            });
            ui.menu_button("View", |ui| {
                for v in ViewPreset::ALL {
                    if ui.button(format!("{} view", v.name())).clicked() {
                        self.viewport.set_view(v);
                    }
                }
                if ui.button("Fit (F)").clicked() {
                    self.viewport.fit();
                }
                ui.separator();
                if ui.add(egui::Button::new("Present").shortcut_text("F11")).clicked() {
                    self.cmds.push(Command::Present);
                }
            });
            ui.separator();
            self.run_bar(ui);
        });
    }

    pub(super) fn file_menu(&mut self, ui: &mut Ui) {
        if ui.add(egui::Button::new("Open…").shortcut_text("Ctrl+O")).clicked() {
            self.cmds.push(Command::Open);
        }
        ui.menu_button("Open demo", |ui| {
            for name in crate::cell::demo::names() {
                let desc = crate::cell::demo::description(name).unwrap_or_default();
                if ui.button(*name).on_hover_text(desc).clicked() {
                    self.cmds.push(Command::OpenDemo(name.to_string()));
                }
            }
        });
        ui.menu_button("Recent", |ui| {
            if self.recent.files.is_empty() {
                ui.weak("(none)");
            }
            for f in self.recent.files.clone() {
                if ui.button(f.display().to_string()).clicked() {
                    self.cmds.push(Command::OpenPath(f));
                }
            }
        });
        ui.separator();
        if ui.add(egui::Button::new("Save").shortcut_text("Ctrl+S")).clicked() {
            self.cmds.push(Command::Save);
        }
        if ui.add(egui::Button::new("Save as…").shortcut_text("Ctrl+Shift+S")).clicked() {
            self.cmds.push(Command::SaveAs);
        }
        if ui.button("Import targets from CSV…").clicked() {
            self.cmds.push(Command::ImportCsv);
        }
        ui.separator();
        if ui.button("Quit").clicked() {
            self.cmds.push(Command::Quit);
        }
    }

    pub(super) fn run_bar(&mut self, ui: &mut Ui) {
        match &self.run {
            None => {
                if ui.button(RichText::new("▶ Run").strong()).on_hover_text("Optimise the cell (F5)").clicked() {
                    self.cmds.push(Command::Run);
                }
                let s = self.doc.cell().settings;
                ui.label(RichText::new(format!("α {} β {} · {} s · {}{}", s.alpha, s.beta, s.seconds, self.st.solver.name(), if self.st.plan_paths { " + paths" } else { "" })).weak());
            }
            Some(r) => {
                if ui.button(RichText::new("■ Stop").strong()).on_hover_text("Stop and keep the best so far (F5)").clicked() {
                    self.cmds.push(Command::Stop);
                }
                let limit = self.doc.cell().settings.seconds.max(1e-3);
                let frac = (r.seconds / limit).clamp(0.0, 1.0) as f32;
                ui.add(egui::ProgressBar::new(frac).desired_width(140.0).text(format!("{:.1} / {:.0} s", r.seconds, limit)));
                ui.spinner();
                ui.label(&r.stage);
                if let Some(s) = self.samples.last() {
                    ui.label(RichText::new(format!("best {:.4} · cycle {:.3} s", s.objective, s.cycle_time)).strong());
                }
            }
        }
    }

    pub(super) fn status_bar(&mut self, ui: &mut Ui) {
        ui.horizontal(|ui| {
            match self.doc.path() {
                Some(p) => ui.label(p.display().to_string()),
                None => ui.label(format!("{} (built-in, not saved)", self.doc.cell().name)),
            };
            if self.doc.is_dirty() {
                ui.label(RichText::new("• unsaved").color(panels::WARN));
            }
            let problems = &self.checks.2;
            if problems.is_empty() {
                ui.label(RichText::new("✔ valid").color(Color32::from_rgb(110, 200, 110)));
            } else {
                let text: Vec<String> = problems.iter().map(|p| p.to_string()).collect();
                ui.label(RichText::new(format!("✖ {} problem(s)", problems.len())).color(panels::ERROR)).on_hover_text(text.join("\n"));
            }
            if !self.status.is_empty() {
                ui.separator();
                ui.label(&self.status);
            }
            ui.with_layout(egui::Layout::right_to_left(egui::Align::Center), |ui| {
                // Machine-dependent figures only on hover, so screenshots compare.
                let info = format!("renderer: {}, MSAA {}×\nUI time: {:.1} ms per frame", self.adapter, self.viewport.samples, self.stats.last_ui_mean());
                ui.label(RichText::new("renderer info").weak()).on_hover_text(info);
            });
        });
    }

    pub(super) fn playback_bar(&mut self, ui: &mut Ui) {
        let cycle = self.displayed().and_then(|s| s.timeline.as_ref()).map_or(0.0, |t| t.cycle);
        ui.add_enabled_ui(cycle > 0.0, |ui| {
            ui.horizontal(|ui| {
                if ui.button("⏮").on_hover_text("To the start").clicked() {
                    self.player.time = 0.0;
                }
                let label = if self.player.playing { "⏸ Pause" } else { "▶ Play" };
                if ui.button(label).on_hover_text("Play the cycle (Space)").clicked() {
                    self.player.toggle(cycle);
                }
                let mut t = self.player.time;
                let w = (ui.available_width() - 330.0).max(60.0);
                ui.spacing_mut().slider_width = w;
                let r = ui.add(egui::Slider::new(&mut t, 0.0..=cycle.max(1e-6)).show_value(false));
                fields::name(&r, egui::Role::Slider, "playback time");
                if r.changed() {
                    self.player.time = t;
                }
                ui.label(RichText::new(format!("{:6.3} / {:.3} s", self.player.time, cycle)).monospace());
                let combo = egui::ComboBox::from_id_salt("speed").selected_text(format!("{}×", self.player.speed)).width(60.0).show_ui(ui, |ui| {
                    for s in SPEEDS {
                        ui.selectable_value(&mut self.player.speed, s, format!("{s}×"));
                    }
                });
                fields::name(&combo.response, egui::Role::ComboBox, "playback speed");
                ui.checkbox(&mut self.player.looping, "loop");
            });
        });
        // Who holds which interlock zone at the scrubbed time.
        let held: Vec<String> = self
            .displayed()
            .and_then(|s| s.timeline.as_ref())
            .map(|tl| tl.holding(self.player.time).into_iter().map(|(r, z)| format!("{} {}", self.doc.cell().robots.get(r).map_or("?", |x| x.name.as_str()), z.join(", "))).collect())
            .unwrap_or_default();
        if !held.is_empty() {
            ui.label(RichText::new(format!("zones held: {}", held.join(" · "))).color(plots::HOLD_COLOR));
        }
        // Robots closer than the margin at this instant (a plan that is not coordinated).
        if let Some(t) = self.interference.last().filter(|t| !t.pairs.is_empty()) {
            ui.label(RichText::new(format!("⚠ robots interfere now: {}", t.pairs.join(" · "))).color(super::panels::WARN));
        }
    }
}
