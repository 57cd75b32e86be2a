//! Robot program export on a solved cell with a FANUC, an ABB and a KUKA robot: the
//! programs read back (with small readers written here, independent of the writers) to
//! the solution's joint values, one motion per path point; LS line counts and splitting;
//! Cartesian CONFIG strings that name the configuration; CSV round trips; and the inputs
//! an export refuses.

use std::collections::HashMap;
use std::path::Path;
use takt::cell::{Cell, CellRobot, Target};
use takt::export::fanuc_config::FanucConfig;
use takt::export::fanuc_ls::{LsOptions, LsPositions, MAX_LINES};
use takt::export::{export, ExportError, ExportOptions, Format, ProgramFile};
use takt::geom::{Joints, Pose};
use takt::motion::MotionModel;
use takt::solution::{PathPoint, PointKind, RobotPath, Solution};
use takt::solve::output::{solution_from_plan, solver_info};
use takt::solve::problem::Problem;
use takt::solve::sequence::{solve, SolverKind, SolverOptions};
use takt::solve::{Stop, Weights};

/// Three robots of three vendors, four targets each (reachable by construction: the TCP
/// of random joint vectors inside the limits), each target reserved to its robot.
fn mixed_cell() -> Cell {
    let mut cell = Cell::new("three vendors");
    let robots = [
        ("F1", "fanuc-r2000ic-165f", [0.0, -2500.0, 0.0], 90.0, [0.0, 0.0, 350.0], [0.0, 0.0, 0.0, 0.0, -90.0, 0.0]),
        ("A1", "abb-irb2400-10", [0.0, 2000.0, 0.0], -90.0, [0.0, 0.0, 200.0], [0.0, 0.0, 0.0, 0.0, 30.0, 0.0]),
        ("K1", "kuka-kr6-r700-sixx", [2500.0, 0.0, 0.0], 180.0, [0.0, 0.0, 100.0], [0.0, -90.0, 90.0, 0.0, 45.0, 0.0]),
    ];
    let mut seed = 12345u64;
    let mut uniform = move || {
        seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        (seed >> 11) as f64 / (1u64 << 53) as f64
    };
    for (name, model, xyz, yaw, tool, home) in robots {
        let mut r = CellRobot::from_model_name(name, model, Path::new(".")).unwrap();
        r.base = Pose::from_xyz_wpr(xyz, [0.0, 0.0, yaw]);
        r.tool = Pose::from_xyz_wpr(tool, [0.0; 3]);
        r.home = home.map(f64::to_radians);
        let (lo, hi) = (r.model.lower_limits(), r.model.upper_limits());
        for k in 0..4 {
            let q: Joints = std::array::from_fn(|i| {
                let mid = 0.5 * (lo[i] + hi[i]);
                mid + 0.5 * (hi[i] - lo[i]) * 0.6 * (2.0 * uniform() - 1.0)
            });
            let mut t = Target::new(format!("{name}_W{k}"), r.base.mul(&r.model.fk_tcp(&q, &r.tool)));
            t.robots = Some(vec![name.to_string()]);
            cell.targets.push(t);
        }
        cell.robots.push(r);
    }
    assert!(cell.validate().is_empty(), "{:?}", cell.validate());
    cell
}

/// Steps 1–2 on the cell, deterministic (iteration limit, one thread).
fn solved(cell: &Cell) -> Solution {
    let problem = Problem::build(cell).unwrap();
    let weights = Weights { alpha: 1.0, beta: 1.0 };
    let opts = SolverOptions { seed: 3, threads: 1, ..Default::default() };
    let result = solve(SolverKind::Takt, &problem.instance, weights, &Stop::iterations(200), &opts).unwrap();
    solution_from_plan(cell, &problem, &result.plan, weights, solver_info(SolverKind::Takt, 3, &result))
}

