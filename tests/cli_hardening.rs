//! Bad input at the command line: budgets and thread counts beyond what can run,
//! outputs that are the command's own input or not regular files, negative sizes —
//! each a clear message and exit 2, never a panic, and the user's files untouched.

use std::path::Path;
use std::process::{Command, Output};

const CELL: &str = "tests/fixtures/cells/two_robots.cell.json";

fn takt(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_takt")).args(args).output().expect("run takt")
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// Exit 2 with a message containing every one of `words`, and no panic.
fn refused(o: &Output, words: &[&str]) {
    let e = stderr(o);
    assert_eq!(o.status.code(), Some(2), "{e}");
    assert!(!e.contains("panicked"), "{e}");
    for w in words {
        assert!(e.contains(w), "'{w}' missing in: {e}");
    }
}

#[test]
fn budgets_beyond_the_limit_are_refused_naming_it() {
    refused(&takt(&["solve", CELL, "--no-plan", "--seconds", "1e20"]), &["--seconds", "30 days"]);
    refused(&takt(&["solve", CELL, "--no-plan", "--seconds", "-1"]), &["--seconds"]);
    let mtsp = "../shared/bench/mtsplib";
    if Path::new(mtsp).is_dir() {
        let file = std::fs::read_dir(mtsp).unwrap().filter_map(|e| e.ok()).map(|e| e.path()).find(|p| p.extension().is_some_and(|x| x == "tsp"));
        if let Some(f) = file {
            refused(&takt(&["bench", "mtsp", f.to_str().unwrap(), "--salesmen", "2", "--seconds", "1e20"]), &["--seconds", "30 days"]);
        }
    }
    refused(&takt(&["bench", "paper", "--seconds", "1e20"]), &["--seconds"]);
    // The cell's own budget is checked when the cell is read.
    let dir = tempfile::tempdir().unwrap();
    let text = std::fs::read_to_string(CELL).unwrap();
    let mut doc: serde_json::Value = serde_json::from_str(&text).unwrap();
    doc["settings"]["seconds"] = serde_json::json!(1e20);
    let p = dir.path().join("c.cell.json");
    std::fs::write(&p, doc.to_string()).unwrap();
    refused(&takt(&["solve", p.to_str().unwrap(), "--no-plan"]), &["settings.seconds", "30 days"]);
}

#[test]
fn thread_counts_that_cannot_start_are_refused() {
    refused(&takt(&["solve", CELL, "--no-plan", "--threads", "100000", "--seconds", "1"]), &["--threads", "256"]);
    refused(&takt(&["bench", "paper", "--threads", "100000"]), &["--threads"]);
}

#[test]
fn an_output_that_is_the_input_is_refused_and_the_input_kept() {
    let dir = tempfile::tempdir().unwrap();
    let cell = dir.path().join("c.cell.json");
    std::fs::copy(CELL, &cell).unwrap();
    let before = std::fs::read(&cell).unwrap();
    let c = cell.to_str().unwrap();
    refused(&takt(&["solve", c, "--no-plan", "--seconds", "1", "--out", c]), &["--out", "input"]);
    // Through another spelling of the same path too.
    let other = dir.path().join(".").join("c.cell.json");
    refused(&takt(&["solve", c, "--no-plan", "--seconds", "1", "--out", other.to_str().unwrap()]), &["--out", "input"]);
    refused(&takt(&["render", c, "--out", c]), &["--out", "input"]);
    assert_eq!(std::fs::read(&cell).unwrap(), before, "the cell is untouched");
    assert!(!dir.path().join("c.cell.json.bak").exists());
}

#[cfg(unix)]
#[test]
fn an_output_that_is_a_pipe_is_refused_and_stays_a_pipe() {
    use std::os::unix::fs::FileTypeExt;
    let dir = tempfile::tempdir().unwrap();
    let fifo = dir.path().join("out.json");
    let made = Command::new("mkfifo").arg(&fifo).status();
    if !made.is_ok_and(|s| s.success()) {
        eprintln!("skipping: mkfifo is not available");
        return;
    }
    refused(&takt(&["solve", CELL, "--no-plan", "--seconds", "1", "--out", fifo.to_str().unwrap()]), &["--out", "not a regular file"]);
    refused(&takt(&["render", CELL, "--out", fifo.to_str().unwrap()]), &["--out", "not a regular file"]);
    assert!(std::fs::metadata(&fifo).unwrap().file_type().is_fifo());
}

#[test]
fn a_negative_size_is_named() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("x.png");
    refused(&takt(&["render", CELL, "--out", out.to_str().unwrap(), "--size", "-5x10"]), &["--size"]);
    assert!(!out.exists());
}

