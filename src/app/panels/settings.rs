//! The optimiser settings: the weights α (total busy time) and β (cycle time) with the
//! paper's presets, the metric, the solver, the time limit, the seed, the safety
//! margin, and whether step 3 plans collision-free paths.

use super::super::fields::{merge_key, name, NumField};
use super::super::{Document, UiState};
use super::WARN;
use crate::motion::Metric;
use crate::solve::sequence::SolverKind;
use egui::{RichText, Ui};

/// The paper's weightings (section V, Fig. 8): EQ weighs cycle time and total motion
/// alike; MM favours the cycle time (the min-max criterion), MS the total (min-sum).
/// The paper gives no numbers for "favour"; a factor of 10 is used.
pub const PRESETS: [(&str, f64, f64, &str); 3] = [
    ("EQ 1:1", 1.0, 1.0, "α = β = 1: cycle time and total motion weighed alike"),
    ("MM", 1.0, 10.0, "α = 1, β = 10: favour the cycle time (slowest robot)"),
    ("MS", 10.0, 1.0, "α = 10, β = 1: favour the total busy time of all robots"),
];

/// Largest weight accepted.
const MAX_WEIGHT: f64 = 1000.0;

/// Shows the settings editor.
pub fn show(ui: &mut Ui, doc: &mut Document, st: &mut UiState) {
    let s = doc.cell().settings;
    ui.heading("Objective");
    ui.label(RichText::new("α · Σ busy time + β · cycle time (paper eq. 5)").weak());
    ui.horizontal(|ui| {
        ui.label("Presets");
        for (name, a, b, tip) in PRESETS {
            let on = (s.alpha - a).abs() < 1e-12 && (s.beta - b).abs() < 1e-12;
            if ui.selectable_label(on, name).on_hover_text(tip).clicked() {
                doc.edit(&format!("weights {name}"), None, |c| {
                    c.settings.alpha = a;
                    c.settings.beta = b;
                });
            }
        }
    });
    egui::Grid::new("weights").num_columns(3).spacing([8.0, 6.0]).show(ui, |ui| {
        weight_row(ui, doc, "α", "alpha (total busy time)", s.alpha, |c, v| c.settings.alpha = v);
        weight_row(ui, doc, "β", "beta (cycle time)", s.beta, |c, v| c.settings.beta = v);
    });
    if s.alpha + s.beta <= 0.0 {
        ui.colored_label(WARN, "α and β cannot both be zero");
    }
    ui.add_space(8.0);
    ui.heading("Solver");
    egui::Grid::new("solver").num_columns(2).spacing([8.0, 6.0]).show(ui, |ui| {
        ui.label("Metric");
        let mut metric = s.metric;
        let combo = egui::ComboBox::from_id_salt("metric").selected_text(metric.as_str()).show_ui(ui, |ui| {
            for m in Metric::ALL {
                ui.selectable_value(&mut metric, m, m.as_str()).on_hover_text(m.describe());
            }
        });
        name(&combo.response, egui::Role::ComboBox, "metric");
        if metric != s.metric {
            doc.edit("metric", None, |c| c.settings.metric = metric);
        }
        ui.end_row();

        ui.label("Algorithm");
        let combo = egui::ComboBox::from_id_salt("solver").selected_text(st.solver.name()).show_ui(ui, |ui| {
            ui.selectable_value(&mut st.solver, SolverKind::Takt, "takt").on_hover_text("ruin-and-recreate local search (default)");
            ui.selectable_value(&mut st.solver, SolverKind::PaperGa, "paper-ga").on_hover_text("the paper's genetic algorithms (Algorithms 1 and 2)");
        });
        name(&combo.response, egui::Role::ComboBox, "solver");
        ui.end_row();

        ui.label("Coordination");
        let combo = egui::ComboBox::from_id_salt("coordination").selected_text(st.coordination.name()).show_ui(ui, |ui| {
            use crate::solve::coord::Coordination;
            ui.selectable_value(&mut st.coordination, Coordination::Aware, "aware")
                .on_hover_text("plan, then change tours and assignments while the coordinated cycle (waits included) drops (default)");
            ui.selectable_value(&mut st.coordination, Coordination::Post, "post").on_hover_text("plan every robot alone, then add interlock zones and waits");
            ui.selectable_value(&mut st.coordination, Coordination::Off, "off").on_hover_text("the paper's setting: robots may interfere (not collision-free when they do)");
        });
        name(&combo.response, egui::Role::ComboBox, "coordination");
        ui.end_row();

        ui.label("Time limit s");
        let field = NumField::new(0.1..=3600.0, 1).width(70.0);
        if let (_, Some(v)) = field.show(ui, "seconds", "time limit", s.seconds) {
            doc.edit("time limit", None, |c| c.settings.seconds = v);
        }
        ui.end_row();

        ui.label("Seed");
        let field = NumField::new(0.0..=1e15, 0).width(70.0);
        if let (_, Some(v)) = field.show(ui, "seed", "seed", s.seed as f64) {
            doc.edit("seed", None, |c| c.settings.seed = v.round() as u64);
        }
        ui.end_row();

        ui.label("Safety margin mm");
        let field = NumField::new(0.0..=1000.0, 1).width(70.0);
        if let (_, Some(v)) = field.show(ui, "margin", "safety margin", s.safety_margin * 1000.0) {
            doc.edit("safety margin", None, |c| c.settings.safety_margin = v / 1000.0);
        }
        ui.end_row();

        ui.label("Search threads");
        let max = std::thread::available_parallelism().map_or(1, |n| n.get());
        let r = ui.add(egui::Slider::new(&mut st.threads, 1..=max.max(1)));
        name(&r, egui::Role::Slider, "search threads");
        ui.end_row();
    });
    ui.checkbox(&mut st.plan_paths, "Plan collision-free paths (step 3: PRM, via points)").on_hover_text("Off: steps 1–2 only, straight joint-space segments that are not collision-checked");
    ui.label(RichText::new("Weights, metric, time limit, seed and margin are saved with the cell.").weak());
}

fn weight_row(ui: &mut Ui, doc: &mut Document, symbol: &str, what: &str, value: f64, set: impl Fn(&mut crate::cell::Cell, f64)) {
    ui.label(RichText::new(symbol).strong()).on_hover_text(what);
    let mut v = value;
    let slider = egui::Slider::new(&mut v, 0.0..=20.0).show_value(false).clamping(egui::SliderClamping::Never);
    let r = ui.add(slider);
    name(&r, egui::Role::Slider, &format!("{symbol} slider"));
    if r.changed() {
        let v = (v * 100.0).round() / 100.0;
        doc.edit(symbol, Some(merge_key(("weight", symbol))), |c| set(c, v));
    }
    let field = NumField::new(0.0..=MAX_WEIGHT, 3).width(60.0);
    if let (_, Some(v)) = field.show(ui, ("weight", symbol), symbol, value) {
        doc.edit(symbol, None, |c| set(c, v));
    }
    ui.end_row();
}
