//! Collision checking: obstacles, margin, meshes, self-collision, the approach corridor,
//! segments and their resolution bound, robot pairs, errors; an ignored benchmark.

use crate::common;

use glam::DVec3;
use rand::{RngExt, SeedableRng};
use std::f64::consts::PI;
use std::path::{Path, PathBuf};
use std::sync::Arc;
use takt::cell::{Cell, CellRobot, Obstacle, ObstacleShape, Target};
use takt::collide::{CollideError, Contacted, World, RESOLUTION, TIP_RADIUS, TOOL_RADIUS, TOOL_STANDOFF};
use takt::geom::{joints_from_deg, Joints, Pose};
use takt::robot::{Shape, TriMesh};

const FANUC: &str = "fanuc-r2000ic-165f";

fn fixture(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/collide").join(name)
}

/// One robot of `model` at the world origin, a 450 mm tool along the flange z axis.
fn one_robot(model: &str, margin: f64) -> Cell {
    let mut cell = Cell::new("collide test");
    let mut r = CellRobot::from_model_name("R1", model, Path::new(".")).unwrap();
    r.tool = Pose::from_xyz_wpr([0.0, 0.0, 450.0], [0.0; 3]);
    cell.robots.push(r);
    cell.settings.safety_margin = margin;
    cell
}

fn boxed(name: &str, center: [f64; 3], size: [f64; 3]) -> Obstacle {
    Obstacle { name: name.into(), shape: ObstacleShape::Box { pose: Pose::from_translation(DVec3::from(center)), size: DVec3::from(size) } }
}

fn mesh_obstacle(name: &str, file: &str, center: [f64; 3], edge_m: f64) -> Obstacle {
    // The fixtures are 1000 mm cubes in millimetres.
    let scale = edge_m / 1000.0;
    let mesh = TriMesh::load(&fixture(file), [scale; 3]).unwrap();
    Obstacle { name: name.into(), shape: ObstacleShape::Mesh { file: file.into(), pose: Pose::from_translation(DVec3::from(center)), unit: scale, mesh: Arc::new(mesh) } }
}

const ZERO: Joints = [0.0; 6];

/// At the zero configuration the FANUC's forearm runs along x at z = 1.97 m (in FANUC's
/// meshes its casing up to x = 1.36 m belongs to link_3, the wrist unit after J4 to
/// link_4); its top at x = 0.9 m is taken as z = 2.115 m.
const FOREARM_TOP: f64 = 1.97 + 0.145;

#[test]
fn a_configuration_inside_an_obstacle_is_detected() {
    // An obstacle inside the link, and the link inside an obstacle: both solid.
    let mut cell = one_robot(FANUC, 0.05);
    cell.obstacles.push(boxed("inside_forearm", [0.9, 0.0, 1.97], [0.1, 0.1, 0.1]));
    let world = World::new(&cell).unwrap();
    assert!(!world.config_valid(0, &ZERO, None));
    let contacts = world.config_contacts(0, &ZERO, None);
    assert_eq!(contacts.len(), 1, "{contacts:?}");
    assert_eq!(contacts[0].link, "link_3");
    assert_eq!(contacts[0].with, Contacted::Obstacle { index: 0, name: "'inside_forearm'".into() });
    assert_eq!(contacts[0].to_string(), "link_3 hits obstacle 'inside_forearm'");
    // Turning J1 by 90° takes the arm away.
    assert!(world.config_valid(0, &joints_from_deg([90.0, 0.0, 0.0, 0.0, 0.0, 0.0]), None));

    let mut cell = one_robot(FANUC, 0.05);
    cell.obstacles.push(boxed("huge", [1.0, 0.0, 1.5], [6.0, 6.0, 6.0]));
    let world = World::new(&cell).unwrap();
    assert!(!world.config_valid(0, &ZERO, None));
    let links: Vec<String> = world.config_contacts(0, &ZERO, None).into_iter().map(|c| c.link).collect();
    // Every moving body; the base never moves and is not checked against obstacles.
    assert_eq!(links, ["link_1", "link_2", "link_3", "link_4", "link_5", "link_6", "tool", "tool tip"]);
}

#[test]
fn the_margin_counts_as_collision() {
    // A box 30 mm above the forearm.
    let block = boxed("above", [0.9, 0.0, FOREARM_TOP + 0.030 + 0.05], [0.6, 0.6, 0.1]);
    for (margin, valid) in [(0.050, false), (0.035, false), (0.025, true), (0.010, true), (0.0, true)] {
        let mut cell = one_robot(FANUC, margin);
        cell.obstacles.push(block.clone());
        let world = World::new(&cell).unwrap();
        assert_eq!(world.config_valid(0, &ZERO, None), valid, "margin {margin}");
        let contacts = world.config_contacts(0, &ZERO, None);
        assert_eq!(contacts.is_empty(), valid, "margin {margin}: {contacts:?}");
        if !valid {
            assert_eq!(contacts[0].link, "link_3");
        }
    }
}

