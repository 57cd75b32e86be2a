//! The cell file (`takt-cell/1`): loading, every problem reported at once, atomic
//! saving with a backup, round trips, CSV target import and reachability — against
//! the real built-in robots.

use std::fs;
use std::path::{Path, PathBuf};
use takt::cell::{csv, Cell, CellError, CellRobot, Metric, ModelRef, Obstacle, ObstacleShape, Problem, Reach, Target};
use takt::geom::Pose;

const FIXTURE: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/fixtures/cells/two_robots.cell.json");

fn fixture_text() -> String {
    fs::read_to_string(FIXTURE).expect("fixture")
}

fn write(dir: &Path, name: &str, text: &str) -> PathBuf {
    let p = dir.join(name);
    fs::write(&p, text).unwrap();
    p
}

/// Loads `text` as a cell file in a fresh folder and returns the error.
fn load_err(text: &str) -> CellError {
    let dir = tempfile::tempdir().unwrap();
    let p = write(dir.path(), "bad.cell.json", text);
    match Cell::load(&p) {
        Ok(_) => panic!("expected an error for:\n{text}"),
        Err(e) => e,
    }
}

fn problems(err: &CellError) -> Vec<String> {
    err.problems().iter().map(Problem::to_string).collect()
}

fn close(a: &Pose, b: &Pose) -> bool {
    a.translation_distance(b) < 1e-12 && a.rotation_distance(b) < 1e-12
}

fn names(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = fs::read_dir(dir).unwrap().map(|e| e.unwrap().file_name().to_string_lossy().into_owned()).collect();
    v.sort();
    v
}

#[test]
fn a_valid_cell_loads_in_si_units() {
    let cell = Cell::load(FIXTURE).unwrap();
    assert_eq!(cell.name, "Two robots, four welds");
    assert_eq!(cell.path.as_deref(), Some(Path::new(FIXTURE)));
    assert_eq!(cell.robots.len(), 2);
    let r1 = &cell.robots[0];
    assert_eq!(r1.model_ref, ModelRef::Name("fanuc-r2000ic-165f".into()));
    assert_eq!(r1.model.name, "fanuc-r2000ic-165f");
    assert!(close(&r1.base, &Pose::from_xyz_wpr([0.0, -1800.0, 0.0], [0.0, 0.0, 90.0])));
    assert_eq!(r1.home, [0.0, 0.0, 0.0, 0.0, -90f64.to_radians(), 0.0]);
    assert!((r1.tool.translation.z - 0.35).abs() < 1e-15);
    let r2 = &cell.robots[1];
    assert_eq!(r2.home, [0.0; 6]);
    assert_eq!(r2.tool.rotation, glam::DMat3::IDENTITY);

    assert_eq!(cell.targets.len(), 4);
    let w1 = &cell.targets[0];
    assert_eq!(w1.id, "W001");
    assert!((w1.pose.translation - glam::DVec3::new(0.0, -0.6, 0.8)).length() < 1e-15);
    assert!((w1.pose.z_axis() + glam::DVec3::Z).length() < 1e-12, "W = 180° approaches downwards");
    assert_eq!(w1.process_time, 0.5);
    assert_eq!(w1.robots.as_deref(), Some(&["R1".to_string()][..]));
    assert_eq!(w1.spin_step, Some(30f64.to_radians()));
    assert_eq!(w1.spin_angles().len(), 12);
    assert_eq!(cell.targets[3].process_time, 0.0);
    assert_eq!(cell.targets[3].spin_step, None);

    match &cell.obstacles[0].shape {
        ObstacleShape::Box { pose, size } => {
            assert!((size.x - 1.2).abs() < 1e-15 && (pose.translation.z - 0.25).abs() < 1e-15);
        }
        other => panic!("{other:?}"),
    }
    match &cell.obstacles[1].shape {
        ObstacleShape::Cylinder { pose, radius, length } => {
            assert_eq!((*radius, *length), (0.1, 1.0));
            assert!(pose.z_axis().x.abs() > 0.999, "P = 90° lays the cylinder axis along x");
        }
        other => panic!("{other:?}"),
    }
    let s = cell.settings;
    assert_eq!((s.alpha, s.beta, s.metric, s.safety_margin, s.seed, s.seconds), (1.0, 2.0, Metric::Trapezoid, 0.025, 7, 3.0));
    assert_eq!(cell.meta["revision"], 3);
    assert_eq!(cell.validate(), []);
}

