//! `takt record`: the films decode (read back with the same crates that wrote them, by
//! their own decoders: openh264's decoder for the H.264 samples of the mp4 reader, the gif
//! crate's reader) to the promised frame count, size and duration, and a frame at a
//! known time matches `takt render --at` of the same instant — closer than a frame of
//! another instant does. Bad options exit 2 and leave an old file alone.
//! With `CI` set, a missing graphics adapter fails these tests instead of skipping them.

use crate::common;

use std::path::Path;
use std::process::Command;

const CELL: &str = "assets/cells/p1.cell.json";
const SOLUTION: &str = "tests/fixtures/render/p1.solution.json";
const SIZE: [u32; 2] = [320, 180];
const FPS: u32 = 10;
const SPEED: f64 = 1.0;

fn takt(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_takt")).args(args).output().expect("takt runs")
}

/// Records the p1 fixture into `out`; returns the `--json` report.
fn record(out: &Path, extra: &[&str]) -> serde_json::Value {
    let size = format!("{}x{}", SIZE[0], SIZE[1]);
    let (fps, speed) = (FPS.to_string(), SPEED.to_string());
    let mut args = vec!["record", CELL, SOLUTION, "--out", out.to_str().unwrap(), "--size", &size, "--fps", &fps, "--speed", &speed, "--json"];
    args.extend_from_slice(extra);
    let o = takt(&args);
    assert!(o.status.success(), "record failed: {}", String::from_utf8_lossy(&o.stderr));
    serde_json::from_slice(&o.stdout).expect("--json report")
}

/// `takt render --at t` of the same film size.
fn still(dir: &Path, t: f64) -> image::RgbaImage {
    let out = dir.join(format!("at_{t}.png"));
    let size = format!("{}x{}", SIZE[0], SIZE[1]);
    let o = takt(&["render", CELL, "--solution", SOLUTION, "--at", &t.to_string(), "--size", &size, "--out", out.to_str().unwrap()]);
    assert!(o.status.success(), "render --at failed: {}", String::from_utf8_lossy(&o.stderr));
    image::open(&out).unwrap().to_rgba8()
}

/// Mean absolute channel difference (RGB), 0–255.
fn mean_difference(a: &image::RgbaImage, b: &image::RgbaImage) -> f64 {
    assert_eq!(a.dimensions(), b.dimensions());
    let sum: u64 = a.pixels().zip(b.pixels()).map(|(p, q)| (0..3).map(|k| (p.0[k] as i64 - q.0[k] as i64).unsigned_abs()).sum::<u64>()).sum();
    sum as f64 / (a.width() * a.height() * 3) as f64
}

/// `img` averaged over 4×4 blocks: what survives a lossy codec (its error is mostly
/// high-frequency: edges, thin lines).
fn blocks(img: &image::RgbaImage) -> image::RgbaImage {
    image::imageops::resize(img, img.width() / 4, img.height() / 4, image::imageops::FilterType::Triangle)
}

/// Every frame of an MP4 file, decoded to RGBA, with the track's timescale and the
/// samples' durations.
fn decode_mp4(path: &Path) -> (Vec<image::RgbaImage>, u32, Vec<u32>, [u16; 2]) {
    let bytes = std::fs::read(path).unwrap();
    let size = bytes.len() as u64;
    let mut reader = mp4::Mp4Reader::read_header(std::io::Cursor::new(bytes), size).expect("an MP4 header");
    let (&id, track) = reader.tracks().iter().next().expect("one track");
    let dims = [track.width(), track.height()];
    let timescale = track.timescale();
    let (sps, pps) = (track.sequence_parameter_set().unwrap().to_vec(), track.picture_parameter_set().unwrap().to_vec());
    let count = reader.sample_count(id).unwrap();
    let mut decoder = openh264::decoder::Decoder::new().unwrap();
    let (mut frames, mut durations) = (Vec::new(), Vec::new());
    for s in 1..=count {
        let sample = reader.read_sample(id, s).unwrap().expect("a sample");
        durations.push(sample.duration);
        // Length-prefixed NAL units back to Annex B, parameter sets first.
        let mut annex_b = Vec::new();
        if s == 1 {
            for ps in [&sps, &pps] {
                annex_b.extend_from_slice(&[0, 0, 0, 1]);
                annex_b.extend_from_slice(ps);
            }
        }
        let mut rest: &[u8] = &sample.bytes;
        while rest.len() >= 4 {
            let n = u32::from_be_bytes([rest[0], rest[1], rest[2], rest[3]]) as usize;
            annex_b.extend_from_slice(&[0, 0, 0, 1]);
            annex_b.extend_from_slice(&rest[4..4 + n]);
            rest = &rest[4 + n..];
        }
        let yuv = decoder.decode(&annex_b).expect("decodes").expect("a picture per sample");
        use openh264::formats::YUVSource;
        let (w, h) = yuv.dimensions();
        let mut rgba = vec![0u8; w * h * 4];
        yuv.write_rgba8(&mut rgba);
        frames.push(image::RgbaImage::from_raw(w as u32, h as u32, rgba).unwrap());
    }
    (frames, timescale, durations, dims)
}

