//! Solutions keep the safety margin against the **real** meshes, not only against the
//! boxes that the solver and `takt check` use: every moving arm link's visual mesh
//! (FANUC's CAD) is placed by forward kinematics at samples along every segment and its
//! distance to every obstacle taken with parry's triangle-mesh queries. Code of its own
//! apart from FK and parry: no takt collision code.
//!
//! CI runs it on the README's p4 solution. Other solutions:
//! `TAKT_REAL_MESH_SOLUTIONS=p3=/tmp/p3.json,p4=/tmp/p4.json cargo test --release --test
//! real_mesh_clearance -- --ignored --nocapture` (demo cell name = solution file).

use glam::{Quat, Vec3};
use parry3d::math::Pose as PPose;
use parry3d::shape::{Cuboid, Cylinder, SharedShape, TriMesh as PMesh};
use takt::cell::{Cell, ObstacleShape};
use takt::robot::Shape;
use takt::solution::Solution;

/// No point of the robot moves more than this between samples (bound Σ r·|Δq_j| with
/// r = 3 m, more than any FANUC point's distance from a joint axis).
const STEP: f64 = 0.02;

fn ppose(p: &takt::geom::Pose) -> PPose {
    PPose::from_parts(p.translation.as_vec3(), Quat::from_mat3(&p.rotation.as_mat3()).normalize())
}

fn obstacles(cell: &Cell) -> Vec<(String, SharedShape, PPose)> {
    cell.obstacles
        .iter()
        .map(|o| match &o.shape {
            ObstacleShape::Box { pose, size } => (o.name.clone(), SharedShape::new(Cuboid::new((*size * 0.5).as_vec3())), ppose(pose)),
            ObstacleShape::Cylinder { pose, radius, length } => {
                let turn = PPose::from_parts(Vec3::ZERO, Quat::from_rotation_x(std::f32::consts::FRAC_PI_2));
                (o.name.clone(), SharedShape::new(Cylinder::new((*length * 0.5) as f32, *radius as f32)), ppose(pose) * turn)
            }
            ObstacleShape::Mesh { .. } => panic!("obstacle '{}': meshes are not needed for the demo cells", o.name),
        })
        .collect()
}

/// The smallest distance (m) of any moving link's real mesh to any obstacle over the
/// samples of every segment, with where it happens.
fn worst_clearance(cell: &Cell, sol: &Solution) -> (f64, String) {
    let obs = obstacles(cell);
    let mut worst = (f64::INFINITY, String::new());
    for rp in &sol.robots {
        let robot = cell.robots.iter().find(|r| r.name == rp.name).expect("robot of the cell");
        // Links 1.. with their visual meshes (the base does not move).
        let meshes: Vec<(usize, takt::geom::Pose, SharedShape)> = robot
            .model
            .links
            .iter()
            .enumerate()
            .skip(1)
            .flat_map(|(k, l)| l.visual.iter().map(move |g| (k, g)))
            .filter_map(|(k, g)| match &g.shape {
                Shape::Mesh(m) => {
                    let v: Vec<Vec3> = m.vertices.iter().map(|p| Vec3::from(*p)).collect();
                    Some((k, g.origin, SharedShape::new(PMesh::new(v, m.triangles.clone()).expect("a mesh parry can build"))))
                }
                _ => None,
            })
            .collect();
        assert!(!meshes.is_empty(), "{}: the model has real meshes", robot.model.name);
        for (i, w) in rp.path.windows(2).enumerate() {
            let (a, b) = (w[0].joints, w[1].joints);
            let span: f64 = (0..6).map(|j| (b[j] - a[j]).abs()).fold(0.0, f64::max) * 3.0;
            let n = (span / STEP).ceil().max(1.0) as usize;
            for s in 0..=n {
                let t = s as f64 / n as f64;
                let q: [f64; 6] = std::array::from_fn(|j| a[j] + (b[j] - a[j]) * t);
                let frames = robot.model.link_frames(&q);
                for (k, origin, shape) in &meshes {
                    let pose = ppose(&robot.base.mul(&frames[*k]).mul(origin));
                    let aabb = shape.compute_aabb(&pose);
                    for (name, o, opose) in &obs {
                        let oa = o.compute_aabb(opose);
                        // Far apart: the boxes' gap bounds the distance from below.
                        let gap = (oa.mins - aabb.maxs).max(aabb.mins - oa.maxs).max(Vec3::ZERO).length() as f64;
                        if gap >= worst.0.min(cell.settings.safety_margin + 0.05) {
                            continue;
                        }
                        let d = parry3d::query::distance(&pose, shape.as_ref(), opose, o.as_ref()).expect("supported pair").distance as f64;
                        if d < worst.0 {
                            worst = (d, format!("robot {} segment {i}, t = {t:.3}, {} vs '{name}'", rp.name, robot.model.links[*k].name));
                        }
                    }
                }
            }
        }
    }
    worst
}

fn assert_keeps_margin(cell: &Cell, sol: &Solution, what: &str) {
    let (d, at) = worst_clearance(cell, sol);
    let margin = cell.settings.safety_margin;
    eprintln!("{what}: closest real mesh {:.1} mm from an obstacle ({at}); margin {:.0} mm", d * 1e3, margin * 1e3);
    assert!(d >= margin - 1e-4, "{what}: the real arm comes {:.1} mm from an obstacle ({at}), inside the {:.0} mm margin", d * 1e3, margin * 1e3);
}

#[test]
fn the_readme_p4_solution_keeps_the_margin_with_the_real_meshes() {
    let cell = takt::cell::demo::load("p4").unwrap();
    let sol = Solution::load(std::path::Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/assets/readme/p4.solution.json"))).unwrap();
    assert_keeps_margin(&cell, &sol, "README p4");
}

#[test]
#[ignore]
fn solutions_keep_the_margin_with_the_real_meshes() {
    let list = std::env::var("TAKT_REAL_MESH_SOLUTIONS").expect("TAKT_REAL_MESH_SOLUTIONS=p3=FILE,...");
    for item in list.split(',') {
        let (name, file) = item.split_once('=').expect("NAME=FILE");
        let cell = takt::cell::demo::load(name).unwrap();
        let sol = Solution::load(std::path::Path::new(file)).unwrap();
        assert_keeps_margin(&cell, &sol, item);
    }
}