#[test]
fn defaults_fill_what_is_left_out() {
    let dir = tempfile::tempdir().unwrap();
    let p = write(
        dir.path(),
        "tiny.cell.json",
        // With a byte-order mark, as some editors write.
        &format!(
            "\u{feff}{}",
            r#"{ "format": "takt-cell/1", "robots": [ { "name": "R1", "model": "kuka-kr6-r700-sixx" } ],
                 "targets": [ { "id": "A", "xyz": [400, 0, 300], "wpr": [180, 0, 0] } ] }"#
        ),
    );
    let cell = Cell::load(&p).unwrap();
    assert_eq!(cell.name, "tiny");
    assert_eq!(cell.robots[0].base, Pose::IDENTITY);
    assert_eq!(cell.robots[0].tool, Pose::IDENTITY);
    assert_eq!(cell.robots[0].home, [0.0; 6]);
    let s = cell.settings;
    // The acceleration-true metric is the default; the paper's eq. (6) must be asked for.
    assert_eq!((s.alpha, s.beta, s.metric, s.safety_margin, s.seed, s.seconds), (1.0, 1.0, Metric::Trapezoid, 0.05, 1, 10.0));
    assert_eq!((s.approach_radius, s.approach_depth), (0.020, 0.150));
    assert!(cell.obstacles.is_empty() && cell.meta.is_empty());
}

