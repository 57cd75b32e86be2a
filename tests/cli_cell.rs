//! Bad input through the real binary: malformed URDF, missing mesh, and cell files with
//! a NaN, a duplicate target id or an unknown robot model all exit 2 naming the problem.

use crate::common;

use std::process::{Command, Output};

fn takt(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_takt")).args(args).output().expect("run takt")
}

fn assert_exit2(out: &Output, needles: &[&str]) {
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "stderr: {err}");
    for n in needles {
        assert!(err.contains(n), "missing {n:?} in: {err}");
    }
}

const FIXTURE: &str = "tests/fixtures/cells/two_robots.cell.json";

#[test]
fn cell_problems_exit_2() {
    let dir = tempfile::tempdir().unwrap();
    let text = std::fs::read_to_string(FIXTURE).unwrap();
    let write = |name: &str, t: String| {
        let p = dir.path().join(name);
        std::fs::write(&p, t).unwrap();
        p
    };
    let nan = write("nan.cell.json", text.replace("[200, 0, 700]", "[200, NaN, 700]"));
    assert_exit2(&takt(&["validate", nan.to_str().unwrap()]), &["nan.cell.json", "W002", "finite"]);
    let dup = write("dup.cell.json", text.replace("\"id\": \"W003\"", "\"id\": \"W001\""));
    assert_exit2(&takt(&["validate", dup.to_str().unwrap()]), &["duplicate", "W001"]);
    let model = write("model.cell.json", text.replace("\"abb-irb2400-10\"", "\"abb-irb9999\""));
    assert_exit2(&takt(&["validate", model.to_str().unwrap()]), &["abb-irb9999", "fanuc-r2000ic-165f"]);
    let far = write("far.cell.json", text.replace("[200, 0, 700]", "[20000, 0, 700]"));
    assert_exit2(&takt(&["validate", far.to_str().unwrap()]), &["W002"]);
    // The same problems stop `solve` too.
    assert_exit2(&takt(&["solve", nan.to_str().unwrap(), "--no-plan"]), &["W002"]);
    // JSON report.
    let out = takt(&["validate", dup.to_str().unwrap(), "--json"]);
    assert_eq!(out.status.code(), Some(2));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["valid"], false);
    assert!(!v["problems"].as_array().unwrap().is_empty());
    // A good cell is valid.
    assert!(takt(&["validate", FIXTURE]).status.success());
}

#[test]
fn robot_description_problems_exit_2() {
    let dir = tempfile::tempdir().unwrap();
    let bad = dir.path().join("bad.urdf");
    std::fs::write(&bad, "<robot name=\"x\"><link name=\"a\"></robot").unwrap();
    assert_exit2(&takt(&["fk", bad.to_str().unwrap(), "--joints", "0,0,0,0,0,0"]), &["bad.urdf", "malformed URDF"]);
    let Some(shared) = common::shared() else { return };
    // The IRB 2400 URDF without its meshes folder.
    let copy = dir.path().join("irb2400.urdf");
    std::fs::copy(shared.join("robots/abb_irb2400/irb2400.urdf"), &copy).unwrap();
    assert_exit2(&takt(&["ik", copy.to_str().unwrap(), "--pose", "900,0,1000,180,0,0"]), &["base_link", "not found"]);
    // With its meshes it loads, and OPW is extracted from the chain.
    let urdf = shared.join("robots/abb_irb2400/irb2400.urdf");
    let out = takt(&["ik", urdf.to_str().unwrap(), "--pose", "900,0,1000,180,0,0", "--json"]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
}

#[test]
fn import_adds_csv_targets_and_keeps_the_old_file() {
    let dir = tempfile::tempdir().unwrap();
    let cell = dir.path().join("c.cell.json");
    std::fs::copy(FIXTURE, &cell).unwrap();
    let csv = dir.path().join("t.csv");
    std::fs::write(&csv, "id,x,y,z,w,p,r,process_time\n# two more welds\nW101, 100, -200, 800, 180, 0, 0, 0.4\nW102,0,-300,900,180,0,0\n").unwrap();
    let out = takt(&["import", cell.to_str().unwrap(), csv.to_str().unwrap()]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let loaded = takt::cell::Cell::load(&cell).unwrap();
    assert_eq!(loaded.targets.len(), 6);
    let w101 = &loaded.targets[loaded.target_index("W101").unwrap()];
    assert!((w101.process_time - 0.4).abs() < 1e-12);
    assert!(dir.path().join("c.cell.json.bak").exists(), "the previous file is kept");
    // Importing the same ids again is refused, naming them, and the file is unchanged.
    let before = std::fs::read_to_string(&cell).unwrap();
    assert_exit2(&takt(&["import", cell.to_str().unwrap(), csv.to_str().unwrap()]), &["W101", "duplicate"]);
    assert_eq!(std::fs::read_to_string(&cell).unwrap(), before);
    // A bad line names its line and column.
    std::fs::write(&csv, "W201,1,2,abc,0,0,0\n").unwrap();
    assert_exit2(&takt(&["import", cell.to_str().unwrap(), csv.to_str().unwrap()]), &["line 1", "abc"]);
}

/// A weld that only a path through a neighbour standing at home reaches (p1's rear
/// sill spot back where it was before the demo cells were mended, 250 mm from R1):
/// `validate` still calls the cell valid (it can be solved) but warns, naming the
/// target and what touches what, as text and in `--json`.
#[test]
fn a_weld_inside_a_neighbours_home_volume_is_warned_about() {
    let dir = tempfile::tempdir().unwrap();
    let text = std::fs::read_to_string("assets/cells/p1.cell.json").unwrap();
    let moved = text.replace("[-1400, -860, 850]", "[-1150, -860, 850]");
    assert_ne!(moved, text, "p1's rear sill spot is where this test expects it");
    let path = dir.path().join("blocked.cell.json");
    std::fs::write(&path, moved).unwrap();
    let o = takt(&["validate", path.to_str().unwrap()]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(o.status.success(), "{err}");
    for needle in ["warning: 1 target only reachable inside a neighbour's home volume", "W002", "R2 reaches it", "'R1 at home: link_1'", "no interlock"] {
        assert!(err.contains(needle), "missing {needle:?} in: {err}");
    }
    let o = takt(&["validate", path.to_str().unwrap(), "--json"]);
    assert!(o.status.success());
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["valid"], true);
    assert!(v["warnings"][0].as_str().unwrap().contains("W002"), "{v}");
    // The demo cell itself has nothing to warn about.
    let o = takt(&["validate", "assets/cells/p1.cell.json", "--json"]);
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["warnings"], serde_json::json!([]), "{v}");
}
