//! The fuzz harnesses: one function per reader, fed arbitrary bytes. The cargo-fuzz
//! targets in `fuzz/` call them under libFuzzer (nightly), and `tests/fuzz_corpus.rs`
//! replays the kept corpus through the same functions on stable, so a crash found once
//! stays fixed.
//!
//! Each harness must never panic, hang or abort on any input: a reader either returns
//! an error with a message or a value. Where a value comes back, the harness also checks
//! what the rest of takt relies on — a file written from it reads back the same, the
//! numbers in it are finite — and panics (a finding) when that fails.

use crate::bench::tsplib;
use crate::cell::{csv, Cell};
use crate::robot::spec::RobotSpec;
use crate::robot::urdf::{parse_urdf, MeshFiles, UrdfOptions};
use crate::solution::Solution;
use std::path::Path;

/// A harness: bytes in, a panic on a finding.
pub type Harness = fn(&[u8]);

/// Every harness by its cargo-fuzz target name (the folder of its corpus under
/// `fuzz/corpus/`).
pub const HARNESSES: [(&str, Harness); 6] =
    [("cell_json", cell_json), ("targets_csv", targets_csv), ("robot_file", robot_file), ("urdf", urdf), ("solution_json", solution_json), ("tsplib", tsplib_file)];

/// Separates the robot file from its URDF in a `robot_file` input.
pub const ROBOT_FILE_SEPARATOR: u8 = 0;

/// The folder relative paths in fuzzed files resolve against: one that holds no files,
/// so an input can only reach the disk through an absolute path.
fn no_files_dir() -> &'static Path {
    Path::new("/nonexistent-takt-fuzz")
}

/// Text the readers take: bytes that are not UTF-8 are what `read_to_string` refuses
/// before any reader sees them.
fn text(data: &[u8]) -> Option<&str> {
    std::str::from_utf8(data).ok()
}

/// Cell JSON (`takt-cell/1`): parsed and checked; a cell that parses writes out to text
/// that parses again and writes out the same.
pub fn cell_json(data: &[u8]) {
    let Some(text) = text(data) else { return };
    let origin = Path::new("fuzz.cell.json");
    let Ok(cell) = Cell::from_json_str(text, origin, no_files_dir()) else { return };
    let written = cell.to_json_string();
    let again = Cell::from_json_str(&written, origin, no_files_dir()).unwrap_or_else(|e| panic!("a cell takt wrote does not read back: {e}\n{written}"));
    assert_same_json(&written, &again.to_json_string(), "a cell written twice");
}

/// Panics unless `first` and `second` are the same JSON, numbers equal to a relative
/// 1e-12 (files hold degrees and millimetres, takt radians and metres: a unit round trip
/// may move the last digit), naming the first place they differ.
fn assert_same_json(first: &str, second: &str, what: &str) {
    let parse = |text: &str| serde_json::from_str::<serde_json::Value>(text).unwrap_or_else(|e| panic!("{what}: not JSON: {e}"));
    if let Err(at) = same_json(&parse(first), &parse(second), String::new()) {
        panic!("{what} differs at {at}");
    }
}

fn same_json(a: &serde_json::Value, b: &serde_json::Value, at: String) -> Result<(), String> {
    use serde_json::Value;
    match (a, b) {
        (Value::Number(x), Value::Number(y)) => {
            let (x, y) = (x.as_f64().unwrap_or(f64::NAN), y.as_f64().unwrap_or(f64::NAN));
            if x == y || (x - y).abs() <= 1e-12 * x.abs().max(y.abs()) {
                Ok(())
            } else {
                Err(format!("{at}: {x} then {y}"))
            }
        }
        (Value::Array(x), Value::Array(y)) if x.len() == y.len() => x.iter().zip(y).enumerate().try_for_each(|(i, (x, y))| same_json(x, y, format!("{at}[{i}]"))),
        (Value::Object(x), Value::Object(y)) if x.len() == y.len() => x.iter().try_for_each(|(k, v)| match y.get(k) {
            Some(w) => same_json(v, w, format!("{at}.{k}")),
            None => Err(format!("{at}.{k}: missing the second time")),
        }),
        _ if a == b => Ok(()),
        _ => Err(format!("{at}: {a} then {b}")),
    }
}

