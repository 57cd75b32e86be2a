//! The built-in robots' collision models against the real meshes: every vertex of the
//! vendor's meshes (the visual CAD mesh the pieces were fitted to, and the upstream
//! collision hulls) lies inside the model, link by link. The containment test here is
//! its own: each box's face distances in its frame.

use crate::common;

use std::path::{Path, PathBuf};
use takt::robot::{catalog, RobotModel, Shape, TriMesh};

/// Containment tolerance of the issue: 1 mm.
const TOLERANCE: f64 = 1e-3;

/// A piece: the link-frame pose of its centre and its half extents (a box), or its
/// radius and half length along its z axis (a cylinder).
struct Piece {
    pose: takt::geom::Pose,
    half: glam::DVec3,
    round: bool,
}

/// How far `p` lies outside the nearest piece (≤ 0 inside): the face distances in the
/// piece's own frame.
fn outside(pieces: &[Piece], p: [f64; 3]) -> f64 {
    pieces
        .iter()
        .map(|b| {
            let l = b.pose.inverse().transform_point(glam::DVec3::from(p));
            if b.round {
                (l.truncate().length() - b.half.x).max(l.z.abs() - b.half.z)
            } else {
                (l.abs() - b.half).max_element()
            }
        })
        .fold(f64::INFINITY, f64::min)
}

fn model_pieces(model: &RobotModel, link: &str) -> Vec<Piece> {
    let l = model.links.iter().find(|l| l.name == link).unwrap_or_else(|| panic!("{}: no link {link}", model.name));
    l.collision
        .iter()
        .map(|g| match &g.shape {
            Shape::Box { half_extents } => Piece { pose: g.origin, half: *half_extents, round: false },
            Shape::Cylinder { radius, length } => Piece { pose: g.origin, half: glam::DVec3::new(*radius, *radius, length * 0.5), round: true },
            other => panic!("{}/{link}: the fitted model is made of boxes and cylinders, found {other:?}", model.name),
        })
        .collect()
}

/// Asserts every vertex of `mesh_file`, moved by `shift` (its frame → the link frame),
/// is inside the model's pieces of `link`; returns the worst distance outside (m) and
/// the vertex count.
fn check_link(model: &RobotModel, link: &str, mesh_file: &Path, shift: [f64; 3]) -> (f64, usize) {
    let mesh = TriMesh::load(mesh_file, [1.0; 3]).unwrap_or_else(|e| panic!("{e}"));
    let pieces = model_pieces(model, link);
    let worst = mesh.vertices.iter().map(|v| outside(&pieces, [0, 1, 2].map(|i| v[i] as f64 + shift[i]))).fold(f64::NEG_INFINITY, f64::max);
    assert!(worst <= TOLERANCE, "{}/{link}: a vertex of {} is {:.1} mm outside the collision model", model.name, mesh_file.display(), worst * 1e3);
    (worst, mesh.vertices.len())
}

fn assets() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("assets/robots")
}

/// Built-in link → FANUC's mesh name and the shift from FANUC's link frame to takt's
/// (FANUC's J6_link frame is at the wrist centre, 215 mm behind the flange).
fn fanuc_links() -> Vec<(&'static str, &'static str, [f64; 3])> {
    let z = [0.0; 3];
    vec![("base_link", "base", z), ("link_1", "j1", z), ("link_2", "j2", z), ("link_3", "j3", z), ("link_4", "j4", z), ("link_5", "j5", z), ("link_6", "j6", [-0.215, 0.0, 0.0])]
}

#[test]
fn every_vertex_of_the_fanuc_meshes_is_inside_its_collision_model() {
    let model = catalog::builtin("fanuc-r2000ic-165f").unwrap().unwrap();
    for (link, official, shift) in fanuc_links() {
        let (worst, n) = check_link(&model, link, &assets().join(format!("fanuc-r2000ic-165f/visual/{official}.dae")), shift);
        eprintln!("fanuc {link}: {n} visual vertices, worst {:.3} mm", worst * 1e3);
        let Some(shared) = common::shared() else { continue };
        // FANUC's own collision mesh (one convex hull per link). ROS-Industrial's older
        // r2000ic165f meshes are another, coarser model of the arm (up to 0.19 m away
        // from FANUC's CAD) and are not what the model follows.
        check_link(&model, link, &shared.join(format!("robots/fanuc_r2000ic_165f/fanuc_official/meshes/r2000ic_165f/collision/{official}.stl")), shift);
    }
}

#[test]
fn every_vertex_of_the_abb_meshes_is_inside_its_collision_model() {
    let model = catalog::builtin("abb-irb2400-10").unwrap().unwrap();
    for link in ["base_link", "link_1", "link_2", "link_3", "link_4", "link_5", "link_6"] {
        let (worst, n) = check_link(&model, link, &assets().join(format!("abb-irb2400-10/visual/{link}.dae")), [0.0; 3]);
        eprintln!("abb {link}: {n} visual vertices, worst {:.3} mm", worst * 1e3);
        let Some(shared) = common::shared() else { continue };
        let file = if link == "link_2" { "link_2_whole".to_string() } else { link.to_string() };
        check_link(&model, link, &shared.join(format!("robots/abb_irb2400/meshes/irb2400/collision/{file}.stl")), [0.0; 3]);
    }
}

#[test]
fn the_fitted_model_is_tighter_than_one_hull_per_link() {
    // fit.json records the volumes of the committed fit; the boxes loaded must be the
    // ones it lists, and together smaller than the upstream single hulls.
    for name in ["fanuc-r2000ic-165f", "abb-irb2400-10"] {
        let text = std::fs::read_to_string(assets().join(format!("{name}/fit.json"))).unwrap();
        let fit: serde_json::Value = serde_json::from_str(&text).unwrap();
        let model = catalog::builtin(name).unwrap().unwrap();
        let (mut hull, mut fitted) = (0.0, 0.0);
        let links = fit["links"].as_array().unwrap();
        assert_eq!(links.len(), 7, "{name}: seven links fitted");
        for (l, link) in links.iter().zip(&model.links) {
            let boxes = l["boxes"].as_array().unwrap().len();
            assert_eq!(boxes, link.collision.len(), "{name}/{}: the model has the boxes fit.json lists", link.name);
            let r = &l["report"];
            let (h, m) = (r["hull_volume"].as_f64().unwrap(), r["model_volume"].as_f64().unwrap());
            assert!(r["worst_outside"].as_f64().unwrap() < 1e-4);
            hull += h;
            fitted += m;
        }
        eprintln!("{name}: pieces {:.1} dm³ vs one hull per link {:.1} dm³", fitted * 1e3, hull * 1e3);
        assert!(fitted < hull, "{name}: the boxes together are smaller than one hull per link");
    }
}

#[test]
fn the_kuka_model_says_it_is_approximate() {
    let model = catalog::builtin("kuka-kr6-r700-sixx").unwrap().unwrap();
    assert!(model.geometry_source.starts_with("approximate"), "{}", model.geometry_source);
    for name in ["fanuc-r2000ic-165f", "abb-irb2400-10"] {
        assert!(catalog::builtin(name).unwrap().unwrap().geometry_source.starts_with("real"));
    }
}
