//! The weld approach corridor (issue 12, item 5): the gun tip may be inside an obstacle
//! only within the corridor about its own target's approach axis. Each scenario is
//! judged the same by the solver's segment checks (certified and fixed-step, at several
//! resolutions) and by `takt check` (`check::check` on a hand-built solution, its own
//! corridor code).

use glam::DVec3;
use std::path::Path;
use takt::cell::{Cell, CellRobot, Obstacle, ObstacleShape, Target};
use takt::check::{check, CheckReport};
use takt::collide::{CollideOptions, World};
use takt::geom::{Joints, Pose};
use takt::motion::MotionModel;
use takt::solution::{PathPoint, PointKind, RobotPath, Solution, SolverInfo};

const ZERO: Joints = [0.0; 6];

/// The TCP of the zero configuration: the gun (450 mm along the flange z axis) points
/// along +x, so a target there is approached along +x and the tip spans x ∈ [2.157,
/// 2.257] m, the gun body (radius 60 mm) ends at x = 2.157 m.
const TCP: DVec3 = DVec3::new(2.257, 0.0, 1.97);

/// Segment resolutions (metres) the solver's checks are run at.
const RESOLUTIONS: [f64; 5] = [0.001, 0.002, 0.005, 0.010, 0.020];

/// One FANUC R-2000iC/165F at the origin with the 450 mm gun, the 50 mm margin and the
/// default corridor (20 mm × 150 mm).
fn one_robot() -> Cell {
    let mut cell = Cell::new("corridor test");
    let mut r = CellRobot::from_model_name("R1", "fanuc-r2000ic-165f", Path::new(".")).unwrap();
    r.tool = Pose::from_xyz_wpr([0.0, 0.0, 450.0], [0.0; 3]);
    cell.robots.push(r);
    cell
}

fn boxed(name: &str, center: DVec3, size: [f64; 3]) -> Obstacle {
    Obstacle { name: name.into(), shape: ObstacleShape::Box { pose: Pose::from_translation(center), size: DVec3::from(size) } }
}

/// A sheet whose face (x = 2.257 m) holds the zero configuration's TCP.
fn part() -> Obstacle {
    boxed("part", TCP + DVec3::new(0.15, 0.0, 0.0), [0.3, 1.0, 1.0])
}

/// A target at the zero configuration's TCP moved by `d`, in its orientation.
fn target(cell: &Cell, id: &str, d: DVec3) -> Target {
    let tcp = cell.robots[0].tcp_in_world(&ZERO);
    Target::new(id, Pose::new(tcp.rotation, tcp.translation + d))
}

/// The IK solution nearest the zero configuration with the TCP moved by `d` from the
/// zero configuration's, in its orientation.
fn config_at(cell: &Cell, d: DVec3) -> Joints {
    let r = &cell.robots[0];
    let tcp = r.model.fk_tcp(&ZERO, &r.tool);
    let mut sols = Vec::new();
    r.model.ik_tcp(&Pose::new(tcp.rotation, tcp.translation + d), &r.tool, &mut sols);
    let far = |q: &Joints| q.iter().map(|v| v * v).sum::<f64>();
    sols.into_iter().min_by(|a, b| far(a).total_cmp(&far(b))).expect("reachable")
}