/// The solution with `n` via points on every segment (joint-space interpolation), the
/// times recomputed: what a planner's detours look like to an export.
fn with_vias(cell: &Cell, sol: &Solution, n: usize) -> Solution {
    let mut out = sol.clone();
    for rp in &mut out.robots {
        let robot = &cell.robots[cell.robot_index(&rp.name).unwrap()];
        let model = MotionModel::new(cell.settings.metric, &robot.model);
        let mut path: Vec<PathPoint> = vec![rp.path[0].clone()];
        for w in rp.path.windows(2) {
            for k in 1..=n {
                let f = k as f64 / (n + 1) as f64;
                let q: Joints = std::array::from_fn(|j| w[0].joints[j] + f * (w[1].joints[j] - w[0].joints[j]));
                path.push(PathPoint::new(PointKind::Via, q, 0.0));
            }
            path.push(w[1].clone());
        }
        for i in 1..path.len() {
            path[i].time_from_prev = model.time(&path[i - 1].joints, &path[i].joints);
        }
        rp.motion_time = path.iter().map(|p| p.time_from_prev).sum();
        rp.path = path;
    }
    out
}

fn only(sol: &Solution, robot: &str) -> Solution {
    let mut s = sol.clone();
    s.robots.retain(|r| r.name == robot);
    s
}

fn path_of<'a>(sol: &'a Solution, robot: &str) -> &'a RobotPath {
    sol.robots.iter().find(|r| r.name == robot).unwrap()
}

fn file<'a>(files: &'a [ProgramFile], name: &str) -> &'a str {
    &files.iter().find(|f| f.file_name == name).unwrap_or_else(|| panic!("no {name} among {:?}", files.iter().map(|f| &f.file_name).collect::<Vec<_>>())).text
}

/// Records hold 3 decimals: a value read back is within 0.0005°, a J3 rebuilt from two
/// rounded values (J2/J3 coupling undone) within 0.001°.
const RECORD_TOL: f64 = 0.001 + 1e-9;

fn assert_joints(a: &Joints, b: &Joints, tol_deg: f64, what: &str) {
    for j in 0..6 {
        assert!((a[j] - b[j]).to_degrees().abs() <= tol_deg, "{what}: J{} {} vs {} deg", j + 1, a[j].to_degrees(), b[j].to_degrees());
    }
}

// ---------------------------------------------------------------- a small LS reader

/// What the reader takes from one LS program.
#[derive(Debug, Default)]
struct Ls {
    name: String,
    line_count: usize,
    /// The `/MN` lines without their numbers, checked to be numbered 1, 2, 3, ...
    mn: Vec<String>,
    /// `/POS` records in order: (index, joint values in degrees) or (index, xyzwpr, config).
    joints: Vec<(usize, [f64; 6])>,
    cartesian: Vec<(usize, [f64; 6], String)>,
}

fn number_after(text: &str, key: &str) -> f64 {
    let at = text.find(key).unwrap_or_else(|| panic!("no {key} in {text}")) + key.len();
    let rest = text[at..].trim_start();
    let end = rest.find(|c: char| !(c.is_ascii_digit() || c == '.' || c == '-')).unwrap_or(rest.len());
    rest[..end].parse().unwrap_or_else(|e| panic!("{key} in {text}: {e}"))
}

fn read_ls(text: &str) -> Ls {
    let mut ls = Ls::default();
    let mut section = "";
    let mut record = String::new();
    for line in text.lines() {
        if let Some(s) = ["/PROG", "/ATTR", "/MN", "/POS", "/END"].iter().find(|s| line.starts_with(**s)) {
            section = s;
            if *s == "/PROG" {
                ls.name = line["/PROG".len()..].trim().to_string();
            }
            continue;
        }
        match section {
            "/ATTR" if line.starts_with("LINE_COUNT") => ls.line_count = number_after(line, "=") as usize,
            "/MN" => {
                let (n, body) = line.split_once(':').expect("numbered line");
                assert_eq!(n.trim().parse::<usize>().unwrap(), ls.mn.len() + 1, "line numbers run 1, 2, 3: {line}");
                assert!(body.trim_end().ends_with(';'), "{line}");
                ls.mn.push(body.trim().to_string());
            }
            "/POS" => {
                record.push_str(line);
                record.push('\n');
                if line.trim() == "};" {
                    let index = number_after(&record, "P[") as usize;
                    if record.contains("J1=") {
                        let v = ["J1=", "J2=", "J3=", "J4=", "J5=", "J6="].map(|k| number_after(&record, k));
                        ls.joints.push((index, v));
                    } else {
                        let v = ["X =", "Y =", "Z =", "W =", "P =", "R ="].map(|k| number_after(&record, k));
                        let c = record.split("CONFIG : '").nth(1).and_then(|r| r.split('\'').next()).expect("CONFIG").to_string();
                        ls.cartesian.push((index, v, c));
                    }
                    record.clear();
                }
            }
            _ => {}
        }
    }
    assert_eq!(section, "/END", "ends with /END");
    ls
}

