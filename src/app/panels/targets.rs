//! The targets table: id, position and orientation (mm, deg), process time, allowed
//! robots; add, duplicate, delete; a filter; rows of unreachable targets marked.

use super::super::fields::{merge_key, NumField};
use super::super::{Document, UiState};
use super::{pose_field, unique_id, Axis6, WARN};
use crate::cell::Target;
use crate::geom::Pose;
use crate::render::Selection;
use egui::{RichText, Ui};

/// Height of one table row, points.
const ROW: f32 = 22.0;
/// Column widths, points.
const ID_W: f32 = 56.0;
const PROC_W: f32 = 40.0;

/// Shows the targets editor; `unreachable[i]` marks target `i` as reached by no robot.
pub fn show(ui: &mut Ui, doc: &mut Document, st: &mut UiState, unreachable: &[bool]) {
    let selected = match st.selection {
        Some(Selection::Target(i)) if i < doc.cell().targets.len() => Some(i),
        _ => None,
    };
    ui.horizontal(|ui| {
        if ui.button("➕ Add").on_hover_text("A new target next to the selected one (or at the centre of the cell)").clicked() {
            add(doc, st, selected);
        }
        if ui.add_enabled(selected.is_some(), egui::Button::new("📋 Duplicate")).on_hover_text("Ctrl+D").clicked() {
            if let Some(i) = selected {
                duplicate(doc, st, i);
            }
        }
        if ui.add_enabled(selected.is_some(), egui::Button::new("🗑 Delete")).on_hover_text("Delete").clicked() {
            if let Some(i) = selected {
                delete(doc, st, i);
            }
        }
        ui.separator();
        ui.label("Filter");
        ui.add(egui::TextEdit::singleline(&mut st.target_filter).desired_width(70.0).hint_text("id"));
    });
    let cell = doc.cell();
    let n_bad = unreachable.iter().filter(|b| **b).count();
    ui.horizontal(|ui| {
        ui.label(format!("{} targets", cell.targets.len()));
        if n_bad > 0 {
            ui.colored_label(WARN, format!("⚠ {n_bad} reached by no robot"));
        }
    });
    let filter = st.target_filter.trim().to_lowercase();
    let rows: Vec<usize> = (0..cell.targets.len()).filter(|&i| filter.is_empty() || cell.targets[i].id.to_lowercase().contains(&filter)).collect();
    let robot_names: Vec<String> = cell.robots.iter().map(|r| r.name.clone()).collect();
    egui::ScrollArea::horizontal().id_salt("targets-h").show(ui, |ui| {
        header(ui);
        let mut area = egui::ScrollArea::vertical().id_salt("targets-v").auto_shrink([false, false]);
        if let Some(Selection::Target(t)) = st.scroll_to.take() {
            if let Some(k) = rows.iter().position(|&i| i == t) {
                let spacing = ui.spacing().item_spacing.y;
                area = area.vertical_scroll_offset(((k as f32 - 3.0) * (ROW + spacing)).max(0.0));
            }
        }
        area.show_rows(ui, ROW, rows.len(), |ui, range| {
            crate::app::style::bare_cells(ui);
            for &i in &rows[range] {
                row(ui, doc, st, i, &robot_names, unreachable.get(i).copied().unwrap_or(false));
            }
        });
    });
}

fn header(ui: &mut Ui) {
    ui.horizontal(|ui| {
        let w = |ui: &mut Ui, text: &str, width: f32| {
            ui.add_sized([width, 16.0], egui::Label::new(RichText::new(text).strong()));
        };
        w(ui, "", 18.0);
        w(ui, "id", ID_W);
        for name in ["X mm", "Y mm", "Z mm"] {
            w(ui, name, super::XYZ_W);
        }
        for name in ["W °", "P °", "R °"] {
            w(ui, name, super::WPR_W);
        }
        w(ui, "proc s", PROC_W);
        w(ui, "robots", 60.0);
    });
}

fn row(ui: &mut Ui, doc: &mut Document, st: &mut UiState, i: usize, robots: &[String], unreachable: bool) {
    let t = doc.cell().targets[i].clone();
    let is_sel = st.selection == Some(Selection::Target(i));
    ui.horizontal(|ui| {
        ui.set_height(ROW - 2.0);
        let mark = if unreachable {
            RichText::new("⚠").color(WARN)
        } else if is_sel {
            RichText::new("▶").strong()
        } else {
            RichText::new("·")
        };
        let r = ui.add_sized([18.0, 18.0], egui::Button::new(mark).frame(false).selected(is_sel));
        let r = if unreachable { r.on_hover_text("No robot reaches this target (joint limits, allowed robots)") } else { r.on_hover_text("Select") };
        if r.clicked() {
            st.selection = Some(Selection::Target(i));
        }
        id_field(ui, doc, i, &t.id);
        let (xyz, wpr) = t.pose.to_xyz_wpr();
        let values = [xyz[0], xyz[1], xyz[2], wpr[0], wpr[1], wpr[2]];
        for axis in Axis6::ALL {
            let label = format!("{} {}", t.id, axis.name());
            if let Some(v) = pose_field(ui, ("t", i, axis as usize), &label, axis, values[axis as usize]) {
                let mut vals = values;
                vals[axis as usize] = v;
                let pose = Pose::from_xyz_wpr([vals[0], vals[1], vals[2]], [vals[3], vals[4], vals[5]]);
                doc.edit(&format!("{} {}", t.id, axis.name()), None, |c| c.targets[i].pose = pose);
                st.selection = Some(Selection::Target(i));
            }
        }
        let field = NumField::new(0.0..=3600.0, 2).width(PROC_W);
        if let (_, Some(v)) = field.show(ui, ("t", i, "proc"), &format!("{} process time", t.id), t.process_time) {
            doc.edit(&format!("{} process time", t.id), Some(merge_key(("proc", i))), |c| c.targets[i].process_time = v);
        }
        allowed(ui, doc, i, &t, robots);
    });
}