/// A solution of the cell's one robot: home, `points` (a target id or a via point, with
/// its joints), home, with the times of the cell's metric.
fn solution(cell: &Cell, points: &[(Option<&str>, Joints)]) -> Solution {
    let robot = &cell.robots[0];
    let motion = MotionModel::new(cell.settings.metric, &robot.model);
    let home = (None, robot.home);
    let mut path: Vec<PathPoint> = Vec::new();
    let kind = |id: Option<&str>, i: usize, n: usize| match id {
        Some(id) => PointKind::Target(id.into()),
        None if i == 0 || i == n - 1 => PointKind::Home,
        None => PointKind::Via,
    };
    let all: Vec<(Option<&str>, Joints)> = std::iter::once(home).chain(points.iter().copied()).chain(std::iter::once(home)).collect();
    for (i, &(id, joints)) in all.iter().enumerate() {
        let time_from_prev = if i == 0 { 0.0 } else { motion.time(&all[i - 1].1, &joints) };
        path.push(PathPoint::new(kind(id, i, all.len()), joints, time_from_prev));
    }
    let motion_time: f64 = path.iter().map(|p| p.time_from_prev).sum();
    let targets: Vec<String> = points.iter().filter_map(|p| p.0.map(String::from)).collect();
    let process: f64 = targets.iter().map(|id| cell.targets[cell.target_index(id).unwrap()].process_time).sum();
    let busy = motion_time + process;
    Solution {
        cell: cell.name.clone(),
        alpha: 1.0,
        beta: 1.0,
        objective: 2.0 * busy,
        cycle_time: busy,
        total_motion: motion_time,
        collision_free: true,
        metric: Some(cell.settings.metric),
        robots: vec![RobotPath { name: robot.name.clone(), motion_time, busy_time: busy, targets, path }],
        interlocks: Vec::new(),
        solver: SolverInfo { name: "test".into(), seed: 0, seconds: 0.0, iterations: 0, roadmaps_from_cache: None, planned_segments: None },
    }
}

/// `takt check`'s verdict; only collision errors are expected.
fn checked(cell: &Cell, sol: &Solution) -> CheckReport {
    let rep = check(cell, sol);
    let other: Vec<&String> = rep.all_errors().filter(|e| !e.contains("collide")).collect();
    assert!(other.is_empty(), "errors other than collisions: {other:?}");
    rep
}

/// The solver's verdict on the segment `a → b` with the corridors of `exempt`, the same
/// at every resolution of [`RESOLUTIONS`] for the certified and the fixed-step check.
fn solver_verdict(cell: &Cell, a: &Joints, b: &Joints, exempt: [Option<usize>; 2]) -> bool {
    let verdicts: Vec<(f64, bool, bool)> = RESOLUTIONS
        .iter()
        .map(|&resolution| {
            let world = World::with_options(cell, CollideOptions { resolution, ..CollideOptions::default() }).unwrap();
            (resolution, world.segment_check(0, a, b, exempt).valid, world.segment_check_dense(0, a, b, exempt).valid)
        })
        .collect();
    let first = verdicts[0].1;
    assert!(verdicts.iter().all(|v| v.1 == first && v.2 == first), "the verdict depends on the resolution (m, certified, fixed-step): {verdicts:?}");
    first
}

/// The sideways sweep: the TCP slides 160 mm along y onto a target in the air, and the
/// tip passes through a pillar 40–60 mm from the target (the gun body passes 70 mm
/// in front of it). The start keeps the margin from the pillar without any corridor.
fn sideways_sweep() -> (Cell, Joints) {
    let mut cell = one_robot();
    cell.obstacles.push(boxed("pillar", DVec3::new(2.2395, 0.05, 1.97), [0.025, 0.02, 0.14]));
    let start = config_at(&cell, DVec3::new(0.0, 0.16, 0.0));
    cell.robots[0].home = start;
    let t = target(&cell, "W1", DVec3::ZERO);
    cell.targets.push(t);
    (cell, start)
}

#[test]
fn a_tip_sweeping_sideways_through_a_pillar_near_its_target_is_rejected() {
    let (cell, start) = sideways_sweep();
    let world = World::new(&cell).unwrap();
    assert!(world.config_valid(0, &start, None), "the start keeps the margin");
    assert!(world.target_clear(0, &ZERO, 0), "the target is clear");
    assert!(!solver_verdict(&cell, &start, &ZERO, [None, Some(0)]), "arriving sideways");
    assert!(!solver_verdict(&cell, &ZERO, &start, [Some(0), None]), "leaving sideways");
    let rep = checked(&cell, &solution(&cell, &[(Some("W1"), ZERO)]));
    assert!(!rep.is_valid());
    let e = rep.errors.iter().find(|e| e.contains("segment path[0] (home) → path[1] (target W1) collides")).expect("the arrival is reported");
    assert!(e.contains("tool tip hits obstacle 'pillar'"), "{e}");
}

