//! Video encoders for films, in memory (the file is written atomically at the end):
//! H.264 in MP4 (openh264, the mp4 crate) and GIF (the gif crate, one palette for the
//! whole film, only the pixels that changed stored per frame).

use image::RgbaImage;
use std::io::Cursor;

/// The container, from the output file's extension.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Format {
    /// H.264 (constrained baseline) in an MP4 file.
    Mp4,
    /// Animated GIF, looping.
    Gif,
}

impl Format {
    /// The format an output path asks for, by extension (`.mp4`, `.gif`).
    pub fn from_path(path: &std::path::Path) -> Result<Format, String> {
        match path.extension().and_then(|e| e.to_str()).map(str::to_ascii_lowercase).as_deref() {
            Some("mp4") => Ok(Format::Mp4),
            Some("gif") => Ok(Format::Gif),
            _ => Err(format!("{}: unknown video format (the name must end in .mp4 or .gif)", path.display())),
        }
    }

    /// Refuses a frame size or rate the format cannot carry.
    pub fn check(self, size: [u32; 2], fps: u32) -> Result<(), String> {
        match self {
            // 4:2:0 chroma halves both sides.
            Format::Mp4 if size[0] % 2 == 1 || size[1] % 2 == 1 => Err(format!("MP4 (H.264, 4:2:0) needs an even width and height, not {}x{}", size[0], size[1])),
            Format::Gif if size[0] > u16::MAX as u32 || size[1] > u16::MAX as u32 => Err(format!("GIF frames are at most {0}x{0} pixels", u16::MAX)),
            // Viewers show GIF frames shorter than 20 ms as 100 ms ones.
            Format::Gif if fps > 50 => Err(format!("--fps {fps}: GIF viewers slow down frames shorter than 20 ms; use 50 or less")),
            _ => Ok(()),
        }
    }
}

/// Takes a film's frames in order and gives the file's bytes at the end.
pub trait Encoder: Send {
    /// Adds the next frame (the film's size).
    fn push(&mut self, frame: &RgbaImage) -> Result<(), String>;
    /// The finished file.
    fn finish(self: Box<Self>) -> Result<Vec<u8>, String>;
}

/// An encoder for `format` at `size` and `fps` frames per second; `sample` is a frame
/// of the film (a GIF builds its palette from it).
pub fn encoder(format: Format, size: [u32; 2], fps: u32, sample: &[&RgbaImage]) -> Result<Box<dyn Encoder>, String> {
    format.check(size, fps)?;
    Ok(match format {
        Format::Mp4 => Box::new(Mp4::new(size, fps)?),
        Format::Gif => Box::new(Gif::new(size, fps, sample)?),
    })
}

/// H.264 into MP4: SPS/PPS go into the track's `avcC` box, each frame's other NAL units
/// become one length-prefixed sample.
struct Mp4 {
    h264: openh264::encoder::Encoder,
    /// The frame in YUV 4:2:0 (planes Y, U, V), reused.
    yuv: Vec<u8>,
    size: [u32; 2],
    fps: u32,
    sps: Option<Vec<u8>>,
    pps: Option<Vec<u8>>,
    /// (sample bytes, key frame) per frame.
    samples: Vec<(Vec<u8>, bool)>,
}

/// Track time units per frame (the track's timescale is `fps` times this).
const TICKS_PER_FRAME: u32 = 1000;