/// The motion lines: (point index, FINE?).
fn moves(ls: &Ls) -> Vec<(usize, bool)> {
    ls.mn
        .iter()
        .filter(|l| l.starts_with("J P["))
        .map(|l| {
            (
                number_after(l, "P[") as usize,
                if l.contains("FINE") {
                    true
                } else {
                    assert!(l.contains("CNT100"), "{l}");
                    false
                },
            )
        })
        .collect()
}

/// Controller joints (deg) back to URDF radians: FANUC J3 is URDF J3 − J2.
fn fanuc_to_urdf(d: [f64; 6]) -> Joints {
    let mut d = d;
    d[2] += d[1];
    d.map(f64::to_radians)
}

/// LS options with via points blended (`--blend-vias`), so the tests see both move kinds.
fn ls_options(positions: LsPositions) -> ExportOptions {
    ExportOptions { call: Some("SPOT".into()), fanuc: LsOptions { positions, uframe: 0, utool: 1, created_unix: 1_700_000_000 }, blend_vias: true, ..Default::default() }
}

#[test]
fn ls_reads_back_to_the_solution_joints_one_record_per_point() {
    let cell = mixed_cell();
    let sol = with_vias(&cell, &solved(&cell), 1);
    let files = export(&cell, &only(&sol, "F1"), Format::FanucLs, &ls_options(LsPositions::Joint)).unwrap();
    assert_eq!(files.len(), 1);
    let ls = read_ls(file(&files, "F1.ls"));
    let rp = path_of(&sol, "F1");
    assert_eq!(ls.name, "F1");
    assert_eq!(ls.joints.len(), rp.path.len(), "one /POS record per path point");
    assert_eq!(ls.line_count, ls.mn.len(), "LINE_COUNT is the number of /MN lines");
    let mv = moves(&ls);
    assert_eq!(mv.len(), rp.path.len(), "one motion per path point");
    for (k, ((p, fine), point)) in mv.iter().zip(&rp.path).enumerate() {
        assert_eq!(*p, k + 1, "moves in path order");
        assert_eq!(*fine, point.kind != PointKind::Via, "FINE at home and targets, CNT100 at via points");
        let (index, deg) = ls.joints[k];
        assert_eq!(index, k + 1);
        assert_joints(&fanuc_to_urdf(deg), &point.joints, RECORD_TOL, &format!("P[{index}]"));
    }
    // J2/J3 interaction applied: the record's J3 is not the URDF J3 where J2 is not 0.
    let (k, point) = rp.path.iter().enumerate().find(|(_, p)| p.joints[1].abs() > 0.05).expect("some point with J2 != 0");
    assert!((ls.joints[k].1[2] - point.joints[2].to_degrees()).abs() > 1.0);
    // A remark names each target before its move and the call hook follows it.
    let remarks: Vec<&str> = ls.mn.iter().filter_map(|l| l.strip_prefix("! ")).map(|l| l.trim_end_matches(';').trim()).filter(|l| *l != "home").collect();
    assert_eq!(remarks, rp.targets.iter().map(String::as_str).collect::<Vec<_>>());
    assert_eq!(ls.mn.iter().filter(|l| l.starts_with("CALL SPOT")).count(), rp.targets.len());
    for (i, _) in ls.mn.iter().enumerate().filter(|(_, l)| l.starts_with("CALL SPOT")) {
        assert!(ls.mn[i - 1].contains("FINE"), "the hook follows a target's move");
    }
    assert_eq!(&ls.mn[..2], ["UFRAME_NUM=0 ;", "UTOOL_NUM=1 ;"]);
    assert!(file(&files, "F1.ls").contains("CREATE      = DATE 23-11-14  TIME 22:13:20;"));
}