/// Every frame of a GIF, composited (each frame drawn over the one before), with its
/// delay in centiseconds.
fn decode_gif(path: &Path) -> (Vec<image::RgbaImage>, Vec<u16>, gif::Repeat) {
    let mut options = gif::DecodeOptions::new();
    options.set_color_output(gif::ColorOutput::RGBA);
    let mut d = options.read_info(std::fs::File::open(path).unwrap()).expect("a GIF header");
    let (w, h) = (d.width() as u32, d.height() as u32);
    let mut canvas = image::RgbaImage::new(w, h);
    let (mut frames, mut delays) = (Vec::new(), Vec::new());
    while let Some(f) = d.read_next_frame().expect("a frame") {
        for y in 0..f.height as u32 {
            for x in 0..f.width as u32 {
                let i = ((y * f.width as u32 + x) * 4) as usize;
                let p = &f.buffer[i..i + 4];
                if p[3] > 0 {
                    canvas.put_pixel(f.left as u32 + x, f.top as u32 + y, image::Rgba([p[0], p[1], p[2], 255]));
                }
            }
        }
        delays.push(f.delay);
        frames.push(canvas.clone());
    }
    (frames, delays, d.repeat())
}

fn temp() -> tempfile::TempDir {
    tempfile::tempdir().unwrap()
}

#[test]
fn an_mp4_decodes_to_the_frames_size_and_duration_promised_and_matches_render_at() {
    if !common::adapter_available() {
        return;
    }
    let dir = temp();
    let out = dir.path().join("cycle.mp4");
    let report = record(&out, &[]);
    let frames = report["frames"].as_u64().unwrap() as usize;
    let (decoded, timescale, durations, dims) = decode_mp4(&out);
    assert_eq!(dims, [SIZE[0] as u16, SIZE[1] as u16]);
    assert_eq!(decoded.len(), frames, "one picture per film frame");
    assert!(decoded.iter().all(|f| f.dimensions() == (SIZE[0], SIZE[1])));
    let seconds = durations.iter().map(|&d| d as f64).sum::<f64>() / timescale as f64;
    assert!((seconds - frames as f64 / FPS as f64).abs() < 1e-9, "{seconds} s of video for {frames} frames at {FPS} fps");
    assert!((report["duration_s"].as_f64().unwrap() - seconds).abs() < 1e-9);
    // The cycle time and the film length agree: frames = cycle / speed × fps + 1.
    let cycle = takt::solution::Solution::load(Path::new(SOLUTION)).unwrap().cycle_time;
    assert_eq!(frames, (cycle / SPEED * FPS as f64).round() as usize + 1);

    // Frame k shows cycle time k / fps × speed.
    let k = frames / 2;
    let t = k as f64 / FPS as f64 * SPEED;
    let frame = blocks(&decoded[k]);
    let same = mean_difference(&frame, &blocks(&still(dir.path(), t)));
    let other = mean_difference(&frame, &blocks(&still(dir.path(), (t + 1.0).min(cycle))));
    eprintln!("frame {k} vs render --at {t}: {same:.2}; 1 s later: {other:.2}");
    assert!(same < 2.0, "frame {k} vs render --at {t}: mean difference {same:.2}");
    assert!(other > 2.0 * same, "another instant must differ more: {other:.2} vs {same:.2}");
}

