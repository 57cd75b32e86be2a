//! `takt check` end to end: a clear `--no-plan` solution of an obstacle-free cell is
//! valid; each rule, broken on purpose in a copy of the solution (or of the cell), gives
//! an error naming the robot, target or point; a solution that does not fit the cell
//! exits 2; the `--json` output has exactly the contract's shape.

use serde_json::Value;
use std::path::Path;
use std::process::{Command, Output};
use std::sync::OnceLock;
use takt::cell::Cell;
use takt::solution::Solution;

const FIXTURE: &str = "tests/fixtures/cells/two_robots.cell.json";

fn takt(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_takt")).args(args).output().expect("run takt")
}

/// Joint configurations (degrees) the targets of the test cell are made from, per robot
/// of the fixture: poses the built-in collision geometry finds clear of self-collision,
/// and straight segments between them that stay so (the FANUC's forearm meets its upper
/// arm below J3 ≈ −4°; with the real ABB meshes its wrist fork meets the 60 mm gun for
/// 10° ≤ |J5| ≤ 80°, so the ABB's configurations keep J5 near 0).
const R1_CONFIGS: [[f64; 6]; 2] = [[20.0, 10.0, 10.0, 0.0, -80.0, 0.0], [-15.0, 5.0, 20.0, 10.0, -70.0, 0.0]];
const R2_CONFIGS: [[f64; 6]; 2] = [[10.0, 10.0, 10.0, 0.0, 3.0, 0.0], [-15.0, 20.0, 0.0, 10.0, 2.0, 0.0]];

/// The fixture's two robots without obstacles, with four targets made by forward
/// kinematics from the configurations above: W001 (R1 only, spin step 30°), W002 (any
/// robot), W003 (R2 only, spin step 90°), W004 (any robot).
fn clear_cell() -> Value {
    let cell = Cell::load(FIXTURE).unwrap();
    let mut v: Value = serde_json::from_str(&std::fs::read_to_string(FIXTURE).unwrap()).unwrap();
    let pose = |r: usize, q: [f64; 6]| {
        let robot = &cell.robots[r];
        let tcp = robot.base.mul(&robot.model.fk_tcp(&takt::geom::joints_from_deg(q), &robot.tool));
        tcp.to_xyz_wpr()
    };
    let target = |id: &str, r: usize, q: [f64; 6], robots: Option<&str>, spin: Option<f64>, process: f64| {
        let (xyz, wpr) = pose(r, q);
        let mut t = serde_json::json!({ "id": id, "xyz": xyz, "wpr": wpr, "process_time": process });
        if let Some(name) = robots {
            t["robots"] = serde_json::json!([name]);
        }
        if let Some(step) = spin {
            t["spin_step"] = Value::from(step);
        }
        t
    };
    v["targets"] = serde_json::json!([
        target("W001", 0, R1_CONFIGS[0], Some("R1"), Some(30.0), 0.5),
        target("W002", 1, R2_CONFIGS[0], None, None, 0.5),
        target("W003", 1, R2_CONFIGS[1], Some("R2"), Some(90.0), 0.0),
        target("W004", 0, R1_CONFIGS[1], None, None, 0.0),
    ]);
    v["obstacles"] = Value::Array(vec![]);
    v
}

/// The clear test cell and its `--no-plan` solution (solved once for all tests).
struct Base {
    _dir: tempfile::TempDir,
    cell: Value,
    sol: Value,
}

fn base() -> &'static Base {
    static BASE: OnceLock<Base> = OnceLock::new();
    BASE.get_or_init(|| {
        let dir = tempfile::tempdir().unwrap();
        let cell = clear_cell();
        let cell_path = dir.path().join("clear.cell.json");
        std::fs::write(&cell_path, serde_json::to_string_pretty(&cell).unwrap()).unwrap();
        let sol_path = dir.path().join("clear.solution.json");
        let out = takt(&["solve", cell_path.to_str().unwrap(), "--no-plan", "--iterations", "200", "--threads", "1", "--out", sol_path.to_str().unwrap()]);
        assert!(out.status.success(), "solve failed: {}", String::from_utf8_lossy(&out.stderr));
        let sol = serde_json::from_str(&std::fs::read_to_string(&sol_path).unwrap()).unwrap();
        Base { _dir: dir, cell, sol }
    })
}