#[test]
fn ls_splits_above_9999_lines_into_called_parts() {
    let cell = mixed_cell();
    let base = only(&solved(&cell), "F1");
    let segments = path_of(&base, "F1").path.len() - 1;
    let sol = with_vias(&cell, &base, MAX_LINES * 2 / segments);
    let rp = path_of(&sol, "F1");
    assert!(rp.path.len() > 2 * MAX_LINES, "a long path: {} points", rp.path.len());
    let files = export(&cell, &sol, Format::FanucLs, &ls_options(LsPositions::Joint)).unwrap();
    assert!(files.len() >= 4, "a main program and at least three parts: {}", files.len());
    let main = read_ls(file(&files, "F1.ls"));
    assert!(main.joints.is_empty() && main.line_count == main.mn.len());
    let parts: Vec<String> = main.mn.iter().map(|l| l.strip_prefix("CALL ").unwrap().trim_end_matches(';').trim().to_string()).collect();
    assert_eq!(parts.len(), files.len() - 1);
    let mut all: Vec<[f64; 6]> = Vec::new();
    let mut kinds: Vec<bool> = Vec::new();
    for (k, name) in parts.iter().enumerate() {
        assert_eq!(name, &format!("F1_{}", k + 1));
        let ls = read_ls(file(&files, &format!("{name}.ls")));
        assert_eq!(ls.name, *name);
        assert!(ls.mn.len() <= MAX_LINES, "{name}: {} lines", ls.mn.len());
        assert_eq!(ls.line_count, ls.mn.len(), "{name}");
        let mv = moves(&ls);
        assert_eq!(mv.len(), ls.joints.len(), "{name}: one record per move");
        assert!(mv.iter().enumerate().all(|(i, (p, _))| *p == i + 1), "{name}: positions from P[1]");
        all.extend(ls.joints.iter().map(|(_, d)| *d));
        kinds.extend(mv.iter().map(|(_, fine)| *fine));
    }
    assert_eq!(all.len(), rp.path.len(), "every path point once over the parts");
    for (i, (d, p)) in all.iter().zip(&rp.path).enumerate() {
        assert_joints(&fanuc_to_urdf(*d), &p.joints, RECORD_TOL, &format!("point {i}"));
        assert_eq!(kinds[i], p.kind != PointKind::Via);
    }
}

#[test]
fn a_split_part_meeting_another_robots_program_is_refused() {
    let mut cell = mixed_cell();
    let base = only(&solved(&cell), "F1");
    let mut sol = with_vias(&cell, &base, MAX_LINES);
    // A second FANUC robot named like F1's first part, staying home.
    let mut other = CellRobot::from_model_name("F1_1", "fanuc-r2000ic-165f", Path::new(".")).unwrap();
    other.base = Pose::from_xyz_wpr([0.0, 2500.0, 0.0], [0.0, 0.0, -90.0]);
    let home = PathPoint::new(PointKind::Home, other.home, 0.0);
    sol.robots.push(RobotPath { name: other.name.clone(), motion_time: 0.0, busy_time: 0.0, targets: vec![], path: vec![home] });
    cell.robots.push(other);
    let e = export(&cell, &sol, Format::FanucLs, &ls_options(LsPositions::Joint)).unwrap_err();
    assert!(matches!(e, ExportError::NameClash { .. }), "{e}");
    assert!(e.to_string().contains("robots F1 and F1_1 both give the program name F1_1"), "{e}");
}

#[test]
fn ls_cartesian_records_reach_the_pose_and_their_config_names_the_joints() {
    let cell = mixed_cell();
    let sol = with_vias(&cell, &solved(&cell), 1);
    let files = export(&cell, &only(&sol, "F1"), Format::FanucLs, &ls_options(LsPositions::Cartesian)).unwrap();
    let ls = read_ls(file(&files, "F1.ls"));
    let rp = path_of(&sol, "F1");
    let robot = &cell.robots[cell.robot_index("F1").unwrap()];
    let model = &robot.model;
    assert_eq!(ls.cartesian.len(), rp.path.len());
    let mut checked = 0;
    for ((_, xyzwpr, config), p) in ls.cartesian.iter().zip(&rp.path) {
        // FANUC world frame: on the J1 axis at the height of J2.
        let pose = Pose::from_xyz_wpr([xyzwpr[0], xyzwpr[1], xyzwpr[2] + 670.0], [xyzwpr[3], xyzwpr[4], xyzwpr[5]]);
        let tcp = model.fk_tcp(&p.joints, &robot.tool);
        assert!(tcp.translation_distance(&pose) < 2e-6, "position");
        assert!(tcp.rotation_distance(&pose) < 1e-4, "orientation");
        assert_eq!(*config, FanucConfig::of(model, &p.joints).to_string());
        if p.joints[4].abs() < 1f64.to_radians() {
            continue; // wrist singularity: J4 and J6 trade off
        }
        // Of every IK solution of the exact pose, the configuration picks this one.
        let mut sols = Vec::new();
        model.ik_tcp(&tcp, &robot.tool, &mut sols);
        let same: Vec<&Joints> = sols.iter().filter(|q| FanucConfig::of(model, q).to_string() == *config).collect();
        assert_eq!(same.len(), 1, "{config}: {} of {} IK solutions", same.len(), sols.len());
        assert_joints(same[0], &p.joints, 1e-6, config);
        checked += 1;
    }
    assert!(checked >= 4, "{checked} points checked");
}

