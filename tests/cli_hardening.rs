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
