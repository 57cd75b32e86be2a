//! The results: the stale marker, the figures of the shown solution, the per-robot
//! table (slowest robot highlighted), warnings, saving and exporting.

use super::super::{robot_color, Command, Shown};
use super::{swatch, ERROR, WARN};
use crate::cell::Cell;
use crate::export::Format;
use crate::solution::PointKind;
use egui::{Color32, RichText, Ui};

/// Shows the results of `shown` (the finished or live solution); `stale` when the cell
/// changed since. Pushes the commands of its buttons.
pub fn show(ui: &mut Ui, cell: &Cell, shown: Option<&Shown>, live: bool, stale: bool, filming: bool, cmds: &mut Vec<Command>) {
    let Some(shown) = shown else {
        ui.weak("No solution yet. Press ▶ Run (F5) to optimise the cell.");
        return;
    };
    let sol = &shown.solution;
    if stale {
        egui::Frame::new().fill(Color32::from_rgb(90, 60, 10)).inner_margin(6.0).corner_radius(4.0).show(ui, |ui| {
            ui.label(RichText::new("⚠ STALE — the cell changed since this solution was computed. Run again to update it.").color(Color32::WHITE).strong());
        });
    } else if live {
        ui.label(RichText::new("⏳ current best of the running optimiser").color(WARN));
    }
    egui::Grid::new("figures").num_columns(2).spacing([12.0, 3.0]).show(ui, |ui| {
        ui.label("Cycle time");
        ui.label(RichText::new(format!("{:.3} s", sol.cycle_time)).strong().size(16.0));
        ui.end_row();
        if let Some(m) = sol.metric {
            ui.label("Clock");
            ui.label(format!("{m}: stops at every path point"))
                .on_hover_text(format!("{}. The built-in robots' accelerations and jerks are assumed (vendors publish none): see `takt robots`.", m.describe()));
            ui.end_row();
        }
        ui.label("Total motion");
        ui.label(format!("{:.3} s", sol.total_motion));
        ui.end_row();
        ui.label("Objective");
        ui.label(format!("{:.4}  (α {}, β {})", sol.objective, sol.alpha, sol.beta));
        ui.end_row();
        ui.label("Solver");
        ui.label(format!("{}, {} iterations, {:.1} s, seed {}", sol.solver.name, sol.solver.iterations, sol.solver.seconds, sol.solver.seed));
        ui.end_row();
        ui.label("Paths");
        if sol.collision_free {
            ui.colored_label(Color32::from_rgb(110, 200, 110), "collision-free (every segment checked)");
        } else if sol.solver.planned_segments.is_some() {
            // Planned around the obstacles, but robots can meet (a neighbour at home).
            ui.colored_label(WARN, "robots may interfere");
        } else {
            ui.colored_label(WARN, "not collision-checked");
        }
        ui.end_row();
    });
    for w in &shown.warnings {
        ui.colored_label(WARN, format!("⚠ {w}"));
    }
    ui.add_space(6.0);
    robot_table(ui, cell, sol);
    ui.add_space(6.0);
    if !live {
        ui.horizontal_wrapped(|ui| {
            if ui.button("💾 Save solution…").clicked() {
                cmds.push(Command::SaveSolution);
            }
            if ui.add_enabled(!filming && !stale, egui::Button::new("🎬 Export video…")).on_hover_text("A film of the cycle (MP4 or GIF, 1280×720, 30 fps), as `takt record` makes it").clicked() {
                cmds.push(Command::ExportVideo);
            }
            if ui.add_enabled(!stale, egui::Button::new("🖵 Present")).on_hover_text("Full screen, the cycle looping with a caption (F11; Esc returns)").clicked() {
                cmds.push(Command::Present);
            }
            ui.menu_button("📤 Export programs", |ui| {
                for f in Format::ALL {
                    let label = match f {
                        Format::FanucLs => "FANUC TP (.ls)",
                        Format::KukaKrl => "KUKA KRL (.src/.dat)",
                        Format::AbbRapid => "ABB RAPID (.mod)",
                        Format::Csv => "CSV (every path point)",
                    };
                    if ui.button(label).clicked() {
                        cmds.push(Command::Export(f));
                        ui.close();
                    }
                }
            });
        });
    }
    if let Some(e) = &shown.export_message {
        let color = if e.starts_with("exported") { Color32::from_rgb(110, 200, 110) } else { ERROR };
        ui.colored_label(color, e);
    }
}

/// The per-robot table: targets, via points, motion, busy and idle time, share of the
/// cycle; the slowest robot (the one that sets the cycle time) in bold with a star.
fn robot_table(ui: &mut Ui, cell: &Cell, sol: &crate::solution::Solution) {
    let slowest = sol.robots.iter().enumerate().max_by(|a, b| a.1.busy_time.total_cmp(&b.1.busy_time)).map(|(i, _)| i);
    egui::Grid::new("per-robot").striped(true).num_columns(7).spacing([10.0, 4.0]).show(ui, |ui| {
        for h in ["robot", "targets", "via", "motion s", "busy s", "idle s", "load"] {
            ui.label(RichText::new(h).strong());
        }
        ui.end_row();
        for (i, r) in sol.robots.iter().enumerate() {
            let is_slowest = Some(i) == slowest && sol.cycle_time > 0.0;
            let text = |s: String| if is_slowest { RichText::new(s).strong().color(Color32::WHITE) } else { RichText::new(s) };
            ui.horizontal(|ui| {
                swatch(ui, robot_color(cell.robot_index(&r.name).unwrap_or(i)));
                ui.label(text(if is_slowest { format!("{} ★", r.name) } else { r.name.clone() }));
            })
            .response
            .on_hover_text(if r.targets.is_empty() { "no targets".to_string() } else { r.targets.join(" ➡ ") });
            let vias = r.path.iter().filter(|p| p.kind == PointKind::Via).count();
            ui.label(text(r.targets.len().to_string()));
            ui.label(text(vias.to_string()));
            ui.label(text(format!("{:.3}", r.motion_time)));
            ui.label(text(format!("{:.3}", r.busy_time)));
            ui.label(text(format!("{:.3}", (sol.cycle_time - r.busy_time).max(0.0))));
            let share = if sol.cycle_time > 0.0 { (r.busy_time / sol.cycle_time) as f32 } else { 0.0 };
            ui.add(egui::ProgressBar::new(share).desired_width(60.0).corner_radius(ui.visuals().widgets.inactive.corner_radius).fill(robot_color(i).gamma_multiply(0.8)));
            ui.end_row();
        }
    });
}