// ---------------------------------------------------------------- KRL and RAPID readers

/// The declarations `PREFIX name SEP value` of a program, by name, their values parsed.
fn declarations(text: &str, prefix: &str, sep: &str, parse: impl Fn(&str) -> [f64; 6]) -> HashMap<String, [f64; 6]> {
    text.lines()
        .filter_map(|l| l.trim().strip_prefix(prefix))
        .map(|l| {
            let (name, value) = l.split_once(sep).unwrap_or_else(|| panic!("no {sep} in {l}"));
            (name.trim().to_string(), parse(value))
        })
        .collect()
}

/// The first six numbers of a RAPID `[[j1,...,j6],[e1,...]]` value.
fn six_numbers(text: &str) -> [f64; 6] {
    let nums: Vec<f64> = text
        .split(|c: char| !(c.is_ascii_digit() || c == '.' || c == '-' || c == 'E' || c == '+'))
        .filter(|s| !s.is_empty() && s.chars().any(|c| c.is_ascii_digit()))
        .map(|s| s.parse().unwrap_or_else(|e| panic!("{s}: {e}")))
        .collect();
    std::array::from_fn(|i| nums[i])
}

/// The solution with two via points per segment and `robot`'s files in `format` with
/// the call hook `call`.
fn exported_with_vias(robot: &str, format: Format, call: &str) -> (Solution, Vec<ProgramFile>) {
    let cell = mixed_cell();
    let sol = with_vias(&cell, &solved(&cell), 2);
    let opts = ExportOptions { call: Some(call.into()), ..Default::default() };
    let files = export(&cell, &only(&sol, robot), format, &opts).unwrap();
    (sol, files)
}

#[test]
fn krl_has_one_ptp_per_point_with_the_joints() {
    let (sol, files) = exported_with_vias("K1", Format::KukaKrl, "SPOT");
    assert_eq!(files.iter().map(|f| f.file_name.as_str()).collect::<Vec<_>>(), ["K1.src", "K1.dat"]);
    let (src, dat) = (file(&files, "K1.src"), file(&files, "K1.dat"));
    assert!(src.contains("DEF K1( )") && src.trim_end().ends_with("END"));
    assert!(dat.contains("DEFDAT K1") && dat.trim_end().ends_with("ENDDAT"));
    // {A1 v,A2 v,...,E6 v}: the axis values are the second word of each field.
    let points = declarations(dat, "DECL E6AXIS ", "=", |value| {
        let fields: Vec<(&str, f64)> = value
            .trim_matches(|c| c == '{' || c == '}')
            .split(',')
            .map(|f| {
                let mut w = f.split_whitespace();
                (w.next().unwrap(), w.next().unwrap().parse().unwrap())
            })
            .collect();
        assert_eq!(fields.iter().map(|f| f.0).collect::<Vec<_>>(), ["A1", "A2", "A3", "A4", "A5", "A6", "E1", "E2", "E3", "E4", "E5", "E6"]);
        std::array::from_fn(|i| fields[i].1)
    });
    let ptp: Vec<&str> = src.lines().map(str::trim).filter(|l| l.starts_with("PTP ")).collect();
    let rp = path_of(&sol, "K1");
    assert_eq!(ptp.len(), rp.path.len(), "one PTP per path point");
    assert_eq!(points.len(), rp.path.len(), "one E6AXIS per path point");
    for (i, (line, p)) in ptp.iter().zip(&rp.path).enumerate() {
        let name = line.split_whitespace().nth(1).unwrap();
        assert_eq!(name, format!("XP{}", i + 1));
        // By default the robot stops at every point, as the motion model and the checks assume.
        assert!(!line.contains("C_PTP"), "{line} ({:?})", p.kind);
        // KUKA: A1..A6 are the URDF joints.
        assert_joints(&points[name].map(f64::to_radians), &p.joints, 0.0005 + 1e-9, line);
    }
    assert_eq!(src.lines().filter(|l| l.trim() == "SPOT( )").count(), rp.targets.len());
}