#[test]
fn a_link_through_a_thin_plate_is_caught_between_valid_ends() {
    // A 5 mm plate in the plane y = 0 where the forearm and wrist pass when J1 turns.
    let plate = boxed("plate", [1.2, 0.0, 2.0], [0.8, 0.005, 0.6]);
    let a = joints_from_deg([-40.0, 0.0, 0.0, 0.0, 0.0, 0.0]);
    let b = joints_from_deg([20.0, 0.0, 0.0, 0.0, 0.0, 0.0]);
    for margin in [0.05, 0.0] {
        let mut cell = one_robot(FANUC, margin);
        cell.obstacles.push(plate.clone());
        let world = World::new(&cell).unwrap();
        assert!(world.config_valid(0, &a, None) && world.config_valid(0, &b, None), "ends must be valid");
        assert!(!world.config_valid(0, &ZERO, None));
        world.reset_checks();
        let report = world.segment_check(0, &a, &b, [None, None]);
        assert!(!report.valid, "margin {margin}: {report:?}");
        assert!(!world.segment_valid(0, &a, &b, [None, None]));
        let t = report.first_collision.unwrap();
        assert!(t > 0.0 && t < 1.0);
        assert!(report.checks >= 2 && report.checks < report.steps, "{report:?}");
        assert_eq!(world.checks(), report.checks as u64 + (report.checks as u64), "both calls counted");
        let dense = world.segment_check_dense(0, &a, &b, [None, None]);
        assert!(!dense.valid);
        // The same swing on the other side of the plate is clear: the fixed-step check
        // tests every step, certification a few configurations.
        let c = joints_from_deg([-90.0, 0.0, 0.0, 0.0, 0.0, 0.0]);
        let ok = world.segment_check_dense(0, &a, &c, [None, None]);
        assert!(ok.valid && ok.checks == ok.steps, "{ok:?}");
        let certified = world.segment_check(0, &a, &c, [None, None]);
        assert!(certified.valid && certified.steps == ok.steps && certified.checks < ok.steps / 4, "{certified:?}");
    }
}

#[test]
fn a_link_inside_a_closed_mesh_is_a_collision() {
    // A closed 5 m cube around the whole robot: no surface within a metre of it.
    let mut cell = one_robot(FANUC, 0.05);
    cell.obstacles.push(mesh_obstacle("enclosure", "cube.obj", [1.0, 0.0, 1.5], 5.0));
    let world = World::new(&cell).unwrap();
    assert!(!world.config_valid(0, &ZERO, None));
    let contacts = world.config_contacts(0, &ZERO, None);
    assert!(contacts.iter().any(|c| c.link == "link_4"), "{contacts:?}");

    // A 0.5 m cube around the wrist: link_5 and link_6 lie wholly inside it, clear of
    // its faces; the gun crosses a face.
    let mut cell = one_robot(FANUC, 0.05);
    cell.obstacles.push(mesh_obstacle("wrist box", "cube.obj", [1.65, 0.0, 1.97], 0.5));
    let world = World::new(&cell).unwrap();
    let links: Vec<String> = world.config_contacts(0, &ZERO, None).into_iter().map(|c| c.link).collect();
    // link_3's casing ends 39 mm before the cube (inside the margin), link_4 within it.
    assert_eq!(links, ["link_3", "link_4", "link_5", "link_6", "tool"]);
    let mut cell = one_robot(FANUC, 0.05);
    cell.obstacles.push(mesh_obstacle("open wrist box", "open_cube.obj", [1.65, 0.0, 1.97], 0.5));
    let world = World::new(&cell).unwrap();
    let links: Vec<String> = world.config_contacts(0, &ZERO, None).into_iter().map(|c| c.link).collect();
    // Only what comes within the margin of a face: link_3's casing (39 mm from the side
    // face), link_4 crossing it, the gun; not link_5 and link_6 inside.
    assert_eq!(links, ["link_3", "link_4", "tool"], "an open surface does not hold what is inside it");

    // The same cube without its top face is an open surface: only what comes within
    // the margin of its triangles collides (documented rule).
    let mut cell = one_robot(FANUC, 0.05);
    cell.obstacles.push(mesh_obstacle("open", "open_cube.obj", [1.0, 0.0, 1.5], 5.0));
    let world = World::new(&cell).unwrap();
    assert!(world.config_valid(0, &ZERO, None));
    // ... but a link through one of its faces does.
    let mut cell = one_robot(FANUC, 0.05);
    cell.obstacles.push(mesh_obstacle("open", "open_cube.obj", [0.9, 0.0, 1.97 - 0.5 + 0.1], 1.0));
    let world = World::new(&cell).unwrap();
    assert!(!world.config_valid(0, &ZERO, None));

    // A closed mesh outside the robot is clear, also within a metre.
    let mut cell = one_robot(FANUC, 0.05);
    cell.obstacles.push(mesh_obstacle("beside", "cube.obj", [1.0, 1.2, 1.5], 1.0));
    let world = World::new(&cell).unwrap();
    assert!(world.config_valid(0, &ZERO, None));
}