/// Targets CSV: every target that comes back has a finite pose, a finite non-negative
/// process time and an id of its own.
pub fn targets_csv(data: &[u8]) {
    let Some(text) = text(data) else { return };
    let Ok(targets) = csv::import_targets(text, Path::new("fuzz.csv")) else { return };
    let mut ids = std::collections::HashSet::new();
    for t in &targets {
        assert!(ids.insert(t.id.as_str()), "duplicate id {:?} came back", t.id);
        let p = &t.pose;
        assert!(p.translation.is_finite() && p.rotation.is_finite(), "target {:?} has a non-finite pose", t.id);
        assert!(t.process_time.is_finite() && t.process_time >= 0.0, "target {:?} has process time {}", t.id, t.process_time);
    }
}

/// A robot file and its URDF, separated by one [`ROBOT_FILE_SEPARATOR`] byte: the model
/// built from both (OPW fit, limits, collision fit; no mesh files). A model that builds
/// gives finite forward kinematics at rest (joints at 0, or their nearest limit), and every inverse-kinematics solution of that
/// pose is finite, within the joint limits and reaches it.
pub fn robot_file(data: &[u8]) {
    let (spec_bytes, urdf_bytes) = match data.iter().position(|&b| b == ROBOT_FILE_SEPARATOR) {
        Some(at) => (&data[..at], &data[at + 1..]),
        None => (data, &[][..]),
    };
    let (Some(spec_text), Some(urdf_text)) = (text(spec_bytes), text(urdf_bytes)) else { return };
    let Ok(spec) = RobotSpec::parse(spec_text, Path::new("fuzz.robot.json")) else { return };
    let Ok(model) = spec.build_from_urdf_text(urdf_text, Path::new("fuzz.urdf"), MeshFiles::Embedded(&[])) else { return };
    let rest: crate::geom::Joints = std::array::from_fn(|i| 0.0f64.max(model.joints[i].lower).min(model.joints[i].upper));
    let flange = model.fk(&rest);
    assert!(flange.translation.is_finite() && flange.rotation.is_finite(), "forward kinematics at rest is not finite");
    let mut solutions = Vec::new();
    model.ik(&flange, &mut solutions);
    let reach = flange.translation.length().max(1.0);
    for q in &solutions {
        for (i, j) in model.joints.iter().enumerate() {
            assert!(q[i].is_finite() && q[i] >= j.lower - 1e-9 && q[i] <= j.upper + 1e-9, "IK joint {i} = {} outside [{}, {}]", q[i], j.lower, j.upper);
        }
        let error = (model.fk(q).translation - flange.translation).length();
        assert!(error <= 1e-6 * reach, "an IK solution misses the pose by {error} m");
    }
}

/// A URDF alone: the kinematic chain to the default tip, meshes skipped.
pub fn urdf(data: &[u8]) {
    let Some(text) = text(data) else { return };
    let options = UrdfOptions { tip: None, load_meshes: false };
    let _ = parse_urdf(text, Path::new("fuzz.urdf"), MeshFiles::Embedded(&[]), &options);
}

/// Solution JSON (`takt-solution/1` and `/2`): a solution that parses writes out to text
/// that parses again and writes out the same.
pub fn solution_json(data: &[u8]) {
    let Some(text) = text(data) else { return };
    let origin = Path::new("fuzz.solution.json");
    let Ok(solution) = Solution::from_json_str(text, origin) else { return };
    let written = solution.to_json_string();
    let again = Solution::from_json_str(&written, origin).unwrap_or_else(|e| panic!("a solution takt wrote does not read back: {e}\n{written}"));
    assert_same_json(&written, &again.to_json_string(), "a solution written twice");
}

/// TSPLIB, GTSPLIB and Set-I files, and TSPLIB tours: a file that parses gives a
/// distance for every pair of nodes (the matrix the benchmarks build).
pub fn tsplib_file(data: &[u8]) {
    let Some(text) = text(data) else { return };
    let path = Path::new("fuzz.tsp");
    let _ = tsplib::parse_tour(path, text);
    let Ok(file) = tsplib::parse(path, text) else { return };
    // Bounded so that a large, valid file costs the fuzzer no more than a small one.
    if file.dimension <= 200 {
        let _ = file.distance_matrix();
    }
}
