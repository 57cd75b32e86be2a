//! The grouped bar chart of `takt bench paper`, after the paper's Fig. 8: one panel per
//! solver and figure (cycle time on top, total motion below), the cells along x, one
//! bar per weighting with its value on top. Panels of one figure share their y scale.

use super::{Figures, Run, Settings, FORMULATIONS};
use crate::solve::sequence::SolverKind;
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

/// Image size, pixels.
const SIZE: (u32, u32) = (1600, 1000);
/// Bar colours per weighting (min-sum, min-max, EQ, MM, MS).
const COLORS: [RGBColor; 5] = [RGBColor(160, 160, 160), RGBColor(80, 80, 80), RGBColor(31, 119, 180), RGBColor(255, 127, 14), RGBColor(44, 160, 44)];
/// Share of a cell's slot the bars take.
const GROUP: f64 = 0.84;
/// The font family every text uses (registered from egui's default fonts).
const FONT: &str = "sans-serif";

type Metric = (&'static str, fn(&Figures) -> f64);

/// The chart as PNG bytes.
pub(crate) fn png(runs: &[Run], s: &Settings) -> Result<Vec<u8>, String> {
    plotters::style::register_font(FONT, FontStyle::Normal, epaint_default_fonts::UBUNTU_LIGHT).map_err(|_| "the embedded font cannot be read".to_string())?;
    let (w, h) = SIZE;
    let mut pixels = vec![255u8; (w * h * 3) as usize];
    {
        let root = BitMapBackend::with_buffer(&mut pixels, SIZE).into_drawing_area();
        root.fill(&WHITE).map_err(|e| e.to_string())?;
        let steps = if s.plan { "collision-free paths" } else { "steps 1-2 only" };
        let title = format!("Cycle time and total motion per weighting ({} s per run, {steps})", s.seconds);
        let root = root.margin(10, 0, 0, 0).titled(&title, (FONT, 30)).map_err(|e| e.to_string())?;
        let (top_row, root) = root.split_vertically(44);
        legend(&top_row).map_err(|e| e.to_string())?;
        let metrics: [Metric; 2] = [("cycle time", |f| f.cycle_time), ("total motion", |f| f.total_motion)];
        let panels = root.split_evenly((metrics.len(), s.solvers.len()));
        let cells: Vec<&str> = s.cells.iter().map(|(n, _)| n.as_str()).collect();
        for (row, metric) in metrics.iter().enumerate() {
            let top = runs.iter().filter_map(|r| r.outcome.as_ref().ok()).map(metric.1).fold(0.0, f64::max);
            for (col, &solver) in s.solvers.iter().enumerate() {
                panel(&panels[row * s.solvers.len() + col], runs, &cells, solver, metric, top * 1.15 + 1e-9).map_err(|e| e.to_string())?;
            }
        }
        root.present().map_err(|e| e.to_string())?;
    }
    let image = image::RgbImage::from_raw(w, h, pixels).ok_or("the image buffer has the wrong size")?;
    let mut out = std::io::Cursor::new(Vec::new());
    image.write_to(&mut out, image::ImageFormat::Png).map_err(|e| e.to_string())?;
    Ok(out.into_inner())
}

/// One panel: `solver`'s `metric` for every cell and weighting.
fn panel<DB: DrawingBackend>(area: &DrawingArea<DB, Shift>, runs: &[Run], cells: &[&str], solver: SolverKind, metric: &Metric, top: f64) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    let n = cells.len() as f64;
    let mut chart =
        ChartBuilder::on(area).caption(format!("{}: {} (s)", solver.name(), metric.0), (FONT, 24)).margin(14).x_label_area_size(34).y_label_area_size(60).build_cartesian_2d(0.0..n, 0.0..top)?;
    // Ticks every half slot: the slot centres carry the cell names.
    let label = |x: &f64| {
        let i = x.floor() as usize;
        if (x.fract() - 0.5).abs() < 1e-6 && i < cells.len() {
            cells[i].to_string()
        } else {
            String::new()
        }
    };
    chart
        .configure_mesh()
        .disable_x_mesh()
        .x_labels(2 * cells.len() + 1)
        .x_label_formatter(&label)
        .y_labels(6)
        .y_label_formatter(&|y| format!("{y:.1}"))
        .label_style((FONT, 18))
        .light_line_style(RGBColor(235, 235, 235))
        .draw()?;
    let bar = GROUP / FORMULATIONS.len() as f64;
    let value_style = TextStyle::from((FONT, 12).into_font()).pos(Pos::new(HPos::Center, VPos::Bottom));
    for (k, f) in FORMULATIONS.iter().enumerate() {
        let color = COLORS[k];
        let bars: Vec<(f64, f64)> = cells
            .iter()
            .enumerate()
            .filter_map(|(i, cell)| {
                let run = runs.iter().find(|r| r.cell == *cell && r.solver == solver && r.formulation.name == f.name)?;
                let v = (metric.1)(run.outcome.as_ref().ok()?);
                Some((i as f64 + (1.0 - GROUP) / 2.0 + k as f64 * bar, v))
            })
            .collect();
        chart.draw_series(bars.iter().map(|&(x, v)| Rectangle::new([(x + 0.01, 0.0), (x + bar - 0.01, v)], color.filled())))?;
        chart.draw_series(bars.iter().map(|&(x, v)| Text::new(value_label(v), (x + bar / 2.0, v), value_style.clone())))?;
    }
    Ok(())
}

/// A bar's value: three significant digits at most, so neighbours' labels do not touch.
fn value_label(v: f64) -> String {
    if v >= 10.0 {
        format!("{v:.1}")
    } else {
        format!("{v:.2}")
    }
}

/// One row naming the colour of every weighting, centred, for all panels.
fn legend<DB: DrawingBackend>(area: &DrawingArea<DB, Shift>) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    const ITEM: i32 = 260;
    let (w, h) = area.dim_in_pixel();
    let start = (w as i32 - ITEM * FORMULATIONS.len() as i32) / 2;
    let style = TextStyle::from((FONT, 20).into_font()).pos(Pos::new(HPos::Left, VPos::Center));
    let y = h as i32 / 2;
    for (k, f) in FORMULATIONS.iter().enumerate() {
        let x = start + k as i32 * ITEM;
        area.draw(&Rectangle::new([(x, y - 10), (x + 24, y + 10)], COLORS[k].filled()))?;
        let name = if f.beta == 0.0 {
            format!("{} (β = 0)", f.name)
        } else if f.alpha == 0.0 {
            format!("{} (α = 0)", f.name)
        } else {
            format!("{} (α = {}, β = {})", f.name, f.alpha, f.beta)
        };
        area.draw(&Text::new(name, (x + 32, y), style.clone()))?;
    }
    Ok(())
}