#[test]
fn self_collision_is_detected_and_the_homes_are_clear() {
    let cell = one_robot(FANUC, 0.05);
    let world = World::new(&cell).unwrap();
    // J3 folded down past its limit: the forearm comes down onto link_1.
    let folded = joints_from_deg([0.0, 0.0, -90.0, 0.0, 0.0, 0.0]);
    assert!(!world.config_valid(0, &folded, None));
    let contacts = world.config_contacts(0, &folded, None);
    assert!(contacts.iter().any(|c| c.link == "link_1" && c.with == Contacted::SelfBody { link: "link_4".into() }), "{contacts:?}");
    assert!(contacts.iter().any(|c| c.to_string() == "self: link_1/link_4"));
    assert!(!world.segment_valid(0, &ZERO, &folded, [None, None]));
    // Within the limits: leaning forward and folding, the wrist and the gun come down on
    // the base; the wrist bent right back puts the gun on the forearm.
    let bowed = world.config_contacts(0, &joints_from_deg([0.0, 60.0, -79.0, 0.0, 0.0, 0.0]), None);
    assert!(bowed.iter().any(|c| c.link == "base_link" && c.with == Contacted::SelfBody { link: "tool".into() }), "{bowed:?}");
    let bent = world.config_contacts(0, &joints_from_deg([0.0, 0.0, 0.0, 0.0, 145.0, 0.0]), None);
    assert!(bent.iter().any(|c| c.to_string() == "self: link_4/tool"), "{bent:?}");
    // Adjacent links are not checked (link_4 / link_5 always overlap at the wrist), and
    // nothing of the built-ins is skipped at the zero configuration.
    let pairs = world.self_pairs(0);
    assert!(!pairs.contains(&("link_4".into(), "link_5".into())));
    assert!(pairs.contains(&("link_2".into(), "link_4".into())));
    assert!(pairs.contains(&("link_4".into(), "tool".into())));

    for model in takt::robot::catalog::names() {
        let cell = one_robot(&model, 0.05);
        let world = World::new(&cell).unwrap();
        // The ABB's flange sits inside the boxes of its wrist fork at zero, so that pair is
        // never checked (as adjacent links are not); nothing else is skipped.
        let allowed: &[(&str, &str)] = if model == "abb-irb2400-10" { &[("link_4", "link_6")] } else { &[] };
        let skipped = world.skipped_self_pairs(0);
        assert!(skipped.iter().all(|(a, b)| allowed.contains(&(a.as_str(), b.as_str()))), "{model}: {skipped:?}");
        // The ABB's real wrist fork meets the 60 mm gun unless J5 is near 0° or 90°.
        let homes: &[[f64; 6]] = if model == "abb-irb2400-10" {
            &[[0.0; 6], [0.0, -20.0, 10.0, 0.0, 0.0, 0.0], [0.0, 0.0, 0.0, 0.0, 90.0, 0.0], [45.0, 10.0, 20.0, 30.0, 90.0, 90.0]]
        } else {
            &[[0.0; 6], [0.0, -30.0, 15.0, 0.0, -105.0, 0.0], [0.0, -20.0, 10.0, 0.0, -80.0, 0.0], [0.0, 0.0, 0.0, 0.0, 90.0, 0.0], [45.0, 10.0, 20.0, 30.0, 60.0, 90.0]]
        };
        for &home in homes {
            let q = joints_from_deg(home);
            assert!(world.config_valid(0, &q, None), "{model} at {home:?}: {:?}", world.config_contacts(0, &q, None));
        }
    }
    // The homes of the shipped cells.
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("assets/cells");
    for name in ["p1", "p2", "p3", "p4"] {
        let cell = Cell::load(dir.join(format!("{name}.cell.json"))).unwrap();
        let problems = World::new(&cell).unwrap().home_problems();
        assert!(problems.is_empty(), "{name}: {}", problems.iter().map(|p| p.to_string()).collect::<Vec<_>>().join("; "));
    }
}

#[test]
fn the_tip_may_touch_the_part_in_its_own_targets_corridor_only() {
    // Zero configuration: the TCP is at (2.257, 0, 1.97), the tool's z axis along +x.
    let margin = 0.05;
    let mut cell = one_robot(FANUC, margin);
    let tcp = cell.robots[0].model.fk_tcp(&ZERO, &cell.robots[0].tool);
    assert!((tcp.translation - DVec3::new(2.257, 0.0, 1.97)).length() < 1e-9);
    assert!((tcp.z_axis() - DVec3::X).length() < 1e-9);
    // The part: a sheet whose face is at the TCP (the stand-off clears its body).
    let part = |depth: f64| boxed("part", [2.257 + 0.15 - depth, 0.0, 1.97], [0.3, 1.0, 1.0]);
    cell.obstacles.push(part(0.0));
    let moved = |d: DVec3| Target::new("T", Pose::new(tcp.rotation, tcp.translation + d));
    // The corridor (20 mm) less the tip radius leaves 10 mm about the axis.
    let inside = cell.settings.approach_radius - TIP_RADIUS;
    cell.targets.push(Target { id: "here".into(), ..moved(DVec3::ZERO) });
    cell.targets.push(Target { id: "off the axis".into(), ..moved(DVec3::new(0.0, inside + 0.002, 0.0)) });
    cell.targets.push(Target { id: "near the axis".into(), ..moved(DVec3::new(0.0, 0.0, inside - 0.002)) });
    let world = World::new(&cell).unwrap();
    assert!(!world.config_valid(0, &ZERO, None), "the tip touches the part");
    let contacts: Vec<String> = world.config_contacts(0, &ZERO, None).into_iter().map(|c| c.link).collect();
    let expected: &[&str] = if TOOL_STANDOFF < margin { &["tool", "tool tip"] } else { &["tool tip"] };
    assert_eq!(contacts, expected, "the body stops {TOOL_STANDOFF} m short of the part");
    assert!(world.config_valid(0, &ZERO, Some(0)));
    assert!(world.target_clear(0, &ZERO, 0));
    assert!(!world.config_valid(0, &ZERO, Some(1)), "another target, whose corridor misses the tip, exempts nothing");
    assert!(world.config_valid(0, &ZERO, Some(2)), "a target whose corridor holds the tip");
    assert!(world.config_valid(0, &ZERO, Some(99)) == world.config_valid(0, &ZERO, None), "an unknown target exempts nothing");

    // J2 alone brings the TCP in 56° off the approach axis: the tip leaves the corridor
    // inside the part (the straight approach is in tests/corridor.rs).
    let back = joints_from_deg([0.0, -8.0, 0.0, 0.0, 0.0, 0.0]);
    assert!(world.config_valid(0, &back, None));
    assert!(!world.segment_valid(0, &back, &ZERO, [None, Some(0)]));
    assert!(!world.segment_valid(0, &ZERO, &back, [Some(0), None]), "leaving");

    // With the whole tip in the corridor the gun body keeps no margin but must not enter
    // the part: the TCP pressed into the sheet by less than the stand-off is fine, by
    // more it is not.
    for (depth, valid) in [(TOOL_STANDOFF - 0.01, true), (TOOL_STANDOFF + 0.01, false)] {
        let mut c = cell.clone();
        c.obstacles[0] = part(depth);
        assert_eq!(World::new(&c).unwrap().config_valid(0, &ZERO, Some(0)), valid, "tip {depth} m deep");
    }
    // The arm keeps the full margin at the target.
    let mut c = cell.clone();
    c.obstacles.push(boxed("above", [0.9, 0.0, FOREARM_TOP + 0.030 + 0.05], [0.6, 0.6, 0.1]));
    let w = World::new(&c).unwrap();
    assert!(!w.config_valid(0, &ZERO, Some(0)));
    assert_eq!(w.config_contacts(0, &ZERO, Some(0)).iter().map(|c| c.link.as_str()).collect::<Vec<_>>(), ["link_3"]);
}