#[test]
fn rapid_has_one_moveabsj_per_point_with_the_joints() {
    let (sol, files) = exported_with_vias("A1", Format::AbbRapid, "Spot");
    let m = file(&files, "A1.mod");
    assert!(m.starts_with("MODULE A1\n") && m.trim_end().ends_with("ENDMODULE"));
    let targets = declarations(m, "CONST jointtarget ", ":=", six_numbers);
    let moves: Vec<&str> = m.lines().map(str::trim).filter(|l| l.starts_with("MoveAbsJ ")).collect();
    let rp = path_of(&sol, "A1");
    assert_eq!(moves.len(), rp.path.len(), "one MoveAbsJ per path point");
    assert_eq!(targets.len(), rp.path.len());
    for (i, (line, p)) in moves.iter().zip(&rp.path).enumerate() {
        let name = line["MoveAbsJ ".len()..].split('\\').next().unwrap();
        assert_eq!(name, format!("jt{}", i + 1));
        // By default the robot stops at every point, as the motion model and the checks assume.
        assert!(line.contains(", fine,"), "{line} ({:?})", p.kind);
        // IRB 2400 parallel linkage: controller J3 = URDF J3 + J2.
        let mut d = targets[name];
        d[2] -= d[1];
        assert_joints(&d.map(f64::to_radians), &p.joints, RECORD_TOL, line);
    }
    assert_eq!(m.lines().filter(|l| l.trim() == "Spot;").count(), rp.targets.len());
}

#[test]
fn csv_round_trips_for_every_robot() {
    let cell = mixed_cell();
    let sol = with_vias(&cell, &solved(&cell), 1);
    let files = export(&cell, &sol, Format::Csv, &ExportOptions::default()).unwrap();
    assert_eq!(files.len(), 3, "one file per robot, whatever the vendor");
    for rp in &sol.robots {
        let robot = &cell.robots[cell.robot_index(&rp.name).unwrap()];
        let text = file(&files, &format!("{}.csv", rp.name));
        let mut lines = text.lines();
        assert_eq!(lines.next(), Some(takt::export::csv::HEADER));
        let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
        assert_eq!(rows.len(), rp.path.len());
        for (i, (row, p)) in rows.iter().zip(&rp.path).enumerate() {
            assert_eq!(row.len(), 17);
            assert_eq!((row[0], row[1].parse::<usize>().unwrap()), (rp.name.as_str(), i));
            let kind = match row[2] {
                "home" => PointKind::Home,
                "via" => PointKind::Via,
                "target" => PointKind::Target(row[3].to_string()),
                k => panic!("kind {k}"),
            };
            assert_eq!(kind, p.kind);
            let q: Joints = std::array::from_fn(|j| row[4 + j].parse::<f64>().unwrap().to_radians());
            assert_joints(&q, &p.joints, 1e-12, "csv joints");
            assert!((row[10].parse::<f64>().unwrap() - p.time_from_prev).abs() < 1e-12);
            let v: Vec<f64> = row[11..17].iter().map(|s| s.parse().unwrap()).collect();
            let pose = Pose::from_xyz_wpr([v[0], v[1], v[2]], [v[3], v[4], v[5]]);
            let tcp = robot.base.mul(&robot.model.fk_tcp(&p.joints, &robot.tool));
            assert!(tcp.translation_distance(&pose) < 1e-8 && tcp.rotation_distance(&pose) < 1e-6, "TCP of row {i}");
            if let PointKind::Target(id) = &p.kind {
                let target = &cell.targets[cell.target_index(id).unwrap()];
                assert!(pose.translation_distance(&target.pose) < 1e-6, "the TCP is at {id}");
            }
        }
    }
}

