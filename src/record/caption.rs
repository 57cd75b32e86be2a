//! The film's caption: a dark band over the top of a frame with the cell, the cycle
//! time, the clock and each robot's state, drawn into the image with the app's font.

use ab_glyph::{Font, FontRef, PxScale, ScaleFont};
use image::RgbaImage;

/// One coloured item of a caption line (a robot's state, with its palette colour).
#[derive(Clone, Debug, PartialEq)]
pub struct Item {
    /// The text.
    pub text: String,
    /// The swatch before it (sRGB), or none.
    pub swatch: Option<[u8; 3]>,
}

/// What a caption says: a title line, then items that wrap onto as many lines as needed.
#[derive(Clone, Debug, PartialEq)]
pub struct Caption {
    /// Left part of the first line (cell and cycle time).
    pub title: String,
    /// Right part of the first line (the clock).
    pub clock: String,
    /// The robots' states.
    pub items: Vec<Item>,
}

/// Draws captions with one font at a size that follows the frame height.
pub struct Painter {
    font: FontRef<'static>,
}

const TEXT: [u8; 3] = [240, 242, 245];
const BAND: [u8; 3] = [22, 26, 32];
const BAND_ALPHA: f32 = 0.78;

impl Painter {
    /// The painter with the embedded UI font (egui's Ubuntu Light).
    pub fn new() -> Result<Painter, String> {
        let font = FontRef::try_from_slice(epaint_default_fonts::UBUNTU_LIGHT).map_err(|e| format!("the embedded font cannot be read: {e}"))?;
        Ok(Painter { font })
    }

    /// The text height for a frame `height` pixels tall (18 px at 720 p, never under 12).
    pub fn text_px(height: u32) -> f32 {
        (height as f32 / 40.0).max(12.0)
    }

    /// Draws `caption` over the top of `img`.
    pub fn draw(&self, img: &mut RgbaImage, caption: &Caption) {
        let px = Self::text_px(img.height());
        let scale = PxScale::from(px);
        let line = (px * 1.35).ceil();
        let pad = (px * 0.6).round();
        let width = img.width() as f32;
        // Lay the items out first: the band is as tall as the lines they need.
        let swatch = (px * 0.7).round();
        let gap = px * 1.2;
        let mut rows: Vec<Vec<(f32, &Item)>> = vec![Vec::new()];
        let mut x = pad;
        for item in &caption.items {
            let w = self.width(&item.text, scale) + if item.swatch.is_some() { swatch + px * 0.35 } else { 0.0 };
            if x > pad && x + w > width - pad {
                rows.push(Vec::new());
                x = pad;
            }
            if let Some(row) = rows.last_mut() {
                row.push((x, item));
            }
            x += w + gap;
        }
        let band = (pad + line * (1 + rows.len()) as f32 + pad * 0.5).min(img.height() as f32) as u32;
        blend_rect(img, 0, 0, img.width(), band, BAND, BAND_ALPHA);
        let baseline = |row: usize| pad + line * row as f32 + px * 0.85;
        self.text(img, pad, baseline(0), scale, &caption.title, TEXT);
        let cw = self.width(&caption.clock, scale);
        self.text(img, width - pad - cw, baseline(0), scale, &caption.clock, TEXT);
        for (r, row) in rows.iter().enumerate() {
            for &(x, item) in row {
                let mut tx = x;
                if let Some(c) = item.swatch {
                    let top = baseline(r + 1) - swatch;
                    blend_rect(img, x as u32, top.max(0.0) as u32, swatch as u32, swatch as u32, c, 1.0);
                    tx += swatch + px * 0.35;
                }
                self.text(img, tx, baseline(r + 1), scale, &item.text, TEXT);
            }
        }
    }

    /// The advance width of `text` in pixels.
    fn width(&self, text: &str, scale: PxScale) -> f32 {
        let f = self.font.as_scaled(scale);
        let mut w = 0.0;
        let mut prev = None;
        for c in text.chars() {
            let g = f.glyph_id(c);
            if let Some(p) = prev {
                w += f.kern(p, g);
            }
            w += f.h_advance(g);
            prev = Some(g);
        }
        w
    }

    /// Draws `text` with its baseline at `y`, starting at `x`.
    fn text(&self, img: &mut RgbaImage, x: f32, y: f32, scale: PxScale, text: &str, color: [u8; 3]) {
        let f = self.font.as_scaled(scale);
        let (w, h) = (img.width() as i64, img.height() as i64);
        let mut pen = x;
        let mut prev = None;
        for c in text.chars() {
            let id = f.glyph_id(c);
            if let Some(p) = prev {
                pen += f.kern(p, id);
            }
            let glyph = id.with_scale_and_position(scale, ab_glyph::point(pen, y));
            pen += f.h_advance(id);
            prev = Some(id);
            let Some(outline) = self.font.outline_glyph(glyph) else { continue };
            let b = outline.px_bounds();
            outline.draw(|gx, gy, cov| {
                let (px, py) = (b.min.x as i64 + gx as i64, b.min.y as i64 + gy as i64);
                if (0..w).contains(&px) && (0..h).contains(&py) {
                    blend(img.get_pixel_mut(px as u32, py as u32), color, cov.min(1.0));
                }
            });
        }
    }
}

fn blend(p: &mut image::Rgba<u8>, c: [u8; 3], a: f32) {
    for (v, c) in p.0.iter_mut().zip(c) {
        *v = (*v as f32 * (1.0 - a) + c as f32 * a).round() as u8;
    }
}

fn blend_rect(img: &mut RgbaImage, x: u32, y: u32, w: u32, h: u32, c: [u8; 3], a: f32) {
    for py in y..(y + h).min(img.height()) {
        for px in x..(x + w).min(img.width()) {
            blend(img.get_pixel_mut(px, py), c, a);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_caption_darkens_the_top_and_writes_light_text() {
        let painter = Painter::new().unwrap();
        let mut img = RgbaImage::from_pixel(640, 360, image::Rgba([200, 200, 200, 255]));
        let items = (1..=6).map(|r| Item { text: format!("R{r} waiting for Z{r}, Z{}, Z{}", r + 10, r + 20), swatch: Some([255, 0, 0]) }).collect();
        painter.draw(&mut img, &Caption { title: "p4 · cycle 26.30 s".into(), clock: "t 1.00 s".into(), items });
        // The band: darker than the background; the text inside: light pixels.
        let band: Vec<&image::Rgba<u8>> = (0..640).map(|x| img.get_pixel(x, 2)).collect();
        assert!(band.iter().all(|p| p.0[0] < 100), "band at the top");
        let light = (0..640).flat_map(|x| (0..40).map(move |y| (x, y))).filter(|&(x, y)| img.get_pixel(x, y).0[1] > 110).count();
        assert!(light > 100, "{light} text pixels");
        // Six long items do not fit one 640 px line: the band grows, and stops above
        // the bottom half of the frame.
        let band = (0..360).take_while(|&y| img.get_pixel(1, y).0[0] < 100).count();
        assert!(band > 40 && band < 180, "band {band} px");
        // Swatches are drawn in their colour.
        let red = img.pixels().filter(|p| p.0 == [255, 0, 0, 255]).count();
        assert!(red > 6 * 20, "{red}");
    }
}
