//! The app's look, and what it spares a CPU renderer.
//!
//! On lavapipe every shaded pixel and every triangle edge costs (a full-window fill
//! through egui's pipeline ≈ 50 ms at 1600 × 1000; rounded corners are fans of thin
//! triangles that cost more than the pixels they cover; shadows are wide feathered
//! bands). So with a CPU renderer widgets are square and popups cast no shadow; the
//! layout, colours and text stay the same. Panel backgrounds come from the window's
//! clear colour on every renderer ([`crate::app::TaktApp`]'s `clear_color`).

use egui::{Color32, CornerRadius, Shadow, Style, Ui};

/// Adjusts `style` for the renderer: square corners and no shadows on a CPU one.
pub fn for_renderer(style: &mut Style, cpu_renderer: bool) {
    if !cpu_renderer {
        return;
    }
    let v = &mut style.visuals;
    for w in [&mut v.widgets.noninteractive, &mut v.widgets.inactive, &mut v.widgets.hovered, &mut v.widgets.active, &mut v.widgets.open] {
        w.corner_radius = CornerRadius::ZERO;
    }
    v.window_corner_radius = CornerRadius::ZERO;
    v.menu_corner_radius = CornerRadius::ZERO;
    v.window_shadow = Shadow::NONE;
    v.popup_shadow = Shadow::NONE;
}

/// Spreadsheet cells: text fields in `ui` draw no box until hovered or focused (a
/// table of boxed fields is mostly box, on screen and for the renderer).
pub fn bare_cells(ui: &mut Ui) {
    ui.visuals_mut().text_edit_bg_color = Some(Color32::TRANSPARENT);
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_cpu_renderer_gets_square_corners_and_no_shadows() {
        let mut style = Style::default();
        for_renderer(&mut style, false);
        assert_eq!(style.visuals.widgets.inactive.corner_radius, Style::default().visuals.widgets.inactive.corner_radius);
        for_renderer(&mut style, true);
        assert_eq!(style.visuals.widgets.inactive.corner_radius, CornerRadius::ZERO);
        assert_eq!(style.visuals.window_shadow, Shadow::NONE);
        assert_eq!(style.visuals.popup_shadow, Shadow::NONE);
    }
}
