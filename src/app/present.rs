//! Presentation mode (F11 or View → Present): full screen, panels hidden, the cycle
//! looping on the shared clock with the film's caption above it (the same text as
//! `takt record`'s), tool paths drawn as travelled, an optional orbiting camera. Esc
//! (or F11) returns; O turns the orbit on and off.

use crate::record::caption::Caption;
use egui::{Color32, Key, Modifiers, RichText, Ui};

/// The presentation's state while it is on.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Presentation {
    /// The camera circles the cell.
    pub orbit: bool,
    /// The player was playing before (restored on leaving).
    pub was_playing: bool,
}

/// What the keys asked for this frame.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PresentKey {
    /// Nothing.
    None,
    /// Leave presentation mode.
    Leave,
    /// Turn the orbit on or off.
    ToggleOrbit,
}

/// Reads Esc, F11 and O.
pub fn keys(ctx: &egui::Context) -> PresentKey {
    ctx.input_mut(|i| {
        if i.consume_key(Modifiers::NONE, Key::Escape) || i.consume_key(Modifiers::NONE, Key::F11) {
            PresentKey::Leave
        } else if i.consume_key(Modifiers::NONE, Key::O) {
            PresentKey::ToggleOrbit
        } else {
            PresentKey::None
        }
    })
}

/// Draws `caption` as a band over the top of `ui`'s area, and the key hint at the
/// bottom right.
pub fn overlay(ui: &mut Ui, caption: &Caption) {
    let rect = ui.max_rect();
    let size = (rect.height() / 40.0).clamp(14.0, 28.0);
    let band = egui::Frame::new().fill(Color32::from_rgba_unmultiplied(22, 26, 32, 200)).inner_margin(egui::Margin::symmetric((size * 0.8) as i8, (size * 0.5) as i8));
    egui::Area::new(egui::Id::unique("takt-present-caption")).fixed_pos(rect.min).order(egui::Order::Foreground).show(ui.ctx(), |ui| {
        band.show(ui, |ui| {
            ui.set_width(rect.width() - 2.0 * size * 0.8);
            let text = |s: &str| RichText::new(s).size(size).color(Color32::from_rgb(240, 242, 245));
            ui.horizontal(|ui| {
                ui.label(text(&caption.title));
                ui.with_layout(egui::Layout::right_to_left(egui::Align::Center), |ui| ui.label(text(&caption.clock).monospace()));
            });
            ui.horizontal_wrapped(|ui| {
                for item in &caption.items {
                    if let Some([r, g, b]) = item.swatch {
                        let (sw, _) = ui.allocate_exact_size(egui::vec2(size * 0.7, size * 0.7), egui::Sense::hover());
                        ui.painter().rect_filled(sw, 2.0, Color32::from_rgb(r, g, b));
                    }
                    ui.label(text(&item.text));
                    ui.add_space(size);
                }
            });
        });
    });
    let hint = "Esc: leave  ·  O: orbit  ·  Space: pause";
    ui.painter().text(rect.right_bottom() - egui::vec2(12.0, 10.0), egui::Align2::RIGHT_BOTTOM, hint, egui::FontId::proportional(13.0), Color32::from_white_alpha(140));
}
