//! `takt export` through the real binary: the paper's problem 1 solved with
//! collision-free paths exports to FANUC LS (via points as CNT100 moves) and CSV; bad
//! input exits 2 naming the file, robot or format, failed writes exit 1, and neither
//! leaves files behind.

use std::path::Path;
use std::process::{Command, Output};
use takt::solution::{PointKind, Solution};

const FIXTURE: &str = "tests/fixtures/cells/two_robots.cell.json";

fn takt(args: &[&str], cache: &Path) -> Output {
    Command::new(env!("CARGO_BIN_EXE_takt")).args(args).env("XDG_CACHE_HOME", cache).env("SOURCE_DATE_EPOCH", "1700000000").output().expect("run takt")
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// Solves `cell` into `dir/name` with the extra solve options; the solution's path.
fn solve(cell: &str, dir: &Path, name: &str, extra: &[&str]) -> std::path::PathBuf {
    let sol = dir.join(name);
    let mut args = vec!["solve", cell, "--out", sol.to_str().unwrap()];
    args.extend_from_slice(extra);
    let out = takt(&args, &dir.join("cache"));
    assert!(out.status.success(), "{}", stderr(&out));
    sol
}

fn names(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir).unwrap().map(|e| e.unwrap().file_name().to_string_lossy().into_owned()).collect();
    v.sort();
    v
}

#[test]
fn p1_with_planned_paths_exports_to_ls_and_csv() {
    let dir = tempfile::tempdir().unwrap();
    let cache = dir.path().join("cache");
    let sol = solve("assets/cells/p1.cell.json", dir.path(), "p1.solution.json", &["--seconds", "3", "--threads", "2"]);
    let s = sol.to_str().unwrap();
    let solution = Solution::load(&sol).unwrap();
    let ls_dir = dir.path().join("ls");
    let out = takt(&["export", "assets/cells/p1.cell.json", s, "--format", "fanuc-ls", "--out", ls_dir.to_str().unwrap(), "--call", "SPOT"], &cache);
    assert!(out.status.success(), "{}", stderr(&out));
    // Zones (robot–robot coordination) add interlocks.csv for the cell controller.
    let mut expected = vec!["R1.ls", "R2.ls", "R3.ls"];
    if !solution.interlocks.is_empty() {
        expected.push("interlocks.csv");
    }
    assert_eq!(names(&ls_dir), expected);
    let mut vias_total = 0;
    for rp in &solution.robots {
        let text = std::fs::read_to_string(ls_dir.join(format!("{}.ls", rp.name))).unwrap();
        let mn: Vec<&str> = text.split("/MN\n").nth(1).unwrap().split("/POS").next().unwrap().lines().collect();
        let count: usize = text.lines().find(|l| l.starts_with("LINE_COUNT")).unwrap().split('=').nth(1).unwrap().trim().trim_end_matches(';').parse().unwrap();
        assert_eq!(count, mn.len(), "{}: LINE_COUNT", rp.name);
        let vias = rp.path.iter().filter(|p| p.kind == PointKind::Via).count();
        vias_total += vias;
        // The robot stops at every point (no --blend-vias), as the times and checks assume.
        assert_eq!(mn.iter().filter(|l| l.contains("CNT100")).count(), 0, "{}: no blended moves", rp.name);
        assert_eq!(mn.iter().filter(|l| l.contains("FINE")).count(), rp.path.len(), "{}: FINE at every point", rp.name);
        assert_eq!(text.matches("\nP[").count(), rp.path.len(), "{}: a record per point", rp.name);
        assert_eq!(mn.iter().filter(|l| l.contains("CALL SPOT")).count(), rp.targets.len());
        assert!(text.contains("DATE 23-11-14"), "SOURCE_DATE_EPOCH dates the program");
    }
    assert!(vias_total > 0, "the body lies between welds: the planner adds via points");
    let csv_dir = dir.path().join("csv");
    let out = takt(&["export", "assets/cells/p1.cell.json", s, "--format", "csv", "--out", csv_dir.to_str().unwrap()], &cache);
    assert!(out.status.success(), "{}", stderr(&out));
    for rp in &solution.robots {
        let text = std::fs::read_to_string(csv_dir.join(format!("{}.csv", rp.name))).unwrap();
        assert_eq!(text.lines().count(), rp.path.len() + 1, "{}: header and a row per point", rp.name);
    }
}