/// What one `takt check` run gave.
struct Run {
    code: i32,
    stdout: String,
    stderr: String,
}

impl Run {
    fn errors(&self) -> Vec<String> {
        self.stdout.lines().filter_map(|l| l.strip_prefix("error: ")).map(str::to_string).collect()
    }

    /// The one error line containing all of `parts`; fails listing every error otherwise.
    fn error_with(&self, parts: &[&str]) -> String {
        let errors = self.errors();
        errors.iter().find(|e| parts.iter().all(|p| e.contains(p))).cloned().unwrap_or_else(|| panic!("no error line with {parts:?}; errors:\n{}\nstderr: {}", errors.join("\n"), self.stderr))
    }
}

/// Writes `cell` and `sol` into a fresh folder and runs `takt check` on them.
fn check(cell: &Value, sol: &Value, json: bool) -> Run {
    let dir = tempfile::tempdir().unwrap();
    let (cp, sp) = (dir.path().join("c.cell.json"), dir.path().join("s.solution.json"));
    std::fs::write(&cp, serde_json::to_string_pretty(cell).unwrap()).unwrap();
    std::fs::write(&sp, serde_json::to_string_pretty(sol).unwrap()).unwrap();
    let mut args = vec!["check", cp.to_str().unwrap(), sp.to_str().unwrap()];
    if json {
        args.push("--json");
    }
    let out = takt(&args);
    Run { code: out.status.code().unwrap_or(-1), stdout: String::from_utf8_lossy(&out.stdout).into(), stderr: String::from_utf8_lossy(&out.stderr).into() }
}

/// (robot index, point index) of the point visiting `id`.
fn find_point(sol: &Value, id: &str) -> (usize, usize) {
    for (r, robot) in sol["robots"].as_array().unwrap().iter().enumerate() {
        for (i, p) in robot["path"].as_array().unwrap().iter().enumerate() {
            if p["target"] == id {
                return (r, i);
            }
        }
    }
    panic!("{id} not in the solution");
}

fn robot_name(sol: &Value, r: usize) -> String {
    sol["robots"][r]["name"].as_str().unwrap().to_string()
}

fn bump(v: &mut Value, by: f64) {
    *v = Value::from(v.as_f64().unwrap() + by);
}

/// A solution robot with at least one target: (robot index, its first target point).
fn first_target_point(sol: &Value) -> (usize, usize, String) {
    for (r, robot) in sol["robots"].as_array().unwrap().iter().enumerate() {
        if let Some(id) = robot["targets"].get(0).and_then(Value::as_str) {
            return (r, 1, id.to_string());
        }
    }
    panic!("no robot has a target");
}

#[test]
fn a_clear_solution_is_valid() {
    let b = base();
    let run = check(&b.cell, &b.sol, false);
    assert_eq!(run.code, 0, "stdout:\n{}\nstderr:\n{}", run.stdout, run.stderr);
    let summary = run.stdout.lines().last().unwrap();
    assert!(summary.contains("valid") && summary.contains("cycle time") && summary.contains("total motion"), "{summary}");
    assert!(run.errors().is_empty());
    // --no-plan writes collision_free: false; clear segments make that a warning only.
    assert!(run.stdout.contains("warning: ") && run.stdout.contains("collision_free: false"), "{}", run.stdout);
}