#[test]
fn a_gif_decodes_to_the_frames_promised_loops_and_matches_render_at() {
    if !common::adapter_available() {
        return;
    }
    let dir = temp();
    let out = dir.path().join("cycle.gif");
    let report = record(&out, &["--view", "iso"]);
    let frames = report["frames"].as_u64().unwrap() as usize;
    let (decoded, delays, repeat) = decode_gif(&out);
    assert_eq!(decoded.len(), frames);
    assert_eq!(repeat, gif::Repeat::Infinite);
    assert!(decoded.iter().all(|f| f.dimensions() == (SIZE[0], SIZE[1])));
    // Whole centiseconds, rounded on the film clock: the sum is the duration to 1 cs.
    let seconds = delays.iter().map(|&d| d as f64).sum::<f64>() / 100.0;
    assert!((seconds - frames as f64 / FPS as f64).abs() <= 0.01, "{seconds} s");
    let k = frames / 3;
    let t = k as f64 / FPS as f64 * SPEED;
    let same = mean_difference(&decoded[k], &still(dir.path(), t));
    eprintln!("GIF frame {k} vs render --at {t}: {same:.2}");
    assert!(same < 4.0, "GIF frame {k} vs render --at {t}: {same:.2}");
}

#[test]
fn an_orbit_film_turns_the_camera() {
    if !common::adapter_available() {
        return;
    }
    let dir = temp();
    let out = dir.path().join("orbit.mp4");
    record(&out, &["--view", "orbit", "--loops", "2"]);
    let (decoded, ..) = decode_mp4(&out);
    let n = decoded.len();
    // Same instant of the cycle (start of each loop), half a turn apart: different views.
    let half = (n - 1) / 2;
    assert!(mean_difference(&decoded[0], &decoded[half]) > 5.0);
}

fn expect_bad_input(args: &[&str], needle: &str) {
    let o = takt(args);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{args:?}: {err}");
    assert!(err.contains(needle), "{args:?}: expected '{needle}' in: {err}");
}

#[test]
fn bad_options_exit_2_naming_the_option_and_keep_the_old_file() {
    let dir = temp();
    let mp4 = dir.path().join("old.mp4");
    std::fs::write(&mp4, b"an old film").unwrap();
    let m = mp4.to_str().unwrap();
    let gif = dir.path().join("x.gif");
    let g = gif.to_str().unwrap();
    expect_bad_input(&["record", CELL, SOLUTION, "--out", m, "--size", "321x180"], "even width");
    expect_bad_input(&["record", CELL, SOLUTION, "--out", m, "--fps", "0"], "--fps");
    expect_bad_input(&["record", CELL, SOLUTION, "--out", m, "--speed", "NaN"], "--speed");
    expect_bad_input(&["record", CELL, SOLUTION, "--out", m, "--loops", "0"], "--loops");
    expect_bad_input(&["record", CELL, SOLUTION, "--out", m, "--view", "aerial"], "--view");
    expect_bad_input(&["record", CELL, SOLUTION, "--out", g, "--fps", "60"], "20 ms");
    expect_bad_input(&["record", CELL, SOLUTION, "--out", &dir.path().join("x.avi").to_string_lossy()], ".mp4 or .gif");
    expect_bad_input(&["record", CELL, SOLUTION, "--out", g, "--size", "0x0"], "--size");
    expect_bad_input(&["record", "assets/cells/p4.cell.json", SOLUTION, "--out", m], "does not belong");
    assert_eq!(std::fs::read(&mp4).unwrap(), b"an old film");
    // render --at: needs a solution, a time inside the cycle.
    let png = dir.path().join("x.png");
    let p = png.to_str().unwrap();
    expect_bad_input(&["render", CELL, "--at", "1", "--out", p], "--solution");
    expect_bad_input(&["render", CELL, "--solution", SOLUTION, "--at", "-1", "--out", p], "--at");
    expect_bad_input(&["render", CELL, "--solution", SOLUTION, "--at", "1e9", "--out", p], "after the cycle");
}

/// The output may not be one of the inputs.
#[test]
fn the_film_never_overwrites_its_inputs() {
    let dir = temp();
    let cell = dir.path().join("c.gif");
    std::fs::copy(CELL, &cell).unwrap();
    let before = std::fs::read(&cell).unwrap();
    let o = takt(&["record", cell.to_str().unwrap(), SOLUTION, "--out", cell.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2), "{}", String::from_utf8_lossy(&o.stderr));
    assert_eq!(std::fs::read(&cell).unwrap(), before);
}