/// Points on the collision geometry of every link of the model (box corners, cylinder
/// rims, sphere poles) and of the tool, in link frames: `(link, point)`.
fn sample_points(cell: &Cell, world: &World) -> Vec<(usize, DVec3)> {
    let model = &cell.robots[0].model;
    let mut pts = Vec::new();
    let rim = |origin: &Pose, r: f64, z: f64, out: &mut Vec<DVec3>| {
        for k in 0..16 {
            let a = k as f64 * PI / 8.0;
            out.push(origin.transform_point(DVec3::new(r * a.cos(), r * a.sin(), z)));
        }
    };
    for (l, link) in model.links.iter().enumerate() {
        for g in &link.collision {
            let mut local = Vec::new();
            match &g.shape {
                Shape::Box { half_extents: h } => {
                    for k in 0..8 {
                        let s = DVec3::new(if k & 1 == 0 { -1.0 } else { 1.0 }, if k & 2 == 0 { -1.0 } else { 1.0 }, if k & 4 == 0 { -1.0 } else { 1.0 });
                        local.push(g.origin.transform_point(s * *h));
                    }
                }
                Shape::Cylinder { radius, length } => {
                    rim(&g.origin, *radius, length / 2.0, &mut local);
                    rim(&g.origin, *radius, -length / 2.0, &mut local);
                }
                Shape::Capsule { radius, length } => {
                    rim(&g.origin, *radius, length / 2.0, &mut local);
                    rim(&g.origin, *radius, -length / 2.0, &mut local);
                    local.push(g.origin.transform_point(DVec3::new(0.0, 0.0, length / 2.0 + radius)));
                }
                Shape::Sphere { radius } => {
                    for d in [DVec3::X, DVec3::Y, DVec3::Z] {
                        local.push(g.origin.transform_point(d * *radius));
                        local.push(g.origin.transform_point(-d * *radius));
                    }
                }
                Shape::Mesh(m) => local.extend(m.vertices.iter().map(|v| g.origin.transform_point(DVec3::new(v[0] as f64, v[1] as f64, v[2] as f64)))),
            }
            pts.extend(local.into_iter().map(|p| (l, p)));
        }
    }
    let flange = model.links.len() - 1;
    let tool = world.tool_model(0).unwrap();
    for c in [tool.body, tool.tip].into_iter().flatten() {
        let axis = (c.to - c.from).normalize();
        let rot = glam::DQuat::from_rotation_arc(DVec3::Z, axis);
        for end in [c.from, c.to] {
            let frame = Pose::from_translation_quaternion(end.to_array(), rot.to_array());
            let mut local = Vec::new();
            rim(&frame, c.radius, 0.0, &mut local);
            pts.extend(local.into_iter().map(|p| (flange, p)));
        }
    }
    pts
}