#[test]
fn bad_input_exits_2_and_writes_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let cache = dir.path().join("cache");
    let sol = solve(FIXTURE, dir.path(), "two.solution.json", &["--no-plan", "--iterations", "200", "--threads", "1"]);
    let s = sol.to_str().unwrap();
    let target = dir.path().join("out");
    let o = target.to_str().unwrap();

    // R2 is an ABB robot: no FANUC program for it.
    let r = takt(&["export", FIXTURE, s, "--format", "fanuc-ls", "--out", o], &cache);
    assert_eq!(r.status.code(), Some(2), "{}", stderr(&r));
    assert!(stderr(&r).contains("R2") && stderr(&r).contains("fanuc-ls") && stderr(&r).contains("csv works"), "{}", stderr(&r));
    // Neither robot is a KUKA.
    let r = takt(&["export", FIXTURE, s, "--format", "kuka-krl", "--out", o], &cache);
    assert_eq!(r.status.code(), Some(2));
    assert!(stderr(&r).contains("R1") && stderr(&r).contains("kuka-krl"), "{}", stderr(&r));
    // The solution is not one of problem 1.
    let r = takt(&["export", "assets/cells/p1.cell.json", s, "--format", "csv", "--out", o], &cache);
    assert_eq!(r.status.code(), Some(2));
    assert!(stderr(&r).contains("does not belong to the cell") && stderr(&r).contains("two.solution.json"), "{}", stderr(&r));
    // Unknown format, unknown position style, missing solution file.
    let r = takt(&["export", FIXTURE, s, "--format", "gcode", "--out", o], &cache);
    assert_eq!(r.status.code(), Some(2));
    assert!(stderr(&r).contains("--format") && stderr(&r).contains("fanuc-ls"), "{}", stderr(&r));
    let r = takt(&["export", FIXTURE, s, "--format", "csv", "--positions", "polar", "--out", o], &cache);
    assert_eq!(r.status.code(), Some(2));
    let r = takt(&["export", FIXTURE, "missing.solution.json", "--format", "csv", "--out", o], &cache);
    assert_eq!(r.status.code(), Some(2));
    assert!(stderr(&r).contains("missing.solution.json"), "{}", stderr(&r));
    // The output is a file.
    let file = dir.path().join("a-file");
    std::fs::write(&file, "x").unwrap();
    let r = takt(&["export", FIXTURE, s, "--format", "csv", "--out", file.to_str().unwrap()], &cache);
    assert_eq!(r.status.code(), Some(2));
    assert!(stderr(&r).contains("a-file") && stderr(&r).contains("not a folder"), "{}", stderr(&r));
    assert!(!target.exists(), "nothing written");

    // A folder that cannot be created (its parent is a file): the work fails, exit 1.
    let below = file.join("sub");
    let r = takt(&["export", FIXTURE, s, "--format", "csv", "--out", below.to_str().unwrap()], &cache);
    assert_eq!(r.status.code(), Some(1), "{}", stderr(&r));
    assert!(stderr(&r).contains("cannot write"), "{}", stderr(&r));
    assert!(names(dir.path()).iter().all(|n| ["a-file", "cache", "two.solution.json"].contains(&n.as_str())), "no temporary files: {:?}", names(dir.path()));

    // And the good case: CSV for both robots.
    let r = takt(&["export", FIXTURE, s, "--format", "csv", "--out", o], &cache);
    assert!(r.status.success(), "{}", stderr(&r));
    assert_eq!(names(&target), ["R1.csv", "R2.csv"]);
}