#[test]
fn save_then_load_gives_the_same_cell_and_keeps_a_backup() {
    let dir = tempfile::tempdir().unwrap();
    let original_text = fixture_text();
    let p = write(dir.path(), "cell.cell.json", &original_text);
    let cell = Cell::load(&p).unwrap();

    cell.save(&p).unwrap();
    assert_eq!(names(dir.path()), ["cell.cell.json", "cell.cell.json.bak"], "no temporary file is left");
    assert_eq!(fs::read_to_string(dir.path().join("cell.cell.json.bak")).unwrap(), original_text);
    let saved_text = fs::read_to_string(&p).unwrap();
    let again = Cell::load(&p).unwrap();
    assert_eq!(again, cell);

    // Saving the reloaded cell writes the very same text (a fixed point), and the
    // backup is now the previous save.
    again.save(&p).unwrap();
    assert_eq!(fs::read_to_string(&p).unwrap(), saved_text);
    assert_eq!(fs::read_to_string(dir.path().join("cell.cell.json.bak")).unwrap(), saved_text);
    assert_eq!(names(dir.path()), ["cell.cell.json", "cell.cell.json.bak"]);

    // Numbers come back in mm and degrees as written.
    assert!(saved_text.contains(r#""xyz": [-100, -300, 900.5], "wpr": [170, 10, -30]"#), "{saved_text}");
    assert!(saved_text.contains(r#""base": { "xyz": [0, 1200, 0], "wpr": [0, 0, -90] }"#), "{saved_text}");
    assert!(saved_text.contains(r#""safety_margin": 25"#));
}

#[test]
fn a_cell_built_in_memory_round_trips() {
    let mut cell = Cell::new("built in code");
    let mut r = CellRobot::from_model_name("R1", "abb-irb2400-10", Path::new(".")).unwrap();
    r.base = Pose::from_translation(glam::DVec3::new(0.1 + 0.2, -1.0 / 3.0, 0.0));
    r.home[4] = 0.5;
    cell.robots.push(r);
    let mut t = Target::new("T1", Pose::from_axis_angle(glam::DVec3::new(1.0, 2.0, 3.0).normalize(), 2.0));
    t.pose.translation = glam::DVec3::new(0.9, 0.1, 0.7);
    t.spin_step = Some(0.4);
    cell.targets.push(t);
    cell.obstacles.push(Obstacle { name: "b".into(), shape: ObstacleShape::Box { pose: Pose::IDENTITY, size: glam::DVec3::splat(0.3) } });
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("mem.cell.json");
    cell.save(&p).unwrap();
    let back = Cell::load(&p).unwrap();
    assert_eq!(back.robots[0].base, cell.robots[0].base, "lengths come back bit for bit");
    assert_eq!(back.robots[0].home, cell.robots[0].home);
    assert_eq!(back.targets[0].spin_step, cell.targets[0].spin_step);
    assert!(close(&back.targets[0].pose, &cell.targets[0].pose));
    assert_eq!(back.obstacles, cell.obstacles);
    // And from then on the file is a fixed point.
    back.save(&p).unwrap();
    assert_eq!(Cell::load(&p).unwrap(), back);
}

#[test]
fn save_refuses_an_invalid_cell_and_writes_nothing() {
    let mut cell = Cell::load(FIXTURE).unwrap();
    cell.targets[1].pose.translation.x = f64::NAN;
    cell.settings.seconds = 0.0;
    let dir = tempfile::tempdir().unwrap();
    let err = cell.save(dir.path().join("x.cell.json")).unwrap_err();
    assert_eq!(problems(&err), ["targets[1] (id \"W002\").xyz[0]: not a finite number (NaN)", "settings.seconds: must be more than 0 (found 0 s)"]);
    assert!(names(dir.path()).is_empty());
}

#[test]
fn nan_and_infinity_are_not_numbers_in_json() {
    let text = fixture_text().replace(r#""xyz": [200, 0, 700]"#, r#""xyz": [200, NaN, 700]"#).replace(r#""radius": 100"#, r#""radius": -Infinity"#).replace(r#""seconds": 3"#, r#""seconds": 1e999"#);
    let err = load_err(&text);
    let p = problems(&err);
    assert_eq!(p.len(), 3, "{err}");
    assert!(p[0].starts_with("targets[1] (id \"W002\").xyz[1]: NaN is not a finite number"), "{}", p[0]);
    assert!(p[0].ends_with("at line 15 column 34"), "{}", p[0]);
    assert!(p[1].starts_with("obstacles[1] (name \"post\").cylinder.radius: -Infinity is not a finite number"), "{}", p[1]);
    assert!(p[2].starts_with("settings.seconds: 1e999 is not a finite number"), "{}", p[2]);
    assert!(err.to_string().contains("line 15"));
}

#[test]
fn a_type_error_names_the_field_and_position() {
    let text = fixture_text().replace(r#""xyz": [200, 0, 700]"#, r#""xyz": [200, "a", 700]"#);
    let err = load_err(&text);
    assert!(matches!(err, CellError::Data { .. }));
    let msg = err.to_string();
    assert!(msg.ends_with(r#"targets[1].xyz[1]: invalid type: string "a", expected f64 at line 15 column 36"#), "{msg}");
}

#[test]
fn unknown_keys_are_named() {
    let text = fixture_text().replace(r#""process_time": 0.5 },"#, r#""process_time": 0.5, "speed": 3 },"#);
    let msg = load_err(&text).to_string();
    assert!(msg.contains("targets[1].speed: unknown field `speed`"), "{msg}");
    let msg = load_err(&fixture_text().replace(r#""meta""#, r#""extra""#)).to_string();
    assert!(msg.contains("extra: unknown field `extra`"), "{msg}");
}

#[test]
fn a_syntax_error_gives_line_and_column() {
    let text = fixture_text().replace(r#""W002", "xyz""#, r#""W002" "xyz""#);
    match load_err(&text) {
        CellError::Syntax { line, message, .. } => {
            assert_eq!(line, 15);
            assert!(message.contains("expected"), "{message}");
        }
        other => panic!("{other}"),
    }
}

#[test]
fn the_format_tag_is_checked() {
    let err = load_err(&fixture_text().replace("takt-cell/1", "takt-cell/2"));
    assert_eq!(problems(&err), ["format: expected \"takt-cell/1\", found \"takt-cell/2\""]);
    let err = load_err(&fixture_text().replace(r#""format": "takt-cell/1","#, ""));
    assert!(problems(&err)[0].starts_with("format: missing"), "{err}");
    // A newer format with keys this version does not know: the tag explains it.
    let newer = fixture_text().replace("takt-cell/1", "takt-cell/2").replace(r#""meta""#, r#""conveyors""#);
    let p = problems(&load_err(&newer));
    assert!(p[0].starts_with("format: expected \"takt-cell/1\""), "{p:?}");
}

#[test]
fn duplicate_target_ids_name_both() {
    let err = load_err(&fixture_text().replace(r#""id": "W003""#, r#""id": "W001""#));
    assert_eq!(problems(&err), ["targets[2] (id \"W001\").id: duplicate id \"W001\", also targets[0] (id \"W001\")"]);
    assert!(err.to_string().starts_with(&format!("{}", err.path().display())));
}

#[test]
fn an_unknown_robot_model_is_named_with_the_built_ins() {
    let err = load_err(&fixture_text().replace(r#""model": "abb-irb2400-10""#, r#""model": "abb-irb9999""#));
    let p = problems(&err);
    assert_eq!(p.len(), 1, "{p:?}");
    assert!(p[0].starts_with("robots[1] (name \"R2\").model: unknown robot model 'abb-irb9999'"), "{}", p[0]);
    for builtin in ["fanuc-r2000ic-165f", "abb-irb2400-10", "kuka-kr6-r700-sixx"] {
        assert!(p[0].contains(builtin), "{}", p[0]);
    }
}

#[test]
fn an_unknown_robot_in_a_target_list_is_named() {
    let err = load_err(&fixture_text().replace(r#""robots": ["R2"]"#, r#""robots": ["R2", "R7"]"#));
    assert_eq!(problems(&err), ["targets[2] (id \"W003\").robots[1]: unknown robot \"R7\" (robots in the cell: R1, R2)"]);
}

#[test]
fn a_home_outside_the_joint_limits_names_joint_and_limits() {
    let err = load_err(&fixture_text().replace(r#""home": [0, 0, 0, 0, -90, 0]"#, r#""home": [0, 0, 0, 0, -130, 0]"#));
    assert_eq!(problems(&err), ["robots[0] (name \"R1\").home[4]: J5 (joint_5) = -130° is outside its limits -125° to 125° (model fanuc-r2000ic-165f)"]);
}

const TRIANGLE_STL: &str = "solid t\nfacet normal 0 0 1\n outer loop\n  vertex 0 0 0\n  vertex 100 0 0\n  vertex 0 100 0\n endloop\nendfacet\nendsolid t\n";

fn with_mesh(mesh: &str) -> String {
    fixture_text().replace(r#"{ "name": "post","#, &format!(r#"{{ "name": "fixture", "mesh": "{mesh}", "pose": {{ "xyz": [0, 0, 500], "wpr": [0, 0, 45] }} }}, {{ "name": "post","#))
}

#[test]
fn a_missing_mesh_is_named() {
    let err = load_err(&with_mesh("fixture.stl"));
    let p = problems(&err);
    assert_eq!(p.len(), 1, "{p:?}");
    assert!(p[0].starts_with("obstacles[1] (name \"fixture\").mesh: cannot load \"fixture.stl\""), "{}", p[0]);
}

#[test]
fn a_mesh_loads_and_its_path_follows_a_save_elsewhere() {
    let dir = tempfile::tempdir().unwrap();
    write(dir.path(), "fixture.stl", TRIANGLE_STL);
    let p = write(dir.path(), "m.cell.json", &with_mesh("fixture.stl"));
    let cell = Cell::load(&p).unwrap();
    match &cell.obstacles[1].shape {
        ObstacleShape::Mesh { file, mesh, unit, .. } => {
            assert_eq!(file, "fixture.stl");
            assert_eq!(*unit, 0.001);
            assert_eq!(mesh.triangles.len(), 1);
            assert!((mesh.vertices[1][0] - 0.1).abs() < 1e-6, "mm scaled to metres");
        }
        other => panic!("{other:?}"),
    }
    fs::create_dir(dir.path().join("sub")).unwrap();
    let elsewhere = dir.path().join("sub").join("m.cell.json");
    cell.save(&elsewhere).unwrap();
    assert!(fs::read_to_string(&elsewhere).unwrap().contains(r#""mesh": "../fixture.stl""#));
    let moved = Cell::load(&elsewhere).unwrap();
    assert_eq!(moved.obstacles[1].shape.pose(), cell.obstacles[1].shape.pose());
}

#[test]
fn a_malformed_mesh_is_named() {
    let dir = tempfile::tempdir().unwrap();
    write(dir.path(), "fixture.stl", "this is not an STL file");
    let p = write(dir.path(), "m.cell.json", &with_mesh("fixture.stl"));
    let p = problems(&Cell::load(&p).unwrap_err());
    assert_eq!(p.len(), 1, "{p:?}");
    assert!(p[0].starts_with("obstacles[1] (name \"fixture\").mesh: cannot load \"fixture.stl\""), "{}", p[0]);
}

#[test]
fn several_problems_are_reported_at_once() {
    let text = fixture_text()
        .replace(r#""name": "R2""#, r#""name": "R1""#)
        .replace(r#""model": "fanuc-r2000ic-165f""#, r#""model": "no-such-robot""#)
        .replace(r#""id": "W004""#, r#""id": """#)
        .replace(r#""process_time": 0.5 },"#, r#""process_time": -2 },"#)
        .replace(r#""spin_step": 90"#, r#""spin_step": 400"#)
        .replace(r#""size": [1200, 800, 500]"#, r#""size": [1200, 0, 500]"#)
        .replace(r#""radius": 100"#, r#""radius": -5"#)
        .replace(r#""alpha": 1.0, "beta": 2.0"#, r#""alpha": 0, "beta": 0"#)
        .replace(r#""safety_margin": 25"#, r#""safety_margin": -1"#)
        .replace(r#""seconds": 3"#, r#""seconds": 0"#);
    let err = load_err(&text);
    let p = problems(&err);
    let expected = [
        "robots[0] (name \"R1\").model: unknown robot model 'no-such-robot'",
        "robots[1] (name \"R1\").name: duplicate robot name \"R1\", also robots[0] (name \"R1\")",
        "targets[1] (id \"W002\").process_time: must not be negative (found -2 s)",
        "targets[2] (id \"W003\").robots[0]: unknown robot \"R2\" (robots in the cell: R1)",
        "targets[2] (id \"W003\").spin_step: must be from 0.1° to 360° (found 400°)",
        "targets[3].id: empty id",
        "obstacles[0] (name \"table\").box.size[1]: must be positive (found 0 mm)",
        "obstacles[1] (name \"post\").cylinder.radius: must be positive (found -5 mm)",
        "settings: alpha and beta are both 0",
        "settings.safety_margin: must not be negative (found -1 mm)",
        "settings.seconds: must be more than 0 (found 0 s)",
    ];
    assert_eq!(p.len(), expected.len(), "{err}");
    for (got, want) in p.iter().zip(expected) {
        assert!(got.starts_with(want), "got {got:?}\nwant {want:?}");
    }
    assert!(err.to_string().contains(&format!("bad.cell.json: {} problems:\n  robots[0]", expected.len())), "{err}");
}

#[test]
fn an_obstacle_needs_exactly_one_shape() {
    let text = fixture_text().replace(r#""box": { "center": [0, 0, 250], "size": [1200, 800, 500] }"#, r#""pose": { "xyz": [0, 0, 0] }"#).replace(r#""radius": 100"#, r#""radius": 0"#);
    let p = problems(&load_err(&text));
    assert_eq!(
        p,
        ["obstacles[0] (name \"table\"): needs exactly one shape: \"box\", \"cylinder\" or \"mesh\" (found none)", "obstacles[1] (name \"post\").cylinder.radius: must be positive (found 0 mm)",]
    );
}

#[test]
fn csv_targets_import_with_header_and_comments() {
    let dir = tempfile::tempdir().unwrap();
    let csv_path = write(dir.path(), "targets.csv", "# spot welds, mm and degrees\nid,x,y,z,w,p,r,process_time\nW101, 200, -100, 700, 180, 0, 0, 0.4  # left\n\nW102,250,-100,700,180,0,0\n");
    let targets = csv::read_targets(&csv_path).unwrap();
    assert_eq!(targets.len(), 2);
    assert_eq!(targets[0].process_time, 0.4);
    assert_eq!(targets[1].process_time, 0.0);
    let mut cell = Cell::load(FIXTURE).unwrap();
    cell.add_targets(targets.clone(), &csv_path).unwrap();
    assert_eq!(cell.targets.len(), 6);
    assert_eq!(cell.target_index("W102"), Some(5));

    // Importing them again clashes, and nothing is added.
    let err = cell.add_targets(targets, &csv_path).unwrap_err();
    assert_eq!(
        problems(&err),
        ["targets[6] (id \"W101\").id: duplicate id \"W101\", also targets[4] (id \"W101\")", "targets[7] (id \"W102\").id: duplicate id \"W102\", also targets[5] (id \"W102\")"]
    );
    assert_eq!(cell.targets.len(), 6);
}

#[test]
fn csv_bad_lines_are_each_reported() {
    let text = "id,x,y,z,w,p,r\nA,1,2,3,0,0,0\nB,1,abc,3,0,0,0  # typo\nA,4,5,6,0,0,0\nC,1,2\n";
    let err = csv::import_targets(text, Path::new("targets.csv")).unwrap_err();
    assert_eq!(
        err.to_string(),
        "targets.csv: 3 problems:\n  line 3, column \"y\": \"abc\" is not a number\n  line 4, column \"id\": duplicate id \"A\", also on line 2\n  line 5: expected 7 or 8 fields (id,x,y,z,w,p,r[,process_time]), found 3"
    );
    let one = csv::import_targets("A,1,2,3,0,0,x\n", Path::new("t.csv")).unwrap_err();
    assert_eq!(one.to_string(), "t.csv: line 1, column \"r\": \"x\" is not a number");
}

#[test]
fn unreachable_targets_are_reported_and_reachable_ones_not() {
    let mut cell = Cell::load(FIXTURE).unwrap();
    assert_eq!(cell.unreachable_targets(), []);
    cell.targets.push(Target::new("FAR", Pose::from_xyz_wpr([10_000.0, 0.0, 1000.0], [180.0, 0.0, 0.0])));
    let mut only_r2 = Target::new("R2ONLY", Pose::from_xyz_wpr([0.0, -2600.0, 800.0], [180.0, 0.0, 0.0]));
    only_r2.robots = Some(vec!["R2".into()]);
    only_r2.spin_step = Some(60f64.to_radians());
    cell.targets.push(only_r2);
    let p = cell.unreachable_targets();
    let text: Vec<String> = p.iter().map(Problem::to_string).collect();
    assert_eq!(
        text,
        [
            "targets[4] (id \"FAR\"): no robot can reach it (R1: out of reach; R2: out of reach)",
            "targets[5] (id \"R2ONLY\"): no robot can reach it (R1: not in the target's robots list; R2: out of reach at all 6 spin angles)",
        ]
    );
    // R1 does reach the spot R2 may not, which is the point of the list.
    cell.targets[5].robots = None;
    assert!(cell.reach(0, 5).is_reachable());
    assert_eq!(cell.unreachable_targets().len(), 1);
}

#[test]
fn a_target_reachable_only_at_some_spin_angle() {
    let mut cell = Cell::new("spin");
    let mut r = CellRobot::from_model_name("R1", "fanuc-r2000ic-165f", Path::new(".")).unwrap();
    r.tool = Pose::from_xyz_wpr([250.0, 0.0, 100.0], [0.0, 0.0, 0.0]); // offset tool
    cell.robots.push(r);
    cell.targets.push(Target::new("S", Pose::from_xyz_wpr([700.0, 0.0, 500.0], [180.0, 0.0, 0.0])));
    assert!(!cell.reach(0, 0).is_reachable());
    assert_eq!(cell.unreachable_targets().len(), 1);

    cell.targets[0].spin_step = Some(90f64.to_radians());
    match cell.reach(0, 0) {
        Reach::Reachable { angles, .. } => assert!(angles < 4, "only some of the 4 angles work"),
        other => panic!("{other:?}"),
    }
    assert_eq!(cell.unreachable_targets(), []);

    // The candidate poses are the ones IK is asked about: the first is the target
    // itself, all share its position and approach axis, and one of them solves.
    let poses: Vec<Pose> = cell.target_poses_in_base(0, 0).collect();
    assert_eq!(poses.len(), 4);
    let target = cell.targets[0].pose;
    assert_eq!(poses[0], target);
    assert!(poses.iter().all(|p| p.translation_distance(&target) < 1e-12 && (p.z_axis() - target.z_axis()).length() < 1e-12));
    let robot = &cell.robots[0];
    let mut sol = Vec::new();
    let solvable: Vec<bool> = poses
        .iter()
        .map(|p| {
            robot.model.ik_tcp(p, &robot.tool, &mut sol);
            if let Some(q) = sol.first() {
                assert!(close(&robot.model.fk_tcp(q, &robot.tool), p) || robot.model.fk_tcp(q, &robot.tool).translation_distance(p) < 1e-9);
            }
            !sol.is_empty()
        })
        .collect();
    assert!(!solvable[0] && solvable.iter().any(|&s| s), "{solvable:?}");
}

#[test]
fn an_inline_robot_model_object_is_read_and_written_back() {
    let urdf = concat!(env!("CARGO_MANIFEST_DIR"), "/assets/robots/kuka-kr6-r700-sixx.urdf");
    let text = format!(r#"{{ "format": "takt-cell/1", "robots": [ {{ "name": "K", "model": {{ "urdf": "{urdf}", "accel": [300, 300, 300, 300, 300, 300] }} }} ] }}"#);
    let dir = tempfile::tempdir().unwrap();
    let p = write(dir.path(), "inline.cell.json", &text);
    let cell = Cell::load(&p).unwrap();
    assert!(matches!(&cell.robots[0].model_ref, ModelRef::Spec(s) if s.urdf == urdf));
    assert!((cell.robots[0].model.joints[0].max_acceleration - 300f64.to_radians()).abs() < 1e-12);
    cell.save(&p).unwrap();
    assert_eq!(Cell::load(&p).unwrap(), cell);

    let bad = text.replace(r#""accel""#, r#""acel""#);
    let msg = load_err(&bad).to_string();
    assert!(msg.contains("robots[0].model.acel: unknown field `acel`"), "{msg}");
}