#[test]
fn segments_count_their_checks_and_respect_the_resolution() {
    let cell = one_robot(FANUC, 0.05);
    let world = World::new(&cell).unwrap();
    let model = cell.robots[0].model.clone();
    let tool = world.tool_model(0).unwrap();
    let body = tool.body.unwrap();
    assert!((body.to - DVec3::new(0.0, 0.0, 0.45 - TOOL_STANDOFF)).length() < 1e-12 && body.radius == TOOL_RADIUS);
    let pts = sample_points(&cell, &world);
    assert!(pts.len() > 100);
    let (lo, hi) = (model.lower_limits(), model.upper_limits());
    let mut rng = rand::rngs::StdRng::seed_from_u64(11);
    let mut worst_ratio = 0.0f64;
    let mut total_checks = 0;
    world.reset_checks();
    for _ in 0..40 {
        let a: Joints = std::array::from_fn(|j| rng.random_range(lo[j].max(-PI)..hi[j].min(PI)) * 0.5);
        // Short and long segments.
        let scale = rng.random_range(0.02..1.0);
        let b: Joints = std::array::from_fn(|j| a[j] + scale * (rng.random_range(lo[j].max(-PI)..hi[j].min(PI)) * 0.5 - a[j]));
        let report = world.segment_check_dense(0, &a, &b, [None, None]);
        let n = world.segment_steps(0, &a, &b);
        assert_eq!(report.steps, n);
        assert_eq!(n, ((world.displacement_bound(0, &a, &b) / RESOLUTION).ceil() as usize).max(1));
        if world.config_valid(0, &b, None) {
            assert!(report.checks >= 1);
        }
        if report.valid {
            assert_eq!(report.checks, n, "a valid segment checks every step");
        } else {
            assert!(report.checks <= n);
        }
        total_checks += report.checks + 1;
        // The displacement between consecutive checked configurations, also at a finer
        // sub-sampling between them (the bound covers the whole motion).
        let at = |t: f64| -> Vec<Pose> { model.link_frames(&std::array::from_fn(|j| a[j] + (b[j] - a[j]) * t)) };
        let sub = 4;
        let mut prev = at(0.0);
        for i in 1..=n * sub {
            let cur = at(i as f64 / (n * sub) as f64);
            let moved = pts.iter().map(|(l, p)| (cur[*l].transform_point(*p) - prev[*l].transform_point(*p)).length()).fold(0.0, f64::max);
            // Each sub-step is 1/sub of a checked step.
            assert!(moved * sub as f64 <= RESOLUTION * (1.0 + 1e-9), "segment step moves a point by {} m", moved * sub as f64);
            worst_ratio = worst_ratio.max(moved * sub as f64 / RESOLUTION);
            prev = cur;
        }
    }
    assert_eq!(world.checks() as usize, total_checks);
    // The bound is not absurdly loose either.
    assert!(worst_ratio > 0.2, "largest step is only {worst_ratio} of the resolution");
    println!("largest point motion per step: {:.3} × resolution", worst_ratio);
}

/// A cell for comparing segment checks: R1 with a 450 mm gun among boxes, thin plates
/// (5 mm and 2 mm), a cylinder and a closed mesh cube; margin 50 mm.
fn cluttered_cell() -> Cell {
    let mut cell = one_robot(FANUC, 0.05);
    cell.obstacles.push(boxed("plate", [1.2, 0.0, 2.0], [0.8, 0.005, 0.6]));
    cell.obstacles.push(boxed("foil", [0.0, 1.6, 1.2], [1.4, 0.002, 1.0]));
    cell.obstacles.push(boxed("table", [1.4, -1.0, 0.4], [1.0, 0.8, 0.8]));
    cell.obstacles.push(boxed("beam", [0.0, -1.8, 2.6], [3.0, 0.2, 0.2]));
    cell.obstacles.push(Obstacle { name: "post".into(), shape: ObstacleShape::Cylinder { pose: Pose::from_translation(DVec3::new(-1.5, 0.5, 1.0)), radius: 0.15, length: 2.0 } });
    cell.obstacles.push(mesh_obstacle("crate", "cube.obj", [-1.2, -1.2, 0.4], 0.8));
    cell
}

/// Totals of segment comparisons.
#[derive(Debug, Default)]
struct Tally {
    valid: usize,
    invalid: usize,
    /// Configurations certification evaluated.
    checks: usize,
    /// Configurations the fixed-step check tested.
    dense: usize,
}

impl Tally {
    /// Prints the totals; at least `each` valid and invalid segments, and certification
    /// evaluating fewer than `1/saving` of the fixed-step check's configurations.
    fn expect(&self, label: &str, each: usize, saving: usize) {
        println!("{label}: {self:?}");
        assert!(self.valid >= each && self.invalid >= each, "{label}: {self:?}");
        assert!(self.checks * saving < self.dense, "{label}: {self:?}");
    }
}

/// Certification and the fixed-step check of robot 0's segment `a → b` (at most one
/// exempting target): the same answer, and a collision reported lies at a grid point
/// the configuration check rejects.
fn compare_one(world: &World, a: &Joints, b: &Joints, exempt: [Option<usize>; 2], tally: &mut Tally) {
    let dense = world.segment_check_dense(0, a, b, exempt);
    let cert = world.segment_check(0, a, b, exempt);
    assert_eq!(cert.valid, dense.valid, "{a:?} → {b:?} exempting {exempt:?}: certified {cert:?}, fixed-step {dense:?}");
    assert_eq!(cert.steps, dense.steps);
    if let Some(t) = cert.first_collision {
        let i = (t * cert.steps as f64).round() as usize;
        let q: Joints = std::array::from_fn(|j| if i == cert.steps { b[j] } else { a[j] + (b[j] - a[j]) * (i as f64 / cert.steps as f64) });
        assert!(!world.config_valid(0, &q, exempt[0].or(exempt[1])), "reported collision at a valid grid point");
    }
    if cert.valid {
        tally.valid += 1;
    } else {
        tally.invalid += 1;
    }
    tally.checks += cert.checks;
    tally.dense += dense.checks;
}