impl Mp4 {
    fn new(size: [u32; 2], fps: u32) -> Result<Mp4, String> {
        use openh264::encoder::{BitRate, EncoderConfig, FrameRate, IntraFramePeriod, QpRange, RateControlMode, VuiConfig};
        // About 0.1 bit per pixel and frame: 2.8 Mbit/s at 720p30, crisp for flat-shaded
        // scenes; a key frame every two seconds so players can seek.
        let bps = (size[0] as f64 * size[1] as f64 * fps as f64 * 0.1).clamp(200_000.0, 40_000_000.0) as u32;
        let config = EncoderConfig::new()
            .bitrate(BitRate::from_bps(bps))
            .max_frame_rate(FrameRate::from_hz(fps as f32))
            .rate_control_mode(RateControlMode::Bufferbased)
            .skip_frames(false)
            .qp(QpRange::new(16, 24))
            .intra_frame_period(IntraFramePeriod::from_num_frames(2 * fps))
            // Said in the stream, so players convert back with the matrix used here.
            .vui(VuiConfig::bt601());
        let h264 = openh264::encoder::Encoder::with_api_config(openh264::OpenH264API::from_source(), config).map_err(|e| format!("H.264 encoder: {e}"))?;
        Ok(Mp4 { h264, yuv: Vec::new(), size, fps, sps: None, pps: None, samples: Vec::new() })
    }
}

impl Encoder for Mp4 {
    fn push(&mut self, frame: &RgbaImage) -> Result<(), String> {
        let [w, h] = [self.size[0] as usize, self.size[1] as usize];
        rgba_to_yuv420(frame.as_raw(), w, h, &mut self.yuv);
        let stream = self.h264.encode(&Planes { data: &self.yuv, w, h }).map_err(|e| format!("H.264 encoder: {e}"))?.to_vec();
        let mut sample = Vec::with_capacity(stream.len());
        let mut key = false;
        for nal in openh264::nal_units(&stream) {
            // Strip the Annex B start code (00 00 01 or 00 00 00 01).
            let start = nal.iter().position(|&b| b == 1).map_or(0, |i| i + 1);
            let unit = &nal[start..];
            let Some(&header) = unit.first() else { continue };
            match header & 0x1f {
                7 => self.sps = Some(unit.to_vec()),
                8 => self.pps = Some(unit.to_vec()),
                t => {
                    key |= t == 5;
                    sample.extend_from_slice(&(unit.len() as u32).to_be_bytes());
                    sample.extend_from_slice(unit);
                }
            }
        }
        match (sample.is_empty(), self.samples.last_mut()) {
            // A frame the encoder skipped: the previous one stays on screen.
            (true, Some(_)) => self.samples.push((Vec::new(), false)),
            (true, None) => return Err("H.264 encoder gave no first frame".into()),
            (false, _) => self.samples.push((sample, key)),
        }
        Ok(())
    }

    fn finish(self: Box<Self>) -> Result<Vec<u8>, String> {
        let err = |e: mp4::Error| format!("MP4 writer: {e}");
        let (Some(sps), Some(pps)) = (self.sps, self.pps) else { return Err("H.264 encoder gave no parameter sets".into()) };
        let brand = |s: &str| s.parse::<mp4::FourCC>().map_err(err);
        let config = mp4::Mp4Config { major_brand: brand("isom")?, minor_version: 512, compatible_brands: vec![brand("isom")?, brand("iso2")?, brand("avc1")?, brand("mp41")?], timescale: 1000 };
        let mut w = mp4::Mp4Writer::write_start(Cursor::new(Vec::new()), &config).map_err(err)?;
        let avc = mp4::AvcConfig { width: self.size[0] as u16, height: self.size[1] as u16, seq_param_set: sps, pic_param_set: pps };
        w.add_track(&mp4::TrackConfig { track_type: mp4::TrackType::Video, timescale: self.fps * TICKS_PER_FRAME, language: "und".into(), media_conf: mp4::MediaConfig::AvcConfig(avc) })
            .map_err(err)?;
        // A skipped frame lengthens the sample before it.
        let mut runs: Vec<(Vec<u8>, bool, u32)> = Vec::new();
        for (bytes, key) in self.samples {
            match runs.last_mut() {
                Some(last) if bytes.is_empty() => last.2 += TICKS_PER_FRAME,
                _ => runs.push((bytes, key, TICKS_PER_FRAME)),
            }
        }
        let mut start = 0u64;
        for (bytes, is_sync, duration) in runs {
            w.write_sample(1, &mp4::Mp4Sample { start_time: start, duration, rendering_offset: 0, is_sync, bytes: mp4::Bytes::from(bytes) }).map_err(err)?;
            start += duration as u64;
        }
        w.write_end().map_err(err)?;
        Ok(w.into_writer().into_inner())
    }
}

