//! The full pipeline (steps 1–3) through the real binary: every solution `takt solve`
//! writes passes `takt check`; a cell with the body between consecutive welds gets via
//! points; a second solve of the unchanged cell loads its roadmaps from the cache; bad
//! cells exit 2; `takt coordinate` makes an uncoordinated solution pass.

use std::path::Path;
use std::process::{Command, Output};
use takt::solution::{PointKind, Solution};

fn takt(args: &[&str], cache: &Path) -> Output {
    Command::new(env!("CARGO_BIN_EXE_takt")).args(args).env("XDG_CACHE_HOME", cache).output().expect("run takt")
}

fn solve_and_check(cell: &str, dir: &Path, cache: &Path, name: &str) -> Solution {
    solve_and_check_with(cell, dir, cache, name, "aware")
}

/// A solve whose paths are clear of the obstacles, but whose robots may reach into a
/// neighbour standing at home (no zone can separate that; planning avoids the
/// neighbours at home only where the cell allows it):
/// then check's only errors are robot–robot ones and the file does not claim
/// `collision_free`.
fn solve_and_check_obstacles(cell: &str, dir: &Path, cache: &Path, name: &str) -> Solution {
    let sol = dir.join(name);
    let out = takt(&["solve", cell, "--seconds", "3", "--threads", "2", "--out", sol.to_str().unwrap()], cache);
    assert!(out.status.success(), "{cell}: {}", String::from_utf8_lossy(&out.stderr));
    let check = takt(&["check", cell, sol.to_str().unwrap(), "--json"], cache);
    let v: serde_json::Value = serde_json::from_slice(&check.stdout).unwrap();
    let s = Solution::load(&sol).unwrap();
    if v["valid"] != true {
        let errors = v["errors"].as_array().unwrap();
        assert!(errors.iter().all(|e| e.as_str().unwrap().starts_with("robots ")), "{cell}: {v}");
        assert!(!s.collision_free, "{cell}: robots interfere, yet the file says collision_free");
        assert!(String::from_utf8_lossy(&out.stdout).contains("unresolved"), "{cell}: the solve names the conflicts");
    }
    s
}

fn solve_and_check_with(cell: &str, dir: &Path, cache: &Path, name: &str, coordination: &str) -> Solution {
    let sol = dir.join(name);
    let out = takt(&["solve", cell, "--seconds", "3", "--threads", "2", "--coordination", coordination, "--out", sol.to_str().unwrap()], cache);
    assert!(out.status.success(), "{cell}: {}", String::from_utf8_lossy(&out.stderr));
    let check = takt(&["check", cell, sol.to_str().unwrap(), "--json"], cache);
    let v: serde_json::Value = serde_json::from_slice(&check.stdout).unwrap();
    assert_eq!(v["valid"], true, "{cell}: {v}");
    assert_eq!(check.status.code(), Some(0));
    let s = Solution::load(&sol).unwrap();
    assert!(s.collision_free);
    s
}

#[test]
fn solutions_pass_check_and_roadmaps_are_reused() {
    let dir = tempfile::tempdir().unwrap();
    let cache = dir.path().join("cache");
    // The fixture cell and the paper's problem 1 on a car body.
    solve_and_check("tests/fixtures/cells/two_robots.cell.json", dir.path(), &cache, "fixture.json");
    let first = solve_and_check_obstacles("assets/cells/p1.cell.json", dir.path(), &cache, "p1a.json");
    let vias: usize = first.robots.iter().map(|r| r.path.iter().filter(|p| p.kind == PointKind::Via).count()).sum();
    assert!(vias > 0, "the body lies between consecutive welds: via points expected");
    assert!(first.solver.planned_segments.unwrap() > 0);
    assert_eq!(first.solver.roadmaps_from_cache, Some(0), "a fresh cache builds every roadmap");
    let second = solve_and_check_obstacles("assets/cells/p1.cell.json", dir.path(), &cache, "p1b.json");
    assert_eq!(second.solver.roadmaps_from_cache, Some(3), "the unchanged cell reuses its three roadmaps");
}

/// A temporary folder with a roadmap cache folder and the `shared2` demo cell written
/// into it (the cell file's path).
fn shared2_demo() -> (tempfile::TempDir, std::path::PathBuf, String) {
    let dir = tempfile::tempdir().unwrap();
    let cache = dir.path().join("cache");
    let cell = dir.path().join("shared2.cell.json");
    assert!(takt(&["demo", "shared2", "--out", cell.to_str().unwrap()], &cache).status.success());
    let cell = cell.to_str().unwrap().to_string();
    (dir, cache, cell)
}