#[test]
fn json_has_exactly_the_contract_shape() {
    let b = base();
    let run = check(&b.cell, &b.sol, true);
    assert_eq!(run.code, 0, "{}{}", run.stdout, run.stderr);
    let v: Value = serde_json::from_str(run.stdout.trim()).expect("one JSON object on stdout");
    let obj = v.as_object().unwrap();
    let mut keys: Vec<&str> = obj.keys().map(String::as_str).collect();
    keys.sort_unstable();
    assert_eq!(keys, ["cycle_time", "errors", "total_motion", "valid"]);
    assert_eq!(v["valid"], true);
    assert_eq!(v["errors"], Value::Array(vec![]));
    let (ct, tm) = (v["cycle_time"].as_f64().unwrap(), v["total_motion"].as_f64().unwrap());
    assert!((ct - b.sol["cycle_time"].as_f64().unwrap()).abs() < 1e-9);
    assert!((tm - b.sol["total_motion"].as_f64().unwrap()).abs() < 1e-9);

    // An invalid solution: valid false, the errors as strings, still exit 1.
    let mut sol = b.sol.clone();
    bump(&mut sol["objective"], 1.0);
    let run = check(&b.cell, &sol, true);
    assert_eq!(run.code, 1);
    let v: Value = serde_json::from_str(run.stdout.trim()).unwrap();
    assert_eq!(v["valid"], false);
    let errors = v["errors"].as_array().unwrap();
    assert_eq!(errors.len(), 1, "{errors:?}");
    assert!(errors[0].as_str().unwrap().contains("objective"));
}

#[test]
fn a_wrong_joint_misses_the_target() {
    let b = base();
    let mut sol = b.sol.clone();
    let (r, i, id) = first_target_point(&sol);
    bump(&mut sol["robots"][r]["path"][i]["joints"][1], 2.0);
    let run = check(&b.cell, &sol, false);
    assert_eq!(run.code, 1);
    let e = run.error_with(&["mm from the target", &format!("robot {}", robot_name(&sol, r)), &format!("path[{i}] (target {id})")]);
    assert!(e.contains("joints ["), "{e}");
}

#[test]
fn a_joint_outside_its_limits_is_named_in_degrees() {
    let b = base();
    let mut sol = b.sol.clone();
    let (r, i, id) = first_target_point(&sol);
    // A full turn of J1: the same TCP pose, but beyond ±185° (R1) / ±180° (R2).
    bump(&mut sol["robots"][r]["path"][i]["joints"][0], 360.0);
    let run = check(&b.cell, &sol, false);
    assert_eq!(run.code, 1);
    let e = run.error_with(&["joint J1", "outside its limits", &format!("robot {}", robot_name(&sol, r)), &format!("path[{i}] (target {id})")]);
    assert!(e.contains("°") && e.contains("[-18"), "{e}");
    assert!(!run.stdout.contains("from the target"), "the pose itself is right:\n{}", run.stdout);
}

#[test]
fn a_missing_target_is_reported_by_id() {
    let b = base();
    let mut sol = b.sol.clone();
    let (r, i, id) = first_target_point(&sol);
    sol["robots"][r]["path"].as_array_mut().unwrap().remove(i);
    sol["robots"][r]["targets"].as_array_mut().unwrap().remove(0);
    let run = check(&b.cell, &sol, false);
    assert_eq!(run.code, 1);
    run.error_with(&[&format!("target {id}"), "not visited"]);
}

#[test]
fn a_duplicated_target_is_reported_with_both_visits() {
    let b = base();
    let mut sol = b.sol.clone();
    let (r, i, id) = first_target_point(&sol);
    let point = sol["robots"][r]["path"][i].clone();
    sol["robots"][r]["path"].as_array_mut().unwrap().insert(i + 1, point);
    sol["robots"][r]["targets"].as_array_mut().unwrap().insert(1, Value::from(id.clone()));
    let run = check(&b.cell, &sol, false);
    assert_eq!(run.code, 1);
    let name = robot_name(&sol, r);
    run.error_with(&[&format!("target {id}"), "visited 2 times", &format!("robot {name} path[{i}]"), &format!("robot {name} path[{}]", i + 1)]);
}

#[test]
fn a_target_done_by_a_robot_it_does_not_allow() {
    let b = base();
    // W002 is open to every robot; restrict it to the robot that did not do it.
    let (r, i) = find_point(&b.sol, "W002");
    let doer = robot_name(&b.sol, r);
    let other = if doer == "R1" { "R2" } else { "R1" };
    let mut cell = b.cell.clone();
    for t in cell["targets"].as_array_mut().unwrap() {
        if t["id"] == "W002" {
            t["robots"] = serde_json::json!([other]);
        }
    }
    let run = check(&cell, &b.sol, false);
    assert_eq!(run.code, 1, "{}{}", run.stdout, run.stderr);
    run.error_with(&["target W002", &format!("robot {doer}"), &format!("path[{i}]"), "does not allow", other]);
}