/// [`compare_one`] on `n` random segments of robot 0 between valid configurations (one
/// in three long, the others short hops, often along an obstacle).
fn compare_segments(world: &World, cell: &Cell, seed: u64, n: usize) -> Tally {
    let model = cell.robots[0].model.clone();
    let (lo, hi) = (model.lower_limits(), model.upper_limits());
    let mut rng = rand::rngs::StdRng::seed_from_u64(seed);
    let random_valid = |rng: &mut rand::rngs::StdRng| loop {
        let q: Joints = std::array::from_fn(|j| rng.random_range(lo[j]..hi[j]));
        if world.config_valid(0, &q, None) {
            return q;
        }
    };
    let mut tally = Tally::default();
    for k in 0..n {
        let a = random_valid(&mut rng);
        let b = match k % 3 {
            0 => random_valid(&mut rng),
            _ => {
                let s = rng.random_range(0.02..0.3);
                let c = random_valid(&mut rng);
                let b: Joints = std::array::from_fn(|j| a[j] + s * (c[j] - a[j]));
                if !world.config_valid(0, &b, None) {
                    continue;
                }
                b
            }
        };
        compare_one(world, &a, &b, [None, None], &mut tally);
    }
    tally
}

/// Segment certification gives exactly the fixed-step check's answer in a cell with
/// thin plates, a cylinder and a closed mesh, with the built-in GJK and with parry.
#[test]
fn certified_segments_agree_with_the_fixed_step_check() {
    let cell = cluttered_cell();
    for parry in [false, true] {
        let options = takt::collide::CollideOptions { parry_narrow_phase: parry, ..Default::default() };
        let world = World::with_options(&cell, options).unwrap();
        let n = if parry { 90 } else { 600 };
        compare_segments(&world, &cell, if parry { 5 } else { 4 }, n).expect(&format!("parry {parry}"), n / 10, 3);
    }
}

/// The same for the ROS-Industrial mesh model of the FANUC (convex hulls: parry's
/// distances) in the cluttered cell.
#[test]
fn certified_segments_agree_for_a_robot_of_mesh_hulls() {
    let Some(shared) = common::shared() else { return };
    let mut cell = cluttered_cell();
    cell.robots[0].model = CellRobot::from_model_name("M", "r2000ic165f.urdf", &shared.join("robots/fanuc_r2000ic_165f")).unwrap().model;
    let world = World::new(&cell).unwrap();
    compare_segments(&world, &cell, 6, 90).expect("mesh model", 9, 2);
}

/// With the corridor of a target named for one end (a weld on a part), certification
/// and the fixed-step check agree on segments arriving at and leaving the target from
/// anywhere and from near its approach axis (back along it, a little off it and
/// turned), and on the same segments without the corridor.
#[test]
fn certified_segments_agree_with_the_fixed_step_check_at_exempting_targets() {
    let mut cell = one_robot(FANUC, 0.05);
    let (model, tool) = (cell.robots[0].model.clone(), cell.robots[0].tool);
    let tcp = model.fk_tcp(&ZERO, &tool);
    // A sheet whose face is at the zero configuration's TCP, and the weld there.
    cell.obstacles.push(boxed("part", [2.257 + 0.15, 0.0, 1.97], [0.3, 1.0, 1.0]));
    cell.obstacles.push(boxed("plate", [1.2, 0.9, 2.0], [0.8, 0.005, 0.6]));
    cell.targets.push(Target::new("T", tcp));
    let world = World::new(&cell).unwrap();
    assert!(world.target_clear(0, &ZERO, 0) && !world.config_valid(0, &ZERO, None));
    let (lo, hi) = (model.lower_limits(), model.upper_limits());
    let mut rng = rand::rngs::StdRng::seed_from_u64(8);
    // The IK solution nearest zero with the TCP `back` behind the weld along the axis,
    // moved across it by up to 25 mm and turned by up to 6° about y and z.
    let near_axis = |rng: &mut rand::rngs::StdRng| {
        let (back, y, z) = (rng.random_range(0.02..0.3), rng.random_range(-0.025..0.025), rng.random_range(-0.025..0.025));
        let turn = glam::DMat3::from_rotation_y(rng.random_range(-0.1..0.1)) * glam::DMat3::from_rotation_z(rng.random_range(-0.1..0.1));
        let pose = Pose::new(turn * tcp.rotation, tcp.translation + DVec3::new(-back, y, z));
        let mut sols = Vec::new();
        model.ik_tcp(&pose, &tool, &mut sols);
        let far = |q: &Joints| q.iter().map(|v| v * v).sum::<f64>();
        sols.into_iter().min_by(|a, b| far(a).total_cmp(&far(b)))
    };
    let mut tally = Tally::default();
    for k in 0..300 {
        let far: Joints = std::array::from_fn(|j| {
            let x = if k % 2 == 0 { rng.random_range(lo[j]..hi[j]) } else { rng.random_range(-0.4..0.4) };
            x.clamp(lo[j], hi[j])
        });
        if world.config_valid(0, &far, None) {
            for (a, b, exempt) in [(far, ZERO, [None, Some(0)]), (ZERO, far, [Some(0), None]), (far, ZERO, [None, None])] {
                compare_one(&world, &a, &b, exempt, &mut tally);
            }
        }
        if let Some(near) = near_axis(&mut rng).filter(|q| world.config_valid(0, q, None)) {
            for (a, b, exempt) in [(near, ZERO, [None, Some(0)]), (ZERO, near, [Some(0), None]), (far, near, [None, None])] {
                compare_one(&world, &a, &b, exempt, &mut tally);
            }
        }
    }
    tally.expect("exempting", 30, 2);
}