fn id_field(ui: &mut Ui, doc: &mut Document, i: usize, id: &str) {
    let key = ui.make_persistent_id(("tid", i));
    let mut text: String = ui.data(|d| d.get_temp(key)).unwrap_or_else(|| id.to_string());
    let clash = text.trim() != id && doc.cell().targets.iter().any(|t| t.id == text.trim());
    let bad = text.trim().is_empty() || clash;
    let mut edit = egui::TextEdit::singleline(&mut text).desired_width(ID_W);
    if bad {
        edit = edit.text_color(egui::Color32::from_rgb(255, 110, 110));
    }
    let r = ui.add(edit);
    let name = format!("target {i} id");
    r.widget_info(|| egui::WidgetInfo { label: Some(name.clone()), ..egui::WidgetInfo::text_edit(true, id, id, "") });
    let r = if clash { r.on_hover_text("another target has this id") } else { r };
    if r.lost_focus() {
        ui.data_mut(|d| d.remove::<String>(key));
        if !bad && text.trim() != id {
            let new = text.trim().to_string();
            doc.edit(&format!("rename {id}"), None, |c| c.targets[i].id = new);
        }
    } else if r.has_focus() {
        ui.data_mut(|d| d.insert_temp(key, text));
    }
}

fn allowed(ui: &mut Ui, doc: &mut Document, i: usize, t: &Target, robots: &[String]) {
    let label = match &t.robots {
        None => "any".to_string(),
        Some(list) if list.is_empty() => "none".to_string(),
        Some(list) => list.join(","),
    };
    ui.menu_button(label, |ui| {
        let mut any = t.robots.is_none();
        if ui.checkbox(&mut any, "any robot that reaches it").changed() {
            let v = if any { None } else { Some(robots.to_vec()) };
            doc.edit(&format!("{} robots", t.id), None, |c| c.targets[i].robots = v);
        }
        ui.separator();
        for name in robots {
            let mut on = t.allows(name);
            if ui.add_enabled(t.robots.is_some(), egui::Checkbox::new(&mut on, name)).changed() {
                let mut list: Vec<String> = robots.iter().filter(|n| if *n == name { on } else { t.allows(n) }).cloned().collect();
                list.dedup();
                doc.edit(&format!("{} robots", t.id), None, |c| c.targets[i].robots = Some(list));
            }
        }
    });
}

/// Adds a target 100 mm above the selected one, or at the centre of the cell's targets.
pub fn add(doc: &mut Document, st: &mut UiState, near: Option<usize>) {
    let cell = doc.cell();
    let pose = match near {
        Some(i) => {
            let mut p = cell.targets[i].pose;
            p.translation.z += 0.1;
            p
        }
        None => {
            let n = cell.targets.len().max(1) as f64;
            let c = cell.targets.iter().fold(glam::DVec3::ZERO, |a, t| a + t.pose.translation) / n;
            Pose::new(crate::geom::rotation_from_wpr([std::f64::consts::PI, 0.0, 0.0]), c)
        }
    };
    let id = unique_id(cell.targets.iter().map(|t| t.id.as_str()), near.map_or("T1", |i| cell.targets[i].id.as_str()));
    let mut t = Target::new(id.clone(), pose);
    if let Some(i) = near {
        t.process_time = cell.targets[i].process_time;
        t.robots = cell.targets[i].robots.clone();
        t.spin_step = cell.targets[i].spin_step;
    }
    let index = cell.targets.len();
    doc.edit(&format!("add {id}"), None, |c| c.targets.push(t));
    st.selection = Some(Selection::Target(index));
}

/// Duplicates target `i` (placed 50 mm along X) right after it.
pub fn duplicate(doc: &mut Document, st: &mut UiState, i: usize) {
    let cell = doc.cell();
    let mut t = cell.targets[i].clone();
    t.id = unique_id(cell.targets.iter().map(|t| t.id.as_str()), &t.id);
    t.pose.translation.x += 0.05;
    let id = t.id.clone();
    doc.edit(&format!("duplicate as {id}"), None, |c| c.targets.insert(i + 1, t));
    st.selection = Some(Selection::Target(i + 1));
}

/// Deletes target `i`.
pub fn delete(doc: &mut Document, st: &mut UiState, i: usize) {
    let id = doc.cell().targets[i].id.clone();
    doc.edit(&format!("delete {id}"), None, |c| {
        c.targets.remove(i);
    });
    let n = doc.cell().targets.len();
    st.selection = if n == 0 { None } else { Some(Selection::Target(i.min(n - 1))) };
}
