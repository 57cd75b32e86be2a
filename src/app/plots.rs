//! The plots: convergence of the optimiser, the Gantt chart of the cycle, and a
//! roadmap in two joints (the paper's Fig. 9: roadmap in red, planned path in blue).

use super::playback::{Activity, Timeline};
use super::robot_color;
use super::worker::{RoadmapData, Sample};
use crate::cell::Cell;
use crate::solution::Solution;
use egui::{Color32, Stroke, Ui};
use egui_plot::{Bar, BarChart, Legend, Line, MarkerShape, Plot, PlotPoints, Points, VLine};

/// The colour of zone holds in the Gantt chart.
pub const HOLD_COLOR: Color32 = Color32::from_rgb(220, 180, 60);

/// Objective, cycle time and total busy time against run time.
pub fn convergence(ui: &mut Ui, samples: &[Sample], height: f32) {
    if samples.is_empty() {
        ui.weak("Run the optimiser to see it converge: objective, cycle time and total busy time against time.");
        return;
    }
    let series = |f: fn(&Sample) -> f64| -> PlotPoints<'static> { samples.iter().map(|s| [s.t, f(s)]).collect::<Vec<_>>().into() };
    let last = samples.last().expect("not empty");
    ui.label(format!("{} reports; best objective {:.4}, cycle time {:.3} s, total {:.3} s at {:.1} s", samples.len(), last.objective, last.cycle_time, last.total, last.t));
    Plot::new("convergence")
        // On the panel colour: a filled plot area costs a CPU renderer more than it shows.
        .show_background(false)
        .height(height)
        .legend(Legend::default())
        .x_axis_label("time (s)")
        .y_axis_label("seconds")
        .include_y(0.0)
        .show(ui, |p| {
            p.line(Line::new("objective", series(|s| s.objective)).color(Color32::from_rgb(240, 200, 80)).width(2.0));
            p.line(Line::new("cycle time", series(|s| s.cycle_time)).color(Color32::from_rgb(230, 90, 90)).width(1.5));
            p.line(Line::new("total busy", series(|s| s.total)).color(Color32::from_rgb(90, 170, 240)).width(1.5));
        });
}

/// What the Gantt chart asks for: a new playback time (click or drag on it).
pub fn gantt(ui: &mut Ui, cell: &Cell, timeline: &Timeline, solution: &Solution, now: f64, height: f32) -> Option<f64> {
    let n = timeline.robots.len();
    let row = |r: usize| (n - 1 - r) as f64;
    let mut charts = Vec::new();
    for rt in &timeline.robots {
        let base = robot_color(rt.robot);
        let mut motion = Vec::new();
        let mut process = Vec::new();
        let mut idle = Vec::new();
        let mut wait = Vec::new();
        // Consecutive motions alternate between two shades instead of being outlined
        // (outlines are thin feathered strips: costly on a CPU renderer, busy to read).
        let shades = [base, base.gamma_multiply(0.72)];
        let mut motions = 0;
        for s in &rt.spans {
            let len = s.end - s.start;
            if len <= 0.0 {
                continue;
            }
            let bar = Bar::new(row(rt.robot), len).base_offset(s.start).width(0.62).horizontal();
            match s.activity {
                Activity::Motion => {
                    let name = s.target.as_deref().map_or("to home".to_string(), |t| format!("to {t}"));
                    motion.push(bar.name(format!("{} {name}", cell.robots[rt.robot].name)).fill(shades[motions % 2]).stroke(Stroke::NONE));
                    motions += 1;
                }
                Activity::Process => {
                    process.push(bar.name(format!("{} at {}", cell.robots[rt.robot].name, s.target.as_deref().unwrap_or("?"))).fill(base.gamma_multiply(0.45)).stroke(Stroke::new(1.0, base)))
                }
                // Waits for a zone: hatched-looking dark bars with the robot's outline.
                Activity::Wait => {
                    wait.push(bar.name(format!("{} waits for a zone", cell.robots[rt.robot].name)).fill(Color32::from_rgb(150, 40, 40).gamma_multiply(0.6)).stroke(Stroke::new(1.0, base)))
                }
                Activity::Idle => idle.push(bar.name(format!("{} idle", cell.robots[rt.robot].name)).fill(Color32::from_gray(70).gamma_multiply(0.5)).stroke(Stroke::NONE)),
            }
        }
        let name = &cell.robots[rt.robot].name;
        charts.push(BarChart::new(format!("{name} motion"), motion).color(base));
        charts.push(BarChart::new(format!("{name} process"), process).color(base.gamma_multiply(0.45)));
        charts.push(BarChart::new(format!("{name} idle"), idle).color(Color32::from_gray(90)));
        charts.push(BarChart::new(format!("{name} wait"), wait).color(Color32::from_rgb(150, 40, 40)));
        // Zone holds: a thin band under the robot's row, one bar per held zone.
        let holds: Vec<Bar> = rt
            .holds
            .iter()
            .filter(|h| h.end > h.start)
            .map(|h| Bar::new(row(rt.robot) - 0.4, h.end - h.start).base_offset(h.start).width(0.12).horizontal().name(format!("{name} holds {}", h.zone)).fill(HOLD_COLOR).stroke(Stroke::NONE))
            .collect();
        charts.push(BarChart::new(format!("{name} holds"), holds).color(HOLD_COLOR));
    }
    let names: Vec<String> = cell.robots.iter().map(|r| r.name.clone()).collect();
    let slowest = solution.robots.iter().enumerate().max_by(|a, b| a.1.busy_time.total_cmp(&b.1.busy_time)).map(|(i, _)| i);
    let response = Plot::new("gantt")
        // On the panel colour: a filled plot area costs a CPU renderer more than it shows.
        .show_background(false)
        .height(height)
        .allow_drag(false)
        .allow_zoom(false)
        .allow_scroll(false)
        .allow_boxed_zoom(false)
        .allow_double_click_reset(false)
        .show_grid([true, false])
        .include_x(0.0)
        .include_x(timeline.cycle * 1.02)
        .include_y(-0.7)
        .include_y(n as f64 - 0.4)
        .x_axis_label("time in the cycle (s)")
        // One mark per robot row, all of the same weight (so every name is as legible).
        .y_grid_spacer(move |_| (0..n).map(|i| egui_plot::GridMark { value: i as f64, step_size: n.max(1) as f64 * 10.0 }).collect())
        .y_axis_formatter(move |mark, _| {
            let v = mark.value;
            if (v - v.round()).abs() > 1e-6 || v < 0.0 {
                return String::new();
            }
            let r = n as i64 - 1 - v.round() as i64;
            if r < 0 || r as usize >= names.len() {
                return String::new();
            }
            let star = if Some(r as usize) == slowest { " ★" } else { "" };
            format!("{}{star}", names[r as usize])
        })
        .show(ui, |p| {
            for c in charts {
                p.bar_chart(c);
            }
            p.vline(VLine::new("now", now).color(Color32::WHITE).width(1.5));
            p.vline(VLine::new("cycle end", timeline.cycle).color(Color32::from_rgb(230, 90, 90)).width(1.0));
        });
    let r = &response.response;
    if r.clicked() || r.dragged() {
        if let Some(pos) = r.interact_pointer_pos() {
            let t = response.transform.value_from_position(pos).x;
            return Some(t.clamp(0.0, timeline.cycle));
        }
    }
    None
}