#[test]
fn two_robots_keep_the_margin() {
    let mut cell = one_robot(FANUC, 0.05);
    let mut r2 = cell.robots[0].clone();
    r2.name = "R2".into();
    // Facing R1 with 4.5 m between the bases: the TCPs (2.257 m out) overlap.
    r2.base = Pose::from_xyz_wpr([4500.0, 0.0, 0.0], [0.0, 0.0, 180.0]);
    cell.robots.push(r2);
    let world = World::new(&cell).unwrap();
    assert!(world.config_valid(0, &ZERO, None) && world.config_valid(1, &ZERO, None));
    assert!(!world.robot_robot_valid(0, &ZERO, 1, &ZERO));
    let contacts = world.robot_robot_contacts(0, &ZERO, 1, &ZERO);
    assert!(contacts.iter().any(|c| c.link == "tool tip" && c.with == Contacted::Robot { robot: "R2".into(), link: "tool tip".into() }), "{contacts:?}");
    let turned = joints_from_deg([60.0, 0.0, 0.0, 0.0, 0.0, 0.0]);
    assert!(world.robot_robot_valid(0, &turned, 1, &ZERO));
    assert!(world.robot_robot_valid(1, &ZERO, 0, &turned));
    assert!(!world.robot_robot_valid(0, &ZERO, 0, &ZERO), "a robot with itself is not a pair");
    let problems = world.home_problems();
    assert_eq!(problems.len(), 2);
    assert!(problems[0].to_string().starts_with("robot R1: the home configuration collides: "), "{}", problems[0]);
}

#[test]
fn a_home_in_collision_names_robot_and_obstacle() {
    let mut cell = one_robot(FANUC, 0.05);
    // Inside the upper arm (beside the forearm plane, 200 mm to the side: FANUC's upper
    // arm is at y = +26 … +411 mm) and the forearm.
    cell.obstacles.push(boxed("", [0.312, 0.2, 1.2], [0.1, 0.1, 0.1]));
    cell.obstacles.push(boxed("column", [0.9, 0.0, 1.97], [0.1, 0.1, 0.1]));
    let world = World::new(&cell).unwrap();
    let err = world.check_homes().unwrap_err();
    let msg = err.to_string();
    assert!(msg.contains("robot R1") && msg.contains("link_2 hits obstacle #1 (box)") && msg.contains("link_3 hits obstacle 'column'"), "{msg}");
    assert!(matches!(err, CollideError::HomeInCollision(ref p) if p.len() == 1 && p[0].contacts.len() == 2));
    assert_eq!(takt::collide::home_problems(&cell).unwrap().len(), 1);
}

#[test]
fn bad_geometry_is_an_error_naming_it() {
    let mut cell = one_robot(FANUC, 0.05);
    let empty = TriMesh::default();
    cell.obstacles.push(Obstacle { name: "ghost".into(), shape: ObstacleShape::Mesh { file: "ghost.stl".into(), pose: Pose::IDENTITY, unit: 0.001, mesh: Arc::new(empty) } });
    let err = World::new(&cell).err().expect("an empty mesh is an error");
    assert!(matches!(err, CollideError::EmptyMesh { .. }));
    assert_eq!(err.to_string(), "obstacle 'ghost': the mesh 'ghost.stl' holds no usable triangles");

    // A mesh of one zero-area triangle is empty too.
    let flat = TriMesh { vertices: vec![[0.0; 3], [1.0, 0.0, 0.0], [2.0, 0.0, 0.0]], triangles: vec![[0, 1, 2]] };
    cell.obstacles[0] = Obstacle { name: "".into(), shape: ObstacleShape::Mesh { file: "flat.stl".into(), pose: Pose::IDENTITY, unit: 0.001, mesh: Arc::new(flat.clone()) } };
    assert!(matches!(World::new(&cell), Err(CollideError::EmptyMesh { ref obstacle, .. }) if obstacle == "#1 (mesh)"));

    // A robot link whose mesh has no hull.
    let mut cell = one_robot(FANUC, 0.05);
    let mut model = (*cell.robots[0].model).clone();
    model.links[3].collision[0].shape = Shape::Mesh(Arc::new(flat));
    cell.robots[0].model = Arc::new(model);
    let err = World::new(&cell).err().expect("a flat link mesh has no hull");
    let msg = err.to_string();
    assert!(matches!(err, CollideError::LinkHull { .. }) && msg.contains("robot R1") && msg.contains("link 'link_3'"), "{msg}");

    // Non-finite joints are invalid, never a panic.
    let cell = one_robot(FANUC, 0.05);
    let world = World::new(&cell).unwrap();
    let nan = [f64::NAN, 0.0, 0.0, 0.0, 0.0, 0.0];
    assert!(!world.config_valid(0, &nan, None));
    assert!(!world.segment_valid(0, &ZERO, &nan, [None, None]));
    assert!(!world.config_valid(7, &ZERO, None), "unknown robot");
    assert_eq!(world.config_contacts(0, &nan, None)[0].with, Contacted::NonFiniteJoints);
}

