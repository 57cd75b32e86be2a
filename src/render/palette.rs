//! The colours of the cell drawing, shared by the 3D view, the app's tables and plots
//! and the headless snapshots, so a robot has one colour everywhere.

/// Robot colours in sRGB, chosen to stay distinct from each other, from the grey of
/// unassigned targets and from the floor (a qualitative palette, colour-blind aware).
const ROBOTS_SRGB8: [[u8; 3]; 8] = [
    [230, 97, 1],   // orange
    [31, 120, 180], // blue
    [51, 160, 44],  // green
    [202, 40, 120], // magenta
    [106, 61, 154], // purple
    [0, 158, 160],  // teal
    [177, 89, 40],  // brown
    [200, 170, 0],  // ochre
];

/// The colour of robot `index` (cycled past eight robots), sRGB bytes.
pub fn robot_color_srgb8(index: usize) -> [u8; 3] {
    ROBOTS_SRGB8[index % ROBOTS_SRGB8.len()]
}

/// The colour of robot `index` in linear RGB, for shading.
pub fn robot_color(index: usize) -> [f32; 3] {
    robot_color_srgb8(index).map(srgb_to_linear)
}

/// Unassigned targets and inactive things, linear RGB.
pub const UNASSIGNED: [f32; 3] = [0.30, 0.30, 0.30];
/// Obstacles, linear RGB (drawn semi-transparent with darker outlines).
pub const OBSTACLE: [f32; 3] = [0.35, 0.45, 0.55];
/// Opacity of obstacle faces.
pub const OBSTACLE_ALPHA: f32 = 0.35;
/// The selection highlight, linear RGB.
pub const SELECTION: [f32; 3] = [1.0, 0.85, 0.0];
/// Background (clear colour), linear RGB.
pub const BACKGROUND: [f32; 3] = [0.62, 0.66, 0.71];
/// Floor grid lines, linear RGB.
pub const GRID: [f32; 3] = [0.42, 0.45, 0.49];
/// Robot bodies closer than the safety margin to another robot (playback of a plan
/// whose robots interfere).
pub const CONTACT: [f32; 3] = [0.95, 0.12, 0.08];
/// Roadmap nodes and edges, linear RGB.
pub const ROADMAP: [f32; 3] = [0.10, 0.20, 0.45];
/// The planned path highlighted on a roadmap, linear RGB.
pub const ROADMAP_PATH: [f32; 3] = [0.90, 0.10, 0.10];

/// sRGB byte → linear value (IEC 61966-2-1).
pub fn srgb_to_linear(c: u8) -> f32 {
    let c = c as f32 / 255.0;
    if c <= 0.04045 {
        c / 12.92
    } else {
        ((c + 0.055) / 1.055).powf(2.4)
    }
}

/// Linear value → sRGB byte (IEC 61966-2-1).
pub fn linear_to_srgb8(c: f32) -> u8 {
    let c = c.clamp(0.0, 1.0);
    let s = if c <= 0.003_130_8 { c * 12.92 } else { 1.055 * c.powf(1.0 / 2.4) - 0.055 };
    (s * 255.0).round() as u8
}

/// Scales a linear colour towards black (`f` < 1) or white (`f` > 1).
pub fn shade(c: [f32; 3], f: f32) -> [f32; 3] {
    if f <= 1.0 {
        c.map(|x| x * f)
    } else {
        let t = (f - 1.0).min(1.0);
        c.map(|x| x + (1.0 - x) * t)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn srgb_round_trip() {
        for c in 0..=255u8 {
            assert_eq!(linear_to_srgb8(srgb_to_linear(c)), c);
        }
    }

    #[test]
    fn robot_colours_are_distinct() {
        for i in 0..8 {
            for j in 0..i {
                let (a, b) = (robot_color_srgb8(i), robot_color_srgb8(j));
                let d: i32 = (0..3).map(|k| (a[k] as i32 - b[k] as i32).abs()).sum();
                assert!(d > 60, "robots {i} and {j} look alike");
            }
        }
    }
}