#[test]
fn a_model_without_the_format_is_refused_naming_robot_and_format() {
    let cell = mixed_cell();
    let sol = solved(&cell);
    for (format, ok) in [(Format::FanucLs, "F1"), (Format::KukaKrl, "K1"), (Format::AbbRapid, "A1")] {
        let e = export(&cell, &sol, format, &ExportOptions::default()).unwrap_err();
        let ExportError::NoMapping { robot, format: f, .. } = &e else { panic!("{e}") };
        assert_ne!(robot, ok);
        assert_eq!(*f, format);
        let message = e.to_string();
        assert!(message.contains(robot.as_str()) && message.contains(format.name()), "{message}");
        assert!(e.is_bad_input());
        assert!(export(&cell, &only(&sol, ok), format, &ExportOptions::default()).is_ok());
    }
}

#[test]
fn a_solution_of_another_cell_is_refused() {
    let cell = mixed_cell();
    let sol = solved(&cell);
    let mut renamed = sol.clone();
    renamed.robots[0].name = "X9".into();
    let e = export(&cell, &renamed, Format::Csv, &ExportOptions::default()).unwrap_err();
    assert!(matches!(e, ExportError::NotInCell(_)) && e.to_string().contains("no robot X9"), "{e}");
    // The same cell with a target moved: the robot's TCP is no longer there.
    let mut moved = cell.clone();
    let id = path_of(&sol, "F1").targets[0].clone();
    let t = moved.target_index(&id).unwrap();
    moved.targets[t].pose.translation.z += 0.05;
    let e = export(&moved, &sol, Format::FanucLs, &ExportOptions::default()).unwrap_err().to_string();
    assert!(e.contains(&id) && e.contains("50.0 mm"), "{e}");
    let mut unknown = sol.clone();
    unknown.robots[0].path[1].kind = PointKind::Target("NOPE".into());
    let e = export(&cell, &unknown, Format::Csv, &ExportOptions::default()).unwrap_err().to_string();
    assert!(e.contains("no target NOPE"), "{e}");
}

#[test]
fn a_bad_call_hook_is_refused() {
    let cell = mixed_cell();
    let sol = only(&solved(&cell), "F1");
    let opts = ExportOptions { call: Some("SPOT ; ABORT".into()), ..Default::default() };
    let e = export(&cell, &sol, Format::FanucLs, &opts).unwrap_err();
    assert!(matches!(e, ExportError::BadOption { .. }) && e.to_string().contains("--call"), "{e}");
}

/// The solution with interlocks: Z1 shared by all three robots, Z2 by F1 and K1; every
/// robot acquires its zones at path[1] (a via point) and releases Z1 at path[3], Z2 at
/// path[4].
fn with_zones(sol: &Solution) -> Solution {
    let mut s = sol.clone();
    s.interlocks = vec![
        takt::solution::Interlock { zone: "Z1".into(), robots: vec!["F1".into(), "A1".into(), "K1".into()] },
        takt::solution::Interlock { zone: "Z2".into(), robots: vec!["F1".into(), "K1".into()] },
    ];
    for rp in &mut s.robots {
        let both = rp.name != "A1";
        rp.path[1].acquire = if both { vec!["Z1".into(), "Z2".into()] } else { vec!["Z1".into()] };
        rp.path[3].release = vec!["Z1".into()];
        if both {
            rp.path[4].release = vec!["Z2".into()];
        }
    }
    s
}

/// The handshakes of a program as (index of the preceding move, event) with events
/// `on N`, `wait N`, `off N`, read with `event` from each line; `is_move` marks the
/// motion lines.
fn handshake_events(text: &str, is_move: impl Fn(&str) -> bool, event: impl Fn(&str) -> Option<String>) -> Vec<(usize, String)> {
    let mut moves = 0usize;
    let mut out = Vec::new();
    for line in text.lines() {
        if is_move(line) {
            moves += 1;
        } else if let Some(e) = event(line) {
            out.push((moves - 1, e));
        }
    }
    out
}

fn number_in(line: &str, open: char, close: char) -> u32 {
    let a = line.find(open).unwrap() + 1;
    let b = a + line[a..].find(close).unwrap();
    line[a..b].trim().parse().unwrap()
}