#[test]
fn a_wrong_segment_time_is_the_only_error() {
    let b = base();
    let mut sol = b.sol.clone();
    let (r, i, id) = first_target_point(&sol);
    bump(&mut sol["robots"][r]["path"][i]["time_from_prev"], 0.1);
    let run = check(&b.cell, &sol, false);
    assert_eq!(run.code, 1);
    assert_eq!(run.errors().len(), 1, "{}", run.stdout);
    run.error_with(&["time_from_prev", &format!("robot {}", robot_name(&sol, r)), &format!("path[{i}] (target {id})"), "trapezoid"]);

    // Within 1 ms is accepted.
    let mut sol = b.sol.clone();
    bump(&mut sol["robots"][r]["path"][i]["time_from_prev"], 0.0005);
    assert_eq!(check(&b.cell, &sol, false).code, 0);
}

#[test]
fn wrong_totals_are_reported() {
    let b = base();
    let mut sol = b.sol.clone();
    bump(&mut sol["objective"], 0.5);
    let run = check(&b.cell, &sol, false);
    assert_eq!(run.code, 1);
    assert_eq!(run.errors().len(), 1, "{}", run.stdout);
    run.error_with(&["objective", "alpha"]);

    let mut sol = b.sol.clone();
    bump(&mut sol["cycle_time"], -0.2);
    bump(&mut sol["robots"][0]["busy_time"], 0.01);
    let run = check(&b.cell, &sol, false);
    assert_eq!(run.code, 1);
    run.error_with(&["cycle_time"]);
    run.error_with(&["busy_time", &format!("robot {}", robot_name(&sol, 0))]);
}

#[test]
fn an_unknown_robot_exits_2_naming_it() {
    let b = base();
    let mut sol = b.sol.clone();
    sol["robots"][0]["name"] = Value::from("R9");
    let run = check(&b.cell, &sol, false);
    assert_eq!(run.code, 2, "{}{}", run.stdout, run.stderr);
    assert!(run.stderr.contains("R9"), "{}", run.stderr);
    run.error_with(&["unknown robot \"R9\""]);
    let run = check(&b.cell, &sol, true);
    assert_eq!(run.code, 2);
    let v: Value = serde_json::from_str(run.stdout.trim()).unwrap();
    assert_eq!(v["valid"], false);
}

#[test]
fn an_unknown_target_exits_2_naming_it() {
    let b = base();
    let mut sol = b.sol.clone();
    let (r, i, _) = first_target_point(&sol);
    sol["robots"][r]["path"][i]["target"] = Value::from("W999");
    sol["robots"][r]["targets"][0] = Value::from("W999");
    let run = check(&b.cell, &sol, false);
    assert_eq!(run.code, 2, "{}{}", run.stdout, run.stderr);
    assert!(run.stderr.contains("W999"), "{}", run.stderr);
    run.error_with(&["unknown target \"W999\"", &format!("robot {}", robot_name(&sol, r)), &format!("path[{i}]")]);
}