/// A YUV 4:2:0 frame as [`rgba_to_yuv420`] lays it out.
struct Planes<'a> {
    data: &'a [u8],
    w: usize,
    h: usize,
}

impl openh264::formats::YUVSource for Planes<'_> {
    fn dimensions(&self) -> (usize, usize) {
        (self.w, self.h)
    }
    fn strides(&self) -> (usize, usize, usize) {
        (self.w, self.w / 2, self.w / 2)
    }
    fn y(&self) -> &[u8] {
        &self.data[..self.w * self.h]
    }
    fn u(&self) -> &[u8] {
        let n = self.w * self.h;
        &self.data[n..n + n / 4]
    }
    fn v(&self) -> &[u8] {
        let n = self.w * self.h;
        &self.data[n + n / 4..]
    }
}

/// BT.601 limited-range coefficients (Y from R, G, B; U; V) per full-scale channel,
/// as the standard gives them for 8-bit levels.
const Y_COEF: [f64; 3] = [65.481, 128.553, 24.966];
const U_COEF: [f64; 3] = [-37.797, -74.203, 112.0];
const V_COEF: [f64; 3] = [112.0, -93.786, -18.214];

/// A coefficient in 16-bit fixed point for a channel summed over `n` pixels: level =
/// Σ coef·channel / (255·n), rounded.
const fn fixed(c: f64, n: f64) -> i32 {
    let x = c * 65536.0 / (255.0 * n);
    if x < 0.0 {
        (x - 0.5) as i32
    } else {
        (x + 0.5) as i32
    }
}

const fn fixed3(c: [f64; 3], n: f64) -> [i32; 3] {
    [fixed(c[0], n), fixed(c[1], n), fixed(c[2], n)]
}

const Y_FIXED: [i32; 3] = fixed3(Y_COEF, 1.0);
const U_FIXED: [i32; 3] = fixed3(U_COEF, 4.0);
const V_FIXED: [i32; 3] = fixed3(V_COEF, 4.0);

/// `offset` + Σ coef·channel in fixed point, rounded to the nearest level and clamped.
#[inline(always)]
fn level(coef: [i32; 3], rgb: [i32; 3], offset: i32) -> u8 {
    let x = coef[0] * rgb[0] + coef[1] * rgb[1] + coef[2] * rgb[2];
    (offset + ((x + 32768) >> 16)).clamp(0, 255) as u8
}

/// RGBA (sRGB) to BT.601 limited-range YUV 4:2:0 into `out` (Y plane, then U, then V;
/// chroma from the mean of each 2×2 block), rounded to the nearest level (the crate's
/// own conversion truncates, which shifts every colour by up to a level per plane).
/// Integer arithmetic, two rows at a time: it runs on every frame of a film.
fn rgba_to_yuv420(rgba: &[u8], w: usize, h: usize, out: &mut Vec<u8>) {
    let (cw, ch) = (w / 2, h / 2);
    out.clear();
    out.resize(w * h + 2 * cw * ch, 0);
    let (y_plane, chroma) = out.split_at_mut(w * h);
    let (u_plane, v_plane) = chroma.split_at_mut(cw * ch);
    let rgb = |p: &[u8]| [p[0] as i32, p[1] as i32, p[2] as i32];
    for (y, (src, dst)) in rgba.chunks_exact(4 * w).zip(y_plane.chunks_exact_mut(w)).enumerate() {
        for (p, out) in src.chunks_exact(4).zip(dst.iter_mut()) {
            *out = level(Y_FIXED, rgb(p), 16);
        }
        if y % 2 == 1 || y / 2 >= ch {
            continue;
        }
        let below = &rgba[(y + 1) * 4 * w..][..4 * w];
        let (us, vs) = (&mut u_plane[y / 2 * cw..][..cw], &mut v_plane[y / 2 * cw..][..cw]);
        for (cx, (u, v)) in us.iter_mut().zip(vs.iter_mut()).enumerate() {
            let [a, b, c, d] = [&src[8 * cx..], &src[8 * cx + 4..], &below[8 * cx..], &below[8 * cx + 4..]].map(rgb);
            let sum = [0, 1, 2].map(|k| a[k] + b[k] + c[k] + d[k]);
            *u = level(U_FIXED, sum, 128);
            *v = level(V_FIXED, sum, 128);
        }
    }
}