#[test]
fn aware_is_never_worse_than_post_from_the_same_plan_and_passes_check() {
    // With an iteration limit both runs plan the same cell to the same plan; `aware`
    // only keeps changes that lower the coordinated objective.
    let (dir, cache, cell) = shared2_demo();
    let cell = cell.as_str();
    let mut objective = Vec::new();
    for mode in ["post", "aware"] {
        let sol = dir.path().join(format!("{mode}.json"));
        let out = takt(&["solve", cell, "--iterations", "400", "--threads", "1", "--coordination", mode, "--out", sol.to_str().unwrap()], &cache);
        assert!(out.status.success(), "{mode}: {}", String::from_utf8_lossy(&out.stderr));
        let check = takt(&["check", cell, sol.to_str().unwrap(), "--json"], &cache);
        let v: serde_json::Value = serde_json::from_slice(&check.stdout).unwrap();
        assert_eq!(v["valid"], true, "{mode}: {v}");
        let s = Solution::load(&sol).unwrap();
        assert!(s.collision_free, "{mode}");
        objective.push(s.objective);
        if mode == "aware" {
            assert!(String::from_utf8_lossy(&out.stdout).contains("aware search: "), "{}", String::from_utf8_lossy(&out.stdout));
        }
    }
    assert!(objective[1] <= objective[0] + 1e-9, "aware {} vs post {}", objective[1], objective[0]);
}

#[test]
fn a_timed_aware_run_starts_from_the_better_of_two_routing_plans_and_never_ends_above_it() {
    let (dir, cache, cell) = shared2_demo();
    let cell = cell.as_str();
    let sol = dir.path().join("aware.json");
    let out = takt(&["solve", cell, "--seconds", "4", "--seed", "2", "--out", sol.to_str().unwrap()], &cache);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let stdout = String::from_utf8_lossy(&out.stdout);
    let line = stdout.lines().find(|l| l.starts_with("aware search from the best of 2 routing plans")).unwrap_or_else(|| panic!("no line on the routing starts: {stdout}"));
    let objectives: Vec<f64> =
        line.split("coordinated objectives ").nth(1).and_then(|rest| rest.split(')').next()).expect("the objectives in brackets").split(" / ").map(|o| o.parse().expect("a number")).collect();
    assert_eq!(objectives.len(), 2, "{line}");
    let s = Solution::load(&sol).unwrap();
    let start = objectives.iter().copied().fold(f64::INFINITY, f64::min);
    // The objectives are printed to four decimals.
    assert!(s.objective <= start + 1e-4, "ended at {} above the better start {start}: {line}", s.objective);
    let check = takt(&["check", cell, sol.to_str().unwrap(), "--json"], &cache);
    let v: serde_json::Value = serde_json::from_slice(&check.stdout).unwrap();
    assert_eq!(v["valid"], true, "{v}");
}

#[test]
fn post_coordination_of_two_robots_passes_check() {
    let dir = tempfile::tempdir().unwrap();
    let cache = dir.path().join("cache");
    let s = solve_and_check_with("tests/fixtures/cells/two_robots.cell.json", dir.path(), &cache, "post.json", "post");
    // Every zone acquired is one of the interlocks.
    let zones: Vec<&str> = s.interlocks.iter().map(|z| z.zone.as_str()).collect();
    assert!(s.robots.iter().flat_map(|r| &r.path).flat_map(|p| &p.acquire).all(|z| zones.contains(&z.as_str())));
    let out = takt(&["solve", "tests/fixtures/cells/two_robots.cell.json", "--seconds", "1", "--coordination", "sideways"], &cache);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("--coordination"));
}