#[test]
fn a_straight_approach_along_the_axis_into_a_box_face_is_accepted() {
    let mut cell = one_robot();
    cell.obstacles.push(part());
    let back = config_at(&cell, DVec3::new(-0.1, 0.0, 0.0));
    cell.robots[0].home = back;
    let t = target(&cell, "W1", DVec3::ZERO);
    cell.targets.push(t);
    let world = World::new(&cell).unwrap();
    assert!(world.config_valid(0, &back, None) && !world.config_valid(0, &ZERO, None), "the tip touches the part at the target only");
    assert!(solver_verdict(&cell, &back, &ZERO, [None, Some(0)]), "arriving");
    assert!(solver_verdict(&cell, &ZERO, &back, [Some(0), None]), "leaving");
    assert!(!solver_verdict(&cell, &back, &ZERO, [None, None]), "without the target's corridor the tip hits the part");
    let rep = checked(&cell, &solution(&cell, &[(Some("W1"), ZERO)]));
    assert!(rep.is_valid(), "{:?}", rep.errors);
}

/// The configurations at the targets `a` to either side (y = ∓a) of the zero
/// configuration's TCP, and the point of the segment between them where the TCP is
/// farthest from the nearer of the two: its parameter and that distance.
fn two_targets(cell: &Cell, a: f64) -> (Joints, Joints, f64, f64) {
    let (q1, q2) = (config_at(cell, DVec3::new(0.0, -a, 0.0)), config_at(cell, DVec3::new(0.0, a, 0.0)));
    let r = &cell.robots[0];
    let (p1, p2) = (r.tcp_in_world(&q1).translation, r.tcp_in_world(&q2).translation);
    let nearer = |t: f64| {
        let p = r.tcp_in_world(&std::array::from_fn(|j| q1[j] + (q2[j] - q1[j]) * t)).translation;
        (p - p1).length().min((p - p2).length())
    };
    let (t, d) = (0..=20_000).map(|i| f64::from(i) / 20_000.0).map(|t| (t, nearer(t))).fold((0.0, 0.0), |best, x| if x.1 > best.1 { x } else { best });
    (q1, q2, t, d)
}

/// Two targets 250–320 mm apart in the air (y = ∓a), placed so that along the segment between
/// them the TCP comes no farther than 150.1 mm from the nearer one: an on/off exemption
/// by distance to the nearer target (150 mm) would check the tip only over a stretch of
/// about 0.2 mm there, which a grid step (0.04–0.7 mm of TCP motion here) may or may not
/// hit. A post under that point, 11 mm below the tip.
#[test]
fn the_verdict_between_two_targets_does_not_depend_on_the_sampling_step() {
    let mut cell = one_robot();
    let (mut lo, mut hi) = (0.10, 0.16);
    for _ in 0..30 {
        let a = 0.5 * (lo + hi);
        if two_targets(&cell, a).3 > 0.1501 {
            hi = a
        } else {
            lo = a
        }
    }
    let a = 0.5 * (lo + hi);
    let (q1, q2, t, d) = two_targets(&cell, a);
    assert!((d - 0.1501).abs() < 1e-5 && (0.25..0.32).contains(&(2.0 * a)), "{a} {d}");
    cell.robots[0].home = config_at(&cell, DVec3::new(-0.1, -a, 0.0));
    let (t1, t2) = (target(&cell, "W1", DVec3::new(0.0, -a, 0.0)), target(&cell, "W2", DVec3::new(0.0, a, 0.0)));
    cell.targets.extend([t1, t2]);
    let low = cell.robots[0].tcp_in_world(&std::array::from_fn(|j| q1[j] + (q2[j] - q1[j]) * t)).translation;
    cell.obstacles.push(boxed("post", DVec3::new(2.2375, low.y, low.z - 0.021 - 0.05), [0.035, 0.02, 0.1]));
    let world = World::new(&cell).unwrap();
    assert!(world.target_clear(0, &q1, 0) && world.target_clear(0, &q2, 1));
    assert!(!solver_verdict(&cell, &q1, &q2, [Some(0), Some(1)]));
    let rep = checked(&cell, &solution(&cell, &[(Some("W1"), q1), (Some("W2"), q2)]));
    let e = rep.errors.iter().find(|e| e.contains("segment path[1] (target W1) → path[2] (target W2) collides")).expect("the segment between the targets is reported");
    assert!(e.contains("tool tip hits obstacle 'post'"), "{e}");
}