#[test]
fn programs_carry_the_interlock_handshakes() {
    let cell = mixed_cell();
    let sol = with_zones(&with_vias(&cell, &solved(&cell), 2));
    let opts = ExportOptions { io_base: 10, ..Default::default() };
    // What every program must say: at path[1] request and wait (Z1 = 10, Z2 = 11), at
    // path[3] and path[4] switch the requests off.
    let expected = |robot: &str| -> Vec<(usize, String)> {
        if robot == "A1" {
            vec![(1, "on 10".into()), (1, "wait 10".into()), (3, "off 10".into())]
        } else {
            vec![(1, "on 10".into()), (1, "on 11".into()), (1, "wait 10".into()), (1, "wait 11".into()), (3, "off 10".into()), (4, "off 11".into())]
        }
    };
    let ls = export(&cell, &only(&sol, "F1"), Format::FanucLs, &opts).unwrap();
    let text = file(&ls, "F1.ls");
    let events = handshake_events(
        text,
        |l| l.contains(":J P["),
        |l| {
            let l = l.trim();
            if l.contains("WAIT DI[") && l.contains("]=ON") {
                Some(format!("wait {}", number_in(l, '[', ']')))
            } else if l.contains("DO[") && l.contains("]=ON") {
                Some(format!("on {}", number_in(l, '[', ']')))
            } else if l.contains("DO[") && l.contains("]=OFF") {
                Some(format!("off {}", number_in(l, '[', ']')))
            } else {
                None
            }
        },
    );
    assert_eq!(events, expected("F1"), "{text}");
    assert!(text.contains("! acquire zone Z1 Z2") && text.contains("! release zone Z1"), "{text}");
    let ls = read_ls(text);
    assert!(moves(&ls)[1].1, "the via point with a handshake is FINE");

    let krl = export(&cell, &only(&sol, "K1"), Format::KukaKrl, &opts).unwrap();
    let src = file(&krl, "K1.src");
    let events = handshake_events(
        src,
        |l| l.trim().starts_with("PTP "),
        |l| {
            let l = l.trim();
            if l.starts_with("WAIT FOR $IN[") {
                Some(format!("wait {}", number_in(l, '[', ']')))
            } else if l.starts_with("$OUT[") && l.contains("=TRUE") {
                Some(format!("on {}", number_in(l, '[', ']')))
            } else if l.starts_with("$OUT[") && l.contains("=FALSE") {
                Some(format!("off {}", number_in(l, '[', ']')))
            } else {
                None
            }
        },
    );
    assert_eq!(events, expected("K1"), "{src}");
    let second_ptp = src.lines().filter(|l| l.trim().starts_with("PTP ")).nth(1).unwrap();
    assert!(!second_ptp.contains("C_PTP") && src.contains("acquire zone Z2"), "{second_ptp}");

    let rapid = export(&cell, &only(&sol, "A1"), Format::AbbRapid, &opts).unwrap();
    let m = file(&rapid, "A1.mod");
    let zone_no = |l: &str| l.split(|c: char| !c.is_ascii_digit()).find(|s| !s.is_empty()).unwrap().parse::<u32>().unwrap();
    let events = handshake_events(
        m,
        |l| l.trim().starts_with("MoveAbsJ "),
        |l| {
            let l = l.trim();
            if let Some(rest) = l.strip_prefix("WaitDI diZone") {
                Some(format!("wait {}", zone_no(rest)))
            } else if let Some(rest) = l.strip_prefix("SetDO doZone") {
                let n = zone_no(rest);
                Some(if rest.contains(", 1;") { format!("on {n}") } else { format!("off {n}") })
            } else {
                None
            }
        },
    );
    assert_eq!(events, expected("A1"), "{m}");

    // interlocks.csv for the cell controller: one row per zone and robot.
    let all = export(&cell, &sol, Format::Csv, &opts).unwrap();
    let csv = file(&all, "interlocks.csv");
    let rows: Vec<Vec<&str>> = csv.lines().skip(1).map(|l| l.split(',').collect()).collect();
    assert_eq!(csv.lines().next().unwrap(), "zone,robot,request_output,grant_input,acquire_points,release_points");
    assert_eq!(rows.len(), 5);
    assert_eq!(rows[0], ["Z1", "F1", "10", "10", "1", "3"]);
    assert_eq!(rows[4], ["Z2", "K1", "11", "11", "1", "4"]);
    // Without zones: no interlocks.csv.
    let plain = export(&cell, &only(&with_vias(&cell, &solved(&cell), 2), "A1"), Format::AbbRapid, &opts).unwrap();
    assert!(plain.iter().all(|f| f.file_name != "interlocks.csv"));
}