#[test]
fn queries_agree_across_threads() {
    use rayon::prelude::*;
    let cell = Cell::load(PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("assets/cells/p4.cell.json")).unwrap();
    let world = World::new(&cell).unwrap();
    let model = cell.robots[0].model.clone();
    let (lo, hi) = (model.lower_limits(), model.upper_limits());
    let mut rng = rand::rngs::StdRng::seed_from_u64(3);
    let qs: Vec<Joints> = (0..4000).map(|_| std::array::from_fn(|j| rng.random_range(lo[j]..hi[j]))).collect();
    let seq: Vec<bool> = qs.iter().map(|q| world.config_valid(0, q, None)).collect();
    world.reset_checks();
    let par: Vec<bool> = qs.par_iter().map(|q| world.config_valid(0, q, None)).collect();
    assert_eq!(seq, par);
    assert_eq!(world.checks(), qs.len() as u64);
    let valid = seq.iter().filter(|v| **v).count();
    assert!(valid > 0 && valid < qs.len(), "{valid} of {} valid", qs.len());
    // The contact list and the validity agree.
    for q in qs.iter().take(500) {
        assert_eq!(world.config_valid(0, q, None), world.config_contacts(0, q, None).is_empty());
    }
}

#[test]
fn a_robot_with_mesh_links_gets_a_box_fit() {
    let Some(shared) = common::shared() else { return };
    let dir = shared.join("robots/fanuc_r2000ic_165f");
    let mut cell = Cell::new("meshes");
    let mut r = CellRobot::from_model_name("M1", "r2000ic165f.urdf", &dir).unwrap();
    r.tool = Pose::from_xyz_wpr([0.0, 0.0, 450.0], [0.0; 3]);
    // Mesh collision geometry is fitted on load: boxes (or cylinders about a joint) only.
    assert!(r.model.links.iter().flat_map(|l| &l.collision).all(|g| matches!(g.shape, Shape::Box { .. } | Shape::Cylinder { .. })));
    assert_eq!(r.model.collision_fit.len(), 7);
    assert!(r.model.collision_fit.iter().all(|f| f.worst_outside < 1e-4));
    cell.robots.push(r);
    cell.obstacles.push(boxed("inside_forearm", [0.9, 0.0, 1.97], [0.1, 0.1, 0.1]));
    let world = World::new(&cell).unwrap();
    println!("mesh FANUC: self pairs {:?}, skipped at zero {:?}", world.self_pairs(0).len(), world.skipped_self_pairs(0));
    assert!(!world.config_valid(0, &ZERO, None), "the forearm hull holds the block");
    assert!(world.config_valid(0, &joints_from_deg([90.0, 0.0, 0.0, 0.0, 0.0, 0.0]), None));
    // The fitted boxes fold J3 down to -60° without touching (the exact hulls reached
    // FANUC's -79° limit: boxes are fatter); at -95° the forearm meets the upper arm, at
    // J5 = 135° the flange the forearm.
    for (q, clear) in [([0.0, 0.0, -60.0, 0.0, 0.0, 0.0], true), ([0.0, 0.0, -95.0, 0.0, 0.0, 0.0], false), ([0.0, 0.0, 0.0, 0.0, 135.0, 0.0], false)] {
        let mut c = Cell::new("meshes, no obstacle");
        c.robots.push(cell.robots[0].clone());
        let w = World::new(&c).unwrap();
        let contacts = w.config_contacts(0, &joints_from_deg(q), None);
        assert_eq!(contacts.is_empty(), clear, "{q:?}: {contacts:?}");
        assert!(contacts.iter().all(|c| matches!(c.with, Contacted::SelfBody { .. })));
    }
}

/// Planning treats every other robot at its home as an obstacle (with 10 mm to spare),
/// `takt check`'s plain world does not: a forearm reaching into the neighbour's home
/// pose is a collision only in the planning world, named after the neighbour's link.
#[test]
fn planning_avoids_the_neighbours_at_home() {
    let mut cell = one_robot(FANUC, 0.05);
    let mut r2 = cell.robots[0].clone();
    r2.name = "R2".into();
    // Facing R1 from 4.8 m away along x; both at the zero configuration (arm up, forearm
    // and 450 mm gun forward): the TCPs at x = 2.257 m and 4.8 − 2.257 m, 0.29 m apart.
    r2.base = Pose::from_xyz_wpr([4800.0, 0.0, 0.0], [0.0, 0.0, 180.0]);
    cell.robots.push(r2);
    let plain = World::new(&cell).unwrap();
    let planning = World::for_planning(&cell).unwrap();
    assert!(plain.config_valid(0, &ZERO, None) && planning.config_valid(0, &ZERO, None), "homes apart");
    // R1's upper arm 20° forward, the forearm kept level: the gun 0.37 m further, into
    // R2's at home.
    let lean = joints_from_deg([0.0, 20.0, 20.0, 0.0, 0.0, 0.0]);
    assert!(plain.config_valid(0, &lean, None), "no obstacle in the cell itself");
    assert!(!planning.config_valid(0, &lean, None));
    let contacts = planning.config_contacts(0, &lean, None);
    assert!(contacts.iter().any(|c| c.to_string().contains("'R2 at home: ")), "{contacts:?}");
    assert!(!planning.segment_valid(0, &ZERO, &lean, [None, None]));
    // Its own pieces are never its obstacles: alone, the planning world is the plain one.
    let alone = World::for_planning(&one_robot(FANUC, 0.05)).unwrap();
    assert!(alone.config_valid(0, &lean, None));
}