/// A weld 85 mm deep in a solid block (the tip buried along the axis), approached
/// straight along the axis from 200 mm back.
fn deep_weld(depth_mm: f64) -> Cell {
    let mut cell = one_robot();
    cell.obstacles.push(boxed("block", TCP + DVec3::new(0.15 - 0.085, 0.0, 0.0), [0.3, 0.4, 0.4]));
    cell.robots[0].home = config_at(&cell, DVec3::new(-0.2, 0.0, 0.0));
    let t = target(&cell, "W1", DVec3::ZERO);
    cell.targets.push(t);
    cell.settings.approach_depth = depth_mm / 1000.0;
    cell
}

#[test]
fn the_corridor_limits_are_the_cells_settings() {
    // Radius: a tip parallel to the axis 15 mm off it, touching the part, is inside a
    // 30 mm corridor (less the 10 mm tip radius: 20 mm) and not inside the 20 mm one.
    let mut cell = one_robot();
    cell.obstacles.push(part());
    let t = target(&cell, "W1", DVec3::new(0.0, 0.015, 0.0));
    cell.targets.push(t);
    for (radius, valid) in [(0.020, false), (0.030, true)] {
        cell.settings.approach_radius = radius;
        assert_eq!(World::new(&cell).unwrap().config_valid(0, &ZERO, Some(0)), valid, "radius {radius} m");
    }
    // … and the sideways sweep passes the pillar inside a 150 mm corridor (the tip
    // leaves it 140 mm off the axis, 70 mm from the pillar).
    let (mut cell, start) = sideways_sweep();
    for (radius, valid) in [(0.020, false), (0.150, true)] {
        cell.settings.approach_radius = radius;
        assert_eq!(solver_verdict(&cell, &start, &ZERO, [None, Some(0)]), valid, "radius {radius} m");
        assert_eq!(checked(&cell, &solution(&cell, &[(Some("W1"), ZERO)])).is_valid(), valid, "radius {radius} m");
    }
    // Depth: the buried tip is inside a 150 mm corridor (its axis up to 140 mm back);
    // with 100 mm its last 10 mm stick out within the margin of the block.
    for (depth_mm, valid) in [(150.0, true), (100.0, false)] {
        let cell = deep_weld(depth_mm);
        let home = cell.robots[0].home;
        assert_eq!(World::new(&cell).unwrap().target_clear(0, &ZERO, 0), valid, "depth {depth_mm} mm");
        if valid {
            assert!(solver_verdict(&cell, &home, &ZERO, [None, Some(0)]), "the approach into the block");
        }
        assert_eq!(checked(&cell, &solution(&cell, &[(Some("W1"), ZERO)])).is_valid(), valid, "depth {depth_mm} mm");
    }
    // A corridor thinner than the tip holds nothing: the straight approach of the face
    // weld is rejected (so the acceptance above is the corridor's doing).
    let mut cell = one_robot();
    cell.obstacles.push(part());
    let t = target(&cell, "W1", DVec3::ZERO);
    cell.targets.push(t);
    cell.settings.approach_radius = 0.005;
    assert!(!World::new(&cell).unwrap().target_clear(0, &ZERO, 0));
}

/// The largest distance of the TCP from the approach axis of its segment's end targets
/// while the tip intersects an obstacle, over every segment of the solutions named in
/// `TAKT_CORRIDOR_SOLUTIONS` (`cell.json=solution.json` pairs, comma separated), sampled
/// every millimetre (box and cylinder obstacles):
/// `TAKT_CORRIDOR_SOLUTIONS=assets/cells/p3.cell.json=/tmp/p3.sol.json cargo test
/// --release --test suite corridor:: -- --ignored --nocapture`.
#[test]
#[ignore]
fn tcp_off_the_approach_axis_while_the_tip_is_in_an_obstacle() {
    let Ok(list) = std::env::var("TAKT_CORRIDOR_SOLUTIONS") else { return };
    for pair in list.split(',') {
        let (cell_path, sol_path) = pair.split_once('=').expect("cell=solution");
        let cell = Cell::load(cell_path).unwrap();
        let sol = Solution::load(Path::new(sol_path)).unwrap();
        let e = excursion(&cell, &sol);
        println!("{sol_path}: {} samples with the tip in an obstacle; TCP off the axis at most {:.3} mm ({})", e.samples, e.worst * 1000.0, e.at);
    }
}