#[test]
fn unreadable_or_malformed_files_exit_2() {
    let b = base();
    let dir = tempfile::tempdir().unwrap();
    let cp = dir.path().join("c.cell.json");
    std::fs::write(&cp, serde_json::to_string(&b.cell).unwrap()).unwrap();
    let missing = dir.path().join("nope.solution.json");
    let out = takt(&["check", cp.to_str().unwrap(), missing.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("nope.solution.json"));
    let bad = dir.path().join("bad.solution.json");
    std::fs::write(&bad, "{\"format\": \"takt-solution/1\"").unwrap();
    let out = takt(&["check", cp.to_str().unwrap(), bad.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("bad.solution.json"));
}

/// A box obstacle around the flange of robot `r` halfway along its first segment.
fn blocker_cell(b: &Base, r: usize) -> Value {
    let dir = tempfile::tempdir().unwrap();
    let cp = dir.path().join("c.cell.json");
    std::fs::write(&cp, serde_json::to_string(&b.cell).unwrap()).unwrap();
    let cell = Cell::load(&cp).unwrap();
    let sol = Solution::from_json_str(&b.sol.to_string(), Path::new("s")).unwrap();
    let rp = &sol.robots[r];
    let robot = &cell.robots[cell.robot_index(&rp.name).unwrap()];
    let (a, z) = (rp.path[0].joints, rp.path[1].joints);
    let mid: [f64; 6] = std::array::from_fn(|j| 0.5 * (a[j] + z[j]));
    let flange = robot.base.mul(&robot.model.fk(&mid)).translation * 1000.0;
    let mut v = b.cell.clone();
    v["obstacles"] = serde_json::json!([{ "name": "blocker", "box": { "center": [flange.x, flange.y, flange.z], "size": [150, 150, 150] } }]);
    v
}

#[test]
fn a_segment_through_an_obstacle_is_named() {
    let b = base();
    let (r, _, id) = first_target_point(&b.sol);
    let cell = blocker_cell(b, r);
    let run = check(&cell, &b.sol, false);
    assert_eq!(run.code, 1, "{}{}", run.stdout, run.stderr);
    let name = robot_name(&b.sol, r);
    run.error_with(&[&format!("robot {name}: segment path[0] (home) → path[1] (target {id}) collides"), "hits obstacle 'blocker'"]);
    run.error_with(&["not collision-checked"]);

    // Claiming collision_free for it is one more error.
    let mut sol = b.sol.clone();
    sol["collision_free"] = Value::from(true);
    let run = check(&cell, &sol, false);
    assert_eq!(run.code, 1);
    run.error_with(&["collision_free: true"]);
    // Without the blocker, collision_free: true is simply right.
    assert_eq!(check(&b.cell, &sol, false).code, 0);
}

fn library(cell: &Value, sol: &Value) -> takt::check::CheckReport {
    let cell = Cell::from_json_str(&cell.to_string(), Path::new("c.cell.json"), Path::new(".")).unwrap();
    let sol = Solution::from_json_str(&sol.to_string(), Path::new("s.solution.json")).unwrap();
    takt::check::check(&cell, &sol)
}

#[test]
fn the_spin_about_the_approach_axis_must_be_a_sampled_multiple() {
    let b = base();
    assert!(library(&b.cell, &b.sol).is_valid());
    // W001 has spin_step 30 and a tool on the flange axis: turning J6 turns the tool
    // about the approach axis and leaves the TCP where it is.
    let (r, i) = find_point(&b.sol, "W001");
    let pose_errors = |rep: &takt::check::CheckReport| rep.errors.iter().filter(|e| e.contains("W001") && e.contains("approach axis")).cloned().collect::<Vec<_>>();
    let mut sol = b.sol.clone();
    bump(&mut sol["robots"][r]["path"][i]["joints"][5], 30.0);
    let rep = library(&b.cell, &sol);
    assert!(pose_errors(&rep).is_empty(), "a 30° turn is a sample: {:?}", rep.errors);
    let mut sol = b.sol.clone();
    bump(&mut sol["robots"][r]["path"][i]["joints"][5], 15.0);
    let rep = library(&b.cell, &sol);
    let e = pose_errors(&rep);
    assert_eq!(e.len(), 1, "{:?}", rep.errors);
    assert!(e[0].contains("not a multiple of the spin step 30°") && e[0].contains(&format!("robot {}", robot_name(&sol, r))), "{}", e[0]);
}

#[test]
fn path_shape_errors() {
    let b = base();
    let (r, _, _) = first_target_point(&b.sol);
    let name = robot_name(&b.sol, r);
    // The end point is not home.
    let mut sol = b.sol.clone();
    let last = sol["robots"][r]["path"].as_array().unwrap().len() - 1;
    bump(&mut sol["robots"][r]["path"][last]["joints"][0], 1.0);
    let rep = library(&b.cell, &sol);
    assert!(rep.errors.iter().any(|e| e.contains(&format!("robot {name}: path[{last}] (home) is not the robot's home")) && e.contains("J1")), "{:?}", rep.errors);
    // The targets list out of order.
    let mut sol = b.sol.clone();
    sol["robots"][r]["targets"].as_array_mut().unwrap().reverse();
    let rep = library(&b.cell, &sol);
    assert!(rep.errors.iter().any(|e| e.contains(&format!("robot {name}: the targets list"))), "{:?}", rep.errors);
    // A robot left out of the solution.
    let mut sol = b.sol.clone();
    let removed = sol["robots"].as_array_mut().unwrap().remove(0);
    let rep = library(&b.cell, &sol);
    assert!(rep.errors.iter().any(|e| e.contains(&format!("robot {}: missing from the solution", removed["name"].as_str().unwrap()))), "{:?}", rep.errors);
}

/// The p4 solution the README showed before robots were coordinated (planned robot by
/// robot, no zones, times from the paper's eq. (6)): robots overlap on the shared clock,
/// and the robot–robot check must fail it, naming both robots and the nominal time. (It
/// also breaks the approach-corridor rule near several welds, and, checked with the real
/// FANUC geometry it was not planned with, the wrist comes within the margin of the
/// pillars and folds onto itself — what the hand-made blocks missed.)
#[test]
fn the_uncoordinated_p4_solution_fails_robot_robot() {
    let mut cell = takt::cell::demo::load("p4").unwrap();
    cell.settings.metric = takt::motion::Metric::MaxJointTime;
    let sol = Solution::load(Path::new("tests/fixtures/check/p4_uncoordinated.solution.json")).unwrap();
    let report = takt::check::check(&cell, &sol);
    assert!(!report.is_valid());
    let interfere: Vec<&String> = report.errors.iter().filter(|e| e.contains(" interfere ")).collect();
    assert!(!interfere.is_empty(), "{:#?}", report.errors);
    assert!(interfere.iter().all(|e| e.starts_with("robots R")), "{interfere:#?}");
    assert!(interfere.iter().any(|e| e.contains("interfere (closer than 50 mm") && e.contains("nominal")), "{interfere:#?}");
    assert!(report.errors.iter().any(|e| e.contains("link_5 hits obstacle")), "the real wrist is wider than the old blocks: {:#?}", report.errors);
    // Apart from robot pairs only geometry is broken (the gun's corridor, the real arm's
    // links): the file is otherwise valid under its metric.
    let geometry = |e: &str| e.contains("tool") || e.contains("hits obstacle") || e.contains("self: ");
    let other: Vec<&String> = report.errors.iter().filter(|e| !e.starts_with("robots R") && !geometry(e) && !e.contains("collision_free: true")).collect();
    assert!(other.is_empty(), "{other:#?}");
}

/// Zones acquired while others are held: two robots taking two zones in opposite
/// orders can deadlock (each holds the one the other requests) and check says so,
/// naming both; in one order for both they cannot.
#[test]
fn zones_taken_in_opposite_orders_while_holding_can_deadlock() {
    let b = base();
    let with_zones = |orders: [[&str; 2]; 2]| {
        let mut sol = b.sol.clone();
        sol["format"] = Value::from("takt-solution/2");
        sol["interlocks"] = serde_json::json!([{ "zone": "Z1", "robots": ["R1", "R2"] }, { "zone": "Z2", "robots": ["R1", "R2"] }]);
        for (r, order) in orders.iter().enumerate() {
            let path = sol["robots"][r]["path"].as_array_mut().unwrap();
            assert!(path.len() >= 3, "robot {r} has a target");
            let last = path.len() - 1;
            path[0]["acquire"] = serde_json::json!([order[0]]);
            path[1]["acquire"] = serde_json::json!([order[1]]);
            path[last]["release"] = serde_json::json!(["Z1", "Z2"]);
        }
        sol
    };
    let run = check(&b.cell, &with_zones([["Z1", "Z2"], ["Z2", "Z1"]]), false);
    assert_eq!(run.code, 1, "{}", run.stdout);
    let line = run.error_with(&["the zones can deadlock"]);
    assert!(line.contains("R1 holds Z1") && line.contains("R2 holds Z2") && line.contains("requests Z2") && line.contains("requests Z1"), "{line}");
    let run = check(&b.cell, &with_zones([["Z1", "Z2"], ["Z1", "Z2"]]), false);
    assert!(run.errors().iter().all(|e| !e.contains("deadlock")), "one order for both cannot deadlock: {:?}", run.errors());
}
