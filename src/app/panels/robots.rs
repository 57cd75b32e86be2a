//! The robots: base position and yaw, model (built-in catalog), home configuration
//! within the joint limits; the tool is shown.

use super::super::fields::{merge_key, NumField};
use super::super::{robot_color, Document, UiState};
use super::{pose_row, swatch, Axis6, ERROR};
use crate::cell::{CellRobot, ModelRef};
use crate::geom::{joints_to_deg, Pose};
use crate::render::Selection;
use egui::{RichText, Ui};

/// Shows the robots editor.
pub fn show(ui: &mut Ui, doc: &mut Document, st: &mut UiState) {
    let models = crate::robot::catalog::names();
    egui::ScrollArea::vertical().id_salt("robots").auto_shrink([false, false]).show(ui, |ui| {
        for r in 0..doc.cell().robots.len() {
            let robot = doc.cell().robots[r].clone();
            let selected = st.selection == Some(Selection::Robot(r));
            let title = RichText::new(format!("{}  ·  {}", robot.name, robot.model.display_name)).strong();
            let header = egui::CollapsingHeader::new(title).id_salt(("robot", r)).default_open(selected || r == 0);
            let header = if selected { header.open(Some(true)) } else { header };
            ui.horizontal(|ui| {
                swatch(ui, robot_color(r));
                let resp = header.show(ui, |ui| robot_body(ui, doc, r, &robot, &models));
                if resp.header_response.clicked() {
                    st.selection = Some(Selection::Robot(r));
                }
            });
        }
    });
}

fn robot_body(ui: &mut Ui, doc: &mut Document, r: usize, robot: &CellRobot, models: &[String]) {
    let name = robot.name.clone();
    ui.horizontal(|ui| {
        ui.label("Model");
        let current = robot.model_ref.to_string();
        let mut choice = current.clone();
        let combo = egui::ComboBox::from_id_salt(("model", r)).selected_text(&choice).width(200.0).show_ui(ui, |ui| {
            for m in models {
                ui.selectable_value(&mut choice, m.clone(), m);
            }
        });
        super::super::fields::name(&combo.response, egui::Role::ComboBox, &format!("{name} model"));
        if choice != current {
            match CellRobot::from_model_name(name.clone(), &choice, &doc.cell().base_dir) {
                Ok(new) => {
                    doc.edit(&format!("{name} model"), None, |c| {
                        let old = &mut c.robots[r];
                        old.model_ref = ModelRef::Name(choice.clone());
                        old.model = new.model.clone();
                        // Keep the home within the new model's limits.
                        let (lo, hi) = (new.model.lower_limits(), new.model.upper_limits());
                        for j in 0..6 {
                            old.home[j] = old.home[j].clamp(lo[j], hi[j]);
                        }
                    });
                }
                Err(e) => {
                    ui.colored_label(ERROR, e.to_string());
                }
            }
        }
    });
    ui.label(RichText::new("Base (world frame)").weak());
    let (xyz, wpr) = robot.base.to_xyz_wpr();
    ui.horizontal(|ui| {
        for (k, axis) in [Axis6::X, Axis6::Y, Axis6::Z].into_iter().enumerate() {
            ui.label(axis.name());
            if let (_, Some(v)) = axis.field().show(ui, ("base", r, k), &format!("{name} base {}", axis.name()), xyz[k]) {
                let mut p = xyz;
                p[k] = v;
                let pose = Pose::from_xyz_wpr(p, wpr);
                doc.edit(&format!("{name} base {}", axis.name()), None, |c| c.robots[r].base = pose);
            }
        }
        ui.label("yaw");
        let field = NumField::new(-360.0..=360.0, 2).width(56.0);
        if let (_, Some(v)) = field.show(ui, ("yaw", r), &format!("{name} base yaw"), wpr[2]) {
            let pose = Pose::from_xyz_wpr(xyz, [wpr[0], wpr[1], v]);
            doc.edit(&format!("{name} base yaw"), Some(merge_key(("yaw", r))), |c| c.robots[r].base = pose);
        }
    });
    if wpr[0].abs() > 1e-9 || wpr[1].abs() > 1e-9 {
        ui.label(RichText::new(format!("base tilted: W {:.2}°, P {:.2}° (kept)", wpr[0], wpr[1])).weak());
    }
    ui.label(RichText::new("Home (deg, URDF joints)").weak());
    let home = joints_to_deg(&robot.home);
    let (lo, hi) = (robot.model.lower_limits(), robot.model.upper_limits());
    ui.horizontal_wrapped(|ui| {
        for j in 0..6 {
            ui.label(format!("J{}", j + 1));
            let field = NumField::new(lo[j].to_degrees()..=hi[j].to_degrees(), 2).width(52.0);
            if let (_, Some(v)) = field.show(ui, ("home", r, j), &format!("{name} home J{}", j + 1), home[j]) {
                doc.edit(&format!("{name} home J{}", j + 1), None, |c| c.robots[r].home[j] = v.to_radians());
            }
        }
    });
    let (txyz, twpr) = robot.tool.to_xyz_wpr();
    ui.label(RichText::new(format!("Tool (flange ➡ TCP): {:.0}, {:.0}, {:.0} mm; {:.1}, {:.1}, {:.1}°", txyz[0], txyz[1], txyz[2], twpr[0], twpr[1], twpr[2])).weak());
    ui.collapsing("Tool", |ui| {
        if let Some((p, w)) = pose_row(ui, ("tool", r), &format!("{name} tool"), txyz, twpr) {
            let pose = Pose::from_xyz_wpr(p, w);
            doc.edit(&format!("{name} tool"), None, |c| c.robots[r].tool = pose);
        }
    });
}