/// A URDF variant of the built-in FANUC written next to nothing else (no meshes).
fn urdf_variant(dir: &Path, name: &str, edit: impl Fn(String) -> String) -> String {
    let text = std::fs::read_to_string("assets/robots/fanuc-r2000ic-165f.urdf").unwrap();
    let p = dir.join(name);
    std::fs::write(&p, edit(text)).unwrap();
    p.to_str().unwrap().to_string()
}

const J6_LIMIT: &str = r#"<limit lower="-6.283185307179586" upper="6.283185307179586" effort="0" velocity="4.537856055185257"/>"#;

#[test]
fn urdfs_that_would_hang_or_overflow_are_refused() {
    let dir = tempfile::tempdir().unwrap();
    let pose = ["--pose", "1500,0,1200,180,0,0"];
    // A detached part of the tree closed on itself (fixed joints A → B → A, C under A).
    let cycle = urdf_variant(dir.path(), "cycle.urdf", |t| {
        t.replace(
            "</robot>",
            r#"<link name="A"/><link name="B"/><link name="C"/>
  <joint name="ab" type="fixed"><parent link="A"/><child link="B"/></joint>
  <joint name="ba" type="fixed"><parent link="B"/><child link="A"/></joint>
  <joint name="ac" type="fixed"><parent link="A"/><child link="C"/></joint>
</robot>"#,
        )
    });
    let mut args = vec!["ik", cycle.as_str()];
    args.extend(pose);
    refused(&takt(&args), &["cycle"]);
    // Elements nested 100,000 deep (the XML parser recurses per level).
    let deep = urdf_variant(dir.path(), "deep.urdf", |t| t.replacen("<link name=\"link_1\">", &format!("<link name=\"link_1\">{}{}", "<a>".repeat(100_000), "</a>".repeat(100_000)), 1));
    let mut args = vec!["ik", deep.as_str()];
    args.extend(pose);
    refused(&takt(&args), &["nest"]);
    // Limits of ±1e300 (the IK enumerates extra turns within the limits).
    let wide = urdf_variant(dir.path(), "wide.urdf", |t| t.replace(J6_LIMIT, r#"<limit lower="-1e300" upper="1e300" effort="0" velocity="4.5"/>"#));
    let mut args = vec!["ik", wide.as_str()];
    args.extend(pose);
    refused(&takt(&args), &["joint_6", "turns"]);
    // A speed of 1e-308 rad/s (times would overflow to infinity).
    let slow = urdf_variant(dir.path(), "slow.urdf", |t| t.replace(J6_LIMIT, r#"<limit lower="-6.28" upper="6.28" effort="0" velocity="1e-308"/>"#));
    let mut args = vec!["ik", slow.as_str()];
    args.extend(pose);
    refused(&takt(&args), &["joint_6", "velocity"]);
}

#[test]
fn a_spin_step_too_fine_to_sample_is_named() {
    let dir = tempfile::tempdir().unwrap();
    let mut doc: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(CELL).unwrap()).unwrap();
    doc["targets"][0]["spin_step"] = serde_json::json!(1e-7);
    let p = dir.path().join("c.cell.json");
    std::fs::write(&p, doc.to_string()).unwrap();
    refused(&takt(&["validate", p.to_str().unwrap()]), &["spin_step", "0.1°"]);
}

#[test]
fn tsplib_sizes_beyond_memory_and_a_node_twice_in_one_set_are_named() {
    let dir = tempfile::tempdir().unwrap();
    let huge = dir.path().join("huge.tsp");
    std::fs::write(&huge, "NAME : huge\nTYPE : TSP\nDIMENSION : 1000000000000\nEDGE_WEIGHT_TYPE : EUC_2D\nNODE_COORD_SECTION\n1 0 0\nEOF\n").unwrap();
    refused(&takt(&["bench", "mtsp", huge.to_str().unwrap(), "--salesmen", "2", "--seconds", "1"]), &["DIMENSION", "1000000"]);
    let sets = dir.path().join("sets.gtsp");
    std::fs::write(&sets, "NAME : s\nTYPE : GTSP\nDIMENSION : 3\nGTSP_SETS : 1000000000000000\nEDGE_WEIGHT_TYPE : EUC_2D\nNODE_COORD_SECTION\n1 0 0\n2 1 0\n3 0 1\nEOF\n").unwrap();
    refused(&takt(&["bench", "gtsp", sets.to_str().unwrap(), "--seconds", "1"]), &["GTSP_SETS"]);
    let twice = dir.path().join("twice.gtsp");
    std::fs::write(&twice, "NAME : t\nTYPE : GTSP\nDIMENSION : 3\nGTSP_SETS : 2\nEDGE_WEIGHT_TYPE : EUC_2D\nNODE_COORD_SECTION\n1 0 0\n2 1 0\n3 0 1\nGTSP_SET_SECTION\n1 1 1 -1\n2 2 3 -1\nEOF\n")
        .unwrap();
    refused(&takt(&["bench", "gtsp", twice.to_str().unwrap(), "--seconds", "1"]), &["listed twice in set 1"]);
}

#[test]
fn an_array_of_the_wrong_length_names_its_field() {
    let dir = tempfile::tempdir().unwrap();
    let base: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(CELL).unwrap()).unwrap();
    for (edit, field, counts) in [
        ((|d: &mut serde_json::Value| d["targets"][0]["xyz"] = serde_json::json!([1, 2, 3, 4])) as fn(&mut serde_json::Value), "targets[0].xyz", "invalid length 4"),
        (|d: &mut serde_json::Value| d["robots"][0]["home"] = serde_json::json!([0, 0, 0, 0, 0, 0, 0]), "robots[0].home", "invalid length 7"),
        (|d: &mut serde_json::Value| d["targets"][0]["wpr"] = serde_json::json!([180, 0]), "targets[0].wpr", "invalid length 2"),
    ] {
        let mut doc = base.clone();
        edit(&mut doc);
        let p = dir.path().join("c.cell.json");
        std::fs::write(&p, serde_json::to_string_pretty(&doc).unwrap()).unwrap();
        refused(&takt(&["validate", p.to_str().unwrap()]), &[field, counts]);
    }
}

/// `export` and `check` agree: a via point beyond a joint limit is refused by both.
#[test]
fn export_refuses_what_check_rejects() {
    let dir = tempfile::tempdir().unwrap();
    let sol = dir.path().join("s.json");
    let o = takt(&["solve", CELL, "--no-plan", "--iterations", "100", "--threads", "1", "--out", sol.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    let mut doc: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&sol).unwrap()).unwrap();
    let path = doc["robots"][0]["path"].as_array_mut().unwrap();
    let mut via = path[1].clone();
    via["kind"] = "via".into();
    via.as_object_mut().unwrap().remove("target");
    via["joints"][0] = serde_json::json!(1e308);
    path.insert(1, via);
    std::fs::write(&sol, doc.to_string()).unwrap();
    let check = takt(&["check", CELL, sol.to_str().unwrap()]);
    assert_ne!(check.status.code(), Some(0), "check must reject it");
    let out = dir.path().join("programs");
    refused(&takt(&["export", CELL, sol.to_str().unwrap(), "--format", "csv", "--out", out.to_str().unwrap()]), &["path[1]", "J1", "outside its limits"]);
    assert!(!out.exists(), "nothing written");
}

#[test]
fn a_nan_joint_origin_names_that_joint() {
    let dir = tempfile::tempdir().unwrap();
    let text = std::fs::read_to_string("assets/robots/fanuc-r2000ic-165f.urdf").unwrap();
    let start = text.find("<joint name=\"joint_3\"").unwrap();
    let at = start + text[start..].find("<origin xyz=\"").unwrap() + "<origin xyz=\"".len();
    let edited = format!("{}NaN{}", &text[..at], &text[at + text[at..].find(' ').unwrap()..]);
    let p = dir.path().join("nan.urdf");
    std::fs::write(&p, edited).unwrap();
    refused(&takt(&["fk", p.to_str().unwrap(), "--joints", "0,0,0,0,0,0"]), &["joint_3", "origin"]);
}

#[test]
fn coordinates_too_large_to_sum_are_named() {
    let dir = tempfile::tempdir().unwrap();
    let f = dir.path().join("big.tsp");
    std::fs::write(&f, "NAME : big\nTYPE : TSP\nDIMENSION : 3\nEDGE_WEIGHT_TYPE : EUC_2D\nNODE_COORD_SECTION\n1 0 0\n2 1e308 0\n3 -1e308 1e308\nEOF\n").unwrap();
    refused(&takt(&["bench", "mtsp", f.to_str().unwrap(), "--salesmen", "2", "--seconds", "1"]), &["coordinate", "1e12"]);
}

/// A huge obstacle (1e10 mm) renders with a coarser floor grid instead of billions of
/// grid lines.
#[test]
fn a_huge_cell_renders_with_a_coarser_grid() {
    let dir = tempfile::tempdir().unwrap();
    let mut doc: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(CELL).unwrap()).unwrap();
    doc["obstacles"] = serde_json::json!([{ "name": "huge", "box": { "center": [0, 0, -6e9], "size": [1e10, 1e10, 1e10] } }]);
    let p = dir.path().join("c.cell.json");
    std::fs::write(&p, doc.to_string()).unwrap();
    let out = dir.path().join("x.png");
    let o = takt(&["render", p.to_str().unwrap(), "--out", out.to_str().unwrap(), "--size", "64x48"]);
    match o.status.code() {
        Some(0) => assert!(out.exists()),
        // No graphics adapter outside CI: the message names the package.
        Some(1) if std::env::var_os("CI").is_none() => assert!(stderr(&o).contains("mesa-vulkan-drivers"), "{}", stderr(&o)),
        _ => panic!("render of a huge cell: {:?} {}", o.status, stderr(&o)),
    }
}

#[test]
fn a_mesh_of_degenerate_triangles_gets_one_verdict_from_validate_and_solve() {
    // Three collinear corners: a triangle of zero area, so the mesh holds no surface.
    let dir = tempfile::tempdir().unwrap();
    let stl = "solid t\nfacet normal 0 0 1\n outer loop\n  vertex 0 0 0\n  vertex 100 0 0\n  vertex 200 0 0\n endloop\nendfacet\nendsolid t\n";
    std::fs::write(dir.path().join("flat.stl"), stl).unwrap();
    let text = std::fs::read_to_string(CELL).unwrap().replace(r#"{ "name": "post","#, r#"{ "name": "flat", "mesh": "flat.stl", "pose": { "xyz": [0, 0, 500], "wpr": [0, 0, 0] } }, { "name": "post","#);
    let cell = dir.path().join("c.cell.json");
    std::fs::write(&cell, text).unwrap();
    let cell = cell.to_str().unwrap();
    refused(&takt(&["validate", cell]), &["flat", "flat.stl"]);
    refused(&takt(&["solve", cell, "--no-plan", "--iterations", "10"]), &["flat", "flat.stl"]);
    refused(&takt(&["solve", cell, "--seconds", "1"]), &["flat", "flat.stl"]);
}

/// A 1 s budget holds on thousands of targets: past the deadline the construction
/// appends (in a chain through the neighbour lists) instead of trying every position,
/// the local searches stop, and the neighbour lists come from a k-d tree — before, 5000
/// targets took 35 s. The plan is still complete. Two cores, debug build: 1.3 s here.
#[test]
fn the_time_budget_holds_on_thousands_of_targets() {
    let mut cell: serde_json::Value = serde_json::from_str(&std::fs::read_to_string("assets/cells/p1.cell.json").unwrap()).unwrap();
    let base = cell["targets"].as_array().unwrap().clone();
    // Copies of p1's targets, each moved by up to ±20 mm (deterministic).
    let targets: Vec<serde_json::Value> = (0..5000)
        .map(|k| {
            let mut t = base[k % base.len()].clone();
            t["id"] = format!("T{k:05}").into();
            for (a, x) in t["xyz"].as_array_mut().unwrap().iter_mut().enumerate() {
                let jitter = (((k * 7919 + a * 104729) % 4001) as f64 - 2000.0) / 100.0;
                *x = (x.as_f64().unwrap() + jitter).into();
            }
            t
        })
        .collect();
    cell["targets"] = targets.into();
    let dir = tempfile::tempdir().unwrap();
    let (path, out) = (dir.path().join("big.cell.json"), dir.path().join("big.solution.json"));
    std::fs::write(&path, cell.to_string()).unwrap();
    let started = std::time::Instant::now();
    let o = takt(&["solve", path.to_str().unwrap(), "--no-plan", "--seconds", "1", "--out", out.to_str().unwrap()]);
    let wall = started.elapsed().as_secs_f64();
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(wall < 15.0, "a 1 s budget took {wall:.1} s");
    let sol: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&out).unwrap()).unwrap();
    let assigned: usize = sol["robots"].as_array().unwrap().iter().map(|r| r["targets"].as_array().unwrap().len()).sum();
    assert_eq!(assigned, 5000, "every target in the plan");
}