/// What [`excursion`] found.
struct Excursion {
    samples: usize,
    worst: f64,
    at: String,
}

/// See [`tcp_off_the_approach_axis_while_the_tip_is_in_an_obstacle`].
fn excursion(cell: &Cell, sol: &Solution) -> Excursion {
    use parry3d::math::Pose as PPose;
    use parry3d::shape::{Cuboid, Cylinder, SharedShape};
    let world = World::new(cell).unwrap();
    let solids: Vec<(PPose, SharedShape)> = cell
        .obstacles
        .iter()
        .map(|o| {
            let p = o.shape.pose();
            let pose = PPose::from_parts(p.translation.as_vec3(), glam::Quat::from_mat3(&p.rotation.as_mat3()));
            match &o.shape {
                ObstacleShape::Box { size, .. } => (pose, SharedShape::new(Cuboid::new((*size * 0.5).as_vec3()))),
                ObstacleShape::Cylinder { radius, length, .. } => {
                    (pose * PPose::from_parts(glam::Vec3::ZERO, glam::Quat::from_rotation_x(std::f32::consts::FRAC_PI_2)), SharedShape::new(Cylinder::new(*length as f32 * 0.5, *radius as f32)))
                }
                ObstacleShape::Mesh { .. } => panic!("meshes are not measured"),
            }
        })
        .collect();
    let mut out = Excursion { samples: 0, worst: 0.0, at: "nowhere".into() };
    for rp in &sol.robots {
        let r = cell.robot_index(&rp.name).unwrap();
        let robot = &cell.robots[r];
        let tip = world.tool_model(r).unwrap().tip.expect("a gun with a tip");
        let (len, radius) = ((tip.to - tip.from).length(), tip.radius);
        let targets: Vec<Option<&Target>> = rp.path.iter().map(|p| if let PointKind::Target(id) = &p.kind { cell.target_index(id).map(|t| &cell.targets[t]) } else { None }).collect();
        for (i, w) in rp.path.windows(2).enumerate() {
            let (a, b) = (&w[0].joints, &w[1].joints);
            let n = (world.displacement_bound(r, a, b) / 0.001).ceil().max(1.0) as usize;
            for k in 0..=n {
                let q: Joints = std::array::from_fn(|j| a[j] + (b[j] - a[j]) * k as f64 / n as f64);
                let flange = robot.base.mul(&robot.model.fk(&q));
                let (front, back) = (flange.transform_point(tip.to), flange.transform_point(tip.from));
                let pose = PPose::from_parts(((front + back) * 0.5).as_vec3(), glam::Quat::from_rotation_arc(glam::Vec3::Y, (front - back).normalize().as_vec3()));
                let cyl = Cylinder::new(len as f32 * 0.5, radius as f32);
                let inside = solids.iter().any(|(p, s)| parry3d::query::intersection_test(&pose, &cyl, p, s.as_ref()).unwrap().intersecting);
                if !inside {
                    continue;
                }
                out.samples += 1;
                let off = |t: &Target| {
                    let (u, d) = (t.pose.z_axis(), front - t.pose.translation);
                    (d - u * d.dot(u)).length()
                };
                let nearest = [targets[i], targets[i + 1]].into_iter().flatten().map(off).fold(f64::INFINITY, f64::min);
                if nearest > out.worst {
                    out.worst = nearest;
                    out.at = format!("robot {} segment {} → {}, {:.1} %", rp.name, i, i + 1, 100.0 * k as f64 / n as f64);
                }
            }
        }
    }
    out
}
