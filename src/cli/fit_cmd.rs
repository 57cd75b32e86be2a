//! `takt fit-collision`: the conservative convex fit of a URDF's collision meshes,
//! written as one OBJ per convex piece plus `fit.json` (the pieces of each link and
//! what they cost in volume). Loading a URDF fits it the same way on the fly; this
//! command is for looking at the fit and for committing it (the built-in models).

use super::{out, CliError};
use crate::robot::collision::{fit_links, LinkCollisionReport};
use crate::robot::convex_fit::FitOptions;
use crate::robot::spec::RobotSpec;
use crate::robot::{CollisionMeshes, Shape, TriMesh};
use serde_json::json;
use std::path::Path;

/// Options of the command.
pub struct FitArgs<'a> {
    /// A URDF or a robot file.
    pub robot: &'a Path,
    /// The output folder.
    pub out: &'a Path,
    /// The most pieces per link.
    pub max_pieces: usize,
    /// Fit the visual meshes (the real shape) instead of the collision meshes.
    pub from_visual: bool,
    /// Print JSON instead of a table.
    pub json: bool,
}

/// Runs the command.
pub fn run(args: &FitArgs<'_>) -> Result<(), CliError> {
    if !(1..=16).contains(&args.max_pieces) {
        return Err(CliError::bad_input(format!("--max-pieces {} must be between 1 and 16", args.max_pieces)));
    }
    let name = args.robot.to_string_lossy();
    let mut spec = if name.ends_with(".urdf") { RobotSpec::for_urdf(&name) } else { RobotSpec::load(args.robot)? };
    // Load the meshes as they are; the fit below is the one this command reports.
    spec.collision_meshes = Some(CollisionMeshes::Convex);
    let base = if name.ends_with(".urdf") { Path::new(".") } else { args.robot.parent().unwrap_or(Path::new(".")) };
    let mut model = spec.build(base)?;
    if args.from_visual {
        for link in &mut model.links {
            link.collision = link.visual.iter().filter(|g| matches!(g.shape, Shape::Mesh(_))).cloned().collect();
        }
    }
    let options = FitOptions { max_pieces: args.max_pieces, ..FitOptions::default() };
    let reports = fit_links(&mut model.links, &options).map_err(|e| CliError::bad_input(format!("{}: {e}", args.robot.display())))?;
    if reports.is_empty() {
        return Err(CliError::bad_input(format!("{}: no link has mesh collision geometry to fit", args.robot.display())));
    }
    let mut files = Vec::new();
    let mut links = Vec::new();
    for link in &model.links {
        let Some(r) = reports.iter().find(|r| r.link == link.name) else { continue };
        let mut names = Vec::new();
        for (k, g) in link.collision.iter().filter(|g| matches!(g.shape, Shape::Mesh(_))).enumerate() {
            let Shape::Mesh(mesh) = &g.shape else { continue };
            let file_name = format!("{}-{k}.obj", link.name);
            files.push(crate::export::ProgramFile { file_name: file_name.clone(), robot: model.name.clone(), text: obj_text(mesh, &format!("{} piece {k}", link.name)) });
            names.push(file_name);
        }
        links.push(json!({ "link": link.name, "files": names, "report": r, "over_coverage": r.over_coverage() }));
    }
    let summary = json!({ "format": "takt-collision-fit/1", "robot": model.name, "source": args.robot.display().to_string(), "max_pieces": args.max_pieces, "fitted": if args.from_visual { "visual meshes" } else { "collision meshes" }, "links": links });
    files.push(crate::export::ProgramFile { file_name: "fit.json".into(), robot: model.name.clone(), text: serde_json::to_string_pretty(&summary).expect("plain JSON") + "\n" });
    crate::export::files::write_files(args.out, &files).map_err(|e| CliError::failed(e.to_string()))?;
    if args.json {
        out(&summary.to_string());
    } else {
        print_table(&reports);
        out(&format!("wrote {} pieces and fit.json to {}", files.len() - 1, args.out.display()));
    }
    Ok(())
}

/// One convex piece as Wavefront OBJ (metres, the link frame).
fn obj_text(mesh: &TriMesh, title: &str) -> String {
    use std::fmt::Write as _;
    let mut s = format!("# {title}: a convex piece of the collision model (takt fit-collision), metres, link frame\n");
    for v in &mesh.vertices {
        let _ = writeln!(s, "v {} {} {}", v[0], v[1], v[2]);
    }
    for t in &mesh.triangles {
        let _ = writeln!(s, "f {} {} {}", t[0] + 1, t[1] + 1, t[2] + 1);
    }
    s
}

/// The per-link table: pieces, volumes, over-coverage.
pub fn print_table(reports: &[LinkCollisionReport]) {
    out(&format!("{:<12} {:>6} {:>8} {:>10} {:>10} {:>10} {:>9} {:>9}", "link", "pieces", "vertices", "mesh dm³", "hull dm³", "model dm³", "over", "outside"));
    let dm3 = |v: f64| format!("{:.2}", v * 1e3);
    for r in reports {
        let mesh = r.mesh_volume.map(dm3).unwrap_or_else(|| "open".into());
        let over = r.over_coverage().map(|o| format!("{:+.1} %", o * 100.0)).unwrap_or_else(|| "n/a".into());
        out(&format!("{:<12} {:>6} {:>8} {:>10} {:>10} {:>10} {:>9} {:>7.2}mm", r.link, r.pieces, r.vertices, mesh, dm3(r.hull_volume), dm3(r.model_volume), over, r.worst_outside * 1e3));
    }
}
