//! `takt render` through the real binary: a PNG of the requested size, bad sizes, views
//! and foreign solutions exit 2, an unwritable output exits 1 leaving no file, and a
//! missing graphics adapter exits 1 naming the package that provides one.

use crate::common;

use std::path::Path;
use std::process::{Command, Output};

const CELL: &str = "assets/cells/p1.cell.json";
const SOLUTION: &str = "tests/fixtures/render/p1.solution.json";

fn takt(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_takt")).args(args).output().expect("run takt")
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

#[test]
fn renders_a_png_of_the_requested_size() {
    if !common::adapter_available() {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let png = dir.path().join("p1.png");
    let o = takt(&["render", CELL, "--solution", SOLUTION, "--out", png.to_str().unwrap(), "--size", "320x200", "--view", "front", "--json"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let img = image::open(&png).unwrap();
    assert_eq!((img.width(), img.height()), (320, 200));
    let report: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    for key in ["adapter", "startup_s", "first_frame_s", "frame_s", "encode_s"] {
        assert!(report.get(key).is_some(), "{key} missing in {report}");
    }

    // With a robot's roadmap (built into a private cache folder).
    let with_prm = dir.path().join("prm.png");
    let o = Command::new(env!("CARGO_BIN_EXE_takt"))
        .args(["render", CELL, "--solution", SOLUTION, "--prm", "R1", "--out", with_prm.to_str().unwrap(), "--size", "320x200", "--view", "front"])
        .env("XDG_CACHE_HOME", dir.path().join("cache"))
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let plain = image::open(&png).unwrap().to_rgba8();
    let prm = image::open(&with_prm).unwrap().to_rgba8();
    let roadmap_blue = takt::render::palette::ROADMAP.map(takt::render::palette::linear_to_srgb8);
    let count = |img: &image::RgbaImage| img.pixels().filter(|p| (0..3).all(|k| p[k].abs_diff(roadmap_blue[k]) < 40)).count();
    assert!(count(&prm) > count(&plain) + 100, "the roadmap adds its colour: {} vs {}", count(&prm), count(&plain));
}

#[test]
fn bad_input_exits_2() {
    let dir = tempfile::tempdir().unwrap();
    let png = dir.path().join("x.png");
    let out = png.to_str().unwrap();
    for (args, needle) in [
        (vec!["render", CELL, "--out", out, "--size", "0x0"], "--size"),
        (vec!["render", CELL, "--out", out, "--size", "99999x99999"], "8192"),
        (vec!["render", CELL, "--out", out, "--view", "diagonal"], "diagonal"),
        (vec!["render", CELL, "--out", out, "--prm", "R9"], "R9"),
        (vec!["render", "no/such.cell.json", "--out", out], "no/such.cell.json"),
    ] {
        let o = takt(&args);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {}", stderr(&o));
        assert!(stderr(&o).contains(needle), "{args:?}: {needle:?} not in {}", stderr(&o));
    }
    // A solution of another cell: a robot the cell does not have.
    let text = std::fs::read_to_string(SOLUTION).unwrap().replace("\"R1\"", "\"R77\"");
    let foreign = dir.path().join("foreign.solution.json");
    std::fs::write(&foreign, text).unwrap();
    let o = takt(&["render", CELL, "--solution", foreign.to_str().unwrap(), "--out", out]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("R77"), "{}", stderr(&o));
    assert!(!png.exists(), "no PNG after bad input");
}

#[test]
fn unwritable_output_exits_1_without_a_file() {
    if !common::adapter_available() {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let target = dir.path().join("missing-folder").join("x.png");
    let o = takt(&["render", CELL, "--out", target.to_str().unwrap(), "--size", "64x64"]);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    assert!(stderr(&o).contains("missing-folder"), "{}", stderr(&o));
    assert!(!Path::new(&target).exists());
    let leftovers: Vec<_> = std::fs::read_dir(dir.path()).unwrap().collect();
    assert!(leftovers.is_empty(), "partial files left: {leftovers:?}");
}

#[test]
fn no_adapter_exits_1_naming_the_package() {
    let dir = tempfile::tempdir().unwrap();
    let png = dir.path().join("x.png");
    // No Metal on Linux: wgpu finds no adapter at all.
    let o = Command::new(env!("CARGO_BIN_EXE_takt")).args(["render", CELL, "--out", png.to_str().unwrap(), "--size", "64x64"]).env("WGPU_BACKEND", "metal").output().unwrap();
    if cfg!(target_os = "linux") {
        assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
        assert!(stderr(&o).contains("mesa-vulkan-drivers"), "{}", stderr(&o));
        assert!(!png.exists());
    }
}