#[test]
fn cells_the_pipeline_cannot_use_exit_2() {
    let dir = tempfile::tempdir().unwrap();
    let cache = dir.path().join("cache");
    let text = std::fs::read_to_string("tests/fixtures/cells/two_robots.cell.json").unwrap();
    // A box around R1's base swallows its home configuration.
    let home =
        text.replace(r#"{ "name": "table", "box": { "center": [0, 0, 250], "size": [1200, 800, 500] } }"#, r#"{ "name": "cage", "box": { "center": [0, -1800, 1500], "size": [600, 600, 600] } }"#);
    assert_ne!(home, text);
    let p = dir.path().join("home.cell.json");
    std::fs::write(&p, home).unwrap();
    let out = takt(&["solve", p.to_str().unwrap(), "--seconds", "1"], &cache);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(err.contains("R1") && err.contains("cage"), "{err}");
    // A target buried inside an obstacle.
    let buried = text.replace("[200, 0, 700]", "[200, 0, 300]").replace("\"robots\": [\"R2\"], ", "");
    let p = dir.path().join("buried.cell.json");
    std::fs::write(&p, buried).unwrap();
    let out = takt(&["solve", p.to_str().unwrap(), "--seconds", "1"], &cache);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(err.contains("W002") && err.contains("collides"), "{err}");
}

#[test]
fn bench_prm_prints_the_contract_json() {
    let dir = tempfile::tempdir().unwrap();
    let out = takt(&["bench", "prm", "assets/cells/p1.cell.json", "--robot", "R1", "--nodes", "200"], dir.path());
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["robot"], "R1");
    assert_eq!(v["nodes"], 200);
    for k in ["edges", "seconds", "collision_checks", "checks_per_second"] {
        assert!(v[k].as_f64().unwrap() > 0.0, "{k}: {v}");
    }
    let bad = takt(&["bench", "prm", "assets/cells/p1.cell.json", "--robot", "R9", "--nodes", "10"], dir.path());
    assert_eq!(bad.status.code(), Some(2));
}

#[test]
fn coordinate_turns_an_uncoordinated_solution_into_one_that_passes_check() {
    let dir = tempfile::tempdir().unwrap();
    let cache = dir.path().join("cache");
    let cell = dir.path().join("shared2.cell.json");
    assert!(takt(&["demo", "shared2", "--out", cell.to_str().unwrap()], &cache).status.success());
    let (cell, off, post) = (cell.to_str().unwrap(), dir.path().join("off.json"), dir.path().join("post.json"));
    let (off, post) = (off.to_str().unwrap(), post.to_str().unwrap());
    let out = takt(&["solve", cell, "--iterations", "400", "--threads", "1", "--coordination", "off", "--out", off], &cache);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    // The two robots reach into one area: uncoordinated, check finds them meeting.
    let check = takt(&["check", cell, off], &cache);
    assert_eq!(check.status.code(), Some(1), "{}", String::from_utf8_lossy(&check.stdout));
    let out = takt(&["coordinate", cell, off, "--out", post], &cache);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    assert!(String::from_utf8_lossy(&out.stdout).contains("coordination post: "), "{}", String::from_utf8_lossy(&out.stdout));
    let check = takt(&["check", cell, post, "--json"], &cache);
    let v: serde_json::Value = serde_json::from_slice(&check.stdout).unwrap();
    assert_eq!(v["valid"], true, "{v}");
    let (a, b) = (Solution::load(Path::new(off)).unwrap(), Solution::load(Path::new(post)).unwrap());
    assert!(b.collision_free && !b.interlocks.is_empty());
    assert!(b.cycle_time >= a.cycle_time - 1e-9, "waits only add time");
    for (x, y) in a.robots.iter().zip(&b.robots) {
        assert_eq!(x.path.len(), y.path.len());
        // Paths unchanged (to the last digits of the degrees → radians → degrees trip).
        assert!(x.path.iter().zip(&y.path).all(|(p, q)| p.joints.iter().zip(&q.joints).all(|(u, v)| (u - v).abs() < 1e-9)), "{}: path changed", x.name);
    }
    // The thorough choice (aware's priorities and acquire points) is as safe and no
    // slower.
    let thorough = dir.path().join("thorough.json");
    let thorough = thorough.to_str().unwrap();
    assert!(takt(&["coordinate", cell, off, "--out", thorough, "--thorough"], &cache).status.success());
    let check = takt(&["check", cell, thorough, "--json"], &cache);
    let v: serde_json::Value = serde_json::from_slice(&check.stdout).unwrap();
    assert_eq!(v["valid"], true, "{v}");
    assert!(Solution::load(Path::new(thorough)).unwrap().objective <= b.objective + 1e-9);
    // The input is never the output; aware is a solve, not this stage.
    let before = std::fs::read(off).unwrap();
    assert_eq!(takt(&["coordinate", cell, off, "--out", off], &cache).status.code(), Some(2));
    assert_eq!(std::fs::read(off).unwrap(), before);
    let out = takt(&["coordinate", cell, off, "--out", post, "--mode", "aware"], &cache);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("--mode"));
}