/// GIF with one global palette of 255 colours (index 255 = "unchanged"), each frame
/// cropped to the pixels that changed since the one before.
struct Gif {
    writer: gif::Encoder<Vec<u8>>,
    palette: color_quant::NeuQuant,
    /// Palette index per 15-bit colour, filled as colours appear (`u8::MAX` = not yet).
    lookup: Vec<u8>,
    size: [u32; 2],
    fps: u32,
    frames: u64,
    previous: Vec<u8>,
}

const UNCHANGED: u8 = 255;

impl Gif {
    fn new(size: [u32; 2], fps: u32, sample: &[&RgbaImage]) -> Result<Gif, String> {
        // The palette learns from every 7th pixel of the sample frames.
        let mut pixels = Vec::new();
        for img in sample {
            for p in img.as_raw().chunks_exact(4).step_by(7) {
                pixels.extend_from_slice(&[p[0], p[1], p[2], 255]);
            }
        }
        if pixels.is_empty() {
            pixels.extend_from_slice(&[0, 0, 0, 255]);
        }
        let palette = color_quant::NeuQuant::new(10, 255, &pixels);
        let mut colors = palette.color_map_rgb();
        colors.resize(256 * 3, 0);
        let mut writer = gif::Encoder::new(Vec::new(), size[0] as u16, size[1] as u16, &colors).map_err(|e| format!("GIF writer: {e}"))?;
        writer.set_repeat(gif::Repeat::Infinite).map_err(|e| format!("GIF writer: {e}"))?;
        Ok(Gif { writer, palette, lookup: vec![UNCHANGED; 1 << 15], size, fps, frames: 0, previous: Vec::new() })
    }

    fn index(&mut self, p: &[u8]) -> u8 {
        let key = ((p[0] as usize >> 3) << 10) | ((p[1] as usize >> 3) << 5) | (p[2] as usize >> 3);
        if self.lookup[key] == UNCHANGED {
            // The bin's centre stands for the colours in it.
            let c = [(p[0] & 0xf8) | 4, (p[1] & 0xf8) | 4, (p[2] & 0xf8) | 4, 255];
            self.lookup[key] = self.palette.index_of(&c) as u8;
        }
        self.lookup[key]
    }
}

impl Encoder for Gif {
    fn push(&mut self, frame: &RgbaImage) -> Result<(), String> {
        let [w, h] = [self.size[0] as usize, self.size[1] as usize];
        let indices: Vec<u8> = frame.as_raw().chunks_exact(4).map(|p| self.index(p)).collect();
        // The box of pixels that changed (all of the first frame).
        let (mut x0, mut y0, mut x1, mut y1) = (w, h, 0, 0);
        if self.previous.is_empty() {
            (x0, y0, x1, y1) = (0, 0, w, h);
        } else {
            for y in 0..h {
                for x in 0..w {
                    if indices[y * w + x] != self.previous[y * w + x] {
                        (x0, y0, x1, y1) = (x0.min(x), y0.min(y), x1.max(x + 1), y1.max(y + 1));
                    }
                }
            }
            if x1 <= x0 {
                // Nothing changed: one transparent pixel carries the frame's delay.
                (x0, y0, x1, y1) = (0, 0, 1, 1);
            }
        }
        let mut buffer = Vec::with_capacity((x1 - x0) * (y1 - y0));
        for y in y0..y1 {
            for x in x0..x1 {
                let i = indices[y * w + x];
                buffer.push(if !self.previous.is_empty() && i == self.previous[y * w + x] { UNCHANGED } else { i });
            }
        }
        // Delays are whole centiseconds: round the film clock, not each frame.
        let cs = |n: u64| (n * 100 + self.fps as u64 / 2) / self.fps as u64;
        let delay = (cs(self.frames + 1) - cs(self.frames)) as u16;
        let out = gif::Frame {
            delay,
            dispose: gif::DisposalMethod::Keep,
            transparent: Some(UNCHANGED),
            left: x0 as u16,
            top: y0 as u16,
            width: (x1 - x0) as u16,
            height: (y1 - y0) as u16,
            buffer: std::borrow::Cow::Owned(buffer),
            ..gif::Frame::default()
        };
        self.writer.write_frame(&out).map_err(|e| format!("GIF writer: {e}"))?;
        self.frames += 1;
        self.previous = indices;
        Ok(())
    }