/// The roadmap of one robot in joints `a` and `b` (0-based), with the robot's planned
/// path; `path` are the path's joint vectors.
pub fn roadmap(ui: &mut Ui, cell: &Cell, map: &RoadmapData, path: Option<&[crate::geom::Joints]>, joints: (usize, usize), height: f32) {
    let (a, b) = joints;
    let deg = |q: &crate::geom::Joints| [q[a].to_degrees(), q[b].to_degrees()];
    let valid = map.edges.iter().filter(|e| e.2 == Some(true)).count();
    ui.label(format!(
        "{}: {} nodes, {} edges ({} checked free, {} colliding); roadmap red, planned path blue",
        cell.robots[map.robot].name,
        map.nodes.len(),
        map.edges.len(),
        valid,
        map.edges.iter().filter(|e| e.2 == Some(false)).count()
    ));
    let model = &cell.robots[map.robot].model;
    let (lower, upper) = (model.lower_limits(), model.upper_limits());
    let red = Color32::from_rgb(220, 60, 50);
    let blue = Color32::from_rgb(70, 140, 255);
    let nodes: Vec<[f64; 2]> = map.nodes.iter().map(deg).collect();
    let response = Plot::new(("roadmap", map.robot))
        // On the panel colour: a filled plot area costs a CPU renderer more than it shows.
        .show_background(false)
        .height(height)
        .data_aspect(1.0)
        .x_axis_label(format!("J{} (deg)", a + 1))
        .y_axis_label(format!("J{} (deg)", b + 1))
        .include_x(lower[a].to_degrees())
        .include_x(upper[a].to_degrees())
        .include_y(lower[b].to_degrees())
        .include_y(upper[b].to_degrees())
        .show(ui, |p| {
            p.points(Points::new("roadmap nodes", nodes).color(red).radius(1.2).shape(MarkerShape::Circle).filled(true));
        });
    // Edges and the path are painted over the plot in one go each (thousands of
    // segments as plot items would be slow).
    let t = &response.transform;
    let painter = ui.painter_at(*t.frame());
    // At most this many edges are drawn (every k-th beyond it).
    const MAX_EDGES: usize = 12_000;
    let stride = map.edges.len().div_ceil(MAX_EDGES).max(1);
    let faint = red.gamma_multiply(0.25);
    for e in map.edges.iter().step_by(stride) {
        if e.2 == Some(false) {
            continue;
        }
        let (p, q) = (&map.nodes[e.0 as usize], &map.nodes[e.1 as usize]);
        let (pa, pb) = (deg(p), deg(q));
        painter.line_segment([t.position_from_point(&pa.into()), t.position_from_point(&pb.into())], Stroke::new(0.5, faint));
    }
    if let Some(path) = path {
        let pts: Vec<egui::Pos2> = path.iter().map(|q| t.position_from_point(&deg(q).into())).collect();
        painter.add(egui::Shape::line(pts.clone(), Stroke::new(2.0, blue)));
        for p in pts {
            painter.circle_filled(p, 3.0, blue);
        }
    }
}