    fn finish(self: Box<Self>) -> Result<Vec<u8>, String> {
        self.writer.into_inner().map_err(|e| format!("GIF writer: {e}"))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{RngExt, SeedableRng};

    /// The standard's formula in floating point, one level value.
    fn reference(coef: [f64; 3], rgb: [f64; 3], offset: f64) -> f64 {
        (offset + (coef[0] * rgb[0] + coef[1] * rgb[1] + coef[2] * rgb[2]) / 255.0).round().clamp(0.0, 255.0)
    }

    #[test]
    fn the_fixed_point_conversion_is_the_standards_formula_within_a_level() {
        let mut rng = rand::rngs::StdRng::seed_from_u64(3);
        let (w, h) = (34, 18);
        let rgba: Vec<u8> = (0..w * h * 4).map(|_| rng.random::<u8>()).collect();
        let mut out = Vec::new();
        rgba_to_yuv420(&rgba, w, h, &mut out);
        assert_eq!(out.len(), w * h * 3 / 2);
        let px = |x: usize, y: usize| {
            let p = &rgba[(y * w + x) * 4..];
            [p[0] as f64, p[1] as f64, p[2] as f64]
        };
        let mut exact = 0;
        for y in 0..h {
            for x in 0..w {
                let want = reference(Y_COEF, px(x, y), 16.0);
                let got = out[y * w + x] as f64;
                assert!((got - want).abs() <= 1.0, "Y at {x},{y}: {got} vs {want}");
                exact += (got == want) as usize;
            }
        }
        let (cw, ch) = (w / 2, h / 2);
        for cy in 0..ch {
            for cx in 0..cw {
                let mean = [0, 1, 2].map(|k| [(0, 0), (1, 0), (0, 1), (1, 1)].iter().map(|&(dx, dy)| px(2 * cx + dx, 2 * cy + dy)[k]).sum::<f64>() / 4.0);
                for (plane, coef) in [(0, U_COEF), (1, V_COEF)] {
                    let want = reference(coef, mean, 128.0);
                    let got = out[w * h + plane * cw * ch + cy * cw + cx] as f64;
                    assert!((got - want).abs() <= 1.0, "chroma {plane} at {cx},{cy}: {got} vs {want}");
                }
            }
        }
        // Off by one only where the exact value sits within rounding of a half level.
        assert!(exact * 100 >= 99 * w * h, "{exact} of {} exact", w * h);
        // Black, white and pure red land on the standard's levels.
        let mut one = Vec::new();
        for (rgb, yuv) in [([0u8, 0, 0], [16u8, 128, 128]), ([255, 255, 255], [235, 128, 128]), ([255, 0, 0], [81, 90, 240])] {
            let frame: Vec<u8> = std::iter::repeat_n([rgb[0], rgb[1], rgb[2], 255], 4).flatten().collect();
            rgba_to_yuv420(&frame, 2, 2, &mut one);
            assert_eq!([one[0], one[4], one[5]], yuv, "{rgb:?}");
        }
    }
}
